"""Optimiser benchmark: ``python -m hexlib.bench bo [--suite full|quick|ablation|batch|hexapod|noise|design]``.

``full`` (the default) and ``quick`` compare, on the same problems and seeds
(10 per problem in ``full``, 30 on the noisy ones: see
:data:`~hexlib.bench.bo_suite.NOISY_SEEDS`; 3 in ``quick``),

* hexlib: :class:`hexlib.bo.BayesOpt` / :class:`~hexlib.bo.ParEGO` /
  :class:`~hexlib.bo.ContextualBO` with their defaults (on the noisy
  problems also ``acquisition="nei"``, the documented choice under noise);
* BoTorch (LogEI; on the noisy problems also qLogNEI, ``botorch-nei``), skopt
  and random search, as described in :mod:`hexlib.bench.bo_peers`, each on
  the problems that name it (:attr:`~hexlib.bench.bo_suite.Problem.peers`).

and print medians with interquartile ranges, per-seed win-loss counts of
hexlib against each peer, hexlib's near-repeats, the side-basin endings
(noise-free and noisy), each method's worst seed beside its median, the
seconds per iteration at d = 6 with n = 100 and 300 observations (every
contender live, interleaved on one thread), and the requirement lines with
PASS or FAIL. The peers' scores are replayed from
their record (:mod:`hexlib.bench.bo_suite`) unless ``--peers live``; keys
missing from the record are run live (``--record`` writes them back).

``ablation`` measures which part of the model fixed the losses on Levy-4
and Styblinski-Tang-6; ``batch`` and ``hexapod`` benchmark ``ask(n=q)``
(:mod:`hexlib.bench.bo_batch`); ``noise`` compares ``acquisition="ei"`` with
``"nei"`` on eight noisy problems (:mod:`hexlib.bench.bo_noise`); ``design`` compares the Sobol design
with a maximin Latin hypercube (:mod:`hexlib.bench.bo_design`).

Returns 1 if a requirement of the full suite fails.
"""

from __future__ import annotations

import argparse
import functools
import importlib
import os
import platform
import time
import warnings

import numpy as np
from tqdm.auto import tqdm

from hexlib.bo import BayesOpt
from hexlib.bo.testfunctions import Hartmann6

from .bo_peers import N_INITIAL, NEAR_REPEAT, BoTorchLoop
from .bo_suite import SUITES, PeerRecord, Problem, problem, run_job

PEERS = ("botorch", "botorch-nei", "skopt", "random")
TITLES = {"hexlib": "hexlib", "hexlib-nei": "hexlib nei", "botorch": "BoTorch", "botorch-nei": "BoTorch qLogNEI",
          "skopt": "skopt", "random": "random"}
BENCH_HINT = "needs the `bench` extra: pip install 'hexlib[bench]'"
#: Problems on which hexlib has to keep its lead over BoTorch (the issue's wins).
KEEP_WINS = ("Ackley-5", "Rosenbrock-4", "Michalewicz-5", "ZDT1-3", "ZDT2-3")
MAX_LOSSES = 7  # of 10 seeds, against BoTorch
MAX_NOISY_LOSSES = 5  # of 10 seeds: hexlib nei against BoTorch qLogNEI on each noisy problem (issue 28)
SPEED_RATIO = 0.5  # hexlib's s/iter at most this fraction of BoTorch's at n = 300, d = 6
MAX_NEAR_REPEATS = 0.02  # share of hexlib's model-based proposals on the deterministic problems (issue 20)
TIMING_N = (100, 300)
TIMING_SEEDS = 3


# ----------------------------------------------------------------- peers
def _peer_status() -> dict[str, str | None]:
    """None if the peer imports, else the reason it is skipped."""
    out: dict[str, str | None] = {"random": None}
    for name, modules in (("skopt", ("skopt",)), ("botorch", ("torch", "botorch", "gpytorch"))):
        try:
            for m in modules:
                importlib.import_module(m)
            out[name] = None
        except Exception as exc:  # ImportError, or a broken install
            out[name] = f"{type(exc).__name__}: {exc}"
    out["botorch-nei"] = out["botorch"]
    return out


