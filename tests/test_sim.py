import dataclasses

import numpy as np
import pytest
from scipy.stats import qmc

import hexlib
from hexlib import sim
from hexlib.gaits import ALL_GAITS, GAITS, NAMED_GAITS, param_bounds
from hexlib.profiles import LEGACY_CONTACT, PROFILES
from hexlib.robot import Scene, build_model
from hexlib.robot import constants as C
from hexlib.robot.bodies import SCENE, body
from hexlib.robot.scene import as_scene

def _sobol(gait, n, seed=0):
    b = param_bounds(gait)
    return qmc.scale(qmc.Sobol(len(b), seed=seed).random(n), b[:, 0], b[:, 1])


def _same(a: sim.Trial, b: sim.Trial) -> bool:
    return all(np.array_equal(getattr(a, f.name), getattr(b, f.name)) for f in dataclasses.fields(a))


@pytest.mark.parametrize("profile, body_lengths_s", [("authors", 0.1), ("robot", 0.2)])
def test_the_tripod_walks_forward_at_its_defaults(profile, body_lengths_s):
    t = hexlib.evaluate("tripod", profile=profile)
    assert not t.diverged
    assert t.speed_m_s >= body_lengths_s * body(PROFILES[profile].body).length_m
    assert abs(t.drift_m) < 0.05 * abs(t.dx_m)
    assert abs(t.heading_change_rad) < np.radians(3)


#: What a motor's work in 0.5 s of ripple is on each body: micro-joules for the 200 mg robot; tens of joules for the
#: 10 kg scene robot, whose energy stays at its own (model) scale, as the authors' code measured it.
ENERGY_RANGE_J = {"robot": (0.0, 1e-3), "authors": (1.0, 1e3)}


@pytest.mark.parametrize("profile", ["robot", "authors"])
def test_a_trial_reports_every_metric_in_si_units(profile):
    t = hexlib.evaluate("ripple", duration=0.5, profile=profile)
    assert t.speed_m_s == pytest.approx(t.dx_m / 0.5)
    assert t.drift_m == t.dy_m
    lo, hi = ENERGY_RANGE_J[profile]
    assert lo < t.energy_j < hi and lo / 10 < t.authors_energy_j < hi
    assert t.scale == (100.0 if profile == "authors" else 1.0)
    assert t.t_s[0] == 0 and t.t_s[-1] == pytest.approx(0.5)
    assert t.x_m.shape == t.y_m.shape == t.yaw_rad.shape == t.t_s.shape
    assert t.x_m[0] == t.y_m[0] == t.yaw_rad[0] == 0
    assert set(t.metrics()) == {"speed_m_s", "drift_m", "dx_m", "dy_m", "heading_change_rad", "energy_j", "diverged"}


@pytest.mark.parametrize("profile", PROFILES)
def test_turning_one_side_down_turns_the_robot(profile):
    left_weak = hexlib.evaluate("tripod", [30, np.pi / 2, 0.3, 1.0], profile=profile)
    right_weak = hexlib.evaluate("tripod", [30, np.pi / 2, 1.0, 0.3], profile=profile)
    assert left_weak.heading_change_rad > 0.05 and right_weak.heading_change_rad < -0.05  # turns toward the weak side


@pytest.mark.parametrize("profile", [p for p in PROFILES if PROFILES[p].body == "micro"])
def test_x_sets_the_walking_direction(profile):
    back, forth = (hexlib.evaluate("tripod", [30, x, 1, 1], profile=profile).speed_m_s for x in (-np.pi / 2, np.pi / 2))
    assert back < 0 < forth


def test_the_scene_robot_walks_front_first_at_every_phase_and_x_sets_its_speed():
    # Measured (notebook 00): in 5 s its speed is ~7.7 (1 + sin X) mm/s, 15.4 mm/s at X = π/2 and ~0 at −π/2;
    # the closed linkage pushes it front first whatever the phase, so X sets how fast, not which way.
    xs = np.linspace(-np.pi, np.pi, 9)
    speed = np.array([t.speed_m_s for t in hexlib.evaluate_batch("tripod", [[30, x, 1, 1] for x in xs], duration=5.0,
                                                                     profile="authors")])
    assert speed.min() > -1e-3 and abs(speed[2]) < 0.1 * speed[6]  # X = −π/2: it barely moves; π/2: fastest
    assert speed.argmax() == 6


#: Falls allowed per 256 random parameter vectors: none on flat ground or 15°; on 25° a random gait may
#: lift the legs that hold the robot against the slope, and it tips over — physics, reported as data.
FALLS_ALLOWED = {0.0: 0, 15.0: 3, 25.0: 256}


