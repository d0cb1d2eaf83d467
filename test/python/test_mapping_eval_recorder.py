"""The mapping benchmark's recorder: a short drive in ``home`` written as the bag of the
contract (topics, types, frames, an organized cloud, increasing stamps)."""
import math
import pkgutil

import numpy as np
import pytest

import active_object_search

rosbag = pytest.importorskip("rosbag")
# pytest puts src/ first on sys.path; the generated messages live in the catkin devel
# space (on PYTHONPATH under scripts/ros_env): let the package span both, as catkin's
# generated __init__ does
active_object_search.__path__ = pkgutil.extend_path(active_object_search.__path__,
                                                    "active_object_search")
pytest.importorskip("active_object_search.msg")

from active_object_search.mapping_eval import recorder  # noqa: E402
from active_object_search.mapping_eval.benchmark import record_main  # noqa: E402
from active_object_search.perception.msg_conversion import cloud_to_array  # noqa: E402
from active_object_search.sim.world import load_world  # noqa: E402

TYPES = {
    "/tf": "tf2_msgs/TFMessage",
    "/tf_static": "tf2_msgs/TFMessage",
    "/scan_filtered": "sensor_msgs/LaserScan",
    "/main_camera/depth_registered/points": "sensor_msgs/PointCloud2",
    "/vision/result": "active_object_search/VisionResult",
    "/door_detection/doorways": "geometry_msgs/PoseArray",
}


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    path = tmp_path_factory.mktemp("bag") / "short.bag"
    # 1 s standing at the start, then 2 s on the way to home1's point
    summary = recorder.record_bag(load_world("home"), str(path),
                                  recorder.RecorderOptions(max_time=3.0, spin_rate=0.0))
    with rosbag.Bag(str(path)) as bag:
        info = bag.get_type_and_topic_info().topics
        messages = {}
        for topic, msg, t in bag.read_messages():
            messages.setdefault(topic, []).append((t, msg))
    return summary, info, messages


def test_every_contract_topic_with_its_type(recorded):
    summary, info, messages = recorded
    assert {t: i.msg_type for t, i in info.items()} == TYPES
    assert {t: len(m) for t, m in messages.items()} == summary.messages
    # 3 s: scans at 10 Hz, clouds at 5 Hz (the simulator's first step is at 0.01 s)
    assert len(messages["/scan_filtered"]) == 30
    assert len(messages["/main_camera/depth_registered/points"]) == 15
    assert len(messages["/tf_static"]) == 1


def test_frames_and_static_mounts(recorded):
    _, _, messages = recorded
    (_, static), = messages["/tf_static"]
    tree = {t.child_frame_id: (t.header.frame_id, t.transform.translation)
            for t in static.transforms}
    assert {c: p for c, (p, _) in tree.items()} == {
        "base_link": "base_footprint", "laser": "base_link",
        "main_camera_link": "base_link", "main_camera_optical_frame": "main_camera_link",
        "door_camera_link": "base_link", "door_camera_optical_frame": "door_camera_link"}
    # base_link 0.0102 m up; the laser at 0.15 m above the floor
    assert tree["base_link"][1].z == pytest.approx(0.0102)
    assert tree["laser"][1].z + tree["base_link"][1].z == pytest.approx(0.15)
    for _, m in messages["/tf"]:
        assert [(t.header.frame_id, t.child_frame_id) for t in m.transforms] == \
            [("odom", "base_footprint")]
    assert {m.header.frame_id for _, m in messages["/scan_filtered"]} == {"laser"}
    assert {m.header.frame_id for _, m in messages["/main_camera/depth_registered/points"]} \
        == {"main_camera_optical_frame"}
    assert {m.header.frame_id for _, m in messages["/door_detection/doorways"]} \
        == {"base_footprint"}
    for _, m in messages["/vision/result"]:
        assert m.header.frame_id == "main_camera_optical_frame" and m.odom_frame == "odom"
        assert m.camera_pose_stamp == m.header.stamp


