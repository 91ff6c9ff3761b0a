"""The reproduction's claims: ``claims.json``, the tables that show them, and a comparison of two recomputes.

* ``<root>/claims.json`` (``data/claims.json`` for the paper budget): one entry per claim of the
  paper — its statement and notebook, and for each simulator profile the verdict (holds, fails or
  undecided: :mod:`hexlib.experiments.claims`), the deciding statistic with its interval, level and
  method, every test, the measured text, the budget, trial length and commits — gathered from every
  experiment's ``summary.json`` under ``results/<profile>/``, and the machine(s) that computed them.
  A claim whose notebook did not produce it is listed as not measured.
* ``python -m hexlib.report [claims.json]`` prints the verdict grid and each claim's deciding test;
  ``--compare OTHER/claims.json`` judges a recompute against it (exit 1 when two decided verdicts disagree).
* ``python -m hexlib.report --fill-docs`` rewrites the generated blocks of ``README.md`` and
  ``docs/reproduction.md`` (between ``<!-- name:begin -->`` and ``<!-- name:end -->``) from the committed
  results, after a recompute; ``tests/test_readme.py`` checks that they equal what this writes.

The HTML report of the executed notebooks is :mod:`hexlib.site`.
"""
from __future__ import annotations

import re
import sys
import warnings
from pathlib import Path

from hexlib.experiments.claims import NOT_MEASURED as NOT_MEASURED_VERDICT
from hexlib.experiments.claims import PAPER_CLAIMS, statistic_text
from hexlib.profiles import PROFILES
from hexlib.storage import ResultFileError, load_json

NOT_MEASURED = {"verdict": NOT_MEASURED_VERDICT, "measured": "not measured (no results)"}
NOT_RERUN = {"verdict": NOT_MEASURED_VERDICT, "measured": "not rerun at this budget (the budget it reruns decided it)"}
#: The figure that shows each claim's evidence (``data/figures/<profile>/<name>.png``).
FIGURES = {1: "01_bo_walk_learning_curves", 2: "01_bo_walk_learning_curves", 3: "02_parego_fronts_fronts",
           4: "03_free_gait_front", 5: "04_incline_cbo_generalisation", 6: "05_curving_cbo_distance",
           7: "06_primitive_model_accuracy_maps", 8: "07_maze_paper_maze"}


def collect_claims(results_root: Path, profiles=tuple(PROFILES), decides: dict | None = None) -> list[dict]:
    """Every claim with, per profile, its verdict, deciding statistic and interval, and what was measured.

    Read from the experiments' summaries under ``results_root/<profile>/``; a claim whose notebook
    produced no summary is listed as not measured. A summary that cannot be read is skipped with a
    warning naming it.

    Args:
        decides: ``{profile: [notebook, ...]}``, the notebooks whose claims these results decide (the
            ``decisive`` budget's: those the paper budget left undecided); a claim of another notebook is
            listed as not rerun, whatever summary an earlier run left. None: every notebook's.

    Returns:
        [{"number", "paper", "notebook", "profiles": {profile: {"verdict", "statistic", "interval", "level",
        "interval_method", "statistic_name", "threshold", "n", "criteria", "measured", "budget", "trial_s",
        "git_commits", "figure"}}}], in the claims' order.
    """
    found = {p: _claims_of(Path(results_root) / p, p) for p in profiles}

    def cell(p, number, notebook):
        if decides is not None and notebook not in decides.get(p, ()):
            return NOT_RERUN
        return found[p].get(number, NOT_MEASURED)

    return [{"number": number, "paper": paper, "notebook": notebook,
             "profiles": {p: cell(p, number, notebook) for p in profiles}}
            for number, (paper, notebook) in PAPER_CLAIMS.items()]


def _claims_of(folder: Path, profile: str) -> dict[int, dict]:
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
            entry.setdefault("verdict", _legacy_verdict(claim))
            out[number] = {**entry, "budget": doc.get("budget"), "trial_s": doc.get("trial_s"),
                           "git_commits": doc.get("provenance", {}).get("git_commits"),
                           "figure": f"data/figures/{profile}/{FIGURES[number]}.png" if number in FIGURES else None}
    return out


def _legacy_verdict(claim: dict) -> str:
    """The verdict of a summary written before verdicts had intervals (``holds`` true/false)."""
    return {True: "holds", False: "fails"}.get(claim.get("holds"), NOT_MEASURED_VERDICT)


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


def write_claims(root: Path, budget: str | None = None, decides: dict | None = None) -> Path:
    """``<root>/claims.json`` from ``<root>/results`` (rewritten only when its content changes); ``decides``
    as in :func:`collect_claims`."""
    from hexlib.experiments.common import save_json_if_changed

    found = machines(Path(root) / "results")
    return save_json_if_changed(Path(root) / "claims.json", {
        "profiles": list(PROFILES), "budget": budget, "machine": found[0] if len(found) == 1 else found,
        "claims": collect_claims(Path(root) / "results", decides=decides)})


