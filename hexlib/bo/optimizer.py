"""Single-objective Bayesian optimisation (:class:`BayesOpt`), its evaluation
:class:`Trace`, and the shared machinery (:class:`BaseOptimizer`) that
:class:`~hexlib.bo.parego.ParEGO` and
:class:`~hexlib.bo.contextual.ContextualBO` build on.

Every optimiser minimises over a box ``bounds`` of shape (d, 2). Inputs are
mapped to the unit cube and targets standardised before they reach the GP
(:mod:`hexlib.bo.gp`); acquisitions (:mod:`hexlib.bo.acquisition`) are
maximised by a Sobol sweep plus L-BFGS-B polish (:mod:`hexlib.bo.optimize`).
The first ``n_initial`` asks come from a scrambled Sobol design.

All randomness comes from one numpy Generator seeded by ``seed``: the same
seed and the same calls give a bit-identical sequence. :meth:`save` writes
every piece of state that affects the next ask (data, RNG state, warm-start
hyperparameters, counters) to an ``.npz`` file with JSON metadata and no
pickles, and :meth:`load` continues exactly where the saved run was.
"""

from __future__ import annotations

import copy
import inspect
import json
import os
import time
import warnings
import zipfile
from dataclasses import dataclass
from typing import Any, Callable

import numpy as np

from ._utils import (
    as_generator,
    check_bounds,
    check_float,
    check_point,
    check_points,
    check_positive_int,
    from_unit,
    generator_from_state,
    generator_state,
    single_threaded_blas,
    to_unit,
)
from .acquisition import check_acquisition, make_acquisition
from .gp import NOISE_FREE, NOISY, UNIT_MODE_LOC, GPSurrogate, Hyperparameters, NoiseModel, check_periodic
from .optimize import local_candidates, maximize, sobol, unit_distance

__all__ = ["BaseOptimizer", "BayesOpt", "FailedEvaluationWarning", "MinimizeResult", "NoisyBestWarning", "Trace"]

_FORMAT = "hexlib.bo"
_VERSION = 1
#: A proposal keeps at least this Euclidean distance (unit cube of the
#: optimised inputs) from every point already evaluated or pending in the
#: same context, whatever the fitted length scales: on a deterministic
#: objective a repeat tells nothing, and on a noisy one a point this close is
#: as good as a repeat. The floor of the guard below (issue 28): where the
#: fitted length scales are short (sharp valleys) the radius in length
#: scales shrinks below the near-repeat measure 1e-3, and with a floor of
#: 1e-4 7.5% of the model-based proposals on Shekel-5 (30 of 400, 10 seeds)
#: and 8.0% on Shekel-10 came within 1e-3 of an evaluated point; 7 of those
#: 62 improved the incumbent, against 336 of the other 738 proposals. With
#: the floor at 1e-3 none does, and the median and worst regret over the
#: 10 seeds stay as they were on Shekel-5, Shekel-10, Alpine-1-5,
#: Hartmann-3, Branin and Michalewicz-5.
MIN_DISTANCE = 1e-3
#: On top of that, a proposal keeps at least this distance, in units of the
#: GP's fitted length scales (:meth:`~hexlib.bo.gp.GPSurrogate.distance`),
#: from every point evaluated or pending: there the kernel's correlation with
#: the known point is above 1 - 5/6 * 0.01^2 (Matern-5/2), so the point tells
#: the model what it knows already (on a deterministic objective; under
#: noise a point just outside the radius tells the same as one inside).
#: Over 10 seeds of 8 noise-free problems (Hartmann-3 and -6, Branin,
#: Shekel-10, Michalewicz-5, Wells-3, Cauchy-wells-4, Wells-5; with the
#: noise prior of :class:`~hexlib.bo.gp.HyperPrior`, without
#: :data:`NEAR_CAP`) radii 0.002, 0.005 and 0.01 left 12%, 2.7% and 1.1% of
#: the model-based proposals within 1e-3 (unit cube) of an evaluated point;
#: on the benchmark's full suite 0.01 with the cap leaves 0.4%.
NEAR_RADIUS = 0.01
#: ... but no farther than this Euclidean distance (unit cube): a point
#: twice the issue's near-repeat measure (1e-3) from every known point is
#: no near-repeat by it, and on a smooth objective (length scales above 0.2
#: of the box) the radius alone would keep proposals 0.02 apart and stall
#: the refinement (a 3-d bowl, length scales 2.3: regret 1.6e-5 to 3.8e-5
#: after 40 evaluations, against 2e-8 to 6e-7 without the guard). With
#: length scales of 0.1 or more, points within 1e-3 stay excluded.
NEAR_CAP = 2e-3
#: Bounds of the ARD length scales of the optimisers' GPs (unit cube; GPSurrogate's own default, which
#: :mod:`hexlib.primitives` keeps, is (2.5e-2, 1e2)). Beyond a few box widths a length scale is not learnt
#: from points inside the box: at 3 the Matern-5/2 correlation across the whole box is still 0.92, and longer
#: ones only make the model a low-order polynomial along that input. On Perm-4 (beta 10) (values 1.4e4 to
#: 5.3e6) the MAP fit of seed 5 put 5 to 30 box widths on inputs 3 and 4; along them the model extrapolated a
#: trend, and the proposals alternated between the corners of those two inputs until the seed ended at
#: 14 046, worse than every random-search run (worst 11 800). The fit was also in a local optimum (12 of 41
#: fits 0.5 to 4.6 nats short of a restarted fit), but restarting every fit only moved the bad seed (seed 0 at
#: 14 290). On Ackley-5 seed 8 (length scales 6 to 64, the data read as noise) the search never left the outer
#: plateau (20.07, random search's worst 19.87). Caps of 10, 5 and 3 were tried on those two seeds; 3 fixed both
#: (1306 and 16.82) and over 10 seeds Perm's worst is 4000. Full suite (issue 28): every requirement line that
#: passed still passes and both worst-seed lines now pass, but several medians are worse (Ackley-5 2.947 to
#: 4.042, Levy-4 0.236 to 0.410, Colville-4 90.8 to 176, Michalewicz-5 -4.361 to -3.981); see docs/bo.md.
LENGTH_SCALE_BOUNDS = (2.5e-2, 3.0)


