"""The run context: what one experiment run is given, resolved once at the boundary and passed down whole.

A :class:`RunContext` holds the experiment (its :mod:`~hexlib.experiments.registry` declaration), the
:class:`~hexlib.budget.Budget`, the :class:`~hexlib.profiles.Profile`, the seed, where results go, and how
its tasks run (workers, a Dask cluster). Every experiment's ``run(ctx)`` takes one, and everything below it
takes the objects it holds — never a budget's or profile's name, never an environment variable.

The boundary is :func:`resolve` (``Experiment.context``): a notebook calls it with its papermill parameters,
the command line and ``reproduce`` with theirs. It alone reads the environment variables of a run:

* ``$HEXLIB_BUDGET`` — the budget when the notebook's ``budget`` parameter is None (default ``paper``);
* ``$HEXLIB_PROFILE`` — the profile when ``profile`` is None (default ``authors``);
* ``$HEXLIB_HOME`` — the folder holding ``data/`` and ``build/`` (:func:`hexlib.experiments.paths.home`);
* ``$HEXLIB_DASK_SCHEDULER`` — a Dask scheduler for the tasks, when no ``cluster`` is given.

    >>> from hexlib.experiments import bo_walk
    >>> ctx = bo_walk.EXPERIMENT.context(budget="smoke", profile="robot")
    >>> ctx.budget.name, ctx.profile.name, ctx.trial_s
    ('smoke', 'robot', 1.0)
"""
from __future__ import annotations

import dataclasses
import os
import time
from dataclasses import dataclass
from pathlib import Path

from hexlib.budget import BUDGETS, Budget, resolve_budget
from hexlib.experiments import paths
from hexlib.experiments.registry import REGISTRY, Experiment
from hexlib.profiles import DEFAULT_PROFILE, Profile, resolve_profile

BUDGET_ENV = "HEXLIB_BUDGET"
PROFILE_ENV = "HEXLIB_PROFILE"
DASK_ENV = "HEXLIB_DASK_SCHEDULER"


@dataclass(frozen=True)
class Provenance:
    """What produced an experiment's result (every Result class carries one).

    Attributes:
        experiment: the experiment's name.
        budget: the budget's name.
        profile: the simulator profile's name.
        seed: the experiment's seed.
        trial_s: the length of its trials (s), None for an experiment that walks none of its own.
        wall_time_s: the time its run took (s; a few milliseconds when it loaded finished tasks).
        body_length_m: the length of the profile's robot at the real scale (m): speeds in body lengths per second.
    """

    experiment: str
    budget: str
    profile: str
    seed: int
    trial_s: float | None
    wall_time_s: float
    body_length_m: float = 0.013

    def summary(self) -> dict:
        """The fields a summary.json heads with (not the wall time: a rerun on cached results writes the same file)."""
        return {"experiment": self.experiment, "budget": self.budget, "seed": self.seed, "trial_s": self.trial_s}


