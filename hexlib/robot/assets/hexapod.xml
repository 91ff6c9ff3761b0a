<!--
  Six-legged silicon micro walker (Contreras & Pister), the robot of Yang et al. 2017.
  SI units throughout (m, kg, s, N). Every number is explained in hexlib/robot/__init__.py.

  Frame: x forward, y left, z up. The chassis carries two vertical leg chips (left, right), each
  with three legs. Every leg has two prismatic DOF driven by an inchworm motor through a planar
  linkage: a horizontal carriage (fore/aft, joint *_h) and a vertical stage (lift, joint *_v).
  Leg order, as the paper's gait table: FL ML BL BR MR FR.
-->
<mujoco model="micro_hexapod">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.001" integrator="implicitfast" iterations="8" ls_iterations="6" cone="elliptic"
          noslip_iterations="3"/>
  <size memory="1M"/>

  <visual>
    <global offwidth="1280" offheight="960"/>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.35 0.35 0.35" specular="0.1 0.1 0.1"/>
    <map znear="0.01" zfar="50"/>
    <scale framelength="0.002" framewidth="0.0002" contactwidth="0.0005" contactheight="0.0002"/>
  </visual>

  <default>
    <geom contype="1" conaffinity="0" condim="3" friction="0.6 0.005 0.0001"
          solref="0.002 1.5" solimp="0.95 0.95 0.0001" density="0"/>
    <default class="visual">
      <geom contype="0" conaffinity="0" group="1"/>
      <default class="leg">
        <geom type="capsule" size="0.00012" rgba="0.55 0.6 0.68 1"/>
      </default>
    </default>
    <default class="horizontal">
      <joint type="slide" axis="1 0 0" range="-0.000625 0.000625" armature="2e-5" damping="0.002"/>
      <position kp="20" kv="0.04" ctrlrange="-0.0005 0.0005" forcerange="-0.001 0.001"/>
    </default>
    <default class="vertical">
      <joint type="slide" axis="0 0 1" range="-0.0005 0.0005" armature="2e-5" damping="0.002"/>
      <position kp="25" kv="0.04" ctrlrange="-0.0004 0.0004" forcerange="-0.0015 0.0015"/>
    </default>
    <default class="foot">
      <geom type="sphere" size="0.0003" rgba="0.35 0.35 0.4 1"/>
    </default>
  </default>

  <asset>
    <material name="silicon" rgba="0.36 0.42 0.56 1" specular="0.6" shininess="0.6"/>
    <material name="chip" rgba="0.62 0.66 0.74 1" specular="0.8" shininess="0.8"/>
  </asset>

  <worldbody>
    <body name="chassis" pos="0 0 0.0055">
      <freejoint name="root"/>
      <!-- Central base: 13 mm x 4 mm x 3 mm, carries the mass of the electronics-free die stack. -->
      <geom name="chassis" type="box" size="0.0065 0.002 0.0015" mass="0.00017" material="silicon"/>
      <!-- Leg chips: vertical silicon plates on each side (visual only). -->
      <geom name="chip_left" type="box" size="0.0062 0.0002 0.0012" pos="0 0.0022 -0.0006" material="chip" class="visual"/>
      <geom name="chip_right" type="box" size="0.0062 0.0002 0.0012" pos="0 -0.0022 -0.0006" material="chip" class="visual"/>
      <site name="imu" pos="0 0 0" size="0.0005"/>
      <camera name="track" mode="trackcom" pos="0.03 -0.045 0.035" xyaxes="0.83 0.55 0 -0.3 0.45 0.84"/>

      <body name="FL_carriage" pos="0.0045 0.0024 -0.0015">
        <joint name="FL_h" class="horizontal"/>
        <geom type="box" size="0.0004 0.0002 0.0003" mass="1.5e-6" class="visual"/>
        <body name="FL_leg">
          <joint name="FL_v" class="vertical"/>
          <geom fromto="0 0 0 0 0.0021 -0.0037" mass="3.5e-6" class="leg"/>
          <geom name="FL_foot" pos="0 0.0021 -0.0037" class="foot"/>
          <site name="FL_foot" pos="0 0.0021 -0.0037" size="0.0001"/>
        </body>
      </body>
      <body name="ML_carriage" pos="0 0.0024 -0.0015">
        <joint name="ML_h" class="horizontal"/>
        <geom type="box" size="0.0004 0.0002 0.0003" mass="1.5e-6" class="visual"/>
        <body name="ML_leg">
          <joint name="ML_v" class="vertical"/>
          <geom fromto="0 0 0 0 0.0021 -0.0037" mass="3.5e-6" class="leg"/>
          <geom name="ML_foot" pos="0 0.0021 -0.0037" class="foot"/>
          <site name="ML_foot" pos="0 0.0021 -0.0037" size="0.0001"/>
        </body>
      </body>
      <body name="BL_carriage" pos="-0.0045 0.0024 -0.0015">
        <joint name="BL_h" class="horizontal"/>
        <geom type="box" size="0.0004 0.0002 0.0003" mass="1.5e-6" class="visual"/>
        <body name="BL_leg">
          <joint name="BL_v" class="vertical"/>
          <geom fromto="0 0 0 0 0.0021 -0.0037" mass="3.5e-6" class="leg"/>
          <geom name="BL_foot" pos="0 0.0021 -0.0037" class="foot"/>
          <site name="BL_foot" pos="0 0.0021 -0.0037" size="0.0001"/>
        </body>
      </body>
      <body name="BR_carriage" pos="-0.0045 -0.0024 -0.0015">
        <joint name="BR_h" class="horizontal"/>
        <geom type="box" size="0.0004 0.0002 0.0003" mass="1.5e-6" class="visual"/>
        <body name="BR_leg">
          <joint name="BR_v" class="vertical"/>
          <geom fromto="0 0 0 0 -0.0021 -0.0037" mass="3.5e-6" class="leg"/>
          <geom name="BR_foot" pos="0 -0.0021 -0.0037" class="foot"/>
          <site name="BR_foot" pos="0 -0.0021 -0.0037" size="0.0001"/>
        </body>
      </body>
      <body name="MR_carriage" pos="0 -0.0024 -0.0015">
        <joint name="MR_h" class="horizontal"/>
        <geom type="box" size="0.0004 0.0002 0.0003" mass="1.5e-6" class="visual"/>
        <body name="MR_leg">
          <joint name="MR_v" class="vertical"/>
          <geom fromto="0 0 0 0 -0.0021 -0.0037" mass="3.5e-6" class="leg"/>
          <geom name="MR_foot" pos="0 -0.0021 -0.0037" class="foot"/>
          <site name="MR_foot" pos="0 -0.0021 -0.0037" size="0.0001"/>
        </body>
      </body>
      <body name="FR_carriage" pos="0.0045 -0.0024 -0.0015">
        <joint name="FR_h" class="horizontal"/>
        <geom type="box" size="0.0004 0.0002 0.0003" mass="1.5e-6" class="visual"/>
        <body name="FR_leg">
          <joint name="FR_v" class="vertical"/>
          <geom fromto="0 0 0 0 -0.0021 -0.0037" mass="3.5e-6" class="leg"/>
          <geom name="FR_foot" pos="0 -0.0021 -0.0037" class="foot"/>
          <site name="FR_foot" pos="0 -0.0021 -0.0037" size="0.0001"/>
        </body>
      </body>
    </body>
  </worldbody>

  <!-- Actuator order = oscillator order of the CPG: six vertical (lift) motors, then six horizontal. -->
  <actuator>
    <position name="FL_v" joint="FL_v" class="vertical"/>
    <position name="ML_v" joint="ML_v" class="vertical"/>
    <position name="BL_v" joint="BL_v" class="vertical"/>
    <position name="BR_v" joint="BR_v" class="vertical"/>
    <position name="MR_v" joint="MR_v" class="vertical"/>
    <position name="FR_v" joint="FR_v" class="vertical"/>
    <position name="FL_h" joint="FL_h" class="horizontal"/>
    <position name="ML_h" joint="ML_h" class="horizontal"/>
    <position name="BL_h" joint="BL_h" class="horizontal"/>
    <position name="BR_h" joint="BR_h" class="horizontal"/>
    <position name="MR_h" joint="MR_h" class="horizontal"/>
    <position name="FR_h" joint="FR_h" class="horizontal"/>
  </actuator>

  <!-- Sensor order is read by hexlib.sim (robot/constants.py): 12 actuator forces, 12 actuator
       velocities, 6 foot positions, the chassis x and z axes. -->
  <sensor>
    <actuatorfrc actuator="FL_v"/> <actuatorfrc actuator="ML_v"/> <actuatorfrc actuator="BL_v"/>
    <actuatorfrc actuator="BR_v"/> <actuatorfrc actuator="MR_v"/> <actuatorfrc actuator="FR_v"/>
    <actuatorfrc actuator="FL_h"/> <actuatorfrc actuator="ML_h"/> <actuatorfrc actuator="BL_h"/>
    <actuatorfrc actuator="BR_h"/> <actuatorfrc actuator="MR_h"/> <actuatorfrc actuator="FR_h"/>
    <actuatorvel actuator="FL_v"/> <actuatorvel actuator="ML_v"/> <actuatorvel actuator="BL_v"/>
    <actuatorvel actuator="BR_v"/> <actuatorvel actuator="MR_v"/> <actuatorvel actuator="FR_v"/>
    <actuatorvel actuator="FL_h"/> <actuatorvel actuator="ML_h"/> <actuatorvel actuator="BL_h"/>
    <actuatorvel actuator="BR_h"/> <actuatorvel actuator="MR_h"/> <actuatorvel actuator="FR_h"/>
    <framepos objtype="site" objname="FL_foot"/> <framepos objtype="site" objname="ML_foot"/>
    <framepos objtype="site" objname="BL_foot"/> <framepos objtype="site" objname="BR_foot"/>
    <framepos objtype="site" objname="MR_foot"/> <framepos objtype="site" objname="FR_foot"/>
    <framexaxis objtype="site" objname="imu"/> <framezaxis objtype="site" objname="imu"/>
  </sensor>
</mujoco>
