"""The low-level planner node's message conversions (no ROS master needed)."""
import math

import pytest
from geometry_msgs.msg import Pose, PoseArray, Transform

from active_object_search.planning.low_level.msg_conversion import (doorways_from_msg,
                                                                   pose_to_2d,
                                                                   transform_msg_to_2d)


def pose(x, y, yaw):
    p = Pose()
    p.position.x, p.position.y = x, y
    p.orientation.z, p.orientation.w = math.sin(yaw / 2), math.cos(yaw / 2)
    return p


def test_doorways_are_indexed_by_id_and_nan_marks_other_rooms():
    msg = PoseArray()
    other = Pose()
    other.position.x = other.position.y = float("nan")
    other.orientation.w = 1.0
    broken = pose(1.0, 2.0, 0.0)
    broken.orientation.w = float("inf")
    msg.poses = [pose(1.0, 2.0, math.pi / 2), other, pose(-3.0, 0.5, 0.0), broken]
    doors, bad = doorways_from_msg(msg)
    assert sorted(doors) == [0, 2] and bad == 1
    assert (doors[0].x, doors[0].y, doors[0].theta) == pytest.approx((1.0, 2.0, math.pi / 2))
    assert (doors[2].x, doors[2].y) == (-3.0, 0.5)


def test_pose_and_transform_conversion_reject_bad_values():
    p = pose(0.5, -1.0, 2.5)
    assert pose_to_2d(p).theta == pytest.approx(2.5)
    p.orientation.w = 3.0
    with pytest.raises(ValueError, match="unit quaternion"):
        pose_to_2d(p)
    p.position.x = float("nan")
    with pytest.raises(ValueError, match="NaN"):
        pose_to_2d(p)
    t = Transform()
    t.translation.x, t.translation.y = 4.0, -1.0
    t.rotation.z, t.rotation.w = math.sin(-math.pi / 4), math.cos(-math.pi / 4)
    r = transform_msg_to_2d(t)
    assert (r.x, r.y, r.theta) == pytest.approx((4.0, -1.0, -math.pi / 2))
    t.translation.y = float("inf")
    with pytest.raises(ValueError):
        transform_msg_to_2d(t)
