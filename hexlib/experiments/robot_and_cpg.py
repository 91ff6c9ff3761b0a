"""Notebook 00: the robot, its CPG, every gait at its default parameters, and the two simulator profiles.

Besides the gaits at their defaults, notebook 00 shows what the rest of the curriculum stands on:
the *landscape* — forward speed against ω (and against X at the best ω) for each named gait under
the ``authors`` and ``robot`` profiles (:mod:`hexlib.profiles`) — the foot paths each profile
commands, and that the robot stands still on a slope.
"""
from __future__ import annotations

from dataclasses import dataclass

import matplotlib.pyplot as plt
import numpy as np

from hexlib.experiments.context import RunContext
from hexlib.experiments.registry import REGISTRY
from hexlib.gaits import GAITS, NAMED_GAITS, OMEGA_BOUNDS, PHASE_VH_BOUNDS, default_params
from hexlib.profiles import LEGACY_CONTACT, PROFILES, Profile
from hexlib.robot import constants as C
from hexlib.robot import model_info
from hexlib.robot.scene import Scene
from hexlib.sim import Trial, evaluate, evaluate_batch

EXPERIMENT = REGISTRY.of_module(__name__)
NAME = EXPERIMENT.name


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


def default_gaits(ctx: RunContext) -> list[GaitRow]:
    """One trial per named gait at its default parameters, on flat ground, under the run's profile and for its
    trial length (notebook 01's, capped by the budget)."""
    return [GaitRow(g, default_params(g), evaluate(g, duration=ctx.trial_s, profile=ctx.profile)) for g in NAMED_GAITS]


