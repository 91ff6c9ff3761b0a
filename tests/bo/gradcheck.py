"""Gradient checks that hold on every x86-64 CPU.

A central difference at a tiny step (h = 1e-6) is dominated by rounding: the function's last bits, which
BLAS/LAPACK kernels and numpy's SIMD loops set differently on different CPUs, are divided by h. On a GP
fitted with a noise variance 1e-7 of its signal's, that left 2e-6 of error at h = 1e-6 on one CPU and
passed on another. These checks instead take a step suited to the inputs' scale (the unit box, or log
hyperparameters) and cancel the truncation error by Richardson extrapolation of the differences at h and
h/2, so both error terms are small and known:

* truncation: O(h⁴), about 1e-11 of the fifth derivative at h = 3e-3;
* rounding: ε_f / h, with ε_f the absolute rounding of f. A GP posterior or likelihood is computed
  through a Cholesky solve whose relative error is at most cond(K)·eps; the fits here have noise floors of
  at least 1e-8 of the signal variance, so cond(K) ≲ 1e8 and ε_f ≲ 2e-8·|f|, i.e. ≲ 1e-5·|f| after /h.

The tolerance is those two bounds, not a margin around one machine's digits, and it still catches a wrong
gradient: ``tests/bo/test_gradcheck.py`` shows it failing on a gradient 0.1% off and on one with a chain-rule
factor missing.
"""
from __future__ import annotations

import numpy as np

#: The step: a few thousandths of the inputs' scale.
STEP = 3e-3
#: Relative rounding of a GP computation (cond(K)·eps for cond(K) ≤ 1e8, see the module docstring).
ROUNDING = 1e8 * np.finfo(float).eps
#: Agreement asked of analytic and extrapolated gradients beyond the error bounds, relative to the largest
#: gradient component.
RTOL = 1e-5


def richardson(f, X, h: float = STEP) -> np.ndarray:
    """∂f/∂x_j by central differences at h and h/2, Richardson-extrapolated (truncation error O(h⁴)).

    Args:
        f: a function of X (shape (m x d), or (d,)) returning (m,) values (or a scalar).
        X: where to differentiate.
        h: the larger step.

    Returns:
        (m x d) derivatives (or (d,) for a vector X).
    """
    X = np.asarray(X, dtype=float)
    cols = []
    for j in range(X.shape[-1]):
        e = np.zeros(X.shape[-1])
        e[j] = 1.0

        def diff(s):
            return (np.asarray(f(X + s * e), dtype=float) - np.asarray(f(X - s * e), dtype=float)) / (2 * s)

        cols.append((4 * diff(h / 2) - diff(h)) / 3)
    return np.stack(cols, axis=-1)


def assert_gradient(analytic, f, X, h: float = STEP, rtol: float = RTOL, rounding: float = ROUNDING) -> None:
    """Assert that ``analytic`` (the gradient of ``f`` at ``X``) equals the extrapolated difference quotient.

    Each point's allowed error is ``rtol`` × its largest gradient component plus the rounding bound
    ``rounding`` × |f| / h there (see the module docstring): points where f is steep or large get a tolerance of
    their own size.
    """
    X = np.asarray(X, dtype=float)
    numeric = richardson(f, X, h)
    analytic = np.asarray(analytic, dtype=float)
    scale = np.maximum(np.abs(analytic), np.abs(numeric)).max(axis=-1, keepdims=True)
    fscale = np.abs(np.asarray(f(X), dtype=float))[..., None]
    error = np.abs(analytic - numeric)
    np.testing.assert_array_less(error, np.broadcast_to(rtol * scale + rounding * fscale / h, error.shape),
                                 err_msg="analytic gradient against the extrapolated difference quotient")
