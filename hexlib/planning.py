"""Planning with locomotion primitives in the plane: SE(2) chaining, wall checks, a sampling planner.

A primitive's predicted outcome [Δx, Δy, Δψ] is expressed in the frame where it starts; chaining
applies each in the frame where the previous one ended (:func:`compose`). A path is a polyline
through the primitives' end points; it is rejected when any segment passes within ``clearance`` of
a wall (:func:`path_hits_walls`), the chord standing in for the short arc a primitive walks.

:func:`plan` samples candidate sequences from a library of primitives, as the paper: the model
predicts every candidate, those that cross a wall are rejected, and the one with the smallest expected
error to the goal is kept. To reach around corners it grows the candidates step by step (a beam of
partial sequences, ranked by the walking distance to the goal on a grid that respects the walls),
scoring ``n_candidates`` sequences at every step.
"""
from __future__ import annotations

from collections import deque
from dataclasses import dataclass

import numpy as np


def compose(pose: np.ndarray, delta: np.ndarray) -> np.ndarray:
    """Apply ``delta`` = [Δx, Δy, Δψ] (in the frame of ``pose``) to ``pose`` = [x, y, ψ]; broadcasts over (..., 3)."""
    pose, delta = np.asarray(pose, dtype=float), np.asarray(delta, dtype=float)
    c, s = np.cos(pose[..., 2]), np.sin(pose[..., 2])
    x = pose[..., 0] + c * delta[..., 0] - s * delta[..., 1]
    y = pose[..., 1] + s * delta[..., 0] + c * delta[..., 1]
    return np.stack([x, y, pose[..., 2] + delta[..., 2]], axis=-1)


def chain(start: np.ndarray, deltas: np.ndarray) -> np.ndarray:
    """Poses after each primitive: start (3,) and deltas (..., L, 3) → (..., L + 1, 3)."""
    deltas = np.asarray(deltas, dtype=float)
    poses = [np.broadcast_to(np.asarray(start, dtype=float), deltas.shape[:-2] + (3,))]
    for k in range(deltas.shape[-2]):
        poses.append(compose(poses[-1], deltas[..., k, :]))
    return np.stack(poses, axis=-2)


def segment_distance(p0, p1, q0, q1) -> np.ndarray:
    """Shortest distance between segments p0–p1 and q0–q1 (arrays of (..., 2), broadcast)."""
    p0, p1, q0, q1 = (np.asarray(a, dtype=float) for a in (p0, p1, q0, q1))

    def point_seg(p, a, b):
        ab = b - a
        t = np.clip(np.sum((p - a) * ab, -1) / np.maximum(np.sum(ab * ab, -1), 1e-300), 0.0, 1.0)
        return np.linalg.norm(p - (a + t[..., None] * ab), axis=-1)

    def cross(a, b):
        return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]

    r, s = p1 - p0, q1 - q0
    denom = cross(r, s)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = cross(q0 - p0, s) / denom
        u = cross(q0 - p0, r) / denom
    intersect = (np.abs(denom) > 1e-300) & (t >= 0) & (t <= 1) & (u >= 0) & (u <= 1)
    d = np.minimum(np.minimum(point_seg(p0, q0, q1), point_seg(p1, q0, q1)),
                   np.minimum(point_seg(q0, p0, p1), point_seg(q1, p0, p1)))
    return np.where(intersect, 0.0, d)


def path_hits_walls(points: np.ndarray, walls: np.ndarray, clearance: float) -> np.ndarray:
    """Whether each polyline comes within ``clearance`` of a wall.

    Args:
        points: (..., P, 2) polylines.
        walls: (W, 4) wall segments [x0, y0, x1, y1].
        clearance: distance (m) the path must keep from every wall.

    Returns:
        (...,) booleans.
    """
    points = np.asarray(points, dtype=float)
    a, b = points[..., :-1, None, :], points[..., 1:, None, :]
    d = segment_distance(a, b, walls[:, :2], walls[:, 2:])  # (..., P-1, W)
    return (d < clearance).any(axis=(-1, -2))


@dataclass(frozen=True)
class Library:
    """Candidate primitives with their predicted outcomes.

    Attributes:
        params: (M, d) θ.
        mean: (M, 3) predicted [Δx, Δy, Δψ].
        std: (M, 3) predicted standard deviations.
    """

    params: np.ndarray
    mean: np.ndarray
    std: np.ndarray


