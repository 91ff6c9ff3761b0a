"""Simulator profiles: which experiment a trial reproduces — the authors' or the physical robot's.

The same MuJoCo robot (:mod:`hexlib.robot`) can be driven two ways. A :class:`Profile` names every
part of the command path that differs between them, so a reader (and notebook 08) can switch the
parts one at a time:

``authors`` (the default) — the experiment the paper reports, read from the authors' code and
V-REP scenes (github.com/bhyang/microrobot-locomotion):

* the CPG is Euler-updated once per 50 ms simulation step (``cpg.py``: ``STEP_SIZE = .05``) and its
  commands are held between updates (``objective_functions.py``: set the 12 targets, advance V-REP
  one step, update the CPG once) — a 20 Hz zero-order hold;
* the oscillators start at their amplitude and offset (``cpg.py``: ``self.r = self.R``,
  ``self.x = self.X``, both 0.04 in ``cpg_gaits.py``), so the effective coupling is
  ``COUPLING_WEIGHT`` × r = 20 × 0.04 = 0.8 rad/s, whatever R_l and R_r are;
* each leg's output pair goes through ``CpgController.encode()``, which picks a quadrant from the
  signs of both outputs' time derivatives (see :func:`hexlib.cpg.encode_shape`);
* R_l and R_r are ``Walker.set_left_bias`` / ``set_right_bias``: multipliers of the left and right
  legs' motor commands (``walker.py``: ``setPos(-dist * self.bias_factor)``), not CPG amplitudes;
* the motors follow V-REP's joint position loop (:class:`JointLaw`);
* the start is phase-locked: their 1000 warm-up updates lock every gait, so hexlib starts there.

``robot`` — the physical-robot variant (hexlib 0.1's model): a 100 Hz CPG whose phases are
interpolated at the physics rate, R as oscillator amplitudes (with the coupling w·r), the saturated
√2·cos mapping, and the robot's own millisecond position servos (the MJCF's actuators).

Both profiles use the MJCF's contact (elliptic cone with no-slip iterations; the reasons are in
:mod:`hexlib.robot`), which holds a standing robot on a slope; :data:`LEGACY_CONTACT` is hexlib 0.1's,
which let it creep downhill (kept for the ablation of notebook 08).

    >>> import hexlib
    >>> hexlib.evaluate("tripod", profile="robot").speed_m_s > 0
    True
    >>> from hexlib.profiles import PROFILES
    >>> PROFILES["authors"].replace(joint_law=None).name   # an ablation: the authors' loop, ms servos
    'authors-no-joint-law'
"""
from __future__ import annotations

import dataclasses
import json
import re
from dataclasses import dataclass

import numpy as np

from hexlib import libm
from hexlib.robot import constants as C

MAPPINGS = ("saturated", "encode")
AMPLITUDE_MODES = ("cpg", "multiplier")
BODIES = ("micro", "scene")
#: What the experiments score (:mod:`hexlib.experiments.objectives`): hexlib's objectives, or the authors' as their
#: code computes them.
OBJECTIVES = ("hexlib", "authors")


