"""Contextual Bayesian optimisation (Krause & Ong 2011; Metzen 2015).

One GP models the objective jointly over parameters theta (d) and context c
(d_c). ``ask(context=c)`` maximises the acquisition over theta with c held
fixed; the EI incumbent is the best *posterior mean at c* over the observed
thetas, ``min_i mu(theta_i, c)``, not the best value seen in any context.
``recommend(c)`` returns argmin over theta of the posterior mean at c, also
for a context never tried, so the optimiser generalises across contexts
(for example gait parameters across terrain slopes).

The GP's kernel is chosen by evidence by default (``kernel="auto"``: on the
fits that spend restarts both Matern-5/2 and the squared exponential are
fitted and the one of higher log posterior kept). A recommendation at an
unseen context is pure interpolation of the posterior mean across
contexts, and on a smooth response the Matern kernel's rougher sample paths
misplace its argmin: on MovingOptimum (40 evaluations, 10 seeds) the mean
regret at 8 unseen contexts is 0.0018 with Matern-5/2 and 0.00047 with the
kernel chosen by evidence (BoTorch, whose default is the squared
exponential: 0.0012).
"""

from __future__ import annotations

import numpy as np

from ._utils import check_bounds, check_point, check_points, from_unit, to_unit
from .optimizer import BaseOptimizer

__all__ = ["ContextualBO"]


class ContextualBO(BaseOptimizer):
    """Bayesian optimisation of f(theta, c) for a context c given at each ask.

    Args:
        bounds: Box of the optimised parameters theta, shape (d, 2).
        context_bounds: Box of the contexts c, shape (d_c, 2).
        kernel: The GP's kernel, ``"auto"`` (chosen by evidence),
            ``"matern52"`` or ``"rbf"`` (see
            :class:`~hexlib.bo.gp.GPSurrogate`).
        **kwargs: The shared arguments of
            :class:`~hexlib.bo.optimizer.BaseOptimizer` (``acquisition``,
            ``n_initial``, ``seed``, ``periodic``: indices of rows of
            ``bounds``, ...). The first ``n_initial`` asks return a Sobol
            design in theta (while fewer than ``n_initial`` evaluations are
            known).

    Example:
        >>> cbo = ContextualBO([[0, 1], [0, 1]], [[0, 1]], seed=0)
        >>> x = cbo.ask(context=[0.3]); cbo.tell(x, [0.3], 1.0)

    Attributes:
        X_, C_, Y_: Observed parameters (n x d), contexts (n x d_c), values (n,).
    """

    _legacy_params = {"kernel": "matern52", "periodic": ()}  # saves from before the options: Matern-5/2, no periodic

    def __init__(self, bounds, context_bounds, *, kernel: str = "auto", **kwargs) -> None:
        if kernel not in ("auto", "matern52", "rbf"):
            raise ValueError(f"kernel must be one of ('auto', 'matern52', 'rbf'); got {kernel!r}")
        self.kernel = kernel
        self.context_bounds = check_bounds(context_bounds, "context_bounds")
        self._context_bounds = self.context_bounds
        super().__init__(bounds, **kwargs)

    @property
    def context_dim(self) -> int:
        """Number of context inputs d_c."""
        return int(self.context_bounds.shape[0])

    def _check_context(self, context, name: str = "context") -> np.ndarray:
        if context is None:
            raise ValueError(f"{name} is required: an array of length {self.context_dim} inside context_bounds")
        return check_point(context, self.context_bounds, name, "context_bounds")

    def ask(self, context, n: int | None = None) -> np.ndarray:
        """Parameters to evaluate next in ``context`` (or n distinct ones for parallel workers).

        Args:
            context: Context c of shape (d_c,) inside ``context_bounds``.
            n: None for one point, or the batch size q >= 1 (Kriging
                believer over the pending points, as in
                :meth:`~hexlib.bo.optimizer.BayesOpt.ask`).

        Returns:
            theta of shape (d,), or (n x d).

        Raises:
            ValueError: If the context has the wrong length or lies outside
                ``context_bounds``.
        """
        return self._ask_points(n, self._check_context(context))

    def tell(self, x, context, y) -> None:
        """Record ``f(x, context) = y`` (NaN/inf: failed evaluation).

        The order is parameters, context, value: ``theta = cbo.ask(context=c)`` is followed by
        ``cbo.tell(theta, c, y)``. The value is minimised (tell ``-speed`` to find the fastest gait).

        Args:
            x: Parameters theta evaluated, shape (d,) inside ``bounds``.
            context: Context c they were evaluated in, shape (d_c,) inside ``context_bounds``.
            y: The objective's value there (a float; minimised).

        Raises:
            ValueError: On out-of-bounds or wrong-length x or context, or a
                non-numeric y.
        """
        x = check_point(x, self.bounds, "x", "bounds")
        c = self._check_context(context)
        self._record(x, c, self._check_y(y))

    def tell_many(self, X, C, y) -> None:
        """Record evaluations from any contexts (warm start).

        Args:
            X: Parameters (n x d).
            C: Contexts (n x d_c).
            y: Values (n,).
        """
        X = check_points(X, self.bounds, "X", "bounds")
        C = check_points(C, self.context_bounds, "C", "context_bounds")
        if len(X) != len(C):
            raise ValueError(f"X and C must have the same length; got {len(X)} and {len(C)}")
        y = self._check_values(y, len(X))
        for xi, ci, yi in zip(X, C, y):
            self._record(xi, ci, float(yi))

    def recommend(self, context) -> np.ndarray:
        """argmin over theta of the posterior mean at ``context``, shape (d,).

        Works for contexts never evaluated; read-only (later asks are
        unchanged by it).

        Raises:
            ValueError: On an invalid context.
            RuntimeError: If no evaluation has succeeded yet.
        """
        c = self._check_context(context)
        return from_unit(self._argmin_mean(to_unit(c, self.context_bounds)), self.bounds)

    def incumbent(self, context) -> float:
        """EI incumbent at ``context``: min over observed thetas of the posterior mean at c.

        Returns:
            The value in the objective's units.
        """
        c = self._check_context(context)
        gp = self._fitted_gp(commit=False)
        cu = to_unit(c, self.context_bounds)
        U = np.hstack([to_unit(self.X_, self.bounds), np.repeat(cu[None, :], self.n_observations, axis=0)])
        return float(np.min(gp.predict(U)[0]))

    def predict(self, X, C) -> tuple[np.ndarray, np.ndarray]:
        """Posterior mean and standard deviation at (X (m x d), C (m x d_c)), each (m,)."""
        X = check_points(X, self.bounds, "X", "bounds")
        C = check_points(C, self.context_bounds, "C", "context_bounds")
        if len(X) != len(C):
            raise ValueError(f"X and C must have the same length; got {len(X)} and {len(C)}")
        gp = self._fitted_gp(commit=False)
        return gp.predict(np.hstack([to_unit(X, self.bounds), to_unit(C, self.context_bounds)]))
