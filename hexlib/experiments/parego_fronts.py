"""Experiment 2 (notebook 02): ParEGO speed–energy fronts of the four gaits.

For each gait, ParEGO searches θ = [ω, X, R_l, R_r] for fast walking (speed − 0.1|Δy|/T, as notebook 01)
at low motor energy (∫Σ|τ·q̇| dt over the trial: the profile's ``fronts_s``, 20 s under ``authors`` as
the authors' ``discovery.py``, 1 s under ``robot``). The paper ran one 50-iteration search per gait
(Fig. 3); we repeat it to show the spread, and pool each gait's repetitions for its front.

Which gait is preferable at which speed: for a speed v, the gait whose evaluations reach v with the
least energy *dominates* at v. The paper: tripod below about 0.6 cm/s, ripple above.
"""
from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass

import matplotlib.pyplot as plt
import numpy as np

from hexlib.bo import hypervolume
from hexlib.experiments.claims import BOOTSTRAP_METHOD, Claim, bootstrap_criterion, count
from hexlib.experiments.context import Provenance, RunContext
from hexlib.experiments.mo_search import FIELDS, energy_to_reach, front, parego_task
from hexlib.experiments.objectives import ENERGY_FIELD, ENERGY_TEXT, SPEED_TEXT, SPEEDS, energy_unit
from hexlib.experiments.registry import REGISTRY
from hexlib.gaits import NAMED_GAITS, param_names

EXPERIMENT = REGISTRY.of_module(__name__)
NAME = EXPERIMENT.name
SPEED = "walking"
#: Speeds (m/s) at which the gaits are compared: from 1 mm/s (below that every gait can idle at
#: almost no energy) to the fastest speed any gait reached, in 0.25 mm/s steps.
SPEED_STEP_M_S = 0.00025
SPEED_FLOOR_M_S = 0.001
#: Claim 3: the gait that should need the least energy at low speeds, and at high speeds.
LOW_GAIT, HIGH_GAIT = "tripod", "ripple"
#: The paper's crossover, 0.6 cm/s, against its top speed of about 1 cm/s.
PAPER_CROSSOVER_RATIO = 0.6
#: Claim 3 holds if the crossover lies within this fraction of the top speed...
CROSSOVER_RANGE = (0.4, 0.8)
#: ...and each gait is the least-energy one on more than this share of the levels on its side.
MAJORITY = 0.5


