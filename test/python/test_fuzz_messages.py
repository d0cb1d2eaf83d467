"""Fuzz suite (issue 17): the message conversions and core entry points the nodes call
on every incoming message, fed random and adversarial messages built from the generated
message classes and passed through serialisation (the values a subscriber receives).

- ``cloud_to_array`` (sensor_msgs/PointCloud2: any fields, datatypes, counts, offsets,
  steps, sizes, byte orders, truncated data) -> (H, W, 3) float32 or ValueError.
- ``image_to_rgb`` (sensor_msgs/Image: any encoding, steps, sizes, truncated data) ->
  (H, W, 3) uint8 or ValueError.
- ``transform_to_matrix`` / ``quaternion_to_matrix`` (NaN, zero, huge quaternions) ->
  a finite rotation or ValueError.
- move_base_server ``pose_msg_to_2d``, low-level ``pose_to_2d``,
  ``transform_msg_to_2d`` (RoomTransition) and ``doorways_from_msg`` (PoseArray) ->
  finite Pose2D or ValueError; doorway ids and bad-pose counts that add up.
- nav_msgs/OccupancyGrid through the move_base_server and low_level_planner paths
  (``GridMap.from_flat``, ``Navigator.set_map``) -> grid of the stated shape or
  ValueError (the nodes' ``bad_map``).
- TopologicalMap service answers -> ``map_from_msg`` (TopologicalMapError, the node's
  ``bad_topological_map``), then ``SearchSession.step`` on every accepted map -> a task
  with a finite pose in a known room, or the end of the search.
- ObjectProbabilityMap answers -> ``ProbabilityGrid3D`` (ValueError, ``bad_service_map``)
  and ``informed_probability`` -> finite probabilities in [0, 1] of the map's shape.
- vision ``postprocess`` on adversarial backend outputs and organized clouds -> finite
  sample points, probabilities in [0, 1], finite high-confidence objects, or ValueError.
- ``detect_doorways`` on adversarial upward clouds and laser points -> finite doorways.
- VisionResult samples -> ``SearchObjectMap.integrate`` (the low-level planner's own
  map) -> the non-finite samples counted, probabilities in [0, 1];
  HighConfidenceObjects -> ``single_image_found``.

Any other exception is a bug. See fuzz_support.py for FUZZ_EXAMPLES / FUZZ_RANDOM.
"""
from __future__ import annotations

import functools
import math
import struct

import numpy as np
import pytest
from geometry_msgs.msg import Point, Pose, PoseArray, Quaternion, Transform, Vector3
from hypothesis import given
from hypothesis import strategies as st
from nav_msgs.msg import OccupancyGrid
from sensor_msgs.msg import Image, PointCloud2, PointField

from fuzz_support import (add_generated_messages, assert_clear_error, f32, f64, finite,
                          float_arrays, fuzz, roundtrip, sint, uint, wire_text)

add_generated_messages()
pytest.importorskip("active_object_search.msg", reason="needs the built workspace "
                    "(run through scripts/ros_env)")
from active_object_search.msg import (DetectionSample, DoorwayMsg,  # noqa: E402
                                      HighConfidenceObjects, RoomMsg, VisionResult)
from active_object_search.srv import (ObjectProbabilityMapResponse,  # noqa: E402
                                      TopologicalMapResponse)

pytestmark = pytest.mark.filterwarnings("ignore::RuntimeWarning")


