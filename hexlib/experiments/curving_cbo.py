"""Experiment 5 (notebook 05): contextual BO of curved walking to a target.

θ = [ω, X, R_l, R_r] drives the tripod (X periodic to the optimiser); the context is the wanted
displacement c = [Δx_des, Δy_des] in the start frame after one trial (the profile's ``curve_s``: 5 s
under ``authors``, as the authors' ``turning.py``; 1 s under ``robot``); the objective (minimised) is
the distance from the final position to the target. Five targets lie at one radius, at the angles the
original code used: 0, ±π/8, ±π/4, taken in turn. Every evaluation records θ, the target, and the
observed Δx, Δy and heading change: notebook 06 learns its locomotion primitives from exactly these data.

The radius: the authors' targets lie 4 scene units from the start (``turning.py``), 2.2 lengths of
their scene robot (1.8 m long): 40 mm of the scene robot at the real scale (:mod:`hexlib.robot.bodies`), 28.9 mm
of the 13 mm micro robot (:data:`AUTHORS_RADIUS_LENGTHS` body lengths, :func:`authors_radius`). The robot
turns only by walking its sides at different amplitudes, so its reach in one trial shrinks with the
direction, and it depends on the profile. The reach task measures it — on Sobol θ over the whole box and
on a scan of the turning corner (:func:`reach_samples`), where one side's R is weakened and the other's is 1,
then by a local search in each target direction from the scan's best θ there (:func:`refine_reach`: at ±45°
few scan θ turn far enough, so the scan alone leaves the reach to chance) — and the radius is
the authors' where the robot reaches it in every target direction, else the largest whole millimetre it
reaches in every direction (below a millimetre, the largest tenth: :func:`radius_from_reach`). The
contexts the model may be asked about scale with it.

A random search with the same budget per target (each target gets every fifth random θ, as cBO
takes the targets in turn) shows what the model buys.
"""
from __future__ import annotations

import time
from dataclasses import dataclass

import matplotlib.pyplot as plt
import numpy as np

from hexlib.bo import ContextualBO
from hexlib.experiments.claims import Claim, bootstrap_criterion, count
from hexlib.experiments.common import CBO_KERNEL
from hexlib.experiments.context import Provenance, RunContext
from hexlib.experiments.registry import REGISTRY
from hexlib.experiments.tasks import resumable_loop
from hexlib.experiments.turning import (AUTHORS_RADIUS_LENGTHS, CORNER_SAMPLES_PER_SIDE,  # noqa: F401 (re-exported)
                                        TARGET_ANGLES_RAD, authors_radius, reach_samples, targets)
from hexlib.gaits import PARAM_BOUNDS, PARAM_NAMES, PHASE_DIMS
from hexlib.profiles import Profile
from hexlib.robot.bodies import body
from hexlib.sim import evaluate, evaluate_batch

EXPERIMENT = REGISTRY.of_module(__name__)
NAME = EXPERIMENT.name
GAIT = "tripod"
#: Contexts the model may be asked about — the targets and notebook 06's grid — in units of the radius.
CONTEXT_BOUNDS_RADII = np.array([[-2 / 3, 8 / 3], [-2.0, 2.0]])
#: A target counts as reached when the final error is at most this fraction of its distance.
REACHED_FRACTION = 0.1
#: The reach's local search (:func:`refine_reach`): starts per target direction, offspring per start and
#: generation, and the first step (fraction of each parameter's range, halved after a generation without gain).
REFINE_STARTS, REFINE_OFFSPRING, REFINE_STEP = 2, 8, 0.05
#: A trial ends "in" a target direction when its displacement lies within this angle of it.
REACH_TOLERANCE_RAD = np.radians(5.0)
PERIODIC = PHASE_DIMS[GAIT]
FIELDS = ("dx_m", "dy_m", "heading_change_rad", "speed_m_s", "energy_j", "diverged")


