"""Notebook 08: which of the paper's findings belong to the robot, and which to the authors' simulator.

The ``authors`` profile differs from the ``robot`` profile in the body — the authors' V-REP scene robot
against the real micro robot (:mod:`hexlib.robot.bodies`) — and in five parts of the command path: the
20 Hz hold, V-REP's joint law, the authors' ``encode()`` mapping, R as command multipliers and the authors'
objectives (:mod:`hexlib.experiments.objectives`); both differ from hexlib 0.1 in the contact that holds the
micro robot on a slope. This ablation switches the parts on one at a time, from hexlib 0.1's robot to the
authors' experiment, and reruns experiments 01–04 under each variant at a stated budget
(:data:`hexlib.budget.ABLATION` for the paper budget). Every variant walks the micro body and the paper's 1 s
trials, as ``robot`` does, except the last two: ``authors-micro`` adds the authors' trial lengths, and
``authors`` their scene robot; so each part is measured on one body at one trial length, and the lengths and
the body as parts of their own:

==========================  ==================================================================
variant                     what it is
==========================  ==================================================================
``robot-0.1``               the physical-robot profile with hexlib 0.1's contact (everything off)
``robot``                   + the slope fix (the ``robot`` profile)
``robot+hold``              + the 20 Hz CPG update with held commands
``robot+joint-law``         + V-REP's joint law (50 ms lag, 12.5 strokes/s)
``robot+encode``            + the authors' ``encode()`` quadrant mapping
``authors-1s``              all of them, R as multipliers and the authors' objectives: the authors' loop on the
                            micro body at the paper's 1 s trials
``authors-R-amplitudes``    ``authors-1s`` with R as oscillator amplitudes instead of multipliers
``authors-0.1-contact``     ``authors-1s`` with hexlib 0.1's contact (no slope fix)
``authors-micro``           ``authors-1s`` with the trial lengths of the authors' code (20 s, 5 s): their loop
                            on the micro body (hexlib's ``authors`` profile before the scene robot)
``authors``                 ``authors-micro`` on the authors' scene robot: the ``authors`` profile
==========================  ==================================================================

R as multipliers is not switched on alone: with the robot's saturated mapping, which is symmetric
about the neutral pose, it gives exactly the robot's commands once the CPG is phase-locked (tested);
it matters only with ``encode()``, whose commands scale about the rest pose — hence the
``authors-R-amplitudes`` variant. For each variant: speed against ω per gait, and the verdicts of
claims 1–5 with their intervals (:mod:`hexlib.experiments.claims`).

A part *changes* a claim only where the intervals of the claim's primary statistic (its first test)
under the two variants that differ in that part do not overlap; otherwise the comparison is not resolved
at this budget (:func:`dependences`). The notebook and the README state only what that says.
"""
from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass

import matplotlib.pyplot as plt
import numpy as np

from hexlib import progress
from hexlib.budget import ablation_budget
from hexlib.experiments import bo_walk, free_gait, incline_cbo, parego_fronts, robot_and_cpg
from hexlib.experiments.claims import PAPER_CLAIMS, Claim, statistic_text
from hexlib.experiments.common import save_json_if_changed
from hexlib.experiments.context import Provenance, RunContext
from hexlib.experiments.parego_fronts import crossover
from hexlib.experiments.registry import REGISTRY
from hexlib.gaits import NAMED_GAITS
from hexlib.profiles import AUTHORS, AUTHORS_1S, AUTHORS_MICRO, LEGACY_CONTACT, ROBOT, JointLaw, Profile

