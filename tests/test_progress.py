import json

import nbformat

from hexlib import progress


def test_a_bar_reports_its_state_to_the_file_reproduce_follows(tmp_path, monkeypatch):
    report_to = tmp_path / "progress.json"
    monkeypatch.setenv(progress.ENV, str(report_to))
    with progress.Follower(report_to, "01_bo_walk") as follower:
        with progress.bar(total=4, desc="01_bo_walk BO", unit="it", disable=False) as bar:
            bar.update(3)
        assert json.loads(report_to.read_text()) == {"desc": "01_bo_walk BO", "n": 3, "total": 4, "unit": "it"}
        follower.poll()
        assert (follower.bar.n, follower.bar.total) == (3, 4) and "01_bo_walk BO" in str(follower.bar)
    assert not report_to.exists()


def test_without_the_variable_a_bar_is_plain_tqdm(monkeypatch):
    monkeypatch.delenv(progress.ENV, raising=False)
    with progress.bar(total=2, disable=True) as bar:
        assert type(bar) is progress.tqdm


def _widget_notebook(visibility=None):
    ids = {"box": "b0", "left": "l0", "bar": "p0", "right": "r0", "layout": "y0"}
    state = {
        ids["box"]: {"state": {"children": [f"IPY_MODEL_{ids[k]}" for k in ("left", "bar", "right")],
                               "layout": f"IPY_MODEL_{ids['layout']}"}},
        ids["left"]: {"state": {"value": "fit:\u2007100%"}},
        ids["bar"]: {"state": {"value": 20, "max": 20}},
        ids["right"]: {"state": {"value": "\u200720/20\u2007[00:01&lt;00:00,\u200719.6it/s]"}},
        ids["layout"]: {"state": {"visibility": visibility}},
    }
    nb = nbformat.v4.new_notebook()
    cell = nbformat.v4.new_code_cell("loop()")
    cell.outputs = [nbformat.v4.new_output("display_data", data={
        "application/vnd.jupyter.widget-view+json": {"model_id": ids["box"]}, "text/plain": "fit:   0%|  | 0/20"}),
        nbformat.v4.new_output("stream", name="stdout", text="done\n")]
    nb.cells = [cell]
    nb.metadata["widgets"] = {"application/vnd.jupyter.widget-state+json": {"state": state}}
    return nb


def test_a_saved_widget_bar_becomes_one_line_of_its_final_state():
    nb = _widget_notebook()
    progress.compact_bars(nb)
    outputs = nb.cells[0].outputs
    # No bar drawn in block characters: a browser shows tqdm's ██████████ as a black block.
    assert outputs[0]["data"] == {"text/plain": "fit: 100% 20/20 [00:01<00:00, 19.6it/s]"}
    assert outputs[1]["text"] == "done\n"


def test_a_hidden_bar_is_dropped():
    nb = _widget_notebook(visibility="hidden")
    progress.compact_bars(nb)
    assert [o["output_type"] for o in nb.cells[0].outputs] == ["stream"]


class _Counting(progress.tqdm):
    """tqdm that counts the bars made, as a kernel would count widget bars."""
    made = 0

    def __init__(self, *args, **kwargs):
        type(self).made += 1
        super().__init__(*args, **kwargs)


def test_grouped_bars_are_stages_of_one_bar_each_closing_with_its_line(monkeypatch, capsys):
    monkeypatch.delenv(progress.ENV, raising=False)
    monkeypatch.setattr(progress, "tqdm", _Counting)
    _Counting.made = 0
    with progress.grouped("08") as shared:
        for k in range(40):
            b = progress.bar(total=4, initial=1, desc=f"experiment {k}", unit="task", file=None)
            b.set_postfix_str("1/4 tasks")
            b.update(3)
            assert (shared.n, shared.total, shared.unit) == (4, 4, "task") and shared.desc.startswith(f"08 · experiment {k}")
            b.close()
        assert list(progress.bar(range(3), desc="loop")) == [0, 1, 2] and shared.n == 3
        with progress.bar(total=2, desc="hidden", leave=False) as b:
            b.update(2)
    assert _Counting.made == 1
    lines = capsys.readouterr().out.splitlines()
    assert len(lines) == 41 and lines[0].startswith("08 · experiment 0: 100%") and "4/4" in lines[0]
    assert lines[-1].startswith("08 · loop: 100%") and not any("hidden" in line for line in lines)
    assert progress.bar(total=1, disable=True).__class__ is _Counting  # outside the block: bars of their own