def distance_field(walls: np.ndarray, goal: np.ndarray, clearance: float, cell: float = 0.001,
                   margin: float = 0.02) -> tuple[np.ndarray, np.ndarray, float]:
    """Walking distance to ``goal`` on a grid (8-connected), through cells at least ``clearance`` from walls.

    Returns:
        (field (H, W) in m, inf where unreachable; origin (2,) of cell (0, 0); cell size).
    """
    lo = np.minimum(walls[:, :2].min(0), walls[:, 2:].min(0)) - margin
    hi = np.maximum(walls[:, :2].max(0), walls[:, 2:].max(0)) + margin
    nx, ny = (np.ceil((hi - lo) / cell).astype(int) + 1)
    gx, gy = np.meshgrid(lo[0] + cell * np.arange(nx), lo[1] + cell * np.arange(ny), indexing="ij")
    pts = np.stack([gx, gy], -1).reshape(-1, 1, 2)
    d = segment_distance(pts, pts, walls[:, :2], walls[:, 2:]).min(-1).reshape(nx, ny)
    free = d >= clearance
    field = np.full((nx, ny), np.inf)
    start = tuple(np.clip(np.round((goal - lo) / cell).astype(int), 0, [nx - 1, ny - 1]))
    field[start] = 0.0
    queue = deque([start])
    steps = [(i, j, cell * np.hypot(i, j)) for i in (-1, 0, 1) for j in (-1, 0, 1) if i or j]
    while queue:  # label-correcting search: exact on this small grid
        i, j = queue.popleft()
        for di, dj, w in steps:
            a, b = i + di, j + dj
            if 0 <= a < nx and 0 <= b < ny and free[a, b] and field[i, j] + w < field[a, b] - 1e-12:
                field[a, b] = field[i, j] + w
                queue.append((a, b))
    return field, lo, cell


def field_at(field: np.ndarray, origin: np.ndarray, cell: float, xy: np.ndarray) -> np.ndarray:
    """Look the field up at points (..., 2) (nearest cell; inf outside the grid)."""
    idx = np.round((np.asarray(xy) - origin) / cell).astype(int)
    inside = (idx[..., 0] >= 0) & (idx[..., 0] < field.shape[0]) & (idx[..., 1] >= 0) & (idx[..., 1] < field.shape[1])
    out = np.full(idx.shape[:-1], np.inf)
    out[inside] = field[idx[inside][:, 0], idx[inside][:, 1]]
    return out


@dataclass(frozen=True)
class Plan:
    """A planned sequence of primitives.

    Attributes:
        indices: (L,) indices into the library.
        params: (L, d) their θ.
        poses: (L + 1, 3) predicted poses, start included.
        expected_error_m: sqrt of the expected squared distance of the end to the goal.
        reaches_goal: the predicted end lies inside the goal region.
        n_scored: candidate sequences scored in all.
        horizon: the most primitives the planner could chain (:func:`horizon`).
        why: how the search ended, in words ("" when the plan reaches the goal): no collision-free
            extension from some step on, the horizon spent, or no primitive to choose from.
    """

    indices: np.ndarray
    params: np.ndarray
    poses: np.ndarray
    expected_error_m: float
    reaches_goal: bool
    n_scored: int
    horizon: int = 0
    why: str = ""


#: The horizon allows this many times the primitives a walk of median steps needs along the walls' detour.
HORIZON_FACTOR = 3.0
#: ... and never more than this many primitives (the planner's cost grows with the horizon).
MAX_HORIZON = 200
#: Once a sequence reaches the goal, the search goes on this many steps for a better one, then stops (longer
#: sequences carry more uncertainty, so they rarely win).
STEPS_AFTER_GOAL = 2


def horizon(library: Library, field, start: np.ndarray, factor: float = HORIZON_FACTOR,
            cap: int = MAX_HORIZON) -> int:
    """The most primitives a plan may chain: ``factor`` × (walking distance from ``start`` to the goal around
    the walls) / (the library's median predicted step length), at least 1 and at most ``cap``.

    The maze and the primitives' reach set it, not a fixed number: a library of short steps in a long maze
    gets a long horizon.
    """
    grid, origin, cell = field
    distance = float(field_at(grid, origin, cell, np.asarray(start, dtype=float)[:2]))
    step = float(np.median(np.hypot(library.mean[:, 0], library.mean[:, 1]))) if len(library.mean) else 0.0
    if not (np.isfinite(distance) and step > 0):
        return cap if step > 0 else 1
    return int(min(cap, max(1, np.ceil(factor * distance / step))))


