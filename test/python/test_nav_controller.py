"""Controller convergence on a simulated unicycle (exact arc integration), within the
velocity and acceleration limits, and its stop for an obstacle on the path."""
import math

import numpy as np
import pytest

from active_object_search.core.geometry import Pose2D, wrap_angle
from active_object_search.navigation.controller import (ControllerOptions, ControlState,
                                                        PathFollower, distance_to_polyline,
                                                        limit_acceleration, stopping_speed)

DT = 0.1
OPT = ControllerOptions()


def unicycle(p: Pose2D, v: float, w: float, dt: float) -> Pose2D:
    """Exact motion on a circular arc for constant (v, w)."""
    if abs(w) < 1e-9:
        return Pose2D(p.x + v * dt * math.cos(p.theta), p.y + v * dt * math.sin(p.theta),
                      p.theta)
    r = v / w
    th = p.theta + w * dt
    return Pose2D(p.x + r * (math.sin(th) - math.sin(p.theta)),
                  p.y - r * (math.cos(th) - math.cos(p.theta)), wrap_angle(th))


def drive(path, goal_yaw, pose, obstacles=None, t_max=60.0, options=OPT):
    f = PathFollower(options, robot_radius=0.18)
    f.set_path(np.asarray(path, dtype=float), goal_yaw)
    log = []
    t = 0.0
    while t < t_max:
        cmd = f.compute(pose, DT, obstacles)
        log.append((t, pose, cmd))
        if cmd.state == ControlState.REACHED:
            break
        pose = unicycle(pose, cmd.v, cmd.w, DT)
        t += DT
    return pose, log


def check_limits(log, options=OPT):
    v = np.array([c.v for _, _, c in log])
    w = np.array([c.w for _, _, c in log])
    assert np.all(np.abs(v) <= options.max_vel_x + 1e-9)
    assert np.all(np.abs(w) <= options.max_vel_theta + 1e-9)
    assert np.all(np.abs(np.diff(np.append(0.0, v))) <= options.acc_lim_x * DT + 1e-9)
    assert np.all(np.abs(np.diff(np.append(0.0, w))) <= options.acc_lim_theta * DT + 1e-9)


def test_helpers():
    assert limit_acceleration(1.0, 0.2, 0.5, 0.1) == pytest.approx(0.25)
    assert limit_acceleration(-1.0, 0.2, 0.5, 0.1) == pytest.approx(0.15)
    assert stopping_speed(0.25, 0.5) == pytest.approx(0.5)   # sqrt(2 * 0.5 * 0.25)
    d = distance_to_polyline(np.array([[0.5, 1.0], [3.0, 0.0], [-1.0, 0.0]]),
                             np.array([[0.0, 0.0], [2.0, 0.0]]))
    assert d.tolist() == pytest.approx([1.0, 1.0, 1.0])


def test_straight_path_converges_within_limits():
    pose, log = drive([[0, 0], [3, 0]], 0.0, Pose2D(0, 0, 0))
    assert log[-1][2].state == ControlState.REACHED
    assert math.hypot(pose.x - 3.0, pose.y) <= OPT.xy_goal_tolerance
    assert abs(wrap_angle(pose.theta)) <= OPT.yaw_goal_tolerance
    check_limits(log)
    # 3 m at 0.4 m/s is 7.5 s; speeding up and braking at 0.5 m/s^2 add < 2 s
    assert log[-1][0] < 10.0
    assert max(abs(p.y) for _, p, _ in log) < 1e-6
    assert max(c.v for _, _, c in log) == pytest.approx(OPT.max_vel_x)


