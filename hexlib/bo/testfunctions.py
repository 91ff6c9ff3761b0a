"""Benchmark functions with known optima, for tests and the benchmark.

Each function object is callable on one point x of shape (d,) (or a batch
(n x d), returning (n,)) and carries ``bounds`` (d, 2) and its known optimum.
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "DTLZ2",
    "Ackley",
    "Alpine1",
    "Branin",
    "Colville",
    "ContextualHartmann",
    "Hartmann3",
    "Hartmann4",
    "Hartmann6",
    "Levy",
    "Michalewicz",
    "MovingOptimum",
    "Noisy",
    "Perm",
    "PhaseValley",
    "Rosenbrock",
    "Shekel",
    "StyblinskiTang",
    "Wells",
    "ZDT1",
    "ZDT2",
]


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
    """Hartmann 6-D on [0, 1]^6; global minimum f* = -3.32237, a side basin's floor at -3.20316."""

    bounds = np.array([[0.0, 1.0]] * 6)
    optimum_value = -3.32236801141551
    side_value = -3.2031619183962157  # the second-deepest local minimum, near (0.405, 0.882, 0.846, 0.574, 0.139, 0.038)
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


class Hartmann4(Hartmann6):
    """Hartmann 4-D on [0, 1]^4 (Hartmann-6's first four coordinates); f* = -3.72984, a side basin's floor at -3.53010.

    The side basin's minimum lies near (0.402, 0.829, 0.772, 0.556), 0.9 (unit cube) from the optimum.
    """

    bounds = np.array([[0.0, 1.0]] * 4)
    optimum_value = -3.7298405844855913
    side_value = -3.530097926574813
    optimizer = np.array([0.18739527, 0.19415152, 0.55791777, 0.26477962])
    _A = Hartmann6._A[:, :4]
    _P = Hartmann6._P[:, :4]


class Hartmann3:
    """Hartmann 3-D on [0, 1]^3; global minimum f* = -3.86278."""

    bounds = np.array([[0.0, 1.0]] * 3)
    optimum_value = -3.86278214782076
    optimizer = np.array([0.114614, 0.555649, 0.852547])
    _alpha = np.array([1.0, 1.2, 3.0, 3.2])
    _A = np.array([[3.0, 10, 30], [0.1, 10, 35], [3.0, 10, 30], [0.1, 10, 35]])
    _P = 1e-4 * np.array([[3689, 1170, 2673], [4699, 4387, 7470], [1091, 8732, 5547], [381, 5743, 8828]])

    def __call__(self, x):
        x = np.asarray(x, dtype=float)
        inner = np.sum(self._A * (x[..., None, :] - self._P) ** 2, axis=-1)
        return -np.sum(self._alpha * np.exp(-inner), axis=-1)


class Ackley:
    """Ackley in d dimensions on [-32.768, 32.768]^d; minimum 0 at the origin."""

    optimum_value = 0.0

    def __init__(self, dim: int = 5) -> None:
        self.dim = dim
        self.bounds = np.array([[-32.768, 32.768]] * dim)
        self.optimizer = np.zeros(dim)

    def __call__(self, x):
        x = np.asarray(x, dtype=float)
        a = -20.0 * np.exp(-0.2 * np.sqrt(np.mean(x * x, axis=-1)))
        b = -np.exp(np.mean(np.cos(2.0 * np.pi * x), axis=-1))
        return a + b + 20.0 + np.e


class Levy:
    """Levy in d dimensions on [-10, 10]^d; minimum 0 at (1, ..., 1)."""

    optimum_value = 0.0

    def __init__(self, dim: int = 4) -> None:
        self.dim = dim
        self.bounds = np.array([[-10.0, 10.0]] * dim)
        self.optimizer = np.ones(dim)

    def __call__(self, x):
        w = 1.0 + (np.asarray(x, dtype=float) - 1.0) / 4.0
        head = np.sin(np.pi * w[..., 0]) ** 2
        mid = np.sum((w[..., :-1] - 1.0) ** 2 * (1.0 + 10.0 * np.sin(np.pi * w[..., :-1] + 1.0) ** 2), axis=-1)
        tail = (w[..., -1] - 1.0) ** 2 * (1.0 + np.sin(2.0 * np.pi * w[..., -1]) ** 2)
        return head + mid + tail


