#!/usr/bin/env python3
"""rostest of the low-level planner in the simulated home (SLAM map with unknown space,
move_base server, perception): bad tasks are ABORTED at once with a reason, a missing
service is waited for and then ABORTED, a preempted peek stops the robot, a peek turns
-90 / +90 / back, and an EXPLORE ends with no frontier left and exploration_finished
published. Without the mapping node there is no doorway blocking (one room: the whole
flat is explored) and no /mapping/doorway_found (NEW_DOORWAY_FOUND is not exercised)."""
import math
import time
import unittest

import actionlib
import numpy as np
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import PoseArray, PoseStamped
from nav_msgs.msg import OccupancyGrid, Odometry
from std_msgs.msg import Int16

import tf2_ros

from active_object_search.core.geometry import Pose2D, quaternion_from_yaw
from active_object_search.msg import HighLevelTaskAction, HighLevelTaskGoal, HighLevelTaskResult
from active_object_search.perception.msg_conversion import apply, transform_to_matrix
from active_object_search.planning.low_level.benchmark import matched
from active_object_search.sim.world import load_world

R = HighLevelTaskResult
G = HighLevelTaskGoal


def yaw_of(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


class LowLevelPlannerHome(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("low_level_planner_check")
        cls.odom = []
        cls.explored = []
        cls.map = None
        cls.truth = None
        cls.doors_seen = []
        cls.world = load_world("home")
        sp = cls.world.start("1")
        cls.start = Pose2D(sp.x, sp.y, sp.yaw)       # world = start * map (SLAM frame)
        cls.tf_buffer = tf2_ros.Buffer(cache_time=rospy.Duration(60.0))
        cls.tf_listener = tf2_ros.TransformListener(cls.tf_buffer)
        rospy.Subscriber("/door_detection/doorways", PoseArray, cls.on_doors, queue_size=20)
        rospy.Subscriber("/sim/robot_pose", PoseStamped,
                         lambda m: setattr(cls, "truth", m), queue_size=5)
        rospy.Subscriber("/odom", Odometry, cls.odom.append, queue_size=100)
        rospy.Subscriber("/exploration_finished", Int16, cls.explored.append, queue_size=5)
        rospy.Subscriber("/map", OccupancyGrid, lambda m: setattr(cls, "map", m),
                         queue_size=1)
        cls.client = actionlib.SimpleActionClient("high_level_task", HighLevelTaskAction)
        assert cls.client.wait_for_server(rospy.Duration(120.0)), "no high_level_task server"
        deadline = time.monotonic() + 120.0
        while cls.map is None and time.monotonic() < deadline:
            time.sleep(0.2)
        assert cls.map is not None, "no /map"

    @classmethod
    def on_doors(cls, msg):
        try:
            tf = cls.tf_buffer.lookup_transform("map", msg.header.frame_id, msg.header.stamp,
                                                rospy.Duration(0.2))
        except (tf2_ros.LookupException, tf2_ros.ConnectivityException,
                tf2_ros.ExtrapolationException):
            return
        m = transform_to_matrix(tf)
        for p in msg.poses:
            xy = apply(m, np.array([[p.position.x, p.position.y, 0.0]]))[0, :2]
            cls.doors_seen.append(tuple(cls.start.transform_points(xy.reshape(1, 2))[0]))

    def run_task(self, goal, timeout):
        self.client.send_goal(goal)
        self.assertTrue(self.client.wait_for_result(rospy.Duration(timeout)),
                        "no result within %g s" % timeout)
        return self.client.get_state(), self.client.get_result(), \
            self.client.get_goal_status_text()

    def test_1_bad_tasks_are_aborted_with_a_reason(self):
        state, res, text = self.run_task(G(type=7, target_room=0), 20.0)
        self.assertEqual((state, res.result_number), (GoalStatus.SUCCEEDED, R.ABORTED))
        self.assertIn("unknown task type 7", text)
        state, res, text = self.run_task(G(type=G.PEEK, target_room=-3), 20.0)
        self.assertEqual(res.result_number, R.ABORTED)
        self.assertIn("unknown room", text)
        state, res, text = self.run_task(G(type=G.SEARCH, target_room=0, target_obj=99),
                                         20.0)
        self.assertEqual(res.result_number, R.ABORTED)
        self.assertIn("unknown object id 99", text)
        g = G(type=G.MOVE_THROUGH_DOORWAY, target_room=1)
        g.pose.position.x = float("nan")
        g.pose.orientation.w = 1.0
        state, res, text = self.run_task(g, 20.0)
        self.assertEqual(res.result_number, R.ABORTED)
        self.assertIn("NaN", text)

    def test_1b_move_base_abort_is_retried_then_aborted_with_its_reason(self):
        # a "doorway" in unknown space of the map, more than 1 m from any known cell:
        # both goals (the preferred and one shifted retry) are refused by move_base
        # ("unknown space"), the task ends ABORTED with move_base's text
        from scipy import ndimage
        info = self.map.info
        data = np.asarray(self.map.data).reshape(info.height, info.width)
        far = ndimage.distance_transform_edt(data < 0) * info.resolution
        m = int(1.0 / info.resolution)            # keep the goals 1 m inside the map
        far[:m, :] = far[-m:, :] = far[:, :m] = far[:, -m:] = 0.0
        r, c = np.unravel_index(int(np.argmax(far)), far.shape)
        self.assertGreater(far[r, c], 1.0)
        g = G(type=G.MOVE_THROUGH_DOORWAY, target_room=1)
        g.pose.position.x = info.origin.position.x + (c + 0.5) * info.resolution
        g.pose.position.y = info.origin.position.y + (r + 0.5) * info.resolution
        g.pose.orientation.w = 1.0
        state, res, text = self.run_task(g, 60.0)
        self.assertEqual(res.result_number, R.ABORTED)
        self.assertIn("move_base aborted the STARTED goal", text)
        self.assertIn("unknown space", text)

    def test_2_missing_service_is_waited_for_then_aborted(self):
        t0 = rospy.Time.now()
        state, res, text = self.run_task(G(type=G.SEARCH, target_room=0, target_obj=25),
                                         120.0)
        waited = (rospy.Time.now() - t0).to_sec()
        self.assertEqual(res.result_number, R.ABORTED)
        self.assertIn("object_probability_map", text)
        self.assertGreaterEqual(waited, 9.5)        # wait_timeout 10 s of sim time

    def yaw_track(self, since):
        msgs = [m for m in list(self.odom) if m.header.stamp >= since]
        yaws = np.unwrap([yaw_of(m.pose.pose.orientation) for m in msgs])
        return yaws - yaws[0] if len(yaws) else yaws, msgs

    def test_3_preempted_peek_stops_the_robot(self):
        self.client.send_goal(G(type=G.PEEK, target_room=0, target_obj=25))
        t0 = rospy.Time.now()
        while (rospy.Time.now() - t0).to_sec() < 2.0:
            time.sleep(0.05)
        self.client.cancel_goal()
        self.assertTrue(self.client.wait_for_result(rospy.Duration(20.0)))
        self.assertEqual(self.client.get_state(), GoalStatus.PREEMPTED)
        t1 = rospy.Time.now()
        while (rospy.Time.now() - t1).to_sec() < 2.0:
            time.sleep(0.05)
        last = self.odom[-1]
        self.assertLess(abs(last.twist.twist.angular.z), 0.02)

    def test_4_peek_turns_left_and_right(self):
        since = rospy.Time.now()
        state, res, text = self.run_task(G(type=G.PEEK, target_room=0, target_obj=0), 120.0)
        self.assertEqual(res.result_number, R.SUCCEEDED, text)
        yaws, _ = self.yaw_track(since)
        self.assertAlmostEqual(math.degrees(yaws.min()), -90.0, delta=8.0)
        self.assertAlmostEqual(math.degrees(yaws.max()), 90.0, delta=8.0)
        self.assertAlmostEqual(math.degrees(yaws[-1]), 0.0, delta=8.0)

    def test_5_explore_ends_without_frontiers(self):
        # object 0 (person): none in the home, so only the frontiers can end it
        state, res, text = self.run_task(G(type=G.EXPLORE, target_room=0, target_obj=0),
                                         900.0)
        self.assertEqual(res.result_number, R.SUCCEEDED, text)
        self.assertIn("no frontier left", text)
        deadline = time.monotonic() + 10.0
        while not self.explored and time.monotonic() < deadline:
            time.sleep(0.1)
        self.assertEqual([m.data for m in self.explored][-1:], [0])
        # the map now covers the flat: 7 x 9 m less furniture and walls, > 40 m^2 known
        info = self.map.info
        known_free = np.count_nonzero(np.asarray(self.map.data) == 0)
        self.assertGreater(known_free * info.resolution ** 2, 40.0)
        # both doorways of home1 were seen on the way (in the world, within 0.5 m)
        doors = [tuple(d.center) for d in self.world.doorways if "home1" in d.rooms]
        self.assertEqual(matched(self.doors_seen, doors, 0.5), 2)

    def test_6_move_through_doorway_into_home2(self):
        # the doorway home1 -> home2 at (3.4, 5.0) facing +y (out of home1), given in the
        # SLAM map frame; no mapping node: no room switch, the task ends behind it. The
        # world -> map transform is measured now (true pose and map -> base_footprint of
        # the standing robot), not assumed to be the start pose: after the EXPLORE the
        # SLAM map may have drifted from the world by tenths of a metre.
        door = self.world_to_map() * Pose2D(3.4, 5.0, math.pi / 2)
        g = G(type=G.MOVE_THROUGH_DOORWAY, target_room=1)
        g.pose.position.x, g.pose.position.y = door.x, door.y
        q = quaternion_from_yaw(door.theta)
        g.pose.orientation.x, g.pose.orientation.y = q[0], q[1]
        g.pose.orientation.z, g.pose.orientation.w = q[2], q[3]
        state, res, text = self.run_task(g, 600.0)
        self.assertEqual(res.result_number, R.SUCCEEDED, text)
        self.assertIn("no room switch seen", text)
        p = self.truth.pose.position
        where = "robot ended at (%.2f, %.2f) in the world" % (p.x, p.y)
        self.assertGreater(p.y, 5.2, where)          # inside home2
        self.assertAlmostEqual(p.x, 3.4, delta=0.3, msg=where)

    def world_to_map(self):
        """map <- world, from the true pose and map -> base_footprint at one instant."""
        deadline = time.monotonic() + 10.0
        while time.monotonic() < deadline:
            truth = self.truth
            try:
                tf = self.tf_buffer.lookup_transform("map", "base_footprint",
                                                     truth.header.stamp, rospy.Duration(0.5))
            except (tf2_ros.LookupException, tf2_ros.ConnectivityException,
                    tf2_ros.ExtrapolationException):
                time.sleep(0.1)
                continue
            t = tf.transform
            in_map = Pose2D(t.translation.x, t.translation.y, yaw_of(t.rotation))
            in_world = Pose2D(truth.pose.position.x, truth.pose.position.y,
                              yaw_of(truth.pose.orientation))
            return in_map * in_world.inverse()
        self.fail("no map -> base_footprint at the true pose's stamp")


if __name__ == "__main__":
    rostest.rosrun("active_object_search", "low_level_planner_home", LowLevelPlannerHome)
