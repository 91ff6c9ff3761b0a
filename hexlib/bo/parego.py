"""ParEGO multi-objective Bayesian optimisation (Knowles 2006).

Each iteration takes a weight vector on the simplex, normalises every
objective by the ideal point (the smallest observed value) and the nadir
point of the observed Pareto front, scalarises with the augmented
Chebyshev function

    f_lambda(x) = max_j(lambda_j f_j(x)) + rho * sum_j(lambda_j f_j(x)),

and maximises expected improvement of f_lambda.

Weights (``weights=``): ``"sobol"`` (default) takes the successive points
of a scrambled Sobol sequence mapped to the simplex, so every ask aims at a
new part of the front and the targets fill it evenly; ``"lattice"`` draws at
random from Knowles's simplex lattice
``{lambda : lambda_j in {0, 1/s, ..., 1}, sum lambda = 1}``, whose few
directions cap the hypervolume an interior front can reach (on DTLZ2 with 11
directions, 0.384 of the front's 0.425 at reference [1.1, 1.1], even with
every point on the front).

Normalisation (``normalize=``): ``"front"`` (default) by the front's nadir,
not the range of every observation, so dominated points far away (ZDT's
objective 2 reaches 10 where the front spans [0, 1]) do not squeeze the
front into a corner of the normalised space, where most weights would aim
at one end of it; ``"range"`` by the observed range of each objective, as
Knowles (2006). ``weights="lattice", normalize="range"`` is Knowles's
ParEGO. The two defaults belong together: Sobol weights with the range
reach hypervolume 0.717 on ZDT1 and 0.420 on ZDT2 (median of 10 seeds, 60
evaluations, the benchmark's problems), against 0.828 and 0.522 with the
front's nadir.

Not every run covers the whole front: on ZDT1 (d = 3) with 80 evaluations,
2 of 10 seeds end below 90% of the front's hypervolume (0.37 and 0.82 of
it, the median run 0.98), missing the end where objective 2 is smallest;
with ``normalize="range"`` such runs occur too. Judge ParEGO by the median
of several seeds, as ``python -m hexlib.bench bo`` does.

Two models:

* ``model="objectives"`` (default): one GP per normalised objective, and
  the EI of the scalarisation of their joint posterior, by quasi-Monte
  Carlo (the way BoTorch's qNParEGO scalarises). Each objective is smooth
  where the scalarisation has a kink along the front, so the model is
  accurate near the front, and an interior front (DTLZ2) converges.
* ``model="scalarized"``: Knowles's original, one GP fitted to the
  scalarised values.
"""

from __future__ import annotations

import copy
import dataclasses
import itertools
import warnings

import numpy as np
from scipy.special import logsumexp, ndtri
from scipy.stats import qmc

from ._utils import (
    check_float,
    check_point,
    check_points,
    check_positive_int,
    generator_from_state,
    generator_state,
    single_threaded_blas,
)
from .gp import NOISY, GPSurrogate, NoiseModel
from .optimize import sobol
from .optimizer import BaseOptimizer
from .pareto import pareto_front

__all__ = ["MODELS", "NORMALIZATIONS", "WEIGHTS", "ParEGO", "simplex_lattice", "simplex_sobol"]

#: Names accepted by ``ParEGO(model=...)``.
MODELS = ("objectives", "scalarized")
#: Names accepted by ``ParEGO(weights=...)``.
WEIGHTS = ("sobol", "lattice")
#: Names accepted by ``ParEGO(normalize=...)``.
NORMALIZATIONS = ("front", "range")
#: Quasi-Monte-Carlo samples of the objectives' posterior per proposal.
N_SAMPLES = 64
#: Sobol weights within this of a face of the simplex are moved onto it (see :func:`simplex_sobol`).
EDGE = 0.02
#: Smoothing of the improvement max(0, .) (normalised objective units).
TAU = 1e-3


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


