"""A trial and its parameters in the units a reader thinks in: mm/s, mm, degrees, µJ.

hexlib computes in SI (``speed_m_s``, ``energy_j``); the command line and the notebook explorer show
the same numbers scaled and rounded, with the θ that produced them:

    >>> theta_text("tripod", [30, 1.5708, 1, 1])
    'θ = [ω 30 rad/s, X 1.571 rad, R_l 1, R_r 1]'
    >>> import hexlib
    >>> [label for label, _ in trial_lines(hexlib.evaluate("tripod", duration=0.2))]
    ['speed', 'drift', 'displacement', 'heading change', 'energy', 'diverged']
"""
from __future__ import annotations

import math

import numpy as np

from hexlib.gaits import ALL_GAITS, check_params, default_params, param_names

#: Each parameter's symbol and unit ("" for a ratio), in the paper's notation.
SYMBOLS = {"omega_rad_s": ("ω", "rad/s"), "phase_vh_rad": ("X", "rad"), "amp_left": ("R_l", ""),
           "amp_right": ("R_r", ""),
           **{f"phase_{leg}_rad": (f"g_{leg}", "rad") for leg in ("FL", "ML", "BL", "BR", "MR", "FR")}}


def theta_text(gait: str, params=None) -> str:
    """``θ = [ω 30 rad/s, X 1.571 rad, R_l 1, R_r 1]``: one parameter vector (None: the gait's defaults),
    four significant digits."""
    p = check_params(gait, default_params(gait) if params is None else params)
    if p.shape[0] != 1:
        raise ValueError(f"params must be one parameter vector; got {p.shape[0]}")
    parts = []
    for name, value in zip(param_names(gait), p[0]):
        symbol, unit = SYMBOLS[name]
        parts.append(f"{symbol} {value:.4g}" + (f" {unit}" if unit else ""))
    return "θ = [" + ", ".join(parts) + "]"


def trial_lines(trial) -> list[tuple[str, str]]:
    """(label, value) pairs of a :class:`~hexlib.sim.Trial`: speed (mm/s), drift and displacement (mm,
    1 µm resolution) at the real scale — and, for the scene robot built 100 times larger, in scene metres —,
    heading change (°) and energy (µJ, or J of the scene); signs as in :class:`~hexlib.sim.Trial`
    (positive = to the left)."""
    diverged = f"yes ({trial.divergence})" if trial.diverged else "no"
    scene = getattr(trial, "scale", 1.0) != 1  # built 100 times larger: its energy is the model's, in joules
    lines = [("speed", f"{1e3 * trial.speed_m_s:.2f} mm/s"),
             ("drift", f"{_mm(trial.drift_m)} mm (+ = left)"),
             ("displacement", f"Δx {_mm(trial.dx_m)} mm, Δy {_mm(trial.dy_m)} mm")]
    if scene:
        lines.append(("in the scene", f"{trial.scale * trial.speed_m_s:.3f} m/s, Δx {trial.scale * trial.dx_m:.3f} m, "
                                      f"Δy {trial.scale * trial.dy_m:.3f} m (the model is {trial.scale:g} times the "
                                      "real size; above, the real scale)"))
    energy = f"{trial.energy_j:.3f} J (of the scene)" if scene else f"{1e6 * trial.energy_j:.1f} µJ"
    return lines + [("heading change", f"{_signed(math.degrees(trial.heading_change_rad), 1)}° (+ = left turn)"),
                    ("energy", energy), ("diverged", diverged)]


def defaults_table() -> str:
    """Every gait's default θ, one line each (for ``--help``)."""
    return "\n".join(f"  {gait:9s} {theta_text(gait)}" for gait in ALL_GAITS)


def _mm(metres: float) -> str:
    return _signed(1e3 * metres, 3)


def _signed(value: float, digits: int) -> str:
    """``value`` rounded to ``digits`` decimals, without the "-0.000" of a value that rounds to zero."""
    text = f"{value:.{digits}f}"
    return text.lstrip("-") if float(text) == 0 else text


def params_dict(gait: str, params=None) -> dict[str, float]:
    """{name: value} of one parameter vector (SI, full precision), names as :func:`hexlib.param_names`."""
    p = np.atleast_2d(check_params(gait, default_params(gait) if params is None else params))[0]
    return {name: float(v) for name, v in zip(param_names(gait), p)}
