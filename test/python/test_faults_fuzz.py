"""Property-based tests of the fault injection core (fuzz suite settings,
fuzz_support.py): scenario mappings with one to three fields replaced, deleted or added
give a Scenario or a FaultScenarioError, never another exception; every message fault
on arbitrary scans, clouds, images, odometry and tf gives messages that still serialise
(what the node then publishes), or passes them on counted as not applicable."""
import copy
import io
import math

import genpy
import yaml
from geometry_msgs.msg import TransformStamped
from hypothesis import given
from hypothesis import strategies as st
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Image, LaserScan, PointCloud2, PointField
from tf2_msgs.msg import TFMessage

from fuzz_support import f32, f64, finite, fuzz, odd_text, roundtrip, uint

from active_object_search.faults.injector import FaultInjector
from active_object_search.faults.scenario import (FaultScenarioError, TOPICS,
                                                  scenario_from_dict)

#: every kind once, each with its parameters given
VALID = {"name": "fuzz", "description": "every kind", "faults": [
    {"kind": "nan_burst", "topic": "scan", "start": 1.0, "duration": 5.0, "first": 3,
     "last": 5, "value": "inf", "every": 2},
    {"kind": "nan_burst", "topic": "main_cloud", "start": 1.0, "duration": 5.0,
     "fields": ["x", "z"]},
    {"kind": "empty", "topic": "door_cloud", "start": 2.0, "duration": 1.0},
    {"kind": "truncate", "topic": "main_image", "start": 2.0, "duration": 1.0,
     "fraction": 0.5},
    {"kind": "wrong_size", "topic": "scan", "start": 2.0, "duration": 1.0, "delta": -3,
     "fill": 2.0},
    {"kind": "silence", "topic": "tf", "start": 2.0, "duration": 1.0,
     "child_frames": ["base_footprint"]},
    {"kind": "duplicate", "topic": "odom", "start": 2.0, "duration": 1.0, "copies": 2},
    {"kind": "reorder", "topic": "scan", "start": 2.0, "duration": 1.0, "group": 3},
    {"kind": "delay", "topic": "tf", "start": 2.0, "duration": 1.0, "delay": 0.5},
    {"kind": "odom_jump", "start": 2.0, "duration": 1.0, "dx": 0.1, "dyaw_deg": 5},
    {"kind": "clock_jump", "start": 20.0, "back": 5.0},
    {"kind": "kill_node", "start": 3.0, "node": "/mapping_node"},
    {"kind": "goal_never_succeeds", "start": 3.0, "duration": 2.0},
    {"kind": "preempt_search", "start": 3.0, "resend_after": 1.0},
    {"kind": "unknown_class", "start": 3.0, "object_class": "spork"},
]}

values = st.one_of(st.none(), st.booleans(), st.integers(-3, 30), st.integers(),
                   f64(-5.0, 50.0), odd_text(8), st.sampled_from(
                       ["nan", "inf", "scan", "tf", "clock", "x", "/odom", "empty"]),
                   st.lists(st.integers(0, 3) | odd_text(4), max_size=3),
                   st.dictionaries(odd_text(4), st.integers(), max_size=2))


@st.composite
def scenarios(draw):
    data = copy.deepcopy(VALID)
    for _ in range(draw(st.integers(1, 3))):
        op = draw(st.integers(0, 4))
        if op == 0:                                   # replace the whole top level
            if draw(st.integers(0, 9)) == 0:
                return draw(values)
            continue
        faults = data.get("faults")
        entries = [e for e in (faults if isinstance(faults, list) else [])
                   if isinstance(e, dict)] + [data]
        entry = draw(st.sampled_from(entries))
        if op == 1:                                   # an unknown key
            entry[draw(odd_text(5) | st.integers())] = draw(values)
        elif op == 2 and entry:                       # a key deleted
            del entry[draw(st.sampled_from(sorted(entry, key=repr)))]
        elif entry:                                   # a value replaced
            entry[draw(st.sampled_from(sorted(entry, key=repr)))] = draw(values)
    return data


def encodable(err):
    text = str(err)
    assert text and text.encode("utf-8")


