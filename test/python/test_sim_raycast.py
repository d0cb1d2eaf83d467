"""Analytic ray casts through the Embree scene and the sensor models."""
import math

import numpy as np
import pytest

from active_object_search.sim.options import CameraOptions, DoorCameraOptions, LidarOptions
from active_object_search.sim.scene import Scene, cast_boxes_numpy, ground_truth_map
from active_object_search.sim.sensors import DepthCamera, Lidar, beam_angles
from active_object_search.sim.world import load_world, world_from_dict

T = 0.1   # wall thickness of the test worlds: inner faces 0.05 inside the outline


def room_world(furniture=(), objects=(), doorways=()):
    return world_from_dict({
        "name": "test", "wall_thickness": T,
        "rooms": [{"name": "a", "room_type": "office",
                   "polygon": [[0, 0], [6, 0], [6, 4], [0, 4]]},
                  {"name": "b", "room_type": "corridor",
                   "polygon": [[0, 4], [6, 4], [6, 6], [0, 6]]}],
        "doorways": list(doorways), "furniture": list(furniture), "objects": list(objects),
    }, "test")


def test_lidar_beam_against_wall_at_known_distance_and_angle():
    scene = Scene(room_world())
    lidar = Lidar(LidarOptions(range_noise=0.0))
    ranges = lidar.scan(scene, 3.0, 2.0, 0.0)
    # straight ahead: the inner face of the wall x = 6 is at 6 - 0.05 - 3 = 2.95 m
    mid = len(ranges) // 2
    assert lidar.angles[mid] == pytest.approx(0.0, abs=1e-12)
    assert ranges[mid] == pytest.approx(2.95, abs=1e-4)
    # a beam at angle a hits the same wall at 2.95 / cos(a) while that is below y = 3.95
    for k in (20, 50, 80):
        a = lidar.angles[mid + k]
        assert ranges[mid + k] == pytest.approx(2.95 / math.cos(a), abs=1e-4)
    # robot turned by 90 deg: ahead is the wall y = 4 -> 1.95 m
    ranges = lidar.scan(scene, 3.0, 2.0, math.pi / 2)
    assert ranges[mid] == pytest.approx(1.95, abs=1e-4)


def test_lidar_no_return_beyond_range_reported_as_driver_does():
    w = world_from_dict({"name": "big", "rooms": [{"name": "a", "room_type": "office",
                         "polygon": [[0, 0], [20, 0], [20, 3], [0, 3]]}]}, "t")
    lidar = Lidar(LidarOptions(range_noise=0.0, no_return_value=0.0))
    ranges = lidar.scan(Scene(w), 2.0, 1.5, 0.0)
    mid = len(ranges) // 2
    assert ranges[mid] == 0.0     # the wall is 17.94 m away: no return
    # sideways the wall y = 3 is 1.5 - 0.06 = 1.44 m away (default thickness 0.12)
    left = int(np.argmin(np.abs(lidar.angles - math.pi / 2)))
    assert ranges[left] == pytest.approx(1.44 / math.sin(lidar.angles[left]), abs=1e-4)


def test_beam_angles_of_the_urg_04lx():
    a = beam_angles(LidarOptions())
    assert len(a) == 667                              # floor(240 / 0.36) + 1
    assert np.diff(a) == pytest.approx(np.full(666, math.radians(0.36)))
    assert a[0] == pytest.approx(-a[-1])
    assert math.degrees(a[-1]) == pytest.approx(119.88)


