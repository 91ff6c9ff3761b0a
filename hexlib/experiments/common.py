"""What every experiment shares: where results go, seeding, resumable parallel repetitions, claims.

An experiment is a set of independent *tasks* (a repetition of one optimiser on one gait, say), each a
top-level function ``fn(config, seed, checkpoint) -> dict of arrays``. :func:`run_tasks` runs the
missing ones in parallel on the machine's cores (joblib), saves each to
``<root>/results/<profile>/<experiment>/<key>.npz`` as soon as it finishes, and on a rerun loads the
finished ones instead of recomputing them. Inside a task, :func:`resumable_loop` checkpoints after
every evaluation (``<key>.partial.npz``: the rows so far and the optimiser's full state, written
atomically), so a task killed part-way continues from its last evaluation and ends bit-identical to
an uninterrupted run.

A result file is reused only if it was computed for the same experiment, key, budget, seed,
configuration (with paths relative to the repository, so a clone anywhere reuses it), simulator
profile and code — a fingerprint of hexlib's source and ``environment.lock``
(:func:`hexlib.storage.code_fingerprint`). Anything else is reported and recomputed; ``reproduce
--fresh`` recomputes everything. A summary records the commit and the compute time of the tasks it
summarises, not of the run that loaded them, and is rewritten only when its content changes, so
rerunning on cached results leaves the files as they are.

The root is ``data/`` for the paper budget (the committed results) and ``build/smoke/`` for the smoke
budget, so a test run never touches the paper's results.
"""
from __future__ import annotations

import contextlib
import functools
import io
import json
import os
import threading
import time
import warnings
import zlib
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np
from joblib import Parallel, delayed, parallel_config

import hexlib
from hexlib import progress, timing
from hexlib.budget import Budget
from hexlib.profiles import Profile, notebook_profile
from hexlib.robot.scene import DATA_DIR
from hexlib.storage import (ResultFileError, code_fingerprint, json_default, load_json, load_npz, provenance, save_bytes,
                            save_json, save_npz)

REPO_DIR = DATA_DIR.parent
BUILD_DIR = REPO_DIR / "build"
#: A Dask scheduler address here sends every experiment's tasks to that cluster (joblib's dask backend).
DASK_ENV = "HEXLIB_DASK_SCHEDULER"


def _dask_client(address: str):
    """The running client of that scheduler, or a new one (kept for the life of the process)."""
    try:
        from distributed import Client, default_client
    except ImportError as err:
        raise ValueError(f"{DASK_ENV}={address!r} needs dask.distributed: pip install 'hexlib[cluster]'") from err
    try:
        client = default_client()
        if client.scheduler.address == address:
            return client
    except ValueError:  # no client yet
        pass
    return _new_client(address, Client)


def check_cluster(address: str, timeout_s: float = 10.0) -> str:
    """Return ``address`` if a Dask scheduler answers there.

    Raises:
        ValueError: dask.distributed is not installed, the address is malformed (it must look like
            ``tcp://host:8786``), or no scheduler answers within ``timeout_s``.
    """
    try:
        from distributed import Client
        from distributed.comm import parse_address
        from distributed.comm.registry import backends
    except ImportError as err:
        raise ValueError(f"cluster {address!r} needs dask.distributed: pip install 'hexlib[cluster]'") from err
    try:
        scheme, location = parse_address(address, strict=True)
        host, _, port = location.rpartition(":")
        if scheme not in backends:
            raise ValueError(f"unknown protocol {scheme!r}")
        if scheme != "inproc" and not (host and port.isdigit()):
            raise ValueError("it needs host:port")
    except ValueError as err:
        raise ValueError(f"cluster must be a Dask scheduler address such as tcp://host:8786; got {address!r} "
                         f"({err})") from None
    try:
        with Client(address, timeout=timeout_s):
            pass
    except (OSError, TimeoutError) as err:
        raise ValueError(f"cluster {address!r}: no Dask scheduler answers there ({type(err).__name__})") from None
    return address


@functools.lru_cache(maxsize=4)
def _new_client(address: str, client_class):
    return client_class(address)