def context_bounds(radius: float) -> np.ndarray:
    """(2, 2) bounds of the contexts [Δx, Δy] (m) for targets at ``radius`` (m)."""
    return radius * CONTEXT_BOUNDS_RADII


def radius_from_reach(reach_m: dict, authors_m: float) -> float:
    """The authors' radius ``authors_m`` if reached in every target direction; else the largest whole millimetre
    reached in every direction, below 1 mm the largest tenth (m, at the real scale; ≥ 0.1 mm)."""
    if min(reach_m.values()) >= authors_m:
        return authors_m
    mm = 1e3 * min(reach_m.values()) + 1e-9
    return 1e-3 * (np.floor(mm) if mm >= 1.0 else max(0.1, np.floor(10 * mm) / 10))


def _displacements(P: np.ndarray, profile: Profile, duration: float) -> tuple[np.ndarray, np.ndarray]:
    """(distance (m), direction (rad)) of the final position of each θ in ``P``."""
    D = np.array([[t.dx_m, t.dy_m] for t in evaluate_batch(GAIT, P, duration=duration, profile=profile)])
    return np.hypot(D[:, 0], D[:, 1]), np.arctan2(D[:, 1], D[:, 0])


def _miss(ang: np.ndarray, a: float, tolerance_rad: float) -> np.ndarray:
    """How far (rad) each direction ``ang`` lies outside ``a`` ± ``tolerance_rad`` (0 inside)."""
    return np.maximum(0.0, np.abs(np.angle(np.exp(1j * (np.asarray(ang) - a)))) - tolerance_rad)


def _farthest(dist: np.ndarray, ang: np.ndarray, tolerance_rad: float) -> dict[float, float]:
    return {float(a): float(dist[_miss(ang, a, tolerance_rad) == 0].max(initial=0.0)) for a in TARGET_ANGLES_RAD}


def refine_reach(P: np.ndarray, dist: np.ndarray, ang: np.ndarray, generations: int, seed: int, profile: Profile,
                 duration: float, tolerance_rad: float = REACH_TOLERANCE_RAD) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A local search for the farthest displacement in each target direction, from the scan's best θ there.

    A trial ranks, for a direction, by its distance when it ends within the tolerance, else below every such
    trial by how far outside it ends (feasible first, as in constrained evolution strategies). The
    candidates are the scan's θ and the mirror images (R_l ↔ R_r) of the :data:`REFINE_STARTS` best θ for
    the mirrored direction — the robot is left-right symmetric up to its gait's phases, so a mirrored θ
    walks nearly the mirrored path (one trial each). Each direction's :data:`REFINE_STARTS` best candidates
    then move to the best of :data:`REFINE_OFFSPRING` Gaussian steps when it ranks higher (X wraps, the
    others are clipped to the box); a start whose generation brings no gain halves its step. Each generation
    of all starts is one batch of trials.

    Returns:
        (θ, distance, direction) of the scan and every trial of the search (the mirrors included): the reach
        in a direction is the farthest of them that ends within its tolerance, so the search can only add to
        the scan's.
    """
    rng = np.random.default_rng(seed + 2)
    span = PARAM_BOUNDS[:, 1] - PARAM_BOUNDS[:, 0]

    def score(d, g, a):  # within tolerance: the distance (≥ 0); outside: minus the miss (< 0)
        miss = _miss(g, a, tolerance_rad)
        return np.where(miss == 0, d, -miss)

    def best(d, g, a):
        return np.argsort(-score(d, g, a), kind="stable")[:REFINE_STARTS]

    mirrors = np.concatenate([P[best(dist, ang, -a)][:, [0, 1, 3, 2]] for a in TARGET_ANGLES_RAD])
    d, g = _displacements(mirrors, profile, duration)
    P, dist, ang = np.concatenate([P, mirrors]), np.concatenate([dist, d]), np.concatenate([ang, g])
    starts = [[a, P[i].copy(), score(dist[i], ang[i], a), REFINE_STEP] for a in TARGET_ANGLES_RAD  # [direction, θ, rank, step]
              for i in best(dist, ang, a)]
    seen_P, seen_d, seen_g = [P], [dist], [ang]
    for _ in range(generations):
        kids = np.concatenate([st[1] + st[3] * span * rng.standard_normal((REFINE_OFFSPRING, len(span))) for st in starts])
        kids[:, 1] = np.angle(np.exp(1j * kids[:, 1]))  # X is a phase
        kids = np.clip(kids, PARAM_BOUNDS[:, 0], PARAM_BOUNDS[:, 1])
        d, g = _displacements(kids, profile, duration)
        seen_P.append(kids), seen_d.append(d), seen_g.append(g)
        for k, st in enumerate(starts):
            sl = slice(k * REFINE_OFFSPRING, (k + 1) * REFINE_OFFSPRING)
            s = score(d[sl], g[sl], st[0])
            j = int(np.argmax(s))
            if s[j] > st[2]:
                st[1], st[2] = kids[sl][j].copy(), s[j]
            else:
                st[3] /= 2
    return np.concatenate(seen_P), np.concatenate(seen_d), np.concatenate(seen_g)


def refine_generations(n_samples: int) -> int:
    """Generations of :func:`refine_reach` for a scan of ``n_samples``: its trials are about half the scan's."""
    per_generation = len(TARGET_ANGLES_RAD) * REFINE_STARTS * REFINE_OFFSPRING
    return max(1, int(round(n_samples / 2 / per_generation)))


