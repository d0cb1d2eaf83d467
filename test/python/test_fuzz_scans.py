"""Fuzz suite (issue 17): laser scans as the scan_filter, scan_costmap, move_base_server
and door_detection nodes receive them.

Each test feeds random and adversarial scans (NaN/inf/huge/denormal ranges, angles,
increments and range limits, empty and odd-length scans, mismatched intensities, camera
discs far away or at the sensor) and asserts that the call either returns a well-formed
result or raises ValueError with a message (what the nodes count as a dropped
``bad_scan``); any other exception is a bug.

- ``filter_scan`` + ``filtered_scan_message`` (scan_filter node, from a deserialised
  sensor_msgs/LaserScan): kept beams, finite angles, counts that add up, a message
  that serialises.
- ``costmap_scan`` + ``obstacle_points`` + ``first_hits`` (scan_costmap node): beam
  count, finite first angle, no NaN where the LIDAR had none, shortened count.
- ``scan_endpoints`` and ``camera_beams`` (move_base_server): shapes, NaN count, mask
  length; never an exception (no error is documented).
- ``scan_points`` (door_detection node): finite points of the valid beams.

See fuzz_support.py for the settings and FUZZ_EXAMPLES / FUZZ_RANDOM.
"""
from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from sensor_msgs.msg import LaserScan

from fuzz_support import assert_clear_error, f32, f64, float_arrays, fuzz, roundtrip
from active_object_search.core.geometry import Pose2D
from active_object_search.navigation.scan import camera_beams, scan_endpoints
from active_object_search.perception.msg_conversion import filtered_scan_message
from active_object_search.perception.scan_costmap import (ScanCostmapOptions, costmap_scan,
                                                          first_hits, obstacle_points)
from active_object_search.perception.scan_filter import (ScanFilterOptions, filter_scan,
                                                         scan_points)

pytestmark = pytest.mark.filterwarnings("ignore::RuntimeWarning")

ranges_f32 = st.lists(f32(0.0, 6.0), max_size=300)
increments = st.one_of(st.floats(0.001, 0.05), f32(-0.1, 0.1), f64(-0.1, 0.1))


@st.composite
def laser_scans(draw) -> LaserScan:
    """A sensor_msgs/LaserScan as deserialised: float32 fields, any lengths."""
    msg = LaserScan()
    msg.header.frame_id = "laser"
    msg.angle_min = draw(f32(-3.2, 3.2))
    msg.angle_increment = draw(st.one_of(f32(0.001, 0.05), f32(-0.1, 0.1)))
    msg.angle_max = draw(f32(-3.2, 3.2))
    msg.time_increment = draw(f32())
    msg.scan_time = draw(f32())
    msg.range_min = draw(st.one_of(st.just(0.02), f32(0.0, 1.0)))
    msg.range_max = draw(st.one_of(st.just(4.0), f32(0.0, 30.0)))
    msg.ranges = draw(ranges_f32)
    msg.intensities = draw(st.one_of(st.just([]), st.lists(f32(), max_size=310)))
    return roundtrip(msg)


scan_filter_options = st.builds(ScanFilterOptions,
                                trim_deg_each_side=st.floats(0.0, 179.0),
                                max_range_every_nth=st.integers(0, 7))


@fuzz(140)
@given(laser_scans(), st.integers(0, 2 ** 63 - 1), scan_filter_options)
def test_scan_filter_node_path(msg, index, options):
    try:
        out = filter_scan(msg.ranges, msg.angle_min, msg.angle_increment, msg.range_min,
                          msg.range_max, index, options)
    except ValueError as err:
        assert_clear_error(err)
        return
    n = len(msg.ranges)
    k = out.first_beam
    assert out.ranges.dtype == np.float32 and out.ranges.shape == (n - 2 * k,)
    assert 0 <= k and n - 2 * k >= 1
    assert math.isfinite(out.angle_min) and math.isfinite(out.angle_max)
    valid = int(np.isfinite(out.ranges).sum()) - out.set_to_max
    assert valid >= 0 and out.set_to_max >= 0 and out.ignored >= 0
    assert valid + out.set_to_max + out.ignored == out.ranges.size
    res = filtered_scan_message(msg, out)
    assert len(res.ranges) == out.ranges.size
    assert len(res.intensities) in (0, out.ranges.size)
    roundtrip(res)                       # what the node publishes serialises


@fuzz(70)
@given(float_arrays(st.tuples(st.integers(0, 200)), f64(0.0, 6.0)), f64(-3.2, 3.2),
       increments, f64(0.0, 1.0), f64(0.0, 30.0), st.integers(0, 100), scan_filter_options)
