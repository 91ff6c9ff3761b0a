"""Experiment 4 (notebook 04): contextual BO of the tripod's uphill speed, the incline as context.

θ = [ω, X, R] (one amplitude for both sides, as the original code; X periodic to the optimisers)
drives the tripod; the context is the incline angle (deg), climbed along +x. The objective is the
uphill speed along the slope — the walking speed, speed − 0.1|Δy|/T (as notebook 01), under hexlib's
objectives, the speed alone under the authors' (their ``incline_obj_f``) — over trials of the profile's
``incline_s`` (5 s under ``authors``, as the authors' ``incline.py``; 1 s under ``robot``).

* **Training**: one cBO (Krause & Ong 2011) over (θ, angle) with the three training inclines 5°, 10°,
  15° taken in turn, 50 evaluations in all, the first 10 a Sobol design (the paper's protocol).
* **Generalisation (Fig. 5)**: ``recommend(angle)`` — the argmax of the posterior mean at that angle —
  evaluated in simulation from 0° to 25° in 1° steps, beside the best speed BO alone finds (30
  evaluations) at a few angles.
* **Transfer (Fig. 6a)**: on inclines the training never saw (12°, 20°), cBO warm-started with the
  training data against BO from scratch, 30 evaluations each.
"""
from __future__ import annotations

import time
from dataclasses import dataclass

import matplotlib.pyplot as plt
import numpy as np

from hexlib.bo import BayesOpt, ContextualBO
from hexlib.experiments.claims import BOOTSTRAP_METHOD, LEVEL, Claim, bootstrap_criterion, bootstrap_interval, count
from hexlib.experiments.common import CBO_KERNEL
from hexlib.experiments.context import Provenance, RunContext
from hexlib.experiments.objectives import SPEED_TEXT, trial_speed, uphill_speed_name
from hexlib.experiments.registry import REGISTRY
from hexlib.experiments.tasks import resumable_loop
from hexlib.gaits import PARAM_BOUNDS
from hexlib.profiles import Profile
from hexlib.sim import evaluate

EXPERIMENT = REGISTRY.of_module(__name__)
NAME = EXPERIMENT.name
GAIT = "tripod"
PARAM_NAMES = ("omega_rad_s", "phase_vh_rad", "amp")
BOUNDS = PARAM_BOUNDS[:3].copy()  # ω, X, and one amplitude R for both sides
PERIODIC = (1,)  # X, a phase
TRAIN_ANGLES_DEG = (5.0, 10.0, 15.0)
TRANSFER_ANGLES_DEG = (12.0, 20.0)
CONTEXT_BOUNDS_DEG = np.array([[0.0, 25.0]])
#: Claim 5 thresholds: the recommendation's speed relative to BO alone at the same angle ...
INTERPOLATION_RATIO = 0.8   # ... between the training inclines
GENERALISATION_RATIO = 0.7  # ... outside them
#: "High speed" on a new incline: 90% of the best any method found there.
TRANSFER_TARGET = 0.9


def tripod_params(theta) -> np.ndarray:
    """[ω, X, R] → the tripod's [ω, X, R_l, R_r] with R_l = R_r = R."""
    theta = np.asarray(theta, dtype=float)
    return np.concatenate([theta[..., :3], theta[..., 2:3]], axis=-1)


def uphill_speed(theta, angle_deg: float, duration: float, profile: Profile) -> tuple[float, dict]:
    """One trial of ``duration`` s on the incline: (objective m/s — the profile's uphill speed,
    :func:`~hexlib.experiments.objectives.uphill_speed_name` —, metrics)."""
    t = evaluate(GAIT, tripod_params(theta), scene="incline", incline_deg=float(angle_deg), duration=duration,
                 profile=profile)
    return trial_speed(t, uphill_speed_name(profile.objectives)), t.metrics()


def _contextual_step(angle_of, config: dict, profile: Profile):
    duration = config["trial_s"]

    def step(cbo, i):
        c = angle_of(i)
        x = cbo.ask(context=[c])
        f, _ = uphill_speed(x, c, duration, profile)
        cbo.tell(x, [c], -f)
        return {"X": x, "C": c, "objective": f}
    return step


def _cbo(config: dict, seed: int) -> ContextualBO:
    return ContextualBO(BOUNDS, CONTEXT_BOUNDS_DEG, n_initial=config["n_initial"], seed=seed, kernel=CBO_KERNEL,
                        periodic=PERIODIC)