@dataclass(frozen=True)
class JointLaw:
    """V-REP's joint position loop: the motor's velocity is v = clip(e / τ, ±v_max), e = target − q.

    In the authors' scenes every motor is a prismatic joint in force mode with V-REP's position
    loop, P = 0.1, I = D = 0, max velocity 1 m/s, max force 100 N (decoded from ``scenes/*.ttt``),
    under Bullet's 5 ms internal step: v = P·e/dt = 20 s⁻¹·e, a first-order lag of τ = 50 ms. A
    command spans 0–0.08 (``cpg_gaits.py``: x = r = 0.04), so 1 m/s is 12.5 command ranges per second
    (both from :mod:`hexlib.robot.constants`). The scene robot's motors apply the law to their actual
    positions (:func:`hexlib.sim.control`); on the micro body hexlib applies it at the real robot's scale,
    one command range a motor's full stroke, as the path its servos track (:meth:`follow`).

    Attributes:
        tau_s: time constant τ of the lag (s).
        v_max_strokes_s: velocity cap (full strokes per second).
    """

    tau_s: float = 1.0 / C.LAW_GAIN_S
    v_max_strokes_s: float = C.LAW_MAX_VELOCITY / (2 * C.STROKE_M)

    def __post_init__(self):
        for name in ("tau_s", "v_max_strokes_s"):
            v = getattr(self, name)
            if not (np.isfinite(v) and v > 0):
                raise ValueError(f"{name} must be a positive finite number; got {v!r}")

    def follow(self, target: np.ndarray, dt_s: float, start: np.ndarray, hold_steps: int = 1) -> np.ndarray:
        """Positions of joints that follow ``target`` under the law, exactly.

        The target is taken as constant over runs of ``hold_steps`` samples (a held command), and
        over each sample otherwise; between changes the law has a closed form — a ramp at v_max while
        |e| > v_max·τ, then an exponential with time constant τ — so the solution is exact at every
        sample, whatever the step.

        Args:
            target: (n, T, k) targets in stroke units (a full stroke = 2, from −1 to 1).
            dt_s: sample interval (s).
            start: (n, k) positions at the first sample.
            hold_steps: samples per held command (target[:, j] constant within each run).

        Returns:
            (n, T, k) positions at the sample times (stroke units).
        """
        n, T, k = target.shape
        m = max(1, int(hold_steps))
        u = target[:, ::m]  # (n, runs, k): one value per run
        e0 = np.empty_like(u)  # the error at the start of each run
        y = np.asarray(start, dtype=float)
        for r in range(u.shape[1]):
            e0[:, r] = u[:, r] - y
            y = u[:, r] - self.error_after(e0[:, r], m * dt_s)
        e = self.error_after(e0[:, :, None, :], dt_s * np.arange(m)[None, None, :, None])
        return (u[:, :, None, :] - e).reshape(n, -1, k)[:, :T]

    @property
    def v_max(self) -> float:
        """The velocity cap in stroke units per second (a whole stroke spans 2)."""
        return 2.0 * self.v_max_strokes_s

    def velocity(self, error) -> np.ndarray:
        """The law itself: the joint velocity (stroke units/s) for an error target − q."""
        return np.clip(np.asarray(error) / self.tau_s, -self.v_max, self.v_max)

    def error_after(self, e0, t) -> np.ndarray:
        """The error e(t) = target − q after time t from e(0) = e0, the target held (broadcasts).

        Args:
            e0: initial errors (stroke units).
            t: times since then (s).
        """
        ramp_error = self.v_max * self.tau_s  # above this error the velocity is capped
        mag = np.abs(e0)
        t_ramp = np.maximum(mag - ramp_error, 0.0) / self.v_max  # time spent at the cap
        t = np.asarray(t, dtype=float)
        lin = mag - self.v_max * t
        exp = np.minimum(mag, ramp_error) * libm.exp(-np.maximum(t - t_ramp, 0.0) / self.tau_s)
        return np.sign(e0) * np.where(t < t_ramp, lin, exp)


@dataclass(frozen=True)
class Contact:
    """Foot–ground contact and the solver settings that go with it.

    Attributes:
        solref: (timeconst s, dampratio) of every contact.
        solimp: (dmin, dmax, width m, midpoint, power) of every contact.
        cone: "pyramidal" or "elliptic" friction cone.
        noslip_iterations: MuJoCo's no-slip post-processing iterations (0: off).
        impratio: frictional-to-normal impedance ratio (elliptic cones).
    """

    solref: tuple[float, float]
    solimp: tuple[float, float, float, float, float]
    cone: str
    noslip_iterations: int
    impratio: float = 1.0

    def __post_init__(self):
        if self.cone not in ("pyramidal", "elliptic"):
            raise ValueError(f"cone must be 'pyramidal' or 'elliptic'; got {self.cone!r}")


#: hexlib 0.1's contact: soft pyramidal friction, critically damped 2 ms contacts at a 1 ms step. A
#: standing robot crept downhill at 0.23, 0.76, 1.6 and 3.7 mm/s on 5°, 15°, 20° and 25° — see
#: :mod:`hexlib.robot` for why, and for the contact that replaced it.
LEGACY_CONTACT = Contact(solref=(0.002, 1.0), solimp=(0.95, 0.99, 0.0001, 0.5, 2.0), cone="pyramidal",
                         noslip_iterations=0)


@dataclass(frozen=True)
class TrialLengths:
    """How long one trial of each experiment walks (s): a profile's experiment, like its command path.

    Every objective stays in m/s (the distance over the trial divided by its length), so profiles with
    different lengths compare.

    Attributes:
        walk_s: 01 (BO walking) and 00's landscapes, which explain 01.
        fronts_s: 02 (ParEGO speed–energy fronts).
        free_s: 03 (free gait discovery).
        incline_s: 04 (incline cBO).
        curve_s: 05 (curving cBO), and 06 and 07, whose primitives are 05's trials.
    """

    walk_s: float
    fronts_s: float
    free_s: float
    incline_s: float
    curve_s: float

    def __post_init__(self):
        for f in dataclasses.fields(self):
            v = getattr(self, f.name)
            if not (isinstance(v, (int, float)) and np.isfinite(v) and 0.05 <= v <= 30.0):
                raise ValueError(f"{f.name} must be a trial length in [0.05, 30] s; got {v!r}")

    def capped(self, max_s: float | None) -> "TrialLengths":
        """These lengths, each at most ``max_s`` (None: unchanged) — the smoke budget's short trials."""
        if max_s is None:
            return self
        return TrialLengths(**{f.name: min(getattr(self, f.name), max_s) for f in dataclasses.fields(self)})


