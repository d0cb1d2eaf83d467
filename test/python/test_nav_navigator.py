"""The navigation state machine end to end on a simulated unicycle in a two-room grid."""
import math

import numpy as np
import pytest

from active_object_search.core.geometry import Pose2D
from active_object_search.navigation.grid import GridMap
from active_object_search.navigation.navigator import NavigationOptions, Navigator, Outcome
from active_object_search.core.params import from_dict

from test_nav_controller import unicycle

RES = 0.05


def two_rooms(origin=Pose2D()) -> GridMap:
    """6 m x 4 m, outer walls, a wall at x = 3.0..3.1 with a 0.8 m doorway y 1.6..2.4."""
    data = np.zeros((80, 120), dtype=np.int16)
    data[[0, -1], :] = 100
    data[:, [0, -1]] = 100
    data[:, 60:62] = 100
    data[32:48, 60:62] = 0
    return GridMap(data, RES, origin)


def wall_points():
    rows, cols = np.nonzero(two_rooms().data >= 65)
    return two_rooms().cell_to_world(np.stack([rows, cols], axis=1))


WALLS = wall_points()


def run(nav, pose, goal, t_max=120.0, obstacles=None, on_step=None):
    t = 0.0
    step = nav.set_goal(goal, pose, t)
    trace = [pose]
    while step.outcome == Outcome.ACTIVE and t < t_max:
        if obstacles is not None:
            nav.add_scan((pose.x, pose.y), obstacles, np.ones(len(obstacles), bool), t)
        step = nav.step(pose, t)
        pose = unicycle(pose, step.v, step.w, 0.1)
        trace.append(pose)
        t += 0.1
        if on_step is not None:
            on_step(nav, t)
    return step, pose, trace, t


def clearance(trace):
    xy = np.array([[p.x, p.y] for p in trace])
    d = np.hypot(xy[:, None, 0] - WALLS[None, :, 0], xy[:, None, 1] - WALLS[None, :, 1])
    # wall cells are 0.05 m squares: the wall surface is up to half a diagonal nearer
    return d.min() - RES / math.sqrt(2.0)


def make_nav(**server):
    opts = from_dict(NavigationOptions, {"server": dict({"planner_patience": 1.0,
                                                         "controller_patience": 1.0},
                                                        **server)})
    nav = Navigator(opts)
    nav.set_map(two_rooms())
    return nav


def test_goal_through_doorway_succeeds_without_touching_walls():
    nav = make_nav()
    step, pose, trace, t = run(nav, Pose2D(1.0, 1.0, 0.0), Pose2D(5.0, 3.0, math.pi / 2))
    assert step.outcome == Outcome.SUCCEEDED and step.text == "Goal reached."
    assert nav.plan is None                   # the server publishes it empty
    assert math.hypot(pose.x - 5.0, pose.y - 3.0) <= 0.1
    assert clearance(trace) > 0.18
    # straight-line distance 4.47 m; the doorway detour is short, 0.4 m/s
    assert t < 25.0


def test_goal_in_wall_is_aborted_at_once():
    nav = make_nav()
    step = nav.set_goal(Pose2D(3.05, 1.0, 0.0), Pose2D(1.0, 1.0, 0.0), 0.0)
    assert step.outcome == Outcome.ABORTED and "inside an obstacle" in step.text
    step = nav.set_goal(Pose2D(2.9, 1.0, 0.0), Pose2D(1.0, 1.0, 0.0), 0.0)
    assert step.outcome == Outcome.ABORTED and "robot radius" in step.text
    step = nav.set_goal(Pose2D(9.0, 1.0, 0.0), Pose2D(1.0, 1.0, 0.0), 0.0)
    assert step.outcome == Outcome.ABORTED and "outside the map" in step.text


