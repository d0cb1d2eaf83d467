"""The scenario as a state machine (faults/injector.py): which messages come out, in
which order and when, against sequences worked out by hand."""
import math

import genpy
from geometry_msgs.msg import TransformStamped
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import LaserScan, PointCloud2
from tf2_msgs.msg import TFMessage

from active_object_search.faults.injector import FaultInjector
from active_object_search.faults.scenario import scenario_from_dict


def injector(*faults):
    return FaultInjector(scenario_from_dict({"name": "t", "faults": list(faults)}, "t.yaml"))


def scan(t, n=10):
    msg = LaserScan()
    msg.header.stamp = genpy.Time.from_sec(t)
    msg.ranges = [1.0] * n
    return msg


def stamps(msgs):
    return [round(m.header.stamp.to_sec(), 3) for m in msgs]


def run(inj, topic, times, clock_first=True):
    """Feed one message per time (ticking the raw clock to it first); all output."""
    out = []
    for t in times:
        if clock_first:
            out.extend(m for top, m in inj.tick(t) if top == topic)
        out.extend(inj.feed(topic, scan(t)))
    return out


TIMES = [round(1.0 + 0.1 * i, 1) for i in range(30)]        # 1.0 .. 3.9 s, 10 Hz


def test_no_fault_passes_everything_unchanged():
    inj = injector()
    msg = scan(1.0)
    assert inj.feed("scan", msg) == [msg]
    assert inj.feed("scan", msg)[0] is msg
    assert inj.counts() == {}


def test_silence_drops_exactly_the_messages_inside_the_window():
    inj = injector({"kind": "silence", "topic": "scan", "start": 1.5, "duration": 1.0})
    out = run(inj, "scan", TIMES)
    assert stamps(out) == [1.0, 1.1, 1.2, 1.3, 1.4] + [round(2.5 + 0.1 * i, 1)
                                                       for i in range(15)]
    assert inj.counts() == {"faults[0] silence scan": 10}      # 1.5 .. 2.4


def test_silence_of_one_tf_child_frame_keeps_the_others():
    inj = injector({"kind": "silence", "topic": "tf", "start": 2.0, "duration": 1.0,
                    "child_frames": ["base_footprint"]})

    def tf(t):
        a, b = TransformStamped(), TransformStamped()
        a.header.stamp = b.header.stamp = genpy.Time.from_sec(t)
        a.child_frame_id, b.child_frame_id = "base_footprint", "odom"
        return TFMessage([a, b])

    out = inj.feed("tf", tf(1.0))
    assert [t.child_frame_id for t in out[0].transforms] == ["base_footprint", "odom"]
    out = inj.feed("tf", tf(2.5))
    assert [t.child_frame_id for t in out[0].transforms] == ["odom"]
    only = tf(2.6)
    only.transforms = only.transforms[:1]
    assert inj.feed("tf", only) == []
    assert inj.counts()["faults[0] silence tf"] == 2


def test_nan_burst_every_second_message_in_the_window():
    inj = injector({"kind": "nan_burst", "topic": "scan", "start": 2.0, "duration": 0.5,
                    "first": 3, "last": 5, "every": 2})
    out = run(inj, "scan", TIMES)
    hit = [round(m.header.stamp.to_sec(), 1) for m in out
           if any(math.isnan(r) for r in m.ranges)]
    assert hit == [2.0, 2.2, 2.4]
    assert all([i for i, r in enumerate(m.ranges) if math.isnan(r)] == [3, 4, 5]
               for m in out if m.header.stamp.to_sec() in (2.0, 2.2, 2.4))
    assert inj.counts() == {"faults[0] nan_burst scan": 3}


