"""Optimiser benchmark: ``python -m hexlib.bench bo [--quick] [--seeds N]``.

Prints, in one run, on the same problems and seeds, side by side:

* hexlib — :class:`hexlib.bo.BayesOpt` with its defaults (log EI, Sobol
  initial design of 10);
* random search — uniform points from the same seed;
* scikit-optimize — ``gp_minimize`` with its defaults, except the initial
  design: 10 Sobol points;
* BoTorch — ``SingleTaskGP`` (with ``Standardize``) fitted by
  ``fit_gpytorch_mll``, ``LogExpectedImprovement`` maximised by
  ``optimize_acqf(num_restarts=10, raw_samples=512)``, after 10 Sobol points.

Two tables:

1. median best value after N evaluations over the seeds, on Branin (N = 40)
   and Hartmann-6 (N = 80);
2. median seconds per iteration (one ask + evaluation + tell) once n
   observations are known, on Shekel-10 (d = 4, n = 50) and Hartmann-6
   (d = 6, n = 250). Each optimiser is told the same random points and
   makes warm-up iterations up to n - 1 observations (hexlib 3, past the
   first fits that spend marginal-likelihood restarts; the peers, which
   refit from scratch every iteration, 1), then one timed iteration with n
   observations known. Every contender runs on one thread (BLAS and torch:
   the matrices are small, and multi-threaded BLAS/torch on a busy machine
   stalls at random) and they are interleaved per seed, so a busy machine
   slows them alike.

The optimisation runs are independent and deterministic, so they share the
cores (``--jobs``, one thread per run); the timing runs alone.

The peers are optional (``pip install 'hexlib[bench]'``); a missing one is
reported and skipped. The run ends with the requirements of the project
(hexlib's median best at least as good as both peers' on both problems,
and faster per iteration than BoTorch at n = 250, d = 6) and returns 1 if
one fails.
"""

from __future__ import annotations

import argparse
import importlib
import os
import platform
import time
import warnings
from typing import Callable

import numpy as np
from tqdm.auto import tqdm

from hexlib.bo import BayesOpt
from hexlib.bo.testfunctions import Branin, Hartmann6, Shekel

N_INITIAL = 10
WARMUP = 3  # hexlib: past its first fits (which spend restarts); the peers refit from scratch: 1
METHODS = ("hexlib", "random", "skopt", "botorch")
TITLES = {"hexlib": "hexlib", "random": "random", "skopt": "skopt gp_minimize", "botorch": "BoTorch LogEI"}
BENCH_HINT = "needs the `bench` extra: pip install 'hexlib[bench]'"


# ----------------------------------------------------------------- peers
def _peer_status() -> dict[str, str | None]:
    """None if the peer imports, else the reason it is skipped."""
    out: dict[str, str | None] = {}
    for name, modules in (("skopt", ("skopt",)), ("botorch", ("torch", "botorch", "gpytorch"))):
        try:
            for m in modules:
                importlib.import_module(m)
            out[name] = None
        except Exception as exc:  # ImportError, or a broken install
            out[name] = f"{type(exc).__name__}: {exc}"
    return out


def _versions() -> str:
    from importlib import metadata

    parts = [f"python {platform.python_version()}"]
    for dist in ("numpy", "scipy", "scikit-learn", "scikit-optimize", "torch", "botorch", "gpytorch"):
        try:
            parts.append(f"{dist} {metadata.version(dist)}")
        except metadata.PackageNotFoundError:
            parts.append(f"{dist} -")
    return ", ".join(parts)


def _scale(U: np.ndarray, bounds: np.ndarray) -> np.ndarray:
    return bounds[:, 0] + U * (bounds[:, 1] - bounds[:, 0])


# ------------------------------------------------------- full optimisations
def run_hexlib(f, bounds, n, seed) -> float:
    opt = BayesOpt(bounds, seed=seed, n_initial=N_INITIAL)
    return float(opt.minimize(lambda x: float(f(x)), n)[1])


def run_random(f, bounds, n, seed) -> float:
    rng = np.random.default_rng(seed)
    return float(np.min(f(_scale(rng.random((n, len(bounds))), bounds))))


