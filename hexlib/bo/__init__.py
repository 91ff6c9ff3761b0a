"""Bayesian optimisation for small, expensive objectives (all minimise).

The optimisers of every experiment in Yang et al. (2017), "Learning
Locomotion Primitives from Contextual Bayesian Optimization", usable on their
own for any small, expensive black box::

    from hexlib.bo import BayesOpt
    opt = BayesOpt(bounds, seed=0)        # bounds: (d, 2) array
    x = opt.ask(); opt.tell(x, f(x))      # or opt.minimize(f, n_iter)
    X = opt.ask(n=4); opt.tell_many(X, [f(x) for x in X])  # a batch for 4 parallel workers
    opt.best, opt.recommend(), opt.trace  # best seen, argmin of the GP mean, every evaluation

Under strong observation noise pass ``acquisition="nei"`` (noisy EI) and
use ``recommend()`` rather than ``best`` (which then warns,
:class:`NoisyBestWarning`).

Modules: :mod:`~hexlib.bo.gp` (GP surrogate), :mod:`~hexlib.bo.acquisition`
(log EI, noisy EI, UCB), :mod:`~hexlib.bo.optimize` (Sobol sweep + L-BFGS-B),
:mod:`~hexlib.bo.optimizer` (:class:`BayesOpt`, :class:`Trace`),
:mod:`~hexlib.bo.parego` (:class:`ParEGO`), :mod:`~hexlib.bo.contextual`
(:class:`ContextualBO`), :mod:`~hexlib.bo.pareto` (:func:`pareto_front`,
:func:`hypervolume`) and :mod:`~hexlib.bo.testfunctions`.
"""

from .contextual import ContextualBO
from .gp import GPSurrogate, NumericalWarning
from .optimizer import BayesOpt, FailedEvaluationWarning, MinimizeResult, NoisyBestWarning, Trace
from .parego import ParEGO
from .pareto import hypervolume, pareto_front

__all__ = [
    "BayesOpt",
    "ContextualBO",
    "FailedEvaluationWarning",
    "GPSurrogate",
    "MinimizeResult",
    "NoisyBestWarning",
    "NumericalWarning",
    "ParEGO",
    "Trace",
    "hypervolume",
    "pareto_front",
]
