"""The paper's claims, measured: each with its deciding statistic, an interval over the repetitions, and a verdict.

A :class:`Claim` is decided by one or more :class:`Criterion` s. A criterion compares a statistic — computed
from the repetitions of an experiment — with the claim's threshold, which the notebook fixed before
its results existed. Its interval says how far the statistic could move with other repetitions:

* for a continuous statistic, a percentile bootstrap over the repetitions
  (:func:`bootstrap_interval`, :func:`scipy.stats.bootstrap`, B = 2000 seeded resamples, each group of
  repetitions resampled on its own, paired where one repetition yields several numbers);
* for a success rate, the exact binomial interval of Clopper and Pearson
  (:func:`binomial_interval`, :func:`scipy.stats.binomtest`).

Both at :data:`LEVEL` (90%). Following Agarwal et al. (NeurIPS 2021, rliable), with few runs we report
the interval and the number of runs, not a point estimate alone.

**The rule** (:func:`decide`), one for every claim: a criterion *holds* when its interval lies wholly on
the holding side of the threshold, *fails* when it lies wholly on the other side, and is *undecided*
otherwise, or when it rests on fewer than two repetitions. A claim holds when all its criteria hold,
fails when any fails, and is undecided otherwise. This module was written before the results it judges.

A ratio is a statistic only where its denominator cannot reach zero: each criterion that divides records its
denominator with its own interval (``Criterion.denominator``, from the same resamples), and a claim whose
denominator could be zero is stated as a difference instead (claim 5's speeds, in mm/s).

Statistics that are a maximum over repetitions ("the best any repetition found") are biased under a
bootstrap: a resample can only lose the best run. Where a claim's threshold is relative to such a best
value, the best value is a fixed *reference* (the best known value of that landscape, from every
evaluation of the experiment), not resampled; the interval covers the quantity being judged — a median
over repetitions — given that reference. Each claim's ``interval_method`` says how its interval is made.
"""
from __future__ import annotations

import math
import zlib
from dataclasses import dataclass
from typing import Callable, Sequence

import numpy as np

from hexlib.experiments.registry import REGISTRY

#: Confidence level of every interval.
LEVEL = 0.90
#: Bootstrap resamples per interval.
N_RESAMPLES = 2000
#: Seeds every bootstrap (with the claim's number and the criterion's name, so intervals do not depend on order).
BOOTSTRAP_SEED = 2017
VERDICTS = ("holds", "fails", "undecided")
NOT_MEASURED = "not measured"

#: The paper's claims, in our words, numbered in the order the notebooks measure them (declared with the notebook
#: that decides each, :mod:`hexlib.experiments.registry`).
PAPER_CLAIMS = REGISTRY.claims()


def decide(interval: tuple[float, float], region: tuple[float, float], n: int = 2) -> str:
    """The verdict of an interval against the holding region [lo, hi] of a threshold.

    Args:
        interval: (low, high) of the statistic's interval.
        region: (lo, hi) where the claim holds; ±inf for a one-sided threshold.
        n: repetitions behind the interval (fewer than two: no interval, "undecided").

    Returns:
        "holds" (the interval inside the region), "fails" (outside it) or "undecided" (across its edge).
    """
    low, high = interval
    lo, hi = region
    if n < 2 or not (np.isfinite(low) and np.isfinite(high)):
        return "undecided"
    if lo <= low and high <= hi:
        return "holds"
    if high < lo or low > hi:
        return "fails"
    return "undecided"


