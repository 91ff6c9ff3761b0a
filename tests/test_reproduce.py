import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import nbformat
import pytest

from hexlib.experiments.registry import REGISTRY, Experiment, Registry
from hexlib.reproduce import NOT_RUN, notebooks, parse_only, plan, reproduce


def _registry(*names, cross=()):
    """A registry of stand-in experiments (their notebooks are written by :func:`_notebook`)."""
    return Registry(tuple(Experiment(n, "stand_in", cross_profile=n in cross) for n in names))


def _notebook(path, source):
    nb = nbformat.v4.new_notebook()
    params = nbformat.v4.new_code_cell('budget = None')
    params.metadata["tags"] = ["parameters"]
    nb.cells = [params, nbformat.v4.new_code_cell(source)]
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    nbformat.write(nb, path)


def test_a_failing_notebook_stops_nothing_and_the_report_says_so(tmp_path, monkeypatch):
    monkeypatch.setenv("JPY_SESSION_NAME", "00_fine.ipynb")  # as if run from a JupyterLab kernel
    nbs = tmp_path / "notebooks"
    nbs.mkdir()
    _notebook(nbs / "00_fine.ipynb", "import os; print('budget is', budget, '; session', os.environ.get('JPY_SESSION_NAME'))")
    _notebook(nbs / "01_broken.ipynb", "raise RuntimeError('on purpose')")
    _notebook(nbs / "02_after.ipynb", "print('still ran')")
    reg = _registry("00_fine", "01_broken", "02_after")
    assert reproduce("smoke", notebook_dir=nbs, build_dir=tmp_path / "build", registry=reg, profile="authors") == 1
    report = tmp_path / "build" / "smoke" / "report"
    timings = json.loads((report / "timings.json").read_text())
    authors = [n for n in timings["notebooks"] if n["profile"] == "authors"]
    assert [n["status"] for n in authors] == ["ok", "failed", "ok"]
    assert "on purpose" in authors[1]["error"]
    index = (report / "index.html").read_text()
    assert "failed" in index and "authors/00_fine.html" in index and (report / "authors" / "02_after.html").exists()
    executed = nbformat.read(tmp_path / "build" / "smoke" / "notebooks" / "authors" / "00_fine.ipynb", as_version=4)
    assert "budget is smoke ; session None" in executed.cells[-1].outputs[0]["text"]  # no front end, no session


def test_each_profile_runs_the_curriculum_and_the_comparison_runs_once(tmp_path):
    nbs = tmp_path / "notebooks"
    nbs.mkdir()
    for name in ("00_first", "01_second"):
        _notebook(nbs / f"{name}.ipynb", "print('ran')")
    _notebook(nbs / "08_compare.ipynb", "print('compared')")
    reg = _registry("00_first", "01_second", "08_compare", cross=("08_compare",))
    every = notebooks(None, nbs, reg)
    named = lambda runs: [(n.stem, p) for n, p in runs]  # noqa: E731
    assert named(plan(every, "authors", None, reg)) == [("00_first", "authors"), ("01_second", "authors")]
    assert named(plan(every, "all", None, reg)) == [("00_first", "authors"), ("01_second", "authors"),
                                                    ("00_first", "robot"), ("01_second", "robot"), ("08_compare", None)]
    assert named(plan(notebooks(["08"], nbs, reg), "robot", ["08"], reg)) == [("08_compare", None)]
    with pytest.raises(ValueError, match="profile must be one of authors, robot, all"):
        reproduce("smoke", profile="vrep", notebook_dir=nbs, build_dir=tmp_path / "build", registry=reg)
    assert reproduce("smoke", profile="all", notebook_dir=nbs, build_dir=tmp_path / "build", registry=reg) == 0
    for path in ("authors/00_first.ipynb", "robot/01_second.ipynb", "08_compare.ipynb"):
        assert (tmp_path / "build" / "smoke" / "notebooks" / path).exists(), path
    executed = nbformat.read(tmp_path / "build" / "smoke" / "notebooks" / "robot" / "00_first.ipynb", as_version=4)
    assert any("profile = \"robot\"" in c.source for c in executed.cells)  # papermill set the parameter


