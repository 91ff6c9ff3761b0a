import dataclasses

import numpy as np
import pytest

from hexlib.budget import BUDGETS
from hexlib.experiments import maze, primitive_model as pm

TINY = dataclasses.replace(BUDGETS["smoke"], curve_reps=2, curve_iters=20, curve_reach_samples=16, n_initial=8,
                           n_shooting=300, model_fit_points=40, n_mazes=1, plan_candidates=300)


@pytest.fixture(scope="module")
def root(tmp_path_factory):
    return tmp_path_factory.mktemp("prim")


def test_the_comparison_uses_each_repetitions_own_data(root):
    r = pm.run(pm.EXPERIMENT.context(TINY, seed=0, root=root))
    assert r.targets.shape == (25, 2) and r.reached["cbo"].shape == r.reached["prim"].shape == (2, 25, 2)
    assert r.cv["mean"].shape == r.cv["observed"].shape == (r.n_train, 3)
    assert np.all(r.cv["std"] > 0)
    claim = pm.claims(r)[0]
    ratio = np.median(r.errors("prim")) / np.median(r.errors("cbo"))
    assert f"ratio {ratio:.2f}" in claim.measured and np.isclose(claim.criteria[0].statistic, ratio)
    low, high = claim.criteria[0].interval
    assert low <= ratio <= high and claim.verdict == ("holds" if high < 1 else "fails" if low > 1 else "undecided")


def test_maze_experiment_runs_and_reports_both_executions(root):
    r = maze.run(maze.EXPERIMENT.context(TINY, seed=0, root=root))
    assert set(r.mazes) == {"paper", "paper_rep00", "paper_rep01", "gen00"}  # a realisation per repetition of 05
    for m in r.mazes.values():
        assert m["open_poses"].shape[0] == len(m["plan_params"]) + 1
        assert m["closed_path"].shape[1] == 2
        assert str(m["closed_why"]) and str(m["plan_why"])  # every plan and walk says why it stopped
    assert 0.0 <= r.success_rate("closed") <= 1.0
    (test,) = maze.claims(r)[0].criteria
    k = sum(bool(r.mazes[m]["open_success"]) for m in ("paper_rep00", "paper_rep01"))
    assert test.n == 2 and test.statistic == k / 2 and "exact binomial" in test.method