def _versions() -> dict[str, str]:
    from importlib import metadata

    out = {"python": platform.python_version()}
    for dist in ("numpy", "scipy", "scikit-learn", "scikit-optimize", "torch", "botorch", "gpytorch"):
        try:
            out[dist] = metadata.version(dist)
        except metadata.PackageNotFoundError:
            out[dist] = "-"
    return out


def _methods_for(p: Problem, methods: list[str]) -> list[str]:
    from .bo_peers import RUNNERS

    noisy_only = ("hexlib-nei", "botorch-nei")
    return [m for m in methods if ((m in RUNNERS[p.kind] and m not in noisy_only) or (m in noisy_only and p.noise_sd))
            and (m not in PEERS or m in p.peers)]


# ------------------------------------------------------------------ runs
def _run_all(jobs, n_jobs: int) -> list:
    if not jobs:
        return []
    if n_jobs > 1:
        from joblib import Parallel, delayed

        gen = Parallel(n_jobs=n_jobs, return_as="generator_unordered")(delayed(run_job)(*j) for j in jobs)
    else:
        gen = (run_job(*j) for j in jobs)
    return list(tqdm(gen, total=len(jobs), desc="optimisation runs", leave=False))


def _score(v) -> float:
    """The scalar a run is ranked by (MO runs: minus the hypervolume)."""
    return float(v[0]) if isinstance(v, (list, tuple)) else float(v)


# ---------------------------------------------------------------- timing
def _time_hexlib(U, y, bounds, seed) -> float:
    opt = BayesOpt(bounds, seed=seed, n_initial=N_INITIAL)
    opt.tell_many(U[:-3], y[:-3])
    f = Hartmann6()
    for _ in range(3):  # past the first fits, which spend restarts
        x = opt.ask()
        opt.tell(x, float(f(x)))
    t = time.perf_counter()
    x = opt.ask()
    opt.tell(x, float(f(x)))
    return time.perf_counter() - t


def _time_botorch(U, y, bounds, seed) -> float:
    loop = BoTorchLoop(len(bounds), seed)
    loop.add(U[:-1], y[:-1])
    f = Hartmann6()
    u = loop.propose()
    loop.add(u[None, :], [f(u)])
    t = time.perf_counter()
    u = loop.propose()
    loop.add(u[None, :], [f(u)])
    return time.perf_counter() - t


def _time_skopt(U, y, bounds, seed) -> float:
    from skopt import Optimizer
    from skopt.utils import cook_estimator, normalize_dimensions

    dims = [(float(lo), float(hi)) for lo, hi in bounds]
    f = Hartmann6()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        est = cook_estimator("GP", space=normalize_dimensions(dims), random_state=seed, noise="gaussian")
        opt = Optimizer(dims, est, n_initial_points=N_INITIAL, initial_point_generator="sobol", acq_func="gp_hedge",
                        acq_optimizer="auto", random_state=seed,
                        acq_optimizer_kwargs={"n_points": 10000, "n_restarts_optimizer": 5, "n_jobs": 1},
                        acq_func_kwargs={"xi": 0.01, "kappa": 1.96})
        opt.tell([list(map(float, r)) for r in U[:-1]], [float(v) for v in y[:-1]])
        t = time.perf_counter()
        x = opt.ask()
        opt.tell(x, float(f(np.asarray(x))))
        return time.perf_counter() - t


TIMERS = {"hexlib": _time_hexlib, "botorch": _time_botorch, "skopt": _time_skopt}


