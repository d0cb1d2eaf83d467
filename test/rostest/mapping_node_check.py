#!/usr/bin/env python3
"""rostest for mapping_node (see mapping_node.test): the simulated home, start pose 1
(3.6, 3.05, 0 deg); the robot turns on the spot to face the dining table (centre 3.3, 1.6,
1.4 x 0.9 m, top at 0.75 m, data/worlds/home.yaml)."""
import math
import time
import unittest

import numpy as np
import rospy
import rostest
import tf2_ros
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseArray, Twist
from map_check_common import HOME_TABLE, cells_in
from nav_msgs.msg import OccupancyGrid

START = (3.6, 3.05, 0.0)            # world pose of the map frame (odom at the first scan)


def table_cells(grid: OccupancyGrid):
    """Values of the grid cells whose centre lies on the table top (map = world - START)."""
    return cells_in(grid, START, HOME_TABLE)


class MappingNodeHomeTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("mapping_node_check")
        cls.maps, cls.slam_maps, cls.doorways, cls.diagnostics = [], [], [], []
        rospy.Subscriber("map", OccupancyGrid, cls.maps.append)
        rospy.Subscriber("mapping/slam_map", OccupancyGrid, cls.slam_maps.append)
        rospy.Subscriber("mapping/doorways", PoseArray, cls.doorways.append)
        rospy.Subscriber("/diagnostics", DiagnosticArray, lambda m: cls.diagnostics.extend(
            s for s in m.status if s.name == "/mapping_node"))
        cls.buffer = tf2_ros.Buffer()
        cls.listener = tf2_ros.TransformListener(cls.buffer)
        cmd = rospy.Publisher("cmd_vel", Twist, queue_size=1)
        deadline = time.time() + 120.0  # wall clock: the test's own patience
        while time.time() < deadline and not cls.maps and not rospy.is_shutdown():
            time.sleep(0.2)
        # turn right by about 100 deg at 0.25 rad/s (sim time), then let the maps settle
        twist = Twist()
        twist.angular.z = -0.25
        t0 = rospy.Time.now()
        while (rospy.Time.now() - t0).to_sec() < 7.0 and time.time() < deadline + 60.0:
            cmd.publish(twist)
            time.sleep(0.05)
        cmd.publish(Twist())
        n = len(cls.maps)
        t0 = rospy.Time.now()
        while ((rospy.Time.now() - t0).to_sec() < 8.0 or len(cls.maps) < n + 2) and \
                time.time() < deadline + 120.0:
            cmd.publish(Twist())
            time.sleep(0.2)

    def test_maps_are_ternary(self):
        self.assertTrue(self.maps, "no /map")
        self.assertTrue(self.slam_maps, "no /mapping/slam_map")
        for grid in (self.maps[-1], self.slam_maps[-1]):
            values = set(np.unique(np.asarray(grid.data, dtype=np.int16)).tolist())
            self.assertLessEqual(values, {-1, 0, 100})
            self.assertIn(0, values)
            self.assertIn(100, values)
            self.assertEqual(grid.header.frame_id, "map")

    def test_navigation_map_holds_the_table_top(self):
        nav = table_cells(self.maps[-1])
        slam = table_cells(self.slam_maps[-1])
        self.assertGreater(nav.size, 400)  # 1.4 x 0.9 m at 0.05 m: about 500 cells
        nav_occ = float(np.mean(nav == 100))
        slam_occ = float(np.mean(slam == 100))
        # the LIDAR sees the legs only; the camera the top (from one side: 0.3 of it)
        self.assertLess(slam_occ, 0.15, "the SLAM map already holds the table top?")
        self.assertGreater(nav_occ, 0.3, "table top occupied in /map: %.2f" % nav_occ)

    def test_map_to_odom_and_diagnostics(self):
        self.assertTrue(self.buffer.can_transform("map", "odom", rospy.Time(0),
                                                  rospy.Duration(2.0)))
        self.assertTrue(self.diagnostics, "no /diagnostics from /mapping_node")
        keys = {kv.key for kv in self.diagnostics[-1].values}
        for k in ("no_tf", "unorganized_cloud", "wrong_probability_count", "nan_doorway_pose"):
            self.assertIn(k, keys)
        self.assertTrue(self.doorways, "no /mapping/doorways")
        self.assertEqual(self.doorways[-1].header.frame_id, "map")


if __name__ == "__main__":
    rostest.rosrun("active_object_search", "mapping_node_home", MappingNodeHomeTest)
