import dataclasses
import re

import numpy as np
import pytest

from hexlib.bo import ContextualBO
from hexlib.budget import BUDGETS
from hexlib.experiments import incline_cbo as ic
from hexlib.profiles import AUTHORS

TINY = dataclasses.replace(BUDGETS["smoke"], incline_reps=2, incline_train_iters=15, incline_transfer_iters=4,
                           incline_angles_deg=(8.0, 12.0, 20.0), incline_bo_angles_deg=(12.0,), n_initial=5)


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    root = tmp_path_factory.mktemp("incline")
    return ic.run(ic.EXPERIMENT.context(TINY, seed=0, root=root)), root


def test_shapes_and_params(run):
    r, _ = run
    assert r.train["X"].shape == (2, 15, 3) and r.rec_X.shape == (2, 3, 3)
    assert set(r.transfer) == set(ic.TRANSFER_ANGLES_DEG) and r.transfer[12.0].shape == (2, 4)
    np.testing.assert_array_equal(ic.tripod_params([30, 1.0, 0.7]), [30, 1.0, 0.7, 0.7])


def test_recommendation_at_an_unseen_incline_is_inside_the_bounds_and_beats_random(run):
    r, _ = run
    assert np.all((r.rec_X >= ic.BOUNDS[:, 0]) & (r.rec_X <= ic.BOUNDS[:, 1]))
    rng = np.random.default_rng(1)
    random_speed = np.mean([ic.uphill_speed(rng.uniform(ic.BOUNDS[:, 0], ic.BOUNDS[:, 1]), 8.0, r.provenance.trial_s,
                                             AUTHORS)[0]
                            for _ in range(16)])
    assert np.median(r.rec_objective[:, 0]) > random_speed  # 8 degrees: between training inclines, never tried


def test_warm_start_knows_the_training_data(run):
    r, _ = run
    cbo = ContextualBO(ic.BOUNDS, ic.CONTEXT_BOUNDS_DEG, seed=0)
    cbo.tell_many(r.train["X"][0], r.train["C"][0][:, None], -r.train["objective"][0])
    assert cbo.n_observations == 15


def test_resume_gives_identical_results(run):
    r, root = run
    for f in (root / "results" / "authors" / ic.NAME).glob("transfer_20deg_*.npz"):
        f.unlink()
    again = ic.run(ic.EXPERIMENT.context(TINY, seed=0, root=root))
    for a in r.transfer:
        assert np.array_equal(r.transfer[a], again.transfer[a])
    assert np.array_equal(r.rec_objective, again.rec_objective)


def test_claim_is_computed_from_the_data_as_margins_in_mm_per_s(run):
    r, _ = run
    claim = ic.claims(r)[0]
    bo = np.median(ic.bo_rep_best(r, 12.0))
    assert f"12°: cBO {1e3 * r.rec_median(12.0):.2f} [" in claim.measured and f"BO alone {1e3 * bo:.2f} [" in claim.measured
    inter = claim.criteria[0]
    assert inter.unit == "m/s" and inter.region == (0.0, np.inf) and inter.denominator is None  # no division
    assert np.isclose(inter.statistic, r.rec_median(12.0) - ic.INTERPOLATION_RATIO * bo)
    outside = claim.criteria[1]
    assert np.isclose(outside.statistic, min(r.rec_median(a) - ic.GENERALISATION_RATIO * np.median(ic.bo_rep_best(r, a))
                                             for a in (20.0,)))
    assert [t.name.split(":")[0] for t in claim.criteria[-2:]] == ["12°", "20°"]  # transfer, per new incline


def test_where_neither_climbs_the_claim_says_so_instead_of_dividing_by_a_speed_near_zero(run):
    r, _ = run
    downhill = dataclasses.replace(r, rec_objective=-np.abs(r.rec_objective) - 1e-3,
                                   bo={a: -np.abs(v) - 1e-3 for a, v in r.bo.items()})
    claim = ic.claims(downhill)[0]
    assert "20°: cBO" in claim.measured and "neither climbs" in claim.measured
    assert not re.search(r"\(-?\d+% \[", claim.measured)  # no ratio to BO alone's speed where it does not climb


def test_claim_5_cannot_hold_without_a_comparison_between_the_training_inclines(run):
    r, _ = run
    keep = [k for k, a in enumerate(r.angles_deg) if a != 12.0]  # the recommendation never asked at 12°
    only_outside = dataclasses.replace(r, angles_deg=r.angles_deg[keep], rec_objective=r.rec_objective[:, keep],
                                       rec_X=r.rec_X[:, keep], bo={12.0: r.bo[12.0], 20.0: r.bo[12.0]})
    (claim,) = ic.claims(only_outside)
    assert claim.verdict != "holds" and "no comparison between 5° and 15°" in claim.measured
