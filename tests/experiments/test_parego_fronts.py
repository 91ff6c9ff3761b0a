import dataclasses

import numpy as np
import pytest

from hexlib.budget import BUDGETS
from hexlib.experiments import parego_fronts as pf
from hexlib.experiments.mo_search import energy_to_reach, front

TINY = dataclasses.replace(BUDGETS["smoke"], parego_reps=1, parego_iters=6, n_initial=3)


@pytest.fixture(scope="module")
def result(tmp_path_factory):
    return pf.run(pf.EXPERIMENT.context(TINY, seed=0, root=tmp_path_factory.mktemp("fronts")))


def test_fronts_are_non_dominated_and_sorted(result):
    for gait in result.gaits:
        s, e, x = result.front(gait)
        assert x.shape[1] == 4 and np.all(np.diff(s) > 0) and np.all(np.diff(e) > 0)
        ps, pe, _ = result.points(gait)
        for si, ei in zip(s, e):
            assert not np.any((ps >= si) & (pe <= ei) & ((ps > si) | (pe < ei)))


def test_energy_to_reach_a_speed():
    speed = np.array([1.0, 2.0, 3.0, 0.5])
    energy = np.array([5.0, 4.0, 9.0, 1.0])
    np.testing.assert_array_equal(energy_to_reach(speed, energy, np.array([0.4, 1.5, 2.5, 3.5])), [1.0, 4.0, 9.0, np.inf])
    np.testing.assert_array_equal(front(speed, energy), [3, 1, 2])


def test_claim_3_is_computed_from_the_winners(result):
    levels, winners = result.dominance()
    c = pf.crossover(levels, winners)
    claim = pf.claims(result)[0]
    assert claim.verdict == "undecided"  # one repetition per gait: no interval
    if c is not None:
        crossing = c.ratio if c.exists else np.nan  # no crossover in these data: no place to state
        np.testing.assert_array_equal([t.statistic for t in claim.criteria], [crossing, c.low_share, c.high_share])
        assert claim.criteria[0].denominator[0] == c.top_m_s  # the ratio divides by the top speed
        assert ("no crossover" in claim.measured) == (not c.exists)
    assert all(v > 0 for v in result.hypervolumes().values())


def test_the_crossover_splits_tripod_below_from_ripple_above():
    levels = np.arange(1.0, 11.0)  # top speed 10
    winners = ["tripod"] * 5 + ["wave"] + ["ripple"] * 4
    c = pf.crossover(levels, winners)
    assert c.speed_m_s == 6.0 and c.ratio == 0.6 and c.low_share == 1.0 and c.high_share == 0.8 and c.holds
    late = pf.crossover(levels, ["tripod"] * 9 + ["ripple"])  # ripple wins only at the very top
    assert late.ratio == 1.0 and not late.holds and late.exists
    assert not pf.crossover(levels, ["ripple"] * 10).holds  # tripod never wins
    never = pf.crossover(levels, ["tripod"] * 10)  # ripple never wins: the best split is no crossover
    assert never.high_share == 0.0 and not never.exists and pf.crossover(levels, ["ripple"] * 10).exists is False
    assert pf.crossover(levels[:1], ["tripod"]) is None


def test_segments_group_runs_of_the_same_winner():
    levels = np.array([1.0, 2.0, 3.0, 4.0, 5.0])
    assert pf.segments(levels, ["a", "a", "b", "b", "a"]) == [("a", 1.0, 2.0), ("b", 3.0, 4.0), ("a", 5.0, 5.0)]


def test_identical_evaluations_appear_once_on_the_front():
    speed = np.array([0.0, 0.0, 1.0])
    energy = np.array([0.5, 0.5, 2.0])
    np.testing.assert_array_equal(front(speed, energy), [0, 2])
