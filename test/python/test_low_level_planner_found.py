"""low_level_planner.found_since: a high-confidence detection whose camera -> map
transform is not in the buffer yet is not reported (before, its position came back in the
camera's optical frame and a search reported the remote 2.5 m from where it was:
fault_benchmark empty_scan at fae323b); it stays among the recent detections and the next
call, with the transform there, reports it in the map frame. The node runs without a
master: tf, the options and rospy's logging are stand-ins."""
import collections
import math
import threading
import types

import pytest
import rospy
import tf2_ros
from geometry_msgs.msg import Point, TransformStamped

from fuzz_support import add_generated_messages
from node_support import FakeRospy

add_generated_messages()
pytest.importorskip("active_object_search.msg", reason="needs the built workspace "
                    "(run through scripts/ros_env)")
from active_object_search.msg import HighConfidenceObjects  # noqa: E402
from active_object_search.nodes import diagnostics  # noqa: E402
from active_object_search.nodes.low_level_planner import LowLevelPlanner  # noqa: E402


class LateBuffer:
    """No map -> camera transform until `arrive()`; then map <- camera is a 90 deg turn
    and (1, 2, 0)."""
    def __init__(self):
        self.there = False
        self.asked = []

    def arrive(self):
        self.there = True

    def lookup_transform(self, target, source, stamp, timeout):
        self.asked.append((target, source, stamp, timeout.to_sec()))
        if not self.there:
            raise tf2_ros.ExtrapolationException("Lookup would require extrapolation 0.66 s "
                                                 "into the future")
        t = TransformStamped()
        t.header.frame_id, t.child_frame_id = target, source
        t.transform.translation.x, t.transform.translation.y = 1.0, 2.0
        t.transform.rotation.z = math.sin(math.pi / 4)
        t.transform.rotation.w = math.cos(math.pi / 4)
        return t


def planner():
    n = LowLevelPlanner.__new__(LowLevelPlanner)
    n.fake = FakeRospy()
    n.drops = diagnostics.DropCounter("low_level_planner", ("vision_tf",), publish=False,
                                      ros=n.fake)
    n.lock = threading.Lock()
    n.detections = collections.deque(maxlen=20)
    n.tf_missed = collections.OrderedDict()
    n.opts = types.SimpleNamespace(high_confidence=0.9)
    n.grid = None
    n.global_frame = "map"
    n.tf_buffer = LateBuffer()
    n.tf_timeout = 0.2
    return n


def test_a_detection_without_its_transform_waits_for_it():
    n = planner()
    remote = 65
    msg = HighConfidenceObjects(positions=[Point(0.5, 0.0, 0.0)], object_types=[remote],
                                confidences=[0.95])
    msg.header.frame_id = "main_camera_optical_frame"
    msg.header.stamp = rospy.Time(84.8)
    n.detections.append((rospy.Time(84.8), msg))

    assert n.found_since(rospy.Time(80.0), remote) is None
    assert n.drops["vision_tf"] == 1
    assert n.tf_buffer.asked == [("map", "main_camera_optical_frame", rospy.Time(84.8), 0.2)]
    # tried again without a wait, and counted once
    assert n.found_since(rospy.Time(80.0), remote) is None
    assert n.tf_buffer.asked[-1][3] == 0.0
    assert n.drops["vision_tf"] == 1

    n.tf_buffer.arrive()
    found = n.found_since(rospy.Time(80.0), remote)
    assert found is not None
    assert found.header.frame_id == "map"
    # R(90 deg) (0.5, 0, 0) + (1, 2, 0)
    assert (found.point.x, found.point.y, found.point.z) == pytest.approx((1.0, 2.5, 0.0))
    assert found.header.stamp == rospy.Time(84.8)
    assert n.drops["vision_tf"] == 1
    # another class, or a detection from before the task, is not reported
    assert n.found_since(rospy.Time(80.0), remote + 1) is None
    assert n.found_since(rospy.Time(90.0), remote) is None
