import json
import subprocess
import sys

import pytest

from hexlib.cli import main

KEYS = {"speed_m_s", "drift_m", "dx_m", "dy_m", "heading_change_rad", "energy_j", "diverged", "divergence", "profile"}


def test_evaluate_prints_the_trials_metrics_as_json(capsys):
    assert main(["evaluate", "--gait", "tripod", "--params", "30", "1.5708", "1", "1", "--duration", "0.5", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert set(out) == KEYS and out["speed_m_s"] > 0 and out["diverged"] is False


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
    ["evaluate", "--gait", "tripod", "--incline", "45"],
    ["evaluate", "--gait", "tripod", "--duration", "abc"],
    ["fly"],
])
def test_bad_arguments_give_one_line_and_status_2(argv):
    proc = subprocess.run([sys.executable, "-m", "hexlib", *argv], capture_output=True, text=True)
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "error" in lines[0]


def test_video_writes_an_mp4(tmp_path, capsys):
    out = tmp_path / "tripod.mp4"
    assert main(["video", "--gait", "tripod", "--duration", "0.2", "--fps", "10", "-o", str(out)]) == 0
    assert out.read_bytes()[4:8] == b"ftyp"  # an MP4 container
