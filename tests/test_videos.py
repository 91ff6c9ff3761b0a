import dataclasses
import json

import numpy as np
import pytest

from hexlib import videos
from hexlib.experiments import maze
from hexlib.storage import module_fingerprint


class Frames:
    """Renders a short moving square and counts how often it was asked to."""

    def __init__(self, n=4):
        self.n, self.calls = n, 0

    def __call__(self):
        self.calls += 1
        f = np.zeros((self.n, 32, 48, 3), np.uint8)
        for k in range(self.n):
            f[k, 8:16, 4 * k:4 * k + 8] = 255
        return f


def test_a_kept_video_is_rendered_once_and_shown_from_its_file(tmp_path):
    path, key, frames = tmp_path / "v.mp4", {"source_sha256": "ab", "fps": 10}, Frames()
    assert videos.kept(path, key, frames, fps=10) == path and frames.calls == 1
    data = path.read_bytes()
    assert videos.kept(path, key, frames, fps=10) == path and frames.calls == 1  # reused: not rendered again
    assert path.read_bytes() == data
    assert json.loads(videos.key_path(path).read_text())["key"] == key
    assert videos.kept_size(path, key) == (32, 48)
    html = videos.html(path, title="t")
    assert "<video" in html and "data:video/mp4;base64," in html and 'width="48" height="32"' in html


@pytest.mark.parametrize("change", ["key", "video gone", "key file gone", "key file corrupt"])
def test_a_kept_video_is_rendered_again_when_any_input_changed(tmp_path, change):
    path, key, frames = tmp_path / "v.mp4", {"source_sha256": "ab", "fps": 10}, Frames()
    videos.kept(path, key, frames, fps=10)
    if change == "key":
        key = {**key, "source_sha256": "ac"}
    elif change == "video gone":
        path.unlink()
    elif change == "key file gone":
        videos.key_path(path).unlink()
    else:
        videos.key_path(path).write_text("{not json")
    videos.kept(path, key, frames, fps=10)
    assert frames.calls == 2 and videos.kept_size(path, key) == (32, 48)


@pytest.mark.parametrize("where, fps, message", [("v.txt", 10, ".mp4"), ("none/v.mp4", 10, "folder"),
                                                 ("v.mp4", 0, "fps")])
def test_a_bad_video_path_or_fps_is_refused_before_rendering(tmp_path, where, fps, message):
    frames = Frames()
    with pytest.raises(ValueError, match=message):
        videos.kept(tmp_path / where, {"k": 1}, frames, fps=fps)
    assert frames.calls == 0


def _maze_result_file(root):
    ctx = maze.EXPERIMENT.context(budget="smoke", profile="robot", root=root)
    ctx.results_dir.mkdir(parents=True)
    np.savez(ctx.results_dir / "paper.npz", plan_params=np.array([[1.0, 2.0, 3.0, 4.0]]))
    return ctx


def test_the_maze_video_key_is_built_from_the_result_file_and_the_code_not_from_rendered_frames(tmp_path):
    ctx = _maze_result_file(tmp_path)
    key = videos.maze_key(ctx, "paper", fps=15, max_primitives=2)
    assert key["source"] == "results/robot/07_maze/paper.npz" and key["profile"] == "robot"
    assert key["code"] == module_fingerprint("hexlib.experiments.maze")  # the code that walks it
    assert key["render_code"] == videos.render_fingerprint()  # and the renderer, which module fingerprints omit
    assert videos.maze_key(ctx, "paper", fps=15, max_primitives=2) == key  # nothing random or rendered in it
    assert videos.maze_key(ctx, "paper", fps=30, max_primitives=2) != key
    assert videos.maze_key(ctx, "paper", fps=15, max_primitives=None) != key
    np.savez(ctx.results_dir / "paper.npz", plan_params=np.array([[1.0, 2.0, 3.0, np.nextafter(4.0, 5.0)]]))
    assert videos.maze_key(ctx, "paper", fps=15, max_primitives=2) != key  # another result: another video


def test_a_maze_video_of_a_maze_the_result_does_not_hold_is_refused(tmp_path):
    ctx = _maze_result_file(tmp_path)
    result = type("R", (), {"mazes": {"paper": {}}})()
    with pytest.raises(ValueError, match="name must be one of"):
        videos.maze_video(ctx, result, "gen99")


@pytest.mark.parametrize("profile", ["authors", "robot"])
def test_the_committed_maze_video_is_current_so_a_clone_does_not_render_it(profile):
    """Notebook 07's paper-budget video is kept in data/figures with the key of the committed result it shows."""
    from hexlib.budget import BUDGETS

    ctx = maze.EXPERIMENT.context(budget="paper", profile=profile)
    b = BUDGETS["paper"]
    path = ctx.root / "figures" / profile / "07_maze_video_paper.mp4"
    assert videos.kept_size(path, videos.maze_key(ctx, "paper", b.video_fps, b.maze_video_primitives)), \
        f"{path} is missing or stale: run notebook 07 for {profile}"


def test_a_maze_video_of_a_task_the_decisive_budget_reused_is_keyed_on_the_paper_budget_file(tmp_path):
    """The decisive budget loads a task that is the same in the paper budget from the paper's folder and writes
    no copy: the video's source is the file it was loaded from."""
    paper = dataclasses.replace(maze.EXPERIMENT.context(budget="paper", profile="robot"), home=tmp_path,
                                root=tmp_path / "data")
    decisive = dataclasses.replace(maze.EXPERIMENT.context(budget="decisive", profile="robot"), home=tmp_path,
                                   root=tmp_path / "data" / "decisive")
    paper.results_dir.mkdir(parents=True)
    np.savez(paper.results_dir / "paper.npz", plan_params=np.zeros((1, 4)))
    key = videos.maze_key(decisive, "paper", fps=15, max_primitives=None)
    assert key["source"] == "data/results/robot/07_maze/paper.npz" and key["budget"] == "decisive"
    with pytest.raises(ValueError, match="no result file"):
        videos.maze_key(decisive, "gen00", fps=15, max_primitives=None)