EXPERIMENT = REGISTRY.of_module(__name__)
NAME = EXPERIMENT.name
#: The variants, in the order the parts are switched on (module docstring).
VARIANTS: dict[str, Profile] = {
    "robot-0.1": ROBOT.replace(name="robot-0.1", contact=LEGACY_CONTACT),
    "robot": ROBOT,
    "robot+hold": ROBOT.replace(name="robot+hold", cpg_dt_s=AUTHORS.cpg_dt_s, hold=True),
    "robot+joint-law": ROBOT.replace(name="robot+joint-law", joint_law=JointLaw()),
    "robot+encode": ROBOT.replace(name="robot+encode", mapping="encode"),
    "authors-1s": AUTHORS_1S,
    "authors-R-amplitudes": AUTHORS_1S.replace(name="authors-R-amplitudes", amplitude="cpg"),
    "authors-0.1-contact": AUTHORS_1S.replace(name="authors-0.1-contact", contact=LEGACY_CONTACT),
    "authors-micro": AUTHORS_MICRO,
    "authors": AUTHORS,
}
#: The parts of the simulator, each as the pair of variants that differ in it alone: (without, with).
PARTS = {
    "the slope fix": ("robot-0.1", "robot"),
    "the 20 Hz hold": ("robot", "robot+hold"),
    "V-REP's joint law": ("robot", "robot+joint-law"),
    "encode()": ("robot", "robot+encode"),
    "R as multipliers": ("authors-R-amplitudes", "authors-1s"),
    "the slope fix, under the authors' loop": ("authors-0.1-contact", "authors-1s"),
    "the authors' trial lengths": ("authors-1s", "authors-micro"),
    "the scene robot's body": ("authors-micro", "authors"),
    "the whole authors' loop": ("robot", "authors-1s"),
}
#: The experiments each variant reruns (the registry's: what this notebook reads), and the claims they decide.
EXPERIMENTS = [REGISTRY[name] for name in EXPERIMENT.reads]
CLAIMS = tuple(c for e in EXPERIMENTS for c in e.claims)


@dataclass(frozen=True)
class VariantResult:
    """One variant: its landscapes and the claims measured under it.

    Attributes:
        name: the variant's name.
        landscapes: one per named gait (:class:`~hexlib.experiments.robot_and_cpg.Landscape`).
        claims: claim number → the :class:`~hexlib.experiments.common.Claim`.
        values: claim number → a short measured value for the table.
    """

    name: str
    landscapes: list
    claims: dict
    values: dict


@dataclass(frozen=True)
class AblationResult:
    """Every variant of the ablation.

    Attributes:
        variants: name → :class:`VariantResult`, in :data:`VARIANTS` order.
        provenance: what ran it (the ablation budget, the seed, wall time; its profile is "variants").
    """

    variants: dict
    provenance: Provenance

    def table(self) -> dict[int, dict[str, tuple[str, str]]]:
        """claim → variant → (verdict, short measured value with the primary statistic's interval)."""
        return {c: {v: (r.claims[c].verdict, f"{r.values[c]}; {_primary_text(r.claims[c])}") for v, r in self.variants.items()}
                for c in CLAIMS}


def _primary_text(claim: Claim) -> str:
    """The primary statistic and its interval in display units (claim 5's in mm/s; "–" for one the data do not
    have, such as claim 3's crossover where there is none), as the claims files write them."""
    t = claim.criteria[0]
    if all(np.isfinite(t.interval)):
        return statistic_text(t.statistic, t.interval, t.unit)
    return f"{statistic_text(t.statistic, None, t.unit)}, no interval (n = {t.n})"


def dependences(result: AblationResult) -> list[dict]:
    """For every part of :data:`PARTS` present and every claim: whether switching that part on moves the claim's
    primary statistic beyond the noise of the repetitions.

    Returns:
        [{"part", "claim", "without", "with", "statistic": (without, with), "interval": (without, with),
        "resolved": the two intervals do not overlap, "verdicts": (without, with)}].
    """
    out = []
    for part, (a, b) in PARTS.items():
        if a not in result.variants or b not in result.variants:
            continue
        for c in CLAIMS:
            ta, tb = result.variants[a].claims[c].criteria[0], result.variants[b].claims[c].criteria[0]
            finite = all(np.isfinite(v) for v in (*ta.interval, *tb.interval))
            apart = finite and (ta.interval[1] < tb.interval[0] or tb.interval[1] < ta.interval[0])
            out.append({"part": part, "claim": c, "without": a, "with": b, "unit": ta.unit,
                        "statistic": (ta.statistic, tb.statistic),
                        "interval": (ta.interval, tb.interval), "resolved": bool(apart),
                        "verdicts": (result.variants[a].claims[c].verdict, result.variants[b].claims[c].verdict)})
    return out


