"""Low-level planner cores on hand-made grids: accessibility and frontiers (figure 6.11,
6.12), border and direction maps (figures 5.18, 5.20, 6.13), doorway goals and their
Eq. 5.16 re-expression, the peek turn."""
import math

import numpy as np
import pytest

from active_object_search.core.geometry import Pose2D, wrap_angle
from active_object_search.navigation.grid import GridMap
from active_object_search.planning.low_level import accessibility as A
from active_object_search.planning.low_level import frontiers as F
from active_object_search.planning.low_level import search_maps as S
from active_object_search.planning.low_level.doorway import (DoorwayState, DoorwayTask,
                                                             goal_changed, no_goal_report)
from active_object_search.planning.low_level.peek import PeekTask

RES = 0.1


def corridor_map():
    """12 x 22 cells at 0.1 m: walls on row 0, row 11 and column 0 (columns 0..15), free
    rows 1..10 x columns 1..15, unknown from column 16 on."""
    d = np.full((12, 22), -1, np.int16)
    d[0, :16] = 100
    d[11, :16] = 100
    d[:, 0] = 100
    d[1:11, 1:16] = 0
    return GridMap(d, RES)


def cell_pose(r, c, yaw=0.0):
    return Pose2D((c + 0.5) * RES, (r + 0.5) * RES, yaw)


def test_disk_kernel_radius_one_cell_is_a_cross():
    k = A.disk_kernel(0.1, RES)
    assert k.tolist() == [[0, 1, 0], [1, 1, 1], [0, 1, 0]]


def test_accessible_and_frontier_cells_of_the_corridor():
    # kernel radius 0.1 m = the cross: walls dilated by one cell (rows 1, 10, column 1
    # forbidden); the opened free area keeps columns 2..15 of rows 2..9; 8 x 14 = 112
    g = corridor_map()
    acc = A.compute_accessibility(g, cell_pose(5, 3), 0.1)
    expected = np.zeros(g.shape, np.uint8)
    expected[2:10, 2:16] = 1
    assert np.array_equal(acc.accessible, expected)
    # frontiers: accessible cells next to unknown = column 15, rows 2..9
    fr = F.frontier_cells(acc)
    assert sorted(map(tuple, np.argwhere(fr))) == [(r, 15) for r in range(2, 10)]
    # a cluster below the minimum size is dropped
    assert not F.frontier_cells(acc, min_cells=9).any()
    assert F.frontier_cells(acc, min_cells=8).sum() == 8


def test_unreachable_free_space_is_not_accessible():
    g = corridor_map()
    d = g.data.copy()
    d[:, 8] = 100               # a wall cuts the corridor: the frontier is behind it
    acc = A.compute_accessibility(GridMap(d, RES), cell_pose(5, 3), 0.1)
    assert acc.accessible[:, 8:].sum() == 0
    assert acc.accessible[2:10, 2:7].all()
    assert not F.frontier_cells(acc).any()


def test_blocked_doorway_removes_the_frontier_behind_it():
    # the corridor's open end at column 16 is a doorway facing +x at x = 1.6 m
    g = corridor_map()
    door = Pose2D(1.65, 0.6, 0.0)
    acc = A.compute_accessibility(g, cell_pose(5, 3), 0.1, doorways=[door],
                                  door_half_width=0.6)
    assert not F.frontier_cells(acc).any()
    assert acc.occupied[:, 16].sum() >= 10      # the virtual wall


def test_robot_next_to_a_wall_starts_from_the_nearest_accessible_cell():
    g = corridor_map()
    acc = A.compute_accessibility(g, cell_pose(1, 5), 0.1, escape_radius=0.15)
    assert acc.start_cell == (2, 5)
    assert acc.accessible.sum() == 112