def test_fresh_removes_the_selected_results_and_the_comparison_only_its_own(tmp_path, monkeypatch, capsys):
    from hexlib import reproduce as rep
    from hexlib.budget import ablation_budget, resolve_budget
    from hexlib.experiments import what_the_claims_depend_on as wcd
    from hexlib.experiments.paths import output_root

    paper = resolve_budget("paper")
    data, ablation = output_root(paper, tmp_path) / "results", output_root(ablation_budget(paper), tmp_path) / "results"
    kept = [data / p / e.name for e in wcd.EXPERIMENTS for p in ("authors", "robot")]
    gone = [ablation / v / e.name for e in wcd.EXPERIMENTS for v in wcd.VARIANTS]
    for folder in kept + gone:
        folder.mkdir(parents=True)
    rep._remove_results([(Path("notebooks/08_what_the_claims_depend_on.ipynb"), None)], paper, tmp_path)
    assert all(f.exists() for f in kept) and not any(f.exists() for f in gone)
    rep._remove_results([(Path("notebooks/01_bo_walk.ipynb"), "robot")], paper, tmp_path)
    assert not (data / "robot" / "01_bo_walk").exists() and (data / "authors" / "01_bo_walk").exists()
    assert "--fresh: removed" in capsys.readouterr().out


def test_a_new_experiment_is_one_declaration_that_reproduce_plans_and_the_report_lists(tmp_path):
    """Notebook 09 is its declaration, its module and its notebook: reproduce plans it and the report lists its claim."""
    import shutil

    from hexlib.report import collect_claims, verdict_grid

    nine = Experiment("09_dummy", "dummy", trial="walk_s", paper={9: "A dummy claim the paper never made."},
                      evidence={9: "figure"}, reads=("05_curving_cbo",))
    reg = REGISTRY.with_(nine)
    nbs = tmp_path / "notebooks"
    shutil.copytree(Path(__file__).resolve().parents[1] / "notebooks", nbs)
    _notebook(nbs / "09_dummy.ipynb", "print('nine')")
    planned = [(nb.stem, p) for nb, p in plan(notebooks(None, nbs, reg), "all", None, reg)]
    assert planned[7:9] == [("07_maze", "authors"), ("09_dummy", "authors")] and planned[-1] == (REGISTRY.cross_profile()[0].name, None)
    assert ("09_dummy", "robot") in planned
    claims = collect_claims(tmp_path / "results", registry=reg)
    assert [c["number"] for c in claims] == list(range(1, 10)) and claims[-1]["notebook"] == "09_dummy"
    assert claims[-1]["profiles"]["authors"]["verdict"] == "not measured"
    assert "| 9 | A dummy claim the paper never made. |" in verdict_grid(claims)
    with pytest.raises(ValueError, match="lacks: 09_dummy.ipynb"):
        notebooks(None, Path(__file__).resolve().parents[1] / "notebooks", reg)


def test_only_selects_by_prefix_and_rejects_unknown_ones():
    assert [nb.name[:2] for nb in notebooks(["00", "07"])] == ["00", "07"]
    with pytest.raises(ValueError, match="only must be comma-separated notebook prefixes.*'42' names no notebook"):
        notebooks(["42"])


def test_prefixes_that_are_empty_unknown_or_ambiguous_are_refused():
    for only, says in (([], "at least one"), ([""], "empty prefix"), (["", ""], "empty prefix"),
                       (["00", "99"], "'99' names no notebook"), (["0"], "'0' is ambiguous: it names 9 notebooks")):
        with pytest.raises(ValueError, match=says):
            notebooks(only)
    assert parse_only(",") == ["", ""] and parse_only("") == [""] and parse_only(" 00, 04") == ["00", "04"]


def test_outside_a_clone_reproduce_stops_before_writing_anything(tmp_path):
    with pytest.raises(ValueError, match="no notebooks in .*clone of the hexlib repository"):
        reproduce("smoke", notebook_dir=tmp_path / "site-packages" / "notebooks", build_dir=tmp_path / "build")
    assert not (tmp_path / "build").exists()


