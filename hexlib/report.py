"""The reproduction's report: ``claims.json`` and a static HTML site of the executed notebooks.

* ``<root>/claims.json`` (``data/claims.json`` for the paper budget): one entry per claim of the
  paper — its statement and notebook, and for each simulator profile our measured figure and whether
  it holds — gathered from every experiment's ``summary.json`` under ``results/<profile>/``. A claim
  whose notebook did not produce it is listed as not measured.
* ``build/report/``: one HTML page per executed notebook (nbconvert, figures and videos inline, each
  progress bar as one line of text) and ``index.html`` with the budget, the claims table and every
  notebook's status and wall time (a notebook left out of this invocation says so).
"""
from __future__ import annotations

import html
import warnings
from pathlib import Path

from hexlib.experiments.common import PAPER_CLAIMS
from hexlib.profiles import PROFILES
from hexlib.progress import compact_bars
from hexlib.storage import ResultFileError, load_json, save_json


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


def write_report(report_dir: Path, notebooks: list[dict], claims: list[dict], budget: str,
                 profile: str | None = None) -> Path:
    """One HTML page per executed notebook and an index.

    Args:
        report_dir: output folder.
        notebooks: every notebook, in order: {"name", "profile" (None for a cross-profile notebook),
            "path" (executed .ipynb or None), "status" ("ok", "failed" or anything else, e.g. "not run
            in this invocation"), "seconds" (None if not run), "error"}.
        claims: as :func:`collect_claims`.
        budget: the budget the notebooks ran at (shown on the index).
        profile: the profile(s) asked for ("authors", "robot" or "all"), shown when given.

    Returns:
        The index page.
    """
    import nbformat
    from nbconvert import HTMLExporter

    report_dir = Path(report_dir)
    report_dir.mkdir(parents=True, exist_ok=True)
    exporter = HTMLExporter()
    rows = []
    for nb in notebooks:
        prof = nb.get("profile")
        link = html.escape(nb["name"])
        page = report_dir / (prof or "") / f"{nb['name']}.html"
        page.unlink(missing_ok=True)  # a page from an earlier invocation would pass for this one's
        if nb.get("path") and Path(nb["path"]).exists():
            executed = nbformat.read(nb["path"], as_version=4)
            compact_bars(executed)
            body, _ = exporter.from_notebook_node(executed)
            page.parent.mkdir(parents=True, exist_ok=True)
            page.write_text(body)
            link = f'<a href="{page.relative_to(report_dir).as_posix()}">{html.escape(nb["name"])}</a>'
        status = {"ok": "ok", "failed": f'<b>failed</b>: {html.escape(nb.get("error") or "")}'}.get(
            nb["status"], f"<i>{html.escape(nb['status'])}</i>")
        seconds = "" if nb.get("seconds") is None else f"{nb['seconds']:.0f} s"
        rows.append(f"<tr><td>{link}</td><td>{html.escape(prof or 'both (compares them)')}</td><td>{status}</td>"
                    f"<td>{seconds}</td></tr>")
    names = list(claims[0]["profiles"]) if claims else []
    head = "".join(f"<th>{html.escape(n)}: verdict</th><th>{html.escape(n)}: measured</th>" for n in names)
    claim_rows = []
    for c in claims:
        cells = "".join(f"<td>{VERDICT[c['profiles'][n]['holds']]}</td><td>{html.escape(c['profiles'][n]['measured'])}</td>"
                        for n in names)
        claim_rows.append(f"<tr><td>{c['number']}</td><td>{html.escape(c['paper'])}</td>{cells}"
                          f"<td>{html.escape(c['notebook'])}</td></tr>")
    total = sum(nb["seconds"] or 0.0 for nb in notebooks)
    settings = f"budget <b>{html.escape(budget)}</b>" + (f", profile <b>{html.escape(profile)}</b>" if profile else "")
    index = report_dir / "index.html"
    index.write_text(f"""<!doctype html><html><head><meta charset="utf-8"><title>hexlib reproduction</title>
<style>body{{font-family:sans-serif;max-width:90em;margin:2em auto}}td,th{{border:1px solid #ccc;padding:4px;vertical-align:top}}
table{{border-collapse:collapse}}</style></head><body>
<h1>Reproduction of Yang et al. 2017 with hexlib</h1>
<p>Run at {settings}.</p>
<h2>Notebooks</h2><table><tr><th>notebook</th><th>profile</th><th>status</th><th>wall time</th></tr>{''.join(rows)}
<tr><td><b>total</b></td><td></td><td></td><td>{total:.0f} s</td></tr></table>
<h2>The paper's claims</h2><table><tr><th>#</th><th>paper</th>{head}<th>notebook</th></tr>
{''.join(claim_rows)}</table></body></html>
""")
    save_json(report_dir / "timings.json", {"budget": budget, "profile": profile, "notebooks": notebooks,
                                            "total_s": total})
    return index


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
