"""What every experiment shares: where results go, seeding, resumable parallel repetitions, claims.

An experiment is a set of independent *tasks* (a repetition of one optimiser on one gait, say), each a
top-level function ``fn(config, seed) -> dict of arrays``. :func:`run_tasks` runs the missing ones in
parallel on the machine's cores (joblib), saves each to ``<root>/results/<experiment>/<key>.npz`` as
soon as it finishes, and on a rerun loads the finished ones instead of recomputing them. A file
written for another budget, seed, configuration or hexlib version is not mixed in: it is reported
and recomputed.

The root is ``data/`` for the paper budget (the committed results) and ``build/smoke/`` for the smoke
budget, so a test run never touches the paper's results.
"""
from __future__ import annotations

import time
import warnings
import zlib
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np
from joblib import Parallel, delayed
from tqdm.auto import tqdm

import hexlib
from hexlib.budget import Budget
from hexlib.robot.scene import DATA_DIR
from hexlib.storage import ResultFileError, load_npz, provenance, save_json, save_npz

BUILD_DIR = DATA_DIR.parent / "build"


def output_root(budget: Budget, root: "str | Path | None" = None) -> Path:
    """Where a budget's results and figures go: ``root`` if given, else data/ (paper) or build/smoke/."""
    if root is not None:
        return Path(root)
    return DATA_DIR if budget.name == "paper" else BUILD_DIR / budget.name


def results_dir(name: str, budget: Budget, root: "str | Path | None" = None) -> Path:
    """``<root>/results/<name>/``."""
    return output_root(budget, root) / "results" / name


def task_seed(seed: int, key: str) -> int:
    """A 63-bit seed for task ``key`` from the experiment's ``seed``: independent of the run order."""
    return int(np.random.SeedSequence([int(seed), zlib.crc32(key.encode())]).generate_state(2, np.uint64)[0] >> 1)


def _expected_meta(name: str, key: str, budget: Budget, seed: int, config: dict) -> dict:
    return {"experiment": name, "key": key, "budget": budget.name, "seed": int(seed), "config": config,
            "hexlib": hexlib.__version__}


def _load_if_current(path: Path, expected: dict) -> dict | None:
    if not path.exists():
        return None
    try:
        meta, arrays = load_npz(path)
    except ResultFileError as err:
        warnings.warn(f"{err}; recomputing it", stacklevel=3)
        return None
    stale = {k: (meta.get(k), v) for k, v in expected.items() if meta.get(k) != v}
    if stale:
        what = ", ".join(f"{k}: file {a!r} vs run {b!r}" for k, (a, b) in stale.items())
        warnings.warn(f"{path} was written by another run ({what}); recomputing it", stacklevel=3)
        return None
    return arrays


def run_tasks(name: str, tasks: dict[str, dict], fn: Callable[[dict, int], dict], budget: Budget, seed: int,
              units: int = 1, desc: str | None = None, n_jobs: int | None = None,
              root: "str | Path | None" = None) -> dict[str, dict[str, np.ndarray]]:
    """Run (or load) every task of an experiment.

    Args:
        name: experiment name, e.g. "01_bo_walk".
        tasks: key → JSON-able configuration passed to ``fn``.
        fn: top-level function ``fn(config, seed) -> {name: array}``.
        budget: the budget (recorded with every file).
        seed: the experiment's seed; task seeds derive from it and the key.
        units: iterations per task, for the progress bar.
        desc: progress bar label.
        n_jobs: parallel workers (default: all cores).
        root: output root (default :func:`output_root` of the budget).

    Returns:
        key → arrays, in the order of ``tasks``.
    """
    out_dir = results_dir(name, budget, root)
    done, todo = {}, []
    for key, config in tasks.items():
        arrays = _load_if_current(out_dir / f"{key}.npz", _expected_meta(name, key, budget, seed, config))
        if arrays is None:
            todo.append(key)
        else:
            done[key] = arrays
    bar = tqdm(total=len(tasks) * units, initial=len(done) * units, desc=desc or name, unit="it")
    bar.set_postfix_str(f"{len(done)}/{len(tasks)} tasks")
    if todo:
        jobs = (delayed(_run_one)(key, tasks[key], fn, task_seed(seed, key)) for key in todo)
        for key, arrays, seconds in Parallel(n_jobs=n_jobs or -1, return_as="generator_unordered")(jobs):
            meta = {**_expected_meta(name, key, budget, seed, tasks[key]), "task_seed": task_seed(seed, key),
                    "wall_time_s": seconds, "provenance": provenance()}
            save_npz(out_dir / f"{key}.npz", meta, **arrays)
            done[key] = arrays
            bar.update(units)
            bar.set_postfix_str(f"{len(done)}/{len(tasks)} tasks")
    bar.close()
    return {key: done[key] for key in tasks}


def _run_one(key: str, config: dict, fn, seed: int):
    start = time.perf_counter()
    arrays = fn(config, seed)
    return key, arrays, time.perf_counter() - start


@dataclass(frozen=True)
class Claim:
    """One of the paper's claims, measured.

    Attributes:
        number: the claim's number in REPRODUCTION.md.
        paper: what the paper states.
        measured: what we measured, in words and numbers.
        holds: whether the claim holds in our simulator.
        notebook: where it is measured.
    """

    number: int
    paper: str
    measured: str
    holds: bool
    notebook: str

    def as_dict(self) -> dict:
        """JSON-ready form."""
        return {"number": self.number, "paper": self.paper, "measured": self.measured, "holds": bool(self.holds),
                "notebook": self.notebook}


def claims_table(claims: list[Claim]) -> str:
    """A plain-text table: claim, paper, measured, holds."""
    lines = []
    for c in claims:
        lines += [f"Claim {c.number} [{'holds' if c.holds else 'does NOT hold'}]",
                  f"  paper:    {c.paper}", f"  measured: {c.measured}"]
    return "\n".join(lines)


def write_summary(name: str, doc: dict, budget: Budget, seed: int, wall_time_s: float,
                  root: "str | Path | None" = None) -> Path:
    """``<root>/results/<name>/summary.json``: ``doc`` plus provenance."""
    full = {**doc, "provenance": provenance(seed=int(seed), budget=budget.name, wall_time_s=float(wall_time_s))}
    return save_json(results_dir(name, budget, root) / "summary.json", full)


def save_figure(fig, name: str, what: str, budget: "Budget | str | None" = None,
                root: "str | Path | None" = None) -> Path:
    """Save ``fig`` as ``<root>/figures/<name>_<what>.png`` (root: :func:`output_root` of the budget)."""
    from hexlib.budget import resolve_budget

    out = output_root(resolve_budget(budget), root) / "figures"
    out.mkdir(parents=True, exist_ok=True)
    path = out / f"{name}_{what}.png"
    fig.savefig(path, dpi=100, bbox_inches="tight")
    return path