def _train_task(config: dict, seed: int, checkpoint, profile: Profile) -> dict:
    rows, cbo = resumable_loop(lambda: _cbo(config, seed),
                               _contextual_step(lambda i: TRAIN_ANGLES_DEG[i % len(TRAIN_ANGLES_DEG)], config, profile),
                               config["iters"], checkpoint)
    rec = np.array([cbo.recommend([a]) for a in config["angles"]])
    rec_speed = np.array([uphill_speed(x, a, config["trial_s"], profile)[0] for x, a in zip(rec, config["angles"])])
    return {**rows, "rec_X": rec, "rec_objective": rec_speed}


def _transfer_task(config: dict, seed: int, checkpoint, profile: Profile) -> dict:
    def make():
        cbo = _cbo(config, seed)
        cbo.tell_many(np.array(config["train_X"]), np.array(config["train_C"])[:, None], -np.array(config["train_y"]))
        return cbo
    rows, _ = resumable_loop(make, _contextual_step(lambda i: config["angle"], config, profile), config["iters"],
                             checkpoint)
    return {"X": rows["X"], "objective": rows["objective"]}


def _bo_task(config: dict, seed: int, checkpoint, profile: Profile) -> dict:
    def step(opt, i):
        x = opt.ask()
        f, _ = uphill_speed(x, config["angle"], config["trial_s"], profile)
        opt.tell(x, -f)
        return {"X": x, "objective": f}
    return resumable_loop(lambda: BayesOpt(BOUNDS, n_initial=config["n_initial"], seed=seed, periodic=PERIODIC), step,
                          config["iters"], checkpoint)[0]


def _after_training_task(config: dict, seed: int, checkpoint, profile: Profile) -> dict:
    return (_transfer_task if "train_X" in config else _bo_task)(config, seed, checkpoint, profile)


@dataclass(frozen=True)
class InclineResult:
    """Everything experiment 4 measured.

    Attributes:
        angles_deg: (A,) angles where the recommendation was evaluated.
        train: field → (R, N) arrays of the training runs (X: (R, N, 3)).
        rec_objective: (R, A) uphill speed of ``recommend(angle)`` of each training run (m/s).
        rec_X: (R, A, 3) the recommended θ.
        transfer: angle → (R, T) uphill speeds of warm-started cBO on that new incline.
        bo: angle → (R, T) uphill speeds of BO from scratch at that angle.
        speed: the uphill speed objective (:data:`~hexlib.experiments.objectives.SPEEDS`).
        provenance: what ran it (budget, profile, seed, trial length, wall time).
    """

    angles_deg: np.ndarray
    train: dict
    rec_objective: np.ndarray
    rec_X: np.ndarray
    transfer: dict
    bo: dict
    speed: str
    provenance: Provenance

    def bo_best(self, angle: float) -> float:
        """Best uphill speed BO alone found at ``angle`` over all repetitions (m/s)."""
        return float(self.bo[angle].max())

    def rec_median(self, angle: float) -> float:
        """Median over training runs of the recommendation's speed at ``angle`` (m/s)."""
        return float(np.median(self.rec_objective[:, list(self.angles_deg).index(angle)]))

    def steepest(self) -> tuple[float, np.ndarray]:
        """The steepest angle where the median recommendation still climbs, and a θ that does."""
        med = np.median(self.rec_objective, axis=0)
        k = int(np.flatnonzero(med > 0)[-1]) if (med > 0).any() else 0
        r = int(np.argmax(self.rec_objective[:, k]))
        return float(self.angles_deg[k]), self.rec_X[r, k]

    def transfer_target(self, angle: float) -> float:
        """"High speed" on a new incline: :data:`TRANSFER_TARGET` × the best any method found there (m/s)."""
        return float(TRANSFER_TARGET * max(self.transfer[angle].max(), self.bo[angle].max()))

    def evaluations_to_reach(self, angle: float, reps: dict | None = None) -> tuple[float, dict[str, int | None]]:
        """Target speed at a new incline and, per method, evaluations until the median best-so-far reaches it.

        Args:
            angle: one of :data:`TRANSFER_ANGLES_DEG`.
            reps: method → indices of the repetitions to use (a bootstrap resample); None: all.
        """
        runs = {"cBO (warm start)": self.transfer[angle], "BO (scratch)": self.bo[angle]}
        target = self.transfer_target(angle)
        out = {}
        for name, r in runs.items():
            r = r if reps is None else r[reps[name]]
            med = np.median(np.maximum.accumulate(r, axis=1), axis=0)
            hit = np.flatnonzero(med >= target)
            out[name] = int(hit[0]) + 1 if hit.size else None
        return target, out


