"""Two realisations of the curriculum compared: verdicts, and whether each statistic lies in the other's interval."""
from __future__ import annotations

from pathlib import Path

from hexlib.claims_file import number_text, verdict_of
from hexlib.storage import load_json


def compare(claims: dict, other: dict) -> tuple[str, int]:
    """Judge a recompute: per claim and profile both verdicts, and whether each statistic lies inside the
    other's interval.

    Returns:
        (the table as text, 1 if a decided verdict contradicts the other's decided verdict, else 0).
    """
    mine = {c["number"]: c["profiles"] for c in claims["claims"]}
    theirs = {c["number"]: c["profiles"] for c in other["claims"]}
    lines = [f"{'claim':5s} {'profile':8s} {'this':10s} {'other':10s} {'this value [interval]':34s} "
             f"{'other value [interval]':34s} this in other's / other in this", ]
    contradictions = 0
    for n in sorted(set(mine) & set(theirs)):
        for p in [p for p in mine[n] if p in theirs[n]]:
            a, b = mine[n][p], theirs[n][p]
            va, vb = verdict_of(a), verdict_of(b)
            decided = {"holds", "fails"}
            clash = va in decided and vb in decided and va != vb
            contradictions += clash
            inside = f"{_inside(a, b)} / {_inside(b, a)}"
            lengths = (f"   TRIALS DIFFER ({a.get('trial_s')} s / {b.get('trial_s')} s)"
                       if a.get("trial_s") != b.get("trial_s") else "")
            lines.append(f"{n:<5d} {p:8s} {va:10s} {vb:10s} {number_text(a):34s} {number_text(b):34s} {inside}"
                         + ("   CONTRADICTS" if clash else "") + lengths)
    verdict = (f"{contradictions} decided verdict(s) contradict" if contradictions
               else "no decided verdict contradicts the other's")
    return "\n".join(lines + [verdict]), int(contradictions > 0)


def _inside(a: dict, b: dict) -> str:
    """Whether ``a``'s statistic lies inside ``b``'s interval for the same statistic — ``b``'s deciding one, or
    else the test of ``b`` with that name (a claim of several tests may be decided by another test in each
    realisation): "yes", "no" or "–" (no number, no interval, or no such test in ``b``)."""
    stat, name = a.get("statistic"), a.get("statistic_name")
    same = b if b.get("statistic_name") == name else next((t for t in b.get("criteria") or [] if t.get("name") == name), {})
    lo, hi = same.get("interval") or [None, None]
    if stat is None or lo is None or hi is None:
        return "–"
    return "yes" if lo <= stat <= hi else "no"


#: What docs/reproduction.md says while data/recompute/ holds no second realisation of this code.
NO_RECOMPUTE = "No second realisation of this code is committed yet (`data/recompute/` is empty)."
#: What it says while data/recompute/ holds a realisation computed by other experiment code (its summaries'
#: code fingerprints differ from data/results/'s): the comparison would judge two different experiments.
STALE_RECOMPUTE = ("`data/recompute/` holds a realisation of other code (commit {commit}; the code fingerprint differs "
                   "in {n} of {m} experiments: {which}); the comparison is withheld until it is recomputed at this code.")


def _summaries(root: Path) -> dict[str, Path]:
    """``profile/notebook`` → its summary.json under ``root/results``."""
    return {s.parent.relative_to(root / "results").as_posix(): s for s in (root / "results").glob("*/*/summary.json")}


def _provenance(summary: Path) -> dict:
    return load_json(summary).get("provenance", {})


def stale_realisation(data: Path) -> list[str]:
    """The ``profile/notebook`` summaries of ``data/recompute/results`` computed by other code than
    ``data/results``'s (their provenance's code fingerprints differ, or one of the pair is missing)."""
    mine, theirs = _summaries(Path(data)), _summaries(Path(data) / "recompute")
    return sorted(k for k in mine.keys() | theirs.keys() if k not in mine or k not in theirs
                  or _provenance(mine[k]).get("code") != _provenance(theirs[k]).get("code"))


def stale_note(data: Path) -> str | None:
    """Why ``data/recompute`` is not compared with ``data``: it holds a realisation of other code (which experiments,
    which commit); None when it is a realisation of this code."""
    stale = stale_realisation(data)
    if not stale:
        return None
    theirs = _summaries(data / "recompute")
    commits = sorted({c for s in theirs.values() for c in _provenance(s).get("git_commits", [])})
    return STALE_RECOMPUTE.format(commit=", ".join(c[:7] for c in commits) or "unknown", n=len(stale),
                                  m=len(_summaries(data).keys() | theirs.keys()), which=", ".join(stale))


def compare_block(data: Path) -> str:
    """docs/reproduction.md's comparison of ``data`` with its second realisation ``data/recompute``, or why it is
    withheld (the realisation was computed by other code)."""
    note = stale_note(data)
    if note is None:
        return f"```\n{compare(load_json(data / 'claims.json'), load_json(data / 'recompute' / 'claims.json'))[0]}\n```"
    return note