def test_turning_path_with_initial_rotation_and_final_yaw():
    path = [[0, 0], [2, 0], [2, 2]]
    pose, log = drive(path, math.pi / 2, Pose2D(0, 0, math.pi))   # starts facing away
    assert log[-1][2].state == ControlState.REACHED
    assert math.hypot(pose.x - 2.0, pose.y - 2.0) <= OPT.xy_goal_tolerance
    assert abs(wrap_angle(pose.theta - math.pi / 2)) <= OPT.yaw_goal_tolerance
    check_limits(log)
    # turned on the spot first (no forward motion while facing away)
    first_moving = next(i for i, (_, _, c) in enumerate(log) if c.v > 1e-6)
    assert abs(wrap_angle(log[first_moving][1].theta)) <= OPT.rotate_in_place_angle + 0.1
    # stays near the path (pure pursuit cuts the corner by less than 0.2 m)
    xy = np.array([[p.x, p.y] for _, p, _ in log])
    assert distance_to_polyline(xy, np.array(path, dtype=float)).max() < 0.2


def test_final_rotation_only():
    pose, log = drive([[1, 1]], -2.0, Pose2D(1.02, 1.0, 1.0))
    assert log[-1][2].state == ControlState.REACHED
    assert abs(wrap_angle(pose.theta + 2.0)) <= OPT.yaw_goal_tolerance
    assert all(c.v == 0.0 for _, _, c in log)
    check_limits(log)


def test_obstacle_on_path_stops_robot_before_it():
    obstacle = np.array([[2.0, 0.0]])
    pose, log = drive([[0, 0], [4, 0]], 0.0, Pose2D(0, 0, 0), obstacles=obstacle, t_max=20.0)
    assert log[-1][2].state == ControlState.BLOCKED
    assert log[-1][2].v == 0.0
    # stopped before touching the obstacle with the 0.18 m radius
    assert pose.x < 2.0 - 0.18
    check_limits(log)


def test_obstacle_beside_path_does_not_block():
    obstacle = np.array([[2.0, 0.5]])
    pose, log = drive([[0, 0], [4, 0]], 0.0, Pose2D(0, 0, 0), obstacles=obstacle)
    assert log[-1][2].state == ControlState.REACHED


def test_stopping_arc_check_hand_worked():
    from active_object_search.navigation.controller import ControllerOptions, PathFollower
    f = PathFollower(ControllerOptions(), robot_radius=0.18)   # limit 0.18 + 0.03 = 0.21
    y = np.arange(-1.0, 1.001, 0.02)
    wall = np.stack([np.full_like(y, 0.30), y], axis=1)        # a wall 0.30 m ahead
    # v = 0.3: stops after 0.3^2 / (2 * 0.5) = 0.09 m, plus one 0.1 s period at 0.3
    # (0.03 m): 0.12 m -> 0.18 m from the wall < 0.21, nearer than now: unsafe
    assert f.arc_unsafe(Pose2D(0.0, 0.0, 0.0), 0.3, 0.0, 0.1, wall)
    # v = 0.1: 0.01 + 0.01 m -> 0.28 m: safe
    assert not f.arc_unsafe(Pose2D(0.0, 0.0, 0.0), 0.1, 0.0, 0.1, wall)
    # driving away from it, or along it at 0.2 m (< 0.21 but not nearer): allowed
    assert not f.arc_unsafe(Pose2D(0.0, 0.0, math.pi), 0.3, 0.0, 0.1, wall)
    assert not f.arc_unsafe(Pose2D(0.1, 0.0, math.pi / 2), 0.3, 0.0, 0.1, wall)
    # no points, or standing still: nothing to check
    assert not f.arc_unsafe(Pose2D(0.0, 0.0, 0.0), 0.3, 0.0, 0.1, None)
    assert not f.arc_unsafe(Pose2D(0.0, 0.0, 0.0), 0.0, 0.5, 0.1, wall)