def test_map_frame_is_the_start_pose(recorded):
    # the robot stands for the first second: the odometry is exactly (0, 0, 0) there,
    # so the odom frame at the first scan is the start pose
    _, _, messages = recorded
    first_scan = messages["/scan_filtered"][0][1].header.stamp
    for _, m in messages["/tf"]:
        t = m.transforms[0]
        if t.header.stamp <= first_scan:
            assert (t.transform.translation.x, t.transform.translation.y) == (0.0, 0.0)
            assert t.transform.rotation.w == pytest.approx(1.0)
    # and it moves afterwards (turning toward the first room's point, then driving)
    last = messages["/tf"][-1][1].transforms[0].transform
    assert math.hypot(last.translation.x, last.translation.y) > 0.01
    assert abs(last.rotation.z) > 0.05


def test_organized_cloud_with_nan(recorded):
    _, _, messages = recorded
    _, msg = messages["/main_camera/depth_registered/points"][-1]
    assert (msg.height, msg.width) == (120, 160)
    assert [f.name for f in msg.fields] == ["x", "y", "z"]
    pts = cloud_to_array(msg)
    valid = np.isfinite(pts).all(axis=2)
    assert 0 < valid.sum() < valid.size and not msg.is_dense
    # depth (optical z) within the camera's 0.55-3.5 m where valid
    z = pts[..., 2][valid]
    assert z.min() >= 0.55 - 0.05 and z.max() <= 3.5 + 0.05


def test_filtered_scan_is_trimmed(recorded):
    # 667 beams of 0.36 deg from -119.88 deg; 10 deg cut at each end = floor(10 / 0.36)
    # = 27 beams: 613 left from -119.88 + 27 * 0.36 = -110.16 deg
    _, _, messages = recorded
    _, scan = messages["/scan_filtered"][0]
    assert len(scan.ranges) == 613
    assert math.degrees(scan.angle_min) == pytest.approx(-110.16, abs=1e-4)
    assert math.degrees(scan.angle_max) == pytest.approx(110.16, abs=1e-4)
    # scan 0 is a "set to range_max" scan (every fifth, 6.2): no NaN beams in it
    assert not np.isnan(scan.ranges).any()


def test_stamps_increase_and_tf_covers_every_scan_and_cloud(recorded):
    _, _, messages = recorded
    for topic, msgs in messages.items():
        if topic == "/tf_static":
            continue
        stamps = [(m.transforms[0].header.stamp if topic == "/tf" else m.header.stamp)
                  for _, m in msgs]
        assert all(b > a for a, b in zip(stamps, stamps[1:])), topic
        assert all(t == s for (t, _), s in zip(msgs, stamps)), topic   # bag time = stamp
    tf = {m.transforms[0].header.stamp for _, m in messages["/tf"]}
    for topic in ("/scan_filtered", "/main_camera/depth_registered/points"):
        assert {m.header.stamp for _, m in messages[topic]} <= tf


def test_vision_results_have_the_vocabulary_sizes(recorded):
    summary, _, messages = recorded
    assert messages["/vision/result"]            # the first frame always passes the gate
    for _, m in messages["/vision/result"]:
        assert len(m.room_type_probabilities) == 60
        assert sum(m.room_type_probabilities) == pytest.approx(1.0, abs=1e-4)
        assert len(m.samples) == 1000
        assert {len(s.probabilities) for s in m.samples} == {61}
    assert summary.seen_classes()                # home1 shows labelled things at once


def test_summary_round_trips_through_json(recorded):
    import json
    summary, _, _ = recorded
    back = recorder.RecordSummary.from_json_dict(json.loads(json.dumps(summary.to_json_dict())))
    assert back.seen_pixels == summary.seen_pixels and back.start == summary.start
    assert back.messages == summary.messages and back.truth == summary.truth
    assert summary.camera_surface.any()
    assert np.array_equal(back.camera_surface, summary.camera_surface)


