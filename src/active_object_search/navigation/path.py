"""Path post-processing: shortcut pruning of a grid path, resampling, lengths.

A grid path zig-zags in 45 degree steps. :func:`prune` replaces runs of it by straight
segments when the straight segment is traversable and costs no more (integrated cell cost,
as the planner counts it) than the grid sub-path it replaces, so the pruned path keeps the
planner's clearance from obstacles and only loses the staircase.
"""
from __future__ import annotations

import math
from typing import Tuple

import numpy as np


def polyline_length(points: np.ndarray) -> float:
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    if pts.shape[0] < 2:
        return 0.0
    return float(np.sum(np.hypot(*np.diff(pts, axis=0).T)))


def segment_costs(start: np.ndarray, ends: np.ndarray, multiplier: np.ndarray,
                  ok: np.ndarray, step: float) -> Tuple[np.ndarray, np.ndarray]:
    """For straight segments from one ``start`` cell to each of ``ends`` (cells, float
    row/col), the integrated per-cell cost (in cell units of length) and whether every
    sample along the segment lies on a traversable cell. Vectorised over segments."""
    delta = ends - start[None, :]
    length = np.hypot(delta[:, 0], delta[:, 1])
    n = int(math.ceil(float(length.max()) / step)) + 1 if length.size else 1
    t = np.linspace(0.0, 1.0, n)
    pts = start[None, None, :] + delta[:, None, :] * t[None, :, None]
    rc = np.floor(pts + 0.5).astype(int)
    rc[..., 0] = np.clip(rc[..., 0], 0, ok.shape[0] - 1)
    rc[..., 1] = np.clip(rc[..., 1], 0, ok.shape[1] - 1)
    free = ok[rc[..., 0], rc[..., 1]].all(axis=1)
    f = multiplier[rc[..., 0], rc[..., 1]]
    # trapezoid over n samples of a segment of ``length``
    cost = (f.sum(axis=1) - 0.5 * (f[:, 0] + f[:, -1])) * length / max(n - 1, 1)
    return cost, free


def prune(cells: np.ndarray, cost_to_goal: np.ndarray, multiplier: np.ndarray,
          ok: np.ndarray, window: int = 200) -> np.ndarray:
    """Indices into ``cells`` (N, 2) of the kept vertices (first and last always kept).

    ``cost_to_goal`` (N,) is the planner's cost from each path cell to the goal in cell
    units (metres / resolution), ``multiplier`` the per-cell cost factor and ``ok`` the
    traversable mask. From each kept vertex the farthest vertex within ``window`` whose
    straight shortcut is traversable and no dearer than the grid path is kept next.
    """
    cells = np.asarray(cells, dtype=float)
    n = cells.shape[0]
    if n <= 2:
        return np.arange(n)
    kept = [0]
    i = 0
    while i < n - 1:
        hi = min(n - 1, i + window)
        cand = np.arange(i + 1, hi + 1)
        cost, free = segment_costs(cells[i], cells[cand], multiplier, ok, 0.5)
        good = free & (cost <= (cost_to_goal[i] - cost_to_goal[cand]) * (1.0 + 1e-6) + 1e-9)
        good[0] = True  # the next grid cell is always acceptable
        j = int(cand[np.nonzero(good)[0][-1]])
        kept.append(j)
        i = j
    return np.asarray(kept)


def resample(points: np.ndarray, spacing: float) -> np.ndarray:
    """Points along the polyline every ``spacing`` metres (vertices' ends kept)."""
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    if pts.shape[0] < 2:
        return pts.copy()
    seg = np.hypot(*np.diff(pts, axis=0).T)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    if s[-1] <= 0.0:
        return pts[:1].copy()
    q = np.append(np.arange(0.0, s[-1], spacing), s[-1])
    return np.stack([np.interp(q, s, pts[:, 0]), np.interp(q, s, pts[:, 1])], axis=1)


def headings(points: np.ndarray, final_yaw: float) -> np.ndarray:
    """Yaw of each path point: along the next segment, ``final_yaw`` at the end."""
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    yaw = np.full(pts.shape[0], float(final_yaw))
    if pts.shape[0] >= 2:
        d = np.diff(pts, axis=0)
        yaw[:-1] = np.arctan2(d[:, 1], d[:, 0])
    return yaw