@dataclass(frozen=True)
class Criterion:
    """One condition of a claim: a statistic against a threshold, with its interval.

    Attributes:
        name: what the statistic is, in words.
        statistic: its value on the repetitions at hand.
        interval: (low, high) at :data:`LEVEL`.
        region: (lo, hi): the claim's side of the threshold (±inf for one-sided thresholds).
        n: repetitions behind the interval (the smallest group's, for several groups).
        method: how the interval was made.
        unit: printed after the numbers ("" for ratios, "%" for fractions shown as percent).
        denominator: for a ratio, (its denominator on all repetitions, and that denominator's interval from
            the same resamples); None for a statistic that divides by nothing that varies.
    """

    name: str
    statistic: float
    interval: tuple[float, float]
    region: tuple[float, float]
    n: int
    method: str
    unit: str = ""
    denominator: tuple[float, tuple[float, float]] | None = None

    @property
    def verdict(self) -> str:
        """holds, fails or undecided (:func:`decide`)."""
        return decide(self.interval, self.region, self.n)

    @property
    def threshold(self) -> str:
        """The holding side of the threshold in words, e.g. "≥ 1" or "within 0.4–0.8"."""
        lo, hi = self.region
        if math.isinf(lo) and math.isinf(hi):
            return "any value"
        if math.isinf(hi):
            return f"≥ {_fmt(lo, self.unit)}"
        if math.isinf(lo):
            return f"≤ {_fmt(hi, self.unit)}"
        return f"within {_fmt(lo, self.unit)}–{_fmt(hi, self.unit)}"

    def margin(self) -> float:
        """How far the interval lies inside the holding region, in units of its width (negative: outside)."""
        lo, hi = self.region
        low, high = self.interval
        width = max(high - low, 1e-12)
        return min(low - lo if np.isfinite(lo) else np.inf, hi - high if np.isfinite(hi) else np.inf) / width

    def text(self) -> str:
        """``name value [low, high] (rule; verdict)``."""
        low, high = self.interval
        return (f"{self.name} {_fmt(self.statistic, self.unit)} [{_fmt(low, self.unit)}, {_fmt(high, self.unit)}] "
                f"(rule {self.threshold}; {self.verdict})")

    def as_dict(self) -> dict:
        """JSON-ready form (an infinite region bound is written as None)."""
        den = None if self.denominator is None else {
            "value": _num(self.denominator[0]), "interval": [_num(v) for v in self.denominator[1]]}
        return {"name": self.name, "statistic": _num(self.statistic), "interval": [_num(v) for v in self.interval],
                "region": [None if math.isinf(v) else float(v) for v in self.region], "threshold": self.threshold,
                "n": int(self.n), "method": self.method, "verdict": self.verdict, "unit": self.unit,
                "denominator": den}


def _num(v: float) -> float | None:
    return float(v) if np.isfinite(v) else None


def _fmt(v: float, unit: str) -> str:
    if not np.isfinite(v):
        return "–"
    if unit == "%":
        return f"{100 * v:.1f}%"
    return f"{v:.3g}{(' ' + unit) if unit else ''}"


@dataclass(frozen=True)
class Claim:
    """One of the paper's claims, measured.

    Attributes:
        number: the claim's number in :data:`PAPER_CLAIMS`.
        paper: what the paper states.
        measured: what we measured, in words and numbers.
        criteria: the conditions that decide it (all must hold).
        notebook: where it is measured.
        note: why a part of the paper's statement is not tested, when one is not.
    """

    number: int
    paper: str
    measured: str
    criteria: tuple[Criterion, ...]
    notebook: str
    note: str = ""

    @classmethod
    def of(cls, number: int, measured: str, criteria: Sequence[Criterion], note: str = "") -> "Claim":
        """Claim ``number`` of :data:`PAPER_CLAIMS` with what we measured and the criteria that decide it."""
        return cls(number, PAPER_CLAIMS[number], measured, tuple(criteria), REGISTRY.of_claim(number).name, note)

    @property
    def verdict(self) -> str:
        """holds when every criterion holds, fails when any fails, else undecided."""
        verdicts = [t.verdict for t in self.criteria]
        if not verdicts:
            return "undecided"
        if "fails" in verdicts:
            return "fails"
        return "holds" if all(v == "holds" for v in verdicts) else "undecided"

    @property
    def holds(self) -> bool:
        """Whether the verdict is "holds"."""
        return self.verdict == "holds"

    @property
    def deciding(self) -> Criterion:
        """The criterion that decides the verdict: the first that fails, else the first undecided (one whose
        statistic exists before one that has none on these data, such as a crossover that did not occur), else
        the holding criterion nearest its threshold."""
        for v in ("fails", "undecided"):
            found = sorted((t for t in self.criteria if t.verdict == v), key=lambda t: not np.isfinite(t.statistic))
            if found and self.verdict == v:
                return found[0]
        return min(self.criteria, key=Criterion.margin)

    def as_dict(self) -> dict:
        """JSON-ready form: the verdict, the deciding statistic with its interval, every criterion, and the text."""
        t = self.deciding
        return {"number": self.number, "paper": self.paper, "notebook": self.notebook, "verdict": self.verdict,
                "statistic": _num(t.statistic), "statistic_name": t.name, "threshold": t.threshold,
                "interval": [_num(v) for v in t.interval], "level": LEVEL, "interval_method": t.method, "n": int(t.n),
                "unit": t.unit, "measured": self.measured, "note": self.note,
                "criteria": [x.as_dict() for x in self.criteria]}


