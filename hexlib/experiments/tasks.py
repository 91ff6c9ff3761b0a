"""Running an experiment's tasks: in parallel, cached, checkpointed, and keyed on the code they run.

An experiment is a set of independent *tasks* (a repetition of one optimiser on one gait, say), each a
top-level function ``fn(config, seed, checkpoint, profile) -> dict of arrays``, given the run's
:class:`~hexlib.profiles.Profile` object (its config carries the profile's description, for the key).
:func:`run_tasks` runs the missing ones of a :class:`~hexlib.experiments.context.RunContext` in parallel on
the machine's cores (joblib; a Dask cluster when the context names one),
saves each to ``<root>/results/<profile>/<experiment>/<key>.npz`` as soon as it finishes, and on a
rerun loads the finished ones instead of recomputing them. Inside a task, :func:`resumable_loop`
checkpoints after every evaluation (``<key>.partial.npz``: the rows so far and the optimiser's full
state, written atomically), so a task killed part-way continues from its last evaluation and ends
bit-identical to an uninterrupted run.

A result file is reused only if it was computed for the same experiment, key, budget, seed,
configuration (with paths relative to the repository, so a clone anywhere reuses it), simulator
profile and code. *Code* is the fingerprint of the module the task function lives in and of every
hexlib module it imports (:func:`hexlib.storage.module_fingerprint`), so an edit recomputes only the
experiments whose tasks run the edited code. Anything else is reported and recomputed.

A budget that extends another (``decisive`` adds repetitions to ``paper``: :attr:`Budget.reuses`) loads
the other's file for a task that is the same in both — same key, configuration, seed and code — instead
of recomputing it.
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
from pathlib import Path
from typing import Callable

import numpy as np
from joblib import Parallel, delayed, parallel_config

import hexlib
from hexlib import progress, timing
from hexlib.budget import Budget
from hexlib.experiments.context import RunContext
from hexlib.storage import ResultFileError, code_fingerprint, load_npz, module_fingerprint, provenance, save_npz


def _dask_client(address: str):
    """The running client of that scheduler, or a new one (kept for the life of the process)."""
    try:
        from distributed import Client, default_client
    except ImportError as err:
        raise ValueError(f"cluster {address!r} needs dask.distributed: pip install 'hexlib[cluster]'") from err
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


def _backend(n_jobs: int | None, cluster: str | None):
    """Dask when the run names a scheduler (and the tasks may leave this process).

    Locally, loky's worker processes die with the process that started them (see
    :func:`_die_with_parent`): a killed run leaves no orphan computing and writing results.
    """
    if n_jobs == 1:
        return contextlib.nullcontext()
    if not cluster:
        return parallel_config(backend="loky", initializer=_die_with_parent)
    _dask_client(cluster)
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


def task_seed(seed: int, key: str) -> int:
    """A 63-bit seed for task ``key`` from the experiment's ``seed``: independent of the run order."""
    return int(np.random.SeedSequence([int(seed), zlib.crc32(key.encode())]).generate_state(2, np.uint64)[0] >> 1)


def task_code(fn: Callable) -> str:
    """The code fingerprint of a task function: that of the hexlib module it is defined in (see the module
    docstring); for a function of your own, all of hexlib's and your module's source."""
    while hasattr(fn, "func"):  # functools.partial
        fn = fn.func
    try:
        return module_fingerprint(fn.__module__)
    except ValueError:  # not a hexlib module
        import hashlib
        import inspect

        try:
            source = inspect.getsource(inspect.getmodule(fn) or fn)
        except (OSError, TypeError):  # defined in a notebook or at a prompt: its compiled code
            source = repr((fn.__code__.co_code, fn.__code__.co_consts, fn.__code__.co_names))
        return hashlib.sha256((code_fingerprint() + source).encode()).hexdigest()[:16]


def _expected_meta(name: str, key: str, budget: str, seed: int, config: dict, code: str) -> dict:
    meta = {"experiment": name, "key": key, "budget": budget, "seed": int(seed),
            "config": config, "hexlib": hexlib.__version__, "code": code}
    return json.loads(json.dumps(meta))  # as it reads back from a file: tuples become lists


