"""Tests of the SLAM benchmark's evaluation side: CARMEN reader, fill-ins, relation metric."""
from __future__ import annotations

import gzip
import math

import numpy as np
import pytest

from active_object_search.slam_eval import carmen, fill_in, relations
from active_object_search.slam_eval.poses import compose, relative, wrap


def _flaser(ranges, x, y, th, stamp):
    r = " ".join(f"{v:.2f}" for v in ranges)
    return f"FLASER {len(ranges)} {r} {x} {y} {th} {x} {y} {th} {stamp} host {stamp}\n"


def test_carmen_reader_keeps_file_order_and_fields(tmp_path):
    p = tmp_path / "log.clf.gz"
    with gzip.open(p, "wt") as f:
        f.write("# header\n")
        f.write(_flaser([1.0, 2.0, 3.0], 0.5, -0.25, 0.1, 100.5))
        f.write("ODOM 1 2 3 0 0 0 100.6 host 100.6\n")
        f.write(_flaser([4.0, 5.0, 6.0], 0.75, -0.5, 0.2, 100.4))  # stamp steps back
    log = carmen.read_carmen(p)
    assert log.stamps.tolist() == [100.5, 100.4]
    np.testing.assert_allclose(log.odometry, [[0.5, -0.25, 0.1], [0.75, -0.5, 0.2]])
    np.testing.assert_allclose(log.ranges[1], [4.0, 5.0, 6.0])
    assert log.duration == pytest.approx(-0.1)


def test_carmen_reader_names_a_malformed_line(tmp_path):
    p = tmp_path / "bad.clf"
    p.write_text(_flaser([1.0, 2.0], 0, 0, 0, 1.0) + "FLASER 3 1.0 2.0\n")
    with pytest.raises(carmen.CarmenFormatError, match="bad.clf:2"):
        carmen.read_carmen(p)
    # a zero-beam line parsed as a scan without beams before the count was checked
    p.write_text("FLASER 0 0 0 0 0 0 0 5.0 host 5.0\n")
    with pytest.raises(carmen.CarmenFormatError, match="bad.clf:1.*not positive"):
        carmen.read_carmen(p)


def test_beam_layout_follows_the_beam_count(tmp_path):
    """The same table as the C++ reader (CarmenLog.BeamLayoutFollowsTheBeamCount)."""
    def first_last_step(n):
        lay = carmen.beam_layout(n)
        return (math.degrees(lay.angle_min), math.degrees(lay.angle_min + (n - 1) * lay.angle_increment),
                math.degrees(lay.angle_increment), lay.known)
    assert first_last_step(180) == pytest.approx((-90.0, 89.0, 1.0, True))   # Intel
    assert first_last_step(181) == pytest.approx((-90.0, 90.0, 1.0, True))
    assert first_last_step(360) == pytest.approx((-90.0, 89.5, 0.5, True))
    assert first_last_step(361) == pytest.approx((-90.0, 90.0, 0.5, True))   # MIT CSAIL
    assert first_last_step(541) == pytest.approx((-135.0, 135.0, 0.5, True))
    assert first_last_step(769) == pytest.approx((-135.0, 135.0, 360 / 1024, True))
    assert first_last_step(683) == pytest.approx((-341 * 360 / 1024, 341 * 360 / 1024,
                                                  360 / 1024, True))
    assert first_last_step(100) == pytest.approx((-90.0, 90.0, 180 / 99, False))
    p = tmp_path / "csail.clf"
    p.write_text(_flaser([2.0] * 361, 0, 0, 0, 1.0))
    assert math.degrees(carmen.read_carmen(p).layout.angle_increment) == pytest.approx(0.5)


def test_pose_helpers_invert_each_other():
    a = np.array([1.0, 2.0, math.pi / 2])
    b = np.array([0.5, 0.0, 0.1])
    c = compose(a, b)
    np.testing.assert_allclose(c, [1.0, 2.5, math.pi / 2 + 0.1], atol=1e-12)
    np.testing.assert_allclose(relative(a, c), b, atol=1e-12)
    assert wrap(3 * math.pi / 2) == pytest.approx(-math.pi / 2)


