"""door_detection node (thesis 5.4.3, 6.3): upward camera cloud + laser + tf ->
/door_detection/doorways (geometry_msgs/PoseArray in the robot frame, stamped with the
cloud's time, each pose facing out of the room).

For each cloud: robot pose in ``odom`` at the cloud's stamp -> the movement gate
(section ``door_gate``); cloud into ``base_footprint``; the scan nearest in time (kept
for ``~scan_buffer`` s) into ``base_footprint`` at the cloud's stamp through ``odom``;
then the core. An empty PoseArray is published when the check ran and found nothing.
Parameters: ``~config`` (sections ``door_detection`` and ``door_gate``) plus private
overrides of the door_detection fields, ``~robot_frame``, ``~odom_frame``,
``~tf_timeout`` (s, 0.1), ``~scan_buffer`` (s, 1.0), ``~max_scan_offset`` (s, 0.2).
Dropped clouds are counted per reason on ``/diagnostics`` (status ``door_detection``,
with a throttled warning), never fatal: ``odom_tf`` (no robot pose in odom at the
cloud's stamp), ``malformed_cloud`` (no x/y/z field, truncated), ``empty_cloud`` (no
points), ``no_scan`` (none within ``~max_scan_offset``), ``sensor_tf`` (no camera or
laser tf). ``malformed_cloud`` and ``empty_cloud`` are checked before the movement gate
(the header only; cheap), so they are counted while the robot stands too; the gate then
skips clouds of a robot that has not moved enough, uncounted (that is no fault).
"""
from __future__ import annotations

import collections
import threading
from typing import Deque, Tuple

import numpy as np
import rospy
import tf2_ros
from geometry_msgs.msg import Pose, PoseArray
from sensor_msgs.msg import LaserScan, PointCloud2

from active_object_search import config_path
from active_object_search.core.geometry import quaternion_from_yaw
from active_object_search.nodes.diagnostics import DropCounter
from active_object_search.nodes.steady_tf import SteadyBuffer
from active_object_search.perception.door_detection import (DoorDetectionOptions,
                                                            detect_doorways)
from active_object_search.perception.gating import MotionGate, MotionGateOptions
from active_object_search.perception.options import options_from
from active_object_search.perception.msg_conversion import (apply, check_cloud_layout,
                                                            cloud_to_array,
                                                            transform_to_matrix,
                                                            yaw_of_matrix)
from active_object_search.perception.scan_filter import scan_points


