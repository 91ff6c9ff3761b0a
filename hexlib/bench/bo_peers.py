"""The contenders of the BO benchmark: one run of each method on one problem and seed.

Every runner takes a problem (see :mod:`hexlib.bench.bo_suite`), its budget
``n`` (evaluations, the initial design of ``N_INITIAL`` included) and a seed,
and returns the run's score (lower is better):

* single objective, noise-free: the best value evaluated;
* single objective, noisy: the *true* (noise-free) value at the method's
  recommendation: hexlib ``recommend()``, BoTorch's argmax of the posterior
  mean, skopt's ``expected_minimum``, random search's best noisy point;
* multi-objective: minus the hypervolume of the evaluated points (reference
  point ``MO_REF``), with the mean distance term of the evaluated front as
  a second number when the problem has one;
* contextual: the mean regret of the recommendation over unseen test
  contexts (hexlib ``recommend(c)``; BoTorch the argmax over theta of the
  posterior mean at c).

Peers: BoTorch ``SingleTaskGP`` (its default priors, inputs on the unit cube,
``Standardize`` outcome transform) fitted by ``fit_gpytorch_mll``, with
``LogExpectedImprovement`` (``qLogNParEGO`` for several objectives; on the
noisy problems also ``qLogNoisyExpectedImprovement``, method ``botorch-nei``)
maximised by ``optimize_acqf(num_restarts=10, raw_samples=512)``; skopt's
``gp_minimize`` with its defaults but a 10-point Sobol initial design.
Every method starts from a scrambled Sobol design of ``N_INITIAL`` points
drawn from the same seed (hexlib's own, torch's for BoTorch, skopt's own).
"""

from __future__ import annotations

import warnings

import numpy as np

from hexlib.bo import BayesOpt, ContextualBO, ParEGO, hypervolume, pareto_front

__all__ = ["MO_REF", "NEAR_REPEAT", "N_INITIAL", "RUNNERS", "near_repeats"]

N_INITIAL = 10
MO_REF = np.array([1.1, 1.1])
#: A model-based proposal within this Euclidean distance (unit cube) of a point evaluated before it
#: is counted as a near-repeat (the measure of issue 20).
NEAR_REPEAT = 1e-3
#: BoTorch's acquisition optimiser settings (as in the issue that set up this benchmark).
BOTORCH_RESTARTS, BOTORCH_RAW = 10, 512


def _scale(U: np.ndarray, bounds: np.ndarray) -> np.ndarray:
    return bounds[:, 0] + np.asarray(U) * (bounds[:, 1] - bounds[:, 0])


def _true(f):
    return getattr(f, "true", f)


def _mo_score(f, Y: np.ndarray, X: np.ndarray) -> tuple[float, float]:
    front = pareto_front(Y)
    dist = float(np.mean(f.distance(X[front]))) if hasattr(f, "distance") else float("nan")
    return -hypervolume(Y, MO_REF), dist


def near_repeats(U: np.ndarray, n_initial: int = N_INITIAL) -> tuple[int, int]:
    """(near-repeats, model-based proposals) of a run whose evaluated points are U (n x d, unit cube).

    A proposal after the initial design is a near-repeat when it lies within
    :data:`NEAR_REPEAT` of a point evaluated before it.
    """
    U = np.asarray(U, dtype=float)
    near = sum(bool(np.min(np.linalg.norm(U[:i] - U[i], axis=1)) < NEAR_REPEAT) for i in range(n_initial, len(U)))
    return int(near), max(len(U) - n_initial, 0)


# ------------------------------------------------------------------ hexlib
# hexlib's runners return [score..., near-repeats, model-based proposals]: the bench reports the share.
def hexlib_single(f, n, seed, noisy=False, **kw):
    opt = BayesOpt(f.bounds, seed=seed, n_initial=N_INITIAL, **kw)
    res = opt.minimize(lambda x: float(f(x)), n)
    score = float(_true(f)(res.x_recommended)) if noisy else float(res.y_best)
    return [score, *near_repeats(opt._inputs())]


def hexlib_mo(f, n, seed, **kw):
    mo = ParEGO(f.bounds, n_objectives=2, seed=seed, n_initial=N_INITIAL, **kw)
    mo.minimize(f, n)
    return [*_mo_score(f, mo.Y_, mo.X_), *near_repeats(mo._inputs())]


