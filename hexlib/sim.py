"""Trials: gait parameters → CPG → motor targets → MuJoCo → a frozen :class:`Trial`.

A trial runs in three stages, all in one ``mujoco.rollout`` call per batch:

1. the CPG runs its start-up transient (no physics; see :mod:`hexlib.cpg`);
2. *settle*: the robot stands at rest at the origin (its body's ``settle_s``): on the micro body its motor
   targets ramp smoothly from the neutral pose to the CPG's first command, so the walk starts without a jolt;
   the scene robot stands at rest, as the authors' saved scene did, and its motors' law starts the walk;
3. *walk*: ``duration`` seconds of CPG commands; this is what the metrics measure.

The *profile* (:mod:`hexlib.profiles`; default ``authors``) decides the body and how the CPG becomes
motor targets: its update rate and hold, the leg mapping, what R_l and R_r scale, and the motors' law.
On the micro body (:data:`hexlib.robot.bodies.MICRO`) all of it is computed in numpy before the rollout
(the CPG has no sensory input): the targets pass through the authors' joint law, if the profile has one,
and the MJCF's servos track them, so a batch is one ``mujoco.rollout``. The authors' scene robot
(:data:`hexlib.robot.bodies.SCENE`) has V-REP's motors, whose law acts on the *actual* joint positions:
its trials are stepped together in a ``mujoco.batch.Batch``, the law evaluated from the state every 5 ms.

Lengths and speeds are at the robot's real scale: the scene robot is built at 100 times the size, so its
scene metres are reported as real centimetres (:attr:`Trial.scale` says by how much a trial was divided).

Metrics are in the *start frame*: the robot's pose at the start of the walk, in the ground plane
(on an incline x runs uphill along the slope). A trial that ends early — the robot falls (its chassis
touches the ground), flips or is thrown off, or the simulation diverges (NaN, MuJoCo's instability
reset) — is data: ``diverged=True`` with finite metrics measured up to the last sound sample, never an
exception.
"""
from __future__ import annotations

import math
import os
from dataclasses import dataclass, field

import mujoco
import numpy as np
from mujoco import rollout

from hexlib import cpg, libm, timing
from hexlib.gaits import as_float_array, check_gait, check_params, default_params, leg_phases_and_amps
from hexlib.profiles import DEFAULT_PROFILE, Profile, resolve_profile
from hexlib.robot import vrep_walker
from hexlib.robot.bodies import LAW_DT_S, Body, body, motor_qpos
from hexlib.robot.scene import Scene, as_scene, build_model

DURATION_RANGE_S = (0.05, 30.0)
TRAJECTORY_HZ = 100.0
#: Motor strokes (m) that a command of ±1 reaches on the micro body: the joints' ranges in the MJCF.
VERTICAL_STROKE_M = 0.0004
HORIZONTAL_STROKE_M = 0.0005
_STATE = mujoco.mjtState.mjSTATE_FULLPHYSICS


@dataclass(frozen=True)
class Trial:
    """The outcome of one trial.

    Attributes:
        speed_m_s: forward speed along the start heading (Δx / duration, m/s).
        drift_m: lateral displacement at the end (= dy_m, m; positive to the left).
        dx_m, dy_m: final displacement in the start frame (m).
        heading_change_rad: yaw change over the walk (rad, unwrapped; positive = left turn).
        energy_j: mechanical energy of the motors, ∫ Σ|τ·q̇| dt over the walk (J).
        diverged: the trial ended early: see ``divergence``.
        divergence: why — "" (it did not), "nonfinite" (NaN or inf), "reset" (MuJoCo's
            instability reset), "fell" (the chassis touched the ground), "flipped" (upside down) or
            "thrown" (chassis far above the ground).
        max_penetration_m: deepest foot penetration into the ground during the walk (m).
        profile: name of the simulator profile that ran it (:mod:`hexlib.profiles`).
        duration_s: the measured walking time (s): what the per-second metrics divide by.
        authors_energy_j: the motors' "energy" as the authors' code computes it (``walker.py``:
            ``Motor.update_force`` / ``calculate_energy`` and ``objective_functions.py``'s ``/ 5``), from the
            joint positions and forces sampled at every CPG update (model units: J of the scene for its robot).
        scale: the model's metres per reported metre (1; 100 for the scene robot, see the module docstring).
        t_s: (T,) trajectory sample times since the start of the walk (s), at ``TRAJECTORY_HZ``.
        x_m, y_m: (T,) chassis position in the start frame (m).
        yaw_rad: (T,) chassis yaw in the start frame (rad, unwrapped).
    """

    speed_m_s: float
    drift_m: float
    dx_m: float
    dy_m: float
    heading_change_rad: float
    energy_j: float
    diverged: bool
    divergence: str
    max_penetration_m: float
    profile: str
    duration_s: float
    authors_energy_j: float
    scale: float
    t_s: np.ndarray = field(repr=False)
    x_m: np.ndarray = field(repr=False)
    y_m: np.ndarray = field(repr=False)
    yaw_rad: np.ndarray = field(repr=False)

    METRICS = ("speed_m_s", "drift_m", "dx_m", "dy_m", "heading_change_rad", "energy_j", "diverged")

    def metrics(self) -> dict:
        """The scalar metrics as a JSON-ready dict (keys as in ``METRICS``)."""
        out = {k: float(getattr(self, k)) for k in self.METRICS if k != "diverged"}
        out["diverged"] = bool(self.diverged)
        return out