def simplex_sobol(k: int, i: int, seed: int, edge: float | None = None) -> np.ndarray:
    """Point number ``i`` of a scrambled Sobol sequence on the (k - 1)-simplex.

    The i-th point u of the (k - 1)-dimensional sequence scrambled by
    ``seed`` is mapped to the simplex by the gaps of its sorted coordinates
    (uniform on the simplex for uniform u), so successive points spread
    evenly over the weights. Then ``edge`` is subtracted from every entry
    (negative ones set to 0) and the vector renormalised: a weight within
    ``edge`` of a face lies on it, so the vertices (one objective alone, up
    to the augmentation), which extend the front beyond its current ends,
    are drawn as often as interior directions near them (for k = 2, a
    fraction ``edge`` of the draws at each end). Without it the search can
    stall at one end of the front: once a corner point dominates the rest,
    the front's nadir collapses onto it and no interior weight aims beyond
    it (ZDT1-3 after 60 evaluations, 10 seeds: hypervolume median 0.66,
    lower quartile 0.39 without the edge; 0.83 and 0.73 with it).

    Returns:
        Weight vector (k,), entries >= 0 summing to 1.
    """
    try:
        engine = qmc.Sobol(k - 1, scramble=True, rng=seed)
    except TypeError:  # scipy < 1.15
        engine = qmc.Sobol(k - 1, scramble=True, seed=seed)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # balance warnings: one point at a time by design
        if i:
            engine.fast_forward(i)
        u = np.sort(engine.random(1)[0])
    w = np.maximum(np.diff(np.concatenate([[0.0], u, [1.0]])) - (EDGE if edge is None else edge), 0.0)
    if not w.sum() > 0:
        w[int(np.argmax(np.diff(np.concatenate([[0.0], u, [1.0]]))))] = 1.0
    return w / w.sum()


def _default_divisions(k: int) -> int:
    # Knowles (2006): s = 10 for two objectives (11 vectors), s = 4 for three (15).
    return {1: 1, 2: 10, 3: 4}.get(k, 3)