class NoisyBestWarning(UserWarning):
    """:attr:`BayesOpt.best` read on an optimiser told that its objective is noisy.

    Under noise the lowest observation is optimistic by about one noise
    standard deviation (it is the luckiest draw), and the point behind it
    is often not the best one: :meth:`BayesOpt.recommend` is the point to
    report.
    """


class FailedEvaluationWarning(UserWarning):
    """A NaN or inf was told: it is recorded as a failed evaluation (warned once per optimiser).

    The evaluation stays in :attr:`BaseOptimizer.trace` with ``failed`` set,
    and the GP sees it as the worst finite value told so far (so the search
    moves away from it). A NaN from a bug in the objective would otherwise
    quietly become data.
    """


@dataclass(frozen=True)
class MinimizeResult:
    """What :meth:`BayesOpt.minimize` found, the same under every acquisition.

    Attributes:
        x_best: The best successful evaluation, shape (d,): the lowest observed value's point.
        y_best: Its observed value (under noise the luckiest draw, optimistic by about the noise).
        x_recommended: :meth:`BayesOpt.recommend`, the argmin of the posterior mean, shape (d,):
            the point to report under noise.
        y_recommended: The posterior mean there (objective units).
    """

    x_best: np.ndarray
    y_best: float
    x_recommended: np.ndarray
    y_recommended: float


@dataclass(frozen=True)
class Trace:
    """Every evaluation told to an optimiser, in order (read-only arrays).

    Attributes:
        X: Evaluated points, shape (n x d).
        y: Observed values as told, shape (n,) (or (n x k) for k objectives);
            NaN/inf entries are kept here and flagged in ``failed``.
        t_ask: Wall-clock time (``time.time()``) each point was asked, shape
            (n,); the time of the tell for points that were never asked.
        t_tell: Wall-clock time each value was told, shape (n,).
        failed: True where the evaluation returned a non-finite value, (n,).
        C: Contexts, shape (n x d_c); (n x 0) for non-contextual optimisers.
    """

    X: np.ndarray
    y: np.ndarray
    t_ask: np.ndarray
    t_tell: np.ndarray
    failed: np.ndarray
    C: np.ndarray

    def __post_init__(self) -> None:
        for name in ("X", "y", "t_ask", "t_tell", "failed", "C"):
            arr = np.array(getattr(self, name))
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)

    def __len__(self) -> int:
        return int(self.X.shape[0])

    def best_so_far(self) -> np.ndarray:
        """Running minimum of ``y`` over successful evaluations.

        Returns:
            Shape (n,) (or (n x k), per objective); +inf before the first
            successful evaluation.
        """
        y = np.where(self.failed.reshape((-1,) + (1,) * (self.y.ndim - 1)), np.inf, self.y)
        if len(y) == 0:
            return y.astype(float)
        return np.minimum.accumulate(y, axis=0)

    def elapsed(self) -> np.ndarray:
        """Seconds from the first ask to each ask, shape (n,)."""
        return self.t_ask - self.t_ask[0] if len(self) else self.t_ask.copy()


