"""Benchmark functions with known optima, for tests and the benchmark.

Each function object is callable on one point x of shape (d,) (or a batch
(n x d), returning (n,)) and carries ``bounds`` (d, 2) and its known optimum.
"""

from __future__ import annotations

import numpy as np

__all__ = ["Branin", "Hartmann6", "MovingOptimum", "Rosenbrock", "Shekel", "ZDT1"]


class Branin:
    """Branin-Hoo on [-5, 10] x [0, 15]; three global minima, f* = 0.397887."""

    bounds = np.array([[-5.0, 10.0], [0.0, 15.0]])
    optimum_value = 0.397887357729738
    optimizers = np.array([[-np.pi, 12.275], [np.pi, 2.275], [9.42477796, 2.475]])

    def __call__(self, x):
        x = np.asarray(x, dtype=float)
        x1, x2 = x[..., 0], x[..., 1]
        b, c, t = 5.1 / (4 * np.pi**2), 5.0 / np.pi, 1.0 / (8 * np.pi)
        return (x2 - b * x1**2 + c * x1 - 6.0) ** 2 + 10.0 * (1 - t) * np.cos(x1) + 10.0


class Hartmann6:
    """Hartmann 6-D on [0, 1]^6; global minimum f* = -3.32237."""

    bounds = np.array([[0.0, 1.0]] * 6)
    optimum_value = -3.32236801141551
    optimizer = np.array([0.20168952, 0.15001069, 0.47687398, 0.27533243, 0.31165162, 0.65730054])
    _alpha = np.array([1.0, 1.2, 3.0, 3.2])
    _A = np.array([
        [10, 3, 17, 3.5, 1.7, 8],
        [0.05, 10, 17, 0.1, 8, 14],
        [3, 3.5, 1.7, 10, 17, 8],
        [17, 8, 0.05, 10, 0.1, 14],
    ])
    _P = 1e-4 * np.array([
        [1312, 1696, 5569, 124, 8283, 5886],
        [2329, 4135, 8307, 3736, 1004, 9991],
        [2348, 1451, 3522, 2883, 3047, 6650],
        [4047, 8828, 8732, 5743, 1091, 381],
    ])

    def __call__(self, x):
        x = np.asarray(x, dtype=float)
        inner = np.sum(self._A * (x[..., None, :] - self._P) ** 2, axis=-1)
        return -np.sum(self._alpha * np.exp(-inner), axis=-1)


class Shekel:
    """Shekel-m (m = 5, 7 or 10) on [0, 10]^4; f* = -10.5364 near (4, 4, 4, 4) for m = 10."""

    bounds = np.array([[0.0, 10.0]] * 4)
    _beta = 0.1 * np.array([1, 2, 2, 4, 4, 6, 3, 7, 5, 5], dtype=float)
    _C = np.array([
        [4, 1, 8, 6, 3, 2, 5, 8, 6, 7],
        [4, 1, 8, 6, 7, 9, 3, 1, 2, 3.6],
        [4, 1, 8, 6, 3, 2, 5, 8, 6, 7],
        [4, 1, 8, 6, 7, 9, 3, 1, 2, 3.6],
    ], dtype=float)
    _optimum_values = {5: -10.1532, 7: -10.4029, 10: -10.536443}

    def __init__(self, m: int = 10) -> None:
        if m not in self._optimum_values:
            raise ValueError(f"m must be 5, 7 or 10; got {m!r}")
        self.m = m
        self.optimum_value = self._optimum_values[m]
        self.optimizer = np.array([4.00074686, 3.99950947, 4.00074686, 3.99950947])  # m = 10

    def __call__(self, x):
        x = np.asarray(x, dtype=float)
        C = self._C[:, : self.m].T  # (m, 4)
        d2 = np.sum((x[..., None, :] - C) ** 2, axis=-1)
        return -np.sum(1.0 / (d2 + self._beta[: self.m]), axis=-1)


class Rosenbrock:
    """Rosenbrock in d dimensions on [-2, 2]^d; minimum 0 at (1, ..., 1)."""

    optimum_value = 0.0

    def __init__(self, dim: int = 4) -> None:
        self.dim = dim
        self.bounds = np.array([[-2.0, 2.0]] * dim)
        self.optimizer = np.ones(dim)

    def __call__(self, x):
        x = np.asarray(x, dtype=float)
        return np.sum(100.0 * (x[..., 1:] - x[..., :-1] ** 2) ** 2 + (1 - x[..., :-1]) ** 2, axis=-1)


class ZDT1:
    """ZDT1 bi-objective problem on [0, 1]^d (minimise both objectives).

    The Pareto front is ``f2 = 1 - sqrt(f1)`` for f1 in [0, 1], reached with
    x_2 = ... = x_d = 0.
    """

    n_objectives = 2

    def __init__(self, dim: int = 3) -> None:
        if dim < 2:
            raise ValueError(f"dim must be >= 2; got {dim}")
        self.dim = dim
        self.bounds = np.array([[0.0, 1.0]] * dim)

    def __call__(self, x):
        x = np.asarray(x, dtype=float)
        f1 = x[..., 0]
        g = 1.0 + 9.0 / (self.dim - 1) * np.sum(x[..., 1:], axis=-1)
        f2 = g * (1.0 - np.sqrt(f1 / g))
        return np.stack([f1, f2], axis=-1)

    @staticmethod
    def front(n: int = 100) -> np.ndarray:
        """n points of the true Pareto front, shape (n x 2)."""
        f1 = np.linspace(0.0, 1.0, n)
        return np.stack([f1, 1.0 - np.sqrt(f1)], axis=-1)

    @staticmethod
    def front_hypervolume(ref) -> float:
        """Exact hypervolume of the true front for a reference point ref >= (1, 1)."""
        r1, r2 = float(ref[0]), float(ref[1])
        if r1 < 1.0 or r2 < 1.0:
            raise ValueError(f"ref must be >= (1, 1); got {ref!r}")
        return r1 * r2 - 1.0 / 3.0


class MovingOptimum:
    """Contextual test function whose optimum moves with the context.

    ``f(theta, c) = (1 + c) * ||theta - theta*(c)||^2 + 0.2 * c`` on
    theta in [0, 1]^2, c in [0, 1], with
    ``theta*(c) = (0.2 + 0.6 c, 0.5 + 0.3 sin(pi c))``.
    """

    bounds = np.array([[0.0, 1.0], [0.0, 1.0]])
    context_bounds = np.array([[0.0, 1.0]])

    @staticmethod
    def optimum(c) -> np.ndarray:
        """The minimiser theta*(c), shape (2,)."""
        c = float(np.asarray(c, dtype=float).reshape(-1)[0])
        return np.array([0.2 + 0.6 * c, 0.5 + 0.3 * np.sin(np.pi * c)])

    def __call__(self, theta, c) -> float:
        theta = np.asarray(theta, dtype=float)
        cc = float(np.asarray(c, dtype=float).reshape(-1)[0])
        return float((1.0 + cc) * np.sum((theta - self.optimum(cc)) ** 2) + 0.2 * cc)
