"""Experiment 1 (notebook 01): BO learns to walk straight, for each of the four gaits.

For each gait, Bayesian optimisation of θ = [ω, X, R_l, R_r] within the paper's bounds maximises
forward speed over a 1 s trial. As in the original code, sideways drift is penalised lightly:

    objective = speed_m_s − 0.1 · |Δy| / duration       (m/s; BO minimises its negative)

Each repetition is an independent BO run from its own seed; a random-search baseline with the same
number of evaluations per repetition shows what the model buys. Fig. 2 of the paper plots the
median and 65th percentile of the best-so-far over repetitions.
"""
from __future__ import annotations

import time
from dataclasses import dataclass

import matplotlib.pyplot as plt
import numpy as np

from hexlib.bo import BayesOpt
from hexlib.budget import Budget, resolve_budget
from hexlib.experiments.common import Claim, resumable_loop, run_tasks, task_profile, write_summary
from hexlib.experiments.objectives import DRIFT_PENALTY, DURATION_S, walking_speed
from hexlib.gaits import NAMED_GAITS, param_bounds, param_names
from hexlib.profiles import Profile, notebook_profile
from hexlib.sim import Trial, evaluate, evaluate_batch

NAME = "01_bo_walk"
BODY_LENGTH_M = 0.013
METHODS = ("bo", "random")
#: "Learned to walk": the median best-so-far at the last iteration within this fraction of the best
#: any repetition found for the gait...
LEARNED_WITHIN = 0.10
#: ...and above the random-search median at the same budget by at least this fraction.
BEATS_RANDOM_BY = 0.05
FIELDS = ("objective", "speed_m_s", "dy_m", "dx_m", "heading_change_rad", "energy_j", "diverged")


def objective(trial: Trial) -> float:
    """Speed with the original code's drift penalty (m/s, larger is better)."""
    return float(walking_speed(trial.speed_m_s, trial.dy_m))


def _row(trial: Trial, x: np.ndarray) -> dict:
    return {"X": np.asarray(x, dtype=float), "objective": objective(trial), **{f: getattr(trial, f) for f in FIELDS[1:]}}


def _bo_task(config: dict, seed: int, checkpoint=None) -> dict:
    def step(opt, i):
        x = opt.ask()
        t = evaluate(config["gait"], x, duration=DURATION_S, profile=task_profile(config))
        opt.tell(x, -objective(t))
        return _row(t, x)

    make = lambda: BayesOpt(param_bounds(config["gait"]), n_initial=config["n_initial"], seed=seed)  # noqa: E731
    return resumable_loop(make, step, config["iters"], checkpoint)[0]


def _random_task(config: dict, seed: int, checkpoint=None) -> dict:
    b = param_bounds(config["gait"])
    X = np.random.default_rng(seed).uniform(b[:, 0], b[:, 1], size=(config["iters"], len(b)))
    trials = evaluate_batch(config["gait"], X, duration=DURATION_S, n_threads=1, profile=task_profile(config))
    rows = [_row(t, x) for t, x in zip(trials, X)]
    return {k: np.array([r[k] for r in rows]) for k in rows[0]}


@dataclass(frozen=True)
class BOWalkResult:
    """Every evaluation of experiment 1.

    Attributes:
        gaits: the G gait names.
        data: method ("bo" | "random") → field → array of shape (G, R, N) (X: (G, R, N, 4)).
        budget: the budget's name.
        seed: the experiment's seed.
        wall_time_s: time to run (or load) it.
        profile: the simulator profile's name.
    """

    gaits: tuple[str, ...]
    data: dict
    budget: str
    seed: int
    wall_time_s: float
    profile: str = "authors"

    def best_so_far(self, method: str = "bo") -> np.ndarray:
        """(G, R, N) best objective so far (m/s)."""
        return np.maximum.accumulate(self.data[method]["objective"], axis=2)

    def best(self, gait: str, method: str = "bo") -> dict:
        """The best evaluation of ``gait`` over all repetitions: θ, objective, speed, drift."""
        g = self.gaits.index(gait)
        obj = self.data[method]["objective"][g]
        r, n = np.unravel_index(np.argmax(obj), obj.shape)
        d = self.data[method]
        return {"params": d["X"][g, r, n], "objective_m_s": float(obj[r, n]), "speed_m_s": float(d["speed_m_s"][g, r, n]),
                "dy_m": float(d["dy_m"][g, r, n]), "repetition": int(r), "iteration": int(n)}

    def ranking(self) -> list[str]:
        """Gaits by best objective found by BO, fastest first."""
        return sorted(self.gaits, key=lambda g: -self.best(g)["objective_m_s"])


