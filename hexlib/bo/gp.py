"""Gaussian-process surrogate: MAP fit, warm starts, fast posterior.

The surrogate works on the unit cube (callers scale their inputs) and on
standardised outputs. Its model is

    y = m + f(u) + noise,  f ~ GP(0, ConstantKernel * Matern(nu=2.5, ARD))

with a constant mean m profiled out (its generalised-least-squares value,
ordinary kriging) and the hyperparameters fitted by maximum a posteriori
under the log-normal priors of :class:`HyperPrior` (length scales scaled
with the dimension as in Hvarfner et al. 2024, noise ``LogNormal(-8, 2)``,
signal variance ``LogNormal(0, 0.75)`` around the unit variance of the
standardised outputs). :class:`MarginalLikelihood` evaluates that objective
and its gradient fast; the fitted kernel is then handed to
:class:`sklearn.gaussian_process.GaussianProcessRegressor` for the final
factorisation. Every fit starts from the hyperparameters of the previous
fit (warm start). While the data are few (n <= ``neutral_until``) each fit
also starts once from the prior mode, so that a length scale stuck by an
early, degenerate fit can recover; random restarts (drawn from the priors)
are spent only on the first few fits and then on fits 4, 8, 16, ... So the
cost per iteration stays low as the data grow.

Why MAP and a fitted mean: under plain maximum likelihood with a zero mean
at the sample average, a smooth objective lets the signal variance run to
its bound with long length scales; far from the data the posterior then
reverts to the sample mean (pulled down by the points near the optimum)
with a huge variance, and expected improvement sends a large share of the
proposals to the faces and corners of the box. The benchmark's ablation
(``python -m hexlib.bench bo --suite ablation``) measures each part.

For speed the posterior is computed here, vectorised in numpy, from the
fitted kernel, the Cholesky factor and the weights (no per-point sklearn
overhead), together with its gradient with respect to the inputs.
"""

from __future__ import annotations

import copy
import warnings
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.linalg import cho_solve, cholesky, solve_triangular
from scipy.linalg.lapack import dpotri
from scipy.optimize import minimize
from scipy.spatial.distance import cdist
from sklearn.exceptions import ConvergenceWarning
from sklearn.gaussian_process import GaussianProcessRegressor
from sklearn.gaussian_process.kernels import RBF, ConstantKernel, Matern, WhiteKernel

from ._utils import single_threaded_blas

__all__ = ["NOISE_FREE", "NOISY", "GPSurrogate", "HyperPrior", "Hyperparameters", "MarginalLikelihood", "NoiseModel",
           "NumericalWarning", "check_periodic", "embed"]

_SQRT5 = np.sqrt(5.0)
#: Diagonal jitter levels tried in turn when the kernel matrix is not
#: numerically positive definite (in units of the standardised variance).
JITTERS = (1e-10, 1e-8, 1e-6, 1e-4, 1e-2)
@dataclass(frozen=True)
class NoiseModel:
    """The prior and the bounds of the GP's noise variance (of the standardised outputs), validated here.

    Every GP gets its noise model through this class (:class:`GPSurrogate`'s
    ``noise_prior`` and ``noise_bounds``, and the load path of a saved
    optimiser), so an out-of-range pair is refused wherever it arrives.

    Attributes:
        prior: ``(log-location, log-scale)`` of the log-normal prior on the
            noise variance (see :class:`HyperPrior`); both finite, scale > 0.
        bounds: ``(low, high)`` of the noise variance, ``0 < low < high`` finite.

    Raises:
        ValueError: Naming ``noise_prior`` or ``noise_bounds`` and the range allowed.
    """

    prior: tuple[float, float] = (-8.0, 2.0)
    bounds: tuple[float, float] = (1e-8, 1.0)

    def __post_init__(self) -> None:
        prior, bounds = self.prior, self.bounds
        try:
            prior = tuple(float(v) for v in prior)
        except (TypeError, ValueError) as exc:
            raise ValueError(f"noise_prior must be (log-location, log-scale > 0), both finite; got {prior!r}") from exc
        if len(prior) != 2 or not np.isfinite(prior[0]) or not (np.isfinite(prior[1]) and prior[1] > 0):
            raise ValueError(f"noise_prior must be (log-location, log-scale > 0), both finite; got {self.prior!r}")
        try:
            bounds = tuple(float(v) for v in bounds)
        except (TypeError, ValueError) as exc:
            raise ValueError(f"noise_bounds must be (low, high) with 0 < low < high; got {bounds!r}") from exc
        if len(bounds) != 2 or not 0 < bounds[0] < bounds[1] < np.inf:
            raise ValueError(f"noise_bounds must be (low, high) with 0 < low < high; got {self.bounds!r}")
        object.__setattr__(self, "prior", prior)
        object.__setattr__(self, "bounds", bounds)