def reach(n_samples: int, seed: int, profile: Profile, duration: float,
          tolerance_rad: float = REACH_TOLERANCE_RAD) -> tuple[dict[float, float], dict[float, float]]:
    """Farthest displacement (m) within ``tolerance_rad`` of each target angle: of :func:`refine_reach`'s search
    from the θ of :func:`reach_samples`, and of those θ alone (the scan)."""
    P = reach_samples(n_samples, seed)
    dist, ang = _displacements(P, profile, duration)
    scan = _farthest(dist, ang, tolerance_rad)
    _, dist, ang = refine_reach(P, dist, ang, refine_generations(n_samples), seed, profile, duration, tolerance_rad)
    return _farthest(dist, ang, tolerance_rad), scan


def _reach_task(config: dict, seed: int, checkpoint, profile: Profile) -> dict:
    r, scan = reach(config["n_samples"], seed, profile, config["trial_s"])
    return {"angle_rad": np.array(list(r)), "reach_m": np.array(list(r.values())),
            "scan_reach_m": np.array(list(scan.values()))}


def _random_task(config: dict, seed: int, checkpoint, profile: Profile) -> dict:
    """Random θ, the same number as cBO's evaluations, aimed in turn at the targets as cBO's are."""
    tg = np.array(config["targets"])
    X = np.random.default_rng(seed).uniform(PARAM_BOUNDS[:, 0], PARAM_BOUNDS[:, 1], size=(config["iters"], 4))
    trials = evaluate_batch(GAIT, X, duration=config["trial_s"], n_threads=1, profile=profile)
    C = tg[np.arange(len(X)) % len(tg)]
    return {"X": X, "C": C, "distance_m": np.array([np.hypot(t.dx_m - c[0], t.dy_m - c[1]) for t, c in zip(trials, C)])}


