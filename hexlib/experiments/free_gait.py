"""Experiment 3 (notebook 03): discovering gaits without predefined leg phases.

ParEGO searches all eight parameters of the free gait — ω, X and the six leg phases g_FL … g_FR in
[0, 2π) — for fast walking at low energy. Curved paths are penalised, as in the paper: under hexlib's
objectives the speed objective is ``straight_speed`` = speed − 0.1|Δy|/T − 0.01 m/s per rad/s of turning
rate, so a gait that circles cannot win on speed; under the authors' (their ``discovery.py``) it is the
walking speed, whose 0.1|Δy| is the only penalty of a curved path (:mod:`hexlib.experiments.objectives`).

Budget: the paper does not state one (the original code allowed up to 1250 evaluations). We use
3 repetitions × 300 evaluations: 300 is six times the 50 evaluations the 4-parameter searches got,
for twice the dimensions.

The comparison (Fig. 4, claim 4) is against the nature-inspired gaits' best evaluations from
notebooks 01 (BO for speed) and 02 (ParEGO), scored with the same speed objective. Claim 4 is
decided by medians over repetitions: each free-gait repetition's fastest gait against each BO
repetition's of notebook 01, with a bootstrap interval over both.
"""
from __future__ import annotations

import time
from dataclasses import dataclass

import matplotlib.pyplot as plt
import numpy as np

from hexlib.experiments import bo_walk, parego_fronts
from hexlib.experiments.claims import Claim, bootstrap_criterion, count
from hexlib.experiments.context import Provenance, RunContext
from hexlib.experiments.mo_search import FIELDS, front, parego_task
from hexlib.experiments.objectives import ENERGY_FIELD, ENERGY_TEXT, SPEED_TEXT, SPEEDS, energy_unit, free_gait_speed
from hexlib.experiments.registry import REGISTRY
from hexlib.gaits import FREE_GAIT, FREE_PARAM_NAMES, GAITS, NAMED_GAITS

EXPERIMENT = REGISTRY.of_module(__name__)
NAME = EXPERIMENT.name
#: Each speed objective in the claim's words.
SPEED_WORDS = {"straight": "straight speed − 0.1|Δy|/T − 0.01 m/s per rad/s of turning",
               "walking": "speed − 0.1|Δy|/T, the authors' objective"}
#: "Almost 50%": the free gait must beat the fastest nature-inspired gait by at least this much.
CLAIM_MARGIN = 0.40


