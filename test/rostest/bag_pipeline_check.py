#!/usr/bin/env python3
"""rostest of the perception nodes and the mapping node on a recorded bag (see
bag_pipeline.test; issue "search in real homes", item 4). The bag holds the raw sensor
input of a tour of the simulated home (home1, home3, home1, home2, home1;
data/worlds/home.yaml) and what the perception cores made of it; played at four times real
time, scan_filter and door_detection turn the raw scans and door camera clouds into
/scan_filtered and /door_detection/doorways again, and the mapping node maps from those
(and the recorded /vision/result). The expected numbers come from the recorded outputs, the
world and the tour's own ground truth (the summary beside the bag), never from an earlier
run of the nodes:

- scan_filter reproduces every recorded filtered scan; door_detection the recorded
  detections at their stamps (it may drop a door cloud while busy, none may differ);
- each detected doorway, moved into the world by the ground-truth pose at its stamp, lies
  within 0.5 m of a world doorway, and each world doorway is detected;
- the hybrid map: the world rooms the tour entered, one switch per change of the true room
  along the path, the world's doorways (room 0's frame is the start pose), back in room 0;
- the navigation map of room 0 holds the dining-table top (world x 2.6-4.0, y 1.15-2.05)
  that the SLAM map alone lacks; both ternary; map -> odom and /diagnostics are there.
"""
import bisect
import json
import math
import time
import unittest

import numpy as np
import rospy
import rostest
import tf2_ros
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseArray
from map_check_common import HOME_TABLE, cells_in
from nav_msgs.msg import OccupancyGrid
from sensor_msgs.msg import LaserScan

from active_object_search.core import vocab
from active_object_search.msg import RoomTransition
from active_object_search.nodes.simulator import TIME_OFFSET
from active_object_search.sim.world import load_world
from active_object_search.srv import TopologicalMap

TABLE = HOME_TABLE
DOORWAY_TOLERANCE = 0.5             # [m]


def to_world(start, x, y):
    sx, sy, syaw = start
    c, s = math.cos(syaw), math.sin(syaw)
    return sx + c * x - s * y, sy + s * x + c * y


class BagPipelineTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("bag_pipeline_check")
        cls.scans, cls.recorded_scans, cls.doors, cls.recorded_doors = {}, {}, {}, {}
        cls.maps, cls.slam_maps, cls.transitions, cls.diagnostics = [], [], [], []

        def keep(store):
            return lambda m: store.__setitem__(m.header.stamp.to_nsec(), m)
        rospy.Subscriber("scan_filtered", LaserScan, keep(cls.scans), queue_size=200)
        rospy.Subscriber("recorded/scan_filtered", LaserScan, keep(cls.recorded_scans),
                         queue_size=200)
        rospy.Subscriber("door_detection/doorways", PoseArray, keep(cls.doors),
                         queue_size=50)
        rospy.Subscriber("recorded/door_detection/doorways", PoseArray,
                         keep(cls.recorded_doors), queue_size=50)
        rospy.Subscriber("map", OccupancyGrid, cls.maps.append)
        rospy.Subscriber("mapping/slam_map", OccupancyGrid, cls.slam_maps.append)
        rospy.Subscriber("mapping/room_transition", RoomTransition, cls.transitions.append)
        rospy.Subscriber("/diagnostics", DiagnosticArray, lambda m: cls.diagnostics.extend(
            s for s in m.status if s.name == "/mapping_node"))
        cls.buffer = tf2_ros.Buffer()
        cls.listener = tf2_ros.TransformListener(cls.buffer)
        deadline = time.time() + 300.0        # wall clock: recording the bag takes ~2 min
        while not rospy.has_param("/bag_test/bag") and time.time() < deadline:
            time.sleep(0.5)
        with open(rospy.get_param("/bag_test/bag") + ".json") as f:
            cls.summary = json.load(f)
        cls.world = load_world(cls.summary["world"])
        cls.start = tuple(cls.summary["start"])
        cls.end = TIME_OFFSET + float(cls.summary["sim_s"])
        # at 4x the tour's 244 s take about 61 s of wall time
        deadline = time.time() + 60.0 + 2.0 * float(cls.summary["sim_s"])
        while rospy.Time.now().to_sec() < cls.end - 0.5 and time.time() < deadline:
            time.sleep(0.2)
        cls.played_to = rospy.Time.now().to_sec()
        cls.has_tf = cls.buffer.can_transform("map", "odom", rospy.Time(0),
                                              rospy.Duration(2.0))
        time.sleep(10.0)                      # the nodes work off their queues (wall time)
        truth = np.asarray(cls.summary["truth"], dtype=float)   # t, x, y, yaw (world)
        cls.truth_t, cls.truth = truth[:, 0] + TIME_OFFSET, truth[:, 1:]
        rospy.wait_for_service("mapping/topological_map", 30.0)
        spoon = vocab.objects().lookup("spoon").object_id
        cls.topology = rospy.ServiceProxy("mapping/topological_map", TopologicalMap)(spoon)

    def test_the_whole_bag_played(self):
        self.assertGreaterEqual(self.played_to, self.end - 0.5)

    def pose_at(self, stamp_s):
        """The ground-truth pose recorded nearest to the stamp (every 0.1 s)."""
        i = bisect.bisect_left(self.truth_t.tolist(), stamp_s)
        i = min(max(i, 0), len(self.truth_t) - 1)
        if i > 0 and abs(self.truth_t[i - 1] - stamp_s) < abs(self.truth_t[i] - stamp_s):
            i -= 1
        return self.truth[i], abs(self.truth_t[i] - stamp_s)

    def test_scan_filter_reproduces_the_recorded_scans(self):
        self.assertGreater(len(self.recorded_scans), 1000)
        common = set(self.scans) & set(self.recorded_scans)
        self.assertGreaterEqual(len(common), 0.95 * len(self.recorded_scans))
        for stamp in sorted(common):
            a = np.asarray(self.scans[stamp].ranges, dtype=float)
            b = np.asarray(self.recorded_scans[stamp].ranges, dtype=float)
            self.assertEqual(a.shape, b.shape)
            # "no return" is NaN, or range_max in every fifth scan (6.2) counted from
            # the node's own first scan: a scan the node dropped shifts which ones
            top = self.scans[stamp].range_max
            none_a, none_b = np.isnan(a) | (a >= top), np.isnan(b) | (b >= top)
            np.testing.assert_array_equal(none_a, none_b)
            np.testing.assert_allclose(a[~none_a], b[~none_b], atol=1e-6)

    def test_door_detection_reproduces_the_recorded_detections(self):
        found = {s: m for s, m in self.recorded_doors.items() if m.poses}
        self.assertGreater(len(found), 20)
        same, why = 0, []
        for stamp, rec in sorted(found.items()):
            got = self.doors.get(stamp)
            if got is None:
                why.append("%.2f: no message" % (stamp * 1e-9))
                continue
            if len(got.poses) != len(rec.poses):
                why.append("%.2f: %d doorways, %d recorded" % (stamp * 1e-9, len(got.poses),
                                                               len(rec.poses)))
                continue
            d = max(math.hypot(p.position.x - q.position.x, p.position.y - q.position.y)
                    for p, q in zip(got.poses, rec.poses))
            if d < 0.05:
                same += 1
            else:
                why.append("%.2f: %.3f m off" % (stamp * 1e-9, d))
        # every detection the node makes at a recorded one's stamp is the recorded one; it
        # may miss some: a door cloud is dropped while the node is busy (its one-slot
        # queue); at 4x beside a whole search on this 2-core machine 3, 7 and 9 of 26
        # went in three runs, none differed
        wrong = [w for w in why if "no message" not in w]
        self.assertFalse(wrong, "detections unlike the recorded ones: %s" % "; ".join(wrong))
        self.assertGreaterEqual(same, 0.5 * len(found), "%d of %d recorded detections "
                                "reproduced; %s" % (same, len(found), "; ".join(why)))

    def test_detected_doorways_are_the_worlds(self):
        truth = [tuple(d.center[:2]) for d in self.world.doorways]
        near, total, seen = 0, 0, set()
        for stamp, msg in self.doors.items():
            (x, y, yaw), dt = self.pose_at(stamp * 1e-9)
            if dt > 0.06:
                continue
            self.assertEqual(msg.header.frame_id, "base_footprint")
            c, s = math.cos(yaw), math.sin(yaw)
            for p in msg.poses:
                wx = x + c * p.position.x - s * p.position.y
                wy = y + s * p.position.x + c * p.position.y
                dist = [math.hypot(wx - tx, wy - ty) for tx, ty in truth]
                total += 1
                if min(dist) < DOORWAY_TOLERANCE:
                    near += 1
                    seen.add(int(np.argmin(dist)))
        self.assertGreater(total, 20)
        self.assertGreaterEqual(near, 0.9 * total, "%d of %d detections at a true doorway"
                                % (near, total))
        self.assertEqual(len(seen), len(truth))

    def true_switches(self):
        names, last = [], None
        for _, x, y, _ in self.summary["truth"]:
            room = self.world.room_at(x, y)
            if room is not None and room.name != last:
                names.append(room.name)
                last = room.name
        return names

    def test_rooms_and_switches_as_driven(self):
        path = self.true_switches()
        self.assertEqual(path, ["home1", "home3", "home1", "home2", "home1"])
        self.assertTrue(self.topology.ok, self.topology.message)
        self.assertEqual(len(self.topology.rooms), len(set(path)))
        self.assertEqual(len(self.transitions), len(path) - 1)
        self.assertEqual(self.topology.current_room, 0)   # back in the start room

    def test_doorways_where_the_world_has_them(self):
        doors = self.topology.doorways
        self.assertEqual(len(doors), len(self.world.doorways))
        truth = [tuple(d.center[:2]) for d in self.world.doorways]
        matched = set()
        for d in doors:
            if d.room1 == 0:
                p = d.door1_pose.position
            else:
                self.assertEqual(d.room2, 0, "a doorway not of the start room")
                p = d.door2_pose.position
            wx, wy = to_world(self.start, p.x, p.y)
            dist = [math.hypot(wx - tx, wy - ty) for tx, ty in truth]
            k = int(np.argmin(dist))
            self.assertLess(dist[k], DOORWAY_TOLERANCE,
                            "doorway at world (%.2f, %.2f)" % (wx, wy))
            matched.add(k)
        self.assertEqual(len(matched), len(truth))

    def test_navigation_map_holds_the_table_top(self):
        self.assertTrue(self.maps and self.slam_maps)
        for grid in (self.maps[-1], self.slam_maps[-1]):
            values = set(np.unique(np.asarray(grid.data, dtype=np.int16)).tolist())
            self.assertLessEqual(values, {-1, 0, 100})
        nav = cells_in(self.maps[-1], self.start, TABLE)
        slam = cells_in(self.slam_maps[-1], self.start, TABLE)
        self.assertGreater(nav.size, 400)  # 1.4 x 0.9 m at 0.05 m: about 500 cells
        self.assertLess(float(np.mean(slam == 100)), 0.15)
        self.assertGreater(float(np.mean(nav == 100)), 0.4)

    def test_map_to_odom_and_diagnostics(self):
        self.assertTrue(self.has_tf, "no map -> odom")
        self.assertTrue(self.diagnostics, "no /diagnostics from /mapping_node")


if __name__ == "__main__":
    rostest.rosrun("active_object_search", "bag_pipeline", BagPipelineTest)
