"""Maze layouts: the paper-like one (package data, ``hexlib/robot/mazes/paper.json``) and seeded corridor mazes.

A layout is JSON: wall segments ``[x0, y0, x1, y1]`` (m), a wall thickness and height, the start at the
origin heading +x, and a goal with its radius. :func:`hexlib.robot.scene.load_maze` reads one and
``Scene("maze", maze=path)`` builds it around the robot.
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from hexlib.storage import ResultFileError, json_default, load_json, save_json

#: Width of a generated corridor (m).
CORRIDOR_M = 0.030


def generate_layout(seed: int) -> dict:
    """A corridor maze: 2–3 straight segments joined by random ±90° turns, start at the origin heading +x."""
    rng = np.random.default_rng(seed)
    n_seg = int(rng.integers(2, 4))
    lengths = [rng.uniform(0.030, 0.045)] + [rng.uniform(0.025, 0.040) for _ in range(n_seg - 1)]
    heading, centre = 0.0, [np.array([-0.010, 0.0])]
    for k, length in enumerate(lengths):
        if k:
            heading += rng.choice([-1.0, 1.0]) * np.pi / 2
        reach = length + (0.010 if k == 0 else 0.0)
        centre.append(centre[-1] + reach * np.array([np.cos(heading), np.sin(heading)]))
    centre = np.array(centre)
    goal = centre[-1] - 0.010 * np.array([np.cos(heading), np.sin(heading)])
    return {"description": f"generated corridor maze, seed {seed}", "wall_thickness_m": 0.0015, "wall_height_m": 0.008,
            "walls": _corridor_walls(centre, CORRIDOR_M).tolist(), "start_xy_m": [0.0, 0.0], "start_heading_rad": 0.0,
            "goal_xy_m": goal.tolist(), "goal_radius_m": 0.006}


def _corridor_walls(centre: np.ndarray, width: float) -> np.ndarray:
    """Wall segments of a corridor of ``width`` around the polyline ``centre`` (mitred corners, closed ends)."""
    d = np.diff(centre, axis=0)
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    n = np.column_stack([-d[:, 1], d[:, 0]])
    normals = np.vstack([n[:1], n[:-1] + n[1:], n[-1:]])
    normals[1:-1] /= np.einsum("ij,ij->i", normals[1:-1], n[:-1])[:, None]  # mitre: keep the width
    left, right = centre + 0.5 * width * normals, centre - 0.5 * width * normals
    walls = [np.concatenate([a, b]) for side in (left, right) for a, b in zip(side[:-1], side[1:])]
    walls += [np.concatenate([left[0], right[0]]), np.concatenate([left[-1], right[-1]])]
    return np.array(walls)


def generated_layouts(maze_dir: Path, n: int, seed: int) -> dict[str, Path]:
    """``gen00`` ... → the files of the ``n`` layouts generated for ``seed``, (re)written unless they hold them whole."""
    layouts = {}
    for k in range(n):
        path, layout = Path(maze_dir) / f"gen{k:02d}.json", generate_layout(seed * 1000 + k)
        try:
            current = load_json(path) == json.loads(json.dumps(layout, default=json_default))
        except ResultFileError:  # missing or corrupt
            current = False
        if not current:
            save_json(path, layout)
        layouts[f"gen{k:02d}"] = path
    return layouts
