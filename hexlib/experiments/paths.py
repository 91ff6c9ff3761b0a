"""Where results, figures and executed notebooks go: one place for every location.

The *home* holds ``data/`` (the committed paper results) and ``build/`` (everything else). It is

1. ``$HEXLIB_HOME``, when set;
2. else the clone this hexlib was imported from (a folder with ``pyproject.toml`` and ``notebooks/``
   beside the package) — so ``make reproduce`` reads and writes the repository's own ``data/``;
3. else the working directory — an installed copy (``pip install hexlib``) never writes into
   site-packages.

Paths inside task configurations are stored relative to the home (:func:`portable`), so a clone
anywhere reuses the committed results. :func:`home` reads ``$HEXLIB_HOME``: boundary code calls it (a run's
context, the command line, the report); everything below is given the home it found.
"""
from __future__ import annotations

import contextlib
import os
import shutil
from pathlib import Path

from hexlib.budget import Budget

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


def data_dir(home_dir: Path) -> Path:
    """``<home>/data``: the committed paper results, figures and claims."""
    return Path(home_dir) / "data"


def build_dir(home_dir: Path) -> Path:
    """``<home>/build``: smoke results, executed notebooks, the report."""
    return Path(home_dir) / "build"


def output_root(budget: Budget, home_dir: Path) -> Path:
    """Where a budget's results and figures go: data/ (paper), data/<name>/ for the other committed budgets
    (notebook 08's ``ablation``, the ``decisive`` repetitions), build/<name>/ otherwise."""
    if budget.name == "paper":
        return data_dir(home_dir)
    return data_dir(home_dir) / budget.name if budget.committed else build_dir(home_dir) / budget.name


def portable(path: "str | Path", home_dir: Path) -> str:
    """``path`` relative to the home when it lies inside it (as configs store paths), else absolute."""
    path = Path(path).resolve()
    with contextlib.suppress(ValueError):
        return path.relative_to(Path(home_dir)).as_posix()
    with contextlib.suppress(ValueError):  # package data of a clone (a maze layout) when the home is elsewhere
        return path.relative_to(_PACKAGE.parent).as_posix()
    return str(path)


def resolve(path: str, home_dir: Path) -> Path:
    """The file a :func:`portable` path names, here."""
    if Path(path).is_absolute():
        return Path(path)
    candidate = Path(home_dir) / path
    return candidate if candidate.exists() or not (_PACKAGE.parent / path).exists() else _PACKAGE.parent / path


def remove_results(folders: list[Path]) -> list[Path]:
    """Delete result folders (``reproduce --fresh``); returns those that existed."""
    removed = []
    for folder in folders:
        if folder.exists():
            shutil.rmtree(folder)
            removed.append(folder)
    return removed
