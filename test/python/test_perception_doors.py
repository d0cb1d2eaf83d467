"""Doorway detection (thesis 5.4.3, 6.3) on clouds and scans built for a doorway, a
wall without an opening and a blocked doorway."""
import math

import numpy as np
import pytest

from active_object_search.perception.door_detection import (DoorDetectionOptions,
                                                            Rectangle, detect_doorways,
                                                            laser_counts, projection_images,
                                                            size_ok)

OPTS = DoorDetectionOptions()
T = 0.15          # wall thickness
GAP = 0.9         # doorway width
STEP = 0.01       # surface sampling


def grid(a, b, step=STEP):
    return np.arange(a, b + 1e-9, step)


def surfaces(doorway=True):
    """Points of a wall along local y (face at x = 0, back at x = T) in local coords,
    as the upward camera at (-d, 0, 0.4) sees them from below."""
    pts = []
    half = GAP / 2 if doorway else 0.0
    ys_wall = np.concatenate([grid(-2.0, -half), grid(half, 2.0)]) if doorway else grid(-2, 2)
    zs = grid(0.5, 2.5)
    Y, Z = np.meshgrid(ys_wall, zs)
    pts.append(np.stack([np.zeros(Y.size), Y.ravel(), Z.ravel()], 1))      # wall face
    if doorway:
        X, Z = np.meshgrid(grid(0, T), grid(0.5, 2.0))
        for y in (-half, half):                                              # jambs
            pts.append(np.stack([X.ravel(), np.full(X.size, y), Z.ravel()], 1))
        X, Y = np.meshgrid(grid(0, T), grid(-half, half))
        pts.append(np.stack([X.ravel(), Y.ravel(), np.full(X.size, 2.0)], 1))  # lintel
        Y, Z = np.meshgrid(grid(-half, half), grid(2.0, 2.5))
        pts.append(np.stack([np.zeros(Y.size), Y.ravel(), Z.ravel()], 1))    # lintel face
    X, Y = np.meshgrid(grid(-2.0, 0.0), grid(-2.0, 2.0))
    pts.append(np.stack([X.ravel(), Y.ravel(), np.full(X.size, 2.5)], 1))    # ceiling
    return np.concatenate(pts)


def to_robot(local, d, s, theta):
    c, sn = math.cos(theta), math.sin(theta)
    xy = local[:, :2] + np.array([d, s])
    out = local.copy()
    out[:, 0] = c * xy[:, 0] - sn * xy[:, 1]
    out[:, 1] = sn * xy[:, 0] + c * xy[:, 1]
    return out


def camera_view(points, fov_deg=40.0, cam_z=0.4):
    """Keep points inside an upward cone of half angle fov_deg above the camera."""
    h = points[:, 2] - cam_z
    r = np.hypot(points[:, 0], points[:, 1])
    return points[(h > 0) & (r <= h * math.tan(math.radians(fov_deg)))]


def ray_cast(segments, angles, max_range=4.0):
    """Analytic 2D ray cast from the origin against segments (M, 2, 2)."""
    d = np.stack([np.cos(angles), np.sin(angles)], 1)            # (B, 2)
    p, q = segments[:, 0], segments[:, 1]
    e = q - p                                                    # (M, 2)
    den = d[:, None, 0] * e[None, :, 1] - d[:, None, 1] * e[None, :, 0]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (p[None, :, 0] * e[None, :, 1] - p[None, :, 1] * e[None, :, 0]) / den
        u = (p[None, :, 0] * d[:, None, 1] - p[None, :, 1] * d[:, None, 0]) / den
    ok = (np.abs(den) > 1e-12) & (t > 0) & (u >= 0) & (u <= 1)
    r = np.where(ok, t, np.inf).min(axis=1)
    r[r >= max_range] = np.inf
    return r


def laser_points(segments_local, d, s, theta):
    segs = np.stack([to_robot(np.c_[segments_local[:, i], np.zeros(len(segments_local))],
                              d, s, theta)[:, :2] for i in (0, 1)], 1)
    angles = np.arange(-math.radians(120), math.radians(120), math.radians(0.36))
    r = ray_cast(segs, angles)
    ok = np.isfinite(r)
    return np.stack([r[ok] * np.cos(angles[ok]), r[ok] * np.sin(angles[ok])], 1)


