"""Execute the notebooks headless with papermill and write the report: ``python -m hexlib reproduce``.

Every notebook in ``notebooks/`` runs in order with its ``budget`` parameter; executed copies go to
``build/notebooks/``, the HTML report to ``build/report/`` and the claims to ``claims.json`` beside
the results (``data/`` for the paper budget, ``build/smoke/`` for smoke). A notebook that fails does
not stop the others; the report marks it failed with its error and the command exits non-zero.

Every experiment resumes from its checkpoints, so rerunning after Ctrl-C or a kill continues where it
stopped. With ``cluster`` (or ``$HEXLIB_DASK_SCHEDULER``) the experiments' repetitions run on that Dask
scheduler instead of the local cores.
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
BUILD_DIR = ROOT / "build"


def notebooks(only: list[str] | None = None, notebook_dir: Path = NOTEBOOK_DIR) -> list[Path]:
    """The notebooks to run, in order; ``only`` keeps those whose names start with a prefix."""
    found = sorted(Path(notebook_dir).glob("[0-9][0-9]_*.ipynb"))
    if only:
        found = [nb for nb in found if any(nb.name.startswith(p) for p in only)]
        if not found:
            names = ", ".join(nb.name[:2] for nb in sorted(Path(notebook_dir).glob("[0-9][0-9]_*.ipynb")))
            raise ValueError(f"only must name notebook prefixes ({names}); got {','.join(only)}")
    return found


def reproduce(budget: str | None = None, only: list[str] | None = None, cluster: str | None = None,
              notebook_dir: Path = NOTEBOOK_DIR, build_dir: Path = BUILD_DIR) -> int:
    """Run the notebooks and write the report; returns 0 when all succeed, 1 otherwise."""
    import papermill

    from hexlib.experiments.common import DASK_ENV, output_root
    from hexlib.report import collect_claims, write_claims, write_report

    b = resolve_budget(budget)
    selected = notebooks(only, notebook_dir)
    os.environ.setdefault("MUJOCO_GL", "egl")
    if cluster:
        os.environ[DASK_ENV] = cluster
    out_dir = Path(build_dir) / "notebooks"
    out_dir.mkdir(parents=True, exist_ok=True)
    runs = []
    for nb in (bar := tqdm(selected, desc=f"notebooks ({b.name})", unit="nb")):
        bar.set_postfix_str(nb.stem)
        start = time.perf_counter()
        status, error = "ok", None
        try:
            papermill.execute_notebook(str(nb), str(out_dir / nb.name), parameters={"budget": b.name},
                                       cwd=str(notebook_dir), progress_bar={"desc": nb.stem, "leave": False},
                                       kernel_name="python3")
        except Exception as err:  # noqa: BLE001 — a failed notebook is reported, the run goes on
            status = "failed"
            lines = [line for line in str(err).strip().splitlines() if line.strip()]
            error = f"{type(err).__name__}: {lines[-1] if lines else ''}"
        seconds = time.perf_counter() - start
        runs.append({"name": nb.stem, "path": str(out_dir / nb.name), "status": status, "seconds": seconds,
                     "error": error})
        tqdm.write(f"{nb.name}: {status} ({seconds:.1f} s){': ' + error if error else ''}")
    root = output_root(b)
    claims_path = write_claims(root)
    index = write_report(Path(build_dir) / "report", runs, collect_claims(root / "results"))
    print(f"report: {index}\nclaims: {claims_path}")
    failed = [r["name"] for r in runs if r["status"] != "ok"]
    if failed:
        print(f"failed notebooks: {', '.join(failed)}", file=sys.stderr)
        return 1
    return 0