def run(ctx: RunContext) -> InclineResult:
    """Run (or resume) experiment 4 and write its summary."""
    start = time.perf_counter()
    b = ctx.budget
    angles = [float(a) for a in b.incline_angles_deg]
    base = {"n_initial": b.n_initial, "trial_s": ctx.trial_s}
    train_tasks = {f"train_rep{r:02d}": {**base, "iters": b.incline_train_iters, "angles": angles}
                   for r in range(b.incline_reps)}
    train = ctx.run_tasks(train_tasks, _train_task, units=b.incline_train_iters + len(angles), desc=f"{NAME} training")
    transfer_tasks = {f"transfer_{a:g}deg_rep{r:02d}": {
        **base, "iters": b.incline_transfer_iters, "angle": a, "train_X": train[f"train_rep{r:02d}"]["X"].tolist(),
        "train_C": train[f"train_rep{r:02d}"]["C"].tolist(), "train_y": train[f"train_rep{r:02d}"]["objective"].tolist()}
        for a in TRANSFER_ANGLES_DEG for r in range(b.incline_reps)}
    bo_angles = sorted(set(b.incline_bo_angles_deg) | set(TRANSFER_ANGLES_DEG))
    bo_tasks = {f"bo_{a:g}deg_rep{r:02d}": {**base, "iters": b.incline_transfer_iters, "angle": a}
                for a in bo_angles for r in range(b.incline_reps)}
    # The transfer and BO-alone runs in one pool, so both cores stay busy to the end.
    both = ctx.run_tasks({**transfer_tasks, **bo_tasks}, _after_training_task, units=b.incline_transfer_iters,
                         desc=f"{NAME} transfer and BO alone")
    reps = range(b.incline_reps)
    result = InclineResult(
        angles_deg=np.array(angles),
        train={f: np.stack([train[f"train_rep{r:02d}"][f] for r in reps]) for f in ("X", "C", "objective")},
        rec_objective=np.stack([train[f"train_rep{r:02d}"]["rec_objective"] for r in reps]),
        rec_X=np.stack([train[f"train_rep{r:02d}"]["rec_X"] for r in reps]),
        transfer={a: np.stack([both[f"transfer_{a:g}deg_rep{r:02d}"]["objective"] for r in reps]) for a in TRANSFER_ANGLES_DEG},
        bo={a: np.stack([both[f"bo_{a:g}deg_rep{r:02d}"]["objective"] for r in reps]) for a in bo_angles},
        speed=uphill_speed_name(ctx.profile.objectives), provenance=ctx.provenance(start))
    ctx.write_summary(summary(result), [train, both])
    return result


def bo_rep_best(result: InclineResult, angle: float) -> np.ndarray:
    """(R,) each repetition's best uphill speed of BO alone at ``angle`` (m/s)."""
    return result.bo[angle].max(axis=1)


def _margin(result: InclineResult, angles: list[float], keep: float, i_rec, i_bo) -> float:
    """The worst angle's median recommendation minus ``keep`` × BO alone's median best there (m/s), over the
    training runs ``i_rec`` and each angle's BO runs ``i_bo[k]``."""
    k = {a: list(result.angles_deg).index(a) for a in angles}
    return min(float(np.median(result.rec_objective[i_rec, k[a]])) - keep * float(np.median(bo_rep_best(result, a)[i])) for a, i in
               zip(angles, i_bo))


def compared_angles(result: InclineResult) -> tuple[list[float], list[float]]:
    """The angles where both the recommendation and BO alone were evaluated: between the training inclines, outside."""
    lo, hi = min(TRAIN_ANGLES_DEG), max(TRAIN_ANGLES_DEG)
    both = sorted(a for a in result.bo if a in result.angles_deg)
    return [a for a in both if lo <= a <= hi], [a for a in both if not lo <= a <= hi]


