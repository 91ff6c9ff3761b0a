"""Notebook 00: the two bodies, the CPG, every gait at its default parameters, and the two simulator profiles.

Besides the gaits at their defaults, notebook 00 shows what the rest of the curriculum stands on:
the *landscape* — forward speed against ω (and against X at the best ω) for each named gait under
the ``authors`` and ``robot`` profiles (:mod:`hexlib.profiles`) — the foot paths each profile
commands, that the robot stands still on a slope, and the checks of the body against the authors' own
facts (:func:`checks`): does their left bias of 0.925 correct the drift, how far a mirrored θ is from walking
the mirrored path, how close a 5 s walk gets to their 4 m turning targets, and how each gait climbs 5–25°.
"""
from __future__ import annotations

from dataclasses import dataclass

import matplotlib.pyplot as plt
import numpy as np

from scipy.stats import qmc

from hexlib.experiments.context import RunContext
from hexlib.experiments.objectives import energy_unit
from hexlib.experiments.registry import REGISTRY
from hexlib.gaits import GAITS, NAMED_GAITS, OMEGA_BOUNDS, PARAM_BOUNDS, PHASE_VH_BOUNDS, default_params
from hexlib.profiles import AUTHORS, LEGACY_CONTACT, PROFILES, Profile
from hexlib.robot import constants as C
from hexlib.robot import model_info
from hexlib.robot.bodies import body
from hexlib.robot.scene import Scene
from hexlib.sim import Trial, evaluate, evaluate_batch

EXPERIMENT = REGISTRY.of_module(__name__)
NAME = EXPERIMENT.name


@dataclass(frozen=True)
class GaitRow:
    """A gait at its default parameters: the trial, its parameters, and the robot's length (real scale, m)."""

    gait: str
    params: np.ndarray
    trial: Trial
    length_m: float = body("micro").length_m

    @property
    def body_lengths_s(self) -> float:
        """Forward speed in body lengths per second."""
        return self.trial.speed_m_s / self.length_m


def default_gaits(ctx: RunContext) -> list[GaitRow]:
    """One trial per named gait at its default parameters, on flat ground, under the run's profile and for its
    trial length (notebook 01's, capped by the budget)."""
    length = body(ctx.profile.body).length_m
    return [GaitRow(g, default_params(g), evaluate(g, duration=ctx.trial_s, profile=ctx.profile), length)
            for g in NAMED_GAITS]


def gait_table(rows: list[GaitRow]) -> str:
    """A plain-text table: speed (mm/s at the real scale, body lengths/s, and m/s of the scene for the scene
    robot), drift, turn and energy per gait, and the trial length."""
    scale = rows[0].trial.scale if rows else 1.0
    factor, unit = energy_unit(max((r.trial.energy_j for r in rows), default=0.0))
    head = (f"{'gait':9s} {'trial s':>7s} {'speed mm/s':>10s} {'BL/s':>6s}"
            + (f" {'scene m/s':>9s}" if scale != 1 else "")
            + f" {'drift mm':>9s} {'turn deg':>9s} {'energy ' + unit:>10s} {'diverged':>8s}")
    lines = [head, "-" * len(head)]
    for r in rows:
        t = r.trial
        scene = f" {scale * t.speed_m_s:9.3f}" if scale != 1 else ""
        lines.append(f"{r.gait:9s} {t.t_s[-1]:7.3g} {1e3 * t.speed_m_s:10.2f} {r.body_lengths_s:6.2f}{scene} "
                     f"{1e3 * t.drift_m:9.2f} {np.degrees(t.heading_change_rad):9.2f} {factor * t.energy_j:10.2f} "
                     f"{str(t.diverged):>8s}")
    if scale != 1:
        lines.append(f"(lengths at the real scale: the scene robot is built {scale:g} times larger, scene metres "
                     "are real centimetres; energy is the scene's, in its own joules)")
    return "\n".join(lines)