#: How a unit's values are shown: scale and suffix ("m/s" in mm/s, fractions "%" in percent).
DISPLAY_UNITS = {"": (1.0, ""), "%": (100.0, "%"), "m/s": (1e3, " mm/s")}


def statistic_text(statistic, interval=None, unit: str = "", level: float | None = None) -> str:
    """``0.93 [0.88, 1.02]``: a statistic and its interval in display units, "" without a statistic.

    The three numbers share their decimals, enough for two significant digits of the interval's width
    (``1.004 [0.970, 1.030]``, ``79% [47%, 94%]``); a statistic without an interval gets three significant
    digits. With ``level``, the level follows in brackets.
    """
    if statistic is None:
        return ""
    scale, suffix = DISPLAY_UNITS.get(unit or "", (1.0, f" {unit}"))
    if not math.isfinite(float(statistic)):  # a statistic these data do not have (no crossover): its interval alone
        statistic = None
    if interval is None or len(interval) != 2 or None in interval or not all(map(math.isfinite, interval)):
        if statistic is None:
            return "–"
        return f"{scale * float(statistic):.3g}{suffix}" + ("" if interval is None else " (no interval)")
    lo, hi = (scale * float(v) for v in interval)
    width = abs(hi - lo)
    decimals = max(0, 1 - math.floor(math.log10(width))) if width > 0 else 3
    pct = "%" if suffix == "%" else ""
    value = "–" if statistic is None else f"{scale * float(statistic):.{decimals}f}{pct}"
    text = f"{value} [{lo:.{decimals}f}{pct}, {hi:.{decimals}f}{pct}]{'' if pct else suffix}"
    return text + (f" ({100 * float(level):.0f}%)" if level is not None else "")


def count(n: int, noun: str) -> str:
    """``count(1, "repetition")`` → "1 repetition"; ``count(3, "repetition")`` → "3 repetitions"."""
    return f"{n} {noun}{'' if n == 1 else 's'}"


def _rng(number: int, name: str) -> np.random.Generator:
    return np.random.default_rng([BOOTSTRAP_SEED, number, zlib.crc32(name.encode())])


BOOTSTRAP_METHOD = f"percentile bootstrap over repetitions, B = {N_RESAMPLES}, {LEVEL:.0%}"


