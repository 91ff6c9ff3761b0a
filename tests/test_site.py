"""The report's site, built from constructed notebooks and claims (no kernel runs)."""
import re
from html.parser import HTMLParser
from pathlib import Path

import nbformat
import pytest

from hexlib.site import page_title, statistic_text, verdict_of, write_site


def _cell(verdict, statistic=None, interval=None, **more):
    cell = {"verdict": verdict, "measured": f"{verdict} because", **more}
    if statistic is not None:
        cell.update(statistic=statistic, statistic_name="best ratio", threshold="≥ 1", interval=interval, level=0.9,
                    interval_method="bootstrap over repetitions", n=20)
    return cell


CLAIMS = {"profiles": ["authors", "robot"], "budget": "paper", "machine": {"cpu": "AMD EPYC", "cores": 2},
          "claims": [
              {"number": 1, "paper": "BO learns to walk.", "notebook": "01_walk",
               "profiles": {"authors": _cell("holds", 0.93, [0.88, 1.02],
                                             figure="data/figures/authors/01_walk_curves.png"),
                            "robot": _cell("undecided", 1.004, [0.97, 1.03])}},
              {"number": 2, "paper": "Wave and ripple are fastest.", "notebook": "01_walk",
               "profiles": {"authors": _cell("fails", 0.41, [0.2, 0.6]), "robot": {"verdict": "not measured"}}},
              {"number": 6, "paper": "Reaches all five targets.", "notebook": "05_curve",
               "profiles": {"authors": _cell("fails", 0.1008, [0.09, 0.11]), "robot": _cell("holds", 0.05, [0.01, 0.08])}},
          ]}


def _executed(path: Path, heading: str, outputs=()) -> str:
    nb = nbformat.v4.new_notebook()
    code = nbformat.v4.new_code_cell("ex.run()")
    code.outputs = list(outputs)
    nb.cells = [nbformat.v4.new_markdown_cell(f"# {heading}\n\nText."), code]
    nb.metadata["papermill"] = {"end_time": "2026-12-17T10:32:00.000000"}
    path.parent.mkdir(parents=True, exist_ok=True)
    nbformat.write(nb, path)
    return str(path)


def _entry(name, profile, path=None, status="ok", seconds=1.0):
    return {"name": name, "profile": profile, "path": path, "status": status, "seconds": seconds, "error": None}


class _Cells(HTMLParser):
    """The index's grid cells: {(claim, profile): {"class", "text", "links"}}."""

    def __init__(self):
        super().__init__()
        self.cells, self._claim, self._cell = {}, None, None

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "tr" and (a.get("id") or "").startswith("claim-"):
            self._claim = int(a["id"].split("-")[1])
        if tag == "td" and "data-profile" in a and self._claim is not None:
            self._cell = self.cells[self._claim, a["data-profile"]] = {"class": a["class"], "text": "", "links": {}}
        if tag == "a" and self._cell is not None:
            self._href = a["href"]

    def handle_data(self, data):
        if self._cell is not None:
            self._cell["text"] += data
            if getattr(self, "_href", None):
                self._cell["links"][data.strip()] = self._href
                self._href = None

    def handle_endtag(self, tag):
        if tag == "td":
            self._cell = None
        if tag == "tbody":
            self._claim = None


def _element(page: str, tag: str, cls: str) -> str:
    """The first ``<tag class="... cls ...">…</tag>`` of a page (nbconvert may reorder attributes)."""
    m = re.search(rf'<{tag}\b[^>]*class="[^"]*\b{cls}\b[^"]*"[^>]*>(.*?)</{tag}>', page, re.S)
    assert m, f"no {tag}.{cls}"
    return m.group(1)


def _links(fragment: str) -> dict:
    """{the link's text: (href, title)} of an HTML fragment."""
    found, current = {}, []

    class Links(HTMLParser):
        def handle_starttag(self, tag, attrs):
            if tag == "a":
                current.append([dict(attrs), ""])

        def handle_data(self, data):
            if current:
                current[-1][1] += data.strip()

        def handle_endtag(self, tag):
            if tag == "a" and current:
                attrs, text = current.pop()
                found[text] = (attrs.get("href"), attrs.get("title"))

    Links().feed(fragment)
    return found


