#!/usr/bin/env python3
"""rostest: the fault_injector node alone on fault_injector_scenario.yaml. The check
plays the simulator: raw clock, scan and tf under /sim_raw every 0.1 s of sim time from
1.0 to 9.0 s, and compares what the node publishes with what the scenario gives by hand.
All waiting is on the wall clock (the sim clock is the one under test)."""
import json
import math
import threading
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import TransformStamped
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import LaserScan
from std_msgs.msg import String
from tf2_msgs.msg import TFMessage

STEPS = [round(1.0 + 0.1 * i, 1) for i in range(81)]     # 1.0 .. 9.0 s
WALL_STEP = 0.05                                         # [s] wall time per sim step


def stamp(t):
    return rospy.Time(int(round(t * 10)) // 10, (int(round(t * 10)) % 10) * 100_000_000)


def scan(t):
    msg = LaserScan()
    msg.header.stamp = stamp(t)
    msg.header.frame_id = "laser"
    msg.angle_min, msg.angle_increment, msg.angle_max = -0.45, 0.1, 0.45
    msg.range_min, msg.range_max = 0.02, 4.0
    msg.ranges = [1.0] * 10
    return msg


def tf(t):
    a = TransformStamped()
    a.header.stamp = stamp(t)
    a.header.frame_id, a.child_frame_id = "odom", "base_footprint"
    a.transform.rotation.w = 1.0
    return TFMessage([a])


def shifted(t):
    """The stamp the stack sees for raw time t (clock jump at 8.0 s, 5 s back)."""
    return round(t - 5.0, 1) if t >= 8.0 else t


class FaultInjectorCheck(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.lock = threading.Lock()
        cls.scans, cls.tfs, cls.clocks, cls.events, cls.diags = [], [], [], [], []
        cls.subs = [
            rospy.Subscriber("/scan", LaserScan, cls.on_scan, queue_size=200),
            rospy.Subscriber("/tf", TFMessage, cls.on_tf, queue_size=200),
            rospy.Subscriber("/clock", Clock, cls.on_clock, queue_size=200),
            rospy.Subscriber("/fault_injector/events", String, cls.on_event, queue_size=50),
            rospy.Subscriber("/diagnostics", DiagnosticArray, cls.on_diag, queue_size=50)]
        cls.pub_clock = rospy.Publisher("/sim_raw/clock", Clock, queue_size=50)
        cls.pub_scan = rospy.Publisher("/sim_raw/scan", LaserScan, queue_size=50)
        cls.pub_tf = rospy.Publisher("/sim_raw/tf", TFMessage, queue_size=50)
        cls.clock_wall = {}
        cls.connect()
        cls.play()

    @classmethod
    def on_scan(cls, msg):
        with cls.lock:
            cls.scans.append((round(msg.header.stamp.to_sec(), 1),
                              [i for i, r in enumerate(msg.ranges) if math.isnan(r)]))

    @classmethod
    def on_tf(cls, msg):
        with cls.lock:
            for t in msg.transforms:
                cls.tfs.append((round(t.header.stamp.to_sec(), 1), time.monotonic()))

    @classmethod
    def on_clock(cls, msg):
        with cls.lock:
            cls.clocks.append(round(msg.clock.to_sec(), 2))

    @classmethod
    def on_event(cls, msg):
        with cls.lock:
            cls.events.append(json.loads(msg.data))

    @classmethod
    def on_diag(cls, msg):
        with cls.lock:
            cls.diags.extend(s for s in msg.status if s.name == "fault_injector")

    @classmethod
    def connect(cls):
        """Cycle the raw clock through 0.1 .. 0.9 s (before every fault; a clock going
        back makes the node check its subscriptions again) until the node relays it and
        has subscribed to the raw scan for our /scan subscriber, and every output we
        listen to is connected."""
        deadline = time.monotonic() + 60.0
        k = 0
        while time.monotonic() < deadline:
            cls.pub_clock.publish(Clock(stamp(0.1 * (k % 9 + 1))))
            k += 1
            time.sleep(0.05)
            with cls.lock:
                relayed = bool(cls.clocks)
            if (relayed and all(sub.get_num_connections() > 0 for sub in cls.subs)
                    and cls.pub_scan.get_num_connections() > 0
                    and cls.pub_tf.get_num_connections() > 0):
                time.sleep(0.5)
                with cls.lock:
                    cls.clocks, cls.diags = [], []
                return
        raise AssertionError("fault_injector did not connect within 60 s")

    @classmethod
    def play(cls):
        for t in STEPS:
            cls.clock_wall[t] = time.monotonic()
            cls.pub_clock.publish(Clock(stamp(t)))
            cls.pub_scan.publish(scan(t))
            cls.pub_tf.publish(tf(t))
            time.sleep(WALL_STEP)
        # clock on past the last fault so that the node reports its counts
        for t in [9.5, 10.0, 10.5, 11.0, 11.5, 12.0]:
            cls.pub_clock.publish(Clock(stamp(t)))
            time.sleep(0.2)
        time.sleep(1.0)

    def test_scans(self):
        expected = []
        for t in STEPS:
            if 4.0 <= t < 5.0:
                continue                                  # silence
            expected.append((shifted(t), [3, 4, 5] if 2.0 <= t < 3.0 else []))
        i = expected.index((6.0, []))
        expected[i:i + 3] = expected[i:i + 3][::-1]       # reorder: 6.2 6.1 6.0
        with self.lock:
            got = list(self.scans)
        self.assertEqual(got, expected)

    def test_tf_delayed_in_order_and_nothing_lost(self):
        with self.lock:
            got = list(self.tfs)
        self.assertEqual([s for s, _ in got], [shifted(t) for t in STEPS])
        # held until the raw clock reached stamp + 0.5 s: it can only have come out after
        # the check published the clock of 3.5 s
        arrival = {}
        for s, wall in got:
            arrival.setdefault(s, wall)          # the first 3.0 (raw 8.0 comes as 3.0 too)
        self.assertGreaterEqual(arrival[3.0], self.clock_wall[3.5])
        self.assertLess(arrival[2.9], self.clock_wall[3.0] + 0.5)

    def test_clock_jumps_back_once(self):
        with self.lock:
            got = list(self.clocks)
        back = [(a, b) for a, b in zip(got, got[1:]) if b < a]
        self.assertEqual(back, [(7.9, 3.0)])
        self.assertEqual(got[0], 1.0)

    def test_events_and_diagnostics(self):
        with self.lock:
            events = list(self.events)
            diags = list(self.diags)
        starts = [(e["fault"], e["kind"]) for e in events if e["event"] == "start"]
        self.assertEqual(starts, [(0, "kill_node"), (1, "nan_burst"), (2, "delay"),
                                  (3, "silence"), (4, "reorder"), (5, "clock_jump")])
        kill = [e for e in events if e["kind"] == "kill_node"][0]
        self.assertTrue(kill["driver"])
        self.assertEqual((kill["time"], kill["params"]), (1.5, {"node": "/mapping_node"}))
        self.assertTrue(diags, "no fault_injector status on /diagnostics")
        values = dict((v.key, v.value) for v in diags[-1].values)
        self.assertEqual(values, {
            "scenario": "rostest",
            "faults[0] kill_node": "1",
            "faults[1] nan_burst scan": "10",
            "faults[2] delay tf": "5",
            "faults[3] silence scan": "10",
            "faults[4] reorder scan": "3",
            "faults[5] clock_jump": "1"})
        self.assertTrue(any(d.level == d.WARN for d in diags))


if __name__ == "__main__":
    rospy.init_node("fault_injector_check")
    rostest.rosrun("active_object_search", "fault_injector_check", FaultInjectorCheck)
