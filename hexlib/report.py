"""The reproduction's claims: ``claims.json``, and the README's claims table.

* ``<root>/claims.json`` (``data/claims.json`` for the paper budget): one entry per claim of the
  paper — its statement and notebook, and for each simulator profile our measured figure and whether
  it holds — gathered from every experiment's ``summary.json`` under ``results/<profile>/``. A claim
  whose notebook did not produce it is listed as not measured.

The HTML report of the executed notebooks, which shows these claims, is :mod:`hexlib.site`.
"""
from __future__ import annotations

import warnings
from pathlib import Path

from hexlib.experiments.common import PAPER_CLAIMS
from hexlib.profiles import PROFILES
from hexlib.storage import ResultFileError, load_json


NOT_MEASURED = {"measured": "not measured (no results)", "holds": None}


def collect_claims(results_root: Path, profiles=tuple(PROFILES)) -> list[dict]:
    """Every claim with, per profile, what was measured and whether it holds.

    Read from the experiments' summaries under ``results_root/<profile>/``; a claim whose notebook
    produced no summary is listed as not measured. A summary that cannot be read is skipped with a
    warning naming it.

    Returns:
        [{"number", "paper", "notebook", "profiles": {profile: {"measured", "holds", "budget",
        "git_commits"}}}], in the claims' order.
    """
    found = {p: _claims_of(Path(results_root) / p) for p in profiles}
    return [{"number": number, "paper": paper, "notebook": notebook,
             "profiles": {p: found[p].get(number, NOT_MEASURED) for p in profiles}}
            for number, (paper, notebook) in PAPER_CLAIMS.items()]


def _claims_of(folder: Path) -> dict[int, dict]:
    out = {}
    for summary in sorted(Path(folder).glob("*/summary.json")):
        try:
            doc = load_json(summary)
        except ResultFileError as err:
            warnings.warn(f"{err}; its claims are listed as not measured (rerun its notebook to rewrite it)",
                          stacklevel=3)
            continue
        for claim in doc.get("claims", []):
            out[int(claim["number"])] = {"measured": claim["measured"], "holds": claim["holds"],
                                         "budget": doc.get("budget"),
                                         "git_commits": doc.get("provenance", {}).get("git_commits")}
    return out


def write_claims(root: Path) -> Path:
    """``<root>/claims.json`` from ``<root>/results`` (rewritten only when its content changes)."""
    from hexlib.experiments.common import save_json_if_changed

    return save_json_if_changed(Path(root) / "claims.json",
                                {"profiles": list(PROFILES), "claims": collect_claims(Path(root) / "results")})


VERDICT = {True: "holds", False: "does not hold", None: "not measured"}


def _bold_verdict(holds: bool | None) -> str:
    return VERDICT[holds] if holds is None else f"**{VERDICT[holds]}**"


def claims_markdown(claims: list[dict]) -> str:
    """The claims as a Markdown table with a column per profile (for the README)."""
    names = list(claims[0]["profiles"]) if claims else []
    titles = {"authors": "the authors' experiment (`authors`)", "robot": "the physical robot (`robot`)"}
    lines = ["| # | the paper | " + " | ".join(titles.get(n, n) for n in names) + " |",
             "|---|---|" + "---|" * len(names)]
    for c in claims:
        cells = [f"{_bold_verdict(c['profiles'][n]['holds'])}: {c['profiles'][n]['measured']}".replace("|", chr(92) + "|")
                 for n in names]
        lines.append(f"| {c['number']} | {c['paper']} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> None:
    """Print the claims of ``data/claims.json`` as Markdown: ``python -m hexlib.report``."""
    import argparse

    from hexlib.robot.scene import DATA_DIR

    parser = argparse.ArgumentParser(prog="python -m hexlib.report",
                                     description="Print the claims of a claims.json as a Markdown table "
                                                 "(the README's table).")
    parser.add_argument("claims", nargs="?", default=str(DATA_DIR / "claims.json"),
                        help="claims file (default: data/claims.json, written by make reproduce)")
    args = parser.parse_args(argv)
    try:
        claims = load_json(args.claims)["claims"]
    except (ResultFileError, KeyError, TypeError) as err:
        parser.exit(2, f"{parser.prog}: error: {' '.join(str(err).split())}\n")
    print(claims_markdown(claims))


if __name__ == "__main__":
    main()
