"""Central pattern generator: 12 coupled phase oscillators, as Yang et al. (2017) built it.

Oscillators 0–5 drive the vertical (lift) motors of legs FL ML BL BR MR FR, oscillators 6–11 the
horizontal (fore/aft) motors of the same legs. Phase dynamics (Kuramoto form), Euler-integrated::

    dθ_i/dt = ω + Σ_j w_ij r_j sin(θ_j − θ_i − φ_ij)

with w = 20 between every pair of vertical oscillators and between each vertical oscillator and
its own leg's horizontal one (horizontal oscillators are not coupled to each other), phase biases
φ_ij = g_j − g_i between legs and φ(v_i, h_i) = −X, φ(h_i, v_i) = +X within a leg. Amplitude r and
offset x follow the critically damped law  r'' = a (a/4 (R − r) − r')  with a = 20; being linear
with constant targets it is evaluated in closed form (the exact solution Euler approximates).

The CPG has no sensory input, so a whole trial's commands are integrated at once, vectorised over
a batch of parameter vectors, after a start-up transient. The authors ran 1000 updates of their
50 ms loop (50 s) so that the network locks to its gait; for consistent phase biases the locked
pattern θ_v = g, θ_h = g − X (up to a common phase) is the network's only stable state, so by default
we start there — where that long transient ends — and integrate on from it. The amplitudes still
rise from zero through their 1 s transient. ``integrate(theta0=THETA0_GENERIC)`` starts from a
generic state instead and shows the coupling pulling it into the pattern.

Two piecewise motor mappings model the limits of the micro actuators (a motor moves while the
other of its leg holds an extreme); :mod:`hexlib.profiles` says which profile uses which:

* :func:`saturated_shape` (the ``robot`` profile): each output x + r cos θ is saturated at x ± r after
  scaling the cosine by √2, so a motor moves only while its phase is within π/4 of a zero crossing.
  With X = π/2 exactly one motor of a leg moves at a time and the foot traces a rectangle.
* :func:`encode_shape` (the ``authors`` profile): the authors' ``CpgController.encode()``, which picks
  a quadrant from the signs of the two outputs' time derivatives.

The authors' network differs in three numbers, all set by :class:`hexlib.profiles.Profile`: one Euler
update per 50 ms (``update_dt_s``) held between updates (``hold``), amplitudes that start at their
targets (``amplitude_from_rest=False``), and an effective coupling of 20 × 0.04 = 0.8 rad/s.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hexlib import libm
from hexlib.gaits import LEFT_LEGS

N_LEGS = 6
N_OSC = 12
COUPLING = 20.0
GAIN = 20.0
SATURATION = np.sqrt(2.0)
#: Euler step of the network (s): 100 Hz, five times finer than the authors' 20 Hz V-REP loop, and
#: stable (|λ| dt ≤ 1.4 < 2 for the strongest coupling, 7 × 20 /s).
UPDATE_DT_S = 0.01
#: Start-up transient (updates, 1 s): amplitudes reach 99.95% of their targets, phases lock.
TRANSIENT_UPDATES = 100
#: Below this coupling rate (rad/s) the network counts as phase-locked: every phase then advances
#: at ω, so the rest is extrapolated instead of integrated. The neglected correction is the
#: remaining deviation, about rate / λ ≈ 6e-6 rad for the slowest mode here (λ ≈ 18 /s at R = 1):
#: a few nanometres of motor stroke.
LOCK_TOL_RAD_S = 1e-4
LOCK_CHECK_EVERY = 10
#: A generic start (golden-ratio spread), for showing convergence. A symmetric start (all equal)
#: would sit on an unstable equilibrium of the tripod's coupling.
THETA0_GENERIC = 2 * np.pi * ((np.arange(N_OSC) * 0.6180339887498949) % 1.0)


def locked_phases(leg_phases: np.ndarray, phase_vh: np.ndarray) -> np.ndarray:
    """(n, 12) the phase-locked state of the network: θ_v = g, θ_h = g − X."""
    return np.concatenate([leg_phases, leg_phases - phase_vh[:, None]], axis=1)


def coupling_weights() -> np.ndarray:
    """(12, 12) coupling weights w_ij (zero diagonal)."""
    return _WEIGHTS.copy()


def _coupling_weights() -> np.ndarray:
    w = np.zeros((N_OSC, N_OSC))
    w[:N_LEGS, :N_LEGS] = COUPLING
    np.fill_diagonal(w, 0.0)
    legs = np.arange(N_LEGS)
    w[legs, legs + N_LEGS] = COUPLING
    w[legs + N_LEGS, legs] = COUPLING
    return w


_WEIGHTS = _coupling_weights()


def phase_biases(leg_phases: np.ndarray, phase_vh: np.ndarray) -> np.ndarray:
    """Phase biases φ_ij of a batch.

    Args:
        leg_phases: (n, 6) gait phases g (rad).
        phase_vh: (n,) vertical–horizontal phase difference X (rad).

    Returns:
        (n, 12, 12) biases; entries without coupling are zero.
    """
    n = leg_phases.shape[0]
    phi = np.zeros((n, N_OSC, N_OSC))
    phi[:, :N_LEGS, :N_LEGS] = leg_phases[:, None, :] - leg_phases[:, :, None]
    legs = np.arange(N_LEGS)
    phi[:, legs, legs + N_LEGS] = -phase_vh[:, None]
    phi[:, legs + N_LEGS, legs] = phase_vh[:, None]
    return phi


def amplitude_targets(amp_left: np.ndarray, amp_right: np.ndarray) -> np.ndarray:
    """(n, 12) amplitude targets R: R_l for the left legs' two oscillators, R_r for the right."""
    left = np.zeros(N_OSC, dtype=bool)
    left[list(LEFT_LEGS)] = True
    left[[i + N_LEGS for i in LEFT_LEGS]] = True
    return np.where(left[None, :], amp_left[:, None], amp_right[:, None])


