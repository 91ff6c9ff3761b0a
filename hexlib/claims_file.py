"""Reading a claims file: the one reader of a ``claims.json`` cell's verdict, marks and numbers.

A claims file (``data/claims.json``, written by :mod:`hexlib.report`) holds, per claim and profile, a
*cell*: ``"verdict"`` (holds, fails, undecided, not measured) with its deciding ``"statistic"``,
``"interval"``, ``"level"``, ``"unit"`` and the rest. Files written before verdicts had intervals carry
``"holds"`` (True, False, None) instead; :func:`verdict_of` reads both. The report's Markdown
(:mod:`hexlib.report`) and the HTML site (:mod:`hexlib.site`) read cells only through this module.
"""
from __future__ import annotations

from hexlib.experiments.claims import NOT_MEASURED
from hexlib.experiments.claims import statistic_text as _statistic_text

#: Each verdict: its mark on the site, its mark in Markdown, and what it means (the site's legend).
VERDICTS = {
    "holds": ("✔", "✅ holds", "the interval lies wholly on the claim's side of its threshold"),
    "fails": ("✘", "❌ fails", "the interval lies wholly on the other side"),
    "undecided": ("?", "❔ undecided", "the interval straddles the threshold: more repetitions would decide"),
    NOT_MEASURED: ("–", "– not measured", "no results for it"),
}
#: The earlier files' ``"holds"`` in words.
LEGACY_VERDICTS = {True: "holds", False: "fails", None: NOT_MEASURED}


def verdict_of(cell: dict) -> str:
    """A cell's verdict: its ``"verdict"``, or the earlier files' ``"holds"`` in words.

    Raises:
        ValueError: a ``"verdict"`` that is none of :data:`VERDICTS`.
    """
    if "verdict" not in cell or cell["verdict"] is None:
        return LEGACY_VERDICTS.get(cell.get("holds"), NOT_MEASURED)
    if cell["verdict"] not in VERDICTS:
        raise ValueError(f"verdict must be one of {', '.join(VERDICTS)}; got {cell['verdict']!r}")
    return cell["verdict"]


def measured(cell: dict) -> bool:
    """Whether the cell has a result (any verdict but "not measured")."""
    return verdict_of(cell) != NOT_MEASURED


def site_mark(verdict: str) -> str:
    """The verdict's mark on the site (✔ ✘ ? –)."""
    return VERDICTS[verdict][0]


def markdown_mark(cell: dict) -> str:
    """The cell's verdict in Markdown with its mark, e.g. "✅ holds"."""
    return VERDICTS[verdict_of(cell)][1]


def number_text(cell: dict, level: bool = False) -> str:
    """``0.93 [0.88, 1.02]``: a cell's deciding statistic and interval in display units, with the interval's
    level when ``level`` ("" when not measured; a statistic already written as text is returned as it is)."""
    stat = cell.get("statistic")
    if isinstance(stat, str):
        return stat
    return _statistic_text(stat, cell.get("interval"), cell.get("unit", ""), cell.get("level") if level else None)
