"""The authors' V-REP scene robot ('Walker', scenes/normal.ttt) as a MuJoCo model, built with ``mujoco.MjSpec``.

The model is data: ``assets/vrep_walker.json`` holds every body, collision primitive, joint and loop closure of
the scene, the material, the floor and the simulation settings, each entry with its source (the scene object and
the section of SCENE.md that decodes it) and, where MuJoCo needs another number, the documented decision. This
module only builds it. The robot is 1.8 m long and weighs 10.2 kg: a 1 kg body of three plates and six identical
closed planar linkages, each driven by two prismatic motors (vertical ``flv`` …, horizontal ``flh`` …).

Structure (per leg i; V-REP names; left legs 1/2/3 = f/m/b at +y, right 6/7/8 at -y):

    Walker ─[?v slide, axis +z]→ TopExt_i ─[VertJoint_i hinge]→ VertLeg_i (ends in the foot disc)
    Walker ─[?h slide, axis +x]→ SideExt_i ─[SideJoint_i hinge]→ HorizLeg_i
    VertLeg_i ══ equality connect at HorizJoint_i (the scene's loop closure) ══ HorizLeg_i

Poses are the scene's at t = 0 with every joint at 0: the robot's front (the f-legs) along +x, the 'Walker' shape
frame 0.48 m above the floor, the feet on it (disc bottoms at -0.12 … +0.32 mm). MuJoCo body frames are the V-REP shape
frames. The left legs' loops start open by 3.1 mm (their dummies are offset, so Bullet's pivot on HorizLeg is off
the joint); :func:`close_loops` closes them (the left feet move 8.4–8.6 mm forward), as Bullet does in its first steps.

Motors (``motor="law"``, the scene's). V-REP's position loop, every 5 ms Bullet substep: v_cmd = clamp(P (q* - q)
/ dt, ±1 m/s) = clamp(20 s⁻¹ (q* - q), ±1 m/s) from the *actual* joint position; Bullet's slider motor then drives
the joint velocity to v_cmd with an impulse of at most 100 N x dt — a force-bounded velocity *constraint*.
MuJoCo has that constraint only with a zero target (friction loss), so each motor joint gets a *drive*: a slider on
the Walker on the same axis (``<motor>/drive``, no geoms), held at v_cmd by an implicit velocity actuator
``<motor>`` (ctrl = v_cmd in m/s), and coupled to the joint by a fixed tendon ``<motor>/clutch`` = q - q_drive with
friction loss 100 N. The joint moves at v_cmd unless that takes more than 100 N, when the clutch slips at 100 N.
The controls depend on the state, so the caller evaluates :func:`law_velocity` every 5 ms (``mujoco.batch.Batch``
steps many trials so). ``motor="pid"`` and ``"position"`` are open-loop alternatives for ``mujoco.rollout``
(inputs: the law's open-loop path); they do not reproduce the law's force limit (see the study in the report).

Self-collision: in Bullet every robot part collides with every other, jointed pairs included. Here no two robot
bodies can touch — measured over every leg's reachable set, the closest pairs are 9.8 mm apart (the jointed discs
of a leg, 1 cm apart along their axis), a leg and the body 7 mm, two legs 71 mm (the table's ``self_collision``
lists all 300 pairs) — so robot geoms collide only with the world (contype 1, conaffinity 0).

Numerical settings that are not the scene's are in the constants block below, each with what it was measured
against (a 20 s walk of each named gait at its default θ, 5 ms vs 2.5 ms, standing on 0–25°, 256-point sweeps).
"""
from __future__ import annotations

import functools
import json
import math

import mujoco
import numpy as np

from hexlib.robot import constants as C
from hexlib.robot.constants import ASSET_DIR

TABLE_JSON = ASSET_DIR / "vrep_walker.json"

