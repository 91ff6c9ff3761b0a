"""The reproduction's report: ``claims.json`` and a static HTML site of the executed notebooks.

* ``<root>/claims.json`` (``data/claims.json`` for the paper budget): one entry per claim of the
  paper — its statement, our measured figure, whether it holds, and the notebook it comes from —
  gathered from every experiment's ``summary.json``. A claim whose notebook did not produce it is
  listed as not measured.
* ``build/report/``: one HTML page per executed notebook (nbconvert, figures and videos inline, each
  progress bar as one line of text) and ``index.html`` with the budget, the claims table and every
  notebook's status and wall time (a notebook left out of this invocation says so).
"""
from __future__ import annotations

import html
import warnings
from pathlib import Path

from hexlib.experiments.common import PAPER_CLAIMS
from hexlib.progress import compact_bars
from hexlib.storage import ResultFileError, load_json, save_json


def collect_claims(results_root: Path) -> list[dict]:
    """Every claim, from the experiments' summaries under ``results_root`` (missing ones marked).

    A summary that cannot be read is skipped with a warning naming it; its claims are then listed as
    not measured.
    """
    found = {}
    for summary in sorted(Path(results_root).glob("*/summary.json")):
        try:
            doc = load_json(summary)
        except ResultFileError as err:
            warnings.warn(f"{err}; its claims are listed as not measured (rerun its notebook to rewrite it)",
                          stacklevel=2)
            continue
        for claim in doc.get("claims", []):
            found[int(claim["number"])] = {**claim, "budget": doc.get("budget"),
                                           "git_commit": doc.get("provenance", {}).get("git_commit")}
    out = []
    for number, (paper, notebook) in PAPER_CLAIMS.items():
        out.append(found.get(number, {"number": number, "paper": paper, "measured": "not measured (no results)",
                                      "holds": None, "notebook": notebook}))
    return out


def write_claims(root: Path) -> Path:
    """``<root>/claims.json`` from ``<root>/results``."""
    return save_json(Path(root) / "claims.json", {"claims": collect_claims(Path(root) / "results")})


def write_report(report_dir: Path, notebooks: list[dict], claims: list[dict], budget: str,
                 profile: str | None = None) -> Path:
    """One HTML page per executed notebook and an index.

    Args:
        report_dir: output folder.
        notebooks: every notebook, in order: {"name", "path" (executed .ipynb or None), "status" ("ok",
            "failed" or anything else, e.g. "not run in this invocation"), "seconds" (None if not
            run), "error"}.
        claims: as :func:`collect_claims`.
        budget: the budget the notebooks ran at (shown on the index).
        profile: the simulator profile, shown when given.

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
        link = html.escape(nb["name"])
        page = report_dir / f"{nb['name']}.html"
        page.unlink(missing_ok=True)  # a page from an earlier invocation would pass for this one's
        if nb.get("path") and Path(nb["path"]).exists():
            executed = nbformat.read(nb["path"], as_version=4)
            compact_bars(executed)
            body, _ = exporter.from_notebook_node(executed)
            page.write_text(body)
            link = f'<a href="{page.name}">{html.escape(nb["name"])}</a>'
        status = {"ok": "ok", "failed": f'<b>failed</b>: {html.escape(nb.get("error") or "")}'}.get(
            nb["status"], f"<i>{html.escape(nb['status'])}</i>")
        seconds = "" if nb.get("seconds") is None else f"{nb['seconds']:.0f} s"
        rows.append(f"<tr><td>{link}</td><td>{status}</td><td>{seconds}</td></tr>")
    claim_rows = []
    for c in claims:
        verdict = {True: "holds", False: "does not hold", None: "not measured"}[c["holds"]]
        claim_rows.append(f"<tr><td>{c['number']}</td><td>{html.escape(c['paper'])}</td>"
                          f"<td>{html.escape(c['measured'])}</td><td>{verdict}</td><td>{html.escape(c['notebook'])}</td></tr>")
    total = sum(nb["seconds"] or 0.0 for nb in notebooks)
    settings = f"budget <b>{html.escape(budget)}</b>" + (f", profile <b>{html.escape(profile)}</b>" if profile else "")
    index = report_dir / "index.html"
    index.write_text(f"""<!doctype html><html><head><meta charset="utf-8"><title>hexlib reproduction</title>
<style>body{{font-family:sans-serif;max-width:70em;margin:2em auto}}td,th{{border:1px solid #ccc;padding:4px;vertical-align:top}}
table{{border-collapse:collapse}}</style></head><body>
<h1>Reproduction of Yang et al. 2017 with hexlib</h1>
<p>Run at {settings}.</p>
<h2>Notebooks</h2><table><tr><th>notebook</th><th>status</th><th>wall time</th></tr>{''.join(rows)}
<tr><td><b>total</b></td><td></td><td>{total:.0f} s</td></tr></table>
<h2>The paper's claims</h2><table><tr><th>#</th><th>paper</th><th>measured</th><th>verdict</th><th>notebook</th></tr>
{''.join(claim_rows)}</table></body></html>
""")
    save_json(report_dir / "timings.json", {"budget": budget, "profile": profile, "notebooks": notebooks,
                                            "total_s": total})
    return index


def claims_markdown(claims: list[dict]) -> str:
    """The claims as a Markdown table (for the README)."""
    lines = ["| # | the paper | measured here | holds? |", "|---|---|---|---|"]
    for c in claims:
        verdict = {True: "yes", False: "no", None: "not measured"}[c["holds"]]
        lines.append(f"| {c['number']} | {c['paper']} | {c['measured'].replace('|', chr(92) + '|')} | {verdict} |")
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