class Michalewicz:
    """Michalewicz (m = 10) in d dimensions on [0, pi]^d; f* = -4.687658 for d = 5."""

    _optimum_values = {2: -1.80130341, 5: -4.687658, 10: -9.66015}

    def __init__(self, dim: int = 5) -> None:
        self.dim = dim
        self.bounds = np.array([[0.0, np.pi]] * dim)
        self.optimum_value = self._optimum_values.get(dim, float("nan"))

    def __call__(self, x):
        x = np.asarray(x, dtype=float)
        i = np.arange(1, self.dim + 1)
        return -np.sum(np.sin(x) * np.sin(i * x * x / np.pi) ** 20, axis=-1)


class StyblinskiTang:
    """Styblinski-Tang in d dimensions on [-5, 5]^d; f* = -39.16617 d at x_i = -2.903534."""

    def __init__(self, dim: int = 6) -> None:
        self.dim = dim
        self.bounds = np.array([[-5.0, 5.0]] * dim)
        self.optimum_value = -39.16616570377142 * dim
        self.optimizer = np.full(dim, -2.903534027771178)

    def __call__(self, x):
        x = np.asarray(x, dtype=float)
        return 0.5 * np.sum(x**4 - 16.0 * x**2 + 5.0 * x, axis=-1)


class Noisy:
    """A test function observed with additive Gaussian noise N(0, sd^2).

    Calls return noisy values drawn from a Generator seeded by ``seed``
    (so a run is reproducible); :meth:`true` is the noise-free function.

    Args:
        f: Noise-free test function (callable with ``bounds``).
        sd: Noise standard deviation.
        seed: Seed of the noise stream.
    """

    def __init__(self, f, sd: float, seed: int = 0) -> None:
        self.f, self.sd = f, float(sd)
        self.bounds = f.bounds
        self.optimum_value = f.optimum_value
        self.rng = np.random.default_rng(seed)

    def true(self, x):
        """Noise-free value(s) at x, shape () or (n,)."""
        return self.f(x)

    def __call__(self, x):
        v = np.asarray(self.f(x), dtype=float)
        noisy = v + self.sd * self.rng.standard_normal(v.shape)
        return float(noisy) if noisy.ndim == 0 else noisy


class Shekel:
    """Shekel-m (m = 5, 7 or 10) on [0, 10]^4; f* = -10.5364 near (4, 4, 4, 4) for m = 10.

    ``side_value`` is the second-deepest local minimum: -5.17565 near (8, 8, 8, 8) for m = 10, -5.10077
    there for m = 5 (L-BFGS-B from each centre).
    """

    bounds = np.array([[0.0, 10.0]] * 4)
    _beta = 0.1 * np.array([1, 2, 2, 4, 4, 6, 3, 7, 5, 5], dtype=float)
    _C = np.array([
        [4, 1, 8, 6, 3, 2, 5, 8, 6, 7],
        [4, 1, 8, 6, 7, 9, 3, 1, 2, 3.6],
        [4, 1, 8, 6, 3, 2, 5, 8, 6, 7],
        [4, 1, 8, 6, 7, 9, 3, 1, 2, 3.6],
    ], dtype=float)
    _optimum_values = {5: -10.15319967905822, 7: -10.4029, 10: -10.536443}
    _side_values = {5: -5.100772140331985, 10: -5.175646763018194}

    def __init__(self, m: int = 10) -> None:
        if m not in self._optimum_values:
            raise ValueError(f"m must be 5, 7 or 10; got {m!r}")
        self.m = m
        self.optimum_value = self._optimum_values[m]
        self.side_value = self._side_values.get(m, float("nan"))
        self.optimizer = np.array([4.00074686, 3.99950947, 4.00074686, 3.99950947])  # m = 10

    def __call__(self, x):
        x = np.asarray(x, dtype=float)
        C = self._C[:, : self.m].T  # (m, 4)
        d2 = np.sum((x[..., None, :] - C) ** 2, axis=-1)
        return -np.sum(1.0 / (d2 + self._beta[: self.m]), axis=-1)


