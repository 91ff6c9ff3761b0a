"""The experiment registry: one declaration per notebook of the curriculum, and the one place that names them.

Each :class:`Experiment` says what a notebook is — its name (the notebook's stem and its results folder),
the module that runs it, the module its tasks live in (whose code its results are keyed on), the trial
length it walks, the paper's claims it decides with the figure that shows each, and the experiments whose
results it reads. ``reproduce`` plans the notebooks from it, ``report`` and ``site`` list and link the
claims from it, notebook 08 takes the experiments it reruns from it, and each experiment module finds
its own declaration here (``EXPERIMENT = REGISTRY.of_module(__name__)``). Adding a notebook 09 is a
declaration here, its module and its notebook.

The registry names results; it computes none, so it is not part of any experiment's code fingerprint
(:data:`hexlib.storage.NOT_IN_FINGERPRINT`): declaring a new experiment recomputes nothing.

    >>> from hexlib.experiments.registry import REGISTRY
    >>> REGISTRY["01_bo_walk"].claims
    (1, 2)
    >>> REGISTRY.of_claim(7).name
    '06_primitive_model'
"""
from __future__ import annotations

import dataclasses
import importlib
from dataclasses import dataclass, field
from types import ModuleType
from typing import Iterator, Mapping

PACKAGE = "hexlib.experiments"


@dataclass(frozen=True)
class Experiment:
    """One notebook of the curriculum.

    Attributes:
        name: the notebook's stem, e.g. "01_bo_walk": its number, its results folder and its figures' prefix.
        module: the module (in :data:`PACKAGE`) with its ``run``, ``claims`` and plots.
        tasks: the module its tasks live in (default ``module``): the code its results are keyed on.
        trial: the :class:`~hexlib.profiles.TrialLengths` field its trials walk (None: it walks none of its own).
        paper: claim number → the paper's claim in our words, for the claims this notebook decides.
        evidence: claim number → the figure (``<name>_<figure>.png``) that shows that claim's evidence.
        reads: the experiments whose results it reads (they run first).
        cross_profile: it compares the simulator profiles itself, so it runs once, not once per profile.
    """

    name: str
    module: str
    tasks: str | None = None
    trial: str | None = None
    paper: Mapping[int, str] = field(default_factory=dict)
    evidence: Mapping[int, str] = field(default_factory=dict)
    reads: tuple[str, ...] = ()
    cross_profile: bool = False

    def __post_init__(self):
        if not (len(self.name) > 3 and self.name[:2].isdigit() and self.name[2] == "_"):
            raise ValueError(f"name must be two digits, '_' and a word, as the notebook's stem; got {self.name!r}")
        unknown = set(self.evidence) - set(self.paper)
        if unknown:
            raise ValueError(f"evidence names claims {sorted(unknown)} that {self.name} does not decide")

    @property
    def number(self) -> str:
        """The notebook's number, e.g. "01"."""
        return self.name[:2]

    @property
    def notebook(self) -> str:
        """The notebook's file name."""
        return f"{self.name}.ipynb"

    @property
    def claims(self) -> tuple[int, ...]:
        """The numbers of the paper's claims this notebook decides."""
        return tuple(self.paper)

    @property
    def module_name(self) -> str:
        """The dotted name of :attr:`module`."""
        return f"{PACKAGE}.{self.module}"

    @property
    def task_module(self) -> str:
        """The dotted name of the module its tasks live in (its results' code fingerprint)."""
        return f"{PACKAGE}.{self.tasks or self.module}"

    def load(self) -> ModuleType:
        """The experiment's module, imported."""
        return importlib.import_module(self.module_name)

    def figure(self, claim: int) -> str | None:
        """The stem of the figure that shows ``claim``'s evidence, or None."""
        return f"{self.name}_{self.evidence[claim]}" if claim in self.evidence else None

    def context(self, budget=None, profile=None, seed: int = 0, root=None, n_jobs: int | None = None,
                cluster: str | None = None):
        """This experiment's :class:`~hexlib.experiments.context.RunContext`, resolved from a notebook's
        parameters (see :func:`hexlib.experiments.context.resolve`)."""
        from hexlib.experiments.context import resolve

        return resolve(self, budget, profile, seed, root, n_jobs, cluster)


