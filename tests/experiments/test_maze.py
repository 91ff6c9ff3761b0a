import numpy as np
import pytest

from hexlib.experiments import maze
from hexlib.experiments import tasks as tasks_module
from hexlib.primitives import LocomotionPrimitives
from hexlib.robot import Scene
from hexlib.robot.scene import load_maze


def test_the_paper_maze_needs_several_primitives():
    layout = load_maze(Scene("maze").maze)
    assert np.linalg.norm(layout["goal_xy_m"]) > 5 * 0.006  # farther than five 6 mm primitives


def test_task_keys_come_from_the_inputs_not_from_a_fitted_models_outputs(tmp_path, monkeypatch):
    """A GP fit's last bits depend on the CPU's BLAS and SIMD kernels; a maze task's key must not, or a clone on
    another CPU recomputes every maze. Moving every prediction of the primitive model by one ulp leaves every
    task's configuration (its key) as it was."""
    configs = []

    class Planned(Exception):
        pass

    run_tasks = tasks_module.run_tasks

    def record(ctx, tasks, *args, **kwargs):
        if ctx.name != maze.NAME:  # notebook 05, whose trials the mazes read
            return run_tasks(ctx, tasks, *args, **kwargs)
        configs.append(tasks)
        raise Planned

    monkeypatch.setattr(tasks_module, "run_tasks", record)
    with pytest.raises(Planned):
        maze.run(maze.EXPERIMENT.context("smoke", root=tmp_path, profile="robot"))
    predict = LocomotionPrimitives.predict

    def one_ulp_up(self, X, return_std=False):
        out = predict(self, X, return_std=return_std)
        return tuple(np.nextafter(a, np.inf) for a in out) if return_std else np.nextafter(out, np.inf)

    monkeypatch.setattr(LocomotionPrimitives, "predict", one_ulp_up)
    with pytest.raises(Planned):
        maze.run(maze.EXPERIMENT.context("smoke", root=tmp_path, profile="robot"))
    assert len(configs) == 2 and configs[0] == configs[1]
