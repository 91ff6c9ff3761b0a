"""Experiment 7 (notebook 07): navigating a maze with a sequence of learned primitives.

The primitive model of notebook 06 (fitted on every evaluation of 05) predicts, for any θ, the
displacement and turn of one 1 s trial. A library of candidate primitives (Sobol θ with their
predictions) feeds the planner of :mod:`hexlib.planning`: it chains primitives in SE(2), rejects
sequences whose path passes within a clearance of a wall, and keeps the one with the smallest
expected error to the goal — scoring 10,000 candidate sequences at every step, as the paper's
10,000 sampled trajectories. The robot then walks the primitives one after another in MuJoCo.

* **Open loop** (the paper): the whole plan is executed blind.
* **Closed loop** (beyond the paper): after every primitive the robot's observed pose is the start of
  a new plan, and only its first primitive is walked.

Success: the executed path ends inside the goal region without touching a wall. Measured on the
paper-like layout of ``hexlib/robot/mazes/paper.json`` and on seeded generated mazes.
"""
from __future__ import annotations

import functools
import hashlib
import json
import time
from dataclasses import dataclass
from pathlib import Path

import matplotlib.pyplot as plt
import mujoco
import numpy as np

from hexlib import progress, render, timing
from hexlib.budget import Budget, resolve_budget
from hexlib.experiments import primitive_model
from hexlib.experiments.common import Claim, portable, resolve, results_dir, run_tasks, task_profile, write_summary
from hexlib.experiments.objectives import DURATION_S
from hexlib.gaits import PARAM_BOUNDS
from hexlib.planning import Library, chain, distance_field, plan
from hexlib.primitives import sobol_candidates
from hexlib.profiles import Profile, notebook_profile, resolve_profile
from hexlib.robot import constants as C
from hexlib.robot.scene import DEFAULT_MAZE, Scene, build_model, load_maze
from hexlib.sim import initial_state, trial_controls
from hexlib.storage import ResultFileError, json_default, load_json, save_json

NAME = "07_maze"
GAIT = "tripod"
CORRIDOR_M = 0.030
#: The chassis reaches 8.1 mm from its centre at its corners (13 × 9.6 mm), whatever its heading; plus 0.4 mm.
CLEARANCE_M = 0.0085
BLEND_S = 0.05
MAX_PRIMITIVES = 30
#: Library filter: primitives that move at least this far, with a predicted position std below the cap.
MIN_STEP_M = 0.001
MAX_STD_M = 0.0025


def generate_layout(seed: int) -> dict:
    """A corridor maze: 2–3 straight segments joined by random ±90° turns, start at the origin heading +x."""
    rng = np.random.default_rng(seed)
    n_seg = int(rng.integers(2, 4))
    lengths = [rng.uniform(0.030, 0.045)] + [rng.uniform(0.025, 0.040) for _ in range(n_seg - 1)]
    heading, centre = 0.0, [np.array([-0.010, 0.0])]
    for k, length in enumerate(lengths):
        if k:
            heading += rng.choice([-1.0, 1.0]) * np.pi / 2
        reach = length + (0.010 if k == 0 else 0.0)
        centre.append(centre[-1] + reach * np.array([np.cos(heading), np.sin(heading)]))
    centre = np.array(centre)
    goal = centre[-1] - 0.010 * np.array([np.cos(heading), np.sin(heading)])
    return {"description": f"generated corridor maze, seed {seed}", "wall_thickness_m": 0.0015, "wall_height_m": 0.008,
            "walls": _corridor_walls(centre, CORRIDOR_M).tolist(), "start_xy_m": [0.0, 0.0], "start_heading_rad": 0.0,
            "goal_xy_m": goal.tolist(), "goal_radius_m": 0.006}


