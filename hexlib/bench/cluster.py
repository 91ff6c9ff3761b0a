"""Cluster benchmark: ``python -m hexlib.bench cluster``.

Runs notebook 01 at a small budget three ways — one local worker, two local workers, and a two-worker
Dask ``LocalCluster`` (the ``cluster`` extra) — and prints their wall times side by side, the speed-ups
over one worker, and whether the three runs' results are bit-identical. Results go to a temporary folder;
nothing in ``data/`` is touched.
"""
from __future__ import annotations

import argparse
import dataclasses
import os
import sys
import tempfile
import time

import numpy as np


def _timed(budget, profile: str, **kw):
    from hexlib.experiments import bo_walk

    with tempfile.TemporaryDirectory() as root:
        t = time.perf_counter()
        result = bo_walk.run(bo_walk.EXPERIMENT.context(budget=budget, profile=profile, root=root, **kw))
        return time.perf_counter() - t, result


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m hexlib.bench cluster", description=__doc__.split("\n")[0])
    parser.add_argument("--reps", type=int, default=4, help="BO and random repetitions per gait (default 4)")
    parser.add_argument("--iters", type=int, default=20, help="evaluations per repetition (default 20)")
    parser.add_argument("--profile", choices=("authors", "robot"), default="robot")
    args = parser.parse_args(argv)
    if args.reps < 1 or args.iters < 11:
        parser.error(f"--reps must be >= 1 and --iters >= 11 (10 design points and one model step); "
                     f"got {args.reps}, {args.iters}")
    try:
        import distributed
    except ImportError:
        print("needs the `cluster` extra (dask, distributed): it is in environment.lock", file=sys.stderr)
        return 2
    from hexlib.budget import BUDGETS

    budget = dataclasses.replace(BUDGETS["paper"], name="cluster-bench", walk_reps=args.reps,
                                 walk_iters=args.iters, committed=False)
    one, r1 = _timed(budget, args.profile, n_jobs=1)
    two, r2 = _timed(budget, args.profile, n_jobs=2)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, distributed.Client(cluster):
        dask, r3 = _timed(budget, args.profile, cluster=cluster.scheduler_address)
    same = all(np.array_equal(r1.data[m][f], r.data[m][f]) for r in (r2, r3) for m in r1.data for f in r1.data[m])
    n = sum(v["objective"].size for v in r1.data.values())
    print(f"notebook 01 under {args.profile}: {args.reps} repetitions x {args.iters} evaluations per gait and method "
          f"({n} trials of {r1.provenance.trial_s:g} s), on {os.cpu_count()} cores")
    print(f"  1 local worker          {one:7.1f} s")
    print(f"  2 local workers         {two:7.1f} s   speed-up {one / two:.2f}x")
    print(f"  2-worker LocalCluster   {dask:7.1f} s   speed-up {one / dask:.2f}x")
    print(f"  results bit-identical across the three: {same}")
    return 0 if same else 1
