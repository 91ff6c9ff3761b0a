"""The authors' experiment as a simulator profile: its hold, joint law, mapping and multipliers."""
import mujoco
import numpy as np
import pytest
from mujoco import rollout

import hexlib
from hexlib import cpg, sim
from hexlib.gaits import GAITS, check_params, default_params, leg_phases_and_amps
from hexlib.profiles import AUTHORS, PROFILES, ROBOT, JointLaw, resolve_profile
from hexlib.robot import Scene, build_spec
from hexlib.robot import constants as C

DT = 1e-3


def _commands(gait, params, seconds=1.0, profile=AUTHORS):
    return sim.joint_commands(gait, check_params(gait, params), int(round(seconds / DT)), DT, profile)[0]


def test_authors_is_the_default_and_unknown_profiles_are_rejected():
    assert resolve_profile() is AUTHORS and resolve_profile("robot") is ROBOT and resolve_profile(ROBOT) is ROBOT
    assert hexlib.evaluate("tripod", duration=0.2).profile == "authors"
    assert hexlib.evaluate("tripod", duration=0.2, profile="robot").profile == "robot"
    with pytest.raises(ValueError, match="profile must be one of authors, robot"):
        hexlib.evaluate("tripod", profile="vrep")
    with pytest.raises(ValueError, match="profile must be one of authors, robot"):
        hexlib.evaluate_batch("tripod", [default_params("tripod")], profile=3)


def test_the_authors_commands_are_held_for_50_ms():
    target = _commands("ripple", [31.0, 1.2, 0.8, 1.0])
    blocks = target.reshape(-1, 50, 12)  # 50 physics steps of 1 ms per CPG update
    assert np.all(blocks == blocks[:, :1])  # piecewise constant within each 50 ms
    assert np.all(np.any(blocks[1:, 0] != blocks[:-1, 0], axis=1))  # and a new command every update
    robot = _commands("ripple", [31.0, 1.2, 0.8, 1.0], profile=ROBOT)
    assert np.mean(np.any(np.diff(robot, axis=0) != 0, axis=1)) > 0.5  # the robot's change every step


def test_the_held_phase_advances_omega_times_50_ms_per_update():
    omega = 31.0
    trace = cpg.integrate(*leg_phases_and_amps("tripod", check_params("tripod", [omega, np.pi / 2, 1, 1])),
                          n_samples=1000, sample_dt_s=DT, update_dt_s=0.05, coupling=AUTHORS.coupling,
                          amplitude_from_rest=False, hold=True)
    steps = np.diff(trace.theta[0, ::50], axis=0)
    np.testing.assert_allclose(steps, omega * 0.05, rtol=1e-12)  # 1.55 rad per update: under Nyquist's π


def test_the_quadrant_mapping_matches_a_hand_calculation():
    # Outputs x + r cos θ rise where −r sin θ > 0, i.e. for θ in (π, 2π).
    rising, falling = 1.5 * np.pi + 0.3, 0.5 * np.pi - 0.2
    cases = {  # (θ_v, θ_h): (vertical shape, horizontal shape), from encode()'s four branches
        (rising, rising): (np.cos(rising), np.cos(rising)),   # both follow
        (falling, rising): (1.0, np.cos(rising)),             # vertical held at max, horizontal follows
        (falling, falling): (1.0, 1.0),                       # both held at max
        (rising, falling): (np.cos(rising), -1.0),            # vertical follows, horizontal held at min
    }
    for (tv, th), (sv, sh) in cases.items():
        theta = np.array([tv] * 6 + [th] * 6)
        shape = cpg.encode_shape(theta, np.ones(12))
        np.testing.assert_allclose(shape[:6], sv)
        np.testing.assert_allclose(shape[6:], sh)
    # The authors' command is −bias·(x + r·s) from the rest pose at the stroke's top-front end (+1).
    trace = cpg.CPGTrace(t_s=np.zeros(1), theta=np.array([[[falling] * 6 + [falling] * 6]]),
                         amplitude=np.ones((1, 1, 12)), offset=np.ones((1, 1, 12)))
    np.testing.assert_allclose(1 - trace.commands("encode"), -1.0)  # both held at max: foot down and back


def test_with_the_authors_mapping_the_stance_is_the_held_maximum():
    target = _commands("tripod", default_params("tripod"))
    v, h = target[:, 0], target[:, 6]
    down = v == v.min()  # FL's foot fully down
    assert 0.3 <= down.mean() <= 0.6
    assert np.all(np.diff(h)[down[1:] & down[:-1]] <= 0)  # while down, the foot only moves back: propulsion


def test_r_multiplies_the_commands_and_leaves_the_coupling_alone():
    full = _commands("tripod", [30.0, np.pi / 2, 1.0, 1.0])
    half = _commands("tripod", [30.0, np.pi / 2, 0.5, 1.0])
    left, right = [0, 1, 2, 6, 7, 8], [3, 4, 5, 9, 10, 11]
    span = lambda c: c.max(axis=0) - c.min(axis=0)  # noqa: E731
    np.testing.assert_allclose(span(half)[left], 0.5 * span(full)[left])
    np.testing.assert_allclose(span(half)[right], span(full)[right])
    np.testing.assert_allclose(half[:, left], 1 - 0.5 * (1 - full[:, left]))  # scaled about the rest pose
    # The coupling: from a generic start the phases evolve the same whatever R is ...
    def phases(profile, amp):
        args = leg_phases_and_amps("tripod", check_params("tripod", [30.0, np.pi / 2, amp, amp]))
        if profile.amplitude == "multiplier":
            args = (*args[:3], np.ones(1), np.ones(1))
        return cpg.integrate(*args, n_samples=200, sample_dt_s=DT, update_dt_s=profile.cpg_dt_s,
                             transient_updates=20, theta0=cpg.THETA0_GENERIC, coupling=profile.coupling,
                             amplitude_from_rest=profile.amplitude_from_rest, hold=profile.hold).theta
    assert np.array_equal(phases(AUTHORS, 0.5), phases(AUTHORS, 1.0))
    # ... whereas with R as oscillator amplitudes (the robot) the coupling w·r changes with it.
    assert not np.allclose(phases(ROBOT, 0.5), phases(ROBOT, 1.0))


