"""Trials: gait parameters → CPG → motor targets → MuJoCo → a frozen :class:`Trial`.

A trial runs in three stages, all in one ``mujoco.rollout`` call per batch:

1. the CPG runs its start-up transient (no physics; see :mod:`hexlib.cpg`);
2. *settle*: the robot stands at rest at the origin while its motor targets ramp smoothly from the
   neutral pose to the CPG's first command (``SETTLE_S``), so the walk starts without a jolt;
3. *walk*: ``duration`` seconds of CPG commands; this is what the metrics measure.

Metrics are in the *start frame*: the robot's pose at the start of the walk, in the ground plane
(on an incline x runs uphill along the slope). A simulation that diverges (NaN, MuJoCo's
instability reset, the robot flipped or thrown off) is data: ``diverged=True`` with finite metrics
measured up to the last sound sample, never an exception.
"""
from __future__ import annotations

import os
from dataclasses import dataclass, field

import mujoco
import numpy as np
from mujoco import rollout

from hexlib import cpg
from hexlib.gaits import as_float_array, check_gait, check_params, default_params, leg_phases_and_amps
from hexlib.robot import constants as C
from hexlib.robot.scene import Scene, as_scene, build_model

SETTLE_S = 0.1
DURATION_RANGE_S = (0.05, 30.0)
TRAJECTORY_HZ = 100.0
#: Motor strokes (m) that a command of ±1 reaches: the joints' ranges in the MJCF.
VERTICAL_STROKE_M = 0.0004
HORIZONTAL_STROKE_M = 0.0005
#: Beyond this chassis height (m) above the ground the robot has been thrown off.
FLY_HEIGHT_M = 3 * C.STANDING_HEIGHT_M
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
            instability reset), "flipped" (upside down) or "thrown" (chassis far above the ground).
        max_penetration_m: deepest foot penetration into the ground during the walk (m).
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
             incline_deg: float | None = None) -> Trial:
    """Run one trial.

    Args:
        gait: "tripod", "ripple", "wave", "four-two" or "free".
        params: (d,) parameter vector (see :mod:`hexlib.gaits`); None for the gait's defaults.
        scene: "flat", "incline", "maze" or a :class:`~hexlib.robot.scene.Scene`.
        duration: measured walking time (s).
        incline_deg: slope for ``scene="incline"`` (deg, 0–30).

    Returns:
        The trial's :class:`Trial`; identical, bit for bit, to its entry in ``evaluate_batch``.
    """
    p = default_params(check_gait(gait)) if params is None else as_float_array(params, "params")
    if p.ndim != 1:
        raise ValueError(f"params must be one parameter vector (1-D); got shape {p.shape}")
    return _run(gait, check_params(gait, p), as_scene(scene, incline_deg), _check_duration(duration), 1)[0]


def evaluate_batch(gait: str, params, scene: "Scene | str" = "flat", duration: float = 1.0,
                   incline_deg: float | None = None, n_threads: int | None = None) -> list[Trial]:
    """Run many trials at once with ``mujoco.rollout`` on several threads.

    Args:
        gait: as :func:`evaluate`.
        params: (n, d) parameter vectors.
        scene, duration, incline_deg: as :func:`evaluate`.
        n_threads: worker threads (default: all cores).

    Returns:
        n trials, each identical to :func:`evaluate` of the same vector.
    """
    check_gait(gait)
    return _run(gait, check_params(gait, params), as_scene(scene, incline_deg), _check_duration(duration), n_threads)


def _run(gait: str, params: np.ndarray, scene: Scene, duration: float, n_threads: int | None) -> list[Trial]:
    """Trials of validated inputs: controls, one rollout, metrics."""
    model = build_model(scene)
    controls, n_settle = trial_controls(gait, params, model.opt.timestep, duration)
    states, sensors = _rollout(model, controls, n_threads)
    return [_measure(scene, model, s, y, n_settle) for s, y in zip(states, sensors)]


def trial_controls(gait: str, params: np.ndarray, timestep_s: float, duration: float) -> tuple[np.ndarray, int]:
    """Motor targets of whole trials (settle + walk).

    Args:
        gait: a gait name.
        params: (n, d) validated parameter vectors.
        timestep_s: physics step (s).
        duration: walking time (s).

    Returns:
        controls (n, T, 12) in joint units (m), and the number of settle steps at their start.
    """
    n_settle = int(round(SETTLE_S / timestep_s))
    n_walk = int(round(duration / timestep_s))
    trace = cpg.integrate(*leg_phases_and_amps(gait, params), n_samples=n_walk, sample_dt_s=timestep_s)
    controls = np.empty((params.shape[0], n_settle + n_walk, len(_STROKES)))
    np.multiply(trace.motor_commands, _STROKES, out=controls[:, n_settle:])
    ramp = np.linspace(0.0, 1.0, n_settle, endpoint=False)
    ramp = ramp * ramp * (3.0 - 2.0 * ramp)  # smoothstep: no jerk at either end
    np.multiply(ramp[None, :, None], controls[:, n_settle:n_settle + 1, :], out=controls[:, :n_settle])
    return controls, n_settle


