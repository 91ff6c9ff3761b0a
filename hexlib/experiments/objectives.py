"""The objectives of the experiments, from a trial's metrics (SI units, larger is better).

Defined once here; the experiments store every metric, so any objective can be recomputed from the
saved evaluations. Every speed objective is in m/s — a distance over the trial divided by its length —
so trials of different lengths (:class:`hexlib.profiles.TrialLengths`) compare.

A profile's ``objectives`` say which (:data:`hexlib.profiles.OBJECTIVES`). Walking (01, 02) is the same for
both: the distance with 0.1·|Δy| added to what the authors' code minimises. Where the two differ:

=====================  =====================================  ================================================
                       ``hexlib``                             ``authors`` (their code)
=====================  =====================================  ================================================
free gaits (03)        walking, and 0.01 m/s per rad/s of     walking (``discovery.py``: ``generate_f``'s
                       turning rate (the paper's "curved      ``penalize_offset=True``, nothing for turning)
                       paths are penalised")
uphill (04)            walking                                the distance uphill alone (``incline_obj_f``
                                                              returns ``start[0] - end[0]``)
motor energy (02, 03)  ∫ Σ |τ q̇| dt (J)                       their estimate (:func:`hexlib.sim.authors_energy`)
=====================  =====================================  ================================================
"""
from __future__ import annotations

import numpy as np

#: The original code's light penalty on sideways drift: 0.1 m of forward distance per metre of |Δy|
#: (``objective_functions.py:138–142`` adds 0.1·|Δy| to the distance it minimises); over a trial of T
#: seconds that is 0.1·|Δy| / T in m/s.
DRIFT_PENALTY = 0.1
#: Curved paths (notebook 03): a penalty of 0.01 m/s per rad/s of mean turning rate, |Δψ| / T. A gait that
#: turns by 0.5 rad in a 1 s trial loses 5 mm/s, about half a typical gait's speed, so a fast but circling
#: gait cannot win; as a rate it asks the same of a 20 s trial as of a 1 s one.
TURN_PENALTY_M_S_PER_RAD_S = 0.01


def walking_speed(speed_m_s, dy_m, duration: float):
    """Forward speed with the drift penalty: speed − 0.1 |Δy| / duration (m/s)."""
    return np.asarray(speed_m_s) - DRIFT_PENALTY * np.abs(dy_m) / duration


def trial_walking_speed(trial) -> float:
    """:func:`walking_speed` of one :class:`~hexlib.sim.Trial` (its own duration)."""
    return float(walking_speed(trial.speed_m_s, trial.dy_m, trial.duration_s))


def straight_speed(speed_m_s, dy_m, heading_change_rad, duration: float):
    """:func:`walking_speed` also penalising turning: − 0.01 m/s per rad/s of mean turning rate."""
    return walking_speed(speed_m_s, dy_m, duration) - TURN_PENALTY_M_S_PER_RAD_S * np.abs(heading_change_rad) / duration


#: Speed definitions (m/s) from recorded metrics ``d`` (arrays of ``speed_m_s``, ``dy_m``, ``heading_change_rad``)
#: of trials of ``T`` seconds.
SPEEDS = {"walking": lambda d, T: walking_speed(d["speed_m_s"], d["dy_m"], T),
          "straight": lambda d, T: straight_speed(d["speed_m_s"], d["dy_m"], d["heading_change_rad"], T),
          "forward": lambda d, T: np.asarray(d["speed_m_s"])}
#: Each speed in words, for summaries (T the trial length).
SPEED_TEXT = {"walking": "speed_m_s - 0.1 * |dy_m| / T", "forward": "speed_m_s",
              "straight": "speed_m_s - 0.1 * |dy_m| / T - 0.01 m/s per rad/s * |heading_change_rad| / T"}
#: The motor energy each set of objectives scores: the Trial field.
ENERGY_FIELD = {"hexlib": "energy_j", "authors": "authors_energy_j"}
ENERGY_TEXT = {"energy_j": "integral of sum |tau * qdot| dt over the trial (J)",
               "authors_energy_j": "the authors' estimate: per motor, distance extended x mean positive force, "
                                   "summed, / 5 (walker.py, objective_functions.py)"}


def free_gait_speed(objectives: str) -> str:
    """The speed notebook 03 scores under ``objectives``: "straight" (hexlib) or "walking" (the authors')."""
    return {"hexlib": "straight", "authors": "walking"}[objectives]


def uphill_speed_name(objectives: str) -> str:
    """The speed notebook 04 scores under ``objectives``: "walking" (hexlib) or "forward" (the authors')."""
    return {"hexlib": "walking", "authors": "forward"}[objectives]


def trial_speed(trial, name: str) -> float:
    """Speed ``name`` of :data:`SPEEDS` of one :class:`~hexlib.sim.Trial` (its own duration)."""
    return float(SPEEDS[name]({k: getattr(trial, k) for k in ("speed_m_s", "dy_m", "heading_change_rad")},
                              trial.duration_s))


def energy_unit(largest_j: float) -> tuple[float, str]:
    """How to show energies up to ``largest_j`` (J): (factor, unit) — µJ for the micro robot's, J for the scene robot's."""
    return (1.0, "J") if largest_j >= 1.0 else (1e6, "µJ")
