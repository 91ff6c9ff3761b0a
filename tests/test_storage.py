import shutil
from pathlib import Path

import numpy as np
import pytest

import hexlib
from hexlib.storage import ResultFileError, code_fingerprint, git_commit, load_json, load_npz, provenance, save_json, save_npz


def test_round_trip_without_pickle(tmp_path):
    path = save_npz(tmp_path / "r.npz", {"seed": 3, "budget": "smoke"}, x=np.arange(6.0).reshape(2, 3),
                    names=np.array(["a", "b"]))
    meta, arrays = load_npz(path)
    assert meta == {"seed": 3, "budget": "smoke"}
    np.testing.assert_array_equal(arrays["x"], np.arange(6.0).reshape(2, 3))
    assert list(arrays["names"]) == ["a", "b"]


def test_metadata_is_stored_as_utf8_and_files_written_before_still_read(tmp_path):
    """Four bytes a character as a numpy string, one as UTF-8 (compressed too): a results file with a long
    configuration stays small; a file of the old layout (metadata a numpy string, uncompressed) still loads."""
    meta = {"config": {"note": "θ → Δx " * 5000}, "seed": 3}
    save_npz(tmp_path / "new.npz", meta, x=np.arange(4.0))
    with np.load(tmp_path / "new.npz", allow_pickle=False) as z:
        assert z["__meta__"].dtype == np.uint8
    np.savez(tmp_path / "old.npz", __meta__=np.array(__import__("json").dumps(meta, sort_keys=True)), x=np.arange(4.0))
    for name in ("new.npz", "old.npz"):
        back, arrays = load_npz(tmp_path / name)
        assert back == meta and np.array_equal(arrays["x"], np.arange(4.0))
    assert (tmp_path / "new.npz").stat().st_size < (tmp_path / "old.npz").stat().st_size / 20


def test_object_arrays_are_refused(tmp_path):
    with pytest.raises(ValueError, match="dtype object"):
        save_npz(tmp_path / "r.npz", {}, bad=np.array([{"a": 1}], dtype=object))


@pytest.mark.parametrize("content", [b"", b"PK\x03\x04 not really a zip", b"\x93NUMPY garbage"])
def test_a_corrupt_file_names_itself(tmp_path, content):
    path = tmp_path / "broken.npz"
    path.write_bytes(content)
    with pytest.raises(ResultFileError, match="broken.npz"):
        load_npz(path)


def test_a_truncated_file_names_itself(tmp_path):
    path = save_npz(tmp_path / "t.npz", {"k": 1}, x=np.random.default_rng(0).random(10_000))
    path.write_bytes(path.read_bytes()[:5000])
    with pytest.raises(ResultFileError, match="t.npz.*corrupt or truncated"):
        load_npz(path)


def test_writes_leave_no_temporary_files(tmp_path):
    save_npz(tmp_path / "a.npz", {}, x=np.zeros(3))
    save_json(tmp_path / "s.json", {"v": np.float64(1.5), "a": np.arange(2)})
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.npz", "s.json"]
    assert load_json(tmp_path / "s.json") == {"v": 1.5, "a": [0, 1]}


def test_provenance_names_the_versions():
    p = provenance(seed=1)
    assert {"hexlib", "mujoco", "numpy", "git_commit", "seed"} <= set(p)


def test_result_files_get_ordinary_permissions(tmp_path):
    import os
    import stat

    path = save_npz(tmp_path / "p.npz", {}, x=np.zeros(2))
    umask = os.umask(0)
    os.umask(umask)
    assert stat.S_IMODE(path.stat().st_mode) == 0o666 & ~umask


def test_the_fingerprint_follows_the_code_that_computes_results(tmp_path):
    package = tmp_path / "hexlib"
    shutil.copytree(Path(hexlib.__file__).parent, package, ignore=shutil.ignore_patterns("__pycache__"))
    (tmp_path / "environment.lock").write_text("numpy==1\n")
    base = code_fingerprint(package)
    assert base == code_fingerprint(package)
    for presentation in ("report/docs.py", "site.py", "claims_file.py", "readout.py", "cli.py", "bench/sim.py",
                         "experiments/registry.py"):
        (package / presentation).write_text((package / presentation).read_text() + "\n# a comment\n")
        assert code_fingerprint(package) == base, presentation
    sim = package / "sim.py"
    documented = sim.read_text().replace('"""', '"""A docstring edit. ', 1) + "\n# a comment\n"
    sim.write_text(documented)
    assert code_fingerprint(package) == base  # docstrings and comments compute nothing
    sim.write_text(documented + "SOMETHING = 1\n")
    assert code_fingerprint(package) != base
    for computing in ("robot/mazes/paper.json", "robot/assets/hexapod.xml", "robot/assets/vrep_walker.json",
                      "../environment.lock"):
        before = code_fingerprint(package)
        (package / computing).write_text((package / computing).read_text() + "\n ")
        assert code_fingerprint(package) != before, computing


def test_a_modules_fingerprint_holds_both_bodies_model_files_but_no_maze_layout(tmp_path):
    from hexlib.storage import module_fingerprint

    package = tmp_path / "hexlib"
    shutil.copytree(Path(hexlib.__file__).parent, package, ignore=shutil.ignore_patterns("__pycache__"))
    for model_file, changes in (("robot/assets/vrep_walker.json", True), ("robot/assets/hexapod.xml", True),
                                ("robot/mazes/paper.json", False)):
        before = module_fingerprint("hexlib.sim", package)
        (package / model_file).write_text((package / model_file).read_text() + "\n ")
        assert (module_fingerprint("hexlib.sim", package) != before) is changes, model_file


def test_only_changed_code_makes_a_commit_dirty(tmp_path):
    import subprocess

    def git(*args):
        subprocess.run(["git", *args], cwd=tmp_path, check=True, capture_output=True)

    for path in ("hexlib/sim.py", "data/results/r.json", "README.md", "environment.lock"):
        (tmp_path / path).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / path).write_text("x\n")
    git("init", "-q")
    git("add", "-A")
    git("-c", "user.name=t", "-c", "user.email=t@t", "commit", "-qm", "c")
    clean = git_commit(tmp_path)
    assert len(clean) == 40
    (tmp_path / "data/results/r.json").unlink()  # reproduce --fresh deleting a committed result
    (tmp_path / "README.md").write_text("edited\n")
    assert git_commit(tmp_path) == clean
    for code in ("hexlib/sim.py", "environment.lock"):
        (tmp_path / code).write_text("changed\n")
        assert git_commit(tmp_path) == clean + "-dirty", code
        git("checkout", "--", code)


def test_save_bytes_replaces_a_file_whole_and_leaves_no_temporary(tmp_path):
    from hexlib.storage import save_bytes

    path = save_bytes(tmp_path / "fig.png", b"old")
    save_bytes(path, b"new image")
    assert path.read_bytes() == b"new image" and [p.name for p in tmp_path.iterdir()] == ["fig.png"]
