"""The authors' turning task (notebook 05, and notebook 00's check of it): where its targets lie and the θ the
reach scan walks.

The authors' ``turning.py`` puts five targets 4 scene units from the start, at 0, ±π/8 and ±π/4: 2.2 lengths of
their 1.8 m scene robot. Kept apart from :mod:`hexlib.experiments.curving_cbo` so that what only needs the
geometry does not run (nor depend on) the optimiser.
"""
from __future__ import annotations

import numpy as np
from scipy.stats import qmc

from hexlib.gaits import PARAM_BOUNDS
from hexlib.profiles import Profile
from hexlib.robot.bodies import body

#: The targets' directions from the start heading (``turning.py``), taken in turn.
TARGET_ANGLES_RAD = (0.0, np.pi / 8, -np.pi / 8, np.pi / 4, -np.pi / 4)
#: The authors' target radius in body lengths: 4 scene units (``turning.py``) for a scene robot 1.8 m long
#: (SCENE.md §3: AABB 1.800 × 0.665 × 0.705 m), 2.2 body lengths.
AUTHORS_RADIUS_LENGTHS = 4.0 / 1.8
#: The turning corner of the reach scan: one side's R in [0, 1], the other's 1, ω and X over their bounds.
CORNER_SAMPLES_PER_SIDE = 0.25  # × budget.curve_reach_samples per side


def targets(radius: float) -> np.ndarray:
    """(5, 2) target displacements [Δx, Δy] (m) at ``radius`` (m)."""
    a = np.asarray(TARGET_ANGLES_RAD)
    return radius * np.column_stack([np.cos(a), np.sin(a)])


def authors_radius(profile: Profile) -> float:
    """The authors' target radius for the profile's body (m, at the real scale): :data:`AUTHORS_RADIUS_LENGTHS`
    of its length (exactly their 4 scene units for the scene robot)."""
    return AUTHORS_RADIUS_LENGTHS * body(profile.body).length_m


def reach_samples(n_samples: int, seed: int = 0) -> np.ndarray:
    """(n, 4) θ of the reach scan: ``n_samples`` Sobol θ over the box, and as many again on the turning corner
    (:data:`CORNER_SAMPLES_PER_SIDE` of them per side: that side's R over [0, 1], the other's 1)."""
    box = qmc.scale(qmc.Sobol(4, seed=seed).random(n_samples), PARAM_BOUNDS[:, 0], PARAM_BOUNDS[:, 1])
    k = int(round(CORNER_SAMPLES_PER_SIDE * n_samples))
    corner = qmc.scale(qmc.Sobol(3, seed=seed + 1).random(k), PARAM_BOUNDS[:3, 0], PARAM_BOUNDS[:3, 1])
    left = np.column_stack([corner[:, :2], corner[:, 2], np.ones(k)])   # left side weakened: turns left
    right = np.column_stack([corner[:, :2], np.ones(k), corner[:, 2]])  # right side weakened: turns right
    return np.vstack([box, left, right])