# ---- names (walker.py order: MOTOR_NAME_TEMPLATES)
ROOT_BODY = "Walker"
ROOT_JOINT = "Walker"
SITE = "Walker"
LEGS = ("FL", "ML", "BL", "BR", "MR", "FR")
VERTICAL_MOTORS = ("flv", "mlv", "blv", "brv", "mrv", "frv")
HORIZONTAL_MOTORS = ("flh", "mlh", "blh", "brh", "mrh", "frh")
MOTORS = VERTICAL_MOTORS + HORIZONTAL_MOTORS
#: V-REP leg index of each leg in LEGS order (left 1/2/3 = f/m/b, right 6/7/8 = f/m/b: normal.ttt's object
#: names VertLeg1…8, SideJoint1…8; SCENE.md §3).
VREP_INDEX = (1, 2, 3, 8, 7, 6)
FOOT_GEOMS = tuple(f"VertLeg{i}/VertLeg{i}" for i in VREP_INDEX)
FOOT_SITES = tuple(f"foot_{leg}" for leg in LEGS)
CHASSIS_GEOMS = ("Walker/BodyLeft", "Walker/Walker", "Walker/BodyRight")
LOOP_SITES = tuple((f"HorizJoint{i}", f"HorizJoint{i}/HorizLeg{i}") for i in VREP_INDEX)
GROUND = "ground"

# ---- the scene's motor law (every prismatic joint: P = 0.1 at Bullet's 5 ms substep, 1 m/s, 100 N), and the
# metres of a command unit: hexlib.robot.constants, where hexlib.profiles.JointLaw takes them from too.
LAW_GAIN_S, LAW_MAX_VELOCITY, MOTOR_MAX_FORCE, STROKE_M = (C.LAW_GAIN_S, C.LAW_MAX_VELOCITY, C.MOTOR_MAX_FORCE,
                                                           C.STROKE_M)

# ---- numerical settings (not the scene's; each measured)
#: The scene's Bullet substep (the table's physics.bullet_substep: normal.ttt DYN BuN stepsize; SCENE.md §1; a
#: second spelling of it, kept because the value is fingerprinted into every result). Halving it (the law still
#: every 5 ms) changes each named gait's default-θ 20 s distance by 1.9–2.5% (issue 29's limit: 3%) and its heading by 1.0° (ripple) and 1.3° (tripod), but by 6.1°
#: (four-two) and 7.2° (wave) against the limit's 5°; from 2.5 to 1.25 ms wave's still moves 6.3°, its heading's sd
#: over starts a micrometre apart 2.9–4.2° (``python -m hexlib.bench sim``; docs/robot.md, "Convergence").
TIMESTEP = 0.005
#: Each drive slider's mass: 12 g in all beside the robot's 10.2 kg (1e-3 vs 1e-5 kg: tripod and four-two
#: within 1.6% and 1.2°; ripple and wave move within their start-to-start spread).
DRIVE_MASS = 1e-3
#: Holds a drive at its commanded velocity: 1e6 N s/m x 5 ms is an effective 5 t in the drive's direction, so the
#: clutch's 100 N moves it by 1e-4 m/s (1e6 vs 1e7: tripod, ripple and four-two within 0.8% and 1.9°).
DRIVE_KV = 1e6
#: The clutch (the motor's velocity constraint), the loop closures and the stops: MuJoCo's default softness. Harder
#: rows (impedance 0.99, nearer Bullet's CFM 0) close the loops tighter but converge worse in the step: the
#: connects alone at 0.99 / 20 ms cut the loop gaps from 3.8 to 0.8 mm (max over the named walks) and raise the
#: step-halving change of the distance to 3.4% (ripple); every row at 0.99 / 20 ms walks 4–13% less far and
#: changes 4.7–4.9% with the step.
CLUTCH_SOLREF = (0.02, 1.0)
CLUTCH_SOLIMP = (0.9, 0.95, 0.001, 0.5, 2.0)
CONNECT_SOLREF = (0.02, 1.0)
CONNECT_SOLIMP = (0.9, 0.95, 0.001, 0.5, 2.0)
LIMIT_SOLREF = (0.02, 1.0)
LIMIT_SOLIMP = (0.9, 0.95, 0.001, 0.5, 2.0)
#: Contacts: default time constant, impedance raised from (0.9, 0.95) to 0.99 (nearer Bullet's rigid contacts): with
#: the default a robot standing on 25° crept 20 mm in 5 s, with 0.99 it moves 2.4 mm.
CONTACT_SOLREF = (0.02, 1.0)
CONTACT_SOLIMP = (0.99, 0.99, 0.001, 0.5, 2.0)
#: The discrete integrator solves the constraints in the implicit metric: the drives' actuator and the clutches
#: are then consistent (under implicitfast the drive formulation diverged in 20 ms), and the loop gaps are 3–4 mm
#: instead of 20–29 mm.
INTEGRATOR = mujoco.mjtIntegrator.mjINT_DISCRETE
#: Newton converges in 4 iterations per step (median; p99 12, max 15 over a tripod walk): 100 (Bullet's iteration
#: count, though of another solver: the table's physics.solver_iterations, normal.ttt DYN BuN int[0]; SCENE.md §1)
#: is a cap never reached.
SOLVER = mujoco.mjtSolver.mjSOL_NEWTON
ITERATIONS = 100
LS_ITERATIONS = 20
#: Isotropic Coulomb friction (Bullet turns its one friction direction along the sliding velocity: the scene's
#: Bullet solver mode, "1 friction direction", SCENE.md §1 (S)); no no-slip pass (its metric omits the drives' actuators
#: and tendons under the discrete integrator).
CONE = mujoco.mjtCone.mjCONE_ELLIPTIC
NOSLIP_ITERATIONS = 0
#: Open-loop alternatives (motor="pid" / "position"); gains of the variants closest to the law in the study.
MOTOR_KV = 300.0           # N s/m (pid: kp = 20 kv)
POSITION_KP = 2e4          # N/m
POSITION_KV = 400.0        # N s/m
MOTOR_FORMULATIONS = ("law", "pid", "position")