def run_skopt(f, bounds, n, seed) -> float:
    from skopt import gp_minimize

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        res = gp_minimize(
            lambda x: float(f(np.asarray(x, dtype=float))),
            [(float(lo), float(hi)) for lo, hi in bounds],
            n_calls=n, n_initial_points=N_INITIAL, initial_point_generator="sobol", random_state=seed,
        )
    return float(res.fun)


class _BoTorchLoop:
    """Minimal BoTorch loop on the unit cube (BoTorch maximises: Y = -f)."""

    def __init__(self, f, bounds, seed):
        import torch

        self.torch = torch
        self.f, self.bounds, self.d = f, bounds, len(bounds)
        self.dtype = torch.float64
        torch.manual_seed(seed)
        self.X = torch.empty((0, self.d), dtype=self.dtype)
        self.Y = torch.empty((0, 1), dtype=self.dtype)

    def add(self, U: np.ndarray) -> None:
        torch = self.torch
        y = np.atleast_1d(self.f(_scale(np.atleast_2d(U), self.bounds)))
        self.X = torch.cat([self.X, torch.as_tensor(np.atleast_2d(U), dtype=self.dtype)])
        self.Y = torch.cat([self.Y, -torch.as_tensor(y, dtype=self.dtype).reshape(-1, 1)])

    def step(self) -> np.ndarray:
        from botorch.acquisition import LogExpectedImprovement
        from botorch.fit import fit_gpytorch_mll
        from botorch.models import SingleTaskGP
        from botorch.models.transforms.outcome import Standardize
        from botorch.optim import optimize_acqf
        from gpytorch.mlls import ExactMarginalLogLikelihood

        torch = self.torch
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            model = SingleTaskGP(self.X, self.Y, outcome_transform=Standardize(m=1))
            fit_gpytorch_mll(ExactMarginalLogLikelihood(model.likelihood, model))
            acq = LogExpectedImprovement(model, best_f=self.Y.max())
            box = torch.stack([torch.zeros(self.d, dtype=self.dtype), torch.ones(self.d, dtype=self.dtype)])
            cand, _ = optimize_acqf(acq, bounds=box, q=1, num_restarts=10, raw_samples=512)
        u = cand.detach().numpy().reshape(-1)
        self.add(u)
        return u

    def best(self) -> float:
        return float(-self.Y.max())


def run_botorch(f, bounds, n, seed) -> float:
    from torch.quasirandom import SobolEngine

    loop = _BoTorchLoop(f, bounds, seed)
    init = SobolEngine(len(bounds), scramble=True, seed=seed).draw(min(N_INITIAL, n)).double().numpy()
    loop.add(init)
    for _ in range(n - len(init)):
        loop.step()
    return loop.best()


RUNNERS: dict[str, Callable] = {
    "hexlib": run_hexlib, "random": run_random, "skopt": run_skopt, "botorch": run_botorch,
}
PROBLEMS = {"Branin": Branin, "Hartmann-6": Hartmann6}


def _job(pname: str, method: str, n: int, seed: int) -> tuple[str, str, float]:
    """One optimisation run in a worker process, on one thread."""
    from threadpoolctl import threadpool_limits

    if method == "botorch":
        import torch

        torch.set_num_threads(1)
    f = PROBLEMS[pname]()
    with threadpool_limits(1):
        return pname, method, RUNNERS[method](f, f.bounds, n, seed)


# ------------------------------------------------------------------ timing
def _preload(f, bounds, n, seed) -> tuple[np.ndarray, np.ndarray]:
    U = np.random.default_rng(1000 + seed).random((n, len(bounds)))
    return U, np.asarray(f(_scale(U, bounds)), dtype=float)


def time_hexlib(f, bounds, U, y, seed) -> float:
    opt = BayesOpt(bounds, seed=seed, n_initial=N_INITIAL)
    opt.tell_many(_scale(U[:-WARMUP], bounds), y[:-WARMUP])
    for _ in range(WARMUP):
        x = opt.ask()
        opt.tell(x, float(f(x)))
    t = time.perf_counter()
    x = opt.ask()
    opt.tell(x, float(f(x)))
    return time.perf_counter() - t