def two_rooms_map():
    """Two free 1.5 x 1.2 m rooms, west (x 0.05-1.55) and east (x 1.65-3.15), at 0.05 m,
    walled round, the wall between them (column 32, x 1.60-1.65) open for 0.9 m (rows
    6-23, y 0.30-1.20): a doorway at (1.625, 0.75) facing +x."""
    d = np.full((26, 65), 100, dtype=np.int8)
    d[1:25, 1:32] = 0
    d[1:25, 33:64] = 0
    d[6:24, 32] = 0
    return GridMap(d, 0.05)


def test_robot_under_a_blocked_doorway_keeps_to_the_side_it_came_from():
    # The robot stands 0.05 m east of the doorway's centre (under the lintel when the
    # doorway was reported), in column 33; the virtual wall (OpenCV's 2-thick line at
    # column 32 covers columns 31-33) dilated by the 0.1 m radius (2 cells) leaves
    # columns 28 and 36 as the nearest not-forbidden cells on each side, 0.25 and 0.15 m
    # away: without came_from the east room is chosen and the west room lost.
    g, door = two_rooms_map(), Pose2D(1.625, 0.75, 0.0)
    robot = Pose2D(1.675, 0.775, 0.0)
    east = A.compute_accessibility(g, robot, 0.1, doorways=[door], door_half_width=0.6)
    west_cells = east.accessible[:, :32].sum()
    assert west_cells == 0 and east.accessible[:, 33:].sum() > 0
    west = A.compute_accessibility(g, robot, 0.1, doorways=[door], door_half_width=0.6,
                                   escape_radius=0.3, came_from=Pose2D(0.9, 0.8, 0.0))
    assert west.accessible[:, 33:].sum() == 0
    # every not-forbidden cell of the west room: rows 3..22, columns 3..28 (the free
    # rows 1-24 and columns 1-31 less the two cells the walls' dilation takes, and the
    # virtual wall from column 31 dilated to column 29)
    assert west.accessible[:, :32].sum() == 20 * 26
    assert west.start_cell == (15, 28)
    # a robot off the doorway is not moved: came_from changes nothing
    inside = A.compute_accessibility(g, Pose2D(2.5, 0.8, 0.0), 0.1, doorways=[door],
                                     came_from=Pose2D(0.9, 0.8, 0.0))
    assert inside.start_cell == (16, 50)
    assert inside.accessible[:, :32].sum() == 0


def test_exploration_goal_nearest_with_border_penalty():
    # robot at cell (5, 3); possible goals: columns 13..15 (within 0.2 m of the
    # frontier); column 15 is within 0.1 m of the border (penalty 0.5); the cheapest is
    # (5, 13): 10 straight cells = 1.0 m, facing its frontier cell (5, 15) along +x
    g = corridor_map()
    robot = cell_pose(5, 3)
    acc = A.compute_accessibility(g, robot, 0.1)
    goal = F.exploration_goal(g, acc, robot, robot_radius=0.1, goal_distance=0.2,
                              border_band=0.1, border_penalty=0.5)
    assert goal.cell == (5, 13)
    assert goal.cost == pytest.approx(1.0)
    assert goal.frontier_cell == (5, 15)
    assert goal.pose.theta == pytest.approx(0.0)
    assert (goal.pose.x, goal.pose.y) == pytest.approx((1.35, 0.55))
    # the failed goal excluded: next are (4, 13) / (6, 13): 9 straight + 1 diagonal
    goal2 = F.exploration_goal(g, acc, robot, robot_radius=0.1, goal_distance=0.2,
                               border_band=0.1, border_penalty=0.5,
                               excluded=[(1.35, 0.55)], excluded_radius=0.05)
    assert goal2.cell in ((4, 13), (6, 13))
    assert goal2.cost == pytest.approx(0.9 + 0.1 * math.sqrt(2))


def test_border_penalty_is_paid_only_when_needed():
    # goal_distance 0: only frontier cells (column 15, all in the border band) remain,
    # so the penalty is paid: 12 cells + 0.5 m
    g = corridor_map()
    robot = cell_pose(5, 3)
    acc = A.compute_accessibility(g, robot, 0.1)
    goal = F.exploration_goal(g, acc, robot, robot_radius=0.1, goal_distance=0.0,
                              border_band=0.1, border_penalty=0.5)
    assert goal.cell == (5, 15)
    assert goal.cost == pytest.approx(1.2 + 0.5)


