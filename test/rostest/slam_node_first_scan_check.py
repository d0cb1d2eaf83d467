#!/usr/bin/env python3
"""rostest for slam_node (see slam_node_first_scan.test): an unusable first scan (no usable
range, NaN angle_increment, NaN angle_min) is a counted unusable_first_scan drop, not the
end of the node; later scans that differ from the first in one geometry field at a time
(beam count, angle_min, angle_increment, range_max, a NaN angle_min) are each rejected."""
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

    def _scan(self, range_max, ranges, angle_min=-1.0, angle_increment=0.1):
        m = LaserScan()
        m.header.stamp = self.t
        m.header.frame_id = "laser"
        m.angle_min, m.angle_increment = angle_min, angle_increment
        m.range_max = range_max
        m.ranges = ranges
        self.scan_pub.publish(m)

    def _drive_clock_until(self, done, patience=15.0):
        deadline = time.time() + patience  # wall clock: the test's own patience only
        while time.time() < deadline and not done():
            self._tick()
            time.sleep(0.05)
        return done()

    def _count(self, reason):
        return self.counts.get(reason, 0)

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
            lambda: self._count("unusable_first_scan") >= 3), self.counts)
        # non-finite geometry in the first scan: unusable, not a filter set up with NaN
        # angles (which made every later check pass and counted invalid_odometry)
        nan = float("nan")
        for field in ({"angle_increment": nan}, {"angle_min": nan},
                      {"angle_increment": float("inf")}):
            before = self._count("unusable_first_scan")
            self._tick()
            self._scan(10.0, [2.0] * 21, **field)
            self.assertTrue(self._drive_clock_until(
                lambda: self._count("unusable_first_scan") == before + 1),
                "%s: %s" % (field, self.counts))
        self.assertEqual(self._count("invalid_odometry"), 0, self.counts)
        # still alive: a usable scan sets the filter up and the first map comes out
        self._tick()
        self._scan(10.0, [2.0] * 21)
        self.assertTrue(self._drive_clock_until(lambda: bool(self.maps)), "no map after a good scan")
        data = self.maps[-1].data
        self.assertIn(100, data)  # the 21 endpoints 2 m away are walls
        self.assertIn(0, data)    # and the cells before them free
        # later scans that differ from the first in one field each: every one rejected and
        # counted (a broken single check is caught), and a good scan between them is not
        cases = [("beam count", dict(ranges=[2.0] * 22)),
                 ("angle_min", dict(angle_min=-0.9)),
                 ("angle_increment", dict(angle_increment=0.11)),
                 ("range_max", dict(range_max=4.0)),
                 ("NaN angle_min", dict(angle_min=nan)),
                 ("NaN angle_increment", dict(angle_increment=nan))]
        for name, change in cases:
            args = dict(range_max=10.0, ranges=[2.0] * 21)
            args.update(change)
            before = self._count("wrong_beam_geometry")
            self._tick()
            self._scan(**args)
            self.assertTrue(self._drive_clock_until(
                lambda: self._count("wrong_beam_geometry") == before + 1),
                "%s: %s" % (name, self.counts))
            self._tick()
            self._scan(10.0, [2.0] * 21)             # the first scan's geometry: accepted
            time.sleep(0.3)
            self._tick()
        self._drive_clock_until(lambda: False, patience=1.5)   # last counts out
        self.assertEqual(self._count("wrong_beam_geometry"), len(cases), self.counts)
        self.assertEqual(self._count("invalid_odometry"), 0, self.counts)


if __name__ == "__main__":
    rostest.rosrun("active_object_search", "slam_node_first_scan", FirstScanTest, sys.argv)