def findings_markdown(result: AblationResult) -> str:
    """What the ablation can say, claim by claim: the parts whose intervals separate, and that the others are
    not resolved at this budget (Markdown bullets; the notebook and the README show exactly this)."""
    lines = []
    deps = dependences(result)
    for c in CLAIMS:
        name = result.variants[next(iter(result.variants))].claims[c].criteria[0].name
        moved = [d for d in deps if d["claim"] == c and d["resolved"]]
        rest = [d["part"] for d in deps if d["claim"] == c and not d["resolved"]]
        said = "; ".join(f"{d['part']} moves it from {_interval(d, 0)} (`{d['without']}`) to {_interval(d, 1)} (`{d['with']}`)"
                         for d in moved)
        lines.append(f"- **Claim {c}** ({name}): " + (said + ". " if said else "no part separates the intervals. ")
                     + (f"Not resolved at this budget: {', '.join(rest)}." if rest else ""))
    return "\n".join(lines)


def _interval(dep: dict, k: int) -> str:
    return statistic_text(dep["statistic"][k], dep["interval"][k], dep["unit"])


def results_root(ctx: RunContext) -> RunContext:
    """The run of the experiments notebook 08 reruns: ``ctx`` at :func:`~hexlib.budget.ablation_budget` of its budget
    (``data/ablation/`` for the paper budget, so they never mix with the curriculum's own)."""
    return ctx.with_budget(ablation_budget(ctx.budget))


def run(ctx: RunContext, variants: dict[str, Profile] | None = None) -> AblationResult:
    """Run (or load) experiments 00–04 under every variant at :func:`~hexlib.budget.ablation_budget`.

    Results go to ``<root>/results/<variant>/`` with the root of that budget (:func:`results_root`), and the
    table to ``<root>/results/08_what_the_claims_depend_on/summary.json``.
    """
    base = results_root(ctx)
    start = time.perf_counter()
    out = {}
    with progress.grouped(EXPERIMENT.number):  # 8 variants x 11 experiment runs: one bar (see progress.grouped)
        for name, prof in (variants or VARIANTS).items():
            run = base.with_profile(prof)
            with progress.grouped(name):
                walk = bo_walk.run(run.of(bo_walk.EXPERIMENT))
                fronts = parego_fronts.run(run.of(parego_fronts.EXPERIMENT))
                free = free_gait.run(run.of(free_gait.EXPERIMENT))
                incline = incline_cbo.run(run.of(incline_cbo.EXPERIMENT))
                landscapes = robot_and_cpg.landscapes(run.of(robot_and_cpg.EXPERIMENT), profiles=(prof,))
            claims = {c.number: c for c in bo_walk.claims(walk) + parego_fronts.claims(fronts)
                      + free_gait.claims(free) + incline_cbo.claims(incline)}
            out[name] = VariantResult(name, landscapes, claims, _values(walk, fronts, free, incline))
    result = AblationResult(out, dataclasses.replace(base.provenance(start), profile="variants"))
    save_json_if_changed(base.root / "results" / NAME / "summary.json", summary(result))
    return result