def test_by_default_reproduce_runs_both_profiles_and_notebook_08_and_the_index_links_every_page(tmp_path, monkeypatch):
    import shutil

    import papermill

    from hexlib.reproduce import check_profile

    every = notebooks(None)
    runs = plan(every, check_profile(None), None)
    assert len(runs) == 2 * 8 + 1 and runs[-1] == (every[-1], None)  # 17 pages: 8 per profile, and 08
    monkeypatch.setattr(papermill, "execute_notebook", lambda src, dst, **_: shutil.copy(src, dst))  # no kernel
    nbs = tmp_path / "notebooks"
    nbs.mkdir()
    for name in ("00_first", "01_second", "08_compare"):
        _notebook(nbs / f"{name}.ipynb", "print('ran')")
    reg = _registry("00_first", "01_second", "08_compare", cross=("08_compare",))
    assert reproduce("smoke", notebook_dir=nbs, build_dir=tmp_path / "build", registry=reg) == 0
    index = (tmp_path / "build" / "smoke" / "report" / "index.html").read_text()
    for page in ("authors/00_first.html", "authors/01_second.html", "robot/00_first.html", "robot/01_second.html",
                 "08_compare.html"):
        assert f'href="{page}"' in index, page
    assert NOT_RUN not in index


def test_a_stale_second_realisation_is_named_and_compared_with_nothing(tmp_path):
    from hexlib.budget import BUDGETS
    from hexlib.reproduce import _site_sources
    from hexlib.site import write_site
    from hexlib.storage import save_json

    data = tmp_path / "data"
    claims = {"claims": [{"number": 1, "notebook": "01_bo_walk", "profiles": {"authors": {"verdict": "holds"}}}]}
    save_json(data / "claims.json", claims)
    save_json(data / "recompute" / "claims.json", claims)
    for root, code in ((data, "aaaa"), (data / "recompute", "bbbb")):
        save_json(root / "results" / "authors" / "01_bo_walk" / "summary.json",
                  {"provenance": {"code": code, "git_commits": ["1234567890abcdef"]}})
    sources = _site_sources(BUDGETS["paper"], data / "claims.json", tmp_path)
    assert sources["compare"] is None and "other code (commit 1234567" in sources["sources"]["compare_stale"]
    text = write_site(tmp_path / "report", [], claims, budget="paper", **sources).read_text()
    firm = text.split('id="firmness"')[1].split('id="ablation"')[0]
    assert "holds a realisation of other code" in firm and "The same code" not in firm and "<table" not in firm


def test_the_index_names_the_budget_and_every_notebook_even_those_not_run(tmp_path):
    nbs = tmp_path / "notebooks"
    nbs.mkdir()
    for name in ("00_first", "01_second", "02_third"):
        _notebook(nbs / f"{name}.ipynb", "print('ran')")
    build = tmp_path / "build"
    reg = _registry("00_first", "01_second", "02_third")
    assert reproduce("smoke", only=["00", "02"], notebook_dir=nbs, build_dir=build, registry=reg, profile="authors") == 0
    report = build / "smoke" / "report"
    (report / "authors" / "01_second.html").write_text("a page from an earlier invocation")
    assert reproduce("smoke", only=["01"], notebook_dir=nbs, build_dir=build, registry=reg, profile="authors") == 0
    index = (report / "index.html").read_text()
    assert "budget <b>smoke</b>, profile <b>authors</b>" in index
    notebook_rows = index.split('id="notebooks"')[1].split("<tr>")
    rows = [row for row in notebook_rows if "<td>" in row and "total" not in row]
    assert len(rows) == 6  # every notebook under both profiles
    authors = {name: row for row in rows for name in ("00_first", "01_second", "02_third") if name in row and "authors" in row}
    assert "01_second.html" in authors["01_second"] and "ok" in authors["01_second"]
    assert "a page from an earlier invocation" not in (report / "authors" / "01_second.html").read_text()
    for name in ("00_first", "02_third"):  # run by the first invocation: kept, and labelled as such
        assert NOT_RUN in authors[name] and "page from an earlier invocation" in authors[name]
        assert "Executed by an earlier invocation" in (report / "authors" / f"{name}.html").read_text()
    assert not (report / "robot").exists()  # never executed: no page
    timings = json.loads((report / "timings.json").read_text())
    assert timings["budget"] == "smoke"
    assert [n["status"] for n in timings["notebooks"] if n["profile"] == "authors"] == [NOT_RUN, "ok", NOT_RUN]
    assert {n["status"] for n in timings["notebooks"] if n["profile"] == "robot"} == {NOT_RUN}


