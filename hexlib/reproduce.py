"""Execute the notebooks headless with papermill and write the report: ``python -m hexlib reproduce``.

Every notebook in ``notebooks/`` of the repository runs in order with its ``budget`` parameter;
executed copies go to ``build/notebooks/``, the HTML report to ``build/report/`` and the claims to
``claims.json`` beside the results (``data/`` for the paper budget, ``build/smoke/`` for smoke). A
notebook that fails does not stop the others; the report marks it failed with its error and the
command exits non-zero. It needs a clone of the repository (the notebooks are not installed with the
package); anywhere else it stops with an error before writing anything.

Every experiment resumes from its checkpoints, so rerunning after Ctrl-C or a kill continues where it
stopped. With ``cluster`` (or ``$HEXLIB_DASK_SCHEDULER``) the experiments' repetitions run on that Dask
scheduler instead of the local cores.

Each kernel draws its figures inline whatever ``$MPLBACKEND`` says (the report shows them), talks to
this process over IPC rather than TCP, and reports its progress bars to this process, which shows one
bar per notebook on the terminal.
"""
from __future__ import annotations

import contextlib
import functools
import os
import sys
import tempfile
import time
from pathlib import Path

from hexlib import progress
from hexlib.budget import resolve_budget

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOK_DIR = ROOT / "notebooks"
BUILD_DIR = ROOT / "build"
#: What a notebook not selected by ``only`` says in the report.
NOT_RUN = "not run in this invocation"
#: matplotlib's backend for the kernels: figures go into the notebook.
INLINE_BACKEND = "module://matplotlib_inline.backend_inline"


def notebooks(only: list[str] | None = None, notebook_dir: Path = NOTEBOOK_DIR) -> list[Path]:
    """The notebooks to run, in order.

    Args:
        only: notebook prefixes (e.g. ["00", "04"]); each must name exactly one notebook. None: all.
        notebook_dir: where the notebooks are.

    Raises:
        ValueError: no notebooks there (not a clone of the repository), or a prefix that is empty,
            names no notebook or names more than one; the message lists the valid prefixes.
    """
    found = sorted(Path(notebook_dir).glob("[0-9][0-9]_*.ipynb"))
    if not found:
        raise ValueError(f"no notebooks in {notebook_dir}: reproduce runs the notebooks of a clone of the hexlib "
                         "repository (git clone, then make reproduce there)")
    if only is None:
        return found
    names = ", ".join(nb.name[:2] for nb in found)
    if not only:
        raise ValueError(f"only must name at least one notebook prefix ({names})")
    chosen = set()
    for prefix in only:
        matches = [nb for nb in found if prefix and nb.name.startswith(prefix)]
        if len(matches) != 1:
            what = ("got an empty prefix" if not prefix else f"{prefix!r} names no notebook" if not matches
                    else f"{prefix!r} is ambiguous: it names {len(matches)} notebooks")
            raise ValueError(f"only must be comma-separated notebook prefixes, each naming one notebook ({names}); "
                             f"{what}")
        chosen.add(matches[0])
    return [nb for nb in found if nb in chosen]


def parse_only(text: str | None) -> list[str] | None:
    """``"00,04"`` → ["00", "04"] (None stays None; blanks are kept, for :func:`notebooks` to refuse)."""
    return None if text is None else [p.strip() for p in text.split(",")]


def reproduce(budget: str | None = None, only: list[str] | None = None, cluster: str | None = None,
              notebook_dir: Path = NOTEBOOK_DIR, build_dir: Path = BUILD_DIR) -> int:
    """Run the notebooks and write the report; returns 0 when all succeed, 1 otherwise.

    Every argument is checked before anything runs or is written.

    Raises:
        ValueError: an unknown budget, a bad ``only`` (see :func:`notebooks`), no notebooks in
            ``notebook_dir``, or a cluster address that is malformed or where no scheduler answers.
    """
    from hexlib.experiments.common import DASK_ENV, check_cluster

    b = resolve_budget(budget)
    every = notebooks(None, notebook_dir)
    selected = notebooks(only, notebook_dir)
    cluster = cluster or os.environ.get(DASK_ENV) or None
    if cluster:
        check_cluster(cluster)

    import papermill

    from hexlib.experiments.common import output_root
    from hexlib.report import collect_claims, write_claims, write_report

    out_dir = Path(build_dir) / "notebooks"
    out_dir.mkdir(parents=True, exist_ok=True)
    runs = {nb: {"name": nb.stem, "path": None, "status": NOT_RUN, "seconds": None, "error": None} for nb in every}
    with tempfile.TemporaryDirectory(prefix="hexlib-progress-") as tmp, \
            _environment(MUJOCO_GL=os.environ.get("MUJOCO_GL", "egl"), MPLBACKEND=INLINE_BACKEND,
                         **({DASK_ENV: cluster} if cluster else {})):
        for k, nb in enumerate(selected):
            report_to = Path(tmp) / f"{nb.stem}.json"
            start = time.perf_counter()
            status, error = "ok", None
            with _environment(**{progress.ENV: str(report_to)}), \
                    progress.Follower(report_to, f"[{k + 1}/{len(selected)}] {nb.stem}"):
                try:
                    papermill.execute_notebook(str(nb), str(out_dir / nb.name), parameters={"budget": b.name},
                                               cwd=str(notebook_dir), progress_bar=False, kernel_name="python3",
                                               kernel_manager_class=_ipc_kernel_manager())
                except Exception as err:  # noqa: BLE001 — a failed notebook is reported, the run goes on
                    status = "failed"
                    lines = [line for line in str(err).strip().splitlines() if line.strip()]
                    error = f"{type(err).__name__}: {lines[-1] if lines else ''}"
            seconds = time.perf_counter() - start
            runs[nb] = {"name": nb.stem, "path": str(out_dir / nb.name), "status": status, "seconds": seconds,
                        "error": error}
            print(f"{nb.name}: {status} ({seconds:.1f} s){': ' + error if error else ''}", flush=True)
    root = output_root(b)
    claims_path = write_claims(root)
    index = write_report(Path(build_dir) / "report", list(runs.values()), collect_claims(root / "results"),
                         budget=b.name)
    print(f"report: {index}\nclaims: {claims_path}")
    failed = [r["name"] for r in runs.values() if r["status"] == "failed"]
    if failed:
        print(f"failed notebooks: {', '.join(failed)}", file=sys.stderr)
        return 1
    return 0


@contextlib.contextmanager
def _environment(**values: str):
    """Set environment variables (inherited by the kernels started inside) and restore them after."""
    saved = {k: os.environ.get(k) for k in values}
    os.environ.update(values)
    try:
        yield
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v


@functools.lru_cache(maxsize=1)
def _ipc_kernel_manager():
    """A kernel manager that connects to its kernel over IPC (Unix sockets) instead of TCP."""
    from jupyter_client.manager import AsyncKernelManager
    from traitlets import CaselessStrEnum

    class IPCKernelManager(AsyncKernelManager):
        transport = CaselessStrEnum(["tcp", "ipc"], default_value="ipc", config=True)

    return IPCKernelManager