def _values(walk, fronts, free, incline) -> dict[int, str]:
    """Short measured values of claims 1–5, for the table."""
    bo = walk.best_so_far("bo")
    learned = [g for k, g in enumerate(walk.gaits) if np.median(bo[k, :, -1]) >= (1 - bo_walk.LEARNED_WITHIN) * bo[k].max()
               and np.median(bo[k, :, -1]) >= (1 + bo_walk.BEATS_RANDOM_BY) * np.median(walk.best_so_far("random")[k, :, -1])]
    medians = np.median(walk.final_best(), axis=1)
    top = " > ".join(f"{g} {1e3 * medians[walk.gaits.index(g)]:.1f}" for g in walk.median_ranking()[:2])
    c = crossover(*fronts.dominance())
    cross = "no crossover" if c is None or not c.exists else (
        f"crossover at {100 * c.ratio:.0f}% of {1e3 * c.top_m_s:.1f} mm/s; tripod {100 * c.low_share:.0f}% below, ripple "
        f"{100 * c.high_share:.0f}% above")
    free_med = float(np.median(free.rep_fastest()))
    g = max(free.named_reps, key=lambda k: np.median(free.named_reps[k]))
    named_med = float(np.median(free.named_reps[g]))
    gain = free_med / named_med - 1 if named_med > 0 else np.inf
    inter, extra = incline_cbo.compared_angles(incline)

    def speeds(angles):  # the median recommendation against BO alone's median best (mm/s)
        k = {a: list(incline.angles_deg).index(a) for a in angles}
        return ", ".join(f"{a:g}° {1e3 * np.median(incline.rec_objective[:, k[a]]):.1f} vs "
                         f"{1e3 * np.median(incline_cbo.bo_rep_best(incline, a)):.1f}" for a in angles) or "not measured"
    inside, outside = speeds(inter), speeds(extra)
    reach = {a: incline.evaluations_to_reach(a)[1] for a in incline_cbo.TRANSFER_ANGLES_DEG}
    transfer = "; ".join(f"{a:g}°: cBO {n['cBO (warm start)'] or 'never'} vs BO {n['BO (scratch)'] or 'never'}"
                         for a, n in reach.items())
    return {1: f"{len(learned)}/{len(walk.gaits)} gaits learned", 2: f"median best {top} mm/s", 3: cross,
            4: f"free {1e3 * free_med:.1f} vs {g} {1e3 * named_med:.1f} mm/s ({100 * gain:+.0f}%)",
            5: f"recommendation vs BO alone (mm/s): between the training inclines {inside}; outside {outside}; "
               f"evaluations to 90%: {transfer}"}


def summary(result: AblationResult) -> dict:
    """The table, per variant, with each claim's verdict, interval and full measured text, and the dependences."""
    return {"experiment": NAME, "budget": result.provenance.budget, "seed": result.provenance.seed,
            "variants": {name: {"profile": VARIANTS[name].as_dict() if name in VARIANTS else None,
                                "best_omega_rad_s": {r.gait: r.best_omega for r in v.landscapes},
                                "claims": {str(c): {"value": v.values[c], "primary": _primary_text(v.claims[c]),
                                                    **v.claims[c].as_dict()} for c in CLAIMS}}
                         for name, v in result.variants.items()},
            "dependences": [{**d, "statistic": list(d["statistic"]), "interval": [list(i) for i in d["interval"]],
                             "verdicts": list(d["verdicts"])} for d in dependences(result)],
            "findings": findings_markdown(result)}


MARKS = {"holds": "**holds**", "fails": "fails", "undecided": "*undecided*"}


def table_markdown(result: AblationResult) -> str:
    """claim × variant → the verdict, with the measured value and the primary statistic's interval (Markdown)."""
    names = list(result.variants)
    lines = ["| claim | " + " | ".join(f"`{n}`" for n in names) + " |", "|---|" + "---|" * len(names)]
    for c, row in result.table().items():
        cells = [f"{MARKS[verdict]} — {value}" for verdict, value in (row[n] for n in names)]
        lines.append(f"| {c} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def table_text(result: AblationResult) -> str:
    """The table as plain text, one block per claim."""
    lines = []
    for c, row in result.table().items():
        lines.append(f"Claim {c}: {PAPER_CLAIMS[c]}")
        lines += [f"  {name:22s} {verdict:9s} {value}" for name, (verdict, value) in row.items()]
    return "\n".join(lines)


def plot_landscapes(result: AblationResult):
    """Speed against ω per gait, one line per variant."""
    fig, axes = plt.subplots(1, len(NAMED_GAITS), figsize=(3.4 * len(NAMED_GAITS), 3.6), sharey=True)
    for k, (name, v) in enumerate(result.variants.items()):
        style = "-" if name.startswith("authors") else "--"
        for ax, r in zip(axes, v.landscapes):
            ax.plot(r.omega_rad_s, 1e3 * r.speed_omega_m_s, style, color=f"C{k}", lw=1.2, label=name)
    for ax, g in zip(axes, NAMED_GAITS):
        ax.set_title(g)
        ax.set_xlabel("ω (rad/s); X default, R = 1")
        ax.axhline(0, color="k", lw=0.5)
        ax.grid(alpha=0.3)
    lengths = sorted({r.trial_s for v in result.variants.values() for r in v.landscapes})
    axes[0].set_ylabel(f"speed (mm/s; {' or '.join(f'{T:g} s' for T in lengths)} trials)")
    axes[-1].legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0))
    fig.tight_layout()
    return fig
