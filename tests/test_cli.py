import importlib.metadata
import json
import re
import subprocess
import sys

import pytest

import hexlib
from hexlib.cli import main

KEYS = {"speed_m_s", "drift_m", "dx_m", "dy_m", "heading_change_rad", "energy_j", "diverged", "divergence", "profile"}


def test_evaluate_prints_the_trials_metrics_as_json(capsys):
    assert main(["evaluate", "--gait", "tripod", "--params", "30", "1.5708", "1", "1", "--duration", "0.5", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert set(out) == KEYS and out["speed_m_s"] > 0 and out["diverged"] is False and out["divergence"] == ""


def test_evaluate_runs_the_authors_profile_unless_told_otherwise(capsys):
    assert main(["evaluate", "--gait", "tripod", "--duration", "0.2", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["profile"] == "authors"
    assert main(["evaluate", "--gait", "tripod", "--duration", "0.2", "--json", "--profile", "robot"]) == 0
    assert json.loads(capsys.readouterr().out)["profile"] == "robot"
    with pytest.raises(SystemExit) as stop:
        main(["evaluate", "--gait", "tripod", "--profile", "vrep"])
    assert stop.value.code == 2 and "invalid choice: 'vrep'" in capsys.readouterr().err


def test_evaluate_on_an_incline(capsys):
    assert main(["evaluate", "--gait", "ripple", "--incline", "10", "--duration", "0.3", "--json"]) == 0
    assert set(json.loads(capsys.readouterr().out)) == KEYS


def test_model_info(capsys):
    assert main(["model-info", "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert info["n_actuators"] == 12 and info["timestep_s"] == 0.001
    assert {"mass_kg", "length_m", "width_m"} <= set(info)


@pytest.mark.parametrize("argv", [
    ["evaluate", "--gait", "trot"],
    ["evaluate", "--gait", "tripod", "--params", "70", "1", "1", "1"],
    ["evaluate", "--gait", "tripod", "--params", "30", "1"],
    ["evaluate", "--gait", "tripod", "--params", "30", "-inf", "1", "1"],
    ["evaluate", "--gait", "tripod", "--params", "30", "-nan", "1", "1"],
    ["evaluate", "--gait", "tripod", "--incline", "45"],
    ["evaluate", "--gait", "tripod", "--duration", "abc"],
    ["reproduce", "--only", ","],
    ["reproduce", "--only", ""],
    ["reproduce", "--only", "00,99"],
    ["reproduce", "--only", "0"],
    ["reproduce", "--budget", "huge"],
    ["reproduce", "--cluster", "bogus", "--only", "00"],
    ["reproduce", "--cluster", "tcp://host:port", "--only", "00"],
    ["video", "--gait", "tripod", "-o", "x.txt"],
    ["video", "--gait", "tripod", "-o", "x.mp4", "--fps", "0"],
    ["video", "--gait", "tripod", "-o", "x.mp4", "--fps", "100000"],
    ["fly"],
], ids=" ".join)
def test_bad_arguments_give_one_line_and_status_2(argv, tmp_path):
    proc = subprocess.run([sys.executable, "-m", "hexlib", *argv], capture_output=True, text=True, cwd=tmp_path)
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "error" in lines[0]
    assert list(tmp_path.iterdir()) == []  # nothing written


def test_a_video_needs_an_existing_folder_and_a_file_name(tmp_path):
    (tmp_path / "taken.mp4").mkdir()
    for output, says in ((tmp_path / "missing" / "x.mp4", "folder .* does not exist"),
                         (tmp_path, "is a folder"),
                         (tmp_path / "taken.mp4", "is a folder"),
                         (tmp_path / "taken.mp4" / "sub" / "x.mp4", "does not exist")):
        proc = subprocess.run([sys.executable, "-m", "hexlib", "video", "--gait", "tripod", "-o", str(output)],
                              capture_output=True, text=True)
        assert proc.returncode == 2 and len(proc.stderr.strip().splitlines()) == 1, proc.stderr
        assert re.search(says, proc.stderr), proc.stderr
    assert not (tmp_path / "missing").exists()  # the folder is not created behind the user's back


def test_version_is_the_packages_one():
    for argv in (["-m", "hexlib", "--version"], ["-c", "from hexlib.cli import main; main()", "--version"]):
        proc = subprocess.run([sys.executable, *argv], capture_output=True, text=True)
        assert proc.returncode == 0 and proc.stdout.strip() == f"hexlib {hexlib.__version__}"
    assert importlib.metadata.version("hexlib") == hexlib.__version__


def test_report_has_a_help_of_its_own():
    proc = subprocess.run([sys.executable, "-m", "hexlib.report", "--help"], capture_output=True, text=True)
    assert proc.returncode == 0 and proc.stdout.startswith("usage:") and "| # |" not in proc.stdout


def test_video_writes_an_mp4(tmp_path, capsys):
    out = tmp_path / "tripod.mp4"
    assert main(["video", "--gait", "tripod", "--duration", "0.2", "--fps", "10", "-o", str(out)]) == 0
    assert out.read_bytes()[4:8] == b"ftyp"  # an MP4 container