class BaseOptimizer:
    """Shared constructor arguments and ask/tell machinery of every optimiser; not used directly.

    Subclasses set their own arguments, then call ``super().__init__`` with
    the shared ones (which validates them and resets the state), define the
    targets the GP sees (:meth:`_targets`) and may fix context dimensions
    during acquisition optimisation.

    Args:
        bounds: Box of the optimised inputs, shape (d, 2), one ``[low, high]`` row per input.
        acquisition: ``"ei"`` (log expected improvement below the best
            posterior mean at an evaluated point), ``"nei"`` (log noisy EI,
            averaged over joint fantasies of the evaluated points: for
            strong noise) or ``"ucb"`` (lower confidence bound
            ``mu - kappa * sigma``).
        n_initial: Size of the scrambled Sobol initial design.
        kappa: Exploration weight of UCB.
        n_candidates: Size of the Sobol sweep over the acquisition.
        n_polish: Number of sweep points polished with L-BFGS-B.
        gp_restarts: Marginal-likelihood restarts on the first GP fits.
        seed: None, an integer, or a numpy Generator (copied).
        periodic: Indices of the inputs that are periodic over their row of
            ``bounds``, whose two ends are one point (a phase on
            [-pi, pi]): the GP sees them on a circle (a valid kernel, one
            length scale each; see :func:`~hexlib.bo.gp.embed`), local
            search wraps around them, and distances are measured around the
            circle. Default: none.
    """

    _n_objectives = 1  # length of one observation
    _context_bounds: np.ndarray | None = None
    #: Constructor arguments a save made before they existed implies (so it resumes as it ran).
    _legacy_params: dict[str, Any] = {"periodic": ()}

    # --------------------------------------------------------------- config
    def __init__(
        self,
        bounds,
        acquisition: str = "ei",
        n_initial: int = 10,
        kappa: float = 2.0,
        n_candidates: int = 1024,
        n_polish: int = 5,
        gp_restarts: int = 3,
        seed=None,
        periodic: tuple[int, ...] = (),
    ) -> None:
        self.bounds = check_bounds(bounds, "bounds")
        self.periodic = check_periodic(periodic, self.bounds.shape[0])
        self.acquisition = check_acquisition(acquisition)
        self.n_initial = check_positive_int(n_initial, "n_initial", 1)
        self.kappa = check_float(kappa, "kappa", 0.0)
        self.n_candidates = check_positive_int(n_candidates, "n_candidates", 1)
        self.n_polish = check_positive_int(n_polish, "n_polish", 0)
        self.gp_restarts = check_positive_int(gp_restarts, "gp_restarts", 0)
        as_generator(seed)  # validates
        self.seed = seed
        self._reset()

    @classmethod
    def _param_names(cls) -> list[str]:
        """Constructor arguments: each class's own (subclass first), then the shared ones of this base."""
        names: list[str] = []
        for klass in cls.__mro__:
            if "__init__" not in vars(klass) or klass is object:
                continue
            for p in inspect.signature(klass.__init__).parameters.values():
                if p.name != "self" and p.kind not in (p.VAR_POSITIONAL, p.VAR_KEYWORD) and p.name not in names:
                    names.append(p.name)
        return names

    def get_params(self) -> dict[str, Any]:
        """Constructor arguments (scikit-learn style)."""
        return {name: getattr(self, name) for name in self._param_names()}

    @property
    def dim(self) -> int:
        """Number of optimised inputs d."""
        return int(self.bounds.shape[0])

    @property
    def _context_dim(self) -> int:
        return 0 if self._context_bounds is None else int(self._context_bounds.shape[0])

    # ---------------------------------------------------------------- state
    def _reset(self) -> None:
        self.rng_ = as_generator(self.seed)
        self.gp_ = self._surrogate(getattr(self, "kernel", "matern52"))
        self.design_ = sobol(self.n_initial, self.dim, self.rng_)
        self.n_design_asked_ = 0
        self.n_asks_ = 0
        d, dc, k = self.dim, self._context_dim, self._n_objectives
        self.X_ = np.empty((0, d))
        self.C_ = np.empty((0, dc))
        self.Y_ = np.empty((0,)) if k == 1 else np.empty((0, k))
        self.t_ask_ = np.empty(0)
        self.t_tell_ = np.empty(0)
        self.failed_ = np.empty(0, dtype=bool)
        self.pending_: list[tuple[np.ndarray, np.ndarray, float]] = []
        self._fit_key: Any = None  # key of the data the GP is fitted on
        self._warned_failed = False  # FailedEvaluationWarning given
        self._shadow: tuple | None = None  # (key, gp, rng) fitted by a read-only call

    @property
    def n_observations(self) -> int:
        """Number of evaluations told so far (failed ones included)."""
        return int(self.X_.shape[0])

    @property
    def trace(self) -> Trace:
        """All evaluations so far as a :class:`Trace`."""
        return Trace(self.X_, self.Y_, self.t_ask_, self.t_tell_, self.failed_, self.C_)

    @property
    def hyperparameters(self) -> Hyperparameters:
        """The GP's hyperparameters, fitted to every evaluation told so far (read-only).

        Length scales are in the units of each row of ``bounds`` (then of
        ``context_bounds``), variances in squared objective units; see
        :class:`~hexlib.bo.gp.Hyperparameters`. The fit is the one the next
        ask uses; reading it does not change later asks.

        Raises:
            RuntimeError: Before the first evaluation is told.
        """
        return self._fitted_gp(commit=False).hyperparameters(self._input_scale())

    def _input_scale(self) -> np.ndarray:
        """Width of each GP input's range in the user's units, shape (d + d_c,)."""
        scale = np.ptp(self.bounds, axis=1)
        if self._context_dim:
            scale = np.concatenate([scale, np.ptp(self._context_bounds, axis=1)])
        return scale

    @property
    def best(self) -> tuple[np.ndarray, Any]:
        """``(x, y)`` of the best successful evaluation (x of shape (d,)): the lowest observed value.

        On a noisy objective that is the luckiest draw, not the best point:
        an optimiser told that its objective is noisy (``acquisition="nei"``)
        warns with :class:`NoisyBestWarning` here; report
        :meth:`~BayesOpt.recommend` instead.

        Raises:
            RuntimeError: If no evaluation has succeeded yet.
        """
        if getattr(self, "acquisition", None) == "nei":
            warnings.warn("acquisition='nei' says the objective is noisy: best is the lowest noisy observation, "
                          "optimistic by about the noise; report recommend(), the argmin of the posterior mean",
                          NoisyBestWarning, stacklevel=2)
        return self._best_observed()

    def _best_observed(self) -> tuple[np.ndarray, Any]:
        ok = np.flatnonzero(~self.failed_)
        if ok.size == 0:
            raise RuntimeError("no successful evaluation yet: tell() a finite value first")
        y = self.Y_ if self.Y_.ndim == 1 else self.Y_[:, 0]
        i = int(ok[np.argmin(y[ok])])
        yi = self.Y_[i]
        return self.X_[i].copy(), (float(yi) if np.ndim(yi) == 0 else yi.copy())

    # ------------------------------------------------------------ recording
    def _check_y(self, y: Any, name: str = "y") -> Any:
        k = self._n_objectives
        if k == 1:
            if y is None or isinstance(y, (bool, str, bytes)):
                raise ValueError(f"{name} must be a real number (NaN/inf mark a failed evaluation); got {y!r}")
            try:
                arr = np.asarray(y, dtype=float)
            except (TypeError, ValueError) as exc:
                raise ValueError(f"{name} must be a real number; got {y!r}") from exc
            if arr.size != 1:
                raise ValueError(f"{name} must be a single real number; got shape {arr.shape}")
            return float(arr.reshape(()))
        try:
            arr = np.asarray(y, dtype=float)
        except (TypeError, ValueError) as exc:
            raise ValueError(f"{name} must be {k} real numbers (one per objective); got {y!r}") from exc
        if arr.shape != (k,):
            raise ValueError(f"{name} must have length n_objectives = {k}; got shape {arr.shape}")
        return arr

    def _check_values(self, y: Any, n: int, name: str = "y") -> np.ndarray:
        """Validate the values of n evaluations: (n,) for one objective, (n x k) for k.

        Every entry is checked as :meth:`tell` checks one value, so None or
        a string is an error (not a failed evaluation), and shapes are not
        silently flattened.

        Returns:
            Float array of shape (n,) or (n x k).

        Raises:
            ValueError: Naming the field and what it must be.
        """
        k = self._n_objectives
        want = f"({n},)" if k == 1 else f"({n}, {k})"
        if y is None:
            raise ValueError(f"{name} must be an array of shape {want} of real numbers "
                             f"(NaN/inf mark a failed evaluation); got None")
        arr = y if isinstance(y, np.ndarray) else np.asarray(y, dtype=object)
        ok_shapes = ((n,), (n, 1)) if k == 1 else ((n, k),)
        if arr.shape not in ok_shapes:
            raise ValueError(f"{name} must have one value per row of X, shape {want}; got shape {arr.shape}")
        out = np.empty(arr.size)
        for i, v in enumerate(arr.reshape(-1)):
            if v is None or isinstance(v, (bool, np.bool_, str, bytes, np.str_, np.bytes_)):
                raise ValueError(f"{name}[{i // k if k > 1 else i}] must be a real number "
                                 f"(NaN/inf mark a failed evaluation); got {v!r}")
            try:
                out[i] = float(v)
            except (TypeError, ValueError) as exc:
                raise ValueError(f"{name}[{i // k if k > 1 else i}] must be a real number; got {v!r}") from exc
        return out if k == 1 else out.reshape(n, k)

    def _record(self, x: np.ndarray, c: np.ndarray, y: Any) -> None:
        now = time.time()
        t_ask = now
        for j, (px, pc, pt) in enumerate(self.pending_):
            if np.array_equal(px, x) and np.array_equal(pc, c):
                t_ask = pt
                del self.pending_[j]
                break
        fail = not bool(np.all(np.isfinite(y)))
        if fail:
            self._warn_failed(x, y)
        self.X_ = np.vstack([self.X_, x[None, :]])
        self.C_ = np.vstack([self.C_, c[None, :]])
        self.Y_ = np.concatenate([self.Y_, np.asarray(y, dtype=float)[None, ...]])
        self.t_ask_ = np.append(self.t_ask_, t_ask)
        self.t_tell_ = np.append(self.t_tell_, now)
        self.failed_ = np.append(self.failed_, fail)

    def _warn_failed(self, x: np.ndarray, y: Any) -> None:
        """Warn of the first non-finite value told to this optimiser (:class:`FailedEvaluationWarning`)."""
        if self._warned_failed:
            return
        self._warned_failed = True
        warnings.warn(f"y = {np.asarray(y).tolist()} told at x = {x.tolist()} is recorded as a failed evaluation "
                      f"(trace.failed; the GP sees the worst finite value told); later failures are recorded "
                      f"without a warning", FailedEvaluationWarning, stacklevel=4)

    # ----------------------------------------------------------- modelling
    def _inputs(self) -> np.ndarray:
        """GP training inputs on the unit cube, shape (n x (d + d_c))."""
        U = to_unit(self.X_, self.bounds)
        if self._context_dim:
            U = np.hstack([U, to_unit(self.C_, self._context_bounds)])
        return U

    def _targets(self) -> np.ndarray:
        """Finite GP targets (n,): failed evaluations imputed with the worst finite value."""
        y = np.asarray(self.Y_, dtype=float)
        ok = ~self.failed_
        out = y.copy()
        out[~ok] = np.max(y[ok]) if ok.any() else 0.0
        return out

    def _target_key(self) -> Any:
        return None

    def _data_key(self) -> str:
        return json.dumps([self.n_observations, self._target_key()])

    @single_threaded_blas
    def _fitted_gp(self, commit: bool = True) -> GPSurrogate:
        """GP fitted on the current data (cached; warm-started fit otherwise).

        With ``commit=False`` (read-only callers such as ``recommend``) the
        fit runs on copies of the surrogate and RNG, which the next
        committing call adopts, so read-only calls never change the sequence
        of asks.
        """
        if self.n_observations == 0:
            raise RuntimeError("no observations yet: tell() an evaluation first")
        key = self._data_key()
        if self._fit_key == key and self.gp_.fitted:
            return self.gp_
        rng_state = generator_state(self.rng_)
        if self._shadow is not None and self._shadow[0] == key and self._shadow[3] == rng_state:
            if not commit:
                return self._shadow[1]
            _, self.gp_, self.rng_, _ = self._shadow
            self._shadow, self._fit_key = None, key
            return self.gp_
        U, y = self._inputs(), self._targets()
        if commit:
            self.gp_.fit(U, y, self.rng_)
            self._fit_key, self._shadow = key, None
            return self.gp_
        gp, rng = copy.deepcopy(self.gp_), generator_from_state(rng_state)
        gp.fit(U, y, rng)
        self._shadow = (key, gp, rng, rng_state)
        return gp

    def _noise_model(self) -> NoiseModel:
        """The GP's noise prior and bounds: :data:`~hexlib.bo.gp.NOISY` when told the objective is noisy.

        ``acquisition="nei"`` is the user's word that the objective is
        noisy; otherwise the GP's default prior expects a deterministic one
        (:data:`~hexlib.bo.gp.NOISE_FREE`).
        """
        return NOISY if self.acquisition == "nei" else NOISE_FREE

    def _signal_loc(self) -> float:
        """Log-location of the GP's signal-variance prior: its mode at the unit variance under ``"nei"``.

        The default prior, ``LogNormal(0, 0.75)``, has its mode at 0.57 of
        the standardised outputs' variance, and a MAP fit lands near it
        (fitted 0.43-0.67 on Wells-4 + noise 0.05). On the same data
        hexlib's noisy EI then proposed points a median 0.054 (unit cube)
        from its incumbent where BoTorch's qLogNEI proposed 0.19 (4 seeds,
        after 15, 25 and 35 evaluations), each maximiser finding the higher
        value of its own acquisition. With the mode at 1, on Hartmann-4 +
        noise 0.05 over 30 seeds the recommendation ends in a side basin on
        5 (7 before; qLogNEI 3) and per seed against qLogNEI 17-13 (14-16
        before); Branin + noise 0.5 15-15 (14-16 before; issue 28).
        """
        return UNIT_MODE_LOC if self.acquisition == "nei" else 0.0

    def _surrogate(self, kernel: str = "matern52") -> GPSurrogate:
        """A new, unfitted GP with this optimiser's restarts, periodic inputs, priors and :data:`LENGTH_SCALE_BOUNDS`."""
        noise = self._noise_model()
        return GPSurrogate(n_restarts=self.gp_restarts, kernel=kernel, periodic=self.periodic,
                           length_scale_bounds=LENGTH_SCALE_BOUNDS,
                           noise_prior=noise.prior, noise_bounds=noise.bounds, signal_loc=self._signal_loc())

    def _in_design(self) -> bool:
        return self.n_design_asked_ < self.n_initial and self.n_observations < self.n_initial

    def _acquisition_fn(self, gp: GPSurrogate, best: float, Z: np.ndarray) -> Callable:
        """The acquisition to maximise; Z (k x (d + d_c)): the observed points at the asked context."""
        return make_acquisition(self.acquisition, gp, best, self.kappa, Z=Z, rng=self.rng_)

    @single_threaded_blas
    def _propose(self, c_unit: np.ndarray | None = None) -> np.ndarray:
        """Next point on the unit cube of the optimised inputs, shape (d,)."""
        d = self.dim
        if self._in_design():
            u = self.design_[self.n_design_asked_]
            self.n_design_asked_ += 1
            return u.copy()
        if self.n_observations == 0:
            return self.rng_.random(d)
        self._before_fit()
        U_obs = to_unit(self.X_, self.bounds)
        fix = None if c_unit is None else np.broadcast_to(c_unit, (1, len(c_unit)))

        def full(U: np.ndarray) -> np.ndarray:
            return U if fix is None else np.hstack([U, np.broadcast_to(fix, (len(U), fix.shape[1]))])

        U_pend, C_pend = self._pending_unit()
        acq, rank = self._model_acquisition(full, U_obs, np.hstack([U_pend, C_pend]))

        def fun(U: np.ndarray, grad: bool = False):
            if not grad:
                return acq(full(U))
            v, g = acq(full(U), grad=True)
            return v, g[:, :d]

        top = U_obs[np.argsort(rank, kind="stable")[:3]]
        extra = local_candidates(top, 32, self.rng_, periodic=self.periodic)
        # every point known, at its own context: a θ tried at one context is news at another
        seen = np.vstack([self._inputs(), np.hstack([U_pend, C_pend])])
        u, _ = maximize(fun, d, self.rng_, n_candidates=self.n_candidates, n_polish=self.n_polish, extra=extra,
                        periodic=self.periodic, novelty=self._novelty(full, seen))
        return u

    def _novelty(self, full: Callable, seen: np.ndarray) -> Callable:
        """``novelty(U)`` (m,) of candidates U (m x d): below 1 where a proposal would repeat what is known.

        The smaller of the unit-cube distance to the nearest point in
        ``seen`` (evaluated or pending, in the GP's inputs) over
        :data:`MIN_DISTANCE` and, with :data:`NEAR_RADIUS` > 0, the smallest
        over the seen points of the larger of the kernel distance (in fitted
        length scales, the largest over the optimiser's GPs) over
        :data:`NEAR_RADIUS` and the unit-cube distance over :data:`NEAR_CAP`.
        """
        gps = self._metric_gps()
        periodic = self.periodic

        def novelty(U: np.ndarray) -> np.ndarray:
            F = full(np.atleast_2d(U))
            dist = unit_distance(F, seen, periodic)
            out = np.min(dist, axis=1) / MIN_DISTANCE
            if NEAR_RADIUS > 0:
                kernel = np.max([gp.distance(F, seen) for gp in gps], axis=0) / NEAR_RADIUS
                out = np.minimum(out, np.min(np.maximum(kernel, dist / NEAR_CAP), axis=1))
            return out

        return novelty

    def _metric_gps(self) -> list[GPSurrogate]:
        """The fitted GPs whose length scales judge a near-repeat."""
        return [self.gp_]

    def _model_acquisition(self, full: Callable, U_obs: np.ndarray, pending: np.ndarray) -> tuple[Callable, np.ndarray]:
        """The acquisition of the fitted model, and a ranking (n,) of the evaluated points (lower: better).

        Args:
            full: Maps points of the optimised inputs (m x d) to the GP's
                inputs (contexts appended).
            U_obs: Evaluated points on the unit cube (n x d).
            pending: Pending points in the GP's inputs (k x (d + d_c)),
                believed observed at the posterior mean.
        """
        gp = self._fitted_gp(commit=True)
        mu_obs = gp.posterior(full(U_obs))[0]
        ok = ~self.failed_ if np.any(~self.failed_) else np.ones(self.n_observations, dtype=bool)
        acq = self._acquisition_fn(gp.believe(pending), float(np.min(mu_obs)), full(U_obs[ok]))
        return acq, mu_obs

    def _context_unit(self, C: np.ndarray) -> np.ndarray:
        """Contexts (n x d_c) on their unit cube ((n x 0) without contexts)."""
        return to_unit(C, self._context_bounds) if self._context_dim else np.empty((len(C), 0))

    def _pending_unit(self) -> tuple[np.ndarray, np.ndarray]:
        """Points asked but not told, on the unit cubes: (k x d), (k x d_c)."""
        k = len(self.pending_)
        U = to_unit(np.array([p[0] for p in self.pending_], dtype=float).reshape(k, self.dim), self.bounds)
        C = np.array([p[1] for p in self.pending_], dtype=float).reshape(k, self._context_dim)
        return U, self._context_unit(C)

    def _ask_points(self, n: int | None, c: np.ndarray | None = None) -> np.ndarray:
        """``n`` points for parallel workers ((n x d)), or one (d,) if n is None.

        Each point is recorded as pending; the next ones are proposed with
        the pending points believed observed at their posterior mean (the
        Kriging believer), so a batch holds distinct points.
        """
        if n is not None:
            n = check_positive_int(n, "n", 1)
            return np.array([self._ask_points(None, c) for _ in range(n)]).reshape(n, self.dim)
        cu = None if c is None else to_unit(c, self._context_bounds)
        x = from_unit(self._propose(cu), self.bounds)
        self.n_asks_ += 1
        self.pending_.append((x.copy(), np.empty(0) if c is None else c.copy(), time.time()))
        return x

    def _before_fit(self) -> None:
        """Hook run before each acquisition fit (ParEGO draws its weights here)."""

    @single_threaded_blas
    def _argmin_mean(self, c_unit: np.ndarray | None = None) -> np.ndarray:
        """argmin over the box of the posterior mean (unit cube, shape (d,))."""
        if not np.any(~self.failed_):
            raise RuntimeError("no successful evaluation yet: tell() a finite value first")
        d = self.dim
        gp = self._fitted_gp(commit=False)
        U_obs = to_unit(self.X_, self.bounds)
        fix = None if c_unit is None else c_unit[None, :]

        def full(U: np.ndarray) -> np.ndarray:
            return U if fix is None else np.hstack([U, np.repeat(fix, len(U), axis=0)])

        def fun(U: np.ndarray, grad: bool = False):
            if not grad:
                return -gp.posterior(full(U))[0]
            mu, _, dmu, _ = gp.posterior(full(U), grad=True)
            return -mu, -dmu[:, :d]

        rng = np.random.default_rng(20170101)  # private: recommend() never touches rng_
        u, _ = maximize(fun, d, rng, n_candidates=self.n_candidates, n_polish=self.n_polish, extra=U_obs,
                        periodic=self.periodic)
        return u

    # ------------------------------------------------------------ persistence
    def _ask_tell_loop(self, f: Callable, n_iter: int, progress: bool, callback: Callable | None = None) -> None:
        """``n_iter`` rounds of ask, evaluate ``f``, tell, then ``callback(self)`` (the body of ``minimize``).

        Stops early after an evaluation for which the callback returns True.
        """
        n_iter = self._check_n_iter(n_iter)
        if callback is not None and not callable(callback):
            raise ValueError(f"callback must be None or a callable taking the optimiser; got {callback!r}")
        it = range(n_iter)
        if progress:
            from tqdm.auto import tqdm

            it = tqdm(it, desc=type(self).__name__, leave=False)
        for _ in it:
            x = self.ask()
            self.tell(x, f(x))
            if callback is not None and callback(self) is True:
                break

    def _check_n_iter(self, n_iter: Any) -> int:
        """``n_iter`` of ``minimize``: at least 1, and enough to finish the initial design it counts.

        Raises:
            ValueError: Naming ``n_iter`` and the smallest value allowed.
        """
        left = max(self.n_initial - max(self.n_observations, self.n_design_asked_), 0)
        try:
            n_iter = check_positive_int(n_iter, "n_iter", max(left, 1))
        except ValueError as exc:
            raise ValueError(f"{exc}: n_iter counts every evaluation, the initial design's included, and "
                             f"{left} of the {self.n_initial}-point design are still to come"
                             if left else str(exc)) from None
        return n_iter

    def _extra_state(self) -> tuple[dict, dict]:
        """Subclass state: (JSON-able dict, dict of arrays)."""
        return {}, {}

    def _set_extra_state(self, meta: dict, arrays: dict) -> None:
        pass

    def save(self, path) -> None:
        """Save the full state to ``path`` (an ``.npz`` file, no pickles).

        Args:
            path: Destination file name (numpy appends ``.npz`` if missing)
                or a writable binary file object.
        """
        params = self.get_params()
        for name in ("bounds", "context_bounds"):
            params.pop(name, None)
        if isinstance(params.get("seed"), np.random.Generator):
            params["seed"] = None  # the RNG state below is what matters
        extra_meta, extra_arrays = self._extra_state()
        gp = self.gp_
        meta = {
            "format": _FORMAT,
            "version": _VERSION,
            "class": type(self).__name__,
            "params": params,
            "rng": generator_state(self.rng_),
            "n_design_asked": self.n_design_asked_,
            "n_asks": self.n_asks_,
            "gp": {  # warm start of the next fit; floats round-trip exactly through JSON
                "theta": None if gp.theta_ is None else [float(v) for v in gp.theta_],
                "n_fits": gp.n_fits_,
                "jitter": gp.jitter_,
                "kernel": gp.kernel_,
                "noise_prior": list(gp.noise_prior),
                "noise_bounds": [float(v) for v in gp.noise_bounds],
                "signal_loc": gp.signal_loc,
                "fit_key": self._fit_key if (
                    gp.fitted and self.n_observations and self._fit_key == self._data_key()) else None,
            },
            "extra": extra_meta,
        }
        arrays = {
            "meta": np.array(json.dumps(meta)),
            "bounds": self.bounds,
            "context_bounds": self._context_bounds if self._context_bounds is not None else np.empty((0, 2)),
            "design": self.design_,
            "X": self.X_,
            "C": self.C_,
            "Y": self.Y_,
            "t_ask": self.t_ask_,
            "t_tell": self.t_tell_,
            "failed": self.failed_,
            "pending_X": np.array([p[0] for p in self.pending_], dtype=float).reshape(len(self.pending_), self.dim),
            "pending_C": np.array([p[1] for p in self.pending_], dtype=float).reshape(
                len(self.pending_), self._context_dim),
            "pending_t": np.array([p[2] for p in self.pending_], dtype=float),
        }
        arrays.update({f"extra_{k}": v for k, v in extra_arrays.items()})
        np.savez(path, **arrays)

    @classmethod
    def load(cls, path):
        """Load an optimiser saved by :meth:`save`; it continues exactly.

        Args:
            path: File name or readable binary file object.

        Raises:
            ValueError: If the file is not a hexlib.bo save of this class.
        """
        name = repr(os.fspath(path)) if isinstance(path, (str, os.PathLike)) else "the file"
        not_a_save = f"{name} is not a hexlib.bo save file (an .npz archive written by save())"
        try:
            f = np.load(path, allow_pickle=False)
        except (ValueError, OSError, EOFError, zipfile.BadZipFile) as exc:
            raise ValueError(not_a_save) from exc
        if not isinstance(f, np.lib.npyio.NpzFile):
            raise ValueError(not_a_save)
        try:
            with f:
                arrays = {k: f[k] for k in f.files}
        except (ValueError, OSError, EOFError, zipfile.BadZipFile) as exc:
            raise ValueError(not_a_save) from exc
        try:
            meta = json.loads(str(arrays.pop("meta")))
        except (KeyError, json.JSONDecodeError) as exc:
            raise ValueError(not_a_save) from exc
        if meta.get("format") != _FORMAT or meta.get("version") != _VERSION:
            raise ValueError(f"{name}: unsupported format {meta.get('format')!r} v{meta.get('version')!r}")
        if meta["class"] != cls.__name__:
            raise ValueError(f"{name} holds a {meta['class']}, not a {cls.__name__}")
        params = {**cls._legacy_params, **meta["params"]}
        params["bounds"] = arrays["bounds"]
        if "context_bounds" in cls._param_names():
            params["context_bounds"] = arrays["context_bounds"]
        obj = cls(**params)
        obj.rng_ = generator_from_state(meta["rng"])
        obj.design_ = arrays["design"]
        obj.n_design_asked_ = int(meta["n_design_asked"])
        obj.n_asks_ = int(meta["n_asks"])
        obj.X_, obj.C_, obj.Y_ = arrays["X"], arrays["C"], arrays["Y"]
        obj.t_ask_, obj.t_tell_, obj.failed_ = arrays["t_ask"], arrays["t_tell"], arrays["failed"].astype(bool)
        obj.pending_ = [
            (px, pc, float(pt))
            for px, pc, pt in zip(arrays["pending_X"], arrays["pending_C"], arrays["pending_t"])
        ]
        obj._set_extra_state(
            meta.get("extra", {}),
            {k[len("extra_"):]: v for k, v in arrays.items() if k.startswith("extra_")},
        )
        gmeta = meta["gp"]
        theta = None if gmeta["theta"] is None else np.array(gmeta["theta"], dtype=float)
        obj.gp_.n_fits_ = int(gmeta["n_fits"])
        obj.gp_.jitter_ = float(gmeta["jitter"])
        obj.gp_.kernel_ = str(gmeta.get("kernel", "matern52"))
        # the noise model it was fitted under (validated); a save from before issue 20 had one prior for every objective
        obj.gp_.noise_model = NoiseModel(gmeta.get("noise_prior", NOISY.prior), gmeta.get("noise_bounds", NOISY.bounds))
        obj.gp_.signal_loc = float(gmeta.get("signal_loc", 0.0))  # a save from before issue 28: the prior's median at 1
        obj.gp_.theta_ = theta
        if gmeta["fit_key"] is not None:
            # The saved GP was fitted on exactly this data: rebuild it without
            # optimisation (and without touching the RNG), as it was.
            obj.gp_.restore(obj._inputs(), obj._targets(), theta, obj.gp_.jitter_)
            obj._fit_key = gmeta["fit_key"]
        return obj