@functools.lru_cache(maxsize=1)
def _table_text() -> str:
    return TABLE_JSON.read_text()


def load_table() -> dict:
    """The scene's constants (a fresh copy of ``assets/vrep_walker.json``)."""
    return json.loads(_table_text())


def _inv(pos, quat):
    """Inverse of the frame (pos, quat) (mju_ routines: the same bits on every CPU)."""
    qi = np.zeros(4)
    mujoco.mju_negQuat(qi, np.asarray(quat, dtype=float))
    p = np.zeros(3)
    mujoco.mju_rotVecQuat(p, np.asarray(pos, dtype=float), qi)
    return -p, qi


def _compose(a, b):
    """Frame a ∘ b (each (pos, quat))."""
    q = np.zeros(4)
    mujoco.mju_mulQuat(q, np.asarray(a[1], dtype=float), np.asarray(b[1], dtype=float))
    p = np.zeros(3)
    mujoco.mju_rotVecQuat(p, np.asarray(b[0], dtype=float), np.asarray(a[1], dtype=float))
    return np.asarray(a[0], dtype=float) + p, q


def _relative(parent, child):
    """child's frame in parent's frame (both world frames (pos, quat))."""
    return _compose(_inv(*parent), child)


def _point_in(frame, point):
    """A world point in frame's coordinates."""
    return _compose(_inv(*frame), (point, [1.0, 0.0, 0.0, 0.0]))[0]


def _vec_in(frame, vec):
    """A world direction in frame's coordinates."""
    p = np.zeros(3)
    mujoco.mju_rotVecQuat(p, np.asarray(vec, dtype=float), _inv(*frame)[1])
    return p


