from types import SimpleNamespace

import pytest

from hexlib.readout import SYMBOLS, params_dict, theta_text, trial_lines
from hexlib.gaits import FREE_PARAM_NAMES, PARAM_NAMES


def _trial(**metrics):
    base = dict(speed_m_s=0.0, drift_m=0.0, dx_m=0.0, dy_m=0.0, heading_change_rad=0.0, energy_j=0.0,
                diverged=False, divergence="")
    return SimpleNamespace(**{**base, **metrics})


def test_a_trial_reads_in_mm_degrees_and_microjoules():
    shown = dict(trial_lines(_trial(speed_m_s=0.002579, drift_m=-1.2e-4, dx_m=0.002579, dy_m=-1.2e-4,
                                    heading_change_rad=0.0226893, energy_j=1.234e-5)))
    assert shown["speed"] == "2.58 mm/s"
    assert shown["drift"] == "-0.120 mm (+ = left)" and shown["displacement"] == "Δx 2.579 mm, Δy -0.120 mm"
    assert shown["heading change"] == "1.3° (+ = left turn)" and shown["energy"] == "12.3 µJ"
    assert shown["diverged"] == "no"
    assert dict(trial_lines(_trial(diverged=True, divergence="fell")))["diverged"] == "yes (fell)"


def test_the_scene_robot_reads_at_the_real_scale_and_in_its_own_joules():
    shown = dict(trial_lines(_trial(speed_m_s=0.0154, dx_m=0.077, dy_m=0.001, energy_j=73.5, scale=100.0)))
    assert shown["speed"] == "15.40 mm/s" and shown["energy"] == "73.500 J (of the scene)"
    assert shown["in the scene"].startswith("1.540 m/s, Δx 7.700 m, Δy 0.100 m")


def test_what_rounds_to_zero_shows_no_minus_sign():
    shown = dict(trial_lines(_trial(drift_m=-2e-7, heading_change_rad=-1e-4)))
    assert shown["drift"].startswith("0.000 mm") and shown["heading change"].startswith("0.0°")


def test_theta_names_every_parameter_with_its_symbol_and_unit():
    assert theta_text("four-two") == "θ = [ω 35 rad/s, X 1.903 rad, R_l 1, R_r 1]"
    assert theta_text("ripple", [12.5, -1, 0.5, 0.75]) == "θ = [ω 12.5 rad/s, X -1 rad, R_l 0.5, R_r 0.75]"
    assert set(SYMBOLS) == set(PARAM_NAMES) | set(FREE_PARAM_NAMES)
    assert theta_text("free").count(" rad") == 1 + 7  # ω in rad/s, X and the six phases in rad
    with pytest.raises(ValueError, match="omega_rad_s must be a finite number in"):
        theta_text("tripod", [70, 1, 1, 1])


def test_params_by_name_keep_full_precision():
    assert params_dict("tripod", [30, 1.5707963267948966, 1, 0.25]) == {
        "omega_rad_s": 30.0, "phase_vh_rad": 1.5707963267948966, "amp_left": 1.0, "amp_right": 0.25}