def _load_if_current(path: Path, expected: dict, with_meta: bool = False, quiet: bool = False):
    """The arrays of ``path`` (and its metadata, ``with_meta``) if it was written for ``expected``; else None.

    A file written for something else is reported (unless ``quiet``: a file merely looked at for reuse).
    """
    if not path.exists():
        return None
    try:
        meta, arrays = load_npz(path)
    except ResultFileError as err:
        warnings.warn(f"{err}; recomputing it", stacklevel=3)
        return None
    stale = {k: (meta.get(k), v) for k, v in expected.items() if meta.get(k) != v}
    if stale and quiet:
        return None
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


def run_tasks(ctx: RunContext, tasks: dict[str, dict], fn: Callable[..., dict], units: "int | dict[str, int]" = 1,
              desc: str | None = None) -> TaskResults:
    """Run (or load) every task of an experiment run.

    Args:
        ctx: the run: its experiment names the results folder, its budget and seed are recorded with every
            file (task seeds derive from the seed and the key), its profile is given to every task (and its
            description added to every config as "profile"), its workers or cluster run them.
        tasks: key → JSON-able configuration passed to ``fn``.
        fn: top-level function ``fn(config, seed, checkpoint, profile) -> {name: array}``.
        units: iterations per task, for the progress bar (a dict: per task key).
        desc: progress bar label (default: the experiment's name).

    Returns:
        key → arrays, in the order of ``tasks``, and each file's metadata.
    """
    name, budget, seed = ctx.name, ctx.budget, ctx.seed
    tasks = {key: {**config, "profile": ctx.profile.as_config()} for key, config in tasks.items()}
    out_dir, reuse_dir = ctx.results_dir, ctx.reused_results_dir
    code = task_code(fn)
    done, metas, todo = {}, {}, []
    for key, config in tasks.items():
        loaded = _load_if_current(out_dir / f"{key}.npz", _expected_meta(name, key, budget.name, seed, config, code),
                                  with_meta=True)
        if loaded is None and reuse_dir is not None:  # the same task of the budget this one extends
            loaded = _load_if_current(reuse_dir / f"{key}.npz", _expected_meta(name, key, budget.reuses, seed, config,
                                                                               code), with_meta=True, quiet=True)
        if loaded is None:
            todo.append(key)
        else:
            metas[key], done[key] = loaded
    size = (lambda key: units[key]) if isinstance(units, dict) else (lambda key: units)
    bar = progress.bar(total=sum(size(k) for k in tasks), initial=sum(size(k) for k in done), desc=desc or name, unit="it")
    bar.set_postfix_str(f"{len(done)}/{len(tasks)} tasks")
    if todo:
        jobs = (delayed(_run_one)(key, tasks[key], fn, task_seed(seed, key), ctx.profile,
                                  Checkpoint(out_dir / f"{key}.partial.npz",
                                             _expected_meta(name, key, budget.name, seed, tasks[key], code)))
                for key in todo)
        with _backend(ctx.n_jobs, ctx.cluster):
            finished = Parallel(n_jobs=ctx.n_jobs or -1, return_as="generator_unordered")(jobs)
            for key, arrays, seconds in finished:
                meta = {**_expected_meta(name, key, budget.name, seed, tasks[key], code), "task_seed": task_seed(seed, key),
                        "wall_time_s": seconds, "provenance": provenance()}
                save_npz(out_dir / f"{key}.npz", meta, **arrays)
                (out_dir / f"{key}.partial.npz").unlink(missing_ok=True)
                done[key], metas[key] = arrays, meta
                bar.update(size(key))
                bar.set_postfix_str(f"{len(done)}/{len(tasks)} tasks")
    bar.close()
    return TaskResults({key: done[key] for key in tasks}, {key: metas[key] for key in tasks})


def _run_one(key: str, config: dict, fn, seed: int, profile, checkpoint: "Checkpoint"):
    start = time.perf_counter()
    with timing.timed("task"):
        arrays = fn(config, seed, checkpoint, profile)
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


