"""Batch asks and the ablation: ``python -m hexlib.bench bo --suite batch|hexapod|ablation``.

* ``batch``: :class:`~hexlib.bo.BayesOpt` with ``ask(n=q)``, q = 1, 2, 4, on
  two synthetic problems (Hartmann-6, Levy-4): median best value after a
  number of batches, and after a number of evaluations.
* ``hexapod``: BO of the tripod gait's walking speed on the simulated
  hexapod, q = 1 (one trial at a time) against q = 2 (two trials at once
  with :func:`hexlib.evaluate_batch` on two threads): best speed against
  wall time.
* ``ablation``: the GP variants that separate the causes of the losses on
  Levy-4 and Styblinski-Tang-6 (median best, IQR, and the share of
  model-based points on the box boundary).
"""

from __future__ import annotations

import time

import numpy as np

from hexlib.bo import BayesOpt
from hexlib.bo.gp import GPSurrogate
from hexlib.bo.testfunctions import Hartmann6, Levy, StyblinskiTang

__all__ = ["main"]

BATCH_SIZES = (1, 2, 4)
HEXAPOD_DURATION_S = 4.0  # a longer trial than the experiments' 1 s, so a trial costs more than a BO step
HEXAPOD_EVALS = 60


# ------------------------------------------------------------------ batch
def _batch_run(name: str, q: int, seed: int) -> np.ndarray:
    """Best-so-far after every evaluation (n,) of one batched run."""
    from threadpoolctl import threadpool_limits

    f, n = {"Hartmann-6": (Hartmann6(), 60), "Levy-4": (Levy(4), 50)}[name]
    opt = BayesOpt(f.bounds, seed=seed, n_initial=10)
    with threadpool_limits(1):
        while opt.n_observations < n:
            X = opt.ask(n=min(q, n - opt.n_observations))
            opt.tell_many(X, f(X))
    return opt.trace.best_so_far()


def _batch(seeds: int, jobs: int) -> None:
    from joblib import Parallel, delayed

    names = ("Hartmann-6", "Levy-4")
    work = [(nm, q, s) for nm in names for q in BATCH_SIZES for s in range(seeds)]
    out = Parallel(n_jobs=jobs)(delayed(_batch_run)(*w) for w in work)
    res = {w: r for w, r in zip(work, out)}
    for nm in names:
        n = len(res[(nm, 1, 0)])
        print()
        print(f"{nm}: median best over {seeds} seeds (10 Sobol points, then batches of q)")
        evals = [e for e in (20, 30, 40, n) if e <= n]
        batches = (5, 10, 20)
        print(f"{'q':>3}" + "".join(f"{'after ' + str(e) + ' evals':>16}" for e in evals)
              + "".join(f"{'after ' + str(b) + ' batches':>18}" for b in batches))
        for q in BATCH_SIZES:
            B = np.array([res[(nm, q, s)] for s in range(seeds)])
            row = f"{q:>3}" + "".join(f"{np.median(B[:, e - 1]):>16.4g}" for e in evals)
            for b in batches:
                e = min(10 + b * q, n)
                row += f"{np.median(B[:, e - 1]):>18.4g}"
            print(row)


