#!/usr/bin/env python3
"""rostest: drive the simulated robot through a doorway of `home` and check the
perception nodes' outputs (see perception_sim.test)."""
import math
import threading
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseArray, PoseStamped, Twist
from sensor_msgs.msg import LaserScan

from active_object_search.msg import HighConfidenceObjects, VisionResult

DOOR = (3.4, 5.0)          # door_home1_home2 in data/worlds/home.yaml
ROUTE = [(3.4, 4.1), (3.4, 5.7)]


def yaw_of(q):
    return math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))


class PerceptionSimDrive(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.truth = []                  # (t, x, y, yaw)
        self.doorways = []               # (t, [(x, y, yaw) in the robot frame])
        self.results = []
        self.objects = []
        self.filtered = []
        self.costmap = []
        self.diagnostics = {}            # status name -> last {reason: count}
        rospy.Subscriber("/sim/robot_pose", PoseStamped, self.on_truth)
        rospy.Subscriber("/diagnostics", DiagnosticArray, self.on_diagnostics)
        rospy.Subscriber("/door_detection/doorways", PoseArray, self.on_doors)
        rospy.Subscriber("/vision/result", VisionResult, self.results.append)
        rospy.Subscriber("/vision/high_confidence_objects", HighConfidenceObjects,
                         self.objects.append)
        rospy.Subscriber("/scan_filtered", LaserScan, self.filtered.append)
        rospy.Subscriber("/scan_costmap", LaserScan, self.costmap.append)
        self.cmd = rospy.Publisher("/cmd_vel", Twist, queue_size=1)

    def on_truth(self, msg):
        with self.lock:
            self.truth.append((msg.header.stamp.to_sec(), msg.pose.position.x,
                               msg.pose.position.y, yaw_of(msg.pose.orientation)))

    def on_diagnostics(self, msg):
        with self.lock:
            for st in msg.status:
                self.diagnostics[st.name] = {kv.key: int(kv.value) for kv in st.values}

    def on_doors(self, msg):
        poses = [(p.position.x, p.position.y, yaw_of(p.orientation)) for p in msg.poses]
        with self.lock:
            self.doorways.append((msg.header.stamp.to_sec(), msg.header.frame_id, poses))

    def pose_at(self, t):
        with self.lock:
            return min(self.truth, key=lambda p: abs(p[0] - t))

    def drive(self):
        rate = rospy.Rate(20)           # sim time
        deadline = rospy.Time.now() + rospy.Duration(90.0)
        for gx, gy in ROUTE:
            while not rospy.is_shutdown() and rospy.Time.now() < deadline:
                with self.lock:
                    if not self.truth:
                        rate.sleep()
                        continue
                    _, x, y, yaw = self.truth[-1]
                dist = math.hypot(gx - x, gy - y)
                if dist < 0.05:
                    break
                err = math.atan2(gy - y, gx - x) - yaw
                err = math.atan2(math.sin(err), math.cos(err))
                cmd = Twist()
                cmd.angular.z = max(-0.4, min(0.4, 1.5 * err))   # below the 0.5 rad/s gate
                cmd.linear.x = 0.0 if abs(err) > 0.3 else min(0.3, dist)
                self.cmd.publish(cmd)
                rate.sleep()
        self.cmd.publish(Twist())

    def test_drive_through_doorway(self):
        deadline = rospy.Time.now() + rospy.Duration(30.0)
        while not self.truth and rospy.Time.now() < deadline and not rospy.is_shutdown():
            rospy.sleep(0.1)
        self.assertTrue(self.truth, "no ground truth from the simulator")
        self.drive()
        rospy.sleep(1.0)
        x, y = self.truth[-1][1:3]
        self.assertLess(math.hypot(x - ROUTE[-1][0], y - ROUTE[-1][1]), 0.2,
                        "the robot did not reach the end of the route")

        # doorways: transform each detection into the world with the true pose
        found = []
        for t, frame, poses in self.doorways:
            self.assertEqual(frame, "base_footprint")
            _, rx, ry, ryaw = self.pose_at(t)
            for px, py, pyaw in poses:
                wx = rx + math.cos(ryaw) * px - math.sin(ryaw) * py
                wy = ry + math.sin(ryaw) * px + math.cos(ryaw) * py
                found.append((wx, wy, ryaw + pyaw))
        self.assertTrue(self.doorways, "door_detection published nothing")
        self.assertTrue(found, "the doorway was never detected")
        for wx, wy, wyaw in found:
            self.assertLess(math.hypot(wx - DOOR[0], wy - DOOR[1]), 0.10,
                            "doorway at (%.2f, %.2f), true (3.4, 5.0)" % (wx, wy))
            # facing out of home1: +y (90 deg)
            d = math.atan2(math.sin(wyaw - math.pi / 2), math.cos(wyaw - math.pi / 2))
            self.assertLess(abs(d), math.radians(10))

        # vision results under sim time
        self.assertGreater(len(self.results), 3)
        stamps = [r.header.stamp.to_sec() for r in self.results]
        self.assertEqual(stamps, sorted(stamps))
        self.assertLess(stamps[-1], 1e6, "stamps must be sim time")
        for r in self.results:
            self.assertEqual(r.header.frame_id, "main_camera_optical_frame")
            self.assertEqual(len(r.room_type_probabilities), 60)
            self.assertAlmostEqual(sum(r.room_type_probabilities), 1.0, places=3)
            self.assertEqual(r.camera_pose_stamp, r.header.stamp)
            for s in r.samples[:20]:
                self.assertEqual(len(s.probabilities), 61)
                self.assertGreater(s.position.z, 0.5)      # in front of the camera
        self.assertTrue(any(max(s.probabilities) > 0 for r in self.results
                            for s in r.samples), "no detection in any image")
        self.assertEqual(len(self.objects), len(self.results))
        # gating: consecutive processed images at least 0.3 m or 0.1 rad apart
        poses = [self.pose_at(t) for t in stamps]
        for a, b in zip(poses, poses[1:]):
            moved = math.hypot(b[1] - a[1], b[2] - a[2])
            turned = abs(math.atan2(math.sin(b[3] - a[3]), math.cos(b[3] - a[3])))
            self.assertTrue(moved > 0.25 or turned > 0.08, (a, b))

        # scans: 667 beams, 27 cut at each end (10 deg / 0.36 deg)
        self.assertTrue(self.filtered and self.costmap)
        self.assertEqual(len(self.filtered[-1].ranges), 667 - 2 * 27)
        self.assertEqual(len(self.costmap[-1].ranges), 667 - 2 * 27)

        # every perception node reports its drop counts on /diagnostics; the simulator's
        # well-formed input gives none of the malformed-message kinds
        with self.lock:
            diag = dict(self.diagnostics)
        for name in ("scan_filter", "scan_costmap", "door_detection", "vision"):
            self.assertIn(name, diag, "no /diagnostics status from %s" % name)
        self.assertEqual(diag["scan_filter"], {"bad_scan": 0})
        self.assertEqual(diag["scan_costmap"]["cloud_malformed"], 0)
        self.assertEqual(diag["door_detection"]["malformed_cloud"], 0)
        self.assertEqual(diag["vision"]["malformed_message"], 0)
        self.assertEqual(diag["vision"]["processing_error"], 0)


if __name__ == "__main__":
    rospy.init_node("perception_sim_drive")
    rostest.rosrun("active_object_search", "perception_sim_drive", PerceptionSimDrive)