@pytest.mark.parametrize("profile", PROFILES)
@pytest.mark.parametrize("scene", [Scene("flat"), Scene("incline", 15.0), Scene("incline", 25.0)],
                         ids=["flat", "incline15", "incline25"])
@pytest.mark.parametrize("gait", ALL_GAITS)
def test_stable_for_every_parameter_vector_in_the_bounds(gait, scene, profile):
    trials = hexlib.evaluate_batch(gait, _sobol(gait, 256, seed=1), scene=scene, profile=profile)
    # Numerically sound: no NaN, no instability reset, never thrown off.
    assert {t.divergence for t in trials} <= {"", "fell", "flipped"}
    assert sum(t.diverged for t in trials) <= FALLS_ALLOWED[scene.incline_deg]
    depth = np.array([t.max_penetration_m for t in trials])
    assert depth.max() < 0.1 * C.LEG_LENGTH_M
    for t in trials:
        assert np.isfinite([t.x_m, t.y_m, t.yaw_rad]).all()
        assert np.abs(t.x_m).max() < 0.05 and np.abs(t.y_m).max() < 0.05  # < 5 cm in 1 s: not thrown


@pytest.mark.parametrize("profile", PROFILES)
@pytest.mark.parametrize("angle", [0.0, 5.0, 15.0, 20.0, 25.0])
def test_a_standing_robot_holds_on_a_slope(angle, profile):
    scene = Scene("incline", angle) if angle else Scene("flat")
    for gait in NAMED_GAITS:  # R = 0: the motors hold the rest pose
        t = hexlib.evaluate(gait, [GAITS[gait].omega_rad_s, GAITS[gait].phase_vh_rad, 0.0, 0.0], scene=scene,
                            profile=profile)
        assert np.hypot(t.dx_m, t.dy_m) < 2e-5, (gait, np.hypot(t.dx_m, t.dy_m))  # < 0.02 mm in 1 s


@pytest.mark.parametrize("angle", [0.0, 5.0, 15.0, 25.0])
def test_the_scene_robot_stands_still_on_a_slope_for_5_s(angle):
    # Issue 29: constant commands on 0–25°, drift under 1% of a body length in 5 s (the authors' incline trial).
    scene = Scene("incline", angle) if angle else Scene("flat")
    rest = [[GAITS[g].omega_rad_s, GAITS[g].phase_vh_rad, 0.0, 0.0] for g in NAMED_GAITS]
    for gait, p in zip(NAMED_GAITS, rest):
        t = hexlib.evaluate(gait, p, scene=scene, duration=5.0, profile="authors")
        assert not t.diverged and np.hypot(t.dx_m, t.dy_m) < 0.01 * SCENE.length_m, gait


def test_the_scene_robot_walks_at_the_papers_speed():
    # The paper: "about 1 cm/s" (Sec. 5) for the gaits at their defaults, over the authors' 20 s trials.
    trials = [hexlib.evaluate(g, duration=20.0, profile="authors") for g in NAMED_GAITS]
    assert all(not t.diverged and 0.005 < t.speed_m_s < 0.02 for t in trials), [t.speed_m_s for t in trials]


def test_the_old_contact_let_the_robot_creep_downhill():
    legacy = PROFILES["robot"].replace(contact=LEGACY_CONTACT)
    t = hexlib.evaluate("tripod", [30, np.pi / 2, 0.0, 0.0], scene=Scene("incline", 25.0), profile=legacy)
    assert -t.dx_m > 1e-3  # millimetres in a second: what the new contact removes


def test_batch_equals_single_bit_for_bit_in_any_thread_count():
    params = _sobol("wave", 8, seed=3)[:6]
    batch2 = hexlib.evaluate_batch("wave", params, n_threads=2)
    batch1 = hexlib.evaluate_batch("wave", params, n_threads=1)
    for k, p in enumerate(params):
        single = hexlib.evaluate("wave", p)
        assert _same(single, batch2[k]) and _same(single, batch1[k])


def test_same_inputs_same_results():
    p = _sobol("free", 1, seed=4)[0]
    a = hexlib.evaluate("free", p, scene="incline", incline_deg=7.0)
    b = hexlib.evaluate("free", p, scene="incline", incline_deg=7.0)
    assert _same(a, b)


