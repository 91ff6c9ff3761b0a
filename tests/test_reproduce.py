import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import nbformat
import pytest

from hexlib.reproduce import notebooks, reproduce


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
    with pytest.raises(ValueError, match="only must name notebook prefixes"):
        notebooks(["42"])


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
