#!/usr/bin/env python3
"""rostest: the simulator's topics, rates under sim time, tf, /map, ground truth, drive."""
import math
import threading
import time
import unittest

import numpy as np
import rospy
import rostest
import tf2_ros
from geometry_msgs.msg import PoseStamped, Twist
from nav_msgs.msg import OccupancyGrid, Odometry
from sensor_msgs.msg import Image, LaserScan, PointCloud2
from std_msgs.msg import String

TOPICS = {
    "/scan": (LaserScan, 10.0),
    "/odom": (Odometry, 50.0),
    "/main_camera/depth_registered/points": (PointCloud2, 5.0),
    "/main_camera/rgb/image_raw": (Image, 5.0),
    "/door_camera/depth/points": (PointCloud2, 5.0),
}


class SimTopics(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("sim_topics_check")
        cls.lock = threading.Lock()
        cls.arrivals = {t: [] for t in TOPICS}
        cls.last = {}
        for topic, (mtype, _) in TOPICS.items():
            rospy.Subscriber(topic, mtype, cls._cb(topic), queue_size=100)
        cls.truth = []
        rospy.Subscriber("/sim/robot_pose", PoseStamped,
                         lambda m: cls.truth.append(m), queue_size=100)
        cls.tf_buffer = tf2_ros.Buffer()
        cls.tf_listener = tf2_ros.TransformListener(cls.tf_buffer)
        deadline = time.monotonic() + 60.0
        while rospy.get_time() == 0.0 and time.monotonic() < deadline:
            time.sleep(0.05)

    @classmethod
    def _cb(cls, topic):
        def callback(msg):
            with cls.lock:
                cls.arrivals[topic].append(msg.header.stamp.to_sec())
                cls.last[topic] = msg
        return callback

    def wait_sim(self, seconds):
        """Wait for ``seconds`` of simulated time (bounded by a wall-clock guard)."""
        end = rospy.get_time() + seconds
        guard = time.monotonic() + 10.0 * seconds + 20.0
        while rospy.get_time() < end and time.monotonic() < guard and not rospy.is_shutdown():
            time.sleep(0.02)
        self.assertGreaterEqual(rospy.get_time(), end, "simulated time stalled")

    def test_1_rates_under_sim_time(self):
        self.wait_sim(1.5)                 # lazy sensors start within 0.5 s of a subscriber
        with self.lock:
            for t in self.arrivals:
                self.arrivals[t].clear()
        t0, wall0 = rospy.get_time(), time.monotonic()
        self.wait_sim(6.0)
        t1, wall1 = rospy.get_time(), time.monotonic()
        with self.lock:
            for topic, (_, rate) in TOPICS.items():
                stamps = [s for s in self.arrivals[topic] if t0 <= s <= t1]
                self.assertGreater(len(stamps), 2, topic)
                measured = (len(stamps) - 1) / (stamps[-1] - stamps[0])
                self.assertAlmostEqual(measured, rate, delta=0.05 * rate, msg=topic)
                self.assertLess(stamps[-1], 1e6, "%s stamps are not sim time" % topic)
        # pacing: the simulator never runs its clock faster than rate_factor (2) times
        # the wall clock. Only this bound is checked: a loaded machine makes the clock
        # slower, never faster, so how much faster than real time it gets is a figure
        # of sim_benchmark, not an assertion here.
        self.assertLess((t1 - t0) / (wall1 - wall0), 2.0 * 1.1)

    def test_2_message_layout(self):
        self.wait_sim(1.0)
        scan = self.last["/scan"]
        self.assertEqual(len(scan.ranges), 667)
        self.assertEqual(scan.header.frame_id, "laser")
        self.assertAlmostEqual(scan.angle_increment, math.radians(0.36), places=6)
        r = np.array(scan.ranges)
        valid = (r >= scan.range_min) & (r <= scan.range_max)
        self.assertTrue(valid.any())
        self.assertTrue((r[~valid] == 0.0).all())      # no return as hokuyo_node: 0.0
        cloud = self.last["/main_camera/depth_registered/points"]
        self.assertEqual((cloud.height, cloud.width, cloud.point_step), (120, 160, 16))
        self.assertEqual(cloud.header.frame_id, "main_camera_optical_frame")
        pts = np.frombuffer(cloud.data, dtype=np.float32).reshape(120, 160, 4)[..., :3]
        z = pts[..., 2]
        ok = np.isfinite(z)
        self.assertTrue(ok.any())
        self.assertTrue(((z[ok] >= 0.549) & (z[ok] <= 3.501)).all())
        image = self.last["/main_camera/rgb/image_raw"]
        self.assertEqual((image.height, image.width, image.encoding), (120, 160, "rgb8"))
        self.assertEqual(image.header.stamp, cloud.header.stamp)
        door = self.last["/door_camera/depth/points"]
        self.assertEqual(door.header.frame_id, "door_camera_optical_frame")
        self.assertEqual(door.height * door.width * door.point_step, len(door.data))

    def test_3_tf_tree_and_map(self):
        for frame in ("laser", "main_camera_optical_frame", "door_camera_optical_frame"):
            t = self.tf_buffer.lookup_transform("map", frame, rospy.Time(0),
                                                rospy.Duration(5.0))
            self.assertEqual(t.child_frame_id, frame)
        laser = self.tf_buffer.lookup_transform("base_footprint", "laser", rospy.Time(0),
                                                rospy.Duration(5.0))
        self.assertAlmostEqual(laser.transform.translation.z, 0.15, places=6)
        grid = rospy.wait_for_message("/map", OccupancyGrid, timeout=10.0)
        self.assertEqual(grid.header.frame_id, "map")
        values = set(np.unique(np.array(grid.data, dtype=np.int8)).tolist())
        self.assertEqual(values, {-1, 0, 100})
        room = rospy.wait_for_message("/sim/room", String, timeout=10.0)
        self.assertEqual(room.data, "home1")

    def test_3b_odom_starts_at_zero_and_map_to_odom_is_the_start(self):
        # start 1 of data/worlds/home.yaml is (3.6, 3.05, 0 deg); the robot has not
        # moved yet (the drive is test_4), so /odom is exactly the odom origin, as a
        # Kobuki's after power-up, and the ground truth is the start pose in the world
        self.wait_sim(0.5)
        odom = self.last["/odom"].pose.pose
        self.assertEqual((odom.position.x, odom.position.y, odom.orientation.z), (0, 0, 0))
        self.assertEqual(odom.orientation.w, 1.0)
        truth = self.truth[-1].pose.position
        self.assertAlmostEqual(truth.x, 3.6, places=6)
        self.assertAlmostEqual(truth.y, 3.05, places=6)
        t = self.tf_buffer.lookup_transform("map", "odom", rospy.Time(0),
                                            rospy.Duration(5.0)).transform
        self.assertAlmostEqual(t.translation.x, 3.6, places=6)
        self.assertAlmostEqual(t.translation.y, 3.05, places=6)
        self.assertAlmostEqual(t.rotation.z, 0.0, places=6)
        b = self.tf_buffer.lookup_transform("map", "base_footprint", rospy.Time(0),
                                            rospy.Duration(5.0)).transform
        self.assertAlmostEqual(b.translation.x, 3.6, places=6)
        self.assertAlmostEqual(b.translation.y, 3.05, places=6)

    def test_4_drive_known_velocity(self):
        pub = rospy.Publisher("/cmd_vel", Twist, queue_size=1)
        guard = time.monotonic() + 10.0
        while pub.get_num_connections() == 0 and time.monotonic() < guard:
            time.sleep(0.05)               # messages before the connection would be lost
        self.assertGreater(pub.get_num_connections(), 0, "simulator does not listen")
        self.wait_sim(0.5)
        start = self.truth[-1].pose.position
        odom0 = self.last["/odom"].pose.pose.position
        cmd = Twist()
        cmd.linear.x = 0.2
        t_start = rospy.get_time()
        twists = []
        while rospy.get_time() < t_start + 3.0:   # start 1 faces +x with 2.9 m free ahead
            pub.publish(cmd)
            self.wait_sim(0.05)
            if rospy.get_time() > t_start + 0.5:
                twists.append(self.last["/odom"].twist.twist.linear.x)
        pub.publish(Twist())
        self.wait_sim(1.0)
        end = self.truth[-1].pose.position
        moved = math.hypot(end.x - start.x, end.y - start.y)
        # 3 s at 0.2 m/s is 0.6 m; on a loaded machine a late command can lapse the
        # 0.6 s command timeout for a moment, so only bound it from both sides here
        # (the exact pose after a known drive is a unit test of the core)
        self.assertGreater(moved, 0.3)
        self.assertLess(moved, 0.65)
        self.assertAlmostEqual(float(np.median(twists)), 0.2, delta=0.005)
        self.assertAlmostEqual(end.y, start.y, delta=0.01)       # straight along +x
        # noise off: odometry moved exactly as the ground truth did, and the start pose
        # (3.6, 3.05, 0 deg: the odom frame's origin) composed with it is the truth
        odom1 = self.last["/odom"].pose.pose.position
        self.assertAlmostEqual(odom1.x - odom0.x, end.x - start.x, delta=0.01)
        self.assertAlmostEqual(3.6 + odom1.x, end.x, delta=0.01)
        self.assertAlmostEqual(3.05 + odom1.y, end.y, delta=0.01)
        self.assertGreater(odom1.x, 0.3)
        self.assertAlmostEqual(self.last["/odom"].twist.twist.linear.x, 0.0, delta=1e-6)

if __name__ == "__main__":
    rostest.rosrun("active_object_search", "sim_topics", SimTopics)
