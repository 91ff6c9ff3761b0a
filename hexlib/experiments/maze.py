"""Experiment 7 (notebook 07): navigating a maze with a sequence of learned primitives.

A primitive model of notebook 06 predicts, for any θ, the displacement and turn of one of notebook 05's
trials (5 s under ``authors``, 1 s under ``robot``). A library of candidate primitives (Sobol θ with
their predictions) feeds the planner of :mod:`hexlib.planning`: it chains primitives in SE(2), rejects
sequences whose path passes within a clearance of a wall, and keeps the one with the smallest
expected error to the goal — scoring 10,000 candidate sequences at every step, as the paper's
10,000 sampled trajectories, for as many steps as the maze and the library's step length ask
(:func:`hexlib.planning.horizon`). The robot then walks the primitives one after another in MuJoCo.

* **Open loop** (the paper): the whole plan is executed blind.
* **Closed loop** (beyond the paper): after every primitive the robot's observed pose is the start of
  a new plan, and only its first primitive is walked. Each walk records why it stopped.

Success: the executed path ends inside the goal region without touching a wall. Claim 8 rests on
independent realisations of the whole pipeline on the paper-like layout
(``hexlib/robot/mazes/paper.json``): one primitive model per repetition of notebook 05, fitted on that
repetition's 250 trials alone — the paper's "locomotion primitives within 250 trials" — and its own
library, plan and walk; the verdict is their success rate with its exact binomial interval. Beside it,
the model fitted on all of 05's data walks the paper-like maze (the figure and the video) and seeded
generated mazes.
"""
from __future__ import annotations

import dataclasses
import functools
import hashlib
import math
import re
import time
from dataclasses import dataclass, field
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from hexlib import walking
from hexlib.experiments import curving_cbo, primitive_model
from hexlib.experiments.claims import Claim, binomial_criterion, binomial_interval, count
from hexlib.experiments.context import Provenance, RunContext
from hexlib.experiments.paths import portable, resolve
from hexlib.experiments.primitive_model import digest
from hexlib.experiments.registry import REGISTRY
from hexlib.gaits import PARAM_BOUNDS
from hexlib.mazes import generated_layouts
from hexlib.planning import Library, distance_field, horizon, plan
from hexlib.primitives import LocomotionPrimitives, sobol_candidates
from hexlib.profiles import Profile
from hexlib.robot.bodies import body
from hexlib.robot.scene import DEFAULT_MAZE, Scene, load_maze

EXPERIMENT = REGISTRY.of_module(__name__)
NAME = EXPERIMENT.name
#: The planner keeps a path this far beyond the chassis's reach from its centre (its half-diagonal, whatever its
#: heading), and rounds the clearance up to half a millimetre: 8.1 + 0.4 → 8.5 mm for the micro robot (13 × 9.6 mm),
#: 9.6 + 0.4 → 10 mm for the scene robot at the real scale (18 × 6.65 mm).
CLEARANCE_MARGIN_M = 0.0004


def clearance(profile: Profile) -> float:
    """How far from every wall the planner keeps the robot's path (m, at the real scale): see
    :data:`CLEARANCE_MARGIN_M`."""
    return math.ceil((body(profile.body).half_diagonal_m + CLEARANCE_MARGIN_M) / 0.0005 - 1e-9) * 0.0005
#: Claim 8 holds when the pipeline solves the paper-like maze open loop in more than half its
#: realisations: the success rate's interval lies wholly at or above this share.
NAVIGATES_RATE = 0.5
#: Library filter: primitives that move at least this far, with a predicted position std below the cap.
MIN_STEP_M = 0.001
MAX_STD_M = 0.0025


def library(model, n: int, seed: int) -> Library:
    """Candidate primitives: ``n`` Sobol θ with predicted outcomes, keeping those that move and are predictable."""
    theta = sobol_candidates(n, PARAM_BOUNDS, seed)
    mean, std = model.predict(theta, return_std=True)
    keep = (np.hypot(mean[:, 0], mean[:, 1]) >= MIN_STEP_M) & (np.hypot(std[:, 0], std[:, 1]) <= MAX_STD_M)
    return Library(theta[keep], mean[keep], std[keep])