def _curve_task(config: dict, seed: int, checkpoint, profile: Profile) -> dict:
    tg = np.array(config["targets"])

    def step(cbo, i):
        c = tg[i % len(tg)]
        x = cbo.ask(context=c)
        t = evaluate(GAIT, x, duration=config["trial_s"], profile=profile)
        d = float(np.hypot(t.dx_m - c[0], t.dy_m - c[1]))
        cbo.tell(x, c, d)
        return {"X": x, "C": c, **{f: getattr(t, f) for f in FIELDS}, "distance_m": d}

    make = lambda: ContextualBO(PARAM_BOUNDS, np.array(config["context_bounds"]), n_initial=config["n_initial"],  # noqa: E731
                                seed=seed, kernel=CBO_KERNEL, periodic=PERIODIC)
    out, cbo = resumable_loop(make, step, config["iters"], checkpoint)
    rec_X = np.array([cbo.recommend(c) for c in tg])
    rec = [evaluate(GAIT, x, duration=config["trial_s"], profile=profile) for x in rec_X]
    out.update(rec_X=rec_X, rec_dx_m=np.array([t.dx_m for t in rec]), rec_dy_m=np.array([t.dy_m for t in rec]),
               rec_heading_change_rad=np.array([t.heading_change_rad for t in rec]),
               rec_x_path_m=np.stack([t.x_m for t in rec]), rec_y_path_m=np.stack([t.y_m for t in rec]))
    return out


def _task(config: dict, seed: int, checkpoint, profile: Profile) -> dict:
    return (_curve_task if config["method"] == "cbo" else _random_task)(config, seed, checkpoint, profile)


@dataclass(frozen=True)
class CurvingResult:
    """Every evaluation of experiment 5.

    Attributes:
        targets: (K, 2) target displacements (m).
        data: field → (R, N) arrays (X: (R, N, 4), C: (R, N, 2)) of every cBO evaluation.
        rec: field → (R, K) arrays of ``recommend(target)`` evaluated after training
            (rec_X: (R, K, 4); rec_x_path_m, rec_y_path_m: (R, K, T) trajectories).
        reach_m: target angle → farthest reach measured (m), by the scan and its local search.
        random: "X", "C", "distance_m" → (R, N) arrays of random search with the same budget.
        scan_reach_m: target angle → the reach by the scan alone (m), before :func:`refine_reach`.
        authors_radius_m: the authors' target radius for this body (:func:`authors_radius`).
        body_length_m: the body's length (m, at the real scale).
        provenance: what ran it (budget, profile, seed, trial length, wall time).
    """

    targets: np.ndarray
    data: dict
    rec: dict
    reach_m: dict
    random: dict
    scan_reach_m: dict
    authors_radius_m: float
    body_length_m: float
    provenance: Provenance

    @property
    def radius_m(self) -> float:
        """The targets' distance (m)."""
        return float(np.linalg.norm(self.targets[0]))

    @property
    def context_bounds_m(self) -> np.ndarray:
        """(2, 2) the contexts' bounds (m)."""
        return context_bounds(self.radius_m)

    def best_so_far(self, method: str = "cbo") -> np.ndarray:
        """(R, K, N/K) best distance so far at each target, by evaluation at that target (m); "cbo" or "random"."""
        d = (self.data if method == "cbo" else self.random)["distance_m"]
        k = len(self.targets)
        n = d.shape[1] // k * k
        return np.minimum.accumulate(d[:, :n].reshape(d.shape[0], -1, k).transpose(0, 2, 1), axis=2)

    def rec_error(self) -> np.ndarray:
        """(R, K) distance of the recommendation's final position to each target (m)."""
        return np.hypot(self.rec["rec_dx_m"] - self.targets[:, 0], self.rec["rec_dy_m"] - self.targets[:, 1])

    def samples(self) -> dict[str, np.ndarray]:
        """All evaluations pooled over repetitions: θ (n x 4), target (n x 2), Δx, Δy, Δψ (n,) — for notebook 06."""
        return {"X": self.data["X"].reshape(-1, 4), "C": self.data["C"].reshape(-1, 2),
                **{f: self.data[f].reshape(-1) for f in ("dx_m", "dy_m", "heading_change_rad", "distance_m", "diverged")}}