@dataclass(frozen=True)
class FreeGaitResult:
    """Every free-gait evaluation, plus the named gaits' best points to compare with.

    Attributes:
        data: field → (R, N) array (X: (R, N, 8)).
        named_best: gait → {"speed_m_s", "energy_j", "params", "source"}: each named gait's fastest
            evaluation in notebooks 01 and 02, by the same speed, with its energy objective.
        named_reps: gait → (R,) each BO repetition's fastest speed in notebook 01 (m/s).
        speed: the speed objective (:data:`~hexlib.experiments.objectives.SPEEDS`): "straight" or "walking".
        energy: the field of ``data`` that is the energy objective.
        provenance: what ran it (budget, profile, seed, trial length, wall time).
    """

    data: dict
    named_best: dict
    named_reps: dict
    speed: str
    energy: str
    provenance: Provenance

    def points(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Pooled over repetitions: the speed objective (m/s), the energy objective (J), θ (n x 8)."""
        return (SPEEDS[self.speed](self.data, self.provenance.trial_s).reshape(-1), self.data[self.energy].reshape(-1),
                self.data["X"].reshape(-1, len(FREE_PARAM_NAMES)))

    def rep_fastest(self) -> np.ndarray:
        """(R,) each free-gait repetition's fastest speed (m/s)."""
        return SPEEDS[self.speed](self.data, self.provenance.trial_s).max(axis=1)

    def front(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The pooled Pareto front, sorted by speed."""
        s, e, x = self.points()
        i = front(s, e)
        return s[i], e[i], x[i]

    def fastest(self) -> dict:
        """The fastest discovered gait: θ, speed, energy."""
        s, e, x = self.points()
        k = int(np.argmax(s))
        return {"params": x[k], "speed_m_s": float(s[k]), "energy_j": float(e[k])}

    def fastest_named(self) -> tuple[str, dict]:
        """The fastest nature-inspired gait and its best point."""
        gait = max(self.named_best, key=lambda g: self.named_best[g]["speed_m_s"])
        return gait, self.named_best[gait]


def leg_phase_distance(phases, gait: str) -> float:
    """Mean absolute difference (rad) between leg phase patterns, both taken relative to FL."""
    a = np.asarray(phases) - phases[0]
    g = np.asarray(GAITS[gait].leg_phases)
    d = (a - (g - g[0]) + np.pi) % (2 * np.pi) - np.pi
    return float(np.mean(np.abs(d)))


def _named_reps(walk: bo_walk.BOWalkResult, speed: str) -> dict:
    """gait → (R,) each BO repetition's fastest ``speed`` in notebook 01 (m/s)."""
    d = walk.data["bo"]
    return {gait: SPEEDS[speed]({k: d[k][g] for k in ("speed_m_s", "dy_m", "heading_change_rad")},
                                walk.provenance.trial_s).max(axis=1)
            for g, gait in enumerate(walk.gaits)}


def _named_best(walk: bo_walk.BOWalkResult, fronts: parego_fronts.FrontsResult, speed: str, energy: str) -> dict:
    out = {}
    for gait in NAMED_GAITS:
        candidates = []
        for source, d, g, T in ((bo_walk.NAME, walk.data["bo"], walk.gaits.index(gait), walk.provenance.trial_s),
                                (parego_fronts.NAME, fronts.data, fronts.gaits.index(gait), fronts.provenance.trial_s)):
            s = SPEEDS[speed]({k: d[k][g] for k in ("speed_m_s", "dy_m", "heading_change_rad")}, T).reshape(-1)
            k = int(np.argmax(s))
            candidates.append({"speed_m_s": float(s[k]), "energy_j": float(d[energy][g].reshape(-1)[k]),
                               "params": d["X"][g].reshape(-1, 4)[k].tolist(), "source": source})
        out[gait] = max(candidates, key=lambda c: c["speed_m_s"])
    return out


def run(ctx: RunContext) -> FreeGaitResult:
    """Run (or resume) experiment 3 — and 01/02 if their results are missing — and write its summary."""
    start = time.perf_counter()
    speed, energy = free_gait_speed(ctx.profile.objectives), ENERGY_FIELD[ctx.profile.objectives]
    walk = bo_walk.run(ctx.of(bo_walk.EXPERIMENT), record=False)
    named = _named_best(walk, parego_fronts.run(ctx.of(parego_fronts.EXPERIMENT), record=False), speed, energy)
    b = ctx.budget
    config = {"gait": FREE_GAIT, "iters": b.free_iters, "n_initial": b.n_initial, "speed": speed, "energy": energy,
              "trial_s": ctx.trial_s}
    tasks = {f"free_rep{r:02d}": config for r in range(b.free_reps)}
    out = ctx.run_tasks(tasks, parego_task, units=b.free_iters)
    data = {f: np.stack([out[k][f] for k in tasks]) for f in ("X",) + FIELDS}
    result = FreeGaitResult(data, named, _named_reps(walk, speed), speed, energy, ctx.provenance(start))
    ctx.write_summary(summary(result), [out])
    return result


def claims(result: FreeGaitResult) -> list[Claim]:
    """Claim 4: the median free-gait repetition's fastest gait over the fastest named gait's median BO repetition.

    Both are medians over repetitions of each repetition's fastest gait (by the speed objective), so the bootstrap
    resamples the free-gait repetitions and notebook 01's BO repetitions of every named gait; the fastest
    named gait is chosen again in each resample. It holds at a gain ≥ :data:`CLAIM_MARGIN`.
    """
    free_reps = result.rep_fastest()
    named = [result.named_reps[g] for g in NAMED_GAITS]

    def gain(i_free, *i_named):
        best = max(np.median(r[i]) for r, i in zip(named, i_named))
        return np.median(free_reps[i_free]) / best - 1 if best > 0 else np.inf

    test = bootstrap_criterion("gain of the median free-gait repetition over the fastest named gait's median",
                               [len(free_reps)] + [len(r) for r in named], gain, (CLAIM_MARGIN, np.inf), 4, unit="%",
                               denominator=lambda i_free, *i_named: max(np.median(r[i]) for r, i in zip(named, i_named)))
    medians = {g: float(np.median(r)) for g, r in zip(NAMED_GAITS, named)}
    top = max(medians, key=medians.get)
    free = result.fastest()
    gait, best = result.fastest_named()
    best_gain = free["speed_m_s"] / best["speed_m_s"] - 1 if best["speed_m_s"] > 0 else np.inf
    return [Claim.of(4, f"median over {count(len(free_reps), 'free-gait repetition')} of the fastest gait "
                        f"{1e3 * np.median(free_reps):.2f} mm/s vs the fastest named gait, {top}, median over "
                        f"{count(len(named[0]), 'BO repetition')} {1e3 * medians[top]:.2f} mm/s ({result.provenance.trial_s:g} s "
                        f"trials, {SPEED_WORDS[result.speed]}): {100 * test.statistic:+.0f}% "
                        f"[holds if ≥ +{100 * CLAIM_MARGIN:.0f}%]; best of any run: free {1e3 * free['speed_m_s']:.2f} vs "
                        f"{gait} {1e3 * best['speed_m_s']:.2f} mm/s (from {best['source']}), {100 * best_gain:+.0f}%",
                     [test])]


def summary(result: FreeGaitResult) -> dict:
    """Headline figures, the front, the fastest gait and the claim."""
    s, e, x = result.front()
    fastest = result.fastest()
    phases = fastest["params"][2:]
    return {**result.provenance.summary(),
            "speed": SPEED_TEXT[result.speed].replace("T", f"{result.provenance.trial_s:g} s"),
            "energy": ENERGY_TEXT[result.energy],
            "free_rep_fastest_m_s": result.rep_fastest().tolist(),
            "named_rep_fastest_m_s": {g: v.tolist() for g, v in result.named_reps.items()},
            "front_speed_m_s": s.tolist(), "front_energy_j": e.tolist(),
            "fastest": {"params": dict(zip(FREE_PARAM_NAMES, fastest["params"].tolist())),
                        "speed_m_s": fastest["speed_m_s"], "energy_j": fastest["energy_j"],
                        "leg_phase_distance_rad": {g: leg_phase_distance(phases, g) for g in NAMED_GAITS}},
            "named_best": result.named_best, "claims": [c.as_dict() for c in claims(result)]}


def phase_table(result: FreeGaitResult) -> str:
    """The fastest free gait's leg phases (relative to FL) beside the named gaits'."""
    from hexlib.gaits import LEGS

    phases = result.fastest()["params"][2:]
    rows = [("free (fastest)", (np.asarray(phases) - phases[0]) % (2 * np.pi), None)]
    rows += [(g, (np.asarray(GAITS[g].leg_phases) - GAITS[g].leg_phases[0]) % (2 * np.pi), leg_phase_distance(phases, g))
             for g in NAMED_GAITS]
    lines = [f"{'gait':15s} " + " ".join(f"{leg:>5s}" for leg in LEGS) + "   distance (rad)"]
    for name, p, d in rows:
        lines.append(f"{name:15s} " + " ".join(f"{v:5.2f}" for v in p) + (f"   {d:.2f}" if d is not None else ""))
    return "\n".join(lines)


def plot_front(result: FreeGaitResult, ax=None):
    """Fig. 4: the free gaits' evaluations and front against each named gait's best point."""
    if ax is None:
        _, ax = plt.subplots(figsize=(6.5, 4.2))
    s, e, _ = result.points()
    fs, fe, _ = result.front()
    scale, unit = energy_unit(float(e.max()))
    ax.scatter(1e3 * s, scale * e, s=6, alpha=0.3, color="C7", label="free gait evaluations")
    ax.step(1e3 * fs, scale * fe, where="post", color="k", lw=2, label="free gait front")
    for k, (gait, best) in enumerate(result.named_best.items()):
        ax.scatter(1e3 * best["speed_m_s"], scale * best["energy_j"], s=80, marker="*", color=f"C{k}",
                   edgecolor="k", zorder=3, label=f"best {gait}")
    ax.set_xlabel({"straight": "straight speed − 0.1|Δy|/T − 0.01|Δψ|/T (mm/s)",
                   "walking": "speed − 0.1|Δy|/T (mm/s)"}[result.speed])
    ax.set_ylabel(f"motor energy ({unit} per {result.provenance.trial_s:g} s trial)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title("free gait discovery vs nature-inspired gaits")
    return ax
