"""Batch asks for parallel workers: distinct points, determinism, resume mid-batch, all optimisers."""

import numpy as np
import pytest

from hexlib.bo import BayesOpt, ContextualBO, ParEGO
from hexlib.bo.optimizer import MIN_DISTANCE
from hexlib.bo.testfunctions import Branin, MovingOptimum, ZDT1


def _unit(opt, X):
    return (X - opt.bounds[:, 0]) / np.ptp(opt.bounds, axis=1)


def _batches(opt, f, n_batches, q):
    out = []
    for _ in range(n_batches):
        X = opt.ask(n=q)
        out.append(X)
        opt.tell_many(X, f(X))
    return np.array(out)


def test_ask_n_returns_q_distinct_points_away_from_the_data():
    f = Branin()
    opt = BayesOpt(f.bounds, seed=0, n_initial=6)
    _batches(opt, f, 3, 2)
    X = opt.ask(n=4)
    assert X.shape == (4, 2) and len(opt.pending_) == 4
    U, U_obs = _unit(opt, X), _unit(opt, opt.X_)
    gaps = np.linalg.norm(U[:, None] - U[None], axis=-1)[np.triu_indices(4, 1)]
    assert gaps.min() >= MIN_DISTANCE
    assert np.linalg.norm(U[:, None] - U_obs[None], axis=-1).min() >= MIN_DISTANCE
    assert opt.ask().shape == (2,)  # n=None keeps the single-point shape


def test_pending_points_are_believed_so_a_second_ask_differs_from_the_first():
    f = Branin()
    opt = BayesOpt(f.bounds, seed=1, n_initial=6)
    opt.minimize(f, 12)
    x1 = opt.ask()
    x2 = opt.ask()
    assert np.linalg.norm(_unit(opt, x1) - _unit(opt, x2)) > 1e-2
    opt.tell(x2, f(x2))
    opt.tell(x1, f(x1))  # in any order
    assert opt.pending_ == [] and opt.n_observations == 14


def test_same_seed_gives_the_same_batches():
    f = Branin()
    a = _batches(BayesOpt(f.bounds, seed=4, n_initial=5), f, 5, 3)
    b = _batches(BayesOpt(f.bounds, seed=4, n_initial=5), f, 5, 3)
    np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize("told_before_save", [0, 1, 3])
def test_save_load_mid_batch_resumes_exactly(tmp_path, told_before_save):
    f = Branin()
    ref = BayesOpt(f.bounds, seed=2, n_initial=5)
    _batches(ref, f, 3, 3)
    X = ref.ask(n=3)
    ref.tell_many(X, f(X))
    ref_next = _batches(ref, f, 2, 3)

    opt = BayesOpt(f.bounds, seed=2, n_initial=5)
    _batches(opt, f, 3, 3)
    X = opt.ask(n=3)
    for x in X[:told_before_save]:
        opt.tell(x, f(x))
    opt.save(tmp_path / "mid.npz")
    loaded = BayesOpt.load(tmp_path / "mid.npz")
    assert len(loaded.pending_) == 3 - told_before_save
    for x in X[told_before_save:]:
        loaded.tell(x, f(x))
    np.testing.assert_array_equal(loaded.X_, ref.X_[: len(loaded.X_)])
    np.testing.assert_array_equal(_batches(loaded, f, 2, 3), ref_next)


def test_parego_and_contextual_batches():
    f = ZDT1(3)
    mo = ParEGO(f.bounds, n_objectives=2, seed=0, n_initial=5)
    for _ in range(3):
        X = mo.ask(n=2)
        mo.tell_many(X, f(X))
    X = mo.ask(n=3)
    assert X.shape == (3, 3) and len(np.unique(X, axis=0)) == 3

    g = MovingOptimum()
    cbo = ContextualBO(g.bounds, g.context_bounds, seed=0, n_initial=4)
    for c in (0.1, 0.5, 0.9, 0.3, 0.7, 0.2):
        x = cbo.ask(context=[c])
        cbo.tell(x, [c], g(x, c))
    T = cbo.ask(context=[0.4], n=3)
    assert T.shape == (3, 2)
    assert np.min(np.linalg.norm(T[:, None] - T[None], axis=-1)[np.triu_indices(3, 1)]) >= MIN_DISTANCE
    cbo.tell_many(T, [[0.4]] * 3, [g(t, 0.4) for t in T])
    assert cbo.pending_ == []


def test_bad_batch_size():
    opt = BayesOpt([[0, 1]], seed=0)
    for bad in (0, -1, 1.5, True):
        with pytest.raises(ValueError, match="n must be an integer >= 1"):
            opt.ask(n=bad)
