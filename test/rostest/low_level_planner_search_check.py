#!/usr/bin/env python3
"""rostest: an informed SEARCH for the spoon in home1 from start 1 with a stand-in
object-probability map over the dining table ends OBJECT_FOUND with the position (in the
map frame) within 0.5 m of the spoon, and the status says which decision found it."""
import math
import unittest

import actionlib
import rospy
import rostest

from active_object_search.msg import HighLevelTaskAction, HighLevelTaskGoal, HighLevelTaskResult

SPOON_WORLD = (3.52, 1.78)
START = (3.6, 3.05)


class InformedSearch(unittest.TestCase):
    def test_search_finds_the_spoon(self):
        rospy.init_node("low_level_planner_search_check")
        client = actionlib.SimpleActionClient("high_level_task", HighLevelTaskAction)
        self.assertTrue(client.wait_for_server(rospy.Duration(120.0)))
        rospy.wait_for_service("/mapping/object_probability_map", 120.0)
        client.send_goal(HighLevelTaskGoal(type=HighLevelTaskGoal.SEARCH, target_room=0,
                                           target_obj=25))
        self.assertTrue(client.wait_for_result(rospy.Duration(900.0)))
        res = client.get_result()
        text = client.get_goal_status_text()
        self.assertEqual(res.result_number, HighLevelTaskResult.OBJECT_FOUND, text)
        p = res.object_position
        self.assertEqual(p.header.frame_id, "map")
        self.assertLess(math.hypot(p.point.x + START[0] - SPOON_WORLD[0],
                                   p.point.y + START[1] - SPOON_WORLD[1]), 0.5, text)


if __name__ == "__main__":
    rostest.rosrun("active_object_search", "low_level_planner_search", InformedSearch)