def wall_segments(doorway=True, blocked=False):
    half = GAP / 2
    segs = [[[0, -3], [0, -half]], [[0, half], [0, 3]]] if doorway else [[[0, -3], [0, 3]]]
    if doorway:
        segs += [[[0, -half], [T, -half]], [[0, half], [T, half]]]      # jambs
    if blocked:
        segs += [[[-0.1, -0.25], [-0.1, 0.25]]]                          # a box in the gap
    return np.array(segs, dtype=float)


@pytest.mark.parametrize("d,s,theta", [(0.6, 0.0, 0.0), (0.5, 0.2, math.radians(35)),
                                       (0.6, -0.1, math.radians(-100)),
                                       (0.6, 0.0, math.radians(115))])  # behind-left
def test_doorway_found_with_pose_within_5cm_and_5deg(d, s, theta):
    cloud = camera_view(to_robot(surfaces(True), d, s, theta))
    laser = laser_points(wall_segments(True), d, s, theta)
    result = detect_doorways(cloud, laser, OPTS)
    assert len(result.doorways) == 1, result
    door = result.doorways[0]
    c, sn = math.cos(theta), math.sin(theta)
    cx, cy = c * (d + T / 2) - sn * s, sn * (d + T / 2) + c * s
    assert math.hypot(door.x - cx, door.y - cy) < 0.05
    # 5.4.3: the doorway faces the robot's positive x direction
    expect = theta if math.cos(theta) > 0 else theta + math.pi
    err = math.atan2(math.sin(door.yaw - expect), math.cos(door.yaw - expect))
    assert abs(err) < math.radians(5)
    assert math.cos(door.yaw) > 0
    assert door.width == pytest.approx(GAP, abs=0.1)
    assert door.depth == pytest.approx(T, abs=0.06)


def test_wall_without_opening_gives_no_doorway():
    cloud = camera_view(to_robot(surfaces(False), 0.6, 0.0, 0.0))
    laser = laser_points(wall_segments(False), 0.6, 0.0, 0.0)
    result = detect_doorways(cloud, laser, OPTS)
    assert result.doorways == []


def test_blocked_doorway_is_rejected_by_the_red_area():
    cloud = camera_view(to_robot(surfaces(True), 0.6, 0.0, 0.0))
    laser = laser_points(wall_segments(True, blocked=True), 0.6, 0.0, 0.0)
    assert len(detect_doorways(cloud, laser_points(wall_segments(True), 0.6, 0.0, 0.0),
                               OPTS).doorways) == 1      # the same doorway, not blocked
    result = detect_doorways(cloud, laser, OPTS)
    assert result.doorways == []
    assert result.rejected_laser == 1


def test_doorway_without_walls_in_laser_is_rejected_by_the_green_area():
    cloud = camera_view(to_robot(surfaces(True), 0.6, 0.0, 0.0))
    result = detect_doorways(cloud, np.zeros((0, 2)), OPTS)
    assert result.doorways == [] and result.rejected_laser == 1


def test_projection_follows_listing_6_1():
    opts = DoorDetectionOptions(resolution=0.1, half_extent=1.0)
    pts = np.array([[0.05, 0.05, 2.0],     # band -> pixel (row 10, col 10)
                    [-0.95, 0.35, 1.0],    # below -> (13, 0)
                    [0.5, 0.5, 2.06],      # above the band: nowhere
                    [5.0, 0.0, 2.0],       # outside the image
                    [np.nan, 0.0, 2.0]])
    band, below = projection_images(pts, opts)
    assert band.shape == (20, 20)
    assert np.argwhere(band).tolist() == [[10, 10]]
    assert np.argwhere(below).tolist() == [[13, 0]]


def test_size_rule_of_section_6_3():
    def rect(w, d):
        return Rectangle(np.zeros(2), w, d, np.array([0.0, 1.0]), np.array([1.0, 0.0]))
    assert size_ok(rect(0.8, 0.1), OPTS)
    assert not size_ok(rect(0.8, 0.04), OPTS)   # d < 0.05
    assert not size_ok(rect(0.8, 0.51), OPTS)   # d > 0.5
    assert not size_ok(rect(0.59, 0.1), OPTS)   # w < 0.6


def test_laser_counts_areas_of_figure_6_4():
    r = Rectangle(np.array([1.0, 0.0]), 0.8, 0.1, np.array([0.0, 1.0]), np.array([1.0, 0.0]))
    pts = np.array([[1.0, 0.0], [0.6, 0.1], [1.5, -0.3],      # red: in the passage
                    [1.0, 0.5], [1.0, -0.9], [0.95, 1.04],    # green: beside the gap
                    [1.0, 1.2], [2.0, 0.0]])                  # neither
    assert laser_counts(r, pts, OPTS) == (3, 3)


