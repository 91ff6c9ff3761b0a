"""Experiment 6 (notebook 06): locomotion primitives learned from the curving cBO's data.

Every evaluation notebook 05 recorded — all repetitions, whatever target it was aimed at — becomes
a training pair θ → [Δx, Δy, Δψ] for :class:`hexlib.primitives.LocomotionPrimitives`. We check the
model by 5-fold cross-validation (RMSE and the calibration of its predictive std), then compare, on a
grid of 25 targets (20 of them never a context in 05), the accuracy in simulation of

(a) ``ContextualBO.recommend(target)``, the cBO of one repetition of 05 rebuilt from its data, and
(b) the shooting method on a primitive model fitted to the *same* repetition's data,

so both use exactly the same trials (Fig. 7, claim 7).
"""
from __future__ import annotations

import functools
import hashlib
import time
from dataclasses import dataclass

import matplotlib.pyplot as plt
import numpy as np

from hexlib.bo import ContextualBO
from hexlib.experiments import curving_cbo
from hexlib.experiments.claims import LEVEL, Claim, bootstrap_criterion, bootstrap_interval, count
from hexlib.experiments.common import CBO_KERNEL
from hexlib.experiments.context import Provenance, RunContext
from hexlib.experiments.registry import REGISTRY
from hexlib.gaits import PARAM_BOUNDS
from hexlib.primitives import OUTPUTS, LocomotionPrimitives
from hexlib.profiles import Profile
from hexlib.sim import evaluate_batch

EXPERIMENT = REGISTRY.of_module(__name__)
NAME = EXPERIMENT.name
#: The grid's radii in units of notebook 05's radius (for 6 mm: 3, 4, 5, 6, 7 mm); at 1 they are its targets.
GRID_RADII = (0.5, 2 / 3, 5 / 6, 1.0, 7 / 6)
GRID_ANGLES_RAD = tuple(np.radians([-45.0, -22.5, 0.0, 22.5, 45.0]))
N_FOLDS = 5


def grid_targets(radius: float) -> np.ndarray:
    """(25, 2) target displacements on a polar grid around notebook 05's ``radius`` (m)."""
    return np.array([[f * radius * np.cos(a), f * radius * np.sin(a)] for f in GRID_RADII for a in GRID_ANGLES_RAD])


def _clean(samples: dict) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    ok = ~samples["diverged"].astype(bool)
    Y = np.column_stack([samples[k] for k in OUTPUTS])
    return samples["X"][ok], samples["C"][ok], samples["distance_m"][ok], Y[ok]


def digest(*arrays: np.ndarray) -> str:
    """16 hex digits of a SHA-256 over arrays' shapes and bytes: what a task's data were (its config carries
    this, not the data, so a result file's metadata stays small)."""
    h = hashlib.sha256()
    for a in arrays:
        a = np.ascontiguousarray(a, dtype=float)
        h.update(str(a.shape).encode() + a.tobytes())
    return h.hexdigest()[:16]


def _cv_task(config: dict, seed: int, data: dict) -> dict:
    X, Y = data["X"], data["Y"]
    folds = np.random.default_rng(seed).permutation(len(X)) % N_FOLDS
    mean, std = np.empty_like(Y), np.empty_like(Y)
    for k in range(N_FOLDS):
        test = folds == k
        model = LocomotionPrimitives(max_fit_points=config["max_fit_points"], seed=seed + k,
                                     periodic=curving_cbo.PERIODIC).fit(X[~test], Y[~test])
        mean[test], std[test] = model.predict(X[test], return_std=True)
    return {"observed": Y, "mean": mean, "std": std}


