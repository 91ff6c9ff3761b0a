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
from scipy.linalg import cholesky
from scipy.special import erfcx, log_ndtr, logsumexp, ndtr

from .gp import GPSurrogate

__all__ = [
    "ACQUISITIONS",
    "LogExpectedImprovement",
    "NoisyExpectedImprovement",
    "UpperConfidenceBound",
    "check_acquisition",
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
ACQUISITIONS = ("ei", "nei", "ucb")
#: Fantasies of the noisy EI (joint posterior samples at the observed points).
N_FANTASIES = 32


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


class NoisyExpectedImprovement:
    """log noisy EI (Letham et al. 2019): EI averaged over fantasies of the incumbent.

    Draws S joint samples ``F_s`` of the latent function at the incumbent
    candidates Z (the observed points) from the posterior, conditions the
    GP on each as exact values, and averages the analytic EI below
    ``min_i F_s(z_i)``. Unlike plug-in EI it accounts for the uncertainty of
    which observed point is best, which matters when the noise is large
    compared with the differences between the good points.

    Args:
        gp: Fitted surrogate (possibly with believed pending points).
        Z: Incumbent candidates on the unit cube, shape (k x d).
        rng: Source of the fantasies (S x k standard normals per call).
        n_fantasies: S.
    """

    def __init__(self, gp: GPSurrogate, Z: np.ndarray, rng: np.random.Generator,
                 n_fantasies: int = N_FANTASIES) -> None:
        mu, cov = gp.joint(Z)
        L = _psd_factor(cov)
        F = mu[:, None] + L @ rng.standard_normal((len(mu), n_fantasies))
        self.gp = gp.condition(Z, F, noisy=False)
        self.best = F.min(axis=0)  # (S,)
        self.log_s = np.log(n_fantasies)

    def __call__(self, U: np.ndarray, grad: bool = False):
        if not grad:
            mu, var = self.gp.posterior(U)
            sigma = np.sqrt(var)[:, None]
            return logsumexp(np.log(sigma) + log_h((self.best - mu) / sigma), axis=1) - self.log_s
        mu, var, dmu, dvar = self.gp.posterior(U, grad=True)
        sigma = np.sqrt(var)
        z = (self.best - mu) / sigma[:, None]  # (m, S)
        lh = log_h(z)
        lei = np.log(sigma)[:, None] + lh
        val = logsumexp(lei, axis=1) - self.log_s
        wts = np.exp(lei - (val + self.log_s)[:, None])  # softmax over the fantasies
        dsigma = dvar / (2.0 * sigma)[:, None]  # (m, d)
        dz = (-dmu - z[:, :, None] * dsigma[:, None, :]) / sigma[:, None, None]  # (m, S, d)
        g_s = dsigma[:, None, :] / sigma[:, None, None] + _dlog_h(z, lh)[:, :, None] * dz
        return val, np.einsum("ms,msd->md", wts, g_s)


def _psd_factor(cov: np.ndarray) -> np.ndarray:
    """A factor L with L L' = cov (symmetric PSD), by Cholesky with jitter, else eigenvalues."""
    scale = max(float(np.max(np.diag(cov))), 1e-300)
    for jitter in (1e-10, 1e-8, 1e-6):
        try:
            return cholesky(cov + jitter * scale * np.eye(len(cov)), lower=True, check_finite=False)
        except np.linalg.LinAlgError:
            continue
    w, V = np.linalg.eigh(0.5 * (cov + cov.T))
    return V * np.sqrt(np.clip(w, 0.0, None))


def check_acquisition(name) -> str:
    """An acquisition name in any case, as its lower-case entry of :data:`ACQUISITIONS`.

    Raises:
        ValueError: Naming ``acquisition`` and the names allowed.
    """
    key = name.lower() if isinstance(name, str) else name
    if key not in ACQUISITIONS:
        raise ValueError(f"acquisition must be one of {ACQUISITIONS} (any case); got {name!r}")
    return key


def make_acquisition(name: str, gp: GPSurrogate, best: float, kappa: float,
                     Z: np.ndarray | None = None, rng: np.random.Generator | None = None) -> Callable:
    """Build the acquisition ``name`` (one of :data:`ACQUISITIONS`).

    ``Z`` (incumbent candidates, k x d) and ``rng`` are needed by ``"nei"`` only.
    """
    if name == "ei":
        return LogExpectedImprovement(gp, best)
    if name == "nei":
        if Z is None or rng is None:
            raise ValueError("acquisition 'nei' needs the incumbent candidates Z and an rng")
        return NoisyExpectedImprovement(gp, Z, rng)
    if name == "ucb":
        return UpperConfidenceBound(gp, kappa)
    raise ValueError(f"acquisition must be one of {ACQUISITIONS}; got {name!r}")