def _backend(n_jobs: int | None):
    """Dask when ``$HEXLIB_DASK_SCHEDULER`` names a scheduler (and the tasks may leave this process).

    Locally, loky's worker processes die with the process that started them (see
    :func:`_die_with_parent`): a killed run leaves no orphan computing and writing results.
    """
    address = os.environ.get(DASK_ENV)
    if n_jobs == 1:
        return contextlib.nullcontext()
    if not address:
        return parallel_config(backend="loky", initializer=_die_with_parent)
    _dask_client(address)
    return parallel_config(backend="dask")


def _die_with_parent(poll_s: float = 0.5) -> None:
    """Exit this worker process as soon as its parent is gone (its parent pid changes).

    Runs once in every loky worker. A watching thread rather than Linux's ``PR_SET_PDEATHSIG``, which
    fires when the *thread* that started the worker ends, and loky may start workers from a thread.
    """
    parent = os.getppid()

    def watch():
        while os.getppid() == parent:
            time.sleep(poll_s)
        os._exit(1)

    threading.Thread(target=watch, name="hexlib-die-with-parent", daemon=True).start()


#: The contextual experiments' GP kernel (04, 05, 06): the authors' GPy Matern-5/2 ARD GP (REPRODUCTION.md,
#: "The original setup"), not ContextualBO's default, which chooses the kernel by evidence.
CBO_KERNEL = "matern52"


def output_root(budget: Budget, root: "str | Path | None" = None) -> Path:
    """Where a budget's results and figures go: ``root`` if given, else data/ (paper), data/ablation/
    (notebook 08's reduced budget, also committed) or build/<budget>/ (smoke)."""
    if root is not None:
        return Path(root)
    return {"paper": DATA_DIR, "ablation": DATA_DIR / "ablation"}.get(budget.name, BUILD_DIR / budget.name)


def results_dir(name: str, budget: Budget, root: "str | Path | None" = None,
                profile: "Profile | str | None" = None) -> Path:
    """``<root>/results/<profile>/<name>/``."""
    return output_root(budget, root) / "results" / notebook_profile(profile).name / name


def portable(path: "str | Path") -> str:
    """``path`` relative to the repository when it lies inside it (as configs store paths), else absolute."""
    path = Path(path).resolve()
    with contextlib.suppress(ValueError):
        return path.relative_to(REPO_DIR).as_posix()
    return str(path)


def resolve(path: str) -> Path:
    """The file a :func:`portable` path names, in this clone."""
    return Path(path) if Path(path).is_absolute() else REPO_DIR / path


def task_profile(config: dict) -> Profile:
    """The simulator profile a task runs under (put into its config by :func:`run_tasks`)."""
    return Profile.from_dict(config["profile"])


def task_seed(seed: int, key: str) -> int:
    """A 63-bit seed for task ``key`` from the experiment's ``seed``: independent of the run order."""
    return int(np.random.SeedSequence([int(seed), zlib.crc32(key.encode())]).generate_state(2, np.uint64)[0] >> 1)


def _expected_meta(name: str, key: str, budget: Budget, seed: int, config: dict) -> dict:
    meta = {"experiment": name, "key": key, "budget": budget.name, "seed": int(seed), "config": config,
            "hexlib": hexlib.__version__, "code": code_fingerprint()}
    return json.loads(json.dumps(meta))  # as it reads back from a file: tuples become lists


def _load_if_current(path: Path, expected: dict, with_meta: bool = False):
    """The arrays of ``path`` (and its metadata, ``with_meta``) if it was written for ``expected``; else None."""
    if not path.exists():
        return None
    try:
        meta, arrays = load_npz(path)
    except ResultFileError as err:
        warnings.warn(f"{err}; recomputing it", stacklevel=3)
        return None
    stale = {k: (meta.get(k), v) for k, v in expected.items() if meta.get(k) != v}
    if stale:
        what = ", ".join(_difference(k, a, b) for k, (a, b) in stale.items())
        warnings.warn(f"{path} was written by another run ({what}); recomputing it", stacklevel=3)
        return None
    return (meta, arrays) if with_meta else arrays


