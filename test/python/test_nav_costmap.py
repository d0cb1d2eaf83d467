"""Inflation and obstacle layer against values worked out by hand from costmap_2d's
formula cost = floor(252 * exp(-k (d - r_inscribed))) (InflationLayer::computeCost)."""
import math

import numpy as np
import pytest

from active_object_search.core.geometry import Pose2D
from active_object_search.navigation.costmap import (INSCRIBED, LETHAL, NO_INFORMATION,
                                                     Costmap, CostmapOptions, ObstacleLayer,
                                                     inflate, inflation_cost, static_costs)
from active_object_search.navigation.grid import GridMap

# inscribed 0.25 m, inflation 0.45 m, k = 10 / m, 0.1 m cells
OPT = CostmapOptions(robot_radius=0.2, footprint_padding=0.05, inflation_radius=0.45,
                     cost_scaling_factor=10.0)


def single_obstacle(unknown=()):
    costs = np.zeros((11, 11), dtype=np.uint8)
    costs[5, 5] = LETHAL
    for rc in unknown:
        costs[rc] = NO_INFORMATION
    return inflate(costs, 0.1, OPT)


def test_inflation_values_hand_computed():
    c = single_obstacle()
    assert c[5, 5] == 254
    assert c[5, 6] == 253 and c[5, 7] == 253          # d = 0.1, 0.2 <= 0.25
    assert c[6, 6] == 253 and c[7, 6] == 253          # d = 0.141, 0.224
    # d = 0.3: 252 * exp(-0.5) = 152.85
    assert c[5, 8] == 152 and c[2, 5] == 152
    # d = sqrt(8) * 0.1 = 0.2828: 252 * exp(-0.3284) = 181.45
    assert c[7, 7] == 181
    # d = 0.4: 252 * exp(-1.5) = 56.23
    assert c[5, 9] == 56 and c[1, 5] == 56
    # d = sqrt(18) * 0.1 = 0.4243: 252 * exp(-1.7426) = 44.12
    assert c[8, 8] == 44
    # d = 0.5 > inflation radius 0.45
    assert c[5, 10] == 0 and c[0, 5] == 0 and c[0, 0] == 0


def test_inflation_cost_function_scalar_cases():
    got = inflation_cost(np.array([0.0, 0.25, 0.35, 0.46]), 0.25, 0.45, 5.0)
    # 252 * exp(-0.5) = 152.85 at d = 0.35 with k = 5
    assert got.tolist() == [254, 253, 152, 0]


def test_unknown_cells_stay_unknown_unless_inscribed():
    c = single_obstacle(unknown=[(5, 6), (5, 8)])
    assert c[5, 6] == INSCRIBED          # inside the inscribed radius: lethal for the robot
    assert c[5, 8] == NO_INFORMATION     # would be 152, unknown wins (costmap_2d max())


def test_static_layer_thresholds():
    grid = GridMap(np.array([[0, 64, 65, 100, -1]]), 0.05)
    assert static_costs(grid, CostmapOptions()).tolist() == [[0, 0, 254, 254, 255]]
    no_track = CostmapOptions(track_unknown_space=False)
    assert static_costs(grid, no_track).tolist() == [[0, 0, 254, 254, 0]]


def test_no_obstacle_means_no_inflation():
    c = inflate(np.zeros((3, 3), dtype=np.uint8), 0.1, OPT)
    assert not c.any()


def test_grid_cell_world_round_trip_with_rotated_origin():
    grid = GridMap(np.zeros((4, 6)), 0.5, Pose2D(1.0, 2.0, math.pi / 2))
    # cell (row 1, col 2): local centre (1.25, 0.75); rotated 90 deg: (-0.75, 1.25)
    xy = grid.cell_to_world(np.array([[1, 2]]))
    assert xy[0] == pytest.approx([1.0 - 0.75, 2.0 + 1.25])
    assert grid.world_to_cell(xy).tolist() == [[1, 2]]


def test_obstacle_layer_marks_hits_and_clears_rays():
    grid = GridMap(np.zeros((20, 40), dtype=np.int16), 0.1)   # 4 m x 2 m
    layer = ObstacleLayer(grid, OPT)
    # a beam from (0.05, 1.05) straight along +x hitting at x = 2.05
    layer.update((0.05, 1.05), np.array([[2.05, 1.05]]), np.array([True]))
    assert layer.marked[10, 20] and layer.marked.sum() == 1
    # the obstacle moved to x = 3.05: the new ray clears the old cell, marks the new one
    layer.update((0.05, 1.05), np.array([[3.05, 1.05]]), np.array([True]))
    assert not layer.marked[10, 20] and layer.marked[10, 30] and layer.marked.sum() == 1
    # a beam without return clears but does not mark
    layer.update((0.05, 1.05), np.array([[3.95, 1.05]]), np.array([False]))
    assert layer.marked.sum() == 0


def test_costmap_combines_scan_obstacles_and_clears_them():
    grid = GridMap(np.zeros((20, 20), dtype=np.int16), 0.1)
    cm = Costmap(grid, OPT)
    cm.add_scan((0.05, 0.05), np.array([[1.05, 1.05]]), np.array([True]))
    assert cm.costs()[10, 10] == LETHAL and cm.costs()[10, 12] == INSCRIBED
    assert cm.costs(with_obstacles=False).max() == 0
    cm.clear_obstacles(keep_within=3.0, centre=(0.0, 0.0))   # within 3 m: kept
    assert cm.costs()[10, 10] == LETHAL
    cm.clear_obstacles()
    assert cm.costs().max() == 0
