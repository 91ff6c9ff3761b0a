"""The report as a site: one page per executed notebook and an index that leads with the verdicts.

``python -m hexlib reproduce`` calls :func:`write_site` after the notebooks ran. The site, like a
Jupyter Book, has

* a page per executed notebook (``<profile>/<notebook>.html``; ``<notebook>.html`` for one that compares
  the profiles, 08), made by nbconvert's ``lab`` template extended by ``templates/page.html.j2``: its
  ``<title>`` is the notebook's first heading, a bar on top leads to the index, to every notebook of
  its profile and to the same notebook under the other profile, previous and next notebook are at the
  bottom, output text wraps at spaces only, and each progress bar is a thin bar with its final text
  (:func:`hexlib.progress.compact_bars`). A page executed by an earlier invocation is kept, and says so
  with the time it ran.
* ``index.html`` (``templates/index.html.j2``): the verdict grid claim × profile from the claims file
  (both profiles, whichever ran now; the cells whose notebook ran in this invocation are marked), each
  cell the verdict with a class and mark, the deciding statistic with its interval, and links to the
  notebook page, the figure and notebook 08's row; how firm the verdicts are (a second realisation of
  the curriculum, the ``decisive`` budget) where those claims exist; notebook 08's table; the
  notebooks' status and wall time.

Claims files of both shapes are read: per claim and profile ``"verdict"`` (holds, fails, undecided,
not measured) with ``"statistic"``, ``"interval"``, ``"level"`` and the rest (issue 21), or the earlier
``"holds"`` (True, False, None).
"""
from __future__ import annotations

import datetime
import os
import re
from dataclasses import dataclass
from pathlib import Path

from hexlib.claims_file import VERDICTS, number_text, site_mark, verdict_of
from hexlib.experiments.registry import REGISTRY
from hexlib.progress import compact_bars
from hexlib.storage import ResultFileError, load_json, save_json

TEMPLATES = Path(__file__).resolve().parent / "templates"
#: The notebook that reruns claims 1–5 under every simulator variant (its page gets a row id per claim).
ABLATION_NOTEBOOK = REGISTRY.cross_profile()[0].name


@dataclass(frozen=True)
class Page:
    """A notebook's place in the site.

    Attributes:
        name: the notebook's stem, e.g. "01_bo_walk".
        profile: its simulator profile, None for a notebook that compares them.
        url: the page's path inside the site, e.g. "authors/01_bo_walk.html".
        title: the notebook's first heading (its name when it has none).
        exists: whether the page was written (an executed copy of the notebook exists).
    """

    name: str
    profile: str | None
    url: str
    title: str
    exists: bool


def write_site(report_dir: Path, notebooks: list[dict], claims: dict, budget: str, profile: str | None = None,
               compare: dict | None = None, decisive: dict | None = None, ablation: dict | None = None,
               sources: dict | None = None, repo_dir: Path | None = None) -> Path:
    """Write every notebook's page and the index; returns the index.

    Args:
        report_dir: the site's folder.
        notebooks: every notebook, in order: {"name", "profile" (None: compares the profiles), "path"
            (executed .ipynb, or None), "status" ("ok", "failed", or e.g. "not run in this invocation" for
            a notebook this invocation left out, whose executed copy may be an earlier invocation's),
            "seconds" (None if not run), "error"}.
        claims: the claims file's document ({"claims": [...], optional "budget", "machine"}).
        budget: the budget the notebooks ran at.
        profile: the profile(s) asked for ("authors", "robot" or "all"), shown when given.
        compare: the claims of a second realisation of the curriculum (e.g. another CPU), or None.
        decisive: the claims at the ``decisive`` budget, or None.
        ablation: notebook 08's ``summary.json``, or None.
        sources: where those came from, shown on the index: {"claims", "compare", "decisive", "ablation"}
            (paths as text).
        repo_dir: the clone the claims' figure paths are relative to (default: this one).

    Returns:
        The index page.
    """
    report_dir = Path(report_dir)
    report_dir.mkdir(parents=True, exist_ok=True)
    repo_dir = Path(repo_dir) if repo_dir is not None else TEMPLATES.parents[1]
    css = (TEMPLATES / "site.css").read_text()
    pages = _pages(notebooks)
    anchors: dict[str, set[int]] = {}
    for nb, page in zip(notebooks, pages):
        anchors[page.url] = _write_page(nb, page, pages, report_dir, css)
    index = report_dir / "index.html"
    index.write_text(_render_index(report_dir, notebooks, pages, anchors, claims, budget, profile, compare, decisive,
                                   ablation, sources or {}, repo_dir, css))
    total = sum(nb.get("seconds") or 0.0 for nb in notebooks)
    save_json(report_dir / "timings.json", {"budget": budget, "profile": profile, "notebooks": notebooks,
                                            "total_s": total})
    return index


