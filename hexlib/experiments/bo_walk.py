"""Experiment 1 (notebook 01): BO learns to walk straight, for each of the four gaits.

For each gait, Bayesian optimisation of θ = [ω, X, R_l, R_r] within the paper's bounds maximises
forward speed over one trial (the profile's ``walk_s``: 20 s under ``authors``, as the authors'
``normal.py`` ran; 1 s under ``robot``, the paper's text; notebook 08's ``authors-1s`` measures the
difference). As in the original
code, sideways drift is penalised lightly:

    objective = speed_m_s − 0.1 · |Δy| / duration       (m/s; BO minimises its negative)

X is a phase, so the optimiser treats it as periodic (:data:`PERIODIC`). Each repetition is an
independent BO run from its own seed; a random-search baseline with the same number of evaluations per
repetition shows what the model buys. Fig. 2 of the paper plots the median and 65th percentile of the
best-so-far over repetitions.

Claims 1 and 2 are decided by the rule of :mod:`hexlib.experiments.claims`, with intervals from a
bootstrap over the repetitions.
"""
from __future__ import annotations

import time
from dataclasses import dataclass

import matplotlib.pyplot as plt
import numpy as np

from hexlib.bo import BayesOpt
from hexlib.experiments.claims import Claim, bootstrap_criterion, count
from hexlib.experiments.context import Provenance, RunContext
from hexlib.experiments.objectives import DRIFT_PENALTY, trial_walking_speed
from hexlib.experiments.registry import REGISTRY
from hexlib.experiments.tasks import resumable_loop, task_seed
from hexlib.gaits import NAMED_GAITS, PHASE_DIMS, param_bounds, param_names
from hexlib.sim import Trial, evaluate, evaluate_batch

EXPERIMENT = REGISTRY.of_module(__name__)
NAME = EXPERIMENT.name
METHODS = ("bo", "random")
#: "Learned to walk": the median best-so-far at the last iteration within this fraction of the best
#: any repetition found for the gait...
LEARNED_WITHIN = 0.10
#: ...and above the random-search median at the same budget by at least this fraction.
BEATS_RANDOM_BY = 0.05
#: Claim 2's "about 1 cm/s": wave's and ripple's median best speed within a factor of two of 1 cm/s.
ABOUT_1_CM_S = (0.005, 0.02)
#: The optimiser's periodic inputs: X, a phase (−π and π are one gait).
PERIODIC = PHASE_DIMS["tripod"]
FIELDS = ("objective", "speed_m_s", "dy_m", "dx_m", "heading_change_rad", "energy_j", "authors_energy_j", "diverged")


def objective(trial: Trial) -> float:
    """Speed with the original code's drift penalty (m/s, larger is better) of a trial."""
    return trial_walking_speed(trial)


def _row(trial: Trial, x: np.ndarray) -> dict:
    return {"X": np.asarray(x, dtype=float), "objective": objective(trial), **{f: getattr(trial, f) for f in FIELDS[1:]}}


def _bo_task(config: dict, seed: int, checkpoint, profile) -> dict:
    def step(opt, i):
        x = opt.ask()
        t = evaluate(config["gait"], x, duration=config["trial_s"], profile=profile)
        opt.tell(x, -objective(t))
        return _row(t, x)

    make = lambda: BayesOpt(param_bounds(config["gait"]), n_initial=config["n_initial"], seed=seed,  # noqa: E731
                            periodic=PERIODIC)
    return resumable_loop(make, step, config["iters"], checkpoint)[0]


def _random_task(config: dict, seed: int, checkpoint, profile) -> dict:
    """Random search for a block of repetitions at once (one batch of trials); repetition k draws its points from
    ``config["rep_seeds"][k]``, so a block gives what its repetitions would give one by one."""
    b = param_bounds(config["gait"])
    X = np.concatenate([np.random.default_rng(s).uniform(b[:, 0], b[:, 1], size=(config["iters"], len(b)))
                        for s in config["rep_seeds"]])
    trials = evaluate_batch(config["gait"], X, duration=config["trial_s"], n_threads=1, profile=profile)
    rows = [_row(t, x) for t, x in zip(trials, X)]
    shape = (len(config["rep_seeds"]), config["iters"])
    return {k: np.array([r[k] for r in rows]).reshape(shape + np.shape(rows[0][k])) for k in rows[0]}


def _task(config: dict, seed: int, checkpoint, profile) -> dict:
    return (_bo_task if config["method"] == "bo" else _random_task)(config, seed, checkpoint, profile)


#: Random search runs in blocks of this many repetitions, each block one batch of trials (a task of its own):
#: fewer, longer tasks, which start first and leave the BO repetitions to fill both cores to the end.
RANDOM_BLOCK = 10


def _random_blocks(reps: int) -> list[range]:
    return [range(a, min(a + RANDOM_BLOCK, reps)) for a in range(0, reps, RANDOM_BLOCK)]


