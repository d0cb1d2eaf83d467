"""scan_costmap node (thesis 6.2, figure 6.2): /scan + the main camera's cloud ->
/scan_costmap for the local planner.

The latest cloud is reduced to floor-projected obstacle points in ``base_footprint`` at
its stamp; each scan is then shortened to the first hit with them, after moving them
through ``odom`` to the laser at the scan's stamp (the robot moves between the two).
Parameters: ``~config`` (section ``scan_costmap``) plus overrides, ``~robot_frame``
(base_footprint), ``~odom_frame`` (odom), ``~max_cloud_age`` (s, 1.0),
``~tf_timeout`` (s, 0.1). Drops are counted per reason on ``/diagnostics`` (status
``scan_costmap``, with a throttled warning): ``cloud_malformed`` (no x/y/z field,
truncated) and ``cloud_tf`` (no tf from the cloud's frame at its stamp) drop the cloud;
``scan_without_camera``: the latest cloud is too old or the tf to the scan's time is
missing, so the scan is published unchanged (before the first cloud it is, uncounted);
``bad_scan``: the core rejects the scan (bad angle_min or increment, too short for the
trim), nothing is published.
"""
from __future__ import annotations

import threading
from typing import Optional, Tuple

import numpy as np
import rospy
import tf2_ros
from sensor_msgs.msg import LaserScan, PointCloud2

from active_object_search import config_path
from active_object_search.nodes.diagnostics import DropCounter
from active_object_search.nodes.steady_tf import SteadyBuffer
from active_object_search.perception.options import options_from
from active_object_search.perception.msg_conversion import (apply, cloud_to_array,
                                                            transform_to_matrix)
from active_object_search.perception.scan_costmap import (ScanCostmapOptions,
                                                          costmap_scan, obstacle_points)


class ScanCostmapNode:
    def __init__(self) -> None:
        cfg = rospy.get_param("~config", config_path("perception.yaml"))
        self.options = options_from(ScanCostmapOptions, cfg, "scan_costmap",
                                    rospy.get_param("~", {}))
        self.robot_frame = rospy.get_param("~robot_frame", "base_footprint")
        self.odom_frame = rospy.get_param("~odom_frame", "odom")
        self.max_age = float(rospy.get_param("~max_cloud_age", 1.0))
        self.timeout = rospy.Duration(float(rospy.get_param("~tf_timeout", 0.1)))
        self.tf_buffer = SteadyBuffer(rospy.Duration(10.0))
        self.tf_listener = tf2_ros.TransformListener(self.tf_buffer)
        self.lock = threading.Lock()
        self.obstacles: Optional[Tuple[rospy.Time, np.ndarray]] = None
        self.drops = DropCounter("scan_costmap", ("cloud_malformed", "cloud_tf",
                                                  "scan_without_camera", "bad_scan"))
        self.pub = rospy.Publisher("scan_costmap", LaserScan, queue_size=5)
        rospy.Subscriber("main_camera/depth_registered/points", PointCloud2, self.on_cloud,
                         queue_size=1, buff_size=2 ** 24)
        rospy.Subscriber("scan", LaserScan, self.on_scan, queue_size=5)

    def on_cloud(self, msg: PointCloud2) -> None:
        try:
            cloud = cloud_to_array(msg).reshape(-1, 3)
        except ValueError as err:
            self.drops.drop("cloud_malformed", err)
            return
        try:
            tf = transform_to_matrix(self.tf_buffer.lookup_transform(
                self.robot_frame, msg.header.frame_id, msg.header.stamp, self.timeout))
        except (ValueError, tf2_ros.TransformException) as err:   # ValueError: bad quaternion
            self.drops.drop("cloud_tf", err)
            return
        pts = apply(tf, cloud[np.isfinite(cloud).all(axis=1)])
        xy = obstacle_points(pts, self.options)
        with self.lock:
            self.obstacles = (msg.header.stamp, xy)

    def _discs_in_laser(self, scan: LaserScan) -> Optional[np.ndarray]:
        with self.lock:
            obstacles = self.obstacles
        if obstacles is None:
            return None
        stamp, xy = obstacles
        if abs((scan.header.stamp - stamp).to_sec()) > self.max_age:
            raise LookupError("the latest cloud is %.2f s away from the scan"
                              % (scan.header.stamp - stamp).to_sec())
        tf = self.tf_buffer.lookup_transform_full(scan.header.frame_id, scan.header.stamp,
                                                  self.robot_frame, stamp,
                                                  self.odom_frame, self.timeout)
        p = np.column_stack([xy, np.zeros(len(xy))])
        return apply(transform_to_matrix(tf), p)[:, :2]

    def on_scan(self, msg: LaserScan) -> None:
        try:
            discs = self._discs_in_laser(msg)
        except (LookupError, ValueError, tf2_ros.TransformException) as err:
            discs = None
            self.drops.drop("scan_without_camera", err)
        if discs is None:
            discs = np.zeros((0, 2))
        try:
            ranges, first, _ = costmap_scan(msg.ranges, msg.angle_min, msg.angle_increment,
                                            msg.range_min, msg.range_max, discs,
                                            self.options)
        except ValueError as err:
            self.drops.drop("bad_scan", err)
            return
        out = LaserScan()
        out.header = msg.header
        out.angle_min = first
        out.angle_max = first + (len(ranges) - 1) * msg.angle_increment
        out.angle_increment = msg.angle_increment
        out.time_increment = msg.time_increment
        out.scan_time = msg.scan_time
        out.range_min = msg.range_min
        out.range_max = msg.range_max
        out.ranges = ranges.tolist()
        self.pub.publish(out)


def main() -> None:
    rospy.init_node("scan_costmap")
    ScanCostmapNode()
    rospy.spin()
