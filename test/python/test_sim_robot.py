"""Differential drive, collisions, odometry and the stepping simulator."""
import dataclasses
import math

import numpy as np
import pytest

from active_object_search.core.geometry import compose
from active_object_search.sim.options import (DriveOptions, OdometryNoiseOptions,
                                              SimulatorOptions)
from active_object_search.sim.robot import (CollisionMap, DiffDrive, Odometry, Pose,
                                            integrate_unicycle)
from active_object_search.sim.scene import Scene
from active_object_search.sim.simulator import Simulator
from active_object_search.sim.world import StartPose, world_from_dict

EMPTY = world_from_dict({"name": "empty", "wall_thickness": 0.1, "rooms": [
    {"name": "a", "room_type": "office", "polygon": [[0, 0], [8, 0], [8, 6], [0, 6]]}]},
    "t")
FAST = DriveOptions(max_linear_accel=1e6, max_angular_accel_deg=1e8, cmd_timeout=1e9)


def drive(options, pose, v, w, seconds, dt=0.01, collision=None):
    robot = DiffDrive(options, collision, pose)
    robot.command(v, w, 0.0)
    for k in range(int(round(seconds / dt))):
        robot.step(k * dt, dt)
    return robot


def test_straight_line_known_velocity_known_time():
    robot = drive(FAST, Pose(1.0, 2.0, 0.0), 0.25, 0.0, 4.0)
    assert (robot.pose.x, robot.pose.y, robot.pose.yaw) == pytest.approx((2.0, 2.0, 0.0))


def test_arc_ends_where_the_circle_says():
    # v = 0.3, w = 0.5: radius 0.6; half a turn (pi / 0.5 s) ends 1.2 m to the left
    robot = drive(FAST, Pose(2.0, 1.0, 0.0), 0.3, 0.5, math.pi / 0.5, dt=math.pi / 0.5 / 400)
    assert robot.pose.x == pytest.approx(2.0, abs=1e-6)
    assert robot.pose.y == pytest.approx(2.2, abs=1e-6)
    assert abs(robot.pose.yaw) == pytest.approx(math.pi, abs=1e-6)


def test_velocity_and_acceleration_limits():
    opt = DriveOptions(max_linear=0.7, max_linear_accel=1.0, cmd_timeout=1e9)
    robot = drive(opt, Pose(0.0, 0.0, 0.0), 5.0, 0.0, 2.0)
    # 0.7 s ramp at 1 m/s^2 covers 0.245 m, then 1.3 s at 0.7 m/s: 1.155 m (+ one-step
    # discretisation of the ramp, 0.5 * a * dt * t_ramp = 0.0035 m)
    assert robot.v == pytest.approx(0.7)
    assert robot.pose.x == pytest.approx(0.245 + 0.91 + 0.0035, abs=1e-3)
    spin = drive(DriveOptions(max_angular_accel_deg=1e8, cmd_timeout=1e9),
                 Pose(0.0, 0.0, 0.0), 0.0, 10.0, 0.5)
    assert spin.w == pytest.approx(math.pi)
    assert spin.pose.yaw == pytest.approx(math.pi / 2, abs=1e-6)   # 180 deg/s for 0.5 s


def test_command_timeout_stops_the_robot_and_nan_is_refused():
    opt = dataclasses.replace(FAST, cmd_timeout=0.6)
    robot = DiffDrive(opt, None, Pose(0.0, 0.0, 0.0))
    robot.command(0.5, 0.0, 0.0)
    for k in range(200):
        robot.step(k * 0.01, 0.01)
    # moved while the command was fresh (steps at t = 0 .. 0.6), then stopped
    assert robot.pose.x == pytest.approx(0.5 * 0.61, abs=0.006)
    assert robot.v == 0.0
    assert robot.command(float("nan"), 0.0, 2.0) is False


def test_collision_stops_the_robot_at_the_wall_and_is_counted():
    scene = Scene(EMPTY)
    cmap = CollisionMap(EMPTY, scene.boxes, FAST)
    robot = drive(FAST, Pose(2.0, 3.0, 0.0), 0.5, 0.0, 20.0, collision=cmap)
    # inner wall face at x = 8 - 0.05; the centre stops one radius before it
    assert robot.pose.x == pytest.approx(7.95 - FAST.robot_radius, abs=0.02)
    assert robot.collisions == 1 and robot.in_collision
    # backing off is allowed and a second push is a second collision
    robot.command(-0.5, 0.0, 20.0)
    for k in range(100):
        robot.step(20.0 + k * 0.01, 0.01)
    assert robot.pose.x == pytest.approx(7.95 - FAST.robot_radius - 0.5, abs=0.03)
    robot.command(0.5, 0.0, 21.0)
    for k in range(300):
        robot.step(21.0 + k * 0.01, 0.01)
    assert robot.collisions == 2


