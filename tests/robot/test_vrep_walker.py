"""The scene robot's facts: the MuJoCo model holds what the table (assets/vrep_walker.json) says the scene holds."""
import json

import mujoco
import numpy as np
import pytest

from hexlib.robot import vrep_walker as V

TABLE = V.load_table()
BODIES = {b["name"]: b for b in TABLE["bodies"]}
JOINTS = {j["name"]: j for j in TABLE["joints"]}


def _model(motor="law", incline=0.0):
    spec = V.walker_spec(motor=motor)
    V.add_ground(spec, incline)
    return spec.compile()


@pytest.fixture(scope="module")
def model():
    return _model()


@pytest.fixture(scope="module")
def data(model):
    d = mujoco.MjData(model)
    mujoco.mj_forward(model, d)
    return d


def test_every_table_entry_cites_its_source():
    def walk(node, path):
        if isinstance(node, dict):
            if "decision" in path[-3:]:  # a decision's options: the decision cites the source
                return
            if any(k in node for k in ("mass", "type", "anchor1", "value")) and "source" not in node:
                raise AssertionError(f"no source at {'/'.join(path)}")
            for k, v in node.items():
                walk(v, path + [k])
        elif isinstance(node, list):
            for i, v in enumerate(node):
                walk(v, path + [str(i)])
    for key in ("physics", "material", "floor", "bodies", "joints", "loop_closures"):
        walk(TABLE[key], [key])


def test_mass_size_and_counts_are_the_scenes(model):
    info = V.model_info(model)
    assert info["mass_kg"] == pytest.approx(10.203, rel=0.01)
    assert info["drive_mass_kg"] < 0.002 * info["mass_kg"]
    assert info["length_m"] == pytest.approx(1.800, abs=0.001)
    assert info["width_m"] == pytest.approx(0.665, abs=0.001) and info["height_m"] == pytest.approx(0.705, abs=0.001)
    assert info["n_bodies"] == 25 and info["timestep_s"] == 0.005


@pytest.mark.parametrize("motor", V.MOTOR_FORMULATIONS)
def test_twelve_actuators_in_walker_py_order(motor):
    m = _model(motor)
    assert [m.actuator(k).name for k in range(m.nactuator)] == ["flv", "mlv", "blv", "brv", "mrv", "frv",
                                                                 "flh", "mlh", "blh", "brh", "mrh", "frh"]


def test_every_body_has_the_tables_mass_and_inertia(model):
    for name, b in BODIES.items():
        bid = model.body(name).id
        assert model.body_mass[bid] == pytest.approx(b["mass"], rel=1e-12)
        inertia = b["principal_inertia"] if "decision" not in b else b["decision"]["options"][b["decision"]["used"]]["value"]
        np.testing.assert_allclose(model.body_inertia[bid], inertia, rtol=1e-9)
        np.testing.assert_allclose(model.body_ipos[bid], b["com"], atol=1e-12)


def test_the_walker_inertia_decision_is_the_nearest_valid_one():
    d = BODIES["Walker"]["decision"]
    stored, used = np.array(d["stored"]), np.array(d["options"]["nearest"]["value"])
    assert stored[0] + stored[2] < stored[1]  # the stored moments are not an inertia
    assert used[0] + used[2] == pytest.approx(used[1])  # on the boundary of the valid set
    step = used - stored
    np.testing.assert_allclose(np.abs(step), np.abs(step[0]))  # equal moves: the Euclidean projection


def test_bodies_and_joints_sit_where_the_scene_has_them(model, data):
    for name, b in BODIES.items():
        np.testing.assert_allclose(data.xpos[model.body(name).id], b["pos"], atol=1e-9)
    for name, j in JOINTS.items():
        if name.startswith("HorizJoint"):  # the loop closures: no MuJoCo joint
            continue
        jid = model.joint(name).id
        np.testing.assert_allclose(data.xanchor[jid], j["pos"], atol=1e-9)
        np.testing.assert_allclose(data.xaxis[jid], j["axis"], atol=1e-9)
        if j["type"] == "slide":
            np.testing.assert_allclose(model.jnt_range[jid], j["range"])


def test_only_the_left_side_joints_are_braked(model):
    for name, j in JOINTS.items():
        if name.startswith("SideJoint"):
            braked = j["motor"] is not None
            assert braked == (int(name[-1]) <= 3)
            assert model.dof_frictionloss[model.jnt_dofadr[model.joint(name).id]] == (2.5 if braked else 0.0)