def _corridor_walls(centre: np.ndarray, width: float) -> np.ndarray:
    """Wall segments of a corridor of ``width`` around the polyline ``centre`` (mitred corners, closed ends)."""
    d = np.diff(centre, axis=0)
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    n = np.column_stack([-d[:, 1], d[:, 0]])
    normals = np.vstack([n[:1], n[:-1] + n[1:], n[-1:]])
    normals[1:-1] /= np.einsum("ij,ij->i", normals[1:-1], n[:-1])[:, None]  # mitre: keep the width
    left, right = centre + 0.5 * width * normals, centre - 0.5 * width * normals
    walls = [np.concatenate([a, b]) for side in (left, right) for a, b in zip(side[:-1], side[1:])]
    walls += [np.concatenate([left[0], right[0]]), np.concatenate([left[-1], right[-1]])]
    return np.array(walls)


@dataclass(frozen=True)
class Walk:
    """A sequence of primitives walked in MuJoCo.

    Attributes:
        params: (L, 4) the θ walked, in order.
        poses: (L + 1, 3) observed [x, y, ψ] at the start and after each primitive (world frame).
        path: (T, 2) chassis positions every 10 ms.
        wall_contact: a robot geom touched a wall.
        frames: rendered frames, if asked for.
    """

    params: np.ndarray
    poses: np.ndarray
    path: np.ndarray
    wall_contact: bool
    frames: np.ndarray | None = None


def walk(scene: Scene, choose_next, max_primitives: int = MAX_PRIMITIVES, render_fps: int | None = None,
         size=(360, 480), profile: "Profile | str | None" = None) -> Walk:
    """Walk primitives one after another; ``choose_next(k, pose)`` returns the next θ or None to stop.

    Commands are continuous: the first primitive starts with the usual settle ramp, and each later
    one blends from the previous command over its first ``BLEND_S`` seconds.
    """
    with timing.timed("video" if render_fps else "simulation"):
        return _walk(scene, choose_next, max_primitives, render_fps, size, resolve_profile(profile))


def _walk(scene: Scene, choose_next, max_primitives: int, render_fps: int | None, size, prof: Profile) -> Walk:
    model = build_model(scene, prof.contact)
    data = mujoco.MjData(model)
    mujoco.mj_setState(model, data, initial_state(model, prof), mujoco.mjtState.mjSTATE_FULLPHYSICS)
    mujoco.mj_forward(model, data)
    walls = {g for g in range(model.ngeom) if model.geom(g).name.startswith("wall")}
    dt = model.opt.timestep
    n_blend = int(round(BLEND_S / dt))
    pose = _pose(data)
    poses, params, path, frames, contact, prev = [pose], [], [], [], False, None
    renderer = render.renderer(model, size) if render_fps else None
    cam = _top_camera(scene) if renderer else None
    every = int(round(1.0 / (render_fps * dt))) if render_fps else 0
    step = 0
    for k in range(max_primitives):
        theta = choose_next(k, pose)
        if theta is None:
            break
        controls, n_settle = trial_controls(GAIT, np.asarray(theta, float)[None], model, DURATION_S, prof)
        seq = controls[0] if prev is None else controls[0, n_settle:].copy()
        if prev is not None:
            w = np.linspace(0.0, 1.0, n_blend, endpoint=False)[:, None]
            seq[:n_blend] = (1 - w) * prev + w * seq[:n_blend]
        for u in seq:
            data.ctrl[:] = u
            mujoco.mj_step(model, data)
            contact |= any(data.contact[i].geom1 in walls or data.contact[i].geom2 in walls for i in range(data.ncon))
            if step % 10 == 0:
                path.append(data.qpos[:2].copy())
            if renderer and step % every == 0:
                renderer.update_scene(data, camera=cam)
                frames.append(renderer.render())
            step += 1
        prev = seq[-1]
        pose = _pose(data)
        poses.append(pose)
        params.append(np.asarray(theta, float))
    if renderer:
        if not frames:  # nothing walked: the robot where it stands
            renderer.update_scene(data, camera=cam)
            frames.append(renderer.render())
        renderer.close()
    return Walk(np.array(params).reshape(-1, 4), np.array(poses), np.array(path).reshape(-1, 2), bool(contact),
                np.stack(frames) if frames else None)


def _pose(data) -> np.ndarray:
    w, x, y, z = data.qpos[3:7]
    return np.array([data.qpos[0], data.qpos[1], np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))])


