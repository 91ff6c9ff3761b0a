"""The claims as Markdown: the verdict grid, every claim in full, and notebook 08's trial-length table."""
from __future__ import annotations

from hexlib.claims_file import markdown_mark, measured, number_text, verdict_of
from hexlib.experiments.registry import REGISTRY


def verdict_grid(claims: list[dict], decisive: list[dict] | None = None) -> str:
    """The claims as a Markdown grid: claim × profile, each cell the verdict with its deciding number and
    interval (the README's grid; ``python -m hexlib.report`` prints it).

    Args:
        claims: as :func:`hexlib.report.collect.collect_claims` (the paper budget's).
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
                cells.append("–" if other is None or not measured(other) else _cell(other))
        lines.append(f"| {c['number']} | {c['paper']} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def _cell(cell: dict) -> str:
    number = number_text(cell)
    return markdown_mark(cell) + (f" {number}" if number else "")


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
            if not measured(cell):
                lines.append(f"- `{n}`: not measured")
                continue
            rule = f"{cell.get('statistic_name', '')}: {number_text(cell)}, rule {cell.get('threshold', '')}"
            how = f"n = {cell.get('n')}, {cell.get('interval_method', '')}"
            lines.append(f"- `{n}` ({cell.get('trial_s')} s trials): **{v}**. Decided by {rule} ({how}). "
                         f"{cell['measured']}".replace("|", chr(92) + "|"))
        lines.append("")
    return "\n".join(lines).rstrip() + "\n"


#: Notebook 08's part that is the trial lengths alone (the pair of variants of ``PARTS`` that differ in it).
TRIAL_PART = "the authors' trial lengths"
#: Notebook 08's part that is the body alone (``authors-micro`` → ``authors``).
BODY_PART = "the scene robot's body"


def part_markdown(summary: dict, part: str) -> str:
    """What one part of the simulator alone does to claims 1–5 (notebook 08's summary): per claim, its statistic
    under the pair of variants that differ only in ``part``, each with its verdict, 90% interval and trial
    length, and whether the intervals separate (Markdown table)."""
    deps = [d for d in summary.get("dependences", []) if d["part"] == part]
    if not deps:
        return f"Notebook 08's results do not hold the pair of variants that differ in {part} alone."
    a, b = deps[0]["without"], deps[0]["with"]

    def cell(name: str, claim: int) -> str:
        c = summary["variants"][name]["claims"][str(claim)]
        field = REGISTRY[c["notebook"]].trial if c.get("notebook") in REGISTRY else None
        length = ((summary["variants"][name].get("profile") or {}).get("trials") or {}).get(field)
        return f"{c['verdict']} {c['primary']} ({f'{length:g} s' if length is not None else '?'} trials)"

    lines = [f"| claim | statistic | `{a}` | `{b}` | |", "|---|---|---|---|---|"]
    for d in deps:
        first = summary["variants"][a]["claims"][str(d["claim"])]
        name = ((first.get("criteria") or [{}])[0].get("name")) or first["statistic_name"]  # the primary test's
        lines.append(f"| {d['claim']} | {name} | {cell(a, d['claim'])} | {cell(b, d['claim'])} | "
                     f"{'**intervals apart**' if d['resolved'] else 'intervals overlap'} |")
    return "\n".join(lines)


def trial_lengths_markdown(summary: dict) -> str:
    """What the trial lengths alone do to claims 1–5: :func:`part_markdown` of :data:`TRIAL_PART`."""
    return part_markdown(summary, TRIAL_PART)


def body_markdown(summary: dict) -> str:
    """What the scene robot's body alone does to claims 1–5: :func:`part_markdown` of :data:`BODY_PART`."""
    return part_markdown(summary, BODY_PART)




def deciding(claims: list[dict]) -> str:
    """Each measured claim's deciding test, one line per claim and profile."""
    lines = []
    for c in claims:
        for p, cell in c["profiles"].items():
            if measured(cell):
                lines.append(f"{c['number']} {p:8s} {verdict_of(cell):10s} {cell.get('statistic_name', '')}: "
                             f"{number_text(cell)}, rule {cell.get('threshold', '')}; n = {cell.get('n')}")
    return "\n".join(lines)