def hexlib_contextual(f, n, seed, contexts, test_contexts, optimum, **kw):
    cbo = ContextualBO(f.bounds, f.context_bounds, seed=seed, n_initial=N_INITIAL, **kw)
    for c in contexts[:n]:
        x = cbo.ask(context=c)
        cbo.tell(x, c, float(f(x, c)))
    regret = float(np.mean([f(cbo.recommend(c), c) - optimum(c) for c in test_contexts]))
    return [regret, *near_repeats(cbo._inputs())]


# ------------------------------------------------------------------ random
def random_single(f, n, seed, noisy=False):
    rng = np.random.default_rng(seed)
    X = _scale(rng.random((n, len(f.bounds))), f.bounds)
    y = np.asarray(f(X), dtype=float)
    return float(_true(f)(X[int(np.argmin(y))])) if noisy else float(np.min(y))


def random_mo(f, n, seed):
    X = _scale(np.random.default_rng(seed).random((n, len(f.bounds))), f.bounds)
    return _mo_score(f, np.asarray(f(X)), X)


# ------------------------------------------------------------------ skopt
def skopt_single(f, n, seed, noisy=False):
    from skopt import gp_minimize
    from skopt.utils import expected_minimum

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        res = gp_minimize(
            lambda x: float(f(np.asarray(x, dtype=float))),
            [(float(lo), float(hi)) for lo, hi in f.bounds],
            n_calls=n, n_initial_points=N_INITIAL, initial_point_generator="sobol", random_state=seed,
        )
        if noisy:
            x, _ = expected_minimum(res, random_state=seed)
            return float(_true(f)(np.asarray(x, dtype=float)))
    return float(res.fun)


# ------------------------------------------------------------------ BoTorch
class BoTorchLoop:
    """A minimal BoTorch loop on the unit cube (BoTorch maximises: it sees -f).

    Args:
        d: Number of optimised inputs (plus contexts, for a contextual loop).
        seed: Torch seed (its Sobol design, restarts and MC samples).
        m: Number of objectives.
    """

    def __init__(self, d: int, seed: int, m: int = 1):
        import torch

        self.torch = torch
        self.d, self.m = d, m
        self.dtype = torch.float64
        torch.manual_seed(seed)
        self.X = torch.empty((0, d), dtype=self.dtype)
        self.Y = torch.empty((0, m), dtype=self.dtype)

    def design(self, n: int, seed: int, d: int | None = None) -> np.ndarray:
        """The first n points of torch's scrambled Sobol sequence (n x d)."""
        from torch.quasirandom import SobolEngine

        return SobolEngine(d or self.d, scramble=True, seed=seed).draw(n).double().numpy()

    def add(self, U: np.ndarray, y: np.ndarray) -> None:
        """Append observations: U (k x d) on the unit cube, y (k,) or (k x m) to minimise."""
        torch = self.torch
        self.X = torch.cat([self.X, torch.as_tensor(np.atleast_2d(U), dtype=self.dtype)])
        self.Y = torch.cat([self.Y, -torch.as_tensor(np.asarray(y, dtype=float), dtype=self.dtype).reshape(-1, self.m)])

    def model(self):
        """SingleTaskGP (BoTorch defaults, Standardize) fitted to the data."""
        from botorch.fit import fit_gpytorch_mll
        from botorch.models import SingleTaskGP
        from botorch.models.transforms.outcome import Standardize
        from gpytorch.mlls import ExactMarginalLogLikelihood

        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            model = SingleTaskGP(self.X, self.Y, outcome_transform=Standardize(m=self.m))
            fit_gpytorch_mll(ExactMarginalLogLikelihood(model.likelihood, model))
        return model

    def _box(self):
        torch = self.torch
        return torch.stack([torch.zeros(self.d, dtype=self.dtype), torch.ones(self.d, dtype=self.dtype)])

    def maximize(self, acq, fixed: dict | None = None) -> np.ndarray:
        """argmax of an acquisition over the unit cube (with ``fixed`` features), shape (d,)."""
        from botorch.optim import optimize_acqf

        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            cand, _ = optimize_acqf(acq, bounds=self._box(), q=1, num_restarts=BOTORCH_RESTARTS,
                                    raw_samples=BOTORCH_RAW, fixed_features=fixed)
        return cand.detach().numpy().reshape(-1)

    def propose(self, fixed: dict | None = None, noisy: bool = False) -> np.ndarray:
        """Next point (unit cube, shape (d,)): LogEI (``noisy``: qLogNEI), or qLogNParEGO for several objectives."""
        model = self.model()
        if noisy:
            from botorch.acquisition.logei import qLogNoisyExpectedImprovement

            return self.maximize(qLogNoisyExpectedImprovement(model, X_baseline=self.X, prune_baseline=True), fixed)
        if self.m == 1:
            from botorch.acquisition import LogExpectedImprovement

            if fixed is None:
                best = self.Y.max()
            else:  # contextual: the best posterior mean at the fixed context over the observed thetas
                Xc = self.X.clone()
                for j, v in fixed.items():
                    Xc[:, j] = v
                with self.torch.no_grad():
                    best = model.posterior(Xc).mean.max()
            acq = LogExpectedImprovement(model, best_f=best)
        else:
            from botorch.acquisition.multi_objective.parego import qLogNParEGO

            acq = qLogNParEGO(model, X_baseline=self.X, prune_baseline=True)
        return self.maximize(acq, fixed)

    def argmax_mean(self, fixed: dict | None = None) -> np.ndarray:
        """argmax over the unit cube of the posterior mean (BoTorch's recommendation), shape (d,)."""
        from botorch.acquisition import PosteriorMean

        return self.maximize(PosteriorMean(self.model()), fixed)