def test_the_six_connects_hold_once_the_loops_are_closed(model):
    d = mujoco.MjData(model)
    mujoco.mj_kinematics(model, d)
    gap = [np.linalg.norm(d.site(b).xpos - d.site(a).xpos) for a, b in V.LOOP_SITES]
    np.testing.assert_allclose(gap, [np.linalg.norm(lc["gap_at_t0"]) for lc in TABLE["loop_closures"]], atol=1e-9)
    assert V.close_loops(model, d) < 2e-4  # what is left lies out of the legs' plane
    for a, b in V.LOOP_SITES:
        e = d.site(b).xpos - d.site(a).xpos
        assert abs(e[0]) < 1e-6 and abs(e[2]) < 1e-6


def test_the_walker_site_is_the_scored_frame(model, data):
    site = data.site(V.SITE)
    np.testing.assert_allclose(site.xpos, BODIES["Walker"]["pos"], atol=1e-12)
    rot = site.xmat.reshape(3, 3)
    front = np.zeros(3)
    mujoco.mju_rotVecQuat(front, np.array([0.0, 0.0, 1.0]), np.array(BODIES["Walker"]["quat"]))  # shape's local z
    np.testing.assert_allclose(rot[:, 0], front, atol=1e-12)
    np.testing.assert_allclose(rot[:, 2], [0, 0, 1], atol=1e-4)


def test_no_robot_geom_collides_with_another_but_all_touch_the_ground(model):
    robot = [g for g in range(model.ngeom) if model.body(model.geom_bodyid[g]).name != "world"]
    assert all(model.geom_contype[g] == 1 and model.geom_conaffinity[g] == 0 for g in robot)
    ground = model.geom(V.GROUND).id
    assert model.geom_conaffinity[ground] & 1
    pairs = TABLE["self_collision"]["excluded_pairs"]
    assert len({tuple(sorted(p["bodies"])) for p in pairs}) == 25 * 24 // 2
    assert min(p["min_distance_m"] for p in pairs) > 0


def test_the_feet_stand_on_the_floor_at_t0_flat_and_inclined():
    for incline in (0.0, 20.0):
        m = _model(incline=incline)
        d = mujoco.MjData(m)
        mujoco.mj_forward(m, d)
        rot = np.array(V.ground_rotation(incline))
        z = np.array([d.site(s).xpos for s in V.FOOT_SITES]) @ rot[:, 2]
        np.testing.assert_allclose(z, 0.015, atol=5e-4)  # disc centres half a disc (15 mm) above the floor


def test_the_law_is_the_scenes():
    q = np.array([0.0, -0.01, -0.08, -0.04])
    target = np.array([-0.08, 0.0, 0.0, -0.045])
    np.testing.assert_allclose(V.law_velocity(target, q), [-1.0, 0.2, 1.0, -0.1])
    j = JOINTS["flv"]["motor"]
    assert V.LAW_GAIN_S == pytest.approx(j["P"] / TABLE["physics"]["bullet_substep"]["value"])
    assert (V.LAW_MAX_VELOCITY, V.MOTOR_MAX_FORCE) == (j["max_velocity"], j["max_force"])


def test_the_sensor_layout(model, data):
    assert model.nsensordata == V.N_SENSORS
    np.testing.assert_allclose(data.sensordata[V.SENSOR_SITE_POS], data.site(V.SITE).xpos)
    np.testing.assert_allclose(data.sensordata[V.SENSOR_POSITION], 0.0)
    feet = data.sensordata[V.SENSOR_FEET].reshape(6, 3)
    assert np.all(feet[:3, 1] > 0) and np.all(feet[3:, 1] < 0)  # left legs first, then right (walker.py order)


def test_the_initial_state_is_at_rest_with_closed_loops(model):
    state = V.initial_state(model)
    d = mujoco.MjData(model)
    mujoco.mj_setState(model, d, state, mujoco.mjtState.mjSTATE_FULLPHYSICS)
    mujoco.mj_kinematics(model, d)
    assert np.all(d.qvel == 0) and np.all(d.qpos[[model.jnt_qposadr[model.joint(n).id] for n in V.MOTORS]] == 0)
    assert max(np.linalg.norm(d.site(b).xpos - d.site(a).xpos) for a, b in V.LOOP_SITES) < 2e-4