def verdict_of(cell: dict) -> str:
    """A claims.json cell's verdict (files written before verdicts had intervals carry ``holds``)."""
    return cell.get("verdict") or _legacy_verdict(cell)


def number_text(cell: dict) -> str:
    """``0.93 [0.88, 1.02]``: a cell's deciding statistic and interval in display units ("" when not measured)."""
    return statistic_text(cell.get("statistic"), cell.get("interval"), cell.get("unit", ""))


MARKS = {"holds": "✅ holds", "fails": "❌ fails", "undecided": "❔ undecided", NOT_MEASURED_VERDICT: "– not measured"}


def verdict_grid(claims: list[dict], decisive: list[dict] | None = None) -> str:
    """The claims as a Markdown grid: claim × profile, each cell the verdict with its deciding number and
    interval (the README's grid; ``python -m hexlib.report`` prints it).

    Args:
        claims: as :func:`collect_claims` (the paper budget's).
        decisive: the same at the ``decisive`` budget, or None: then each profile gets a second column with
            the verdict there, where that budget reran the claim ("–" where it did not).
    """
    names = list(claims[0]["profiles"]) if claims else []
    more = {c["number"]: c["profiles"] for c in decisive or []}
    head = [f"`{n}`" + (f" | `{n}`, decisive" if decisive is not None else "") for n in names]
    lines = ["| # | the paper claims | " + " | ".join(head) + " |",
             "|---|---|" + "---|" * (len(names) * (2 if decisive is not None else 1))]
    for c in claims:
        cells = []
        for n in names:
            cells.append(_cell(c["profiles"][n]))
            if decisive is not None:
                other = more.get(c["number"], {}).get(n)
                cells.append("–" if other is None or verdict_of(other) == NOT_MEASURED_VERDICT else _cell(other))
        lines.append(f"| {c['number']} | {c['paper']} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def _cell(cell: dict) -> str:
    number = number_text(cell)
    return f"{MARKS[verdict_of(cell)]}" + (f" {number}" if number else "")


def claims_markdown(claims: list[dict]) -> str:
    """Every claim in full, per profile: the verdict, the deciding test with its rule, interval and method,
    and the measured text (Markdown; docs/reproduction.md holds it)."""
    names = list(claims[0]["profiles"]) if claims else []
    lines = []
    for c in claims:
        lines += [f"**{c['number']}. {c['paper']}**", ""]
        for n in names:
            cell = c["profiles"][n]
            v = verdict_of(cell)
            if v == NOT_MEASURED_VERDICT:
                lines.append(f"- `{n}`: not measured")
                continue
            rule = f"{cell.get('statistic_name', '')}: {number_text(cell)}, rule {cell.get('threshold', '')}"
            how = f"n = {cell.get('n')}, {cell.get('interval_method', '')}"
            lines.append(f"- `{n}` ({cell.get('trial_s')} s trials): **{v}**. Decided by {rule} ({how}). "
                         f"{cell['measured']}".replace("|", chr(92) + "|"))
        lines.append("")
    return "\n".join(lines).rstrip() + "\n"


def compare(claims: dict, other: dict) -> tuple[str, int]:
    """Judge a recompute: per claim and profile both verdicts, and whether each statistic lies inside the
    other's interval.

    Returns:
        (the table as text, 1 if a decided verdict contradicts the other's decided verdict, else 0).
    """
    mine = {c["number"]: c["profiles"] for c in claims["claims"]}
    theirs = {c["number"]: c["profiles"] for c in other["claims"]}
    lines = [f"{'claim':5s} {'profile':8s} {'this':10s} {'other':10s} {'this value [interval]':34s} "
             f"{'other value [interval]':34s} this in other's / other in this", ]
    contradictions = 0
    for n in sorted(set(mine) & set(theirs)):
        for p in [p for p in mine[n] if p in theirs[n]]:
            a, b = mine[n][p], theirs[n][p]
            va, vb = verdict_of(a), verdict_of(b)
            decided = {"holds", "fails"}
            clash = va in decided and vb in decided and va != vb
            contradictions += clash
            inside = f"{_inside(a, b)} / {_inside(b, a)}"
            lengths = (f"   TRIALS DIFFER ({a.get('trial_s')} s / {b.get('trial_s')} s)"
                       if a.get("trial_s") != b.get("trial_s") else "")
            lines.append(f"{n:<5d} {p:8s} {va:10s} {vb:10s} {number_text(a):34s} {number_text(b):34s} {inside}"
                         + ("   CONTRADICTS" if clash else "") + lengths)
    verdict = (f"{contradictions} decided verdict(s) contradict" if contradictions
               else "no decided verdict contradicts the other's")
    return "\n".join(lines + [verdict]), int(contradictions > 0)


def _inside(a: dict, b: dict) -> str:
    """Whether ``a``'s statistic lies inside ``b``'s interval for the same statistic — ``b``'s deciding one, or
    else the test of ``b`` with that name (a claim of several tests may be decided by another test in each
    realisation): "yes", "no" or "–" (no number, no interval, or no such test in ``b``)."""
    stat, name = a.get("statistic"), a.get("statistic_name")
    same = b if b.get("statistic_name") == name else next((t for t in b.get("criteria") or [] if t.get("name") == name), {})
    lo, hi = same.get("interval") or [None, None]
    if stat is None or lo is None or hi is None:
        return "–"
    return "yes" if lo <= stat <= hi else "no"


#: What docs/reproduction.md says while data/recompute/ holds no second realisation of this code.
NO_RECOMPUTE = "No second realisation of this code is committed yet (`data/recompute/` is empty)."
#: What it says while data/recompute/ holds a realisation computed by other experiment code (its summaries'
#: code fingerprints differ from data/results/'s): the comparison would judge two different experiments.
STALE_RECOMPUTE = ("`data/recompute/` holds a realisation of other code (commit {commit}; the code fingerprint differs "
                   "in {n} of {m} experiments: {which}); the comparison is withheld until it is recomputed at this code.")


def _summaries(root: Path) -> dict[str, Path]:
    """``profile/notebook`` → its summary.json under ``root/results``."""
    return {s.parent.relative_to(root / "results").as_posix(): s for s in (root / "results").glob("*/*/summary.json")}


def _provenance(summary: Path) -> dict:
    return load_json(summary).get("provenance", {})


def stale_realisation(data: Path) -> list[str]:
    """The ``profile/notebook`` summaries of ``data/recompute/results`` computed by other code than
    ``data/results``'s (their provenance's code fingerprints differ, or one of the pair is missing)."""
    mine, theirs = _summaries(Path(data)), _summaries(Path(data) / "recompute")
    return sorted(k for k in mine.keys() | theirs.keys() if k not in mine or k not in theirs
                  or _provenance(mine[k]).get("code") != _provenance(theirs[k]).get("code"))


#: What it says while the decisive budget has not been run at this code.
NO_DECISIVE = ("Not run at this code yet: `make reproduce BUDGET=decisive ARGS='--profile all'` reruns the "
               "notebooks of the claims above that are undecided.")


def _compare_block(data: Path) -> str:
    stale = stale_realisation(data)
    if not stale:
        return f"```\n{compare(load_json(data / 'claims.json'), load_json(data / 'recompute' / 'claims.json'))[0]}\n```"
    theirs = _summaries(data / "recompute")
    commits = sorted({c for s in theirs.values() for c in _provenance(s).get("git_commits", [])})
    return STALE_RECOMPUTE.format(commit=", ".join(c[:7] for c in commits) or "unknown", n=len(stale),
                                  m=len(_summaries(data).keys() | theirs.keys()), which=", ".join(stale))


def decisive_run(decisive: list[dict]) -> list[dict]:
    """The claims the decisive budget reran (those measured under some profile)."""
    return [c for c in decisive if any(verdict_of(p) != NOT_MEASURED_VERDICT for p in c["profiles"].values())]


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
              ("docs/reproduction.md", "compare"): _compare_block(data) if recompute.exists() else NO_RECOMPUTE}
    ablation = data / "ablation" / "results" / "08_what_the_claims_depend_on" / "summary.json"
    if ablation.exists():
        blocks[("README.md", "trials")] = trial_lengths_markdown(load_json(ablation))
    return {k: v.strip("\n") for k, v in blocks.items()}