@fuzz(150)
@given(scenarios())
def test_scenario_from_dict(data):
    try:
        s = scenario_from_dict(data, "fuzz.yaml")
    except FaultScenarioError as err:
        encodable(err)
        return
    for f in s.faults:
        assert math.isfinite(f.start) and f.start >= 0
        assert f.duration is None or (math.isfinite(f.duration) and f.duration > 0)
        assert f.topic is None or f.topic in TOPICS
    # a valid scenario drives the injector
    FaultInjector(s).tick(10.0)


@fuzz(20)
@given(scenarios())
def test_scenario_yaml_round_trip(data):
    try:
        text = yaml.safe_dump(data, allow_unicode=True)
    except (yaml.YAMLError, UnicodeEncodeError):
        return
    try:
        back = yaml.safe_load(text)
    except yaml.YAMLError:
        return
    try:
        scenario_from_dict(back, "fuzz.yaml")
    except FaultScenarioError as err:
        encodable(err)


# ---------------------------------------------------------------- messages
def stamp_at(t):
    return genpy.Time.from_sec(t)


@st.composite
def scans(draw, t):
    msg = LaserScan()
    msg.header.stamp = stamp_at(t)
    msg.angle_min, msg.angle_increment = draw(f32()), draw(f32())
    msg.ranges = draw(st.lists(f32(0.0, 5.0), max_size=40))
    msg.intensities = draw(st.lists(f32(), max_size=40))
    return roundtrip(msg)


@st.composite
def clouds(draw, t):
    names = draw(st.lists(st.sampled_from(["x", "y", "z", "rgb", "w"]), max_size=4,
                          unique=True))
    fields = [PointField(n, draw(st.integers(0, 20)), draw(st.integers(0, 9)), 1)
              for n in names]
    msg = PointCloud2(height=draw(uint(32)), width=draw(uint(32)), fields=fields,
                      is_bigendian=draw(st.booleans()), point_step=draw(uint(32)),
                      row_step=draw(uint(32)), data=draw(st.binary(max_size=200)))
    msg.header.stamp = stamp_at(t)
    return roundtrip(msg)


@st.composite
def images(draw, t):
    msg = Image(height=draw(uint(32)), width=draw(uint(32)), encoding="rgb8",
                step=draw(uint(32)), data=draw(st.binary(max_size=100)))
    msg.header.stamp = stamp_at(t)
    return roundtrip(msg)


@st.composite
def odoms(draw, t):
    msg = Odometry()
    msg.header.stamp = stamp_at(t)
    p, q = msg.pose.pose.position, msg.pose.pose.orientation
    p.x, p.y, q.z, q.w = draw(f64()), draw(f64()), draw(f64()), draw(f64())
    return roundtrip(msg)


@st.composite
def tfs(draw, t):
    out = []
    for child in draw(st.lists(st.sampled_from(["base_footprint", "odom", "laser"]),
                               max_size=3)):
        a = TransformStamped()
        a.header.stamp = stamp_at(t) if draw(st.booleans()) else genpy.Time(0)
        a.header.frame_id = draw(st.sampled_from(["odom", "map", "/odom"]))
        a.child_frame_id = child
        a.transform.translation.x = draw(f64())
        a.transform.rotation.w = draw(f64())
        out.append(a)
    return roundtrip(TFMessage(out))


MAKERS = {"scan": scans, "main_cloud": clouds, "door_cloud": clouds,
          "main_image": images, "odom": odoms, "tf": tfs}