def model_table(profile: Profile = AUTHORS) -> str:
    """The facts of the profile's body, measured from its compiled model, as text."""
    b = body(profile.body)
    info = model_info(body=b.name)
    if b.name == "micro":
        return "\n".join([
            "body        the micro walker (hexlib.robot)",
            f"mass        {1e6 * info['mass_kg']:.0f} mg",
            f"length      {1e3 * info['length_m']:.1f} mm",
            f"width       {1e3 * info['width_m']:.1f} mm",
            f"height      {1e3 * info['height_m']:.1f} mm",
            f"leg length  {1e3 * C.LEG_LENGTH_M:.2f} mm (hip to foot centre)",
            f"actuators   {info['n_actuators']} (6 vertical, 6 horizontal)",
            f"timestep    {1e3 * info['timestep_s']:.1f} ms",
        ])
    return "\n".join([
        "body        the authors' V-REP scene robot (hexlib.robot.vrep_walker)",
        f"mass        {info['mass_kg']:.2f} kg (+ {info['drive_mass_kg']:.3f} kg of motor drives, outside the robot)",
        f"length      {info['length_m']:.3f} m of scene = {100 * b.length_m:.1f} real cm "
        f"(built {b.scale:g} times the real size)",
        f"width       {info['width_m']:.3f} m",
        f"height      {info['height_m']:.3f} m",
        f"bodies      {info['n_bodies']} (chassis and six closed linkages of four links)",
        f"actuators   {info['n_actuators']} prismatic motors (6 vertical, 6 horizontal), V-REP's law every 5 ms",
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


def standing_check(angles_deg=(0.0, 5.0, 15.0, 20.0, 25.0), duration: float = 1.0,
                   profiles: tuple[Profile, ...] | None = None) -> StandingCheck:
    """The robot standing with R = 0 (constant commands) under each profile (default: both of
    :data:`~hexlib.profiles.PROFILES`), and the micro body under hexlib 0.1's contact for contrast."""
    variants = {p.name: p for p in profiles or PROFILES.values()}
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


def standing_table(check: StandingCheck, duration: float = 1.0) -> str:
    """The standing check as text: mm moved (real scale) in ``duration`` s on each incline (deg), worst gait."""
    lines = [f"distance moved by a standing robot (R = 0) in {duration:g} s, real mm, worst gait, by incline:",
             f"{'variant':28s} " + " ".join(f"{a:>7.0f}°" for a in check.angles_deg)]
    lines += [f"{k:28s} " + " ".join(f"{1e3 * v:8.4f}" for v in d) for k, d in check.displacement_m.items()]
    return "\n".join(lines)


def fastest(rows: list[GaitRow]) -> GaitRow:
    """The row with the highest forward speed."""
    return max(rows, key=lambda r: r.trial.speed_m_s)


# --- The body against the authors' own facts (issue 29): tasks, computed once and kept with the results. ---

#: θ of the mirror scan (Sobol points over the named gaits' box: the independent audit's 128) and of the turning
#: scan (notebook 05's reach samples at this size: 128 over the box and 64 on the turning corner), fixed here before
#: any of their results existed. Notebook 05 measures the reach itself, with a search per direction.
CHECK_SAMPLES = 128
#: The authors' left bias (``walker.py:8``: ``DEFAULT_BIASES = (.925, 1) # To correct for model imbalances``).
AUTHORS_LEFT_BIAS = 0.925
#: Where the climbing check walks: the angles the authors' incline scenes span in steps of 5°.
CLIMB_ANGLES_DEG = (5.0, 10.0, 15.0, 20.0, 25.0)
#: The gait of the mirror and turning scans: the one notebook 05 turns with.
CHECK_GAIT = "tripod"


def _bias_task(config: dict, seed: int, checkpoint, profile: Profile) -> dict:
    """Each named gait at its defaults with R_l = 1 and with the authors' 0.925 (R_r = 1), on flat ground."""
    rows = {"speed_m_s": [], "dy_m": [], "heading_change_rad": []}
    for left in (1.0, config["left_bias"]):
        theta = [np.array([GAITS[g].omega_rad_s, GAITS[g].phase_vh_rad, left, 1.0]) for g in NAMED_GAITS]
        trials = [evaluate_batch(g, [t], duration=config["trial_s"], n_threads=1, profile=profile)[0]
                  for g, t in zip(NAMED_GAITS, theta)]
        for k in rows:
            rows[k].append([getattr(t, k) for t in trials])
    return {k: np.array(v) for k, v in rows.items()}


def _scan_theta(n: int) -> np.ndarray:
    """(n, 4) Sobol θ over the named gaits' box (seed 0: the same scan for every body)."""
    return qmc.scale(qmc.Sobol(4, seed=0).random(n), PARAM_BOUNDS[:, 0], PARAM_BOUNDS[:, 1])


def _mirror_task(config: dict, seed: int, checkpoint, profile: Profile) -> dict:
    """The scan's θ and their mirrors (R_l ↔ R_r): each one's displacement and heading change."""
    theta = _scan_theta(config["n_samples"])
    mirror = theta[:, [0, 1, 3, 2]]
    out = {}
    for name, P in (("", theta), ("mirror_", mirror)):
        trials = evaluate_batch(config["gait"], P, duration=config["trial_s"], n_threads=1, profile=profile)
        out[name + "dx_m"] = np.array([t.dx_m for t in trials])
        out[name + "dy_m"] = np.array([t.dy_m for t in trials])
        out[name + "heading_change_rad"] = np.array([t.heading_change_rad for t in trials])
        out[name + "diverged"] = np.array([t.diverged for t in trials])
    out["theta"] = theta
    return out


def _turning_task(config: dict, seed: int, checkpoint, profile: Profile) -> dict:
    """The turning scan: the displacement of each θ of notebook 05's reach samples in one turning trial."""
    from hexlib.experiments.turning import reach_samples

    theta = reach_samples(config["n_samples"])
    trials = evaluate_batch(config["gait"], theta, duration=config["trial_s"], n_threads=1, profile=profile)
    return {"theta": theta, "dx_m": np.array([t.dx_m for t in trials]), "dy_m": np.array([t.dy_m for t in trials]),
            "diverged": np.array([t.diverged for t in trials])}


def _climb_task(config: dict, seed: int, checkpoint, profile: Profile) -> dict:
    """Each named gait at its defaults up each incline (uphill speed, heading change, whether it fell)."""
    speed, heading, fell = [], [], []
    for a in config["angles_deg"]:
        trials = [evaluate_batch(g, [default_params(g)], scene=Scene("incline", float(a)), duration=config["trial_s"],
                                 n_threads=1, profile=profile)[0] for g in NAMED_GAITS]
        speed.append([t.speed_m_s for t in trials])
        heading.append([t.heading_change_rad for t in trials])
        fell.append([t.diverged for t in trials])
    return {"speed_m_s": np.array(speed), "heading_change_rad": np.array(heading), "diverged": np.array(fell)}


@dataclass(frozen=True)
class Checks:
    """The body against the authors' own facts, under one profile (lengths at the real scale, m).

    Attributes:
        profile: the profile's name.
        length_m: the robot's length (m, real scale).
        walk_s: the bias check's trial length (the profile's notebook-01 trial); turn_s, climb_s: the turning and
            mirror scans' and the climbing check's (its notebook-05 and -04 trials).
        bias: {"speed_m_s", "dy_m", "heading_change_rad"} → (2, G) at R_l = 1 (row 0) and 0.925 (row 1).
        mirror: the mirror scan's arrays (:func:`_mirror_task`).
        turning: the turning scan's arrays (:func:`_turning_task`); targets_m: (5, 2) the authors' 4 m targets at
            this body's scale.
        climb_angles_deg: (A,); climb: {"speed_m_s", "heading_change_rad", "diverged"} → (A, G).
    """

    profile: str
    length_m: float
    walk_s: float
    turn_s: float
    climb_s: float
    bias: dict
    mirror: dict
    turning: dict
    targets_m: np.ndarray
    climb_angles_deg: np.ndarray
    climb: dict

    def closest_to_targets(self) -> np.ndarray:
        """(5,) for each target, the least distance from it at which a θ of the turning scan ended (m)."""
        end = np.column_stack([self.turning["dx_m"], self.turning["dy_m"]])[~self.turning["diverged"]]
        return np.array([np.hypot(*(end - t).T).min() for t in self.targets_m])

    def mirror_asymmetry(self) -> dict:
        """Medians over the mirror scan (pairs where neither diverged): |Δy + Δy′| against |Δy|, and |ψ + ψ′| against
        |ψ| (a mirrored body walks the mirrored path: the sums are 0)."""
        m = self.mirror
        ok = ~(m["diverged"] | m["mirror_diverged"])
        return {"dy_sum_m": float(np.median(np.abs(m["dy_m"] + m["mirror_dy_m"])[ok])),
                "dy_m": float(np.median(np.abs(m["dy_m"])[ok])),
                "heading_sum_rad": float(np.median(np.abs(m["heading_change_rad"] + m["mirror_heading_change_rad"])[ok])),
                "heading_rad": float(np.median(np.abs(m["heading_change_rad"])[ok])),
                "n": int(ok.sum())}


def checks(ctx: RunContext) -> Checks:
    """The checks of the run's body against the authors' facts (each a task, computed once and kept with the
    results): their left bias 0.925 against 1 on every named gait's defaults (``walk_s`` trials); a Sobol scan of
    :data:`CHECK_SAMPLES` θ of the tripod and their mirrors (``curve_s``); notebook 05's reach samples walked toward
    the authors' turning targets (``curve_s``); every named gait's defaults up 5–25° (``incline_s``)."""
    from hexlib.experiments.turning import authors_radius, targets

    lengths = ctx.profile.trials.capped(ctx.budget.max_trial_s)
    walk_s, turn_s, climb_s = lengths.walk_s, lengths.curve_s, lengths.incline_s
    tasks = {
        "check_bias": ({"left_bias": AUTHORS_LEFT_BIAS, "trial_s": walk_s}, _bias_task),
        "check_mirror": ({"gait": CHECK_GAIT, "n_samples": CHECK_SAMPLES, "trial_s": turn_s}, _mirror_task),
        "check_turning": ({"gait": CHECK_GAIT, "n_samples": CHECK_SAMPLES, "trial_s": turn_s}, _turning_task),
        "check_climb": ({"angles_deg": list(CLIMB_ANGLES_DEG), "trial_s": climb_s}, _climb_task),
    }
    done = {}
    for name, (config, fn) in tasks.items():
        done |= ctx.run_tasks({name: config}, fn, desc=f"{NAME} {name.replace('_', ' ')} ({ctx.profile.name})")
    return Checks(profile=ctx.profile.name, length_m=body(ctx.profile.body).length_m, walk_s=walk_s, turn_s=turn_s,
                  climb_s=climb_s, bias=done["check_bias"], mirror=done["check_mirror"], turning=done["check_turning"],
                  targets_m=targets(authors_radius(ctx.profile)), climb_angles_deg=np.array(CLIMB_ANGLES_DEG),
                  climb=done["check_climb"])


def bias_table(c: Checks) -> str:
    """Does the authors' left bias correct the drift? Speed, drift and heading change with R_l = 1 and 0.925."""
    b = c.bias
    lines = [f"the authors' left bias, {c.walk_s:g} s at each gait's defaults (R_r = 1), real scale:",
             f"{'gait':9s} {'R_l':>5s} {'speed mm/s':>10s} {'drift mm':>9s} {'turn deg':>9s}"]
    for k, left in enumerate((1.0, AUTHORS_LEFT_BIAS)):
        for g, gait in enumerate(NAMED_GAITS):
            lines.append(f"{gait:9s} {left:5.3g} {1e3 * b['speed_m_s'][k, g]:10.2f} {1e3 * b['dy_m'][k, g]:9.2f} "
                         f"{np.degrees(b['heading_change_rad'][k, g]):9.1f}")
    better = np.abs(b["heading_change_rad"][1]) < np.abs(b["heading_change_rad"][0])
    lines.append(f"0.925 turns less than 1.0 for {int(better.sum())} of {len(NAMED_GAITS)} gaits "
                 f"(median |turn| {np.degrees(np.median(np.abs(b['heading_change_rad'][1]))):.1f}° against "
                 f"{np.degrees(np.median(np.abs(b['heading_change_rad'][0]))):.1f}°)")
    return "\n".join(lines)


def mirror_text(c: Checks) -> str:
    """How far a mirrored θ (R_l ↔ R_r) is from walking the mirrored path."""
    m = c.mirror_asymmetry()
    return (f"{m['n']} Sobol θ of the {CHECK_GAIT} and their mirrors (R_l ↔ R_r), {c.turn_s:g} s: median |Δy + Δy′| "
            f"{1e3 * m['dy_sum_m']:.3g} mm against a median |Δy| of {1e3 * m['dy_m']:.3g} mm; median |ψ + ψ′| "
            f"{np.degrees(m['heading_sum_rad']):.3g}° against a median |ψ| of {np.degrees(m['heading_rad']):.3g}° "
            "(a mirror-symmetric body: both sums 0)")


def turning_table(c: Checks) -> str:
    """How close the turning scan's θ end to the authors' targets (4 m of scene: 2.2 body lengths)."""
    closest = c.closest_to_targets()
    radius = float(np.hypot(*c.targets_m[0]))
    lines = [f"closest end to the authors' targets ({1e3 * radius:.3g} mm = {radius / c.length_m:.2f} body lengths) "
             f"among {len(c.turning['dx_m'])} θ of {c.turn_s:g} s:",
             f"{'target':>8s} {'closest mm':>10s} {'of radius':>9s}"]
    for t, d in zip(c.targets_m, closest):
        lines.append(f"{np.degrees(np.arctan2(t[1], t[0])):+7.1f}° {1e3 * d:10.3g} {d / radius:9.0%}")
    return "\n".join(lines)


def climb_table(c: Checks) -> str:
    """Each gait's defaults up each incline: uphill speed (mm/s, real scale); (fell) where it diverged."""
    lines = [f"uphill speed at each gait's defaults, {c.climb_s:g} s, mm/s (real scale), by incline:",
             f"{'gait':9s} " + " ".join(f"{a:>8.0f}°" for a in c.climb_angles_deg)]
    for g, gait in enumerate(NAMED_GAITS):
        cells = [f"{1e3 * c.climb['speed_m_s'][a, g]:9.2f}" + ("*" if c.climb["diverged"][a, g] else " ")
                 for a in range(len(c.climb_angles_deg))]
        lines.append(f"{gait:9s} " + "".join(cells))
    if c.climb["diverged"].any():
        lines.append("* fell or flipped (measured up to the fall)")
    return "\n".join(lines)
