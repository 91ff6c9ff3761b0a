import numpy as np
import pytest

from hexlib import explorer
from hexlib.gaits import default_params


def test_widgets_are_shown_only_where_a_jupyter_server_started_the_kernel(monkeypatch):
    monkeypatch.delenv(explorer.SESSION_ENV, raising=False)
    assert not explorer.front_end_shows_widgets()  # papermill, nbval, a plain python
    monkeypatch.setenv(explorer.SESSION_ENV, "00_robot_and_cpg.ipynb")
    assert explorer.front_end_shows_widgets()


def test_without_a_front_end_one_example_shows_its_theta_numbers_and_path(monkeypatch):
    shown = []
    monkeypatch.setattr("IPython.display.display", lambda *objs: shown.extend(objs))
    explorer.explore("ripple", duration=0.3, interactive=False)
    text, image = shown
    assert text.data.splitlines()[:2] == ["ripple, authors profile, 0.3 s on flat ground",
                                         "θ = [ω 25 rad/s, X 1.571 rad, R_l 1, R_r 1]"]
    assert " mm/s" in text.data and "heading change" in text.data and "J (of the scene)" in text.data
    assert image.data[:8] == b"\x89PNG\r\n\x1a\n"


class _Trials:
    """Records what the explorer would show instead of running trials."""

    def __init__(self, monkeypatch):
        self.runs = []
        monkeypatch.setattr(explorer, "_shown", self)

    def __call__(self, gait, params, profile, duration, video):
        self.runs.append((gait, tuple(np.round(params, 4)), profile, video))
        return []


def test_each_change_runs_one_trial_and_a_new_gait_starts_from_its_defaults(monkeypatch):
    trials = _Trials(monkeypatch)
    ex = explorer._Explorer("tripod", default_params("tripod"), "authors", 1.0, video=False)
    assert trials.runs == [("tripod", (30.0, 1.5708, 1.0, 1.0), "authors", False)]
    ex.gait.value = "four-two"
    assert trials.runs[1:] == [("four-two", (35.0, 1.9025, 1.0, 1.0), "authors", False)]  # one trial, not four
    ex.sliders[0].value = 12.5
    ex.profile.value = "robot"
    ex.video.value = True
    assert trials.runs[2:] == [("four-two", (12.5, 1.9025, 1.0, 1.0), "authors", False),
                               ("four-two", (12.5, 1.9025, 1.0, 1.0), "robot", False),
                               ("four-two", (12.5, 1.9025, 1.0, 1.0), "robot", True)]
    assert [s.description for s in ex.sliders] == ["ω (rad/s)", "X (rad)", "R_l", "R_r"]
    assert [(s.min, s.max) for s in ex.sliders] == [(1.0, 60.0), (-np.pi, np.pi), (0.0, 1.0), (0.0, 1.0)]
    assert not any(s.continuous_update for s in ex.sliders)  # a trial when the slider is let go, not while dragged


def test_a_bad_starting_theta_is_refused_by_name():
    with pytest.raises(ValueError, match="omega_rad_s must be a finite number in"):
        explorer.explore("tripod", params=[70, 1, 1, 1], interactive=False)


def test_the_video_is_an_inline_mp4_of_the_trial():
    html = explorer._video_html("tripod", default_params("tripod"), "robot", 0.2)
    assert "<video" in html and "data:video/mp4;base64," in html
