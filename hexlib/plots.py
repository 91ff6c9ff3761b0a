"""Figures shared by the notebooks: CPG outputs, motor targets and gait diagrams (matplotlib)."""
from __future__ import annotations

from dataclasses import dataclass

import matplotlib.pyplot as plt
import numpy as np

from hexlib import cpg
from hexlib.gaits import LEGS, check_params
from hexlib.profiles import Profile
from hexlib.sim import joint_commands

LEG_COLOURS = plt.get_cmap("tab10").colors[:6]


@dataclass(frozen=True)
class CommandTrace:
    """What a profile commands over a walk, in stroke units (−1 … 1 is a motor's whole stroke).

    Attributes:
        t_s: (T,) time since the start of the walk (s).
        raw: (T, 12) the oscillators' outputs through the profile's scaling, before the leg mapping.
        target: (T, 12) the mapped (and, for the authors, held) motor targets.
        joint: (T, 12) what the joints follow: the target through the profile's joint law, if any.
        profile: the profile's name.
    """

    t_s: np.ndarray
    raw: np.ndarray
    target: np.ndarray
    joint: np.ndarray
    profile: str


def command_trace(gait: str, params, profile: Profile, seconds: float = 0.5, dt_s: float = 0.001) -> CommandTrace:
    """The commands of one parameter vector over the first ``seconds`` of a walk under ``profile``."""
    prof = profile
    p = check_params(gait, params)[:1]
    n = int(round(seconds / dt_s))
    raw = joint_commands(gait, p, n, dt_s, prof, mapping="none")[0]
    target = joint_commands(gait, p, n, dt_s, prof)[0]
    joint = target
    if prof.joint_law is not None:
        hold = max(1, int(round(prof.cpg_dt_s / dt_s))) if prof.hold else 1
        joint = prof.joint_law.follow(target[None], dt_s, start=target[None, 0], hold_steps=hold)[0]
    return CommandTrace(dt_s * np.arange(n), raw, target, joint, prof.name)


def stance_mask(trace: CommandTrace) -> np.ndarray:
    """(T, 6) True where a leg's vertical joint is in the lower half of its range (foot down): stance."""
    v = trace.joint[:, : cpg.N_LEGS]
    return v < 0.5 * (v.min(axis=0) + v.max(axis=0))


def plot_oscillators(gait: str, params, seconds: float = 0.4, ax=None, *, profile: Profile):
    """Raw oscillator outputs (thin) and what each joint follows (thick), vertical and horizontal motors."""
    trace = command_trace(gait, params, profile, seconds)
    if ax is None:
        _, ax = plt.subplots(2, 1, figsize=(7, 4), sharex=True)
    t = trace.t_s
    for row, (name, cols) in enumerate((("vertical (+ lifts)", slice(0, 6)), ("horizontal (+ forward)", slice(6, 12)))):
        for leg, colour in enumerate(LEG_COLOURS):
            ax[row].plot(t, trace.raw[:, cols][:, leg], color=colour, lw=0.6, alpha=0.6)
            ax[row].plot(t, trace.joint[:, cols][:, leg], color=colour, lw=1.6, label=LEGS[leg] if row == 0 else None)
        ax[row].set_ylabel(name)
        ax[row].set_ylim(-1.15, 1.15)
    ax[0].legend(ncol=6, fontsize=7, loc="lower center", bbox_to_anchor=(0.5, 1.12), frameon=False)  # above the axes
    ax[0].set_title(f"{gait}, {trace.profile} profile: oscillator outputs (thin) and joint targets (thick)", pad=22)
    ax[1].set_xlabel("time since the start of the walk (s); stroke units")
    return ax


def plot_gait_diagram(gait: str, params, seconds: float = 0.4, ax=None, title: str | None = None,
                      *, profile: Profile):
    """Stance (dark) and swing (light) of each leg over time, from the joint targets."""
    trace = command_trace(gait, params, profile, seconds)
    stance = stance_mask(trace)
    if ax is None:
        _, ax = plt.subplots(figsize=(7, 2.2))
    ax.imshow(stance.T, aspect="auto", cmap="Greys", interpolation="nearest", vmin=0, vmax=1.4,
              extent=(trace.t_s[0], trace.t_s[-1], len(LEGS) - 0.5, -0.5))
    ax.set_yticks(range(len(LEGS)), LEGS)
    ax.set_xlabel("time (s)")
    ax.set_title(title or f"{gait} ({trace.profile}): stance (dark) and swing (light)")
    return ax


def plot_foot_path(gait: str, params, cycles: float = 2.0, leg: int = 0, ax=None,
                   *, profile: Profile):
    """A foot's commanded path relative to the chassis (horizontal vs vertical joint) over a few cycles."""
    p = check_params(gait, params)
    seconds = cycles * 2 * np.pi / p[0, 0]
    trace = command_trace(gait, p, profile, seconds)
    if ax is None:
        _, ax = plt.subplots(figsize=(3.5, 3.2))
    h, v = trace.target[:, cpg.N_LEGS + leg], trace.target[:, leg]
    ax.plot(h, v, color="0.6", lw=0.8, ls="--", label="target (mapped, held)")
    ax.plot(trace.joint[:, cpg.N_LEGS + leg], trace.joint[:, leg], color="C0", lw=1.6, label="joint follows")
    ax.set_xlabel("horizontal (+ forward, stroke units)")
    ax.set_ylabel("vertical (+ lifts)")
    ax.set_xlim(-1.1, 1.1)
    ax.set_ylim(-1.1, 1.1)
    ax.set_aspect("equal")
    ax.set_title(f"{gait}, {trace.profile}: foot {LEGS[leg]}", fontsize=9)
    return ax
