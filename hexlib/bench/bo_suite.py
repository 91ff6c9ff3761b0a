"""Problems of the BO benchmark suites and the record of the peers' results.

A :class:`Problem` names a test function, its kind (``single``, ``mo`` or
``contextual``), its budget N and, for noisy ones, the noise level. The
``full`` suite holds every problem of the issue that set this benchmark up,
the ``quick`` suite a few of them with fewer seeds (same budgets, so the
peers' recorded runs serve both).

The peers' runs are deterministic (fixed seeds, one thread), and they cost
about twenty times hexlib's: BoTorch alone needs about an hour of CPU for
the full suite. So their scores are recorded in ``bo_peer_results.json``
beside this file, keyed by method, problem, budget and seed, together with
the versions that produced them; a run replays them unless asked to run the
peers live (``--peers live``), and any run that finds a key missing runs it
live. The timing section always runs every contender live, interleaved.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import numpy as np
from scipy.optimize import minimize

from hexlib.bo.testfunctions import (
    DTLZ2,
    ZDT1,
    ZDT2,
    Ackley,
    Alpine1,
    Branin,
    Colville,
    ContextualHartmann,
    Hartmann3,
    Hartmann4,
    Hartmann6,
    Levy,
    Michalewicz,
    MovingOptimum,
    Noisy,
    Perm,
    PhaseValley,
    Rosenbrock,
    Shekel,
    StyblinskiTang,
    Wells,
)

__all__ = ["NOISY_SEEDS", "PEER_RESULTS", "Problem", "SUITES", "PeerRecord"]

PEER_RESULTS = Path(__file__).with_name("bo_peer_results.json")
N_TEST_CONTEXTS = 8
#: Seeds of the noisy problems in the full suite. Over 30 seeds of hexlib's noisy EI on
#: Branin + N(0, 0.5^2), the medians of the three blocks of 10 seeds were 0.4517, 0.4171
#: and 0.4188: a spread of 0.035, more than the 0.005-0.03 between hexlib and BoTorch
#: that the noise requirement is about.
NOISY_SEEDS = 30


@dataclass(frozen=True)
class Problem:
    """One benchmark problem.

    Attributes:
        name: Row label.
        kind: ``"single"``, ``"mo"`` or ``"contextual"``.
        make: Builds the (noise-free) test function.
        n: Evaluations per run, the initial design included.
        noise_sd: Standard deviation of the observation noise (0: none).
        headline: Part of the issue's table (a row whose result is required).
        seeds: Seeds the ``full`` suite runs it with (0: the suite's number).
            The noisy problems take :data:`NOISY_SEEDS`: under noise the
            median of 10 seeds moves by more than the differences the
            requirements test (see there).
        periodic: Inputs that are phases, passed to hexlib's optimisers as
            ``periodic=`` (a hexlib user says so; the peers are run as a
            standard user would run them, on a box).
        peers: The peers run on it (those that apply to its kind).
    """

    name: str
    kind: str
    make: Callable
    n: int
    noise_sd: float = 0.0
    headline: bool = True
    seeds: int = 0
    periodic: tuple[int, ...] = ()
    peers: tuple[str, ...] = ("botorch", "botorch-nei", "skopt", "random")

    def function(self, seed: int):
        """The function a run with ``seed`` sees (noisy ones draw their noise from the seed)."""
        f = self.make()
        return Noisy(f, self.noise_sd, seed=10_000 + seed) if self.noise_sd else f

    def contexts(self, seed: int) -> np.ndarray:
        """Contexts of the n evaluations of a contextual run, shape (n x d_c)."""
        f = self.make()
        cb = f.context_bounds
        U = np.random.default_rng(20_000 + seed).random((self.n, len(cb)))
        return cb[:, 0] + U * (cb[:, 1] - cb[:, 0])

    def test_contexts(self) -> np.ndarray:
        """Unseen contexts the recommendation is scored at, shape (N_TEST_CONTEXTS x d_c)."""
        cb = self.make().context_bounds
        U = np.random.default_rng(777).random((N_TEST_CONTEXTS, len(cb)))
        return cb[:, 0] + U * (cb[:, 1] - cb[:, 0])


def contextual_optimum(f) -> Callable:
    """``c -> min over theta of f(theta, c)`` by a multi-start L-BFGS-B (cached per context)."""
    cache: dict[tuple, float] = {}
    starts = np.random.default_rng(0).random((32, len(f.bounds)))
    b = f.bounds

    def opt(c) -> float:
        key = tuple(np.round(np.asarray(c, dtype=float), 12))
        if key not in cache:
            best = np.inf
            for u in starts:
                x0 = b[:, 0] + u * (b[:, 1] - b[:, 0])
                res = minimize(lambda x: float(f(x, c)), x0, method="L-BFGS-B", bounds=b)
                best = min(best, float(res.fun))
            cache[key] = best
        return cache[key]

    return opt


#: Issue 28's problems are judged against BoTorch as a standard user runs it (qLogNEI under noise) and random search.
_ISSUE28_PEERS = ("botorch", "random")
_NOISY_PEERS = ("botorch-nei", "random")
_FULL = [
    Problem("Ackley-5", "single", lambda: Ackley(5), 60),
    Problem("Rosenbrock-4", "single", lambda: Rosenbrock(4), 50),
    Problem("Hartmann-3", "single", Hartmann3, 30),
    Problem("Michalewicz-5", "single", lambda: Michalewicz(5), 60),
    Problem("Levy-4", "single", lambda: Levy(4), 50),
    Problem("Styblinski-Tang-6", "single", lambda: StyblinskiTang(6), 80),
    Problem("Branin", "single", Branin, 40),
    Problem("Hartmann-6", "single", Hartmann6, 80),
    Problem("Shekel-10", "single", lambda: Shekel(10), 50),
    # Wells of similar depth (issue 20): side basins a few per cent above the global one.
    Problem("Wells-3", "single", lambda: Wells(3, (1.0, 0.93, 0.9, 0.87), 0.12, "gauss", 1, separation=0.3), 40),
    Problem("Cauchy-wells-4", "single",
            lambda: Wells(4, (1.0, 0.94, 0.91, 0.88, 0.85), 0.15, "cauchy", 1, separation=0.3), 50),
    Problem("Wells-5", "single", lambda: Wells(5, (1.0, 0.94, 0.91, 0.88, 0.85), 0.2, "gauss", 2, separation=0.3), 60),
    Problem("Wells-6", "single",
            lambda: Wells(6, (1.0, 0.94, 0.91, 0.88, 0.85, 0.82), 0.25, "gauss", 2, separation=0.3), 80),
    # Issue 28's problems from outside the suite: sharp valleys (Alpine-1, Shekel-5), a range of many orders of
    # magnitude (Perm, Colville), a phase input, and (below) two noisy 4-d landscapes with side basins.
    Problem("Colville-4", "single", Colville, 50, peers=_ISSUE28_PEERS),
    Problem("Alpine-1-5", "single", lambda: Alpine1(5), 60, peers=_ISSUE28_PEERS),
    Problem("Perm-4 (beta 10)", "single", lambda: Perm(4, 10.0), 50, peers=_ISSUE28_PEERS),
    Problem("Shekel-5", "single", lambda: Shekel(5), 50, peers=_ISSUE28_PEERS),
    Problem("PhaseValley-3", "single", PhaseValley, 30, periodic=PhaseValley.periodic,
            peers=_ISSUE28_PEERS),
    Problem("Branin+noise 0.5", "single", Branin, 40, noise_sd=0.5, seeds=NOISY_SEEDS),
    Problem("Hartmann-6+noise 0.1", "single", Hartmann6, 60, noise_sd=0.1, seeds=NOISY_SEEDS),
    Problem("Hartmann-4+noise 0.05", "single", Hartmann4, 50, noise_sd=0.05, seeds=NOISY_SEEDS,
            peers=_NOISY_PEERS),
    Problem("Wells-4+noise 0.05", "single", lambda: Wells(4, (1.0, 0.94, 0.91, 0.88, 0.85), 0.2, "gauss", 3,
                                                           separation=0.3), 50, noise_sd=0.05, seeds=NOISY_SEEDS,
            peers=_NOISY_PEERS),
    Problem("ZDT1-3", "mo", lambda: ZDT1(3), 60),
    Problem("ZDT2-3", "mo", lambda: ZDT2(3), 60),
    Problem("DTLZ2-4", "mo", lambda: DTLZ2(4), 60),
    Problem("MovingOptimum", "contextual", MovingOptimum, 40),
    Problem("Hartmann-6 (2 ctx)", "contextual", lambda: ContextualHartmann(2), 60),
]
_QUICK = ("Levy-4", "Styblinski-Tang-6", "Branin+noise 0.5", "ZDT1-3", "MovingOptimum")

#: suite name -> (problems, number of seeds)
SUITES: dict[str, tuple[list[Problem], int]] = {
    "full": (_FULL, 10),
    "quick": ([p for p in _FULL if p.name in _QUICK], 3),
}


@dataclass
class PeerRecord:
    """Recorded peer scores: ``key -> score`` (a float, or [hypervolume term, distance] for MO).

    Args:
        path: The JSON file.
    """

    path: Path = PEER_RESULTS
    versions: dict = field(default_factory=dict)
    scores: dict = field(default_factory=dict)

    @staticmethod
    def key(method: str, problem: Problem, seed: int) -> str:
        return f"{method}|{problem.name}|n={problem.n}|seed={seed}"

    def load(self) -> "PeerRecord":
        if self.path.exists():
            data = json.loads(self.path.read_text())
            self.versions, self.scores = data.get("versions", {}), data.get("scores", {})
        return self

    def save(self, versions: dict) -> None:
        self.versions = versions
        tmp = self.path.with_suffix(".tmp")
        tmp.write_text(json.dumps({"versions": versions, "scores": dict(sorted(self.scores.items()))}, indent=1))
        os.replace(tmp, self.path)


def problem(name: str) -> Problem:
    """The problem of the full suite called ``name``."""
    for p in _FULL:
        if p.name == name:
            return p
    raise ValueError(f"problem must be one of {[p.name for p in _FULL]}; got {name!r}")


def run_job(method: str, name: str, seed: int):
    """One run, in a worker process on one thread; returns (method, name, seed, score)."""
    from threadpoolctl import threadpool_limits

    from .bo_peers import RUNNERS

    if method.startswith("botorch"):
        import torch

        torch.set_num_threads(1)
    p = problem(name)
    f = p.function(seed)
    hexlib = method in ("hexlib", "hexlib-nei")
    kw = {"acquisition": "nei"} if method == "hexlib-nei" else {}
    if hexlib and p.periodic:
        kw["periodic"] = p.periodic
    runner = RUNNERS[p.kind]["hexlib" if hexlib else method]
    with threadpool_limits(1):
        if p.kind == "single":
            score = runner(f, p.n, seed, noisy=bool(p.noise_sd), **kw)
        elif p.kind == "mo":
            score = list(runner(f, p.n, seed))
        else:
            score = runner(f, p.n, seed, p.contexts(seed), p.test_contexts(), contextual_optimum(f))
    return method, name, seed, score
