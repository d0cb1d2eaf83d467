"""The oracle time of a search: hand-made worlds whose answer follows from the camera
geometry (thesis 5.2 mount and field of view) and the navigation limits."""
import math

import numpy as np
import pytest
import yaml

from active_object_search import config_path
from active_object_search.evaluation.oracle import (OracleOptions, drivable_cells, oracle,
                                                    path_turning)
from active_object_search.sim.options import CameraOptions
from active_object_search.sim.scene import Scene, grid_spec
from active_object_search.sim.sensors import DepthCamera
from active_object_search.sim.world import world_from_dict

CAM = DepthCamera(CameraOptions())   # mount (0.05, 0, 1.0), 7.5 deg down, 0.55-3.5 m
OPT = OracleOptions()


def room(objects, furniture=(), size=(6.0, 4.0)):
    w, h = size
    return world_from_dict({
        "name": "oracle_room",
        "rooms": [{"name": "a", "room_type": "kitchen",
                   "polygon": [[0, 0], [w, 0], [w, h], [0, h]]}],
        "furniture": list(furniture), "objects": objects})


def centre(world, x, y):
    """The centre of the oracle grid's cell holding (x, y)."""
    origin, _, _ = grid_spec(world, 0.05)
    return tuple(float(v) for v in origin + (np.floor((np.array([x, y]) - origin) / 0.05)
                                             + 0.5) * 0.05)


MUG = {"name": "cup_a", "class": "cup", "position": [5.0, 2.0, 0.9],
       "size": [0.08, 0.08, 0.1]}


def test_defaults_are_the_navigation_servers_limits():
    with open(config_path("navigation.yaml")) as f:
        nav = yaml.safe_load(f)
    assert OPT.max_vel_x == nav["controller"]["max_vel_x"]
    assert OPT.max_vel_theta == nav["controller"]["max_vel_theta"]
    assert OPT.clearance == pytest.approx(nav["costmap"]["robot_radius"]
                                          + nav["costmap"]["footprint_padding"])


def test_path_turning_by_hand():
    assert path_turning([[0, 0], [2, 0]], 0.0, 0.0, 0.25) == pytest.approx(0.0)
    # onto +x from +y: pi/2, then left onto +y at the corner: pi/2, final heading +y
    assert path_turning([[0, 0], [1, 0], [1, 1]], math.pi / 2, math.pi / 2, 0.25) \
        == pytest.approx(math.pi)
    # no path: straight from the start heading to the final one, the short way round
    assert path_turning([[1, 1]], 0.1, -0.1, 0.25) == pytest.approx(0.2)
    assert path_turning([[1, 1]], 3.0, -3.0, 0.25) == pytest.approx(2 * math.pi - 6.0)


def test_drivable_cells_keep_the_clearance():
    grid = np.zeros((1, 21), dtype=np.int8)
    grid[0, 0] = 100
    # cell k is k * 0.05 m from the obstacle's centre; more than 0.23 m: k >= 5
    assert np.flatnonzero(drivable_cells(grid, 0.05, 0.23))[0] == 5


def test_driving_straight_until_the_object_is_in_depth_range():
    probe = room([MUG])
    sx, sy = centre(probe, 1.0, 2.0)
    world = room([dict(MUG, position=[5.0, sy, 0.9])])   # the cup on the start's row
    # facing the cup, the optical axis is 7.5 deg down and the cup 0.1 m below the
    # camera, so its depth is D cos 7.5 + 0.1 sin 7.5 for a horizontal distance D from
    # the camera; depth <= 3.5 m needs D <= 3.5170 m, the camera 0.05 m ahead of the
    # robot's centre: the robot at x >= 5 - 0.05 - 3.5170 = 1.4330, i.e. the first cell
    # centre there; the drive to it at 0.4 m/s, no turn
    pitch = math.radians(7.5)
    need = 5.0 - 0.05 - (3.5 - 0.1 * math.sin(pitch)) / math.cos(pitch)
    assert need == pytest.approx(1.4330, abs=1e-4)
    first = sx + math.ceil((need - sx) / 0.05) * 0.05
    res = oracle(world, Scene(world), CAM, (sx, sy, 0.0), "cup_a")
    assert res.view_pose[0] == pytest.approx(first)
    assert res.path_m == pytest.approx(first - sx)
    assert res.turn_rad == pytest.approx(0.0, abs=1e-9)
    assert res.time_s == pytest.approx((first - sx) / 0.4)


