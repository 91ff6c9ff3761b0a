"""Starting designs compared: ``python -m hexlib.bench bo --suite design`` (issue 28, item 2).

hexlib's default design (the first ``n_initial`` points of a scrambled Sobol sequence) against a maximin
Latin hypercube (the one with the largest smallest pairwise distance among :data:`LHS_DRAWS` drawn from the
run's seed), by the regret that follows on :data:`PROBLEMS` (hexlib's defaults; ``acquisition="nei"`` and
the true value at ``recommend()`` under noise), and by how much of the box each design covers. The rule that
decided the default is :data:`RULE`, fixed before the runs.
"""

from __future__ import annotations

import time

import numpy as np
from scipy.spatial.distance import cdist, pdist
from scipy.stats import qmc

from hexlib.bo.optimize import sobol

from .bo_suite import problem

__all__ = ["PROBLEMS", "RULE", "lhs_maximin", "main"]

PROBLEMS = ("Shekel-10", "Wells-3", "Cauchy-wells-4", "Shekel-5", "Perm-4 (beta 10)", "Levy-4", "Hartmann-4+noise 0.05")
LHS_DRAWS = 32
RULE = ("the Latin hypercube replaces the Sobol design only if its median regret is lower on at least 5 of the "
        f"{len(PROBLEMS)} problems and it ends no more runs in a side basin in total")
DESIGNS = ("sobol", "lhs")


def lhs_maximin(n: int, d: int, seed: int) -> np.ndarray:
    """The maximin one of :data:`LHS_DRAWS` Latin hypercubes of n points in [0, 1)^d drawn from ``seed``, (n x d)."""
    rng = np.random.default_rng(seed)
    best = None
    for _ in range(LHS_DRAWS):
        D = qmc.LatinHypercube(d, rng=int(rng.integers(2**63 - 1))).random(n)
        score = pdist(D).min()
        if best is None or score > best[0]:
            best = (score, D)
    return best[1]


def _run(name: str, design: str, seed: int) -> tuple[str, str, int, float]:
    """(problem, design, seed, regret) of one hexlib run."""
    from threadpoolctl import threadpool_limits

    from hexlib.bo import BayesOpt

    p = problem(name)
    f = p.function(seed)
    with threadpool_limits(1):
        opt = BayesOpt(f.bounds, seed=seed, periodic=p.periodic, **({"acquisition": "nei"} if p.noise_sd else {}))
        if design == "lhs":
            opt.design_ = lhs_maximin(opt.n_initial, opt.dim, seed)
        res = opt.minimize(lambda x: float(f(x)), p.n)
    value = float(f.true(res.x_recommended)) if p.noise_sd else res.y_best
    return name, design, seed, value - f.optimum_value


def coverage(d: int, seeds: int = 200, n: int = 10, radius: float = 0.3) -> dict[str, tuple[float, float]]:
    """design -> (mean share of [0, 1]^d farther than ``radius`` from every design point, median smallest pairwise
    distance), over ``seeds`` designs of n points."""
    P = np.random.default_rng(99).random((2000, d))
    out = {}
    for design in DESIGNS:
        far, gap = [], []
        for s in range(seeds):
            D = sobol(n, d, np.random.default_rng(s)) if design == "sobol" else lhs_maximin(n, d, s)
            far.append(np.mean(cdist(P, D).min(axis=1) > radius))
            gap.append(pdist(D).min())
        out[design] = (float(np.mean(far)), float(np.median(gap)))
    return out


def main(seeds: int | None, jobs: int) -> int:
    """Print the regret table, the decision by :data:`RULE` and the coverage table; returns 0."""
    from joblib import Parallel, delayed

    from .bo import _in_side, _side_floor

    t0 = time.perf_counter()
    seed_list = list(range(seeds or 10))
    work = [(name, d, s) for name in PROBLEMS for d in DESIGNS for s in seed_list]
    regret: dict[tuple[str, str], dict[int, float]] = {}
    for name, d, s, v in Parallel(n_jobs=jobs, return_as="generator_unordered")(delayed(_run)(*w) for w in work):
        regret.setdefault((name, d), {})[s] = v
    print(f"Regret after each problem's budget, seeds 0-{seed_list[-1]}: median [worst]; side: runs ending in a "
          f"side basin")
    print(f"{'problem':<24}" + "".join(f"{d:>26}" for d in DESIGNS))
    lower, side = dict.fromkeys(DESIGNS, 0), dict.fromkeys(DESIGNS, 0)
    for name in PROBLEMS:
        p, cells, med = problem(name), [], {}
        for d in DESIGNS:
            v = np.array([regret[(name, d)][s] for s in seed_list])
            med[d] = float(np.median(v))
            k = ""
            if np.isfinite(_side_floor(p)):
                n_side = int(sum(_in_side(p, x + p.make().optimum_value) for x in v))
                side[d] += n_side
                k = f" side {n_side}"
            cells.append(f"{med[d]:.4g} [{np.max(v):.4g}]{k}")
        lower["lhs" if med["lhs"] < med["sobol"] else "sobol"] += 1
        print(f"{name:<24}" + "".join(f"{c:>26}" for c in cells))
    keep = not (lower["lhs"] >= 5 and side["lhs"] <= side["sobol"])
    print(f"lower median: sobol {lower['sobol']}, lhs {lower['lhs']}; side basins: sobol {side['sobol']}, lhs "
          f"{side['lhs']}. Rule: {RULE}: {'Sobol stays' if keep else 'the Latin hypercube wins'}")
    print()
    print("Coverage of 10-point designs over 200 seeds: share of the box farther than 0.3 from every point; "
          "median smallest pairwise distance")
    for dim in (3, 4, 5, 6):
        c = coverage(dim)
        print(f"d = {dim}: " + "; ".join(f"{d} {c[d][0]:.1%}, {c[d][1]:.3f}" for d in DESIGNS))
    print(f"total wall time {time.perf_counter() - t0:.0f} s")
    return 0
