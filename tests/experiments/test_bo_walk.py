import dataclasses
import json

import numpy as np
import pytest

from hexlib.budget import BUDGETS
from hexlib.experiments import bo_walk

TINY = dataclasses.replace(BUDGETS["smoke"], walk_reps=2, walk_iters=6, n_initial=3)


@pytest.fixture(scope="module")
def result(tmp_path_factory):
    root = tmp_path_factory.mktemp("walk")
    return bo_walk.run(bo_walk.EXPERIMENT.context(TINY, seed=0, root=root)), root


def test_every_evaluation_is_kept(result):
    r, _ = result
    assert r.data["bo"]["X"].shape == (4, 2, 6, 4)
    assert r.data["random"]["objective"].shape == (4, 2, 6)
    assert r.provenance.trial_s == 1.0  # the paper's 1 s (the smoke budget caps any longer trial at 1 s)
    np.testing.assert_allclose(r.data["bo"]["objective"],
                               r.data["bo"]["speed_m_s"] - 0.1 * np.abs(r.data["bo"]["dy_m"]) / r.provenance.trial_s)
    assert np.all(np.diff(r.best_so_far("bo"), axis=2) >= 0)


def test_resume_after_an_interruption_gives_the_uninterrupted_result(result, tmp_path):
    full, root = result
    for f in list((root / "results" / "authors" / bo_walk.NAME).glob("bo_*_rep01.npz")):
        f.unlink()  # as if the run was killed before these repetitions finished
    resumed = bo_walk.run(bo_walk.EXPERIMENT.context(TINY, seed=0, root=root))
    for method in bo_walk.METHODS:
        for field, arr in full.data[method].items():
            assert np.array_equal(arr, resumed.data[method][field]), (method, field)


def test_the_summary_holds_provenance_and_claims_computed_from_data(result):
    r, root = result
    doc = json.loads((root / "results" / "authors" / bo_walk.NAME / "summary.json").read_text())
    assert {"hexlib", "mujoco", "numpy", "code", "git_commits", "compute_s", "seed", "budget", "machine"} <= set(doc["provenance"])
    assert doc["profile"] == "authors" and doc["trial_s"] == 1.0
    assert [c["number"] for c in doc["claims"]] == [1, 2]
    best = {g: r.best(g)["objective_m_s"] for g in r.gaits}
    assert doc["ranking"] == sorted(best, key=lambda g: -best[g])
    medians = dict(zip(r.gaits, np.median(r.final_best(), axis=1)))
    assert doc["median_ranking"] == sorted(medians, key=lambda g: -medians[g])
    claim1, claim2 = bo_walk.claims(r)
    ranking = claim2.criteria[0]
    others = max(medians[g] for g in ("tripod", "four-two"))
    assert np.isclose(ranking.statistic, min(medians["wave"], medians["ripple"]) / others)
    assert ranking.interval[0] <= ranking.statistic <= ranking.interval[1] and ranking.n == 2
    for gait in r.gaits:
        assert f"{gait} {1e3 * best[gait]:.1f}" in claim2.measured
    assert doc["claims"][0]["verdict"] == claim1.verdict and doc["claims"][0]["level"] == 0.9


def test_random_search_in_blocks_draws_what_each_repetition_would_draw_alone(result):
    from hexlib.experiments.tasks import task_seed
    from hexlib.gaits import param_bounds

    r, _ = result
    for g, gait in enumerate(r.gaits):
        b = param_bounds(gait)
        for rep in range(2):
            alone = np.random.default_rng(task_seed(0, f"random_{gait}_rep{rep:02d}")).uniform(b[:, 0], b[:, 1], (6, 4))
            assert np.array_equal(r.data["random"]["X"][g, rep], alone)
