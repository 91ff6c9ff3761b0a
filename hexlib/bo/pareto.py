"""Pareto dominance and hypervolume (minimisation).

Row ``a`` dominates row ``b`` when ``a <= b`` in every objective and
``a < b`` in at least one.
"""

from __future__ import annotations

import numpy as np

__all__ = ["hypervolume", "pareto_front"]


def _as_objectives(Y, name: str = "Y") -> np.ndarray:
    try:
        Y = np.array(Y, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be a numeric array of shape (n, k); got {Y!r}") from exc
    if Y.ndim == 1:
        Y = Y[:, None]
    if Y.ndim != 2 or Y.shape[1] < 1:
        raise ValueError(f"{name} must have shape (n, k) with k >= 1; got shape {Y.shape}")
    return Y


def pareto_front(Y) -> np.ndarray:
    """Mask of the non-dominated rows of Y (minimisation).

    Args:
        Y: Objective values, shape (n x k). Rows with a NaN are never on the
            front (and dominate nothing); equal rows are all kept.

    Returns:
        Boolean array of shape (n,), True for non-dominated rows.
    """
    Y = _as_objectives(Y)
    n = Y.shape[0]
    valid = ~np.any(np.isnan(Y), axis=1)
    mask = valid.copy()
    idx = np.flatnonzero(valid)
    V = Y[idx]
    # Chunked O(n^2 k) comparison: fine for the few thousand points here.
    chunk = max(1, 2_000_000 // max(1, len(V) * Y.shape[1]))
    for start in range(0, len(V), chunk):
        B = V[start:start + chunk]  # candidates to test
        le = np.all(V[None, :, :] <= B[:, None, :], axis=2)
        lt = np.any(V[None, :, :] < B[:, None, :], axis=2)
        dominated = np.any(le & lt, axis=1)
        mask[idx[start:start + chunk]] = ~dominated
    return mask if n else np.zeros(0, dtype=bool)


def _hv2(P: np.ndarray, ref: np.ndarray) -> float:
    """Exact 2-D hypervolume by a sweep; all rows of P strictly below ref."""
    P = P[np.lexsort((P[:, 1], P[:, 0]))]
    m = np.minimum.accumulate(P[:, 1])
    prev = np.concatenate([[ref[1]], m[:-1]])
    return float(np.sum((ref[0] - P[:, 0]) * (prev - m)))


def _hv(P: np.ndarray, ref: np.ndarray) -> float:
    """Exact hypervolume by slicing along the last objective (HSO)."""
    if len(P) == 0:
        return 0.0
    k = P.shape[1]
    if k == 1:
        return float(ref[0] - P[:, 0].min())
    P = P[pareto_front(P)]
    if k == 2:
        return _hv2(P, ref)
    P = P[np.argsort(P[:, -1], kind="stable")]
    total = 0.0
    for i in range(len(P)):
        hi = P[i + 1, -1] if i + 1 < len(P) else ref[-1]
        depth = hi - P[i, -1]
        if depth > 0:
            total += depth * _hv(P[: i + 1, :-1], ref[:-1])
    return float(total)


def hypervolume(Y, ref) -> float:
    """Hypervolume dominated by Y and bounded by the reference point ref.

    Exact: a sweep for two objectives, recursive slicing along the last
    objective for more (exponential in k, fine for small fronts).

    Args:
        Y: Objective values, shape (n x k); rows not strictly better than
            ref in every objective (or with a NaN) contribute nothing.
        ref: Reference point, shape (k,), finite.

    Returns:
        The hypervolume (0.0 for an empty contribution).

    Raises:
        ValueError: If ref is not finite or its length differs from k.
    """
    Y = _as_objectives(Y)
    ref = np.asarray(ref, dtype=float).reshape(-1)
    if ref.shape[0] != Y.shape[1] or not np.all(np.isfinite(ref)):
        raise ValueError(f"ref must be {Y.shape[1]} finite numbers (one per objective); got {ref.tolist()}")
    inside = np.all(Y < ref, axis=1) & ~np.any(np.isnan(Y), axis=1)
    return _hv(Y[inside], ref)