@dataclass(frozen=True)
class BOWalkResult:
    """Every evaluation of experiment 1.

    Attributes:
        gaits: the G gait names.
        data: method ("bo" | "random") → field → array of shape (G, R, N) (X: (G, R, N, 4)).
        provenance: what ran it (budget, profile, seed, trial length, wall time).
    """

    gaits: tuple[str, ...]
    data: dict
    provenance: Provenance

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

    def final_best(self, method: str = "bo") -> np.ndarray:
        """(G, R) each repetition's best objective after the last evaluation (m/s)."""
        return self.best_so_far(method)[:, :, -1]

    def median_ranking(self) -> list[str]:
        """Gaits by the median over repetitions of their best objective, fastest first (claim 2's ranking)."""
        med = np.median(self.final_best(), axis=1)
        return [self.gaits[k] for k in np.argsort(-med, kind="stable")]


def run(ctx: RunContext, record: bool = True) -> BOWalkResult:
    """Run (or resume) experiment 1 and, with ``record``, write its summary; returns every evaluation."""
    start = time.perf_counter()
    b, seed = ctx.budget, ctx.seed
    config = {"iters": b.walk_iters, "n_initial": b.n_initial, "trial_s": ctx.trial_s, "periodic": list(PERIODIC)}
    blocks = _random_blocks(b.walk_reps)
    # One pool for both methods, longest tasks first: the random blocks, then BO's repetitions.
    tasks = {f"random_{g}_reps{rs[0]:02d}-{rs[-1]:02d}": {"method": "random", "gait": g, **config,
                                                         "rep_seeds": [task_seed(seed, f"random_{g}_rep{r:02d}") for r in rs]}
             for g in NAMED_GAITS for rs in blocks}
    tasks |= {f"bo_{g}_rep{r:02d}": {"method": "bo", "gait": g, **config} for g in NAMED_GAITS for r in range(b.walk_reps)}
    units = {k: b.walk_iters * len(c.get("rep_seeds", [0])) for k, c in tasks.items()}
    out = ctx.run_tasks(tasks, _task, units=units)
    data = {"bo": {f: np.stack([np.stack([out[f"bo_{g}_rep{r:02d}"][f] for r in range(b.walk_reps)]) for g in NAMED_GAITS])
                   for f in ("X",) + FIELDS},
            "random": {f: np.stack([np.concatenate([out[f"random_{g}_reps{rs[0]:02d}-{rs[-1]:02d}"][f] for rs in blocks])
                                    for g in NAMED_GAITS]) for f in ("X",) + FIELDS}}
    result = BOWalkResult(NAMED_GAITS, data, ctx.provenance(start))
    if record:  # a later experiment that only needs these results leaves the summary as it was
        ctx.write_summary(summary(result), [out])
    return result


def claims(result: BOWalkResult) -> list[Claim]:
    """Claims 1 and 2, computed from the evaluations, each with its interval over the repetitions."""
    return [_claim_learned(result), _claim_fastest(result)]


def _claim_learned(result: BOWalkResult) -> Claim:
    """Claim 1: in every gait BO's median best ends within 10% of the best found and 5% above random search.

    The statistic is the worst of the two ratios over the gaits, median / (0.9 × best found) and median /
    (1.05 × random search's median); it holds at ≥ 1. "The best any repetition found" is a maximum over
    the repetitions, so it is held fixed as the reference (see :mod:`hexlib.experiments.claims`); BO's and
    random search's repetitions of every gait are resampled.
    """
    bo, rnd = result.final_best("bo"), result.final_best("random")
    ref = result.best_so_far("bo")[:, :, -1].max(axis=1)  # (G,) the best any BO repetition found
    G, R = bo.shape

    def worst(*idx):
        ratios = [min(np.median(bo[g, idx[g]]) / ((1 - LEARNED_WITHIN) * ref[g]),
                      np.median(bo[g, idx[g]]) / ((1 + BEATS_RANDOM_BY) * np.median(rnd[g, idx[G + g]])))
                  for g in range(G)]
        return min(ratios)

    def smallest_mark(*idx):  # the ratios' denominators: each gait's two marks
        return min(min((1 - LEARNED_WITHIN) * ref[g], (1 + BEATS_RANDOM_BY) * np.median(rnd[g, idx[G + g]]))
                   for g in range(G))

    test = bootstrap_criterion("worst gait's ratio min(median / (0.9 × best found), median / (1.05 × random median))",
                               [R] * G + [rnd.shape[1]] * G, worst, (1.0, np.inf), 1,
                               method=f"percentile bootstrap over BO's and random search's repetitions, "
                                      f"B = 2000, 90%; the best found is a fixed reference", denominator=smallest_mark)
    parts = []
    for g, gait in enumerate(result.gaits):
        med, med_rnd = np.median(bo[g]), np.median(rnd[g])
        parts.append(f"{gait} {1e3 * med:.2f} mm/s (best {1e3 * ref[g]:.2f}, random {1e3 * med_rnd:.2f}; ratio "
                     f"{min(med / ((1 - LEARNED_WITHIN) * ref[g]), med / ((1 + BEATS_RANDOM_BY) * med_rnd)):.2f})")
    n = result.data["bo"]["objective"].shape[2]
    return Claim.of(1, f"median best-so-far after {n} evaluations, {count(R, 'repetition')} per gait, {result.provenance.trial_s:g} s "
                       f"trials [learned = within {LEARNED_WITHIN:.0%} of the best any repetition found and "
                       f"{BEATS_RANDOM_BY:.0%} above random search; ratio ≥ 1]: " + "; ".join(parts), [test])