def test_no_frontier_no_goal():
    d = np.full((10, 10), 100, np.int16)
    d[1:9, 1:9] = 0
    g = GridMap(d, RES)
    robot = cell_pose(4, 4)
    acc = A.compute_accessibility(g, robot, 0.1)
    assert F.exploration_goal(g, acc, robot, robot_radius=0.1, goal_distance=0.2,
                              border_band=0.1, border_penalty=0.5) is None


def square_block():
    acc = np.zeros((15, 15), np.uint8)
    acc[5:10, 5:10] = 1
    return acc


def test_border_map_is_the_ring_around_the_dilated_area():
    b = S.border_map(square_block(), 0.0, RES)
    expected = np.zeros((15, 15), np.uint8)
    expected[4:11, 4:11] = 1
    expected[5:10, 5:10] = 0
    assert np.array_equal(b, expected) and b.sum() == 24
    # with a one-cell dilation (the cross kernel) the dilated area reaches column 10,
    # the ring moves out to column 11
    b1 = S.border_map(square_block(), 0.1, RES)
    assert b1[7, 10] == 0 and b1[7, 11] == 1 and b1[7, 12] == 0


def test_direction_map_points_away_from_the_accessible_area():
    dm = S.direction_map(square_block(), 0.0, RES)
    assert dm[7, 12] == pytest.approx(0.0, abs=1e-6)          # right: +x
    assert dm[7, 2] == pytest.approx(math.pi, abs=1e-6) or \
        dm[7, 2] == pytest.approx(-math.pi, abs=1e-6)           # left: -x
    assert dm[12, 7] == pytest.approx(math.pi / 2, abs=1e-6)   # rows grow with y
    assert dm[2, 7] == pytest.approx(-math.pi / 2, abs=1e-6)
    assert dm[13, 13] == pytest.approx(math.pi / 4, abs=1e-6)  # diagonal off a corner
    assert np.isnan(dm[7, 7])                                   # inside: none
    # a grid rotated by 90 deg turns every direction with it
    rot = S.direction_map(square_block(), 0.0, RES, map_yaw=math.pi / 2)
    assert rot[7, 12] == pytest.approx(math.pi / 2, abs=1e-6)


# doorway: old room door at (2, 1) facing +x; the same doorway in the new room's frame at
# (5, -3) facing +y. Eq. 5.16 by hand: T = D_new T_flip D_old^-1 = (4, -1, -pi/2)
DOOR_OLD = Pose2D(2.0, 1.0, 0.0)
DOOR_NEW = Pose2D(5.0, -3.0, math.pi / 2)
T_OLD_NEW = Pose2D(4.0, -1.0, -math.pi / 2)


def assert_pose(p, x, y, theta):
    assert (p.x, p.y) == pytest.approx((x, y), abs=1e-9)
    assert wrap_angle(p.theta - theta) == pytest.approx(0.0, abs=1e-9)


def test_doorway_goals_before_and_after_the_room_switch():
    task = DoorwayTask(DOOR_OLD, 3, 0.5, 0.1, 0.4)
    assert_pose(task.goal(), 1.5, 1.0, 0.0)                    # in front, facing it
    assert task.goal_reached() == DoorwayState.FIRST_GOAL_REACHED
    assert_pose(task.goal(), 2.5, 1.0, 0.0)                    # behind it
    assert task.room_switched(T_OLD_NEW) == DoorwayState.OTHER_ROOM_REACHED
    # the doorway followed into the new frame, facing out of the new room
    assert_pose(task.door, 5.0, -3.0, math.pi / 2)
    # the goal: the same place as before (T maps (2.5, 1) to (5, -3.5)), heading
    # flipped away from the doorway: -pi/2
    assert_pose(task.goal(), 5.0, -3.5, -math.pi / 2)
    assert task.goal_reached() == DoorwayState.FINISHED
    assert task.goal() is None