def test_unreachable_and_unknown_goals_are_aborted():
    data = two_rooms().data.copy()
    data[32:48, 60:62] = 100            # close the doorway
    data[10:20, 10:20] = -1
    nav = make_nav()
    nav.set_map(GridMap(data, RES))
    step = nav.set_goal(Pose2D(5.0, 2.0, 0.0), Pose2D(1.0, 1.0, 0.0), 0.0)
    assert step.outcome == Outcome.ABORTED and "no path" in step.text
    step = nav.set_goal(Pose2D(0.75, 0.75, 0.0), Pose2D(2.0, 2.0, 0.0), 0.0)
    assert step.outcome == Outcome.ABORTED and "unknown space" in step.text


def test_blocked_doorway_runs_recoveries_then_aborts_and_next_goal_works():
    nav = make_nav()
    # a scan obstacle filling the doorway (points every 2 cm across it)
    y = np.arange(1.55, 2.46, 0.02)
    block = np.stack([np.full_like(y, 3.05), y], axis=1)
    step, pose, trace, t = run(nav, Pose2D(1.0, 2.0, 0.0), Pose2D(5.0, 2.0, 0.0),
                               obstacles=block)
    assert step.outcome == Outcome.ABORTED
    assert "even after executing recovery behaviors" in step.text
    assert nav.recoveries_run == ["clear", "rotate", "backup"]
    assert clearance(trace) > 0.18 and pose.x < 3.05 - 0.18
    # the doorway opens again: a scan without the block (beams without a return fanned
    # across the doorway) clears it, the next goal works; the clear recovery alone would
    # not, it keeps what lies within conservative_reset_dist / 2 = 1.5 m of the robot
    ends = np.stack([np.full(81, 4.5), np.linspace(0.5, 3.5, 81)], axis=1)
    nav.add_scan((pose.x, pose.y), ends, np.zeros(len(ends), bool), t)
    step, pose, trace, t = run(nav, pose, Pose2D(5.0, 2.0, 0.0))
    assert step.outcome == Outcome.SUCCEEDED


def test_a_map_every_second_does_not_count_as_progress():
    """SLAM sends the same map every second. Before, each one re-set the best
    cost-to-goal, the next step counted that as progress and re-armed the recoveries:
    "clear" ran every few seconds for ever and the blocked goal never ended (the whole
    search stood 600 s at a doorway goal). The recoveries must run in order and end."""
    nav = make_nav()
    y = np.arange(1.55, 2.46, 0.02)
    block = np.stack([np.full_like(y, 3.05), y], axis=1)

    def new_map(nav, t):
        if abs(t - round(t)) < 1e-6:
            nav.set_map(two_rooms())

    step, pose, trace, t = run(nav, Pose2D(1.0, 2.0, 0.0), Pose2D(5.0, 2.0, 0.0),
                               obstacles=block, on_step=new_map)
    assert step.outcome == Outcome.ABORTED
    assert nav.recoveries_run == ["clear", "rotate", "backup"]


def test_each_recovery_start_is_reported_with_its_reason():
    # move_base_server's ~debug_dir dumps the costmap at each call (tracing a failed goal)
    nav = make_nav()
    calls = []
    nav.on_recovery = lambda pose, why, name: calls.append((why, name, round(pose.x, 1)))
    y = np.arange(1.55, 2.46, 0.02)
    block = np.stack([np.full_like(y, 3.05), y], axis=1)
    step, _, _, _ = run(nav, Pose2D(1.0, 2.0, 0.0), Pose2D(5.0, 2.0, 0.0), obstacles=block)
    assert step.outcome == Outcome.ABORTED
    assert [c[1] for c in calls] == nav.recoveries_run == ["clear", "rotate", "backup"]
    assert all(c[0] for c in calls)


