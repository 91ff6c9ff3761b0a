import numpy as np
import pytest

from hexlib import cpg
from hexlib.gaits import GAITS, NAMED_GAITS, check_params, default_params, leg_phases_and_amps

DT = 1e-3


def _trace(gait, params=None, seconds=1.0, theta0=None):
    p = check_params(gait, default_params(gait) if params is None else params)
    return cpg.integrate(*leg_phases_and_amps(gait, p), n_samples=int(seconds / DT), sample_dt_s=DT, theta0=theta0)


def _signal_phase(signal, omega, t):
    """Phase of the fundamental of each column: arg of the projection on e^{i omega t}."""
    return np.angle(np.exp(-1j * omega * t) @ signal)


def _wrap(a):
    return (a + np.pi) % (2 * np.pi) - np.pi


@pytest.mark.parametrize("theta0", [None, cpg.THETA0_GENERIC], ids=["locked start", "generic start"])
@pytest.mark.parametrize("gait", NAMED_GAITS)
def test_steady_state_leg_phases_match_the_gait_table(gait, theta0):
    omega = GAITS[gait].omega_rad_s
    trace = _trace(gait, theta0=theta0)  # from a generic start, the coupling locks it within the transient
    commands = trace.commands()[0]
    # Measured from the motor commands themselves, over whole periods of the steady state.
    n = int(round(2 * np.pi / omega * np.floor(omega * 1.0 / (2 * np.pi)) / DT))
    phase = _signal_phase(commands[:n], omega, trace.t_s[:n])
    g = np.asarray(GAITS[gait].leg_phases)
    np.testing.assert_array_less(np.abs(_wrap((phase[:6] - phase[0]) - (g - g[0]))), 0.05)
    # Each horizontal oscillator lags its vertical one by X.
    np.testing.assert_array_less(np.abs(_wrap(phase[:6] - phase[6:] - GAITS[gait].phase_vh_rad)), 0.05)


def test_free_gait_leg_phases_are_its_parameters():
    g = np.array([0.3, 2.0, 4.0, 1.0, 5.5, 3.3])
    trace = _trace("free", [20.0, np.pi / 2, *g], theta0=cpg.THETA0_GENERIC)
    theta = trace.theta[0, -1]
    np.testing.assert_array_less(np.abs(_wrap((theta[:6] - theta[0]) - (g - g[0]))), 0.05)


def test_phases_advance_at_omega_once_locked():
    trace = _trace("tripod", [17.0, 1.0, 0.7, 0.9], theta0=cpg.THETA0_GENERIC)
    rate = np.diff(trace.theta[0], axis=0) / DT
    np.testing.assert_allclose(rate[-500:], 17.0, atol=1e-3)


def test_amplitudes_follow_the_critically_damped_law():
    t = np.linspace(0, 2, 2001)
    r = cpg.critically_damped(np.array([[0.8]]), t)[0, :, 0]
    dr = np.gradient(r, t)
    ddr = np.gradient(dr, t)
    residual = ddr - cpg.GAIN * (cpg.GAIN / 4 * (0.8 - r) - dr)
    assert np.abs(residual[5:-5]).max() < 0.05 * cpg.GAIN**2 * 0.8 / 4
    assert r[0] == 0 and abs(r[-1] - 0.8) < 1e-6 and np.all(np.diff(r) >= 0)  # no overshoot


def test_left_and_right_amplitudes_scale_their_sides():
    trace = _trace("tripod", [30.0, np.pi / 2, 0.5, 1.0])
    peak = np.abs(trace.commands()[0]).max(axis=0)
    np.testing.assert_allclose(peak[[0, 1, 2, 6, 7, 8]], 0.5, atol=1e-3)   # left legs
    np.testing.assert_allclose(peak[[3, 4, 5, 9, 10, 11]], 1.0, atol=1e-3)  # right legs


def test_with_x_half_pi_only_one_motor_of_a_leg_moves_at_a_time():
    trace = _trace("tripod")
    step = np.abs(np.diff(trace.commands()[0], axis=0))
    moving = step > 1e-3 * step.max()  # ignores the last 0.05% of the amplitude's rise
    both = (moving[:, :6] & moving[:, 6:]).sum(axis=0)
    handovers = 4 * np.ceil(GAITS["tripod"].omega_rad_s * 1.0 / (2 * np.pi))  # 4 per cycle
    assert np.all(both <= handovers)  # one sample at each handover, no more
    assert moving[:, :6].mean() == pytest.approx(0.5, abs=0.05)  # each moves half the cycle


def test_the_locked_pattern_is_a_fixed_point_of_the_coupling():
    rng = np.random.default_rng(1)
    g, x = rng.uniform(0, 2 * np.pi, (5, 6)), rng.uniform(-np.pi, np.pi, 5)
    theta = cpg.locked_phases(g, x)
    phi = cpg.phase_biases(g, x)
    pull = (cpg.coupling_weights() * np.sin(theta[:, None, :] - theta[:, :, None] - phi)).sum(axis=2)
    np.testing.assert_allclose(pull, 0.0, atol=1e-12)


def test_a_generic_start_converges_to_the_locked_start():
    locked = _trace("wave", theta0=None).theta[0]
    generic = _trace("wave", theta0=cpg.THETA0_GENERIC).theta[0]
    rel = (generic - generic[:, :1]) - (locked - locked[:, :1])  # phases relative to FL's vertical
    np.testing.assert_allclose(_wrap(rel[-100:]), 0.0, atol=1e-3)


def test_batch_equals_single_bit_for_bit():
    rng = np.random.default_rng(0)
    p = np.column_stack([rng.uniform(1, 60, 8), rng.uniform(-np.pi, np.pi, 8), rng.uniform(0, 1, (8, 2))])
    for theta0 in (None, cpg.THETA0_GENERIC):
        batch = cpg.integrate(*leg_phases_and_amps("ripple", p), n_samples=500, sample_dt_s=DT, theta0=theta0)
        for k in range(8):
            one = cpg.integrate(*leg_phases_and_amps("ripple", p[k:k + 1]), n_samples=500, sample_dt_s=DT,
                                theta0=theta0)
            assert np.array_equal(one.theta[0], batch.theta[k])