@dataclass(frozen=True)
class LibrarySource:
    """What a maze task's library is built from: a primitive model fitted to trials ``X`` → ``Y`` with
    ``max_fit_points``, queried at ``n_shooting`` Sobol θ of seed ``seed``.

    Its :meth:`key` digests those inputs, never the fitted model's outputs, whose last bits depend on the CPU's
    BLAS and SIMD kernels: the same trials give the same key, and so reuse the same results, on every CPU.
    ``built`` is the library already built from exactly these inputs (the pooled one, built once for every
    maze); it does not enter the key.
    """

    X: np.ndarray
    Y: np.ndarray
    max_fit_points: int = 600
    n_shooting: int = 10_000
    seed: int = 0
    built: Library | None = field(default=None, compare=False, repr=False)

    def build(self) -> Library:
        """The library (fitting the model first, unless it was built already)."""
        if self.built is not None:
            return self.built
        model = LocomotionPrimitives(max_fit_points=self.max_fit_points, seed=self.seed,
                                     periodic=curving_cbo.PERIODIC).fit(self.X, self.Y)
        return library(model, self.n_shooting, self.seed)

    def prebuilt(self) -> "LibrarySource":
        """This source with its library built (in this process), for tasks that share it."""
        return dataclasses.replace(self, built=self.build())

    def key(self) -> str:
        """A digest of what the library is built from (the task config carries it)."""
        return digest(self.X, self.Y, np.array([self.max_fit_points, self.n_shooting, self.seed]))


def _maze_task(config: dict, seed: int, checkpoint, profile: Profile, sources: dict, home: Path) -> dict:
    lib = sources[config["library"]].build()
    where = resolve(config["layout"], home)
    layout = load_maze(where)
    walls, goal, radius = layout["walls"], np.asarray(layout["goal_xy_m"]), float(layout["goal_radius_m"])
    scene = Scene("maze", maze=str(where))
    T, keep = config["trial_s"], config["clearance_m"]
    field = distance_field(walls, goal, keep)
    planner = functools.partial(plan, lib, goal=goal, goal_radius=radius, walls=walls, clearance=keep,
                                n_candidates=config["candidates"], field=field)
    start = np.array([0.0, 0.0, 0.0])
    p = planner(start=start, seed=seed)
    limit = horizon(lib, field, start)
    open_loop = walking.walk(scene, lambda k, pose: p.params[k] if k < len(p.params) else None, profile, T,
                             max_primitives=max(1, len(p.params)))
    stop = {}

    def closed(k, pose):
        if np.linalg.norm(pose[:2] - goal) <= radius:
            stop["why"] = "inside the goal region"
            return None
        q = planner(start=pose, seed=seed + k + 1)
        if not len(q.params):
            stop["why"] = f"after {k} primitives the planner returned none: {q.why}"
            return None
        return q.params[0]

    closed_loop = walking.walk(scene, closed, profile, T, max_primitives=limit)
    closed_why = stop.get("why", f"{limit} primitives walked, the planner's horizon")
    out = {"plan_params": p.params, "plan_poses": p.poses, "plan_expected_error_m": np.array(p.expected_error_m),
           "plan_reaches_goal": np.array(p.reaches_goal), "plan_horizon": np.array(p.horizon),
           "plan_end_distance_m": np.array(np.linalg.norm(p.poses[-1, :2] - goal)),
           "plan_why": np.array(p.why or "the plan reaches the goal region"),
           "closed_why": np.array(closed_why), "goal_xy_m": goal, "goal_radius_m": np.array(radius), "walls": walls,
           "library_size": np.array(len(lib.params))}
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
        mazes: maze name → arrays (see ``_maze_task``), and "layout": the layout file. "paper" is the
            paper-like layout with the pooled model, "paper_rep00" ... its independent realisations (one
            per repetition of 05), "gen00" ... the generated layouts with the pooled model.
        library_size: primitives in the pooled model's library.
        clearance_m: how far from the walls the planner kept the paths (:func:`clearance`).
        profile: the simulator profile it walked under.
        provenance: what ran it (budget, profile, seed, the primitives' length — notebook 05's trials —,
            wall time).
    """

    mazes: dict
    library_size: int
    clearance_m: float
    profile: Profile
    provenance: Provenance

    def names(self, kind: str) -> list[str]:
        """The mazes of a kind: "generated" (gen00 ...) or "realisations" (paper_rep00 ...)."""
        prefix = {"generated": "gen", "realisations": "paper_rep"}[kind]
        return [m for m in self.mazes if m.startswith(prefix)]

    def successes(self, mode: str, kind: str = "generated") -> tuple[int, int]:
        """(solved, all) mazes of ``kind`` by ``mode`` ("open" or "closed")."""
        names = self.names(kind)
        return sum(bool(self.mazes[m][f"{mode}_success"]) for m in names), len(names)

    def success_rate(self, mode: str, kind: str = "generated") -> float:
        """Fraction of the mazes of ``kind`` solved by ``mode`` ("open" or "closed")."""
        k, n = self.successes(mode, kind)
        return k / n if n else float("nan")

    def final_distances(self, mode: str, kind: str = "generated") -> np.ndarray:
        """Final distance to the goal on the mazes of ``kind`` (m)."""
        return np.array([float(self.mazes[m][f"{mode}_final_distance_m"]) for m in self.names(kind)])


def maze_task_config(path: "str | Path", candidates: int, home: Path) -> dict:
    """A maze task's config: its layout's path (relative to the home) and digest, so an edited layout
    (``paper.json``, or a generated one) is a new task, and the planner's candidates per step."""
    return {"layout": portable(path, home), "layout_sha256": hashlib.sha256(Path(path).read_bytes()).hexdigest(),
            "candidates": candidates}


