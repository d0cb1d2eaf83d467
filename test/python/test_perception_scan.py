"""Scan filter and scan costmap (thesis 6.2) on hand-made scans and clouds."""
import math

import numpy as np
import pytest

from active_object_search.perception.scan_costmap import (ScanCostmapOptions, costmap_scan,
                                                          first_hits, obstacle_points)
from active_object_search.perception.scan_filter import ScanFilterOptions, filter_scan

INC = math.radians(1.0)


def test_trim_drops_beams_at_both_ends_and_shifts_angles():
    ranges = np.arange(1.0, 21.0) / 10.0          # 20 beams, all valid, 0.1..2.0
    out = filter_scan(ranges, -math.radians(10), INC, 0.02, 4.0, scan_index=1,
                      options=ScanFilterOptions(trim_deg_each_side=3.0))
    assert out.first_beam == 3
    assert out.ranges.size == 14
    np.testing.assert_allclose(out.ranges, ranges[3:17], rtol=1e-6)
    assert out.angle_min == pytest.approx(-math.radians(7))
    assert out.angle_max == pytest.approx(math.radians(6))


def test_invalid_readings_ignored_except_every_fifth_scan():
    ranges = np.array([1.0, np.nan, np.inf, 0.01, 4.0, 5.0, 2.0])
    opts = ScanFilterOptions(trim_deg_each_side=0.0, max_range_every_nth=5)
    # scan 3: invalid beams (nan, inf, below range_min, at/above range_max) become NaN
    out = filter_scan(ranges, 0.0, INC, 0.02, 4.0, scan_index=3, options=opts)
    np.testing.assert_array_equal(np.isnan(out.ranges),
                                  [False, True, True, True, True, True, False])
    assert out.ignored == 5 and out.set_to_max == 0
    # scans 0, 5, 10: the same beams are set to the maximum range
    for index in (0, 5, 10):
        out = filter_scan(ranges, 0.0, INC, 0.02, 4.0, scan_index=index, options=opts)
        np.testing.assert_allclose(out.ranges, [1.0, 4.0, 4.0, 4.0, 4.0, 4.0, 2.0])
        assert out.set_to_max == 5 and out.ignored == 0


def test_filter_rejects_trim_larger_than_scan_and_bad_increment():
    with pytest.raises(ValueError, match="leaves nothing"):
        filter_scan(np.ones(10), 0.0, INC, 0.0, 4.0, 1, ScanFilterOptions(trim_deg_each_side=5))
    with pytest.raises(ValueError, match="angle_increment"):
        filter_scan(np.ones(10), 0.0, 0.0, 0.0, 4.0, 1, ScanFilterOptions())


def test_obstacle_points_height_band_and_thinning():
    opts = ScanCostmapOptions(floor_margin=0.05, robot_height=1.0, grid_cell=0.1)
    cloud = np.array([[1.01, 0.01, 0.02],    # floor
                      [1.07, 0.03, 0.70],    # obstacle, cell (10, 0)
                      [1.02, 0.02, 0.50],    # same cell, nearer the robot: kept
                      [2.05, 0.0, 1.50],     # above the robot
                      [np.nan, 0, 0.5]])
    xy = obstacle_points(cloud, opts)
    np.testing.assert_allclose(xy, [[1.02, 0.02]])


def test_first_hit_of_a_disc_straight_ahead_and_beside():
    # disc of radius 0.1 at (2, 0): the beam at 0 rad hits at 1.9; the beam at
    # atan(0.05 / 2) passes 0.05 beside the centre: hit at 2 cos a - sqrt(0.01 - (2 sin a)^2)
    a1 = math.atan2(0.05, 2.0)
    inc = a1
    hits = first_hits(-2 * inc, inc, 5, np.array([[2.0, 0.0]]), 0.1)
    assert hits[2] == pytest.approx(1.9)
    rho = math.hypot(2.0, 0.0)
    expect = rho * math.cos(a1) - math.sqrt(0.01 - (rho * math.sin(a1)) ** 2)
    assert hits[3] == pytest.approx(expect)
    assert hits[1] == pytest.approx(expect)
    # beams at +-2 a1 pass rho sin(2 a1) = 0.0999 < 0.1 beside: a grazing hit
    assert np.isfinite(hits[0]) and np.isfinite(hits[4])
    assert np.all(np.isinf(first_hits(math.pi / 2, inc, 3, np.array([[2.0, 0.0]]), 0.1)))


def test_costmap_takes_minimum_of_laser_and_camera():
    # 3 beams at -10, 0, 10 deg; laser sees 3 m, 1 m and nothing; the camera sees a box
    # (as discs) at x = 2 m across y in [-0.5, 0.5]
    inc = math.radians(10)
    ranges = np.array([3.0, 1.0, np.inf])
    ys = np.arange(-0.5, 0.5001, 0.02)
    discs = np.stack([np.full_like(ys, 2.0), ys], axis=1)
    opts = ScanCostmapOptions(point_radius=0.025)
    out, first, changed = costmap_scan(ranges, -inc, inc, 0.02, 4.0, discs, opts)
    # beam at +-10 deg hits the x = 2 row of discs a little before 2 / cos(10 deg)
    assert out[0] == pytest.approx(2.0 / math.cos(inc), abs=0.03)
    assert out[0] < 2.0 / math.cos(inc)
    assert out[1] == pytest.approx(1.0)       # the laser is closer
    assert out[2] == pytest.approx(2.0 / math.cos(inc), abs=0.03)  # no echo -> camera
    assert changed == 2 and first == pytest.approx(-inc)



def test_thinning_keeps_the_edge_point_nearest_the_robot():
    # A desk top's front edge at x = 1.049 m seen from the robot: its face (z 0.71-0.75)
    # in the 0.05 m cell (20, 0), its top behind it in cell (21, 0). The cells' centres
    # (1.025, 0.025), (1.075, 0.025) put the edge 0.024 m nearer the robot than it is, so
    # over a drive the navigation's camera marks crept a map cell towards the robot and
    # closed a 0.55 m passage between a desk and a bed (r2v_00_13_72881aa9_0002). Kept
    # now: each cell's point nearest the robot, (1.049, 0.02) at 1.04919 m (not (1.049,
    # 0.04) at 1.04976 m) and (1.08, 0.02) at 1.08019 m (not (1.095, 0.04) at 1.09573 m).
    opts = ScanCostmapOptions(grid_cell=0.05)
    cloud = np.array([[1.049, 0.04, 0.71], [1.08, 0.02, 0.75], [1.049, 0.02, 0.73],
                      [1.095, 0.04, 0.75]])
    np.testing.assert_allclose(obstacle_points(cloud, opts), [[1.049, 0.02], [1.08, 0.02]])
    # the beam straight at the edge stops point_radius (0.025 m) short of it, where the
    # navigation marks the obstacle point: hypot(1.049, 0.02) - 0.025 + 0.025 = the edge
    beam = math.atan2(0.02, 1.049)
    hit = first_hits(beam, 0.01, 1, obstacle_points(cloud, opts), 0.025)[0]
    assert hit == pytest.approx(math.hypot(1.049, 0.02) - 0.025)