@pytest.mark.parametrize("clear_camera", [False, True])
def test_the_clear_recovery_forgets_near_camera_marks_only_when_told(clear_camera):
    # run 24: a stale camera blob 0.3 m from the robot held a goal beside it: the camera
    # cannot clear what is nearer than camera_clear_min_range (1.5 m), and the clear
    # recovery kept everything within 1.5 m, so every recovery ran and the goal aborted
    opts = from_dict(NavigationOptions, {
        "server": {"planner_patience": 1.0, "controller_patience": 1.0},
        "recovery": {"clear_camera_marks": clear_camera}})
    nav = Navigator(opts)
    nav.set_map(two_rooms())
    layer = nav.costmap.obstacles
    layer.camera[32:48, 60:62] = True          # the doorway, 0.5 m ahead of the robot
    nav.costmap.invalidate()
    step, pose, _, _ = run(nav, Pose2D(2.5, 2.0, 0.0), Pose2D(3.6, 2.0, 0.0))
    if clear_camera:
        assert step.outcome == Outcome.SUCCEEDED and nav.recoveries_run == ["clear"]
        assert math.hypot(pose.x - 3.6, pose.y - 2.0) <= 0.1
    else:
        assert step.outcome == Outcome.ABORTED
        assert nav.recoveries_run == ["clear", "rotate", "backup"]
        assert nav.costmap.obstacles.camera[32:48, 60:62].all()


def test_the_map_cells_near_the_robot_go_to_the_stopping_check():
    nav = make_nav()
    # radius 0.4 (0.4 / 0.5 + 0.1) + 0.18 + 0.03 + 0.05 = 0.62 m around (2.5, 2.0): the
    # wall's two columns (centres x 3.025, 3.075) in rows whose centres lie within
    # y 1.38..2.62 (rows 28..51), less the doorway's rows 32..47: 8 rows x 2 = 16 cells
    pts = nav._map_points(Pose2D(2.5, 2.0, 0.0))
    assert len(pts) == 16
    assert set(np.round(pts[:, 0], 3)) == {3.025, 3.075}
    assert np.all(np.abs(pts[:, 1] - 2.0) > 0.4)


def test_map_with_new_origin_replans_and_succeeds():
    nav = make_nav()
    shifted = {"done": False}

    def shift(nav, t):
        if t > 2.0 and not shifted["done"]:
            # same room, map now starts 1 m further left: world coordinates unchanged
            data = np.zeros((80, 140), dtype=np.int16)
            data[:, 20:] = two_rooms().data
            nav.set_map(GridMap(data, RES, Pose2D(-1.0, 0.0, 0.0)))
            shifted["done"] = True

    step, pose, _, _ = run(nav, Pose2D(1.0, 1.0, 0.0), Pose2D(5.0, 1.0, 0.0), on_step=shift)
    assert shifted["done"] and step.outcome == Outcome.SUCCEEDED
    assert nav.costmap.grid.shape == (80, 140)


def test_cancel_stops_and_make_plan_works():
    nav = make_nav()
    pose = Pose2D(1.0, 1.0, 0.0)
    nav.set_goal(Pose2D(5.0, 1.0, 0.0), pose, 0.0)
    for i in range(20):
        s = nav.step(pose, 0.1 * i)
        pose = unicycle(pose, s.v, s.w, 0.1)
    assert s.v > 0.0
    nav.cancel()
    s = nav.step(pose, 2.1)
    assert (s.v, s.w) == (0.0, 0.0) and s.outcome == Outcome.IDLE
    poses, why = nav.make_plan(Pose2D(1.0, 1.0, 0.0), Pose2D(5.0, 1.0, 1.0))
    assert why == ""
    assert poses[0, :2].tolist() == pytest.approx([1.0, 1.0])
    assert poses[-1].tolist() == pytest.approx([5.0, 1.0, 1.0])
    steps = np.hypot(*np.diff(poses[:, :2], axis=0).T)
    assert steps.max() <= 0.05 + 1e-9
    # through the doorway (y 1.6 .. 2.4 at x = 3.05)
    at_wall = poses[np.argmin(np.abs(poses[:, 0] - 3.05))]
    assert 1.6 + 0.18 < at_wall[1] < 2.4 - 0.18
    none, why = nav.make_plan(Pose2D(1.0, 1.0, 0.0), Pose2D(3.05, 1.0, 0.0))
    assert none is None and "inside an obstacle" in why


