"""Gaussian-process surrogate: scikit-learn fit, warm starts, fast posterior.

The surrogate works on the unit cube (callers scale their inputs) and on
standardised outputs. Its kernel is

    ConstantKernel * Matern(nu=2.5, one length scale per input) + WhiteKernel

fitted by maximising the log marginal likelihood with
:class:`sklearn.gaussian_process.GaussianProcessRegressor` (its optimizer is
:class:`MarginalLikelihood`, an exact but faster evaluation of the same
likelihood and gradient). Every fit starts from the hyperparameters of the
previous fit (warm start). While the data are few (n <= ``neutral_until``)
each fit also starts once from the default hyperparameters, so that a length
scale stuck on a bound by an early, degenerate fit can recover; random
restarts are spent only on the first few fits and then on fits 4, 8, 16, ...
So the cost per iteration stays low as the data grow.

For speed the posterior is computed here, vectorised in numpy, from the
fitted regressor's ``kernel_``, ``L_`` and ``alpha_`` (no per-point sklearn
overhead), together with its gradient with respect to the inputs.
"""

from __future__ import annotations

import warnings
from typing import Any

import numpy as np
from scipy.linalg import cho_solve, cholesky, solve_triangular
from scipy.linalg.lapack import dpotri
from scipy.optimize import minimize
from scipy.spatial.distance import cdist
from sklearn.exceptions import ConvergenceWarning
from sklearn.gaussian_process import GaussianProcessRegressor
from sklearn.gaussian_process.kernels import ConstantKernel, Matern, WhiteKernel

from ._utils import single_threaded_blas

__all__ = ["GPSurrogate", "MarginalLikelihood", "NumericalWarning"]

_SQRT5 = np.sqrt(5.0)
#: Diagonal jitter levels tried in turn when the kernel matrix is not
#: numerically positive definite (in units of the standardised variance).
JITTERS = (1e-10, 1e-8, 1e-6, 1e-4, 1e-2)


class NumericalWarning(RuntimeWarning):
    """Raised (as a warning) when a numerical fallback was needed."""


class MarginalLikelihood:
    """Negative log marginal likelihood of the surrogate's kernel, with gradient.

    The same quantity as ``GaussianProcessRegressor.log_marginal_likelihood``
    for ``ConstantKernel * Matern(nu=2.5, ARD) + WhiteKernel`` with diagonal
    jitter ``alpha``, but several times faster: the per-dimension squared
    differences are computed once per fit and every contraction is a BLAS
    call. It is handed to the regressor as its ``optimizer``, so
    scikit-learn still drives the fit (restarts, selection, ``L_``,
    ``alpha_``).

    Args:
        U: Training inputs (n x d).
        y: Standardised targets (n,).
        alpha: Diagonal jitter.
        maxiter: L-BFGS-B iteration limit.
    """

    def __init__(self, U: np.ndarray, y: np.ndarray, alpha: float, maxiter: int = 200) -> None:
        n, d = U.shape
        diff = U[:, None, :] - U[None, :, :]
        self.D = np.ascontiguousarray((diff * diff).reshape(n * n, d))
        self.y = np.asarray(y, dtype=float)
        self.alpha = float(alpha)
        self.maxiter = maxiter
        self.n, self.d = n, d
        self.n_evals = 0
        self.extra_starts: list[np.ndarray] = []

    def __call__(self, theta: np.ndarray) -> tuple[float, np.ndarray]:
        """Negative LML and its gradient with respect to theta (d + 2,)."""
        self.n_evals += 1
        n = self.n
        theta = np.asarray(theta, dtype=float)
        c, s2 = np.exp(theta[0]), np.exp(theta[-1])
        inv_l2 = np.exp(-2.0 * theta[1:-1])
        r2 = (self.D @ inv_l2).reshape(n, n)
        s5r = _SQRT5 * np.sqrt(r2)
        e = np.exp(-s5r)
        M = (1.0 + s5r + (5.0 / 3.0) * r2) * e
        K = c * M
        K[np.diag_indices(n)] += s2 + self.alpha
        try:
            L = cholesky(K, lower=True, check_finite=False)
        except np.linalg.LinAlgError:
            return 1e25, np.zeros_like(theta)
        a = cho_solve((L, True), self.y, check_finite=False)
        lml = -0.5 * self.y @ a - np.log(np.diag(L)).sum() - 0.5 * n * np.log(2.0 * np.pi)
        Kinv, info = dpotri(L, lower=1)
        if info != 0:
            return 1e25, np.zeros_like(theta)
        Kinv = np.tril(Kinv) + np.tril(Kinv, -1).T
        W = np.outer(a, a) - Kinv
        grad = np.empty_like(theta)
        grad[0] = 0.5 * c * np.einsum("ij,ij->", W, M)
        WG = W * ((5.0 / 3.0) * c * (1.0 + s5r) * e)
        grad[1:-1] = 0.5 * (WG.reshape(-1) @ self.D) * inv_l2
        grad[-1] = 0.5 * s2 * np.trace(W)
        if not (np.isfinite(lml) and np.all(np.isfinite(grad))):
            return 1e25, np.zeros_like(theta)
        return -float(lml), -grad

    def optimizer(self, obj_func, initial_theta, bounds):
        """``GaussianProcessRegressor(optimizer=...)`` callable (ignores obj_func).

        Runs L-BFGS-B from ``initial_theta`` (the warm start) and from every
        theta in ``self.extra_starts``; returns the best optimum.
        """
        best = None
        for start in [initial_theta, *self.extra_starts]:
            start = np.clip(start, bounds[:, 0], bounds[:, 1])
            res = minimize(self, start, method="L-BFGS-B", jac=True, bounds=bounds,
                           options={"maxiter": self.maxiter})
            if best is None or res.fun < best.fun:
                best = res
        return best.x, float(best.fun)