def test_benchmark_evaluation_hand_case():
    from types import SimpleNamespace
    from active_object_search.perception.door_benchmark import evaluate
    doors = [SimpleNamespace(center=np.array([0.0, 0.0]), yaw=0.0),        # normal +y
             SimpleNamespace(center=np.array([5.0, 0.0]), yaw=math.pi / 2)]  # normal -x/+x
    dets = [(0.03, 0.04, math.pi / 2),        # 0.05 m from door 0, yaw exact
            (0.0, 0.3, -math.pi / 2 + 0.1),    # 0.3 m: not found, sets max error
            (9.0, 9.0, 0.0)]                   # far from both: false
    found, false, max_err, max_yaw = evaluate(dets, doors, tolerance=0.10)
    assert found.tolist() == [True, False]
    assert false == 1
    assert max_err == pytest.approx(0.3)
    assert max_yaw == pytest.approx(0.1)


def test_every_doorway_of_home_found_along_the_planned_route(capsys):
    """The simulator's own door camera and laser (ray cast, with noise) through both
    doorways of `home` and back, straight and 35 deg off the normals: each found within
    10 cm, no false doorway."""
    from active_object_search.perception.door_benchmark import run
    assert run("home", None, 0.10, seed=0, noise=True, verbose=False) == 0
    last = capsys.readouterr().out.strip().splitlines()[-1]
    assert last.startswith("doorways_found=4/4 false_doorways=0")
    assert "found_at_0deg=2/2 found_at_35deg=2/2" in last


def _one_door_world():
    from active_object_search.sim.world import world_from_dict
    return world_from_dict({
        "name": "door", "rooms": [
            {"name": "a", "room_type": "kitchen", "polygon": [[0, 0], [4, 0], [4, 4], [0, 4]]},
            {"name": "b", "room_type": "office", "polygon": [[0, 4], [4, 4], [4, 8], [0, 8]]}],
        "doorways": [{"name": "d", "rooms": ["a", "b"], "center": [2.0, 4.0], "width": 0.8}],
        "start_poses": {"1": [2.0, 2.0, 90]}})


def _planner(world, start):
    """The benchmark's planner over the world's ground-truth footprint map."""
    from active_object_search.perception.door_benchmark import simulator_options
    from active_object_search.sim.simulator import Simulator
    from active_object_search.slam_eval.sim_drive import FreeSpace
    sim = Simulator(world, simulator_options(0, False), start)
    body, origin = sim.ground_truth_map("footprint")
    return FreeSpace(body, origin, sim.options.map_resolution, 0.35,
                     min_clearance=sim.options.drive.robot_radius + 0.05)


def test_benchmark_crossing_points_at_the_angle():
    from active_object_search.perception.door_benchmark import crossing_points
    door = _one_door_world().doorways[0]
    # the wall runs along x (the doorway's yaw 0 or 180 deg, by the outline it was found
    # on): 35 deg off the normal the ends lie 0.8 m from the centre along
    # +-(cos 125, sin 125) deg (yaw 0) or +-(cos -55, sin -55) deg (yaw 180): the same line
    a, b = crossing_points(door, 0.8, angle_deg=35.0)
    s, c = math.sin(math.radians(35)), math.cos(math.radians(35))
    ends = sorted([tuple(a), tuple(b)])
    assert ends[0] == pytest.approx((2.0 - 0.8 * s, 4.0 + 0.8 * c))
    assert ends[1] == pytest.approx((2.0 + 0.8 * s, 4.0 - 0.8 * c))


def test_benchmark_route_starts_on_the_robots_side_by_path_length():
    from active_object_search.perception.door_benchmark import plan_route
    world = _one_door_world()
    space = _planner(world, world.start("1"))
    for start, near_y in (((2.0, 2.0), 4.0 - 0.8), ((1.0, 6.0), 4.0 + 0.8)):
        route = plan_route(world, space, start, 0.8)
        kinds = [(w.door, w.kind) for w in route.waypoints]
        assert kinds == [(0, "near"), (0, "far"), (0, "back")]
        near, far, back = (w.xy for w in route.waypoints)
        # the cells standing in for the crossing's ends: within half a cell of them
        assert near == pytest.approx((2.0, near_y), abs=0.04)
        assert far == pytest.approx((2.0, 8.0 - near_y), abs=0.04)
        assert np.array_equal(back, near)


