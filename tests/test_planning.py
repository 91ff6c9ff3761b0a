import numpy as np

from hexlib.planning import Library, chain, compose, distance_field, path_hits_walls, plan, segment_distance


def test_compose_applies_a_step_in_the_frame_where_the_last_one_ended():
    np.testing.assert_allclose(compose([1.0, 2.0, np.pi / 2], [1.0, 0.0, 0.1]), [1.0, 3.0, np.pi / 2 + 0.1], atol=1e-12)
    # four forward steps with a quarter turn each come back to the start
    poses = chain([0, 0, 0], np.tile([1.0, 0.0, np.pi / 2], (4, 1)))
    assert poses.shape == (5, 3)
    np.testing.assert_allclose(poses[-1], [0, 0, 2 * np.pi], atol=1e-12)
    np.testing.assert_allclose(poses[2, :2], [1.0, 1.0], atol=1e-12)


def test_chain_broadcasts_over_many_sequences():
    deltas = np.random.default_rng(0).normal(size=(7, 5, 3))
    many = chain([0.1, 0.2, 0.3], deltas)
    one = chain([0.1, 0.2, 0.3], deltas[3])
    np.testing.assert_allclose(many[3], one)


def test_segment_distance_on_hand_made_cases():
    assert segment_distance([0, 0], [2, 0], [1, -1], [1, 1]) == 0.0         # crossing
    assert np.isclose(segment_distance([0, 0], [2, 0], [0, 1], [2, 1]), 1.0)  # parallel
    assert np.isclose(segment_distance([0, 0], [1, 0], [2, 1], [3, 1]), np.hypot(1, 1))  # end to end
    assert np.isclose(segment_distance([0, 0], [1, 0], [0.5, 0.2], [0.5, 3]), 0.2)        # T, not touching


def test_wall_crossing_detection():
    walls = np.array([[0.0, 1.0, 4.0, 1.0]])  # a wall along y = 1
    through = np.array([[1.0, 0.0], [1.0, 2.0]])
    beside = np.array([[0.0, 0.0], [4.0, 0.0]])
    around = np.array([[5.0, 0.0], [5.0, 2.0]])
    assert path_hits_walls(through, walls, 0.1)
    assert not path_hits_walls(beside, walls, 0.5)
    assert path_hits_walls(beside, walls, 1.5)  # too close for that clearance
    assert not path_hits_walls(around, walls, 0.5)
    np.testing.assert_array_equal(path_hits_walls(np.stack([through, beside, around]), walls, 0.5), [True, False, False])


def test_the_planner_goes_around_a_corner():
    # An L corridor: east along y in [-1, 1], then north along x in [3, 5]; goal up north.
    walls = np.array([[-1, -1, 5, -1], [-1, 1, 3, 1], [-1, -1, -1, 1], [5, -1, 5, 6], [3, 1, 3, 6]], dtype=float)
    steps = np.array([[0.5, 0, 0], [0.5, 0, np.pi / 2], [0.5, 0, -np.pi / 2], [0.5, 0, np.pi / 4], [0.5, 0, -np.pi / 4]])
    lib = Library(np.arange(5, dtype=float)[:, None], steps, np.full((5, 3), 0.01))
    goal = np.array([4.0, 4.5])
    p = plan(lib, np.zeros(3), goal, 0.4, walls, clearance=0.3, n_candidates=500, beam=50, max_steps=40, seed=0,
             field=distance_field(walls, goal, 0.3, cell=0.1, margin=0.5))
    assert p.reaches_goal
    assert not path_hits_walls(p.poses[:, :2], walls, 0.3)
    np.testing.assert_allclose(p.poses, chain(np.zeros(3), steps[p.indices]))


def test_with_no_primitive_to_choose_the_plan_is_empty_and_fails_honestly():
    empty = Library(np.zeros((0, 4)), np.zeros((0, 3)), np.zeros((0, 3)))
    walls = np.array([[-0.01, 0.02, 0.05, 0.02]])
    p = plan(empty, np.zeros(3), np.array([0.03, 0.0]), 0.006, walls, clearance=0.005)
    assert len(p.params) == 0 and p.poses.shape == (1, 3) and not p.reaches_goal
    assert p.expected_error_m == 0.03