#: The default: a GP that expects a deterministic objective, LogNormal(-8, 2), floor 1e-8 (see :class:`HyperPrior`).
NOISE_FREE = NoiseModel()
#: For an objective known to be noisy (``BayesOpt(acquisition="nei")``), for ParEGO (measured below, whichever
#: of its models), and for a model whose std carries the scatter of neighbouring inputs
#: (:mod:`hexlib.primitives`): Hvarfner et al.'s LogNormal(-4, 1), floor 1e-6. On the benchmark's noisy
#: problems and on ZDT1 the noise-free default lost: noisy EI's recommendation 0.4474 against 0.4192 on
#: Branin+noise 0.5 and -3.198 against -3.268 on Hartmann-6+noise 0.1 (30 seeds), ParEGO's hypervolume on
#: ZDT1 0.656 against 0.803 (10 seeds).
NOISY = NoiseModel((-4.0, 1.0), (1e-6, 1.0))
#: :data:`NOISY`'s prior and bounds, as ``GPSurrogate(noise_prior=, noise_bounds=)`` takes them.
NOISY_PRIOR, NOISY_BOUNDS = NOISY.prior, NOISY.bounds


#: Log-scale of the default signal-variance prior (standardised outputs).
SIGNAL_SCALE = 0.75
#: The log-location that puts the mode of ``LogNormal(loc, SIGNAL_SCALE)`` at the unit variance of the
#: standardised outputs (``SIGNAL_SCALE**2``); the default location 0 puts it at exp(-0.5625) = 0.57. Under
#: noisy EI that mode shrank the prior sd of unexplored regions, and the proposals stayed near the incumbent
#: (issue 28; see ``BayesOpt``'s ``acquisition="nei"``).
UNIT_MODE_LOC = SIGNAL_SCALE**2


class NumericalWarning(RuntimeWarning):
    """Raised (as a warning) when a numerical fallback was needed."""


@dataclass(frozen=True)
class Hyperparameters:
    """A fitted GP's hyperparameters, in the units of its inputs and outputs.

    Attributes:
        length_scales: ARD length scale of each input, shape (d,), in the
            input's own units (for an optimiser: the units of its ``bounds``
            rows, contexts after the optimised inputs). For a periodic input
            it is the length scale of the chord (see :func:`embed`), which
            equals the distance along the input for distances well below
            its period.
        signal_variance: Prior variance of the latent function, in squared
            output units.
        noise_variance: Variance of the observation noise, in squared output
            units (on a deterministic objective, near its lower bound).
        mean: The constant prior mean, in output units.
        kernel: ``"matern52"`` or ``"rbf"``.
        periodic: Indices of the periodic inputs.
    """

    length_scales: np.ndarray
    signal_variance: float
    noise_variance: float
    mean: float
    kernel: str
    periodic: tuple[int, ...] = ()

    def __post_init__(self) -> None:
        arr = np.array(self.length_scales, dtype=float)
        arr.setflags(write=False)
        object.__setattr__(self, "length_scales", arr)


class HyperPrior:
    """Log-normal priors on the GP's hyperparameters (unit-cube inputs, standardised outputs).

    Each prior is the density of a log-normal on the hyperparameter itself
    (as GPyTorch evaluates ``LogNormalPrior.log_prob``), written for the
    log-parameters ``theta = [log signal variance, log length scales (d), log noise]``.
    The defaults follow Hvarfner et al. (2024), "Vanilla Bayesian
    Optimization Performs Great in High Dimensions": length scales
    ``LogNormal(sqrt(2) + log(d) / 2, sqrt(3))``, which grows with the
    dimension so that the prior function class does not get rougher as d
    grows. The noise variance (of standardised outputs) gets
    ``LogNormal(-8, 2)`` rather than their ``LogNormal(-4, 1)``: that one
    peaks at a noise sd of 0.08 output sd and holds a noise-free
    objective's fit off the floor, so expected improvement kept sampling
    within 1e-3 (unit cube) of the incumbent to average that noise away:
    11% of hexlib's model-based proposals on the benchmark's noise-free
    problems (26% on Hartmann-6) were such near-repeats (issue 20).
    ``LogNormal(-8, 2)`` peaks at a noise sd of 2.5e-3 output sd and puts
    the noise of the benchmark's noisy problems (log variance ratios -9.2
    to -1.8 over their boxes; Shekel-10+noise 0.5 is above the bound 1)
    within 3.1 prior sd. The signal variance (of
    standardised outputs) gets ``LogNormal(signal_loc, signal_scale)``, or is held
    at 1 when ``signal_scale`` is 0. Its median is ``exp(signal_loc)`` but its
    mode, which a MAP fit is drawn to, ``exp(signal_loc - signal_scale^2)``:
    0.57 for the default ``LogNormal(0, 0.75)``; ``signal_loc =
    signal_scale^2`` (:data:`UNIT_MODE_LOC` for the default scale) puts the
    mode at the unit variance.

    Args:
        d: Number of inputs.
        signal_scale: Log-scale of the signal-variance prior; 0 holds it at 1.
        signal_loc: Log-location of the signal-variance prior.
        noise_loc, noise_scale: Log-location and log-scale of the noise prior.
    """

    def __init__(self, d: int, signal_scale: float | None = 0.0, noise_loc: float = NOISE_FREE.prior[0],
                 noise_scale: float = NOISE_FREE.prior[1], signal_loc: float = 0.0) -> None:
        self.d = int(d)
        self.ls_loc = np.sqrt(2.0) + 0.5 * np.log(d)
        self.ls_scale = np.sqrt(3.0)
        self.signal_scale = None if signal_scale is None else float(signal_scale)
        self.signal_loc = float(signal_loc)
        self.noise_loc, self.noise_scale = float(noise_loc), float(noise_scale)

    @property
    def fixed_signal(self) -> bool:
        """Whether the signal variance is held at 1."""
        return self.signal_scale == 0.0

    def mode(self) -> np.ndarray:
        """theta (d + 2,) at which every prior density peaks (a neutral start)."""
        t_ls = self.ls_loc - self.ls_scale**2
        t_noise = self.noise_loc - self.noise_scale**2
        t_sig = 0.0 if self.signal_scale is None or self.fixed_signal else self.signal_loc - self.signal_scale**2
        return np.concatenate([[t_sig], np.full(self.d, t_ls), [t_noise]])

    def sample(self, n: int, rng: np.random.Generator) -> np.ndarray:
        """n log-hyperparameter vectors (n x (d + 2)) drawn from the priors (restart points)."""
        t_ls = rng.normal(self.ls_loc, self.ls_scale, (n, self.d))
        t_noise = rng.normal(self.noise_loc, self.noise_scale, (n, 1))
        if self.signal_scale is None:
            t_sig = rng.uniform(np.log(0.1), np.log(10.0), (n, 1))
        elif self.fixed_signal:
            t_sig = np.zeros((n, 1))
        else:
            t_sig = rng.normal(self.signal_loc, self.signal_scale, (n, 1))
        return np.hstack([t_sig, t_ls, t_noise])

    def __call__(self, theta: np.ndarray) -> tuple[float, np.ndarray]:
        """Log prior density (up to a constant) and its gradient with respect to theta."""
        theta = np.asarray(theta, dtype=float)
        grad = np.zeros_like(theta)
        t = theta[1:-1]
        z = (t - self.ls_loc) / self.ls_scale
        val = float(np.sum(-0.5 * z * z - t))
        grad[1:-1] = -z / self.ls_scale - 1.0
        zn = (theta[-1] - self.noise_loc) / self.noise_scale
        val += -0.5 * zn * zn - theta[-1]
        grad[-1] = -zn / self.noise_scale - 1.0
        if self.signal_scale is not None and not self.fixed_signal:
            zs = (theta[0] - self.signal_loc) / self.signal_scale
            val += -0.5 * zs * zs - theta[0]
            grad[0] = -zs / self.signal_scale - 1.0
        return val, grad


