"""The robots in MuJoCo: the six-legged silicon micro walker (Contreras & Pister), and the authors' V-REP scene
robot (:mod:`hexlib.robot.vrep_walker`); :mod:`hexlib.robot.bodies` says what the simulator asks of each.

The micro walker:

The model is data: ``assets/hexapod.xml`` (MJCF, SI units). Scenes around it — flat ground, an
incline of 0–30° climbed along +x, a maze from a layout in ``robot/mazes/`` (package data) — are composed with
``mujoco.MjSpec`` in :mod:`hexlib.robot.scene`. The robot starts at rest at the origin, heading +x,
in the rest pose of the simulator profile that drives it (:mod:`hexlib.profiles`).

Facts of the model, each with its reason:

=====================  ======================  =====================================================
quantity               value                   why
=====================  ======================  =====================================================
chassis                13 × 4 × 3 mm box       the central base of the real robot, 13 mm long
overall footprint      13 × 9.6 mm, 7 mm tall  the real robot's size (feet at y = ±4.5 mm, r 0.3 mm)
total mass             200 mg                  the real robot's mass: chassis 170 mg, each leg 5 mg
legs                   6, two prismatic DOF    inchworm motors drive planar linkages: one horizontal
                                               (fore/aft) and one vertical (lift) motion per leg
leg                    2.1 mm out, 3.7 mm down a silicon leg (4.25 mm hip to foot) from a side chip
foot                   sphere, r = 0.3 mm      the rounded tip; the only parts that touch the ground
strokes                ±0.5 mm fore/aft,       a few hundred µm of linkage travel, as the real legs;
                       ±0.4 mm lift            the motors' command range (ctrlrange)
joint ranges           1.25 × the strokes      the mechanical stops lie beyond the commanded travel,
                                               as in the authors' scenes (joint range 0.1 m for
                                               commands spanning 0.08 m), so a motor commanded to
                                               its stroke's end does not strike a stop
actuators              12 position servos      a motor steps its shuttle to a commanded position
servo gain kp          20 N/m (h), 25 N/m (v)  saturates the force within 50–60 µm of error, so a leg
                                               carries a tripod's share (0.65 mN) with < 30 µm sag
servo damping kv       0.04 N·s/m              near-critical for the reflected mass below
force limits           ±1.0 mN (h), ±1.5 mN    inchworm motors give ~mN: three vertical motors lift
                       (v)                     the 1.96 mN weight with margin; the horizontal ones
                                               push the body against the stance legs' friction
joint damping          0.002 N·s/m             the shuttle's free speed, 1 mN / 0.002 = 0.5 m/s,
                                               just above the measured 0.4 m/s of the motors
armature               20 mg per joint         mass of the shuttle reflected through the linkage;
                                               also keeps the servo stable at a 1 ms step
timestep               1 ms, implicitfast      the fastest gait (ω = 60 rad/s) has 100+ steps per
                                               cycle; implicit damping keeps the servos stable
contact                solref 2 ms, damping    the stiffest contact at this step (2 × dt); damped
                       ratio 1.5; solimp       1.5× critically: at 1.0 the six foot contacts chatter
                       0.95 (constant over     in a numerical limit cycle at a 1 ms step (feet lose
                       0.1 mm)                 contact in 13% of steps on flat ground, 61% on 25°);
                                               a constant impedance (no hardening with depth)
                                               absorbs hard foot and chassis impacts, which threw
                                               the robot off with dmax 0.99
friction               0.6 (sliding),          silicon on a smooth substrate: holds up to
                       elliptic cone, 3        tan⁻¹ 0.6 = 31°. MuJoCo's soft friction lets a
                       no-slip iterations      resting contact slip slowly (a rigid 200 mg box slid
                                               0.08 mm/s on 25° with the pyramidal cone), and the
                                               light legs amplify it; the no-slip post-process
                                               removes that slip (a standing robot moves < 3 µm in
                                               1 s on 0–25°; hexlib 0.1 crept 0.2–3.7 mm/s). A
                                               higher impratio or solimp, or a 0.5 ms step, were
                                               unstable or cost twice as much
solver                 Newton, 8 iterations    enough for 6–8 point contacts (the stability sweeps
                                               pass); cheap
=====================  ======================  =====================================================

Names of bodies, joints, actuators and sensors are in :mod:`hexlib.robot.constants`.
"""
from hexlib.robot.scene import SCENES, Scene, as_scene, build_model, build_spec, load_maze

__all__ = ["SCENES", "Scene", "as_scene", "build_model", "build_spec", "load_maze", "model_info"]


def model_info(scene: "Scene | str" = "flat", body: str = "micro") -> dict:
    """The headline facts of a body's model (``"micro"`` or ``"scene"``, :mod:`hexlib.robot.bodies`), measured from
    the compiled model (SI units of the model: the scene robot's metres are scene metres)."""
    import mujoco
    import numpy as np

    from hexlib.robot import constants as C

    if body == "scene":
        from hexlib.robot import vrep_walker

        return {**vrep_walker.model_info(build_model(scene, body="scene")), "body": "scene", "scale": 100.0}
    model = build_model(scene)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    robot = [b for b in range(model.nbody) if model.body_rootid[b] == model.body(C.ROOT_BODY).id]
    lo, hi = _robot_extent(model, data, C)
    return {
        "mass_kg": float(np.sum(model.body_mass[robot])),
        "length_m": float(hi[0] - lo[0]),
        "width_m": float(hi[1] - lo[1]),
        "height_m": float(hi[2] - lo[2]),
        "n_actuators": int(model.nu),
        "timestep_s": float(model.opt.timestep),
        "leg_length_m": float(C.LEG_LENGTH_M),
        "body": "micro",
        "scale": 1.0,
    }


def _robot_extent(model, data, C):
    """Axis-aligned bounds (m) of the robot's geoms (boxes and spheres; capsules by their ends)."""
    import mujoco
    import numpy as np

    root = model.body(C.ROOT_BODY).id
    pts = []
    for g in range(model.ngeom):
        if model.body_rootid[model.geom_bodyid[g]] != root:
            continue
        pos, mat, size = data.geom_xpos[g], data.geom_xmat[g].reshape(3, 3), model.geom_size[g]
        kind = model.geom_type[g]
        if kind == mujoco.mjtGeom.mjGEOM_BOX:
            corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * size
            pts.append(pos + corners @ mat.T)
        elif kind == mujoco.mjtGeom.mjGEOM_SPHERE:
            pts.append(pos + np.array([[s * size[0] if i == j else 0 for j in range(3)] for i in range(3) for s in (-1, 1)]))
        elif kind == mujoco.mjtGeom.mjGEOM_CAPSULE:
            axis = mat[:, 2] * size[1]
            pts.append(np.array([pos + axis, pos - axis]))
    pts = np.concatenate(pts)
    return pts.min(axis=0), pts.max(axis=0)