#: The module each notebook's tasks live in: the code its results are keyed on (``provenance.code``).
TASK_MODULES = {"01_bo_walk": "hexlib.experiments.bo_walk", "02_parego_fronts": "hexlib.experiments.mo_search",
                "03_free_gait": "hexlib.experiments.mo_search", "04_incline_cbo": "hexlib.experiments.incline_cbo",
                "05_curving_cbo": "hexlib.experiments.curving_cbo",
                "06_primitive_model": "hexlib.experiments.primitive_model", "07_maze": "hexlib.experiments.maze"}


#: Notebook 08's part that is the trial lengths alone (the pair of variants of ``PARTS`` that differ in it).
TRIAL_PART = "the authors' trial lengths"
#: The field of ``TrialLengths`` each of notebook 08's experiments walks.
_TRIAL_FIELD = {"01_bo_walk": "walk_s", "02_parego_fronts": "fronts_s", "03_free_gait": "free_s",
                "04_incline_cbo": "incline_s"}


def trial_lengths_markdown(summary: dict) -> str:
    """What the trial lengths alone do to claims 1–5 (notebook 08's summary): per claim, its statistic under the
    pair of variants that differ only in them, each with its verdict and 90% interval, and whether the
    intervals separate (Markdown table)."""
    deps = [d for d in summary.get("dependences", []) if d["part"] == TRIAL_PART]
    if not deps:
        return "Notebook 08's results do not hold the trial-length pair."
    a, b = deps[0]["without"], deps[0]["with"]

    def cell(name: str, claim: int) -> str:
        c = summary["variants"][name]["claims"][str(claim)]
        length = ((summary["variants"][name].get("profile") or {}).get("trials") or {}).get(_TRIAL_FIELD.get(c.get("notebook")))
        return f"{c['verdict']} {c['primary']} ({f'{length:g} s' if length is not None else '?'} trials)"

    lines = [f"| claim | statistic | `{a}` | `{b}` | |", "|---|---|---|---|---|"]
    for d in deps:
        first = summary["variants"][a]["claims"][str(d["claim"])]
        name = ((first.get("criteria") or [{}])[0].get("name")) or first["statistic_name"]  # the primary test's
        lines.append(f"| {d['claim']} | {name} | {cell(a, d['claim'])} | {cell(b, d['claim'])} | "
                     f"{'**intervals apart**' if d['resolved'] else 'intervals overlap'} |")
    return "\n".join(lines)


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
    runs = [(summary.parents[1] / v / nb / "summary.json", TASK_MODULES[nb])
            for v in names for nb in wcd.EXPERIMENTS if nb in TASK_MODULES]
    return names == list(wcd.VARIANTS) and all(_current(path, module) for path, module in runs)


