"""ROS-free parts of ``task_benchmark``: exploration coverage against the ground truth,
doorway and object matching, the summary line.

Coverage (issue 14): the fraction of the ground truth's reachable free cells of a room
(robot-centre positions connected to the start at the robot's radius, inside the room's
polygon) that are known (free or occupied, not -1) in the planner's map after the
EXPLORE. The planner's map frame is the SLAM frame: the odometry frame at the start,
i.e. world = start * map.
"""
from __future__ import annotations

import math
from typing import Iterable, Sequence, Tuple

import numpy as np

from active_object_search.core.geometry import Pose2D
from active_object_search.navigation.grid import GridMap
from active_object_search.planning.low_level.accessibility import compute_accessibility


def reachable_room_cells(truth: GridMap, start: Pose2D, robot_radius: float,
                         room_mask: np.ndarray) -> np.ndarray:
    """(n, 2) world points: centres of the ground truth's cells the robot centre can
    reach from ``start`` that lie in the room."""
    acc = compute_accessibility(truth, start, robot_radius)
    cells = np.argwhere((acc.accessible > 0) & room_mask)
    return truth.cell_to_world(cells)


def coverage(points_world: np.ndarray, explored: GridMap, map_in_world: Pose2D) -> float:
    """Fraction of ``points_world`` that are known cells of ``explored`` (whose frame sits
    at ``map_in_world`` in the world)."""
    if not len(points_world):
        return 0.0
    local = map_in_world.inverse().transform_points(points_world)
    cells = explored.world_to_cell(local)
    inside = explored.inside(cells)
    known = np.zeros(len(cells), dtype=bool)
    c = cells[inside]
    known[inside] = explored.data[c[:, 0], c[:, 1]] >= 0
    return float(np.count_nonzero(known)) / len(cells)


def matched(found: Iterable[Tuple[float, float]], truth: Sequence[Tuple[float, float]],
            radius: float) -> int:
    """How many of the ``truth`` points have a ``found`` point within ``radius``."""
    f = np.asarray(list(found), dtype=float).reshape(-1, 2)
    if not len(f):
        return 0
    return sum(1 for t in truth
               if np.min(np.hypot(f[:, 0] - t[0], f[:, 1] - t[1])) <= radius)


def find_correct(found: Tuple[float, float], truth: Sequence[Tuple[float, float]],
                 radius: float) -> bool:
    """A reported position is correct when some object of the class lies within
    ``radius`` of it (home's two knives lie 0.06 m apart: a find between them matches
    both and is still one correct find)."""
    return matched([found], truth, radius) >= 1


def summary_line(coverage_value: float, explore_s: float, doorways: int, doorways_total: int,
                 found: int, searched: int, search_s: Sequence[float]) -> str:
    mean = float(np.mean(search_s)) if len(search_s) else math.nan
    return ("explore_coverage=%.3f explore_s=%.1f doorways_found=%d/%d search_found=%d/%d "
            "search_s_mean=%.1f" % (coverage_value, explore_s, doorways, doorways_total,
                                    found, searched, mean))