def _top_camera(scene: Scene) -> mujoco.MjvCamera:
    walls = load_maze(scene.maze)["walls"]
    lo, hi = walls.reshape(-1, 2).min(0), walls.reshape(-1, 2).max(0)
    cam = mujoco.MjvCamera()
    cam.type = mujoco.mjtCamera.mjCAMERA_FREE
    cam.lookat[:] = [*(0.5 * (lo + hi)), 0.0]
    cam.distance, cam.azimuth, cam.elevation = 1.9 * float(np.max(hi - lo)), 90.0, -90.0
    return cam


def library(model, n: int, seed: int) -> Library:
    """Candidate primitives: ``n`` Sobol θ with predicted outcomes, keeping those that move and are predictable."""
    theta = sobol_candidates(n, PARAM_BOUNDS, seed)
    mean, std = model.predict(theta, return_std=True)
    keep = (np.hypot(mean[:, 0], mean[:, 1]) >= MIN_STEP_M) & (np.hypot(std[:, 0], std[:, 1]) <= MAX_STD_M)
    return Library(theta[keep], mean[keep], std[keep])


def _maze_task(config: dict, seed: int, checkpoint=None, lib: Library | None = None) -> dict:
    layout = load_maze(resolve(config["layout"]))
    walls, goal, radius = layout["walls"], np.asarray(layout["goal_xy_m"]), float(layout["goal_radius_m"])
    scene = Scene("maze", maze=str(resolve(config["layout"])))
    prof = task_profile(config)
    field = distance_field(walls, goal, CLEARANCE_M)
    planner = functools.partial(plan, lib, goal=goal, goal_radius=radius, walls=walls, clearance=CLEARANCE_M,
                                n_candidates=config["candidates"], field=field)
    start = np.array([0.0, 0.0, 0.0])
    p = planner(start=start, seed=seed)
    open_loop = walk(scene, lambda k, pose: p.params[k] if k < len(p.params) else None, profile=prof)

    def closed(k, pose):
        if np.linalg.norm(pose[:2] - goal) <= radius:
            return None
        q = planner(start=pose, seed=seed + k + 1)
        return q.params[0] if len(q.params) else None

    closed_loop = walk(scene, closed, profile=prof)
    out = {"plan_params": p.params, "plan_poses": p.poses, "plan_expected_error_m": np.array(p.expected_error_m),
           "plan_reaches_goal": np.array(p.reaches_goal), "goal_xy_m": goal, "goal_radius_m": np.array(radius),
           "walls": walls}
    for name, w in (("open", open_loop), ("closed", closed_loop)):
        final = np.linalg.norm(w.poses[-1, :2] - goal)
        out.update({f"{name}_poses": w.poses, f"{name}_path": w.path, f"{name}_wall_contact": np.array(w.wall_contact),
                    f"{name}_final_distance_m": np.array(final),
                    f"{name}_success": np.array(bool(final <= radius and not w.wall_contact))})
    return out


@dataclass(frozen=True)
class MazeResult:
    """Experiment 7: per maze ("paper", "gen00", ...) the plan and both executions.

    Attributes:
        mazes: maze name → arrays (see ``_maze_task``), and "layout": the layout file.
        library_size: primitives in the planner's library.
        budget, seed, wall_time_s, profile: provenance.
    """

    mazes: dict
    library_size: int
    budget: str
    seed: int
    wall_time_s: float
    profile: str = "authors"

    def success_rate(self, mode: str, generated_only: bool = True) -> float:
        """Fraction of mazes solved by ``mode`` ("open" or "closed")."""
        names = [m for m in self.mazes if not generated_only or m != "paper"]
        return float(np.mean([bool(self.mazes[m][f"{mode}_success"]) for m in names]))

    def final_distances(self, mode: str) -> np.ndarray:
        """Final distance to the goal on the generated mazes (m)."""
        return np.array([float(self.mazes[m][f"{mode}_final_distance_m"]) for m in self.mazes if m != "paper"])