# ----------------------------------------------------------------- PointCloud2, Image
@st.composite
def clouds(draw) -> PointCloud2:
    msg = PointCloud2()
    h, w = draw(st.integers(0, 5)), draw(st.integers(0, 6))
    if draw(st.booleans()):                       # a well-formed xyz cloud, odd values
        step = draw(st.sampled_from([12, 16, 32]))
        dtype = draw(st.sampled_from([PointField.FLOAT32] * 3 + [PointField.FLOAT64,
                                                                PointField.INT16]))
        size = {PointField.FLOAT32: 4, PointField.FLOAT64: 8, PointField.INT16: 2}[dtype]
        if 3 * size > step:
            step = 3 * size
        msg.fields = [PointField(n, i * size, dtype, 1) for i, n in enumerate("xyz")]
        msg.point_step, msg.row_step = step, step * w + draw(st.sampled_from([0, 0, 4]))
        if dtype == PointField.FLOAT32 and draw(st.booleans()):
            values = draw(st.lists(f32(-5.0, 5.0), min_size=h * msg.row_step // 4,
                                   max_size=h * msg.row_step // 4))
            data = struct.pack("<%df" % len(values), *values)
        else:
            data = draw(st.binary(min_size=h * msg.row_step, max_size=h * msg.row_step))
        cut = draw(st.sampled_from([0, 0, 0, 1, len(data)]))
        msg.data = data[:len(data) - cut]
    else:                                         # anything
        names = draw(st.lists(st.sampled_from(["x", "y", "z", "rgb", ""]) | wire_text(3),
                              max_size=5))
        if draw(st.booleans()):
            names = ["x", "y", "z"] + names
        msg.fields = [PointField(n, draw(st.integers(0, 40) | uint(32)),
                                 draw(st.integers(0, 9) | uint(8)),
                                 draw(st.sampled_from([1, 1, 0, 2]) | uint(32)))
                      for n in names]
        msg.height = draw(st.integers(0, 5) | uint(32))
        msg.width = draw(st.integers(0, 6) | uint(32))
        h, w = msg.height, msg.width
        msg.point_step = draw(st.integers(0, 40) | uint(32))
        msg.row_step = draw(st.integers(0, 300) | uint(32))
        msg.data = draw(st.binary(max_size=1024))
    msg.height, msg.width = h, w
    msg.is_bigendian = draw(st.booleans())
    msg.header.frame_id = draw(wire_text(8))
    return roundtrip(msg)


@fuzz(140)
@given(clouds())
def test_cloud_to_array(msg):
    from active_object_search.perception.msg_conversion import cloud_to_array
    try:
        out = cloud_to_array(msg)
    except ValueError as err:
        assert_clear_error(err)
        return
    assert out.dtype == np.float32 and out.shape == (msg.height, msg.width, 3)


ENCODINGS = ["rgb8", "bgr8", "rgba8", "bgra8", "mono8", "RGB8", "16UC1", "32FC1", "",
             "yuv422", "rgb16"]


@st.composite
def images(draw) -> Image:
    msg = Image()
    msg.encoding = draw(st.sampled_from(ENCODINGS) | wire_text(8))
    ch = {"rgb8": 3, "bgr8": 3, "rgba8": 4, "bgra8": 4, "mono8": 1}.get(
        msg.encoding.lower(), 3)
    if draw(st.booleans()):
        msg.height, msg.width = draw(st.integers(0, 6)), draw(st.integers(0, 6))
        msg.step = msg.width * ch + draw(st.sampled_from([0, 0, 1, 3]))
        n = msg.height * msg.step
        msg.data = draw(st.binary(min_size=n, max_size=n))[:n - draw(st.sampled_from(
            [0, 0, 0, 1]))]
    else:
        msg.height, msg.width = draw(st.integers(0, 6) | uint(32)), \
            draw(st.integers(0, 6) | uint(32))
        msg.step = draw(st.integers(0, 30) | uint(32))
        msg.data = draw(st.binary(max_size=600))
    return roundtrip(msg)


@fuzz(100)
@given(images())
def test_image_to_rgb(msg):
    from active_object_search.perception.msg_conversion import image_to_rgb
    try:
        out = image_to_rgb(msg)
    except ValueError as err:
        assert_clear_error(err)
        return
    assert out.dtype == np.uint8 and out.shape == (msg.height, msg.width, 3)


# ----------------------------------------------------------------- poses, transforms
def poses(values=None) -> st.SearchStrategy:
    v = values or st.one_of(finite(-50.0, 50.0), f64(-50.0, 50.0))
    unit = st.floats(-math.pi, math.pi).map(lambda a: (0.0, 0.0, math.sin(a / 2),
                                                       math.cos(a / 2)))
    quats = st.one_of(unit, st.tuples(v, v, v, v),
                      st.sampled_from([(0.0, 0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0005)]))
    return st.builds(lambda x, y, z, q: Pose(Point(x, y, z), Quaternion(*q)),
                     v, v, v, quats)


@fuzz(100)
@given(poses())
def test_pose_conversions(pose):
    from active_object_search.nodes.move_base_server import pose_msg_to_2d
    from active_object_search.planning.low_level.msg_conversion import pose_to_2d
    pose = roundtrip(pose)
    for convert in (pose_msg_to_2d, pose_to_2d):
        try:
            p = convert(pose)
        except ValueError as err:
            assert_clear_error(err)
            continue
        assert all(math.isfinite(v) for v in (p.x, p.y, p.theta))


@fuzz(100)
@given(poses())
def test_transforms(pose):
    from active_object_search.perception.msg_conversion import transform_to_matrix
    from active_object_search.planning.low_level.msg_conversion import transform_msg_to_2d
    t = Transform(Vector3(pose.position.x, pose.position.y, pose.position.z),
                  pose.orientation)
    try:
        m = transform_to_matrix(t)
    except ValueError as err:
        assert_clear_error(err)
    else:
        r = m[:3, :3]
        assert np.isfinite(r).all() and np.allclose(r @ r.T, np.eye(3), atol=1e-6)
    try:
        p = transform_msg_to_2d(t)
    except ValueError as err:
        assert_clear_error(err)
    else:
        assert all(math.isfinite(v) for v in (p.x, p.y, p.theta))


@fuzz(70)
@given(st.lists(poses(), max_size=8))
def test_doorways_from_msg(door_poses):
    from active_object_search.planning.low_level.msg_conversion import doorways_from_msg
    msg = roundtrip(PoseArray(poses=door_poses))
    doors, bad = doorways_from_msg(msg)
    absent = sum(1 for p in msg.poses if math.isnan(p.position.x) and
                 math.isnan(p.position.y))
    assert set(doors) <= set(range(len(msg.poses)))
    assert len(doors) + bad + absent == len(msg.poses)
    assert all(math.isfinite(v) for d in doors.values() for v in (d.x, d.y, d.theta))


# ----------------------------------------------------------------- OccupancyGrid
@st.composite
def occupancy_grids(draw) -> OccupancyGrid:
    msg = OccupancyGrid()
    msg.header.frame_id = draw(st.sampled_from(["map", "/map", ""]) | wire_text(6))
    w, h = draw(st.integers(0, 12)), draw(st.integers(0, 12))
    if draw(st.integers(0, 4)) == 0:
        w, h = draw(uint(32)), draw(uint(32))
    msg.info.width, msg.info.height = w, h
    msg.info.resolution = draw(st.one_of(st.just(0.05), f32(0.001, 1.0)))
    msg.info.origin = draw(poses())
    n = w * h if w * h <= 200 else draw(st.integers(0, 200))
    n += draw(st.sampled_from([0, 0, 0, -1, 1]))
    msg.data = draw(st.lists(st.integers(-128, 127), min_size=max(n, 0),
                             max_size=max(n, 0)))
    return roundtrip(msg)


@fuzz(80)
@given(occupancy_grids())
def test_occupancy_grid_paths(msg):
    from active_object_search.navigation.grid import GridMap
    from active_object_search.navigation.navigator import NavigationOptions, Navigator
    from active_object_search.nodes.low_level_planner import grid_from_msg
    from active_object_search.nodes.move_base_server import pose_msg_to_2d
    info = msg.info
    try:                                          # move_base_server.on_map
        grid = GridMap.from_flat(msg.data, info.width, info.height, info.resolution,
                                 pose_msg_to_2d(info.origin), msg.header.frame_id or "map")
    except ValueError as err:
        assert_clear_error(err)
    else:
        assert grid.shape == (info.height, info.width)
        assert math.isfinite(grid.resolution) and grid.resolution > 0
        nav = Navigator(NavigationOptions())
        nav.set_map(grid)
        costs = nav.costmap.costs(True)
        assert costs.shape == grid.shape
    try:                                          # low_level_planner.on_map
        grid = grid_from_msg(msg, "map")
    except ValueError as err:
        assert_clear_error(err)
    else:
        assert grid.shape == (info.height, info.width) and grid.data.min() >= -128


# ----------------------------------------------------------------- TopologicalMap
def _pose_msg(draw, door: bool) -> Pose:
    if draw(st.integers(0, 5)) == 0:
        return draw(poses())
    a = draw(st.floats(-math.pi, math.pi))
    return Pose(Point(draw(finite()), draw(finite()), 0.0),
                Quaternion(0.0, 0.0, math.sin(a / 2), math.cos(a / 2)))


@st.composite
def topological_maps(draw) -> TopologicalMapResponse:
    """Mostly consistent maps (so the session gets some), with adversarial values."""
    n = draw(st.integers(1, 5))
    nd = draw(st.integers(0, 5))
    doors = []
    for _ in range(nd):
        r1 = draw(st.integers(0, n - 1))
        r2 = draw(st.integers(-1, n - 1).filter(lambda r: r != r1) | sint(16))
        times = draw(st.lists(st.one_of(st.floats(0.0, 100.0), st.just(-1.0), f32(0, 100)),
                              min_size=nd, max_size=nd) | st.lists(f32(), max_size=6))
        doors.append(DoorwayMsg(room1=r1, room2=r2, door1_pose=_pose_msg(draw, True),
                                door2_pose=_pose_msg(draw, True), traverse_times=times))
    rooms = []
    for i in range(n):
        own = [d for d, door in enumerate(doors) if i in (door.room1, door.room2)]
        listed = draw(st.just(own) | st.lists(sint(16), max_size=4))
        times = draw(st.lists(st.one_of(st.floats(0.0, 100.0), f32(0.0, 100.0)),
                              min_size=len(listed), max_size=len(listed))
                     | st.lists(f32(), max_size=4))
        rooms.append(RoomMsg(
            id=draw(st.just(i) | sint(16)),
            object_probability=draw(st.floats(0.0, 1.0, width=32) | f32(0.0, 1.0)),
            doorways=listed, to_doorway_times=times,
            search_time=draw(st.floats(0.0, 500.0, width=32) | f32(0.0, 500.0)),
            expected_search_time=draw(st.floats(0.0, 500.0, width=32) | f32(0.0, 500.0)),
            explored=draw(st.booleans()), visited=draw(st.booleans()),
            dominant_room_type=draw(st.integers(-1, 59)),
            room_type_probabilities=draw(st.lists(f32(0, 1), max_size=3))))
    resp = TopologicalMapResponse(current_room=draw(st.integers(0, n - 1) | sint(16)),
                                  rooms=rooms, doorways=doors, ok=True, message="")
    return roundtrip(resp)


@fuzz(70)
@given(topological_maps(), st.integers(0, 60), st.sampled_from(["exact", "greedy"]))
def test_topological_map_and_session(resp, object_id, method):
    from active_object_search.core.options import HighLevelPlannerOptions
    from active_object_search.nodes.high_level_planner import map_from_msg
    from active_object_search.planning.high_level.session import Finished, SearchSession
    from active_object_search.planning.high_level.topological_map import (
        TopologicalMapError)
    try:
        topo = map_from_msg(resp)
    except TopologicalMapError as err:
        assert_clear_error(err)
        return
    session = SearchSession(HighLevelPlannerOptions(method=method))
    session.start(object_id)
    step = session.step(topo)
    if isinstance(step, Finished):
        assert step.message
        return
    assert 0 <= step.target_room < topo.n_rooms or step.target_room == -1
    assert all(math.isfinite(v) for v in step.pose)
    assert step.describe()


# ----------------------------------------------------------------- ObjectProbabilityMap
@st.composite
def probability_maps(draw) -> ObjectProbabilityMapResponse:
    resp = ObjectProbabilityMapResponse(ok=True, frame_id="map")
    resp.resolution = draw(st.one_of(st.just(0.1), f32(0.01, 1.0)))
    resp.origin = Point(draw(f64(-2.0, 2.0)), draw(f64(-2.0, 2.0)), draw(f64(-1.0, 1.0)))
    sx, sy, sz = draw(st.integers(0, 6)), draw(st.integers(0, 6)), draw(st.integers(0, 4))
    if draw(st.integers(0, 5)) == 0:
        sx, sy, sz = (draw(st.sampled_from([v, 0, 1]) | uint(32))
                      for v in (sx, sy, sz))
    resp.size_x, resp.size_y, resp.size_z = sx, sy, sz
    n = sx * sy * sz if sx * sy * sz <= 150 else draw(st.integers(0, 150))
    n = max(0, n + draw(st.sampled_from([0, 0, 0, -1, 1])))
    resp.data = draw(st.lists(st.one_of(st.floats(0.0, 1.0, width=32), f32(0.0, 1.0)),
                              min_size=n, max_size=n))
    return roundtrip(resp)


def _own_map(points: np.ndarray):
    from active_object_search.planning.low_level.search_object_map import SearchObjectMap
    own = SearchObjectMap(0.1, 0.01, 0.7, 0.005)
    for _ in range(3):
        own.integrate(points, np.full(len(points), 0.1))
    return own


@fuzz(80)
@given(probability_maps(), float_arrays(st.tuples(st.integers(0, 6), st.just(3)),
                                        finite(-1.5, 1.5)),
       st.integers(1, 4), occupancy_grids())
def test_object_probability_map(resp, own_points, threshold, nav_msg):
    from active_object_search.navigation.grid import GridMap
    from active_object_search.planning.low_level import probability_2d as prob2d
    try:                                          # low_level_planner._service_map
        grid3 = prob2d.ProbabilityGrid3D(
            resp.resolution, np.array([resp.origin.x, resp.origin.y, resp.origin.z]),
            (resp.size_x, resp.size_y, resp.size_z), resp.data)
    except ValueError as err:
        assert_clear_error(err)
        return
    assert np.isfinite(grid3.origin).all() and math.isfinite(grid3.resolution)
    w, h = max(1, min(nav_msg.info.width, 12)), max(1, min(nav_msg.info.height, 12))
    grid = GridMap(np.zeros((h, w), np.int8), 0.05)
    own = _own_map(own_points)
    prob = prob2d.informed_probability(grid3, own, threshold, grid)
    assert prob.shape == grid.shape
    assert np.isfinite(prob).all() and (prob >= 0.0).all() and (prob <= 1.0).all()


# ----------------------------------------------------------------- vision post-processing
BOX_VALUES = st.one_of(f64(-2.0, 10.0), st.sampled_from([1e308, -1e308, 1e300, 3.4e38]))


def _plane(h: int, w: int) -> np.ndarray:
    """An organized cloud of a wall 2 m ahead (so intrinsics fit, boxes hold depth)."""
    u, v = np.meshgrid((np.arange(w) + 0.5 - w / 2) / 4.0,
                       (np.arange(h) + 0.5 - h / 2) / 4.0)
    return np.dstack([2.0 * u, 2.0 * v, np.full((h, w), 2.0)])


def _corrupt(draw, array: np.ndarray, values: st.SearchStrategy, most: int) -> None:
    """A few entries of ``array`` replaced by adversarial ``values`` (in place)."""
    if array.size:
        index = st.tuples(*(st.integers(0, n - 1) for n in array.shape))
        for at, value in draw(st.dictionaries(index, values, max_size=most)).items():
            array[at] = value


@st.composite
def vision_frames(draw):
    """(BackendOutput, organized cloud): mostly a plausible frame (boxes in the image, a
    confident cup, a place distribution, a wall cloud, boxes scaled up or down onto it)
    with a few numbers corrupted; sometimes anything (shapes that do not fit)."""
    from active_object_search.perception.vision_postprocess import BackendOutput
    if draw(st.integers(0, 3)):
        h, w = draw(st.integers(1, 6)), draw(st.integers(1, 8))
        size = (draw(st.integers(1, 2 * w)), draw(st.integers(1, 2 * h)))
        n = draw(st.integers(0, 4))
        x = np.sort(draw(float_arrays((n, 2), st.floats(0.0, size[0]))), axis=1)
        y = np.sort(draw(float_arrays((n, 2), st.floats(0.0, size[1]))), axis=1)
        boxes = np.column_stack([x[:, 0], y[:, 0], x[:, 1], y[:, 1]]).reshape(n, 4)
        _corrupt(draw, boxes, BOX_VALUES, 3)
        probs = np.zeros((n, 80))
        probs[:, 41] = draw(st.sampled_from([0.95, 0.5, 1.0]))     # cup
        _corrupt(draw, probs, st.one_of(st.floats(0.0, 1.0), st.sampled_from(
            [float("nan"), float("inf"), 0.99])), 3)
        place = np.full(5, 0.2)
        _corrupt(draw, place, st.one_of(st.floats(0.0, 1.0), f64(0.0, 1.0)), 2)
        idx = np.array(draw(st.lists(st.integers(-1, 4), min_size=60, max_size=60)))
        cloud = _plane(h, w)
        _corrupt(draw, cloud, f64(0.0, 3.0), 6)
        return BackendOutput(boxes, probs, place, idx, size), cloud
    n = draw(st.integers(0, 4))
    rows, cols = draw(st.sampled_from([(n, 80), (n, 80), (n, 79), (n + 1, 80)]))
    probs = np.zeros((rows, cols))
    _corrupt(draw, probs, st.one_of(st.floats(0.0, 1.0), f64(0.0, 1.0)), 6)
    k = draw(st.integers(0, 8))
    output = BackendOutput(
        draw(float_arrays((n, 4), BOX_VALUES)), probs,
        draw(float_arrays((k,), st.one_of(st.floats(0.0, 1.0), f64(0.0, 1.0)))),
        np.array(draw(st.lists(st.integers(-1, k), min_size=60, max_size=60))),
        draw(st.tuples(st.integers(-1, 24), st.integers(-1, 24))))
    cloud = draw(float_arrays(st.tuples(st.integers(0, 6), st.integers(0, 8),
                                        st.sampled_from([3, 3, 2])), f64(0.0, 3.0)))
    return output, cloud


@fuzz(100)
@given(vision_frames(), st.integers(0, 2 ** 32 - 1))
def test_vision_postprocess(frame, seed):
    output, cloud = frame
    from active_object_search.core import vocab
    from active_object_search.perception.vision_postprocess import (PostprocessOptions,
                                                                    postprocess)
    options = PostprocessOptions(samples=20, min_box_depth_points=1)
    try:
        res = postprocess(output, cloud, vocab.objects().darknet_to_object_id, options,
                          np.random.default_rng(seed))
    except ValueError as err:
        assert_clear_error(err)
        return
    s = len(res.sample_points)
    assert res.sample_points.shape == (s, 3) and np.isfinite(res.sample_points).all()
    assert res.sample_probabilities.shape == (s, 61)
    assert ((res.sample_probabilities >= 0) & (res.sample_probabilities <= 1)).all()
    assert res.room_type_probabilities.shape == (60,)
    assert np.isfinite(res.room_type_probabilities).all()
    total = float(res.room_type_probabilities.sum())
    assert abs(total - 1.0) < 1e-4 or \
        (total == 0.0 and (output.room_type_indices < 0).all())
    hc = len(res.object_positions)
    assert res.object_positions.shape == (hc, 3) and np.isfinite(res.object_positions).all()
    assert len(res.object_types) == hc == len(res.object_confidences)
    assert ((res.object_types >= 0) & (res.object_types < 61)).all()


# ----------------------------------------------------------------- doorway detection
@fuzz(40)
@given(st.one_of(
    float_arrays(st.tuples(st.integers(0, 12), st.integers(0, 12), st.just(3)),
                 st.one_of(st.floats(-3.0, 3.0), st.floats(1.9, 2.1), f64(-3.0, 3.0))),
    float_arrays(st.tuples(st.integers(0, 60), st.just(3)),
                 st.one_of(st.floats(-3.0, 3.0), st.floats(1.9, 2.1), f64(-3.0, 3.0)))),
    float_arrays(st.tuples(st.integers(0, 60), st.just(2)),
                 st.one_of(finite(-3.0, 3.0), f64(-3.0, 3.0))),
    st.sampled_from([0.02, 0.05, 0.1]))
def test_detect_doorways(cloud, laser, resolution):
    from active_object_search.perception.door_detection import (DoorDetectionOptions,
                                                                detect_doorways)
    res = detect_doorways(cloud, laser, DoorDetectionOptions(resolution=resolution))
    assert res.rejected_size + res.rejected_laser + res.rejected_clipped + \
        len(res.doorways) == res.candidates
    for d in res.doorways:
        assert all(math.isfinite(v) for v in (d.x, d.y, d.yaw, d.width, d.depth))


# ----------------------------------------------------------------- low-level planner
@functools.lru_cache(maxsize=None)
def _ranges():
    from active_object_search.core.detection_range import DetectionRanges
    return DetectionRanges.load()


@st.composite
def vision_results(draw) -> VisionResult:
    msg = VisionResult()
    for _ in range(draw(st.integers(0, 12))):
        n = draw(st.sampled_from([61, 61, 61, 0, 60, 62]))
        probs = np.zeros(n)
        _corrupt(draw, probs, st.one_of(st.floats(0.0, 1.0), f32(0.0, 1.0)), 4)
        msg.samples.append(DetectionSample(
            position=Point(draw(f64(-3.0, 3.0)), draw(f64(-3.0, 3.0)), draw(f64(0.0, 3.0))),
            probabilities=probs.tolist()))
    msg.room_type_probabilities = draw(st.lists(f32(0.0, 1.0), max_size=61))
    return roundtrip(msg)


@fuzz(50)
@given(vision_results(), st.integers(0, 60))
def test_search_map_from_vision_result(msg, target):
    """low_level_planner._integrate_vision without tf: the samples' target probability
    and range weight into the search's own map."""
    from active_object_search.planning.low_level.search_object_map import SearchObjectMap
    own = SearchObjectMap(0.1, 0.01, 0.7, 0.005)
    probs = np.array([s.probabilities[target] if len(s.probabilities) == 61 else np.nan
                      for s in msg.samples], dtype=float)
    pts = np.array([[s.position.x, s.position.y, s.position.z] for s in msg.samples],
                   dtype=float).reshape(-1, 3)
    weights = _ranges().weight(target, np.linalg.norm(pts, axis=1))
    bad = own.integrate(pts, probs, weights)
    reach = (np.abs(pts) < 0.1 * (2 ** 20 - 1)).all(axis=1)     # the keys' range
    good = reach & np.isfinite(probs) & np.isfinite(weights)
    assert bad == int((~good).sum())
    assert np.isfinite(own.prob).all() and ((own.prob >= 0) & (own.prob <= 1)).all()
    assert (own.counts >= 0).all() and len(own.keys) <= int(good.sum())
    for centre in own.centres():                 # every voxel holds one of the samples
        assert (np.abs(pts[good] - centre) <= own.resolution).all(axis=1).any()


@fuzz(60)
@given(st.integers(0, 6).flatmap(lambda n: st.tuples(
    st.lists(st.builds(Point, f64(), f64(), f64()), min_size=n, max_size=n + 1),
    st.lists(st.integers(-1, 61) | sint(16), min_size=n, max_size=n + 1),
    st.lists(f32(0.0, 1.0), min_size=max(n - 1, 0), max_size=n)))
    , st.integers(0, 60))
def test_high_confidence_objects(arrays, target):
    from active_object_search.planning.low_level.object_found import single_image_found
    msg = roundtrip(HighConfidenceObjects(positions=arrays[0], object_types=arrays[1],
                                          confidences=arrays[2]))
    pos = np.array([[p.x, p.y, p.z] for p in msg.positions]).reshape(-1, 3)
    i = single_image_found(msg.object_types, msg.confidences, pos, target, 0.9)
    if i is not None:
        assert msg.object_types[i] == target and msg.confidences[i] > 0.9
        assert np.isfinite(pos[i]).all()
