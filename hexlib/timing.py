"""Where a reproduction's time goes: per-process totals of a few categories, for ``reproduce``'s report.

Off unless ``$HEXLIB_TIMING_DIR`` names a folder (``reproduce`` sets one per notebook; kernels and their
worker processes inherit it). Then :func:`timed` blocks add their wall time to per-process totals,
written to ``<folder>/<pid>.json`` every few seconds and at exit; :func:`collect` sums the folder.

Categories: ``simulation`` (MuJoCo trials, their controls and metrics), ``video`` (off-screen
rendering, with the replays it needs) and ``task`` (an experiment's task: its trials plus the
optimiser's GP fits and acquisition search). A block inside a block of its own category counts once;
``simulation`` inside a ``task`` is also added to ``simulation in tasks``, so the optimiser's share is
``task − simulation in tasks``.
"""
from __future__ import annotations

import atexit
import contextlib
import json
import os
import time
from collections import defaultdict
from pathlib import Path

ENV = "HEXLIB_TIMING_DIR"
FLUSH_EVERY_S = 2.0
_totals: dict[str, float] = defaultdict(float)
_active: set[str] = set()
_last_flush = [0.0]


@contextlib.contextmanager
def timed(category: str):
    """Add the block's wall time to ``category`` (no-op unless ``$HEXLIB_TIMING_DIR`` is set)."""
    if category in _active or not os.environ.get(ENV):
        yield
        return
    _active.add(category)
    start = time.perf_counter()
    try:
        yield
    finally:
        seconds = time.perf_counter() - start
        _active.discard(category)
        _totals[category] += seconds
        if category == "simulation" and "task" in _active:
            _totals["simulation in tasks"] += seconds
        if time.perf_counter() - _last_flush[0] > FLUSH_EVERY_S:
            _flush()


def _flush() -> None:
    folder = os.environ.get(ENV)
    if not folder or not _totals:
        return
    _last_flush[0] = time.perf_counter()
    path = Path(folder) / f"{os.getpid()}.json"
    with contextlib.suppress(OSError):
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(".tmp")
        tmp.write_text(json.dumps(_totals))
        os.replace(tmp, path)


atexit.register(_flush)


def collect(folder: "str | Path") -> dict[str, float]:
    """Category → seconds, summed over every process that wrote to ``folder``."""
    out: dict[str, float] = defaultdict(float)
    for path in Path(folder).glob("*.json"):
        with contextlib.suppress(OSError, ValueError):
            for k, v in json.loads(path.read_text()).items():
                out[k] += float(v)
    return dict(out)