def generated_layouts(maze_dir: Path, n: int, seed: int) -> dict[str, Path]:
    """``gen00`` ... → the files of the ``n`` layouts generated for ``seed``, (re)written unless they hold them whole."""
    layouts = {}
    for k in range(n):
        path, layout = Path(maze_dir) / f"gen{k:02d}.json", generate_layout(seed * 1000 + k)
        try:
            current = load_json(path) == json.loads(json.dumps(layout, default=json_default))
        except ResultFileError:  # missing or corrupt
            current = False
        if not current:
            save_json(path, layout)
        layouts[f"gen{k:02d}"] = path
    return layouts


def maze_task_config(path: "str | Path", candidates: int) -> dict:
    """A maze task's config: its layout's path (relative to the repository) and digest, so an edited layout
    (``paper.json``, or a generated one) is a new task, and the planner's candidates per step."""
    return {"layout": portable(path), "layout_sha256": hashlib.sha256(Path(path).read_bytes()).hexdigest(),
            "candidates": candidates}


def run(budget: "str | Budget | None" = None, seed: int = 0, n_jobs: int | None = None, root=None,
        profile: "Profile | str | None" = None) -> MazeResult:
    """Run (or resume) experiment 7 — fitting the primitive model on notebook 05's data — and write its summary.

    The model is fitted once here; the mazes then run in parallel workers (``n_jobs``, default all
    cores), each walking its own layout with that library. Task configs name the layouts relative to
    the repository, so a clone anywhere reuses them.
    """
    b, prof = resolve_budget(budget), notebook_profile(profile)
    start = time.perf_counter()
    model = primitive_model.pooled_model(b, seed, root, profile=prof)
    lib = library(model, b.n_shooting, seed)
    layouts = {"paper": DEFAULT_MAZE, **generated_layouts(results_dir(NAME, b, root, prof) / "mazes", b.n_mazes, seed)}
    tasks = {name: maze_task_config(path, b.plan_candidates) for name, path in layouts.items()}
    out = run_tasks(NAME, tasks, functools.partial(_maze_task, lib=lib), b, seed, units=1, desc=NAME, n_jobs=n_jobs, root=root,
                    profile=prof)
    result = MazeResult({k: {**v, "layout": str(layouts[k])} for k, v in out.items()}, len(lib.params), b.name, seed,
                        time.perf_counter() - start, prof.name)
    write_summary(NAME, summary(result), b, seed, [out], root=root, profile=prof)
    return result


def claims(result: MazeResult) -> list[Claim]:
    """Claim 8: the paper-like maze walked open loop (the paper), with its margin, and the generated mazes' rates."""
    p = result.mazes["paper"]
    n = len(result.mazes) - 1
    radius = float(p["goal_radius_m"])

    def outcome(mode):
        d = float(p[f"{mode}_final_distance_m"])
        return (f"ends {1e3 * d:.1f} mm from the goal, {1e3 * abs(radius - d):.1f} mm {'inside' if d <= radius else 'outside'} "
                f"the {1e3 * radius:.0f} mm goal radius, wall contact: {bool(p[f'{mode}_wall_contact'])}")

    return [Claim.of(8, f"paper-like maze: the planned sequence of {len(p['plan_params'])} primitives, walked open loop "
                  f"(the paper), {outcome('open')}; closed loop (replanning after every primitive) {outcome('closed')}. "
                  f"Success on {n} generated mazes: open loop {100 * result.success_rate('open'):.0f}%, closed loop "
                  f"{100 * result.success_rate('closed'):.0f}% [holds if the paper-like maze is solved open loop: inside "
                  f"the goal radius without touching a wall]", bool(p["open_success"]))]


def summary(result: MazeResult) -> dict:
    """Success rates, distances and the claim."""
    per = {m: {"layout": Path(v["layout"]).name, "plan_primitives": int(len(v["plan_params"])),
               "plan_expected_error_m": float(v["plan_expected_error_m"]),
               **{f"{mode}_{k}": (bool(v[f"{mode}_{k}"]) if k != "final_distance_m" else float(v[f"{mode}_{k}"]))
                  for mode in ("open", "closed") for k in ("success", "wall_contact", "final_distance_m")}}
           for m, v in result.mazes.items()}
    return {"experiment": NAME, "budget": result.budget, "seed": result.seed, "library_size": result.library_size,
            "clearance_m": CLEARANCE_M, "success_rate_open": result.success_rate("open"),
            "success_rate_closed": result.success_rate("closed"),
            "median_final_distance_open_m": float(np.median(result.final_distances("open"))),
            "median_final_distance_closed_m": float(np.median(result.final_distances("closed"))),
            "mazes": per, "claims": [c.as_dict() for c in claims(result)]}