def test_doorway_goal_is_shifted_sideways_when_blocked():
    task = DoorwayTask(DOOR_OLD, 0, 0.5, 0.1, 0.4)
    # the preferred goal (1.5, 1.0) and the +0.1 shift (to the door's left, +y) blocked
    blocked = {(1.5, 1.0), (1.5, 1.1)}
    ok = lambda p: (round(p.x, 6), round(p.y, 6)) not in blocked  # noqa: E731
    assert_pose(task.goal(ok), 1.5, 0.9, 0.0)
    assert task.goal(lambda p: False) is None


def test_a_robot_in_front_of_the_doorway_skips_the_approach_goal():
    # DOOR_OLD at (2, 1) faces +x; the approach goal is (1.5, 1.0). A robot 0.25 m in
    # front, 0.3 m aside stands where that goal would bring it; one behind the doorway,
    # 0.6 m in front or 0.6 m aside does not
    task = DoorwayTask(DOOR_OLD, 0, 0.5, 0.1, 0.4)
    assert not task.skip_approach(Pose2D(2.1, 1.0, 0.0))     # past the doorway
    assert not task.skip_approach(Pose2D(1.4, 1.0, 0.0))     # 0.6 m in front
    assert not task.skip_approach(Pose2D(1.75, 1.6, 0.0))    # 0.6 m aside
    assert task.state == DoorwayState.STARTED
    assert task.skip_approach(Pose2D(1.75, 1.3, 0.0))
    assert task.state == DoorwayState.FIRST_GOAL_REACHED
    assert_pose(task.goal(), 2.5, 1.0, 0.0)                    # behind it
    assert not task.at_approach(Pose2D(1.75, 1.0, 0.0))      # only in STARTED
    # a doorway facing -y (as in the restroom of r2v_00_13_72881aa9_0002): in front
    # means north of it
    south = DoorwayTask(Pose2D(0.05, -0.24, -math.pi / 2), 0, 0.5, 0.1, 0.4)
    assert south.at_approach(Pose2D(0.0, 0.0, 0.0))
    assert not south.at_approach(Pose2D(0.0, -0.5, 0.0))


def test_no_goal_report_counts_why_each_candidate_failed():
    # the doorway (2, 1.05) facing +x: the 9 candidates at x = 1.5, y = 0.65 .. 1.45 (0.1 m
    # apart, cell centres). On a 2 x 1.2 m map at 0.1 m from (0, 0): y = 1.25 .. 1.45 are
    # outside (3), a blocked mask on row 10 (y = 1.0 .. 1.1) holds the preferred goal (1),
    # the goal failed before at (1.5, 0.65) takes y = 0.65 (1); 4 were acceptable
    task = DoorwayTask(Pose2D(2.0, 1.05, 0.0), 0, 0.5, 0.1, 0.4)
    grid = GridMap(np.zeros((12, 20), np.int16), RES)
    blocked = np.zeros((12, 20), np.uint8)
    blocked[10, :] = 1
    text = no_goal_report(task, grid, blocked, [Pose2D(1.5, 0.65, 0.0)], 0.05)
    assert "doorway (2.00, 1.05, 0 deg), goal (1.50, 1.05)" in text
    assert "map cells x 0.05..1.95 y 0.05..1.15" in text
    assert "9 candidates, 3 outside the map, 1 near an obstacle, 1 beside a failed goal" in text
    task.state = DoorwayState.FINISHED
    assert "0 candidates" in no_goal_report(task, grid, blocked)


def test_doorway_update_and_switch_without_reaching_the_first_goal():
    task = DoorwayTask(DOOR_OLD, 0, 0.5, 0.1, 0.4)
    task.update_doorway(Pose2D(2.0, 1.2, 0.0))
    assert_pose(task.goal(), 1.5, 1.2, 0.0)
    task.room_switched(T_OLD_NEW)
    # door (2, 1.2) -> R(-pi/2) (2, 1.2) + (4, -1) = (5.2, -3)
    assert_pose(task.door, 5.2, -3.0, math.pi / 2)
    assert task.state == DoorwayState.OTHER_ROOM_REACHED