def test_the_authors_coupling_locks_a_generic_start_as_their_warm_up_does():
    args = leg_phases_and_amps("wave", check_params("wave", default_params("wave")))
    common = dict(n_samples=100, sample_dt_s=0.05, update_dt_s=0.05, coupling=AUTHORS.coupling,
                  amplitude_from_rest=False, hold=True)
    generic = cpg.integrate(*args, transient_updates=AUTHORS.transient_updates, theta0=cpg.THETA0_GENERIC, **common).theta[0]
    locked = cpg.integrate(*args, transient_updates=AUTHORS.transient_updates, **common).theta[0]
    wrap = lambda a: (a + np.pi) % (2 * np.pi) - np.pi  # noqa: E731
    np.testing.assert_allclose(wrap((generic - generic[:, :1]) - (locked - locked[:, :1])), 0.0, atol=1e-3)


def test_the_joint_law_has_a_closed_form_ramp_then_exponential():
    law = JointLaw(tau_s=0.05, v_max_strokes_s=12.5)
    u = np.full((1, 400, 1), 1.0)
    pos = law.follow(u, DT, start=np.array([[-1.0]]), hold_steps=400)
    vel = law.velocity(u - pos)
    # Error 2 (a full stroke) > v_max τ = 25/s × 0.05 s = 1.25: a ramp at the cap for 0.75/25 = 30 ms ...
    t = DT * np.arange(400)
    ramp = t < 0.03
    np.testing.assert_allclose(pos[0, ramp, 0], -1.0 + 25.0 * t[ramp])
    np.testing.assert_allclose(vel[0, ramp, 0], 25.0)
    # ... then an exponential with τ = 50 ms.
    tail = ~ramp
    np.testing.assert_allclose(1.0 - pos[0, tail, 0], 1.25 * np.exp(-(t[tail] - 0.03) / 0.05), rtol=1e-9)
    # Held segments chain exactly: one long hold equals the same target held in pieces.
    pieces = law.follow(u, DT, start=np.array([[-1.0]]), hold_steps=50)
    np.testing.assert_allclose(pieces, pos, rtol=0, atol=1e-12)


def _floating_model() -> mujoco.MjModel:
    """The robot in zero gravity, its feet 5 mm clear of the ground: the motors alone."""
    spec = build_spec(Scene("flat"))
    spec.option.gravity = [0.0, 0.0, 0.0]
    chassis = spec.body(C.ROOT_BODY)
    chassis.pos = [0.0, 0.0, C.STANDING_HEIGHT_M + 0.005]
    return spec.compile()


@pytest.mark.parametrize("step_strokes", [0.25, 1.0], ids=["small step", "full stroke"])
def test_a_simulated_motor_follows_the_joint_law(step_strokes):
    model = _floating_model()
    joint = C.HORIZONTAL_JOINTS[0]
    k = list(C.ACTUATORS).index(joint)
    stroke = sim.HORIZONTAL_STROKE_M
    law = AUTHORS.joint_law
    n = 500
    target = np.zeros((1, n, 12))
    target[:, :, k] = -1.0 + 2.0 * step_strokes  # a step from one end of the stroke
    start = np.zeros((1, 12))
    start[0, k] = -1.0
    ctrl = law.follow(target, DT, start=start, hold_steps=n) * sim._STROKES
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    adr, dof = model.joint(joint).qposadr[0], model.joint(joint).dofadr[0]
    data.qpos[adr] = -stroke  # the motor starts at the end of its stroke, at rest
    state0 = np.empty(mujoco.mj_stateSize(model, mujoco.mjtState.mjSTATE_FULLPHYSICS))
    mujoco.mj_forward(model, data)
    mujoco.mj_getState(model, data, state0, mujoco.mjtState.mjSTATE_FULLPHYSICS)
    states, _ = rollout.rollout(model, mujoco.MjData(model), state0[None], ctrl)
    q = states[0, :, 1 + adr] / stroke  # stroke units, −1 … 1
    qdot = states[0, :, 1 + model.nq + dof] / (2 * stroke)  # strokes per second
    final = target[0, 0, k]
    error = final - q
    cap = law.v_max_strokes_s
    # The cap is respected and, when the step is big enough, reached; the servo's start-up transient
    # (its first ~6 ms, from rest) may exceed it by a few percent.
    settled = qdot[10:]
    assert settled.max() <= 1.01 * cap and qdot.max() <= 1.05 * cap
    if 2.0 * step_strokes > 2 * cap * law.tau_s:
        assert settled.max() >= 0.99 * cap
    # The tail is an exponential with the law's time constant: fit log(error) over 50–250 ms past the ramp.
    t = DT * np.arange(1, n + 1)
    t_ramp = max(0.0, 2.0 * step_strokes - 2 * cap * law.tau_s) / (2 * cap)
    window = (t > t_ramp + 0.05) & (t < t_ramp + 0.25)
    tau = -1.0 / np.polyfit(t[window], np.log(np.abs(error[window])), 1)[0]
    assert tau == pytest.approx(law.tau_s, rel=0.05)


def test_both_profiles_walk_forward_at_the_authors_defaults():
    for name in PROFILES:
        for gait in GAITS:
            t = hexlib.evaluate(gait, profile=name)
            assert not t.diverged and t.speed_m_s > 0, (name, gait)
