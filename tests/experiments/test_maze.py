import numpy as np

from hexlib.experiments import maze
from hexlib.planning import path_hits_walls
from hexlib.robot import Scene, build_model
from hexlib.robot.scene import load_maze
from hexlib.storage import save_json


def test_generated_mazes_are_seeded_corridors_the_start_and_goal_fit_in(tmp_path):
    a, b = maze.generate_layout(3), maze.generate_layout(3)
    assert a == b and a != maze.generate_layout(4)
    walls = np.array(a["walls"])
    start, goal = np.zeros(2), np.array(a["goal_xy_m"])
    for p in (start, goal):  # both lie at least the clearance away from every wall
        assert not path_hits_walls(np.stack([p, p]), walls, maze.CLEARANCE_M)
    path = save_json(tmp_path / "m.json", a)
    m = build_model(Scene("maze", maze=str(path)))
    assert sum(m.geom(k).name.startswith("wall") for k in range(m.ngeom)) == len(walls)


def test_walking_primitives_is_deterministic_and_detects_wall_contact():
    scene = Scene("maze")
    seq = np.array([[40.0, 1.2, 1.0, 1.0]] * 3)
    one = maze.walk(scene, lambda k, pose: seq[k] if k < len(seq) else None, profile="robot")
    two = maze.walk(scene, lambda k, pose: seq[k] if k < len(seq) else None, profile="robot")
    assert np.array_equal(one.path, two.path) and one.poses.shape == (4, 3)
    assert one.poses[-1, 0] > 0.02 and not one.wall_contact  # about 3 x 9 mm east, inside the corridor
    backwards = maze.walk(scene, lambda k, pose: [40.0, -1.2, 1.0, 1.0] if k < 3 else None, profile="robot")
    assert backwards.wall_contact  # the back wall is 15 mm behind the start


def test_the_paper_maze_needs_several_primitives():
    layout = load_maze(Scene("maze").maze)
    assert np.linalg.norm(layout["goal_xy_m"]) > 5 * 0.006  # farther than five 6 mm primitives


def test_a_replay_can_stop_after_the_first_primitives():
    seq = np.array([[40.0, 1.2, 1.0, 1.0]] * 3)
    result = maze.MazeResult({"paper": {"plan_params": seq, "layout": str(Scene("maze").maze)}}, 0, "smoke", 0, 0.0)
    whole = maze.replay_frames(result, "paper", fps=5)
    first = maze.replay_frames(result, "paper", fps=5, max_primitives=1)
    assert len(first) < len(whole) / 2 and np.array_equal(first, whole[:len(first)])


def test_an_empty_plan_walks_nothing_and_still_shows_the_robot():
    w = maze.walk(Scene("maze"), lambda k, pose: None, render_fps=10, size=(60, 80))
    assert len(w.params) == 0 and w.poses.shape == (1, 3) and w.frames.shape == (1, 60, 80, 3)


def test_a_generated_layout_edited_on_disk_is_rewritten_and_its_digest_keys_the_task(tmp_path):
    first = maze.generated_layouts(tmp_path, 2, seed=0)
    before = maze.maze_task_config(first["gen01"], 100)
    text = first["gen01"].read_text()
    first["gen01"].write_text(text.replace("0.", "0.0", 1))  # another layout under the same name
    assert maze.maze_task_config(first["gen01"], 100) != before
    again = maze.generated_layouts(tmp_path, 2, seed=0)
    assert again["gen01"].read_text() == text and maze.maze_task_config(again["gen01"], 100) == before
    first["gen00"].write_text("{")  # corrupt
    assert maze.generated_layouts(tmp_path, 2, seed=0)["gen00"].read_text().startswith("{\n")


def test_task_keys_come_from_the_inputs_not_from_a_fitted_models_outputs(tmp_path, monkeypatch):
    """A GP fit's last bits depend on the CPU's BLAS and SIMD kernels; a maze task's key must not, or a clone on
    another CPU recomputes every maze. Moving every prediction of the primitive model by one ulp leaves every
    task's configuration (its key) as it was."""
    import pytest

    from hexlib.primitives import LocomotionPrimitives

    configs = []

    class Planned(Exception):
        pass

    def record(name, tasks, *args, **kwargs):
        configs.append(tasks)
        raise Planned

    monkeypatch.setattr(maze, "run_tasks", record)
    with pytest.raises(Planned):
        maze.run("smoke", root=tmp_path, profile="robot")
    predict = LocomotionPrimitives.predict

    def one_ulp_up(self, X, return_std=False):
        out = predict(self, X, return_std=return_std)
        return tuple(np.nextafter(a, np.inf) for a in out) if return_std else np.nextafter(out, np.inf)

    monkeypatch.setattr(LocomotionPrimitives, "predict", one_ulp_up)
    with pytest.raises(Planned):
        maze.run("smoke", root=tmp_path, profile="robot")
    assert len(configs) == 2 and configs[0] == configs[1]
