"""The reproduction's claims: ``claims.json``, the tables that show them, and a comparison of two recomputes.

* ``<root>/claims.json`` (``data/claims.json`` for the paper budget): one entry per claim of the
  paper — its statement and notebook, and for each simulator profile the verdict (holds, fails or
  undecided: :mod:`hexlib.experiments.claims`), the deciding statistic with its interval, level and
  method, every test, the measured text, the budget, trial length and commits — gathered from every
  experiment's ``summary.json`` under ``results/<profile>/``, and the machine(s) that computed them.
  A claim whose notebook did not produce it is listed as not measured.
* ``python -m hexlib.report [claims.json]`` prints the verdict grid and each claim's deciding test;
  ``--compare OTHER/claims.json`` judges a recompute against it (exit 1 when two decided verdicts disagree).
* ``python -m hexlib.report --fill-docs`` rewrites the generated blocks of ``README.md`` and
  ``docs/reproduction.md`` (between ``<!-- name:begin -->`` and ``<!-- name:end -->``) from the committed
  results, after a recompute; ``tests/test_readme.py`` checks that they equal what this writes.

Its parts: :mod:`~hexlib.report.collect` gathers the claims, :mod:`~hexlib.report.tables` writes them as
Markdown, :mod:`~hexlib.report.compare` judges one realisation against another, :mod:`~hexlib.report.docs`
fills the docs. Cells are read through :mod:`hexlib.claims_file`. The HTML report of the executed notebooks
is :mod:`hexlib.site`.
"""
from __future__ import annotations

import sys

from hexlib.experiments.claims import PAPER_CLAIMS
from hexlib.report.collect import NOT_MEASURED, NOT_RERUN, collect_claims, machines, write_claims
from hexlib.report.compare import NO_RECOMPUTE, STALE_RECOMPUTE, compare, compare_block, stale_realisation
from hexlib.report.docs import NO_DECISIVE, ablation_current, claims_blocks, decisive_run, doc_blocks, fill_docs
from hexlib.report.tables import (BODY_PART, TRIAL_PART, body_markdown, claims_markdown, deciding, part_markdown,
                                  trial_lengths_markdown, verdict_grid)
from hexlib.storage import ResultFileError, load_json

__all__ = ["BODY_PART", "NOT_MEASURED", "NOT_RERUN", "NO_DECISIVE", "NO_RECOMPUTE", "PAPER_CLAIMS", "STALE_RECOMPUTE",
           "TRIAL_PART", "ablation_current", "body_markdown", "claims_blocks", "claims_markdown", "collect_claims", "compare", "compare_block",
           "deciding", "decisive_run", "doc_blocks", "fill_docs", "machines", "main", "part_markdown", "stale_realisation",
           "trial_lengths_markdown", "verdict_grid", "write_claims"]


def main(argv: list[str] | None = None) -> int:
    """``python -m hexlib.report [claims.json] [--compare OTHER] [--full] [--fill-docs]``."""
    import argparse

    from hexlib.experiments.paths import data_dir, home

    parser = argparse.ArgumentParser(prog="python -m hexlib.report",
                                     description="Print the verdict grid of a claims.json and each claim's deciding "
                                                 "test, or compare it with another recompute.")
    parser.add_argument("claims", nargs="?", default=str(data_dir(home()) / "claims.json"),
                        help="claims file (default: data/claims.json, written by make reproduce)")
    parser.add_argument("--compare", metavar="OTHER", default=None,
                        help="another claims.json (e.g. data/recompute/claims.json): print both verdicts and whether "
                             "each value lies in the other's interval; exit 1 if two decided verdicts disagree")
    parser.add_argument("--full", action="store_true", help="every claim in full (the measured texts)")
    parser.add_argument("--fill-docs", action="store_true",
                        help="rewrite the generated blocks of README.md and docs/reproduction.md from data/ "
                             "(after a recompute)")
    args = parser.parse_args(argv)
    if args.fill_docs:
        repo = home()
        changed = fill_docs(repo)
        print("\n".join(f"rewrote {c}" for c in changed) or "every generated block already says what data/ says")
        return 0
    try:
        doc = load_json(args.claims)
        claims = doc["claims"]
        other = load_json(args.compare) if args.compare else None
    except (ResultFileError, KeyError, TypeError) as err:
        parser.exit(2, f"{parser.prog}: error: {' '.join(str(err).split())}\n")
    if other is not None:
        text, status = compare(doc, other)
        print(f"{args.claims} (this) against {args.compare} (other)\n{text}")
        return status
    print(verdict_grid(claims))
    print()
    print(claims_markdown(claims) if args.full else deciding(claims))
    return 0
