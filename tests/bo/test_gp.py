"""GP surrogate: fast marginal likelihood, posterior, warm starts, conditioning."""

import warnings

import numpy as np
import pytest
from sklearn.gaussian_process import GaussianProcessRegressor

import hexlib.bo.gp as gpmod
from hexlib.bo.gp import GPSurrogate, MarginalLikelihood, NumericalWarning


def _data(n=30, d=3, seed=0):
    rng = np.random.default_rng(seed)
    U = rng.random((n, d))
    y = np.sin(3 * U).sum(axis=1) + 0.01 * rng.standard_normal(n)
    return U, y


def test_fast_marginal_likelihood_equals_sklearn():
    U, y = _data()
    y = (y - y.mean()) / y.std()
    kernel = GPSurrogate()._kernel(3, None)
    gpr = GaussianProcessRegressor(kernel, alpha=1e-8, optimizer=None).fit(U, y)
    mll = MarginalLikelihood(U, y, alpha=1e-8)
    for theta in ([0.3, -1.0, 0.2, 0.5, -5.0], [2.0, 1.0, -2.0, 0.0, -12.0]):
        theta = np.array(theta)
        lml, grad = gpr.log_marginal_likelihood(theta, eval_gradient=True)
        nll, ngrad = mll(theta)
        assert -nll == pytest.approx(lml, rel=1e-10)
        np.testing.assert_allclose(-ngrad, grad, rtol=1e-8, atol=1e-8)


def test_posterior_matches_sklearn_predict_and_gradients():
    U, y = _data()
    gp = GPSurrogate().fit(U, y, np.random.default_rng(0))
    Q = np.random.default_rng(1).random((20, 3))
    mean, std = gp.predict(Q)
    sk_mean, sk_std = gp.gpr_.predict(Q, return_std=True)
    np.testing.assert_allclose(mean, sk_mean * gp.y_std_ + gp.y_mean_, rtol=1e-8, atol=1e-10)
    # sklearn's std includes the WhiteKernel noise; ours is the latent std
    np.testing.assert_allclose(std**2 / gp.y_std_**2 + gp.noise_, sk_std**2, rtol=1e-6, atol=1e-10)
    mu, var, dmu, dvar = gp.posterior(Q, grad=True)
    h = 1e-6
    for j in range(3):
        e = np.zeros(3)
        e[j] = h
        mp, vp = gp.posterior(Q + e)
        mm, vm = gp.posterior(Q - e)
        np.testing.assert_allclose(dmu[:, j], (mp - mm) / (2 * h), rtol=1e-4, atol=1e-4)
        np.testing.assert_allclose(dvar[:, j], (vp - vm) / (2 * h), rtol=1e-3, atol=1e-6)


def test_warm_start_and_restart_schedule():
    gp = GPSurrogate(n_restarts=3, n_restart_fits=3)
    schedule = []
    for _ in range(17):
        schedule.append(gp.restarts_for_next_fit())
        gp.n_fits_ += 1
    assert schedule == [3, 3, 3, 0, 1, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 1]
    U, y = _data(n=40)
    gp = GPSurrogate()
    rng = np.random.default_rng(0)
    gp.fit(U[:39], y[:39], rng)
    theta_prev = gp.theta_.copy()
    starts = []
    orig = gpmod.MarginalLikelihood.optimizer

    def spy(self, obj_func, initial_theta, bounds):
        starts.append(np.array(initial_theta))
        return orig(self, obj_func, initial_theta, bounds)

    gp.n_fits_ = 5  # past the restart phase: a single warm-started run
    gpmod.MarginalLikelihood.optimizer = spy
    try:
        gp.fit(U, y, rng)
    finally:
        gpmod.MarginalLikelihood.optimizer = orig
    assert len(starts) == 1
    np.testing.assert_allclose(starts[0], theta_prev, rtol=1e-12)


def test_constant_targets_and_duplicates_do_not_crash():
    U = np.tile([[0.3, 0.7]], (12, 1))
    gp = GPSurrogate().fit(U, np.full(12, 4.2), np.random.default_rng(0))
    mean, std = gp.predict(np.array([[0.3, 0.7], [0.9, 0.1]]))
    assert np.all(np.isfinite(mean)) and np.all(np.isfinite(std))
    assert mean[0] == pytest.approx(4.2)


def test_jitter_escalation_warns_and_recovers(monkeypatch):
    U, y = _data(n=20)
    orig = GPSurrogate._fit_once

    def flaky(U, ys, kernel, jitter, optimizer, seed):
        if jitter < 1e-6:
            raise np.linalg.LinAlgError("not positive definite")
        return orig(U, ys, kernel, jitter, optimizer, seed)

    monkeypatch.setattr(GPSurrogate, "_fit_once", staticmethod(flaky))
    gp = GPSurrogate()
    with pytest.warns(NumericalWarning, match="jitter raised to 1e-06"):
        gp.fit(U, y, np.random.default_rng(0))
    assert gp.jitter_ == 1e-6
    mu, var = gp.posterior(U)
    assert np.all(np.isfinite(mu)) and np.all(var > 0)


def test_near_duplicate_points_with_tiny_noise():
    rng = np.random.default_rng(0)
    base = rng.random((5, 2))
    U = np.vstack([base + 1e-13 * rng.standard_normal(base.shape) for _ in range(10)]).clip(0, 1)
    y = np.sin(5 * U[:, 0]) + 1e-9 * rng.standard_normal(len(U))
    gp = GPSurrogate(noise_bounds=(1e-12, 1e-10))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", NumericalWarning)
        gp.fit(U, y, np.random.default_rng(0))
    mu, var = gp.posterior(rng.random((4, 2)))
    assert np.all(np.isfinite(mu)) and np.all(np.isfinite(var))