def test_benchmark_crossing_end_comes_nearer_where_the_room_is_shallow():
    """A 6 x 6 m map at 0.05 m: a wall along y 2.95-3.05 with a doorway at x 1.6-2.4 and
    an obstacle from y 4.0 (the room behind is 0.95 m deep). With 0.25 m clearance
    (centre to centre: obstacle cells from y 4.025, wall cells to 3.025) the usable cells
    behind have centres y 3.275-3.775; the end 1.6 m behind, (2, 4.6), is 0.825 m from the
    nearest (over max_snap 0.5 m), the one 0.8 m behind, (2, 3.8), 0.025 m from (1.975 or
    2.025, 3.775). In front the 1.6 m end (2, 1.4) is a usable cell's corner."""
    import types
    from active_object_search.perception import door_benchmark as db
    from active_object_search.slam_eval.sim_drive import FreeSpace
    res = 0.05
    gt = np.zeros((120, 120), np.int8)
    ys = (np.arange(120) + 0.5) * res
    xs = (np.arange(120) + 0.5) * res
    gt[np.ix_((ys > 2.95) & (ys < 3.05), (xs < 1.6) | (xs > 2.4))] = 100
    gt[ys > 4.0, :] = 100
    gt[:, [0, -1]] = 100
    gt[[0, -1], :] = 100
    space = FreeSpace(gt, np.zeros(2), res, 0.25, min_clearance=0.25)
    door = types.SimpleNamespace(center=np.array([2.0, 3.0]), yaw=0.0, width=0.8)
    reach = np.flatnonzero(np.isfinite(space.search(space.snap((2.0, 1.0)))[0]))
    behind = db._crossing_end(space, reach, door, 1.6, 0.0, 1)
    before = db._crossing_end(space, reach, door, 1.6, 0.0, 0)
    assert abs(space.centres[behind][0] - 2.0) == pytest.approx(0.025)
    assert space.centres[behind][1] == pytest.approx(3.775)
    assert space.centres[before] == pytest.approx((2.0, 1.4), abs=0.03)
    old = db.END_FRACTIONS
    try:
        db.END_FRACTIONS = (1.0,)
        assert db._crossing_end(space, reach, door, 1.6, 0.0, 1) is None
    finally:
        db.END_FRACTIONS = old


def test_benchmark_route_in_lab_is_planned_through_free_space():
    """lab from start 1 (lab1): the scripted straight-line route went first to lab2's
    doorway, nearest in a straight line but behind lab1's wall, and jammed on a chair.
    The planned route takes lab1's own doorway first, each next doorway is the one whose
    nearer side is nearest along the planned path from where the robot is, every leg is
    a path over cells the robot's clearance away from the footprint map's obstacles, and
    each doorway is crossed there and back."""
    from active_object_search.perception.door_benchmark import _length, plan_route
    from active_object_search.sim.world import load_world
    world = load_world("lab")
    start = world.start("1")
    space = _planner(world, start)
    route = plan_route(world, space, (start.x, start.y), 0.8)
    names = [world.doorways[i].name for i in route.order]
    assert names == ["door_lab1_lab3", "door_lab4_lab3", "door_lab2_lab3",
                     "door_lab5_lab3"]
    assert route.unreachable == {}
    assert [w.kind for w in route.waypoints] == ["near", "far", "back"] * 4
    pos = space.snap((start.x, start.y))
    legs = []
    for k, i in enumerate(route.order):
        near, far, back = route.waypoints[3 * k: 3 * k + 3]
        door = world.doorways[i]
        normal = np.array([-math.sin(door.yaw), math.cos(door.yaw)])
        # the two ends on opposite sides of the wall, 0.8 m from it (a cell's rounding)
        vn, vf = (near.xy - door.center) @ normal, (far.xy - door.center) @ normal
        assert vn * vf < 0 and abs(vn) == pytest.approx(0.8, abs=0.04)
        assert np.array_equal(back.xy, near.xy)
        # greedy by path length: no doorway left had a nearer side nearer along the path
        for j in route.order[k + 1:]:
            for wp in route.waypoints:
                if wp.door == j:
                    other = _length(space.path(pos, wp.cell))
                    assert route.lengths[k] <= other + 1e-9
        legs += [space.path(pos, near.cell), space.path(near.cell, far.cell),
                 space.path(far.cell, near.cell)]
        pos = near.cell
    h, w = space.usable.shape
    for leg in legs:
        assert leg is not None and len(leg) > 1
        cells = np.floor((leg - space.centres[0] + 0.025) / 0.05).astype(int)
        assert space.dist[cells[:, 1], cells[:, 0]].min() >= space.min_clearance - 1e-9
        steps = np.hypot(*np.diff(leg, axis=0).T)
        assert steps.max() <= 0.05 * math.sqrt(2) + 1e-9       # 8-connected


