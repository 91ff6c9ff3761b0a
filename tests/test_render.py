import numpy as np
import pytest

from hexlib import render
from hexlib.profiles import PROFILES
from hexlib.robot.bodies import body


def test_a_still_is_an_rgb_image_of_the_robot():
    img = render.still(size=(120, 160))
    assert img.shape == (120, 160, 3) and img.dtype == np.uint8
    assert img.std() > 5  # not a blank frame


@pytest.mark.parametrize("profile", ["robot", "authors"])
def test_frames_cover_settle_and_walk(profile):
    prof = PROFILES[profile]
    frames = render.trial_frames("wave", duration=0.3, fps=20, size=(60, 80), profile=prof)
    assert frames.shape == (int(round((body(prof.body).settle_s + 0.3) * 20)), 60, 80, 3)
    assert np.abs(frames[-1].astype(int) - frames[0].astype(int)).mean() > 0.1  # the robot moved


def _luminance(img):
    return img.astype(float).mean(axis=-1)


def test_no_dark_marks_float_over_the_floor():
    side = _luminance(render.still(view="side", size=(240, 320)))
    floor = side[120:, 250:]  # below the horizon, right of the robot: bare floor
    assert floor.min() > 0.6 * np.median(floor)
    track = _luminance(render.still(view="track", size=(240, 320)))
    far = track[:80]  # the floor far behind the robot
    assert far.min() > 0.6 * np.median(far)


def test_the_floor_seen_from_above_keeps_its_checker():
    top = _luminance(render.still(view="top", size=(240, 320)))
    floor = np.concatenate([top[:40].ravel(), top[-40:].ravel()])  # above and below the robot
    assert (floor >= 250).mean() < 0.05 and floor.std() > 5  # not washed out: two checker tones


@pytest.mark.parametrize("fps", [0, -1, 241, 100_000, 2.5, True, "30"])
def test_a_frame_rate_outside_the_range_is_refused(fps):
    with pytest.raises(ValueError, match=r"fps must be a whole number in \[1, 240\]"):
        render.trial_frames("tripod", duration=0.1, fps=fps, size=(30, 40))


def test_a_video_path_is_checked_before_rendering_and_nothing_is_created(tmp_path):
    (tmp_path / "dir.mp4").mkdir()
    for path, says in ((tmp_path / "x.txt", "must be an .mp4"), (tmp_path / "dir.mp4", "is a folder"),
                       (tmp_path / "no" / "x.mp4", "does not exist")):
        with pytest.raises(ValueError, match=says):
            render.video(path, "tripod", duration=0.1, fps=10, size=(30, 40))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["dir.mp4"]


def test_the_figure_of_the_bodies_shows_each_profiles_robot_in_every_view():
    import matplotlib

    matplotlib.use("Agg")
    fig = render.figure_bodies((PROFILES["authors"], PROFILES["robot"]), size=(60, 80))
    assert len(fig.axes) == 2 * 3 and all(ax.images for ax in fig.axes)
    texts = " ".join(t.get_text() for ax in fig.axes for t in ax.texts)
    assert "V-REP scene robot" in texts and "micro walker" in texts