def _timing(methods: list[str], seeds: int) -> dict[tuple[int, str], list[float]]:
    """Seconds per iteration on Hartmann-6 with n observations known; interleaved, one thread each."""
    from threadpoolctl import threadpool_limits

    secs: dict[tuple[int, str], list[float]] = {}
    torch_threads = None
    if "botorch" in methods:
        import torch

        torch_threads = torch.get_num_threads()
        torch.set_num_threads(1)
    f = Hartmann6()
    try:
        with threadpool_limits(1):
            for n in TIMING_N:
                for s in range(seeds):
                    U = np.random.default_rng(1000 + s).random((n, 6))
                    y = np.asarray(f(U), dtype=float)
                    for m in methods:
                        if m in TIMERS:
                            secs.setdefault((n, m), []).append(TIMERS[m](U, y, f.bounds, s))
    finally:
        if torch_threads is not None:
            torch.set_num_threads(torch_threads)
    return secs


# ---------------------------------------------------------------- report
def _stats(v: list[float]) -> tuple[float, float, float]:
    a = np.asarray(v, dtype=float)
    return float(np.median(a)), float(np.percentile(a, 25)), float(np.percentile(a, 75))


def _fmt(v: float, digits: int = 4) -> str:
    return f"{v:.{digits}g}" if abs(v) >= 1e-3 or v == 0 else f"{v:.2e}"


def _cell(v: list[float] | None, n_seeds: int) -> str:
    """Median [IQR]; with the number of runs when fewer seeds than the suite's were run or recorded."""
    if not v:
        return "-"
    med, lo, hi = _stats(v)
    return f"{_fmt(med)} [{_fmt(lo)}, {_fmt(hi)}]" + (f" n={len(v)}" if len(v) < n_seeds else "")


def _win_loss(h: dict[int, float], p: dict[int, float]) -> tuple[int, int, int]:
    """(wins, losses, ties) of hexlib against a peer over the seeds both ran (lower is better)."""
    w = l_ = t = 0
    for s in sorted(set(h) & set(p)):
        tol = 1e-9 * max(1.0, abs(h[s]), abs(p[s]))
        if h[s] < p[s] - tol:
            w += 1
        elif h[s] > p[s] + tol:
            l_ += 1
        else:
            t += 1
    return w, l_, t


def _wl(h, p) -> str:
    if not h or not p:
        return "-"
    w, l_, t = _win_loss(h, p)
    return f"{w}-{l_}" + (f" ({t} tied)" if t else "")


def _seeds_for(p: Problem, suite: str, n_seeds: int, requested: int | None) -> list[int]:
    """Seeds of problem p: ``--seeds`` if given, else its own number in the full suite, else the suite's."""
    if requested is not None:
        return list(range(requested))
    return list(range(p.seeds if suite == "full" and p.seeds else n_seeds))


def _seed_summary(problems: list[Problem], seeds: dict[str, list[int]], base: int) -> str:
    """'seeds 0-9', or 'seeds 0-9 (Branin+noise 0.5, ...: 0-29)' for the problems with other than ``base`` seeds."""
    if all(len(seeds[p.name]) != base for p in problems):
        base = len(seeds[problems[0].name])
    other = [p.name for p in problems if len(seeds[p.name]) != base]
    text = f"seeds 0-{base - 1}"
    for n in sorted({len(seeds[name]) for name in other}):
        text += f" ({', '.join(x for x in other if len(seeds[x]) == n)}: 0-{n - 1})"
    return text


def _blocks(seeds: list[int], size: int) -> list[list[int]]:
    """The seeds in consecutive blocks of ``size`` (the last one may be shorter)."""
    return [seeds[i:i + size] for i in range(0, len(seeds), size)]


def _block_medians(v: dict[int, float], blocks: list[list[int]]) -> str:
    """Medians of v over each block of seeds, 'a / b / c' (n=k for a block with runs missing)."""
    out = []
    for block in blocks:
        got = [v[s] for s in block if s in v]
        out.append("-" if not got else _fmt(float(np.median(got))) + (f" n={len(got)}" if len(got) < len(block) else ""))
    return " / ".join(out)