def test_benchmark_miss_reasons():
    from active_object_search.perception.door_benchmark import DoorChecker, miss_reason
    world = _one_door_world()
    checker = DoorChecker(None, world.doorways, OPTS, None)
    checker.closest[0] = 2.5
    assert miss_reason(0, checker, ["near timeout at (2.00, 2.00)"], None, OPTS) == \
        "never reached: closest approach 2.50 m; skipped: near timeout at (2.00, 2.00)"
    assert miss_reason(0, checker, [], "no cell", OPTS) == "never reached: no cell"
    checker.closest[0] = 0.3
    assert miss_reason(0, checker, [], None, OPTS).startswith("never under the lintel")
    checker.seen[0] += [("size", 2.3, 0.12, -1, -1), ("clipped", 1.2, 0.12, -1, -1),
                        ("laser", 0.8, 0.12, 9, 40), ("laser", 0.8, 0.12, 6, 12)]
    assert miss_reason(0, checker, [], None, OPTS) == (
        "lintel seen but rejected: size 1 (w up to 2.30 > max_width 2.00 m); clipped 1 "
        "(w 1.20-1.20 m seen); laser 2 (red 6-9, needs < 5; green 12-40, needs > 30)")


def test_benchmark_no_noise_turns_odometry_drift_off():
    # --no-noise used to drop only the simulator's generator; the odometry kept its own
    from active_object_search.perception.door_benchmark import run_case
    world = _one_door_world()
    start = world.start("1")
    case = run_case(world, start, 0.0, 0.10, seed=0, noise=False, verbose=False)
    assert case.drift < 1e-9          # exact up to rounding (the same increments)
    assert case.found.tolist() == [True] and case.false == 0 and case.max_err < 0.05
    assert case.reasons == {}
    noisy = run_case(world, start, 0.0, 0.10, seed=0, noise=True, verbose=False)
    assert noisy.drift > 0.0


def _sim_views(robot_x):
    """Door camera cloud (organized, robot frame) and laser points of the simulator,
    robot at (robot_x, 3.75) facing +y under a doorway centred at (2, 4), 0.8 m wide."""
    from active_object_search.sim.options import DoorCameraOptions, LidarOptions
    from active_object_search.sim.scene import Scene
    from active_object_search.sim.sensors import DepthCamera, Lidar
    from active_object_search.sim.world import world_from_dict
    from active_object_search.perception.scan_filter import scan_points
    world = world_from_dict({
        "name": "door", "rooms": [
            {"name": "a", "room_type": "kitchen", "polygon": [[0, 0], [4, 0], [4, 4], [0, 4]]},
            {"name": "b", "room_type": "office", "polygon": [[0, 4], [4, 4], [4, 8], [0, 8]]}],
        "doorways": [{"name": "d", "rooms": ["a", "b"], "center": [2.0, 4.0], "width": 0.8}]})
    scene = Scene(world)
    cam, lidar = DepthCamera(DoorCameraOptions()), Lidar(LidarOptions())
    yaw = math.pi / 2
    cloud = cam.render(scene, robot_x, 3.75, yaw).points.astype(float)
    cloud = cloud @ cam.r_base_optical.T + cam.mount
    r = lidar.true_ranges(scene, robot_x, 3.75, yaw)
    xy, _ = scan_points(r, lidar.angle_min, lidar.angle_increment, 0.02, 4.0)
    return cloud, xy + lidar.mount[:2]