def run(budget: "str | Budget | None" = None, seed: int = 0, n_jobs: int | None = None, root=None,
        record: bool = True, profile: "Profile | str | None" = None) -> BOWalkResult:
    """Run (or resume) experiment 1 and, with ``record``, write its summary; returns every evaluation."""
    b, prof = resolve_budget(budget), notebook_profile(profile)
    start = time.perf_counter()
    config = {"iters": b.walk_iters, "n_initial": b.n_initial}
    data, outs = {}, []
    for method, fn in (("bo", _bo_task), ("random", _random_task)):
        tasks = {f"{method}_{g}_rep{r:02d}": {"gait": g, **config} for g in NAMED_GAITS for r in range(b.walk_reps)}
        out = run_tasks(NAME, tasks, fn, b, seed, units=b.walk_iters, desc=f"{NAME} {method}", n_jobs=n_jobs, root=root,
                        profile=prof)
        outs.append(out)
        data[method] = {f: np.stack([np.stack([out[f"{method}_{g}_rep{r:02d}"][f] for r in range(b.walk_reps)])
                                     for g in NAMED_GAITS]) for f in ("X",) + FIELDS}
    result = BOWalkResult(NAMED_GAITS, data, b.name, seed, time.perf_counter() - start, prof.name)
    if record:  # a later experiment that only needs these results leaves the summary as it was
        write_summary(NAME, summary(result), b, seed, outs, root=root, profile=prof)
    return result


def claims(result: BOWalkResult) -> list[Claim]:
    """Claims 1 and 2, computed from the evaluations."""
    bo, rnd = result.best_so_far("bo"), result.best_so_far("random")
    n = bo.shape[2]
    parts, learned = [], []
    for g, gait in enumerate(result.gaits):
        med, best_any, med_rnd = np.median(bo[g, :, -1]), bo[g].max(), np.median(rnd[g, :, -1])
        ok = med >= (1 - LEARNED_WITHIN) * best_any and med >= (1 + BEATS_RANDOM_BY) * med_rnd
        learned.append(ok)
        parts.append(f"{gait} {1e3 * med:.2f} mm/s (best {1e3 * best_any:.2f}, random {1e3 * med_rnd:.2f})")
    rank = result.ranking()
    return [
        Claim.of(1, f"median best-so-far after {n} evaluations [learned = within {LEARNED_WITHIN:.0%} of the best any "
              f"repetition found and {BEATS_RANDOM_BY:.0%} above random search]: " + "; ".join(parts),
              all(learned)),
        Claim.of(2, "ranking by best speed − 0.1|Δy|: " + " > ".join(f"{g} {1e3 * result.best(g)['objective_m_s']:.1f} mm/s"
                                                              for g in rank),
              set(rank[:2]) == {"wave", "ripple"}),
    ]


def summary(result: BOWalkResult) -> dict:
    """Headline figures, best parameter vectors and claims (the content of summary.json)."""
    bo = result.best_so_far("bo")
    rnd = result.best_so_far("random")
    per_gait = {}
    for g, gait in enumerate(result.gaits):
        best = result.best(gait)
        per_gait[gait] = {
            "best_params": dict(zip(param_names(gait), best["params"].tolist())),
            "best_objective_m_s": best["objective_m_s"], "best_speed_m_s": best["speed_m_s"],
            "best_speed_body_lengths_s": best["speed_m_s"] / BODY_LENGTH_M,
            "median_best_so_far_final_m_s": float(np.median(bo[g, :, -1])),
            "random_median_best_final_m_s": float(np.median(rnd[g, :, -1])),
            "diverged_fraction": float(result.data["bo"]["diverged"][g].mean()),
        }
    return {"experiment": NAME, "budget": result.budget, "seed": result.seed,
            "objective": f"speed_m_s - {DRIFT_PENALTY} * |dy_m| / {DURATION_S} s",
            "gaits": per_gait, "ranking": result.ranking(), "claims": [c.as_dict() for c in claims(result)]}


def best_table(result: BOWalkResult) -> str:
    """Best speed per gait (m/s and body lengths/s) and its θ."""
    head = f"{'gait':9s} {'speed m/s':>10s} {'BL/s':>6s} {'obj. m/s':>9s}   θ = [ω, X, R_l, R_r]"
    lines = [head, "-" * (len(head) + 12)]
    for gait in result.ranking():
        b = result.best(gait)
        theta = ", ".join(f"{v:.3f}" for v in b["params"])
        lines.append(f"{gait:9s} {b['speed_m_s']:10.4f} {b['speed_m_s'] / BODY_LENGTH_M:6.2f} "
                     f"{b['objective_m_s']:9.4f}   [{theta}]")
    return "\n".join(lines)


def plot_learning_curves(result: BOWalkResult, percentile: float = 65.0):
    """Fig. 2: best-so-far vs iteration, median (line) and ``percentile`` (band edge), BO vs random."""
    fig, axes = plt.subplots(1, len(result.gaits), figsize=(3.2 * len(result.gaits), 3.0), sharey=True)
    for ax, (g, gait) in zip(np.atleast_1d(axes), enumerate(result.gaits)):
        for method, colour in (("bo", "C0"), ("random", "C7")):
            curves = 1e3 * result.best_so_far(method)[g]
            it = np.arange(1, curves.shape[1] + 1)
            ax.plot(it, np.median(curves, axis=0), color=colour, label=f"{'BO' if method == 'bo' else 'random'} median")
            ax.fill_between(it, np.median(curves, axis=0), np.percentile(curves, percentile, axis=0), color=colour,
                            alpha=0.25, label=f"to {percentile:.0f}th percentile")
        ax.set_title(gait)
        ax.set_xlabel("evaluation")
        ax.grid(alpha=0.3)
    np.atleast_1d(axes)[0].set_ylabel("best speed − 0.1|Δy| (mm/s)")
    np.atleast_1d(axes)[0].legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    return fig
