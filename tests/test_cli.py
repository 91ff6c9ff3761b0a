import importlib.metadata
import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

import hexlib
from hexlib.cli import main

KEYS = {"gait", "params", "duration_s", "incline_deg", "speed_m_s", "drift_m", "dx_m", "dy_m", "heading_change_rad",
        "energy_j", "diverged", "divergence", "profile", "authors_energy_j", "scale"}
COMMANDS = ("evaluate", "model-info", "video", "reproduce")


def test_evaluate_prints_the_trials_metrics_as_json(capsys):
    assert main(["evaluate", "--gait", "tripod", "--params", "30", "1.5708", "1", "1", "--duration", "0.5", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert set(out) == KEYS and out["speed_m_s"] > 0 and out["diverged"] is False and out["divergence"] == ""
    assert out["params"] == {"omega_rad_s": 30.0, "phase_vh_rad": 1.5708, "amp_left": 1.0, "amp_right": 1.0}
    assert out["gait"] == "tripod" and out["duration_s"] == 0.5 and out["incline_deg"] is None


def test_evaluate_prints_theta_and_the_trial_in_readable_units(capsys):
    assert main(["evaluate", "--gait", "tripod", "--duration", "0.5", "--json"]) == 0
    si = json.loads(capsys.readouterr().out)
    assert main(["evaluate", "--gait", "tripod", "--duration", "0.5"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0] == "tripod, authors profile, 0.5 s on flat ground"
    assert lines[1] == "θ = [ω 30 rad/s, X 1.571 rad, R_l 1, R_r 1]"  # the gait's defaults, as --help states
    shown = dict(line.strip().split("  ", 1) for line in lines[2:])
    assert shown["speed"] == f"{1e3 * si['speed_m_s']:.2f} mm/s"
    assert shown["energy"] == f"{si['energy_j']:.3f} J (of the scene)" and shown["heading change"].endswith("° (+ = left turn)")
    assert "e-0" not in "".join(lines)  # no raw SI exponents


def test_help_states_each_gaits_default_parameters():
    from hexlib.gaits import GAITS

    for command in ("evaluate", "video"):
        out = subprocess.run([sys.executable, "-m", "hexlib", command, "--help"], capture_output=True, text=True).stdout
        for name, gait in GAITS.items():
            assert re.search(rf"^  {re.escape(name)} +θ = \[ω {gait.omega_rad_s:.4g} rad/s, X {gait.phase_vh_rad:.4g} rad, "
                             r"R_l 1, R_r 1\]$", out, re.M), (command, name)
        assert re.search(r"^  free +θ = \[ω 30 rad/s, X 1.571 rad, g_FL 0 rad, g_ML 3.142 rad", out, re.M)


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


@pytest.mark.parametrize("profile, timestep_s, mass_kg", [("robot", 0.001, (1e-4, 1e-3)), ("authors", 0.005, (10, 10.5))])
def test_model_info(capsys, profile, timestep_s, mass_kg):
    assert main(["model-info", "--json", "--profile", profile]) == 0
    info = json.loads(capsys.readouterr().out)
    assert info["n_actuators"] == 12 and info["timestep_s"] == timestep_s
    assert {"mass_kg", "length_m", "width_m"} <= set(info) and mass_kg[0] < info["mass_kg"] < mass_kg[1]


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
    # One prefix style, argparse's, also for hexlib's own checks inside a command (e.g. ω out of bounds).
    prefix = f"hexlib {argv[0]}: error: " if argv[0] in COMMANDS else "hexlib: error: "
    assert len(lines) == 1 and lines[0].startswith(prefix), lines
    assert list(tmp_path.iterdir()) == []  # nothing written


def test_a_video_needs_an_existing_folder_and_a_file_name(tmp_path):
    import time

    (tmp_path / "taken.mp4").mkdir()
    cases = [(tmp_path / "missing" / "x.mp4", "folder .* does not exist"),
             (tmp_path, "is a folder"),
             (tmp_path / "taken.mp4", "is a folder"),
             (tmp_path / "taken.mp4" / "sub" / "x.mp4", "does not exist")]
    # Folders that refuse a new file even to root (os.access says yes there): found out before rendering.
    cases += [(Path(p), "cannot be written") for p in ("/proc/x.mp4", "/sys/x.mp4") if Path(p).parent.is_dir()]
    for output, says in cases:
        start = time.monotonic()
        proc = subprocess.run([sys.executable, "-m", "hexlib", "video", "--gait", "tripod", "-o", str(output)],
                              capture_output=True, text=True)
        assert proc.returncode == 2 and len(proc.stderr.strip().splitlines()) == 1, proc.stderr
        assert re.search(says, proc.stderr) and "rendering" not in proc.stderr, proc.stderr
        assert time.monotonic() - start < 5, output
    assert not (tmp_path / "missing").exists()  # the folder is not created behind the user's back


def test_checking_a_video_path_leaves_nothing_behind_and_keeps_a_file_that_was_there(tmp_path):
    from hexlib.render import check_video_path

    assert check_video_path(tmp_path / "new.mp4") == tmp_path / "new.mp4" and not (tmp_path / "new.mp4").exists()
    (tmp_path / "old.mp4").write_bytes(b"kept")
    check_video_path(tmp_path / "old.mp4")
    assert (tmp_path / "old.mp4").read_bytes() == b"kept"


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
