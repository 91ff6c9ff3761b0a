"""Walking primitives one after another in MuJoCo: a plan executed, open loop or re-planned as it goes.

:func:`walk` runs one continuous simulation: each primitive is one trial's commands, the first started from
rest with the usual settle, each later one blended from the previous command; a ``choose_next`` callback
picks the next θ from the pose reached (or stops). The walk records the poses, the path, and whether the
robot touched a wall; :func:`replay_frames` renders a plan walked again.
"""
from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from hexlib import progress, render, timing
from hexlib.profiles import Profile
from hexlib.robot.bodies import body, motor_qpos
from hexlib.robot.scene import Scene, build_model, load_maze
from hexlib.sim import control, initial_state, law_every, trial_controls

#: The gait every primitive walks (notebook 05's).
GAIT = "tripod"
#: Each later primitive's commands blend from the previous command over this long (s).
BLEND_S = 0.05
#: At most this many primitives per walk.
MAX_PRIMITIVES = 30


@dataclass(frozen=True)
class Walk:
    """A sequence of primitives walked in MuJoCo.

    Attributes:
        params: (L, 4) the θ walked, in order.
        poses: (L + 1, 3) observed [x, y, ψ] at the start and after each primitive (world frame, m at the
            real scale and rad).
        path: (T, 2) chassis positions every 10 ms (m, at the real scale).
        wall_contact: a robot geom touched a wall.
        frames: rendered frames, if asked for.
    """

    params: np.ndarray
    poses: np.ndarray
    path: np.ndarray
    wall_contact: bool
    frames: np.ndarray | None = None


def walk(scene: Scene, choose_next, profile: Profile, duration: float, max_primitives: int = MAX_PRIMITIVES,
         render_fps: int | None = None, size=(360, 480)) -> Walk:
    """Walk primitives one after another; ``choose_next(k, pose)`` returns the next θ or None to stop.

    Each primitive is one trial of ``duration`` s. Commands are continuous: the first primitive starts
    with the usual settle ramp, and each later one blends from the previous command over its first
    ``BLEND_S`` seconds.
    """
    with timing.timed("video" if render_fps else "simulation"):
        return _walk(scene, choose_next, max_primitives, render_fps, size, profile, duration)


def _walk(scene: Scene, choose_next, max_primitives: int, render_fps: int | None, size, prof: Profile,
          duration: float) -> Walk:
    robot = body(prof.body)
    model = build_model(scene, prof.contact, robot.name)
    # the micro body's servos take the targets every step (as mujoco.rollout applies them in a trial); the scene
    # robot's law runs every 5 ms
    adr, law = motor_qpos(model, robot.name), law_every(model) if robot.name == "scene" else 1
    data = mujoco.MjData(model)
    mujoco.mj_setState(model, data, initial_state(model, prof), mujoco.mjtState.mjSTATE_FULLPHYSICS)
    mujoco.mj_forward(model, data)
    is_wall = np.array([model.geom(g).name.startswith("wall") for g in range(model.ngeom)], dtype=bool)
    dt = model.opt.timestep
    n_blend = int(round(BLEND_S / dt))
    pose = robot.pose(data.qpos)
    poses, params, path, frames, contact, prev = [pose], [], [], [], False, None
    renderer = render.renderer(model, size) if render_fps else None
    cam = _top_camera(scene, robot.scale) if renderer else None
    every = int(round(1.0 / (render_fps * dt))) if render_fps else 0
    path_every = max(1, int(round(0.01 / dt)))  # every 10 ms
    step = 0
    for k in range(max_primitives):
        theta = choose_next(k, pose)
        if theta is None:
            break
        controls, n_settle = trial_controls(GAIT, np.asarray(theta, float)[None], model, duration, prof)
        seq = controls[0] if prev is None else controls[0, n_settle:].copy()
        if prev is not None:
            w = np.linspace(0.0, 1.0, n_blend, endpoint=False)[:, None]
            seq[:n_blend] = (1 - w) * prev + w * seq[:n_blend]
        for u in seq:
            if step % law == 0:
                data.ctrl[:] = control(prof, u, data.qpos[adr])
            mujoco.mj_step(model, data)
            # data.contact.geom: (ncon, 2) geom ids, -1 for a flex (none in this model, and none is a wall)
            contact = contact or bool(is_wall[data.contact.geom[data.contact.geom >= 0]].any())
            if step % path_every == 0:
                path.append(data.qpos[:2] / robot.scale)
            if renderer and step % every == 0:
                renderer.update_scene(data, camera=cam)
                frames.append(renderer.render())
            step += 1
        prev = seq[-1]
        pose = robot.pose(data.qpos)
        poses.append(pose)
        params.append(np.asarray(theta, float))
    if renderer:
        if not frames:  # nothing walked: the robot where it stands
            renderer.update_scene(data, camera=cam)
            frames.append(renderer.render())
        renderer.close()
    return Walk(np.array(params).reshape(-1, 4), np.array(poses), np.array(path).reshape(-1, 2), bool(contact),
                np.stack(frames) if frames else None)


def _top_camera(scene: Scene, scale: float) -> mujoco.MjvCamera:
    walls = scale * np.asarray(load_maze(scene.maze)["walls"], dtype=float)
    lo, hi = walls.reshape(-1, 2).min(0), walls.reshape(-1, 2).max(0)
    cam = mujoco.MjvCamera()
    cam.type = mujoco.mjtCamera.mjCAMERA_FREE
    cam.lookat[:] = [*(0.5 * (lo + hi)), 0.0]
    cam.distance, cam.azimuth, cam.elevation = 1.9 * float(np.max(hi - lo)), 90.0, -90.0
    return cam


def replay(scene: Scene, params: np.ndarray, profile: Profile, duration: float, fps: int = 15,
           max_primitives: int | None = None, desc: str = "video") -> np.ndarray:
    """Frames of the robot walking the primitives ``params`` (L x 4) again, open loop (deterministic: the same
    walk), one frame every 1/fps s of simulated time; only the first ``max_primitives`` when given."""
    n = len(params) if max_primitives is None else min(len(params), int(max_primitives))
    with progress.bar(total=n, desc=desc, unit="primitive", leave=False) as bar:
        w = walk(scene, lambda k, pose: _next_primitive(params, k, n, bar), profile, duration, render_fps=fps,
                 max_primitives=max(1, n))
    return w.frames


def _next_primitive(seq: np.ndarray, k: int, n: int, bar) -> np.ndarray | None:
    """θ of primitive ``k`` of a replayed plan, or None after ``n``; counts the walked ones on ``bar``."""
    if k:
        bar.update()
    return seq[k] if k < n else None