class ParEGO(BaseOptimizer):
    """Multi-objective BO by random augmented-Chebyshev scalarisations.

    Args:
        bounds: Box of shape (d, 2).
        n_objectives: Number of objectives k >= 2.
        n_divisions: Lattice divisions s of the weight simplex for
            ``weights="lattice"`` (default 10 for k = 2, 4 for k = 3, 3
            beyond).
        rho: Augmentation coefficient of the Chebyshev scalarisation.
        model: ``"objectives"`` (one GP per objective) or ``"scalarized"``
            (one GP on the scalarised values, Knowles 2006).
        weights: ``"sobol"`` (successive scrambled-Sobol points on the
            simplex) or ``"lattice"`` (random lattice vectors, Knowles 2006).
        normalize: ``"front"`` (ideal point to the observed front's nadir)
            or ``"range"`` (each objective's observed range, Knowles 2006).
        **kwargs: The shared arguments of
            :class:`~hexlib.bo.optimizer.BaseOptimizer`; ``acquisition`` is
            ``"ei"`` (as in ParEGO) or ``"ucb"``, and with
            ``model="objectives"`` the acquisition is always the
            scalarisation's EI.

    Attributes:
        weights_: Lattice of weight vectors (n_weights x k) (used with
            ``weights="lattice"``).
        weight_: Weight vector of the last model-based ask (k,), or None.
        n_weights_: Number of weight vectors drawn so far.
    """

    # saves from before the options ran Knowles's ParEGO, without periodic inputs
    _legacy_params = {"weights": "lattice", "normalize": "range", "periodic": ()}

    def __init__(self, bounds, n_objectives: int = 2, n_divisions: int | None = None, rho: float = 0.05, *,
                 model: str = "objectives", weights: str = "sobol", normalize: str = "front", **kwargs) -> None:
        if model not in MODELS:
            raise ValueError(f"model must be one of {MODELS}; got {model!r}")
        if weights not in WEIGHTS:
            raise ValueError(f"weights must be one of {WEIGHTS}; got {weights!r}")
        if normalize not in NORMALIZATIONS:
            raise ValueError(f"normalize must be one of {NORMALIZATIONS}; got {normalize!r}")
        self.model = model
        self.weights = weights
        self.normalize = normalize
        self.n_objectives = check_positive_int(n_objectives, "n_objectives", 2)
        self.n_divisions = None if n_divisions is None else check_positive_int(n_divisions, "n_divisions", 1)
        self.rho = check_float(rho, "rho", 0.0)
        self._n_objectives = self.n_objectives
        super().__init__(bounds, **kwargs)

    def _noise_model(self) -> NoiseModel:
        """The noisy-objective GP prior (:data:`~hexlib.bo.gp.NOISY`): with the noise-free default, ParEGO's
        hypervolume on ZDT1 fell from 0.803 to 0.656 (10 seeds; see the constant)."""
        return NOISY

    def _reset(self) -> None:
        super()._reset()
        s = self.n_divisions or _default_divisions(self.n_objectives)
        self.weights_ = simplex_lattice(self.n_objectives, s)
        self.weight_: np.ndarray | None = None
        self.n_weights_ = 0
        # scrambling of the weight sequence (drawn only when used, so the lattice keeps its stream)
        self._weight_seed = int(self.rng_.integers(2**63 - 1)) if self.weights == "sobol" else 0
        self.gps_ = [self._surrogate() for _ in range(self.n_objectives)]
        self._gps_fit_n: int | None = None  # number of observations the objective GPs are fitted on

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

    def minimize(self, f, n_iter: int, progress: bool = False, callback=None) -> tuple[np.ndarray, np.ndarray]:
        """Run ``n_iter`` evaluations of the vector objective ``f``; returns :meth:`pareto`.

        ``callback(self)`` runs after every evaluation, as in
        :meth:`~hexlib.bo.optimizer.BayesOpt.minimize` (True stops).
        """
        self._ask_tell_loop(f, n_iter, progress, callback)
        return self.pareto()

    @property
    def hyperparameters(self) -> tuple:
        """Hyperparameters of the GPs, fitted to every evaluation so far (read-only).

        With ``model="objectives"`` one :class:`~hexlib.bo.gp.Hyperparameters`
        per objective, in that objective's units (variances squared); with
        ``model="scalarized"`` one, of the GP on the scalarised values of
        the last weight vector (normalised units). Length scales are in the
        units of ``bounds``.

        Raises:
            RuntimeError: Before the first evaluation is told.
        """
        if self.model == "scalarized":
            return (super().hyperparameters,)
        if self.n_observations == 0:
            raise RuntimeError("no observations yet: tell() an evaluation first")
        gps = self.gps_
        if self._gps_fit_n != self.n_observations:  # fit copies: the optimiser's own state is untouched
            gps, rng = copy.deepcopy(self.gps_), generator_from_state(generator_state(self.rng_))
            U, Z = self._inputs(), self._normalised()
            for j, gp in enumerate(gps):
                gp.fit(U, Z[:, j], rng)
        lo, hi = self._bounds()
        span = np.where(hi - lo > 0, hi - lo, 1.0)
        out = []
        for j, gp in enumerate(gps):
            h = gp.hyperparameters(np.ptp(self.bounds, axis=1))
            out.append(dataclasses.replace(h, signal_variance=float(h.signal_variance * span[j] ** 2),
                                           noise_variance=float(h.noise_variance * span[j] ** 2),
                                           mean=float(h.mean * span[j] + lo[j])))
        return tuple(out)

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
        if self.weights == "sobol":
            self.weight_ = simplex_sobol(self.n_objectives, self.n_weights_, self._weight_seed)
        else:
            self.weight_ = self.weights_[int(self.rng_.integers(len(self.weights_)))].copy()
        self.n_weights_ += 1

    def _bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Normalisation (lo, hi) (k,) each: the ideal point and the nadir of the observed front.

        With ``normalize="front"``; an objective on which the front has no
        spread yet (a single non-dominated point) keeps the range of all
        observations, which ``normalize="range"`` uses throughout.
        """
        ok = ~self.failed_
        ref = self.Y_[ok] if ok.any() else np.zeros((1, self.n_objectives))
        lo, hi = ref.min(axis=0), ref.max(axis=0)
        if self.normalize == "range":
            return lo, hi
        nadir = ref[pareto_front(ref)].max(axis=0)
        return lo, np.where(nadir - lo > 0, nadir, hi)

    def _target_key(self):
        return None if self.weight_ is None else self.weight_.tolist()

    def scalarize(self, Y: np.ndarray, weight: np.ndarray) -> np.ndarray:
        """Augmented Chebyshev values (n,) of Y (n x k), normalised as ``normalize`` says."""
        lo, hi = self._bounds()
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

    def _normalised(self) -> np.ndarray:
        """Objectives normalised as ``normalize`` says (n x k); failures at the worst observed."""
        ok = ~self.failed_
        lo, hi = self._bounds()
        worst = self.Y_[ok].max(axis=0) if ok.any() else hi
        Z = (np.where(ok[:, None], self.Y_, worst) - lo) / np.where(hi - lo > 0, hi - lo, 1.0)
        return np.nan_to_num(Z, nan=1.0, posinf=1.0, neginf=0.0)

    @single_threaded_blas
    def _objective_gps(self) -> list[GPSurrogate]:
        """One GP per normalised objective, fitted on the current data (cached, warm-started)."""
        if self._gps_fit_n != self.n_observations:
            U, Z = self._inputs(), self._normalised()
            for j, gp in enumerate(self.gps_):
                gp.fit(U, Z[:, j], self.rng_)
            self._gps_fit_n = self.n_observations
        return self.gps_

    def _model_acquisition(self, full, U_obs, pending):
        if self.model == "scalarized":
            return super()._model_acquisition(full, U_obs, pending)
        gps = [gp.believe(pending) for gp in self._objective_gps()]
        ok = ~self.failed_
        scal = self._chebyshev(self._normalised())
        best = float(np.min(scal[ok])) if ok.any() else float(np.min(scal))
        base = ndtri(np.clip(sobol(N_SAMPLES, self.n_objectives, self.rng_), 1e-6, 1 - 1e-6))
        return _ScalarisedEI(gps, self.weight_, self.rho, best, base), scal

    def _metric_gps(self) -> list[GPSurrogate]:
        return self.gps_ if self.model == "objectives" else [self.gp_]

    def _chebyshev(self, Z: np.ndarray) -> np.ndarray:
        wz = Z * self.weight_
        return wz.max(axis=-1) + self.rho * wz.sum(axis=-1)

    def _extra_state(self):
        arrays = {"weight": self.weight_} if self.weight_ is not None else {}
        gps = []
        for j, gp in enumerate(self.gps_):
            if gp.theta_ is not None:
                arrays[f"gp{j}_theta"] = gp.theta_
            gps.append(gp.state())
        fitted = self._gps_fit_n == self.n_observations and all(gp.fitted for gp in self.gps_)
        meta = {"gps": gps, "gps_fitted": bool(fitted and self.n_observations),
                "n_weights": self.n_weights_, "weight_seed": self._weight_seed}
        return meta, arrays

    def _set_extra_state(self, meta, arrays) -> None:
        self.weight_ = arrays["weight"].copy() if "weight" in arrays else None
        if "n_weights" in meta:  # else a save from before the sequence: lattice weights (_legacy_params)
            self.n_weights_, self._weight_seed = int(meta["n_weights"]), int(meta["weight_seed"])
        for j, (gp, gm) in enumerate(zip(self.gps_, meta.get("gps", []))):
            gp.n_fits_, gp.jitter_, gp.kernel_ = int(gm["n_fits"]), float(gm["jitter"]), str(gm["kernel"])
            gp.theta_ = arrays[f"gp{j}_theta"].copy() if f"gp{j}_theta" in arrays else None
        if meta.get("gps_fitted"):
            # fitted on exactly this data: rebuild without optimisation (the RNG untouched)
            U, Z = self._inputs(), self._normalised()
            for j, gp in enumerate(self.gps_):
                gp.restore(U, Z[:, j], gp.theta_, gp.jitter_)
            self._gps_fit_n = self.n_observations


def _log_softplus(x: np.ndarray) -> np.ndarray:
    """log(log(1 + exp(x))), stable for every x."""
    return np.where(x > 30.0, np.log(np.maximum(x, 30.0)),
                    np.where(x < -30.0, x, np.log(np.log1p(np.exp(np.clip(x, -30.0, 30.0))))))


def _dlog_softplus(x: np.ndarray) -> np.ndarray:
    """d/dx log(softplus(x)) = sigmoid(x) / softplus(x)."""
    xc = np.clip(x, -30.0, 30.0)
    mid = 1.0 / ((1.0 + np.exp(-xc)) * np.log1p(np.exp(xc)))
    return np.where(x > 30.0, 1.0 / np.maximum(x, 30.0), np.where(x < -30.0, 1.0, mid))


class _ScalarisedEI:
    """log EI of the augmented Chebyshev scalarisation of independent objective GPs (maximised).

    The improvement ``max(0, best - s)`` of each of S quasi-Monte-Carlo
    samples s of the scalarised objectives is smoothed as
    ``TAU * softplus((best - s) / TAU)`` (positive everywhere, so far from
    the incumbent the log still ranks points), then averaged.

    Args:
        gps: One fitted surrogate per normalised objective.
        weight: Weight vector (k,).
        rho: Augmentation coefficient.
        best: Incumbent: the smallest scalarised observed value.
        base: Standard-normal base samples (S x k).
    """

    def __init__(self, gps, weight, rho, best, base) -> None:
        self.gps, self.w, self.rho, self.best, self.base = gps, np.asarray(weight), float(rho), float(best), base

    def _marginals(self, U, grad):
        out = []
        for gp in self.gps:
            if grad:
                mu, var, dmu, dvar = gp.posterior(U, grad=True)
            else:
                mu, var = gp.posterior(U)
            sd = np.sqrt(var)
            item = [mu * gp.y_std_ + gp.y_mean_, sd * gp.y_std_]
            if grad:
                item += [dmu * gp.y_std_, dvar / (2.0 * sd)[:, None] * gp.y_std_]
            out.append(item)
        return out

    def __call__(self, U: np.ndarray, grad: bool = False):
        marg = self._marginals(U, grad)
        mu = np.stack([m[0] for m in marg], axis=-1)  # (m, k)
        sd = np.stack([m[1] for m in marg], axis=-1)
        F = mu[:, None, :] + sd[:, None, :] * self.base[None, :, :]  # (m, S, k)
        wz = F * self.w
        s = wz.max(axis=2) + self.rho * wz.sum(axis=2)  # (m, S)
        x = (self.best - s) / TAU
        lsp = _log_softplus(x)
        n = self.base.shape[0]
        val = logsumexp(lsp, axis=1) - np.log(n) + np.log(TAU)
        if not grad:
            return val
        wts = np.exp(lsp - logsumexp(lsp, axis=1, keepdims=True))  # (m, S)
        top = (wz == wz.max(axis=2, keepdims=True)).astype(float)
        ds_dF = self.w * (top + self.rho)  # (m, S, k)
        coef = wts * _dlog_softplus(x) * (-1.0 / TAU)  # (m, S)
        g = np.zeros_like(U, dtype=float)
        for j, m in enumerate(marg):
            a = coef * ds_dF[:, :, j]  # (m, S)
            g += a.sum(axis=1)[:, None] * m[2] + (a * self.base[None, :, j]).sum(axis=1)[:, None] * m[3]
        return val, g
