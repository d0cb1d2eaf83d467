"""The second look at a suspected voxel (planning.low_level.confirm): headings, which
voxel is suspected, the turn command, the look's steps (SecondLook). Numbers worked out by hand."""
import math

import numpy as np
import pytest

from active_object_search.planning.low_level.confirm import (ConfirmLook, SecondLook,
                                                             suspect_voxel, turn_command)
from active_object_search.planning.low_level.search_object_map import SearchObjectMap


def test_look_turns_toward_the_voxel_then_either_side():
    look = ConfirmLook.plan((0.0, 0.0), (1.0, 1.0), 0.15, 5, 0.5)
    b = math.pi / 4
    assert look.headings == pytest.approx([b, b + 0.15, b - 0.15, b + 0.3, b - 0.3])
    assert look.target == (1.0, 1.0)
    seen = []
    while look.heading is not None:
        seen.append(look.heading)
        look.advance()
    assert len(seen) == 5


def test_look_facing_the_voxel_already_has_its_first_image():
    # the robot faces 0.05 rad off the bearing: the gate (0.1 rad) would pass no image
    # at the bearing, so the look starts with the side headings, one image fewer
    b = math.atan2(-2.0, -1.0)
    look = ConfirmLook.plan((1.0, 2.0), (0.0, 0.0), 0.15, 5, 0.5, heading=b + 0.05)
    assert look.headings == pytest.approx([b + 0.15, b - 0.15, b + 0.3, b - 0.3])


def test_look_offsets_stay_inside_the_view():
    # 2 x 0.3 = 0.6 would put the voxel outside a 0.5 rad half view: the offsets repeat
    look = ConfirmLook.plan((0.0, 0.0), (1.0, 0.0), 0.3, 5, 0.5)
    assert look.headings == pytest.approx([0.0, 0.3, -0.3, 0.3, -0.3])
    # headings wrap at pi
    look = ConfirmLook.plan((0.0, 0.0), (-1.0, 1e-9), 0.2, 2, 0.5)
    assert look.headings[1] == pytest.approx(math.pi + 0.2 - 2 * math.pi)
    with pytest.raises(ValueError):
        ConfirmLook.plan((0.0, 0.0), (1.0, 0.0), 0.0, 5, 0.5)


def test_suspect_voxel_is_the_most_likely_one_not_looked_at():
    own = SearchObjectMap(0.1, 0.01, 0.7, 0.005)
    # Eq. 5.5 from the prior: sensor 0.7 p + 0.005 (1 - p): p 0.8 -> 0.561, 0.3 -> 0.2135,
    # 0.05 -> 0.03975 (a similar class' share)
    own.integrate(np.array([[1.02, 2.03, 0.91], [0.42, 0.44, 0.75], [3.0, 3.0, 0.5]]),
                  np.array([0.8, 0.3, 0.05]))
    assert sorted(own.prob) == pytest.approx([0.03975, 0.2135, 0.561])
    first, p1 = suspect_voxel(own, 0.15, [])
    assert first == pytest.approx([1.05, 2.05, 0.95]) and p1 == pytest.approx(0.561)
    second, p2 = suspect_voxel(own, 0.15, [tuple(first)])
    assert second == pytest.approx([0.45, 0.45, 0.75]) and p2 == pytest.approx(0.2135)
    # a look at a neighbouring voxel covers it too
    assert suspect_voxel(own, 0.15, [(1.15, 2.05, 0.95)])[0] == pytest.approx(second)
    assert suspect_voxel(own, 0.15, [tuple(first), tuple(second)]) is None
    assert suspect_voxel(own, 0.6, []) is None
    assert suspect_voxel(SearchObjectMap(0.1, 0.01, 0.7, 0.005), 0.15, []) is None
    # with the find's minimum detection: the 0.3 voxel qualifies, a second image of the
    # similar class' 0.05 at the third (0.03975^2 / 0.01 = 0.158 against
    # 0.96025^2 / 0.99 = 0.9314 -> 0.145) does not reach 0.15 and has no 0.2 sample
    assert suspect_voxel(own, 0.15, [tuple(first)], 0.2)[0] == pytest.approx(second)
    assert suspect_voxel(own, 0.15, [tuple(first)], 0.35) is None
    own.integrate(np.array([[3.0, 3.0, 0.5]]), np.array([0.05]))
    assert own.prob.max() == pytest.approx(0.561)
    assert sorted(own.prob)[0] == pytest.approx(0.158 / (0.158 + 0.9314), abs=1e-3)