def _hexlib_method(p: Problem) -> str:
    """The hexlib method a problem's requirements judge: noisy EI under noise, the defaults otherwise."""
    return "hexlib-nei" if p.noise_sd else "hexlib"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m hexlib.bench bo", description=__doc__.split("\n")[0])
    parser.add_argument("--suite", choices=("full", "quick", "ablation", "batch", "hexapod", "noise", "design"),
                        default="full")
    parser.add_argument("--quick", action="store_true", help="same as --suite quick")
    parser.add_argument("--seeds", type=int, default=None, help="number of seeds (default: the suite's)")
    parser.add_argument("--jobs", type=int, default=min(2, os.cpu_count() or 1),
                        help="worker processes for the optimisation runs (the timing runs alone)")
    parser.add_argument("--methods", default=",".join(TITLES), help=f"comma-separated subset of {','.join(TITLES)}")
    parser.add_argument("--peers", choices=("recorded", "live"), default="recorded",
                        help="replay the peers' recorded scores (default) or run them all live")
    parser.add_argument("--record", action="store_true", help="write peer runs made live into the record")
    parser.add_argument("--missing", choices=("run", "skip"), default="run",
                        help="peer runs missing from the record: run them live (default) or leave them out")
    parser.add_argument("--problems", default=None, help="comma-separated subset of the suite's problems")
    args = parser.parse_args(argv)
    suite = "quick" if args.quick else args.suite
    if args.seeds is not None and args.seeds < 1:
        parser.error(f"--seeds must be >= 1; got {args.seeds}")
    if suite in ("ablation", "batch", "hexapod"):
        from . import bo_batch

        return bo_batch.main(suite, args.seeds, args.jobs)
    if suite == "noise":
        from . import bo_noise

        return bo_noise.main(args.seeds, args.jobs)
    if suite == "design":
        from . import bo_design

        return bo_design.main(args.seeds, args.jobs)
    problems, n_seeds = SUITES[suite]
    if args.problems:
        problems = [problem(name.strip()) for name in args.problems.split(",")]
    methods = [m.strip() for m in args.methods.split(",") if m.strip()]
    bad = [m for m in methods if m not in TITLES]
    if bad:
        parser.error(f"--methods must be a subset of {','.join(TITLES)}; got {bad}")
    seeds = {p.name: _seeds_for(p, suite, n_seeds, args.seeds) for p in problems}
    base = args.seeds if args.seeds is not None else n_seeds
    t_start = time.perf_counter()
    status = _peer_status()
    active = [m for m in methods if status.get(m) is None]
    versions = _versions()
    print(f"hexlib.bo benchmark, suite {suite}: {len(problems)} problems, {_seed_summary(problems, seeds, base)}")
    print(", ".join(f"{k} {v}" for k, v in versions.items()))
    for m in methods:
        if status.get(m) is not None:
            print(f"  {TITLES[m]}: skipped, {BENCH_HINT} ({status[m]})")

    record = PeerRecord().load()
    scores: dict[tuple[str, str], dict[int, object]] = {}
    jobs, replayed, skipped = [], 0, 0
    for p in problems:
        for m in _methods_for(p, active):
            for s in seeds[p.name]:
                key = PeerRecord.key(m, p, s)
                if m in PEERS and args.peers == "recorded" and key in record.scores:
                    scores.setdefault((p.name, m), {})[s] = record.scores[key]
                    replayed += 1
                elif m in PEERS and args.peers == "recorded" and args.missing == "skip":
                    skipped += 1
                else:
                    jobs.append((m, p.name, s))
    n_live_peers = sum(j[0] in PEERS for j in jobs)
    print(f"peer runs: {replayed} replayed from {record.path.name} (recorded with "
          f"{', '.join(f'{k} {v}' for k, v in record.versions.items() if k in ('botorch', 'scikit-optimize')) or '-'}), "
          f"{n_live_peers} run live" + (f", {skipped} not recorded and left out" if skipped else "")
          + f"; hexlib runs: all {len(jobs) - n_live_peers} live")
    cost = {"random": 0, "hexlib": 1, "hexlib-nei": 1, "skopt": 3, "botorch": 3, "botorch-nei": 4}
    jobs.sort(key=lambda j: -cost[j[0]] * problem(j[1]).n * (3 if problem(j[1]).kind == "mo" else 1))
    for m, name, s, score in _run_all(jobs, args.jobs):
        scores.setdefault((name, m), {})[s] = score
        if m in PEERS and args.record:
            record.scores[PeerRecord.key(m, problem(name), s)] = score
    if args.record and n_live_peers:
        record.save(versions)
    secs = _timing(active, TIMING_SEEDS if suite == "full" else 1)

    ok = _report(problems, seeds, methods, scores, secs, suite, base)
    print(f"total wall time {time.perf_counter() - t_start:.0f} s")
    return 0 if (ok or suite != "full") else 1


