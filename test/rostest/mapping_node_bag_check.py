#!/usr/bin/env python3
"""rostest for mapping_node on a recorded bag (see mapping_node_bag.test): the tour of the
simulated home (home1, home3, home1, home2, home1; data/worlds/home.yaml) played at four
times real time. The expected numbers come from the world and the tour's own ground truth
(the summary beside the bag), not from an earlier run of the node:

- rooms: the world rooms the tour entered; room switches: the changes of the true room
  along the recorded path; doorways: the world's doorways, each mapped pose within 0.5 m
  of a true doorway centre (room 0's frame is the start pose, summary ``start``);
- the navigation map of room 0 holds the dining-table top (world x 2.6-4.0, y 1.15-2.05)
  that the SLAM map alone lacks; both maps ternary.
"""
import json
import math
import time
import unittest

import numpy as np
import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from nav_msgs.msg import OccupancyGrid

from active_object_search.core import vocab
from active_object_search.msg import RoomTransition
from active_object_search.nodes.simulator import TIME_OFFSET
from active_object_search.sim.world import load_world
from active_object_search.srv import TopologicalMap

TABLE = (2.6, 1.15, 4.0, 2.05)      # world x0, y0, x1, y1 of the dining table top
DOORWAY_TOLERANCE = 0.5             # [m]


def yaw_of(q) -> float:
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def to_world(start, x, y):
    sx, sy, syaw = start
    c, s = math.cos(syaw), math.sin(syaw)
    return sx + c * x - s * y, sy + s * x + c * y


def cells_in(grid: OccupancyGrid, start, box):
    """Values of the cells whose centre lies in the world box (map frame = start pose,
    heading 0 in the tour)."""
    info = grid.info
    data = np.asarray(grid.data, dtype=np.int16).reshape(info.height, info.width)
    xs = info.origin.position.x + (np.arange(info.width) + 0.5) * info.resolution + start[0]
    ys = info.origin.position.y + (np.arange(info.height) + 0.5) * info.resolution + start[1]
    inx = (xs >= box[0]) & (xs <= box[2])
    iny = (ys >= box[1]) & (ys <= box[3])
    return data[np.ix_(iny, inx)]


class MappingNodeBagTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("mapping_node_bag_check")
        cls.maps, cls.slam_maps, cls.transitions, cls.diagnostics = [], [], [], []
        rospy.Subscriber("map", OccupancyGrid, cls.maps.append)
        rospy.Subscriber("mapping/slam_map", OccupancyGrid, cls.slam_maps.append)
        rospy.Subscriber("mapping/room_transition", RoomTransition, cls.transitions.append)
        rospy.Subscriber("/diagnostics", DiagnosticArray, lambda m: cls.diagnostics.extend(
            s for s in m.status if s.name == "/mapping_node"))
        deadline = time.time() + 300.0        # wall clock: recording the bag takes ~2 min
        while not rospy.has_param("/bag_test/bag") and time.time() < deadline:
            time.sleep(0.5)
        bag = rospy.get_param("/bag_test/bag")
        with open(bag + ".json") as f:
            cls.summary = json.load(f)
        cls.world = load_world(cls.summary["world"])
        cls.start = tuple(cls.summary["start"])
        end = TIME_OFFSET + float(cls.summary["sim_s"])
        # the bag plays at 4x: its 244 s take about 61 s of wall time
        deadline = time.time() + 60.0 + 2.0 * float(cls.summary["sim_s"])
        while rospy.Time.now().to_sec() < end - 0.5 and time.time() < deadline:
            time.sleep(0.2)
        cls.played_to = rospy.Time.now().to_sec()
        cls.end = end
        time.sleep(3.0)                       # the last messages through the node
        rospy.wait_for_service("mapping/topological_map", 30.0)
        spoon = vocab.objects().lookup("spoon").object_id
        cls.topology = rospy.ServiceProxy("mapping/topological_map", TopologicalMap)(spoon)

    def true_switches(self):
        names, last = [], None
        for _, x, y, _ in self.summary["truth"]:
            room = self.world.room_at(x, y)
            if room is not None and room.name != last:
                names.append(room.name)
                last = room.name
        return names

    def test_the_whole_bag_played(self):
        self.assertGreaterEqual(self.played_to, self.end - 0.5)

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

    def test_diagnostics(self):
        self.assertTrue(self.diagnostics, "no /diagnostics from /mapping_node")


if __name__ == "__main__":
    rostest.rosrun("active_object_search", "mapping_node_bag", MappingNodeBagTest)