def test_a_look_covers_the_column_it_aims_at():
    # a detection on a shelf's face: a column of voxels at (0.35, -4.05), z 0.05-0.65,
    # one at (0.55, -4.05) 0.2 m aside and one at (0.95, -4.05) 0.6 m aside
    own = SearchObjectMap(0.1, 0.01, 0.7, 0.005)
    pts = [[0.35, -4.05, z] for z in (0.05, 0.25, 0.45, 0.65)] + \
        [[0.55, -4.05, 0.35], [0.95, -4.05, 0.35]]
    own.integrate(np.array(pts), np.array([0.8, 0.79, 0.78, 0.77, 0.76, 0.75]))
    first, _ = suspect_voxel(own, 0.15, [], cover=0.3)
    assert first == pytest.approx([0.35, -4.05, 0.05])
    # one look at the column's foot covers the column and the voxel 0.2 m aside
    second, _ = suspect_voxel(own, 0.15, [tuple(first)], cover=0.3)
    assert second == pytest.approx([0.95, -4.05, 0.35])
    assert suspect_voxel(own, 0.15, [tuple(first), tuple(second)], cover=0.3) is None
    # without the horizontal cover the look still covers its column and the plane's
    # neighbour voxels (before, a one-voxel cover in 3D looked at the column's next voxel
    # up again: the 30 looks of the R2V home), not the voxel 0.2 m aside
    assert suspect_voxel(own, 0.15, [tuple(first)])[0] == pytest.approx([0.55, -4.05, 0.35])


def test_turn_command():
    assert turn_command(0.0, 0.1, 0.4) == pytest.approx(0.2)
    assert turn_command(0.0, 1.0, 0.4) == pytest.approx(0.4)
    assert turn_command(0.0, -1.0, 0.4) == pytest.approx(-0.4)
    # across pi: 3.1 -> -3.1 is +0.0832 rad
    assert turn_command(3.1, -3.1, 0.4) == pytest.approx(2.0 * (2 * math.pi - 6.2))
    assert turn_command(0.5, 0.52, 0.4) is None


def _room(width_cells=40, height_cells=20):
    """A 2 x 1 m free room at 0.05 m from (0, 0) with a 0.4 x 0.4 m table (not
    accessible) at x 1.0-1.4, y 0.3-0.7."""
    from active_object_search.core.geometry import Pose2D
    from active_object_search.navigation.grid import GridMap
    data = np.zeros((height_cells, width_cells), dtype=np.int16)
    grid = GridMap(data, 0.05, Pose2D(0.0, 0.0, 0.0), "map")
    acc = np.ones(data.shape, dtype=np.uint8)
    acc[6:14, 20:28] = 0
    return grid, acc


def test_approach_point_within_the_full_range_nearest_along_the_path():
    from active_object_search.planning.low_level.confirm import approach_point
    grid, acc = _room()
    rows, cols = np.indices(acc.shape)
    # path length approximated by the straight distance from the robot's cell centre
    robot = (0.125, 0.525)
    xy = grid.cell_to_world(np.stack([rows.ravel(), cols.ravel()], 1)).reshape(
        acc.shape + (2,))
    dist = np.hypot(xy[..., 0] - robot[0], xy[..., 1] - robot[1])
    target = (1.2, 0.5)
    spot = approach_point(grid, acc, dist, robot, target, 0.6, 0.3)
    # within 0.6 m of the target on the robot's row (y 0.525, 0.025 off the target's):
    # x >= 1.2 - sqrt(0.36 - 0.025^2) = 0.6005, the cell centred at 0.625, 0.5 m from the
    # robot; on the next rows the same x is farther from the robot
    assert spot == pytest.approx([0.625, 0.525])
    assert math.hypot(spot[0] - target[0], spot[1] - target[1]) <= 0.6
    # within the range already: look from here
    assert approach_point(grid, acc, dist, (0.7, 0.5), target, 0.6, 0.3) is None
    # nothing reachable within the range (a wall of inaccessible cells around the table
    # out to 0.7 m): the nearest reachable cell beyond the minimum, when 0.2 m closer
    far = acc.copy()
    d_t = np.hypot(xy[..., 0] - target[0], xy[..., 1] - target[1])
    far[d_t < 0.7] = 0
    spot = approach_point(grid, far, dist, robot, target, 0.6, 0.3)
    assert 0.7 <= math.hypot(spot[0] - target[0], spot[1] - target[1]) < 0.75
    # ... but not when that is barely closer than the robot
    assert approach_point(grid, far, dist, (0.35, 0.5), target, 0.6, 0.3) is None
    # only cells off the line the robot sees the target along (y >= 0.8: from the target
    # at least atan2(0.3, -0.575) = 152 deg against the robot's 178.7 deg, over 8 deg):
    # look from here
    side = acc.copy()
    side[xy[..., 1] < 0.8] = 0
    assert approach_point(grid, side, dist, robot, target, 0.6, 0.3) is None
    assert approach_point(grid, side, dist, robot, target, 0.6, 0.3,
                          max_angle=math.radians(40.0)) is not None
    # unreachable cells do not count
    assert approach_point(grid, acc, np.full(acc.shape, np.inf), robot, target, 0.6,
                          0.3) is None