def _difference(key: str, old, new) -> str:
    """One stale field, briefly: the values of scalars, the differing entries of dicts, "differs" for long values."""
    if isinstance(old, dict) and isinstance(new, dict):
        keys = sorted(k for k in set(old) | set(new) if old.get(k) != new.get(k))
        return f"{key}: " + ", ".join(_difference(k, old.get(k), new.get(k)) for k in keys)
    if max(len(repr(old)), len(repr(new))) > 60:
        return f"{key} differs"
    return f"{key}: file {old!r} vs run {new!r}"


class TaskResults(dict):
    """key → arrays of every task of a :func:`run_tasks` call, in order; ``meta``: key → the file's metadata."""

    def __init__(self, arrays: dict, meta: dict):
        super().__init__(arrays)
        self.meta = meta


def run_tasks(name: str, tasks: dict[str, dict], fn: Callable[[dict, int], dict], budget: Budget, seed: int,
              units: int = 1, desc: str | None = None, n_jobs: int | None = None,
              root: "str | Path | None" = None, profile: "Profile | str | None" = None) -> TaskResults:
    """Run (or load) every task of an experiment.

    Args:
        name: experiment name, e.g. "01_bo_walk".
        tasks: key → JSON-able configuration passed to ``fn`` (with "profile" added, see
            :func:`task_profile`).
        fn: top-level function ``fn(config, seed) -> {name: array}``.
        budget: the budget (recorded with every file).
        seed: the experiment's seed; task seeds derive from it and the key.
        units: iterations per task, for the progress bar.
        desc: progress bar label.
        n_jobs: parallel workers (default: all cores).
        root: output root (default :func:`output_root` of the budget).
        profile: the simulator profile the tasks run under (default: the notebook's, see
            :func:`hexlib.profiles.notebook_profile`).

    Returns:
        key → arrays, in the order of ``tasks``, and each file's metadata.
    """
    prof = notebook_profile(profile)
    tasks = {key: {**config, "profile": prof.as_dict()} for key, config in tasks.items()}
    out_dir = results_dir(name, budget, root, prof)
    done, metas, todo = {}, {}, []
    for key, config in tasks.items():
        loaded = _load_if_current(out_dir / f"{key}.npz", _expected_meta(name, key, budget, seed, config), with_meta=True)
        if loaded is None:
            todo.append(key)
        else:
            metas[key], done[key] = loaded
    bar = progress.bar(total=len(tasks) * units, initial=len(done) * units, desc=desc or name, unit="it")
    bar.set_postfix_str(f"{len(done)}/{len(tasks)} tasks")
    if todo:
        jobs = (delayed(_run_one)(key, tasks[key], fn, task_seed(seed, key),
                                  Checkpoint(out_dir / f"{key}.partial.npz", _expected_meta(name, key, budget, seed, tasks[key])))
                for key in todo)
        with _backend(n_jobs):
            finished = Parallel(n_jobs=n_jobs or -1, return_as="generator_unordered")(jobs)
            for key, arrays, seconds in finished:
                meta = {**_expected_meta(name, key, budget, seed, tasks[key]), "task_seed": task_seed(seed, key),
                        "wall_time_s": seconds, "provenance": provenance()}
                save_npz(out_dir / f"{key}.npz", meta, **arrays)
                (out_dir / f"{key}.partial.npz").unlink(missing_ok=True)
                done[key], metas[key] = arrays, meta
                bar.update(units)
                bar.set_postfix_str(f"{len(done)}/{len(tasks)} tasks")
    bar.close()
    return TaskResults({key: done[key] for key in tasks}, {key: metas[key] for key in tasks})


def _run_one(key: str, config: dict, fn, seed: int, checkpoint: "Checkpoint"):
    start = time.perf_counter()
    with timing.timed("task"):
        arrays = fn(config, seed, checkpoint)
    return key, arrays, time.perf_counter() - start


