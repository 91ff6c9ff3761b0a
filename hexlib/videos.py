"""Rendered videos kept with the figures, keyed on what they are rendered from.

A notebook's maze video walks the plan in MuJoCo again to draw it: under ``authors`` that is ten 5 s
primitives of the scene robot, about two minutes of a clone's ``make reproduce`` that computes nothing else.
:func:`kept` writes the mp4 once, beside the experiment's figures, with a key file naming its inputs: the
bytes of the result file it shows (their SHA-256), the render settings, the fingerprint of the code that
renders it and the MuJoCo version. A later run, on this machine or a clone on any other, shows the kept mp4
when the key matches and renders again when any input changed. The key holds no rendered or computed value,
so it does not depend on the CPU that rendered the frames.

Nothing in an experiment imports this module: it is not part of any result's code fingerprint.
"""
from __future__ import annotations

import hashlib
import os
from collections.abc import Callable
from pathlib import Path

import mujoco
import numpy as np

from hexlib.experiments.paths import portable
from hexlib.storage import _code_of, load_json, module_fingerprint, save_json

#: The key file of ``x.mp4`` is ``x.key.json``.
KEY_SUFFIX = ".key.json"


def key_path(path: "str | Path") -> Path:
    """The key file beside the video at ``path``."""
    path = Path(path)
    return path.with_name(path.stem + KEY_SUFFIX)


def file_digest(path: "str | Path") -> str:
    """SHA-256 of a file's bytes (a video's source result file)."""
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def kept_size(path: "str | Path", key: dict) -> tuple[int, int] | None:
    """(height, width) of the video at ``path`` if it exists and its key file records ``key``; else None."""
    path, kp = Path(path), key_path(path)
    if not (path.is_file() and kp.is_file()):
        return None
    try:
        doc = load_json(kp)
    except ValueError:  # a corrupt key file: render again
        return None
    return (int(doc["height"]), int(doc["width"])) if doc.get("key") == key else None


def kept(path: "str | Path", key: dict, frames: Callable[[], np.ndarray], fps: int) -> Path:
    """The mp4 at ``path`` if its key file records ``key``; else ``frames()`` written there (H.264) with its key.

    Args:
        path: where the video is kept (an .mp4; its key file beside it, :func:`key_path`).
        key: JSON-able inputs the frames are a function of (see :func:`maze_key`).
        frames: renders the (F, H, W, 3) frames; called only when the kept video is missing or stale.
        fps: the video's frame rate.

    Raises:
        ValueError: a path that is not an .mp4 in an existing folder, or an fps out of range (checked before
            anything is rendered).
    """
    from hexlib.render import check_fps, check_video_path, write_video

    path = Path(path)
    if kept_size(path, key) is not None:
        return path
    check_video_path(path)
    fps = check_fps(fps)
    rendered = np.asarray(frames())
    tmp = path.with_name(f".{path.stem}.rendering.mp4")
    try:
        write_video(tmp, rendered, fps=fps)
        os.replace(tmp, path)  # a killed run leaves the old video or the new one, never half of one
    finally:
        tmp.unlink(missing_ok=True)
    save_json(key_path(path), {"key": key, "frames": int(rendered.shape[0]), "height": int(rendered.shape[1]),
                               "width": int(rendered.shape[2])})
    return path


def html(path: "str | Path", title: str | None = None) -> str:
    """An HTML5 ``<video>`` holding the kept mp4 at ``path`` (base64), as :func:`mediapy.show_video` writes one."""
    import mediapy

    path = Path(path)
    doc = load_json(key_path(path))
    return mediapy.html_from_compressed_video(path.read_bytes(), int(doc["width"]), int(doc["height"]), title=title)


def show(path: "str | Path", title: str | None = None) -> None:
    """Show the kept mp4 at ``path`` inline in a notebook."""
    from IPython.display import HTML, display

    display(HTML(html(path, title)))


def render_fingerprint() -> str:
    """16 hex digits of :mod:`hexlib.render`'s code (docstrings and comments aside). Module fingerprints leave it
    out, as it changes no result (``storage.NOT_IN_FINGERPRINT``), but it draws every frame of a video."""
    from hexlib import render

    return hashlib.sha256(_code_of(Path(render.__file__).read_text())).hexdigest()[:16]


def maze_key(ctx, name: str, fps: int, max_primitives: int | None) -> dict:
    """What notebook 07's video of maze ``name`` walked open loop is rendered from (see :func:`kept`)."""
    source = ctx.results_dir / f"{name}.npz"
    if not source.exists() and ctx.reused_results_dir is not None:  # the same task, loaded from the budget it extends
        source = ctx.reused_results_dir / f"{name}.npz"
    if not source.exists():
        raise ValueError(f"maze {name!r} has no result file in {ctx.results_dir}: run the experiment first")
    return {"video": f"{ctx.name} {name} open loop", "profile": ctx.profile.name, "budget": ctx.budget.name,
            "source": _relative(source, ctx), "source_sha256": file_digest(source),
            "fps": int(fps), "max_primitives": None if max_primitives is None else int(max_primitives),
            "code": module_fingerprint("hexlib.experiments.maze"), "render_code": render_fingerprint(),
            "mujoco": mujoco.__version__}


def _relative(source: Path, ctx) -> str:
    """``source`` relative to the run's root (its own results), else as task configs store paths."""
    try:
        return source.relative_to(ctx.root).as_posix()
    except ValueError:  # the budget it extends, outside this root
        return portable(source, ctx.home)


def maze_video(ctx, result, name: str = "paper", fps: int = 15, max_primitives: int | None = None) -> Path:
    """Notebook 07's video of maze ``name``'s plan walked open loop, kept as
    ``<root>/figures/<profile>/07_maze_video_<name>.mp4`` (rendered by
    :func:`hexlib.experiments.maze.replay_frames` only when its inputs changed)."""
    from hexlib.experiments import maze

    if name not in result.mazes:
        raise ValueError(f"name must be one of the result's mazes {sorted(result.mazes)}; got {name!r}")
    path = ctx.root / "figures" / ctx.profile.name / f"{ctx.name}_video_{name}.mp4"
    path.parent.mkdir(parents=True, exist_ok=True)
    return kept(path, maze_key(ctx, name, fps, max_primitives),
                lambda: maze.replay_frames(result, name, fps=fps, max_primitives=max_primitives), fps)