def test_simulated_doorway_found_when_whole_and_skipped_when_clipped():
    # centred: the whole lintel is in view; doorway centre (2, 4) is 0.25 m ahead
    cloud, laser = _sim_views(2.0)
    res = detect_doorways(cloud, laser, OPTS)
    assert len(res.doorways) == 1
    d = res.doorways[0]
    assert math.hypot(d.x - 0.25, d.y) < 0.03 and abs(d.yaw) < math.radians(3)
    # 0.3 m to the side the whole lintel is still in view: the camera 1.55 m below it
    # sees +-1.55 tan 29 deg = +-0.86 m across (it saw +-0.53 m from a 1.05 m mount)
    cloud, laser = _sim_views(2.3)
    res = detect_doorways(cloud, laser, OPTS)
    assert len(res.doorways) == 1 and res.rejected_clipped == 0
    assert math.hypot(res.doorways[0].x - 0.25, res.doorways[0].y - 0.3) < 0.03
    # 0.6 m to the side the lintel (robot y 0.2 .. 1.0 m) runs out of the view at about
    # 0.83 m (band bottom 1.5 m above the camera): the 0.62 m seen would still pass the
    # size rule, with its centre 0.05 m off
    cloud, laser = _sim_views(2.6)
    import dataclasses
    no_jambs = dataclasses.replace(OPTS, laser_jambs=False)
    res = detect_doorways(cloud, laser, no_jambs)
    assert res.doorways == [] and res.rejected_clipped == 1
    # clipped at one end only: that end is taken from the jamb the laser sees (at robot
    # y 0.6 + 0.4 = 1.0 m), the other from the image: the whole doorway, centre (0.25, 0.6)
    res = detect_doorways(cloud, laser, OPTS)
    assert len(res.doorways) == 1 and res.rejected_clipped == 0
    d = res.doorways[0]
    assert math.hypot(d.x - 0.25, d.y - 0.6) < 0.03 and d.width == pytest.approx(0.8, abs=0.04)
    loose = detect_doorways(cloud, laser, dataclasses.replace(no_jambs, reject_clipped=False))
    assert len(loose.doorways) == 1
    assert loose.doorways[0].width < 0.7
    assert math.hypot(loose.doorways[0].x - 0.25, loose.doorways[0].y - 0.6) > 0.04


def _one_door_dict():
    return {"name": "door", "rooms": [
        {"name": "a", "room_type": "kitchen", "polygon": [[0, 0], [4, 0], [4, 4], [0, 4]]},
        {"name": "b", "room_type": "office", "polygon": [[0, 4], [4, 4], [4, 8], [0, 8]]}],
        "doorways": [{"name": "d", "rooms": ["a", "b"], "center": [2.0, 4.0],
                      "width": 0.8}],
        "start_poses": {"1": [2.0, 2.0, 90]}}


@pytest.mark.parametrize("jobs", [1, 2])
def test_benchmark_homes_mode_one_line_per_world_and_a_summary(tmp_path, capsys, jobs):
    """--homes: the world files of a folder sorted by name (summary.yaml left out), one
    line per world, a world that does not load reported and counted, and the summary
    line of issue 20 over the others."""
    import yaml
    from active_object_search.perception.door_benchmark import main
    (tmp_path / "a_door.yaml").write_text(yaml.safe_dump(_one_door_dict()))
    bad = dict(_one_door_dict(), doorways=[{"name": "d", "rooms": ["a", "nowhere"],
                                             "center": [2.0, 4.0], "width": 0.8}])
    (tmp_path / "b_bad.yaml").write_text(yaml.safe_dump(bad))
    (tmp_path / "c_door.yaml").write_text(yaml.safe_dump(_one_door_dict()))
    (tmp_path / "summary.yaml").write_text("imported: 3\n")
    rc = main(["--homes", str(tmp_path), "--limit", "2", "--angles", "0",
               "--jobs", str(jobs)])
    lines = capsys.readouterr().out.strip().splitlines()
    assert rc == 1                                        # one world failed
    assert lines[0].startswith("world a_door: doorways_found=1/1 false_doorways=0")
    assert lines[1].startswith("world b_bad: failed: ") and "nowhere" in lines[1]
    assert not any("c_door" in ln for ln in lines)        # --limit 2
    assert lines[-2].startswith("worlds_failed=1 ")
    last = lines[-1].split()
    assert last[:3] == ["homes=1", "doorways_found=1/1", "false_doorways=0"]
    assert last[3].startswith("max_error_m=") and float(last[3].split("=")[1]) < 0.05


def test_benchmark_reason_kinds():
    from active_object_search.perception.door_benchmark import reason_kinds
    assert reason_kinds("never reached: closest approach 2.50 m") == ["never reached"]
    assert reason_kinds("never under the lintel: no band rectangle within 0.5 m of its "
                        "centre (closest approach 0.30 m); skipped: far timeout") == \
        ["never under the lintel"]
    assert reason_kinds("lintel seen but rejected: size 1 (w up to 2.30 > max_width 2.00 "
                        "m); laser 2 (red 6-9, needs < 5; green 12-40, needs > 30); "
                        "skipped: near collision at (1.00, 2.00)") == ["size", "laser"]
    assert reason_kinds("lintel seen but rejected: clipped 3 (w 1.20-1.40 m seen)") == \
        ["clipped"]