def _grid(index: Path) -> dict:
    parser = _Cells()
    parser.feed(index.read_text())
    return parser.cells


@pytest.fixture
def site(tmp_path):
    """A site where authors' 01 ran now, robot's 01 did not (and has no executed copy)."""
    report = tmp_path / "build" / "report"
    notebooks = [_entry("01_walk", "authors", _executed(tmp_path / "nb" / "authors" / "01_walk.ipynb", "01 · Walk")),
                 _entry("05_curve", "authors", None, status="not run in this invocation", seconds=None),
                 _entry("01_walk", "robot", None, status="not run in this invocation", seconds=None),
                 _entry("05_curve", "robot", None, status="not run in this invocation", seconds=None)]
    index = write_site(report, notebooks, CLAIMS, budget="paper", profile="authors", repo_dir=tmp_path,
                       sources={"claims": "data/claims.json"})
    return index, _grid(index)


def test_the_grid_gives_each_claim_and_profile_its_verdict_mark_statistic_and_links(site):
    index, grid = site
    assert set(grid) == {(n, p) for n in (1, 2, 6) for p in ("authors", "robot")}  # both profiles, one of them ran
    holds = grid[1, "authors"]
    assert "verdict-holds" in holds["class"] and "✔holds" in holds["text"]
    assert "0.93 [0.88, 1.02] (90%)" in holds["text"] and "best ratio · holds if ≥ 1 · n = 20" in holds["text"]
    assert holds["links"]["page"] == "authors/01_walk.html" and (index.parent / "authors" / "01_walk.html").exists()
    assert holds["links"]["figure"] == "../../data/figures/authors/01_walk_curves.png"
    assert holds["links"]["measured"] == "#measured-1-authors" and 'id="measured-1-authors"' in index.read_text()
    undecided = grid[1, "robot"]
    assert "verdict-undecided" in undecided["class"] and "?undecided" in undecided["text"]
    assert "1.004 [0.970, 1.030] (90%)" in undecided["text"] and "page" not in undecided["links"]  # no page for robot's 01
    assert "verdict-not-measured" in grid[2, "robot"]["class"] and "[" not in grid[2, "robot"]["text"]
    assert "verdict-fails" in grid[6, "authors"]["class"] and "✘fails" in grid[6, "authors"]["text"]


def test_the_cells_whose_notebook_ran_now_are_marked(site):
    _, grid = site
    fresh = {key for key, cell in grid.items() if "hx-fresh-cell" in cell["class"]}
    assert fresh == {(1, "authors"), (2, "authors")}  # 01 ran under authors; 05 and robot are committed results
    assert all("↻ this run" in grid[key]["text"] for key in fresh)
    assert not any("↻ this run" in cell["text"] for key, cell in grid.items() if key not in fresh)


def test_an_earlier_claims_file_with_holds_renders_in_words(tmp_path):
    old = {"profiles": ["authors"], "claims": [
        {"number": n, "paper": "p", "notebook": "01_walk",
         "profiles": {"authors": {"measured": "m", "holds": holds, "budget": "paper"}}}
        for n, holds in ((1, True), (2, False), (3, None))]}
    grid = _grid(write_site(tmp_path, [], old, budget="paper"))
    assert [grid[n, "authors"]["class"].split()[1] for n in (1, 2, 3)] == ["verdict-holds", "verdict-fails",
                                                                        "verdict-not-measured"]
    assert verdict_of({"holds": None}) == "not measured" and statistic_text({"holds": True}) == ""
    with pytest.raises(ValueError, match="verdict must be one of holds, fails, undecided, not measured; got 'maybe'"):
        verdict_of({"verdict": "maybe"})


