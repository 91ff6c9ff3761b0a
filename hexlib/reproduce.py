"""Execute the notebooks headless with papermill and write the report: ``python -m hexlib reproduce``.

Every notebook of the experiment registry (:mod:`hexlib.experiments.registry`; the files are in
``notebooks/`` of the repository) runs in order with its ``budget`` and ``profile`` parameters, once per
simulator profile asked for (``all`` by default: both; or ``authors``, the quick path, or ``robot``); a notebook
that compares the profiles itself (declared ``cross_profile``, such as 08) runs once, with ``all`` or when
named in ``only``. At the paper budget executed copies go to
``build/notebooks/<profile>/`` and the report (:mod:`hexlib.site`) to ``build/report/``; at any other
budget both go under ``build/<budget>/`` (``build/smoke/notebooks/``, ``build/smoke/report/``), beside
that budget's results, so a smoke run never touches the paper's report. The claims of both profiles
go to ``claims.json`` beside the results (``data/`` for the paper budget, ``build/smoke/`` for smoke).
A notebook that fails does not stop the others; the report marks it failed with its error and the
command exits non-zero. It needs a clone of the repository (the notebooks are not installed with the
package); anywhere else it stops with an error before writing anything.

Results are reused whenever they were computed by the same code for the same budget, seed, profile
and configuration (see :mod:`hexlib.experiments.common`); ``fresh`` deletes the selected notebooks'
results first, so everything is recomputed.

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

from hexlib import progress, timing
from hexlib.budget import resolve_budget
from hexlib.experiments.registry import REGISTRY, Registry
from hexlib.profiles import PROFILES

PROFILE_CHOICES = (*PROFILES, "all")

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOK_DIR = ROOT / "notebooks"
BUILD_DIR = ROOT / "build"
#: What a notebook not selected by ``only`` says in the report.
NOT_RUN = "not run in this invocation"
#: matplotlib's backend for the kernels: figures go into the notebook.
INLINE_BACKEND = "module://matplotlib_inline.backend_inline"


def notebooks(only: list[str] | None = None, notebook_dir: Path = NOTEBOOK_DIR,
              registry: Registry = REGISTRY) -> list[Path]:
    """The notebooks to run, in the registry's order.

    Args:
        only: notebook prefixes (e.g. ["00", "04"]); each must name exactly one notebook. None: all.
        notebook_dir: where the notebooks are.
        registry: the experiments (default: the curriculum's).

    Raises:
        ValueError: no notebooks there (not a clone of the repository), a declared notebook missing, or a
            prefix that is empty, names no notebook or names more than one; the message lists the valid prefixes.
    """
    found = [Path(notebook_dir) / e.notebook for e in registry]
    missing = [nb.name for nb in found if not nb.is_file()]
    if len(missing) == len(found):
        raise ValueError(f"no notebooks in {notebook_dir}: reproduce runs the notebooks of a clone of the hexlib "
                         "repository (git clone, then make reproduce there)")
    if missing:
        raise ValueError(f"the registry declares notebooks that {notebook_dir} lacks: {', '.join(missing)}")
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


def is_cross_profile(notebook: Path, registry: Registry = REGISTRY) -> bool:
    """Whether the notebook compares the profiles itself (runs once, not once per profile)."""
    return registry[Path(notebook).stem].cross_profile


#: What ``reproduce`` runs when no profile is given: both profiles and notebook 08, so that the report holds every
#: result (from a clone, every notebook loads the committed results); ``authors`` is the quick path.
DEFAULT_REPRODUCE_PROFILE = "all"


def check_profile(profile: str | None) -> str:
    """``profile`` if it is one of :data:`PROFILE_CHOICES` (None: :data:`DEFAULT_REPRODUCE_PROFILE`); else
    ValueError."""
    profile = profile or DEFAULT_REPRODUCE_PROFILE
    if profile not in PROFILE_CHOICES:
        raise ValueError(f"profile must be one of {', '.join(PROFILE_CHOICES)}; got {profile!r}")
    return profile


def build_root(budget, build_dir: Path = BUILD_DIR) -> Path:
    """Where a budget's executed notebooks and report go: ``build_dir`` for paper, ``build_dir/<budget>/`` else."""
    name = resolve_budget(budget).name
    return Path(build_dir) if name == "paper" else Path(build_dir) / name


def plan(selected: list[Path], profile: str, only: list[str] | None,
         registry: Registry = REGISTRY) -> list[tuple[Path, str | None]]:
    """(notebook, profile) pairs to run, in order: each profile's notebooks, then the cross-profile ones.

    A cross-profile notebook (profile None) runs with ``profile="all"`` or when ``only`` names it.
    """
    profiles = tuple(PROFILES) if profile == "all" else (profile,)
    runs = [(nb, p) for p in profiles for nb in selected if not is_cross_profile(nb, registry)]
    runs += [(nb, None) for nb in selected if is_cross_profile(nb, registry) and (profile == "all" or only is not None)]
    return runs


def reproduce(budget: str | None = None, only: list[str] | None = None, cluster: str | None = None,
              notebook_dir: Path = NOTEBOOK_DIR, build_dir: Path = BUILD_DIR, profile: str | None = None,
              fresh: bool = False, registry: Registry = REGISTRY) -> int:
    """Run the notebooks and write the report; returns 0 when all succeed, 1 otherwise.

    Every argument is checked before anything runs or is written.

    Args:
        budget: "paper", "decisive" (reruns only the notebooks whose claims the paper budget leaves
            undecided, with twice the repetitions) or "smoke"; None: ``$HEXLIB_BUDGET``, else "paper".
        only: notebook prefixes (see :func:`notebooks`); None: all.
        cluster: a Dask scheduler for the experiments' repetitions.
        notebook_dir, build_dir: where the notebooks are, and the build folder (executed copies and the
            report go to ``build_dir`` at the paper budget, to ``build_dir/<budget>/`` at another).
        profile: "authors", "robot" or "all" (default: both, and notebook 08).
        fresh: delete the selected notebooks' results first (recompute everything).
        registry: the experiments (default: the curriculum's).

    Raises:
        ValueError: an unknown budget or profile, a bad ``only`` (see :func:`notebooks`), no notebooks
            in ``notebook_dir``, or a cluster address that is malformed or where no scheduler answers.
    """
    from hexlib.experiments.context import BUDGET_ENV, DASK_ENV
    from hexlib.experiments.tasks import check_cluster

    b = resolve_budget(budget if budget is not None else os.environ.get(BUDGET_ENV) or "paper")
    profile = check_profile(profile)
    every = notebooks(None, notebook_dir, registry)
    selected = notebooks(only, notebook_dir, registry)
    cluster = cluster or os.environ.get(DASK_ENV) or None
    if cluster:
        check_cluster(cluster)

    import papermill

    from hexlib.experiments.paths import home, output_root
    from hexlib.report import write_claims
    from hexlib.site import write_site

    here = home()
    todo = plan(selected, profile, only, registry)
    # the decisive budget decides only what the other leaves undecided: it reruns those notebooks, and a result an
    # earlier run left for a claim decided since is not its verdict
    undecided = _undecided(b, here) if b.reuses else None
    if undecided is not None and only is None:
        todo = _undecided_plan(todo, b, undecided, here)
    if fresh:
        _remove_results(todo, b, here, registry)
    everything = [(nb, p) for p in PROFILES for nb in every if not is_cross_profile(nb, registry)]
    everything += [(nb, None) for nb in every if is_cross_profile(nb, registry)]
    out_root = build_root(b, build_dir)
    runs = {key: {"name": key[0].stem, "profile": key[1], "path": _earlier_copy(out_root, *key), "status": NOT_RUN,
                  "seconds": None, "error": None} for key in everything}
    # A reproduce started from inside JupyterLab would pass its session on: the kernels have no front end.
    with tempfile.TemporaryDirectory(prefix="hexlib-progress-") as tmp, \
            _environment(MUJOCO_GL=os.environ.get("MUJOCO_GL", "egl"), MPLBACKEND=INLINE_BACKEND,
                         JPY_SESSION_NAME=None, **({DASK_ENV: cluster} if cluster else {})):
        for k, (nb, prof) in enumerate(todo):
            label = f"{nb.stem}" + (f" ({prof})" if prof else "")
            out_dir = out_root / "notebooks" / (prof or "")
            out_dir.mkdir(parents=True, exist_ok=True)
            report_to = Path(tmp) / f"{nb.stem}-{prof}.json"
            clock = Path(tmp) / "timing" / f"{nb.stem}-{prof}"
            start = time.perf_counter()
            status, error = "ok", None
            with _environment(**{progress.ENV: str(report_to), timing.ENV: str(clock)}), \
                    progress.Follower(report_to, f"[{k + 1}/{len(todo)}] {label}"):
                try:
                    papermill.execute_notebook(str(nb), str(out_dir / nb.name),
                                               parameters={"budget": b.name, **({"profile": prof} if prof else {})},
                                               cwd=str(notebook_dir), progress_bar=False, kernel_name="python3",
                                               kernel_manager_class=_ipc_kernel_manager())
                except Exception as err:  # noqa: BLE001 — a failed notebook is reported, the run goes on
                    status = "failed"
                    lines = [line for line in str(err).strip().splitlines() if line.strip()]
                    error = f"{type(err).__name__}: {lines[-1] if lines else ''}"
            seconds = time.perf_counter() - start
            runs[nb, prof] = {"name": nb.stem, "profile": prof, "path": str(out_dir / nb.name), "status": status,
                              "seconds": seconds, "error": error, "breakdown_s": breakdown(out_dir / nb.name, clock)}
            print(f"{label}: {status} ({seconds:.1f} s){': ' + error if error else ''}", flush=True)
    root = output_root(b, here)
    claims_path = write_claims(root, budget=b.name, decides=undecided, registry=registry)
    index = write_site(out_root / "report", list(runs.values()), _load(claims_path) or {}, budget=b.name,
                       profile=profile, **_site_sources(b, claims_path, here, registry))
    print(f"report: {index}\nclaims: {claims_path}")
    failed = [r["name"] for r in runs.values() if r["status"] == "failed"]
    if failed:
        print(f"failed notebooks: {', '.join(failed)}", file=sys.stderr)
        return 1
    return 0


def _reused_claims(budget, here: Path) -> Path:
    """The claims.json of the budget that ``budget`` reuses (the paper's, for the decisive budget)."""
    from hexlib.budget import BUDGETS
    from hexlib.experiments.paths import output_root

    return output_root(BUDGETS[budget.reuses], here) / "claims.json"


def _undecided(budget, here: Path) -> dict[str, list[str]]:
    """Per profile, the notebooks whose claims :func:`_reused_claims` leaves undecided."""
    from hexlib.experiments.claims import undecided_notebooks

    base = _load(_reused_claims(budget, here)) or {}
    return {p: undecided_notebooks(base, p) for p in PROFILES}


def _undecided_plan(todo: list[tuple[Path, str | None]], budget, undecided: dict[str, list[str]],
                    here: Path) -> list[tuple[Path, str | None]]:
    """The runs of ``todo`` whose notebook is among ``undecided``'s for its profile (see :func:`_undecided`)."""
    keep = [(nb, p) for nb, p in todo if p is not None and nb.stem in undecided[p]]
    names = ", ".join(f"{nb.stem} ({p})" for nb, p in keep) or "none"
    print(f"budget {budget.name}: the notebooks of the claims {_reused_claims(budget, here)} leaves undecided: {names}",
          flush=True)
    return keep


def _earlier_copy(out_root: Path, notebook: Path, prof: str | None) -> str | None:
    """An earlier invocation's executed copy of the notebook, if there is one (its page stays in the report)."""
    path = out_root / "notebooks" / (prof or "") / notebook.name
    return str(path) if path.exists() else None


def _site_sources(budget, claims_path: Path, here: Path, registry: Registry = REGISTRY) -> dict:
    """What the report's index compares this budget's claims with, read where each lives: a second
    realisation beside the claims (``recompute/claims.json``), the ``decisive`` budget's claims (for the paper
    budget, ``decisive/claims.json``), and notebook 08's summary (under its own budget's results)."""
    from hexlib.budget import ablation_budget
    from hexlib.experiments.paths import output_root, portable

    root = Path(claims_path).parent
    ablation = registry.cross_profile()
    files = {"claims": Path(claims_path), "compare": root / "recompute" / "claims.json",
             "decisive": root / "decisive" / "claims.json" if budget.name == "paper" else None,
             "ablation": output_root(ablation_budget(budget), here) / "results" / ablation[0].name / "summary.json"
             if ablation else None}
    docs = {key: _load(path) if path is not None else None for key, path in files.items() if key != "claims"}
    if docs["compare"] is not None and "machine" not in docs["compare"]:  # an earlier recompute kept it beside
        docs["compare"]["machine"] = _load(root / "recompute" / "machine.json")
    sources = {key: portable(path, here) for key, path in files.items() if path is not None}
    if docs["compare"] is not None:
        from hexlib.report.compare import stale_note

        note = stale_note(root)
        if note:  # a realisation of other code: named as such, compared with nothing
            docs["compare"], sources["compare_stale"] = None, note
    return {**docs, "sources": sources}


def _load(path: Path) -> dict | None:
    from hexlib.site import load_optional

    return load_optional(path)


def breakdown(executed: Path, clock: Path) -> dict[str, float]:
    """Where a notebook's time went (s): kernel start and imports, simulation, optimiser, video, the rest.

    ``kernel and imports`` is the notebook's wall time outside its cells plus its first cell (the
    imports); ``simulation``, ``video`` and ``optimiser`` (an experiment's tasks less their simulation:
    GP fits and acquisition search) are wall-clock seconds inside :func:`hexlib.timing.timed` blocks,
    summed over the kernel and its worker processes, so with two workers they can add up to more than
    the wall time.
    """
    import nbformat

    try:
        nb = nbformat.read(str(executed), as_version=4)
    except (OSError, ValueError):
        return {}
    cells = [c for c in nb.cells if c.cell_type == "code"]
    durations = [float(c.metadata.get("papermill", {}).get("duration") or 0.0) for c in cells]
    tags = [set(c.metadata.get("tags", [])) for c in cells]
    first = next((k for k, t in enumerate(tags) if not t & {"parameters", "injected-parameters"}), None)
    total = float(nb.metadata.get("papermill", {}).get("duration") or sum(durations))
    spent = timing.collect(clock)
    out = {"wall": total, "kernel and imports": total - sum(durations) + (durations[first] if first is not None else 0.0),
           "simulation": spent.get("simulation", 0.0), "video": spent.get("video", 0.0),
           "optimiser": max(0.0, spent.get("task", 0.0) - spent.get("simulation in tasks", 0.0))}
    return {k: round(v, 1) for k, v in out.items()}


def _remove_results(todo: list[tuple[Path, str | None]], budget, here: Path, registry: Registry = REGISTRY) -> None:
    """Delete the results of the notebooks about to run (``--fresh``), for their profiles."""
    from hexlib.budget import ablation_budget
    from hexlib.experiments.paths import output_root, remove_results

    for nb, prof in todo:
        exp = registry[nb.stem]
        if prof is None:  # a cross-profile notebook: it reruns the experiments it reads under its module's variants
            root = output_root(ablation_budget(budget), here) / "results"
            folders = [root / variant / name for variant in exp.load().VARIANTS for name in exp.reads]
        else:
            folders = [output_root(budget, here) / "results" / prof / exp.name]
        for folder in remove_results(folders):
            print(f"--fresh: removed {folder}", flush=True)


@contextlib.contextmanager
def _environment(**values: "str | None"):
    """Set environment variables (None: unset them) for the kernels started inside, and restore them after."""
    saved = {k: os.environ.get(k) for k in values}
    for k, v in values.items():
        if v is None:
            os.environ.pop(k, None)
        else:
            os.environ[k] = v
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