def test_table_seen_by_lidar_only_at_its_legs():
    # table 1.0 x 0.6 at (3, 2): legs 0.05 square at the corners, top at 0.71..0.75
    table = {"name": "t", "kind": "table", "center": [3, 2], "size": [1.0, 0.6, 0.75]}
    scene = Scene(room_world(furniture=[table]))
    lidar = Lidar(LidarOptions(range_noise=0.0))
    # from (1, 2.275), looking along +x: the leg at x 2.5..2.55, y 2.25..2.3 is hit
    ranges = lidar.scan(scene, 1.0, 2.275, 0.0)
    mid = len(ranges) // 2
    assert ranges[mid] == pytest.approx(1.5, abs=1e-4)
    # from (1, 2.0): the beam passes between the legs to the wall x = 6
    ranges = lidar.scan(scene, 1.0, 2.0, 0.0)
    assert ranges[mid] == 0.0          # 4.95 m is beyond the 4 m range: no return
    dist = scene.cast(np.array([1.0, 2.0, 0.15]), np.array([[1.0, 0.0, 0.0]])).distance
    assert dist[0] == pytest.approx(4.95, abs=1e-4)
    # at 0.73 m the same ray hits the top's edge at x = 2.5
    hit = scene.cast(np.array([1.0, 2.0, 0.73]), np.array([[1.0, 0.0, 0.0]]))
    assert hit.distance[0] == pytest.approx(1.5, abs=1e-4)
    assert scene.owners[hit.owner[0]].name == "t"
    # and the ground-truth map (LIDAR slice) marks the legs, not the top
    grid, origin = ground_truth_map(room_world(furniture=[table]), scene.boxes, 0.05, 0.15)
    def cell(x, y):
        return grid[int((y - origin[1]) / 0.05), int((x - origin[0]) / 0.05)]
    assert cell(2.52, 1.72) == 100 and cell(3.0, 2.0) == 0
    assert cell(1.0, 1.0) == 0 and cell(6.0, 2.0) == 100 and cell(6.3, 2.0) == -1


