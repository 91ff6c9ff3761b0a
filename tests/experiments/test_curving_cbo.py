import dataclasses

import numpy as np
import pytest

from hexlib.bo import ContextualBO
from hexlib.budget import BUDGETS
from hexlib.experiments import curving_cbo as cc
from hexlib.profiles import AUTHORS, ROBOT
from hexlib.gaits import PARAM_BOUNDS
from hexlib.sim import evaluate

TINY = dataclasses.replace(BUDGETS["smoke"], curve_reps=1, curve_iters=30, curve_reach_samples=32, n_initial=10)


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    root = tmp_path_factory.mktemp("curve")
    return cc.run(cc.EXPERIMENT.context(TINY, seed=0, root=root)), root


def test_targets_lie_at_the_radius_at_the_original_angles():
    t = cc.targets(0.004)
    np.testing.assert_allclose(np.hypot(t[:, 0], t[:, 1]), 0.004)
    np.testing.assert_allclose(np.degrees(np.arctan2(t[:, 1], t[:, 0])), [0, 22.5, -22.5, 45, -45])


def test_the_radius_is_the_whole_millimetres_reached_in_every_direction(run):
    authors = cc.authors_radius(AUTHORS)
    assert authors == pytest.approx(0.04)  # the scene robot: 4 scene metres, 40 mm at the real scale
    assert cc.authors_radius(ROBOT) == pytest.approx(4.0 / 1.8 * 0.013)  # 2.2 of the micro robot's 13 mm
    assert cc.radius_from_reach({0.0: 0.0072, 0.4: 0.0061, -0.4: 0.0069}, authors) == 0.006
    assert cc.radius_from_reach({0.0: 0.05, 0.4: 0.041}, authors) == authors  # reached: the authors' radius
    assert cc.radius_from_reach({0.0: 0.00042, 1.0: 0.003}, authors) == 0.0004  # under a millimetre: tenths
    assert cc.radius_from_reach({0.0: 0.0}, authors) == 0.0001  # never zero
    r, _ = run
    assert r.radius_m == cc.radius_from_reach(r.reach_m, r.authors_radius_m)
    assert r.radius_m <= max(1e-4, min(r.reach_m.values())) + 1e-9
    samples = cc.reach_samples(32)
    assert samples.shape == (48, 4) and np.all(samples[32:40, 3] == 1.0) and np.all(samples[40:, 2] == 1.0)  # the corner
    np.testing.assert_allclose(r.context_bounds_m, r.radius_m * cc.CONTEXT_BOUNDS_RADII)


def test_the_reach_search_only_adds_to_the_scan_and_is_recorded(run):
    r, _ = run
    assert set(r.scan_reach_m) == set(r.reach_m)
    assert all(r.reach_m[a] >= r.scan_reach_m[a] for a in r.reach_m)
    s = cc.summary(r)
    assert s["scan_reach_m"].keys() == s["reach_m"].keys()


def test_the_reach_search_climbs_to_the_far_end_of_a_direction_the_scan_barely_sampled(monkeypatch):
    """A made-up robot whose final direction is set by R_r − R_l and distance by ω: the scan's θ are chosen
    so that none ends within 5° of ±45° far out; the search from the nearest ones must get there."""
    def fake(P, profile, duration):
        P = np.atleast_2d(P)
        return 1e-3 * P[:, 0] / 10, np.radians(-60.0) * (P[:, 3] - P[:, 2])

    monkeypatch.setattr(cc, "_displacements", fake)
    P = np.array([[w, 1.0, 1.0, r] for w in (5.0, 10.0, 20.0) for r in (1.0, 0.6, 0.4)] + [[2.0, 1.0, 0.0, 0.75]])
    dist, ang = fake(P, None, 1.0)
    scan = cc._farthest(dist, ang, np.radians(5.0))[-np.pi / 4]
    assert scan == pytest.approx(2e-4)  # only the slow θ turns that far
    Q, d2, a2 = cc.refine_reach(P, dist, ang, generations=12, seed=0, profile=None, duration=1.0)
    assert len(Q) == len(P) + 5 * cc.REFINE_STARTS * (1 + 12 * cc.REFINE_OFFSPRING)  # the mirrors, then 12 generations
    np.testing.assert_array_equal(Q[len(P):len(P) + 2], [[20, 1, 1, 1], [10, 1, 1, 1]])  # 0°'s best two, mirrored
    np.testing.assert_array_equal(Q[len(P) + 6:len(P) + 8], [[2, 1, 0.75, 0], [5, 1, 1, 1]])  # +45°: −45°'s best
    found = cc._farthest(d2, a2, np.radians(5.0))
    assert found[-np.pi / 4] > 5 * scan and found[np.pi / 4] > 5 * scan and all(found[a] >= v for a, v in cc._farthest(dist, ang, np.radians(5.0)).items())
    again = cc.refine_reach(P, dist, ang, generations=12, seed=0, profile=None, duration=1.0)
    np.testing.assert_array_equal(again[0], Q)  # deterministic from its seed
    assert cc.refine_generations(2048) == 13 and cc.refine_generations(32) == 1


def test_random_search_gets_the_same_budget_per_target(run):
    r, _ = run
    assert r.random["distance_m"].shape == r.data["distance_m"].shape
    assert r.best_so_far("random").shape == r.best_so_far().shape
    assert "random" in cc.claims(r)[0].measured


def test_every_evaluation_records_what_the_primitives_need(run):
    r, _ = run
    s = r.samples()
    assert s["X"].shape == (30, 4) and s["C"].shape == (30, 2)
    np.testing.assert_allclose(s["distance_m"], np.hypot(s["dx_m"] - s["C"][:, 0], s["dy_m"] - s["C"][:, 1]))
    assert r.best_so_far().shape == (1, 5, 6)


def test_recommendation_at_an_unseen_target_beats_random_parameters(run):
    r, _ = run
    s = r.samples()
    cbo = ContextualBO(PARAM_BOUNDS, r.context_bounds_m, seed=0)
    cbo.tell_many(s["X"], s["C"], s["distance_m"])
    target = r.radius_m * np.array([np.cos(0.2), np.sin(0.2)])  # between two training targets
    x = cbo.recommend(target)
    assert np.all((x >= PARAM_BOUNDS[:, 0]) & (x <= PARAM_BOUNDS[:, 1]))
    error = lambda t: np.hypot(t.dx_m - target[0], t.dy_m - target[1])  # noqa: E731
    rng = np.random.default_rng(0)
    random_error = np.mean([error(evaluate("tripod", rng.uniform(PARAM_BOUNDS[:, 0], PARAM_BOUNDS[:, 1])))
                            for _ in range(16)])
    assert error(evaluate("tripod", x)) < random_error


def test_resume_gives_identical_results(run):
    r, root = run
    (root / "results" / "authors" / cc.NAME / "rep00.npz").unlink()
    again = cc.run(cc.EXPERIMENT.context(TINY, seed=0, root=root))
    assert np.array_equal(r.data["X"], again.data["X"]) and np.array_equal(r.rec["rec_X"], again.rec["rec_X"])