def _report(problems, seeds, methods, scores, secs, suite, base) -> bool:
    """Print the tables and the requirement lines; ``seeds``: problem name -> its seeds; ``base``: the usual number."""
    def runs(name, m):
        return {s: _score(v) for s, v in scores.get((name, m), {}).items() if s in seeds[name]}

    peers = [m for m in PEERS if m in methods]
    hexes = [m for m in ("hexlib", "hexlib-nei") if m in methods]
    cols = hexes + peers
    print()
    print(f"Median [IQR] over {_seed_summary(problems, seeds, base)} (n=k: only k runs recorded), lower is better; "
          f"W-L: seeds on which hexlib wins-loses against the peer")
    sections = (
        ("single", "Single objective, noise-free: best value after N evaluations"),
        ("noisy", "Single objective, noisy: true value at the recommendation after N evaluations"
                  + ("; W-L of hexlib nei, the documented choice under noise" if "hexlib-nei" in hexes else "")),
        ("mo", f"Multi-objective (ParEGO vs qLogNParEGO): minus hypervolume (ref [1.1, 1.1]); "
               f"median distance term of the evaluated front"),
        ("contextual", f"Contextual: mean regret of the recommendation at {8} unseen contexts"),
    )
    for kind, title in sections:
        rows = [p for p in problems if (p.kind == kind if kind != "noisy" else p.noise_sd) and
                not (kind == "single" and p.noise_sd)]
        if not rows:
            continue
        print()
        print(title)
        head = f"{'problem':<22}{'N':>4}  " + "".join(f"{TITLES[m]:<32}" for m in cols)
        head += "".join(f"{'W-L vs ' + TITLES[m]:>24}" for m in peers if m != "random") + f"{'W-L vs random':>16}"
        print(head)
        for p in rows:
            line = f"{p.name:<22}{p.n:>4}  "
            ours = _hexlib_method(p) if _hexlib_method(p) in cols else "hexlib"
            for m in cols:
                line += f"{_cell(list(runs(p.name, m).values()), len(seeds[p.name])):<32}"
            for m in peers:
                line += f"{_wl(runs(p.name, ours), runs(p.name, m)):>24}" if m != "random" else \
                    f"{_wl(runs(p.name, ours), runs(p.name, m)):>16}"
            print(line)
            blocks = _blocks(seeds[p.name], SUITES[suite][1])
            if p.noise_sd and len(blocks) > 1:
                print(f"{'':<26}medians by blocks of {SUITES[suite][1]} seeds "
                      f"({', '.join(f'{b[0]}-{b[-1]}' for b in blocks)}): "
                      + "; ".join(f"{TITLES[m]} {_block_medians(runs(p.name, m), blocks)}" for m in cols))
            if p.kind == "mo":
                dist = []
                for m in cols:
                    d = [v[1] for s, v in scores.get((p.name, m), {}).items() if s in seeds[p.name]]
                    dist.append(f"{TITLES[m]} {np.nanmedian(d):.3g}" if d and np.any(np.isfinite(d)) else None)
                if any(dist):
                    print(f"{'':<26}distance term: " + ", ".join(x for x in dist if x))

    _near_table(problems, seeds, scores)
    _side_table(problems, seeds, cols, runs)
    _worst_table(problems, seeds, cols, runs)

    if secs:
        print()
        print("Seconds per iteration (ask + evaluation + tell) on Hartmann-6 (d = 6) with n observations known;"
              " every contender live, interleaved, one thread; median")
        tm = [m for m in ("hexlib", "botorch", "skopt") if m in methods]
        print(f"{'n':>6}" + "".join(f"{TITLES[m]:>12}" for m in tm) + f"{'hexlib/BoTorch':>16}")
        for n in TIMING_N:
            row = f"{n:>6}"
            for m in tm:
                v = secs.get((n, m))
                row += f"{np.median(v):>12.3f}" if v else f"{'-':>12}"
            h, b = secs.get((n, "hexlib")), secs.get((n, "botorch"))
            row += f"{np.median(h) / np.median(b):>16.2f}" if h and b else f"{'-':>16}"
            print(row)

    return _requirements(problems, seeds, scores, secs, runs, suite)