def page_title(nb) -> str | None:
    """The text of a notebook's first Markdown heading (any level), or None."""
    for cell in nb.cells:
        if cell.cell_type != "markdown":
            continue
        for line in cell.source.splitlines():
            if m := re.match(r"^\s{0,3}#{1,6}\s+(.+?)\s*#*\s*$", line):
                return re.sub(r"[*`]", "", m.group(1))  # emphasis and code marks; R_l keeps its underscore
    return None


def statistic_text(cell: dict) -> str:
    """``0.93 [0.88, 1.02] (90%)``: the deciding statistic and its interval in display units, "" when not
    measured (:func:`hexlib.claims_file.number_text`)."""
    return number_text(cell, level=True)


# --- pages -------------------------------------------------------------------------------------------

def _pages(notebooks: list[dict]) -> list[Page]:
    import nbformat

    pages = []
    for nb in notebooks:
        url = f"{nb['profile']}/{nb['name']}.html" if nb.get("profile") else f"{nb['name']}.html"
        path = Path(nb["path"]) if nb.get("path") else None
        title = nb["name"]
        if path is not None and path.exists():
            title = page_title(nbformat.read(path, as_version=4)) or title
        pages.append(Page(nb["name"], nb.get("profile"), url, title, path is not None and path.exists()))
    return pages


def _write_page(nb: dict, page: Page, pages: list[Page], report_dir: Path, css: str) -> set[int]:
    """Write (or remove, when there is no executed copy) one page; returns the claim numbers it anchors."""
    import nbformat
    from nbconvert import HTMLExporter

    out = report_dir / page.url
    if not page.exists:
        out.unlink(missing_ok=True)  # a page whose notebook is gone would pass for a current one
        return set()
    executed = nbformat.read(nb["path"], as_version=4)
    compact_bars(executed)
    up = "../" * page.url.count("/")
    site = {"css": css, "index_url": f"{up}index.html", **_navigation(page, pages, up),
            "earlier": _earlier(nb, executed)}
    profile = f" ({page.profile})" if page.profile else ""
    exporter = HTMLExporter(template_name="lab", template_file=str(TEMPLATES / "page.html.j2"))
    body, _ = exporter.from_notebook_node(
        executed, resources={"metadata": {"name": f"{page.title}{profile} · hexlib reproduction"}, "hexlib": site})
    anchored: set[int] = set()
    if page.name == ABLATION_NOTEBOOK:
        body, anchored = _anchor_claim_rows(body)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(body)
    return anchored