def test_record_script_rejects_a_bad_world(tmp_path, capsys):
    assert record_main(["--world", "nowhere", "--out", str(tmp_path / "x.bag")]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("record_mapping_bag: bad world 'nowhere'")


def test_table_viewpoints_by_hand():
    # main camera at 1.0 m, pitched 7.5 deg down, 45 deg vertical field: the lowest ray
    # is 30 deg down, 25 deg with the margin. Dining table 1.4 x 0.9, top at 0.75 m:
    # gap = max(0.55 + 0.05, 0.25 / tan 25 deg = 0.536) = 0.6 m from its edge
    world = load_world("home")
    rec = recorder.MappingRecorder(world, recorder.RecorderOptions(), lambda *a: None)
    table = world.furniture_named("dining_table")
    v = rec.table_viewpoints(table)
    assert v[0] == pytest.approx([3.3 + 0.7 + 0.6, 1.6])          # east side
    assert v[2] == pytest.approx([3.3, 1.6 + 0.45 + 0.6])         # north side
    half = (math.cos(math.pi / 4) * 1.4 + math.sin(math.pi / 4) * 0.9) / 2
    assert v[1] == pytest.approx(np.array([3.3, 1.6]) + (half + 0.6) / math.sqrt(2))
    # coffee table, top at 0.45 m: 0.55 / tan 25 deg = 1.179 m beyond its 0.55 m half
    coffee = world.furniture_named("coffee_table")
    gap = 0.55 / math.tan(math.radians(25.0))
    assert rec.table_viewpoints(coffee)[0] == pytest.approx([5.8 + 0.55 + gap, 1.75])
    # the tables of each room, nearest the robot (at the start, 3.6, 3.05) first
    assert [f.name for f in rec.room_tables("home1")] == ["dining_table", "coffee_table"]
    assert [f.name for f in rec.room_tables("home2")] == ["desk"]
    assert rec.room_tables("home3") == []


def test_record_topic_sets():
    from active_object_search.evaluation.episode import (RECORD_TOPICS, record_command,
                                                         record_topics)
    # a recorded episode carries everything the mapping benchmark's recorder writes, so
    # that its "mapping" set replays through the mapping node like record_mapping_bag's
    assert set(recorder.TOPICS) <= set(RECORD_TOPICS["mapping"])
    both = record_topics(["mapping", "raw"])
    assert len(both) == len(set(both))                       # each topic once
    assert both[:len(RECORD_TOPICS["mapping"])] == list(RECORD_TOPICS["mapping"])
    small = record_topics(["mapping", "raw"], clouds=False)
    assert "/scan" in small and "/main_camera/depth_registered/points" not in small
    assert "/main_camera/rgb/image_raw" not in small
    assert len(small) == len(both) - 3
    with pytest.raises(ValueError, match="unknown topic set 'clouds'"):
        record_topics(["clouds"])
    cmd = record_command("x.bag", ["/tf"])
    assert cmd[:2] == ["rosbag", "record"] and cmd[-3:] == ["-O", "x.bag", "/tf"]


def test_raw_recording_adds_the_perception_input(tmp_path):
    path = tmp_path / "raw.bag"
    summary = recorder.record_bag(load_world("home"), str(path),
                                  recorder.RecorderOptions(max_time=1.0, spin_rate=0.0,
                                                           raw=True))
    with rosbag.Bag(str(path)) as bag:
        got = {}
        for topic, msg, _ in bag.read_messages(topics=["/scan", "/scan_filtered",
                                                       "/door_camera/depth/points"]):
            got.setdefault(topic, []).append(msg)
    # one raw scan of all 667 beams for each filtered one, at the same stamp
    assert len(got["/scan"]) == len(got["/scan_filtered"]) == 10
    assert [m.header.stamp for m in got["/scan"]] == \
        [m.header.stamp for m in got["/scan_filtered"]]
    assert len(got["/scan"][0].ranges) == 667
    # every door camera frame, gated or not, in the door camera's optical frame
    doors = got["/door_camera/depth/points"]
    assert len(doors) == summary.messages["/door_camera/depth/points"] >= 1
    assert doors[0].header.frame_id == "door_camera_optical_frame"
    assert doors[0].height > 1 and doors[0].width > 1      # organized