def test_filter_scan_core(ranges, angle_min, inc, rmin, rmax, index, options):
    try:
        out = filter_scan(ranges, angle_min, inc, rmin, rmax, index, options)
    except ValueError as err:
        assert_clear_error(err)
        return
    assert out.ranges.shape == (ranges.size - 2 * out.first_beam,)
    assert math.isfinite(out.angle_min) and math.isfinite(out.angle_max)


discs = float_arrays(st.tuples(st.integers(0, 30), st.just(2)),
                     st.one_of(st.floats(-4.0, 4.0), f64(-4.0, 4.0)))
costmap_options = st.builds(ScanCostmapOptions,
                            point_radius=st.floats(0.001, 0.5),
                            grid_cell=st.floats(0.005, 0.5),
                            trim_deg_each_side=st.one_of(st.just(0.0),
                                                         st.floats(0.0, 179.0)))


@fuzz(140)
@given(laser_scans(), discs, costmap_options)
def test_scan_costmap_node_path(msg, xy, options):
    try:
        ranges, first, shortened = costmap_scan(msg.ranges, msg.angle_min,
                                                msg.angle_increment, msg.range_min,
                                                msg.range_max, xy, options)
    except ValueError as err:
        assert_clear_error(err)
        return
    raw = np.asarray(msg.ranges, dtype=float)
    k = (raw.size - ranges.size) // 2
    assert ranges.dtype == np.float32 and raw.size - ranges.size == 2 * k and k >= 0
    assert math.isfinite(first)
    assert 0 <= shortened <= ranges.size
    kept = raw[k:raw.size - k].astype(np.float32)
    assert not (np.isnan(ranges) & ~np.isnan(kept)).any(), "NaN beams the LIDAR had not"
    out = LaserScan(ranges=ranges.tolist(), angle_min=first,
                    angle_max=first + (len(ranges) - 1) * msg.angle_increment,
                    angle_increment=msg.angle_increment)
    roundtrip(out)


@fuzz(70)
@given(float_arrays(st.tuples(st.integers(0, 80), st.just(3)),
                    st.one_of(st.floats(-5.0, 5.0), f64(-5.0, 5.0))),
       costmap_options)
def test_obstacle_points(points, options):
    xy = obstacle_points(points, options)
    assert xy.ndim == 2 and xy.shape[1] == 2 and len(xy) <= len(points)
    assert np.isfinite(xy).all()


@fuzz(100)
@given(f64(-3.2, 3.2), increments, st.integers(0, 300), discs, st.floats(0.001, 0.5))
def test_first_hits(angle_min, inc, count, xy, radius):
    try:
        out = first_hits(angle_min, inc, count, xy, radius)
    except ValueError as err:
        assert_clear_error(err)
        return
    assert out.shape == (count,)
    assert not np.isnan(out).any() and (out >= 0.0).all()


@fuzz(80)
@given(laser_scans(), st.floats(-50.0, 50.0), st.floats(-50.0, 50.0),
       st.floats(-math.pi, math.pi), st.floats(0.1, 10.0))
def test_move_base_scan_endpoints(msg, x, y, theta, no_return):
    ends, hit, nan = scan_endpoints(msg.ranges, msg.angle_min, msg.angle_increment,
                                    msg.range_min, msg.range_max, Pose2D(x, y, theta),
                                    no_return)
    raw = np.asarray(msg.ranges, dtype=float)
    assert nan == int(np.isnan(raw).sum())
    assert ends.shape == (raw.size - nan, 2) and hit.shape == (raw.size - nan,)
    assert hit.dtype == bool


@fuzz(80)
@given(laser_scans(), laser_scans(), st.one_of(st.just(1e-3), f64(0.0, 1.0)))
def test_move_base_camera_beams(costmap_msg, raw_msg, tolerance):
    mask = camera_beams(costmap_msg.ranges, costmap_msg.angle_min, raw_msg.ranges,
                        raw_msg.angle_min, costmap_msg.angle_increment, tolerance)
    assert mask.dtype == bool and mask.shape == (len(costmap_msg.ranges),)
    assert not (mask & np.isnan(np.asarray(costmap_msg.ranges, dtype=float))).any()


@fuzz(70)
@given(float_arrays(st.tuples(st.integers(0, 200)), f64(0.0, 6.0)), f64(-3.2, 3.2),
       increments, f64(0.0, 1.0), f64(0.0, 30.0))
def test_door_detection_scan_points(ranges, angle_min, inc, rmin, rmax):
    xy, idx = scan_points(ranges, angle_min, inc, rmin, rmax)
    assert xy.shape == (len(idx), 2) and idx.ndim == 1
    assert (np.diff(idx) > 0).all() and ((idx >= 0) & (idx < ranges.size)).all()
