"""Acquisition maximisation: the sweep + polish finds the peak, and keeps out of where novelty forbids."""

import numpy as np

from hexlib.bo.optimize import maximize


def _peak(p):
    def fun(U, grad=False):
        v = -np.sum((U - p) ** 2, axis=1)
        return (v, -2.0 * (U - p)) if grad else v
    return fun


def test_maximize_finds_an_interior_peak():
    p = np.array([0.3, 0.7, 0.55])
    u, v = maximize(_peak(p), 3, np.random.default_rng(0))
    np.testing.assert_allclose(u, p, atol=1e-6)


def test_maximize_keeps_out_of_where_novelty_forbids_and_stays_close():
    p = np.array([0.3, 0.7, 0.55])

    def novelty(U):
        return np.linalg.norm(np.atleast_2d(U) - p, axis=1) / 1e-3

    u, _ = maximize(_peak(p), 3, np.random.default_rng(0), extra=p[None, :], novelty=novelty)
    assert 1e-3 <= np.linalg.norm(u - p) < 0.05
