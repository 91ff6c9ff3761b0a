"""Maximise an acquisition over the unit cube: Sobol sweep, then L-BFGS-B polish.

:func:`maximize` evaluates a scrambled Sobol sweep (plus optional extra
candidates, e.g. perturbations of the incumbents) in one vectorised call,
then polishes the best few with L-BFGS-B using analytic gradients.
"""

from __future__ import annotations

from typing import Callable

import numpy as np
from scipy.optimize import minimize
from scipy.spatial.distance import cdist
from scipy.stats import qmc

__all__ = ["local_candidates", "maximize", "sobol", "unit_distance", "wrap"]

#: L-BFGS-B iteration limit of each polish start.
POLISH_MAXITER = 200


def wrap(U: np.ndarray, periodic: tuple[int, ...] = ()) -> np.ndarray:
    """Points (m x d) onto the unit cube: periodic coordinates modulo 1, the others clipped."""
    U = np.clip(np.array(U, dtype=float), 0.0, 1.0) if not periodic else np.array(U, dtype=float)
    if periodic:
        p = list(periodic)
        rest = [j for j in range(U.shape[-1]) if j not in periodic]
        U[..., rest] = np.clip(U[..., rest], 0.0, 1.0)
        U[..., p] = np.mod(U[..., p], 1.0)
    return U


def unit_distance(A: np.ndarray, B: np.ndarray, periodic: tuple[int, ...] = ()) -> np.ndarray:
    """Euclidean distances (m x n) on the unit cube, the short way round on periodic coordinates."""
    A, B = np.atleast_2d(A), np.atleast_2d(B)
    if not periodic:
        return cdist(A, B)
    diff = np.abs(A[:, None, :] - B[None, :, :])
    p = list(periodic)
    diff[:, :, p] = np.minimum(diff[:, :, p], 1.0 - diff[:, :, p])
    return np.sqrt(np.sum(diff * diff, axis=-1))


def sobol(n: int, d: int, rng: np.random.Generator) -> np.ndarray:
    """First ``n`` points of a scrambled Sobol sequence on [0, 1)^d.

    The scrambling is seeded by one draw from ``rng``; 2**ceil(log2 n) points are drawn
    (keeping the balance properties of the sequence) and the first ``n``
    returned.

    Returns:
        Array of shape (n x d).
    """
    if n <= 0:
        return np.empty((0, d))
    # An integer seed drawn from rng, not rng itself: scipy spawns children of
    # a Generator's SeedSequence, hidden state that bit_generator.state (and
    # so save/load) does not carry.
    seed = int(rng.integers(2**63 - 1))
    try:
        engine = qmc.Sobol(d, scramble=True, rng=seed)
    except TypeError:  # scipy < 1.15
        engine = qmc.Sobol(d, scramble=True, seed=seed)
    m = int(np.ceil(np.log2(n)))
    return engine.random_base2(m)[:n]


def local_candidates(centers: np.ndarray, n_per_center: int, rng: np.random.Generator,
                     scales: tuple[float, ...] = (1e-3, 1e-2, 1e-1), periodic: tuple[int, ...] = ()) -> np.ndarray:
    """Gaussian perturbations of ``centers`` (k x d) clipped to the unit cube (wrapped on periodic inputs).

    Scales cycle through ``scales`` (standard deviations in unit-cube units).

    Returns:
        Array of shape (k * n_per_center x d).
    """
    centers = np.atleast_2d(centers)
    if centers.size == 0 or n_per_center <= 0:
        return np.empty((0, centers.shape[-1]))
    k, d = centers.shape
    s = np.resize(np.asarray(scales, dtype=float), n_per_center)
    noise = rng.standard_normal((k, n_per_center, d)) * s[None, :, None]
    return wrap((centers[:, None, :] + noise).reshape(-1, d), periodic)


def maximize(
    fun: Callable,
    d: int,
    rng: np.random.Generator,
    *,
    n_candidates: int = 1024,
    n_polish: int = 5,
    extra: np.ndarray | None = None,
    periodic: tuple[int, ...] = (),
    novelty: Callable | None = None,
) -> tuple[np.ndarray, float]:
    """Maximise ``fun`` over [0, 1]^d where ``novelty`` allows.

    Args:
        fun: ``fun(U)`` -> values (m,) for U (m x d); ``fun(U, grad=True)``
            -> (values (m,), gradients (m x d)).
        d: Dimension.
        rng: Source of the Sobol scrambling.
        n_candidates: Size of the Sobol sweep.
        n_polish: How many of the best distinct candidates L-BFGS-B polishes.
        extra: Further candidates (k x d) evaluated with the sweep.
        periodic: Inputs periodic over [0, 1]: the polish may cross the
            seam, and results are wrapped back onto [0, 1).
        novelty: ``novelty(U)`` -> scores (m,), below 1 where a point is too
            close to what is known (None: everywhere allowed). Candidates and
            polished points scoring below 1 are discarded; if every
            candidate does, the most novel one is returned.

    Returns:
        ``(u, value)``: the best point found, shape (d,), and its value.
    """
    cands = sobol(n_candidates, d, rng)
    if extra is not None and len(extra):
        cands = np.vstack([cands, wrap(extra, periodic)])
    vals = np.asarray(fun(cands), dtype=float)
    vals = np.where(np.isfinite(vals), vals, -np.inf)
    if novelty is not None:
        score = np.asarray(novelty(cands), dtype=float)
        if not np.any(score >= 1.0):
            i = int(np.argmax(score))
            return cands[i].copy(), float(vals[i])
        vals = np.where(score >= 1.0, vals, -np.inf)
    order = np.argsort(-vals, kind="stable")
    best_i = int(order[0])
    best_u, best_v = cands[best_i].copy(), float(vals[best_i])
    starts: list[np.ndarray] = []
    for i in order:
        if len(starts) >= n_polish or not np.isfinite(vals[i]):
            break
        u = cands[i]
        if all(np.max(np.abs(u - s)) > 1e-6 for s in starts):
            starts.append(u)

    def neg(u: np.ndarray) -> tuple[float, np.ndarray]:
        v, g = fun(u[None, :], grad=True)
        v0, g0 = float(v[0]), g[0]
        if not (np.isfinite(v0) and np.all(np.isfinite(g0))):
            return 1e300, np.zeros(d)
        return -v0, -g0

    box = [(-0.5, 1.5) if j in periodic else (0.0, 1.0) for j in range(d)]  # periodic: across the seam
    for u0 in starts:
        res = minimize(neg, u0, jac=True, method="L-BFGS-B", bounds=box, options={"maxiter": POLISH_MAXITER})
        u = wrap(res.x[None, :], periodic)[0]
        if novelty is not None and not novelty(u[None, :])[0] >= 1.0:
            continue
        v = float(np.asarray(fun(u[None, :]))[0])
        if np.isfinite(v) and v > best_v:
            best_u, best_v = u, v
    return best_u, best_v