def _near(problems, seeds, scores) -> dict[str, tuple[int, int]]:
    """hexlib's (near-repeats, model-based proposals) summed over seeds, per deterministic problem."""
    out = {}
    for p in problems:
        if p.noise_sd:
            continue
        v = [r for s, r in scores.get((p.name, "hexlib"), {}).items() if s in seeds[p.name] and isinstance(r, list)]
        if v:
            out[p.name] = (sum(int(r[-2]) for r in v), sum(int(r[-1]) for r in v))
    return out


def _near_table(problems, seeds, scores) -> None:
    near = _near(problems, seeds, scores)
    if not near:
        return
    print()
    print(f"Near-repeats: hexlib's model-based proposals within {NEAR_REPEAT:g} (unit cube) of a point evaluated "
          f"before, summed over the seeds")
    for name, (k, n) in near.items():
        print(f"{name:<22}{k:>6} of {n:<6}{k / max(n, 1):>7.1%}")
    k, n = (sum(v[i] for v in near.values()) for i in (0, 1))
    print(f"{'all deterministic':<22}{k:>6} of {n:<6}{k / max(n, 1):>7.1%}")


def _side_problems(problems, noisy: bool = False) -> list:
    """The single-objective problems whose side basins are known (their ``side_value``): noise-free ones, or
    (``noisy``) the noisy ones, scored by the true value at the recommendation."""
    return [p for p in problems if p.kind == "single" and bool(p.noise_sd) == noisy and np.isfinite(_side_floor(p))]


#: A run is in a side basin while its best value lies above the side minimum less this fraction of the gap
#: between the side minimum and the optimum: the stored side minima are local-optimiser results, exact to
#: about 1e-14, and a run refining a side basin must not count as an escape by beating their last digit.
SIDE_TOL = 1e-6


@functools.cache
def _side_floor(p) -> float:
    """The best value a run of problem ``p`` can end at and still be in a side basin (see :data:`SIDE_TOL`;
    NaN without known side basins). Cached: building a Wells problem locates its wells' minima."""
    f = p.make()
    side = getattr(f, "side_value", np.nan)
    return float(side - SIDE_TOL * (side - f.optimum_value)) if np.isfinite(side) else np.nan


def _in_side(p, v: float) -> bool:
    """Whether a run whose best is ``v`` ended in a side basin of problem ``p``."""
    return bool(v >= _side_floor(p))


def escapes_more(hexlib_side: int, botorch_side: int) -> bool:
    """The side-basin requirement: hexlib ends fewer runs in a side basin than BoTorch, or none at all (when
    neither method ends any run there, nothing was left to escape)."""
    return hexlib_side < botorch_side or hexlib_side == 0


def _side_counts(p, cols, runs) -> dict[str, tuple[int, int]]:
    """method -> (seeds whose best is no better than the side basins' floor, seeds) on problem p."""
    return {m: (sum(_in_side(p, v) for v in runs(p.name, m).values()), len(runs(p.name, m))) for m in cols
            if runs(p.name, m)}


