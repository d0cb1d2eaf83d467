"""The camera's obstacles in the navigation (collisions with table tops the LIDAR passes
under): which /scan_costmap beams are the camera's, the obstacle layer keeping them
against LIDAR beams, the controller's check seeing them. Values worked out by hand."""
import math

import numpy as np
import pytest

from active_object_search.core.geometry import Pose2D
from active_object_search.navigation.costmap import CostmapOptions, ObstacleLayer
from active_object_search.navigation.grid import GridMap
from active_object_search.navigation.navigator import Navigator
from active_object_search.navigation.scan import camera_beams

OPT = CostmapOptions()          # camera 58 deg, cleared 1.5 .. 3.5 m from the sensor


def test_camera_beams_pairs_the_trimmed_costmap_scan_with_the_lidar_scan():
    raw = [1.0, 2.0, 3.0, 4.0, 5.0, 0.0, 7.0]       # angles -1.0, -0.9, ... 0.2
    # one beam trimmed at each end: the costmap scan starts at -0.9 (raw index 1);
    # beam 1 (raw 3.0) shortened to 1.5, beam 4 (raw no return 0.0) became 2.5
    cm = [2.0, 1.5, 4.0, 5.0, 2.5]
    got = camera_beams(cm, -0.9, raw, -1.0, 0.1)
    assert got.tolist() == [False, True, False, False, True]
    # NaN where the LIDAR had NaN is no camera hit; a beam beyond the raw scan is False
    got = camera_beams([float("nan"), 3.0], -0.9, [1.0, float("nan")], -1.0, 0.1)
    assert got.tolist() == [False, False]


def layer_with_camera_cell():
    grid = GridMap(np.zeros((20, 40), dtype=np.int16), 0.1)   # 4 m x 2 m, 0.1 m cells
    layer = ObstacleLayer(grid, OPT)
    # the camera saw a table edge at (2.05, 1.05), 2 m ahead of the sensor
    layer.update((0.05, 1.05), np.array([[2.05, 1.05]]), np.array([True]),
                 camera=np.array([True]), sensor_yaw=0.0)
    assert layer.camera[10, 20] and not layer.lidar.any()
    return layer


def test_lidar_beam_under_a_camera_obstacle_does_not_clear_it():
    layer = layer_with_camera_cell()
    # the robot turned away (heading pi): a LIDAR beam along +x without a return passes
    # under the table top; the camera was not looking, the cell stays
    layer.update((0.05, 1.05), np.array([[3.95, 1.05]]), np.array([False]), sensor_yaw=math.pi)
    assert layer.marked[10, 20]
    # the robot came within 1.0 m (< 1.5 m: below the camera's view) facing it: stays
    layer.update((1.05, 1.05), np.array([[3.95, 1.05]]), np.array([False]), sensor_yaw=0.0)
    assert layer.marked[10, 20]
    # from 2 m, looking along the beam (bearing 0 <= 29 deg): the camera saw it free
    layer.update((0.05, 1.05), np.array([[3.95, 1.05]]), np.array([False]), sensor_yaw=0.0)
    assert not layer.marked.any()


def test_camera_cell_is_cleared_only_within_half_the_field_of_view():
    layer = layer_with_camera_cell()
    # beam bearing = 0 - yaw: 0.52 rad = 29.8 deg > 29 deg: outside the view, kept
    layer.update((0.05, 1.05), np.array([[3.95, 1.05]]), np.array([False]), sensor_yaw=0.52)
    assert layer.camera[10, 20]
    # 0.50 rad = 28.6 deg: inside, cleared
    layer.update((0.05, 1.05), np.array([[3.95, 1.05]]), np.array([False]), sensor_yaw=0.50)
    assert not layer.camera.any()


def test_lidar_marks_are_cleared_by_any_beam_as_before():
    grid = GridMap(np.zeros((20, 40), dtype=np.int16), 0.1)
    layer = ObstacleLayer(grid, OPT)
    layer.update((0.05, 1.05), np.array([[2.05, 1.05]]), np.array([True]), sensor_yaw=0.0)
    assert layer.lidar[10, 20] and not layer.camera.any()
    layer.update((0.05, 1.05), np.array([[3.95, 1.05]]), np.array([False]), sensor_yaw=math.pi)
    assert not layer.marked.any()


def test_path_check_sees_camera_cells_the_latest_scan_misses():
    nav = Navigator()
    nav.set_map(GridMap(np.zeros((20, 40), dtype=np.int16), 0.1))
    nav.add_scan((0.05, 1.05), np.array([[2.05, 1.05]]), np.array([True]), 0.0,
                 camera=np.array([True]), sensor_yaw=0.0)
    # the next scan, from closer, no longer has it (the camera cannot see that low)
    nav.add_scan((1.05, 1.05), np.array([[3.95, 1.05]]), np.array([False]), 0.1,
                 camera=np.array([False]), sensor_yaw=0.0)
    pts = nav._recent_obstacles(0.2)
    # the camera cell's centre (2.05, 1.05) is checked against the path ahead
    assert pts.tolist() == [[pytest.approx(2.05), pytest.approx(1.05)]]


def test_scan_hits_beside_a_map_obstacle_are_that_obstacle():
    from active_object_search.navigation.costmap import Costmap
    data = np.zeros((20, 40), dtype=np.int16)
    data[:, 30] = 100                   # a wall in column 30 (cell centres x = 3.05)
    cm = Costmap(GridMap(data, 0.1), OPT)
    # camera hits at x = 2.95 (cell centre 0.1 m from the wall's: within the 0.1 m
    # margin, not marked) and x = 2.75 (0.3 m: a table edge in front of it, marked)
    cm.add_scan((0.05, 1.05), np.array([[2.95, 1.05], [2.75, 0.55]]), np.array([True, True]),
                camera=np.array([True, True]), sensor_yaw=0.0)
    assert not cm.obstacles.camera[10, 29]
    assert cm.obstacles.camera[5, 27] and cm.obstacles.camera.sum() == 1
    # the same for the LIDAR's hits (range noise puts them a cell in front of the wall)
    cm.add_scan((0.05, 1.05), np.array([[2.95, 1.45], [2.75, 1.45]]), np.array([True, True]),
                camera=np.array([False, False]), sensor_yaw=0.0)
    assert not cm.obstacles.lidar[14, 29] and cm.obstacles.lidar[14, 27]


def test_backup_refused_towards_an_obstacle_inside_the_inscribed_zone():
    data = np.zeros((40, 40), dtype=np.int16)
    data[:, 20] = 100                    # a wall in column 20: cell centres x = 1.025
    nav = Navigator()
    nav.set_map(GridMap(data, 0.05))
    # facing away from it at x = 1.25 (0.225 m from the wall's cell centres: inside the
    # 0.23 m inscribed zone, cost 253 all the way): reversing 0.15 m to x = 1.10 would
    # leave 0.075 m (< 0.18 + 0.03 + 0.025) and the LIDAR cannot see behind: refused
    back = np.array([[1.25 - s, 1.0] for s in np.linspace(0.0, 0.15, 5)])
    assert not nav._way_back_free(back)
    # from x = 1.60: 1.45 keeps 0.425 m: allowed
    back = np.array([[1.60 - s, 1.0] for s in np.linspace(0.0, 0.15, 5)])
    assert nav._way_back_free(back)
    # reversing away from it (the wall ahead of a robot facing -x): allowed
    back = np.array([[1.25 + s, 1.0] for s in np.linspace(0.0, 0.15, 5)])
    assert nav._way_back_free(back)