def _navigation(page: Page, pages: list[Page], up: str) -> dict:
    """The page's table of contents (its profile's notebooks, then the comparisons), the same notebook
    under each profile, and the previous and next page that exist."""
    line = [p for p in pages if p.profile in (page.profile, None)] if page.profile else \
        [p for p in pages if p.profile in (_first_profile(pages), None)]
    toc = [{"label": p.name[:2], "title": p.title, "url": up + p.url if p.exists else None, "current": p == page}
           for p in line]
    profiles = [{"name": p.profile, "url": up + p.url if p.exists else None, "current": p == page}
                for p in pages if p.name == page.name and p.profile]
    existing = [p for p in line if p.exists]
    at = existing.index(page)
    prev = existing[at - 1] if at > 0 else None
    after = existing[at + 1] if at + 1 < len(existing) else None
    link = lambda p: {"url": up + p.url, "title": p.title + (f" ({p.profile})" if p.profile else "")}  # noqa: E731
    return {"toc": toc, "profiles": profiles, "prev": prev and link(prev), "next": after and link(after)}


def _first_profile(pages: list[Page]) -> str | None:
    return next((p.profile for p in pages if p.profile and p.exists), None)


def _earlier(nb: dict, executed) -> str:
    """The note on a page that an earlier invocation executed ("" for this invocation's)."""
    if nb.get("status") in ("ok", "failed"):
        return ""
    return f"Executed by an earlier invocation{_when(executed)}; this invocation did not run this notebook."


def _when(executed) -> str:
    end = executed.metadata.get("papermill", {}).get("end_time")
    try:
        return f", {datetime.datetime.fromisoformat(end).strftime('%Y-%m-%d %H:%M')} UTC" if end else ""
    except ValueError:
        return ""


def _anchor_claim_rows(body: str) -> tuple[str, set[int]]:
    """Give each table row whose first cell is a claim number (``3`` or ``claim 3``) the id ``claim-3``."""
    found: set[int] = set()

    def anchor(m: re.Match) -> str:
        number = int(m.group(2))
        if number in found:
            return m.group(0)
        found.add(number)
        return f'<tr id="claim-{number}">{m.group(1)}'

    body = re.sub(r"<tr>(\s*<td[^>]*>\s*(?:<[^>]+>)*\s*(?:[Cc]laim\s+)?(\d+)\s*(?:<[^>]+>)*\s*</td>)", anchor, body)
    return body, found


# --- the index ---------------------------------------------------------------------------------------

def _render_index(report_dir, notebooks, pages, anchors, claims, budget, profile, compare, decisive, ablation,
                  sources, repo_dir, css) -> str:
    import jinja2

    env = jinja2.Environment(loader=jinja2.FileSystemLoader(str(TEMPLATES)), autoescape=True,
                             undefined=jinja2.StrictUndefined)
    by_key = {(p.name, p.profile): p for p in pages}
    ran = {(nb["name"], nb.get("profile")) for nb in notebooks if nb.get("status") in ("ok", "failed")}
    ablation_page = next((p for p in pages if p.name == ABLATION_NOTEBOOK and p.exists), None)
    grid = _grid(claims.get("claims", []), by_key, ran, ablation_page, anchors, report_dir, repo_dir)
    run = {"budget": budget, "profile": profile, "date": datetime.datetime.now().strftime("%Y-%m-%d %H:%M"),
           "claims_file": sources.get("claims", "claims.json"), "machine": _machine(claims.get("machine")),
           "banner": "" if budget == "paper" else
           f"Budget {budget}: these verdicts come from the {budget} budget's tiny runs, which exercise the code, "
           "not the paper's claims. The paper budget's report is build/report/index.html."}
    return env.get_template("index.html.j2").render(
        css=css, run=run, grid=grid,
        legend=[{"word": w, "mark": m, "meaning": meaning, "cls": _cls(w)} for w, (m, _, meaning) in VERDICTS.items()],
        firmness=_firmness(claims, compare, decisive, sources),
        ablation=_ablation(ablation, ablation_page, anchors, sources.get("ablation", "")),
        notebooks=_notebook_rows(notebooks, pages),
        total=f"{sum(nb.get('seconds') or 0.0 for nb in notebooks):.0f} s")


def _cls(verdict: str) -> str:
    return "verdict-" + verdict.replace(" ", "-")