def test_the_index_says_where_a_second_realisation_and_the_decisive_budget_differ(tmp_path):
    import copy

    recompute = copy.deepcopy(CLAIMS)
    recompute["claims"][2]["profiles"]["authors"] = _cell("holds", 0.094, [0.08, 0.099])  # claim 6 flips
    decisive = copy.deepcopy(CLAIMS)
    decisive["claims"][0]["profiles"]["robot"] = _cell("holds", 1.02, [1.01, 1.04])  # the undecided one decides
    text = write_site(tmp_path, [], CLAIMS, budget="paper", compare=recompute, decisive=decisive).read_text()
    firm = text.split('id="firmness"')[1].split('id="ablation"')[0]
    compare, at_decisive = firm.split("At the decisive budget")
    assert "5 of 6 verdicts are the same; different: claim 6 (authors)." in compare
    assert re.search(r"<td>6</td><td>authors</td>.*?✘</span>fails.*?✔</span>holds.*?<b>no</b>", compare, re.S)
    assert "5 of 6 verdicts are the same; different: claim 1 (robot)." in at_decisive
    assert "1 of 6 verdicts are undecided at this budget: claim 1 (robot)." in firm
    alone = write_site(tmp_path / "alone", [], CLAIMS, budget="paper").read_text()
    assert "No second realisation" in alone and "At the decisive budget" not in alone


def test_one_machine_line_per_machine():
    from hexlib.site import _machine

    one = {"cpu": "AMD EPYC", "cores": 2}
    assert _machine([one, dict(one), {"cpu": "Intel Xeon", "cores": 4}]) == "AMD EPYC, 2 cores; Intel Xeon, 4 cores"
    blas = [{"internal_api": "openblas", "version": "0.3.30", "architecture": "Sandybridge"},
            {"internal_api": "openblas", "version": "0.3.31", "architecture": "Sandybridge"}]
    first = {"architecture": "x86_64", "blas": blas, "cores": 2, "cpu": "AMD EPYC"}
    again = {"cpu": "AMD EPYC", "cores": 2, "architecture": "x86_64", "blas": blas[::-1]}  # the next run's order
    assert _machine([first, again]) == ("AMD EPYC, 2 cores, openblas 0.3.30 Sandybridge, "
                                        "openblas 0.3.31 Sandybridge")


def test_pages_have_the_notebooks_title_a_navigation_bar_and_words_kept_whole(tmp_path):
    nbs = tmp_path / "nb"
    notebooks = [_entry("00_robot", "authors", _executed(nbs / "authors" / "00_robot.ipynb", "00 · The robot")),
                 _entry("01_walk", "authors", _executed(nbs / "authors" / "01_walk.ipynb", "01 · Walk *fast*")),
                 _entry("00_robot", "robot", _executed(nbs / "robot" / "00_robot.ipynb", "00 · The robot")),
                 _entry("01_walk", "robot", None, status="not run in this invocation", seconds=None)]
    write_site(tmp_path / "report", notebooks, CLAIMS, budget="paper")
    first = (tmp_path / "report" / "authors" / "00_robot.html").read_text()
    assert "<title>00 · The robot (authors) · hexlib reproduction</title>" in first
    nav = _links(_element(first, "nav", "hx-nav"))
    assert nav["hexlib reproduction · index"] == ("../index.html", None)
    assert nav["01"] == ("../authors/01_walk.html", "01 · Walk fast")
    assert nav["robot"] == ("../robot/00_robot.html", None)  # the same notebook under the other profile
    pager = _links(_element(first, "nav", "hx-pager"))
    assert pager == {"next →01 · Walk fast (authors)": ("../authors/01_walk.html", None)}  # no previous to the first
    second = (tmp_path / "report" / "authors" / "01_walk.html").read_text()
    assert _links(_element(second, "nav", "hx-pager")) == {
        "← previous00 · The robot (authors)": ("../authors/00_robot.html", None)}
    assert "robot" not in _links(_element(second, "nav", "hx-nav"))  # robot's 01 has no page: no link to nothing
    assert re.search(r"\.jp-OutputArea-output pre[^{]*\{[^}]*word-break: normal", first)  # after the lab CSS
    assert first.index("word-break: break-all") < first.index("word-break: normal")


