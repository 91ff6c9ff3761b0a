import shutil
from pathlib import Path

import numpy as np
import pytest

import hexlib
from hexlib.budget import BUDGETS
from hexlib.experiments.context import resolve
from hexlib.experiments.registry import REGISTRY, Experiment
from hexlib.experiments.tasks import Checkpoint, _difference, resumable_loop, run_tasks, task_code, task_seed
from hexlib.storage import load_npz, module_fingerprint, save_npz

SMOKE = BUDGETS["smoke"]
#: An experiment of the tests' own (not in the registry).
EXP = Experiment("90_exp", "exp")


def _ctx(root=None, seed=1, n_jobs=1, budget=SMOKE, profile=None):
    return resolve(EXP, budget, profile, seed, root, n_jobs)


def _draw(config, seed, checkpoint, profile):
    return {"x": np.random.default_rng(seed).random(config["n"])}


def test_task_seeds_depend_on_the_key_and_the_seed_only():
    assert task_seed(0, "a") == task_seed(0, "a") != task_seed(0, "b") != task_seed(1, "a")


def test_tasks_resume_and_parallel_equals_serial(tmp_path):
    tasks = {f"t{k}": {"n": 5} for k in range(4)}
    serial = run_tasks(_ctx(tmp_path / "a", seed=7, n_jobs=1, budget=SMOKE), tasks, _draw)
    parallel = run_tasks(_ctx(tmp_path / "b", seed=7, n_jobs=2, budget=SMOKE), tasks, _draw)
    (tmp_path / "b" / "results" / "authors" / "90_exp" / "t2.npz").unlink()  # as if killed before t2 finished
    resumed = run_tasks(_ctx(tmp_path / "b", seed=7, n_jobs=2, budget=SMOKE), tasks, _draw)
    for key in tasks:
        assert np.array_equal(serial[key]["x"], parallel[key]["x"]) and np.array_equal(serial[key]["x"], resumed[key]["x"])


def test_a_file_from_another_run_is_not_mixed_in(tmp_path):
    tasks = {"t0": {"n": 3}}
    first = run_tasks(_ctx(tmp_path, seed=1, n_jobs=1, budget=SMOKE), tasks, _draw)
    path = tmp_path / "results" / "authors" / "90_exp" / "t0.npz"
    meta, arrays = load_npz(path)
    save_npz(path, {**meta, "seed": 99}, x=arrays["x"] + 1)  # written by another seed
    with pytest.warns(UserWarning, match="another run.*seed"):
        again = run_tasks(_ctx(tmp_path, seed=1, n_jobs=1, budget=SMOKE), tasks, _draw)
    assert np.array_equal(first["t0"]["x"], again["t0"]["x"])
    path.write_bytes(b"garbage")
    with pytest.warns(UserWarning, match="t0.npz is corrupt") as caught:
        run_tasks(_ctx(tmp_path, seed=1, n_jobs=1, budget=SMOKE), tasks, _draw)
    says = str(caught[0].message)
    assert says.endswith("recomputing it") and "delete it" not in says  # says what happens, once


def _quadratic_step(opt, i):
    x = opt.ask()
    y = float(np.sum((x - 0.3) ** 2))
    opt.tell(x, y)
    return {"X": x, "y": y}


class _Killed(Exception):
    pass


def test_a_loop_killed_mid_way_resumes_to_the_uninterrupted_result(tmp_path):
    from hexlib.bo import BayesOpt

    make = lambda: BayesOpt([[0, 1], [0, 1]], n_initial=3, seed=5)  # noqa: E731
    full, _ = resumable_loop(make, _quadratic_step, 9, None)
    ckpt = Checkpoint(tmp_path / "t.partial.npz", {"key": "t"})

    def dying(opt, i):
        if i == 6:
            raise _Killed
        return _quadratic_step(opt, i)

    with pytest.raises(_Killed):
        resumable_loop(make, dying, 9, ckpt)
    rows, _ = ckpt.load()
    assert len(rows["y"]) == 6
    resumed, _ = resumable_loop(make, _quadratic_step, 9, ckpt)
    assert np.array_equal(full["X"], resumed["X"]) and np.array_equal(full["y"], resumed["y"])


def test_a_result_of_another_profile_or_code_is_never_reused(tmp_path, monkeypatch):
    from hexlib.experiments import tasks as tasks_module

    tasks = {"t0": {"n": 3}}
    authors = run_tasks(_ctx(tmp_path, seed=1, n_jobs=1, budget=SMOKE), tasks, _draw)
    robot = run_tasks(_ctx(tmp_path, seed=1, n_jobs=1, budget=SMOKE, profile="robot"), tasks, _draw)
    assert (tmp_path / "results" / "robot" / "90_exp" / "t0.npz").exists()  # side by side, never mixed
    assert authors.meta["t0"]["config"]["profile"]["name"] == "authors" and robot.meta["t0"]["config"]["profile"]["name"] == "robot"
    from hexlib.experiments.bo_walk import _bo_task

    assert authors.meta["t0"]["code"] == task_code(_draw) and task_code(_bo_task) == module_fingerprint(
        "hexlib.experiments.bo_walk")
    monkeypatch.setattr(tasks_module, "task_code", lambda fn: "another-simulator")
    with pytest.warns(UserWarning, match="written by another run.*code: file '[0-9a-f]{16}' vs run 'another-simulator'"):
        again = run_tasks(_ctx(tmp_path, seed=1, n_jobs=1, budget=SMOKE), tasks, _draw)
    assert again.meta["t0"]["code"] == "another-simulator"