def test_turning_on_the_spot_when_the_object_is_behind():
    probe = room([MUG])
    sx, sy = centre(probe, 3.0, 2.0)
    world = room([dict(MUG, position=[1.5, sy, 0.9])])
    # facing +x the cup is behind; turned round, the camera is about 3 - 0.05 - 1.5 =
    # 1.45 m from it: in range, so the oracle turns pi on the spot at 0.5 rad/s
    res = oracle(world, Scene(world), CAM, (sx, sy, 0.0), "cup_a")
    assert res.path_m == pytest.approx(0.0)
    assert res.time_s == pytest.approx(math.pi / 0.5)


def test_a_screen_makes_the_robot_drive_round_it():
    # a 2 m high screen across x = 3 from y = 0 to 3.2 hides the cup at (5, 1) from the
    # whole left side except over the top end; the oracle's view pose must see the cup
    # past the screen's end (checked with the segment-box geometry here) and take longer
    # than in the open room
    screen = {"name": "screen", "kind": "box", "center": [3.0, 1.6],
              "size": [0.1, 3.2, 2.0]}
    cup = dict(MUG, position=[5.0, 1.0, 0.9])
    open_world, screened = room([cup]), room([cup], [screen])
    start = centre(open_world, 1.0, 1.0) + (0.0,)
    t_open = oracle(open_world, Scene(open_world), CAM, start, "cup_a")
    t_screen = oracle(screened, Scene(screened), CAM, start, "cup_a")
    assert t_screen.time_s > t_open.time_s + 1.0
    x, y, yaw = t_screen.view_pose
    if x < 3.0:
        # the line of sight in the plane crosses x = 3 above the screen's end
        t = (3.0 - x) / (5.0 - x)
        assert y + t * (1.0 - y) > 3.2
    assert abs(math.atan2(1.0 - y, 5.0 - x) - yaw) < 1e-9


def test_object_in_a_closed_box_has_no_oracle():
    crate = {"name": "crate", "kind": "box", "center": [4.0, 2.0], "size": [0.6, 0.6, 1.5]}
    world = room([dict(MUG, position=[4.0, 2.0, 0.9])], [crate])
    res = oracle(world, Scene(world), CAM, (1.0, 2.0, 0.0), "cup_a")
    assert res.time_s == math.inf and res.view_pose is None and res.view_poses == 0


def test_bad_options_are_refused():
    with pytest.raises(ValueError, match="max_vel_x"):
        OracleOptions(max_vel_x=0.0)


def test_object_samples_follow_the_boxs_yaw():
    from active_object_search.evaluation.oracle import object_samples
    pts = object_samples(np.array([1.0, 2.0, 0.5]), np.array([0.5, 0.1, 0.2]),
                         yaw=math.pi / 2, shrink=1.0)
    assert pts.shape == (9, 3)
    np.testing.assert_allclose(pts[0], [1.0, 2.0, 0.5])
    # turned 90 deg, the 0.5 m length lies along y: corners at y = 2 +- 0.25, x = 1 +- 0.05
    np.testing.assert_allclose(sorted(set(np.round(pts[1:, 1], 6))), [1.75, 2.25])
    np.testing.assert_allclose(sorted(set(np.round(pts[1:, 0], 6))), [0.95, 1.05])


def test_a_half_hidden_object_is_seen_past_its_cover():
    # a 0.4 m long cup-height box hidden at its centre by a thin post in front of it: the
    # centre ray is blocked, the box's ends are not, so the oracle finds a pose at once
    post = {"name": "post", "kind": "box", "center": [3.9, 2.0], "size": [0.04, 0.06, 1.5]}
    long_box = {"name": "cup_a", "class": "cup", "position": [4.2, 2.0, 0.85],
                "size": [0.1, 0.4, 0.1]}
    from active_object_search.evaluation.oracle import object_samples, visible_from
    probe = room([long_box], [post])
    sx, sy = centre(probe, 1.0, 2.0)
    long_box["position"] = [4.2, sy, 0.85]
    post["center"] = [3.9, sy]
    world = room([long_box], [post])
    scene = Scene(world)
    obj = world.object_named("cup_a")
    samples = object_samples(obj.center, obj.size, obj.yaw)
    owner = scene.owner_index("cup_a")
    here = np.array([[sx, sy]])
    assert not visible_from(scene, CAM, owner, samples[:1], here)[0][0]   # centre hidden
    assert visible_from(scene, CAM, owner, samples, here)[0][0]           # ends are not
    res = oracle(world, scene, CAM, (sx, sy, 0.0), "cup_a")
    assert res.path_m == pytest.approx(0.0) and res.time_s == pytest.approx(0.0)