class Checkpoint:
    """The partial state of one task, replaced atomically after every evaluation.

    Args:
        path: the ``<key>.partial.npz`` file.
        meta: what identifies the task (experiment, key, budget, seed, config, version); a partial
            file with other metadata is ignored with a warning.
    """

    def __init__(self, path: Path, meta: dict):
        self.path = Path(path)
        self.meta = meta

    def load(self) -> tuple[dict[str, list], bytes | None] | None:
        """(rows so far, the optimiser's saved state) or None when there is nothing to resume."""
        arrays = _load_if_current(self.path, self.meta)
        if arrays is None:
            return None
        opt = arrays.pop("__optimizer__", None)
        rows = {k[len("row_"):]: list(v) for k, v in arrays.items() if k.startswith("row_")}
        return rows, (opt.tobytes() if opt is not None else None)

    def save(self, rows: dict[str, list], optimizer=None) -> None:
        """Write the rows so far and, if given, the optimiser's full state (its own npz, as bytes)."""
        arrays = {f"row_{k}": np.asarray(v) for k, v in rows.items()}
        if optimizer is not None:
            buf = io.BytesIO()
            optimizer.save(buf)
            arrays["__optimizer__"] = np.frombuffer(buf.getvalue(), dtype=np.uint8)
        save_npz(self.path, self.meta, durable=False, **arrays)


def resumable_loop(make, step, iters: int, checkpoint: "Checkpoint | None"):
    """Run ``step(optimizer, i) -> row`` for i < iters, checkpointing after each step.

    Args:
        make: builds a fresh optimiser (anything with ``save(file)`` and a class ``load(file)``).
        step: one ask–evaluate–tell; returns a dict of scalars or arrays for this evaluation.
        iters: number of evaluations.
        checkpoint: where to save and resume (None: no checkpoints).

    Returns:
        (rows as field → stacked array, the optimiser).
    """
    opt, rows = make(), {}
    state = checkpoint.load() if checkpoint is not None else None
    if state is not None:
        rows, blob = state
        if blob is not None:
            opt = type(opt).load(io.BytesIO(blob))
    done = len(next(iter(rows.values()))) if rows else 0
    for i in range(done, iters):
        for k, v in step(opt, i).items():
            rows.setdefault(k, []).append(v)
        if checkpoint is not None:
            checkpoint.save(rows, opt)
    return {k: np.asarray(v) for k, v in rows.items()}, opt


#: The paper's claims, in our words, numbered in the order the notebooks measure them, and the notebook of each.
PAPER_CLAIMS = {
    1: ("BO learns to walk from scratch within 50 iterations, for all four gaits.", "01_bo_walk"),
    2: ("After optimisation, wave and ripple are the fastest gaits (about 1 cm/s).", "01_bo_walk"),
    3: ("In the speed–energy fronts, tripod dominates below about 0.6 cm/s and ripple above it.", "02_parego_fronts"),
    4: ("The fastest gait found without predefined gait phases beats ripple, the fastest nature-inspired gait, "
        "by almost 50%, even while curved paths are penalised.", "03_free_gait"),
    5: ("cBO interpolates smoothly between the training inclines and generalises over a wider interval; on a new "
        "incline it reaches high speed in fewer experiments than BO from scratch.", "04_incline_cbo"),
    6: ("With contextual BO the walker learns to reach all five target points within 250 iterations.", "05_curving_cbo"),
    7: ("Primitives learned from the cBO data hit targets more accurately than cBO itself, with the same data.",
        "06_primitive_model"),
    8: ("A sequence of learned primitives, planned with the model, navigates the maze in simulation.", "07_maze"),
}


