"""Log expected improvement and UCB."""

import numpy as np
import pytest
from scipy.stats import norm

from hexlib.bo.acquisition import (
    LogExpectedImprovement,
    UpperConfidenceBound,
    expected_improvement,
    log_expected_improvement,
    log_h,
    make_acquisition,
)
from hexlib.bo.gp import GPSurrogate

from .gradcheck import assert_gradient


def _gp(seed=0, n=15, d=2):
    rng = np.random.default_rng(seed)
    U = rng.random((n, d))
    y = np.sin(4 * U[:, 0]) + U[:, 1] ** 2
    return GPSurrogate().fit(U, y, np.random.default_rng(1)), U, y


def test_log_h_matches_direct_formula_where_that_is_accurate():
    z = np.linspace(-8, 8, 161)
    direct = np.log(norm.pdf(z) + z * norm.cdf(z))
    np.testing.assert_allclose(log_h(z), direct, rtol=1e-9, atol=1e-12)


def test_log_h_is_finite_and_increasing_far_in_the_tail():
    z = -np.logspace(0, 12, 200)[::-1]  # from -1e12 up to -1
    lh = log_h(z)
    assert np.all(np.isfinite(lh))
    assert np.all(np.diff(lh) > 0)
    # asymptote log phi(z) - 2 log|z| for very negative z
    zz = np.array([-1e3, -1e5])
    np.testing.assert_allclose(log_h(zz), norm.logpdf(zz) - 2 * np.log(-zz), rtol=1e-5)


def test_log_ei_ranks_candidates_where_plain_ei_underflows():
    best = 0.0
    mu = np.array([40.0, 45.0, 50.0, 60.0])  # all far above the incumbent
    sigma = np.ones(4)
    ei = expected_improvement(mu, sigma, best)
    assert np.all(ei == 0.0), "plain EI should underflow here"
    lei = log_expected_improvement(mu, sigma, best)
    assert np.all(np.isfinite(lei))
    assert np.all(np.diff(lei) < 0), "log EI must still prefer the lower means"
    # and larger uncertainty at equal mean is preferred
    lei2 = log_expected_improvement(np.array([40.0, 40.0]), np.array([1.0, 1.5]), best)
    assert lei2[1] > lei2[0]
    # agrees with log(EI) where EI is representable
    mu3 = np.array([-1.0, 0.0, 2.0, 5.0])
    np.testing.assert_allclose(log_expected_improvement(mu3, np.ones(4), 0.0),
                               np.log(expected_improvement(mu3, np.ones(4), 0.0)), rtol=1e-10)


@pytest.mark.parametrize("kind", ["ei", "ucb"])
def test_acquisition_gradients_match_finite_differences(kind):
    gp, U, y = _gp()
    best = float(np.min(gp.posterior(U)[0]))
    acq = make_acquisition(kind, gp, best, kappa=2.0)
    rng = np.random.default_rng(5)
    P = rng.uniform(0.05, 0.95, size=(6, 2))
    v, g = acq(P, grad=True)
    np.testing.assert_allclose(v, acq(P), rtol=1e-12)
    # deep in EI's tail log EI is -1.9e5 and changes by its own size over 5e-3 of the box: a step well below that
    assert_gradient(g, acq, P, h=1e-4)


def test_acquisition_objects_and_names():
    gp, U, _ = _gp()
    assert isinstance(make_acquisition("ei", gp, 0.0, 2.0), LogExpectedImprovement)
    assert isinstance(make_acquisition("ucb", gp, 0.0, 2.0), UpperConfidenceBound)
    with pytest.raises(ValueError, match="acquisition must be one of"):
        make_acquisition("pi", gp, 0.0, 2.0)
    ucb = UpperConfidenceBound(gp, kappa=0.0)
    np.testing.assert_allclose(ucb(U), -gp.posterior(U)[0])


# ------------------------------------------------------------ noisy EI
def _noisy_gp(noise=0.3, n=25, seed=0):
    rng = np.random.default_rng(seed)
    U = rng.random((n, 2))
    y = np.sin(6 * U[:, 0]) + U[:, 1] ** 2 + noise * rng.standard_normal(n)
    return GPSurrogate().fit(U, y, np.random.default_rng(1)), U


def test_noisy_ei_gradient_matches_finite_differences_and_is_reproducible():
    from hexlib.bo.acquisition import NoisyExpectedImprovement

    gp, U = _noisy_gp()
    acq = NoisyExpectedImprovement(gp, U, np.random.default_rng(5))
    Q = np.random.default_rng(2).random((6, 2))
    v, g = acq(Q, grad=True)
    np.testing.assert_allclose(v, acq(Q))
    assert_gradient(g, acq, Q, h=1e-4)  # log EI is steep in its tail (see the test above)
    again = NoisyExpectedImprovement(gp, U, np.random.default_rng(5))
    np.testing.assert_array_equal(again(Q), acq(Q))


def test_noisy_ei_averages_ei_over_fantasy_incumbents():
    """By hand: condition on each fantasy as exact values and average the analytic EI."""
    from hexlib.bo.acquisition import NoisyExpectedImprovement, expected_improvement

    gp, U = _noisy_gp()
    acq = NoisyExpectedImprovement(gp, U, np.random.default_rng(0), n_fantasies=8)
    Q = np.random.default_rng(3).random((5, 2))
    mu, var = acq.gp.posterior(Q)
    by_hand = np.mean([expected_improvement(mu[:, s], np.sqrt(var), acq.best[s]) for s in range(8)], axis=0)
    np.testing.assert_allclose(np.exp(acq(Q)), by_hand, rtol=1e-8)
    # the fantasies are exact: the conditioned GP has (almost) no variance left at the observed points
    assert np.max(acq.gp.posterior(U)[1]) < 1e-4 * gp.constant_
