"""What the experiments share besides running tasks (:mod:`~hexlib.experiments.tasks`), locations
(:mod:`~hexlib.experiments.paths`) and claims (:mod:`~hexlib.experiments.claims`): summaries, figures,
the notes a notebook prints, and the optimiser settings that pin the authors' choices.

A summary records the commit, the code fingerprint and the compute time of the tasks it summarises, not
of the run that loaded them, and is rewritten only when its content changes, so rerunning on cached
results leaves the files as they are.
"""
from __future__ import annotations

import contextlib
import io
import json
from pathlib import Path

from hexlib.experiments.context import RunContext
from hexlib.experiments.tasks import TaskResults
from hexlib.storage import ResultFileError, json_default, load_json, machine, save_bytes, save_json

#: The contextual experiments' GP kernel (04, 05, 06): the authors' GPy Matern-5/2 ARD GP (REPRODUCTION.md,
#: "The original setup"), not ContextualBO's default, which chooses the kernel by evidence.
CBO_KERNEL = "matern52"


def run_note(ctx: RunContext, wall_time_s: float) -> str:
    """What a notebook prints after an experiment ran: its wall time and where its results are.

    A rerun loads the finished tasks instead of recomputing them, so its time can be a fraction of a
    second: it is printed with two significant digits, never as "0 s".
    """
    where = ctx.results_dir
    with contextlib.suppress(ValueError):
        where = where.relative_to(ctx.home)
    seconds = f"{wall_time_s:.2g} s" if wall_time_s < 10 else f"{wall_time_s:.0f} s"
    return f"{seconds}; results in {where}/ (finished tasks are loaded from there, not recomputed)"


def write_summary(ctx: RunContext, doc: dict, tasks: list[TaskResults]) -> Path:
    """``<results dir>/summary.json``: ``doc`` plus the provenance of the tasks it summarises.

    The provenance names the versions, code fingerprint and git commit(s) that computed the tasks and
    their total compute time, all read from the task files: loading cached results gives the same
    summary, and the file is not rewritten when nothing changed.
    """
    metas = [m for t in tasks for m in t.meta.values()]
    versions = {k: v for k, v in metas[0]["provenance"].items() if k not in ("git_commit", "machine")} if metas else {}
    machines = _unique([m["provenance"].get("machine") for m in metas] or [machine()])
    codes = _unique([m["code"] for m in metas])
    full = {**doc, "profile": ctx.profile.name, "provenance": {
        **versions, "code": codes[0] if len(codes) == 1 else codes,
        "git_commits": sorted({m["provenance"]["git_commit"] for m in metas}),
        "machine": machines[0] if len(machines) == 1 else machines,
        "compute_s": round(sum(float(m["wall_time_s"]) for m in metas), 1),
        "seed": ctx.seed, "budget": ctx.budget.name}}
    return save_json_if_changed(ctx.results_dir / "summary.json", full)


def _unique(values: list) -> list:
    """The distinct values, in first-seen order (values may be dicts)."""
    out = []
    for v in values:
        if v not in out:
            out.append(v)
    return out


def save_json_if_changed(path: Path, doc: dict) -> Path:
    """Write ``doc`` to ``path`` unless the file already holds exactly that document."""
    with contextlib.suppress(ResultFileError):
        if load_json(path) == json.loads(json.dumps(doc, default=json_default)):
            return Path(path)
    return save_json(path, doc)


def save_figure(ctx: RunContext, fig, what: str) -> Path:
    """Save ``fig`` as ``<root>/figures/<profile>/<experiment>_<what>.png`` (unless that file holds the same image).

    A figure of a notebook that compares the profiles (declared ``cross_profile``) goes to ``<root>/figures/``.
    """
    out = ctx.root / "figures"
    if not ctx.experiment.cross_profile:
        out = out / ctx.profile.name
    out.mkdir(parents=True, exist_ok=True)
    path = out / f"{ctx.name}_{what}.png"
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=100, bbox_inches="tight")
    if not (path.exists() and path.read_bytes() == buf.getvalue()):
        save_bytes(path, buf.getvalue())
    return path