def _side_table(problems, seeds, cols, runs) -> None:
    for noisy in (False, True):
        rows = _side_problems(problems, noisy)
        if not rows:
            continue
        print()
        print("Side basins: seeds whose best value is no better than the second-deepest local minimum "
              "(the run has not reached the global basin's floor below the side basins)" if not noisy else
              "Side basins under noise: seeds whose recommendation's true value is no better than the second-deepest "
              "local minimum")
        print(f"{'problem':<22}" + "".join(f"{TITLES[m]:>17}" for m in cols))
        total: dict[str, list[int]] = {}
        for p in rows:
            counts = _side_counts(p, cols, runs)
            print(f"{p.name:<22}" + "".join(f"{f'{counts[m][0]}/{counts[m][1]}' if m in counts else '-':>17}"
                                            for m in cols))
            for m, (k, n) in counts.items():
                total.setdefault(m, [0, 0])
                total[m][0] += k
                total[m][1] += n
        print(f"{'all':<22}" + "".join(f"{f'{total[m][0]}/{total[m][1]}' if m in total else '-':>17}" for m in cols))


def _worst(v: dict[int, float]) -> tuple[int, float]:
    """(seed, score) of the worst run (the highest score; the lowest seed among equals)."""
    s = max(sorted(v), key=lambda k: v[k])
    return s, v[s]


def _worst_table(problems, seeds, cols, runs) -> None:
    print()
    print("Worst seeds: each method's worst run (its seed) beside its median, lower is better")
    print(f"{'problem':<22}" + "".join(f"{TITLES[m]:<34}" for m in cols))
    for p in problems:
        cells = []
        for m in cols:
            v = runs(p.name, m)
            if not v:
                cells.append("-")
                continue
            s, w = _worst(v)
            cells.append(f"{_fmt(w)} (seed {s}; median {_fmt(float(np.median(list(v.values()))))})")
        if any(c != "-" for c in cells):
            print(f"{p.name:<22}" + "".join(f"{c:<34}" for c in cells))