def speeds_text(result: InclineResult, angles: list[float]) -> str:
    """Per angle: the median recommendation and BO alone's median best (mm/s) with their intervals, their ratio
    where BO alone's interval lies above zero, and "neither climbs" where neither interval reaches above zero."""
    R = result.rec_objective.shape[0]
    parts = []
    for a in angles:
        j = list(result.angles_deg).index(a)
        rec, bo = result.rec_objective[:, j], bo_rep_best(result, a)
        i_rec = bootstrap_interval([R], lambda i: np.median(rec[i]), 5, f"recommendation at {a:g}°")
        i_bo = bootstrap_interval([len(bo)], lambda i: np.median(bo[i]), 5, f"BO alone at {a:g}°")
        text = (f"{a:g}°: cBO {1e3 * np.median(rec):.2f} [{1e3 * i_rec[0]:.2f}, {1e3 * i_rec[1]:.2f}], BO alone "
                f"{1e3 * np.median(bo):.2f} [{1e3 * i_bo[0]:.2f}, {1e3 * i_bo[1]:.2f}] mm/s")
        if i_bo[0] > 0:
            ratio = bootstrap_interval([R, len(bo)], lambda i, k: np.median(rec[i]) / np.median(bo[k]), 5,
                                       f"ratio at {a:g}°")
            text += f" ({100 * np.median(rec) / np.median(bo):.0f}% [{100 * ratio[0]:.0f}%, {100 * ratio[1]:.0f}%])"
        elif i_rec[1] <= 0 and i_bo[1] <= 0:
            text += ": neither climbs"
        parts.append(text)
    return "; ".join(parts)


def claims(result: InclineResult) -> list[Claim]:
    """Claim 5: interpolation, generalisation and transfer, each a test with a bootstrap interval.

    Interpolation and generalisation, in m/s: the worst angle's median recommendation (over the training runs)
    minus 80% (between the training inclines) or 70% (outside) of BO alone's median best there (over its runs),
    both resampled; each holds at ≥ 0. It asks what the paper's "high speed" asks of a ratio, without dividing
    by a speed that may be zero where nothing climbs. Transfer, per new incline: BO's evaluations until its median
    best-so-far reaches 90% of the best found there minus cBO's ("never" counts as one more than the budget);
    it holds at ≥ 1 (cBO strictly faster). The transfer runs and BO's runs are resampled.
    """
    inter, extra = compared_angles(result)
    lo, hi = min(TRAIN_ANGLES_DEG), max(TRAIN_ANGLES_DEG)
    R = result.rec_objective.shape[0]
    method = BOOTSTRAP_METHOD + "; the training runs and each angle's BO runs resampled"
    tests = []
    for angles, keep, where in ((inter, INTERPOLATION_RATIO, f"between {lo:g}° and {hi:g}°"),
                                (extra, GENERALISATION_RATIO, "outside")):
        if angles:
            tests.append(bootstrap_criterion(
                f"worst angle {where} ({', '.join(f'{a:g}°' for a in angles)}): median recommendation − "
                f"{100 * keep:.0f}% of BO alone's median best", [R] + [len(result.bo[a]) for a in angles],
                lambda i, *i_bo, angles=angles, keep=keep: _margin(result, angles, keep, i, i_bo), (0.0, np.inf), 5,
                unit="m/s", method=method))
    transfer = []
    for a in TRANSFER_ANGLES_DEG:
        target, n = result.evaluations_to_reach(a)
        never = result.transfer[a].shape[1] + 1

        def faster(i_c, i_b, a=a, never=never):
            m = result.evaluations_to_reach(a, {"cBO (warm start)": i_c, "BO (scratch)": i_b})[1]
            return (m["BO (scratch)"] or never) - (m["cBO (warm start)"] or never)

        tests.append(bootstrap_criterion(f"{a:g}°: BO's evaluations to 90% minus cBO's",
                                         [len(result.transfer[a]), len(result.bo[a])], faster, (1.0, np.inf), 5,
                                         method=BOOTSTRAP_METHOD + "; the target is a fixed reference"))
        c, s = n["cBO (warm start)"], n["BO (scratch)"]
        says = {k: f"{v} evaluation{'s' if v > 1 else ''}" if v else "never" for k, v in (("cBO", c), ("BO", s))}
        transfer.append(f"{a:g}° (target {1e3 * target:.2f} mm/s): cBO {says['cBO']}, BO {says['BO']}")
    words = speeds_text(result, inter + extra)
    if not inter:  # no BO-alone run between the training inclines: interpolation is not measured
        words += f"{'; ' if words else ''}no comparison between {lo:g}° and {hi:g}°"
        tests.append(bootstrap_criterion("interpolation not measured", [1], lambda i: np.nan, (0.0, np.inf), 5))
    return [Claim.of(5, f"{count(R, 'training run')}, {result.provenance.trial_s:g} s trials: uphill speed of "
                        f"recommend(angle), median over training runs, beside the median of BO alone's best "
                        f"({100 * LEVEL:.0f}% intervals): {words} [holds if the recommendation keeps "
                        f"{100 * INTERPOLATION_RATIO:.0f}% of BO alone's speed between {lo:g}° and {hi:g}° and "
                        f"{100 * GENERALISATION_RATIO:.0f}% outside, as margins in mm/s, and cBO reaches "
                        f"{100 * TRANSFER_TARGET:.0f}% of the best speed found sooner than BO on each new incline]. "
                        f"Evaluations until the median best-so-far reaches {100 * TRANSFER_TARGET:.0f}% of the best speed "
                        f"found: " + "; ".join(transfer), tests)]