def test_map_points_stop_the_robot_the_scan_does_not_see():
    # a chair back 0.30 m ahead that the LIDAR passes under: in the map, not in the scan.
    # Driving at 0.3 m/s towards it the stopping arc ends 0.18 m from it (hand-worked in
    # the test above): the command brakes; without map points it drives on
    y = np.arange(-0.3, 0.301, 0.05)
    chair = np.stack([np.full_like(y, 0.30), y], axis=1)
    path = np.array([[0.0, 0.0], [0.5, 0.0]])
    for points, moving in ((None, True), (chair, False)):
        f = PathFollower(ControllerOptions(), robot_radius=0.18)
        f.set_path(path, 0.0)
        f.reset_velocity(0.3, 0.0)
        cmd = f.compute(Pose2D(0.0, 0.0, 0.0), 0.1, None, points)
        assert (cmd.v > 0.25) == moving, (points is None, cmd)
    assert cmd.v == 0.0 and cmd.state == ControlState.BLOCKED


def _door(width=0.5):
    """The map's obstacle cells (every 0.05 m) of a wall at x = 0.95 .. 1.05 with a door
    |y| < width / 2 (a closet door of 0.51 m in an imported home)."""
    ys = np.round(np.arange(-1.0, 1.0001, 0.05), 3)
    ys = ys[np.abs(ys) >= width / 2.0]
    return np.array([[x, y] for x in (0.95, 1.0, 1.05) for y in ys])


def test_unsafe_arc_turns_back_to_the_path_instead_of_stopping_for_good():
    # Off the path 0.1 m, heading 0.29 rad, 0.2 m from the jamb cell (0.95, -0.25): every
    # pursuit arc (carrots 0.4, 0.2, 0.1 m ahead) closes on the jamb below 0.21 m. The
    # robot's projection on the path (0.7, 0) -> (1.6, 0) is (0.80, 0); the carrot one
    # path step (0.05 m) further, (0.85, 0), lies atan2(0.1, 0.05) - 0.29 = 0.817 rad to
    # the left (> rotate_in_place_angle 0.8): turn on the spot towards it, at
    # min(0.5, 2 * 0.817) rad/s limited to acc_lim_theta * dt = 0.1 rad/s from rest.
    # The old controller stopped (v = w = 0, BLOCKED) and stayed there.
    f = PathFollower(OPT, robot_radius=0.18)
    f.set_path(np.array([[0.4, -0.2], [0.7, 0.0], [1.6, 0.0]]), 0.0)
    cmd = f.compute(Pose2D(0.80, -0.10, 0.29), DT, None, _door())
    assert cmd.state == ControlState.ROTATING
    assert cmd.v == 0.0 and cmd.w == pytest.approx(0.1)


@pytest.mark.parametrize("start", [(0.4, -0.2, -0.5), (0.4, 0.2, 0.7)])
def test_a_turn_into_a_narrow_door_does_not_get_stuck_at_its_jamb(start):
    # The plan's path through the middle of a 0.5 m door (0.25 m from both jambs); the
    # robot starts beside its start facing away from the door (less than
    # rotate_in_place_angle), so the pursuit's first arc swings it towards a jamb, where
    # the stopping-arc check (0.18 + 0.03 m) held it BLOCKED until the goal was aborted
    # (a closet door of r2v_00_50_0ae54bc5_0004). Now it turns back onto the path, passes
    # the door and reaches the goal, never nearer than 0.2 m to a jamb cell centre.
    wall = _door()
    f = PathFollower(OPT, robot_radius=0.18)
    f.set_path(np.array([[0.4, -0.2], [0.7, 0.0], [1.6, 0.0]]), 0.0)
    pose, t, nearest, log = Pose2D(*start), 0.0, math.inf, []
    while t < 30.0:
        cmd = f.compute(pose, DT, None, wall)
        log.append((t, pose, cmd))
        if cmd.state == ControlState.REACHED:
            break
        pose = unicycle(pose, cmd.v, cmd.w, DT)
        nearest = min(nearest, float(np.hypot(*(wall - [pose.x, pose.y]).T).min()))
        t += DT
    assert log[-1][2].state == ControlState.REACHED, (pose, log[-1][2])
    assert math.hypot(pose.x - 1.6, pose.y) <= OPT.xy_goal_tolerance
    assert nearest > 0.2
    assert t < 15.0