def success_table(result: MazeResult) -> str:
    """Success rate and final distance, open vs closed loop, over the generated mazes."""
    n = len(result.mazes) - 1
    lines = [f"{n} generated mazes (seeded), goal radius 6 mm", f"{'execution':12s} {'success':>8s} {'median final distance':>22s}"]
    for mode in ("open", "closed"):
        lines.append(f"{mode + ' loop':12s} {100 * result.success_rate(mode):7.0f}% "
                     f"{1e3 * np.median(result.final_distances(mode)):19.1f} mm")
    return "\n".join(lines)


def plot_maze(result: MazeResult, name: str = "paper", ax=None):
    """Fig. 8: walls, start, goal, the planned path and the executed paths."""
    m = result.mazes[name]
    if ax is None:
        _, ax = plt.subplots(figsize=(5.5, 5.5))
    for x0, y0, x1, y1 in 1e3 * m["walls"]:
        ax.plot([x0, x1], [y0, y1], color="saddlebrown", lw=3)
    ax.add_patch(plt.Circle(1e3 * m["goal_xy_m"], 1e3 * float(m["goal_radius_m"]), color="gold", alpha=0.5, label="goal"))
    ax.plot(*(1e3 * m["plan_poses"][:, :2].T), "o--", color="C0", ms=4, label="planned (model)")
    ax.plot(*(1e3 * m["open_path"].T), color="C3", lw=1.5, label="executed, open loop")
    ax.plot(*(1e3 * m["closed_path"].T), color="C2", lw=1.5, label="executed, closed loop")
    ax.plot(0, 0, "k>", ms=10, label="start")
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.legend(fontsize=8, loc="best")
    ax.set_title(f"maze {name}: plan and execution")
    return ax


def plot_generated(result: MazeResult, max_mazes: int = 8):
    """Small multiples: the first generated mazes with both executions."""
    names = [m for m in result.mazes if m != "paper"][:max_mazes]
    cols = min(4, len(names))
    rows = int(np.ceil(len(names) / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(3.2 * cols, 3.2 * rows), squeeze=False)
    for ax, name in zip(axes.flat, names):
        plot_maze(result, name, ax=ax)
        ax.legend().remove()
        ok = {mode: "✓" if bool(result.mazes[name][f"{mode}_success"]) else "✗" for mode in ("open", "closed")}
        ax.set_title(f"{name}: open {ok['open']}  closed {ok['closed']}", fontsize=9)
    for ax in list(axes.flat)[len(names):]:
        ax.axis("off")
    fig.tight_layout()
    return fig


def replay_frames(result: MazeResult, name: str = "paper", mode: str = "open", fps: int = 15,
                  max_primitives: int | None = None) -> np.ndarray:
    """Frames of the robot walking the primitives of one execution again (deterministic: the same walk).

    Args:
        result, name: the maze.
        mode: "open" (the plan walked blind).
        fps: frames per simulated second.
        max_primitives: walk only the plan's first primitives (None: all of them).
    """
    if mode != "open":
        raise ValueError(f"mode must be 'open' (closed loop re-plans as it walks); got {mode!r}")
    m = result.mazes[name]
    seq = m["plan_params"]
    n = len(seq) if max_primitives is None else min(len(seq), int(max_primitives))
    with progress.bar(total=n, desc=f"{NAME} video", unit="primitive", leave=False) as bar:
        w = walk(Scene("maze", maze=m["layout"]), lambda k, pose: _next_primitive(seq, k, n, bar), render_fps=fps,
                 profile=result.profile)
    return w.frames


def _next_primitive(seq: np.ndarray, k: int, n: int, bar) -> np.ndarray | None:
    """θ of primitive ``k`` of a replayed plan, or None after ``n``; counts the walked ones on ``bar``."""
    if k:
        bar.update()
    return seq[k] if k < n else None