def critically_damped(target: np.ndarray, t: np.ndarray, gain: float = GAIN) -> np.ndarray:
    """Exact solution of  y'' = a (a/4 (Y − y) − y')  from rest at 0.

    Args:
        target: (n, k) targets Y.
        t: (T,) times (s).

    Returns:
        (n, T, k) values y(t) = Y (1 − (1 + a t / 2) e^{−a t / 2}).
    """
    s = 1.0 - (1.0 + 0.5 * gain * t) * libm.exp(-0.5 * gain * t)
    return target[:, None, :] * s[None, :, None]


def _interpolate(kept: np.ndarray, update_dt_s: float, sample_dt_s: float, n_samples: int) -> np.ndarray:
    """Linear interpolation of (n, K, 12) update-rate phases at ``n_samples`` sample times."""
    ratio = update_dt_s / sample_dt_s
    m = int(round(ratio))
    if abs(ratio - m) < 1e-9 and m >= 1:  # samples divide the update step: broadcast, no gathering
        frac = np.arange(m) / m
        step = kept[:, 1:] - kept[:, :-1]
        fine = kept[:, :-1, None, :] + frac[None, None, :, None] * step[:, :, None, :]
        return fine.reshape(kept.shape[0], -1, kept.shape[2])[:, :n_samples]
    pos = sample_dt_s * np.arange(n_samples) / update_dt_s
    i0 = np.floor(pos).astype(int)
    frac = (pos - i0)[None, :, None]
    return kept[:, i0] + frac * (kept[:, i0 + 1] - kept[:, i0])


@dataclass(frozen=True)
class CPGTrace:
    """Oscillator states over the commanded window (after the transient).

    Attributes:
        t_s: (T,) time since the end of the transient (s).
        theta: (n, T, 12) phases (rad, unwrapped).
        amplitude: (n, T, 12) amplitudes r.
        offset: (n, T, 12) offsets x.
    """

    t_s: np.ndarray
    theta: np.ndarray
    amplitude: np.ndarray
    offset: np.ndarray

    @property
    def output(self) -> np.ndarray:
        """(n, T, 12) raw oscillator outputs x + r cos θ."""
        return self.offset + self.amplitude * libm.cos(self.theta)

    def commands(self, mapping: str = "saturated") -> np.ndarray:
        """(n, T, 12) motor commands x + r·s in [x − r, x + r]: s from ``mapping`` ("saturated", "encode",
        or "none" for the raw cos θ)."""
        shapes = {"saturated": saturated_shape, "encode": lambda th: encode_shape(th, self.amplitude), "none": libm.cos}
        shape = shapes[mapping](self.theta)
        shape *= self.amplitude
        shape += self.offset
        return shape


