import mujoco
import numpy as np
import pytest

from hexlib.robot import Scene, build_model, build_spec, load_maze, model_info
from hexlib.robot import constants as C


def test_the_model_has_the_real_robots_size_and_mass():
    info = model_info()
    assert info["mass_kg"] == pytest.approx(200e-6, rel=0.02)
    assert info["length_m"] == pytest.approx(13e-3, rel=0.05)
    assert info["width_m"] == pytest.approx(9.6e-3, rel=0.05)
    assert info["height_m"] == pytest.approx(7e-3, rel=0.1)


def test_twelve_actuators_in_cpg_order_with_force_limits():
    m = build_model()
    assert m.nu == 12
    assert [m.actuator(k).name for k in range(m.nu)] == list(C.ACTUATORS)
    assert np.all(m.actuator_forcelimited == 1)
    assert np.all(np.abs(m.actuator_forcerange) <= 2e-3)  # milli-newton motors


def test_the_robot_starts_at_rest_on_the_ground_of_every_scene():
    for scene in (Scene("flat"), Scene("incline", 15.0), Scene("maze")):
        m = build_model(scene)
        d = mujoco.MjData(m)
        mujoco.mj_forward(m, d)
        feet = np.array([d.site(s).xpos for s in C.FOOT_SITES]) @ scene.ground_rotation
        np.testing.assert_allclose(feet[:, 2], C.FOOT_RADIUS_M, atol=1e-6)
        assert np.all(d.qvel == 0)


def test_the_incline_rises_along_x():
    scene = Scene("incline", 10.0)
    x_axis = scene.ground_rotation[:, 0]
    assert np.degrees(np.arcsin(x_axis[2])) == pytest.approx(10.0)
    ground = build_model(scene).geom("ground")
    assert ground is not None


def test_maze_walls_come_from_the_layout_file():
    scene = Scene("maze")
    layout = load_maze(scene.maze)
    m = build_model(scene)
    walls = [m.geom(k).name for k in range(m.ngeom) if m.geom(k).name.startswith("wall")]
    assert len(walls) == len(layout["walls"])


@pytest.mark.parametrize("kwargs, message", [
    ({"kind": "moon"}, "scene must be one of flat, incline, maze"),
    ({"kind": "incline", "incline_deg": 31.0}, r"incline_deg must be in \[0, 30\]"),
    ({"kind": "incline", "incline_deg": float("nan")}, r"incline_deg must be in \[0, 30\]"),
    ({"kind": "flat", "incline_deg": 5.0}, "only for scene 'incline'"),
])
def test_bad_scenes_are_rejected(kwargs, message):
    with pytest.raises(ValueError, match=message):
        Scene(**kwargs)


def test_a_broken_maze_layout_names_the_file(tmp_path):
    bad = tmp_path / "maze.json"
    bad.write_text('{"walls": [[0, 1]]}')
    with pytest.raises(ValueError, match="maze.json"):
        build_spec(Scene("maze", maze=str(bad)))
