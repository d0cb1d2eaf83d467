"""LaserScan ranges -> beam end points in the map frame (ROS-free conversion)."""
from __future__ import annotations

from typing import Tuple

import numpy as np

from active_object_search.core.geometry import Pose2D


def scan_endpoints(ranges, angle_min: float, angle_increment: float, range_min: float,
                   range_max: float, sensor: Pose2D,
                   no_return_length: float) -> Tuple[np.ndarray, np.ndarray, int]:
    """End points (N, 2) in the sensor's parent frame, ``hit`` flags and the count of
    NaN beams dropped.

    A range within [range_min, range_max] is a hit. A range outside it (hokuyo_node's 0.0,
    +inf, or beyond the maximum) is a beam without a return: it ends at
    ``min(range_max, no_return_length)`` and only clears. NaN beams are dropped.
    """
    r = np.asarray(ranges, dtype=float).reshape(-1)
    angles = angle_min + angle_increment * np.arange(r.size)
    nan = np.isnan(r)
    r, angles = r[~nan], angles[~nan]
    hit = (r >= range_min) & (r <= range_max)
    length = np.where(hit, r, min(range_max, no_return_length))
    local = np.stack([length * np.cos(angles), length * np.sin(angles)], axis=1)
    return sensor.transform_points(local), hit, int(nan.sum())
