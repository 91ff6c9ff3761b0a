"""Notebook 08: which of the paper's findings belong to the robot, and which to the authors' simulator.

The ``authors`` profile differs from the ``robot`` profile in four parts of the command path — the
20 Hz hold, V-REP's joint law, the authors' ``encode()`` mapping and R as command multipliers — and
both differ from hexlib 0.1 in the contact that holds a robot on a slope. This ablation switches the
parts on one at a time, from hexlib 0.1's robot to the authors' experiment, and reruns experiments
01–04 under each variant at a stated budget (:data:`hexlib.budget.ABLATION` for the paper budget):

==========================  ==================================================================
variant                     what it is
==========================  ==================================================================
``robot-0.1``               the physical-robot profile with hexlib 0.1's contact (everything off)
``robot``                   + the slope fix (the ``robot`` profile)
``robot+hold``              + the 20 Hz CPG update with held commands
``robot+joint-law``         + V-REP's joint law (50 ms lag, 12.5 strokes/s)
``robot+encode``            + the authors' ``encode()`` quadrant mapping
``authors``                 all of them, and R as multipliers (the ``authors`` profile)
``authors-R-amplitudes``    ``authors`` with R as oscillator amplitudes instead of multipliers
``authors-0.1-contact``     ``authors`` with hexlib 0.1's contact (no slope fix)
==========================  ==================================================================

R as multipliers is not switched on alone: with the robot's saturated mapping, which is symmetric
about the neutral pose, it gives exactly the robot's commands once the CPG is phase-locked (tested);
it matters only with ``encode()``, whose commands scale about the rest pose — hence the
``authors-R-amplitudes`` variant. For each variant: speed against ω per gait, and the verdicts of
claims 1–5 with their measured values.
"""
from __future__ import annotations

import time
from dataclasses import dataclass

import matplotlib.pyplot as plt
import numpy as np

from hexlib import progress
from hexlib.budget import Budget, ablation_budget
from hexlib.experiments import bo_walk, free_gait, incline_cbo, parego_fronts, robot_and_cpg
from hexlib.experiments.common import Claim, output_root, save_json_if_changed
from hexlib.experiments.parego_fronts import crossover
from hexlib.gaits import NAMED_GAITS
from hexlib.profiles import AUTHORS, LEGACY_CONTACT, ROBOT, JointLaw, Profile

