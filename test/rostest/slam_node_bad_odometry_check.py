#!/usr/bin/env python3
"""rostest for slam_node on bad odometry (see slam_node_bad_odometry.test): the Intel head
bag's odometry reaches the node through odometry_corruptor.py with a systematic scale and
heading error; the relations of the stretch, taken from the published map -> base_link, must
come out far better than the corrupted odometry's own."""
import sys
import time
import unittest

import numpy as np
import rospy
import rostest
import tf2_ros
from rosgraph_msgs.msg import Clock
from tf2_msgs.msg import TFMessage

from slam_bag_common import BAG_END, relation_errors


class SlamNodeBadOdometryTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("slam_node_bad_odometry_check")
        cls.buffer = tf2_ros.Buffer(cache_time=rospy.Duration(400.0))
        cls.listener = tf2_ros.TransformListener(cls.buffer)
        cls.clock = None
        cls.map_to_odom = set()  # distinct map -> odom values: the updates that reached tf
        rospy.Subscriber("/clock", Clock, lambda m: setattr(cls, "clock", m.clock))
        rospy.Subscriber("/tf", TFMessage, lambda m: cls.map_to_odom.update(
            (t.transform.translation.x, t.transform.translation.y, t.transform.rotation.z)
            for t in m.transforms if t.child_frame_id == "odom"))
        # the bag has ended when /clock reached its last stamp, or stood still for 3 s of
        # wall time near it (the player's last /clock can fall a tick short of that stamp)
        deadline = time.time() + 240.0  # wall clock: the test's own patience, not the node's
        last, still_since = None, time.time()
        while time.time() < deadline and not rospy.is_shutdown():
            clock = cls.clock.to_sec() if cls.clock is not None else None
            if clock is not None and clock >= BAG_END - 0.05:
                break
            if clock != last:
                last, still_since = clock, time.time()
            elif clock is not None and clock > BAG_END - 1.0 and time.time() - still_since > 3.0:
                break
            time.sleep(0.2)
        time.sleep(1.0)  # the node finishes its last scan
        cls.relations = np.loadtxt(rospy.get_param("~relations"), ndmin=2)

    def test_relations_corrected_from_bad_odometry(self):
        self.assertGreater(len(self.relations), 20)
        # the odometry the node was given (odom -> base_link as relayed, corrupted)
        odom_t, odom_r = relation_errors(self.buffer, self.relations, "odom")
        # the node's poses: map -> odom as it published it, composed with that odometry
        slam_t, slam_r = relation_errors(self.buffer, self.relations, "map", held="odom")
        rospy.loginfo("relation error on the stretch: corrupted odometry %.4f +- %.4f m, "
                      "%.4f +- %.4f rad; slam_node %.4f +- %.4f m, %.4f +- %.4f rad "
                      "(%d map -> odom values)", np.mean(odom_t), np.std(odom_t),
                      np.mean(odom_r), np.std(odom_r), np.mean(slam_t), np.std(slam_t),
                      np.mean(slam_r), np.std(slam_r), len(self.map_to_odom))
        # the corruption is in effect (deterministic: 0.1752 m, 0.1443 rad; the bag's own
        # odometry scores 0.018 m, 0.026 rad)
        self.assertGreater(np.mean(odom_t), 0.15)
        self.assertGreater(np.mean(odom_r), 0.12)
        # slam_node scored 0.054-0.090 m and 0.031-0.049 rad over 10 runs on a 2-core machine,
        # idle or loaded (16 December 2026); doing no correction (1 particle, no motion
        # noise, minimumScore 1e9) it scores the corrupted odometry's 0.175 m and 0.144 rad
        self.assertLess(np.mean(slam_t), 0.125)
        self.assertLess(np.mean(slam_r), 0.09)


if __name__ == "__main__":
    rostest.rosrun("active_object_search", "slam_node_bad_odometry", SlamNodeBadOdometryTest,
                   sys.argv)