def saturated_shape(theta: np.ndarray) -> np.ndarray:
    """(…, 12) clip(√2 cos θ, −1, 1): each motor moves only within π/4 of its output's zero crossings."""
    return np.clip(SATURATION * libm.cos(theta), -1.0, 1.0)


def encode_shape(theta: np.ndarray, amplitude: np.ndarray) -> np.ndarray:
    """(…, 12) the authors' ``CpgController.encode()`` as a shape s, the command being x + r·s.

    Per leg, from the signs of the outputs' time derivatives d/dt (x + r cos θ) ∝ −r sin θ
    (``Oscillator.d_output``; "rising" means strictly positive, as ``np.sign(...) == 1``):

    ============================  ====================  ======================
    vertical v, horizontal h      vertical command      horizontal command
    ============================  ====================  ======================
    v rising, h rising            follows (cos θ_v)     follows (cos θ_h)
    v falling, h rising           held at max (+1)      follows (cos θ_h)
    v falling, h falling          held at max (+1)      held at max (+1)
    v rising, h falling           follows (cos θ_v)     held at min (−1)
    ============================  ====================  ======================

    Args:
        theta: (…, 12) phases, vertical oscillators first.
        amplitude: (…, 12) amplitudes r (only their sign matters: r = 0 counts as not rising).

    Returns:
        (…, 12) shapes in [−1, 1].
    """
    cos, sin = libm.cos_sin(theta)
    rising = -amplitude * sin > 0
    v_rise, h_rise = rising[..., :N_LEGS], rising[..., N_LEGS:]
    out = np.empty_like(cos)
    out[..., :N_LEGS] = np.where(v_rise, cos[..., :N_LEGS], 1.0)
    out[..., N_LEGS:] = np.where(h_rise, cos[..., N_LEGS:], np.where(v_rise, -1.0, 1.0))
    return out


def integrate(omega, phase_vh, leg_phases, amp_left, amp_right, n_samples: int, sample_dt_s: float,
              update_dt_s: float = UPDATE_DT_S, transient_updates: int = TRANSIENT_UPDATES,
              theta0: np.ndarray | None = None, coupling: float = COUPLING, amplitude_from_rest: bool = True,
              hold: bool = False, offset: float = 0.0) -> CPGTrace:
    """Integrate the CPG for a batch of parameter vectors.

    The network is Euler-updated every ``update_dt_s``. The commands are sampled every
    ``sample_dt_s`` (the physics step): with ``hold`` each sample takes the state of the last update
    (the authors' loop); otherwise the phases are interpolated linearly between updates (exact once
    the network is phase-locked, when every phase advances at ω) and amplitudes are in closed form.

    Args:
        omega: (n,) frequency ω (rad/s).
        phase_vh: (n,) vertical–horizontal phase difference X (rad).
        leg_phases: (n, 6) leg phases g (rad).
        amp_left, amp_right: (n,) amplitude targets.
        n_samples: number of samples kept after the transient.
        sample_dt_s: sampling interval of the kept samples (s).
        update_dt_s: Euler step of the network (s).
        transient_updates: updates run and discarded first.
        theta0: (12,) or (n, 12) start phases; default the locked pattern (see the module docstring).
        coupling: coupling weight w at unit amplitude (rad/s): the coupling term is w r_j sin(…).
        amplitude_from_rest: amplitudes and offsets rise from zero by the critically damped law
            (else they start at their targets, as the authors' oscillators do).
        hold: sample-and-hold the updates instead of interpolating the phases.
        offset: the oscillators' offset target x (same for all).

    Returns:
        The trace of the ``n_samples`` samples after the transient.
    """
    omega = np.asarray(omega, dtype=float)
    n = omega.shape[0]
    targets = amplitude_targets(np.asarray(amp_left, float), np.asarray(amp_right, float))
    leg_phases, phase_vh = np.asarray(leg_phases, float), np.asarray(phase_vh, float)
    # Every amplitude follows the same law, r_j(t) = R_j s(t): fold w R_j into the weights,
    # A_ij = w_ij R_j e^{-i phi_ij}, so the coupling sum is s(t) Im(e^{-i theta_i} (A e^{i theta})_i).
    a = (coupling / COUPLING) * _WEIGHTS[None] * targets[:, None, :] * libm.expi(-phase_biases(leg_phases, phase_vh))

    t_keep = sample_dt_s * np.arange(n_samples)
    n_kept = int(np.ceil(t_keep[-1] / update_dt_s)) + 2 if n_samples else 1
    total = transient_updates + n_kept
    rise = _rise(update_dt_s * np.arange(total), amplitude_from_rest)
    start = locked_phases(leg_phases, phase_vh) if theta0 is None else np.broadcast_to(theta0, (n, N_OSC))
    kept = _phases(a, start, omega * update_dt_s, update_dt_s * rise, transient_updates, n_kept)
    if hold:
        idx = np.floor(t_keep / update_dt_s + 1e-9).astype(int)
        theta_s = kept[:, idx]
        level = rise[transient_updates + idx]
    else:
        theta_s = _interpolate(kept, update_dt_s, sample_dt_s, n_samples)
        level = _rise(transient_updates * update_dt_s + t_keep, amplitude_from_rest)
    amp = targets[:, None, :] * level[None, :, None]
    return CPGTrace(t_s=t_keep, theta=theta_s, amplitude=amp, offset=offset * np.broadcast_to(level[None, :, None], amp.shape))