NAME = "08_what_the_claims_depend_on"
#: The variants, in the order the parts are switched on (module docstring).
VARIANTS: dict[str, Profile] = {
    "robot-0.1": ROBOT.replace(name="robot-0.1", contact=LEGACY_CONTACT),
    "robot": ROBOT,
    "robot+hold": ROBOT.replace(name="robot+hold", cpg_dt_s=AUTHORS.cpg_dt_s, hold=True),
    "robot+joint-law": ROBOT.replace(name="robot+joint-law", joint_law=JointLaw()),
    "robot+encode": ROBOT.replace(name="robot+encode", mapping="encode"),
    "authors": AUTHORS,
    "authors-R-amplitudes": AUTHORS.replace(name="authors-R-amplitudes", amplitude="cpg"),
    "authors-0.1-contact": AUTHORS.replace(name="authors-0.1-contact", contact=LEGACY_CONTACT),
}
#: The experiments each variant reruns (their results folders, for ``reproduce --fresh``).
EXPERIMENTS = [robot_and_cpg.NAME, bo_walk.NAME, parego_fronts.NAME, free_gait.NAME, incline_cbo.NAME]
CLAIMS = (1, 2, 3, 4, 5)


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
        budget: the budget the experiments ran at.
        seed, wall_time_s: provenance.
    """

    variants: dict
    budget: str
    seed: int
    wall_time_s: float

    def table(self) -> dict[int, dict[str, tuple[bool, str]]]:
        """claim → variant → (holds, short measured value)."""
        return {c: {v: (r.claims[c].holds, r.values[c]) for v, r in self.variants.items()} for c in CLAIMS}


def run(budget: "str | Budget | None" = None, seed: int = 0, n_jobs: int | None = None, root=None,
        variants: dict[str, Profile] | None = None) -> AblationResult:
    """Run (or load) experiments 00–04 under every variant at :func:`~hexlib.budget.ablation_budget`.

    Results go to ``<root>/results/<variant>/`` with the root of that budget (``data/ablation/`` for
    the paper budget, so they never mix with the curriculum's own), and the table to
    ``<root>/results/08_what_the_claims_depend_on/summary.json``.
    """
    b = ablation_budget(budget)
    start = time.perf_counter()
    out = {}
    with progress.grouped(NAME[:2]):  # 8 variants x 11 experiment runs: one bar (see progress.grouped)
        for name, prof in (variants or VARIANTS).items():
            with progress.grouped(name):
                walk = bo_walk.run(b, seed, n_jobs, root, profile=prof)
                fronts = parego_fronts.run(b, seed, n_jobs, root, profile=prof)
                free = free_gait.run(b, seed, n_jobs, root, profile=prof)
                incline = incline_cbo.run(b, seed, n_jobs, root, profile=prof)
                landscapes = robot_and_cpg.landscapes(b, profiles=(prof,), root=root, n_jobs=n_jobs)
            claims = {c.number: c for c in bo_walk.claims(walk) + parego_fronts.claims(fronts)
                      + free_gait.claims(free) + incline_cbo.claims(incline)}
            out[name] = VariantResult(name, landscapes, claims, _values(walk, fronts, free, incline))
    result = AblationResult(out, b.name, seed, time.perf_counter() - start)
    save_json_if_changed(output_root(b, root) / "results" / NAME / "summary.json", summary(result))
    return result


def _values(walk, fronts, free, incline) -> dict[int, str]:
    """Short measured values of claims 1–5, for the table."""
    bo = walk.best_so_far("bo")
    learned = [g for k, g in enumerate(walk.gaits) if np.median(bo[k, :, -1]) >= (1 - bo_walk.LEARNED_WITHIN) * bo[k].max()
               and np.median(bo[k, :, -1]) >= (1 + bo_walk.BEATS_RANDOM_BY) * np.median(walk.best_so_far("random")[k, :, -1])]
    rank = walk.ranking()
    top = " > ".join(f"{g} {1e3 * walk.best(g)['objective_m_s']:.1f}" for g in rank[:2])
    c = crossover(*fronts.dominance())
    cross = "no crossover" if c is None else (f"crossover at {100 * c.ratio:.0f}% of {1e3 * c.top_m_s:.1f} mm/s; "
                                              f"tripod {100 * c.low_share:.0f}% below, ripple {100 * c.high_share:.0f}% above")
    f, (g, named) = free.fastest(), free.fastest_named()
    gain = f["speed_m_s"] / named["speed_m_s"] - 1 if named["speed_m_s"] > 0 else np.inf
    ratios = incline_cbo._ratios(incline)
    lo, hi = min(incline_cbo.TRAIN_ANGLES_DEG), max(incline_cbo.TRAIN_ANGLES_DEG)
    inside = ", ".join(f"{a:g}° {100 * r:.0f}%" for a, r in sorted(ratios.items()) if lo <= a <= hi) or "not measured"
    outside = ", ".join(f"{a:g}° {100 * r:.0f}%" for a, r in sorted(ratios.items()) if not lo <= a <= hi) or "not measured"
    reach = {a: incline.evaluations_to_reach(a)[1] for a in incline_cbo.TRANSFER_ANGLES_DEG}
    transfer = "; ".join(f"{a:g}°: cBO {n['cBO (warm start)'] or 'never'} vs BO {n['BO (scratch)'] or 'never'}"
                         for a, n in reach.items())
    return {1: f"{len(learned)}/{len(walk.gaits)} gaits learned", 2: f"{top} mm/s", 3: cross,
            4: f"free {1e3 * f['speed_m_s']:.1f} vs {g} {1e3 * named['speed_m_s']:.1f} mm/s ({100 * gain:+.0f}%)",
            5: f"recommendation vs BO alone: between the training inclines {inside}; outside {outside}; "
               f"evaluations to 90%: {transfer}"}


def summary(result: AblationResult) -> dict:
    """The table, per variant, with each claim's full measured text."""
    return {"experiment": NAME, "budget": result.budget, "seed": result.seed,
            "variants": {name: {"profile": VARIANTS[name].as_dict() if name in VARIANTS else None,
                                "best_omega_rad_s": {r.gait: r.best_omega for r in v.landscapes},
                                "claims": {str(c): {"holds": v.claims[c].holds, "value": v.values[c],
                                                    "measured": v.claims[c].measured} for c in CLAIMS}}
                         for name, v in result.variants.items()}}


def table_markdown(result: AblationResult) -> str:
    """claim × variant → holds or not, with the measured value (Markdown)."""
    names = list(result.variants)
    lines = ["| claim | " + " | ".join(f"`{n}`" for n in names) + " |", "|---|" + "---|" * len(names)]
    for c, row in result.table().items():
        cells = [f"{'**yes**' if holds else 'no'} — {value}" for holds, value in (row[n] for n in names)]
        lines.append(f"| {c} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def table_text(result: AblationResult) -> str:
    """The table as plain text, one block per claim."""
    lines = []
    for c, row in result.table().items():
        paper = Claim.of(c, "", False).paper
        lines.append(f"Claim {c}: {paper}")
        lines += [f"  {name:22s} {'holds' if holds else 'no':6s} {value}" for name, (holds, value) in row.items()]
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
    axes[0].set_ylabel("speed (mm/s, 1 s trial)")
    axes[-1].legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0))
    fig.tight_layout()
    return fig