def test_a_page_an_earlier_invocation_executed_is_kept_and_says_so(tmp_path):
    path = _executed(tmp_path / "nb" / "authors" / "01_walk.ipynb", "01 · Walk")
    index = write_site(tmp_path / "report", [_entry("01_walk", "authors", path, status="not run in this invocation",
                                                    seconds=None)], CLAIMS, budget="paper")
    page = (tmp_path / "report" / "authors" / "01_walk.html").read_text()
    assert "Executed by an earlier invocation, 2026-12-17 10:32 UTC" in page
    assert "page from an earlier invocation" in index.read_text()
    write_site(tmp_path / "report", [_entry("01_walk", "authors", None, status="not run in this invocation")],
               CLAIMS, budget="paper")
    assert not (tmp_path / "report" / "authors" / "01_walk.html").exists()  # its notebook gone, the page too


def test_notebook_08s_rows_are_anchored_and_the_grid_links_to_them(tmp_path):
    table = "| claim | `robot` |\n|---|---|\n| 1 | no — 3/4 |\n| 2 | **yes** — ripple |"
    shown = nbformat.v4.new_output("display_data", data={"text/markdown": table, "text/plain": "<Markdown>"})
    path = _executed(tmp_path / "nb" / "08_what_the_claims_depend_on.ipynb", "08 · What the claims depend on", [shown])
    summary = {"budget": "ablation", "variants": {"robot": {"claims": {
        "1": {"holds": False, "value": "3/4 gaits learned"}, "2": {"verdict": "undecided", "statistic": 0.5,
                                                                    "interval": [0.4, 0.6], "level": 0.9}}}}}
    index = write_site(tmp_path / "report", [_entry("08_what_the_claims_depend_on", None, path)], CLAIMS,
                       budget="paper", ablation=summary, sources={"ablation": "data/ablation/results/08/summary.json"})
    page = (tmp_path / "report" / "08_what_the_claims_depend_on.html").read_text()
    assert '<tr id="claim-1">' in page and '<tr id="claim-2">' in page
    grid = _grid(index)
    assert grid[1, "authors"]["links"]["08"] == "08_what_the_claims_depend_on.html#claim-1"
    assert "08" not in grid[6, "authors"]["links"]  # 08 covers claims 1–5 only
    ablation = index.read_text().split('id="ablation"')[1].split('id="notebooks"')[0]
    assert 'href="08_what_the_claims_depend_on.html">Its page</a>' in ablation
    assert "3/4 gaits learned" in ablation and "0.50 [0.40, 0.60] (90%)" in ablation and "verdict-undecided" in ablation


def test_a_smoke_index_warns_that_its_verdicts_are_not_the_papers(tmp_path):
    text = write_site(tmp_path, [], CLAIMS, budget="smoke").read_text()
    assert "Budget smoke: these verdicts come from the smoke budget" in text
    assert "class=\"hx-banner\"" not in write_site(tmp_path, [], CLAIMS, budget="paper").read_text()


def test_a_statistic_shows_as_many_decimals_as_its_interval_resolves():
    assert statistic_text({"statistic": 0.93, "interval": [0.88, 1.02], "level": 0.9}) == "0.93 [0.88, 1.02] (90%)"
    assert statistic_text({"statistic": 78.9, "interval": [47.2, 94.1], "level": 0.9}) == "79 [47, 94] (90%)"
    assert statistic_text({"statistic": 0.1008, "interval": [0.0912, 0.1105]}) == "0.101 [0.091, 0.111]"
    assert statistic_text({"statistic": 3.8}) == "3.8" and statistic_text({"statistic": "8/10"}) == "8/10"


def test_a_title_is_the_first_heading():
    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_code_cell("# not a heading"), nbformat.v4.new_markdown_cell("Intro\n\n## 03 · `Free` gaits")]
    assert page_title(nb) == "03 · Free gaits"
    assert page_title(nbformat.v4.new_notebook()) is None