@dataclass(frozen=True)
class RunContext:
    """Everything one run of one experiment is given.

    Attributes:
        experiment: its declaration.
        budget: the budget.
        profile: the simulator profile.
        seed: the experiment's seed (task seeds derive from it).
        root: where this run's ``results/`` and ``figures/`` go.
        home: the folder holding ``data/`` and ``build/`` (paths in task configs are relative to it).
        n_jobs: parallel workers for its tasks (None: all cores).
        cluster: a Dask scheduler address for its tasks, or None.
    """

    experiment: Experiment
    budget: Budget
    profile: Profile
    seed: int
    root: Path
    home: Path
    n_jobs: int | None = None
    cluster: str | None = None

    @property
    def name(self) -> str:
        """The experiment's name."""
        return self.experiment.name

    @property
    def trial_s(self) -> float | None:
        """The length of this experiment's trials (s): its profile's, capped by the budget (None: it walks none)."""
        field = self.experiment.trial
        return None if field is None else getattr(self.profile.trials.capped(self.budget.max_trial_s), field)

    @property
    def results_dir(self) -> Path:
        """``<root>/results/<profile>/<experiment>/``."""
        return self.root / "results" / self.profile.name / self.name

    @property
    def reused_results_dir(self) -> Path | None:
        """The results folder of the budget this one extends (``decisive`` → ``paper``), when the root is the
        budget's own; else None."""
        if not self.budget.reuses or self.root != paths.output_root(self.budget, self.home):
            return None
        return paths.output_root(BUDGETS[self.budget.reuses], self.home) / "results" / self.profile.name / self.name

    def of(self, experiment: "Experiment | str") -> "RunContext":
        """The same run for another experiment (the results an experiment reads)."""
        return dataclasses.replace(self, experiment=experiment if isinstance(experiment, Experiment) else
                                   REGISTRY[experiment])

    def with_profile(self, profile: Profile) -> "RunContext":
        """The same run under another profile (notebook 08's variants)."""
        return dataclasses.replace(self, profile=profile)

    def with_budget(self, budget: Budget) -> "RunContext":
        """The same run at another budget, its results under that budget's own root unless a root was given."""
        default = self.root == paths.output_root(self.budget, self.home)
        return dataclasses.replace(self, budget=budget, root=paths.output_root(budget, self.home) if default else self.root)

    def provenance(self, start: float) -> Provenance:
        """This run's :class:`Provenance`, its wall time counted from ``start`` (``time.perf_counter()``)."""
        from hexlib.robot.bodies import body

        return Provenance(self.name, self.budget.name, self.profile.name, self.seed, self.trial_s,
                          time.perf_counter() - start, body(self.profile.body).length_m)

    def run_tasks(self, tasks: dict[str, dict], fn, units=1, desc: str | None = None):
        """Run (or load) the experiment's tasks: :func:`hexlib.experiments.tasks.run_tasks`."""
        from hexlib.experiments.tasks import run_tasks

        return run_tasks(self, tasks, fn, units=units, desc=desc)

    def write_summary(self, doc: dict, tasks: list) -> Path:
        """Write the experiment's summary.json: :func:`hexlib.experiments.common.write_summary`."""
        from hexlib.experiments.common import write_summary

        return write_summary(self, doc, tasks)

    def save_figure(self, fig, what: str) -> Path:
        """Save a figure of the experiment: :func:`hexlib.experiments.common.save_figure`."""
        from hexlib.experiments.common import save_figure

        return save_figure(self, fig, what)

    def note(self, wall_time_s: float) -> str:
        """What a notebook prints after the run: :func:`hexlib.experiments.common.run_note`."""
        from hexlib.experiments.common import run_note

        return run_note(self, wall_time_s)


def resolve(experiment: "Experiment | str", budget: "Budget | str | None" = None, profile: "Profile | str | None" = None,
            seed: int = 0, root: "str | Path | None" = None, n_jobs: int | None = None,
            cluster: str | None = None) -> RunContext:
    """The boundary: a run's context from a notebook's (or the command line's) parameters.

    Args:
        experiment: the experiment or its name.
        budget: a budget or its name; None: ``$HEXLIB_BUDGET``, else "paper".
        profile: a profile or its name; None: ``$HEXLIB_PROFILE``, else "authors".
        seed: the experiment's seed.
        root: where results and figures go; None: the budget's own (``data/`` for the paper budget).
        n_jobs: parallel workers (None: all cores).
        cluster: a Dask scheduler address; None: ``$HEXLIB_DASK_SCHEDULER``, else local workers.

    Raises:
        ValueError: an unknown experiment, budget or profile (naming where the name came from), or a seed
            that is not a non-negative integer.
    """
    exp = experiment if isinstance(experiment, Experiment) else REGISTRY[experiment]
    b = budget if isinstance(budget, Budget) else _named(resolve_budget, budget, BUDGET_ENV, "paper", "budget")
    prof = profile if isinstance(profile, Profile) else _named(resolve_profile, profile, PROFILE_ENV, DEFAULT_PROFILE,
                                                               "profile")
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise ValueError(f"seed must be a non-negative integer; got {seed!r}")
    home = paths.home()
    out = Path(root) if root is not None else paths.output_root(b, home)
    return RunContext(exp, b, prof, int(seed), out, home, n_jobs, cluster or os.environ.get(DASK_ENV) or None)


def _named(lookup, name, env: str, default: str, field: str):
    """``lookup(name)``, the name from ``$env`` (else ``default``) when None; errors name the source."""
    if name is not None:
        return lookup(name)
    try:
        return lookup(os.environ.get(env) or default)
    except ValueError as err:
        raise ValueError(str(err).replace(f"{field} must", f"{env} must", 1)) from None
