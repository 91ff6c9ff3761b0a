"""The two bodies a simulator profile can walk: the real micro robot, and the authors' V-REP scene robot.

* ``micro`` — the six-legged silicon micro walker (Contreras & Pister), 13 mm and 200 mg, as built in
  ``assets/hexapod.xml`` (:mod:`hexlib.robot`): millisecond position servos, a 1 ms step, the controls computed
  before the rollout (open loop).
* ``scene`` — the robot of the authors' experiment: the 1.8 m, 10.2 kg closed-linkage walker of their V-REP
  scene, built from ``assets/vrep_walker.json`` (:mod:`hexlib.robot.vrep_walker`). Its motors follow V-REP's
  law from the *actual* joint positions every 5 ms, so its trials are stepped in a loop
  (``mujoco.batch.Batch``), the law evaluated between steps.

What every part of hexlib asks of a body is here: how to build its model in a scene, its rest state, the joint
targets of a command, the controls of a target in its current state, and where its sensors are. Trials report
lengths at the robot's *real* scale: the scene robot is built at 100 times the size (the authors' plots label its
0–0.08 m commands "Actuation distance [cm]": scene metres are real centimetres), so its lengths are divided by
:attr:`Body.scale` = 100 and its speeds compare with the paper's "about 1 cm/s".
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import mujoco
import numpy as np

from hexlib.robot import constants as C
from hexlib.robot import vrep_walker as V

#: Steps of the law between two evaluations of V-REP's motor law: one Bullet substep, 5 ms.
LAW_DT_S = 0.005


@dataclass(frozen=True)
class Body:
    """One body's facts, as the simulator uses them.

    Attributes:
        name: "micro" or "scene".
        scale: the model's metres per real metre (lengths in trials are divided by it).
        length_m: the robot's length at the real scale (m): body lengths per second, the maze's clearance.
        half_diagonal_m: the chassis's reach from its centre at its corners, at the real scale (m).
        settle_s: standing time before a walk: the robot settles on its feet at rest.
        thrown_height_m: above this height of the root frame over the ground (model m) the robot was thrown.
        foot_depth_m: a foot's lowest point below its sensor point (model m): a penetration's zero.
        closed_loop: the motors' controls depend on the state (evaluated between steps), not precomputed.
        front: the root body's forward axis in its own frame (the scene robot's shape frame has it along z).
        sensor: slices of ``sensordata``: "force", "velocity" (the 12 motors'), "feet" (6 × 3), "xaxis",
            "zaxis" (the scored frame's front and up axes), "belly" (robot–ground contacts of the chassis).
    """

    name: str
    scale: float
    length_m: float
    half_diagonal_m: float
    settle_s: float
    thrown_height_m: float
    foot_depth_m: float
    closed_loop: bool
    front: str
    sensor: dict

    def build_spec(self, scene, contact=None) -> mujoco.MjSpec:
        """The robot in ``scene`` (flat, an incline, a maze) as a spec, with the chassis–ground contact sensor."""
        from hexlib.robot import scene as S

        return S.build_spec(scene, contact) if self.name == "micro" else S.build_scene_robot_spec(scene, contact)

    def motor_forces(self, sens: np.ndarray) -> np.ndarray:
        """(…, 12) each motor's force on its slider along the joint's axis (N), from sensor rows (…, nsensor)."""
        if self.name == "micro":
            return sens[..., self.sensor["force"]]
        axial = sens[..., V.SENSOR_FORCE][..., 2::3]  # the joint's z: its axis
        return axial + sens[..., V.SENSOR_STOP]       # the stop's force is in the axial one; the motor's is the rest

    def motor_velocities(self, sens: np.ndarray) -> np.ndarray:
        """(…, 12) each motor joint's velocity (m/s)."""
        return sens[..., self.sensor["velocity"]]

    def pose(self, qpos: np.ndarray) -> np.ndarray:
        """[x, y, ψ] of the root in the world's xy plane, at the real scale (m, rad), from a state's qpos: the
        position over :attr:`scale`, the heading of the :attr:`front` axis (written out per axis)."""
        w, x, y, z = qpos[3:7]
        if self.front == "x":
            heading = math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
        else:  # the body's z axis: (2(xz + wy), 2(yz - wx), 1 - 2(x² + y²))
            heading = math.atan2(2 * (y * z - w * x), 2 * (x * z + w * y))
        return np.array([qpos[0] / self.scale, qpos[1] / self.scale, heading])


MICRO = Body(name="micro", scale=1.0, length_m=0.013, half_diagonal_m=math.hypot(0.0065, 0.0048), settle_s=0.1,
             thrown_height_m=3 * C.STANDING_HEIGHT_M, foot_depth_m=C.FOOT_RADIUS_M, closed_loop=False, front="x",
             sensor={"force": C.SENSOR_FORCE, "velocity": C.SENSOR_VELOCITY, "feet": C.SENSOR_FEET,
                     "xaxis": C.SENSOR_XAXIS, "zaxis": C.SENSOR_ZAXIS, "belly": C.SENSOR_BELLY})
#: The scene robot: 1.8 m long at 100 times the real size (SCENE.md §3: AABB 1.800 × 0.665 × 0.705 m). Its root
#: frame (the 'Walker' shape frame, the point the authors' code scores) rides 0.48 m above the ground at rest and at
#: most 0.613 m in 768 walks of the stability sweep (2 × 3 slopes × 256 θ, the study of the model): 0.7 m is thrown.
#: Its feet are discs 30 mm thick with their centres as sensor points (vrep_walker.FOOT_SITES). It settles on its feet
#: in 0.25 s at rest (the study: 0.3 mm on flat ground, 3.3 mm on 25°, then still).
SCENE = Body(name="scene", scale=100.0, length_m=1.8 / 100.0, half_diagonal_m=math.hypot(0.9, 0.3325) / 100.0,
             settle_s=0.25, thrown_height_m=0.7, foot_depth_m=0.015, closed_loop=True, front="z",
             sensor={"force": V.SENSOR_FORCE, "velocity": V.SENSOR_VELOCITY, "feet": V.SENSOR_FEET,
                     "xaxis": V.SENSOR_XAXIS, "zaxis": V.SENSOR_ZAXIS, "belly": slice(V.N_SENSORS, V.N_SENSORS + 1)})
BODIES: dict[str, Body] = {"micro": MICRO, "scene": SCENE}


def body(name: str) -> Body:
    """The body named ``name``; ValueError listing the names otherwise."""
    if name not in BODIES:
        raise ValueError(f"body must be one of {', '.join(BODIES)}; got {name!r}")
    return BODIES[name]


@functools.lru_cache(maxsize=8)
def motor_qpos(model: mujoco.MjModel, name: str) -> np.ndarray:
    """(12,) the qpos addresses of a model's 12 motor joints, in command order (vertical, then horizontal)."""
    joints = C.ACTUATORS if name == "micro" else V.MOTORS
    return np.array([model.jnt_qposadr[model.joint(j).id] for j in joints])
