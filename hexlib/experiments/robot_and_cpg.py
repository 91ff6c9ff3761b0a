"""Notebook 00: the robot, its CPG, and every gait at its default parameters."""
from __future__ import annotations

from dataclasses import dataclass
import matplotlib.pyplot as plt
import numpy as np

from hexlib.gaits import NAMED_GAITS, default_params
from hexlib.robot import constants as C
from hexlib.robot import model_info
from hexlib.sim import Trial, evaluate

NAME = "00_robot_and_cpg"


@dataclass(frozen=True)
class GaitRow:
    """A gait at its default parameters: the trial and its parameters."""

    gait: str
    params: np.ndarray
    trial: Trial

    @property
    def body_lengths_s(self) -> float:
        """Forward speed in body lengths per second."""
        return self.trial.speed_m_s / model_info()["length_m"]


def default_gaits(duration: float = 1.0) -> list[GaitRow]:
    """One trial per named gait at its default parameters, on flat ground."""
    return [GaitRow(g, default_params(g), evaluate(g, duration=duration)) for g in NAMED_GAITS]


def gait_table(rows: list[GaitRow]) -> str:
    """A plain-text table: speed (mm/s, body lengths/s), drift, turn and energy per gait."""
    head = f"{'gait':9s} {'speed mm/s':>10s} {'BL/s':>6s} {'drift mm':>9s} {'turn deg':>9s} {'energy uJ':>10s} {'diverged':>8s}"
    lines = [head, "-" * len(head)]
    for r in rows:
        t = r.trial
        lines.append(f"{r.gait:9s} {1e3 * t.speed_m_s:10.2f} {r.body_lengths_s:6.2f} {1e3 * t.drift_m:9.2f} "
                     f"{np.degrees(t.heading_change_rad):9.2f} {1e6 * t.energy_j:10.2f} {str(t.diverged):>8s}")
    return "\n".join(lines)


def model_table() -> str:
    """The model's measured facts as text."""
    info = model_info()
    return "\n".join([
        f"mass        {1e6 * info['mass_kg']:.0f} mg",
        f"length      {1e3 * info['length_m']:.1f} mm",
        f"width       {1e3 * info['width_m']:.1f} mm",
        f"height      {1e3 * info['height_m']:.1f} mm",
        f"leg length  {1e3 * C.LEG_LENGTH_M:.2f} mm (hip to foot centre)",
        f"actuators   {info['n_actuators']} (6 vertical, 6 horizontal)",
        f"timestep    {1e3 * info['timestep_s']:.1f} ms",
    ])


def plot_trajectories(rows: list[GaitRow], ax=None):
    """Top view of each gait's chassis path over the trial."""
    if ax is None:
        _, ax = plt.subplots(figsize=(6, 3))
    for r in rows:
        ax.plot(1e3 * r.trial.x_m, 1e3 * r.trial.y_m, label=r.gait)
    ax.set_xlabel("x (mm, start heading)")
    ax.set_ylabel("y (mm)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.legend(fontsize=8)
    ax.set_title("chassis paths at default parameters (1 s)")
    return ax


def figure_oscillators(gaits=NAMED_GAITS, seconds: float = 0.4):
    """Oscillator outputs and motor commands of each gait at its defaults (2 rows per gait)."""
    from hexlib.plots import plot_oscillators

    fig, axes = plt.subplots(2 * len(gaits), 1, figsize=(8, 2.2 * 2 * len(gaits)), sharex=True)
    for k, g in enumerate(gaits):
        plot_oscillators(g, default_params(g), seconds, ax=axes[2 * k: 2 * k + 2])
    fig.tight_layout()
    return fig


def figure_gait_diagrams(gaits=NAMED_GAITS, seconds: float = 0.4):
    """Stance/swing diagrams of each gait at its defaults."""
    from hexlib.plots import plot_gait_diagram

    fig, axes = plt.subplots(len(gaits), 1, figsize=(8, 1.9 * len(gaits)), sharex=True)
    for ax, g in zip(np.atleast_1d(axes), gaits):
        plot_gait_diagram(g, default_params(g), seconds, ax=ax)
    fig.tight_layout()
    return fig


def fastest(rows: list[GaitRow]) -> GaitRow:
    """The row with the highest forward speed."""
    return max(rows, key=lambda r: r.trial.speed_m_s)