_STROKES = np.array([VERTICAL_STROKE_M] * 6 + [HORIZONTAL_STROKE_M] * 6)


def _check_duration(duration) -> float:
    lo, hi = DURATION_RANGE_S
    real = isinstance(duration, (int, float, np.integer, np.floating)) and not isinstance(duration, bool)
    d = float(duration) if real else np.nan
    if not (np.isfinite(d) and lo <= d <= hi):
        raise ValueError(f"duration must be in [{lo:g}, {hi:g}] s; got {duration!r}")
    return d


def initial_state(model: mujoco.MjModel) -> np.ndarray:
    """(nstate,) the full physics state of the robot at rest at the start pose (cached per model)."""
    key = id(model)
    if key not in _INITIAL:
        _INITIAL[key] = _initial_state(model)
    return _INITIAL[key]


_INITIAL: dict[int, np.ndarray] = {}


def _initial_state(model: mujoco.MjModel) -> np.ndarray:
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    state = np.empty(mujoco.mj_stateSize(model, _STATE))
    mujoco.mj_getState(model, data, state, _STATE)
    return state


_DATA: dict[tuple[int, int], list[mujoco.MjData]] = {}


def _rollout(model, controls, n_threads):
    n = controls.shape[0]
    n_threads = max(1, min(n, n_threads or os.cpu_count() or 1))
    key = (id(model), n_threads)
    if key not in _DATA:
        _DATA[key] = [mujoco.MjData(model) for _ in range(n_threads)]
    state0 = np.tile(initial_state(model), (n, 1))
    datas = _DATA[key] if n_threads > 1 else _DATA[key][0]
    return rollout.rollout(model, datas, state0, controls, chunk_size=1 if n_threads > 1 else None)




def _measure(scene: Scene, model, state: np.ndarray, sens: np.ndarray, n_settle: int) -> Trial:
    dt = model.opt.timestep
    rot_g = scene.ground_rotation
    normal = rot_g[:, 2]
    time = state[:, 0]
    height = state[:, 1:4] @ normal
    # A NaN or inf anywhere propagates through the row sums; MuJoCo resets time when unstable.
    start = n_settle - 1  # the sample at the end of settling: the pose where the walk starts
    checks = (
        ("nonfinite", np.isfinite(state[start:] @ np.ones(state.shape[1]) + sens[start:] @ np.ones(sens.shape[1]))),
        ("reset", np.diff(time[start - 1:]) > 0),
        ("flipped", sens[start:, C.SENSOR_ZAXIS] @ normal > 0.0),
        ("thrown", height[start:] < FLY_HEIGHT_M),
    )
    sound = checks[0][1] & checks[1][1] & checks[2][1] & checks[3][1]
    bad = np.flatnonzero(~sound)
    diverged = bool(bad.size)
    divergence = next(name for name, ok in checks if not ok[bad[0]]) if diverged else ""
    end = max(start, start + bad[0] - 1) if diverged else len(time) - 1

    stride = max(1, int(round(1.0 / (TRAJECTORY_HZ * dt))))
    samples = np.arange(start, end + 1, stride)
    if samples[-1] != end:
        samples = np.append(samples, end)
    pos = state[samples, 1:4] @ rot_g  # world → ground frame (row vectors: p_g = R^T p)
    heading = sens[samples, C.SENSOR_XAXIS] @ rot_g[:, :2]
    yaw = np.unwrap(np.arctan2(heading[:, 1], heading[:, 0]))
    c, s = np.cos(yaw[0]), np.sin(yaw[0])
    rel = pos[:, :2] - pos[0, :2]
    x, y = c * rel[:, 0] + s * rel[:, 1], -s * rel[:, 0] + c * rel[:, 1]
    yaw = yaw - yaw[0]

    walk = slice(n_settle, end + 1)
    energy = np.abs(sens[walk, C.SENSOR_FORCE] * sens[walk, C.SENSOR_VELOCITY]).sum() * dt
    feet = sens[walk, C.SENSOR_FEET]
    depth = C.FOOT_RADIUS_M - (feet.reshape(-1, 3) @ normal).min() if feet.size else 0.0
    duration = (len(time) - n_settle) * dt
    return Trial(
        speed_m_s=_finite(x[-1] / duration), drift_m=_finite(y[-1]), dx_m=_finite(x[-1]), dy_m=_finite(y[-1]),
        heading_change_rad=_finite(yaw[-1]), energy_j=_finite(energy), diverged=diverged, divergence=divergence,
        max_penetration_m=max(0.0, _finite(depth)),
        t_s=(samples - start) * dt, x_m=x, y_m=y, yaw_rad=yaw,
    )


def _finite(v) -> float:
    v = float(v)
    return v if np.isfinite(v) else 0.0
