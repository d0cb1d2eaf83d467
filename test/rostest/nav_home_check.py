#!/usr/bin/env python3
"""rostest: move_base action, abort, preemption, make_plan, move_base_simple/goal."""
import math
import time
import unittest

import actionlib
import numpy as np
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseStamped, Quaternion
from move_base_msgs.msg import MoveBaseAction, MoveBaseActionResult, MoveBaseGoal
from nav_msgs.msg import OccupancyGrid, Odometry, Path
from nav_msgs.srv import GetPlan
from sensor_msgs.msg import LaserScan
from std_msgs.msg import UInt32
import tf2_ros


def quat(yaw):
    return Quaternion(0.0, 0.0, math.sin(yaw / 2.0), math.cos(yaw / 2.0))


def yaw_of(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def goal_msg(x, y, yaw=0.0):
    g = MoveBaseGoal()
    g.target_pose.header.frame_id = "map"
    g.target_pose.header.stamp = rospy.Time.now()
    g.target_pose.pose.position.x, g.target_pose.pose.position.y = x, y
    g.target_pose.pose.orientation = quat(yaw)
    return g


class NavHome(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("nav_home_check")
        cls.truth = None
        cls.odom = None
        cls.collisions = None
        cls.feedback = []
        cls.results = []
        rospy.Subscriber("/sim/robot_pose", PoseStamped,
                         lambda m: setattr(cls, "truth", m), queue_size=10)
        rospy.Subscriber("/odom", Odometry, lambda m: setattr(cls, "odom", m), queue_size=10)
        rospy.Subscriber("/sim/collisions", UInt32,
                         lambda m: setattr(cls, "collisions", m.data), queue_size=10)
        rospy.Subscriber("/move_base/result", MoveBaseActionResult,
                         lambda m: cls.results.append(m), queue_size=10)
        cls.map = rospy.wait_for_message("/map", OccupancyGrid, timeout=60.0)
        cls.client = actionlib.SimpleActionClient("move_base", MoveBaseAction)
        assert cls.client.wait_for_server(rospy.Duration(60.0)), "no move_base server"
        deadline = time.monotonic() + 30.0
        while (cls.truth is None or cls.collisions is None) and time.monotonic() < deadline:
            time.sleep(0.05)
        # The server rejects goals while it has no robot pose; on a loaded machine the
        # latched map -> odom can reach it after the action server is up, so wait for the
        # whole chain as a move_base client on a robot waits for localisation.
        cls.tf_buffer = tf2_ros.Buffer()
        cls.tf_listener = tf2_ros.TransformListener(cls.tf_buffer)
        deadline = time.monotonic() + 60.0
        while (not cls.tf_buffer.can_transform("map", "base_footprint", rospy.Time(0))
               and time.monotonic() < deadline):
            time.sleep(0.1)
        time.sleep(1.0)  # and give the server's own listener the same chance

    def drive(self, x, y, yaw, timeout=90.0):
        self.feedback = []
        self.client.send_goal(goal_msg(x, y, yaw), feedback_cb=self.feedback.append)
        self.assertTrue(self.client.wait_for_result(rospy.Duration(timeout)),
                        "no result for goal (%.2f, %.2f)" % (x, y))
        return self.client.get_state(), self.client.get_goal_status_text()

    def map_value(self, x, y):
        info = self.map.info
        c = int((x - info.origin.position.x) / info.resolution)
        r = int((y - info.origin.position.y) / info.resolution)
        return self.map.data[r * info.width + c]

    def test_1_goals_reached_in_three_rooms(self):
        c0 = self.collisions
        # living area, bedroom (through the home1-home2 doorway), anteroom (two doorways)
        for x, y, yaw in [(6.0, 3.5, 0.0), (5.0, 6.5, math.pi / 2),
                          (1.35, 6.5, -math.pi / 2)]:
            state, text = self.drive(x, y, yaw)
            self.assertEqual(state, GoalStatus.SUCCEEDED, text)
            self.assertEqual(text, "Goal reached.")
            p = self.truth.pose
            # xy_goal_tolerance 0.1, yaw_goal_tolerance 0.1 (noise off: the static
            # map -> odom (the start pose) * /odom is the truth)
            self.assertLess(math.hypot(p.position.x - x, p.position.y - y), 0.12)
            self.assertLess(abs(math.remainder(yaw_of(p.orientation) - yaw, 2 * math.pi)),
                            0.12)
            self.assertTrue(self.feedback, "no feedback")
            fb = self.feedback[-1].base_position
            self.assertEqual(fb.header.frame_id, "map")
            self.assertLess(math.hypot(fb.pose.position.x - x, fb.pose.position.y - y), 0.3)
            # the latched global plan is emptied when the goal ends
            plan = rospy.wait_for_message("/move_base/plan", Path, timeout=5.0)
            self.assertEqual(len(plan.poses), 0)
        self.assertEqual(self.collisions, c0)

    def test_2_goal_in_wall_aborted_within_seconds(self):
        # the wall between home1 and home2 runs along y = 5; x = 5.0 is no doorway
        self.assertEqual(self.map_value(5.0, 5.0), 100)
        t0 = rospy.Time.now()
        state, text = self.drive(5.0, 5.0, 0.0, timeout=10.0)
        elapsed = (rospy.Time.now() - t0).to_sec()
        self.assertEqual(state, GoalStatus.ABORTED)
        self.assertIn("obstacle", text)
        self.assertLess(elapsed, 3.0)
        state, text = self.drive(40.0, 40.0, 0.0, timeout=10.0)
        self.assertEqual(state, GoalStatus.ABORTED)
        self.assertIn("outside the map", text)

    def test_3_cancel_stops_robot_and_next_goal_works(self):
        self.client.send_goal(goal_msg(6.0, 1.2, 0.0))
        deadline = rospy.Time.now() + rospy.Duration(30.0)
        while rospy.Time.now() < deadline and abs(self.odom.twist.twist.linear.x) < 0.2:
            rospy.sleep(0.1)
        self.assertGreater(abs(self.odom.twist.twist.linear.x), 0.2, "robot never drove")
        rospy.sleep(1.0)
        self.client.cancel_goal()
        self.assertTrue(self.client.wait_for_result(rospy.Duration(2.0)))
        self.assertEqual(self.client.get_state(), GoalStatus.PREEMPTED)
        rospy.sleep(1.0)      # the base brakes within its acceleration limit
        p0 = self.truth.pose.position
        rospy.sleep(2.0)
        p1 = self.truth.pose.position
        self.assertLess(math.hypot(p1.x - p0.x, p1.y - p0.y), 0.01)
        self.assertLess(abs(self.odom.twist.twist.linear.x), 0.01)
        self.assertLess(abs(self.odom.twist.twist.angular.z), 0.01)
        state, text = self.drive(3.6, 3.05, 0.0)
        self.assertEqual(state, GoalStatus.SUCCEEDED, text)

    def test_4_make_plan(self):
        rospy.wait_for_service("/move_base/make_plan", timeout=10.0)
        make_plan = rospy.ServiceProxy("/move_base/make_plan", GetPlan)
        start, goal = PoseStamped(), PoseStamped()   # empty start frame: the robot pose
        goal.header.frame_id = "map"
        goal.pose.position.x, goal.pose.position.y = 5.0, 6.5
        goal.pose.orientation = quat(1.0)
        plan = make_plan(start, goal, 0.0).plan
        self.assertGreater(len(plan.poses), 10)
        first, last = plan.poses[0].pose, plan.poses[-1].pose
        p = self.truth.pose.position
        self.assertLess(math.hypot(first.position.x - p.x, first.position.y - p.y), 0.05)
        self.assertAlmostEqual(last.position.x, 5.0, places=6)
        self.assertAlmostEqual(last.position.y, 6.5, places=6)
        self.assertAlmostEqual(yaw_of(last.orientation), 1.0, places=6)
        xy = np.array([[q.pose.position.x, q.pose.position.y] for q in plan.poses])
        self.assertLessEqual(np.hypot(*np.diff(xy, axis=0).T).max(), 0.05 + 1e-6)
        self.assertTrue(all(self.map_value(x, y) == 0 for x, y in xy))
        # length of a path from (3.6, 3.05) through the doorway at (3.4, 5) to (5, 6.5)
        # is at least the two straight legs' sum
        self.assertGreater(np.hypot(*np.diff(xy, axis=0).T).sum(),
                           math.hypot(3.4 - p.x, 5.0 - p.y) + math.hypot(1.6, 1.5) - 0.05)
        goal.pose.position.x, goal.pose.position.y = 5.0, 5.0     # in the wall
        self.assertEqual(len(make_plan(start, goal, 0.0).plan.poses), 0)

    def test_5_simple_goal_topic(self):
        pub = rospy.Publisher("/move_base_simple/goal", PoseStamped, queue_size=1, latch=True)
        n0 = len(self.results)
        goal = PoseStamped()
        goal.header.frame_id = "map"
        goal.pose.position.x, goal.pose.position.y = 4.6, 3.0
        goal.pose.orientation = quat(0.0)
        pub.publish(goal)
        deadline = rospy.Time.now() + rospy.Duration(60.0)
        while rospy.Time.now() < deadline and len(self.results) == n0:
            rospy.sleep(0.2)
        self.assertGreater(len(self.results), n0, "no result for move_base_simple/goal")
        self.assertEqual(self.results[-1].status.status, GoalStatus.SUCCEEDED)
        p = self.truth.pose.position
        self.assertLess(math.hypot(p.x - 4.6, p.y - 3.0), 0.12)

    def test_6_scan_costmap_obstacle_blocks_then_clears(self):
        """A virtual wall across the home1-home2 doorway, added to the real scan and
        published on /scan_costmap (as the scan_costmap node adds camera obstacles):
        the robot stops short of it, runs its recoveries and ABORTS (home2 has no other
        doorway); once /scan_costmap goes silent the real /scan clears it and the same
        goal succeeds."""
        tf_buffer = tf2_ros.Buffer()
        tf2_ros.TransformListener(tf_buffer)
        a, b = np.array([2.9, 4.75]), np.array([3.9, 4.75])
        pub = rospy.Publisher("/scan_costmap", LaserScan, queue_size=1)
        active = {"on": True, "min_dist": math.inf}

        def on_scan(msg):
            if not active["on"]:
                return
            try:
                tf = tf_buffer.lookup_transform("map", msg.header.frame_id, msg.header.stamp,
                                                rospy.Duration(0.1))
            except tf2_ros.TransformException:
                return
            o = np.array([tf.transform.translation.x, tf.transform.translation.y])
            yaw = yaw_of(tf.transform.rotation)
            ang = yaw + msg.angle_min + msg.angle_increment * np.arange(len(msg.ranges))
            d = np.stack([np.cos(ang), np.sin(ang)], axis=1)
            # ray o + t d against segment a + u (b - a): solve 2x2 per beam
            e = b - a
            den = d[:, 0] * (-e[1]) - d[:, 1] * (-e[0])
            rel = a - o
            with np.errstate(divide="ignore", invalid="ignore"):
                t = (rel[0] * (-e[1]) - rel[1] * (-e[0])) / den
                u = (d[:, 0] * rel[1] - d[:, 1] * rel[0]) / den
            hit = (np.abs(den) > 1e-9) & (t > msg.range_min) & (t < msg.range_max) & \
                (u >= 0) & (u <= 1)
            ranges = np.asarray(msg.ranges, dtype=float)
            real = (ranges >= msg.range_min) & (ranges <= msg.range_max)
            out = np.where(hit & (~real | (t < ranges)), t, ranges)
            msg.ranges = out.tolist()
            pub.publish(msg)

        sub = rospy.Subscriber("/scan", LaserScan, on_scan, queue_size=1)

        def wall_distance():
            p = self.truth.pose.position
            q = np.array([p.x, p.y])
            u = np.clip(np.dot(q - a, b - a) / np.dot(b - a, b - a), 0.0, 1.0)
            return float(np.hypot(*(q - (a + u * (b - a)))))

        c0 = self.collisions
        self.client.send_goal(goal_msg(5.0, 6.5, 0.0))
        deadline = rospy.Time.now() + rospy.Duration(120.0)
        while rospy.Time.now() < deadline and \
                self.client.get_state() in (GoalStatus.PENDING, GoalStatus.ACTIVE):
            active["min_dist"] = min(active["min_dist"], wall_distance())
            rospy.sleep(0.05)
        self.assertEqual(self.client.get_state(), GoalStatus.ABORTED)
        self.assertIn("even after executing recovery behaviors",
                      self.client.get_goal_status_text())
        self.assertGreater(active["min_dist"], 0.18)      # never touched the virtual wall
        self.assertEqual(self.collisions, c0)
        active["on"] = False
        sub.unregister()
        rospy.sleep(1.0)
        state, text = self.drive(5.0, 6.5, 0.0, timeout=120.0)
        self.assertEqual(state, GoalStatus.SUCCEEDED, text)
        self.assertEqual(self.collisions, c0)

    def test_7_bad_goals_rejected_and_the_next_goal_works(self):
        """A goal with NaN, one with an unset (zero) quaternion and one in a frame tf
        does not know are ABORTED at once with "Goal rejected: ..."; the node carries
        on (a short goal afterwards succeeds)."""
        nan_goal = goal_msg(float("nan"), 6.5)
        zero_q = goal_msg(4.5, 6.5)
        zero_q.target_pose.pose.orientation = Quaternion(0.0, 0.0, 0.0, 0.0)
        no_frame = goal_msg(4.5, 6.5)
        no_frame.target_pose.header.frame_id = "no_such_frame"
        for goal, words in ((nan_goal, "NaN"), (zero_q, "unit quaternion"),
                            (no_frame, "no_such_frame")):
            self.client.send_goal(goal)
            self.assertTrue(self.client.wait_for_result(rospy.Duration(5.0)))
            self.assertEqual(self.client.get_state(), GoalStatus.ABORTED)
            text = self.client.get_goal_status_text()
            self.assertTrue(text.startswith("Goal rejected:"), text)
            self.assertIn(words, text)
        # the three rejections are counted on /diagnostics
        seen = {}

        def on_diag(msg):
            for st in msg.status:
                if st.name == "move_base_server":
                    seen.update({kv.key: int(kv.value) for kv in st.values})

        sub = rospy.Subscriber("/diagnostics", DiagnosticArray, on_diag, queue_size=10)
        deadline = rospy.Time.now() + rospy.Duration(5.0)
        while rospy.Time.now() < deadline and seen.get("bad_goal", 0) < 3:
            rospy.sleep(0.1)
        sub.unregister()
        self.assertGreaterEqual(seen.get("bad_goal", 0), 3, seen)
        state, text = self.drive(4.5, 6.5, math.pi)
        self.assertEqual(state, GoalStatus.SUCCEEDED, text)


if __name__ == "__main__":
    rostest.rosrun("active_object_search", "nav_home", NavHome)
