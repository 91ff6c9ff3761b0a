"""The objectives of the experiments, from a trial's metrics (SI units, larger is better).

Defined once here; the experiments store every metric, so any objective can be recomputed from the
saved evaluations. Every objective is a speed in m/s — a distance over the trial divided by its length —
so trials of different lengths (:class:`hexlib.profiles.TrialLengths`) compare.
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