def test_table_top_blocks_the_robot_although_the_lidar_sees_only_legs():
    world = world_from_dict({"name": "t", "rooms": [
        {"name": "a", "room_type": "office", "polygon": [[0, 0], [8, 0], [8, 6], [0, 6]]}],
        "furniture": [{"name": "t", "kind": "table", "center": [4, 3],
                       "size": [1.0, 1.0, 0.75]}]}, "t")
    cmap = CollisionMap(world, Scene(world).boxes, FAST)
    robot = drive(FAST, Pose(1.0, 3.0, 0.0), 0.5, 0.0, 10.0, collision=cmap)
    assert robot.pose.x == pytest.approx(3.5 - FAST.robot_radius, abs=0.02)


def test_odometry_without_noise_equals_truth_and_drift_matches_alpha3():
    robot = DiffDrive(FAST, None, Pose(1.0, 1.0, 0.3))
    odom = Odometry(OdometryNoiseOptions(), Pose(1.0, 1.0, 0.3))
    robot.command(0.4, 0.3, 0.0)
    for k in range(500):
        odom.update(*robot.step(k * 0.01, 0.01))
    assert (odom.pose.x, odom.pose.y, odom.pose.yaw) == pytest.approx(
        (robot.pose.x, robot.pose.y, robot.pose.yaw), abs=1e-9)
    # 1 m straight in 100 steps with alpha3 = 0.0004 m^2/m: sigma_x = sqrt(0.0004) = 0.02
    rng = np.random.default_rng(7)
    ends = []
    for _ in range(400):
        o = Odometry(OdometryNoiseOptions(alpha3=0.0004), Pose(0.0, 0.0, 0.0), rng)
        for _ in range(100):
            o.update(0.01, 0.0)
        ends.append(o.pose.x)
    assert np.mean(ends) == pytest.approx(1.0, abs=0.004)
    assert np.std(ends) == pytest.approx(0.02, rel=0.15)


def test_odom_frame_starts_at_zero_and_composes_with_the_start_to_the_truth():
    # start (2, 1) facing +y; noise off, instant acceleration, no sensors rendered
    opts = SimulatorOptions(drive=FAST)
    sim = Simulator(EMPTY, opts, StartPose("s", 2.0, 1.0, math.pi / 2),
                    np.random.default_rng(0))
    sim.enabled.update(scan=False, main=False, door=False)
    first = [sim.step() for _ in range(2)][-1]        # step 2: the first /odom is due
    assert first.odom
    o = sim.odom_pose
    assert (o.x, o.y, o.yaw) == (0.0, 0.0, 0.0)
    assert (sim.pose.x, sim.pose.y) == pytest.approx((2.0, 1.0))

    def check(odom_expected, truth_expected):
        o, t = sim.odom_pose, sim.pose
        assert (o.x, o.y) == pytest.approx(odom_expected[:2], abs=1e-6)
        assert math.remainder(o.yaw - odom_expected[2], 2 * math.pi) == \
            pytest.approx(0.0, abs=1e-6)
        assert (t.x, t.y) == pytest.approx(truth_expected[:2], abs=1e-6)
        assert math.remainder(t.yaw - truth_expected[2], 2 * math.pi) == \
            pytest.approx(0.0, abs=1e-6)
        c = compose(sim.odom_origin, o)              # start * odom = truth (noise off)
        assert (c.x, c.y) == pytest.approx((t.x, t.y), abs=1e-9)
        assert math.remainder(c.theta - t.yaw, 2 * math.pi) == pytest.approx(0.0, abs=1e-9)

    # 1 m ahead (0.25 m/s for 4 s): odom (1, 0, 0); in the world along +y: (2, 2, 90 deg)
    sim.command(0.25, 0.0)
    sim.run_for(4.0)
    check((1.0, 0.0, 0.0), (2.0, 2.0, math.pi / 2))
    # a quarter turn left in place (90 deg/s for 1 s): odom yaw 90 deg, world 180 deg
    sim.command(0.0, math.pi / 2)
    sim.run_for(1.0)
    check((1.0, 0.0, math.pi / 2), (2.0, 2.0, math.pi))
    # 0.5 m ahead: odom +y by 0.5 -> (1, 0.5); in the world facing -x -> (1.5, 2)
    sim.command(0.25, 0.0)
    sim.run_for(2.0)
    check((1.0, 0.5, math.pi / 2), (1.5, 2.0, math.pi))


