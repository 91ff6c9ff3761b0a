"""pareto_front and hypervolume against hand-computed cases."""

import itertools

import numpy as np
import pytest

from hexlib.bo import hypervolume, pareto_front
from hexlib.bo.testfunctions import ZDT1


def _hv_inclusion_exclusion(Y, ref):
    """Exact hypervolume of a few points by inclusion-exclusion of their boxes."""
    Y = np.asarray(Y, float)
    total = 0.0
    for r in range(1, len(Y) + 1):
        for S in itertools.combinations(range(len(Y)), r):
            corner = Y[list(S)].max(axis=0)
            total += (-1) ** (r + 1) * np.prod(np.clip(ref - corner, 0, None))
    return total


def test_pareto_front_hand_cases():
    Y = [[1, 2], [2, 1], [2, 2], [3, 3], [1, 2], [0.5, 5]]
    assert pareto_front(Y).tolist() == [True, True, False, False, True, True]
    # one objective: only the minima survive
    assert pareto_front([[3.0], [1.0], [2.0], [1.0]]).tolist() == [False, True, False, True]
    # weakly dominated (equal in one, worse in the other)
    assert pareto_front([[1, 1], [1, 2], [2, 1]]).tolist() == [True, False, False]
    # three objectives
    Y3 = [[1, 2, 3], [3, 2, 1], [2, 2, 2], [3, 3, 3], [1, 2, 4]]
    assert pareto_front(Y3).tolist() == [True, True, True, False, False]


def test_pareto_front_edge_cases():
    assert pareto_front(np.empty((0, 2))).tolist() == []
    assert pareto_front([[np.nan, 0.0], [1.0, 1.0]]).tolist() == [False, True]
    with pytest.raises(ValueError, match="Y must have shape"):
        pareto_front(np.zeros((2, 2, 2)))


def test_hypervolume_two_objectives_hand():
    assert hypervolume([[1, 1]], [2, 2]) == pytest.approx(1.0)
    assert hypervolume([[1, 2], [2, 1]], [3, 3]) == pytest.approx(3.0)
    # dominated and out-of-reference points add nothing
    assert hypervolume([[1, 2], [2, 1], [2.5, 2.5], [0.5, 3.5]], [3, 3]) == pytest.approx(3.0)
    # a point on the reference boundary contributes 0
    assert hypervolume([[3, 0]], [3, 3]) == 0.0
    assert hypervolume(np.empty((0, 2)), [1, 1]) == 0.0
    # staircase: (0,3),(1,2),(2,1),(3,0) with ref (4,4): 4 + 3 + 2 + 1 = 10
    assert hypervolume([[0, 3], [1, 2], [2, 1], [3, 0]], [4, 4]) == pytest.approx(10.0)


def test_hypervolume_three_objectives():
    assert hypervolume([[1, 1, 1]], [2, 2, 2]) == pytest.approx(1.0)
    # boxes of volume 4 and 2 overlapping in a unit cube -> 5
    assert hypervolume([[0, 0, 1], [1, 1, 0]], [2, 2, 2]) == pytest.approx(5.0)
    rng = np.random.default_rng(3)
    Y = rng.random((7, 3))
    ref = np.array([1.2, 1.1, 1.3])
    assert hypervolume(Y, ref) == pytest.approx(_hv_inclusion_exclusion(Y, ref), rel=1e-12)


def test_hypervolume_four_objectives_and_2d_random():
    rng = np.random.default_rng(4)
    Y = rng.random((6, 4))
    ref = np.ones(4) * 1.05
    assert hypervolume(Y, ref) == pytest.approx(_hv_inclusion_exclusion(Y, ref), rel=1e-12)
    Y2 = rng.random((9, 2))
    assert hypervolume(Y2, [1, 1]) == pytest.approx(_hv_inclusion_exclusion(Y2, np.ones(2)), rel=1e-12)


def test_hypervolume_of_zdt1_front_matches_analytic():
    ref = np.array([1.1, 1.1])
    hv = hypervolume(ZDT1.front(2001), ref)
    assert hv == pytest.approx(ZDT1.front_hypervolume(ref), abs=2e-3)
    assert hv < ZDT1.front_hypervolume(ref)


def test_hypervolume_bad_ref():
    with pytest.raises(ValueError, match="ref must be 2 finite numbers"):
        hypervolume([[1, 1]], [2, 2, 2])
    with pytest.raises(ValueError, match="ref must be"):
        hypervolume([[1, 1]], [np.inf, 2])
