"""Where results, figures and executed notebooks go: one place for every location.

The *home* holds ``data/`` (the committed paper results) and ``build/`` (everything else). It is

1. ``$HEXLIB_HOME``, when set;
2. else the clone this hexlib was imported from (a folder with ``pyproject.toml`` and ``notebooks/``
   beside the package) — so ``make reproduce`` reads and writes the repository's own ``data/``;
3. else the working directory — an installed copy (``pip install hexlib``) never writes into
   site-packages.

Paths inside task configurations are stored relative to the home (:func:`portable`), so a clone
anywhere reuses the committed results.
"""
from __future__ import annotations

import contextlib
import os
import shutil
from pathlib import Path

from hexlib.budget import Budget
from hexlib.profiles import Profile, notebook_profile

#: Environment variable naming the folder that holds ``data/`` and ``build/``.
HOME_ENV = "HEXLIB_HOME"
_PACKAGE = Path(__file__).resolve().parents[1]


def clone_root() -> Path | None:
    """The repository this hexlib was imported from, or None for an installed copy."""
    root = _PACKAGE.parent
    return root if (root / "pyproject.toml").is_file() and (root / "notebooks").is_dir() else None


def home() -> Path:
    """The folder that holds ``data/`` and ``build/`` (see the module docstring)."""
    if os.environ.get(HOME_ENV):
        return Path(os.environ[HOME_ENV]).expanduser().resolve()
    return clone_root() or Path.cwd().resolve()


def data_dir() -> Path:
    """``<home>/data``: the committed paper results, figures and claims."""
    return home() / "data"


def build_dir() -> Path:
    """``<home>/build``: smoke results, executed notebooks, the report."""
    return home() / "build"


def output_root(budget: Budget, root: "str | Path | None" = None) -> Path:
    """Where a budget's results and figures go: ``root`` if given, else data/ (paper), data/<name>/ for the
    other committed budgets (notebook 08's ``ablation``, the ``decisive`` repetitions), build/<name>/ otherwise."""
    if root is not None:
        return Path(root)
    if budget.name == "paper":
        return data_dir()
    return data_dir() / budget.name if budget.committed else build_dir() / budget.name


def results_dir(name: str, budget: Budget, root: "str | Path | None" = None,
                profile: "Profile | str | None" = None) -> Path:
    """``<root>/results/<profile>/<name>/``."""
    return output_root(budget, root) / "results" / notebook_profile(profile).name / name


def portable(path: "str | Path") -> str:
    """``path`` relative to the home when it lies inside it (as configs store paths), else absolute."""
    path = Path(path).resolve()
    with contextlib.suppress(ValueError):
        return path.relative_to(home()).as_posix()
    with contextlib.suppress(ValueError):  # package data of a clone (a maze layout) when the home is elsewhere
        return path.relative_to(_PACKAGE.parent).as_posix()
    return str(path)


def resolve(path: str) -> Path:
    """The file a :func:`portable` path names, here."""
    if Path(path).is_absolute():
        return Path(path)
    candidate = home() / path
    return candidate if candidate.exists() or not (_PACKAGE.parent / path).exists() else _PACKAGE.parent / path


def remove_results(names: list[str], budget: Budget, profile: "Profile | str | None" = None,
                   root: "str | Path | None" = None) -> list[Path]:
    """Delete the result folders of experiments ``names`` (``reproduce --fresh``); returns what was removed."""
    removed = []
    for name in names:
        folder = results_dir(name, budget, root, profile)
        if folder.exists():
            shutil.rmtree(folder)
            removed.append(folder)
    return removed