def test_out_of_order_delivery_reverses_each_group():
    inj = injector({"kind": "reorder", "topic": "scan", "start": 1.2, "duration": 0.7,
                    "group": 3})
    out = run(inj, "scan", TIMES[:12])
    # in the window: 1.2 .. 1.8 (7 messages): groups (1.2 1.3 1.4), (1.5 1.6 1.7), (1.8)
    assert stamps(out) == [1.0, 1.1, 1.4, 1.3, 1.2, 1.7, 1.6, 1.5, 1.8, 1.9, 2.0, 2.1]
    assert inj.counts() == {"faults[0] reorder scan": 6}   # a group of one is in order


def test_out_of_order_last_group_released_by_the_clock_at_the_window_end():
    inj = injector({"kind": "reorder", "topic": "scan", "start": 1.0, "duration": 0.25,
                    "group": 5})
    out = run(inj, "scan", [1.0, 1.1, 1.2])
    assert out == []
    released = inj.tick(1.25)
    assert [t for t, _ in released] == ["scan"] * 3
    assert stamps([m for _, m in released]) == [1.2, 1.1, 1.0]


def test_duplicate_delivers_each_message_copies_plus_one_times():
    inj = injector({"kind": "duplicate", "topic": "scan", "start": 1.1, "duration": 0.2,
                    "copies": 2})
    assert stamps(run(inj, "scan", TIMES[:4])) == [1.0, 1.1, 1.1, 1.1, 1.2, 1.2, 1.2, 1.3]
    assert inj.counts() == {"faults[0] duplicate scan": 2}


def test_delay_holds_until_the_clock_and_keeps_the_order():
    inj = injector({"kind": "delay", "topic": "scan", "start": 1.1, "duration": 0.2,
                    "delay": 0.35})
    got = []
    for t in [1.0, 1.1, 1.2, 1.3, 1.4, 1.5, 1.6, 1.7]:
        got.append((t, stamps([m for _, m in inj.tick(t)] + inj.feed("scan", scan(t)))))
    # 1.1 held to 1.45, 1.2 to 1.55; 1.3, 1.4 and 1.5 come after the window but queue
    # behind 1.2 (released with it at the 1.6 tick); from 1.6 on straight through
    assert got == [(1.0, [1.0]), (1.1, []), (1.2, []), (1.3, []), (1.4, []),
                   (1.5, [1.1]), (1.6, [1.2, 1.3, 1.4, 1.5, 1.6]), (1.7, [1.7])]
    assert inj.counts() == {"faults[0] delay scan": 2}


def test_two_faults_on_one_topic_apply_in_file_order():
    inj = injector({"kind": "duplicate", "topic": "scan", "start": 1.0, "duration": 1.0},
                   {"kind": "nan_burst", "topic": "scan", "start": 1.0, "duration": 1.0,
                    "first": 0, "last": 0, "every": 2})
    out = inj.feed("scan", scan(1.0))
    assert len(out) == 2 and math.isnan(out[0].ranges[0]) and out[1].ranges[0] == 1.0


def test_clock_jump_moves_the_clock_and_stamps_back_from_its_start():
    inj = injector({"kind": "clock_jump", "start": 2.0, "back": 1.5})
    clocks = []
    for t in [1.9, 1.99, 2.0, 2.01]:
        inj.tick(t)
        clocks.extend(round(m.clock.to_sec(), 3)
                      for m in inj.feed("clock", Clock(genpy.Time.from_sec(t)), t))
    assert clocks == [1.9, 1.99, 0.5, 0.51]
    assert stamps(inj.feed("scan", scan(1.9)) + inj.feed("scan", scan(2.1))) == [1.9, 0.6]
    assert inj.time_shift(5.0) == 1.5 and inj.time_shift(1.0) == 0.0
    assert inj.counts() == {"faults[0] clock_jump": 1}


def test_silence_on_the_clock_stops_it():
    inj = injector({"kind": "silence", "topic": "clock", "start": 2.0, "duration": 0.02})
    out = []
    for t in [1.99, 2.0, 2.01, 2.02]:
        inj.tick(t)
        out.extend(round(m.clock.to_sec(), 2)
                   for m in inj.feed("clock", Clock(genpy.Time.from_sec(t)), t))
    assert out == [1.99, 2.02]