def run(ctx: RunContext, record: bool = True) -> CurvingResult:
    """Run (or resume) experiment 5 and write its summary."""
    start = time.perf_counter()
    b, trial_s = ctx.budget, ctx.trial_s
    reached = ctx.run_tasks({"reach": {"n_samples": b.curve_reach_samples, "trial_s": trial_s}}, _reach_task,
                            desc=f"{NAME} reach")
    reach_m = dict(zip(reached["reach"]["angle_rad"].tolist(), reached["reach"]["reach_m"].tolist()))
    radius = radius_from_reach(reach_m, authors_radius(ctx.profile))
    tg = targets(radius)
    config = {"method": "cbo", "iters": b.curve_iters, "n_initial": b.n_initial, "targets": tg.tolist(),
              "trial_s": trial_s, "context_bounds": context_bounds(radius).tolist()}
    tasks = {f"rep{r:02d}": config for r in range(b.curve_reps)}
    random = {f"random_rep{r:02d}": {"method": "random", "iters": b.curve_iters, "targets": tg.tolist(), "trial_s": trial_s}
              for r in range(b.curve_reps)}
    # cBO's repetitions (the longer tasks) and random search in one pool, so both cores stay busy to the end.
    both = ctx.run_tasks({**tasks, **random}, _task, units=b.curve_iters)
    out, rnd = ({k: both[k] for k in group} for group in (tasks, random))
    keys = list(tasks)
    fields = ("X", "C", "distance_m") + FIELDS
    rec_fields = ("rec_X", "rec_dx_m", "rec_dy_m", "rec_heading_change_rad", "rec_x_path_m", "rec_y_path_m")
    result = CurvingResult(tg, {f: np.stack([out[k][f] for k in keys]) for f in fields},
                           {f: np.stack([out[k][f] for k in keys]) for f in rec_fields}, reach_m,
                           {f: np.stack([rnd[k][f] for k in rnd]) for f in ("X", "C", "distance_m")},
                           dict(zip(reached["reach"]["angle_rad"].tolist(), reached["reach"]["scan_reach_m"].tolist())),
                           authors_radius(ctx.profile), body(ctx.profile.body).length_m, ctx.provenance(start))
    if record:  # a later experiment that only needs these results leaves the summary as it was
        ctx.write_summary(summary(result), [reached, both])
    return result


def claims(result: CurvingResult) -> list[Claim]:
    """Claim 6: the worst target's median best error (fraction of the target distance), with a bootstrap
    interval over the repetitions; it holds at ≤ :data:`REACHED_FRACTION`."""
    r = np.linalg.norm(result.targets, axis=1)
    per_rep = result.best_so_far()[:, :, -1] / r  # (R, K)
    best = np.median(per_rep, axis=0)
    rnd = np.median(result.best_so_far("random")[:, :, -1], axis=0) / r
    rec = np.median(result.rec_error(), axis=0) / r
    n = result.data["distance_m"].shape[1]
    R = per_rep.shape[0]
    test = bootstrap_criterion("worst target's median best error / target distance", [R],
                          lambda i: np.median(per_rep[i], axis=0).max(), (-np.inf, REACHED_FRACTION), 6, unit="%")
    words = ", ".join(f"{np.degrees(a):+.1f}°: {100 * e:.1f}% (recommendation {100 * q:.0f}%, random {100 * z:.0f}%)"
                      for a, e, q, z in zip(TARGET_ANGLES_RAD, best, rec, rnd))
    return [Claim.of(6, f"{count(R, 'repetition')}, {result.provenance.trial_s:g} s trials: final error as a fraction of the target "
                        f"distance, median over repetitions, best of cBO's evaluations within {n} iterations, beside its "
                        f"recommendation and random search with the same budget per target: {words} [reached if ≤ "
                        f"{100 * REACHED_FRACTION:.0f}%]. {reach_text(result)}", [test])]


