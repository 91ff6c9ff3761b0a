"""The gait table, parameter vectors and their bounds: one place for each fact.

A *gait* fixes the six leg phases of the CPG (Yang et al. 2017, after Chen et al. 2012); the
optimised parameters are θ = [ω, X, R_l, R_r]:

* ``omega_rad_s`` ω — oscillator frequency (rad/s), bounds 1–60;
* ``phase_vh_rad`` X — phase lag of each leg's horizontal oscillator behind its vertical one, −π..π;
* ``amp_left``, ``amp_right`` R_l, R_r — amplitudes of the left and right legs' oscillators, 0–1.

The *free* gait (paper, Sec. 5 "Discovering new gaits") instead optimises eight parameters:
[ω, X, g_FL, g_ML, g_BL, g_BR, g_MR, g_FR] with the six leg phases in [0, 2π) and both amplitudes 1.

Leg order everywhere in hexlib: FL, ML, BL, BR, MR, FR (front/middle/back, left/right).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

LEGS = ("FL", "ML", "BL", "BR", "MR", "FR")
LEFT_LEGS = (0, 1, 2)
RIGHT_LEGS = (3, 4, 5)

PI = np.pi
OMEGA_BOUNDS = (1.0, 60.0)
PHASE_VH_BOUNDS = (-PI, PI)
AMP_BOUNDS = (0.0, 1.0)
LEG_PHASE_BOUNDS = (0.0, 2 * PI)


@dataclass(frozen=True)
class Gait:
    """A named gait: leg phases and the authors' default parameters.

    Attributes:
        name: the gait's name.
        leg_phases: (6,) phase g of each leg (rad), order FL ML BL BR MR FR.
        omega_rad_s: default oscillator frequency ω (rad/s).
        phase_vh_rad: default vertical–horizontal phase difference X (rad).
    """

    name: str
    leg_phases: tuple[float, ...]
    omega_rad_s: float
    phase_vh_rad: float

    @property
    def default_params(self) -> np.ndarray:
        """(4,) the authors' defaults [ω, X, R_l, R_r] (R_l = 0.925 balanced their model; ours is symmetric)."""
        return np.array([self.omega_rad_s, self.phase_vh_rad, 1.0, 1.0])


GAITS: dict[str, Gait] = {
    "tripod": Gait("tripod", (0.0, PI, 0.0, PI, 0.0, PI), 30.0, PI / 2),
    "ripple": Gait("ripple", (0.0, 3 * PI / 2, PI, 0.0, PI / 2, PI), 25.0, PI / 2),
    "wave": Gait("wave", (2 * PI / 3, PI / 3, 0.0, PI, 4 * PI / 3, 5 * PI / 3), 30.0, PI / 2),
    "four-two": Gait("four-two", (0.0, PI, 4 * PI / 3, 4 * PI / 3, PI, 0.0), 35.0, 1.9025),
}
NAMED_GAITS = tuple(GAITS)
FREE_GAIT = "free"
ALL_GAITS = NAMED_GAITS + (FREE_GAIT,)

PARAM_NAMES = ("omega_rad_s", "phase_vh_rad", "amp_left", "amp_right")
FREE_PARAM_NAMES = ("omega_rad_s", "phase_vh_rad") + tuple(f"phase_{leg}_rad" for leg in LEGS)

#: The phase entries of each gait's θ (indices): X, and the free gait's six leg phases. A phase's bounds
#: are one period (−π and π, or 0 and 2π, are the same gait), so the optimisers treat these as periodic.
PHASE_DIMS = {**{g: (1,) for g in ("tripod", "ripple", "wave", "four-two")}, "free": tuple(range(1, 8))}
#: (4, 2) bounds of θ = [ω, X, R_l, R_r] for the named gaits.
PARAM_BOUNDS = np.array([OMEGA_BOUNDS, PHASE_VH_BOUNDS, AMP_BOUNDS, AMP_BOUNDS])
#: (8, 2) bounds of the free gait's θ = [ω, X, g_FL … g_FR].
FREE_PARAM_BOUNDS = np.array([OMEGA_BOUNDS, PHASE_VH_BOUNDS] + [LEG_PHASE_BOUNDS] * 6)