#: The paper's text: speed is the "distance traveled after 1 s" (Sec. 5), for every experiment.
PAPER_TRIALS = TrialLengths(walk_s=1.0, fronts_s=1.0, free_s=1.0, incline_s=1.0, curve_s=1.0)
#: The authors' code (github.com/bhyang/microrobot-locomotion), steps of 50 ms:
#: ``normal.py:19`` (Fig. 2) ``steps=400``, 20 s; ``discovery.py:19`` (Fig. 4) 20 s; ``incline.py`` →
#: ``objective_functions.py:159–202`` (Figs. 5, 6a) 100 steps, 5 s; ``turning.py`` →
#: ``objective_functions.py:211–281`` (Fig. 6b) 100 steps, 5 s. For Fig. 3 ``moo.py:19`` runs ``steps=2``
#: (0.1 s), too short to measure a gait — its first two CPG updates, before a single stride — so 02 walks
#: as long as ``discovery.py``, which scores the same [distance, energy] pair, and as 01 and 03, whose best
#: gaits notebook 03 compares with 02's (docs/reproduction.md, "Trial lengths").
AUTHORS_TRIALS = TrialLengths(walk_s=20.0, fronts_s=20.0, free_s=20.0, incline_s=5.0, curve_s=5.0)


@dataclass(frozen=True)
class Profile:
    """Everything that differs between the authors' experiment and the physical robot.

    Attributes:
        name: the profile's name (ablations derived with :meth:`replace` get a descriptive one).
        cpg_dt_s: Euler step of the CPG network (s).
        hold: True: each update's commands are held until the next (zero-order hold); False: the
            phases are interpolated and the commands computed at every physics step.
        coupling: coupling weight at unit oscillator amplitude (rad/s); the phase coupling is
            ``coupling`` × r_j.
        amplitude_from_rest: True: amplitudes and offsets rise from zero through the start-up
            transient (the critically damped law); False: they start at their targets.
        transient_updates: CPG updates run before the trial (the start-up transient).
        mapping: "encode" (the authors' quadrant mapping) or "saturated" (√2·cos saturated at ±1).
        amplitude: "multiplier" (R_l, R_r scale the legs' motor commands) or "cpg" (R_l, R_r are the
            oscillators' amplitude targets, and scale the coupling).
        joint_law: the motors' law (:class:`JointLaw`), or None for the MJCF's own servos.
        contact: the micro body's foot–ground contact, or None for the body's own (see :mod:`hexlib.robot`).
        trials: each experiment's trial length (:class:`TrialLengths`).
        body: the robot it drives: "micro" (the real robot's model) or "scene" (the authors' V-REP scene
            robot, :mod:`hexlib.robot.bodies`).
        objectives: what the experiments score: "hexlib" or "authors" (their code's: no turn penalty in free
            gait discovery, no drift penalty uphill, their motor energy; :mod:`hexlib.experiments.objectives`).
    """

    name: str
    cpg_dt_s: float
    hold: bool
    coupling: float
    amplitude_from_rest: bool
    transient_updates: int
    mapping: str
    amplitude: str
    joint_law: JointLaw | None
    contact: Contact | None = None
    trials: TrialLengths = PAPER_TRIALS
    body: str = "micro"
    objectives: str = "hexlib"

    def __post_init__(self):
        if self.body not in BODIES:
            raise ValueError(f"body must be one of {', '.join(BODIES)}; got {self.body!r}")
        if self.objectives not in OBJECTIVES:
            raise ValueError(f"objectives must be one of {', '.join(OBJECTIVES)}; got {self.objectives!r}")
        if self.body == "scene" and (self.joint_law is None or self.contact is not None):
            raise ValueError("the scene robot's motors follow V-REP's law (joint_law may not be None) on the scene's "
                             f"own contact (contact must be None); got joint_law {self.joint_law!r}, "
                             f"contact {self.contact!r}")
        if self.mapping not in MAPPINGS:
            raise ValueError(f"mapping must be one of {', '.join(MAPPINGS)}; got {self.mapping!r}")
        if self.amplitude not in AMPLITUDE_MODES:
            raise ValueError(f"amplitude must be one of {', '.join(AMPLITUDE_MODES)}; got {self.amplitude!r}")
        if not (np.isfinite(self.cpg_dt_s) and 0 < self.cpg_dt_s <= 0.1):
            raise ValueError(f"cpg_dt_s must be in (0, 0.1] s; got {self.cpg_dt_s!r}")
        if not re.fullmatch(r"[A-Za-z0-9][A-Za-z0-9_.+-]*", self.name):
            raise ValueError(f"name must be letters, digits and _ . + - (it names a results folder); got {self.name!r}")

    def replace(self, name: str | None = None, **changes) -> "Profile":
        """A variant with some parts changed; named after what changed unless ``name`` is given."""
        if name is None:
            name = "-".join([self.name] + [_change_label(k, v) for k, v in sorted(changes.items())])
        return dataclasses.replace(self, name=name, **changes)

    def as_dict(self) -> dict:
        """JSON-ready description (what results record)."""
        return json.loads(json.dumps(dataclasses.asdict(self)))

    def as_config(self) -> dict:
        """What a task's results depend on: :meth:`as_dict` without the trial lengths, since each task's config
        carries the one length its trials walk (its ``trial_s``)."""
        return {k: v for k, v in self.as_dict().items() if k != "trials"}

    @classmethod
    def from_dict(cls, doc: dict) -> "Profile":
        """The profile described by :meth:`as_dict` (inverse of it)."""
        doc = dict(doc)
        law, contact = doc.pop("joint_law"), doc.pop("contact")
        doc["trials"] = TrialLengths(**doc["trials"]) if "trials" in doc else PAPER_TRIALS
        return cls(**doc, joint_law=None if law is None else JointLaw(**law),
                   contact=None if contact is None else Contact(**{k: tuple(v) if isinstance(v, list) else v
                                                                   for k, v in contact.items()}))


