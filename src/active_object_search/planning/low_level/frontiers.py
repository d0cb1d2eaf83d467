"""Frontiers and the exploration goal (thesis 5.7.3, 6.7.3, figures 5.16, 6.11, 6.12).

A frontier is an accessible cell next to an unknown one: the intersection of the dilated
unknown image and the accessible image. Clusters smaller than ``min_cells`` (connected
components) are noise and dropped. The goal is not a frontier cell itself: every
accessible cell within ``goal_distance`` of a frontier is a possible goal (figure 6.12);
its cost is the path length from the robot plus ``border_penalty`` when it lies within
``border_band`` of the border of the accessible space, and the cheapest one wins, facing
its nearest frontier cell. Cells under the robot's footprint and near failed goals are no
candidates.
"""
from __future__ import annotations

import dataclasses
import math
from typing import Optional, Sequence, Tuple

import cv2
import numpy as np
from scipy import ndimage

from active_object_search.core.geometry import Pose2D
from active_object_search.navigation.grid import GridMap
from active_object_search.planning.low_level.accessibility import Accessibility
from active_object_search.planning.low_level.distances import path_distances


def frontier_cells(acc: Accessibility, min_cells: int = 1) -> np.ndarray:
    """uint8 image of the frontiers (figure 6.11 (i)), clusters of < ``min_cells``
    8-connected cells removed."""
    frontier = (acc.dilated_unknown & acc.accessible).astype(np.uint8)
    if min_cells > 1 and frontier.any():
        n, labels, stats, _ = cv2.connectedComponentsWithStats(frontier, connectivity=8)
        keep = np.zeros(n, dtype=bool)
        keep[1:] = stats[1:, cv2.CC_STAT_AREA] >= min_cells
        frontier = keep[labels].astype(np.uint8)
    return frontier


def border_distance(accessible: np.ndarray, resolution: float) -> np.ndarray:
    """[m] from each accessible cell's centre to the nearest non-accessible cell's centre
    (0 outside the accessible area)."""
    padded = np.pad(accessible, 1)   # the map edge is a border too
    return ndimage.distance_transform_edt(padded)[1:-1, 1:-1] * resolution


@dataclasses.dataclass
class FrontierGoal:
    pose: Pose2D                   # goal in the map frame, facing its frontier
    cell: Tuple[int, int]
    cost: float                    # [m] path length + penalty
    frontier_cell: Tuple[int, int]


def goal_costs(acc: Accessibility, frontier: np.ndarray, distances: np.ndarray,
               resolution: float, goal_distance: float, border_band: float,
               border_penalty: float) -> np.ndarray:
    """Cost [m] of every possible goal cell (figure 6.12), inf elsewhere."""
    to_frontier = ndimage.distance_transform_edt(frontier == 0) * resolution
    possible = (acc.accessible > 0) & (to_frontier <= goal_distance + 1e-9)
    near_border = border_distance(acc.accessible, resolution) <= border_band + 1e-9
    cost = distances + np.where(near_border, border_penalty, 0.0)
    return np.where(possible, cost, np.inf)


def exploration_goal(grid: GridMap, acc: Accessibility, robot: Pose2D, *,
                     robot_radius: float, goal_distance: float, border_band: float,
                     border_penalty: float, min_cells: int = 1,
                     excluded: Sequence[Tuple[float, float]] = (),
                     excluded_radius: float = 0.0, keep: Optional[Pose2D] = None,
                     keep_margin: float = 0.0) -> Optional[FrontierGoal]:
    """The nearest possible goal cell with the border penalty (6.7.3), or None when no
    frontier is left (or none can be reached). ``keep``: the goal being driven to; it
    stays the goal while it is still a possible goal costing at most ``keep_margin``
    more than the best (a better frontier must be better by that much)."""
    if acc.start_cell is None:
        return None
    frontier = frontier_cells(acc, min_cells)
    if not frontier.any():
        return None
    res = grid.resolution
    dist = path_distances(acc.accessible, acc.start_cell, res)
    cost = goal_costs(acc, frontier, dist, res, goal_distance, border_band, border_penalty)
    rows, cols = np.indices(cost.shape)
    centres = grid.cell_to_world(np.stack([rows.ravel(), cols.ravel()], axis=1))
    cx, cy = centres[:, 0].reshape(cost.shape), centres[:, 1].reshape(cost.shape)
    # the goal must lie outside the robot's footprint (6.7.3, special case)
    cost[np.hypot(cx - robot.x, cy - robot.y) <= robot_radius] = np.inf
    for ex, ey in excluded:
        cost[np.hypot(cx - ex, cy - ey) <= excluded_radius] = np.inf
    if not np.isfinite(cost).any():
        return None
    flat = int(np.argmin(cost))
    cell = (flat // cost.shape[1], flat % cost.shape[1])
    if keep is not None:
        kc = grid.world_to_cell(np.array([[keep.x, keep.y]]))[0]
        if grid.inside(kc.reshape(1, 2))[0] and \
                cost[kc[0], kc[1]] <= cost[cell] + keep_margin:
            cell = (int(kc[0]), int(kc[1]))
    idx = ndimage.distance_transform_edt(frontier == 0, return_distances=False,
                                         return_indices=True)
    fcell = (int(idx[0][cell]), int(idx[1][cell]))
    gx, gy = float(cx[cell]), float(cy[cell])
    fx, fy = grid.cell_to_world(np.array([fcell]))[0]
    if math.hypot(fx - gx, fy - gy) > 1e-9:
        yaw = math.atan2(fy - gy, fx - gx)
    else:
        yaw = math.atan2(gy - robot.y, gx - robot.x)
    return FrontierGoal(Pose2D(gx, gy, yaw), cell, float(cost[cell]), fcell)
