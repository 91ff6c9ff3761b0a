import dataclasses

import numpy as np
import pytest

from hexlib.budget import BUDGETS
from hexlib.experiments.common import Claim, claims_table, count, output_root, run_note, run_tasks, task_seed
from hexlib.storage import load_npz, save_npz

SMOKE = BUDGETS["smoke"]


def _draw(config, seed, checkpoint=None):
    return {"x": np.random.default_rng(seed).random(config["n"])}


def test_paper_results_live_in_data_and_smoke_results_in_build():
    assert output_root(BUDGETS["paper"]).name == "data"
    assert output_root(SMOKE).parts[-2:] == ("build", "smoke")


def test_task_seeds_depend_on_the_key_and_the_seed_only():
    assert task_seed(0, "a") == task_seed(0, "a") != task_seed(0, "b") != task_seed(1, "a")


def test_tasks_resume_and_parallel_equals_serial(tmp_path):
    tasks = {f"t{k}": {"n": 5} for k in range(4)}
    serial = run_tasks("exp", tasks, _draw, SMOKE, seed=7, n_jobs=1, root=tmp_path / "a")
    parallel = run_tasks("exp", tasks, _draw, SMOKE, seed=7, n_jobs=2, root=tmp_path / "b")
    (tmp_path / "b" / "results" / "authors" / "exp" / "t2.npz").unlink()  # as if killed before t2 finished
    resumed = run_tasks("exp", tasks, _draw, SMOKE, seed=7, n_jobs=2, root=tmp_path / "b")
    for key in tasks:
        assert np.array_equal(serial[key]["x"], parallel[key]["x"]) and np.array_equal(serial[key]["x"], resumed[key]["x"])


def test_a_file_from_another_run_is_not_mixed_in(tmp_path):
    tasks = {"t0": {"n": 3}}
    first = run_tasks("exp", tasks, _draw, SMOKE, seed=1, n_jobs=1, root=tmp_path)
    path = tmp_path / "results" / "authors" / "exp" / "t0.npz"
    meta, arrays = load_npz(path)
    save_npz(path, {**meta, "seed": 99}, x=arrays["x"] + 1)  # written by another seed
    with pytest.warns(UserWarning, match="another run.*seed"):
        again = run_tasks("exp", tasks, _draw, SMOKE, seed=1, n_jobs=1, root=tmp_path)
    assert np.array_equal(first["t0"]["x"], again["t0"]["x"])
    path.write_bytes(b"garbage")
    with pytest.warns(UserWarning, match="t0.npz is corrupt") as caught:
        run_tasks("exp", tasks, _draw, SMOKE, seed=1, n_jobs=1, root=tmp_path)
    says = str(caught[0].message)
    assert says.endswith("recomputing it") and "delete it" not in says  # says what happens, once


def test_claims_table_says_whether_each_holds():
    text = claims_table([Claim(1, "p", "m", True, "nb"), Claim(2, "q", "n", False, "nb")])
    assert "Claim 1 [holds]" in text and "Claim 2 [does NOT hold]" in text


def _quadratic_step(opt, i):
    x = opt.ask()
    y = float(np.sum((x - 0.3) ** 2))
    opt.tell(x, y)
    return {"X": x, "y": y}


class _Killed(Exception):
    pass


def test_a_loop_killed_mid_way_resumes_to_the_uninterrupted_result(tmp_path):
    from hexlib.bo import BayesOpt
    from hexlib.experiments.common import Checkpoint, resumable_loop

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


def test_a_run_note_gives_short_times_and_the_budgets_own_folder():
    note = run_note("01_bo_walk", SMOKE, 0.1312)
    assert note.startswith("0.13 s; results in build/smoke/results/authors/01_bo_walk/")
    assert run_note("01_bo_walk", BUDGETS["paper"], 142.3).startswith("142 s; results in data/results/authors/01_bo_walk/")
    assert count(1, "repetition") == "1 repetition" and count(20, "repetition") == "20 repetitions"


def test_a_result_of_another_profile_or_code_is_never_reused(tmp_path, monkeypatch):
    from hexlib.experiments import common

    tasks = {"t0": {"n": 3}}
    authors = run_tasks("exp", tasks, _draw, SMOKE, seed=1, n_jobs=1, root=tmp_path)
    robot = run_tasks("exp", tasks, _draw, SMOKE, seed=1, n_jobs=1, root=tmp_path, profile="robot")
    assert (tmp_path / "results" / "robot" / "exp" / "t0.npz").exists()  # side by side, never mixed
    assert authors.meta["t0"]["config"]["profile"]["name"] == "authors" and robot.meta["t0"]["config"]["profile"]["name"] == "robot"
    monkeypatch.setattr(common, "code_fingerprint", lambda: "another-simulator")
    with pytest.warns(UserWarning, match="written by another run.*code: file '[0-9a-f]{16}' vs run 'another-simulator'"):
        again = run_tasks("exp", tasks, _draw, SMOKE, seed=1, n_jobs=1, root=tmp_path)
    assert again.meta["t0"]["code"] == "another-simulator"


def test_summaries_come_from_the_tasks_and_loading_them_rewrites_nothing(tmp_path):
    import json

    from hexlib.experiments import parego_fronts

    tiny = dataclasses.replace(SMOKE, parego_reps=1, parego_iters=5, n_initial=3)
    parego_fronts.run(tiny, seed=0, root=tmp_path)
    path = tmp_path / "results" / "authors" / parego_fronts.NAME / "summary.json"
    first, mtime = path.read_text(), path.stat().st_mtime_ns
    tasks = [load_npz(p)[0] for p in path.parent.glob("*_rep00.npz")]
    doc = json.loads(first)["provenance"]
    assert doc["git_commits"] == sorted({m["provenance"]["git_commit"] for m in tasks})
    assert doc["compute_s"] == round(sum(m["wall_time_s"] for m in tasks), 1) and doc["budget"] == "smoke"
    parego_fronts.run(tiny, seed=0, root=tmp_path)  # everything cached
    assert path.read_text() == first and path.stat().st_mtime_ns == mtime


def test_configs_name_files_relative_to_the_repository():
    from hexlib.experiments.common import REPO_DIR, portable, resolve

    assert portable(REPO_DIR / "hexlib" / "robot" / "mazes" / "paper.json") == "hexlib/robot/mazes/paper.json"
    assert resolve("hexlib/robot/mazes/paper.json") == REPO_DIR / "hexlib" / "robot" / "mazes" / "paper.json"
    assert portable("/elsewhere/m.json") == "/elsewhere/m.json" and resolve("/elsewhere/m.json").is_absolute()


def test_fresh_removes_an_experiments_results(tmp_path):
    from hexlib.experiments.common import remove_results

    run_tasks("exp", {"t0": {"n": 2}}, _draw, SMOKE, seed=1, n_jobs=1, root=tmp_path)
    assert remove_results(["exp", "other"], SMOKE, root=tmp_path) == [tmp_path / "results" / "authors" / "exp"]
    assert not (tmp_path / "results" / "authors" / "exp").exists()


def test_a_stale_file_is_named_with_what_differs_briefly():
    from hexlib.experiments.common import _difference

    assert _difference("config", {"iters": 8, "X": list(range(50))}, {"iters": 6, "X": list(range(1, 51))}) == \
        "config: X differs, iters: file 8 vs run 6"
