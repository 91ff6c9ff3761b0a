"""Locomotion primitives: a learned model g: θ → [Δx, Δy, Δψ] of what one trial does, and the
shooting method that picks θ for a wanted displacement (Yang et al. 2017, Sec. 4).

The paper re-uses the evaluations of contextual BO (notebook 05) as supervised data: every trial
maps its parameters θ to the observed displacement, whatever target it was aimed at. We add the
heading change Δψ, which chaining primitives in a maze needs.

Model: one GP per output (:class:`hexlib.bo.gp.GPSurrogate`: constant × Matérn-5/2 ARD + noise on the
unit cube, standardised outputs). Hyperparameters are fitted by marginal likelihood on at most
``max_fit_points`` evaluations (a seeded subset: the cost of a fit grows as n³), then the posterior
is conditioned on *all* evaluations with those hyperparameters. Predictive standard deviations
include the observation noise, so they can be checked against held-out trials.

Shooting: sample candidate θ (10,000 scrambled Sobol points, as the paper), predict, and pick the one
whose *expected* squared distance to the target is smallest, E‖Δ − t‖² = ‖μ − t‖² + Σσ²: uncertain
predictions are penalised by their variance, not trusted at their mean.
"""
from __future__ import annotations

import warnings

import numpy as np
from scipy.stats import qmc

from hexlib.bo.gp import NOISY_BOUNDS, NOISY_PRIOR, GPSurrogate
from hexlib.gaits import PARAM_BOUNDS

OUTPUTS = ("dx_m", "dy_m", "heading_change_rad")
N_SHOOTING = 10_000


def _to_unit(X: np.ndarray, bounds: np.ndarray) -> np.ndarray:
    return (X - bounds[:, 0]) / (bounds[:, 1] - bounds[:, 0])


def expected_sq_error(mean: np.ndarray, std: np.ndarray, target) -> np.ndarray:
    """(n,) E‖Δ − t‖² for predictions (n x k) with independent Gaussian errors, over the k target dims."""
    t = np.asarray(target, dtype=float)
    k = t.shape[-1]
    return np.sum((mean[:, :k] - t) ** 2 + std[:, :k] ** 2, axis=1)


def choose(mean: np.ndarray, std: np.ndarray, target) -> int:
    """Index of the candidate with the smallest expected squared error to ``target``."""
    return int(np.argmin(expected_sq_error(mean, std, target)))


def sobol_candidates(n: int = N_SHOOTING, bounds: np.ndarray = PARAM_BOUNDS, seed: int = 0) -> np.ndarray:
    """(n, d) scrambled Sobol points in ``bounds``."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # n need not be a power of two
        U = qmc.Sobol(len(bounds), seed=seed).random(n)
    return qmc.scale(U, bounds[:, 0], bounds[:, 1])


class LocomotionPrimitives:
    """GP model of a primitive's outcome, g: θ (d) → [Δx, Δy, Δψ] with predictive uncertainty.

    Args:
        bounds: (d, 2) parameter bounds (default: the named gaits' θ = [ω, X, R_l, R_r]).
        max_fit_points: evaluations used to fit the hyperparameters (all are used for the posterior).
        n_restarts: marginal-likelihood restarts of each fit.
        seed: seeds the subset and the restarts.
        periodic: indices of θ's periodic entries (a phase such as X), modelled on the circle.

    Attributes:
        gps_: one fitted :class:`GPSurrogate` per output.
        n_train_: number of evaluations the posterior is conditioned on.
    """

    def __init__(self, bounds=PARAM_BOUNDS, max_fit_points: int = 600, n_restarts: int = 3, seed: int = 0,
                 periodic=()):
        self.bounds = bounds
        self.max_fit_points = max_fit_points
        self.n_restarts = n_restarts
        self.seed = seed
        self.periodic = periodic

    def fit(self, X, Y) -> "LocomotionPrimitives":
        """Fit on parameters X (n x d) and outcomes Y (n x 3) = [Δx (m), Δy (m), Δψ (rad)].

        Raises:
            ValueError: shapes that do not match, non-finite values, or θ outside ``bounds``.
        """
        bounds = np.asarray(self.bounds, dtype=float)
        X, Y = np.asarray(X, dtype=float), np.asarray(Y, dtype=float)
        if X.ndim != 2 or X.shape[1] != len(bounds):
            raise ValueError(f"X must have shape (n, {len(bounds)}); got {X.shape}")
        if Y.shape != (len(X), len(OUTPUTS)):
            raise ValueError(f"Y must have shape ({len(X)}, {len(OUTPUTS)}) = [{', '.join(OUTPUTS)}]; got {Y.shape}")
        if not (np.isfinite(X).all() and np.isfinite(Y).all()):
            raise ValueError("X and Y must be finite (drop diverged trials first)")
        if ((X < bounds[:, 0]) | (X > bounds[:, 1])).any():
            raise ValueError("X must lie inside bounds")
        if len(X) < 3:
            raise ValueError(f"X must hold at least 3 evaluations; got {len(X)}")
        rng = np.random.default_rng(self.seed)
        U = _to_unit(X, bounds)
        subset = np.sort(rng.choice(len(X), self.max_fit_points, replace=False)) if len(X) > self.max_fit_points else None
        self.gps_ = []
        for k in range(len(OUTPUTS)):
            # a trial is deterministic, but neighbouring θ scatter (the landscape is rough): the model's std
            # carries that scatter as noise, so it keeps the noisy prior, not the noise-free default
            gp = GPSurrogate(n_restarts=self.n_restarts, periodic=tuple(self.periodic), noise_prior=NOISY_PRIOR,
                             noise_bounds=NOISY_BOUNDS)
            if subset is None:
                gp.fit(U, Y[:, k], rng)
            else:
                gp.fit(U[subset], Y[subset, k], rng)
                gp.restore(U, Y[:, k], gp.theta_, gp.jitter_)
            self.gps_.append(gp)
        self.bounds_ = bounds
        self.n_train_ = len(X)
        return self

    def predict(self, X, return_std: bool = False):
        """Predicted outcomes (m x 3), and with ``return_std`` their standard deviations (m x 3).

        The standard deviation is that of a new trial's outcome: model uncertainty plus the noise
        the GP learned (trial-to-trial scatter).
        """
        U = _to_unit(np.atleast_2d(np.asarray(X, dtype=float)), self.bounds_)
        means, stds = [], []
        for gp in self.gps_:
            mu, sd = gp.predict(U)
            means.append(mu)
            stds.append(np.sqrt(sd ** 2 + gp.noise_ * gp.y_std_ ** 2))
        mean, std = np.column_stack(means), np.column_stack(stds)
        return (mean, std) if return_std else mean

    def shoot(self, target, candidates: np.ndarray | None = None, n_samples: int = N_SHOOTING, seed: int = 0):
        """The θ whose predicted outcome comes closest to ``target`` in expectation.

        Args:
            target: [Δx, Δy] (m) or [Δx, Δy, Δψ] (m, m, rad).
            candidates: (n, d) θ to choose from; default ``n_samples`` Sobol points.

        Returns:
            (θ (d,), predicted mean (3,), predicted std (3,)).
        """
        C = sobol_candidates(n_samples, self.bounds_, seed) if candidates is None else np.asarray(candidates, float)
        mean, std = self.predict(C, return_std=True)
        k = choose(mean, std, target)
        return C[k], mean[k], std[k]