def run(ctx: RunContext) -> MazeResult:
    """Run (or resume) experiment 7 on notebook 05's data and write its summary.

    The pooled model is fitted here; each realisation's model is fitted in its own task. The mazes run in
    parallel workers. Task configs name the layouts relative to the home and carry a digest of what their
    library is built from, so a clone anywhere reuses them and other data never do.
    """
    start = time.perf_counter()
    b, seed = ctx.budget, ctx.seed
    curving = curving_cbo.run(ctx.of(curving_cbo.EXPERIMENT), record=False)
    X, _, _, Y = primitive_model._clean(curving.samples())
    sources = {"pooled": LibrarySource(X=X, Y=Y, max_fit_points=b.model_fit_points, n_shooting=b.n_shooting,
                                       seed=seed).prebuilt()}
    for r in range(curving.data["X"].shape[0]):
        Xr, _, _, Yr = primitive_model._clean({k: v[r] for k, v in curving.data.items()})
        sources[f"rep{r:02d}"] = LibrarySource(X=Xr, Y=Yr, max_fit_points=b.model_fit_points, n_shooting=b.n_shooting,
                                               seed=seed + 1 + r)
    generated = generated_layouts(ctx.results_dir / "mazes", b.n_mazes, seed)
    runs = {"paper": (DEFAULT_MAZE, "pooled"),
            **{f"paper_rep{r:02d}": (DEFAULT_MAZE, f"rep{r:02d}") for r in range(curving.data["X"].shape[0])},
            **{name: (path, "pooled") for name, path in generated.items()}}
    tasks = {name: {**maze_task_config(path, b.plan_candidates, ctx.home), "library": lib,
                    "library_digest": sources[lib].key(), "trial_s": curving.provenance.trial_s,
                    "clearance_m": clearance(ctx.profile)}
             for name, (path, lib) in runs.items()}
    out = ctx.run_tasks(tasks, functools.partial(_maze_task, sources=sources, home=ctx.home))
    result = MazeResult({k: {**v, "layout": str(runs[k][0])} for k, v in out.items()},
                        len(sources["pooled"].built.params), clearance(ctx.profile), ctx.profile, ctx.provenance(start))
    ctx.write_summary(summary(result), [out])
    return result


def _rate(result: MazeResult, mode: str, kind: str) -> str:
    k, n = result.successes(mode, kind)
    if not n:
        return "none"
    low, high = binomial_interval(k, n)
    return f"{k}/{n} = {100 * k / n:.0f}% [{100 * low:.0f}%, {100 * high:.0f}%]"