def test_relation_metric_on_a_hand_built_trajectory():
    # Truth: straight along x, 1 m per step. The estimate overshoots every step by 0.1 m in x
    # and turns 0.02 rad too much at step 2 only.
    stamps = np.array([0.0, 1.0, 2.0, 3.0])
    est = np.array([[0.0, 0.0, 0.0], [1.1, 0.0, 0.0], [2.2, 0.0, 0.02], [0.0, 0.0, 0.0]])
    # last pose: continue from pose 2 with 1.1 m along its heading
    est[3] = compose(est[2], np.array([1.1, 0.0, 0.0]))
    rel = relations.Relations(t1=np.array([0.0, 1.0, 2.0, 1.0]), t2=np.array([1.0, 2.0, 3.0, 3.0]),
                              delta=np.array([[1.0, 0, 0], [1.0, 0, 0], [1.0, 0, 0], [2.0, 0, 0]]))
    e = relations.relation_errors(stamps, est, rel)
    # relation 3 (t 1 -> 3): pose 3 in frame 1 = (1.1 + 1.1 cos .02, 1.1 sin .02, 0.02)
    d3 = (1.1 + 1.1 * math.cos(0.02) - 2.0, 1.1 * math.sin(0.02))
    np.testing.assert_allclose(e.trans, [0.1, 0.1, 0.1, math.hypot(*d3)], atol=1e-12)
    np.testing.assert_allclose(e.rot, [0.0, 0.02, 0.0, 0.02], atol=1e-12)
    assert e.trans_mean == pytest.approx((0.3 + math.hypot(*d3)) / 4)
    assert e.rot_mean_deg == pytest.approx(math.degrees(0.01))
    assert e.rot_std_deg == pytest.approx(math.degrees(np.std([0, .02, 0, .02], ddof=1)))
    # sample standard deviation (n - 1) of the four translational errors, by hand
    h = math.hypot(*d3)
    m = (0.3 + h) / 4
    assert e.trans_std == pytest.approx(math.sqrt((3 * (0.1 - m) ** 2 + (h - m) ** 2) / 3))
    # relation ends up to 0.1 s off a pose stamp still take the nearest pose
    shifted = relations.Relations(t1=rel.t1 + 0.09, t2=rel.t2 - 0.04, delta=rel.delta)
    np.testing.assert_allclose(relations.relation_errors(stamps, est, shifted).trans, e.trans,
                               atol=1e-12)


def test_relation_ends_match_the_nearest_stamp_in_unsorted_order():
    stamps = np.array([5.0, 4.0, 4.0, 6.0, 4.5])
    idx = relations.nearest_index(stamps, np.array([4.02, 4.46, 5.9, 4.0]))
    assert idx.tolist() == [1, 4, 3, 1]  # of two equal stamps the first in file order
    with pytest.raises(ValueError, match="within 0.1"):
        relations.nearest_index(stamps, np.array([7.0]))
    with pytest.raises(ValueError, match="no pose stamps"):
        relations.nearest_index(np.array([]), np.array([1.0]))


def test_read_relations(tmp_path):
    p = tmp_path / "r.relations"
    p.write_text("1.0 2.0 0.5 -0.25 0 0 0 0.1\n3.0 4.0 1 2 0 0 0 -0.2\n")
    r = relations.read_relations(p)
    np.testing.assert_allclose(r.delta, [[0.5, -0.25, 0.1], [1, 2, -0.2]])
    assert r.t2.tolist() == [2.0, 4.0]


def _odometry_line(n):
    # odometry along x, 0.1 m a scan, heading 0
    return np.column_stack([0.1 * np.arange(n), np.zeros(n), np.zeros(n)])


def test_forward_and_backward_fill_ins():
    odom = _odometry_line(5)
    idx = np.array([0, 4])
    # processed poses: scan 0 at the origin, scan 4 at (0.5, 0.1) heading 0
    poses = np.array([[0.0, 0.0, 0.0], [0.5, 0.1, 0.0]])
    fwd = fill_in.fill_forward(odom, idx, poses)
    bwd = fill_in.fill_backward(odom, idx, poses)
    np.testing.assert_allclose(fwd[:, 0], [0.0, 0.1, 0.2, 0.3, 0.5])
    np.testing.assert_allclose(fwd[:, 1], [0, 0, 0, 0, 0.1])
    np.testing.assert_allclose(bwd[:, 0], [0.0, 0.2, 0.3, 0.4, 0.5])
    np.testing.assert_allclose(bwd[:, 1], [0, 0.1, 0.1, 0.1, 0.1])