def _experiment_blocks(data: Path) -> dict[tuple[str, str], str]:
    from hexlib.budget import resolve_budget
    from hexlib.experiments import maze
    from hexlib.experiments import what_the_claims_depend_on as wcd

    out = {}
    paper = resolve_budget("paper")
    if all(_current(data / "results" / p / maze.NAME / "summary.json", maze.__name__) for p in PROFILES):
        parts = []
        for prof in PROFILES:
            r = maze.run(paper, seed=0, profile=prof)
            parts.append(f"**`{prof}`** — {maze.explain(r)}\n\n```\n{maze.stop_table(r)}\n```")
        out[("docs/reproduction.md", "maze")] = "\n\n".join(parts)
    summary = data / "ablation" / "results" / wcd.NAME / "summary.json"
    if ablation_current(data):
        r = wcd.run(paper, seed=0)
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


def main(argv: list[str] | None = None) -> int:
    """``python -m hexlib.report [claims.json] [--compare OTHER] [--full] [--fill-docs]``."""
    import argparse

    from hexlib.experiments.paths import data_dir

    parser = argparse.ArgumentParser(prog="python -m hexlib.report",
                                     description="Print the verdict grid of a claims.json and each claim's deciding "
                                                 "test, or compare it with another recompute.")
    parser.add_argument("claims", nargs="?", default=str(data_dir() / "claims.json"),
                        help="claims file (default: data/claims.json, written by make reproduce)")
    parser.add_argument("--compare", metavar="OTHER", default=None,
                        help="another claims.json (e.g. data/recompute/claims.json): print both verdicts and whether "
                             "each value lies in the other's interval; exit 1 if two decided verdicts disagree")
    parser.add_argument("--full", action="store_true", help="every claim in full (the measured texts)")
    parser.add_argument("--fill-docs", action="store_true",
                        help="rewrite the generated blocks of README.md and docs/reproduction.md from data/ "
                             "(after a recompute)")
    args = parser.parse_args(argv)
    if args.fill_docs:
        repo = data_dir().parent
        changed = fill_docs(repo)
        print("\n".join(f"rewrote {c}" for c in changed) or "every generated block already says what data/ says")
        return 0
    try:
        doc = load_json(args.claims)
        claims = doc["claims"]
        other = load_json(args.compare) if args.compare else None
    except (ResultFileError, KeyError, TypeError) as err:
        parser.exit(2, f"{parser.prog}: error: {' '.join(str(err).split())}\n")
    if other is not None:
        text, status = compare(doc, other)
        print(f"{args.claims} (this) against {args.compare} (other)\n{text}")
        return status
    print(verdict_grid(claims))
    print()
    print(claims_markdown(claims) if args.full else _deciding(claims))
    return 0


def _deciding(claims: list[dict]) -> str:
    lines = []
    for c in claims:
        for p, cell in c["profiles"].items():
            if verdict_of(cell) != NOT_MEASURED_VERDICT:
                lines.append(f"{c['number']} {p:8s} {verdict_of(cell):10s} {cell.get('statistic_name', '')}: "
                             f"{number_text(cell)}, rule {cell.get('threshold', '')}; n = {cell.get('n')}")
    return "\n".join(lines)


if __name__ == "__main__":
    sys.exit(main())