def claims(result: MazeResult) -> list[Claim]:
    """Claim 8: the paper-like maze solved open loop, as the success rate of independent realisations with its
    exact binomial interval; the pooled model's walk and the generated mazes beside it."""
    reps = result.names("realisations")
    k, n = result.successes("open", "realisations")
    test = binomial_criterion("share of realisations that solve the paper-like maze open loop", k, n, (NAVIGATES_RATE, 1.0))
    planned = np.array([float(result.mazes[m]["plan_end_distance_m"]) for m in reps])
    walked = result.final_distances("open", "realisations")
    reached = sum(bool(result.mazes[m]["plan_reaches_goal"]) for m in reps)
    p = result.mazes.get("paper")
    radius = float(p["goal_radius_m"]) if p is not None else float("nan")
    pooled = "" if p is None else (
        f"; the model of all 05's data plans {len(p['plan_params'])} primitives ending {1e3 * float(p['plan_end_distance_m']):.1f} "
        f"mm from the goal and walks to {1e3 * float(p['open_final_distance_m']):.1f} mm open loop "
        f"({'solved' if bool(p['open_success']) else 'not solved'}), {1e3 * float(p['closed_final_distance_m']):.1f} mm "
        f"closed loop")
    median = (lambda a: f"{1e3 * np.median(a):.1f} mm") if n else (lambda a: "–")
    return [Claim.of(8, f"paper-like maze, {count(n, 'independent realisation')} (one primitive library per repetition of "
                        f"05, {result.provenance.trial_s:g} s primitives): open loop {_rate(result, 'open', 'realisations')} solved, "
                        f"closed loop {_rate(result, 'closed', 'realisations')}; {reached} of {n} plans reach the "
                        f"{1e3 * radius:.0f} mm goal radius as planned, the plans end a median {median(planned)} from the "
                        f"goal and the open-loop walks {median(walked)}{pooled}. Generated mazes: open loop "
                        f"{_rate(result, 'open', 'generated')}, closed loop {_rate(result, 'closed', 'generated')} [holds "
                        f"if the open-loop success rate's interval lies at or above {100 * NAVIGATES_RATE:.0f}%]", [test])]


def summary(result: MazeResult) -> dict:
    """Success rates, planned against walked distances, why each walk stopped, and the claim."""
    per = {m: {"layout": Path(v["layout"]).name, "library_size": int(v["library_size"]),
               "plan_primitives": int(len(v["plan_params"])), "plan_horizon": int(v["plan_horizon"]),
               "plan_expected_error_m": float(v["plan_expected_error_m"]),
               "plan_end_distance_m": float(v["plan_end_distance_m"]), "plan_why": str(v["plan_why"]),
               "closed_why": str(v["closed_why"]), "closed_primitives": int(len(v["closed_poses"]) - 1),
               **{f"{mode}_{k}": (bool(v[f"{mode}_{k}"]) if k != "final_distance_m" else float(v[f"{mode}_{k}"]))
                  for mode in ("open", "closed") for k in ("success", "wall_contact", "final_distance_m")}}
           for m, v in result.mazes.items()}
    rates = {f"{kind}_{mode}": dict(zip(("successes", "mazes"), result.successes(mode, kind)),
                                   interval=list(binomial_interval(*result.successes(mode, kind))))
             for kind in ("realisations", "generated") for mode in ("open", "closed")}
    return {**result.provenance.summary(), "library_size": result.library_size, "clearance_m": result.clearance_m, "success": rates,
            "success_rate_open": result.success_rate("open"), "success_rate_closed": result.success_rate("closed"),
            "median_final_distance_open_m": float(np.median(result.final_distances("open"))),
            "median_final_distance_closed_m": float(np.median(result.final_distances("closed"))),
            "mazes": per, "claims": [c.as_dict() for c in claims(result)]}


