#!/usr/bin/env python3
"""rostest for slam_node (see slam_node_first_scan.test): an unusable first scan is a counted
drop, not the end of the node; a later scan with another range_max is rejected."""
import sys
import time
import unittest

import rospy
import rostest
import tf2_ros
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import TransformStamped
from nav_msgs.msg import OccupancyGrid
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import LaserScan


class FirstScanTest(unittest.TestCase):
    def setUp(self):
        rospy.init_node("slam_node_first_scan_check")
        self.clock_pub = rospy.Publisher("/clock", Clock, queue_size=10)
        self.scan_pub = rospy.Publisher("scan", LaserScan, queue_size=10)
        self.counts = {}
        self.maps = []
        rospy.Subscriber("/diagnostics", DiagnosticArray, self._diagnostics)
        rospy.Subscriber("map", OccupancyGrid, self.maps.append)
        self.t = rospy.Time(100.0)
        self._tick()
        self.static = tf2_ros.StaticTransformBroadcaster()
        tf = TransformStamped()
        tf.header.stamp = self.t
        tf.header.frame_id = "odom"
        tf.child_frame_id = "laser"
        tf.transform.rotation.w = 1.0
        self.static.sendTransform(tf)

    def _diagnostics(self, msg):
        for st in msg.status:
            if st.name == "/slam_node":
                self.counts = {kv.key: int(kv.value) for kv in st.values}

    def _tick(self, dt=0.1):
        self.t += rospy.Duration(dt)
        self.clock_pub.publish(Clock(clock=self.t))

    def _scan(self, range_max, ranges):
        m = LaserScan()
        m.header.stamp = self.t
        m.header.frame_id = "laser"
        m.angle_min, m.angle_increment = -1.0, 0.1
        m.range_max = range_max
        m.ranges = ranges
        self.scan_pub.publish(m)

    def _drive_clock_until(self, done, patience=15.0):
        deadline = time.time() + patience  # wall clock: the test's own patience only
        while time.time() < deadline and not done():
            self._tick()
            time.sleep(0.05)
        return done()

    def test_unusable_first_scan_is_counted_then_a_good_scan_maps(self):
        # wait for the node's /diagnostics (it is up and subscribed)
        self.assertTrue(self._drive_clock_until(lambda: "unusable_first_scan" in self.counts),
                        "no /diagnostics from slam_node")
        time.sleep(0.5)
        for _ in range(3):
            self._tick()
            self._scan(0.005, [0.001] * 21)
            time.sleep(0.2)
        self.assertTrue(self._drive_clock_until(
            lambda: self.counts.get("unusable_first_scan", 0) >= 3), self.counts)
        # still alive: a usable scan sets the filter up and the first map comes out
        self._tick()
        self._scan(10.0, [2.0] * 21)
        self.assertTrue(self._drive_clock_until(lambda: bool(self.maps)), "no map after a good scan")
        data = self.maps[-1].data
        self.assertIn(100, data)  # the 21 endpoints 2 m away are walls
        self.assertIn(0, data)    # and the cells before them free
        # a later scan with another range_max would map with the wrong no-return range:
        # rejected and counted, like a changed beam count
        before = self.counts.get("wrong_beam_geometry", 0)
        self._tick()
        self._scan(4.0, [2.0] * 21)
        self.assertTrue(self._drive_clock_until(
            lambda: self.counts.get("wrong_beam_geometry", 0) == before + 1), self.counts)


if __name__ == "__main__":
    rostest.rosrun("active_object_search", "slam_node_first_scan", FirstScanTest, sys.argv)