def _claim_fastest(result: BOWalkResult) -> Claim:
    """Claim 2: wave and ripple are the fastest gaits, at about 1 cm/s.

    Gaits are ranked by the median over repetitions of each repetition's best objective (a maximum over
    repetitions, "the best any found", would be biased under resampling). Tests: the slower of wave and
    ripple over the faster of the other two (holds at ≥ 1), and both within a factor of two of 1 cm/s
    (:data:`ABOUT_1_CM_S`).
    """
    bo = result.final_best("bo")
    G, R = bo.shape
    k = {g: result.gaits.index(g) for g in result.gaits}
    ours, others = [k["wave"], k["ripple"]], [k[g] for g in result.gaits if g not in ("wave", "ripple")]

    def med(idx, g):
        return np.median(bo[g, idx[g]])

    lo, hi = ABOUT_1_CM_S
    tests = [
        bootstrap_criterion("slower of wave and ripple over the faster of tripod and four-two (medians)", [R] * G,
                            lambda *idx: min(med(idx, g) for g in ours) / max(med(idx, g) for g in others), (1.0, np.inf),
                            2, denominator=lambda *idx: max(med(idx, g) for g in others)),
        bootstrap_criterion("slower of wave and ripple, median best", [R] * G, lambda *idx: min(med(idx, g) for g in ours),
                       (lo, np.inf), 2, unit="m/s"),
        bootstrap_criterion("faster of wave and ripple, median best", [R] * G, lambda *idx: max(med(idx, g) for g in ours),
                       (-np.inf, hi), 2, unit="m/s"),
    ]
    medians = np.median(bo, axis=1)
    ranking = " > ".join(f"{g} {1e3 * medians[k[g]]:.2f}" for g in result.median_ranking())
    best = " > ".join(f"{g} {1e3 * result.best(g)['objective_m_s']:.1f}" for g in result.ranking())
    return Claim.of(2, f"ranking by the median over {count(R, 'repetition')} of the best speed − 0.1|Δy|/T (mm/s): "
                       f"{ranking}; best of any repetition: {best} [holds if wave and ripple are the two fastest and "
                       f"both within {1e3 * lo:.0f}–{1e3 * hi:.0f} mm/s, a factor of two about 1 cm/s]", tests)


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
            "best_speed_body_lengths_s": best["speed_m_s"] / result.provenance.body_length_m,
            "median_best_so_far_final_m_s": float(np.median(bo[g, :, -1])),
            "random_median_best_final_m_s": float(np.median(rnd[g, :, -1])),
            "diverged_fraction": float(result.data["bo"]["diverged"][g].mean()),
        }
    return {**result.provenance.summary(), "objective": f"speed_m_s - {DRIFT_PENALTY} * |dy_m| / {result.provenance.trial_s:g} s",
            "gaits": per_gait, "ranking": result.ranking(), "median_ranking": result.median_ranking(),
            "claims": [c.as_dict() for c in claims(result)]}


def best_table(result: BOWalkResult) -> str:
    """Best speed per gait (mm/s and body lengths/s), its objective and θ, and the median over repetitions."""
    head = (f"{'gait':9s} {'speed mm/s':>10s} {'BL/s':>6s} {'obj. mm/s':>9s} {'median mm/s':>11s}   "
            f"θ = [ω rad/s, X rad, R_l, R_r]")
    lines = [head, "-" * (len(head) + 4)]
    medians = np.median(result.final_best(), axis=1)
    for gait in result.ranking():
        b = result.best(gait)
        theta = ", ".join(f"{v:.3f}" for v in b["params"])
        lines.append(f"{gait:9s} {1e3 * b['speed_m_s']:10.2f} {b['speed_m_s'] / result.provenance.body_length_m:6.2f} "
                     f"{1e3 * b['objective_m_s']:9.2f} {1e3 * medians[result.gaits.index(gait)]:11.2f}   [{theta}]")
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
    np.atleast_1d(axes)[0].set_ylabel(f"best speed − 0.1|Δy|/T (mm/s), {result.provenance.trial_s:g} s trials")
    np.atleast_1d(axes)[0].legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    return fig