def test_benchmark_expects_no_doorway_at_an_opening_without_lintel():
    """An opening with lintel_height = wall_height is a passage: no lintel in the band,
    nothing detected, and the benchmark does not count it (0 of 0, no false doorway)."""
    from active_object_search.perception.door_benchmark import run_case
    from active_object_search.sim.world import world_from_dict
    data = _one_door_dict()
    data["doorways"][0]["lintel_height"] = 2.5
    world = world_from_dict(data)
    case = run_case(world, world.start("1"), 0.0, 0.10, seed=0, noise=False, verbose=False)
    assert case.found.tolist() == [] and case.false == 0 and case.reasons == {}
    assert "no lintel (a passage; not expected)" in case.lines[0]


def _organized(xs, ys, z_of):
    """An organized (H, W, 3) cloud in the robot frame: one point straight above each
    floor position (x along columns, y along rows) at the height z_of(x, y) gives: what
    an upward camera sees there (a lintel's underside 2.0 m, a wall 1.0 m: below the
    band, the ceiling 2.5 m)."""
    X, Y = np.meshgrid(xs, ys)
    return np.stack([X, Y, z_of(X, Y)], axis=2)


def _line(a, b, step=0.01):
    a, b = np.asarray(a, float), np.asarray(b, float)
    n = max(2, int(round(np.linalg.norm(b - a) / step)) + 1)
    return a + np.linspace(0.0, 1.0, n)[:, None] * (b - a)


@pytest.mark.parametrize("wall_x", [0.3, 0.0, -0.3])
def test_lintel_wider_than_the_frame_in_three_frames(wall_x):
    """A 1.8 m lintel (robot y -0.8 .. 1.0, centre 0.1; wall 0.12 m thick at robot x
    wall_x) seen in three frames of a drive through it, each frame covering robot y
    -0.6 .. 0.6 only: both ends run out of every frame. The jambs come from the laser
    (the wall faces beyond y -0.8 and 1.0, the jamb faces; the beams between the lintel's
    visible ends and the jambs reach the far walls 2 m off): the doorway at (wall_x, 0.1),
    1.8 m wide, in each frame; without laser_jambs every frame is rejected as clipped,
    and so is every frame but the one with the laser under the lintel (wall_x 0, which
    sees the jamb faces along the wall) when the laser saw nothing through the gap."""
    import dataclasses
    half_t = 0.06
    xs = np.arange(-0.445, 0.45, 0.01)
    ys = np.arange(-0.595, 0.6, 0.01)

    def z_of(X, Y):
        in_wall = np.abs(X - wall_x) <= half_t
        lintel = in_wall & (Y >= -0.8) & (Y <= 1.0)
        return np.where(lintel, 2.0, np.where(in_wall, 1.0, 2.5))

    cloud = _organized(xs, ys, z_of)
    laser = np.concatenate(
        [_line((wall_x + s, -3.0), (wall_x + s, -0.8)) for s in (-half_t, half_t)]
        + [_line((wall_x + s, 1.0), (wall_x + s, 3.0)) for s in (-half_t, half_t)]
        + [_line((wall_x - half_t, y), (wall_x + half_t, y)) for y in (-0.8, 1.0)]
        # the rooms' far walls 2 m off: what the beams through the doorway reach
        + [_line((wall_x + s, -6.0), (wall_x + s, 6.0)) for s in (-2.0, 2.0)])
    res = detect_doorways(cloud, laser, OPTS)
    assert len(res.doorways) == 1
    d = res.doorways[0]
    assert d.x == pytest.approx(wall_x, abs=0.02) and d.y == pytest.approx(0.1, abs=0.03)
    assert d.width == pytest.approx(1.8, abs=0.04) and abs(d.yaw) < math.radians(2)
    off = detect_doorways(cloud, laser, dataclasses.replace(OPTS, laser_jambs=False))
    assert off.doorways == [] and off.rejected_clipped == 1
    blind = laser[np.abs(laser[:, 0] - wall_x) < 1.0]      # no far walls
    unseen = detect_doorways(cloud, blind, OPTS)
    assert len(unseen.doorways) == (1 if wall_x == 0.0 else 0)