def _files(folder: Path) -> dict[str, bytes]:
    return {str(p.relative_to(folder)): p.read_bytes() for p in folder.rglob("*") if p.is_file()}


def test_a_smoke_run_leaves_the_paper_report_as_it_was(tmp_path, monkeypatch):
    import shutil

    import papermill

    from hexlib.experiments import paths

    monkeypatch.setenv(paths.HOME_ENV, str(tmp_path / "home"))  # results and claims away from the clone's data/
    monkeypatch.setattr(papermill, "execute_notebook", lambda src, dst, **_: shutil.copy(src, dst))  # no kernel
    nbs, build = tmp_path / "notebooks", tmp_path / "build"
    nbs.mkdir()
    for name in ("00_first", "01_second"):
        _notebook(nbs / f"{name}.ipynb", "print('ran')")
    reg = _registry("00_first", "01_second")
    assert reproduce("paper", notebook_dir=nbs, build_dir=build, registry=reg) == 0
    paper = _files(build / "report")
    assert "index.html" in paper and "authors/01_second.html" in paper and "robot/01_second.html" in paper
    assert reproduce("smoke", only=["00"], notebook_dir=nbs, build_dir=build, registry=reg) == 0
    assert _files(build / "report") == paper  # byte for byte, pages and index
    assert sorted(_files(build / "notebooks")) == ["authors/00_first.ipynb", "authors/01_second.ipynb",
                                                   "robot/00_first.ipynb", "robot/01_second.ipynb"]
    assert (build / "smoke" / "notebooks" / "authors" / "00_first.ipynb").exists()
    assert "budget <b>smoke</b>" in (build / "smoke" / "report" / "index.html").read_text()


def test_the_decisive_budget_reruns_and_judges_only_what_the_paper_budget_left_undecided(tmp_path, monkeypatch, capsys):
    import shutil

    import papermill

    from hexlib.experiments import paths
    from hexlib.storage import load_json, save_json

    monkeypatch.setenv(paths.HOME_ENV, str(tmp_path / "home"))
    ran = []
    monkeypatch.setattr(papermill, "execute_notebook", lambda src, dst, **_: (ran.append(Path(src).stem), shutil.copy(src, dst)))
    nbs = tmp_path / "notebooks"
    nbs.mkdir()
    for name in ("01_bo_walk", "06_primitive_model"):
        _notebook(nbs / f"{name}.ipynb", "print('ran')")
    data = tmp_path / "home" / "data"
    cell = lambda verdict: {"authors": {"verdict": verdict}, "robot": {"verdict": "holds"}}
    save_json(data / "claims.json", {"claims": [{"number": 1, "notebook": "01_bo_walk", "profiles": cell("undecided")},
                                                {"number": 7, "notebook": "06_primitive_model", "profiles": cell("holds")}]})
    for notebook, number in (("01_bo_walk", 1), ("06_primitive_model", 7)):  # 06's from when claim 7 was undecided
        save_json(data / "decisive" / "results" / "authors" / notebook / "summary.json",
                  {"budget": "decisive", "claims": [{"number": number, "notebook": notebook, "verdict": "undecided",
                                                     "measured": "m"}]})
    reg = Registry(tuple(REGISTRY[n] for n in ("00_robot_and_cpg", "01_bo_walk", "05_curving_cbo", "06_primitive_model")))
    for name in ("00_robot_and_cpg", "05_curving_cbo"):
        _notebook(nbs / f"{name}.ipynb", "print('ran')")
    assert reproduce("decisive", profile="all", notebook_dir=nbs, build_dir=tmp_path / "build", registry=reg) == 0
    assert ran == ["01_bo_walk"]
    assert "leaves undecided: 01_bo_walk (authors)" in capsys.readouterr().out
    verdicts = {c["number"]: c["profiles"]["authors"]["verdict"] for c in load_json(data / "decisive" / "claims.json")["claims"]}
    assert verdicts[1] == "undecided" and verdicts[7] == "not measured"


def _alive(pid: int) -> bool:
    try:
        return Path(f"/proc/{pid}/stat").read_text().split(")")[-1].split()[0] != "Z"
    except (FileNotFoundError, ProcessLookupError):
        return False