def reach_text(result: CurvingResult) -> str:
    """Where the targets lie and why: the reach in each target direction (scan and search), and which direction
    sets the radius when it is not the authors'."""
    reach = "; ".join(f"{np.degrees(a):+.1f}° {1e3 * v:.3g} mm" for a, v in result.reach_m.items())
    if np.isclose(result.radius_m, result.authors_radius_m):
        return (f"The targets lie at the authors' radius, {1e3 * result.radius_m:.3g} mm, which the robot reaches in every "
                f"direction in one trial (reach: {reach}).")
    short = min(result.reach_m, key=result.reach_m.get)
    return (f"The targets lie at {1e3 * result.radius_m:.3g} mm, not the authors' {1e3 * result.authors_radius_m:.3g} mm: the "
            f"farthest the robot gets in one trial within 5° of each direction is {reach}; the "
            f"{np.degrees(short):+.1f}° direction sets the radius.")


def summary(result: CurvingResult) -> dict:
    """Headline figures and the claim."""
    rec_err = np.median(result.rec_error(), axis=0)
    return {**result.provenance.summary(), "gait": GAIT, "params": list(PARAM_NAMES), "radius_m": result.radius_m,
            "authors_radius_m": result.authors_radius_m, "body_length_m": result.body_length_m,
            "targets_m": result.targets.tolist(),
            "reach_m": {f"{np.degrees(a):+.1f}deg": v for a, v in result.reach_m.items()},
            "scan_reach_m": {f"{np.degrees(a):+.1f}deg": v for a, v in result.scan_reach_m.items()},
            "median_best_distance_m": np.median(result.best_so_far()[:, :, -1], axis=0).tolist(),
            "random_median_best_distance_m": np.median(result.best_so_far("random")[:, :, -1], axis=0).tolist(),
            "median_recommendation_error_m": rec_err.tolist(),
            "claims": [c.as_dict() for c in claims(result)]}


def plot_distance(result: CurvingResult, ax=None):
    """Best distance to each target so far vs evaluations at that target (median over repetitions)."""
    if ax is None:
        _, ax = plt.subplots(figsize=(6.5, 3.8))
    best = 1e3 * result.best_so_far()
    k = len(result.targets)
    for j, a in enumerate(TARGET_ANGLES_RAD):
        it = (np.arange(best.shape[2]) + 1) * k
        ax.plot(it, np.median(best[:, j], axis=0), label=f"target at {np.degrees(a):+.1f}°")
    rnd = 1e3 * np.median(result.best_so_far("random")[:, :, -1], axis=0)
    for j in range(k):
        ax.plot([it[-1]], [rnd[j]], "x", ms=8, color=f"C{j}", label="random search, same budget" if j == 0 else None)
    ax.axhline(1e3 * REACHED_FRACTION * result.radius_m, color="k", ls=":", lw=1,
               label=f"{100 * REACHED_FRACTION:.0f}% of the radius")
    ax.set_yscale("log")
    ax.set_xlabel("iteration (all targets)")
    ax.set_ylabel("best final distance to target (mm)")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    ax.set_title("cBO learning to reach five targets (median over repetitions)")
    return ax


def plot_trajectories(result: CurvingResult, ax=None):
    """The chassis paths of ``recommend(target)`` of every repetition, with the targets."""
    if ax is None:
        _, ax = plt.subplots(figsize=(5, 5))
    for j in range(len(result.targets)):
        for r in range(result.rec["rec_x_path_m"].shape[0]):
            ax.plot(1e3 * result.rec["rec_x_path_m"][r, j], 1e3 * result.rec["rec_y_path_m"][r, j], color=f"C{j}",
                    lw=1, alpha=0.6)
        ax.plot(*(1e3 * result.targets[j]), "*", ms=14, color=f"C{j}", mec="k")
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm, start heading)")
    ax.set_ylabel("y (mm)")
    ax.grid(alpha=0.3)
    ax.set_title("paths of the recommended θ for each target")
    return ax