def test_blended_fill_in_interpolates_by_motion():
    odom = _odometry_line(5)
    idx = np.array([0, 4])
    poses = np.array([[0.0, 0.0, 0.0], [0.5, 0.1, 0.2]])
    b = fill_in.fill_blended(odom, idx, poses, linear_update=1.0, angular_update=0.5)
    # fraction along the odometry path: 0, .25, .5, .75, 1
    # forward x = 0.1 k; backward x from pose 4 going back (0.4 - 0.1 k) along heading 0.2
    k = np.arange(5)
    f = k / 4
    fx, fy, ft = 0.1 * k, np.zeros(5), np.zeros(5)
    back = 0.1 * (4 - k)
    bx, by, bt = 0.5 - back * math.cos(0.2), 0.1 - back * math.sin(0.2), np.full(5, 0.2)
    fx[4], fy[4], ft[4] = 0.5, 0.1, 0.2  # processed scans keep their pose
    np.testing.assert_allclose(b[:, 0], (1 - f) * fx + f * bx, atol=1e-12)
    np.testing.assert_allclose(b[:, 1], (1 - f) * fy + f * by, atol=1e-12)
    np.testing.assert_allclose(b[:, 2], (1 - f) * ft + f * bt, atol=1e-12)


def test_blended_angles_interpolate_across_pi():
    odom = _odometry_line(3)
    idx = np.array([0, 2])
    poses = np.array([[0.0, 0.0, math.pi - 0.1], [0.0, 0.0, -math.pi + 0.1]])
    b = fill_in.fill_blended(odom, idx, poses)
    assert abs(wrap(b[1, 2] - math.pi)) < 1e-9  # halfway: pi, not 0


def test_fill_in_rejects_bad_indices():
    with pytest.raises(ValueError, match="strictly increasing"):
        fill_in.fill_forward(_odometry_line(3), np.array([2, 1]), np.zeros((2, 3)))


def test_map_iou_counts_cells_by_hand():
    from active_object_search.slam_eval.sim_drive import map_iou
    gt = np.full((4, 5), -1, dtype=np.int8)
    gt[1:3, 0:4] = 0
    gt[1:3, 4] = 100  # a wall in column 4, rows 1-2
    # SLAM map one column narrower, origin one cell to the right of the ground truth's
    slam = np.full((4, 4), -1, dtype=np.int16)
    slam[1:3, 0:2] = 0    # -> gt columns 1-2: free
    slam[1, 2] = 100      # -> gt (1, 3): one cell off the true wall
    slam[2, 3] = 100      # -> gt (2, 4): on the wall
    f = map_iou(slam, np.array([0.1, 0.0]), gt, np.array([0.0, 0.0]), 0.1)
    assert f["iou_free"] == pytest.approx(4 / 8)       # 4 shared of 8 true free cells
    assert f["iou_occupied"] == pytest.approx(1 / 3)   # {(1,3),(2,4)} vs {(1,4),(2,4)}
    # within one cell every one of the 4 occupied cells has a partner
    assert f["iou_occupied_tol1"] == pytest.approx(1.0)
    assert f["occupied_precision_tol1"] == pytest.approx(1.0)
    assert f["free_precision"] == pytest.approx(1.0)
    assert f["coverage"] == pytest.approx(6 / 10)


def test_plan_tour_keeps_clearance():
    from active_object_search.slam_eval.sim_drive import plan_tour
    gt = np.zeros((40, 40), dtype=np.int8)
    gt[0, :] = gt[-1, :] = gt[:, 0] = gt[:, -1] = 100
    gt[0:30, 20] = 100  # a wall from the bottom with a gap at the top
    path = plan_tour(gt, np.zeros(2), 0.1, np.array([[0.5, 0.5], [3.5, 0.5]]), clearance=0.3)
    # it must go round the wall's end at y = 3.0 m, staying 0.3 m clear of it
    assert path[:, 1].max() > 3.0 + 0.3 - 0.1
    d_wall = np.hypot(np.maximum(0, np.abs(path[:, 0] - 2.05) - 0.05),
                      np.maximum(0, path[:, 1] - 3.0))
    assert d_wall.min() >= 0.3 - 0.08