@pytest.mark.skipif(not Path("/proc").is_dir(), reason="reads process states from /proc")
def test_killing_reproduce_leaves_no_kernel_or_worker_computing(tmp_path):
    nbs, pids = tmp_path / "notebooks", tmp_path / "pids"
    nbs.mkdir()
    pids.mkdir()
    # A notebook whose experiment's two tasks run in worker processes for ten minutes.
    _notebook(nbs / "00_long.ipynb", f"""
import os, time
from pathlib import Path
from hexlib.budget import BUDGETS
from hexlib.experiments.context import resolve
from hexlib.experiments.registry import Experiment
from hexlib.experiments.tasks import run_tasks
Path({str(pids)!r}, "kernel").write_text(str(os.getpid()))
def long_task(config, seed, checkpoint, profile):
    Path({str(pids)!r}, f"worker{{config['k']}}").write_text(str(os.getpid()))
    time.sleep(600)
ctx = resolve(Experiment("00_long", "stand_in"), BUDGETS["smoke"], seed=0, n_jobs=2, root={str(tmp_path)!r})
run_tasks(ctx, {{"a": {{"k": 0}}, "b": {{"k": 1}}}}, long_task)
""")
    code = ("import sys; from hexlib.experiments.registry import Experiment, Registry; from hexlib.reproduce import reproduce; "
            "reproduce('smoke', notebook_dir=sys.argv[1], build_dir=sys.argv[2], "
            "registry=Registry((Experiment('00_long', 'stand_in'),)))")
    proc = subprocess.Popen([sys.executable, "-c", code, str(nbs), str(tmp_path / "build")],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        for _ in range(240):  # the kernel and both workers have started
            if {p.name for p in pids.iterdir()} == {"kernel", "worker0", "worker1"}:
                break
            time.sleep(0.5)
        else:
            pytest.fail("the notebook's workers never started")
    finally:
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait()
    started = [int((pids / name).read_text()) for name in ("kernel", "worker0", "worker1")]
    for _ in range(60):  # give them up to 30 s to notice
        if not any(_alive(pid) for pid in started):
            break
        time.sleep(0.5)
    alive = [pid for pid in started if _alive(pid)]
    for pid in alive:
        os.kill(pid, signal.SIGKILL)
    assert not alive, "processes outlived the killed reproduce"


def _code_cells(path):
    return [c for c in nbformat.read(path, as_version=4).cells if c.cell_type == "code"]


def _html_outputs(cell):
    return " ".join(o.get("data", {}).get("text/html", "") for o in cell.outputs)


def test_every_executed_notebook_shows_its_figures_and_videos(smoke_reproduce):
    assert smoke_reproduce.returncode == 0, smoke_reproduce.stderr[-3000:]
    executed = sorted((smoke_reproduce.build / "smoke" / "notebooks" / "authors").glob("*.ipynb"))
    assert [p.name for p in executed] == [e.notebook for e in REGISTRY.per_profile()]
    for path in executed:
        cells = _code_cells(path)
        assert any("plt.show()" in c.source for c in cells), f"{path.name} shows no figure"
        for cell in cells:
            if "plt.show()" in cell.source:  # a matplotlib figure
                assert any("image/png" in o.get("data", {}) for o in cell.outputs), (path.name, cell.source)
            if "mediapy.show_images" in cell.source:  # stills
                assert "<img" in _html_outputs(cell), (path.name, cell.source)
            elif "render.show_" in cell.source or "videos.show" in cell.source:  # videos
                assert "<video" in _html_outputs(cell), (path.name, cell.source)
        page = (smoke_reproduce.build / "smoke" / "report" / "authors" / f"{path.stem}.html").read_text()
        assert "data:image/png;base64," in page, f"the report page of {path.stem} has no figure"


def test_progress_is_one_bar_per_notebook_with_no_warnings(smoke_reproduce):
    err = smoke_reproduce.stderr
    assert "TCP" not in err and "cell/s" not in err  # no kernel warning, no per-cell bars
    selected = REGISTRY.per_profile()  # 08 runs with --profile all
    for k, e in enumerate(selected):
        assert f"[{k + 1}/{len(selected)}] {e.name} (authors)" in err
    assert "it/s" in err or "s/it" in err  # the bars follow the experiments inside the kernels
    for path in sorted((smoke_reproduce.build / "smoke" / "notebooks" / "authors").glob("*.ipynb")):
        for cell in _code_cells(path):
            for out in cell.outputs:
                text = out.get("text", "") + str(out.get("data", {}).get("text/plain", ""))
                assert "TqdmWarning" not in text and "IProgress" not in text, path.name
                assert "\r" not in text, f"a text progress bar in {path.name}"
    page = (smoke_reproduce.build / "smoke" / "report" / "authors" / "01_bo_walk.html").read_text()
    assert "widget-view+json\">" not in page and re.search(r"01_bo_walk: 100% \d+/\d+ \[", page)  # each bar one line of text
    assert "█" not in page  # no bar drawn in block characters (a black block in a browser)


def test_at_the_smoke_budget_the_notebooks_name_their_own_results_and_count_in_words(smoke_reproduce):
    for path in sorted((smoke_reproduce.build / "smoke" / "notebooks" / "authors").glob("0[1-7]_*.ipynb")):
        printed = "".join(o.get("text", "") for c in _code_cells(path) for o in c.outputs if o["output_type"] == "stream")
        assert f"results in build/smoke/results/authors/{path.stem}/" in printed, path.name
        assert "data/results" not in printed and not re.search(r"(^|\D)0 s\b", printed), path.name
        assert not re.search(r"(^|[^\d.])1 (repetition|evaluation|iteration|generated maze|sample|primitive)s\b", printed), \
            path.name


def test_a_malformed_scheduler_address_in_the_environment_stops_reproduce_at_once(tmp_path, monkeypatch):
    monkeypatch.setenv("HEXLIB_DASK_SCHEDULER", "scheduler-without-protocol")
    with pytest.raises(ValueError, match="cluster must be a Dask scheduler address such as tcp://host:8786"):
        reproduce("smoke", only=["00"], build_dir=tmp_path / "build", profile="authors")
    assert not (tmp_path / "build").exists()


def _copy_of_this_clone(dest: Path) -> Path:
    """The repository's files (tracked, and new ones not ignored) copied to ``dest``, committed there."""
    import shutil

    src = Path(__file__).resolve().parents[1]
    listed = subprocess.run(["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard"], cwd=src,
                            capture_output=True, text=True, check=True).stdout.split("\0")
    for rel in filter(None, listed):
        if (src / rel).is_file():
            (dest / rel).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src / rel, dest / rel)
    for args in (["init", "-q"], ["add", "-A"], ["-c", "user.name=t", "-c", "user.email=t@t", "commit", "-q", "-m", "copy"]):
        subprocess.run(["git", *args], cwd=dest, check=True, capture_output=True)
    return dest


