#!/usr/bin/env python3
"""rostest (nav_lab.test): a goal between the desks of lab1 reached without a collision."""
import math
import time
import unittest

import actionlib
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import PoseStamped, Quaternion
from move_base_msgs.msg import MoveBaseAction, MoveBaseGoal
from sensor_msgs.msg import LaserScan
from std_msgs.msg import UInt32
import tf2_ros

# lab.yaml: desks b1..b3 span y 3.9..4.7 (x 0.2..5.3), chairs a1..a3 y 5.5..6.0; the
# aisle between them is 0.8 m wide around y = 5.1. desk_b3 ends at x = 5.3, the robot
# bench (top 0.86..0.90 m on four legs) spans x 6.0..7.8, y 4.75..5.65.
GOAL = (2.0, 5.1, math.pi)


class NavLab(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("nav_lab_check")
        cls.truth = None
        cls.collisions = None
        cls.track = []
        rospy.Subscriber("/sim/robot_pose", PoseStamped, cls.on_pose, queue_size=20)
        rospy.Subscriber("/sim/collisions", UInt32,
                         lambda m: setattr(cls, "collisions", m.data), queue_size=10)
        cls.client = actionlib.SimpleActionClient("move_base", MoveBaseAction)
        assert cls.client.wait_for_server(rospy.Duration(60.0)), "no move_base server"
        # the camera costmap must be running, or the server falls back to /scan
        rospy.wait_for_message("/scan_costmap", LaserScan, timeout=60.0)
        tf_buffer = tf2_ros.Buffer()
        tf2_ros.TransformListener(tf_buffer)
        deadline = time.monotonic() + 60.0
        while ((cls.truth is None or cls.collisions is None or
                not tf_buffer.can_transform("map", "base_footprint", rospy.Time(0)))
               and time.monotonic() < deadline):
            time.sleep(0.1)
        time.sleep(1.0)   # the server's own tf listener

    @classmethod
    def on_pose(cls, msg):
        cls.truth = msg
        cls.track.append((msg.pose.position.x, msg.pose.position.y))

    def test_turn_between_desks_without_collision(self):
        self.assertIsNotNone(self.truth, "no /sim/robot_pose")
        self.assertEqual(self.collisions, 0)
        x0, y0 = self.truth.pose.position.x, self.truth.pose.position.y
        self.assertLess(math.hypot(x0 - 2.5, y0 - 1.8), 0.05, "not at start 1")
        goal = MoveBaseGoal()
        goal.target_pose.header.frame_id = "map"
        goal.target_pose.header.stamp = rospy.Time.now()
        goal.target_pose.pose.position.x, goal.target_pose.pose.position.y = GOAL[:2]
        goal.target_pose.pose.orientation = Quaternion(0.0, 0.0, math.sin(GOAL[2] / 2.0),
                                                       math.cos(GOAL[2] / 2.0))
        self.track[:] = []
        self.client.send_goal(goal)
        # about 9 m at <= 0.4 m/s plus the turns: 40-50 sim s; 120 sim s (60 s wall)
        self.assertTrue(self.client.wait_for_result(rospy.Duration(120.0)),
                        "no result within 120 sim s; robot at (%.2f, %.2f)"
                        % (self.truth.pose.position.x, self.truth.pose.position.y))
        end = self.truth.pose.position
        self.assertEqual(self.client.get_state(), GoalStatus.SUCCEEDED,
                         "%s; robot at (%.2f, %.2f)" % (self.client.get_goal_status_text(),
                                                        end.x, end.y))
        self.assertLess(math.hypot(end.x - GOAL[0], end.y - GOAL[1]), 0.15)
        self.assertEqual(self.collisions, 0, "collided on the way")
        # it came through the gap east of desk_b3: x in 5.3..6.0 while y in 4.0..4.9,
        # then along the aisle (y 4.9..5.3 at x < 4.5)
        track = list(self.track)
        self.assertTrue(any(5.3 < x < 6.0 and 4.0 < y < 4.9 for x, y in track),
                        "did not pass between desk_b3 and the robot bench")
        self.assertTrue(any(x < 4.5 and 4.9 < y < 5.3 for x, y in track),
                        "did not drive along the aisle")


if __name__ == "__main__":
    rostest.rosrun("active_object_search", "nav_lab", NavLab)
