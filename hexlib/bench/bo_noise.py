"""Noisy EI against plain EI under noise: ``python -m hexlib.bench bo --suite noise``.

hexlib's :class:`~hexlib.bo.BayesOpt` with ``acquisition="ei"`` and with
``acquisition="nei"`` on :data:`PROBLEMS`: the suite's two noisy problems and
six more, each observed with Gaussian noise of a size that matters near its
optimum. The score of a run is the true (noise-free) regret at
``recommend()`` after N evaluations (lower is better). For each problem the
table gives each acquisition's median with a 95% bootstrap interval
(``scipy.stats.bootstrap``, percentile), the per-seed wins and losses of nei
against ei with a two-sided sign test, and the median paired difference
nei - ei with its bootstrap interval. Seeds are paired: both acquisitions see
the same noise stream and the same initial design.
"""

from __future__ import annotations

import time

import numpy as np
from scipy.stats import binomtest, bootstrap

from hexlib.bo.testfunctions import Branin, Hartmann3, Hartmann6, Levy, Shekel, StyblinskiTang, Wells

from .bo_suite import Problem

__all__ = ["PROBLEMS", "main"]

#: The noisy problems: the suite's two, then six more (name, function, N, noise sd).
PROBLEMS = [
    Problem("Branin+noise 0.5", "single", Branin, 40, noise_sd=0.5),
    Problem("Hartmann-6+noise 0.1", "single", Hartmann6, 60, noise_sd=0.1),
    Problem("Hartmann-3+noise 0.1", "single", Hartmann3, 40, noise_sd=0.1),
    Problem("Levy-4+noise 0.5", "single", lambda: Levy(4), 50, noise_sd=0.5),
    Problem("Shekel-10+noise 0.5", "single", lambda: Shekel(10), 50, noise_sd=0.5),
    Problem("Styblinski-Tang-6+noise 5", "single", lambda: StyblinskiTang(6), 80, noise_sd=5.0),
    Problem("Wells-3+noise 0.05", "single", lambda: Wells(3, (1.0, 0.93, 0.9, 0.87), 0.12, "gauss", 1, separation=0.3),
            40, noise_sd=0.05),
    Problem("Wells-5+noise 0.05", "single", lambda: Wells(5, (1.0, 0.94, 0.91, 0.88, 0.85), 0.2, "gauss", 2,
                                                           separation=0.3), 60, noise_sd=0.05),
]
ACQUISITIONS = ("ei", "nei")
DEFAULT_SEEDS = 20


def _run(name: str, acquisition: str, seed: int) -> tuple[str, str, int, float]:
    """True regret at recommend() of one run."""
    from threadpoolctl import threadpool_limits

    from .bo_peers import hexlib_single

    p = next(q for q in PROBLEMS if q.name == name)
    f = p.function(seed)
    with threadpool_limits(1):
        value = hexlib_single(f, p.n, seed, noisy=True, acquisition=acquisition)[0]
    return name, acquisition, seed, value - f.optimum_value


def _ci(v: np.ndarray, stat=np.median) -> tuple[float, float]:
    """95% percentile-bootstrap interval of ``stat`` of v (seeded, so the table is reproducible)."""
    res = bootstrap((v,), stat, confidence_level=0.95, n_resamples=2000, method="percentile",
                    random_state=np.random.default_rng(0))
    return float(res.confidence_interval.low), float(res.confidence_interval.high)


def report(scores: dict[tuple[str, str], dict[int, float]], seeds: list[int]) -> None:
    """Print the table for ``scores[(problem, acquisition)][seed]`` (true regret)."""
    print(f"True regret at recommend() after N evaluations, {len(seeds)} paired seeds "
          f"(0-{seeds[-1]}); median [95% bootstrap interval]; W-L: seeds on which nei beats-loses to ei, "
          f"p: two-sided sign test; nei - ei: median paired difference [95% interval]")
    print(f"{'problem':<28}{'N':>4}  {'ei':<30}{'nei':<30}{'W-L':>7}{'p':>7}  {'nei - ei':<30}")
    for p in PROBLEMS:
        if not all((p.name, a) in scores for a in ACQUISITIONS):
            continue
        ei, nei = (np.array([scores[(p.name, a)][s] for s in seeds]) for a in ACQUISITIONS)
        cells = []
        for v in (ei, nei):
            lo, hi = _ci(v)
            cells.append(f"{np.median(v):.3g} [{lo:.3g}, {hi:.3g}]")
        tol = 1e-12 * np.maximum(1.0, np.abs(ei))
        w, l_ = int(np.sum(nei < ei - tol)), int(np.sum(nei > ei + tol))
        pval = binomtest(w, w + l_).pvalue if w + l_ else 1.0
        dlo, dhi = _ci(nei - ei)
        print(f"{p.name:<28}{p.n:>4}  {cells[0]:<30}{cells[1]:<30}{f'{w}-{l_}':>7}{pval:>7.2f}  "
              f"{np.median(nei - ei):.3g} [{dlo:.3g}, {dhi:.3g}]")


def main(seeds: int | None, jobs: int) -> int:
    """Run every problem with both acquisitions; returns 0."""
    from joblib import Parallel, delayed

    t0 = time.perf_counter()
    seed_list = list(range(seeds or DEFAULT_SEEDS))
    work = [(p.name, a, s) for p in PROBLEMS for a in ACQUISITIONS for s in seed_list]
    scores: dict[tuple[str, str], dict[int, float]] = {}
    for name, a, s, v in Parallel(n_jobs=jobs, return_as="generator_unordered")(delayed(_run)(*w) for w in work):
        scores.setdefault((name, a), {})[s] = v
    print()
    report(scores, seed_list)
    print(f"total wall time {time.perf_counter() - t0:.0f} s")
    return 0