def test_goal_changed_thresholds():
    a = Pose2D(0.0, 0.0, 0.0)
    assert not goal_changed(a, Pose2D(0.3, 0.0, 0.1), 0.5, 0.5)
    assert goal_changed(a, Pose2D(0.6, 0.0, 0.0), 0.5, 0.5)
    assert goal_changed(a, Pose2D(0.0, 0.0, 0.6), 0.5, 0.5)
    assert goal_changed(None, a, 0.5, 0.5)


def test_peek_turns_minus_then_plus_then_back_across_pi():
    start = 3.0                                       # wraps through +-pi on the way
    peek = PeekTask(start, math.pi / 2, 0.3, tolerance=0.02)
    yaw, dt, turned, signs, extremes = start, 0.05, 0.0, [], [0.0, 0.0]
    for _ in range(2000):
        w = peek.command(yaw)
        if w is None:
            break
        assert abs(w) == pytest.approx(0.3)
        if not signs or signs[-1] != np.sign(w):
            signs.append(np.sign(w))
        turned += w * dt
        extremes = [min(extremes[0], turned), max(extremes[1], turned)]
        yaw = wrap_angle(yaw + w * dt)
    assert peek.done
    assert signs == [-1, 1, -1]
    assert extremes[0] == pytest.approx(-math.pi / 2, abs=0.02 + 0.3 * dt)
    assert extremes[1] == pytest.approx(math.pi / 2, abs=0.02 + 0.3 * dt)
    assert wrap_angle(yaw - start) == pytest.approx(0.0, abs=0.02 + 0.3 * dt)
    # total rotation: 90 + 180 + 90 deg at 0.3 rad/s = 2 pi / 0.3 s
    assert turned == pytest.approx(0.0, abs=0.05)


def test_exploration_keeps_its_goal_unless_a_better_one_beats_it_by_the_margin():
    # the goal being driven to, (4, 13), costs 1.041 m against the best 1.0 m: kept with
    # a 0.05 m margin, replaced with 0.01 m
    g = corridor_map()
    robot = cell_pose(5, 3)
    acc = A.compute_accessibility(g, robot, 0.1)
    kw = dict(robot_radius=0.1, goal_distance=0.2, border_band=0.1, border_penalty=0.5)
    keep = cell_pose(4, 13)
    kept = F.exploration_goal(g, acc, robot, keep=keep, keep_margin=0.05, **kw)
    assert kept.cell == (4, 13)
    assert kept.cost == pytest.approx(0.9 + 0.1 * math.sqrt(2))
    assert F.exploration_goal(g, acc, robot, keep=keep, keep_margin=0.01, **kw).cell == \
        (5, 13)
    # a kept goal that is no possible goal any more (not near a frontier) is dropped
    far = cell_pose(5, 5)
    assert F.exploration_goal(g, acc, robot, keep=far, keep_margin=10.0, **kw).cell == \
        (5, 13)


def test_doorway_matching_by_pose():
    from active_object_search.planning.low_level.doorway import match_doorway
    doors = {0: Pose2D(0.0, 0.0, 0.0), 1: Pose2D(2.0, 0.0, 0.0), 4: Pose2D(2.3, 0.1, 0.0)}
    assert match_doorway(doors, Pose2D(2.25, 0.0, 1.0), 0.5) == 4
    assert match_doorway(doors, Pose2D(1.2, 0.0, 0.0), 0.5) is None
    # after the switch of the doorway test above, the followed doorway (5, -3) is found
    # among the new room's doorways, whatever their ids
    task = DoorwayTask(DOOR_OLD, 3, 0.5, 0.1, 0.4)
    task.room_switched(T_OLD_NEW)
    new_room = {0: Pose2D(0.0, 0.0, 0.0), 1: Pose2D(5.05, -2.95, math.pi / 2)}
    assert match_doorway(new_room, task.door, 0.5) == 1
