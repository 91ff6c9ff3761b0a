import numpy as np

from hexlib import render
from hexlib.sim import SETTLE_S


def test_a_still_is_an_rgb_image_of_the_robot():
    img = render.still(size=(120, 160))
    assert img.shape == (120, 160, 3) and img.dtype == np.uint8
    assert img.std() > 5  # not a blank frame


def test_frames_cover_settle_and_walk():
    frames = render.trial_frames("wave", duration=0.3, fps=20, size=(60, 80))
    assert frames.shape == (int(round((SETTLE_S + 0.3) * 20)), 60, 80, 3)
    assert np.abs(frames[-1].astype(int) - frames[0].astype(int)).mean() > 0.1  # the robot moved