def _snapshot(folder: Path) -> dict[str, tuple[int, int]]:
    return {str(p.relative_to(folder)): (p.stat().st_mtime_ns, p.stat().st_size) for p in folder.rglob("*") if p.is_file()}


def test_a_clone_elsewhere_reuses_every_result_and_leaves_git_status_clean(smoke_reproduce, tmp_path):
    """As a fresh clone reuses the committed data/: results computed in one folder are current in another."""
    import shutil

    assert smoke_reproduce.returncode == 0
    clone = _copy_of_this_clone(tmp_path / "elsewhere")
    shutil.copytree(Path(__file__).resolve().parents[1] / "build" / "smoke", clone / "build" / "smoke")
    before = _snapshot(clone / "build" / "smoke" / "results")
    # the profiles the fixture computed (``smoke_reproduce``: the quick path), so every result it needs is there
    proc = subprocess.run([sys.executable, "-m", "hexlib", "reproduce", "--budget", "smoke", "--profile",
                           smoke_reproduce.profile], cwd=clone,
                          capture_output=True, text=True, env={**os.environ, "PYTHONPATH": str(clone)})
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert (clone / "build" / "smoke" / "notebooks" / "authors" / "07_maze.ipynb").exists()  # it ran in the copy
    assert _snapshot(clone / "build" / "smoke" / "results") == before  # nothing recomputed, nothing rewritten
    assert "recomputing" not in proc.stderr
    status = subprocess.run(["git", "status", "--porcelain"], cwd=clone, capture_output=True, text=True).stdout
    assert status == "", status