def walker_spec(motor: str = "law", self_collision: bool = False) -> mujoco.MjSpec:
    """The robot alone (no floor) as a spec, posed as in normal.ttt at t = 0 with every joint at 0.

    Args:
        motor: the motor formulation (MOTOR_FORMULATIONS): "pid" (law path position and velocity inputs),
            "position" (law path position input) or "velocity" (velocity target input, for a per-step loop).
        self_collision: also collide robot parts with each other. Off by default: no two robot bodies can
            touch (SELF_COLLISION_NOTE); on, for checking that.

    Returns:
        an uncompiled ``mujoco.MjSpec``; compile with ``.compile()``.
    """
    if motor not in MOTOR_FORMULATIONS:
        raise ValueError(f"motor must be one of {', '.join(MOTOR_FORMULATIONS)}; got {motor!r}")
    t = load_table()
    spec = mujoco.MjSpec()
    spec.modelname = "vrep_walker"
    spec.compiler.degree = False
    spec.compiler.inertiafromgeom = mujoco.mjtInertiaFromGeom.mjINERTIAFROMGEOM_FALSE
    _set_options(spec, t)

    bodies = {b["name"]: b for b in t["bodies"]}
    joints = {j["name"]: j for j in t["joints"]}
    frames = {n: (b["pos"], b["quat"]) for n, b in bodies.items()}
    made = {}

    def add_body(name, parent_name):
        b = bodies[name]
        parent = spec.worldbody if parent_name is None else made[parent_name]
        if parent_name is None:
            pos, quat = frames[name]
        else:
            pos, quat = _relative(frames[parent_name], frames[name])
        body = parent.add_body(name=name, pos=pos, quat=quat)
        body.explicitinertial = True
        body.mass = b["mass"]
        body.ipos = b["com"]
        body.iquat = b["inertia_quat"]
        inertia = b["principal_inertia"]
        if "decision" in b:  # the 'Walker' body: the stored moments are not a valid inertia (see the table)
            inertia = b["decision"]["options"][b["decision"]["used"]]["value"]
        body.inertia = inertia
        for g in b["geoms"]:
            size = g["size"]
            if g["type"] == "box":
                kind, msize = mujoco.mjtGeom.mjGEOM_BOX, [0.5 * s for s in size]
            else:
                kind, msize = mujoco.mjtGeom.mjGEOM_CYLINDER, [0.5 * size[0], 0.5 * size[2], 0.0]
            body.add_geom(name=g["name"], type=kind, size=msize, pos=g["pos"], quat=g["quat"],
                          contype=1, conaffinity=1 if self_collision else 0, condim=3,
                          friction=[t["material"]["friction"], 0.0, 0.0],
                          solref=list(CONTACT_SOLREF), solimp=list(CONTACT_SOLIMP), margin=0.0, gap=0.0,
                          rgba=_color(name))
        made[name] = body
        return body

    root = add_body(ROOT_BODY, None)
    root.add_freejoint(name=ROOT_JOINT)
    # The point the authors score ('Walker' shape-frame origin): x along the robot's front (the shape's local z),
    # z up (the shape's local x), y to the left.
    root.add_site(name=SITE, pos=[0, 0, 0], quat=[0.0, math.sqrt(0.5), 0.0, math.sqrt(0.5)], size=[0.02, 0, 0])

    for leg, i in zip(LEGS, VREP_INDEX):
        for slide, ext, hinge, link in ((f"{leg.lower()}v", f"TopExt{i}", f"VertJoint{i}", f"VertLeg{i}"),
                                        (f"{leg.lower()}h", f"SideExt{i}", f"SideJoint{i}", f"HorizLeg{i}")):
            for jname, parent, child in ((slide, ROOT_BODY, ext), (hinge, ext, link)):
                body = add_body(child, parent)
                j = joints[jname]
                frame = frames[child]
                kind = mujoco.mjtJoint.mjJNT_SLIDE if j["type"] == "slide" else mujoco.mjtJoint.mjJNT_HINGE
                joint = body.add_joint(name=jname, type=kind, pos=_point_in(frame, j["pos"]),
                                       axis=_vec_in(frame, j["axis"]))
                if j["type"] == "slide":
                    joint.limited = mujoco.mjtLimited.mjLIMITED_TRUE
                    joint.range = j["range"]
                    joint.solref_limit = list(LIMIT_SOLREF)
                    joint.solimp_limit = list(LIMIT_SOLIMP)
                elif j["motor"] is not None:  # the braked left SideJoints: a velocity motor at 0, 2.5 N m
                    joint.frictionloss = j["motor"]["max_torque"]
        foot = bodies[f"VertLeg{i}"]["geoms"]
        disc = next(g for g in foot if g["vrep_name"] == f"VertLeg{i}")
        made[f"VertLeg{i}"].add_site(name=f"foot_{leg}", pos=disc["pos"], quat=disc["quat"], size=[0.01, 0, 0])

    for loop in t["loop_closures"]:
        s1, s2 = f"{loop['joint']}", f"{loop['joint']}/{loop['body2']}"
        made[loop["body1"]].add_site(name=s1, pos=_point_in(frames[loop["body1"]], loop["anchor1"]), size=[0.005, 0, 0])
        made[loop["body2"]].add_site(name=s2, pos=_point_in(frames[loop["body2"]], loop["anchor2"]), size=[0.005, 0, 0])
        spec.add_equality(name=loop["name"], type=mujoco.mjtEq.mjEQ_CONNECT, objtype=mujoco.mjtObj.mjOBJ_SITE,
                          name1=s1, name2=s2, solref=list(CONNECT_SOLREF), solimp=list(CONNECT_SOLIMP))

    for name in MOTORS:
        if motor == "law":
            _add_drive(spec, name)
            continue
        act = spec.add_actuator(name=name, target=name, trntype=mujoco.mjtTrn.mjTRN_JOINT)
        if motor == "pid":
            act.set_to_pid(kp=LAW_GAIN_S * MOTOR_KV, kv=MOTOR_KV,
                           ctrlspec=int(mujoco.mjtCtrlInput.mjINPUT_POS | mujoco.mjtCtrlInput.mjINPUT_VEL))
        else:
            act.set_to_position(kp=POSITION_KP, kv=POSITION_KV)
        act.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
        act.forcerange = [-MOTOR_MAX_FORCE, MOTOR_MAX_FORCE]

    _add_sensors(spec)
    return spec


