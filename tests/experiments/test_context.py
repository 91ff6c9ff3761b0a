"""The run context: resolved once at the boundary, from parameters or the environment, and passed down whole."""
import ast
import dataclasses
from pathlib import Path

import pytest

import hexlib
from hexlib.budget import BUDGETS
from hexlib.experiments import bo_walk, curving_cbo
from hexlib.experiments.context import BUDGET_ENV, DASK_ENV, PROFILE_ENV, resolve
from hexlib.experiments.paths import home, output_root
from hexlib.experiments.registry import REGISTRY
from hexlib.profiles import AUTHORS, ROBOT


def test_a_parameter_wins_over_the_environment_and_the_environment_over_the_default(monkeypatch):
    monkeypatch.setenv(BUDGET_ENV, "smoke")
    monkeypatch.setenv(PROFILE_ENV, "robot")
    ctx = resolve("01_bo_walk")
    assert ctx.budget is BUDGETS["smoke"] and ctx.profile is ROBOT
    ctx = resolve("01_bo_walk", "paper", "authors")
    assert ctx.budget is BUDGETS["paper"] and ctx.profile is AUTHORS
    monkeypatch.delenv(BUDGET_ENV)
    monkeypatch.delenv(PROFILE_ENV)
    ctx = resolve("01_bo_walk")
    assert ctx.budget.name == "paper" and ctx.profile is AUTHORS and ctx.cluster is None


def test_bad_names_say_where_they_came_from(monkeypatch):
    with pytest.raises(ValueError, match="budget must be one of paper, smoke, decisive; got 'huge'"):
        resolve("01_bo_walk", "huge")
    monkeypatch.setenv(BUDGET_ENV, "tiny")
    with pytest.raises(ValueError, match=f"{BUDGET_ENV} must be one of paper, smoke, decisive; got 'tiny'"):
        resolve("01_bo_walk")
    monkeypatch.setenv(PROFILE_ENV, "vrep")
    with pytest.raises(ValueError, match=f"{PROFILE_ENV} must be one of authors, robot; got 'vrep'"):
        resolve("01_bo_walk", "smoke")
    with pytest.raises(ValueError, match="experiment must be one of 00_robot_and_cpg, 01_bo_walk"):
        resolve("09_nothing", "smoke", "robot")
    with pytest.raises(ValueError, match="seed must be a non-negative integer; got -1"):
        resolve("01_bo_walk", "smoke", "robot", seed=-1)


def test_the_trial_length_is_derived_once_from_the_experiments_field_the_profile_and_the_budget():
    assert resolve("01_bo_walk", "paper", "authors").trial_s == AUTHORS.trials.walk_s == 20.0
    assert resolve("05_curving_cbo", "paper", "authors").trial_s == AUTHORS.trials.curve_s == 5.0
    assert resolve("06_primitive_model", "paper", "authors").trial_s == 5.0  # notebook 05's trials
    assert resolve("01_bo_walk", "smoke", "authors").trial_s == 1.0  # the smoke budget caps every trial at 1 s
    assert resolve("08_what_the_claims_depend_on", "paper").trial_s is None  # it walks none of its own


def test_a_context_derives_the_runs_it_reads(tmp_path):
    ctx = bo_walk.EXPERIMENT.context("paper", profile=AUTHORS, seed=3)
    assert ctx.root == output_root(BUDGETS["paper"], home()) and ctx.results_dir.parts[-3:] == ("results", "authors",
                                                                                              "01_bo_walk")
    other = ctx.of(curving_cbo.EXPERIMENT)
    assert other.name == "05_curving_cbo" and other.seed == 3 and other.trial_s == 5.0
    assert ctx.with_profile(ROBOT).results_dir.parts[-2] == "robot"
    smoke = ctx.with_budget(BUDGETS["smoke"])
    assert smoke.root == output_root(BUDGETS["smoke"], home())  # the default root follows the budget ...
    given = bo_walk.EXPERIMENT.context("paper", root=tmp_path).with_budget(BUDGETS["smoke"])
    assert given.root == tmp_path  # ... a root given stays
    decisive = bo_walk.EXPERIMENT.context("decisive")
    assert decisive.reused_results_dir == output_root(BUDGETS["paper"], home()) / "results" / "authors" / "01_bo_walk"
    assert bo_walk.EXPERIMENT.context("decisive", root=tmp_path).reused_results_dir is None


def test_the_cluster_comes_from_the_parameter_or_the_environment(monkeypatch):
    monkeypatch.setenv(DASK_ENV, "tcp://somewhere:8786")
    assert resolve("01_bo_walk", "smoke").cluster == "tcp://somewhere:8786"
    assert resolve("01_bo_walk", "smoke", cluster="tcp://here:1").cluster == "tcp://here:1"


PACKAGE = Path(hexlib.__file__).parent
#: Where a budget or profile may arrive by name, and the environment may be read: the boundary. Everything else
#: takes the objects (the run context, a Profile) and reads no environment variable.
BOUNDARY = {"__init__.py", "sim.py", "cli.py", "explorer.py", "reproduce.py", "profiles.py", "progress.py",
            "timing.py", "experiments/context.py", "experiments/paths.py", "experiments/registry.py"}


def _modules():
    return [p for p in sorted(PACKAGE.rglob("*.py")) if "bench" not in p.relative_to(PACKAGE).parts]


def test_no_module_below_the_boundary_reads_the_environment():
    readers = {p.relative_to(PACKAGE).as_posix() for p in _modules() if "os.environ" in p.read_text()}
    assert readers <= BOUNDARY, sorted(readers - BOUNDARY)


def test_only_boundary_functions_accept_a_profile_or_budget_by_name():
    """A parameter annotated as a Profile or a name (``Profile | str``) is the boundary's: the public trial
    functions, the command line, the context resolver and the notebook widget."""
    found = []
    for path in _modules():
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                for arg in node.args.args + node.args.kwonlyargs:
                    note = ast.unparse(arg.annotation).strip("'\"") if arg.annotation is not None else ""
                    parts = {part.strip() for part in note.split("|")}
                    if parts & {"Profile", "Budget"} and "str" in parts:
                        found.append(f"{path.relative_to(PACKAGE).as_posix()}:{node.name}({arg.arg})")
    assert sorted(found) == ["budget.py:resolve_budget(budget)", "experiments/context.py:resolve(budget)",
                             "experiments/context.py:resolve(profile)", "profiles.py:resolve_profile(profile)",
                             "sim.py:evaluate(profile)", "sim.py:evaluate_batch(profile)"], found


def test_every_experiment_module_finds_its_own_declaration():
    for e in REGISTRY:
        module = e.load()
        assert module.EXPERIMENT is e and module.NAME == e.name