@dataclass(frozen=True)
class Claim:
    """One of the paper's claims, measured.

    Attributes:
        number: the claim's number in :data:`PAPER_CLAIMS`.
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

    @classmethod
    def of(cls, number: int, measured: str, holds: bool) -> "Claim":
        """Claim ``number`` of :data:`PAPER_CLAIMS` with what we measured."""
        paper, notebook = PAPER_CLAIMS[number]
        return cls(number, paper, measured, bool(holds), notebook)

    def as_dict(self) -> dict:
        """JSON-ready form."""
        return {"number": self.number, "paper": self.paper, "measured": self.measured, "holds": bool(self.holds),
                "notebook": self.notebook}


def count(n: int, noun: str) -> str:
    """``count(1, "repetition")`` → "1 repetition"; ``count(3, "repetition")`` → "3 repetitions"."""
    return f"{n} {noun}{'' if n == 1 else 's'}"


def run_note(name: str, budget: Budget, wall_time_s: float, root: "str | Path | None" = None,
             profile: "Profile | str | None" = None) -> str:
    """What a notebook prints after an experiment ran: its wall time and where its results are.

    A rerun loads the finished tasks instead of recomputing them, so its time can be a fraction of a
    second: it is printed with two significant digits, never as "0 s".
    """
    where = results_dir(name, budget, root, profile)
    with contextlib.suppress(ValueError):
        where = where.relative_to(DATA_DIR.parent)
    seconds = f"{wall_time_s:.2g} s" if wall_time_s < 10 else f"{wall_time_s:.0f} s"
    return f"{seconds}; results in {where}/ (finished tasks are loaded from there, not recomputed)"


def claims_table(claims: list[Claim]) -> str:
    """A plain-text table: claim, paper, measured, holds."""
    lines = []
    for c in claims:
        lines += [f"Claim {c.number} [{'holds' if c.holds else 'does NOT hold'}]",
                  f"  paper:    {c.paper}", f"  measured: {c.measured}"]
    return "\n".join(lines)


def write_summary(name: str, doc: dict, budget: Budget, seed: int, tasks: list[TaskResults],
                  root: "str | Path | None" = None, profile: "Profile | str | None" = None) -> Path:
    """``<root>/results/<profile>/<name>/summary.json``: ``doc`` plus the provenance of the tasks it summarises.

    The provenance names the versions, code fingerprint and git commit(s) that computed the tasks and
    their total compute time, all read from the task files: loading cached results gives the same
    summary, and the file is not rewritten when nothing changed.
    """
    prof = notebook_profile(profile)
    metas = [m for t in tasks for m in t.meta.values()]
    versions = {k: v for k, v in metas[0]["provenance"].items() if k != "git_commit"} if metas else {}
    full = {**doc, "profile": prof.name, "provenance": {
        **versions, "code": metas[0]["code"] if metas else code_fingerprint(),
        "git_commits": sorted({m["provenance"]["git_commit"] for m in metas}),
        "compute_s": round(sum(float(m["wall_time_s"]) for m in metas), 1),
        "seed": int(seed), "budget": budget.name}}
    return save_json_if_changed(results_dir(name, budget, root, prof) / "summary.json", full)


def save_json_if_changed(path: Path, doc: dict) -> Path:
    """Write ``doc`` to ``path`` unless the file already holds exactly that document."""
    with contextlib.suppress(ResultFileError):
        if load_json(path) == json.loads(json.dumps(doc, default=json_default)):
            return Path(path)
    return save_json(path, doc)


def save_figure(fig, name: str, what: str, budget: "Budget | str | None" = None,
                root: "str | Path | None" = None, profile: "Profile | str | None" = None,
                cross_profile: bool = False) -> Path:
    """Save ``fig`` as ``<root>/figures/<profile>/<name>_<what>.png`` (unless that file holds the same image).

    A figure of a notebook that compares the profiles (``cross_profile``) goes to ``<root>/figures/``.
    """
    from hexlib.budget import resolve_budget

    out = output_root(resolve_budget(budget), root) / "figures"
    if not cross_profile:
        out = out / notebook_profile(profile).name
    out.mkdir(parents=True, exist_ok=True)
    path = out / f"{name}_{what}.png"
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=100, bbox_inches="tight")
    if not (path.exists() and path.read_bytes() == buf.getvalue()):
        save_bytes(path, buf.getvalue())
    return path


def remove_results(names: list[str], budget: Budget, profile: "Profile | str | None" = None,
                   root: "str | Path | None" = None) -> list[Path]:
    """Delete the result folders of experiments ``names`` (``reproduce --fresh``); returns what was removed."""
    import shutil

    removed = []
    for name in names:
        folder = results_dir(name, budget, root, profile)
        if folder.exists():
            shutil.rmtree(folder)
            removed.append(folder)
    return removed