def test_a_steep_slope_can_topple_the_robot_and_that_is_data():
    trials = hexlib.evaluate_batch("free", _sobol("free", 32, seed=2), scene="incline", incline_deg=30.0,
                                   profile="robot")
    fallen = [t for t in trials if t.diverged]
    assert fallen, "expected some trials to topple on a 30 degree slope"
    assert {t.divergence for t in fallen} <= {"fell", "flipped"}
    for t in fallen:
        assert np.isfinite(list(t.metrics().values())).all()
        assert t.t_s[-1] < 1.0  # measured up to the fall


@pytest.mark.parametrize("profile", ["robot", "authors"])
def test_a_nan_state_is_flagged_and_metrics_stay_finite(profile):
    prof = PROFILES[profile]
    robot = body(prof.body)
    model = build_model("flat", prof.contact, robot.name)
    params = np.array([hexlib.default_params("tripod")])
    controls, n_settle = sim.trial_controls("tripod", params, model, 0.5, prof)
    simulate = sim._closed_loop if robot.closed_loop else sim._rollout
    time, pos, q, sens = (a[0].copy() for a in simulate(model, controls, 1, prof))
    bad = n_settle + int(round(0.2 / model.opt.timestep))
    pos[bad:, 1] = np.nan
    t = sim._measure(robot, as_scene("flat"), model, time, pos, q, sens, n_settle, 1, profile)
    assert t.diverged and t.divergence == "nonfinite"
    assert np.isfinite(list(t.metrics().values())).all()
    assert t.t_s[-1] == pytest.approx(0.2, abs=1e-9)  # measured up to the last sound sample, from the walk's start


@pytest.mark.parametrize("call, message", [
    (lambda: hexlib.evaluate("tripod", [30, 1.0, 1.0]), "must have length 4"),
    (lambda: hexlib.evaluate("tripod", [30, 1.0, 1.0, 2.0]), r"amp_right must be a finite number in \[0, 1\]"),
    (lambda: hexlib.evaluate("tripod", [np.nan, 1.0, 1.0, 1.0]), r"omega_rad_s must be a finite number in \[1, 60\]"),
    (lambda: hexlib.evaluate("crawl"), "gait must be one of"),
    (lambda: hexlib.evaluate("tripod", scene="ice"), "scene must be one of flat, incline, maze"),
    (lambda: hexlib.evaluate("tripod", scene="incline", incline_deg=40), r"incline_deg must be in \[0, 30\]"),
    (lambda: hexlib.evaluate("tripod", duration=0.0), r"duration must be in \[0.05, 30\] s"),
    (lambda: hexlib.evaluate("tripod", [[30, 1, 1, 1]]), "one parameter vector"),
])
def test_bad_input_names_the_field_and_its_range(call, message):
    with pytest.raises(ValueError, match=message):
        call()


@pytest.mark.parametrize("call, message", [
    (lambda: hexlib.evaluate("tripod", {"omega": 30}), "params must be real numbers"),
    (lambda: hexlib.evaluate("tripod", [30, 1.0, 1.0, 1 + 1j]), "params must be real numbers"),
    (lambda: hexlib.evaluate_batch("tripod", [[30, 1.0, 1.0, 1j]]), "params must be real numbers"),
    (lambda: hexlib.evaluate("tripod", duration="1"), r"duration must be in \[0.05, 30\] s; got '1'"),
    (lambda: hexlib.evaluate("tripod", duration=True), r"duration must be in \[0.05, 30\] s"),
    (lambda: hexlib.evaluate("tripod", scene="incline"), "incline_deg is required for scene 'incline'"),
], ids=["dict", "complex", "complex-batch", "duration-str", "duration-bool", "incline-without-angle"])
def test_inputs_of_the_wrong_kind_are_value_errors_not_silent_defaults(call, message):
    with pytest.raises(ValueError, match=message):
        call()


def test_a_batch_simulated_in_chunks_gives_each_trial_as_alone(monkeypatch):
    from hexlib import sim

    params = np.array([[30.0, 1.5, 1.0, 1.0], [45.0, 0.5, 0.6, 0.9], [20.0, -2.0, 1.0, 0.3]])
    whole = sim.evaluate_batch("tripod", params, duration=0.2, n_threads=2)
    monkeypatch.setattr(sim, "MAX_STEPS_PER_ROLLOUT", 400)  # one 0.3 s trial (300 steps) per rollout
    chunked = sim.evaluate_batch("tripod", params, duration=0.2, n_threads=2)
    for a, b in zip(whole, chunked):
        assert a.metrics() == b.metrics() and np.array_equal(a.x_m, b.x_m)
