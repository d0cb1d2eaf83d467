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


def camera_beams(costmap_ranges, costmap_angle_min: float, raw_ranges, raw_angle_min: float,
                 angle_increment: float, tolerance: float = 1e-3) -> np.ndarray:
    """Which beams of a ``/scan_costmap`` message the camera shortened (thesis 6.2: each
    beam is min(LIDAR echo, first camera obstacle) over the LIDAR's beams, trimmed at
    both ends): True where the beam differs from the LIDAR scan it was made from, at the
    same angle, by more than ``tolerance`` (m). Beams outside the raw scan are False, so
    are all beams when the two scans' angles do not line up to a finite beam offset (NaN,
    inf or a zero increment)."""
    cm = np.asarray(costmap_ranges, dtype=float).reshape(-1)
    raw = np.asarray(raw_ranges, dtype=float).reshape(-1)
    if angle_increment == 0.0:
        return np.zeros(cm.size, dtype=bool)
    shift = (costmap_angle_min - raw_angle_min) / angle_increment
    if not abs(shift) <= cm.size + raw.size:     # NaN, inf, or no beam in common
        return np.zeros(cm.size, dtype=bool)
    offset = int(round(shift))
    idx = offset + np.arange(cm.size)
    inside = (idx >= 0) & (idx < raw.size)
    out = np.zeros(cm.size, dtype=bool)
    r = raw[idx[inside]]
    c = cm[inside]
    with np.errstate(invalid="ignore"):
        differ = ~(np.abs(c - r) <= tolerance) & ~(np.isnan(c) & np.isnan(r)) & \
            ~(np.isinf(c) & np.isinf(r) & (np.sign(c) == np.sign(r)))
    out[inside] = differ & ~np.isnan(c)
    return out
