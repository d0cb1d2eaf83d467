#!/usr/bin/env python3
"""rostest for mapping_node's ~save / ~load (see mapping_save_load.test): the robot stands at
start pose 1 of the simulated home, turns on the spot and stops, while the node maps
through a gate this script holds; then the gate closes (the map stands still) and

- ~save writes the directory (manifest, topology, room_0 with the OctoMap .ot, map_server
  PGM + YAML and the binary layers);
- a copy with a truncated OctoMap is refused by ~load, naming the file, and the node's
  TopologicalMap answer is unchanged;
- ~load of the saved directory gives the same answer;
- a second mapping_node (a respawn) with ~map_dir set loads the directory at its first scan
  and answers the same.
"""
import os
import shutil
import subprocess
import tempfile
import time
import unittest

import rosparam
import rospkg
import rospy
import rostest
from geometry_msgs.msg import PoseArray, Twist
from sensor_msgs.msg import LaserScan, PointCloud2

from active_object_search.msg import VisionResult
from active_object_search.srv import MapDirectory, TopologicalMap

OBJECT = 25  # spoon
# source topic -> the gated topic mapping_save_load.test remaps the node's input to
GATED = [("scan_filtered", "gate/scan_filtered", LaserScan),
         ("main_camera/depth_registered/points", "gate/points", PointCloud2),
         ("vision/result", "gate/vision_result", VisionResult),
         ("door_detection/doorways", "gate/doorways", PoseArray)]


class Gate:
    """Forwards each source topic to its gated topic while `open`."""

    def __init__(self, topics):
        self.open = True
        self.forwarded = {}
        for source, target, msg_type in topics:
            pub = rospy.Publisher(target, msg_type, queue_size=5)
            rospy.Subscriber(source, msg_type, self._relay, callback_args=(source, pub),
                             queue_size=5)

    def _relay(self, msg, args):
        source, pub = args
        if self.open:
            pub.publish(msg)
            self.forwarded[source] = self.forwarded.get(source, 0) + 1


def call(name, srv, *args, timeout=60.0):
    rospy.wait_for_service(name, timeout=timeout)
    return rospy.ServiceProxy(name, srv)(*args)


def topo(name="mapping/topological_map"):
    res = call(name, TopologicalMap, OBJECT)
    assert res.ok, res.message
    return res


class MappingSaveLoadTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("mapping_save_load_check")
        cls.tmp = tempfile.mkdtemp(prefix="aos_saved_map_")
        cls.restored = None
        cls.gate = Gate(GATED)
        rospy.wait_for_service("mapping/topological_map", timeout=150.0)
        # turn on the spot (vision takes an image per 0.1 rad, 6.4; at 0.25 rad/s, below its
        # 0.5 rad/s blur limit) until the map holds at least 3 vision results and 15 s of
        # sim time, then stop, let the robot settle and freeze the map
        cmd = rospy.Publisher("cmd_vel", Twist, queue_size=1)
        twist = Twist()
        twist.angular.z = -0.25
        t0 = rospy.Time.now()
        deadline = time.time() + 150.0
        while ((rospy.Time.now() - t0).to_sec() < 15.0 or
               cls.gate.forwarded.get("vision/result", 0) < 3) and time.time() < deadline:
            cmd.publish(twist)
            time.sleep(0.05)
        t0 = rospy.Time.now()
        while (rospy.Time.now() - t0).to_sec() < 3.0 and time.time() < deadline + 30.0:
            cmd.publish(Twist())
            time.sleep(0.1)
        cls.gate.open = False
        time.sleep(3.0)  # the node's queues and 3D thread drain
        cls.before = topo()

    @classmethod
    def tearDownClass(cls):
        if cls.restored is not None and cls.restored.poll() is None:
            cls.restored.terminate()
            try:
                cls.restored.wait(timeout=10.0)
            except subprocess.TimeoutExpired:
                cls.restored.kill()
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def assertSameAnswer(self, a, b, what):
        self.assertTrue(b.ok, what + ": " + b.message)
        self.assertEqual(a.current_room, b.current_room, what)
        self.assertEqual(len(a.rooms), len(b.rooms), what)
        self.assertEqual(len(a.doorways), len(b.doorways), what)
        for x, y in zip(a.rooms, b.rooms):
            w = "%s, room %d" % (what, x.id)
            self.assertEqual((x.id, x.visited, x.explored, list(x.doorways), x.dominant_room_type),
                             (y.id, y.visited, y.explored, list(y.doorways), y.dominant_room_type), w)
            self.assertEqual(len(x.room_type_probabilities), len(y.room_type_probabilities), w)
            for s, t in zip(x.room_type_probabilities, y.room_type_probabilities):
                self.assertAlmostEqual(s, t, delta=1e-6, msg=w + " room_type_probabilities")
            for field in ("object_probability", "search_time", "expected_search_time"):
                self.assertAlmostEqual(getattr(x, field), getattr(y, field), delta=1e-6 * max(
                    1.0, abs(getattr(x, field))), msg=w + " " + field)
            self.assertEqual(len(x.to_doorway_times), len(y.to_doorway_times), w)
            for s, t in zip(x.to_doorway_times, y.to_doorway_times):
                self.assertAlmostEqual(s, t, delta=1e-6, msg=w + " to_doorway_times")
        for x, y in zip(a.doorways, b.doorways):
            self.assertEqual((x.id, x.room1, x.room2), (y.id, y.room1, y.room2), what)
            for p, q in ((x.door1_pose, y.door1_pose), (x.door2_pose, y.door2_pose)):
                self.assertAlmostEqual(p.position.x, q.position.x, delta=1e-9, msg=what)
                self.assertAlmostEqual(p.position.y, q.position.y, delta=1e-9, msg=what)
            for s, t in zip(x.traverse_times, y.traverse_times):
                self.assertAlmostEqual(s, t, delta=1e-6, msg=what + " traverse_times")

    def test_1_frozen_map_answers_the_same(self):
        self.assertGreater(self.gate.forwarded.get("main_camera/depth_registered/points", 0), 5)
        self.assertGreaterEqual(self.gate.forwarded.get("vision/result", 0), 3)
        room = self.before.rooms[self.before.current_room]
        self.assertTrue(room.visited)
        # the camera saw the room: a map restored without its Room-Type-Map would differ
        self.assertEqual(len(room.room_type_probabilities), 60)
        self.assertSameAnswer(self.before, topo(), "frozen map, asked twice")

    def test_2_save_writes_the_directory(self):
        d = os.path.join(self.tmp, "home_map")
        res = call("mapping_node/save", MapDirectory, d)
        self.assertTrue(res.success, res.message)
        for f in ("manifest.yaml", "topology.yaml", "room_0/octomap.ot", "room_0/slam_map.pgm",
                  "room_0/slam_map.yaml", "room_0/navigation_map.pgm",
                  "room_0/navigation_map.yaml", "room_0/slam_grid.bin", "room_0/object_maps.bin",
                  "room_0/room_types.bin", "room_0/room_state.bin"):
            self.assertTrue(os.path.isfile(os.path.join(d, f)), f)
        with open(os.path.join(d, "room_0/octomap.ot"), "rb") as f:
            self.assertTrue(f.read(21) == b"# Octomap OcTree file")
        self.assertEqual(sorted(os.listdir(self.tmp)), ["home_map"])  # no temporary left

    def test_3_corrupt_directory_is_refused_and_the_map_kept(self):
        d = os.path.join(self.tmp, "home_map")
        bad = os.path.join(self.tmp, "bad_map")
        shutil.copytree(d, bad)
        path = os.path.join(bad, "room_0", "octomap.ot")
        size = os.path.getsize(path)
        with open(path, "r+b") as f:
            f.truncate(size // 2)
        res = call("mapping_node/load", MapDirectory, bad)
        self.assertFalse(res.success)
        self.assertIn("room_0/octomap.ot", res.message)
        self.assertSameAnswer(self.before, topo(), "after a refused load")
        shutil.rmtree(bad)

    def test_4_load_gives_the_same_answer(self):
        res = call("mapping_node/load", MapDirectory, os.path.join(self.tmp, "home_map"))
        self.assertTrue(res.success, res.message)
        self.assertSameAnswer(self.before, topo(), "after ~load")

    def test_5_respawned_node_loads_the_map_at_its_first_scan(self):
        cls = type(self)
        name = "/mapping_node_restored"
        pkg = rospkg.RosPack().get_path("active_object_search")
        for f in ("config/mapping.yaml", "config/detection_ranges.yaml"):
            for params, ns in rosparam.load_file(os.path.join(pkg, f), default_namespace=name):
                rosparam.upload_params(ns, params)
        rospy.set_param(name + "/map_dir", os.path.join(self.tmp, "home_map"))
        rospy.set_param(name + "/particles", 5)
        rospy.set_param(name + "/autosave_period", 2.0)  # test_6: saves into map_dir
        rospy.set_param(name + "/transform_publish_period", 0.0)  # node 1 owns map -> odom
        gate = Gate([("scan_filtered", "gate2/scan_filtered", LaserScan)])  # scans only
        remaps = ["scan_filtered:=gate2/scan_filtered",
                  "main_camera/depth_registered/points:=gate2/points",
                  "vision/result:=gate2/vision_result", "door_detection/doorways:=gate2/doorways",
                  "map:=restored/map", "mapping/slam_map:=restored/slam_map",
                  "mapping/doorways:=restored/doorways",
                  "mapping/room_transition:=restored/room_transition",
                  "mapping/doorway_found:=restored/doorway_found",
                  "mapping/topological_map:=restored/topological_map",
                  "mapping/object_probability_map:=restored/object_probability_map",
                  "/diagnostics:=restored/diagnostics"]
        cls.restored = subprocess.Popen(["rosrun", "active_object_search", "mapping_node",
                                         "__name:=mapping_node_restored"] + remaps)
        rospy.wait_for_service("restored/topological_map", timeout=120.0)
        gate.open = False  # one scan or a few: the robot stands still
        time.sleep(1.0)
        self.assertGreaterEqual(gate.forwarded.get("scan_filtered", 0), 1)
        # the restored node got scans only: its camera-made layers come from the directory
        restored = topo("restored/topological_map")
        self.assertEqual(len(restored.rooms[restored.current_room].room_type_probabilities), 60)
        self.assertSameAnswer(self.before, restored, "respawned node")

    def test_6_respawned_node_autosaves_into_its_map_dir(self):
        # ~autosave_period 2 s: the node rewrites map_dir (a new manifest swapped in) at the
        # default log level (the save once sat inside a ROS_DEBUG's arguments and never ran);
        # the robot stood in room 0, the only visited room: topology.yaml and room_0's
        # nine files (room_state.bin, octomap.ot, slam_grid.bin, object_maps.bin,
        # room_types.bin, navigation_map .pgm/.yaml, slam_map .pgm/.yaml) = 10 entries
        self.assertIsNotNone(type(self).restored, "test_5 started no node")
        manifest = os.path.join(self.tmp, "home_map", "manifest.yaml")
        first = os.stat(manifest).st_ino
        deadline = time.time() + 60.0
        while os.stat(manifest).st_ino == first and time.time() < deadline:
            time.sleep(0.5)
        self.assertNotEqual(os.stat(manifest).st_ino, first, "no autosave within 60 s")
        with open(manifest) as f:
            entries = [line for line in f if line.startswith("  - {path: ")]
        self.assertEqual(len(entries), 10, entries)
        self.assertTrue(any("path: room_0/octomap.ot," in e for e in entries), entries)


if __name__ == "__main__":
    rostest.rosrun("active_object_search", "mapping_save_load_home", MappingSaveLoadTest)
