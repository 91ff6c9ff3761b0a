import numpy as np

from hexlib import walking
from hexlib.profiles import AUTHORS, ROBOT
from hexlib.robot import Scene


def test_walking_primitives_is_deterministic_and_detects_wall_contact():
    scene = Scene("maze")
    seq = np.array([[40.0, 1.2, 1.0, 1.0]] * 3)
    one = walking.walk(scene, lambda k, pose: seq[k] if k < len(seq) else None, ROBOT, 1.0)
    two = walking.walk(scene, lambda k, pose: seq[k] if k < len(seq) else None, ROBOT, 1.0)
    assert np.array_equal(one.path, two.path) and one.poses.shape == (4, 3)
    assert one.poses[-1, 0] > 0.02 and not one.wall_contact  # about 3 x 9 mm east, inside the corridor
    backwards = walking.walk(scene, lambda k, pose: [40.0, -1.2, 1.0, 1.0] if k < 3 else None, ROBOT, 1.0)
    assert backwards.wall_contact  # the back wall is 15 mm behind the start


def test_a_replay_can_stop_after_the_first_primitives():
    seq = np.array([[40.0, 1.2, 1.0, 1.0]] * 3)
    whole = walking.replay(Scene("maze"), seq, AUTHORS, 1.0, fps=5)
    first = walking.replay(Scene("maze"), seq, AUTHORS, 1.0, fps=5, max_primitives=1)
    assert len(first) < len(whole) / 2 and np.array_equal(first, whole[:len(first)])


def test_an_empty_plan_walks_nothing_and_still_shows_the_robot():
    w = walking.walk(Scene("maze"), lambda k, pose: None, AUTHORS, 1.0, render_fps=10, size=(60, 80))
    assert len(w.params) == 0 and w.poses.shape == (1, 3) and w.frames.shape == (1, 60, 80, 3)


def test_one_primitive_walked_is_the_trial_the_model_was_trained_on():
    """On the micro body a primitive walks the controls ``mujoco.rollout`` applies in a trial, every physics step
    (the scene robot's 5 ms law cadence once held them for 5 of the micro body's 1 ms steps: 2.3 mm and 6° off
    of the trial in 1 s)."""
    import mujoco
    from mujoco import rollout

    from hexlib.sim import initial_state, trial_controls
    from hexlib.robot.scene import build_model

    theta = np.array([40.0, 1.2, 1.0, 0.6])
    w = walking.walk(Scene("flat"), lambda k, pose: theta if k < 1 else None, ROBOT, 1.0)
    model = build_model(Scene("flat"), ROBOT.contact, ROBOT.body)
    controls, _ = trial_controls(walking.GAIT, theta[None], model, 1.0, ROBOT)
    state, _ = rollout.rollout(model, mujoco.MjData(model), initial_state(model, ROBOT)[None], controls)
    # one sequence of mj_step on one model in one process: equal up to rounding, far inside the 2.3 mm a wrong
    # control cadence moves the robot
    np.testing.assert_allclose(w.poses[-1][:2], state[0, -1, 1:3], rtol=0, atol=1e-9)
