"""Optimal global planner: Dijkstra over the 8-connected inflated cost grid.

The search runs from the goal over the whole reachable grid (scipy.sparse.csgraph), so
the resulting navigation function gives the optimal path from *any* start cell: re-plans
while the robot drives, and ``make_plan`` queries, cost no new search.

Edge cost (global_planner's cell cost, per metre): a step of length ``l`` between cells
``u`` and ``v`` costs ``l * (f(u) + f(v)) / 2`` with ``f = (neutral_cost + cost_factor *
cost) / neutral_cost``; free space therefore costs its length in metres.
"""
from __future__ import annotations

import dataclasses
import math
from typing import Optional, Tuple

import numpy as np
from scipy import ndimage
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra

from active_object_search.core.params import param
from active_object_search.navigation.costmap import INSCRIBED, LETHAL, NO_INFORMATION


@dataclasses.dataclass(frozen=True)
class PlannerOptions:
    allow_unknown: bool = param(False, doc="plan through unknown cells")
    neutral_cost: float = param(50.0, "", lo=0.0, lo_open=True,
                                doc="global_planner's cost of a free cell")
    cost_factor: float = param(0.8, "", lo=0.0,
                               doc="global_planner's multiplier of the costmap value")
    unknown_cost: int = param(100, "", lo=0, hi=252,
                              doc="costmap value assumed for unknown cells when allowed")
    default_tolerance: float = param(0.0, "m", lo=0.0,
                                     doc="plan to the nearest free cell within this "
                                         "distance of a blocked goal")
    start_escape_radius: float = param(0.3, "m", lo=0.0,
                                       doc="a robot inside the inscribed zone starts "
                                           "from the nearest free cell within this")


class PlanError(Exception):
    """No plan; ``reason`` is one of the class constants, ``str()`` says why."""
    OUTSIDE = "outside_map"
    IN_OBSTACLE = "in_obstacle"
    TOO_CLOSE = "too_close"
    UNKNOWN = "unknown_space"
    UNREACHABLE = "unreachable"
    START_BLOCKED = "start_blocked"

    def __init__(self, reason: str, message: str) -> None:
        super().__init__(message)
        self.reason = reason


def traversable(costs: np.ndarray, allow_unknown: bool) -> np.ndarray:
    """Cells the robot centre may occupy: below inscribed, unknown only when allowed."""
    ok = costs < INSCRIBED
    if allow_unknown:
        ok |= costs == NO_INFORMATION
    return ok


def cell_multiplier(costs: np.ndarray, options: PlannerOptions) -> np.ndarray:
    """Per-metre cost f of every cell (global_planner's neutral + factor * cost)."""
    c = np.where(costs == NO_INFORMATION, options.unknown_cost, costs).astype(float)
    return (options.neutral_cost + options.cost_factor * c) / options.neutral_cost


_OFFSETS = ((0, 1, 1.0), (1, 0, 1.0), (1, 1, math.sqrt(2.0)), (1, -1, math.sqrt(2.0)))


def build_graph(costs: np.ndarray, resolution: float, options: PlannerOptions) -> csr_matrix:
    """Undirected 8-connected graph over traversable cells (node = row * cols + col)."""
    rows, cols = costs.shape
    ok = traversable(costs, options.allow_unknown)
    f = cell_multiplier(costs, options)
    index = np.arange(rows * cols).reshape(rows, cols)
    src, dst, wgt = [], [], []
    for dr, dc, length in _OFFSETS:
        r0, r1 = 0, rows - dr
        c0, c1 = max(0, -dc), cols - max(0, dc)
        a = (slice(r0, r1), slice(c0, c1))
        b = (slice(r0 + dr, r1 + dr), slice(c0 + dc, c1 + dc))
        both = ok[a] & ok[b]
        src.append(index[a][both])
        dst.append(index[b][both])
        wgt.append(length * resolution * 0.5 * (f[a][both] + f[b][both]))
    n = rows * cols
    return csr_matrix((np.concatenate(wgt), (np.concatenate(src), np.concatenate(dst))),
                      shape=(n, n))