def evaluate(gait: str, params=None, scene: "Scene | str" = "flat", duration: float = 1.0,
             incline_deg: float | None = None, profile: "Profile | str" = DEFAULT_PROFILE) -> Trial:
    """Run one trial.

    Args:
        gait: "tripod", "ripple", "wave", "four-two" or "free".
        params: (d,) parameter vector (see :mod:`hexlib.gaits`); None for the gait's defaults.
        scene: "flat", "incline", "maze" or a :class:`~hexlib.robot.scene.Scene`.
        duration: measured walking time (s).
        incline_deg: slope for ``scene="incline"`` (deg, 0–30).
        profile: "authors" (default), "robot" or a :class:`~hexlib.profiles.Profile`.

    Returns:
        The trial's :class:`Trial`; identical, bit for bit, to its entry in ``evaluate_batch``.
    """
    p = default_params(check_gait(gait)) if params is None else as_float_array(params, "params")
    if p.ndim != 1:
        raise ValueError(f"params must be one parameter vector (1-D); got shape {p.shape}")
    return _run(gait, check_params(gait, p), as_scene(scene, incline_deg), _check_duration(duration),
                resolve_profile(profile), 1)[0]


def evaluate_batch(gait: str, params, scene: "Scene | str" = "flat", duration: float = 1.0,
                   incline_deg: float | None = None, n_threads: int | None = None,
                   profile: "Profile | str" = DEFAULT_PROFILE) -> list[Trial]:
    """Run many trials at once with ``mujoco.rollout`` on several threads.

    Args:
        gait: as :func:`evaluate`.
        params: (n, d) parameter vectors.
        scene, duration, incline_deg, profile: as :func:`evaluate`.
        n_threads: worker threads (default: all cores).

    Returns:
        n trials, each identical to :func:`evaluate` of the same vector.
    """
    check_gait(gait)
    return _run(gait, check_params(gait, params), as_scene(scene, incline_deg), _check_duration(duration),
                resolve_profile(profile), n_threads)


#: A batch is simulated in chunks of at most this many physics steps over all its trials (each chunk one
#: rollout or batch): a chunk keeps every step's state and sensors (about 0.7 kB of the micro body's, 0.9 kB of the
#: scene robot's), so it holds 0.9 GB at most (500 trials of 20 s would need 7 GB at once). Each trial is simulated
#: alone, so chunking changes no result.
MAX_STEPS_PER_ROLLOUT = 1_000_000


def _run(gait: str, params: np.ndarray, scene: Scene, duration: float, profile: Profile,
         n_threads: int | None) -> list[Trial]:
    """Trials of validated inputs: controls, simulations in chunks, metrics."""
    with timing.timed("simulation"):
        model = build_model(scene, profile.contact, profile.body)
        return trials_on(model, gait, params, scene, duration, profile, n_threads)