class MarginalLikelihood:
    """Negative log marginal likelihood (plus log prior: MAP) of the surrogate's kernel, with gradient.

    The same quantity as ``GaussianProcessRegressor.log_marginal_likelihood``
    for ``ConstantKernel * Matern(nu=2.5, ARD) + WhiteKernel`` (or ``RBF``)
    with diagonal jitter ``alpha``, but several times faster: the
    per-dimension squared differences are computed once per fit and every
    contraction is a BLAS call. With a ``prior`` the log prior density is
    added (maximum a posteriori). With ``fit_mean`` the constant prior mean
    is profiled out: at every theta it takes its generalised-least-squares
    value ``m = 1' K^-1 y / 1' K^-1 1`` (ordinary kriging), and by the
    envelope theorem the gradient is that at fixed ``m``.

    Args:
        U: Training inputs (n x d).
        y: Standardised targets (n,).
        alpha: Diagonal jitter.
        maxiter: L-BFGS-B iteration limit.
        kernel: ``"matern52"`` or ``"rbf"``.
        prior: A :class:`HyperPrior`, or None for plain maximum likelihood.
        fit_mean: Profile a constant mean instead of a zero mean.
        periodic: Indices of the inputs that are periodic over [0, 1]: their
            squared difference is the squared chord ``sin(pi du)^2 / pi^2``
            of the embedding (see :func:`embed`).
    """

    def __init__(self, U: np.ndarray, y: np.ndarray, alpha: float, maxiter: int = 200,
                 kernel: str = "matern52", prior: "HyperPrior | None" = None, fit_mean: bool = False,
                 periodic: tuple[int, ...] = ()) -> None:
        n, d = U.shape
        self.D = np.ascontiguousarray(_squared_differences(U, U, periodic).reshape(n * n, d))
        self.y = np.asarray(y, dtype=float)
        self.alpha = float(alpha)
        self.maxiter = maxiter
        self.kernel = _check_kernel(kernel)
        self.prior = prior
        self.fit_mean = bool(fit_mean)
        self.n, self.d = n, d
        self.n_evals = 0
        self.extra_starts: list[np.ndarray] = []

    def _cholesky(self, theta: np.ndarray):
        """(L, shape matrix M, its radial derivative factor G) of K(theta); L None if not PD."""
        n = self.n
        c, s2 = np.exp(theta[0]), np.exp(theta[-1])
        inv_l2 = np.exp(-2.0 * theta[1:-1])
        r2 = (self.D @ inv_l2).reshape(n, n)
        M, G = _shape(self.kernel, r2)
        K = c * M
        K[np.diag_indices(n)] += s2 + self.alpha
        try:
            return cholesky(K, lower=True, check_finite=False), M, G, inv_l2
        except np.linalg.LinAlgError:
            return None, M, G, inv_l2

    def mean(self, L: np.ndarray) -> float:
        """Profiled constant mean for the factor L of K (0 without ``fit_mean``)."""
        if not self.fit_mean:
            return 0.0
        ones = np.ones(self.n)
        a1 = cho_solve((L, True), ones, check_finite=False)
        ay = cho_solve((L, True), self.y, check_finite=False)
        return float(ones @ ay / (ones @ a1))

    def __call__(self, theta: np.ndarray) -> tuple[float, np.ndarray]:
        """Negative log posterior (LML + log prior) and its gradient with respect to theta (d + 2,)."""
        self.n_evals += 1
        n = self.n
        theta = np.asarray(theta, dtype=float)
        L, M, G, inv_l2 = self._cholesky(theta)
        if L is None:
            return 1e25, np.zeros_like(theta)
        c, s2 = np.exp(theta[0]), np.exp(theta[-1])
        r = self.y - self.mean(L)
        a = cho_solve((L, True), r, check_finite=False)
        lml = -0.5 * r @ a - np.log(np.diag(L)).sum() - 0.5 * n * np.log(2.0 * np.pi)
        Kinv, info = dpotri(L, lower=1)
        if info != 0:
            return 1e25, np.zeros_like(theta)
        Kinv = np.tril(Kinv) + np.tril(Kinv, -1).T
        W = np.outer(a, a) - Kinv
        grad = np.empty_like(theta)
        grad[0] = 0.5 * c * np.einsum("ij,ij->", W, M)
        WG = W * (c * G)
        grad[1:-1] = 0.5 * (WG.reshape(-1) @ self.D) * inv_l2
        grad[-1] = 0.5 * s2 * np.trace(W)
        if self.prior is not None:
            lp, glp = self.prior(theta)
            lml, grad = lml + lp, grad + glp
        if not (np.isfinite(lml) and np.all(np.isfinite(grad))):
            return 1e25, np.zeros_like(theta)
        return -float(lml), -grad

    def optimizer(self, obj_func, initial_theta, bounds):
        """L-BFGS-B from ``initial_theta`` (the warm start) and every theta in ``self.extra_starts``.

        Has the signature of a ``GaussianProcessRegressor(optimizer=...)``
        callable (``obj_func`` is ignored). Returns the best optimum
        ``(theta, negative log posterior)``.
        """
        best = None
        for start in [initial_theta, *self.extra_starts]:
            start = np.clip(start, bounds[:, 0], bounds[:, 1])
            res = minimize(self, start, method="L-BFGS-B", jac=True, bounds=bounds,
                           options={"maxiter": self.maxiter})
            if best is None or res.fun < best.fun:
                best = res
        return best.x, float(best.fun)