@dataclass(frozen=True)
class FrontsResult:
    """Every evaluation of experiment 2.

    Attributes:
        gaits: the G gait names.
        data: field → (G, R, N) array (X: (G, R, N, 4)).
        energy: the field of ``data`` that is the energy objective (the profile's objectives:
            :data:`~hexlib.experiments.objectives.ENERGY_FIELD`).
        provenance: what ran it (budget, profile, seed, trial length, wall time).
    """

    gaits: tuple[str, ...]
    data: dict
    energy: str
    provenance: Provenance

    def points(self, gait: str, reps=None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Pooled over repetitions (all, or the indices ``reps``): speed (m/s), energy (J), θ (n x 4)."""
        g = self.gaits.index(gait)
        sel = slice(None) if reps is None else np.asarray(reps)
        speed = SPEEDS[SPEED]({k: v[g][sel] for k, v in self.data.items()}, self.provenance.trial_s).reshape(-1)
        return speed, self.data[self.energy][g][sel].reshape(-1), self.data["X"][g][sel].reshape(-1, 4)

    def front(self, gait: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The pooled Pareto front of ``gait``, sorted by speed: speed, energy, θ."""
        s, e, x = self.points(gait)
        i = front(s, e)
        return s[i], e[i], x[i]

    def reference_point(self) -> np.ndarray:
        """Hypervolume reference in (−speed, energy): zero speed and 1.1 × the largest energy seen."""
        return np.array([0.0, 1.1 * float(self.data[self.energy].max())])

    def hypervolumes(self) -> dict[str, float]:
        """Hypervolume of each gait's pooled front (m/s · J), against :meth:`reference_point`."""
        ref = self.reference_point()
        out = {}
        for gait in self.gaits:
            s, e, _ = self.front(gait)
            pts = np.column_stack([-s, e])
            pts = pts[(pts < ref).all(axis=1)]
            out[gait] = float(hypervolume(pts, ref)) if len(pts) else 0.0
        return out

    def dominance(self, reps: dict | None = None) -> tuple[np.ndarray, list[str | None]]:
        """Speed levels (m/s) and, at each, the gait that reaches it with the least energy.

        Args:
            reps: gait → indices of the repetitions to pool (a bootstrap resample); None: all.
        """
        pts = {g: self.points(g, None if reps is None else reps[g])[:2] for g in self.gaits}
        top = max(p[0].max() for p in pts.values())
        levels = np.arange(SPEED_FLOOR_M_S, top + 1e-12, SPEED_STEP_M_S)
        cost = np.array([energy_to_reach(*pts[g], levels) for g in self.gaits])
        winners = [self.gaits[int(np.argmin(c))] if np.isfinite(c).any() else None for c in cost.T]
        return levels, winners


def segments(levels: np.ndarray, winners: list) -> list[tuple[str, float, float]]:
    """Runs of the same winner: (gait, from speed, to speed)."""
    out = []
    for v, w in zip(levels, winners):
        if out and out[-1][0] == w:
            out[-1] = (w, out[-1][1], v)
        else:
            out.append((w, v, v))
    return out


def run(ctx: RunContext, record: bool = True) -> FrontsResult:
    """Run (or resume) experiment 2 and write its summary."""
    start = time.perf_counter()
    b = ctx.budget
    energy = ENERGY_FIELD[ctx.profile.objectives]
    config = {"iters": b.parego_iters, "n_initial": b.n_initial, "speed": SPEED, "energy": energy, "trial_s": ctx.trial_s}
    tasks = {f"{g}_rep{r:02d}": {"gait": g, **config} for g in NAMED_GAITS for r in range(b.parego_reps)}
    out = ctx.run_tasks(tasks, parego_task, units=b.parego_iters)
    data = {f: np.stack([np.stack([out[f"{g}_rep{r:02d}"][f] for r in range(b.parego_reps)]) for g in NAMED_GAITS])
            for f in ("X",) + FIELDS}
    result = FrontsResult(NAMED_GAITS, data, energy, ctx.provenance(start))
    if record:  # a later experiment that only needs these results leaves the summary as it was
        ctx.write_summary(summary(result), [out])
    return result


@dataclass(frozen=True)
class Crossover:
    """Where the least-energy gait changes from :data:`LOW_GAIT` to :data:`HIGH_GAIT`.

    Attributes:
        speed_m_s: the crossover: the speed level that best splits the levels into the low gait below
            and the high gait from there on (most levels agreeing; the lowest such speed on ties).
        top_m_s: the fastest speed any gait reached.
        low_share: share of the levels below the crossover where the low gait needs the least energy.
        high_share: share of the levels from the crossover on where the high gait does.
    """

    speed_m_s: float
    top_m_s: float
    low_share: float
    high_share: float

    @property
    def ratio(self) -> float:
        """The crossover as a fraction of the top speed."""
        return self.speed_m_s / self.top_m_s

    @property
    def exists(self) -> bool:
        """Whether the least-energy gait changes at all: the low gait wins some level below the split and the high
        gait some level from it on (else the best split is only where the levels run out)."""
        return bool(self.low_share > 0 and self.high_share > 0)

    @property
    def holds(self) -> bool:
        """Claim 3's reading: both gaits dominate their side and the crossover sits where the paper's does."""
        lo, hi = CROSSOVER_RANGE
        return self.low_share > MAJORITY and self.high_share > MAJORITY and lo <= self.ratio <= hi


def crossover(levels: np.ndarray, winners: list, low: str = LOW_GAIT, high: str = HIGH_GAIT) -> Crossover | None:
    """The :class:`Crossover` of a dominance table, or None with fewer than two speed levels."""
    n = len(levels)
    if n < 2:
        return None
    is_low = np.array([w == low for w in winners])
    is_high = np.array([w == high for w in winners])
    low_below = np.concatenate([[0], np.cumsum(is_low)])             # low wins among levels [0, k)
    high_from = np.concatenate([np.cumsum(is_high[::-1])[::-1], [0]])  # high wins among levels [k, n)
    k = 1 + int(np.argmax(low_below[1:n] + high_from[1:n]))  # both sides non-empty
    return Crossover(float(levels[k]), float(levels[-1]), low_below[k] / k, high_from[k] / (n - k))


def claims(result: FrontsResult) -> list[Claim]:
    """Claim 3 from the pooled evaluations: three tests, each with a bootstrap interval over the repetitions.

    The crossover's place (within :data:`CROSSOVER_RANGE` of the top speed) and the two majorities
    (above :data:`MAJORITY`); every gait's ParEGO repetitions are resampled and pooled again. A resample
    without a crossover (fewer than two speed levels) counts against the claim.
    """
    levels, winners = result.dominance()
    segs = segments(levels, winners)
    words = "; ".join(f"{g} {1e3 * a:.2f}–{1e3 * z:.2f}" for g, a, z in segs)
    c = crossover(levels, winners)
    lo, hi = CROSSOVER_RANGE
    R = result.data[result.energy].shape[1]
    rule = (f"[holds if {LOW_GAIT} needs the least energy on most levels below the crossover, {HIGH_GAIT} on most "
            f"from there on, and the crossover lies within {100 * lo:.0f}–{100 * hi:.0f}% of the top speed]")
    memo = {}

    def crossing(idx) -> Crossover | None:
        key = tuple(i.tobytes() for i in idx)
        if key not in memo:
            memo[key] = crossover(*result.dominance(dict(zip(result.gaits, idx))))
        return memo[key]

    def part(f):
        return lambda *idx: (lambda x: -1.0 if x is None else f(x))(crossing(idx))

    sizes = [R] * len(result.gaits)
    above = np.nextafter(MAJORITY, 1.0)
    method = BOOTSTRAP_METHOD + "; each gait's repetitions resampled and pooled"
    cross = bootstrap_criterion("crossover / top speed", sizes, part(lambda x: x.ratio), (lo, hi), 3, unit="%",
                                method=method, stream="crossover", denominator=part(lambda x: x.top_m_s))
    if c is not None and not c.exists:  # no crossover in these data: the split's place is no statistic of one
        cross = dataclasses.replace(cross, statistic=np.nan)
    tests = [cross,
             bootstrap_criterion(f"share of the levels below it where {LOW_GAIT} needs the least energy", sizes,
                            part(lambda x: x.low_share), (above, np.inf), 3, unit="%", method=method, stream="crossover"),
             bootstrap_criterion(f"share from it on where {HIGH_GAIT} does", sizes, part(lambda x: x.high_share),
                            (above, np.inf), 3, unit="%", method=method, stream="crossover")]
    if c is None:
        return [Claim.of(3, f"fewer than two speed levels between {1e3 * SPEED_FLOOR_M_S:.0f} mm/s and the top speed: "
                            f"no crossover {rule}", tests)]
    head = f"{count(R, 'repetition')} per gait pooled, {result.provenance.trial_s:g} s trials: "
    if not c.exists:
        shares = {g: sum(w == g for w in winners) / len(winners) for g in (LOW_GAIT, HIGH_GAIT)}
        return [Claim.of(3, head + f"no crossover: up to the top speed {1e3 * c.top_m_s:.2f} mm/s {LOW_GAIT} needs the "
                                   f"least energy on {100 * shares[LOW_GAIT]:.0f}% of the levels and {HIGH_GAIT} on "
                                   f"{100 * shares[HIGH_GAIT]:.0f}% {rule}. Least-energy gait by speed (mm/s): {words}.",
                         tests)]
    return [Claim.of(3, head + f"crossover at {1e3 * c.speed_m_s:.2f} mm/s = {100 * c.ratio:.0f}% of the top speed "
                               f"{1e3 * c.top_m_s:.2f} mm/s (paper: 0.6 of ~1 cm/s = {100 * PAPER_CROSSOVER_RATIO:.0f}%); "
                               f"{LOW_GAIT} needs the least energy on {100 * c.low_share:.0f}% of the levels below it, "
                               f"{HIGH_GAIT} on {100 * c.high_share:.0f}% from there on {rule}. Least-energy gait by speed "
                               f"(mm/s): {words}.", tests)]


def summary(result: FrontsResult) -> dict:
    """Headline figures, fronts, hypervolumes and the claim."""
    hv = result.hypervolumes()
    gaits = {}
    for gait in result.gaits:
        s, e, x = result.front(gait)
        gaits[gait] = {"front_speed_m_s": s.tolist(), "front_energy_j": e.tolist(),
                       "fastest_params": dict(zip(param_names(gait), x[-1].tolist())), "fastest_speed_m_s": float(s[-1]),
                       "hypervolume_m_s_j": hv[gait]}
    return {**result.provenance.summary(), "speed": SPEED_TEXT[SPEED].replace("T", f"{result.provenance.trial_s:g} s"),
            "energy": ENERGY_TEXT[result.energy],
            "reference_point": {"speed_m_s": 0.0, "energy_j": float(result.reference_point()[1])},
            "gaits": gaits, "claims": [c.as_dict() for c in claims(result)]}


def hypervolume_table(result: FrontsResult) -> str:
    """Hypervolume per gait, in mm/s · µJ (mm/s · J for the scene robot), with the reference point."""
    ref = result.reference_point()
    k, unit = energy_unit(ref[1])
    lines = [f"reference point: speed 0 mm/s, energy {k * ref[1]:.2f} {unit}",
             f"{'gait':9s} {f'hypervolume (mm/s·{unit})':>22s}"]
    for gait, v in sorted(result.hypervolumes().items(), key=lambda kv: -kv[1]):
        lines.append(f"{gait:9s} {1e3 * k * v:22.2f}")
    return "\n".join(lines)


def plot_fronts(result: FrontsResult, ax=None):
    """Fig. 3: every evaluation (dots) and each gait's pooled front (line), speed vs energy."""
    if ax is None:
        _, ax = plt.subplots(figsize=(6.5, 4.2))
    scale, unit = energy_unit(result.reference_point()[1])
    for k, gait in enumerate(result.gaits):
        s, e, _ = result.points(gait)
        fs, fe, _ = result.front(gait)
        ax.scatter(1e3 * s, scale * e, s=6, alpha=0.3, color=f"C{k}")
        ax.step(1e3 * fs, scale * fe, where="post", color=f"C{k}", lw=2, label=gait)
    ax.set_xlabel("speed − 0.1|Δy|/T (mm/s)")
    ax.set_ylabel(f"motor energy ({unit} per {result.provenance.trial_s:g} s trial)")
    ax.set_xlim(left=min(0.0, ax.get_xlim()[0]))
    ax.grid(alpha=0.3)
    ax.legend()
    ax.set_title("speed–energy evaluations and Pareto fronts")
    return ax
