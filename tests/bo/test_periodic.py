"""Periodic inputs (a phase such as the CPG's X on [-pi, pi]): a kernel on the circle, end to end."""

import numpy as np
import pytest

from hexlib.bo import BayesOpt, ContextualBO, ParEGO
from hexlib.bo.gp import GPSurrogate, HyperPrior, MarginalLikelihood, embed
from hexlib.bo.optimize import local_candidates, unit_distance


def _phase_data(n=25, seed=0):
    """A function periodic in input 1 (on [0, 1]) whose minimum lies on the seam u1 = 0 = 1."""
    rng = np.random.default_rng(seed)
    U = rng.random((n, 3))
    return U, np.cos(2 * np.pi * U[:, 1]) * -1.0 + (U[:, 0] - 0.3) ** 2 + 0.2 * U[:, 2]


def test_embedding_is_a_circle_whose_chord_is_the_distance_for_small_steps():
    u = np.array([[0.25, 0.0], [0.25, 1.0], [0.25, 0.001]])
    E = embed(u, (1,))
    assert E.shape == (3, 3)
    np.testing.assert_allclose(E[0], E[1], atol=1e-15)  # 0 and 1 are one point
    assert np.linalg.norm(E[2] - E[0]) == pytest.approx(0.001, rel=1e-5)
    assert unit_distance(u[:1], u[1:2], (1,))[0, 0] == 0.0 and unit_distance(u[:1], u[1:2])[0, 0] == 1.0


def test_posterior_agrees_at_both_ends_of_a_periodic_input_and_not_otherwise():
    U, y = _phase_data()
    gp = GPSurrogate(periodic=(1,)).fit(U, y, np.random.default_rng(0))
    a, b = np.array([[0.4, 0.0, 0.5]]), np.array([[0.4, 1.0, 0.5]])
    for va, vb in zip(gp.posterior(a), gp.posterior(b)):
        np.testing.assert_allclose(va, vb, rtol=1e-12, atol=1e-14)
    flat = GPSurrogate().fit(U, y, np.random.default_rng(0))
    assert abs(flat.posterior(a)[0][0] - flat.posterior(b)[0][0]) > 1e-3  # the box treats them as two edges


def test_periodic_gradients_of_the_posterior_and_of_the_map_objective():
    U, y = _phase_data()
    gp = GPSurrogate(periodic=(1,)).fit(U, y, np.random.default_rng(0))
    Q = np.array([[0.2, 0.001, 0.3], [0.7, 0.999, 0.6], [0.5, 0.5, 0.5]])  # either side of the seam
    mu, var, dmu, dvar = gp.posterior(Q, grad=True)
    # Central differences err by O(h^2) (truncation) plus the rounding of mu = k' alpha, about
    # eps * c * |alpha|_1 / h: the fit is ill-conditioned (its noise near the floor, |alpha|_1 ~ 1e3), so a
    # step of 1e-6 leaves ~1e-6 of rounding, which differs between CPUs; 1e-4 leaves ~1e-8 of each.
    h = 1e-4
    rounding = np.finfo(float).eps * gp.constant_ * np.abs(gp._alpha).sum() / h
    for j in range(3):
        e = np.zeros(3)
        e[j] = h
        (mp, vp), (mm, vm) = gp.posterior(Q + e), gp.posterior(Q - e)
        np.testing.assert_allclose(dmu[:, j], (mp - mm) / (2 * h), rtol=1e-4, atol=max(1e-7, 10 * rounding))
        np.testing.assert_allclose(dvar[:, j], (vp - vm) / (2 * h), rtol=1e-3, atol=max(1e-7, 10 * rounding))
    h = 1e-6
    ys = (y - y.mean()) / y.std()
    mll = MarginalLikelihood(U, ys, 1e-8, prior=HyperPrior(3, 0.75), fit_mean=True, periodic=(1,))
    theta = np.array([0.2, -0.5, -1.0, 0.3, -6.0])
    _, g = mll(theta)
    for j in range(len(theta)):
        e = np.zeros_like(theta)
        e[j] = h
        assert g[j] == pytest.approx((mll(theta + e)[0] - mll(theta - e)[0]) / (2 * h), rel=1e-5, abs=1e-6)


def test_local_candidates_wrap_around_a_periodic_input_instead_of_piling_on_the_edge():
    C = local_candidates(np.array([[0.5, 0.999]]), 60, np.random.default_rng(0), scales=(0.05,), periodic=(1,))
    assert np.all((C >= 0) & (C < 1))
    assert np.mean(C[:, 1] < 0.5) > 0.3  # across the seam, near 0
    assert not np.any(C[:, 1] == 1.0)


def test_bayesopt_finds_a_phase_optimum_on_the_seam_and_resumes_with_it(tmp_path):
    bounds = [[-np.pi, np.pi], [0.0, 1.0]]

    def f(x):  # minimum at X = +-pi (one point), z = 0.6
        return float(np.cos(x[0]) + 4.0 * (x[1] - 0.6) ** 2)

    opt = BayesOpt(bounds, seed=0, periodic=[0], n_initial=6)
    opt.minimize(f, 20)
    assert opt.best[1] < -0.99
    x = opt.recommend()
    assert f(x) < -0.99
    assert opt.hyperparameters.periodic == (0,)
    opt.save(tmp_path / "p.npz")
    back = BayesOpt.load(tmp_path / "p.npz")
    assert back.periodic == (0,)
    np.testing.assert_array_equal(back.ask(), opt.ask())


def test_saves_from_before_the_option_load_as_non_periodic(tmp_path, save_from_before):
    for opt in (BayesOpt([[0, 1], [0, 1]], seed=0, periodic=(0,)),
                ParEGO([[0, 1], [0, 1]], seed=0, periodic=(1,)),
                ContextualBO([[0, 1]], [[0, 1]], seed=0, periodic=(0,))):
        assert type(opt).load(save_from_before(opt, "periodic")).periodic == ()


@pytest.mark.parametrize("periodic, match", [((2,), r"periodic must hold distinct input indices in \[0, 2\)"),
                                             ((0, 0), "distinct"), ("x", "periodic must"), ((0.5,), "periodic")])
def test_bad_periodic(periodic, match):
    with pytest.raises(ValueError, match=match):
        BayesOpt([[0, 1], [0, 1]], periodic=periodic)
