"""door_detection node: bad clouds are counted (and logged) before the movement gate, so
a standing robot's empty or malformed door camera clouds are drops on /diagnostics too
(issue 17; they were skipped uncounted, docs/reliability.md). The node's ``on_cloud``
runs without a master: tf, the gate and rospy's logging are stand-ins."""
import struct

import numpy as np
from geometry_msgs.msg import TransformStamped
from sensor_msgs.msg import PointCloud2, PointField

from active_object_search.nodes import diagnostics
from node_support import FakeRospy
from active_object_search.nodes.door_detection import DoorDetectionNode
from active_object_search.perception.msg_conversion import (check_cloud_layout,
                                                            cloud_to_array)

import pytest


class Buffer:
    def lookup_transform(self, *args):
        t = TransformStamped()
        t.transform.rotation.w = 1.0
        return t


class StandingGate:
    """The robot has not moved: the gate lets nothing through."""
    def __init__(self):
        self.asked = 0

    def moved_enough(self, pose):
        self.asked += 1
        return False


def node():
    n = DoorDetectionNode.__new__(DoorDetectionNode)
    n.fake = FakeRospy()
    n.drops = diagnostics.DropCounter("door_detection", ("odom_tf", "malformed_cloud",
                                                         "empty_cloud", "no_scan",
                                                         "sensor_tf"),
                                      publish=False, ros=n.fake)
    n.tf_buffer = Buffer()
    n.odom_frame, n.robot_frame = "odom", "base_footprint"
    n.timeout = None
    n.gate = StandingGate()
    n.processed = 0
    return n


def cloud(width=2, height=1, data_bytes=None):
    msg = PointCloud2()
    msg.header.frame_id = "door_camera_depth_optical_frame"
    msg.fields = [PointField(name=n, offset=4 * i, datatype=PointField.FLOAT32, count=1)
                  for i, n in enumerate("xyz")]
    msg.point_step, msg.width, msg.height = 12, width, height
    msg.row_step = 12 * width
    data = b"".join(struct.pack("<3f", 1.0, 0.0, 0.5) for _ in range(width * height))
    msg.data = data if data_bytes is None else data[:data_bytes]
    return msg


def test_empty_cloud_is_counted_and_logged_while_standing():
    n = node()
    n.on_cloud(cloud(width=0, height=0))
    n.on_cloud(cloud(width=0, height=0))
    assert n.drops.totals()["empty_cloud"] == 2
    assert n.fake.warnings == ["door_detection: dropped empty_cloud (1 so far): 0x0 points"]
    assert n.gate.asked == 0          # dropped before the gate
    # a valid cloud of a standing robot goes to the gate and is skipped, uncounted
    n.on_cloud(cloud())
    assert n.gate.asked == 1
    assert sum(n.drops.totals().values()) == 2


def test_malformed_cloud_is_counted_before_the_gate():
    n = node()
    n.on_cloud(cloud(width=4, data_bytes=20))           # 4 points declared, 20 bytes
    assert n.drops.totals()["malformed_cloud"] == 1
    assert "data has 20 bytes" in n.fake.warnings[0]
    assert n.gate.asked == 0


def test_check_cloud_layout_agrees_with_cloud_to_array():
    good = cloud(width=3)
    check_cloud_layout(good)
    assert cloud_to_array(good).shape == (1, 3, 3)
    bad_step = cloud()
    bad_step.row_step = 10
    no_z = cloud()
    no_z.fields = no_z.fields[:2]
    for msg, text in ((cloud(width=3, data_bytes=35), "35 bytes"),
                      (bad_step, "row_step 10"), (no_z, "no z field")):
        with pytest.raises(ValueError, match=text):
            check_cloud_layout(msg)
        with pytest.raises(ValueError, match=text):
            cloud_to_array(msg)
    empty = cloud(width=0, height=0)
    check_cloud_layout(empty)                            # empty is well-formed
    assert np.asarray(cloud_to_array(empty)).size == 0