def test_doorway_lintel_seen_by_the_door_camera():
    door = {"name": "d", "rooms": ["a", "b"], "center": [3.0, 4.0], "width": 0.9}
    world = room_world(doorways=[door])
    scene = Scene(world)
    # the LIDAR passes through the gap: from (3, 2) looking +y, the next wall is y = 6
    lidar = Lidar(LidarOptions(range_noise=0.0))
    mid = len(lidar.angles) // 2
    assert lidar.scan(scene, 3.0, 2.0, math.pi / 2)[mid] == pytest.approx(3.95, abs=1e-4)
    # mounted at 1.05 m (the hand-worked depths below; the default mount is lower)
    opt = DoorCameraOptions(depth_noise=0.0, mount_xyz=[-0.05, 0.0, 1.05])
    cam = DepthCamera(opt)
    # robot standing in the doorway: straight up is the lintel's bottom at 2.0 m, i.e.
    # 2.0 - 1.05 = 0.95 m above the camera; off the door the ceiling at 2.5 m (1.45 m)
    frame = cam.render(scene, 3.0 + 0.05, 4.0, 0.0, None)   # camera 0.05 behind centre
    h, w = opt.height, opt.width
    centre_z = frame.points[h // 2, w // 2, 2]
    assert centre_z == pytest.approx(0.95, abs=1e-3)
    assert scene.owners[frame.owner[h // 2, w // 2]].kind == "lintel"
    frame = cam.render(scene, 1.5, 2.0, 0.0, None)
    assert np.nanmax(np.abs(frame.points[..., 2] - 1.45)) < 1e-3
    # the lintel's bottom (0.9 m along the robot's x, 0.1 m thick) at 0.95 m: image
    # rows follow the robot's x (+-0.95 tan 22.5 = +-0.39 m, all inside the gap), columns
    # its y, so it covers every row and 0.1 / 0.95 * fx = 7.6 columns
    depth = cam.render(scene, 3.05, 4.0, 0.0, None).points[..., 2]
    lintel_px = np.isclose(depth, 0.95, atol=1e-3)
    assert lintel_px.any(axis=1).all()
    cols = np.nonzero(lintel_px.any(axis=0))[0]
    assert 0.1 / 0.95 * cam.fx - 1.5 <= len(cols) <= 0.1 / 0.95 * cam.fx + 1.5
    assert cols.mean() == pytest.approx(cam.cx, abs=1.0)


def test_main_camera_visible_band_and_depth_against_a_wall():
    opt = CameraOptions(depth_noise=0.0)
    cam = DepthCamera(opt)
    rays = cam._rays_base.reshape(opt.height, opt.width, 3)
    elev = np.degrees(np.arctan2(rays[..., 2], np.hypot(rays[..., 0], rays[..., 1])))
    # centre column: top row near +15 deg, bottom row near -30 deg (thesis 5.2)
    col = opt.width // 2
    half_px = math.degrees(math.atan(1.0 / cam.fy))
    assert elev[0, col] == pytest.approx(15.0, abs=half_px + 0.05)
    assert elev[-1, col] == pytest.approx(-30.0, abs=half_px + 0.05)
    az = np.degrees(np.arctan2(rays[..., 1], rays[..., 0]))
    assert az[opt.height // 2, 0] == pytest.approx(29.0, abs=0.5)
    # facing the wall x = 6 from x = 3.95 - 0.05 (camera mount) -> 2.0 m horizontally
    scene = Scene(room_world())
    frame = cam.render(scene, 3.9, 2.0, 0.0, None)
    # the ray through the image centre (between the middle pixels) is the optical axis,
    # pitched 7.5 deg down: z-depth to the wall = 2.0 m horizontal / cos(7.5 deg)
    c = frame.points[opt.height // 2 - 1:opt.height // 2 + 1,
                     opt.width // 2 - 1:opt.width // 2 + 1, 2]
    # every pixel on the wall: horizontal distance 2.0 along the optical frame's rays
    r = cam.rays_optical.reshape(opt.height, opt.width, 3)[
        opt.height // 2 - 1:opt.height // 2 + 1, opt.width // 2 - 1:opt.width // 2 + 1]
    r_base = r @ cam.r_base_optical.T
    assert c == pytest.approx(2.0 / r_base[..., 0], abs=1e-3)
    assert 2.0 / r_base[0, 0, 0] == pytest.approx(2.0 / math.cos(math.radians(7.5)), abs=0.02)
    # too close: at 0.4 m from the wall every depth is below 0.55 m -> all NaN
    frame = cam.render(scene, 5.95 - 0.05 - 0.4, 2.0, 0.0, None)
    assert np.isnan(frame.points).all()
    assert np.isfinite(frame.depth).all()      # the true depth is still there


def test_embree_agrees_with_numpy_slab_test_on_the_home_world():
    world = load_world("home")
    scene = Scene(world, ceiling=False)
    rng = np.random.default_rng(3)
    n = 3000
    origins = np.column_stack([rng.uniform(0.3, 6.7, n), rng.uniform(0.3, 8.7, n),
                               rng.uniform(0.05, 2.4, n)])
    dirs = rng.normal(size=(n, 3))
    dirs[:, 2] = np.abs(dirs[:, 2]) * 0.3            # never down to the floor quad
    dirs /= np.linalg.norm(dirs, axis=1, keepdims=True)
    embree = scene.cast(origins, dirs).distance
    slab = cast_boxes_numpy(scene.boxes, origins, dirs)
    both = np.isfinite(embree) & np.isfinite(slab)
    assert (np.isfinite(embree) == np.isfinite(slab)).mean() > 0.99
    assert np.abs(embree[both] - slab[both]).max() < 1e-3


def test_camera_owner_image_names_what_is_seen():
    obj = {"name": "cup_x", "class": "cup", "position": [4.5, 2.0, 0.9],
           "size": [0.3, 0.3, 0.3]}
    scene = Scene(room_world(objects=[obj]))
    cam = DepthCamera(CameraOptions(depth_noise=0.0))
    frame = cam.render(scene, 3.0, 2.0, 0.0, None)
    names = {scene.owners[i].name for i in np.unique(frame.owner) if i >= 0}
    assert "cup_x" in names and "walls" in names and "floor" in names
    idx = scene.owner_index("cup_x")
    cup_px = frame.owner == idx
    # its front face (x = 4.35) is 1.3 m ahead of the camera (x = 3.05): 0.3 m wide,
    # it spans about 0.3 / 1.3 * fx columns around the image centre column
    cols = np.nonzero(cup_px.any(axis=0))[0]
    expected = 0.3 / 1.3 * cam.fx
    assert expected - 3 <= len(cols) <= expected + 3
    assert cols.mean() == pytest.approx(cam.cx, abs=1.0)


def test_footprint_map_adds_table_tops_to_the_slice():
    table = {"name": "t", "kind": "table", "center": [3, 2], "size": [1.0, 0.6, 0.75]}
    world = room_world(furniture=[table])
    boxes = Scene(world).boxes
    sl, origin = ground_truth_map(world, boxes, 0.05, 0.15)
    fp, _ = ground_truth_map(world, boxes, 0.05, 0.15, band=(0.02, 1.1))
    j, i = int((2.0 - origin[1]) / 0.05), int((3.0 - origin[0]) / 0.05)
    assert sl[j, i] == 0 and fp[j, i] == 100
    # cell centres lie at -0.525 + 0.05 k (grid origin -0.55): the top (x 2.5..3.5,
    # y 1.7..2.3) reaches into 20 x 12 cells, each 5 cm leg into exactly one of them
    assert (sl == 100).sum() - (fp == 100).sum() == -(20 * 12 - 4)