def _compare_task(config: dict, seed: int, profile: Profile, data: dict) -> dict:
    X, C, d, Y = (data[k] for k in ("X", "C", "distance", "Y"))
    targets = np.array(config["targets"])
    cbo = ContextualBO(PARAM_BOUNDS, np.array(config["context_bounds"]), seed=seed, kernel=CBO_KERNEL,
                       periodic=curving_cbo.PERIODIC)
    cbo.tell_many(X, C, d)
    theta_cbo = np.array([cbo.recommend(t) for t in targets])
    model = LocomotionPrimitives(max_fit_points=config["max_fit_points"], seed=seed, periodic=curving_cbo.PERIODIC).fit(X, Y)
    shots = [model.shoot(t, n_samples=config["n_shooting"], seed=seed) for t in targets]
    theta_prim = np.array([s[0] for s in shots])
    out = {"theta_cbo": theta_cbo, "theta_prim": theta_prim, "predicted_prim": np.array([s[1] for s in shots])}
    for name, theta in (("cbo", theta_cbo), ("prim", theta_prim)):
        trials = evaluate_batch(curving_cbo.GAIT, theta, duration=config["trial_s"], n_threads=1, profile=profile)
        out[f"reached_{name}"] = np.array([[t.dx_m, t.dy_m] for t in trials])
    return out


@dataclass(frozen=True)
class PrimitivesResult:
    """What experiment 6 measured.

    Attributes:
        cv: "observed", "mean", "std" → (n, 3) cross-validated predictions of the pooled model.
        targets: (K, 2) grid targets (m).
        trained: (K,) True where the grid target was one of notebook 05's contexts.
        reached: "cbo" | "prim" → (R, K, 2) displacements reached in simulation (m).
        theta: "cbo" | "prim" → (R, K, 4) the θ each method chose.
        n_train: evaluations of notebook 05 used (diverged trials dropped).
        provenance: what ran it (budget, profile, seed, trial length — notebook 05's —, wall time).
    """

    cv: dict
    targets: np.ndarray
    trained: np.ndarray
    reached: dict
    theta: dict
    n_train: int
    provenance: Provenance

    def errors(self, method: str) -> np.ndarray:
        """(R, K) distance from the reached displacement to each target (m)."""
        return np.linalg.norm(self.reached[method] - self.targets, axis=-1)

    def cv_rmse(self) -> np.ndarray:
        """(3,) cross-validated RMSE of [Δx (m), Δy (m), Δψ (rad)]."""
        return np.sqrt(np.mean((self.cv["mean"] - self.cv["observed"]) ** 2, axis=0))

    def cv_coverage(self, k: float) -> np.ndarray:
        """(3,) fraction of held-out outcomes within k predicted standard deviations."""
        return np.mean(np.abs(self.cv["mean"] - self.cv["observed"]) <= k * self.cv["std"], axis=0)


def run(ctx: RunContext) -> PrimitivesResult:
    """Run (or resume) experiment 6 — and 05 if its results are missing — and write its summary."""
    start = time.perf_counter()
    curving = curving_cbo.run(ctx.of(curving_cbo.EXPERIMENT), record=False)
    grid = grid_targets(curving.radius_m)
    reps = curving.data["X"].shape[0]
    n_shooting, max_fit = ctx.budget.n_shooting, ctx.budget.model_fit_points
    per_rep, data = {}, {}
    for r in range(reps):
        s = {k: v[r] for k, v in curving.data.items()}
        X, C, d, Y = _clean({"X": s["X"], "C": s["C"], "distance_m": s["distance_m"], "diverged": s["diverged"],
                              **{k: s[k] for k in OUTPUTS}})
        key = f"compare_rep{r:02d}"
        data[key] = {"X": X, "C": C, "distance": d, "Y": Y}
        per_rep[key] = {"data": digest(X, C, d, Y), "n_shooting": n_shooting, "max_fit_points": max_fit,
                        "targets": grid.tolist(), "context_bounds": curving.context_bounds_m.tolist(),
                        "trial_s": curving.provenance.trial_s}
    X, _, _, Y = _clean(curving.samples())
    data["cv"] = {"X": X, "Y": Y}
    tasks = {"cv": {"data": digest(X, Y), "max_fit_points": max_fit}, **per_rep}
    by_digest = {tasks[key]["data"]: arrays for key, arrays in data.items()}
    out = ctx.run_tasks(tasks, functools.partial(_dispatch, data=by_digest))
    keys = list(per_rep)
    trained = np.isclose(grid[:, None, :], curving.targets[None], rtol=0, atol=1e-9).all(axis=2).any(axis=1)
    result = PrimitivesResult(
        cv=out["cv"], targets=grid, trained=trained,
        reached={m: np.stack([out[k][f"reached_{m}"] for k in keys]) for m in ("cbo", "prim")},
        theta={m: np.stack([out[k][f"theta_{m}"] for k in keys]) for m in ("cbo", "prim")},
        n_train=len(X), provenance=ctx.provenance(start))
    ctx.write_summary(summary(result), [out])
    return result