class _Pose:
    def __init__(self, x, y, theta):
        self.x, self.y, self.theta = x, y, theta


def _look(approaching, now=0.0):
    return SecondLook((1.0, 0.0), now, approaching, step=0.15, images=3, half_fov=0.5,
                      turn_rate=0.4, turn_timeout=4.0, image_timeout=4.0,
                      approach_timeout=30.0)


def test_second_look_turns_waits_for_an_image_after_the_stop_then_goes_on():
    look = _look(False)
    # facing +y, the voxel due +x: headings 0, +0.15, -0.15; P turn 2 x -pi/2 capped
    assert look.update(0.0, _Pose(0.0, 0.0, math.pi / 2)) == ("turn", pytest.approx(-0.4))
    assert look.look.headings == pytest.approx([0.0, 0.15, -0.15])
    assert look.update(1.0, _Pose(0.0, 0.0, 0.02)) == ("stop", 0.0)   # within 0.03 rad
    look.image(0.5)                       # taken before the stop: not from here
    assert look.update(2.0, _Pose(0.0, 0.0, 0.02)) == ("wait", 0.0)
    assert look.look.index == 0
    look.image(1.5)
    assert look.update(2.1, _Pose(0.0, 0.0, 0.02)) == ("wait", 0.0)
    assert look.look.index == 1
    # 2 x (0.15 - 0.02) = 0.26 rad/s toward the next heading
    assert look.update(2.2, _Pose(0.0, 0.0, 0.02)) == ("turn", pytest.approx(0.26))
    # not there 4 s after the turn began (2.1 s): look from here
    assert look.update(6.0, _Pose(0.0, 0.0, 0.02))[0] == "turn"
    assert look.update(6.2, _Pose(0.0, 0.0, 0.02)) == ("stop", 0.0)
    # no image within 4 s of the stop: the next heading anyway
    assert look.update(10.1, None) == ("wait", 0.0) and look.look.index == 1
    assert look.update(10.3, None) == ("wait", 0.0) and look.look.index == 2
    # no pose: stand (0 rad/s) until the turn times out
    assert look.update(10.4, None) == ("turn", 0.0)
    assert look.update(14.4, None) == ("stop", 0.0)
    assert look.update(18.5, None) == ("wait", 0.0)
    assert look.update(18.6, None) == ("done", 0.0)
    assert look.update(19.0, None) == ("done", 0.0)


def test_second_look_drives_first_until_the_goal_ends_or_times_out():
    look = _look(True, now=5.0)
    assert look.update(6.0, _Pose(0.0, 0.0, 0.0), driving=True) == ("drive", 0.0)
    assert look.update(35.0, _Pose(0.0, 0.0, 0.0), driving=True) == ("drive", 0.0)
    # 30 s after the drive began: cancel it, then plan the headings
    assert look.update(35.1, _Pose(0.0, 0.0, 0.0), driving=True) == ("cancel", 0.0)
    assert look.update(35.1, None) == ("wait", 0.0)           # no pose to plan from
    # facing the voxel: that image counts, the look is the two side headings
    assert look.update(35.2, _Pose(0.0, 0.0, 0.0)) == ("turn", pytest.approx(0.3))
    assert look.look.headings == pytest.approx([0.15, -0.15])
    ended = _look(True)
    assert ended.update(1.0, _Pose(0.0, 0.0, 0.0), driving=False) == ("cancel", 0.0)
