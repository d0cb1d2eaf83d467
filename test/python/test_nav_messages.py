"""The move_base server's message conversions: known yaws, bad poses refused."""
import math

import pytest

rospy = pytest.importorskip("rospy")
from geometry_msgs.msg import Pose, TransformStamped  # noqa: E402

from active_object_search.core.geometry import Pose2D  # noqa: E402
from active_object_search.nodes import move_base_server as node  # noqa: E402


def pose(x, y, qx, qy, qz, qw):
    p = Pose()
    p.position.x, p.position.y = x, y
    p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w = qx, qy, qz, qw
    return p


def test_pose_with_a_known_yaw():
    # a rotation of 90 deg about z: (0, 0, sin 45, cos 45)
    h = math.sqrt(0.5)
    got = node.pose_msg_to_2d(pose(1.5, -2.0, 0.0, 0.0, h, h))
    assert (got.x, got.y, got.theta) == pytest.approx((1.5, -2.0, math.pi / 2))
    # 180 deg: (0, 0, 1, 0)
    assert node.pose_msg_to_2d(pose(0, 0, 0, 0, 1, 0)).theta == pytest.approx(math.pi)


@pytest.mark.parametrize("bad,words", [
    ((float("nan"), 0.0, 0.0, 0.0, 0.0, 1.0), "NaN"),
    ((0.0, float("inf"), 0.0, 0.0, 0.0, 1.0), "NaN"),
    ((0.0, 0.0, 0.0, 0.0, 0.0, float("nan")), "NaN"),
    ((0.0, 0.0, 0.0, 0.0, 0.0, 0.0), "unit quaternion"),    # an unset orientation
    ((0.0, 0.0, 0.0, 0.0, 1.0, 1.0), "unit quaternion"),
])
def test_bad_poses_are_refused_with_the_reason(bad, words):
    with pytest.raises(ValueError, match=words):
        node.pose_msg_to_2d(pose(*bad))


def test_transform_and_pose_stamped_round_trip():
    t = TransformStamped()
    t.transform.translation.x, t.transform.translation.y = 3.0, 4.0
    # -60 deg about z: (0, 0, sin -30, cos -30)
    t.transform.rotation.z, t.transform.rotation.w = -0.5, math.sqrt(3.0) / 2.0
    p = node.transform_to_2d(t)
    assert (p.x, p.y, p.theta) == pytest.approx((3.0, 4.0, -math.pi / 3))
    msg = node.pose_stamped(Pose2D(3.0, 4.0, -math.pi / 3), "map", rospy.Time(5))
    assert msg.header.frame_id == "map" and msg.header.stamp == rospy.Time(5)
    q = msg.pose.orientation
    assert (q.x, q.y, q.z, q.w) == pytest.approx((0.0, 0.0, -0.5, math.sqrt(3.0) / 2.0))
    assert node.pose_msg_to_2d(msg.pose).theta == pytest.approx(-math.pi / 3)


def test_costmap_scans_count_as_alive_from_the_end_of_a_lidar_gap():
    # scan_timeout 1 s: /scan_costmap alive while its last message is < 2 s old
    assert node.costmap_scans_alive(10.0, 9.0, None, 1.0)
    assert not node.costmap_scans_alive(10.0, 7.9, None, 1.0)
    # a 10 s LIDAR silence ended at 70 s: the first /scan after it does not declare the
    # camera costmap dead (its /scan_costmap follows), nor one within 2 s of it
    assert node.costmap_scans_alive(70.0, 59.9, 70.0, 1.0)
    assert node.costmap_scans_alive(71.9, 59.9, 70.0, 1.0)
    # still nothing 2 s after the LIDAR came back: silent
    assert not node.costmap_scans_alive(72.1, 59.9, 70.0, 1.0)
    # a /scan_costmap after the gap counts from itself
    assert node.costmap_scans_alive(72.1, 71.0, 70.0, 1.0)
    # never a /scan_costmap: the raw scans are the LIDAR's obstacles
    assert not node.costmap_scans_alive(1.0, None, None, 1.0)
    assert not node.costmap_scans_alive(1.0, None, 0.5, 1.0)