def test_a_budget_that_extends_another_reuses_its_identical_tasks(tmp_path, monkeypatch):
    import dataclasses

    monkeypatch.setenv("HEXLIB_HOME", str(tmp_path))
    paper, more = BUDGETS["paper"], dataclasses.replace(BUDGETS["paper"], name="more", reuses="paper")
    monkeypatch.setitem(BUDGETS, "more", more)
    first = run_tasks(_ctx(None, seed=1, n_jobs=1, budget=paper), {"t0": {"n": 3}}, _draw)
    both = run_tasks(_ctx(None, seed=1, n_jobs=1, budget=more), {"t0": {"n": 3}, "t1": {"n": 3}}, _draw)
    assert np.array_equal(both["t0"]["x"], first["t0"]["x"]) and both.meta["t0"]["budget"] == "paper"  # loaded
    assert not (tmp_path / "data" / "more" / "results" / "authors" / "90_exp" / "t0.npz").exists()
    assert both.meta["t1"]["budget"] == "more" and (tmp_path / "data" / "more" / "results" / "authors" / "90_exp" / "t1.npz").exists()
    other = run_tasks(_ctx(None, seed=1, n_jobs=1, budget=more), {"t0": {"n": 4}}, _draw)  # another config: computed anew
    assert other.meta["t0"]["budget"] == "more"


def test_a_stale_file_is_named_with_what_differs_briefly():
    assert _difference("config", {"iters": 8, "X": list(range(50))}, {"iters": 6, "X": list(range(1, 51))}) == \
        "config: X differs, iters: file 8 vs run 6"


#: The module each notebook's tasks live in, by the registry: what their results are keyed on (02 and 03 share
#: ParEGO's task).
EXPERIMENTS = {e.number: e.task_module for e in REGISTRY.per_profile()}


def _fingerprints(package: Path) -> dict[str, str]:
    return {nb: module_fingerprint(m, package) for nb, m in EXPERIMENTS.items()}


@pytest.fixture(scope="module")
def package(tmp_path_factory):
    root = tmp_path_factory.mktemp("copy")
    shutil.copytree(Path(hexlib.__file__).parent, root / "hexlib", ignore=shutil.ignore_patterns("__pycache__"))
    (root / "environment.lock").write_text("numpy==1\n")
    return root / "hexlib"


def _edit(path: Path) -> str:
    before = path.read_text()
    path.write_text(before + "\nTOUCHED = 1\n")
    return before


@pytest.mark.parametrize("module, changed", [
    ("experiments/maze.py", {"07"}),
    ("planning.py", {"07"}),
    ("experiments/curving_cbo.py", {"05", "06", "07"}),
    ("experiments/mo_search.py", {"02", "03"}),
    ("experiments/bo_walk.py", {"01"}),  # 03 compares with 01's results but runs none of its code
    ("bo/gp.py", {"01", "02", "03", "04", "05", "06", "07"}),
    ("sim.py", set(EXPERIMENTS)),
    ("robot/assets/hexapod.xml", set(EXPERIMENTS)),
    ("robot/assets/vrep_walker.json", set(EXPERIMENTS)),  # the scene robot's table of constants
    ("experiments/turning.py", {"00", "05", "06", "07"}),  # the targets' geometry: 05 and notebook 00's check
    ("robot/mazes/paper.json", set()),  # a layout is an input: the maze tasks carry its digest
    ("experiments/registry.py", set()),  # declaring a notebook 09 recomputes nothing
])
def test_an_edit_invalidates_the_results_of_the_experiments_that_run_it_and_no_others(package, module, changed):
    base = _fingerprints(package)
    before = _edit(package / module) if module.endswith(".py") else (package / module).read_text()
    if not module.endswith(".py"):
        (package / module).write_text(before + " ")
    try:
        now = _fingerprints(package)
        assert {nb for nb in EXPERIMENTS if now[nb] != base[nb]} == changed
    finally:
        (package / module).write_text(before)
    assert _fingerprints(package) == base


def test_the_report_and_the_cli_compute_nothing(package):
    base = _fingerprints(package)
    for presentation in ("report/tables.py", "claims_file.py", "cli.py", "plots.py", "bench/sim.py"):
        before = _edit(package / presentation)
        try:
            assert _fingerprints(package) == base, presentation
        finally:
            (package / presentation).write_text(before)