class DoorDetectionNode:
    def __init__(self) -> None:
        cfg = rospy.get_param("~config", config_path("perception.yaml"))
        private = rospy.get_param("~", {})
        self.options = options_from(DoorDetectionOptions, cfg, "door_detection", private)
        self.gate = MotionGate(options_from(MotionGateOptions, cfg, "door_gate", {}))
        self.robot_frame = rospy.get_param("~robot_frame", "base_footprint")
        self.odom_frame = rospy.get_param("~odom_frame", "odom")
        self.timeout = rospy.Duration(float(rospy.get_param("~tf_timeout", 0.1)))
        self.scan_keep = float(rospy.get_param("~scan_buffer", 1.0))
        self.max_offset = float(rospy.get_param("~max_scan_offset", 0.2))
        self.tf_buffer = SteadyBuffer(rospy.Duration(10.0))
        self.tf_listener = tf2_ros.TransformListener(self.tf_buffer)
        self.scans: Deque[LaserScan] = collections.deque()
        self.lock = threading.Lock()
        self.drops = DropCounter("door_detection", ("odom_tf", "malformed_cloud",
                                                    "empty_cloud", "no_scan", "sensor_tf"))
        self.processed = 0
        self.pub = rospy.Publisher("door_detection/doorways", PoseArray, queue_size=5)
        rospy.Subscriber("scan", LaserScan, self.on_scan, queue_size=10)
        rospy.Subscriber("door_camera/depth/points", PointCloud2, self.on_cloud,
                         queue_size=1, buff_size=2 ** 24)

    def on_scan(self, msg: LaserScan) -> None:
        with self.lock:
            self.scans.append(msg)
            while self.scans and \
                    (msg.header.stamp - self.scans[0].header.stamp).to_sec() > self.scan_keep:
                self.scans.popleft()

    def _nearest_scan(self, stamp: rospy.Time) -> LaserScan:
        with self.lock:
            scans = list(self.scans)
        if not scans:
            raise LookupError("no laser scan received yet")
        best = min(scans, key=lambda s: abs((s.header.stamp - stamp).to_sec()))
        offset = abs((best.header.stamp - stamp).to_sec())
        if offset > self.max_offset:
            raise LookupError("nearest scan is %.2f s from the cloud" % offset)
        return best

    def _robot_pose(self, stamp: rospy.Time) -> Tuple[float, float, float]:
        m = transform_to_matrix(self.tf_buffer.lookup_transform(
            self.odom_frame, self.robot_frame, stamp, self.timeout))
        return float(m[0, 3]), float(m[1, 3]), yaw_of_matrix(m)

    def on_cloud(self, msg: PointCloud2) -> None:
        stamp = msg.header.stamp
        try:
            pose = self._robot_pose(stamp)
        except tf2_ros.TransformException as err:
            self.drops.drop("odom_tf", err)
            return
        # bad input is counted whether or not the robot moved: checked before the gate
        # (a standing robot's empty clouds were skipped uncounted, issue 17)
        try:
            check_cloud_layout(msg)
        except ValueError as err:
            self.drops.drop("malformed_cloud", err)
            return
        if msg.width * msg.height == 0:            # no points: nothing can be checked
            self.drops.drop("empty_cloud", "%dx%d points" % (msg.width, msg.height))
            return
        if not self.gate.moved_enough(pose):
            return
        try:
            cloud = cloud_to_array(msg)            # organized: the border rows matter
        except ValueError as err:                  # what the header check cannot see
            self.drops.drop("malformed_cloud", err)   # (a field beyond point_step)
            return
        try:
            scan = self._nearest_scan(stamp)
            cam = transform_to_matrix(self.tf_buffer.lookup_transform(
                self.robot_frame, msg.header.frame_id, stamp, self.timeout))
            las = transform_to_matrix(self.tf_buffer.lookup_transform_full(
                self.robot_frame, stamp, scan.header.frame_id, scan.header.stamp,
                self.odom_frame, self.timeout))
        except LookupError as err:
            self.drops.drop("no_scan", err)
            return
        except tf2_ros.TransformException as err:
            self.drops.drop("sensor_tf", err)
            return
        pts = apply(cam, cloud)                   # NaN stays NaN; the core drops them
        xy, _ = scan_points(np.asarray(scan.ranges), scan.angle_min, scan.angle_increment,
                            scan.range_min, scan.range_max)
        laser = apply(las, np.column_stack([xy, np.zeros(len(xy))]))[:, :2]
        result = detect_doorways(pts, laser, self.options)
        self.gate.check(pose)
        self.processed += 1
        out = PoseArray()
        out.header.stamp = stamp
        out.header.frame_id = self.robot_frame
        for door in result.doorways:
            p = Pose()
            p.position.x, p.position.y = door.x, door.y
            (p.orientation.x, p.orientation.y, p.orientation.z,
             p.orientation.w) = quaternion_from_yaw(door.yaw)
            out.poses.append(p)
        if result.doorways:
            rospy.loginfo("door_detection: %d doorway(s) at %s", len(result.doorways),
                          ", ".join("(%.2f, %.2f, %.0f deg)" % (d.x, d.y, np.degrees(d.yaw))
                                    for d in result.doorways))
        self.pub.publish(out)


def main() -> None:
    rospy.init_node("door_detection")
    DoorDetectionNode()
    rospy.spin()