def _dispatch(config: dict, seed: int, checkpoint, profile: Profile, data: dict) -> dict:
    """A task of :func:`run`: its config names its data by digest (:func:`digest`); ``data`` maps digests to
    the arrays."""
    if config["data"] not in data:
        raise ValueError(f"no data with digest {config['data']!r} for this task; have {sorted(data)}")
    mine = data[config["data"]]
    return _compare_task(config, seed, profile, mine) if "C" in mine else _cv_task(config, seed, mine)


def pooled_model(ctx: RunContext) -> LocomotionPrimitives:
    """The primitive model fitted on every (non-diverged) evaluation of notebook 05 (of ``ctx``'s run)."""
    X, _, _, Y = _clean(curving_cbo.run(ctx.of(curving_cbo.EXPERIMENT), record=False).samples())
    return LocomotionPrimitives(max_fit_points=ctx.budget.model_fit_points, seed=ctx.seed,
                                periodic=curving_cbo.PERIODIC).fit(X, Y)


def median_errors(result: PrimitivesResult) -> dict[str, dict[str, float]]:
    """Median final error (m) of "cbo" and "prim" on the "trained" targets, the "new" ones and "all"."""
    sets = {"trained": result.trained, "new": ~result.trained, "all": np.ones_like(result.trained)}
    return {name: {m: float(np.median(result.errors(m)[:, sel])) for m in ("cbo", "prim")} for name, sel in sets.items()}


def claims(result: PrimitivesResult) -> list[Claim]:
    """Claim 7: median error over the grid, primitives over cBO with the same data, with a paired bootstrap
    interval over the repetitions (each repetition gives both methods' errors); it holds below 1."""
    e = median_errors(result)
    ratio = {k: v["prim"] / v["cbo"] for k, v in e.items()}
    n_trained, n_new = int(result.trained.sum()), int((~result.trained).sum())
    prim, cbo = result.errors("prim"), result.errors("cbo")
    R = prim.shape[0]
    method = "percentile bootstrap over repetitions (paired: both methods use one repetition's data), B = 2000, 90%"
    test = bootstrap_criterion("median error over all grid targets, primitives / cBO", [R],
                               lambda i: np.median(prim[i]) / np.median(cbo[i]), (-np.inf, np.nextafter(1.0, 0.0)), 7,
                               method=method, denominator=lambda i: np.median(cbo[i]))
    subsets = {"trained": result.trained, "new": ~result.trained}
    intervals = {k: bootstrap_interval([R], lambda i, sel=sel: np.median(prim[i][:, sel]) / np.median(cbo[i][:, sel]), 7,
                                       f"primitives / cBO on the {k} targets")
                 for k, sel in subsets.items() if sel.any()}

    def part(k, where):
        better = "the primitives are" if ratio[k] < 1 else "cBO is"
        low, high = intervals.get(k, (np.nan, np.nan))
        between = f" [{low:.2f}, {high:.2f}]" if np.isfinite(low) and np.isfinite(high) else ""
        return (f"{where} {better} more accurate (primitives {1e3 * e[k]['prim']:.2f} mm vs cBO {1e3 * e[k]['cbo']:.2f} mm, "
                f"ratio {ratio[k]:.2f}{between})")

    return [Claim.of(7, f"median final error with the same data, {count(R, 'repetition')}, {result.provenance.trial_s:g} s "
                        f"trials (ratios with their {100 * LEVEL:.0f}% {method.split(',')[0]} intervals): "
                        f"{part('all', f'over all {len(result.targets)} grid targets')}; "
                        f"{part('trained', f'on the {n_trained} targets cBO was trained on')}; "
                        f"{part('new', f'on the {n_new} new targets')} [holds if the ratio over all targets is below 1]",
                     [test])]


