import numpy as np

from hexlib import mazes
from hexlib.experiments import maze
from hexlib.experiments.paths import home
from hexlib.planning import path_hits_walls
from hexlib.profiles import PROFILES
from hexlib.robot import Scene, build_model
from hexlib.storage import save_json


def test_generated_mazes_are_seeded_corridors_the_start_and_goal_fit_in(tmp_path):
    a, b = mazes.generate_layout(3), mazes.generate_layout(3)
    assert a == b and a != mazes.generate_layout(4)
    walls = np.array(a["walls"])
    start, goal = np.zeros(2), np.array(a["goal_xy_m"])
    for p in (start, goal):  # both lie at least the clearance away from every wall
        assert not path_hits_walls(np.stack([p, p]), walls, max(maze.clearance(q) for q in PROFILES.values()))
    path = save_json(tmp_path / "m.json", a)
    m = build_model(Scene("maze", maze=str(path)))
    assert sum(m.geom(k).name.startswith("wall") for k in range(m.ngeom)) == len(walls)


def test_a_generated_layout_edited_on_disk_is_rewritten_and_its_digest_keys_the_task(tmp_path):
    first = mazes.generated_layouts(tmp_path, 2, seed=0)
    before = maze.maze_task_config(first["gen01"], 100, home())
    text = first["gen01"].read_text()
    first["gen01"].write_text(text.replace("0.", "0.0", 1))  # another layout under the same name
    assert maze.maze_task_config(first["gen01"], 100, home()) != before
    again = mazes.generated_layouts(tmp_path, 2, seed=0)
    assert again["gen01"].read_text() == text and maze.maze_task_config(again["gen01"], 100, home()) == before
    first["gen00"].write_text("{")  # corrupt
    assert mazes.generated_layouts(tmp_path, 2, seed=0)["gen00"].read_text().startswith("{\n")