def _rise(t: np.ndarray, from_rest: bool) -> np.ndarray:
    """(T,) fraction of its target an amplitude has reached at times t: the law from rest, or 1."""
    return critically_damped(np.ones((1, 1)), t)[0, :, 0] if from_rest else np.ones_like(t)


def _pull(a_re: np.ndarray, a_im: np.ndarray, theta: np.ndarray) -> np.ndarray:
    """(n, 12) coupling rates Im(e^{-iθ_i} Σ_j A_ij e^{iθ_j}) in real arithmetic (no BLAS: see :mod:`hexlib.libm`)."""
    c, s = libm.cos_sin(theta)
    re = libm.dot(a_re, c[:, None, :]) - libm.dot(a_im, s[:, None, :])
    im = libm.dot(a_re, s[:, None, :]) + libm.dot(a_im, c[:, None, :])
    return im * c - re * s


def _phases(a: np.ndarray, start: np.ndarray, drive: np.ndarray, ramp_dt: np.ndarray, transient: int,
            n_kept: int) -> np.ndarray:
    """(n, n_kept, 12) phases at the updates after the transient (Euler, then extrapolated once locked).

    Args:
        a: (n, 12, 12) complex coupling matrices (weights × amplitude targets × e^{-i φ}).
        start: (n, 12) phases at update 0.
        drive: (n,) phase advance per update, ω dt (rad).
        ramp_dt: (total,) dt × the amplitudes' rise at each update.
        transient: updates discarded first.
        n_kept: updates kept.
    """
    n, total = start.shape[0], transient + n_kept
    history = np.empty((total, n, N_OSC))
    history[0] = start
    locked_at = np.full(n, total)
    step = drive[:, None]
    a_re, a_im = a.real.copy(), a.imag.copy()
    for k in range(total):
        theta = history[k]
        pull = _pull(a_re, a_im, theta)  # rad/s at full amplitude
        if k % LOCK_CHECK_EVERY == 0:
            locked_at[(locked_at == total) & (np.abs(pull).max(axis=1) < LOCK_TOL_RAD_S)] = k
            if (locked_at < total).all():
                break
        if k + 1 < total:
            np.add(theta, step + ramp_dt[k] * pull, out=history[k + 1])
    # Phase-locked: the coupling vanishes and every phase advances at ω from then on.
    rows = np.arange(transient, total)
    steps = rows[:, None] - locked_at[None, :]
    lock_phase = history[np.minimum(locked_at, k), np.arange(n)]
    kept = np.where((steps > 0)[..., None], lock_phase[None] + np.maximum(steps, 0)[..., None] * step[None],
                    history[transient:])
    return kept.transpose(1, 0, 2)