class Wells:
    """Wells of similar depth on [0, 1]^d: a multimodal landscape with known basins.

    ``f(x) = -sum_k a_k * phi(q_k(x))`` with ``q_k(x) = sum_j ((x_j - c_kj) / w_kj)^2``,
    ``phi(q) = exp(-q / 2)`` (``shape="gauss"``, Hartmann-type: flat between the wells) or
    ``phi(q) = 1 / (1 + q)`` (``shape="cauchy"``, Shekel-type: every well's slope reaches
    across the box). The centres c_k lie in [0.15, 0.85]^d at least ``separation`` apart and
    the widths w_kj vary by well and by axis (anisotropic, from 0.6 to 1.4 times ``width``),
    both drawn from ``seed`` (numpy's PCG64 stream, stable across versions). The depths a_k
    are given, so the basins' minima differ by a few per cent: a run that lands in the
    wrong one has to leave it to find the global minimum.

    The local minima (one per well) are found at construction by L-BFGS-B from each centre.

    Args:
        dim: d.
        depths: a_k, one per well; the first is the deepest.
        width: Typical well width (unit-cube units).
        shape: ``"gauss"`` or ``"cauchy"``.
        seed: Seed of the centres and widths.
        separation: Minimum distance between centres, in units of ``sqrt(d)``.

    Attributes:
        minima: The distinct local minimisers (m x d, m <= k), deepest first.
        minima_values: f at them (m,), ascending.
        optimizer, optimum_value: The global minimum.
        side_value: The second-deepest minimum: a run whose best value is no better has not
            reached the global basin's floor below the side basins' level.
    """

    def __init__(self, dim: int, depths, width: float, shape: str = "gauss", seed: int = 0,
                 separation: float = 0.25) -> None:
        from scipy.optimize import minimize

        if shape not in ("gauss", "cauchy"):
            raise ValueError(f"shape must be 'gauss' or 'cauchy'; got {shape!r}")
        self.dim, self.shape = int(dim), shape
        self.bounds = np.array([[0.0, 1.0]] * self.dim)
        self.depths = np.asarray(depths, dtype=float)
        rng = np.random.default_rng(seed)
        centres: list[np.ndarray] = []
        while len(centres) < len(self.depths):
            c = 0.15 + 0.7 * rng.random(self.dim)
            if all(np.linalg.norm(c - o) >= separation * np.sqrt(self.dim) for o in centres):
                centres.append(c)
        self.centres = np.array(centres)
        self.widths = width * (0.6 + 0.8 * rng.random((len(self.depths), self.dim)))
        found = []
        for c in self.centres:
            res = minimize(lambda x: float(self(x)), c, method="L-BFGS-B", bounds=self.bounds, tol=1e-14)
            found.append((float(res.fun), res.x))
        found.sort(key=lambda t: t[0])
        distinct: list[tuple[float, np.ndarray]] = []
        for v, x in found:  # wells that merged into one basin count once
            if all(np.linalg.norm(x - y) > 1e-3 for _, y in distinct):
                distinct.append((v, x))
        found = distinct
        self.minima = np.array([x for _, x in found])
        self.minima_values = np.array([v for v, _ in found])
        self.optimizer, self.optimum_value = self.minima[0].copy(), float(self.minima_values[0])
        self.side_value = float(self.minima_values[1])

    def __call__(self, x):
        x = np.asarray(x, dtype=float)
        q = np.sum(((x[..., None, :] - self.centres) / self.widths) ** 2, axis=-1)
        phi = np.exp(-0.5 * q) if self.shape == "gauss" else 1.0 / (1.0 + q)
        return -np.sum(self.depths * phi, axis=-1)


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