class BayesOpt(BaseOptimizer):
    """Bayesian optimisation of a black-box function over a box (minimisation).

    Args:
        bounds, acquisition, n_initial, kappa, n_candidates, n_polish,
            gp_restarts, seed, periodic: The shared arguments of
            :class:`BaseOptimizer` (all of BayesOpt's).

    The first ``n_initial`` asks (while fewer evaluations are known) return
    the Sobol design; later asks maximise the acquisition of the GP fitted to
    everything told so far. ``ask(n=q)`` returns q distinct points for q
    parallel workers (the Kriging believer: each point is proposed as if the
    ones before it had been observed at the model's prediction), and
    ``tell_many`` takes them back; points asked and not told are believed
    the same way by every later ask. No proposal lies within
    :data:`MIN_DISTANCE` (unit cube) or :data:`NEAR_RADIUS` fitted length
    scales of a point evaluated or pending: on a deterministic objective
    such a point would cost a trial and tell the model nothing new.

    Example:
        >>> opt = BayesOpt([[-5, 10], [0, 15]], seed=0)
        >>> x = opt.ask(); opt.tell(x, float(x @ x))
        >>> X = opt.ask(n=2); opt.tell_many(X, [float(x @ x) for x in X])

    Attributes:
        rng_: The Generator behind every random choice.
        gp_: The :class:`~hexlib.bo.gp.GPSurrogate`.
        design_: Initial design on the unit cube (n_initial x d).
        X_, Y_: Observed points (n x d) and values (n,).
    """

    def ask(self, n: int | None = None) -> np.ndarray:
        """Next point to evaluate, or a batch of ``n`` distinct points for parallel workers.

        Points asked and not yet told are pending: later asks treat them as
        observed at the model's prediction (the Kriging believer), so each
        worker gets a different point. Tell the results in any order.

        Args:
            n: None for one point, or the batch size q >= 1.

        Returns:
            Shape (d,), or (n x d) for a batch.
        """
        return self._ask_points(n)

    def tell(self, x, y) -> None:
        """Record that ``f(x) = y``.

        Args:
            x: Point of shape (d,) inside ``bounds``.
            y: Real value; NaN or inf records a failed evaluation (kept in
                the trace, imputed with the worst finite value for the GP).

        Raises:
            ValueError: If x has the wrong length or lies outside ``bounds``,
                or y is not a real number.
        """
        x = check_point(x, self.bounds, "x", "bounds")
        self._record(x, np.empty(0), self._check_y(y))

    def tell_many(self, X, y) -> None:
        """Record several evaluations (for example a batch from ``ask(n=q)``).

        Args:
            X: Points of shape (n x d) inside ``bounds``.
            y: Values of shape (n,) (or (n, 1)); NaN/inf mark failures.

        Raises:
            ValueError: As :meth:`tell`, for any row; nothing is recorded then.
        """
        X = check_points(X, self.bounds, "X", "bounds")
        y = self._check_values(y, X.shape[0])
        for xi, yi in zip(X, y):
            self._record(xi, np.empty(0), float(yi))

    def minimize(self, f: Callable[[np.ndarray], float], n_iter: int, progress: bool = False,
                 callback: Callable[["BayesOpt"], Any] | None = None) -> MinimizeResult:
        """Run ``n_iter`` ask/evaluate/tell rounds, the initial design's included.

        Args:
            f: Objective taking x of shape (d,) and returning a real number.
            n_iter: Number of evaluations of ``f`` in this call, the
                ``n_initial`` design points still to come included: on a new
                optimiser ``n_iter=40`` is 10 design points and 30
                model-based ones. At least 1, and at least the design points
                still to come.
            progress: Show a tqdm progress bar.
            callback: Called as ``callback(self)`` after every evaluation is
                told (read ``trace``, ``best``, ``hyperparameters``, or
                ``save`` a checkpoint); returning True stops the run there.

        Returns:
            A :class:`MinimizeResult` with both the best observation and the
            recommendation (report the latter under noise), whatever the
            acquisition.

        Raises:
            ValueError: If ``n_iter`` is below 1 or would stop inside the design.
        """
        self._ask_tell_loop(f, n_iter, progress, callback)
        x_best, y_best = self._best_observed()
        x_rec = self.recommend()
        return MinimizeResult(x_best, y_best, x_rec, float(self.predict(x_rec[None])[0][0]))

    def recommend(self) -> np.ndarray:
        """argmin over the box of the GP posterior mean, shape (d,).

        Read-only: it does not change the sequence of later asks.

        Raises:
            RuntimeError: If no evaluation has succeeded yet.
        """
        return from_unit(self._argmin_mean(), self.bounds)

    def predict(self, X) -> tuple[np.ndarray, np.ndarray]:
        """Posterior mean and standard deviation at X (m x d), each (m,)."""
        X = check_points(X, self.bounds, "X", "bounds")
        gp = self._fitted_gp(commit=False)
        return gp.predict(to_unit(X, self.bounds))