class Registry:
    """The experiments in curriculum order, looked up by name, module or claim."""

    def __init__(self, experiments: tuple[Experiment, ...] = ()):
        self._all: dict[str, Experiment] = {}
        for e in experiments:
            self.add(e)

    def add(self, experiment: Experiment) -> Experiment:
        """Declare ``experiment``; its name, number and claims must be new."""
        taken = {e.number for e in self._all.values()}
        if experiment.name in self._all or experiment.number in taken:
            raise ValueError(f"experiment {experiment.name!r}: its name or number is declared already")
        clash = set(experiment.claims) & {c for e in self._all.values() for c in e.claims}
        if clash:
            raise ValueError(f"experiment {experiment.name!r}: claims {sorted(clash)} are decided by another experiment")
        missing = [r for r in experiment.reads if r not in self._all]
        if missing:
            raise ValueError(f"experiment {experiment.name!r} reads {missing}, which are not declared before it")
        self._all[experiment.name] = experiment
        return experiment

    def with_(self, *experiments: Experiment) -> "Registry":
        """A copy of this registry with ``experiments`` declared too (for tests and tools)."""
        return Registry(tuple(self) + experiments)

    def __iter__(self) -> Iterator[Experiment]:
        return iter(self._all.values())

    def __len__(self) -> int:
        return len(self._all)

    def __contains__(self, name: str) -> bool:
        return name in self._all

    def __getitem__(self, name: str) -> Experiment:
        if name not in self._all:
            raise ValueError(f"experiment must be one of {', '.join(self._all)}; got {name!r}")
        return self._all[name]

    def of_module(self, module: str) -> Experiment:
        """The experiment whose module is ``module`` (a dotted name, e.g. ``__name__``)."""
        for e in self:
            if e.module_name == module:
                return e
        raise ValueError(f"module {module!r} is no experiment's module ({', '.join(e.module_name for e in self)})")

    def of_claim(self, number: int) -> Experiment:
        """The experiment that decides claim ``number``."""
        for e in self:
            if number in e.paper:
                return e
        raise ValueError(f"claim must be one of {', '.join(map(str, self.claims()))}; got {number!r}")

    def claims(self) -> dict[int, str]:
        """Every claim of the paper the curriculum decides, number → its text, in number order."""
        return dict(sorted((n, text) for e in self for n, text in e.paper.items()))

    def per_profile(self) -> list[Experiment]:
        """The experiments that run once per simulator profile."""
        return [e for e in self if not e.cross_profile]

    def cross_profile(self) -> list[Experiment]:
        """The experiments that compare the profiles themselves (notebook 08)."""
        return [e for e in self if e.cross_profile]

    def replace(self, name: str, **changes) -> "Registry":
        """A copy with one declaration changed (for tests)."""
        return Registry(tuple(dataclasses.replace(e, **changes) if e.name == name else e for e in self))


REGISTRY = Registry((
    Experiment("00_robot_and_cpg", "robot_and_cpg", trial="walk_s"),
    Experiment("01_bo_walk", "bo_walk", trial="walk_s", paper={
        1: "BO learns to walk from scratch within 50 iterations, for all four gaits.",
        2: "After optimisation, wave and ripple are the fastest gaits (about 1 cm/s)."},
        evidence={1: "learning_curves", 2: "learning_curves"}),
    Experiment("02_parego_fronts", "parego_fronts", tasks="mo_search", trial="fronts_s", paper={
        3: "In the speed–energy fronts, tripod dominates below about 0.6 cm/s and ripple above it."},
        evidence={3: "fronts"}),
    Experiment("03_free_gait", "free_gait", tasks="mo_search", trial="free_s", paper={
        4: "The fastest gait found without predefined gait phases beats ripple, the fastest nature-inspired gait, "
           "by almost 50%, even while curved paths are penalised."},
        evidence={4: "front"}, reads=("01_bo_walk", "02_parego_fronts")),
    Experiment("04_incline_cbo", "incline_cbo", trial="incline_s", paper={
        5: "cBO interpolates smoothly between the training inclines and generalises over a wider interval; on a new "
           "incline it reaches high speed in fewer experiments than BO from scratch."},
        evidence={5: "generalisation"}),
    Experiment("05_curving_cbo", "curving_cbo", trial="curve_s", paper={
        6: "With contextual BO the walker learns to reach all five target points within 250 iterations."},
        evidence={6: "distance"}),
    Experiment("06_primitive_model", "primitive_model", trial="curve_s", paper={
        7: "Primitives learned from the cBO data hit targets more accurately than cBO itself, with the same data."},
        evidence={7: "accuracy_maps"}, reads=("05_curving_cbo",)),
    Experiment("07_maze", "maze", trial="curve_s", paper={
        8: "A sequence of learned primitives, planned with the model, navigates the maze in simulation."},
        evidence={8: "paper_maze"}, reads=("05_curving_cbo",)),
    Experiment("08_what_the_claims_depend_on", "what_the_claims_depend_on", cross_profile=True,
               reads=("00_robot_and_cpg", "01_bo_walk", "02_parego_fronts", "03_free_gait", "04_incline_cbo")),
))
