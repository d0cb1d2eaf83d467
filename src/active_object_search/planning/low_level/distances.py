"""Shortest-path distances over accessible cells (for frontier choice and T(p0, p)).

Reuses the navigation planner's 8-connected graph (``navigation.planner.build_graph``):
accessible cells cost 0, the rest are lethal, so an edge costs its length in metres and
the Dijkstra result is the path length from the robot to every accessible cell.
"""
from __future__ import annotations

from typing import Tuple

import numpy as np
from scipy.sparse.csgraph import dijkstra

from active_object_search.navigation.costmap import FREE, LETHAL
from active_object_search.navigation.planner import PlannerOptions, build_graph


def path_distances(accessible: np.ndarray, start: Tuple[int, int],
                   resolution: float) -> np.ndarray:
    """(rows, cols) path length [m] from ``start`` to every cell; inf where no path."""
    costs = np.where(accessible > 0, FREE, LETHAL).astype(np.uint8)
    if not accessible[start]:
        return np.full(accessible.shape, np.inf)
    graph = build_graph(costs, resolution, PlannerOptions())
    node = start[0] * accessible.shape[1] + start[1]
    dist = dijkstra(graph, directed=False, indices=node)
    return dist.reshape(accessible.shape)