def test_l_shaped_lintel_blob_is_split_per_wall_direction():
    """Two doorways meeting at a corner: wall A along robot y at x = 0.5 (door A from y 0
    to the corner at y 0.8), wall B along x at y = 0.8 (door B from the corner at x 0.5
    to x 1.3), both 0.12 m thick: their lintels and the corner square above both form one
    L-shaped blob, whose 0.86 x 0.86 m rectangle fails the size rule (d > 0.5 m). Split
    per wall direction (the corner to neither arm): door A at (0.5, 0.37) facing +x
    (true centre 0.4: the arm ends at B's face, 0.06 m short of the corner's centre
    line), door B at (0.93, 0.8) facing +y (true 0.9)."""
    import dataclasses
    h = 0.06
    xs = np.arange(-0.495, 2.0, 0.01)
    ys = np.arange(-0.995, 1.6, 0.01)

    def z_of(X, Y):
        wall_a = np.abs(X - 0.5) <= h
        wall_b = (np.abs(Y - 0.8) <= h) & (X >= 0.5 - h)
        lintel = (wall_a & (Y >= 0.0) & (Y <= 0.8 + h)) | (wall_b & (X <= 1.3))
        wall = (wall_a & (Y < 0.0)) | (wall_b & (X > 1.3))
        return np.where(lintel, 2.0, np.where(wall, 1.0, 2.5))

    cloud = _organized(xs, ys, z_of)
    laser = np.concatenate(
        [_line((0.5 + s, -1.0), (0.5 + s, 0.0)) for s in (-h, h)]
        + [_line((0.5 - h, 0.0), (0.5 + h, 0.0))]
        + [_line((1.3, 0.8 + s), (2.5, 0.8 + s)) for s in (-h, h)]
        + [_line((1.3, 0.8 - h), (1.3, 0.8 + h))])
    res = detect_doorways(cloud, laser, OPTS)
    got = sorted(res.doorways, key=lambda d: d.x)
    assert len(got) == 2
    a, b = got
    assert (a.x, a.y) == pytest.approx((0.5, 0.37), abs=0.03) and abs(a.yaw) < 0.05
    assert (b.x, b.y) == pytest.approx((0.93, 0.8), abs=0.03)
    assert b.yaw == pytest.approx(math.pi / 2, abs=0.05)
    assert a.width == pytest.approx(0.74, abs=0.04) and b.width == pytest.approx(0.74, abs=0.04)
    whole = detect_doorways(cloud, laser, dataclasses.replace(OPTS, split_bends=False))
    assert whole.doorways == [] and whole.rejected_size == 1


def test_benchmark_detection_options_over_the_config():
    """--detection NAME=VALUE reaches the detection: with min_width 0.9 the 0.8 m doorway
    is missed by the size rule (and named so); a name that is no option is refused."""
    from active_object_search.perception.door_benchmark import main, run_case
    world = _one_door_world()
    case = run_case(world, world.start("1"), 0.0, 0.10, seed=0, noise=False, verbose=False,
                    detection={"min_width": 0.9})
    assert case.found.tolist() == [False]
    assert case.reasons[0].startswith("lintel seen but rejected: size ")
    assert "< min_width 0.90 m" in case.reasons[0]
    with pytest.raises(SystemExit) as exc:
        main(["--detection", "no_such_option=1"])
    assert exc.value.code == 2


def test_laser_gap_needs_a_beam_near_each_end_of_a_narrow_sector():
    """The wall line y = 1 (a 0.1 m deep rectangle centred at (0.5, 1) along x), the laser
    at the origin: the lintel's visible end u = 2.0 lies at atan2(1, 2.5) = 21.80 deg, the
    jamb u = 2.1 at atan2(1, 2.6) = 21.04 deg, 0.76 deg apart (under the 2 deg gap). With
    beams only behind the robot (the ends in its blind sector) nothing was seen: false;
    with the two wall points themselves, each beam reaching the line: true."""
    from active_object_search.perception.door_detection import Rectangle, _gap_seen
    rect = Rectangle(np.array([0.5, 1.0]), 1.0, 0.1, np.array([1.0, 0.0]),
                     np.array([0.0, 1.0]))
    behind = np.array([[0.0, -1.0], [-0.5, -1.0], [-1.0, -0.2]])
    assert not _gap_seen(rect, 2.0, 2.1, behind, OPTS)
    seen = np.vstack([behind, [[2.5, 1.0], [2.6, 1.0]]])
    assert _gap_seen(rect, 2.0, 2.1, seen, OPTS)