def test_flat_overrides_go_to_their_section():
    from active_object_search.core.params import ParameterError
    from active_object_search.navigation.navigator import merge_overrides
    merged = merge_overrides({"controller": {"max_vel_x": 0.4}},
                             {"max_vel_x": 0.3, "robot_radius": 0.2})
    opts = from_dict(NavigationOptions, merged)
    assert opts.controller.max_vel_x == 0.3 and opts.costmap.robot_radius == 0.2
    with pytest.raises(ParameterError, match="max_vel_xx"):
        merge_overrides({}, {"max_vel_xx": 1.0})


def test_scan_endpoints_hits_no_returns_and_nan():
    from active_object_search.navigation.scan import scan_endpoints
    sensor = Pose2D(1.0, 2.0, math.pi / 2)
    ends, hit, nan = scan_endpoints([1.0, 0.0, float("nan"), float("inf")], -math.pi / 2,
                                    math.pi / 2, 0.02, 4.0, sensor, 3.0)
    assert nan == 1 and hit.tolist() == [True, False, False]
    # beam 0 at -90 deg in the sensor frame = world +x; beam 1 (no return) at 0 deg =
    # world +y, 3 m long; beam 2 (NaN) dropped; beam 3 (inf) at 180 deg = world -y, 3 m
    np.testing.assert_allclose(ends, [[2.0, 2.0], [1.0, 5.0], [1.0, -1.0]], atol=1e-12)


def test_new_goal_replaces_the_active_one_and_is_reached():
    nav = make_nav()
    pose = Pose2D(1.0, 1.0, 0.0)
    nav.set_goal(Pose2D(5.0, 1.0, 0.0), pose, 0.0)
    t = 0.0
    for _ in range(20):                      # 2 s toward the first goal (right room)
        s = nav.step(pose, t)
        pose = unicycle(pose, s.v, s.w, 0.1)
        t += 0.1
    assert s.outcome == Outcome.ACTIVE and pose.x > 1.1
    # preempted by a goal back in the left room: it is the one planned and reached
    step = nav.set_goal(Pose2D(1.0, 3.0, math.pi), pose, t)
    assert step.outcome == Outcome.ACTIVE
    assert nav.plan[-1].tolist() == pytest.approx([1.0, 3.0])
    x_max = pose.x
    while step.outcome == Outcome.ACTIVE and t < 60.0:
        step = nav.step(pose, t)
        pose = unicycle(pose, step.v, step.w, 0.1)
        x_max = max(x_max, pose.x)
        t += 0.1
    assert step.outcome == Outcome.SUCCEEDED
    assert math.hypot(pose.x - 1.0, pose.y - 3.0) <= 0.1
    # after the preemption it only braked and turned back: it never got near the wall
    # at x = 3.0 whose doorway leads to the first goal's room
    assert x_max < 3.0 - 0.18


def test_the_path_is_checked_against_the_camera_marks_when_the_scan_is_stale():
    # issue 17's lidar_silent: past scan_timeout (1 s) the scan's points are left out, the
    # camera's marks are not (before, the path went unchecked for the rest of the silence)
    nav = make_nav()
    nav.add_scan((1.0, 2.0), np.array([[2.0, 2.0]]), np.array([True]), now=10.0)
    layer = nav.costmap.obstacles
    layer.camera[40, 40] = True                 # the cell of centre (2.025, 2.025)
    nav.costmap.invalidate()
    fresh = nav._recent_obstacles(10.5)
    assert fresh.shape == (2, 2)
    assert fresh[0] == pytest.approx([2.0, 2.0])
    assert fresh[1] == pytest.approx([2.025, 2.025])
    stale = nav._recent_obstacles(11.5)
    assert stale.shape == (1, 2) and stale[0] == pytest.approx([2.025, 2.025])
    layer.camera[:] = False
    nav.costmap.invalidate()
    assert nav._recent_obstacles(11.5) is None
    assert nav._recent_obstacles(10.5) == pytest.approx(np.array([[2.0, 2.0]]))