def _grid(claims, by_key, ran, ablation_page, anchors, report_dir, repo_dir) -> dict:
    profiles = list(dict.fromkeys(name for c in claims for name in c.get("profiles", {})))
    rows = []
    for c in claims:
        cells = []
        for name in profiles:
            cell = c["profiles"].get(name, {})
            verdict = verdict_of(cell)
            page = by_key.get((c.get("notebook"), name))
            links = [("page", page.url)] if page and page.exists else []
            if cell.get("figure"):
                links.append(("figure", Path(os.path.relpath(Path(repo_dir) / cell["figure"], report_dir)).as_posix()))
            if ablation_page and c["number"] in anchors.get(ablation_page.url, set()):
                links.append(("08", f"{ablation_page.url}#claim-{c['number']}"))
            links.append(("measured", f"#measured-{c['number']}-{name}"))
            cells.append({"profile": name, "verdict": verdict, "cls": _cls(verdict), "mark": site_mark(verdict),
                          "stat": statistic_text(cell), "about": _about(cell), "links": links,
                          "fresh": (c.get("notebook"), name) in ran,
                          "measured": cell.get("measured") or "not measured (no results)",
                          "method": cell.get("interval_method") or ""})
        rows.append({"number": c["number"], "paper": c.get("paper", ""), "cells": cells})
    return {"profiles": profiles, "rows": rows}


def _about(cell: dict) -> str:
    """The statistic's name, the rule and the sample size, in one short line."""
    parts = [cell.get("statistic_name") or ""]
    if cell.get("threshold"):
        parts.append(f"holds if {cell['threshold']}")
    if cell.get("n") is not None:
        parts.append(f"n = {cell['n']}")
    return " · ".join(p for p in parts if p)


def _machine(machine) -> str:
    """A claims file's ``"machine"`` in a few words: its CPU, cores and BLAS entries, whatever their keys.

    The same machine reads the same whatever the order of its keys or of its BLAS entries (one run lists them
    in the order threadpoolctl found the libraries, the next in another).
    """
    if not machine:
        return ""
    if isinstance(machine, str):
        return machine
    if isinstance(machine, list):  # results computed on several machines: one line per machine
        return "; ".join(dict.fromkeys(filter(None, (_machine(m) for m in machine))))
    words = []
    for key, value in sorted(machine.items(), key=lambda kv: ("core" in kv[0].lower(), kv[0])):  # the CPU, then its cores
        if isinstance(value, (str, int, float)) and any(w in key.lower() for w in ("cpu", "core", "blas", "kernel")):
            words.append(f"{value} cores" if "core" in key.lower() else str(value))
    libs = (" ".join(str(lib[k]) for k in ("internal_api", "version", "architecture") if lib.get(k))
            for lib in machine.get("blas") or [] if isinstance(lib, dict))  # hexlib.storage.machine(): threadpoolctl's
    words += sorted(dict.fromkeys(libs))
    return ", ".join(words)


def _firmness(claims: dict, compare: dict | None, decisive: dict | None, sources: dict) -> dict:
    cells = [(c["number"], p, verdict_of(cell)) for c in claims.get("claims", []) for p, cell in c["profiles"].items()]
    undecided = [f"{n} ({p})" for n, p, v in cells if v == "undecided"]
    note = (f"{len(undecided)} of {len(cells)} verdicts are undecided at this budget: claim "
            + ", ".join(undecided) + ".") if undecided else ""
    return {"undecided": note,
            "stale": sources.get("compare_stale", "").replace("`", ""),
            "compare_file": sources.get("compare", "data/recompute/claims.json"),
            "decisive_file": sources.get("decisive", "data/decisive/claims.json"),
            "compare": compare and _side_by_side(
                claims, compare, "A second realisation of the curriculum",
                "The same code and budget computed again from empty results, its GP fits on other linear-algebra "
                "kernels, as another CPU computes them"
                f"{' (' + _machine(compare.get('machine')) + ')' if _machine(compare.get('machine')) else ''}; "
                f"from {sources.get('compare', 'the comparison file')}. A verdict that differs rests on digits "
                "that the CPU changes.", "this report", "second realisation"),
            "decisive": decisive and _side_by_side(
                claims, decisive, "At the decisive budget",
                f"More repetitions, fixed in code before their results existed, for the experiments whose verdict "
                f"the paper's budget leaves undecided; from {sources.get('decisive', 'the decisive claims')}. "
                "The paper-budget verdict is the paper's; the decisive one says what more data shows.",
                f"{claims.get('budget') or 'this'} budget", "decisive budget")}