def _two_rooms_with_pocket():
    """0.1 m cells, 40 rows x 60 columns, border walls. A wall in column 25 with a 1 m gap
    (rows 15-24) parts room A (x < 2.5) from room B (x > 2.6). In B an obstacle block
    (columns 40-55, rows 5-34) encloses a 9 x 9-cell free pocket (columns 43-51, rows
    16-24) around B's label point (4.75, 2.05), whose cells are up to 0.5 m clear: the
    nearest clear cell to the label point lies in the pocket, cut off from the start."""
    gt = np.zeros((40, 60), dtype=np.int8)
    gt[0, :] = gt[-1, :] = gt[:, 0] = gt[:, -1] = 100
    gt[:, 25] = 100
    gt[15:25, 25] = 0
    gt[5:35, 40:56] = 100
    gt[16:25, 43:52] = 0
    room_b = np.array([[2.6, 0.0], [6.0, 0.0], [6.0, 4.0], [2.6, 4.0]])
    return gt, room_b


def test_plan_tour_names_a_waypoint_it_cannot_reach():
    from active_object_search.slam_eval.sim_drive import UnreachableWaypoints, plan_tour
    gt, _ = _two_rooms_with_pocket()
    with pytest.raises(UnreachableWaypoints, match="room B") as err:
        plan_tour(gt, np.zeros(2), 0.1, np.array([[1.05, 2.05], [4.75, 2.05]]),
                  clearance=0.3, names=["start", "room B"])
    assert isinstance(err.value, ValueError) and err.value.names == ["room B"]
    # left out on request: the path stays at the start
    path = plan_tour(gt, np.zeros(2), 0.1, np.array([[1.05, 2.05], [4.75, 2.05]]),
                     clearance=0.3, skip_unreachable=True)
    np.testing.assert_allclose(path, [[1.05, 2.05]])


def test_tour_visits_a_reachable_point_of_the_room_not_its_label_point():
    from active_object_search.slam_eval.sim_drive import room_tour, tour_through
    gt, room_b = _two_rooms_with_pocket()
    tour = tour_through(gt, np.zeros(2), 0.1, np.array([[1.05, 2.05], [4.75, 2.05],
                                                        [1.05, 2.05]]), 0.3,
                        names=["start", "B", "start"], regions=[None, room_b, None])
    # cells of B at least 3 cells (0.3 m) clear and connected to the start: columns
    # 28-37 left of the block (column 37 is 3 cells from column 40); the one nearest the
    # label point is column 37 on its row 20: (3.75, 2.05)
    np.testing.assert_allclose(tour.points[1], [3.75, 2.05])
    assert tour.unreachable == [] and tour.visited == ["start", "B", "start"]
    # straight along row 20 through the gap and back: 2 x 2.7 m
    steps = np.hypot(*np.diff(tour.path, axis=0).T)
    assert steps.sum() == pytest.approx(2 * 2.7)
    np.testing.assert_allclose(tour.path[:, 1], 2.05)
    assert tour.narrow_m == 0.0
    # room_tour: from the start to each room (a room outline, its label point) and back
    # label point (about (4.3, 2.0)) inside the block: B is visited on column 37 again
    tour = room_tour(gt, np.zeros(2), 0.1, np.array([1.05, 2.05]), [("B", room_b)], 0.3)
    assert tour.visited == ["start", "B", "start"]
    assert tour.points[1][0] == pytest.approx(3.75)
    np.testing.assert_allclose(tour.path[[0, -1]], [[1.05, 2.05], [1.05, 2.05]])


