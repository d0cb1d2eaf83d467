#!/usr/bin/env python3
"""rostest of the whole search in the simulated home (setting 7): search_object spoon
ends found, and the reported position (in the current room's map frame) lies within
``~tolerance`` of the true spoon of data/worlds/home.yaml. The map point goes into the
world through the robot seen in both frames (evaluation.episode.map_point_to_world)."""
import time
import unittest

import actionlib
import rospy
import rostest
import tf2_ros
from geometry_msgs.msg import PoseStamped

from active_object_search.core.geometry import Pose2D, yaw_from_quaternion
from active_object_search.evaluation.episode import map_point_to_world, position_error
from active_object_search.msg import SearchObjectAction, SearchObjectGoal
from active_object_search.sim.world import load_world


class SearchHome(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("search_home_check")
        cls.truth = None
        rospy.Subscriber("/sim/robot_pose", PoseStamped,
                         lambda m: setattr(cls, "truth", m), queue_size=5)
        cls.tf_buffer = tf2_ros.Buffer(cache_time=rospy.Duration(30.0))
        cls.tf_listener = tf2_ros.TransformListener(cls.tf_buffer)
        cls.client = actionlib.SimpleActionClient("search_object", SearchObjectAction)
        assert cls.client.wait_for_server(rospy.Duration(180.0)), "no search_object server"

    def test_spoon_is_found_where_it_lies(self):
        obj = rospy.get_param("~object_class", "spoon")
        limit = float(rospy.get_param("~time_limit", 1200.0))
        tol = float(rospy.get_param("~tolerance", 0.5))
        self.client.send_goal(SearchObjectGoal(object_class=obj, time_limit=limit))
        t0 = time.monotonic()
        while not self.client.wait_for_result(rospy.Duration(1.0)):
            self.assertLess(time.monotonic() - t0, 1400.0, "no result in 1400 s of wall time")
        res = self.client.get_result()
        self.assertTrue(res.found, "not found: %s" % res.message)
        # the reported point in the world, through the robot pose in both frames
        p = res.position
        t = self.tf_buffer.lookup_transform(p.header.frame_id, "base_footprint",
                                            rospy.Time(0), rospy.Duration(5.0))
        q = t.transform.rotation
        in_map = Pose2D(t.transform.translation.x, t.transform.translation.y,
                        yaw_from_quaternion(q.x, q.y, q.z, q.w))
        g = self.truth.pose
        in_world = Pose2D(g.position.x, g.position.y,
                          yaw_from_quaternion(g.orientation.x, g.orientation.y,
                                              g.orientation.z, g.orientation.w))
        x, y = map_point_to_world((p.point.x, p.point.y), in_map, in_world)
        err = position_error(load_world("home"), obj, (x, y))
        rospy.loginfo("search_home_check: found at (%.2f, %.2f) in the world, %.2f m from "
                      "the true %s, after %.1f s of sim time", x, y, err, obj,
                      res.search_time)
        self.assertLess(err, tol, "reported (%.2f, %.2f), %.2f m from the true %s"
                        % (x, y, err, obj))


if __name__ == "__main__":
    rostest.rosrun("active_object_search", "search_home", SearchHome)
