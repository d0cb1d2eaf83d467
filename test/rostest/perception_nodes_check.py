#!/usr/bin/env python3
"""rostest: synthetic scans and clouds through scan_filter and scan_costmap."""
import math
import threading
import unittest

import rospy
import rostest
import tf2_ros
from geometry_msgs.msg import TransformStamped
from rosgraph_msgs.msg import Clock
from sensor_msgs import point_cloud2
from sensor_msgs.msg import LaserScan
from std_msgs.msg import Header

INC = math.radians(1.0)
N = 100                       # beams at -50 .. 49 deg


def scan(stamp, ranges):
    msg = LaserScan()
    msg.header.stamp = stamp
    msg.header.frame_id = "laser"
    msg.angle_min = -math.radians(50)
    msg.angle_increment = INC
    msg.angle_max = msg.angle_min + (N - 1) * INC
    msg.range_min = 0.05
    msg.range_max = 4.0
    msg.ranges = ranges
    return msg


def transform(parent, child, x, y, z, stamp):
    t = TransformStamped()
    t.header.stamp = stamp
    t.header.frame_id = parent
    t.child_frame_id = child
    t.transform.translation.x, t.transform.translation.y = x, y
    t.transform.translation.z = z
    t.transform.rotation.w = 1.0
    return t


class PerceptionNodes(unittest.TestCase):
    def setUp(self):
        self.filtered = []
        self.costmap = []
        self.cond = threading.Condition()
        self.clock = rospy.Publisher("/clock", Clock, queue_size=10)
        self.now = rospy.Time(10.0)
        self.tick()
        rospy.Subscriber("/scan_filtered", LaserScan, self.on_filtered)
        rospy.Subscriber("/scan_costmap", LaserScan, self.on_costmap)
        self.pub_scan = rospy.Publisher("/scan", LaserScan, queue_size=20)
        self.pub_cloud = rospy.Publisher("/main_camera/depth_registered/points",
                                         point_cloud2.PointCloud2, queue_size=2)
        self.static = tf2_ros.StaticTransformBroadcaster()
        self.tf = tf2_ros.TransformBroadcaster()
        # laser 0.1 m ahead of and 0.01 m left of base_footprint; the cloud comes in
        # base_footprint
        self.static.sendTransform(transform("base_footprint", "laser", 0.1, 0.01, 0.15,
                                            self.now))

    def tick(self, dt=0.0):
        self.now = self.now + rospy.Duration(dt)
        self.clock.publish(Clock(self.now))

    def on_filtered(self, msg):
        with self.cond:
            self.filtered.append(msg)
            self.cond.notify_all()

    def on_costmap(self, msg):
        with self.cond:
            self.costmap.append(msg)
            self.cond.notify_all()

    def wait_for(self, seq, count, what):
        with self.cond:
            for _ in range(200):                 # up to 20 s of wall time
                if len(seq) >= count or rospy.is_shutdown():
                    break
                self.tick()
                self.cond.wait(0.1)
        self.assertGreaterEqual(len(seq), count, what)

    def wait_connections(self, pub, n):
        for _ in range(600):
            if pub.get_num_connections() >= n:
                return
            self.tick()
            rospy.rostime.wallsleep(0.05)
        self.fail("no subscriber on %s" % pub.name)

    def test_filter_and_costmap(self):
        self.wait_connections(self.pub_scan, 2)   # scan_filter, scan_costmap
        self.wait_connections(self.pub_cloud, 1)
        # a cloud in base_footprint: one obstacle point at (1.11, 0.01, 0.5) -> grid
        # cell centre (1.125, 0.025) -> (1.025, 0.015) in the laser frame: a 2.5 cm disc
        # at bearing atan(0.015 / 1.025) = 0.84 deg, half width asin(0.025 / 1.025) =
        # 1.40 deg, covers the beams at 0, 1 and 2 deg
        odom = transform("odom", "base_footprint", 0.0, 0.0, 0.0, self.now)
        self.tf.sendTransform(odom)
        header = Header(stamp=self.now, frame_id="base_footprint")
        cloud = point_cloud2.create_cloud_xyz32(header, [(1.11, 0.01, 0.5),
                                                          (2.0, 0.0, 0.02)])   # floor
        self.pub_cloud.publish(cloud)
        rospy.rostime.wallsleep(0.5)
        ranges = [3.0] * N
        ranges[0] = float("nan")        # trimmed anyway
        ranges[20] = float("nan")       # invalid: NaN
        ranges[30] = 0.0                # invalid: below range_min (Hokuyo "no return")
        ranges[40] = float("inf")       # invalid
        for i in range(6):
            self.tick(0.1)
            self.tf.sendTransform(transform("odom", "base_footprint", 0, 0, 0, self.now))
            self.pub_scan.publish(scan(self.now, ranges))
            self.wait_for(self.filtered, i + 1, "scan_filter output %d" % i)
        self.wait_for(self.costmap, 6, "scan_costmap output")

        for i, msg in enumerate(self.filtered[:6]):
            self.assertEqual(len(msg.ranges), N - 20)              # 10 beams each side
            self.assertAlmostEqual(msg.angle_min, -math.radians(40), places=6)
            r = msg.ranges
            # input beams 20, 30, 40 -> output 10, 20, 30
            for j in (10, 20, 30):
                if i % 5 == 0:
                    self.assertEqual(r[j], 4.0, "scan %d beam %d" % (i, j))
                else:
                    self.assertTrue(math.isnan(r[j]), "scan %d beam %d" % (i, j))
            self.assertAlmostEqual(r[0], 3.0, places=5)

        last = self.costmap[-1]
        self.assertEqual(len(last.ranges), N)
        zero = 50                                               # the beam at 0 deg
        for k in (0, 1, 2):
            a = math.radians(k)
            rho, phi = math.hypot(1.025, 0.015), math.atan2(0.015, 1.025)
            lateral = rho * math.sin(phi - a)
            expect = rho * math.cos(phi - a) - math.sqrt(0.025 ** 2 - lateral ** 2)
            self.assertAlmostEqual(last.ranges[zero + k], expect, places=3)
        self.assertAlmostEqual(last.ranges[zero - 1], 3.0, places=5)
        self.assertAlmostEqual(last.ranges[zero + 3], 3.0, places=5)
        # the invalid beam at -10 deg (index 40) stays invalid: no camera point there
        self.assertTrue(math.isinf(last.ranges[40]))


if __name__ == "__main__":
    rospy.init_node("perception_nodes_check")
    rostest.rosrun("active_object_search", "perception_nodes_check", PerceptionNodes)
