"""Progress bars: ``tqdm.auto`` everywhere, followed from outside a kernel by ``hexlib reproduce``.

:func:`bar` is a ``tqdm.auto`` bar: a widget in JupyterLab (ipywidgets), text on a terminal. When
``$HEXLIB_PROGRESS`` names a file, as ``hexlib reproduce`` sets it for every notebook's kernel, the bar
also writes its state there (at most twice a second), and :class:`Follower` shows it as one terminal
line per notebook. :func:`grouped` shows a run of many experiments on one bar. :func:`compact_bars`
turns the widget bars saved in an executed notebook into one line of text each, as the HTML report
shows them. A bar's final state written into a notebook (those lines, and a grouped stage's closing
line) has no bar drawn with block characters: in a browser's fonts tqdm's ``██████████`` is a black
block, and the percentage says the same.
"""
from __future__ import annotations

import contextlib
import contextvars
import html
import json
import os
import re
import threading
import time
from pathlib import Path

from tqdm.auto import tqdm
from tqdm.std import tqdm as text_tqdm

#: File where the bars of this process report their state (set by ``hexlib reproduce``).
ENV = "HEXLIB_PROGRESS"
_WIDGET = "application/vnd.jupyter.widget-view+json"
#: tqdm's drawn bar between its percentage and its count: ``|█████▍    |`` (``|####2     |`` in ASCII).
_DRAWN_BAR = re.compile(r"\|[ #0-9\u2588-\u258f]*\|")


def bar(iterable=None, **kwargs) -> tqdm:
    """A ``tqdm.auto`` bar (same arguments); it also reports to ``$HEXLIB_PROGRESS`` when that is set.

    Inside :func:`grouped`, the bar is a stage of the group's one bar instead (same use: ``update``,
    ``set_postfix_str``, ``close``, iteration, ``with``).
    """
    group = _GROUP.get()
    if group is not None and group.stage is None and not kwargs.get("disable"):
        return _Stage(group, iterable, **kwargs)
    path = os.environ.get(ENV)
    return _Reporting(iterable, report_to=path, **kwargs) if path else tqdm(iterable, **kwargs)


@contextlib.contextmanager
def grouped(desc: str):
    """Show every bar opened in the block as a stage of one bar, and each finished stage as a line of text.

    A cell that runs many experiments one after another (notebook 08 runs 40, which open 88 bars) would
    otherwise open a widget bar per bar: eleven widget models each, plus their updates. That floods the kernel's
    output channel, and a client that reads it only after the cell, as nbval does, loses messages past
    ZeroMQ's high-water mark, the cell's final "idle" among them (nbval then fails the cell with "Timeout
    of 5 seconds exceeded waiting for output"). Inside the block, :func:`bar` resets the one bar to the
    stage's total and label; a stage closed with ``leave`` (the default) prints its final line, as tqdm
    shows it. A bar opened while a stage is open is a bar of its own. The shared bar is cleared when
    the block ends.

    A block inside another adds its label to the outer one's, on the same bar.

    Args:
        desc: the label shown before each stage's own.
    """
    outer = _GROUP.get()
    if outer is not None:
        prefix, outer.desc = outer.desc, f"{outer.desc} · {desc}"
        try:
            yield outer.bar
        finally:
            outer.desc = prefix
        return
    group = _Group(bar(total=None, desc=desc, leave=False), desc)
    token = _GROUP.set(group)
    try:
        yield group.bar
    finally:
        _GROUP.reset(token)
        group.bar.close()


class _Group:
    #: Seconds between two displays of the shared bar: each display of a widget bar is a message per
    #: changed part of it, so the messages a cell sends grow with its time, not its number of stages.
    INTERVAL = 0.5

    def __init__(self, shared: tqdm, desc: str):
        self.bar, self.desc, self.stage = shared, desc, None
        shared.mininterval = self.INTERVAL  # for its update()s, which share last_print_t with show()

    def show(self) -> None:
        """Display the shared bar unless it was displayed less than :attr:`INTERVAL` seconds ago."""
        if self.bar.disable:  # a disabled tqdm has no clock
            return
        now = self.bar._time()
        if now - self.bar.last_print_t >= self.INTERVAL:
            self.bar.refresh()
            self.bar.last_print_t = now


_GROUP: contextvars.ContextVar["_Group | None"] = contextvars.ContextVar("hexlib_progress_group", default=None)