def botorch_single(f, n, seed, noisy=False, nei=False):
    """BoTorch with LogEI below the best observation, or (``nei``) qLogNEI, the standard choice under noise."""
    loop = BoTorchLoop(len(f.bounds), seed)
    U = loop.design(min(N_INITIAL, n), seed)
    loop.add(U, f(_scale(U, f.bounds)))
    for _ in range(n - len(U)):
        u = loop.propose(noisy=nei)
        loop.add(u[None, :], [f(_scale(u, f.bounds))])
    if noisy:
        return float(_true(f)(_scale(loop.argmax_mean(), f.bounds)))
    return float(-loop.Y.max())


def botorch_mo(f, n, seed):
    loop = BoTorchLoop(len(f.bounds), seed, m=2)
    U = loop.design(min(N_INITIAL, n), seed)
    loop.add(U, f(_scale(U, f.bounds)))
    for _ in range(n - len(U)):
        u = loop.propose()
        loop.add(u[None, :], f(_scale(u, f.bounds))[None, :])
    X = _scale(loop.X.numpy(), f.bounds)
    return _mo_score(f, -loop.Y.numpy(), X)


def botorch_contextual(f, n, seed, contexts, test_contexts, optimum):
    d, dc = len(f.bounds), len(f.context_bounds)
    loop = BoTorchLoop(d + dc, seed)
    cb = f.context_bounds

    def unit_c(c):
        return (np.asarray(c, dtype=float) - cb[:, 0]) / (cb[:, 1] - cb[:, 0])

    def fixed(c):
        return {d + j: float(v) for j, v in enumerate(unit_c(c))}

    U = loop.design(min(N_INITIAL, n), seed, d)
    for u, c in zip(U, contexts):
        loop.add(np.concatenate([u, unit_c(c)])[None, :], [f(_scale(u, f.bounds), c)])
    for c in contexts[len(U):n]:
        u = loop.propose(fixed(c))[:d]
        loop.add(np.concatenate([u, unit_c(c)])[None, :], [f(_scale(u, f.bounds), c)])
    return float(np.mean([f(_scale(loop.argmax_mean(fixed(c))[:d], f.bounds), c) - optimum(c)
                          for c in test_contexts]))


def botorch_nei_single(f, n, seed, noisy=True):
    """BoTorch with qLogNEI (``prune_baseline=True``), recommending the argmax of its posterior mean."""
    return botorch_single(f, n, seed, noisy=noisy, nei=True)


#: kind -> method -> runner
RUNNERS = {
    "single": {"hexlib": hexlib_single, "botorch": botorch_single, "botorch-nei": botorch_nei_single,
               "skopt": skopt_single, "random": random_single},
    "mo": {"hexlib": hexlib_mo, "botorch": botorch_mo, "random": random_mo},
    "contextual": {"hexlib": hexlib_contextual, "botorch": botorch_contextual},
}
