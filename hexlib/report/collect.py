"""``claims.json``: every claim of the paper, per simulator profile, gathered from the experiments' summaries."""
from __future__ import annotations

import warnings
from pathlib import Path

from hexlib.claims_file import LEGACY_VERDICTS
from hexlib.experiments.claims import NOT_MEASURED as NOT_MEASURED_VERDICT
from hexlib.experiments.registry import REGISTRY, Registry
from hexlib.profiles import PROFILES
from hexlib.storage import ResultFileError, load_json

NOT_MEASURED = {"verdict": NOT_MEASURED_VERDICT, "measured": "not measured (no results)"}
NOT_RERUN = {"verdict": NOT_MEASURED_VERDICT, "measured": "not rerun at this budget (the budget it reruns decided it)"}


def collect_claims(results_root: Path, profiles=tuple(PROFILES), decides: dict | None = None,
                   registry: Registry = REGISTRY) -> list[dict]:
    """Every claim with, per profile, its verdict, deciding statistic and interval, and what was measured.

    Read from the experiments' summaries under ``results_root/<profile>/``; a claim whose notebook
    produced no summary is listed as not measured. A summary that cannot be read is skipped with a
    warning naming it.

    Args:
        decides: ``{profile: [notebook, ...]}``, the notebooks whose claims these results decide (the
            ``decisive`` budget's: those the paper budget left undecided); a claim of another notebook is
            listed as not rerun, whatever summary an earlier run left. None: every notebook's.
        registry: the experiments, whose declarations name the claims (default: the curriculum's).

    Returns:
        [{"number", "paper", "notebook", "profiles": {profile: {"verdict", "statistic", "interval", "level",
        "interval_method", "statistic_name", "threshold", "n", "criteria", "measured", "budget", "trial_s",
        "git_commits", "figure"}}}], in the claims' order.
    """
    found = {p: _claims_of(Path(results_root) / p, p, registry) for p in profiles}

    def cell(p, number, notebook):
        if decides is not None and notebook not in decides.get(p, ()):
            return NOT_RERUN
        return found[p].get(number, NOT_MEASURED)

    return [{"number": number, "paper": paper, "notebook": registry.of_claim(number).name,
             "profiles": {p: cell(p, number, registry.of_claim(number).name) for p in profiles}}
            for number, paper in registry.claims().items()]


def _claims_of(folder: Path, profile: str, registry: Registry) -> dict[int, dict]:
    out = {}
    for summary in sorted(Path(folder).glob("*/summary.json")):
        try:
            doc = load_json(summary)
        except ResultFileError as err:
            warnings.warn(f"{err}; its claims are listed as not measured (rerun its notebook to rewrite it)",
                          stacklevel=3)
            continue
        for claim in doc.get("claims", []):
            number = int(claim["number"])
            entry = {k: v for k, v in claim.items() if k not in ("number", "paper", "notebook")}
            entry.setdefault("verdict", LEGACY_VERDICTS.get(claim.get("holds"), NOT_MEASURED_VERDICT))
            figure = registry.of_claim(number).figure(number) if number in registry.claims() else None
            out[number] = {**entry, "budget": doc.get("budget"), "trial_s": doc.get("trial_s"),
                           "git_commits": doc.get("provenance", {}).get("git_commits"),
                           "figure": f"data/figures/{profile}/{figure}.png" if figure else None}
    return out


def machines(results_root: Path, profiles=tuple(PROFILES)) -> list[dict]:
    """The distinct machines recorded in the summaries' provenance (what computed the results)."""
    out = []
    for p in profiles:
        for summary in sorted((Path(results_root) / p).glob("*/summary.json")):
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                try:
                    m = load_json(summary).get("provenance", {}).get("machine")
                except ResultFileError:
                    continue
            for one in (m if isinstance(m, list) else [m]):
                if one and one not in out:
                    out.append(one)
    return out


def write_claims(root: Path, budget: str | None = None, decides: dict | None = None,
                 registry: Registry = REGISTRY) -> Path:
    """``<root>/claims.json`` from ``<root>/results`` (rewritten only when its content changes); ``decides``
    and ``registry`` as in :func:`collect_claims`."""
    from hexlib.experiments.common import save_json_if_changed

    found = machines(Path(root) / "results")
    return save_json_if_changed(Path(root) / "claims.json", {
        "profiles": list(PROFILES), "budget": budget, "machine": found[0] if len(found) == 1 else found,
        "claims": collect_claims(Path(root) / "results", decides=decides, registry=registry)})