def bootstrap_interval(sizes: Sequence[int], statistic: Callable[..., float], claim: int, stream: str
                       ) -> tuple[float, float]:
    """Percentile bootstrap interval of ``statistic`` over independent groups of repetitions.

    Each group (of ``sizes[k]`` repetitions) is resampled with replacement on its own; paired quantities
    (several numbers from one repetition) belong to one group and are indexed together.

    Args:
        sizes: repetitions per group.
        statistic: ``statistic(idx_0, idx_1, ...)`` → float, given integer index arrays into each group.
        claim, stream: seed the resampling (with :data:`BOOTSTRAP_SEED`): criteria of one claim that share a
            stream see the same resamples.

    Returns:
        (low, high) at :data:`LEVEL`; (nan, nan) when a group has fewer than two repetitions.
    """
    from scipy.stats import bootstrap

    if min(sizes) < 2:
        return (np.nan, np.nan)
    data = tuple(np.arange(n, dtype=float) for n in sizes)
    res = bootstrap(data, lambda *idx: float(statistic(*(i.astype(int) for i in idx))), n_resamples=N_RESAMPLES,
                    confidence_level=LEVEL, method="percentile", vectorized=False, paired=False,
                    random_state=_rng(claim, stream))
    low, high = res.confidence_interval
    return float(low), float(high)


def bootstrap_criterion(name: str, sizes: Sequence[int], statistic: Callable[..., float], region: tuple[float, float],
                        claim: int, unit: str = "", method: str = BOOTSTRAP_METHOD, stream: str | None = None,
                        denominator: Callable[..., float] | None = None) -> Criterion:
    """A :class:`Criterion` of ``statistic`` (evaluated on all repetitions) with its bootstrap interval.

    Args:
        name: what the statistic is.
        sizes, statistic: as :func:`bootstrap_interval`.
        region: the holding side of the threshold.
        claim: the claim's number (seeds the resampling).
        unit, method: as :class:`Criterion`.
        stream: seeds the resampling with the claim (default: ``name``).
        denominator: for a ratio, its denominator as a function of the same index arrays: recorded with its
            interval over the same resamples (``Criterion.denominator``).
    """
    full = [np.arange(n) for n in sizes]
    stream = stream or name
    den = None
    if denominator is not None:
        den = (float(denominator(*full)), bootstrap_interval(sizes, denominator, claim, stream))
    return Criterion(name, float(statistic(*full)), bootstrap_interval(sizes, statistic, claim, stream), region,
                     int(min(sizes)), method, unit, den)


def binomial_interval(successes: int, trials: int) -> tuple[float, float]:
    """Exact (Clopper–Pearson) interval of a success rate at :data:`LEVEL`; (nan, nan) with no trials."""
    from scipy.stats import binomtest

    if trials < 1:
        return (np.nan, np.nan)
    ci = binomtest(int(successes), int(trials)).proportion_ci(confidence_level=LEVEL, method="exact")
    return float(ci.low), float(ci.high)


def binomial_criterion(name: str, successes: int, trials: int, region: tuple[float, float]) -> Criterion:
    """A :class:`Criterion` of a success rate with its exact binomial interval."""
    rate = successes / trials if trials else np.nan
    return Criterion(name, rate, binomial_interval(successes, trials), region, int(trials),
                f"exact binomial (Clopper–Pearson), {LEVEL:.0%}, {successes} of {trials}", "%")


def claims_table(claims: list[Claim]) -> str:
    """A plain-text table: claim, paper, verdict with its deciding statistic and interval, measured."""
    lines = []
    for c in claims:
        t = c.deciding
        lines += [f"Claim {c.number} [{c.verdict}]", f"  paper:    {c.paper}",
                  f"  decided by: {t.text()}; n = {t.n}, {t.method}",
                  f"  measured: {c.measured}"]
        if c.note:
            lines.append(f"  note:     {c.note}")
    return "\n".join(lines)



def undecided_notebooks(claims_doc: dict, profile: str) -> list[str]:
    """The notebooks (e.g. "01_bo_walk") whose claims a claims.json leaves undecided under ``profile``: what the
    ``decisive`` budget reruns with more repetitions."""
    out = []
    for c in claims_doc.get("claims", []):
        cell = c.get("profiles", {}).get(profile, {})
        if cell.get("verdict") == "undecided" and c["notebook"] not in out:
            out.append(c["notebook"])
    return sorted(out)