def _side_by_side(claims: dict, other: dict, title: str, intro: str, here: str, there: str) -> dict:
    theirs = {c["number"]: c.get("profiles", {}) for c in other.get("claims", [])}
    rows = []
    for c in claims.get("claims", []):
        for name, cell in c["profiles"].items():
            if name not in theirs.get(c["number"], {}):
                continue
            a, b = cell, theirs[c["number"]][name]
            va, vb = verdict_of(a), verdict_of(b)
            rows.append({"number": c["number"], "profile": name, "agree": va == vb,
                         "here": {"verdict": va, "cls": _cls(va), "mark": site_mark(va), "stat": statistic_text(a)},
                         "there": {"verdict": vb, "cls": _cls(vb), "mark": site_mark(vb), "stat": statistic_text(b)}})
    differ = [f"{r['number']} ({r['profile']})" for r in rows if not r["agree"]]
    summary = (f"{len(rows) - len(differ)} of {len(rows)} verdicts are the same; different: claim "
               + ", ".join(differ) + ".") if differ else f"All {len(rows)} verdicts are the same."
    return {"title": title, "intro": intro, "here": here, "there": there, "rows": rows, "summary": summary}


def _ablation(summary: dict | None, page: Page | None, anchors: dict, source: str) -> dict:
    out = {"url": page.url if page else None, "source": source, "variants": [], "rows": [],
           "budget": (summary or {}).get("budget", "")}
    variants = (summary or {}).get("variants", {})
    if not variants:
        return out
    numbers = sorted({int(n) for v in variants.values() for n in v.get("claims", {})})
    anchored = anchors.get(page.url, set()) if page else set()
    out["variants"] = list(variants)
    for n in numbers:
        cells = []
        for v in variants.values():
            cell = v.get("claims", {}).get(str(n), {})
            verdict = verdict_of(cell) if cell else "not measured"
            cells.append({"verdict": verdict, "cls": _cls(verdict), "mark": site_mark(verdict),
                          "value": statistic_text(cell) or cell.get("value", "")})
        out["rows"].append({"number": n, "cells": cells,
                            "url": f"{page.url}#claim-{n}" if page and n in anchored else None})
    return out


def _notebook_rows(notebooks: list[dict], pages: list[Page]) -> list[dict]:
    rows = []
    for nb, page in zip(notebooks, pages):
        earlier = "page from an earlier invocation" if page.exists and nb.get("status") not in ("ok", "failed") else ""
        rows.append({"title": page.title, "url": page.url if page.exists else None,
                     "profile": page.profile or "both (compares them)", "status": nb["status"],
                     "error": nb.get("error") or "", "earlier": earlier,
                     "seconds": "" if nb.get("seconds") is None else f"{nb['seconds']:.0f} s"})
    return rows


def load_optional(path: Path) -> dict | None:
    """The JSON document at ``path``, or None when there is none (an unreadable one warns and is None)."""
    import warnings

    path = Path(path)
    if not path.exists():
        return None
    try:
        return load_json(path)
    except ResultFileError as err:
        warnings.warn(f"{err}; the report leaves it out", stacklevel=2)
        return None