def summary(result: InclineResult) -> dict:
    """Headline figures and the claim."""
    steepest, theta = result.steepest()
    return {**result.provenance.summary(), "gait": GAIT, "params": list(PARAM_NAMES),
            "objective": "uphill " + SPEED_TEXT[result.speed].replace("T", f"{result.provenance.trial_s:g} s"),
            "recommendation_speed_m_s": {f"{a:g}": result.rec_median(a) for a in result.angles_deg},
            "bo_alone_best_speed_m_s": {f"{a:g}": result.bo_best(a) for a in result.bo},
            "bo_alone_median_best_speed_m_s": {f"{a:g}": float(np.median(bo_rep_best(result, a))) for a in result.bo},
            "transfer": {f"{a:g}": dict(zip(("target_speed_m_s", "evaluations"), result.evaluations_to_reach(a)))
                         for a in TRANSFER_ANGLES_DEG},
            "steepest_climbed_deg": steepest, "steepest_params": dict(zip(PARAM_NAMES, theta.tolist())),
            "claims": [c.as_dict() for c in claims(result)]}


def plot_generalisation(result: InclineResult, ax=None):
    """Fig. 5: the recommendation's uphill speed over the angle, beside BO alone; training angles marked."""
    if ax is None:
        _, ax = plt.subplots(figsize=(6.5, 3.8))
    a = result.angles_deg
    rec = 1e3 * result.rec_objective
    ax.plot(a, np.median(rec, axis=0), "-o", ms=3, color="C0", label="cBO recommend(angle), median")
    ax.fill_between(a, np.percentile(rec, 25, axis=0), np.percentile(rec, 75, axis=0), color="C0", alpha=0.25,
                    label="25–75th percentile")
    bo_a = sorted(result.bo)
    ax.plot(bo_a, [1e3 * result.bo_best(x) for x in bo_a], "s", color="C3", label="BO alone at that angle (best)")
    for t in TRAIN_ANGLES_DEG:
        ax.axvline(t, color="k", ls=":", lw=1)
    ax.set_xlabel("incline (deg); dotted: training inclines")
    ax.set_ylabel(f"uphill speed − 0.1|Δy|/T (mm/s), {result.provenance.trial_s:g} s trials")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title("generalisation of cBO over inclines")
    return ax


def plot_transfer(result: InclineResult):
    """Fig. 6a: best-so-far on each new incline, warm-started cBO vs BO from scratch (median, 25–75%)."""
    fig, axes = plt.subplots(1, len(TRANSFER_ANGLES_DEG), figsize=(4 * len(TRANSFER_ANGLES_DEG), 3.2), sharey=True)
    for ax, a in zip(np.atleast_1d(axes), TRANSFER_ANGLES_DEG):
        for runs, name, colour in ((result.transfer[a], "cBO, warm start", "C0"), (result.bo[a], "BO, from scratch", "C3")):
            best = 1e3 * np.maximum.accumulate(runs, axis=1)
            it = np.arange(1, best.shape[1] + 1)
            ax.plot(it, np.median(best, axis=0), color=colour, label=name)
            ax.fill_between(it, np.percentile(best, 25, axis=0), np.percentile(best, 75, axis=0), color=colour, alpha=0.2)
        ax.set_title(f"new incline {a:g}°")
        ax.set_xlabel("evaluation")
        ax.grid(alpha=0.3)
    np.atleast_1d(axes)[0].set_ylabel("best uphill speed (mm/s)")
    np.atleast_1d(axes)[0].legend(fontsize=8)
    fig.tight_layout()
    return fig