def time_random(f, bounds, U, y, seed) -> float:
    rng = np.random.default_rng(seed)
    t = time.perf_counter()
    float(f(_scale(rng.random(len(bounds)), bounds)))
    return time.perf_counter() - t


def time_skopt(f, bounds, U, y, seed) -> float:
    from skopt import Optimizer
    from skopt.utils import cook_estimator, normalize_dimensions

    dims = [(float(lo), float(hi)) for lo, hi in bounds]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        # what gp_minimize builds, through its ask/tell Optimizer
        est = cook_estimator("GP", space=normalize_dimensions(dims), random_state=seed, noise="gaussian")
        opt = Optimizer(
            dims, est, n_initial_points=N_INITIAL, initial_point_generator="sobol", acq_func="gp_hedge",
            acq_optimizer="auto", random_state=seed,
            acq_optimizer_kwargs={"n_points": 10000, "n_restarts_optimizer": 5, "n_jobs": 1},
            acq_func_kwargs={"xi": 0.01, "kappa": 1.96},
        )
        opt.tell([list(map(float, r)) for r in _scale(U[:-1], bounds)], [float(v) for v in y[:-1]])
        for _ in range(1):
            x = opt.ask()
            opt.tell(x, float(f(np.asarray(x))))
        t = time.perf_counter()
        x = opt.ask()
        opt.tell(x, float(f(np.asarray(x))))
        return time.perf_counter() - t


def time_botorch(f, bounds, U, y, seed) -> float:
    loop = _BoTorchLoop(f, bounds, seed)
    loop.add(U[:-1])
    loop.step()
    t = time.perf_counter()
    loop.step()
    return time.perf_counter() - t


TIMERS: dict[str, Callable] = {
    "hexlib": time_hexlib, "random": time_random, "skopt": time_skopt, "botorch": time_botorch,
}


# -------------------------------------------------------------------- main
def _fmt(v: float | None, digits: int = 6) -> str:
    if v is None:
        return "skipped"
    return f"{v:.{digits}g}"


