"""ParEGO multi-objective Bayesian optimisation (Knowles 2006).

Each iteration draws a weight vector from the simplex lattice
``{lambda : lambda_j in {0, 1/s, ..., 1}, sum lambda = 1}``, normalises every
objective to [0, 1] by its observed range, scalarises with the augmented
Chebyshev function

    f_lambda(x) = max_j(lambda_j f_j(x)) + rho * sum_j(lambda_j f_j(x)),

fits the GP to the scalarised values, and maximises expected improvement.
"""

from __future__ import annotations

import itertools

import numpy as np

from ._utils import check_float, check_point, check_points, check_positive_int
from .optimizer import BaseOptimizer
from .pareto import pareto_front

__all__ = ["ParEGO", "simplex_lattice"]


def simplex_lattice(k: int, s: int) -> np.ndarray:
    """All weight vectors with entries in {0, 1/s, ..., 1} summing to 1.

    Args:
        k: Number of objectives.
        s: Lattice divisions.

    Returns:
        Array of shape (C(s + k - 1, k - 1) x k), in lexicographic order.
    """
    rows = [c for c in itertools.product(range(s + 1), repeat=k - 1) if sum(c) <= s]
    W = np.array([list(c) + [s - sum(c)] for c in rows], dtype=float) / s
    return W


def _default_divisions(k: int) -> int:
    # Knowles (2006): s = 10 for two objectives (11 vectors), s = 4 for three (15).
    return {1: 1, 2: 10, 3: 4}.get(k, 3)


class ParEGO(BaseOptimizer):
    """Multi-objective BO by random augmented-Chebyshev scalarisations.

    Args:
        bounds: Box of shape (d, 2).
        n_objectives: Number of objectives k >= 2.
        n_divisions: Lattice divisions s of the weight simplex (default 10
            for k = 2, 4 for k = 3, 3 beyond).
        rho: Augmentation coefficient of the Chebyshev scalarisation.
        acquisition: ``"ei"`` (as in ParEGO) or ``"ucb"``.
        n_initial, kappa, n_candidates, n_polish, gp_restarts, seed: As in
            :class:`~hexlib.bo.optimizer.BayesOpt`.

    Attributes:
        weights_: Lattice of weight vectors (n_weights x k).
        weight_: Weight vector of the last model-based ask (k,), or None.
    """

    def __init__(
        self,
        bounds,
        n_objectives: int = 2,
        n_divisions: int | None = None,
        rho: float = 0.05,
        acquisition: str = "ei",
        n_initial: int = 10,
        kappa: float = 2.0,
        n_candidates: int = 1024,
        n_polish: int = 5,
        gp_restarts: int = 3,
        seed=None,
    ) -> None:
        self.n_objectives = check_positive_int(n_objectives, "n_objectives", 2)
        self.n_divisions = None if n_divisions is None else check_positive_int(n_divisions, "n_divisions", 1)
        self.rho = check_float(rho, "rho", 0.0)
        self._n_objectives = self.n_objectives
        self._init_common(bounds, acquisition, n_initial, kappa, n_candidates, n_polish, gp_restarts, seed)
        self._reset()

    def _reset(self) -> None:
        super()._reset()
        s = self.n_divisions or _default_divisions(self.n_objectives)
        self.weights_ = simplex_lattice(self.n_objectives, s)
        self.weight_: np.ndarray | None = None

    # -------------------------------------------------------------- ask/tell
    def ask(self, n: int | None = None) -> np.ndarray:
        """Next point to evaluate (d,), or ``n`` distinct points (n x d) for parallel workers.

        Each model-based point of a batch draws its own weight vector; the
        points before it are believed observed at the model's prediction.
        """
        return self._ask_points(n)

    def tell(self, x, y) -> None:
        """Record the objective vector ``y`` (k,) observed at ``x`` (d,).

        Any non-finite entry marks the evaluation failed.

        Raises:
            ValueError: On a wrong length or out-of-bounds x, or y not of
                length n_objectives.
        """
        x = check_point(x, self.bounds, "x", "bounds")
        self._record(x, np.empty(0), self._check_y(y))

    def tell_many(self, X, Y) -> None:
        """Record several evaluations: X (n x d), Y (n x k)."""
        X = check_points(X, self.bounds, "X", "bounds")
        Y = self._check_values(Y, X.shape[0], "Y")
        for xi, yi in zip(X, Y):
            self._record(xi, np.empty(0), yi)

    def minimize(self, f, n_iter: int, progress: bool = False) -> tuple[np.ndarray, np.ndarray]:
        """Run ``n_iter`` evaluations of the vector objective ``f``; returns :meth:`pareto`."""
        self._ask_tell_loop(f, n_iter, progress)
        return self.pareto()

    def pareto(self) -> tuple[np.ndarray, np.ndarray]:
        """Observed non-dominated evaluations.

        Returns:
            ``(X, Y)`` of shapes (m x d) and (m x k), failed evaluations
            excluded.
        """
        ok = ~self.failed_
        X, Y = self.X_[ok], self.Y_[ok]
        m = pareto_front(Y)
        return X[m].copy(), Y[m].copy()

    @property
    def best(self):
        """Not defined for several objectives: use :meth:`pareto`."""
        raise AttributeError("ParEGO has no single best evaluation; use pareto()")

    # -------------------------------------------------------------- modelling
    def _before_fit(self) -> None:
        self.weight_ = self.weights_[int(self.rng_.integers(len(self.weights_)))].copy()

    def _target_key(self):
        return None if self.weight_ is None else self.weight_.tolist()

    def scalarize(self, Y: np.ndarray, weight: np.ndarray) -> np.ndarray:
        """Augmented Chebyshev values (n,) of Y (n x k), normalised by the observed ranges."""
        ok = ~self.failed_
        ref = self.Y_[ok] if ok.any() else np.zeros((1, self.n_objectives))
        lo, hi = ref.min(axis=0), ref.max(axis=0)
        span = np.where(hi - lo > 0, hi - lo, 1.0)
        Z = (np.asarray(Y, dtype=float) - lo) / span
        wz = Z * weight
        return wz.max(axis=1) + self.rho * wz.sum(axis=1)

    def _targets(self) -> np.ndarray:
        ok = ~self.failed_
        w = self.weight_ if self.weight_ is not None else self.weights_[0]
        out = np.zeros(self.n_observations)
        if ok.any():
            out[ok] = self.scalarize(self.Y_[ok], w)
            out[~ok] = out[ok].max()
        return out

    def _extra_state(self):
        arrays = {"weight": self.weight_} if self.weight_ is not None else {}
        return {}, arrays

    def _set_extra_state(self, meta, arrays) -> None:
        self.weight_ = arrays["weight"].copy() if "weight" in arrays else None
