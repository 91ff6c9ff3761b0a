"""Shared by experiments 2 and 3: ParEGO on (speed ↑, motor energy ↓) for one gait.

A task runs ParEGO (Knowles 2006) on the two objectives [−speed, energy] and records every
evaluation's metrics, so fronts can be recomputed for any speed definition afterwards.
"""
from __future__ import annotations

import numpy as np

from hexlib.bo import ParEGO, pareto_front
from hexlib.experiments.objectives import SPEEDS
from hexlib.experiments.tasks import resumable_loop
from hexlib.gaits import PHASE_DIMS, param_bounds
from hexlib.sim import evaluate

FIELDS = ("speed_m_s", "dy_m", "dx_m", "heading_change_rad", "energy_j", "authors_energy_j", "diverged")
PAREGO_MODEL = "scalarized"


def parego_task(config: dict, seed: int, checkpoint, profile) -> dict:
    """ParEGO for ``config["iters"]`` evaluations of ``config["gait"]``; speed defined by ``config["speed"]``
    (:data:`~hexlib.experiments.objectives.SPEEDS`), the energy by ``config["energy"]`` (a Trial field)."""
    T = config["trial_s"]

    def step(opt, i):
        x = opt.ask()
        t = evaluate(config["gait"], x, duration=T, profile=profile)
        row = {f: getattr(t, f) for f in FIELDS}
        speed = float(SPEEDS[config["speed"]]({k: np.asarray(v) for k, v in row.items()}, T))
        opt.tell(x, [-speed, getattr(t, config["energy"])])
        return {"X": x, **row}

    # The authors' optimiser (moo.py, discovery.py): opto.PAREGO, Knowles's ParEGO with EI on one GP of the
    # scalarised objective (also ~8x cheaper per iteration than the per-objective model), his lattice of
    # weights and his normalisation by the observed ranges — not hexlib's defaults (Sobol weights, the
    # front's nadir), which do better on interior fronts (see hexlib.bo.parego).
    # X and the free gait's leg phases are phases: periodic to the optimiser.
    make = lambda: ParEGO(param_bounds(config["gait"]), n_objectives=2, n_initial=config["n_initial"],  # noqa: E731
                          seed=seed, model=PAREGO_MODEL, weights="lattice", normalize="range",
                          periodic=PHASE_DIMS[config["gait"]])
    return resumable_loop(make, step, config["iters"], checkpoint)[0]


def front(speed: np.ndarray, energy: np.ndarray) -> np.ndarray:
    """Indices of the non-dominated evaluations (max speed, min energy), sorted by speed; one per point."""
    idx = np.flatnonzero(pareto_front(np.column_stack([-speed, energy])))
    _, first = np.unique(np.column_stack([speed[idx], energy[idx]]), axis=0, return_index=True)
    idx = idx[np.sort(first)]
    return idx[np.argsort(speed[idx], kind="stable")]


def energy_to_reach(speed: np.ndarray, energy: np.ndarray, levels: np.ndarray) -> np.ndarray:
    """(L,) least energy of any evaluation at least as fast as each level (inf where none is)."""
    order = np.argsort(-speed)
    cummin = np.minimum.accumulate(energy[order])
    reached = np.searchsorted(-speed[order], -levels, side="right")  # count with speed >= level
    out = np.full(len(levels), np.inf)
    ok = reached > 0
    out[ok] = cummin[reached[ok] - 1]
    return out