class _Stage:
    """One bar's worth of work shown on a :class:`_Group`'s shared bar."""

    def __init__(self, group: _Group, iterable=None, *, total=None, initial=0, desc=None, unit="it",
                 leave=True, **_display):
        if total is None and iterable is not None and hasattr(iterable, "__len__"):
            total = len(iterable)
        self._group, self.iterable, self.leave = group, iterable, leave is not False  # None: tqdm's "leave if first"
        self.desc = f"{group.desc} · {desc}" if desc else group.desc
        shared = group.bar
        shared.set_description_str(self.desc, refresh=False)
        shared.set_postfix_str("", refresh=False)
        shared.unit = unit
        shared.initial = 0  # else reset() displays 0 done against the last stage's initial: a negative rate
        shared.reset(total=total)  # displays the bar once
        shared.total = total  # reset() keeps the last total when given None
        shared.initial = shared.n = shared.last_print_n = initial
        if initial:  # results already on disk: shown with the next display (a cached stage just closes)
            group.show()
        if isinstance(shared, _Reporting) and not shared.disable:
            shared._report(force=True)
        group.stage = self

    @property
    def n(self):
        return self._group.bar.n

    @property
    def total(self):
        return self._group.bar.total

    def update(self, n=1):
        return self._group.bar.update(n)

    def set_postfix_str(self, s="", refresh=True):
        self._group.bar.set_postfix_str(s, refresh=False)
        if refresh:
            self._group.show()

    def close(self):
        if self._group.stage is not self:
            return
        self._group.stage = None
        shared = self._group.bar
        if self.leave and not shared.disable:
            if hasattr(shared, "container"):  # a widget bar: tqdm.write would redisplay it, messages for nothing
                print(final_line(str(shared)))
            else:
                shared.write(str(shared))

    def __iter__(self):
        try:
            for item in self.iterable:
                yield item
                self.update(1)
        finally:
            self.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


class _Reporting(tqdm):
    """A bar that also writes {"desc", "n", "total", "unit"} to a file, atomically."""

    def __init__(self, *args, report_to: str, **kwargs):
        self._report_to, self._reported_at = report_to, 0.0
        super().__init__(*args, **kwargs)
        if not self.disable:
            self._report(force=True)

    def update(self, n=1):
        displayed = super().update(n)
        if not self.disable:
            self._report()
        return displayed

    def close(self):
        if not self.disable:
            self._report(force=True)
        super().close()

    def _report(self, force: bool = False) -> None:
        now = time.monotonic()
        if not (force or now - self._reported_at >= 0.5):
            return
        self._reported_at = now
        state = {"desc": self.desc, "n": self.n, "total": self.total, "unit": self.unit}
        tmp = f"{self._report_to}.{os.getpid()}.tmp"
        try:
            Path(tmp).write_text(json.dumps(state))
            os.replace(tmp, self._report_to)
        except OSError:  # progress is a courtesy: never fail the work for it
            pass


class Follower:
    """One terminal bar that follows the bars another process reports to ``path``.

    Use as a context manager around the work; the bar's position, total and label track the most
    recent report (a notebook runs its experiments' bars one after another).

    Args:
        path: the file the other process's :func:`bar` writes (passed to it as ``$HEXLIB_PROGRESS``).
        desc: the bar's label, e.g. the notebook's name.
    """

    def __init__(self, path: "str | Path", desc: str):
        self.path = Path(path)
        self.path.unlink(missing_ok=True)
        self.bar = text_tqdm(desc=desc, total=None, unit="it", leave=False, dynamic_ncols=True)
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._follow, name=f"progress {desc}", daemon=True)
        self._last = None

    def __enter__(self) -> "Follower":
        self._thread.start()
        return self

    def __exit__(self, *exc) -> None:
        self._stop.set()
        self._thread.join()
        self.bar.close()
        self.path.unlink(missing_ok=True)

    def _follow(self) -> None:
        while not self._stop.wait(0.5):
            self.poll()

    def poll(self) -> None:
        """Show the latest report, if it changed."""
        try:
            state = json.loads(self.path.read_text())
        except (OSError, ValueError):
            return
        if state == self._last:
            return
        self._last = state
        self.bar.total, self.bar.n, self.bar.unit = state.get("total"), state.get("n", 0), state.get("unit", "it")
        self.bar.set_postfix_str(state.get("desc") or "", refresh=False)
        self.bar.refresh()


def compact_bars(nb) -> None:
    """Replace every widget bar of an executed notebook by one line of text, in place.

    nbclient saves the widgets' last state in the notebook's metadata; the output itself holds only
    the bar as it was when first shown. Each bar becomes its final state as tqdm prints it, without the
    drawn bar (``desc: 100% 20/20 [00:01<00:00, 19.6it/s]``); a bar closed with ``leave=False``, or
    whose state was not saved, is dropped.
    """
    state = nb.metadata.get("widgets", {}).get("application/vnd.jupyter.widget-state+json", {}).get("state", {})
    for cell in nb.cells:
        if "outputs" not in cell:
            continue
        kept = []
        for out in cell.outputs:
            if _WIDGET not in out.get("data", {}):
                kept.append(out)
                continue
            text = _bar_text(state, out["data"][_WIDGET].get("model_id"))
            if text is not None:
                out["data"] = {"text/plain": text}
                kept.append(out)
        cell.outputs = kept


def final_line(text: str) -> str:
    """A tqdm line without its drawn bar: ``fit: 100%|███| 3/3 [...]`` → ``fit: 100% 3/3 [...]``."""
    return _DRAWN_BAR.sub(" ", text, count=1).replace("  ", " ")


def _bar_text(state: dict, model_id: str | None) -> str | None:
    box = state.get(model_id, {}).get("state", {})
    children = [state.get(c.removeprefix("IPY_MODEL_"), {}).get("state", {}) for c in box.get("children", [])]
    layout = state.get(str(box.get("layout", "")).removeprefix("IPY_MODEL_"), {}).get("state", {})
    if len(children) != 3 or layout.get("visibility") == "hidden":
        return None
    left, _, right = children
    text = " ".join(part for part in (left.get("value", "").strip(), right.get("value", "").strip()) if part)
    return html.unescape(text).replace("\u2007", " ").strip()
