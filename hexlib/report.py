"""The reproduction's report: ``claims.json`` and a static HTML site of the executed notebooks.

* ``<root>/claims.json`` (``data/claims.json`` for the paper budget): one entry per claim of the
  paper — its statement, our measured figure, whether it holds, and the notebook it comes from —
  gathered from every experiment's ``summary.json``. A claim whose notebook did not produce it is
  listed as not measured.
* ``build/report/``: one HTML page per executed notebook (nbconvert, figures and videos inline) and
  ``index.html`` with the claims table and each notebook's status and wall time.
"""
from __future__ import annotations

import html
import json
from pathlib import Path

from hexlib.experiments.common import PAPER_CLAIMS
from hexlib.storage import ResultFileError, load_json, save_json

def collect_claims(results_root: Path) -> list[dict]:
    """Every claim, from the experiments' summaries under ``results_root`` (missing ones marked)."""
    found = {}
    for summary in sorted(Path(results_root).glob("*/summary.json")):
        try:
            doc = load_json(summary)
        except ResultFileError:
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


def write_report(report_dir: Path, notebooks: list[dict], claims: list[dict]) -> Path:
    """One HTML page per executed notebook and an index.

    Args:
        report_dir: output folder.
        notebooks: per notebook {"name", "path" (executed .ipynb or None), "status", "seconds", "error"}.
        claims: as :func:`collect_claims`.

    Returns:
        The index page.
    """
    from nbconvert import HTMLExporter

    report_dir = Path(report_dir)
    report_dir.mkdir(parents=True, exist_ok=True)
    exporter = HTMLExporter()
    rows = []
    for nb in notebooks:
        link = html.escape(nb["name"])
        if nb.get("path") and Path(nb["path"]).exists():
            body, _ = exporter.from_filename(str(nb["path"]))
            page = report_dir / f"{nb['name']}.html"
            page.write_text(body)
            link = f'<a href="{page.name}">{html.escape(nb["name"])}</a>'
        status = "ok" if nb["status"] == "ok" else f'<b>failed</b>: {html.escape(nb.get("error") or "")}'
        rows.append(f"<tr><td>{link}</td><td>{status}</td><td>{nb['seconds']:.0f} s</td></tr>")
    claim_rows = []
    for c in claims:
        verdict = {True: "holds", False: "does not hold", None: "not measured"}[c["holds"]]
        claim_rows.append(f"<tr><td>{c['number']}</td><td>{html.escape(c['paper'])}</td>"
                          f"<td>{html.escape(c['measured'])}</td><td>{verdict}</td><td>{html.escape(c['notebook'])}</td></tr>")
    total = sum(nb["seconds"] for nb in notebooks)
    index = report_dir / "index.html"
    index.write_text(f"""<!doctype html><html><head><meta charset="utf-8"><title>hexlib reproduction</title>
<style>body{{font-family:sans-serif;max-width:70em;margin:2em auto}}td,th{{border:1px solid #ccc;padding:4px;vertical-align:top}}
table{{border-collapse:collapse}}</style></head><body>
<h1>Reproduction of Yang et al. 2017 with hexlib</h1>
<h2>Notebooks</h2><table><tr><th>notebook</th><th>status</th><th>wall time</th></tr>{''.join(rows)}
<tr><td><b>total</b></td><td></td><td>{total:.0f} s</td></tr></table>
<h2>The paper's claims</h2><table><tr><th>#</th><th>paper</th><th>measured</th><th>verdict</th><th>notebook</th></tr>
{''.join(claim_rows)}</table></body></html>
""")
    save_json(report_dir / "timings.json", {"notebooks": notebooks, "total_s": total})
    return index


def claims_markdown(claims: list[dict]) -> str:
    """The claims as a Markdown table (for the README)."""
    lines = ["| # | the paper | measured here | holds? |", "|---|---|---|---|"]
    for c in claims:
        verdict = {True: "yes", False: "no", None: "not measured"}[c["holds"]]
        lines.append(f"| {c['number']} | {c['paper']} | {c['measured'].replace('|', chr(92) + '|')} | {verdict} |")
    return "\n".join(lines)


def main() -> None:
    """Print the claims of ``data/claims.json`` as Markdown: ``python -m hexlib.report``."""
    from hexlib.robot.scene import DATA_DIR

    print(claims_markdown(json.loads((DATA_DIR / "claims.json").read_text())["claims"]))


if __name__ == "__main__":
    main()
