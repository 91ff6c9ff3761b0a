from pathlib import Path

import numpy as np

from hexlib.budget import BUDGETS
from hexlib.experiments import paths


def test_paper_results_live_in_data_and_smoke_results_in_build():
    assert paths.output_root(BUDGETS["paper"]) == paths.clone_root() / "data"
    assert paths.output_root(BUDGETS["smoke"]).parts[-2:] == ("build", "smoke")
    assert paths.output_root(BUDGETS["decisive"]).parts[-2:] == ("data", "decisive")


def test_configs_name_files_relative_to_the_repository():
    root = paths.home()
    assert paths.portable(root / "hexlib" / "robot" / "mazes" / "paper.json") == "hexlib/robot/mazes/paper.json"
    assert paths.resolve("hexlib/robot/mazes/paper.json") == root / "hexlib" / "robot" / "mazes" / "paper.json"
    assert paths.portable("/elsewhere/m.json") == "/elsewhere/m.json" and paths.resolve("/elsewhere/m.json").is_absolute()


def test_an_installed_copy_writes_under_the_working_directory_or_hexlib_home(tmp_path, monkeypatch):
    monkeypatch.setattr(paths, "clone_root", lambda: None)  # as in site-packages: no clone around the package
    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv(paths.HOME_ENV, raising=False)
    assert paths.results_dir("01_bo_walk", BUDGETS["smoke"]) == tmp_path / "build" / "smoke" / "results" / "authors" / "01_bo_walk"
    monkeypatch.setenv(paths.HOME_ENV, str(tmp_path / "elsewhere"))
    assert paths.data_dir() == tmp_path / "elsewhere" / "data"
    # the maze layouts are package data: a config still names them by their place in the package
    layout = Path(paths.__file__).resolve().parents[1] / "robot" / "mazes" / "paper.json"
    assert paths.portable(layout) == "hexlib/robot/mazes/paper.json" and paths.resolve(paths.portable(layout)) == layout


def _draw(config, seed, checkpoint=None):
    return {"x": np.random.default_rng(seed).random(config["n"])}


def test_fresh_removes_an_experiments_results(tmp_path):
    from hexlib.experiments.tasks import run_tasks

    run_tasks("exp", {"t0": {"n": 2}}, _draw, BUDGETS["smoke"], seed=1, n_jobs=1, root=tmp_path)
    assert paths.remove_results(["exp", "other"], BUDGETS["smoke"], root=tmp_path) == [tmp_path / "results" / "authors" / "exp"]
    assert not (tmp_path / "results" / "authors" / "exp").exists()
