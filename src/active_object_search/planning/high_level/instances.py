"""Random ordering problems for the tests and ``planner_benchmark`` (seeded)."""
from __future__ import annotations

import numpy as np

from active_object_search.planning.high_level.problem import OrderingProblem


def random_problem(rng: np.random.Generator, rooms: int, velocity: float = 0.2,
                   room_spacing: float = 5.0) -> OrderingProblem:
    """``rooms`` rooms to search plus a start room 0 (already searched), centres uniform
    in a square of ``room_spacing`` m per room side (sqrt(rooms) rooms a side), movement
    time = straight-line distance / ``velocity``; P_r(o) mostly small (Beta(1, 6)), T_r
    uniform 60..700 s, E_r(o) between T_r (1 - P_r) and T_r."""
    n = rooms + 1
    side = room_spacing * max(1.0, np.sqrt(n))
    xy = rng.uniform(0.0, side, (n, 2))
    m = np.linalg.norm(xy[:, None, :] - xy[None, :, :], axis=2) / velocity
    p = rng.beta(1.0, 6.0, n)
    t = rng.uniform(60.0, 700.0, n)
    e = t * (1.0 - p * rng.uniform(0.0, 1.0, n))
    return OrderingProblem.build(range(1, n), 0, p, t, e, m)