def plan(library: Library, start: np.ndarray, goal: np.ndarray, goal_radius: float, walls: np.ndarray,
         clearance: float, n_candidates: int = 10_000, beam: int = 100, max_steps: int | None = None, seed: int = 0,
         field=None) -> Plan:
    """Plan a sequence of primitives from ``start`` pose (3,) to the ``goal`` point (2,).

    Each step extends every partial sequence of the beam with ``n_candidates / beam`` primitives
    drawn from the library, rejects extensions whose chord passes within ``clearance`` of a wall,
    and keeps the ``beam`` partial sequences closest to the goal by walking distance (plus their
    accumulated position uncertainty). Sequences whose predicted end lies in the goal region are
    complete; the one with the smallest expected error to the goal wins (the search goes on
    :data:`STEPS_AFTER_GOAL` steps after the first). It runs for at most
    ``max_steps`` steps (default: :func:`horizon`, from the maze and the library). When no sequence
    reaches the goal, the plan is the closest partial one, and ``why`` says what stopped the search.
    With an empty library the plan is empty (and does not reach the goal).
    """
    start = np.asarray(start, dtype=float)
    if len(library.params) == 0:
        return Plan(np.zeros(0, dtype=int), library.params[:0], start[None, :],
                    float(np.linalg.norm(start[:2] - goal)), False, 0, 0, "no primitive to choose from")
    rng = np.random.default_rng(seed)
    field = field if field is not None else distance_field(walls, goal, clearance)
    steps = horizon(library, field, start) if max_steps is None else int(max_steps)
    field, origin, cell = field
    per = max(1, n_candidates // beam)
    poses = np.asarray(start, dtype=float)[None, :]          # (B, 3)
    var = np.zeros(1)                                         # accumulated position variance (m²)
    seqs = np.zeros((1, 0), dtype=int)
    best, n_scored, blocked, first_done = None, 0, None, None
    for step in range(steps):
        if first_done is not None and step > first_done + STEPS_AFTER_GOAL:
            break
        pick = rng.integers(len(library.params), size=(len(poses), per))
        new = compose(poses[:, None, :], library.mean[pick])  # (B, per, 3)
        new_var = var[:, None] + np.sum(library.std[pick, :2] ** 2, axis=-1)
        seg = np.stack([np.broadcast_to(poses[:, None, :2], new[..., :2].shape), new[..., :2]], axis=-2)
        ok = ~path_hits_walls(seg, walls, clearance)
        n_scored += pick.size
        cost = field_at(field, origin, cell, new[..., :2])
        ok &= np.isfinite(cost)
        if not ok.any():
            blocked = step
            break
        err2 = np.sum((new[..., :2] - goal) ** 2, axis=-1) + new_var
        done = ok & (np.linalg.norm(new[..., :2] - goal, axis=-1) <= goal_radius)
        if done.any():
            first_done = step if first_done is None else first_done
            b, k = np.unravel_index(np.argmin(np.where(done, err2, np.inf)), done.shape)
            if best is None or err2[b, k] < best[0]:
                best = (err2[b, k], np.append(seqs[b], pick[b, k]))
        score = np.where(ok, cost + np.sqrt(new_var), np.inf).reshape(-1)
        keep = np.argsort(score, kind="stable")[:beam]
        keep = keep[np.isfinite(score[keep])]
        b, k = np.unravel_index(keep, ok.shape)
        poses, var = new[b, k], new_var[b, k]
        seqs = np.concatenate([seqs[b], pick[b, k][:, None]], axis=1)
    why = ""
    if best is None:  # no sequence reached the goal: the closest partial one
        err2 = np.sum((poses[:, :2] - goal) ** 2, axis=1) + var
        b = int(np.argmin(err2))
        best = (err2[b], seqs[b])
        why = (f"no primitive keeps {1e3 * clearance:.1f} mm from the walls after step {blocked}" if blocked is not None
               else f"the horizon of {steps} primitives was spent before reaching the goal region")
    idx = np.asarray(best[1], dtype=int)
    path = chain(start, library.mean[idx])
    return Plan(idx, library.params[idx], path, float(np.sqrt(best[0])),
                bool(np.linalg.norm(path[-1, :2] - goal) <= goal_radius), n_scored, steps, why)