class Colville:
    """Colville on [-10, 10]^4; minimum 0 at (1, 1, 1, 1): two coupled Rosenbrock-like valleys."""

    bounds = np.array([[-10.0, 10.0]] * 4)
    optimum_value = 0.0
    optimizer = np.ones(4)

    def __call__(self, x):
        x = np.asarray(x, dtype=float)
        x1, x2, x3, x4 = (x[..., i] for i in range(4))
        return (100.0 * (x1**2 - x2) ** 2 + (x1 - 1.0) ** 2 + (x3 - 1.0) ** 2 + 90.0 * (x3**2 - x4) ** 2
                + 10.1 * ((x2 - 1.0) ** 2 + (x4 - 1.0) ** 2) + 19.8 * (x2 - 1.0) * (x4 - 1.0))


class Alpine1:
    """Alpine-1 in d dimensions on [-10, 10]^d: ``sum_i |x_i sin x_i + 0.1 x_i|``, minimum 0.

    Non-smooth: every coordinate's term is a V-shaped valley at 0 and wherever ``sin x_i = -0.1``, so the
    minimum 0 is reached on a grid of sharp valleys (0 among them).
    """

    optimum_value = 0.0

    def __init__(self, dim: int = 5) -> None:
        self.dim = dim
        self.bounds = np.array([[-10.0, 10.0]] * dim)
        self.optimizer = np.zeros(dim)

    def __call__(self, x):
        x = np.asarray(x, dtype=float)
        return np.sum(np.abs(x * np.sin(x) + 0.1 * x), axis=-1)


class Perm:
    """Perm(d, beta) on [-d, d]^d: ``sum_i (sum_j (j^i + beta) ((x_j / j)^i - 1))^2``, minimum 0 at x_j = j.

    Its values span many orders of magnitude (about 1e8 at a corner of the box for d = 4, beta = 10),
    with a long, flat valley near the optimum.
    """

    optimum_value = 0.0

    def __init__(self, dim: int = 4, beta: float = 10.0) -> None:
        self.dim, self.beta = int(dim), float(beta)
        self.bounds = np.array([[-float(dim), float(dim)]] * self.dim)
        self.optimizer = np.arange(1.0, dim + 1.0)

    def __call__(self, x):
        x = np.asarray(x, dtype=float)
        j = np.arange(1.0, self.dim + 1.0)
        i = j[:, None]  # (d, 1): the outer index
        inner = np.sum((j**i + self.beta) * ((x[..., None, :] / j) ** i - 1.0), axis=-1)  # (..., d)
        return np.sum(inner**2, axis=-1)


class PhaseValley:
    """A 3-d problem whose first input is a phase on [-pi, pi] (periodic), optimum near the seam.

    ``f(phi, a, b) = (1 - cos(phi - 2.8)) (1 + a^2) + (a - 0.3 - 0.2 sin phi)^2 + 0.5 (b - 0.5)^2`` on
    phi in [-pi, pi], a, b in [-1, 1]: minimum 0 at phi = 2.8 (0.34 from the seam at pi, where phi = -pi
    is the same gait), a = 0.3 + 0.2 sin 2.8, b = 0.5. Run it with ``periodic=[0]``.
    """

    bounds = np.array([[-np.pi, np.pi], [-1.0, 1.0], [-1.0, 1.0]])
    periodic = (0,)
    optimum_value = 0.0
    optimizer = np.array([2.8, 0.3 + 0.2 * np.sin(2.8), 0.5])

    def __call__(self, x):
        x = np.asarray(x, dtype=float)
        phi, a, b = x[..., 0], x[..., 1], x[..., 2]
        return (1.0 - np.cos(phi - 2.8)) * (1.0 + a * a) + (a - 0.3 - 0.2 * np.sin(phi)) ** 2 + 0.5 * (b - 0.5) ** 2


def _front_hypervolume(ref, area_above: float) -> float:
    """Hypervolume of a front in [0, 1]^2 below ref >= (1, 1), given the area it leaves above it."""
    r1, r2 = float(ref[0]), float(ref[1])
    if r1 < 1.0 or r2 < 1.0:
        raise ValueError(f"ref must be >= (1, 1); got {ref!r}")
    return r1 * r2 - area_above


