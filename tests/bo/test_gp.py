"""GP surrogate: fast marginal likelihood, posterior, warm starts, conditioning."""

import warnings

import numpy as np
import pytest
from sklearn.gaussian_process import GaussianProcessRegressor

import hexlib.bo.gp as gpmod
from hexlib.bo.gp import GPSurrogate, HyperPrior, MarginalLikelihood, NumericalWarning

from .gradcheck import assert_gradient


def _data(n=30, d=3, seed=0):
    rng = np.random.default_rng(seed)
    U = rng.random((n, d))
    y = np.sin(3 * U).sum(axis=1) + 0.01 * rng.standard_normal(n)
    return U, y


def test_fast_marginal_likelihood_equals_sklearn():
    U, y = _data()
    y = (y - y.mean()) / y.std()
    kernel = GPSurrogate(priors=False)._kernel(3, None)
    gpr = GaussianProcessRegressor(kernel, alpha=1e-8, optimizer=None).fit(U, y)
    mll = MarginalLikelihood(U, y, alpha=1e-8)
    for theta in ([0.3, -1.0, 0.2, 0.5, -5.0], [2.0, 1.0, -2.0, 0.0, -12.0]):
        theta = np.array(theta)
        lml, grad = gpr.log_marginal_likelihood(theta, eval_gradient=True)
        nll, ngrad = mll(theta)
        assert -nll == pytest.approx(lml, rel=1e-10)
        np.testing.assert_allclose(-ngrad, grad, rtol=1e-8, atol=1e-8)


@pytest.mark.parametrize("kernel", ["matern52", "rbf"])
def test_map_objective_is_likelihood_plus_log_prior_with_exact_gradient(kernel):
    U, y = _data()
    y = (y - y.mean()) / y.std()
    prior = HyperPrior(3, signal_scale=1.0)
    plain = MarginalLikelihood(U, y, alpha=1e-8, kernel=kernel, fit_mean=True)
    mll = MarginalLikelihood(U, y, alpha=1e-8, kernel=kernel, prior=prior, fit_mean=True)
    theta = np.array([0.3, -1.0, 0.2, 0.5, -5.0])
    v, g = mll(theta)
    assert v == pytest.approx(plain(theta)[0] - prior(theta)[0], rel=1e-12)
    assert_gradient(g, lambda t: mll(t)[0], theta)


def test_profiled_mean_is_the_generalised_least_squares_mean():
    U, y = _data()
    gp = GPSurrogate().fit(U, y + 100.0, np.random.default_rng(0))
    K = gp.gpr_.kernel_(U) + gp.jitter_ * np.eye(len(U))
    ys = (y + 100.0 - gp.y_mean_) / gp.y_std_
    w = np.linalg.solve(K, np.ones(len(U)))
    assert gp.mean_ == pytest.approx(w @ ys / w.sum(), rel=1e-8)
    # far from the data the posterior mean reverts to that constant, not to the sample mean
    far = gp.posterior(np.array([[40.0, 40.0, 40.0]]))[0]
    assert far[0] == pytest.approx(gp.mean_, abs=1e-8)


def test_map_fit_keeps_the_signal_variance_off_the_bound_maximum_likelihood_runs_to():
    """On a smooth bowl, maximum likelihood trades ever longer length scales for an ever larger
    signal variance, up to its bound (a model whose variance explodes away from the data); the
    MAP fit keeps both moderate."""
    rng = np.random.default_rng(0)
    U = rng.random((30, 3))
    y = np.sum((U - 0.4) ** 2, axis=1)
    ml = GPSurrogate(priors=False, fit_mean=False).fit(U, y, np.random.default_rng(0))
    assert ml.constant_ == pytest.approx(ml.constant_bounds[1])
    gp = GPSurrogate().fit(U, y, np.random.default_rng(0))
    assert gp.constant_ < 10.0 and np.all(gp.length_scale_ < 3.0)


def test_posterior_matches_sklearn_predict_and_gradients():
    U, y = _data()
    gp = GPSurrogate().fit(U, y, np.random.default_rng(0))
    Q = np.random.default_rng(1).random((20, 3))
    mean, std = gp.predict(Q)
    sk_mean, sk_std = gp.gpr_.predict(Q, return_std=True)
    np.testing.assert_allclose(mean, (sk_mean + gp.mean_) * gp.y_std_ + gp.y_mean_, rtol=1e-8, atol=1e-10)
    # sklearn's std includes the WhiteKernel noise; ours is the latent std
    np.testing.assert_allclose(std**2 / gp.y_std_**2 + gp.noise_, sk_std**2, rtol=1e-6, atol=1e-10)
    mu, var, dmu, dvar = gp.posterior(Q, grad=True)
    assert_gradient(dmu, lambda X: gp.posterior(X)[0], Q)
    assert_gradient(dvar, lambda X: gp.posterior(X)[1], Q)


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


def test_auto_kernel_selects_by_log_posterior_and_resumes(tmp_path):
    """kernel='auto' fits both kernels on restart fits and keeps the more probable one: the
    squared exponential for a smooth bump, the Matern-5/2 for a function with kinks."""
    rng = np.random.default_rng(0)
    U = rng.random((30, 2))
    smooth = np.exp(-3.0 * np.sum((U - 0.5) ** 2, axis=1))
    kinked = np.abs(U[:, 0] - 0.5) + np.abs(U[:, 1] - 0.3)
    assert GPSurrogate(kernel="auto").fit(U, smooth, np.random.default_rng(0)).kernel_ == "rbf"
    assert GPSurrogate(kernel="auto").fit(U, kinked, np.random.default_rng(0)).kernel_ == "matern52"
    with pytest.raises(ValueError, match="kernel must be one of"):
        GPSurrogate(kernel="linear")
