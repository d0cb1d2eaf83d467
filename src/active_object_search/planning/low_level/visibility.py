"""P(vis_c | p) of Eq. 5.33: the visibility model of thesis 5.7.4, Eq. 5.34.

Eq. 5.34 is lost from the thesis; its text says the probability "depends on the angle
between the best view direction and the direction from robot to object". This package
uses a Gaussian of that angle, cut off at 90 degrees (docs/parameters.md):
``exp(-d^2 / (2 sigma^2))`` for ``|d| < pi/2``, 0 beyond. A cell without a best direction
(inside the dilated accessible area, nothing in front of it) is visible from anywhere.
"""
from __future__ import annotations

import numpy as np


def visibility_probability(view_bearing: np.ndarray, best_direction: np.ndarray,
                           sigma: float) -> np.ndarray:
    """Eq. 5.34 (lost; our Gaussian). ``view_bearing``: direction robot -> cell [rad];
    ``best_direction``: the cell's direction-map value (NaN: none)."""
    best = np.asarray(best_direction, dtype=float)
    d = (np.asarray(view_bearing, dtype=float) - best + np.pi) % (2 * np.pi) - np.pi
    vis = np.where(np.abs(d) < np.pi / 2, np.exp(-d * d / (2.0 * sigma * sigma)), 0.0)
    return np.where(np.isnan(best), 1.0, vis)


def ray_samples(offsets: np.ndarray, resolution: float, clear: float):
    """Sample points of the straight line from the camera (the view pose's cell) to each
    kernel cell ``offsets`` (n, 2), one per ``resolution`` of its length, leaving out the
    last ``clear`` metres before the cell (the target's own surface and its edge).
    Returns (n, K, 2) int cell offsets, (n, K) fractions t of the way to the cell and an
    (n, K) bool mask of the samples that exist (K: the longest line's count)."""
    off = np.asarray(offsets, dtype=float).reshape(-1, 2)
    t, valid = line_fractions(np.hypot(off[:, 0], off[:, 1]) * resolution, resolution, clear)
    cells = np.rint(t[:, :, None] * off[:, None, :]).astype(np.int64)
    return cells, t, valid


def line_fractions(length: np.ndarray, step: float, clear: float):
    """(n, K) fractions t of the way along lines of ``length`` (n,) at every ``step``
    from the start, and the (n, K) mask of those short of the last ``clear`` metres
    (t is 0 where masked; K: the longest line's count)."""
    length = np.asarray(length, dtype=float).reshape(-1)
    k_max = int(np.ceil(length.max() / step)) if len(length) and length.max() > 0 else 0
    k = np.arange(1, max(k_max, 1) + 1, dtype=float)
    t = (k[None, :] * step) / np.maximum(length[:, None], 1e-12)
    valid = t * length[:, None] < length[:, None] - clear
    return np.where(valid, t, 0.0), valid


LEVELS = 63     # voxel layers a column's bit mask holds (z index 0 .. 62)


def line_of_sight(levels: np.ndarray, sample_idx: np.ndarray, t: np.ndarray,
                  valid: np.ndarray, camera_height: float, target_height: np.ndarray,
                  voxel: float, tolerance: float = 0.0,
                  transmission: float = 0.0) -> np.ndarray:
    """Occlusion (beyond the thesis; docs/low_level_planner.md, "What hides a surface"):
    1 where the straight line from the camera at ``camera_height`` to a target at
    ``target_height`` (per pair) passes no voxel the search has seen a surface in, else
    ``transmission`` to the power of the number of its samples that do (a voxel holding a
    surface need not be full: bottles 0.08 m wide, 0.03 m apart, fill whole 0.1 m voxels,
    so each hiding sample lets ``transmission`` of the view through; 0: any hides it).
    A sample hides when the voxel ``tolerance`` above the line holds a surface (half a
    voxel: a line grazing a counter's top, whose samples share the voxel the line passes,
    must not count as hidden; a wall cabinet above the line does not hide what is under
    it). ``levels``: flat per-cell bit masks, bit k set when the column's voxel k (z from
    k ``voxel`` to k + 1) holds a surface; ``sample_idx`` (pairs, K) flat indices of the
    line's samples, ``t`` their fractions of the way, ``valid`` which exist."""
    z_line = camera_height + (np.asarray(target_height, dtype=float)[:, None]
                              - camera_height) * t
    k = np.floor((z_line + tolerance) / voxel).astype(np.int64)
    inside = valid & (k >= 0) & (k < LEVELS)
    bits = np.right_shift(levels[sample_idx], np.clip(k, 0, LEVELS - 1)) & 1
    n = np.count_nonzero(inside & (bits == 1), axis=1)
    if transmission <= 0.0:
        return np.where(n > 0, 0.0, 1.0)
    return np.power(float(transmission), n)


def transmission_to_points(levels: np.ndarray, grid, origin: np.ndarray,
                           points: np.ndarray, voxel: float, tolerance: float,
                           transmission: float) -> np.ndarray:
    """(N,) :func:`line_of_sight` from a camera at ``origin`` (3,) to each of ``points``
    (N, 3), both in ``grid``'s frame, over the seen surfaces ``levels`` (the grid's
    (rows, cols) bit masks): the share of an object at each point the view shows, by the
    same model the view evaluation expects it with (beyond the thesis; the search's miss
    evidence is scaled by it, docs/low_level_planner.md, "What hides a surface"). The
    line is sampled every grid cell, up to the last ``voxel`` before the point; samples
    outside the grid hide nothing; a non-finite point gets 1 (the map drops it)."""
    pts = np.asarray(points, dtype=float).reshape(-1, 3)
    o = np.asarray(origin, dtype=float).reshape(3)
    finite = np.all(np.isfinite(pts), axis=1)
    if not finite.all():
        out = np.ones(len(pts))
        if finite.any() and np.all(np.isfinite(o)):
            out[finite] = transmission_to_points(levels, grid, o, pts[finite], voxel,
                                                 tolerance, transmission)
        return out
    if not len(pts) or not np.all(np.isfinite(o)):
        return np.ones(len(pts))
    d = pts[:, :2] - o[None, :2]
    t, valid = line_fractions(np.hypot(d[:, 0], d[:, 1]), grid.resolution, voxel)
    xy = o[None, None, :2] + t[:, :, None] * d[:, None, :]
    cells = grid.world_to_cell(xy.reshape(-1, 2)).reshape(len(pts), -1, 2)
    inside = grid.inside(cells.reshape(-1, 2)).reshape(valid.shape)
    valid = valid & inside
    rows = np.clip(cells[:, :, 0], 0, levels.shape[0] - 1)
    cols = np.clip(cells[:, :, 1], 0, levels.shape[1] - 1)
    flat = np.asarray(levels, dtype=np.int64).ravel()
    return line_of_sight(flat, rows * levels.shape[1] + cols, t, valid, float(o[2]),
                         pts[:, 2], voxel, tolerance, transmission)
