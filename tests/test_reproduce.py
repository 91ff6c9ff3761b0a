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

from hexlib.reproduce import NOT_RUN, notebooks, parse_only, reproduce


def _notebook(path, source):
    nb = nbformat.v4.new_notebook()
    params = nbformat.v4.new_code_cell('budget = None')
    params.metadata["tags"] = ["parameters"]
    nb.cells = [params, nbformat.v4.new_code_cell(source)]
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    nbformat.write(nb, path)


def test_a_failing_notebook_stops_nothing_and_the_report_says_so(tmp_path):
    nbs = tmp_path / "notebooks"
    nbs.mkdir()
    _notebook(nbs / "00_fine.ipynb", "print('budget is', budget)")
    _notebook(nbs / "01_broken.ipynb", "raise RuntimeError('on purpose')")
    _notebook(nbs / "02_after.ipynb", "print('still ran')")
    assert reproduce("smoke", notebook_dir=nbs, build_dir=tmp_path / "build") == 1
    report = tmp_path / "build" / "report"
    timings = json.loads((report / "timings.json").read_text())
    assert [n["status"] for n in timings["notebooks"]] == ["ok", "failed", "ok"]
    assert "on purpose" in timings["notebooks"][1]["error"]
    index = (report / "index.html").read_text()
    assert "failed" in index and "00_fine.html" in index and (report / "02_after.html").exists()
    executed = nbformat.read(tmp_path / "build" / "notebooks" / "00_fine.ipynb", as_version=4)
    assert "budget is smoke" in executed.cells[-1].outputs[0]["text"]


def test_only_selects_by_prefix_and_rejects_unknown_ones():
    assert [nb.name[:2] for nb in notebooks(["00", "07"])] == ["00", "07"]
    with pytest.raises(ValueError, match="only must be comma-separated notebook prefixes.*'42' names no notebook"):
        notebooks(["42"])


def test_prefixes_that_are_empty_unknown_or_ambiguous_are_refused():
    for only, says in (([], "at least one"), ([""], "empty prefix"), (["", ""], "empty prefix"),
                       (["00", "99"], "'99' names no notebook"), (["0"], "'0' is ambiguous: it names 8 notebooks")):
        with pytest.raises(ValueError, match=says):
            notebooks(only)
    assert parse_only(",") == ["", ""] and parse_only("") == [""] and parse_only(" 00, 04") == ["00", "04"]


def test_outside_a_clone_reproduce_stops_before_writing_anything(tmp_path):
    with pytest.raises(ValueError, match="no notebooks in .*clone of the hexlib repository"):
        reproduce("smoke", notebook_dir=tmp_path / "site-packages" / "notebooks", build_dir=tmp_path / "build")
    assert not (tmp_path / "build").exists()


def test_the_index_names_the_budget_and_every_notebook_even_those_not_run(tmp_path):
    nbs = tmp_path / "notebooks"
    nbs.mkdir()
    for name in ("00_first", "01_second", "02_third"):
        _notebook(nbs / f"{name}.ipynb", "print('ran')")
    build = tmp_path / "build"
    assert reproduce("smoke", only=["00", "02"], notebook_dir=nbs, build_dir=build) == 0
    (build / "report" / "01_second.html").write_text("a page from an earlier invocation")
    assert reproduce("smoke", only=["01"], notebook_dir=nbs, build_dir=build) == 0
    index = (build / "report" / "index.html").read_text()
    assert "budget <b>smoke</b>" in index
    rows = {name: row for row in index.split("<tr>") for name in ("00_first", "01_second", "02_third") if name in row}
    assert "01_second.html" in rows["01_second"] and "ok" in rows["01_second"]
    for name in ("00_first", "02_third"):
        assert NOT_RUN in rows[name] and ".html" not in rows[name]
        assert not (build / "report" / f"{name}.html").exists()  # no page of another invocation passes for this one
    timings = json.loads((build / "report" / "timings.json").read_text())
    assert timings["budget"] == "smoke" and [n["status"] for n in timings["notebooks"]] == [NOT_RUN, "ok", NOT_RUN]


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
from hexlib.experiments.common import run_tasks
Path({str(pids)!r}, "kernel").write_text(str(os.getpid()))
def long_task(config, seed, checkpoint):
    Path({str(pids)!r}, f"worker{{config['k']}}").write_text(str(os.getpid()))
    time.sleep(600)