@dataclasses.dataclass
class NavigationFunction:
    """Cost-to-goal of every cell and the successor tree toward the goal cell."""
    costs: np.ndarray
    goal_cell: Tuple[int, int]
    distance: np.ndarray      # (rows, cols) cost to the goal, inf where unreachable
    successor: np.ndarray     # (rows * cols,) next node toward the goal, -9999 at goal/none

    def reachable(self, cell) -> bool:
        return bool(np.isfinite(self.distance[cell[0], cell[1]]))

    def path_from(self, cell) -> np.ndarray:
        """(N, 2) cells from ``cell`` to the goal cell (both included)."""
        if not self.reachable(cell):
            raise PlanError(PlanError.UNREACHABLE, "no path from cell %r to the goal" % (cell,))
        cols = self.costs.shape[1]
        node = int(cell[0]) * cols + int(cell[1])
        goal = self.goal_cell[0] * cols + self.goal_cell[1]
        nodes = [node]
        while node != goal:
            node = int(self.successor[node])
            nodes.append(node)
        arr = np.asarray(nodes)
        return np.stack([arr // cols, arr % cols], axis=1)


class GridPlanner:
    """Plans on one cost grid; the graph is built once per grid."""

    def __init__(self, costs: np.ndarray, resolution: float, options: PlannerOptions) -> None:
        self.costs = costs
        self.resolution = resolution
        self.options = options
        self.ok = traversable(costs, options.allow_unknown)
        self.graph = build_graph(costs, resolution, options)
        self._nearest: Optional[np.ndarray] = None

    def _nearest_free(self, cell, radius: float) -> Optional[Tuple[int, int]]:
        if self._nearest is None:
            if not self.ok.any():
                return None
            self._nearest = ndimage.distance_transform_edt(
                ~self.ok, return_distances=False, return_indices=True)
        r, c = int(cell[0]), int(cell[1])
        nr, nc = int(self._nearest[0][r, c]), int(self._nearest[1][r, c])
        if math.hypot(nr - r, nc - c) * self.resolution <= radius + 1e-9:
            return nr, nc
        return None

    def _inside(self, cell) -> bool:
        return 0 <= cell[0] < self.costs.shape[0] and 0 <= cell[1] < self.costs.shape[1]

    def check_goal(self, cell) -> Tuple[int, int]:
        """The cell to plan to, or PlanError saying why the goal cannot be a target."""
        if not self._inside(cell):
            raise PlanError(PlanError.OUTSIDE, "the goal lies outside the map")
        cell = (int(cell[0]), int(cell[1]))
        if self.ok[cell]:
            return cell
        near = (self._nearest_free(cell, self.options.default_tolerance)
                if self.options.default_tolerance > 0.0 else None)
        if near is not None:
            return near
        cost = int(self.costs[cell])
        if cost == LETHAL:
            raise PlanError(PlanError.IN_OBSTACLE, "the goal lies inside an obstacle")
        if cost == INSCRIBED:
            raise PlanError(PlanError.TOO_CLOSE, "the goal is closer to an obstacle than "
                            "the robot radius")
        raise PlanError(PlanError.UNKNOWN, "the goal lies in unknown space "
                        "(allow_unknown is false)")

    def navigation_function(self, goal_cell) -> NavigationFunction:
        goal = self.check_goal(goal_cell)
        cols = self.costs.shape[1]
        node = goal[0] * cols + goal[1]
        dist, pred = dijkstra(self.graph, directed=False, indices=node,
                              return_predecessors=True)
        return NavigationFunction(self.costs, goal, dist.reshape(self.costs.shape), pred)

    def start_cell(self, cell) -> Tuple[int, int]:
        """The robot's cell, or the nearest traversable one when it stands too close."""
        if not self._inside(cell):
            raise PlanError(PlanError.START_BLOCKED, "the robot is outside the map")
        cell = (int(cell[0]), int(cell[1]))
        if self.ok[cell]:
            return cell
        near = self._nearest_free(cell, self.options.start_escape_radius)
        if near is None:
            raise PlanError(PlanError.START_BLOCKED, "the robot stands in an obstacle "
                            "with no free cell within %.2f m"
                            % self.options.start_escape_radius)
        return near

    def plan(self, start_cell, goal_cell,
             field: Optional[NavigationFunction] = None) -> Tuple[np.ndarray, float]:
        """Optimal cell path start -> goal and its cost; PlanError when there is none."""
        if field is None:
            field = self.navigation_function(goal_cell)
        start = self.start_cell(start_cell)
        if not field.reachable(start):
            raise PlanError(PlanError.UNREACHABLE, "no path from the robot to the goal")
        cells = field.path_from(start)
        if start != (int(start_cell[0]), int(start_cell[1])):
            cells = np.vstack([np.asarray(start_cell, dtype=int).reshape(1, 2), cells])
        return cells, float(field.distance[start])