def test_odom_jump_moves_odom_and_its_tf_inside_the_window():
    inj = injector({"kind": "odom_jump", "start": 2.0, "duration": 1.0, "dx": 0.5,
                    "dyaw_deg": 90})

    def odom(t):
        m = Odometry()
        m.header.stamp = genpy.Time.from_sec(t)
        m.pose.pose.position.x = 1.0
        m.pose.pose.orientation.w = 1.0
        return m

    def tf(t):
        a = TransformStamped()
        a.header.stamp = genpy.Time.from_sec(t)
        a.header.frame_id, a.child_frame_id = "odom", "base_footprint"
        a.transform.translation.x = 1.0
        a.transform.rotation.w = 1.0
        return TFMessage([a])

    assert inj.feed("odom", odom(1.9))[0].pose.pose.position.x == 1.0
    p = inj.feed("odom", odom(2.0))[0].pose.pose.position
    assert (round(p.x, 12), round(p.y, 12)) == (0.5, 1.0)
    tr = inj.feed("tf", tf(2.5))[0].transforms[0].transform.translation
    assert (round(tr.x, 12), round(tr.y, 12)) == (0.5, 1.0)
    assert inj.feed("odom", odom(3.0))[0].pose.pose.position.x == 1.0
    assert inj.counts() == {"faults[0] odom_jump": 2}


def test_a_fault_that_does_not_apply_is_counted_apart_and_passes_the_message():
    inj = injector({"kind": "nan_burst", "topic": "main_cloud", "start": 0, "duration": 9,
                    "fields": ["rgb"]})
    msg = PointCloud2(height=1, width=1, point_step=4, row_step=4, data=b"\0" * 4)
    msg.header.stamp = genpy.Time(1)
    assert inj.feed("main_cloud", msg) == [msg]
    assert inj.counts() == {"faults[0] nan_burst main_cloud": 0,
                            "faults[0] nan_burst main_cloud (not applicable)": 1}


def test_events_for_each_start_and_end_and_driver_actions_counted():
    inj = injector({"kind": "kill_node", "start": 2.0, "node": "/mapping_node"},
                   {"kind": "silence", "topic": "scan", "start": 1.0, "duration": 2.0})
    inj.tick(0.5)
    assert inj.pop_events() == []
    inj.tick(2.0)
    ev = inj.pop_events()
    assert [(e["fault"], e["kind"], e["event"], e["time"]) for e in ev] == [
        (0, "kill_node", "start", 2.0), (1, "silence", "start", 1.0)]
    assert ev[0]["driver"] and ev[0]["params"] == {"node": "/mapping_node"}
    inj.tick(3.5)
    assert [(e["fault"], e["event"]) for e in inj.pop_events()] == [(1, "end")]
    inj.tick(4.0)
    assert inj.pop_events() == []
    assert inj.counts()["faults[0] kill_node"] == 1


def test_the_node_drops_a_relay_onto_a_topic_closed_by_shutdown(monkeypatch):
    """roslaunch stopping the stack closes the injector's topics while relay callbacks
    still run: those publishes end quietly instead of a traceback per topic (seen at the
    end of a fault_benchmark clock_jump run); before shutdown the error stands."""
    import pytest
    import rospy
    from active_object_search.nodes.fault_injector import FaultInjectorNode

    class Closed:
        def publish(self, msg):
            raise rospy.ROSException("publish() to a closed topic")

    node = FaultInjectorNode.__new__(FaultInjectorNode)
    node.pubs = {"clock": Closed()}
    monkeypatch.setattr(rospy, "is_shutdown", lambda: True)
    node._publish([("clock", Clock())])
    monkeypatch.setattr(rospy, "is_shutdown", lambda: False)
    with pytest.raises(rospy.ROSException):
        node._publish([("clock", Clock())])
