"""Figures shared by the notebooks: CPG outputs and gait diagrams (matplotlib)."""
from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from hexlib import cpg
from hexlib.gaits import LEGS, check_params, leg_phases_and_amps

LEG_COLOURS = plt.get_cmap("tab10").colors[:6]


def cpg_trace(gait: str, params, seconds: float = 0.5, dt_s: float = 0.001) -> cpg.CPGTrace:
    """The CPG trace of one parameter vector over ``seconds`` after the transient."""
    p = check_params(gait, params)
    return cpg.integrate(*leg_phases_and_amps(gait, p[:1]), n_samples=int(round(seconds / dt_s)), sample_dt_s=dt_s)


def stance_mask(trace: cpg.CPGTrace) -> np.ndarray:
    """(T, 6) True where a leg is commanded down (vertical command below its offset): stance."""
    v = trace.motor_commands[0, :, : cpg.N_LEGS]
    return v < trace.offset[0, :, : cpg.N_LEGS]


def plot_oscillators(gait: str, params, seconds: float = 0.4, ax=None):
    """Raw outputs x + r cos θ (thin) and piecewise motor commands (thick) of each leg's two oscillators."""
    trace = cpg_trace(gait, params, seconds)
    if ax is None:
        _, ax = plt.subplots(2, 1, figsize=(7, 4), sharex=True)
    t = trace.t_s
    for row, (name, cols) in enumerate((("vertical (lift)", slice(0, 6)), ("horizontal (fore/aft)", slice(6, 12)))):
        for leg, colour in enumerate(LEG_COLOURS):
            ax[row].plot(t, trace.output[0, :, cols][:, leg], color=colour, lw=0.6, alpha=0.6)
            ax[row].plot(t, trace.motor_commands[0, :, cols][:, leg], color=colour, lw=1.6,
                         label=LEGS[leg] if row == 0 else None)
        ax[row].set_ylabel(name)
    ax[0].legend(ncol=6, fontsize=7, loc="upper right")
    ax[0].set_title(f"{gait}: oscillator outputs (thin) and motor commands (thick)")
    ax[1].set_xlabel("time after the transient (s)")
    return ax


def plot_gait_diagram(gait: str, params, seconds: float = 0.4, ax=None, title: str | None = None):
    """Stance (dark) and swing (light) of each leg over time, from the CPG's commands."""
    trace = cpg_trace(gait, params, seconds)
    stance = stance_mask(trace)
    if ax is None:
        _, ax = plt.subplots(figsize=(7, 2.2))
    ax.imshow(stance.T, aspect="auto", cmap="Greys", interpolation="nearest", vmin=0, vmax=1.4,
              extent=(trace.t_s[0], trace.t_s[-1], len(LEGS) - 0.5, -0.5))
    ax.set_yticks(range(len(LEGS)), LEGS)
    ax.set_xlabel("time (s)")
    ax.set_title(title or f"{gait}: stance (dark) and swing (light)")
    return ax
