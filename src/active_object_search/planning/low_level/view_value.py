"""The next-best-view objective of the search task (thesis 5.7.4, Eq. 5.31-5.33, 5.35)
and its termination rule.
"""
from __future__ import annotations

import math
from typing import Optional

import numpy as np

from active_object_search.core.geometry import Pose2D, wrap_angle


def travel_time(p0: Pose2D, p: Pose2D, omega: float, v: float, t_const: float,
                distance: Optional[float] = None) -> float:
    """Eq. 5.32: turn onto the line p0 -> p, drive it, turn to p's heading, plus T_const.
    ``distance`` replaces the straight-line |p0 p| when a path length is known (the
    shortest path the equation assumes)."""
    dx, dy = p.x - p0.x, p.y - p0.y
    straight = math.hypot(dx, dy)
    if straight > 1e-9:
        line = math.atan2(dy, dx)
        turn = abs(wrap_angle(line - p0.theta)) + abs(wrap_angle(p.theta - line))
    else:
        turn = abs(wrap_angle(p.theta - p0.theta))
    length = straight if distance is None else distance
    return turn / omega + length / v + t_const


def travel_times(p0: Pose2D, x: np.ndarray, y: np.ndarray, theta: np.ndarray,
                 omega: float, v: float, t_const: float,
                 distance: Optional[np.ndarray] = None) -> np.ndarray:
    """Eq. 5.32 vectorised over candidate poses (same rule as :func:`travel_time`)."""
    dx, dy = np.asarray(x) - p0.x, np.asarray(y) - p0.y
    straight = np.hypot(dx, dy)
    line = np.arctan2(dy, dx)
    wrap = lambda a: (a + np.pi) % (2 * np.pi) - np.pi  # noqa: E731
    moving = straight > 1e-9
    turn = np.where(moving, np.abs(wrap(line - p0.theta)) + np.abs(wrap(theta - line)),
                    np.abs(wrap(theta - p0.theta)))
    length = straight if distance is None else distance
    return turn / omega + length / v + t_const


def finding_probability(prob: np.ndarray, vis: np.ndarray, det: np.ndarray,
                        pose: np.ndarray, n_poses: int) -> np.ndarray:
    """Eq. 5.33: P(o|p) = 1 - prod_c (1 - P(Obj_c) P(vis_c|p) P(det_c|p)) for each of
    ``n_poses`` poses; the flat arrays list (cell, pose) pairs, ``pose`` the pose index of
    each (pairs left out contribute a factor 1). Summed in log space."""
    terms = np.log1p(-np.asarray(prob) * np.asarray(vis) * np.asarray(det))
    return 1.0 - np.exp(np.bincount(np.asarray(pose), weights=terms, minlength=n_poses))


def coverage_term(n_interest: np.ndarray, v_b: float) -> np.ndarray:
    """Eq. 5.35: B(p) = V_B |C_B_interest| if that count > 0, else -inf."""
    n = np.asarray(n_interest, dtype=float)
    return np.where(n > 0, v_b * n, -np.inf)


def view_value(p_find: np.ndarray, b: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Eq. 5.31's objective (P(o|p) + B(p)) / T(p0, p); -inf where B is -inf."""
    return (np.asarray(p_find) + np.asarray(b)) / np.asarray(t)


def search_finished(p_left: float, b_best: float) -> bool:
    """Termination of 5.7.4: P(o|p*) = 0 or B(p*) <= 0 (no pose at all also ends it:
    pass -inf). ``p_left`` is the highest P(o|p) of any candidate with B(p) > 0
    (``BestView.p_find_left``), not only the chosen pose's: a chosen pose that only adds
    coverage (P 0) must not end a search that still has poses able to find the object
    (docs/low_level_planner.md)."""
    return not (p_left > 0.0) or not (b_best > 0.0)
