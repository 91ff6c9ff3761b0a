"""Execute the notebooks headless with papermill: ``python -m hexlib reproduce``.

Every notebook in ``notebooks/`` runs in order with its ``budget`` parameter; executed copies go to
``build/notebooks/``. A notebook that fails does not stop the others; the command exits non-zero
at the end and names the failures.
"""
from __future__ import annotations

import os
import sys
import time
from pathlib import Path

from tqdm.auto import tqdm

from hexlib.budget import resolve_budget

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOK_DIR = ROOT / "notebooks"
BUILD_DIR = ROOT / "build" / "notebooks"


def notebooks(only: list[str] | None = None) -> list[Path]:
    """The notebooks to run, in order; ``only`` keeps those whose names start with a prefix."""
    found = sorted(NOTEBOOK_DIR.glob("[0-9][0-9]_*.ipynb"))
    if only:
        found = [nb for nb in found if any(nb.name.startswith(p) for p in only)]
        if not found:
            raise ValueError(f"only must name notebook prefixes of {NOTEBOOK_DIR}; got {only!r}")
    return found


def reproduce(budget: str | None = None, only: list[str] | None = None) -> int:
    """Run the notebooks; returns 0 when all succeed, 1 otherwise."""
    import papermill

    b = resolve_budget(budget)
    os.environ.setdefault("MUJOCO_GL", "egl")
    os.environ.setdefault("MPLBACKEND", "module://matplotlib_inline.backend_inline")
    BUILD_DIR.mkdir(parents=True, exist_ok=True)
    failed = []
    for nb in (bar := tqdm(notebooks(only), desc=f"notebooks ({b.name})", unit="nb")):
        bar.set_postfix_str(nb.stem)
        start = time.perf_counter()
        try:
            papermill.execute_notebook(str(nb), str(BUILD_DIR / nb.name), parameters={"budget": b.name},
                                       cwd=str(NOTEBOOK_DIR), progress_bar=False, kernel_name="python3")
            status = "ok"
        except Exception as err:  # noqa: BLE001 — a failed notebook is reported, the run goes on
            failed.append(nb.name)
            status = f"FAILED: {type(err).__name__}: {str(err).strip().splitlines()[-1] if str(err).strip() else ''}"
        tqdm.write(f"{nb.name}: {status} ({time.perf_counter() - start:.1f} s)")
    if failed:
        print(f"failed notebooks: {', '.join(failed)}", file=sys.stderr)
        return 1
    return 0