run_tasks("long", {{"a": {{"k": 0}}, "b": {{"k": 1}}}}, long_task, BUDGETS["smoke"], 0, n_jobs=2, root={str(tmp_path)!r})
""")
    code = "import sys; from hexlib.reproduce import reproduce; reproduce('smoke', notebook_dir=sys.argv[1], build_dir=sys.argv[2])"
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
    executed = sorted((smoke_reproduce.build / "notebooks").glob("*.ipynb"))
    assert [p.name for p in executed] == [p.name for p in notebooks()]
    for path in executed:
        cells = _code_cells(path)
        assert any("plt.show()" in c.source for c in cells), f"{path.name} shows no figure"
        for cell in cells:
            if "plt.show()" in cell.source:  # a matplotlib figure
                assert any("image/png" in o.get("data", {}) for o in cell.outputs), (path.name, cell.source)
            if "mediapy.show_images" in cell.source:  # stills
                assert "<img" in _html_outputs(cell), (path.name, cell.source)
            elif "render.show_" in cell.source:  # videos
                assert "<video" in _html_outputs(cell), (path.name, cell.source)
        page = (smoke_reproduce.build / "report" / f"{path.stem}.html").read_text()
        assert "data:image/png;base64," in page, f"the report page of {path.stem} has no figure"


def test_progress_is_one_bar_per_notebook_with_no_warnings(smoke_reproduce):
    err = smoke_reproduce.stderr
    assert "TCP" not in err and "cell/s" not in err  # no kernel warning, no per-cell bars
    selected = notebooks()
    for k, nb in enumerate(selected):
        assert f"[{k + 1}/{len(selected)}] {nb.stem}" in err
    assert "it/s" in err or "s/it" in err  # the bars follow the experiments inside the kernels
    for path in sorted((smoke_reproduce.build / "notebooks").glob("*.ipynb")):
        for cell in _code_cells(path):
            for out in cell.outputs:
                text = out.get("text", "") + str(out.get("data", {}).get("text/plain", ""))
                assert "TqdmWarning" not in text and "IProgress" not in text, path.name
                assert "\r" not in text, f"a text progress bar in {path.name}"
    page = (smoke_reproduce.build / "report" / "01_bo_walk.html").read_text()
    assert "widget-view+json\">" not in page and "100%|██████████|" in page  # each bar one line of text


def test_at_the_smoke_budget_the_notebooks_name_their_own_results_and_count_in_words(smoke_reproduce):
    for path in sorted((smoke_reproduce.build / "notebooks").glob("0[1-7]_*.ipynb")):
        printed = "".join(o.get("text", "") for c in _code_cells(path) for o in c.outputs if o["output_type"] == "stream")
        assert f"results in build/smoke/results/{path.stem}/" in printed, path.name
        assert "data/results" not in printed and not re.search(r"(^|\D)0 s\b", printed), path.name
        assert not re.search(r"(^|[^\d.])1 (repetition|evaluation|iteration|generated maze|sample|primitive)s\b", printed), \
            path.name


def test_a_malformed_scheduler_address_in_the_environment_stops_reproduce_at_once(tmp_path, monkeypatch):
    monkeypatch.setenv("HEXLIB_DASK_SCHEDULER", "scheduler-without-protocol")
    with pytest.raises(ValueError, match="cluster must be a Dask scheduler address such as tcp://host:8786"):
        reproduce("smoke", only=["00"], build_dir=tmp_path / "build")
    assert not (tmp_path / "build").exists()
