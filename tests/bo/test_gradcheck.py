"""The gradient check itself: it passes a right gradient and fails a wrong one, at a tolerance set by the
computation's rounding and truncation (see :mod:`tests.bo.gradcheck`), not by one CPU's last digits."""

import numpy as np
import pytest

from hexlib.bo.gp import GPSurrogate

from .gradcheck import assert_gradient, richardson


def _periodic_fit():
    """The fit that failed a h = 1e-6 difference quotient on an AVX-512 CPU: noise 4.8e-7 of the signal."""
    rng = np.random.default_rng(0)
    U = rng.random((25, 3))
    y = -np.cos(2 * np.pi * U[:, 1]) + (U[:, 0] - 0.3) ** 2 + 0.2 * U[:, 2]
    return GPSurrogate(periodic=(1,)).fit(U, y, np.random.default_rng(0))


Q = np.array([[0.2, 0.001, 0.3], [0.7, 0.999, 0.6], [0.5, 0.5, 0.5]])


def test_richardson_is_exact_to_rounding_on_a_polynomial_of_degree_four():
    f = lambda X: X[:, 0] ** 4 - 3 * X[:, 0] * X[:, 1] ** 2  # noqa: E731
    X = np.array([[0.3, 0.7], [0.9, 0.1]])
    exact = np.column_stack([4 * X[:, 0] ** 3 - 3 * X[:, 1] ** 2, -6 * X[:, 0] * X[:, 1]])
    np.testing.assert_allclose(richardson(f, X), exact, rtol=0, atol=1e-12)


def test_the_analytic_posterior_gradient_passes():
    gp = _periodic_fit()
    _, _, dmu, dvar = gp.posterior(Q, grad=True)
    assert_gradient(dmu, lambda X: gp.posterior(X)[0], Q)
    assert_gradient(dvar, lambda X: gp.posterior(X)[1], Q)


def test_a_gradient_one_part_in_a_thousand_off_fails():
    gp = _periodic_fit()
    _, _, dmu, _ = gp.posterior(Q, grad=True)
    with pytest.raises(AssertionError):
        assert_gradient(dmu * 1.001, lambda X: gp.posterior(X)[0], Q)


def test_a_gradient_missing_the_periodic_chain_rule_fails():
    """Along the phase input the kernel sees (cos 2πu, sin 2πu): a gradient taken in that embedding without
    the chain-rule factor 2π is wrong there and right elsewhere; the check must see it."""
    gp = _periodic_fit()
    _, _, dmu, _ = gp.posterior(Q, grad=True)
    wrong = dmu.copy()
    wrong[:, 1] /= 2 * np.pi
    with pytest.raises(AssertionError):
        assert_gradient(wrong, lambda X: gp.posterior(X)[0], Q)