def gait_table(rows: list[GaitRow]) -> str:
    """A plain-text table: speed (mm/s, body lengths/s), drift, turn and energy per gait, and the trial length."""
    head = (f"{'gait':9s} {'trial s':>7s} {'speed mm/s':>10s} {'BL/s':>6s} {'drift mm':>9s} {'turn deg':>9s} "
            f"{'energy uJ':>10s} {'diverged':>8s}")
    lines = [head, "-" * len(head)]
    for r in rows:
        t = r.trial
        lines.append(f"{r.gait:9s} {t.t_s[-1]:7.3g} {1e3 * t.speed_m_s:10.2f} {r.body_lengths_s:6.2f} {1e3 * t.drift_m:9.2f} "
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
    ax.set_title(f"chassis paths at default parameters ({rows[0].trial.t_s[-1]:.3g} s)" if rows else "chassis paths")
    return ax


def figure_oscillators(profile: Profile, gaits=NAMED_GAITS, seconds: float = 0.4):
    """Oscillator outputs and joint targets of each gait at its defaults (2 rows per gait)."""
    from hexlib.plots import plot_oscillators

    fig, axes = plt.subplots(2 * len(gaits), 1, figsize=(8, 2.2 * 2 * len(gaits)), sharex=True)
    for k, g in enumerate(gaits):
        plot_oscillators(g, default_params(g), seconds, ax=axes[2 * k: 2 * k + 2], profile=profile)
    fig.tight_layout()
    return fig


def figure_gait_diagrams(profile: Profile, gaits=NAMED_GAITS, seconds: float = 0.4):
    """Stance/swing diagrams of each gait at its defaults."""
    from hexlib.plots import plot_gait_diagram

    fig, axes = plt.subplots(len(gaits), 1, figsize=(8, 1.9 * len(gaits)), sharex=True)
    for ax, g in zip(np.atleast_1d(axes), gaits):
        plot_gait_diagram(g, default_params(g), seconds, ax=ax, profile=profile)
    fig.tight_layout()
    return fig


def figure_foot_paths(gait: str = "tripod", profiles: tuple[Profile, ...] = tuple(PROFILES.values())):
    """One foot's commanded path relative to the chassis under each profile's mapping (and joint law)."""
    from hexlib.plots import plot_foot_path

    fig, axes = plt.subplots(1, len(profiles), figsize=(3.6 * len(profiles), 3.4))
    for ax, prof in zip(np.atleast_1d(axes), profiles):
        plot_foot_path(gait, default_params(gait), ax=ax, profile=prof)
    np.atleast_1d(axes)[0].legend(fontsize=7, loc="lower left")
    fig.tight_layout()
    return fig


@dataclass(frozen=True)
class Landscape:
    """Forward speed of one gait over ω (at its default X, R = 1) and over X at the best ω.

    Attributes:
        gait: the gait.
        profile: the simulator profile's name.
        omega_rad_s: (A,) frequencies.
        speed_omega_m_s: (A,) speed at each ω (m/s).
        phase_vh_rad: (B,) phase differences X.
        speed_x_m_s: (B,) speed at each X, at the best ω (m/s).
        trial_s: the length of every trial (s).
    """

    gait: str
    profile: str
    omega_rad_s: np.ndarray
    speed_omega_m_s: np.ndarray
    phase_vh_rad: np.ndarray
    speed_x_m_s: np.ndarray
    trial_s: float = 1.0

    @property
    def best_omega(self) -> float:
        """The ω of the fastest trial of the ω sweep (rad/s)."""
        return float(self.omega_rad_s[np.argmax(self.speed_omega_m_s)])

    @property
    def best_x(self) -> float:
        """The X of the fastest trial of the X sweep at the best ω (rad)."""
        return float(self.phase_vh_rad[np.argmax(self.speed_x_m_s)])


def _landscape_task(config: dict, seed: int, checkpoint, profile: Profile) -> dict:
    """One gait's sweeps: speed over ω (default X, R = 1), then over X at the fastest ω."""
    g, n, prof, T = config["gait"], config["n_points"], profile, config["trial_s"]
    omegas = np.linspace(OMEGA_BOUNDS[1] / n, OMEGA_BOUNDS[1], n)
    xs = np.linspace(*PHASE_VH_BOUNDS, n, endpoint=False)
    theta = np.column_stack([omegas, np.full(n, GAITS[g].phase_vh_rad), np.ones((n, 2))])
    speed = np.array([t.speed_m_s for t in evaluate_batch(g, theta, duration=T, n_threads=1, profile=prof)])
    theta_x = np.column_stack([np.full(n, omegas[np.argmax(speed)]), xs, np.ones((n, 2))])
    speed_x = np.array([t.speed_m_s for t in evaluate_batch(g, theta_x, duration=T, n_threads=1, profile=prof)])
    return {"omega_rad_s": omegas, "speed_omega_m_s": speed, "phase_vh_rad": xs, "speed_x_m_s": speed_x}


def landscapes(ctx: RunContext, profiles: tuple[Profile, ...] | None = None, gaits=NAMED_GAITS) -> list[Landscape]:
    """Speed against ω, then against X at the best ω, for every gait and profile (flat ground, R = 1, trials of
    the profile's ``walk_s``: notebook 01's length, whose landscape this is).

    ω runs over (1, 60] and X over [−π, π) in ``budget.landscape_points`` equal steps. Computed once and
    kept with the results (``00_robot_and_cpg``), like every experiment's trials.

    Args:
        ctx: the run (its budget sets the number of points per sweep).
        profiles: the profiles, or variants of them (default: every profile of :data:`hexlib.profiles.PROFILES`).
        gaits: gait names.
    """
    out = []
    for prof in profiles or tuple(PROFILES.values()):
        run = ctx.with_profile(prof)
        tasks = {f"landscape_{g}": {"gait": g, "n_points": run.budget.landscape_points, "trial_s": run.trial_s}
                 for g in gaits}
        done = run.run_tasks(tasks, _landscape_task, desc=f"{NAME} landscapes ({prof.name})")
        out += [Landscape(g, prof.name, **done[f"landscape_{g}"], trial_s=run.trial_s) for g in gaits]
    return out


def landscape_table(rows: list[Landscape]) -> str:
    """Where each gait's speed peaks under each profile, and whether that is at the ω bound."""
    lines = [f"{'gait':9s} {'profile':8s} {'trial s':>7s} {'best ω rad/s':>12s} {'speed mm/s':>10s} {'best X rad':>10s} "
             f"{'speed mm/s':>10s}   peak"]
    for r in rows:
        where = "at the ω bound" if r.best_omega >= OMEGA_BOUNDS[1] else "inside the box"
        lines.append(f"{r.gait:9s} {r.profile:8s} {r.trial_s:7g} {r.best_omega:12.1f} {1e3 * r.speed_omega_m_s.max():10.2f} "
                     f"{r.best_x:10.2f} {1e3 * r.speed_x_m_s.max():10.2f}   {where}")
    return "\n".join(lines)


def speed_table(rows: list[Landscape]) -> str:
    """Speed (mm/s) at every ω of the sweep, one row per gait and profile."""
    omegas = rows[0].omega_rad_s
    lines = [f"{'ω rad/s':17s} " + " ".join(f"{w:5.1f}" for w in omegas)]
    lines += [f"{r.gait:9s}{r.profile:8s} " + " ".join(f"{1e3 * v:5.2f}" for v in r.speed_omega_m_s) for r in rows]
    return "\n".join(lines)


def figure_landscapes(rows: list[Landscape]):
    """Speed against ω (top) and against X at the best ω (bottom), per gait, both profiles on each axis."""
    gaits = list(dict.fromkeys(r.gait for r in rows))
    fig, axes = plt.subplots(2, len(gaits), figsize=(3.3 * len(gaits), 5.6), sharey="row", squeeze=False)
    styles = {"authors": ("C0", "-"), "robot": ("C3", "--")}
    for col, g in enumerate(gaits):
        for r in (r for r in rows if r.gait == g):
            colour, ls = styles.get(r.profile, ("C7", ":"))
            axes[0, col].plot(r.omega_rad_s, 1e3 * r.speed_omega_m_s, ls, color=colour, marker=".", label=r.profile)
            axes[1, col].plot(r.phase_vh_rad, 1e3 * r.speed_x_m_s, ls, color=colour, marker=".",
                              label=f"{r.profile} (ω = {r.best_omega:.0f})")
        axes[0, col].set_title(g)
        axes[0, col].set_xlabel("ω (rad/s); X default, R = 1")
        axes[1, col].set_xlabel("X (rad) at the best ω")
        axes[1, col].legend(fontsize=7)
        for ax in axes[:, col]:
            ax.axhline(0, color="k", lw=0.5)
            ax.grid(alpha=0.3)
    axes[0, 0].axvline(np.pi / (2 * PROFILES["authors"].cpg_dt_s), color="C0", lw=0.8, ls=":")
    axes[0, 0].legend(fontsize=7, title="dotted: π/(2·50 ms)", title_fontsize=7)
    lengths = ", ".join(f"{p} {T:g} s" for p, T in dict((r.profile, r.trial_s) for r in rows).items())
    axes[0, 0].set_ylabel(f"speed (mm/s; trials: {lengths})")
    axes[1, 0].set_ylabel("speed (mm/s)")
    fig.tight_layout()
    return fig


@dataclass(frozen=True)
class StandingCheck:
    """How far a standing robot (R = 0) moves in 1 s on inclines.

    Attributes:
        angles_deg: (A,) inclines.
        displacement_m: variant name → (A,) distance moved in the ground plane (m), worst gait.
    """

    angles_deg: np.ndarray
    displacement_m: dict


def standing_check(angles_deg=(0.0, 5.0, 15.0, 20.0, 25.0), duration: float = 1.0) -> StandingCheck:
    """The robot standing with R = 0 under both profiles, and under hexlib 0.1's contact for contrast."""
    variants = dict(PROFILES)
    variants["robot, hexlib 0.1 contact"] = PROFILES["robot"].replace(contact=LEGACY_CONTACT)
    out = {}
    for label, prof in variants.items():
        worst = []
        for a in angles_deg:
            scene = Scene("incline", float(a)) if a else Scene("flat")
            moved = [np.hypot(t.dx_m, t.dy_m) for g in NAMED_GAITS
                     for t in evaluate_batch(g, [[GAITS[g].omega_rad_s, GAITS[g].phase_vh_rad, 0.0, 0.0]],
                                             scene=scene, duration=duration, profile=prof)]
            worst.append(max(moved))
        out[label] = np.array(worst)
    return StandingCheck(np.asarray(angles_deg, float), out)


def standing_table(check: StandingCheck) -> str:
    """The standing check as text: mm moved in 1 s on each incline (deg), worst gait."""
    lines = ["distance moved by a standing robot (R = 0) in 1 s, mm, worst gait, by incline:",
             f"{'variant':28s} " + " ".join(f"{a:>7.0f}°" for a in check.angles_deg)]
    lines += [f"{k:28s} " + " ".join(f"{1e3 * v:8.4f}" for v in d) for k, d in check.displacement_m.items()]
    return "\n".join(lines)


def fastest(rows: list[GaitRow]) -> GaitRow:
    """The row with the highest forward speed."""
    return max(rows, key=lambda r: r.trial.speed_m_s)