def test_odom_frame_drift_is_the_world_odometry_seen_from_the_start():
    # with noise the odom pose is the world dead reckoning expressed in the start's
    # frame: start^-1 * odometry.pose, worked out here by hand (rotation by -90 deg);
    # the two are integrated separately from the same noisy increments
    noise = OdometryNoiseOptions(alpha1=0.01, alpha2=0.01, alpha3=0.01, alpha4=0.01)
    opts = SimulatorOptions(drive=FAST, odometry_noise=noise)
    sim = Simulator(EMPTY, opts, StartPose("s", 2.0, 1.0, math.pi / 2),
                    np.random.default_rng(3))
    sim.enabled.update(scan=False, main=False, door=False)
    sim.command(0.3, 0.2)
    sim.run_for(3.0)
    w, o = sim.odometry.pose, sim.odom_pose
    assert math.hypot(w.x - sim.pose.x, w.y - sim.pose.y) > 1e-4     # it did drift
    assert (o.x, o.y) == pytest.approx((w.y - 1.0, -(w.x - 2.0)), abs=1e-9)
    assert o.yaw == pytest.approx(math.remainder(w.yaw - math.pi / 2, 2 * math.pi),
                                  abs=1e-9)


def test_simulator_schedules_sensors_at_their_rates():
    opts = SimulatorOptions()
    sim = Simulator(EMPTY, opts, StartPose("s", 4.0, 3.0, 0.0), np.random.default_rng(0))
    counts = {"scan": 0, "main": 0, "door": 0, "odom": 0}
    for _ in range(200):                       # 2 s at 100 Hz
        ev = sim.step()
        counts["scan"] += ev.scan is not None
        counts["main"] += ev.main_frame is not None
        counts["door"] += ev.door_frame is not None
        counts["odom"] += ev.odom
    assert counts == {"scan": 20, "main": 10, "door": 10, "odom": 100}
    assert sim.time == pytest.approx(2.0)
    assert sim.room_index() == 0


def test_integrate_unicycle_straight_and_turn_in_place():
    p = integrate_unicycle(Pose(0, 0, math.pi / 2), 1.0, 0.0, 2.0)
    assert (p.x, p.y) == pytest.approx((0.0, 2.0))
    p = integrate_unicycle(Pose(1, 1, 0.0), 0.0, 1.0, 0.5)
    assert (p.x, p.y, p.yaw) == pytest.approx((1.0, 1.0, 0.5))


def test_sensor_rate_that_does_not_divide_the_physics_rate_is_kept_on_average():
    # 30 Hz at 100 Hz physics: one frame per 3.33 steps, 90 frames in 3 s, never two
    # in one step, gaps of 3 or 4 steps (30 or 40 ms)
    opts = SimulatorOptions(main_camera=dataclasses.replace(SimulatorOptions().main_camera,
                                                            rate=30.0))
    sim = Simulator(EMPTY, opts, StartPose("s", 4.0, 3.0, 0.0), np.random.default_rng(0))
    sim.enabled.update(scan=False, door=False)
    steps = [k for k in range(1, 301) if sim.step().main_frame is not None]
    assert len(steps) == 90
    assert set(np.diff(steps).tolist()) == {3, 4}


def test_a_sensor_rate_above_the_physics_rate_is_an_error():
    opts = SimulatorOptions(physics_rate=50.0)          # odom_rate 50 Hz is still fine
    Simulator(EMPTY, opts, StartPose("s", 4.0, 3.0, 0.0))
    with pytest.raises(ValueError, match="odom_rate: 100 Hz is above physics_rate 50"):
        Simulator(EMPTY, dataclasses.replace(opts, odom_rate=100.0),
                  StartPose("s", 4.0, 3.0, 0.0))