def _requirements(problems, seeds, scores, secs, runs, suite) -> bool:
    print()
    tag = "requirement" if suite == "full" else "check (quick, indicative)"
    ok = True

    def line(text: str, passed: bool | None) -> None:
        nonlocal ok
        verdict = "MISSING" if passed is None else ("PASS" if passed else "FAIL")
        if passed is not None:
            ok &= passed
        else:
            ok = False
        print(f"{tag}  {text}: {verdict}")

    for p in problems:
        hx = _hexlib_method(p)
        h = runs(p.name, hx)
        # the better of BoTorch and skopt; where neither is run (issue 28's noisy problems), qLogNEI
        candidates = [m for m in ("botorch", "skopt") if m in p.peers] or ["botorch-nei"]
        meds = {m: _stats(list(runs(p.name, m).values())) for m in candidates if runs(p.name, m)}
        if not h or not meds:
            line(f"{p.name}: hexlib within the IQR of the better peer", None)
            continue
        better = min(meds, key=lambda m: meds[m][0])
        hm = _stats(list(h.values()))[0]
        line(f"{p.name}: {TITLES[hx]} median {_fmt(hm)} <= q75 {_fmt(meds[better][2])} of the better peer "
             f"({TITLES[better]}, median {_fmt(meds[better][0])})", hm <= meds[better][2])
    def per_seed(p, peer: str, max_losses: int) -> None:
        """At most ``max_losses`` per 10 seeds of hexlib's (method for p) against ``peer``."""
        hx = _hexlib_method(p)
        h, b = runs(p.name, hx), runs(p.name, peer)
        if not h or not b:
            line(f"{p.name}: {TITLES[hx]} loses to {TITLES[peer]} on at most {max_losses} per 10 seeds", None)
            return
        w, l_, _ = _win_loss(h, b)
        n = len(set(h) & set(b))
        line(f"{p.name}: {TITLES[hx]} vs {TITLES[peer]} per seed {w}-{l_}, at most {max_losses * n // 10} losses "
             f"of {n}", l_ <= max_losses * n // 10)

    for p in problems:
        if "botorch" in p.peers:
            per_seed(p, "botorch", MAX_LOSSES)
    for name in KEEP_WINS:
        if name not in [p.name for p in problems]:
            continue
        h, b = runs(name, "hexlib"), runs(name, "botorch")
        if not h or not b:
            line(f"{name}: keeps its win over BoTorch", None)
            continue
        w, l_, _ = _win_loss(h, b)
        hm, bm = np.median(list(h.values())), np.median(list(b.values()))
        line(f"{name}: keeps its win over BoTorch (median {_fmt(hm)} < {_fmt(bm)}, seeds {w}-{l_})",
             bool(hm < bm and w >= l_))
    for p in problems:
        if not p.noise_sd or "botorch" not in p.peers:
            continue
        h, b = runs(p.name, "hexlib-nei"), runs(p.name, "botorch")
        if not h or not b:
            line(f"{p.name}: recommend() at least as good as BoTorch's posterior-mean recommendation", None)
            continue
        hm, bm = np.median(list(h.values())), np.median(list(b.values()))
        blocks = _blocks(seeds[p.name], SUITES[suite][1])
        also = ""
        if len(blocks) > 1:
            first = blocks[0]
            also = (f" (seeds {first[0]}-{first[-1]} alone: {_block_medians(h, [first])} against "
                    f"{_block_medians(b, [first])})" if all(s in h and s in b for s in first)
                    else f" (seeds {first[0]}-{first[-1]} alone: runs missing)")
        line(f"{p.name}: hexlib nei recommend() median {_fmt(hm)} <= BoTorch posterior-mean recommendation "
             f"{_fmt(bm)} over {len(h)} seeds{also}", bool(hm <= bm))
    for p in problems:
        if p.noise_sd:
            per_seed(p, "botorch-nei", MAX_NOISY_LOSSES)
    for p in problems:
        if p.kind != "single":
            continue
        h, r = runs(p.name, _hexlib_method(p)), runs(p.name, "random")
        if not h or not r:
            continue
        (sh, wh), (sr, wr) = _worst(h), _worst(r)
        line(f"{p.name}: {TITLES[_hexlib_method(p)]}'s worst seed {_fmt(wh)} (seed {sh}) <= random search's worst "
             f"{_fmt(wr)} (seed {sr})", wh <= wr)
    near = _near(problems, seeds, scores)
    if near:
        k, m = (sum(v[i] for v in near.values()) for i in (0, 1))
        line(f"near-repeats: {k} of {m} model-based proposals ({k / max(m, 1):.1%}) within {NEAR_REPEAT:g} of an "
             f"evaluated point, at most {MAX_NEAR_REPEATS:.0%}", k <= MAX_NEAR_REPEATS * m)
        for name, (k, m) in near.items():
            line(f"near-repeats on {name}: {k} of {m} ({k / max(m, 1):.1%}), at most {MAX_NEAR_REPEATS:.0%}",
                 k <= MAX_NEAR_REPEATS * m)
    rows = [p for p in _side_problems(problems) if runs(p.name, "hexlib") and runs(p.name, "botorch")]
    if rows:
        h_side = b_side = n_side = 0
        for p in rows:
            common = set(runs(p.name, "hexlib")) & set(runs(p.name, "botorch"))
            h_side += sum(_in_side(p, runs(p.name, "hexlib")[s]) for s in common)
            b_side += sum(_in_side(p, runs(p.name, "botorch")[s]) for s in common)
            n_side += len(common)
        line(f"side basins over {len(rows)} multimodal problems: hexlib {h_side} of {n_side} runs < BoTorch {b_side}",
             escapes_more(h_side, b_side))
    n = TIMING_N[-1]
    h, b = secs.get((n, "hexlib")), secs.get((n, "botorch"))
    if h and b:
        hm, bm = float(np.median(h)), float(np.median(b))
        line(f"s/iter at n={n}, d=6: hexlib {hm:.3f} <= {SPEED_RATIO} x BoTorch {bm:.3f} (ratio {hm / bm:.2f})",
             hm <= SPEED_RATIO * bm)
    else:
        line(f"s/iter at n={n}, d=6: hexlib <= {SPEED_RATIO} x BoTorch", None)
    if suite != "full":
        print("(--suite quick runs fewer problems and seeds than the requirements are stated for)")
    return ok


if __name__ == "__main__":
    raise SystemExit(main())
