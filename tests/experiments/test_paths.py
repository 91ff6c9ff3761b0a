from pathlib import Path

from hexlib.budget import BUDGETS
from hexlib.experiments import paths


def test_paper_results_live_in_data_and_smoke_results_in_build():
    home = paths.home()
    assert paths.output_root(BUDGETS["paper"], home) == paths.clone_root() / "data"
    assert paths.output_root(BUDGETS["smoke"], home).parts[-2:] == ("build", "smoke")
    assert paths.output_root(BUDGETS["decisive"], home).parts[-2:] == ("data", "decisive")


def test_configs_name_files_relative_to_the_repository():
    root = paths.home()
    assert paths.portable(root / "hexlib" / "robot" / "mazes" / "paper.json", root) == "hexlib/robot/mazes/paper.json"
    assert paths.resolve("hexlib/robot/mazes/paper.json", root) == root / "hexlib" / "robot" / "mazes" / "paper.json"
    assert paths.portable("/elsewhere/m.json", root) == "/elsewhere/m.json"
    assert paths.resolve("/elsewhere/m.json", root).is_absolute()


def test_an_installed_copy_writes_under_the_working_directory_or_hexlib_home(tmp_path, monkeypatch):
    from hexlib.experiments.registry import REGISTRY

    monkeypatch.setattr(paths, "clone_root", lambda: None)  # as in site-packages: no clone around the package
    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv(paths.HOME_ENV, raising=False)
    ctx = REGISTRY["01_bo_walk"].context("smoke", profile="authors")
    assert ctx.results_dir == tmp_path / "build" / "smoke" / "results" / "authors" / "01_bo_walk"
    monkeypatch.setenv(paths.HOME_ENV, str(tmp_path / "elsewhere"))
    assert paths.data_dir(paths.home()) == tmp_path / "elsewhere" / "data"
    # the maze layouts are package data: a config still names them by their place in the package
    layout = Path(paths.__file__).resolve().parents[1] / "robot" / "mazes" / "paper.json"
    here = paths.home()
    assert paths.portable(layout, here) == "hexlib/robot/mazes/paper.json"
    assert paths.resolve(paths.portable(layout, here), here) == layout


def test_fresh_removes_result_folders(tmp_path):
    (tmp_path / "results" / "authors" / "exp").mkdir(parents=True)
    (tmp_path / "results" / "authors" / "exp" / "t0.npz").write_bytes(b"")
    gone = paths.remove_results([tmp_path / "results" / "authors" / "exp", tmp_path / "results" / "authors" / "other"])
    assert gone == [tmp_path / "results" / "authors" / "exp"] and not gone[0].exists()
