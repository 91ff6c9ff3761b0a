"""Elementwise math for the trial path that gives the same bits on every x86-64 CPU.

A trial must not depend on the machine that computes it. Two parts of numpy do:

* **BLAS.** ``@``, ``np.dot`` and ``np.matmul`` on floats go to OpenBLAS, which picks its kernels by
  CPU at run time (``OPENBLAS_CORETYPE`` forces one): another kernel sums in another order, with or
  without fused multiply-adds. The trial path uses no matrix product; sums over a few terms are written
  out as elementwise multiplies and adds, which IEEE 754 rounds the same everywhere.
* **SIMD transcendental loops.** numpy dispatches some float64 functions to SIMD code chosen by CPU
  (its own AVX-512 ``exp``/``log``, SVML-based loops on AVX-512 machines), whose last bit can differ
  from the C library's. The functions here take the C library's route on every CPU: ``exp``, ``cos``
  and ``sin`` through numpy's complex exponential, which calls the C library's ``cexp`` (no SIMD loop
  exists for it), and ``atan2`` through Python's :mod:`math`. ``tests/test_libm.py`` checks that they
  equal :mod:`math` element by element.

What remains CPU-dependent lies outside the trial: the optimisers' GP fits use LAPACK through scipy
(``python -m hexlib.bench sim --blas-check`` shows the trials bit-identical under several OpenBLAS
kernels and numpy dispatch levels).
"""
from __future__ import annotations

import math

import numpy as np

_ATAN2 = np.frompyfunc(math.atan2, 2, 1)


def _cexp(real, imag) -> np.ndarray:
    """exp(real + i·imag) by the C library, elementwise (complex128)."""
    real, imag = np.broadcast_arrays(np.asarray(real, dtype=float), np.asarray(imag, dtype=float))
    z = np.empty(real.shape, dtype=complex)
    z.real, z.imag = real, imag
    return np.exp(z)


def exp(x) -> np.ndarray:
    """e**x, elementwise, as the C library's ``exp`` rounds it."""
    x = np.asarray(x, dtype=float)
    return _cexp(x, np.zeros_like(x)).real.copy()


def cos_sin(x) -> tuple[np.ndarray, np.ndarray]:
    """(cos x, sin x), elementwise, as the C library's ``cos`` and ``sin`` round them."""
    x = np.asarray(x, dtype=float)
    z = _cexp(np.zeros_like(x), x)
    return z.real.copy(), z.imag.copy()


def cos(x) -> np.ndarray:
    """cos x, elementwise (see :func:`cos_sin`)."""
    return cos_sin(x)[0]


def sin(x) -> np.ndarray:
    """sin x, elementwise (see :func:`cos_sin`)."""
    return cos_sin(x)[1]


def expi(x) -> np.ndarray:
    """e**(i·x) = cos x + i sin x, elementwise (complex128; see :func:`cos_sin`)."""
    x = np.asarray(x, dtype=float)
    return _cexp(np.zeros_like(x), x)


def atan2(y, x) -> np.ndarray:
    """atan2(y, x), elementwise, by the C library (through :func:`math.atan2`)."""
    out = _ATAN2(np.asarray(y, dtype=float), np.asarray(x, dtype=float))
    return np.asarray(out, dtype=float)


def dot(a, b) -> np.ndarray:
    """Σ_k a[..., k] · b[..., k] over the last axis, summed left to right (no BLAS; broadcasts)."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    out = a[..., 0] * b[..., 0]
    for k in range(1, max(a.shape[-1], b.shape[-1])):
        out = out + a[..., k] * b[..., k]
    return out


def rotate_rows(points, rot) -> np.ndarray:
    """``points @ rot`` for row vectors (..., 3) and a (3, 3) matrix, without BLAS."""
    points, rot = np.asarray(points, dtype=float), np.asarray(rot, dtype=float)
    return np.stack([dot(points, rot[:, j]) for j in range(rot.shape[1])], axis=-1)