def _change_label(field: str, value) -> str:
    if value is None:
        return f"no-{field.replace('_', '-')}"
    if isinstance(value, bool):
        return f"{'' if value else 'no-'}{field.replace('_', '-')}"
    if isinstance(value, (str, int, float)):
        return f"{field.replace('_', '-')}-{value}"
    return field.replace("_", "-")


#: The authors' experiment whole (module docstring): their V-REP scene's robot (:data:`hexlib.robot.bodies.SCENE`)
#: with its motors' law, the 20 Hz hold, encode(), R as multipliers, their objectives, and the trial lengths of
#: their code (:data:`AUTHORS_TRIALS`: 20 s for 01–03, 5 s for 04–07).
AUTHORS = Profile(name="authors", cpg_dt_s=0.05, hold=True, coupling=20.0 * 0.04, amplitude_from_rest=False,
                  transient_updates=1000, mapping="encode", amplitude="multiplier", joint_law=JointLaw(),
                  trials=AUTHORS_TRIALS, body="scene", objectives="authors")
#: The authors' control loop, objectives and trial lengths on the real micro robot's body (hexlib's ``authors``
#: until the scene robot was modelled): notebook 08 measures what the body changes (``authors-micro`` against
#: ``authors``).
AUTHORS_MICRO = AUTHORS.replace(name="authors-micro", body="micro")
#: The authors' loop on the micro body at the paper's stated 1 s trials (:data:`PAPER_TRIALS`), as the ``robot``
#: profile walks: notebook 08 measures each part of the loop at 1 s, and the trial lengths as a part of their own
#: (``authors-1s`` against ``authors-micro``).
AUTHORS_1S = AUTHORS_MICRO.replace(name="authors-1s", trials=PAPER_TRIALS)
#: The physical robot: 100 Hz CPG sampled at the physics rate, R as amplitudes, saturated mapping, ms servos,
#: and the paper's 1 s trials (nothing about the physical robot asks for another length).
ROBOT = Profile(name="robot", cpg_dt_s=0.01, hold=False, coupling=20.0, amplitude_from_rest=True,
                transient_updates=100, mapping="saturated", amplitude="cpg", joint_law=None)
PROFILES: dict[str, Profile] = {"authors": AUTHORS, "robot": ROBOT}
DEFAULT_PROFILE = "authors"


def resolve_profile(profile: "str | Profile" = DEFAULT_PROFILE) -> Profile:
    """The profile named ``profile``, or ``profile`` itself (for boundary code: the public trial functions, the
    command line, :func:`hexlib.experiments.context.resolve`; everything below takes a :class:`Profile`).

    Raises:
        ValueError: an unknown name; the message lists the allowed ones.
    """
    if isinstance(profile, Profile):
        return profile
    if not isinstance(profile, str) or profile not in PROFILES:
        raise ValueError(f"profile must be one of {', '.join(PROFILES)}; got {profile!r}")
    return PROFILES[profile]
