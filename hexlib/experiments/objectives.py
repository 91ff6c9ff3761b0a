"""The objectives of the experiments, from a trial's metrics (SI units, larger is better).

Defined once here; the experiments store every metric, so any objective can be recomputed from the
saved evaluations.
"""
from __future__ import annotations

import numpy as np

#: The original code's light penalty on sideways drift (per metre of |Δy|, over a 1 s trial).
DRIFT_PENALTY = 0.1
#: Curved paths (notebook 03): penalty per radian of heading change, in m/s. A trial that turns by
#: 0.5 rad loses 5 mm/s, about half a typical gait's speed, so a fast but circling gait cannot win.
TURN_PENALTY_M_S_PER_RAD = 0.01
DURATION_S = 1.0


def walking_speed(speed_m_s, dy_m, duration: float = DURATION_S):
    """Forward speed with the drift penalty: speed − 0.1 |Δy| / duration (m/s)."""
    return np.asarray(speed_m_s) - DRIFT_PENALTY * np.abs(dy_m) / duration


def straight_speed(speed_m_s, dy_m, heading_change_rad, duration: float = DURATION_S):
    """:func:`walking_speed` also penalising turning: − 0.01 m/s per radian of heading change."""
    return walking_speed(speed_m_s, dy_m, duration) - TURN_PENALTY_M_S_PER_RAD * np.abs(heading_change_rad)