KERNELS = ("matern52", "rbf")


def _robust_cholesky(K: np.ndarray, scale: float) -> np.ndarray:
    """Lower Cholesky factor of K, adding diagonal jitter (relative to ``scale``) until it succeeds."""
    for extra in (0.0, *JITTERS):
        try:
            return cholesky(K + (extra * scale) * np.eye(len(K)), lower=True, check_finite=False)
        except np.linalg.LinAlgError:
            continue
    raise np.linalg.LinAlgError("kernel matrix not positive definite even with jitter")


def _check_kernel(kernel: str) -> str:
    if kernel not in KERNELS:
        raise ValueError(f"kernel must be one of {KERNELS}; got {kernel!r}")
    return kernel


def _shape(kernel: str, r2: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unit-variance kernel values k(r2) and ``G = -(dk/dr) / r`` (any shape).

    ``dk/dU = -G * (U - U') / l^2`` elementwise, so G gives every gradient.
    """
    if kernel == "rbf":
        k = np.exp(-0.5 * r2)
        return k, k
    s5r = _SQRT5 * np.sqrt(r2)
    e = np.exp(-s5r)
    return (1.0 + s5r + (5.0 / 3.0) * r2) * e, (5.0 / 3.0) * (1.0 + s5r) * e


def check_periodic(periodic: Any, d: int, name: str = "periodic") -> tuple[int, ...]:
    """Validate the indices of periodic inputs: distinct integers in [0, d); returns them sorted."""
    try:
        idx = [int(i) for i in periodic]
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be a sequence of input indices in [0, {d}); got {periodic!r}") from exc
    if any(isinstance(i, bool) or int(i) != i for i in periodic) or any(not 0 <= i < d for i in idx) \
            or len(set(idx)) != len(idx):
        raise ValueError(f"{name} must hold distinct input indices in [0, {d}); got {list(periodic)!r}")
    return tuple(sorted(idx))


def embed(U: np.ndarray, periodic: tuple[int, ...]) -> np.ndarray:
    """Inputs (m x d) as the kernel sees them, shape (m x (d + len(periodic))).

    A periodic coordinate u in [0, 1] becomes the point
    ``(cos 2 pi u, sin 2 pi u) / (2 pi)`` of a circle of circumference 1
    (its two columns: the first in u's place, the second appended), so u = 0
    and u = 1 are one point and a stationary kernel on the embedding is a
    valid kernel on the circle. The Euclidean distance there is the chord
    ``|sin(pi du)| / pi``, equal to du for small du: a periodic input's
    length scale means what it means for any other input.
    """
    if not periodic:
        return U
    U = np.atleast_2d(U)
    a = 2.0 * np.pi * U[:, list(periodic)]
    E = U.copy()
    E[:, list(periodic)] = np.cos(a) / (2.0 * np.pi)
    return np.hstack([E, np.sin(a) / (2.0 * np.pi)])


def _embed_columns(d: int, periodic: tuple[int, ...]) -> np.ndarray:
    """The input each column of :func:`embed` comes from, shape (d + len(periodic),)."""
    return np.concatenate([np.arange(d), np.asarray(periodic, dtype=int)]).astype(int)


def _embed_jacobian(U: np.ndarray, periodic: tuple[int, ...]) -> np.ndarray:
    """d embed(U)[:, c] / d U[:, cols[c]] for every embedded column c, shape (m x (d + len(periodic)))."""
    J = np.ones((len(U), U.shape[1] + len(periodic)))
    if periodic:
        a = 2.0 * np.pi * U[:, list(periodic)]
        J[:, list(periodic)] = -np.sin(a)
        J[:, U.shape[1]:] = np.cos(a)
    return J


def _squared_differences(A: np.ndarray, B: np.ndarray, periodic: tuple[int, ...]) -> np.ndarray:
    """Per-input squared differences (m x n x d) in the kernel's metric (chords for periodic inputs)."""
    diff = A[:, None, :] - B[None, :, :]
    D = diff * diff
    if periodic:
        p = list(periodic)
        D[:, :, p] = np.sin(np.pi * diff[:, :, p]) ** 2 / np.pi**2
    return D


class GPSurrogate:
    """GP on the unit cube with standardised outputs.

    Args:
        n_restarts: Random restarts of the hyperparameter optimiser on the
            first ``n_restart_fits`` fits (drawn from the priors when there
            are priors).
        n_restart_fits: Number of initial fits that get ``n_restarts``.
        restart_doubling: After that, one restart on fits 4, 8, 16, ...
            (False disables); all other fits only polish the warm start.
        length_scale_bounds: Bounds of each ARD length scale (unit cube).
        constant_bounds: Bounds of the signal variance (standardised units).
        noise_bounds: Bounds of the learned WhiteKernel noise variance
            (standardised units); the floor 1e-8 (a noise sd of 1e-4
            output sd) lets a noise-free fit resolve differences of 1e-5
            of the output's range, the refinement the benchmark's
            deterministic problems reach.
        maxiter: Maximum L-BFGS-B iterations per optimiser start.
        neutral_until: Up to this many observations every fit also starts
            from the neutral hyperparameters (the prior mode; 0 disables).
        kernel: ``"matern52"``, ``"rbf"``, or ``"auto"``: on every fit
            that spends restarts (the first ones, then fits 4, 8, 16, ...)
            both are fitted and the one of higher log posterior kept
            (``kernel_``); other fits polish that one.
        priors: Fit by maximum a posteriori under :class:`HyperPrior`
            (True) or by plain maximum likelihood (False).
        noise_prior: Log-location and log-scale of the noise-variance prior
            (see :class:`HyperPrior`); with ``noise_bounds`` validated by
            :class:`NoiseModel` (``noise_model``). :data:`NOISY`'s pair is
            the fit for an objective known to be noisy or rough.
        signal_scale: Log-scale of the signal-variance prior; 0 holds the
            signal variance of the standardised outputs at 1.
        signal_loc: Log-location of the signal-variance prior: 0 (its
            median at the unit variance, its mode at 0.57), or
            :data:`UNIT_MODE_LOC` (its mode at the unit variance; see
            :class:`HyperPrior`).
        fit_mean: Profile a constant prior mean (True) or use the sample
            mean (False).
        periodic: Indices of the inputs that are periodic over [0, 1] (0 and
            1 are one point, as for a phase): the kernel sees them through
            :func:`embed`, with one length scale each. Default: none.

    Attributes:
        theta_: Log-hyperparameters of the last fit, shape (d + 2,), ordered
            [log constant, log length scales..., log noise]; the warm start
            of the next fit (None before the first fit).
        n_fits_: Number of fits so far (drives the restart schedule).
        jitter_: Diagonal jitter used by the last fit.
        gpr_: The fitted GaussianProcessRegressor (on the targets minus the
            constant mean ``mean_``).
        mean_: The constant prior mean (standardised units).
        kernel_: The kernel in use, ``"matern52"`` or ``"rbf"``.
        X_train_: Training inputs (n x d) on the unit cube.
        y_mean_, y_std_: Output standardisation.
    """

    def __init__(
        self,
        n_restarts: int = 3,
        n_restart_fits: int = 3,
        restart_doubling: bool = True,
        length_scale_bounds: tuple[float, float] = (2.5e-2, 1e2),
        constant_bounds: tuple[float, float] = (1e-3, 1e3),
        noise_bounds: tuple[float, float] = NOISE_FREE.bounds,
        maxiter: int = 200,
        neutral_until: int = 100,
        kernel: str = "matern52",
        priors: bool = True,
        signal_scale: float | None = SIGNAL_SCALE,
        signal_loc: float = 0.0,
        noise_prior: tuple[float, float] = NOISE_FREE.prior,
        fit_mean: bool = True,
        periodic: tuple[int, ...] = (),
    ) -> None:
        self.n_restarts = n_restarts
        self.n_restart_fits = n_restart_fits
        self.restart_doubling = restart_doubling
        self.length_scale_bounds = length_scale_bounds
        self.constant_bounds = constant_bounds
        self.maxiter = maxiter
        self.neutral_until = neutral_until
        if kernel not in (*KERNELS, "auto"):
            raise ValueError(f"kernel must be one of {(*KERNELS, 'auto')}; got {kernel!r}")
        self.kernel = kernel
        self.kernel_ = "matern52" if kernel == "auto" else kernel
        self.priors = bool(priors)
        self.signal_scale = None if signal_scale is None else float(signal_scale)
        self.signal_loc = float(signal_loc)
        self.noise_model = NoiseModel(noise_prior, noise_bounds)
        self.fit_mean = bool(fit_mean)
        self.periodic = tuple(periodic)
        self.theta_: np.ndarray | None = None
        self.n_fits_ = 0
        self.jitter_ = JITTERS[0]
        self.mean_ = 0.0
        self.gpr_: GaussianProcessRegressor | None = None

    @property
    def noise_prior(self) -> tuple[float, float]:
        """The noise model's prior (read-only; see :class:`NoiseModel`)."""
        return self.noise_model.prior

    @property
    def noise_bounds(self) -> tuple[float, float]:
        """The noise model's bounds (read-only; see :class:`NoiseModel`)."""
        return self.noise_model.bounds

    # ------------------------------------------------------------------ fit
    def prior(self, d: int) -> HyperPrior | None:
        """The :class:`HyperPrior` for d inputs, or None for maximum likelihood."""
        return HyperPrior(d, self.signal_scale, *self.noise_prior, signal_loc=self.signal_loc) if self.priors else None

    def _fixed_signal(self) -> bool:
        return self.priors and self.signal_scale == 0.0

    def _kernel(self, d: int, theta: np.ndarray | None):
        """sklearn kernel for d inputs with the full log-hyperparameters theta (d + 2,) or the neutral ones.

        With periodic inputs the kernel acts on the embedded inputs (:func:`embed`), each
        periodic length scale shared by its two columns.
        """
        if theta is None and self.priors:
            theta = self._neutral(d)
        if theta is not None and len(theta) == d + 2 and self.periodic:
            t = self._to_kernel_theta(theta, d, clip_only=True)
            theta = np.concatenate([t[:1], t[1:-1][_embed_columns(d, self.periodic)], t[-1:]])
        return self._sk_kernel(d + len(self.periodic), theta)

    def _sk_kernel(self, d: int, theta: np.ndarray | None):
        if self._fixed_signal():
            constant = ConstantKernel(1.0, "fixed")
        else:
            constant = ConstantKernel(1.0, self.constant_bounds)
        if self.kernel_ == "rbf":
            shape = RBF(length_scale=np.full(d, 0.5), length_scale_bounds=self.length_scale_bounds)
        else:
            shape = Matern(length_scale=np.full(d, 0.5), length_scale_bounds=self.length_scale_bounds, nu=2.5)
        kernel = constant * shape + WhiteKernel(1e-4, self.noise_bounds)
        if theta is not None and len(theta) == d + 2:
            kernel.theta = self._to_kernel_theta(theta, d)
        return kernel

    def _theta_bounds(self, d: int) -> np.ndarray:
        """Bounds (d + 2 x 2) of the full log-hyperparameter vector."""
        c = (0.0, 0.0) if self._fixed_signal() else tuple(np.log(self.constant_bounds))
        ls = np.log(self.length_scale_bounds)
        return np.array([c, *([tuple(ls)] * d), tuple(np.log(self.noise_bounds))], dtype=float)

    def _to_kernel_theta(self, theta: np.ndarray, d: int, clip_only: bool = False) -> np.ndarray:
        """sklearn's kernel.theta from the full vector (a fixed constant is not a free parameter)."""
        b = self._theta_bounds(d)
        full = np.clip(np.asarray(theta, dtype=float), b[:, 0], b[:, 1])
        return full if clip_only or not self._fixed_signal() else full[1:]

    def _neutral(self, d: int) -> np.ndarray:
        """Neutral start: the prior mode, or sklearn's defaults without priors."""
        if self.priors:
            return self.prior(d).mode()
        return np.concatenate([[0.0], np.full(d, np.log(0.5)), [np.log(1e-4)]])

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
            starts.append(self._neutral(d))
        prior = self.prior(d)
        if prior is not None:
            return starts + list(prior.sample(n_random, rng))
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
        d = U.shape[1]
        self.periodic = check_periodic(self.periodic, d)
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
        starts = self._extra_starts(d, len(ys), n_restarts, np.random.default_rng(seed))
        start = self._neutral(d) if self.theta_ is None or len(self.theta_) != d + 2 else self.theta_
        kernels = [self.kernel_]
        if self.kernel == "auto" and (n_restarts or self.theta_ is None):
            kernels = list(KERNELS)  # a restart fit also re-selects the kernel
        best = None
        for kernel in kernels:
            self.kernel_ = kernel
            fitted = self._fit_kernel(U, ys, start, starts)
            if best is None or fitted[0] < best[0]:
                best = (*fitted, kernel)
        _, state, jitter, self.kernel_ = best
        if jitter != JITTERS[0]:
            warnings.warn(
                f"kernel matrix ill-conditioned (n={len(ys)}); diagonal jitter raised to {jitter:g}",
                NumericalWarning, stacklevel=3,
            )
        self.n_fits_ += 1
        self._set(*state, U, jitter)
        return self

    def _fit_kernel(self, U, ys, start, starts):
        """MAP fit of the current kernel: (negative log posterior, (regressor, mean), jitter)."""
        d = U.shape[1]
        bounds = self._theta_bounds(d)
        for jitter in JITTERS:
            try:
                mll = self._likelihood(U, ys, jitter)
                mll.extra_starts = starts
                theta, value = mll.optimizer(None, start, bounds)
                return value, self._factorise(U, ys, theta, jitter), jitter
            except (np.linalg.LinAlgError, ValueError):
                continue
        jitter = 1e-1  # last resort: neutral hyperparameters, large jitter
        return np.inf, self._factorise(U, ys, self._neutral(d), jitter), jitter

    def _likelihood(self, U: np.ndarray, ys: np.ndarray, jitter: float) -> MarginalLikelihood:
        return MarginalLikelihood(U, ys, jitter, self.maxiter, kernel=self.kernel_,
                                  prior=self.prior(U.shape[1]), fit_mean=self.fit_mean, periodic=self.periodic)

    def _factorise(self, U, ys, theta, jitter):
        """(regressor, mean) for fixed hyperparameters: mean profiled, then sklearn's fit on ys - mean."""
        d = U.shape[1]
        mean = 0.0
        if self.fit_mean:
            mll = self._likelihood(U, ys, jitter)
            L = mll._cholesky(np.clip(theta, self._theta_bounds(d)[:, 0], self._theta_bounds(d)[:, 1]))[0]
            if L is None:
                raise np.linalg.LinAlgError("kernel matrix not positive definite")
            mean = mll.mean(L)
        kernel = self._kernel(d, np.asarray(theta, dtype=float))
        return self._fit_once(embed(U, self.periodic), ys - mean, kernel, jitter, None, 0), mean

    def _fit_constant(self, U: np.ndarray, ys: np.ndarray) -> None:
        theta = self.theta_
        kernel = self._kernel(U.shape[1], self._neutral(U.shape[1]))
        gpr = self._fit_once(embed(U, self.periodic), ys, kernel, JITTERS[-1], None, 0)
        self._set(gpr, 0.0, U, JITTERS[-1])
        self.theta_ = theta

    @single_threaded_blas
    def restore(self, U: np.ndarray, y: np.ndarray, theta: np.ndarray | None, jitter: float) -> "GPSurrogate":
        """Rebuild a fitted state exactly from saved hyperparameters (no optimisation).

        ``theta`` may be None only for constant targets (fitted with the
        neutral hyperparameters).
        """
        U = np.ascontiguousarray(U, dtype=float)
        self.periodic = check_periodic(self.periodic, U.shape[1])
        ys = self._standardise(np.asarray(y, dtype=float))
        if not np.any(ys):
            self._fit_constant(U, ys)
            return self
        self._set(*self._factorise(U, ys, np.asarray(theta, dtype=float), jitter), U, jitter)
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

    def _set(self, gpr: GaussianProcessRegressor, mean: float, U: np.ndarray, jitter: float) -> None:
        d = U.shape[1]
        self.gpr_ = gpr
        self.mean_ = float(mean)
        self.jitter_ = float(jitter)
        k = gpr.kernel_
        self.constant_ = float(k.k1.k1.constant_value)
        ls = np.broadcast_to(np.asarray(k.k1.k2.length_scale, dtype=float), (d + len(self.periodic),))
        self.length_scale_ = ls[:d].copy()  # the embedding's extra columns repeat the periodic ones
        self.noise_ = float(k.k2.noise_level)
        self.theta_ = np.concatenate([[np.log(self.constant_)], np.log(self.length_scale_), [np.log(self.noise_)]])
        self._ls = ls.copy()  # per embedded column
        self.X_train_ = U
        self._E_train = embed(U, self.periodic)
        self._Z_train = self._E_train / self._ls
        self._L = np.asarray(gpr.L_, dtype=float)
        self._alpha = np.asarray(gpr.alpha_, dtype=float).ravel()
        self._targets = np.asarray(gpr.y_train_, dtype=float).ravel()  # standardised, minus mean_

    def kernel_matrix(self, A: np.ndarray, B: np.ndarray) -> np.ndarray:
        """Latent covariance k(A, B) (standardised units) of the fitted kernel, shape (m x n)."""
        return self.constant_ * _shape(self.kernel_, cdist(self._scaled(A), self._scaled(B), "sqeuclidean"))[0]

    def _scaled(self, A: np.ndarray) -> np.ndarray:
        """Points (m x d) in the kernel's coordinates: embedded, divided by the length scales (m x d')."""
        return embed(np.atleast_2d(A), self.periodic) / self._ls

    def distance(self, A: np.ndarray, B: np.ndarray) -> np.ndarray:
        """Distances (m x n) between points of A (m x d) and B (n x d) in units of the fitted length scales.

        The kernel's own metric ``sqrt(sum_j (du_j / l_j)^2)``, with the chord
        of :func:`embed` as du_j on a periodic input.
        """
        return cdist(self._scaled(A), self._scaled(B))

    def believe(self, U: np.ndarray) -> "GPSurrogate":
        """A copy that has also observed its own posterior mean at U (the Kriging believer).

        Hyperparameters, standardisation and constant mean are kept; only
        the data grow, so the posterior mean is unchanged and the variance
        shrinks around U. Used for the points of a batch, and for points
        asked but not told yet.

        Args:
            U: Points on the unit cube, shape (k x d).

        Returns:
            A new surrogate (self itself if U is empty).
        """
        U = np.atleast_2d(np.asarray(U, dtype=float))
        if U.size == 0:
            return self
        return self.condition(U, self.posterior(U)[0], noisy=True)

    def joint(self, U: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Joint latent posterior at U (k x d): mean (k,) and covariance (k x k), standardised units."""
        U = np.atleast_2d(np.asarray(U, dtype=float))
        V = solve_triangular(self._L, self.kernel_matrix(self.X_train_, U), lower=True, check_finite=False)
        return self.posterior(U)[0], self.kernel_matrix(U, U) - V.T @ V

    def condition(self, U: np.ndarray, values: np.ndarray, noisy: bool) -> "GPSurrogate":
        """A copy conditioned on further observations at U, hyperparameters kept.

        Args:
            U: Points on the unit cube, shape (k x d).
            values: Observed values there in standardised units, shape (k,),
                or (k x S) for S alternative sets (fantasies): the copy's
                posterior mean then has one column per set.
            noisy: Observations with the fitted noise (True) or exact
                latent values (False).

        Returns:
            A new surrogate.
        """
        U = np.atleast_2d(np.asarray(U, dtype=float))
        values = np.asarray(values, dtype=float)
        old = self._targets if values.ndim == 1 else np.repeat(np.atleast_2d(self._targets).reshape(-1, 1),
                                                                values.shape[1], axis=1)
        X = np.vstack([self.X_train_, U])
        y = np.concatenate([old, values - self.mean_])
        K = self.kernel_matrix(X, X)
        n = len(self.X_train_)
        K[np.arange(n), np.arange(n)] += self.noise_ + self.jitter_
        K[np.arange(n, len(X)), np.arange(n, len(X))] += (self.noise_ if noisy else 0.0) + self.jitter_
        L = _robust_cholesky(K, self.constant_)
        gp = copy.copy(self)
        gp.X_train_, gp._E_train, gp._targets = X, embed(X, self.periodic), y
        gp._Z_train = gp._E_train / self._ls
        gp._L, gp._alpha = L, cho_solve((L, True), y, check_finite=False)
        return gp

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
            observation noise and is floored at a tiny positive value. A
            surrogate conditioned on S fantasies (:meth:`condition`) has
            ``mu`` of shape (m x S) and ``dmu`` of shape (m x S x d).
        """
        U = np.atleast_2d(np.asarray(U, dtype=float))
        E = embed(U, self.periodic)
        ls = self._ls
        c = self.constant_
        r2 = cdist(E / ls, self._Z_train, "sqeuclidean")
        shape, G = _shape(self.kernel_, r2)
        k = c * shape  # (m, n)
        mu = self.mean_ + k @ self._alpha
        v = solve_triangular(self._L, k.T, lower=True, check_finite=False)  # (n, m)
        var_raw = c - np.einsum("nm,nm->m", v, v)
        floor = 1e-12 * c
        var = np.maximum(var_raw, floor)
        if not grad:
            return mu, var
        w = solve_triangular(self._L, v, lower=True, trans="T", check_finite=False)  # K^-1 k, (n, m)
        g = -c * G  # dk/dr * 1/r, (m, n)
        X = self._E_train
        inv_ls2 = 1.0 / ls**2
        if self._alpha.ndim == 1:
            ga = g * self._alpha
            dmu = (E * ga.sum(axis=1)[:, None] - ga @ X) * inv_ls2
        else:  # one mean per column of alpha: (m, S, d)
            ga = g @ self._alpha
            dmu = (E[:, None, :] * ga[:, :, None] - np.einsum("mn,ns,nd->msd", g, self._alpha, X)) * inv_ls2
        gw = g * w.T
        dvar = -2.0 * (E * gw.sum(axis=1)[:, None] - gw @ X) * inv_ls2
        dvar[var_raw <= floor] = 0.0
        if self.periodic:
            dmu, dvar = self._chain(U, dmu), self._chain(U, dvar)
        return mu, var, dmu, dvar

    def _chain(self, U: np.ndarray, dE: np.ndarray) -> np.ndarray:
        """Gradients with respect to the embedded inputs (m [x S] x d') as gradients with respect to U (m [x S] x d)."""
        d = U.shape[1]
        J = _embed_jacobian(U, self.periodic)
        if dE.ndim == 3:
            J = J[:, None, :]
        g = dE * J
        out = g[..., :d].copy()
        out[..., list(self.periodic)] += g[..., d:]
        return out

    def hyperparameters(self, input_scale: np.ndarray | None = None) -> Hyperparameters:
        """The fitted hyperparameters in output units (see :class:`Hyperparameters`).

        Args:
            input_scale: Width of each input's range, shape (d,): the unit-cube
                length scales are multiplied by it (None: unit-cube units).

        Raises:
            RuntimeError: Before the first fit.
        """
        if not self.fitted:
            raise RuntimeError("the GP is not fitted yet")
        scale = 1.0 if input_scale is None else np.asarray(input_scale, dtype=float)
        v = self.y_std_**2
        return Hyperparameters(self.length_scale_ * scale, self.constant_ * v, self.noise_ * v,
                               self.mean_ * self.y_std_ + self.y_mean_, self.kernel_, self.periodic)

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
        return {"n_fits": self.n_fits_, "jitter": self.jitter_, "kernel": self.kernel_}
