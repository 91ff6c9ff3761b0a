import json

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