def check_gait(gait: str) -> str:
    """Return ``gait`` if it is known, else raise ValueError listing the allowed names."""
    if gait not in ALL_GAITS:
        raise ValueError(f"gait must be one of {', '.join(ALL_GAITS)}; got {gait!r}")
    return gait


def param_names(gait: str) -> tuple[str, ...]:
    """Names of the parameter vector of ``gait``."""
    return FREE_PARAM_NAMES if check_gait(gait) == FREE_GAIT else PARAM_NAMES


def param_bounds(gait: str) -> np.ndarray:
    """(d, 2) bounds of the parameter vector of ``gait`` (d = 4, or 8 for the free gait)."""
    return FREE_PARAM_BOUNDS.copy() if check_gait(gait) == FREE_GAIT else PARAM_BOUNDS.copy()


def default_params(gait: str) -> np.ndarray:
    """The default parameter vector of ``gait``; the free gait defaults to the tripod's phases."""
    if check_gait(gait) == FREE_GAIT:
        tripod = GAITS["tripod"]
        return np.array([tripod.omega_rad_s, tripod.phase_vh_rad, *tripod.leg_phases])
    return GAITS[gait].default_params


def check_params(gait: str, params) -> np.ndarray:
    """Validate parameter vectors of ``gait``.

    Args:
        gait: a name from ``ALL_GAITS``.
        params: (d,) or (n, d) parameter vectors.

    Returns:
        (n, d) float array.

    Raises:
        ValueError: wrong length, a NaN, or a value outside the bounds; the message names the field
            and its allowed range. The free gait's upper phase bound 2π is closed (2π ≡ 0).
    """
    names, bounds = param_names(gait), param_bounds(gait)
    p = as_float_array(params, "params")
    if p.ndim == 1:
        p = p[None, :]
    if p.ndim != 2 or p.shape[1] != len(names):
        got = f"length {p.shape[-1]}" if p.ndim in (1, 2) and np.ndim(params) == 1 else f"shape {np.shape(params)}"
        raise ValueError(f"params for gait {gait!r} must have length {len(names)} ({', '.join(names)}); got {got}")
    for k, name in enumerate(names):
        col, (lo, hi) = p[:, k], bounds[k]
        bad = ~np.isfinite(col) | (col < lo) | (col > hi)
        if bad.any():
            raise ValueError(f"{name} must be a finite number in [{lo:.6g}, {hi:.6g}]; got {float(col[bad][0])!r}")
    return p


def as_float_array(values, field: str) -> np.ndarray:
    """``values`` as a float array; ValueError naming ``field`` for anything that is not real numbers
    (a dict, a string, complex numbers, ragged lists)."""
    try:
        arr = np.asarray(values)
    except ValueError:  # ragged nesting
        arr = np.asarray(None)
    if arr.dtype == bool or not (np.issubdtype(arr.dtype, np.integer) or np.issubdtype(arr.dtype, np.floating)):
        raise ValueError(f"{field} must be real numbers; got {values!r}")
    return arr.astype(float)


def leg_phases_and_amps(gait: str, params: np.ndarray) -> tuple[np.ndarray, ...]:
    """Split validated (n, d) parameters into the CPG's inputs.

    Returns:
        omega (n,), phase_vh (n,), leg_phases (n, 6), amp_left (n,), amp_right (n,).
    """
    n = params.shape[0]
    if gait == FREE_GAIT:
        ones = np.ones(n)
        return params[:, 0], params[:, 1], params[:, 2:8], ones, ones
    g = np.broadcast_to(np.asarray(GAITS[gait].leg_phases), (n, 6))
    return params[:, 0], params[:, 1], np.array(g), params[:, 2], params[:, 3]