def test_room_tour_names_a_closed_room_instead_of_raising():
    from active_object_search.slam_eval.sim_drive import room_tour
    gt, room_b = _two_rooms_with_pocket()
    gt[29, :26] = 100  # rows 30-38 of A's columns become a closed room C
    room_c = np.array([[0.0, 2.95], [2.5, 2.95], [2.5, 4.0], [0.0, 4.0]])
    room_a = np.array([[0.0, 0.0], [2.5, 0.0], [2.5, 2.9], [0.0, 2.9]])
    tour = room_tour(gt, np.zeros(2), 0.1, np.array([1.05, 2.05]),
                     [("C", room_c), ("A", room_a), ("B", room_b)], 0.3)
    assert tour.unreachable == ["C"]
    assert tour.visited == ["start", "A", "start", "B", "start"]
    # every point of the path is one of the start's component, none in C
    assert tour.path[:, 1].max() < 2.9


def test_tour_squeezes_through_a_narrow_doorway_only_with_min_clearance():
    from active_object_search.slam_eval.sim_drive import UnreachableWaypoints, tour_through
    gt = np.zeros((40, 60), dtype=np.int8)
    gt[0, :] = gt[-1, :] = gt[:, 0] = gt[:, -1] = 100
    gt[:, 25] = 100
    gt[18:23, 25] = 0  # a 0.5 m gap, rows 18-22: its middle row 20 is 0.3 m from the jambs
    wps = np.array([[1.05, 2.05], [4.05, 2.05]])
    from active_object_search.slam_eval.sim_drive import plan_tour
    with pytest.raises(UnreachableWaypoints):
        plan_tour(gt, np.zeros(2), 0.1, wps, clearance=0.35)
    tour = tour_through(gt, np.zeros(2), 0.1, wps, 0.35, min_clearance=0.2)
    assert tour.unreachable == []
    np.testing.assert_allclose(tour.path[:, 1], 2.05)  # straight through the gap's middle
    assert np.hypot(*np.diff(tour.path, axis=0).T).sum() == pytest.approx(3.0)
    # cells of row 20 closer than 0.35 m (3.5 cells) to a jamb cell (rows 17 and 23 of
    # column 25): |dx| <= 1 (sqrt(1 + 9) < 3.5 < sqrt(4 + 9)), columns 24-26; the steps
    # touching them are 23-24, 24-25, 25-26, 26-27: 0.4 m
    assert tour.narrow_m == pytest.approx(0.4)