# ---------------------------------------------------------------- hexapod
def _hexapod_run(q: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """(wall seconds since start, best speed so far) after each evaluation of one run."""
    from hexlib.experiments.objectives import walking_speed
    from hexlib.gaits import param_bounds
    from hexlib.sim import evaluate_batch

    bounds = param_bounds("tripod")
    opt = BayesOpt(bounds, seed=seed, n_initial=10)
    t0 = time.perf_counter()
    times, best = [], []
    top = -np.inf
    while opt.n_observations < HEXAPOD_EVALS:
        X = opt.ask(n=q)
        trials = evaluate_batch("tripod", X, duration=HEXAPOD_DURATION_S, n_threads=q)
        v = np.array([float(walking_speed(t.speed_m_s, t.dy_m, HEXAPOD_DURATION_S)) for t in trials])
        opt.tell_many(X, -v)
        now = time.perf_counter() - t0
        for vi in v:
            top = max(top, vi)
            times.append(now)
            best.append(top)
    return np.array(times), np.array(best)


def _hexapod(seeds: int) -> None:
    from threadpoolctl import threadpool_limits

    res = {}
    with threadpool_limits(1):
        for s in range(seeds):
            for q in (1, 2):  # interleaved, so a busy machine slows both alike
                res[(q, s)] = _hexapod_run(q, s)
    print()
    print(f"Hexapod, tripod gait, {HEXAPOD_DURATION_S:g} s trials, {HEXAPOD_EVALS} evaluations, {seeds} seeds; "
          f"q = 2 runs two trials at once on 2 threads")
    q1_total = float(np.median([res[(1, s)][0][-1] for s in range(seeds)]))
    horizon = [round(q1_total * frac, 1) for frac in (0.25, 0.5, 0.75, 1.0)]  # fractions of q = 1's run
    print(f"{'q':>3}{'wall s, total':>15}" + "".join(f"{'best at ' + str(t) + ' s':>18}" for t in horizon)
          + f"{'best at end':>17}")
    print("    (best speed in mm/s, median over seeds)")
    for q in (1, 2):
        total = np.median([res[(q, s)][0][-1] for s in range(seeds)])
        row = f"{q:>3}{total:>15.1f}"
        for t in horizon:
            vals = []
            for s in range(seeds):
                tt, bb = res[(q, s)]
                k = np.searchsorted(tt, t, side="right")
                vals.append(bb[k - 1] if k else np.nan)
            row += f"{np.nanmedian(vals) * 1000:>18.2f}" if np.any(np.isfinite(vals)) else f"{'-':>18}"
        row += f"{np.median([res[(q, s)][1][-1] for s in range(seeds)]) * 1000:>17.2f}"
        print(row)


# --------------------------------------------------------------- ablation
#: name -> GPSurrogate options; the first is the model before issue 13.
VARIANTS = {
    "ML, sample mean (before)": {"priors": False, "fit_mean": False, "noise_bounds": (1e-8, 1.0),
                                 "length_scale_bounds": (1e-2, 1e2)},
    "ML + constant mean": {"priors": False, "fit_mean": True, "noise_bounds": (1e-8, 1.0),
                           "length_scale_bounds": (1e-2, 1e2)},
    "ls/noise priors, sample mean": {"signal_scale": None, "fit_mean": False},
    "ls/noise priors + const. mean": {"signal_scale": None, "fit_mean": True},
    "all priors, sample mean": {"fit_mean": False},
    "default (MAP + const. mean)": {},
}


def _ablation_run(pname: str, vname: str, seed: int) -> tuple[float, float]:
    from threadpoolctl import threadpool_limits

    f, n = {"Levy-4": (Levy(4), 50), "Styblinski-Tang-6": (StyblinskiTang(6), 80)}[pname]
    options = VARIANTS[vname]

    class Variant(BayesOpt):
        def _reset(self) -> None:
            super()._reset()
            self.gp_ = GPSurrogate(n_restarts=self.gp_restarts, **options)

    with threadpool_limits(1):
        opt = Variant(f.bounds, seed=seed, n_initial=10)
        opt.minimize(lambda x: float(f(x)), n)
    U = (opt.X_[10:] - f.bounds[:, 0]) / np.ptp(f.bounds, axis=1)
    return float(opt.best[1]), float(np.mean(np.any((U < 1e-6) | (U > 1 - 1e-6), axis=1)))


def _ablation(seeds: int, jobs: int) -> None:
    from joblib import Parallel, delayed

    work = [(p, v, s) for p in ("Levy-4", "Styblinski-Tang-6") for v in VARIANTS for s in range(seeds)]
    out = Parallel(n_jobs=jobs)(delayed(_ablation_run)(*w) for w in work)
    res = {w: r for w, r in zip(work, out)}
    for p in ("Levy-4", "Styblinski-Tang-6"):
        print()
        print(f"{p}: best value after {50 if p == 'Levy-4' else 80} evaluations, {seeds} seeds; "
              f"share of model-based points with a coordinate on the box boundary")
        print(f"{'GP variant':<32}{'median':>10}{'IQR':>22}{'boundary':>10}")
        for v in VARIANTS:
            b = np.array([res[(p, v, s)][0] for s in range(seeds)])
            bnd = np.mean([res[(p, v, s)][1] for s in range(seeds)])
            iqr = f"[{np.percentile(b, 25):.4g}, {np.percentile(b, 75):.4g}]"
            print(f"{v:<32}{np.median(b):>10.4g}{iqr:>22}{bnd:>10.0%}")


def main(suite: str, seeds: int | None, jobs: int) -> int:
    """Run the ``batch``, ``hexapod`` or ``ablation`` suite; returns 0."""
    t0 = time.perf_counter()
    if suite == "batch":
        _batch(seeds or 5, jobs)
    elif suite == "hexapod":
        _hexapod(seeds or 3)
    else:
        _ablation(seeds or 10, jobs)
    print(f"total wall time {time.perf_counter() - t0:.0f} s")
    return 0