def heavy_scenario():
    """Every message kind on every topic it applies to, all in [1, 30)."""
    faults = []
    for topic in ("scan", "main_cloud", "door_cloud", "main_image", "odom", "tf"):
        payload = TOPICS[topic].payload
        if payload in ("scan", "cloud"):
            faults.append({"kind": "nan_burst", "topic": topic, "start": 1.0,
                           "duration": 29.0, "first": 1, "last": 7, "every": 2})
        if payload:
            faults.append({"kind": "wrong_size", "topic": topic, "start": 1.0,
                           "duration": 29.0, "delta": 5, "every": 3})
            faults.append({"kind": "truncate", "topic": topic, "start": 1.0,
                           "duration": 29.0, "count": 7, "every": 2})
            faults.append({"kind": "empty", "topic": topic, "start": 1.0,
                           "duration": 29.0, "every": 5})
        faults.append({"kind": "duplicate", "topic": topic, "start": 1.0,
                       "duration": 29.0, "every": 4})
        faults.append({"kind": "reorder", "topic": topic, "start": 1.0,
                       "duration": 29.0, "group": 2})
        faults.append({"kind": "delay", "topic": topic, "start": 5.0, "duration": 5.0,
                       "delay": 0.3})
        faults.append({"kind": "silence", "topic": topic, "start": 12.0,
                       "duration": 1.0})
    faults.append({"kind": "odom_jump", "start": 1.0, "dx": 1.0, "dyaw_deg": 45})
    faults.append({"kind": "clock_jump", "start": 15.0, "back": 14.5})
    return scenario_from_dict({"faults": faults}, "heavy.yaml")


HEAVY = heavy_scenario()


def serialises(msg):
    msg.serialize(io.BytesIO())


@fuzz(50)
@given(st.data())
def test_every_message_fault_gives_messages_that_serialise(data):
    inj = FaultInjector(HEAVY)
    times = data.draw(st.lists(st.floats(0.5, 31.0), min_size=1, max_size=12))
    for t in sorted(times):
        topic = data.draw(st.sampled_from(sorted(MAKERS)))
        msg = data.draw(MAKERS[topic](t))
        for top, out in inj.tick(t):
            serialises(out)
        for out in inj.feed(topic, msg):
            assert type(out) is type(msg)
            serialises(out)
        for out in inj.feed("clock", Clock(stamp_at(t)), t):
            serialises(out)
    for top, out in inj.tick(100.0):
        serialises(out)
    assert all(n >= 0 for n in inj.counts().values())


@fuzz(60)
@given(st.data())
def test_each_mangle_function_gives_a_message_that_serialises(data):
    from active_object_search.faults import mangle
    t = 2.0
    value = data.draw(st.sampled_from([math.nan, math.inf, -math.inf]))
    first = data.draw(st.integers(0, 50))
    last = data.draw(st.none() | st.integers(first, 60))
    delta = data.draw(st.integers(-2 ** 33, 2 ** 33).filter(bool) | st.integers(-5, 5)
                      .filter(bool))
    fraction = data.draw(st.floats(0.0, 0.999))
    count = data.draw(st.integers(0, 2 ** 40))
    scan = data.draw(scans(t))
    for out in (mangle.scan_nonfinite(scan, first, last, value), mangle.scan_empty(scan),
                mangle.scan_truncate(scan, fraction), mangle.scan_truncate(scan, None, count),
                mangle.scan_wrong_size(scan, max(-100, min(100, delta)), 1.0),
                mangle.shift_stamps(scan, 1.5)):
        serialises(out)
    cloud = data.draw(clouds(t))
    outs = [mangle.cloud_empty(cloud), mangle.bytes_truncate(cloud, fraction),
            mangle.bytes_truncate(cloud, None, count), mangle.cloud_wrong_size(cloud, delta)]
    try:
        outs.append(mangle.cloud_nonfinite(cloud, first, last, value,
                                           [f.name for f in cloud.fields][:2] or ["x"]))
    except ValueError as err:
        encodable(err)
    for out in outs:
        serialises(out)
    image = data.draw(images(t))
    for out in (mangle.image_empty(image), mangle.bytes_truncate(image, fraction),
                mangle.image_wrong_size(image, delta)):
        serialises(out)
    # a jump as a validated scenario gives it (|dx|, |dy| <= 100 m, |dyaw| <= 360 deg)
    jump = (data.draw(finite(-100, 100)), data.draw(finite(-100, 100)),
            math.radians(data.draw(finite(-360, 360))))
    serialises(mangle.odometry_jump(data.draw(odoms(t)), *jump))
    serialises(mangle.tf_jump(data.draw(tfs(t)), "odom", "base_footprint", *jump)[0])
    serialises(mangle.shift_stamps(data.draw(tfs(t)), data.draw(st.floats(0.0, 1e6))))
