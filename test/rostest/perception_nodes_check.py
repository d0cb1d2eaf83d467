#!/usr/bin/env python3
"""rostest: synthetic scans and clouds through scan_filter and scan_costmap; bad input
counted on /diagnostics."""
import math
import threading
import unittest

import rospy
import rostest
import tf2_ros
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import TransformStamped
from rosgraph_msgs.msg import Clock
from sensor_msgs import point_cloud2
from sensor_msgs.msg import LaserScan, PointField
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
    now = rospy.Time(10.0)          # the simulated clock, kept across the tests

    def setUp(self):
        self.filtered = []
        self.costmap = []
        self.cond = threading.Condition()
        self.clock = rospy.Publisher("/clock", Clock, queue_size=10)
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
        PerceptionNodes.now = self.now + rospy.Duration(dt)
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
                # let sim time creep on: a node whose tf lookup raced ahead of the tf
                # message waits in tf2's sim-time rate loop until the clock moves
                self.tick(0.01)
                self.cond.wait(0.1)
        self.assertGreaterEqual(len(seq), count, what)

    def wait_connections(self, pub, n):
        for _ in range(600):
            if pub.get_num_connections() >= n:
                return
            self.tick()
            rospy.rostime.wallsleep(0.05)
        self.fail("no subscriber on %s" % pub.name)

    def test_1_filter_and_costmap(self):
        self.wait_connections(self.pub_scan, 2)   # scan_filter, scan_costmap
        self.wait_connections(self.pub_cloud, 1)
        # a cloud in base_footprint: one obstacle point at (1.11, 0.01, 0.5), kept as the
        # point of its grid cell nearest the robot -> (1.01, 0.0) in the laser frame: a
        # 2.5 cm disc at bearing 0 deg, half width asin(0.025 / 1.01) = 1.42 deg, covers
        # the beams at -1, 0 and 1 deg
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
            # the camera goes on publishing (5 Hz on the robot): one cloud stamped 0.6 s
            # and more of creeping sim time before the last scan was older than
            # max_cloud_age (1 s) when the waits below ran long on a loaded machine
            if i > 0:
                header = Header(stamp=self.now, frame_id="base_footprint")
                self.pub_cloud.publish(point_cloud2.create_cloud_xyz32(
                    header, [(1.11, 0.01, 0.5), (2.0, 0.0, 0.02)]))
                rospy.rostime.wallsleep(0.3)
            self.pub_scan.publish(scan(self.now, ranges))
            # one scan at a time through both nodes: six scans published back to back
            # could overflow a subscriber queue on a slow machine
            self.wait_for(self.filtered, i + 1, "scan_filter output %d" % i)
            self.wait_for(self.costmap, i + 1, "scan_costmap output %d" % i)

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
        for k in (-1, 0, 1):
            a = math.radians(k)
            rho, phi = 1.01, 0.0
            lateral = rho * math.sin(phi - a)
            expect = rho * math.cos(phi - a) - math.sqrt(0.025 ** 2 - lateral ** 2)
            self.assertAlmostEqual(last.ranges[zero + k], expect, places=3)
        self.assertAlmostEqual(last.ranges[zero - 2], 3.0, places=5)
        self.assertAlmostEqual(last.ranges[zero + 2], 3.0, places=5)
        # the invalid beam at -10 deg (index 40) stays invalid: no camera point there
        self.assertTrue(math.isinf(last.ranges[40]))

    def test_2_bad_input_counted_on_diagnostics(self):
        # runs after test_1 (scan_filter's every-5th-scan index counts this scan too)
        reports = {}                            # node name -> list of DiagnosticStatus
        stamps = {}                             # node name -> list of report stamps

        def on_diag(msg):
            with self.cond:
                for st in msg.status:
                    reports.setdefault(st.name, []).append(st)
                    stamps.setdefault(st.name, []).append(msg.header.stamp)
                self.cond.notify_all()

        sub = rospy.Subscriber("/diagnostics", DiagnosticArray, on_diag, queue_size=20)
        self.wait_connections(self.pub_scan, 2)
        self.wait_connections(self.pub_cloud, 1)
        # 15 beams of 1 deg: scan_filter trims 10 deg = 10 beams at each end, 20 > 15,
        # so the scan is dropped (scan_costmap trims nothing and takes it)
        short = scan(self.now, [3.0] * 15)
        short.angle_max = short.angle_min + 14 * INC
        self.pub_scan.publish(short)
        # a cloud with x and y but no z field: scan_costmap cannot read it
        header = Header(stamp=self.now, frame_id="base_footprint")
        fields = [PointField("x", 0, PointField.FLOAT32, 1),
                  PointField("y", 4, PointField.FLOAT32, 1)]
        self.pub_cloud.publish(point_cloud2.create_cloud(header, fields,
                                                         [(1.0, 0.0), (2.0, 0.5)]))

        def counts(name):
            last = reports.get(name, [None])[-1]
            return {kv.key: int(kv.value) for kv in last.values} if last else {}

        def wait_counts(bad_scans, bad_clouds):
            with self.cond:
                for _ in range(200):            # up to 20 s of wall time, 20 s sim
                    if (counts("scan_filter").get("bad_scan", 0) >= bad_scans
                            and counts("scan_costmap").get("cloud_malformed", 0)
                            >= bad_clouds) or rospy.is_shutdown():
                        break
                    self.tick(0.1)
                    self.cond.wait(0.1)

        wait_counts(1, 1)
        # exactly the one bad scan and the one bad cloud, every reason reported
        self.assertEqual(counts("scan_filter"), {"bad_scan": 1})
        self.assertEqual(counts("scan_costmap")["cloud_malformed"], 1)
        self.assertEqual(counts("scan_costmap")["cloud_tf"], 0)
        self.assertEqual(counts("scan_costmap")["bad_scan"], 0)
        self.assertEqual(set(counts("scan_costmap")),
                         {"cloud_malformed", "cloud_tf", "scan_without_camera", "bad_scan"})
        # the report that first showed the drop is a WARN naming it
        warn = [st for st in reports["scan_filter"] if st.level == DiagnosticStatus.WARN]
        self.assertTrue(warn, "no WARN status from scan_filter")
        self.assertEqual(warn[0].message, "dropping input: bad_scan (+1)")
        warn = [st for st in reports["scan_costmap"]
                if st.level == DiagnosticStatus.WARN and "cloud_malformed" in st.message]
        self.assertTrue(warn, "no WARN status from scan_costmap naming cloud_malformed")
        self.assertIn("cloud_malformed (+1)", warn[0].message)

        # sim time jumps back (a restarted simulator, a looped bag): the reports go on
        jumped_from = self.now
        names = ("scan_filter", "scan_costmap")
        with self.cond:
            before = {name: len(stamps[name]) for name in names}
        PerceptionNodes.now = self.now - rospy.Duration(5.0)
        self.tick()
        rospy.rostime.wallsleep(0.3)
        self.pub_scan.publish(scan(self.now, [3.0] * 15))
        wait_counts(2, 1)
        self.assertEqual(counts("scan_filter"), {"bad_scan": 2})
        def reported_after_jump(name):
            # stamped on the clock put back by 5 s, so well before jumped_from (a report
            # already on its way at the jump is stamped within 1 s before it)
            return any(t < jumped_from - rospy.Duration(1.5)
                       for t in stamps[name][before[name]:])

        with self.cond:                         # a report from each node after the jump
            for _ in range(40):
                if all(reported_after_jump(name) for name in names):
                    break
                self.tick(0.1)
                self.cond.wait(0.1)
        sub.unregister()
        for name in names:
            self.assertTrue(reported_after_jump(name), "%s stopped reporting" % name)


if __name__ == "__main__":
    rospy.init_node("perception_nodes_check")
    rostest.rosrun("active_object_search", "perception_nodes_check", PerceptionNodes)