def _fmt_s(v: float | None) -> str:
    if v is None:
        return "skipped"
    return f"{v:.2e}" if v < 1e-3 else f"{v:.3f}"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m hexlib.bench bo", description=__doc__.split("\n")[0])
    parser.add_argument("--quick", action="store_true",
                        help="fast check: 2 seeds, fewer evaluations, smaller timing sizes")
    parser.add_argument("--seeds", type=int, default=None, help="number of seeds (default 5, quick 2)")
    parser.add_argument("--jobs", type=int, default=min(2, os.cpu_count() or 1),
                        help="worker processes for the optimisation runs (the timing runs alone)")
    parser.add_argument("--methods", default=",".join(METHODS),
                        help=f"comma-separated subset of {','.join(METHODS)}")
    args = parser.parse_args(argv)
    seeds = list(range(args.seeds if args.seeds is not None else (2 if args.quick else 5)))
    methods = [m.strip() for m in args.methods.split(",") if m.strip()]
    bad = [m for m in methods if m not in METHODS]
    if bad or not seeds:
        parser.error(f"--methods must be a subset of {','.join(METHODS)} (got {bad}); --seeds must be >= 1")

    problems = [("Branin", Branin(), 25 if args.quick else 40), ("Hartmann-6", Hartmann6(), 40 if args.quick else 80)]
    timings = [("Shekel-10", Shekel(10), 4, 30 if args.quick else 50),
               ("Hartmann-6", Hartmann6(), 6, 80 if args.quick else 250)]

    status = _peer_status()
    active = [m for m in methods if status.get(m) is None]
    t_start = time.perf_counter()
    print("hexlib.bo benchmark" + (" (--quick)" if args.quick else ""))
    print(_versions())
    for m in methods:
        if status.get(m) is not None:
            print(f"  {TITLES[m]}: skipped, {BENCH_HINT} ({status[m]})")

    # Quality: the runs are independent, so they share the cores (one thread
    # each, longest first); only the timing below runs alone.
    best: dict[tuple[str, str], list[float]] = {}
    cost = {"random": 0, "hexlib": 1, "botorch": 2, "skopt": 3}
    jobs = sorted(((p[0], m, p[2], s) for p in problems for s in seeds for m in active),
                  key=lambda j: (-j[2], -cost[j[1]]))
    if args.jobs > 1:
        from joblib import Parallel, delayed

        results = Parallel(n_jobs=args.jobs, return_as="generator_unordered")(delayed(_job)(*j) for j in jobs)
    else:
        results = (_job(*j) for j in jobs)
    for pname, m, value in tqdm(results, total=len(jobs), desc="optimisation runs"):
        best.setdefault((pname, m), []).append(value)

    # Timing: every contender on one thread (BLAS and torch), interleaved per
    # seed. Their matrices are small, and multi-threaded BLAS/torch on a busy
    # 2-core machine stalls for seconds at random, which would time the load.
    from threadpoolctl import threadpool_limits

    secs: dict[tuple[str, str], list[float]] = {}
    tjobs = [(t, s) for t in timings for s in seeds]
    torch_threads = None
    if "botorch" in active:
        import torch

        torch_threads = torch.get_num_threads()
        torch.set_num_threads(1)
    try:
        with threadpool_limits(1):
            for (tname, f, d, n), s in tqdm(tjobs, desc="timing"):
                U, y = _preload(f, f.bounds, n, s)
                for m in active:
                    secs.setdefault((f"{tname}:{n}", m), []).append(TIMERS[m](f, f.bounds, U, y, s))
    finally:
        if torch_threads is not None:
            torch.set_num_threads(torch_threads)

    def med(table, key, m):
        return float(np.median(table[(key, m)])) if (key, m) in table else None

    w = 14
    head = "".join(f"{TITLES[m]:>{w + 4}}" for m in methods)
    print()
    print(f"Median best value after N evaluations over {len(seeds)} seeds (minimisation; "
          f"initial design {N_INITIAL} for all but random)")
    print(f"{'problem':<14}{'optimum':>12}{'N':>5}{head}")
    for pname, f, n in problems:
        row = "".join(f"{_fmt(med(best, pname, m)):>{w + 4}}" for m in methods)
        print(f"{pname:<14}{f.optimum_value:>12.6g}{n:>5}{row}")
    print()
    print(f"Median seconds per iteration (one ask + evaluation + tell with n observations known; "
          f"one thread each), {len(seeds)} seeds")
    print(f"{'problem':<14}{'d':>12}{'n':>5}{head}")
    for tname, f, d, n in timings:
        row = "".join(f"{_fmt_s(med(secs, f'{tname}:{n}', m)):>{w + 4}}" for m in methods)
        print(f"{tname:<14}{d:>12}{n:>5}{row}")

    print()
    ok = True
    tag = "check (quick, indicative)" if args.quick else "requirement"

    def verdict(passed: bool) -> str:
        if args.quick:
            return "hexlib ahead" if passed else "hexlib behind"
        return "PASS" if passed else "FAIL"

    peers = [m for m in ("skopt", "botorch") if m in methods]
    for pname, f, n in problems:
        h = med(best, pname, "hexlib")
        for m in peers:
            p = med(best, pname, m)
            if h is None or p is None:
                print(f"{tag}  {pname}: hexlib median best <= {TITLES[m]}: SKIPPED ({BENCH_HINT})")
                continue
            passed = h <= p
            ok &= passed
            print(f"{tag}  {pname}, N={n}: hexlib median best {h:.6g} <= {TITLES[m]} {p:.6g}: {verdict(passed)}")
    tname, f, d, n = timings[1]
    h, b = med(secs, f"{tname}:{n}", "hexlib"), med(secs, f"{tname}:{n}", "botorch")
    if "botorch" in methods:
        if h is None or b is None:
            print(f"{tag}  s/iter at n={n}, d={d}: hexlib < BoTorch: SKIPPED ({BENCH_HINT})")
        else:
            passed = h < b
            ok &= passed
            print(f"{tag}  s/iter at n={n}, d={d}: hexlib {h:.3f} < BoTorch {b:.3f} "
                  f"({b / h:.1f}x faster): {verdict(passed)}")
    if args.quick:
        print("(--quick runs fewer seeds, evaluations and observations than the requirements are stated for)")
    print(f"total wall time {time.perf_counter() - t_start:.0f} s")
    return 0 if (ok or args.quick) else 1


if __name__ == "__main__":
    raise SystemExit(main())