def test_a_bar_opened_during_a_stage_is_its_own_and_the_group_reports_each_stage(tmp_path, monkeypatch):
    report_to = tmp_path / "progress.json"
    monkeypatch.setenv(progress.ENV, str(report_to))
    with progress.grouped("08") as shared:
        with progress.bar(total=5, desc="walk") as stage:
            assert json.loads(report_to.read_text()) == {"desc": "08 · walk", "n": 0, "total": 5, "unit": "it"}
            with progress.bar(total=2, desc="video", leave=False) as inner:
                assert inner is not shared and isinstance(inner, progress.tqdm)
                inner.update(2)
            stage.update(5)
        assert shared.n == 5


def test_a_group_inside_a_group_labels_the_same_bar(monkeypatch, capsys):
    monkeypatch.delenv(progress.ENV, raising=False)
    with progress.grouped("08") as shared:
        with progress.grouped("robot") as inner:
            assert inner is shared
            with progress.bar(total=1, desc="walk") as b:
                b.update(1)
        with progress.bar(total=1, desc="fronts") as b:
            b.update(1)
    assert [line.split(":")[0] for line in capsys.readouterr().out.splitlines()] == ["08 · robot · walk", "08 · fronts"]


class _Widget(progress.tqdm):
    """tqdm that passes for a notebook's widget bar (it has a container) and draws its bar in blocks."""
    container = None

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **{**kwargs, "ascii": False})


def test_in_a_notebook_a_stage_closes_with_its_final_line_and_no_drawn_bar(monkeypatch, capsys):
    monkeypatch.delenv(progress.ENV, raising=False)
    monkeypatch.setattr(progress, "tqdm", _Widget)
    with progress.grouped("08"):
        with progress.bar(total=4, desc="walk") as b:
            b.update(4)
            assert "|██████████|" in str(b._group.bar)  # the drawn bar the closing line leaves out
    (line,) = capsys.readouterr().out.splitlines()
    assert line.startswith("08 · walk: 100% 4/4 [") and not set(line) & set("█▉▊▋▌▍▎▏|")


def test_a_final_line_loses_only_the_drawn_bar():
    assert progress.final_line("fit:  43%|████▎     | 3/7 [00:01<00:02, 2.1it/s]") == "fit: 43% 3/7 [00:01<00:02, 2.1it/s]"
    assert progress.final_line("x: 100%|##########| 9/9 [00:00<00:00]") == "x: 100% 9/9 [00:00<00:00]"
    assert progress.final_line("a|b: 3it [00:00, 9.1it/s]") == "a|b: 3it [00:00, 9.1it/s]"  # no bar without a total


class _Disabled(progress.tqdm):
    """tqdm as $TQDM_DISABLE=1 makes it (read when tqdm is imported)."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **{**kwargs, "disable": True})


def test_grouped_bars_work_disabled_and_without_a_total(monkeypatch, capsys):
    monkeypatch.delenv(progress.ENV, raising=False)
    with monkeypatch.context() as m:
        m.setattr(progress, "tqdm", _Disabled)
        with progress.grouped("08"):
            with progress.bar(total=3, initial=1, desc="walk") as b:
                b.set_postfix_str("1/3 tasks")
                b.update(2)
    assert capsys.readouterr().out == ""
    with progress.grouped("08") as shared:
        with progress.bar(total=10, desc="first") as b:
            b.update(10)
        assert list(progress.bar(iter(range(3)), desc="unsized")) == [0, 1, 2]
        assert shared.total is None and shared.n == 3
        with progress.bar(total=2, disable=True) as b:
            assert b is not shared and b.disable
    assert "3/10" not in capsys.readouterr().out


class _Displays(progress.tqdm):
    """tqdm that keeps every line it displays."""
    shown: list[str] = []

    def display(self, msg=None, pos=None):
        type(self).shown.append(str(self))
        return super().display(msg, pos)


def test_a_stage_after_a_cached_one_shows_no_negative_rate_or_time(monkeypatch):
    monkeypatch.delenv(progress.ENV, raising=False)
    monkeypatch.setattr(progress, "tqdm", _Displays)
    _Displays.shown = []
    with progress.grouped("08"):
        for k in range(3):  # results on disk: each stage starts complete
            progress.bar(total=1200, initial=1200, desc=f"cached {k}", unit="task").close()
        with progress.bar(total=5, desc="computed") as b:
            b.update(5)
    timing = [line.rsplit("[", 1)[-1] for line in _Displays.shown if "[" in line]
    assert len(timing) > 3 and not [t for t in timing if "-" in t], timing
