"""Acquisition functions for minimisation: log expected improvement and UCB.

Both act on a fitted :class:`~hexlib.bo.gp.GPSurrogate` in its standardised
output units and are *maximised*. Each is a callable ``acq(U, grad=False)``
taking points on the unit cube, shape (m x d), and returning values (m,) or
``(values (m,), gradients (m x d))``.

Expected improvement underflows to exactly 0 far from the incumbent, which
leaves an optimiser nothing to rank. :func:`log_h` evaluates
``log(phi(z) + z * Phi(z))`` stably for every z (the formulation of BoTorch's
``LogExpectedImprovement``, Ament et al. 2023): directly for z > -1, via
``log_ndtr`` style asymptotics using the scaled complementary error function
``erfcx`` below, and with the leading asymptotic term for z < -1/sqrt(eps).
"""

from __future__ import annotations

from typing import Callable

import numpy as np
from scipy.special import erfcx, log_ndtr, ndtr

from .gp import GPSurrogate

__all__ = [
    "ACQUISITIONS",
    "LogExpectedImprovement",
    "UpperConfidenceBound",
    "expected_improvement",
    "log_expected_improvement",
    "log_h",
    "make_acquisition",
]

_C1 = 0.5 * np.log(2.0 * np.pi)
_C2 = 0.5 * np.log(np.pi / 2.0)
_INV_SQRT_EPS = 1.0 / np.sqrt(np.finfo(float).eps)
_INV_SQRT2 = 1.0 / np.sqrt(2.0)

#: Names accepted by ``acquisition=`` options.
ACQUISITIONS = ("ei", "ucb")


def _log1mexp(x: np.ndarray) -> np.ndarray:
    """log(1 - exp(x)) for x < 0, accurate over the whole range."""
    return np.where(x > -np.log(2.0), np.log(-np.expm1(np.minimum(x, -1e-300))),
                    np.log1p(-np.exp(np.minimum(x, 0.0))))


def log_h(z: np.ndarray) -> np.ndarray:
    """Stable ``log(h(z))`` with ``h(z) = phi(z) + z * Phi(z)``.

    Args:
        z: Standardised improvements, any shape.

    Returns:
        Array of the same shape; finite for every finite z.
    """
    z = np.asarray(z, dtype=float)
    out = np.empty_like(z)
    up = z > -1.0
    zu = z[up]
    out[up] = np.log(np.exp(-0.5 * zu * zu - _C1) + zu * ndtr(zu))
    lo = ~up
    zl = z[lo]
    mid = zl > -_INV_SQRT_EPS
    res = np.empty_like(zl)
    zm = zl[mid]
    res[mid] = -0.5 * zm * zm - _C1 + _log1mexp(np.log(erfcx(-zm * _INV_SQRT2) * np.abs(zm)) + _C2)
    zt = zl[~mid]
    res[~mid] = -0.5 * zt * zt - _C1 - 2.0 * np.log(np.abs(zt))
    out[lo] = res
    return out


def _dlog_h(z: np.ndarray, lh: np.ndarray) -> np.ndarray:
    """d log h / dz = Phi(z) / h(z), computed in log space."""
    return np.exp(log_ndtr(z) - lh)


def expected_improvement(mu: np.ndarray, sigma: np.ndarray, best: float) -> np.ndarray:
    """Plain expected improvement below ``best`` (minimisation); underflows to 0.

    Args:
        mu: Posterior means (m,).
        sigma: Posterior standard deviations (m,), > 0.
        best: Incumbent value.

    Returns:
        EI values (m,).
    """
    z = (best - mu) / sigma
    return sigma * (np.exp(-0.5 * z * z - _C1) + z * ndtr(z))


def log_expected_improvement(mu: np.ndarray, sigma: np.ndarray, best: float) -> np.ndarray:
    """Log of expected improvement below ``best``; finite where EI underflows.

    Args:
        mu: Posterior means (m,).
        sigma: Posterior standard deviations (m,), > 0.
        best: Incumbent value.

    Returns:
        log EI values (m,).
    """
    return np.log(sigma) + log_h((best - mu) / sigma)


class LogExpectedImprovement:
    """log EI of a GP below an incumbent (standardised units).

    Args:
        gp: Fitted surrogate.
        best: Incumbent in the GP's standardised units (for example the
            smallest posterior mean at the observed points).
    """

    def __init__(self, gp: GPSurrogate, best: float) -> None:
        self.gp = gp
        self.best = float(best)

    def __call__(self, U: np.ndarray, grad: bool = False):
        if not grad:
            mu, var = self.gp.posterior(U)
            return log_expected_improvement(mu, np.sqrt(var), self.best)
        mu, var, dmu, dvar = self.gp.posterior(U, grad=True)
        sigma = np.sqrt(var)
        z = (self.best - mu) / sigma
        lh = log_h(z)
        dsigma = dvar / (2.0 * sigma)[:, None]
        dz = (-dmu - z[:, None] * dsigma) / sigma[:, None]
        g = dsigma / sigma[:, None] + _dlog_h(z, lh)[:, None] * dz
        return np.log(sigma) + lh, g


class UpperConfidenceBound:
    """Optimistic bound for minimisation, ``kappa * sigma - mu`` (maximised).

    Args:
        gp: Fitted surrogate.
        kappa: Exploration weight (>= 0).
    """

    def __init__(self, gp: GPSurrogate, kappa: float = 2.0) -> None:
        self.gp = gp
        self.kappa = float(kappa)

    def __call__(self, U: np.ndarray, grad: bool = False):
        if not grad:
            mu, var = self.gp.posterior(U)
            return self.kappa * np.sqrt(var) - mu
        mu, var, dmu, dvar = self.gp.posterior(U, grad=True)
        sigma = np.sqrt(var)
        return self.kappa * sigma - mu, self.kappa * dvar / (2.0 * sigma)[:, None] - dmu


def make_acquisition(name: str, gp: GPSurrogate, best: float, kappa: float) -> Callable:
    """Build the acquisition ``name`` (one of :data:`ACQUISITIONS`)."""
    if name == "ei":
        return LogExpectedImprovement(gp, best)
    if name == "ucb":
        return UpperConfidenceBound(gp, kappa)
    raise ValueError(f"acquisition must be one of {ACQUISITIONS}; got {name!r}")