def success_table(result: MazeResult) -> str:
    """Success rate (with its 90% exact interval) and median final distance, open vs closed loop: the paper-like
    maze's realisations and the generated mazes."""
    lines = [f"{'mazes':38s} {'execution':12s} {'solved [90% interval]':>26s} {'median final distance':>22s}"]
    for kind, label in (("realisations", "paper-like, one library per 05 repetition"), ("generated", "generated (pooled model)")):
        for mode in ("open", "closed"):
            d = result.final_distances(mode, kind)
            lines.append(f"{label:38s} {mode + ' loop':12s} {_rate(result, mode, kind):>26s} "
                         f"{(1e3 * np.median(d)) if len(d) else float('nan'):19.1f} mm")
    return "\n".join(lines)


def stop_table(result: MazeResult, kind: str = "realisations") -> str:
    """Per maze of ``kind``: the plan's length and horizon, its predicted end against the walked end, and why the
    plan and the closed loop stopped."""
    lines = [f"{'maze':12s} {'plan':>4s} {'horizon':>7s} {'planned mm':>10s} {'open mm':>8s} {'closed mm':>9s}   why"]
    for m in result.names(kind) + (["paper"] if kind == "realisations" and "paper" in result.mazes else []):
        v = result.mazes[m]
        lines.append(f"{m:12s} {len(v['plan_params']):4d} {int(v['plan_horizon']):7d} "
                     f"{1e3 * float(v['plan_end_distance_m']):10.1f} {1e3 * float(v['open_final_distance_m']):8.1f} "
                     f"{1e3 * float(v['closed_final_distance_m']):9.1f}   plan: {v['plan_why']}; closed loop: {v['closed_why']}")
    return "\n".join(lines)


def explain(result: MazeResult) -> str:
    """Why claim 8 comes out as it does, from the numbers: do the plans reach the goal region as predicted, and
    do the walks follow them?"""
    reps = result.names("realisations")
    if not reps:
        return "no realisation of the paper-like maze was run"
    v = [result.mazes[m] for m in reps]
    n = len(v)
    reach = sum(bool(m["plan_reaches_goal"]) for m in v)
    walked = sum(bool(m["open_success"]) for m in v)
    followed = sum(bool(m["open_success"]) for m in v if bool(m["plan_reaches_goal"]))
    planned = np.median([float(m["plan_end_distance_m"]) for m in v])
    open_end = np.median([float(m["open_final_distance_m"]) for m in v])
    walls = sum(bool(m["open_wall_contact"]) for m in v)
    whys = {}
    for m in v:
        if not bool(m["plan_reaches_goal"]):
            why = re.sub(r"after step \d+", "after some step", str(m["plan_why"]))
            whys[why] = whys.get(why, 0) + 1
    radius = 1e3 * float(v[0]["goal_radius_m"])
    lines = [f"{reach} of {n} plans end inside the {radius:.0f} mm goal radius as the model predicts (median planned end "
             f"{1e3 * planned:.1f} mm from the goal); {walked} of {n} open-loop walks do (median {1e3 * open_end:.1f} mm; "
             f"{walls} touch a wall)."]
    if reach < n:
        lines.append(f"The {n - reach} plans that fall short stop because " +
                     "; ".join(f"{w} ({k})" for w, k in sorted(whys.items(), key=lambda kv: -kv[1])) + ".")
    if reach:
        lines.append(f"Of the {reach} plans that reach the goal region, {followed} are walked into it: the rest miss "
                     f"because the walked primitives differ from their predictions.")
    return " ".join(lines)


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


def plot_generated(result: MazeResult, max_mazes: int = 8, kind: str = "generated"):
    """Small multiples: the first mazes of ``kind`` ("generated" or "realisations") with both executions."""
    names = result.names(kind)[:max_mazes]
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
    """Frames of the robot walking the primitives of one execution again (:func:`hexlib.walking.replay`).

    Args:
        result, name: the maze.
        mode: "open" (the plan walked blind).
        fps: frames per simulated second.
        max_primitives: walk only the plan's first primitives (None: all of them).
    """
    if mode != "open":
        raise ValueError(f"mode must be 'open' (closed loop re-plans as it walks); got {mode!r}")
    m = result.mazes[name]
    return walking.replay(Scene("maze", maze=m["layout"]), m["plan_params"], result.profile, result.provenance.trial_s,
                          fps, max_primitives, desc=f"{NAME} video")