def _add_drive(spec: mujoco.MjSpec, name: str) -> None:
    """V-REP's motor on joint ``name``: a velocity target reached by a force-bounded constraint.

    Bullet's slider motor is a constraint row that drives the joint velocity to the law's v_cmd with an
    impulse of at most 100 N x dt. MuJoCo has that constraint only for a zero target (friction loss), so the
    target is carried by a *drive*: a slider on the Walker on the same axis (body and joint ``<name>/drive``,
    no geoms, DRIVE_MASS), held at the commanded velocity by a velocity actuator ``<name>`` (gain DRIVE_KV,
    unlimited, implicit), and coupled to the joint by the fixed tendon ``<name>/clutch`` = q - q_drive with
    friction loss 100 N. The joint then moves at the drive's velocity unless that takes more than 100 N,
    exactly as the Bullet motor. ctrl = v_cmd (m/s) = clamp(20 (q* - q), +-1) from the actual q.
    """
    j = spec.joint(name)
    child = j.parent
    pos, quat = np.asarray(child.pos, dtype=float), np.asarray(child.quat, dtype=float)
    anchor, axis = np.zeros(3), np.zeros(3)
    mujoco.mju_rotVecQuat(anchor, np.asarray(j.pos, dtype=float), quat)
    mujoco.mju_rotVecQuat(axis, np.asarray(j.axis, dtype=float), quat)
    drive = spec.body(ROOT_BODY).add_body(name=f"{name}/drive", pos=pos + anchor)
    drive.explicitinertial = True
    drive.mass = DRIVE_MASS
    drive.inertia = [DRIVE_MASS * 1e-4] * 3
    drive.add_joint(name=f"{name}/drive", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=axis)
    clutch = spec.add_tendon(name=f"{name}/clutch")
    clutch.frictionloss = MOTOR_MAX_FORCE
    clutch.solref_friction = list(CLUTCH_SOLREF)
    clutch.solimp_friction = list(CLUTCH_SOLIMP)
    clutch.wrap_joint(name, 1.0)
    clutch.wrap_joint(f"{name}/drive", -1.0)
    act = spec.add_actuator(name=name, target=f"{name}/drive", trntype=mujoco.mjtTrn.mjTRN_JOINT)
    act.set_to_velocity(kv=DRIVE_KV)


def law_velocity(qstar, q):
    """V-REP's law: the motor velocity target (m/s) for targets q* and actual positions q (elementwise)."""
    v = LAW_GAIN_S * (np.asarray(qstar, dtype=float) - np.asarray(q, dtype=float))
    return np.minimum(np.maximum(v, -LAW_MAX_VELOCITY), LAW_MAX_VELOCITY)


def close_loops(model: mujoco.MjModel, data: mujoco.MjData, iterations: int = 20) -> float:
    """Turn each leg's two hinges (VertJoint, SideJoint) so its loop closes, the slides and the body as they are.

    Gauss–Newton on the two hinge angles of each leg, minimising the distance between the loop-closure sites
    (the HorizJoint on VertLeg and Bullet's pivot on HorizLeg). In normal.ttt the left legs' loops start open
    by 3.1 mm (their dummies are offset; see the table's loop_closures), the right legs' by < 0.1 mm; the
    0.03–0.15 mm out of the legs' plane cannot close with planar hinges and remains.

    Returns:
        the largest remaining site distance (m).
    """
    worst = 0.0
    for i in VREP_INDEX:
        dofs = [model.jnt_dofadr[model.joint(f"{h}{i}").id] for h in ("VertJoint", "SideJoint")]
        qadr = [model.jnt_qposadr[model.joint(f"{h}{i}").id] for h in ("VertJoint", "SideJoint")]
        s1, s2 = (model.site(n).id for n in (f"HorizJoint{i}", f"HorizJoint{i}/HorizLeg{i}"))
        jac1, jac2 = np.zeros((3, model.nv)), np.zeros((3, model.nv))
        for _ in range(iterations):
            mujoco.mj_kinematics(model, data)
            mujoco.mj_comPos(model, data)
            err = data.site_xpos[s2] - data.site_xpos[s1]
            mujoco.mj_jacSite(model, data, jac1, None, s1)
            mujoco.mj_jacSite(model, data, jac2, None, s2)
            # J = d(err)/d(angles): 3 x 2, written out (no BLAS).
            J = [[float(jac2[r, d] - jac1[r, d]) for d in dofs] for r in range(3)]
            e = [float(x) for x in err]
            a = sum(J[r][0] * J[r][0] for r in range(3))
            b = sum(J[r][0] * J[r][1] for r in range(3))
            c = sum(J[r][1] * J[r][1] for r in range(3))
            g0 = sum(J[r][0] * e[r] for r in range(3))
            g1 = sum(J[r][1] * e[r] for r in range(3))
            det = a * c - b * b
            data.qpos[qadr[0]] -= (c * g0 - b * g1) / det
            data.qpos[qadr[1]] -= (a * g1 - b * g0) / det
        mujoco.mj_kinematics(model, data)
        worst = max(worst, float(math.sqrt(sum(float(x) ** 2 for x in data.site_xpos[s2] - data.site_xpos[s1]))))
    return worst


