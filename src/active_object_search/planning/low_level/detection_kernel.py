"""Probability of detecting an object in a cell relative to the robot (thesis 5.7.4,
figure 5.19; the figure is lost, its caption and text remain).

Near cells weigh more (small objects are hard to detect far away), and detections at the
edge of the field of view are less likely. This package's kernel is the product of a
range term, 1 from the camera's minimum range to ``full_range`` and falling linearly to 0
at the maximum range (0 below the minimum range), and an angle term, 1 in the middle of
the horizontal field of view and falling linearly to 0 over the outer ``edge`` on each
side. docs/parameters.md records the choice.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np


def range_term(r: np.ndarray, min_range: float, full_range: float,
               max_range: float) -> np.ndarray:
    r = np.asarray(r, dtype=float)
    falling = np.clip((max_range - r) / max(max_range - full_range, 1e-9), 0.0, 1.0)
    return np.where(r < min_range, 0.0, np.where(r <= full_range, 1.0, falling))


def angle_term(a: np.ndarray, half_fov: float, edge: float) -> np.ndarray:
    """``a`` [rad] off the optical axis."""
    return np.clip((half_fov - np.abs(np.asarray(a, dtype=float))) / max(edge, 1e-9),
                   0.0, 1.0)


def detection_probability(r: np.ndarray, a: np.ndarray, *, min_range: float,
                          full_range: float, max_range: float, half_fov: float,
                          edge: float) -> np.ndarray:
    """P(det_c | p) of Eq. 5.33 for a cell at range ``r`` and ``a`` off the axis."""
    return range_term(r, min_range, full_range, max_range) * angle_term(a, half_fov, edge)


@dataclasses.dataclass
class Kernel:
    """Cells with a non-zero detection probability for one view heading."""
    offsets: np.ndarray    # (n, 2) int (row, col) offsets from the robot cell
    values: np.ndarray     # (n,) P(det)
    bearings: np.ndarray   # (n,) [rad] map-frame direction robot -> cell


def make_kernel(heading: float, resolution: float, *, min_range: float,
                full_range: float, max_range: float, half_fov: float, edge: float,
                map_yaw: float = 0.0) -> Kernel:
    """The kernel (the thesis' seenKernelPoints / seenKernelValues) for a view along
    ``heading`` (map frame) on a grid whose x axis points along ``map_yaw``."""
    n = int(math.ceil(max_range / resolution))
    dr, dc = np.mgrid[-n:n + 1, -n:n + 1]
    r = np.hypot(dr, dc) * resolution
    bearing_grid = np.arctan2(dr, dc)
    off_axis = (bearing_grid - (heading - map_yaw) + np.pi) % (2 * np.pi) - np.pi
    value = detection_probability(r, off_axis, min_range=min_range, full_range=full_range,
                                  max_range=max_range, half_fov=half_fov, edge=edge)
    keep = value > 0.0
    bearings = (bearing_grid[keep] + map_yaw + np.pi) % (2 * np.pi) - np.pi
    return Kernel(np.stack([dr[keep], dc[keep]], axis=1), value[keep], bearings)
