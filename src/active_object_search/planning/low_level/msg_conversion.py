"""Message conversions of the low-level planner: plain functions on message objects
(duck-typed, no ROS import), each tested without a master."""
from __future__ import annotations

import math
from typing import Dict, Tuple

from active_object_search.core.geometry import Pose2D


def pose_to_2d(pose) -> Pose2D:
    """geometry_msgs/Pose -> Pose2D; ValueError on NaN/inf or a non-unit quaternion."""
    p, q = pose.position, pose.orientation
    vals = (p.x, p.y, q.x, q.y, q.z, q.w)
    if not all(math.isfinite(v) for v in vals):
        raise ValueError("pose has NaN/inf values")
    n = q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w
    if abs(n - 1.0) > 1e-2:
        raise ValueError("orientation is not a unit quaternion")
    yaw = math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))
    return Pose2D(p.x, p.y, yaw)


def transform_msg_to_2d(t) -> Pose2D:
    """geometry_msgs/Transform -> Pose2D; ValueError on NaN/inf or a non-unit quaternion
    (a huge one made the yaw NaN, a zero one yaw 0)."""
    q = t.rotation
    vals = (t.translation.x, t.translation.y, q.x, q.y, q.z, q.w)
    if not all(math.isfinite(v) for v in vals):
        raise ValueError("transform has NaN/inf values")
    n = q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w
    if abs(n - 1.0) > 1e-2:
        raise ValueError("transform rotation is not a unit quaternion")
    yaw = math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))
    return Pose2D(t.translation.x, t.translation.y, yaw)


def doorways_from_msg(msg) -> Tuple[Dict[int, Pose2D], int]:
    """``/mapping/doorways``: ``poses[i]`` is doorway id ``i`` in the current room frame;
    a NaN pose marks a doorway not in this room. Returns (id -> pose, bad poses)."""
    out, bad = {}, 0
    for i, p in enumerate(msg.poses):
        if all(math.isnan(v) for v in (p.position.x, p.position.y)):
            continue
        try:
            out[i] = pose_to_2d(p)
        except ValueError:
            bad += 1
    return out, bad
