#!/usr/bin/env python3
"""rostest for slam_node (see slam_node.test): plays the Intel head bag through the node."""
import math
import sys
import time
import unittest

import numpy as np
import rospy
import rostest
import tf2_ros
from diagnostic_msgs.msg import DiagnosticArray
from nav_msgs.msg import MapMetaData, OccupancyGrid
from nav_msgs.srv import GetMap
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import LaserScan

from slam_bag_common import BAG_END, pose_of, relation_errors


class SlamNodeBagTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("slam_node_check")
        cls.buffer = tf2_ros.Buffer(cache_time=rospy.Duration(400.0))
        cls.listener = tf2_ros.TransformListener(cls.buffer)
        cls.maps = []
        cls.metadata = []
        cls.scans = []
        cls.clock = None
        rospy.Subscriber("map", OccupancyGrid, lambda m: cls.maps.append(m))
        rospy.Subscriber("map_metadata", MapMetaData, lambda m: cls.metadata.append(m))
        rospy.Subscriber("scan", LaserScan, lambda m: cls.scans.append(m))
        rospy.Subscriber("/clock", Clock, lambda m: setattr(cls, "clock", m.clock))
        cls.diagnostics = []
        rospy.Subscriber("/diagnostics", DiagnosticArray,
                         lambda m: cls.diagnostics.extend(s for s in m.status if s.name == "/slam_node"))
        deadline = time.time() + 120.0  # wall clock: the test's own patience, not the node's
        while time.time() < deadline and not rospy.is_shutdown():
            if cls.clock is not None and cls.clock.to_sec() >= BAG_END - 0.05:
                break
            time.sleep(0.2)
        time.sleep(1.0)  # the node finishes its last scan
        cls.bad_pub = rospy.Publisher("scan", LaserScan, queue_size=5)

    def test_map_is_ternary_and_latched_with_metadata(self):
        self.assertTrue(self.maps, "no map received")
        m = self.maps[-1]
        self.assertEqual(m.header.frame_id, "map")
        self.assertAlmostEqual(m.info.resolution, 0.05, places=6)
        data = np.asarray(m.data, dtype=np.int16)
        self.assertEqual(len(data), m.info.width * m.info.height)
        self.assertTrue(set(np.unique(data)) <= {-1, 0, 100}, "map not ternary")
        free, occ = int(np.sum(data == 0)), int(np.sum(data == 100))
        # 16 m driven along corridors: at least one wall each side, 2 x 16 m / 0.05 m = 640
        # cells, and far more free cells (an area) than wall cells (lines)
        self.assertGreater(occ, 600)
        self.assertGreater(free, 20 * occ)
        self.assertTrue(self.metadata)
        self.assertEqual(self.metadata[-1].width, m.info.width)
        self.assertEqual(self.metadata[-1].height, m.info.height)

    def test_dynamic_map_service(self):
        rospy.wait_for_service("dynamic_map", timeout=10.0)
        res = rospy.ServiceProxy("dynamic_map", GetMap)()
        self.assertGreater(res.map.info.width, 100)
        self.assertEqual(res.map.info.width, self.maps[-1].info.width)

    def test_map_to_odom_stamped_ahead(self):
        tf = self.buffer.lookup_transform("map", "odom", rospy.Time(0), rospy.Duration(5.0))
        now = rospy.Time.now()
        # published from its own timer, stamped transform_publish_period (0.05 s) ahead
        self.assertGreater(tf.header.stamp.to_sec(), now.to_sec() - 0.2)
        self.assertGreater(tf.header.stamp.to_sec(), BAG_END - 0.5)

    def test_mapped_scan_lands_on_mapped_walls(self):
        # the scan the last map was made with (the map carries that scan's stamp)
        m = self.maps[-1]
        scan = min(self.scans, key=lambda s: abs((s.header.stamp - m.header.stamp).to_sec()))
        self.assertLess(abs((scan.header.stamp - m.header.stamp).to_sec()), 1e-6)
        # map -> odom changes once the node has processed the scan and is published
        # stamped with the time of that change; which of the values published after the
        # stamp belongs to this scan depends on how far the node lags the bag (a loaded
        # machine: the first change after the stamp was an earlier scan's, 7-29 of 180
        # endpoints on walls). So every distinct value of the 4 s after the stamp (and the
        # last one) is tried and the best must put the scan on the mapped walls.
        t = scan.header.stamp
        samples = [pose_of(self.buffer.lookup_transform("map", "odom", t, rospy.Duration(5.0)))]
        for k in range(1, 80):
            try:
                samples.append(pose_of(self.buffer.lookup_transform(
                    "map", "odom", t + rospy.Duration(0.05 * k))))
            except tf2_ros.ExtrapolationException:  # the bag (and /clock) ended
                break
        samples.append(pose_of(self.buffer.lookup_transform("map", "odom", rospy.Time(0))))
        ol = pose_of(self.buffer.lookup_transform("odom", "laser", t, rospy.Duration(5.0)))
        r = np.asarray(scan.ranges, dtype=float)
        a = scan.angle_min + scan.angle_increment * np.arange(len(r))
        ok = np.isfinite(r) & (r < 20.0)
        self.assertGreater(ok.sum(), 100)
        grid = np.asarray(m.data, dtype=np.int16).reshape(m.info.height, m.info.width)
        wall = grid == 100
        near_wall = wall.copy()        # a cell within one cell of a wall cell
        for dy in (-1, 0, 1):
            for dx in (-1, 0, 1):
                near_wall |= np.roll(np.roll(wall, dy, axis=0), dx, axis=1)

        def on_walls(mo):
            c, s_ = math.cos(mo[2]), math.sin(mo[2])
            p = np.array([mo[0] + c * ol[0] - s_ * ol[1], mo[1] + s_ * ol[0] + c * ol[1],
                          mo[2] + ol[2]])
            x = p[0] + r[ok] * np.cos(p[2] + a[ok])
            y = p[1] + r[ok] * np.sin(p[2] + a[ok])
            ix = np.floor((x - m.info.origin.position.x) / m.info.resolution).astype(int)
            iy = np.floor((y - m.info.origin.position.y) / m.info.resolution).astype(int)
            inside = (ix >= 1) & (iy >= 1) & (ix < m.info.width - 1) & (iy < m.info.height - 1)
            return int(np.sum(near_wall[iy[inside], ix[inside]]))

        distinct = {tuple(np.round(v, 9)): v for v in samples}.values()
        hits = max(on_walls(mo) for mo in distinct)
        self.assertGreater(hits / ok.sum(), 0.9, f"only {hits}/{ok.sum()} endpoints on walls "
                           f"for the best of {len(distinct)} published map -> odom values")

    def test_relations_of_the_stretch(self):
        rel = np.loadtxt(rospy.get_param("~relations"), ndmin=2)
        self.assertGreater(len(rel), 20)
        # map -> odom holds its value between updates; its last sample can lie a tick
        # before a relation's end (14 ms once, ExtrapolationException): held="odom"
        errs, _ = relation_errors(self.buffer, rel, "map", held="odom")
        rospy.loginfo("online relation error on the stretch: %.3f +- %.3f m",
                      np.mean(errs), np.std(errs))
        # (odometry alone scores 0.018 m here: these relations are short; the check is that
        # the published map -> odom chain gives poses of the right size and sense. That the
        # filter corrects odometry is slam_node_bad_odometry.test's check.)
        self.assertLess(np.mean(errs), 0.1)

    def test_zz_bad_scans_are_rejected_not_fatal(self):
        # each bad scan differs from the bag's geometry in one field only, so that every
        # single check is needed (one scan wrong in beam count, angle_min and range_max at
        # once was caught by any of the three)
        ref = self.scans[0]

        def like_bag(**change):
            m = LaserScan()
            m.header.frame_id = ref.header.frame_id
            m.header.stamp = rospy.Time.now()
            m.angle_min, m.angle_max = ref.angle_min, ref.angle_max
            m.angle_increment, m.range_min = ref.angle_increment, ref.range_min
            m.range_max, m.ranges = ref.range_max, list(ref.ranges)
            for key, value in change.items():
                setattr(m, key, value)
            return m

        bad = [like_bag(ranges=list(ref.ranges) + [1.0]),          # beam count
               like_bag(angle_min=ref.angle_min + 0.01),            # angle_min
               like_bag(angle_increment=ref.angle_increment * 1.01),  # angle_increment
               like_bag(range_max=ref.range_max - 1.0)]             # range_max
        nan_scan = like_bag(ranges=[float("nan")] * len(ref.ranges))  # valid geometry
        time.sleep(0.5)
        for scan in bad + [nan_scan]:
            self.bad_pub.publish(scan)
            time.sleep(0.2)
        rospy.wait_for_service("dynamic_map", timeout=10.0)
        res = rospy.ServiceProxy("dynamic_map", GetMap)()  # still alive and serving
        self.assertGreater(res.map.info.width, 100)
        # the rejected scans are counted on /diagnostics, published on a sim-time timer: the
        # bag's clock has stopped, so the test drives /clock on from there
        clock_pub = rospy.Publisher("/clock", Clock, queue_size=10)
        t = rospy.Time.now()
        self.diagnostics.clear()
        deadline = time.time() + 10.0
        counts = {}
        while time.time() < deadline and counts.get("wrong_beam_geometry", 0) < len(bad):
            t += rospy.Duration(0.1)
            clock_pub.publish(Clock(clock=t))
            for st in list(self.diagnostics):
                counts = {kv.key: int(kv.value) for kv in st.values}
            time.sleep(0.05)
        # exactly one per bad scan; the all-NaN scan has the right geometry: not rejected
        self.assertEqual(counts.get("wrong_beam_geometry", 0), len(bad), counts)


if __name__ == "__main__":
    rostest.rosrun("active_object_search", "slam_node_bag", SlamNodeBagTest, sys.argv)