def test_align_rigid_recovers_a_known_transform():
    from active_object_search.slam_eval.sim_drive import align_rigid
    src = np.array([[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [0.0, 3.0]])
    th = math.radians(30.0)
    rot = np.array([[math.cos(th), -math.sin(th)], [math.sin(th), math.cos(th)]])
    dst = src @ rot.T + np.array([0.5, -0.2])
    theta, shift = align_rigid(src, dst)
    assert theta == pytest.approx(th)
    np.testing.assert_allclose(shift, [0.5, -0.2], atol=1e-12)


def test_endpoint_precision_counts_endpoints_near_obstacles():
    from active_object_search.slam_eval.sim_drive import endpoint_precision
    gt = np.zeros((20, 20), dtype=np.int8)
    gt[:, 15] = 100  # a wall at x = 1.5-1.6 m (cells of 0.1 m, origin 0)
    angles = np.array([0.0, 0.0, math.pi / 2])
    ranges = np.array([[1.25, 1.05, 0.5]])  # along x to 1.55 (wall) and 1.35; up to y 0.8
    valid = np.array([[True, True, True]])
    # endpoints (1.55, 0.3) in the wall cell, (1.35, 0.3) two cells off, (0.3, 0.8) far
    p = endpoint_precision(np.array([[0.3, 0.3, 0.0]]), ranges, angles, valid, gt,
                           np.zeros(2), 0.1)
    assert p == pytest.approx(1 / 3)
    # shifted 0.1 m to the right the second endpoint (1.45) is one cell off: counted
    p = endpoint_precision(np.array([[0.4, 0.3, 0.0]]), ranges, angles, valid, gt,
                           np.zeros(2), 0.1)
    assert p == pytest.approx(2 / 3)


def test_drive_hands_every_step_on_and_stops_after_backing_off_from_a_contact():
    """A path straight into a wall: the pursuit touches it, backs off 0.5 s and, with
    stop_on_collision, stops there (collided, not completed); on_step saw every step."""
    from active_object_search.sim.options import SimulatorOptions
    from active_object_search.sim.simulator import Simulator
    from active_object_search.sim.world import world_from_dict
    from active_object_search.slam_eval.sim_drive import drive
    world = world_from_dict({"name": "box", "rooms": [
        {"name": "a", "room_type": "kitchen", "polygon": [[0, 0], [3, 0], [3, 3], [0, 3]]}],
        "start_poses": {"1": [1.5, 1.5, 0]}})
    sim = Simulator(world, SimulatorOptions(), world.start("1"))
    sim.enabled.update(main=False, door=False)
    steps = []
    path = np.array([[1.5, 1.5], [2.5, 1.5], [3.5, 1.5]])
    log = drive(sim, path, max_time=60.0, on_step=steps.append, stop_on_collision=True)
    assert log.collided and not log.completed and sim.collisions == 1
    assert len(steps) == sim.step_count
    assert sim.pose.x < 3.0 - 0.06 - sim.options.drive.robot_radius   # backed off
    assert sim.time < 30.0


def test_drive_stands_still_for_stand_s_after_the_path_end():
    """stand_s appends a stand at rest to the drive: the same drive up to the stop, then
    2 s at the 10 Hz LIDAR = 20 more scans; braking from 0.3 m/s at 1 m/s^2 takes 0.3 s
    and v^2 / 2a = 0.045 m, after which truth and odometry stay exactly where they are
    (no motion, no odometry noise: the noise's variance is proportional to the motion)."""
    from active_object_search.sim.options import OdometryNoiseOptions, SimulatorOptions
    from active_object_search.sim.simulator import Simulator
    from active_object_search.sim.world import world_from_dict
    from active_object_search.slam_eval.sim_drive import drive
    world = world_from_dict({"name": "box", "rooms": [
        {"name": "a", "room_type": "kitchen", "polygon": [[0, 0], [4, 0], [4, 3], [0, 3]]}],
        "start_poses": {"1": [1.0, 1.5, 0]}})
    noise = OdometryNoiseOptions(alpha1=0.02, alpha2=0.005, alpha3=0.005, alpha4=0.001)
    options = SimulatorOptions(odometry_noise=noise)
    path = np.array([[1.0, 1.5], [2.0, 1.5], [3.0, 1.5]])
    logs, stops = [], []
    for stand in (0.0, 2.0):
        sim = Simulator(world, options, world.start("1"), rng=np.random.default_rng(3))
        sim.enabled.update(main=False, door=False)
        logs.append(drive(sim, path, max_time=60.0, stand_s=stand))
        stops.append(sim.pose)
    moving, stood = logs
    assert moving.completed and stood.completed
    n = len(moving.stamps)
    assert len(stood.stamps) == n + 20
    # the stand only appends: the drive itself is the same, draw for draw
    np.testing.assert_array_equal(stood.truth[:n], moving.truth)
    np.testing.assert_array_equal(stood.odometry[:n], moving.odometry)
    # the pursuit stops 0.1 m short of (3.0, 1.5), driving at 0.3 m/s along +x; braking
    # in 0.01 s steps, each lowering v by 0.01 m/s before it moves the robot, adds
    # 0.01 s x (0.29 + 0.28 + ... + 0.01) m/s = 0.0435 m (v^2 / 2a = 0.045 m continuous)
    assert stops[0].x == pytest.approx(2.9, abs=0.003)   # one 0.01 s step at 0.3 m/s
    braked = stops[1].x - stops[0].x
    assert braked == pytest.approx(0.0435, abs=2e-4)
    assert stood.truth[-1, 0] == stops[1].x
    # from 0.4 s into the stand on (the 4th stand scan), nothing moves any more
    np.testing.assert_array_equal(stood.truth[n + 4:], np.repeat(stood.truth[-1:], 16, axis=0))
    np.testing.assert_array_equal(stood.odometry[n + 4:],
                                  np.repeat(stood.odometry[-1:], 16, axis=0))
    assert stood.stamps[-1] - moving.stamps[-1] == pytest.approx(2.0, abs=1e-6)