def summary(result: PrimitivesResult) -> dict:
    """Headline figures and the claim."""
    return {**result.provenance.summary(), "n_train": result.n_train,
            "outputs": list(OUTPUTS), "cv_rmse": dict(zip(OUTPUTS, result.cv_rmse().tolist())),
            "cv_coverage_1sd": dict(zip(OUTPUTS, result.cv_coverage(1.0).tolist())),
            "cv_coverage_2sd": dict(zip(OUTPUTS, result.cv_coverage(2.0).tolist())),
            "targets_m": result.targets.tolist(), "trained_target": result.trained.tolist(),
            "median_error_m": median_errors(result),
            "median_error_by_target_m": {m: np.median(result.errors(m), axis=0).tolist() for m in ("cbo", "prim")},
            "claims": [c.as_dict() for c in claims(result)]}


def cv_table(result: PrimitivesResult) -> str:
    """Cross-validated RMSE and coverage per output."""
    units = {"dx_m": (1e3, "mm"), "dy_m": (1e3, "mm"), "heading_change_rad": (np.degrees(1.0), "deg")}
    lines = [f"{N_FOLDS}-fold cross-validation on {result.n_train} evaluations of notebook 05",
             f"{'output':20s} {'RMSE':>12s} {'within 1 sd':>12s} {'within 2 sd':>12s}   (Gaussian: 68%, 95%)"]
    for k, name in enumerate(OUTPUTS):
        f, u = units[name]
        lines.append(f"{name:20s} {f * result.cv_rmse()[k]:8.3f} {u:3s} {100 * result.cv_coverage(1)[k]:11.0f}% "
                     f"{100 * result.cv_coverage(2)[k]:11.0f}%")
    return "\n".join(lines)


def plot_cv(result: PrimitivesResult):
    """Cross-validated predictions against observations, with ±1 sd, per output."""
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.6))
    scale = (1e3, 1e3, np.degrees(1.0))
    labels = ("Δx (mm)", "Δy (mm)", "Δψ (deg)")
    for k, ax in enumerate(axes):
        o, m, s = (scale[k] * result.cv[key][:, k] for key in ("observed", "mean", "std"))
        ax.errorbar(o, m, yerr=s, fmt=".", ms=2, alpha=0.3, elinewidth=0.5)
        lim = [min(o.min(), m.min()), max(o.max(), m.max())]
        ax.plot(lim, lim, "k--", lw=1)
        ax.set_xlabel(f"observed {labels[k]}")
        ax.set_ylabel(f"predicted {labels[k]}")
        ax.set_title(f"RMSE {scale[k] * result.cv_rmse()[k]:.2f}, {100 * result.cv_coverage(1)[k]:.0f}% within 1 sd")
        ax.grid(alpha=0.3)
    fig.tight_layout()
    return fig


def plot_accuracy_maps(result: PrimitivesResult):
    """Fig. 7: median final error at each grid target, cBO beside primitives (darker = more accurate)."""
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.6), sharey=True)
    errs = {m: 1e3 * np.median(result.errors(m), axis=0) for m in ("cbo", "prim")}
    vmax = max(e.max() for e in errs.values())
    for ax, (m, title) in zip(axes, (("cbo", "cBO: recommend(target)"), ("prim", "primitives: shooting method"))):
        sc = ax.scatter(1e3 * result.targets[:, 0], 1e3 * result.targets[:, 1], c=errs[m], cmap="viridis", vmin=0,
                        vmax=vmax, s=260, marker="s", edgecolor="k")
        train = result.targets[result.trained]
        ax.scatter(1e3 * train[:, 0], 1e3 * train[:, 1], marker="x", color="w", s=40, linewidths=1.5,
                   label="a context in 05")
        ax.set_title(f"{title}\nmedian error {1e3 * np.median(result.errors(m)):.2f} mm", fontsize=10)
        ax.set_xlabel("target Δx (mm)")
        ax.set_aspect("equal")
    axes[0].set_ylabel("target Δy (mm)")
    legend = axes[0].legend(fontsize=8, loc="lower left", facecolor="0.6")
    legend.get_frame().set_alpha(1.0)
    fig.colorbar(sc, ax=axes, label="median final error (mm)")
    return fig