def initial_state(model: mujoco.MjModel, spec: int = int(mujoco.mjtState.mjSTATE_FULLPHYSICS)) -> np.ndarray:
    """The state at t = 0: the scene's pose (every slide at 0, the robot on the floor) with the loops closed."""
    data = mujoco.MjData(model)
    close_loops(model, data)
    mujoco.mj_forward(model, data)
    state = np.empty(mujoco.mj_stateSize(model, spec))
    mujoco.mj_getState(model, data, state, spec)
    return state


def _set_options(spec: mujoco.MjSpec, t: dict) -> None:
    o = spec.option
    o.timestep = TIMESTEP
    o.gravity = t["physics"]["gravity"]["value"]
    o.integrator = INTEGRATOR
    o.solver = SOLVER
    o.iterations = ITERATIONS
    o.ls_iterations = LS_ITERATIONS
    o.cone = CONE
    o.noslip_iterations = NOSLIP_ITERATIONS
    # Bullet does not exclude jointed bodies from colliding (SCENE.md §1): with self_collision, neither does this.
    o.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_FILTERPARENT)


def _add_sensors(spec: mujoco.MjSpec) -> None:
    """Sensors, in SENSOR_* order."""
    for name in MOTORS:
        j = spec.joint(name)
        axis = np.asarray(j.axis, dtype=float)
        q = np.zeros(4)
        mujoco.mju_quatZ2Vec(q, axis / math.sqrt(float(axis @ axis)))
        j.parent.add_site(name=f"{name}/frame", pos=j.pos, quat=q, size=[0.005, 0, 0])
        spec.add_sensor(name=f"{name}/force", type=mujoco.mjtSensor.mjSENS_FORCE, objtype=mujoco.mjtObj.mjOBJ_SITE,
                        objname=f"{name}/frame")
    for name in MOTORS:
        spec.add_sensor(name=f"{name}/stop", type=mujoco.mjtSensor.mjSENS_JOINTLIMITFRC,
                        objtype=mujoco.mjtObj.mjOBJ_JOINT, objname=name)
    for name in MOTORS:
        spec.add_sensor(name=f"{name}/vel", type=mujoco.mjtSensor.mjSENS_JOINTVEL,
                        objtype=mujoco.mjtObj.mjOBJ_JOINT, objname=name)
    for name in MOTORS:
        spec.add_sensor(name=f"{name}/pos", type=mujoco.mjtSensor.mjSENS_JOINTPOS,
                        objtype=mujoco.mjtObj.mjOBJ_JOINT, objname=name)
    for kind, tag in ((mujoco.mjtSensor.mjSENS_FRAMEPOS, "pos"), (mujoco.mjtSensor.mjSENS_FRAMEXAXIS, "xaxis"),
                      (mujoco.mjtSensor.mjSENS_FRAMEZAXIS, "zaxis")):
        spec.add_sensor(name=f"{SITE}/{tag}", type=kind, objtype=mujoco.mjtObj.mjOBJ_SITE, objname=SITE)
    for site in FOOT_SITES:
        spec.add_sensor(name=site, type=mujoco.mjtSensor.mjSENS_FRAMEPOS, objtype=mujoco.mjtObj.mjOBJ_SITE, objname=site)