def trials_on(model: mujoco.MjModel, gait: str, params: np.ndarray, scene: Scene, duration: float, profile: Profile,
              n_threads: int | None = None, state0: np.ndarray | None = None) -> list[Trial]:
    """Trials of validated inputs on a given compiled ``model`` of the profile's body in ``scene`` (for studies
    of the physics, e.g. another timestep or start: :mod:`hexlib.bench.sim`); :func:`evaluate_batch` builds the
    model and starts from :func:`initial_state`.

    The motors' law runs every 5 ms and the CPG every ``profile.cpg_dt_s`` whatever the step. ``state0``: the
    start (full physics state, default :func:`initial_state`)."""
    robot = body(profile.body)
    steps = int(round(robot.settle_s / model.opt.timestep)) + int(round(duration / model.opt.timestep))
    chunk = max(1, MAX_STEPS_PER_ROLLOUT // steps)
    update = max(1, int(round(profile.cpg_dt_s / model.opt.timestep)))
    trials = []
    for k in range(0, len(params), chunk):
        controls, n_settle = trial_controls(gait, params[k:k + chunk], model, duration, profile)
        simulate = _closed_loop if robot.closed_loop else _rollout
        for rec in zip(*simulate(model, controls, n_threads, profile, state0)):
            trials.append(_measure(robot, scene, model, *rec, n_settle, update, profile.name))
    return trials


def joint_commands(gait: str, params: np.ndarray, n_samples: int, sample_dt_s: float, profile: Profile,
                   mapping: str | None = None) -> np.ndarray:
    """The CPG's motor targets of a walk, in stroke units (−1 … 1 is a motor's whole stroke).

    What the profile commands before any joint law: the CPG (update rate, hold, amplitudes), the leg
    mapping, and R_l / R_r as multipliers or amplitudes. Positive is lift (vertical) and forward
    (horizontal) of the foot relative to the chassis.

    Args:
        gait: a gait name.
        params: (n, d) validated parameter vectors.
        n_samples: samples of the walk.
        sample_dt_s: sample interval (s).
        profile: the simulator profile.
        mapping: override the profile's leg mapping ("none": the raw oscillator outputs, for plots).

    Returns:
        (n, T, 12) targets, vertical motors first.
    """
    prof = profile
    per_update = prof.cpg_dt_s / sample_dt_s
    m = int(round(per_update))
    if prof.hold and m > 1 and abs(per_update - m) < 1e-9:
        # Held commands change only at the updates: map them there, then repeat each to the samples.
        held = joint_commands(gait, params, -(-n_samples // m), prof.cpg_dt_s, prof, mapping)
        return np.repeat(held, m, axis=1)[:, :n_samples]
    omega, phase_vh, phases, amp_l, amp_r = leg_phases_and_amps(gait, params)
    multiplier = prof.amplitude == "multiplier"
    ones = np.ones_like(amp_l)
    encode = prof.mapping == "encode"
    trace = cpg.integrate(omega, phase_vh, phases, ones if multiplier else amp_l, ones if multiplier else amp_r,
                          n_samples=n_samples, sample_dt_s=sample_dt_s, update_dt_s=prof.cpg_dt_s,
                          transient_updates=prof.transient_updates, coupling=prof.coupling,
                          amplitude_from_rest=prof.amplitude_from_rest, hold=prof.hold,
                          offset=1.0 if encode else 0.0)
    out = trace.commands(mapping or prof.mapping)
    if multiplier:
        out *= cpg.amplitude_targets(amp_l, amp_r)[:, None, :]
    if encode:
        # The authors' command x + r·s spans [0, 2] (in units of their r = 0.04) from the scene's rest
        # pose, and is applied negated (walker.py: setPos(-dist * bias)): zero is the rest pose, at the
        # top-front of the stroke; the held maximum is the foot down and back, the stance.
        np.subtract(1.0, out, out=out)
    return out


def trial_controls(gait: str, params: np.ndarray, model: mujoco.MjModel, duration: float,
                   profile: Profile) -> tuple[np.ndarray, int]:
    """Motor targets of whole trials (settle + walk), as the simulation takes them.

    On the micro body these are the servos' controls; on the scene robot, the joint targets q* its motors'
    law drives to (:func:`control`): at rest while it settles, then the authors' ``-dist · bias``.

    Args:
        gait: a gait name.
        params: (n, d) validated parameter vectors.
        model: the compiled model (its physics step).
        duration: walking time (s).
        profile: the simulator profile.

    Returns:
        targets (n, T, 12) in joint units (m), and the number of settle steps at their start.
    """
    prof = profile
    dt = model.opt.timestep
    n_settle = int(round(body(prof.body).settle_s / dt))
    n_walk = int(round(duration / dt))
    walk = joint_commands(gait, params, n_walk, dt, prof)
    if prof.body == "scene":
        # The authors start from the saved scene at rest (every joint at 0) and send setPos(-dist * bias) from
        # their first CPG update: the robot stands at rest while it settles, then its motors' law takes the joints
        # from there (control()).
        target = np.zeros((params.shape[0], n_settle + n_walk, walk.shape[2]))
        target[:, n_settle:] = vrep_walker.STROKE_M * (walk - 1.0)
        return target, n_settle
    rest = rest_command(prof)
    target = np.empty((params.shape[0], n_settle + n_walk, len(_STROKES)))
    target[:, n_settle:] = walk
    if prof.joint_law is None:
        # The servos track whatever they are given: ramp smoothly from the rest pose to the first command.
        ramp = np.linspace(0.0, 1.0, n_settle, endpoint=False)
        ramp = ramp * ramp * (3.0 - 2.0 * ramp)  # smoothstep: no jerk at either end
        target[:, :n_settle] = rest + ramp[None, :, None] * (walk[:, :1] - rest)
    else:
        # As when the authors' simulation started: the first command is set and the joints move there
        # from the rest pose under the law. The MJCF's servos track the law's path ~2 ms behind
        # ((kv + damping) / kp), as V-REP's motor tracked its velocity target at Bullet's 5 ms step.
        law, first = prof.joint_law, walk[:, 0]
        hold = max(1, int(round(prof.cpg_dt_s / dt))) if prof.hold else 1
        target[:, :n_settle] = law.follow(np.repeat(walk[:, :1], n_settle, axis=1), dt,
                                          start=np.full(first.shape, rest), hold_steps=n_settle)
        settled = first - law.error_after(first - rest, n_settle * dt)
        target[:, n_settle:] = law.follow(walk, dt, start=settled, hold_steps=hold)
    target *= _STROKES
    return target, n_settle


def control(profile: Profile, target: np.ndarray, q: np.ndarray) -> np.ndarray:
    """The controls of the motors for joint targets ``target`` (…, 12) with the joints at ``q`` (…, 12), in m.

    On the micro body the controls are the targets (its servos track them). On the scene robot they are V-REP's
    law, the profile's :class:`~hexlib.profiles.JointLaw` acting on the actual error (V-REP's position loop at
    Bullet's 5 ms substep: v = clamp(P e / dt, ±v_max) = clamp(e / τ, ±1 m/s), SCENE.md §3), in m/s of the motors'
    drives (:mod:`hexlib.robot.vrep_walker`). Elementwise, so a batch gives each trial its own.
    """
    if profile.body != "scene":
        return target
    law = profile.joint_law
    return law.velocity((target - q) / vrep_walker.STROKE_M) * vrep_walker.STROKE_M


def rest_command(profile: Profile) -> float:
    """Where the joints sit at rest (stroke units): the mapping's zero command.

    The authors' command is zero at the scene's rest pose, the top-front end of the stroke (+1); the
    saturated mapping is centred on the neutral pose (0).
    """
    return 1.0 if profile.mapping == "encode" else 0.0


_STROKES = np.array([VERTICAL_STROKE_M] * 6 + [HORIZONTAL_STROKE_M] * 6)


def _check_duration(duration) -> float:
    lo, hi = DURATION_RANGE_S
    real = isinstance(duration, (int, float, np.integer, np.floating)) and not isinstance(duration, bool)
    d = float(duration) if real else np.nan
    if not (np.isfinite(d) and lo <= d <= hi):
        raise ValueError(f"duration must be in [{lo:g}, {hi:g}] s; got {duration!r}")
    return d


def initial_state(model: mujoco.MjModel, profile: Profile) -> np.ndarray:
    """(nstate,) the full physics state of the robot at rest on the ground in the profile's rest pose.

    The micro body's joints sit at :func:`rest_command` (the authors' robot starts crouched, its feet at the
    top-front end of their strokes; the physical robot in its neutral pose), and the chassis stands on its feet.
    The scene robot is as its scene saved it: every joint at 0, the feet on the floor, its loops closed
    (:func:`hexlib.robot.vrep_walker.initial_state`). Cached per model and rest pose.
    """
    key = (id(model), profile.body, rest_command(profile))
    if key not in _INITIAL:
        _INITIAL[key] = vrep_walker.initial_state(model) if profile.body == "scene" else _initial_state(model, key[2])
    return _INITIAL[key]


_INITIAL: dict[tuple[int, str, float], np.ndarray] = {}


def _initial_state(model: mujoco.MjModel, rest: float) -> np.ndarray:
    data = mujoco.MjData(model)
    for k in range(model.nu):
        data.qpos[model.jnt_qposadr[model.actuator_trnid[k, 0]]] = rest * _STROKES[k]
    # Lifting the feet by rest × the vertical stroke lowers the chassis as much along its up axis.
    up = np.empty(9)
    mujoco.mju_quat2Mat(up, data.qpos[3:7])
    data.qpos[:3] -= rest * VERTICAL_STROKE_M * up.reshape(3, 3)[:, 2]
    mujoco.mj_forward(model, data)
    state = np.empty(mujoco.mj_stateSize(model, _STATE))
    mujoco.mj_getState(model, data, state, _STATE)
    return state


_DATA: dict[tuple[int, int], list[mujoco.MjData]] = {}


def _rollout(model, controls, n_threads, profile: Profile, state0: np.ndarray | None = None):
    """The micro body's trials in one ``mujoco.rollout`` (open-loop controls): per trial (time (T,), root position
    (T, 3), motor joint positions (T, 12), sensors (T, nsensor))."""
    n = controls.shape[0]
    n_threads = max(1, min(n, n_threads or os.cpu_count() or 1))
    key = (id(model), n_threads)
    if key not in _DATA:
        _DATA[key] = [mujoco.MjData(model) for _ in range(n_threads)]
    state0 = np.tile(initial_state(model, profile) if state0 is None else state0, (n, 1))
    datas = _DATA[key] if n_threads > 1 else _DATA[key][0]
    states, sensors = rollout.rollout(model, datas, state0, controls, chunk_size=1 if n_threads > 1 else None)
    return states[:, :, 0], states[:, :, 1:4], states[:, :, 1 + motor_qpos(model, "micro")], sensors


def _closed_loop(model, targets, n_threads, profile: Profile, state0: np.ndarray | None = None):
    """The scene robot's trials in one ``mujoco.batch.Batch``, its motors' law evaluated from the state every
    5 ms (:func:`control`): per trial, as :func:`_rollout`. Bit-identical at any thread count and for a trial
    alone or in a batch (the batch's threads run across trials, each trial's arithmetic is its own)."""
    import mujoco.batch

    n, T, _ = targets.shape
    n_threads = max(1, min(n, n_threads or os.cpu_count() or 1))
    sims = mujoco.batch.Batch(model, n, n_threads)
    sims.state[:] = _integration_state(model, profile, state0)
    qpos, ctrl, now, sens = sims.bind("qpos"), sims.bind("ctrl"), sims.bind("time"), sims.bind("sensordata")
    adr = motor_qpos(model, "scene")
    every = law_every(model)
    time_ = np.empty((n, T))
    pos = np.empty((n, T, 3))
    q = np.empty((n, T, len(adr)))
    sensors = np.empty((n, T, model.nsensordata))
    for k in range(T):
        if k % every == 0:
            ctrl[:] = control(profile, targets[:, k], qpos[:, adr])
        sims.step()
        time_[:, k], pos[:, k], q[:, k], sensors[:, k] = now, qpos[:, :3], qpos[:, adr], sens
    return time_, pos, q, sensors


def law_every(model: mujoco.MjModel) -> int:
    """Physics steps between two evaluations of the scene robot's motor law (:func:`control`): its 5 ms over the
    step (1 at the scene's own 5 ms step)."""
    return max(1, int(round(LAW_DT_S / model.opt.timestep)))


def _integration_state(model: mujoco.MjModel, profile: Profile, state0: np.ndarray | None = None) -> np.ndarray:
    """The start (full physics state, default the rest state :func:`initial_state`) as the batch's rows hold it
    (mjSTATE_INTEGRATION)."""
    data = mujoco.MjData(model)
    mujoco.mj_setState(model, data, initial_state(model, profile) if state0 is None else state0, _STATE)
    out = np.empty(mujoco.mj_stateSize(model, mujoco.mjtState.mjSTATE_INTEGRATION))
    mujoco.mj_getState(model, data, out, mujoco.mjtState.mjSTATE_INTEGRATION)
    return out[None]


def _measure(robot: Body, scene: Scene, model, time: np.ndarray, position: np.ndarray, q: np.ndarray,
             sens: np.ndarray, n_settle: int, update: int, profile: str) -> Trial:
    """One trial's metrics from its samples after every physics step.

    Args:
        robot: the body.
        scene: the world (its ground frame).
        model: the compiled model (its step).
        time: (T,) simulation time; position: (T, 3) the root frame's origin (m); q: (T, 12) the motor joints'
            positions (m); sens: (T, nsensor) the sensors.
        n_settle: settle steps before the walk.
        update: physics steps per CPG update (the authors' energy samples there).
        profile: the profile's name.
    """
    dt = model.opt.timestep
    rot_g = scene.ground_rotation
    normal = rot_g[:, 2]
    height = libm.dot(position, normal)
    # MuJoCo resets time when unstable; every product below is written out (no BLAS: see hexlib.libm).
    start = n_settle - 1  # the sample at the end of settling: the pose where the walk starts
    checks = (
        ("nonfinite", np.isfinite(time[start:]) & np.isfinite(position[start:]).all(axis=1)
         & np.isfinite(sens[start:]).all(axis=1)),
        ("reset", np.diff(time[start - 1:]) > 0),
        ("fell", sens[start:, robot.sensor["belly"].start] == 0),
        ("flipped", libm.dot(sens[start:, robot.sensor["zaxis"]], normal) > 0.0),
        ("thrown", height[start:] < robot.thrown_height_m),
    )
    sound = np.logical_and.reduce([ok for _, ok in checks])
    bad = np.flatnonzero(~sound)
    diverged = bool(bad.size)
    divergence = next(name for name, ok in checks if not ok[bad[0]]) if diverged else ""
    end = max(start, start + bad[0] - 1) if diverged else len(time) - 1

    stride = max(1, int(round(1.0 / (TRAJECTORY_HZ * dt))))
    samples = np.arange(start, end + 1, stride)
    if samples[-1] != end:
        samples = np.append(samples, end)
    pos = libm.rotate_rows(position[samples], rot_g)  # world → ground frame (row vectors: p_g = R^T p)
    heading = libm.rotate_rows(sens[samples, robot.sensor["xaxis"]], rot_g)[:, :2]
    yaw = np.unwrap(libm.atan2(heading[:, 1], heading[:, 0]))
    c, s = math.cos(yaw[0]), math.sin(yaw[0])
    rel = pos[:, :2] - pos[0, :2]
    x, y = (c * rel[:, 0] + s * rel[:, 1]) / robot.scale, (-s * rel[:, 0] + c * rel[:, 1]) / robot.scale
    yaw = yaw - yaw[0]

    walk = slice(n_settle, end + 1)
    force = robot.motor_forces(sens[walk])
    energy = np.abs(force * robot.motor_velocities(sens[walk])).sum() * dt
    feet = sens[walk, robot.sensor["feet"]]
    depth = robot.foot_depth_m - libm.dot(feet.reshape(-1, 3), normal).min() if feet.size else 0.0
    duration = (len(time) - n_settle) * dt
    return Trial(
        speed_m_s=_finite(x[-1] / duration), drift_m=_finite(y[-1]), dx_m=_finite(x[-1]), dy_m=_finite(y[-1]),
        heading_change_rad=_finite(yaw[-1]), energy_j=_finite(energy), diverged=diverged, divergence=divergence,
        max_penetration_m=max(0.0, _finite(depth / robot.scale)), profile=profile, duration_s=duration,
        authors_energy_j=_finite(authors_energy(q[walk][::update], force[::update])), scale=robot.scale,
        t_s=(samples - start) * dt, x_m=x, y_m=y, yaw_rad=yaw,
    )


def authors_energy(q: np.ndarray, force: np.ndarray) -> float:
    """The motors' "energy" as the authors' code computes it, from samples at every CPG update.

    ``walker.py``: at every update, each motor adds to its distance how far its position fell since the last
    sample (``if self.prev_pos and curr_pos <= self.prev_pos``: a previous position of exactly 0 counts as none),
    and sums the forces that are positive with their count; its energy is the distance times the mean positive
    force; ``objective_functions.py`` divides the motors' sum by 5 (``calculate_energy() / 5``).

    Args:
        q: (S, 12) the motors' positions at the updates (m).
        force: (S, 12) the motors' forces there (N), positive along the joint's axis.
    """
    prev, cur = q[:-1], q[1:]
    distance = np.where((prev != 0.0) & (cur <= prev), prev - cur, 0.0).sum(axis=0)
    positive = force > 0
    count = positive.sum(axis=0)
    mean = np.where(count > 0, np.where(positive, force, 0.0).sum(axis=0) / np.maximum(count, 1), 0.0)
    return float((distance * mean).sum() / 5.0)


def _finite(v) -> float:
    v = float(v)
    return v if np.isfinite(v) else 0.0