class GPSurrogate:
    """GP on the unit cube with standardised outputs.

    Args:
        n_restarts: Random restarts of the marginal-likelihood optimiser on
            the first ``n_restart_fits`` fits.
        n_restart_fits: Number of initial fits that get ``n_restarts``.
        restart_doubling: After that, one restart on fits 4, 8, 16, ...
            (False disables); all other fits only polish the warm start.
        length_scale_bounds: Bounds of each ARD length scale (unit cube).
        constant_bounds: Bounds of the signal variance (standardised units).
        noise_bounds: Bounds of the learned WhiteKernel noise variance.
        maxiter: Maximum L-BFGS-B iterations per marginal-likelihood start.
        neutral_until: Up to this many observations every fit also starts
            from the default hyperparameters (0 disables).

    Attributes:
        theta_: Log-hyperparameters of the last fit, shape (d + 2,), ordered
            [log constant, log length scales..., log noise]; the warm start
            of the next fit (None before the first fit).
        n_fits_: Number of fits so far (drives the restart schedule).
        jitter_: Diagonal jitter used by the last fit.
        gpr_: The fitted GaussianProcessRegressor.
        X_train_: Training inputs (n x d) on the unit cube.
        y_mean_, y_std_: Output standardisation.
    """

    def __init__(
        self,
        n_restarts: int = 3,
        n_restart_fits: int = 3,
        restart_doubling: bool = True,
        length_scale_bounds: tuple[float, float] = (1e-2, 1e2),
        constant_bounds: tuple[float, float] = (1e-3, 1e3),
        noise_bounds: tuple[float, float] = (1e-8, 1.0),
        maxiter: int = 200,
        neutral_until: int = 100,
    ) -> None:
        self.n_restarts = n_restarts
        self.n_restart_fits = n_restart_fits
        self.restart_doubling = restart_doubling
        self.length_scale_bounds = length_scale_bounds
        self.constant_bounds = constant_bounds
        self.noise_bounds = noise_bounds
        self.maxiter = maxiter
        self.neutral_until = neutral_until
        self.theta_: np.ndarray | None = None
        self.n_fits_ = 0
        self.jitter_ = JITTERS[0]
        self.gpr_: GaussianProcessRegressor | None = None

    # ------------------------------------------------------------------ fit
    def _kernel(self, d: int, theta: np.ndarray | None):
        kernel = ConstantKernel(1.0, self.constant_bounds) * Matern(
            length_scale=np.full(d, 0.5), length_scale_bounds=self.length_scale_bounds, nu=2.5
        ) + WhiteKernel(1e-4, self.noise_bounds)
        if theta is not None and theta.shape == kernel.theta.shape:
            b = kernel.bounds
            kernel.theta = np.clip(theta, b[:, 0], b[:, 1])
        return kernel

    def _standardise(self, y: np.ndarray) -> np.ndarray:
        mean = float(np.mean(y))
        std = float(np.std(y))
        if not std > 1e-12 * max(1.0, abs(mean)):
            std = 1.0  # constant objective: nothing to standardise
        self.y_mean_, self.y_std_ = mean, std
        return (y - mean) / std

    def restarts_for_next_fit(self) -> int:
        """Number of random restarts the next :meth:`fit` will use.

        ``n_restarts`` on the first ``n_restart_fits`` fits, then one restart
        on fits number 4, 8, 16, 32, ... (an amortised O(log n) schedule),
        otherwise none: the warm start is only polished.
        """
        k = self.n_fits_
        if k < self.n_restart_fits:
            return self.n_restarts
        if self.restart_doubling and k >= 4 and (k & (k - 1)) == 0:
            return 1
        return 0

    def _extra_starts(self, d: int, n: int, n_random: int, rng: np.random.Generator) -> list[np.ndarray]:
        """Starting points besides the warm start, in log-hyperparameter space."""
        starts = []
        if self.theta_ is not None and self.neutral_until and n <= self.neutral_until:
            starts.append(self._kernel(d, None).theta)
        for _ in range(n_random):
            starts.append(np.concatenate([
                rng.uniform(np.log(0.1), np.log(10.0), 1),
                rng.uniform(np.log(0.05), np.log(5.0), d),
                rng.uniform(np.log(1e-8), np.log(1e-2), 1),
            ]))
        return starts

    @single_threaded_blas
    def fit(self, U: np.ndarray, y: np.ndarray, rng: np.random.Generator) -> "GPSurrogate":
        """Fit hyperparameters, warm-started from the previous fit.

        Args:
            U: Inputs on the unit cube, shape (n x d), n >= 1.
            y: Finite targets, shape (n,).
            rng: Source of the restart seed (exactly one draw per fit, so
                the caller's stream does not depend on the schedule).

        Returns:
            self.
        """
        U = np.ascontiguousarray(U, dtype=float)
        ys = self._standardise(np.asarray(y, dtype=float))
        n_restarts = self.restarts_for_next_fit()
        seed = int(rng.integers(2**31 - 1))
        if not np.any(ys):
            # Constant targets carry no information about the hyperparameters
            # (the likelihood would shrink the kernel to nothing): use the
            # prior ones, so the posterior variance keeps exploration going,
            # and leave the warm start untouched.
            self.n_fits_ += 1
            self._fit_constant(U, ys)
            return self
        starts = self._extra_starts(U.shape[1], len(ys), n_restarts, np.random.default_rng(seed))
        gpr = None
        for jitter in JITTERS:
            try:
                mll = MarginalLikelihood(U, ys, jitter, self.maxiter)
                mll.extra_starts = starts
                gpr = self._fit_once(U, ys, self._kernel(U.shape[1], self.theta_), jitter,
                                     mll.optimizer, seed)
                break
            except (np.linalg.LinAlgError, ValueError):
                gpr = None
        if gpr is None:  # last resort: default hyperparameters, large jitter
            jitter = 1e-1
            gpr = self._fit_once(U, ys, self._kernel(U.shape[1], None), jitter, None, seed)
        if jitter != JITTERS[0]:
            warnings.warn(
                f"kernel matrix ill-conditioned (n={len(ys)}); diagonal jitter raised to {jitter:g}",
                NumericalWarning, stacklevel=3,
            )
        self.n_fits_ += 1
        self._set(gpr, U, jitter)
        return self

    def _fit_constant(self, U: np.ndarray, ys: np.ndarray) -> None:
        theta = self.theta_
        gpr = self._fit_once(U, ys, self._kernel(U.shape[1], None), JITTERS[-1], None, 0)
        self._set(gpr, U, JITTERS[-1])
        self.theta_ = theta

    @single_threaded_blas
    def restore(self, U: np.ndarray, y: np.ndarray, theta: np.ndarray | None, jitter: float) -> "GPSurrogate":
        """Rebuild a fitted state exactly from saved hyperparameters (no optimisation).

        ``theta`` may be None only for constant targets (fitted with the
        default hyperparameters).
        """
        U = np.ascontiguousarray(U, dtype=float)
        ys = self._standardise(np.asarray(y, dtype=float))
        if not np.any(ys):
            self._fit_constant(U, ys)
            return self
        kernel = self._kernel(U.shape[1], None)
        kernel.theta = np.asarray(theta, dtype=float)
        gpr = self._fit_once(U, ys, kernel, jitter, None, 0)
        self._set(gpr, U, jitter)
        return self

    @staticmethod
    def _fit_once(U, ys, kernel, jitter, optimizer, seed):
        gpr = GaussianProcessRegressor(
            kernel=kernel, alpha=jitter, optimizer=optimizer, n_restarts_optimizer=0,
            normalize_y=False, copy_X_train=False, random_state=np.random.RandomState(seed),
        )
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", ConvergenceWarning)
            warnings.simplefilter("ignore", RuntimeWarning)
            gpr.fit(U, ys)
        if not (np.all(np.isfinite(gpr.alpha_)) and np.all(np.isfinite(gpr.L_))):
            raise np.linalg.LinAlgError("non-finite Cholesky factor")
        return gpr

    def _set(self, gpr: GaussianProcessRegressor, U: np.ndarray, jitter: float) -> None:
        self.gpr_ = gpr
        self.jitter_ = float(jitter)
        self.theta_ = np.array(gpr.kernel_.theta, dtype=float)
        k = gpr.kernel_
        self.constant_ = float(k.k1.k1.constant_value)
        self.length_scale_ = np.broadcast_to(np.asarray(k.k1.k2.length_scale, dtype=float), (U.shape[1],)).copy()
        self.noise_ = float(k.k2.noise_level)
        self.X_train_ = U
        self._Z_train = U / self.length_scale_
        self._L = np.asarray(gpr.L_, dtype=float)
        self._alpha = np.asarray(gpr.alpha_, dtype=float).ravel()

    @property
    def fitted(self) -> bool:
        """Whether :meth:`fit` or :meth:`restore` has run."""
        return self.gpr_ is not None

    # ------------------------------------------------------------ posterior
    def posterior(self, U: np.ndarray, grad: bool = False) -> tuple[np.ndarray, ...]:
        """Latent posterior in standardised units.

        Args:
            U: Query points on the unit cube, shape (m x d).
            grad: Also return gradients with respect to U.

        Returns:
            ``(mu, var)`` each of shape (m,), or with ``grad`` also
            ``(dmu, dvar)`` each of shape (m x d). ``var`` excludes the
            observation noise and is floored at a tiny positive value.
        """
        U = np.atleast_2d(np.asarray(U, dtype=float))
        ls = self.length_scale_
        c = self.constant_
        r2 = cdist(U / ls, self._Z_train, "sqeuclidean")
        r = np.sqrt(r2)
        s5r = _SQRT5 * r
        e = np.exp(-s5r)
        k = c * (1.0 + s5r + (5.0 / 3.0) * r2) * e  # (m, n)
        mu = k @ self._alpha
        v = solve_triangular(self._L, k.T, lower=True, check_finite=False)  # (n, m)
        var_raw = c - np.einsum("nm,nm->m", v, v)
        floor = 1e-12 * c
        var = np.maximum(var_raw, floor)
        if not grad:
            return mu, var
        w = solve_triangular(self._L, v, lower=True, trans="T", check_finite=False)  # K^-1 k, (n, m)
        g = (-5.0 / 3.0) * c * (1.0 + s5r) * e  # dk/dr * 1/r, (m, n)
        X = self.X_train_
        inv_ls2 = 1.0 / ls**2
        ga = g * self._alpha
        dmu = (U * ga.sum(axis=1)[:, None] - ga @ X) * inv_ls2
        gw = g * w.T
        dvar = -2.0 * (U * gw.sum(axis=1)[:, None] - gw @ X) * inv_ls2
        dvar[var_raw <= floor] = 0.0
        return mu, var, dmu, dvar

    def predict(self, U: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Posterior mean and standard deviation in the original output units.

        Args:
            U: Query points on the unit cube, shape (m x d).

        Returns:
            ``(mean, std)`` each of shape (m,); std excludes observation noise.
        """
        mu, var = self.posterior(U)
        return mu * self.y_std_ + self.y_mean_, np.sqrt(var) * self.y_std_

    def state(self) -> dict[str, Any]:
        """JSON-able counters of the warm-start state (theta is saved as an array)."""
        return {"n_fits": self.n_fits_, "jitter": self.jitter_}