#: Sensor layout (slices of sensordata). FORCE: per motor, the force (3) the Walker exerts on the slider through
#: the joint, in the joint's frame (z along the axis): z is the motor's force plus the stop's (STOP).
SENSOR_FORCE = slice(0, 36)
SENSOR_STOP = slice(36, 48)
SENSOR_VELOCITY = slice(48, 60)
SENSOR_POSITION = slice(60, 72)
SENSOR_SITE_POS = slice(72, 75)
SENSOR_XAXIS = slice(75, 78)
SENSOR_ZAXIS = slice(78, 81)
SENSOR_FEET = slice(81, 99)
N_SENSORS = 99


def _color(body: str) -> list[float]:
    if body == ROOT_BODY:
        return [0.45, 0.5, 0.6, 1.0]
    if body.startswith("VertLeg"):
        return [0.3, 0.3, 0.35, 1.0]
    return [0.7, 0.72, 0.76, 1.0]


def ground_rotation(incline_deg: float = 0.0) -> list[list[float]]:
    """(3, 3) rotation from the ground frame (x uphill along the slope, z its normal) to the world frame."""
    a = math.radians(incline_deg)
    return [[math.cos(a), 0.0, -math.sin(a)], [0.0, 1.0, 0.0], [math.sin(a), 0.0, math.cos(a)]]


def add_ground(spec: mujoco.MjSpec, incline_deg: float = 0.0) -> mujoco.MjSpec:
    """Add the floor: flat (0°) or an incline of 0–30° rising along +x, the robot facing uphill on it.

    The scene's floor top is z = 0 (normal.ttt); in the incline scenes the floor is turned about y and the robot
    faces uphill (SCENE.md §4). Here the slope rises along +x (hexlib's ground frame) and the robot, whose front
    is +x, is turned with the ground about the world origin, so it stands on the slope as on flat ground.
    """
    if not (0.0 <= incline_deg <= 30.0):
        raise ValueError(f"incline_deg must be in [0, 30]; got {incline_deg!r}")
    t = load_table()
    rot = ground_rotation(incline_deg)
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, np.array(rot, dtype=float).flatten())
    spec.worldbody.add_geom(name=GROUND, type=mujoco.mjtGeom.mjGEOM_PLANE, size=[50.0, 50.0, 0.1], quat=quat,
                            contype=1, conaffinity=1, condim=3, friction=[t["floor"]["friction"], 0.0, 0.0],
                            solref=list(CONTACT_SOLREF), solimp=list(CONTACT_SOLIMP), rgba=[0.85, 0.86, 0.88, 1])
    root = spec.body(ROOT_BODY)
    pos, q = _compose(([0.0, 0.0, 0.0], quat), (list(root.pos), list(root.quat)))
    root.pos, root.quat = pos, q
    return spec


def model_info(model: mujoco.MjModel) -> dict:
    """Headline facts of a compiled model (robot bodies only)."""
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    root = model.body(ROOT_BODY).id
    robot = [b for b in range(model.nbody) if model.body_rootid[b] == root and not model.body(b).name.endswith("/drive")]
    drives = [b for b in range(model.nbody) if model.body(b).name.endswith("/drive")]
    lo, hi = _extent(model, data, root)
    return {"mass_kg": float(np.sum(model.body_mass[robot])), "drive_mass_kg": float(np.sum(model.body_mass[drives])),
            "length_m": float(hi[0] - lo[0]), "width_m": float(hi[1] - lo[1]), "height_m": float(hi[2] - lo[2]),
            "n_actuators": int(model.nactuator), "n_bodies": len(robot), "timestep_s": float(model.opt.timestep)}


def _extent(model, data, root):
    pts = []
    for g in range(model.ngeom):
        if model.body_rootid[model.geom_bodyid[g]] != root:
            continue
        pos, mat, size = data.geom_xpos[g], data.geom_xmat[g].reshape(3, 3), model.geom_size[g]
        if model.geom_type[g] == mujoco.mjtGeom.mjGEOM_BOX:
            corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * size
        else:  # cylinder: rim points
            ang = np.linspace(0, 2 * np.pi, 73)
            rim = np.stack([np.cos(ang) * size[0], np.sin(ang) * size[0]], axis=1)
            corners = np.concatenate([np.column_stack([rim, np.full(len(ang), h)]) for h in (-size[1], size[1])])
        pts.append(pos + corners @ mat.T)
    pts = np.concatenate(pts)
    return pts.min(axis=0), pts.max(axis=0)