class ZDT1:
    """ZDT1 bi-objective problem on [0, 1]^d (minimise both objectives).

    The Pareto front is ``f2 = 1 - sqrt(f1)`` for f1 in [0, 1], reached with
    x_2 = ... = x_d = 0.
    """

    n_objectives = 2
    _area_above_front = 1.0 / 3.0  # area of the unit square not dominated by the front

    def __init__(self, dim: int = 3) -> None:
        if dim < 2:
            raise ValueError(f"dim must be >= 2; got {dim}")
        self.dim = dim
        self.bounds = np.array([[0.0, 1.0]] * dim)

    @staticmethod
    def _shape(h):
        """f2 / g on the front as a function of h = f1 / g."""
        return 1.0 - np.sqrt(h)

    def __call__(self, x):
        x = np.asarray(x, dtype=float)
        f1 = x[..., 0]
        g = 1.0 + 9.0 / (self.dim - 1) * np.sum(x[..., 1:], axis=-1)
        f2 = g * self._shape(f1 / g)
        return np.stack([f1, f2], axis=-1)

    @classmethod
    def front(cls, n: int = 100) -> np.ndarray:
        """n points of the true Pareto front, shape (n x 2)."""
        f1 = np.linspace(0.0, 1.0, n)
        return np.stack([f1, cls._shape(f1)], axis=-1)

    @classmethod
    def front_hypervolume(cls, ref) -> float:
        """Exact hypervolume of the true front for a reference point ref >= (1, 1)."""
        return _front_hypervolume(ref, cls._area_above_front)


class ZDT2(ZDT1):
    """ZDT2 bi-objective problem on [0, 1]^d: a concave front ``f2 = 1 - f1^2`` at x_2.. = 0."""

    _area_above_front = 2.0 / 3.0

    @staticmethod
    def _shape(h):
        return 1.0 - h**2


class DTLZ2:
    """DTLZ2 with two objectives on [0, 1]^d; its front lies inside the box.

    ``g = sum_{i >= 2} (x_i - 0.5)^2`` (the distance term),
    ``f = (1 + g) * (cos(pi x_1 / 2), sin(pi x_1 / 2))``: the front is the
    quarter circle ``f1^2 + f2^2 = 1``, reached at x_2 = ... = x_d = 0.5.
    """

    n_objectives = 2

    def __init__(self, dim: int = 4) -> None:
        if dim < 2:
            raise ValueError(f"dim must be >= 2; got {dim}")
        self.dim = dim
        self.bounds = np.array([[0.0, 1.0]] * dim)

    @staticmethod
    def distance(x):
        """The distance term g(x) (0 on the front), shape () or (n,)."""
        x = np.asarray(x, dtype=float)
        return np.sum((x[..., 1:] - 0.5) ** 2, axis=-1)

    def __call__(self, x):
        x = np.asarray(x, dtype=float)
        r = 1.0 + self.distance(x)
        a = 0.5 * np.pi * x[..., 0]
        return np.stack([r * np.cos(a), r * np.sin(a)], axis=-1)

    @staticmethod
    def front_hypervolume(ref) -> float:
        """Exact hypervolume of the true front (unit quarter circle) for ref >= (1, 1)."""
        return _front_hypervolume(ref, np.pi / 4.0)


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


class ContextualHartmann:
    """Hartmann-6 with its last ``n_context`` inputs as the context.

    ``f(theta, c) = Hartmann6([theta, c])`` on theta in [0, 1]^(6 - n_context),
    c in [0, 1]^n_context: the optimum over theta moves, and its value
    changes, with the context.
    """

    def __init__(self, n_context: int = 2) -> None:
        if not 1 <= n_context <= 5:
            raise ValueError(f"n_context must be in [1, 5]; got {n_context!r}")
        self.n_context = n_context
        self.bounds = np.array([[0.0, 1.0]] * (6 - n_context))
        self.context_bounds = np.array([[0.0, 1.0]] * n_context)
        self._f = Hartmann6()

    def __call__(self, theta, c):
        theta = np.asarray(theta, dtype=float)
        c = np.broadcast_to(np.asarray(c, dtype=float), theta.shape[:-1] + (self.n_context,))
        v = self._f(np.concatenate([theta, c], axis=-1))
        return float(v) if np.ndim(v) == 0 else v
