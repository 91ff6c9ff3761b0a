"""The generated blocks of README.md and docs/reproduction.md, filled from the committed results."""
from __future__ import annotations

import re
from pathlib import Path

from hexlib.claims_file import measured
from hexlib.experiments.registry import REGISTRY
from hexlib.profiles import PROFILES
from hexlib.report.compare import NO_RECOMPUTE, compare_block
from hexlib.report.tables import body_markdown, claims_markdown, trial_lengths_markdown, verdict_grid
from hexlib.storage import ResultFileError, load_json


#: What it says while the decisive budget has not been run at this code.
NO_DECISIVE = ("Not run at this code yet: `make reproduce BUDGET=decisive ARGS='--profile all'` reruns the "
               "notebooks of the claims above that are undecided.")


def decisive_run(decisive: list[dict]) -> list[dict]:
    """The claims the decisive budget reran (those measured under some profile)."""
    return [c for c in decisive if any(measured(p) for p in c["profiles"].values())]


def doc_blocks(repo: Path) -> dict[tuple[str, str], str]:
    """(file, block) → the text the committed results give it: :func:`claims_blocks`, and notebook 07's
    planned-against-walked account and notebook 08's table and findings, from their results when those are
    current (else left out)."""
    return {**claims_blocks(repo), **{k: v.strip("\n") for k, v in _experiment_blocks(Path(repo) / "data").items()}}


def claims_blocks(repo: Path) -> dict[tuple[str, str], str]:
    """The blocks the claims files under ``repo/data`` give: the README's verdict grid, and
    docs/reproduction.md's claims in full, decisive claims and recompute comparison."""
    data = Path(repo) / "data"
    claims = load_json(data / "claims.json")
    decisive = load_json(data / "decisive" / "claims.json")["claims"] if (data / "decisive" / "claims.json").exists() \
        else None
    recompute = data / "recompute" / "claims.json"
    blocks = {("README.md", "grid"): verdict_grid(claims["claims"], decisive),
              ("docs/reproduction.md", "claims"): claims_markdown(claims["claims"]),
              ("docs/reproduction.md", "decisive"): claims_markdown(decisive_run(decisive)) if decisive else NO_DECISIVE,
              ("docs/reproduction.md", "compare"): compare_block(data) if recompute.exists() else NO_RECOMPUTE}
    ablation = data / "ablation" / "results" / REGISTRY.cross_profile()[0].name / "summary.json"
    if ablation.exists():
        summary = load_json(ablation)
        blocks[("README.md", "trials")] = trial_lengths_markdown(summary)
        blocks[("README.md", "body")] = body_markdown(summary)
    return {k: v.strip("\n") for k, v in blocks.items()}


def _current(summary: Path, module: str) -> bool:
    """Whether ``summary`` was computed by the code of ``module`` as it is now."""
    from hexlib.storage import module_fingerprint

    try:
        return load_json(summary)["provenance"]["code"] == module_fingerprint(module)
    except (ResultFileError, KeyError, TypeError):
        return False


def ablation_current(data: Path) -> bool:
    """Whether notebook 08's summary under ``data/ablation`` is this code's: it names today's variants, and each
    variant's runs of 01–04 were computed by today's code (08's summary has no code of its own)."""
    from hexlib.experiments import what_the_claims_depend_on as wcd

    summary = Path(data) / "ablation" / "results" / wcd.NAME / "summary.json"
    try:
        names = list(load_json(summary)["variants"])
    except (ResultFileError, KeyError, TypeError):
        return False
    runs = [(summary.parents[1] / v / e.name / "summary.json", e.task_module)
            for v in names for e in wcd.EXPERIMENTS if e.claims]  # the experiments that write a summary
    return names == list(wcd.VARIANTS) and all(_current(path, module) for path, module in runs)


def _experiment_blocks(data: Path) -> dict[tuple[str, str], str]:
    from hexlib.experiments import maze
    from hexlib.experiments import what_the_claims_depend_on as wcd

    out = {}
    if all(_current(data / "results" / p / maze.NAME / "summary.json", maze.EXPERIMENT.task_module) for p in PROFILES):
        parts = []
        for prof in PROFILES:
            r = maze.run(maze.EXPERIMENT.context(budget="paper", profile=prof))
            parts.append(f"**`{prof}`** — {maze.explain(r)}\n\n```\n{maze.stop_table(r)}\n```")
        out[("docs/reproduction.md", "maze")] = "\n\n".join(parts)
    summary = data / "ablation" / "results" / wcd.NAME / "summary.json"
    if ablation_current(data):
        r = wcd.run(wcd.EXPERIMENT.context(budget="paper"))
        out[("docs/reproduction.md", "depends")] = wcd.table_markdown(r)
        out[("docs/reproduction.md", "findings")] = load_json(summary)["findings"]
    return out


def fill_docs(repo: Path) -> list[str]:
    """Rewrite the generated blocks (:func:`doc_blocks`) in place; returns the ones that changed.

    Raises:
        ValueError: a file lacks one of its blocks' markers.
    """
    changed = []
    for (name, block), text in doc_blocks(repo).items():
        path = Path(repo) / name
        old = path.read_text()
        new, n = re.subn(rf"(<!-- {block}:begin -->\n).*?(<!-- {block}:end -->)",
                         lambda m: m.group(1) + text + "\n" + m.group(2), old, flags=re.S)
        if n != 1:
            raise ValueError(f"{name} must hold one '<!-- {block}:begin -->' … '<!-- {block}:end -->' block; found {n}")
        if new != old:
            path.write_text(new)
            changed.append(f"{name}: {block}")
    return changed
