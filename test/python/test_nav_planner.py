"""Grid planner optimality on small grids whose shortest paths are worked out by hand."""
import math

import numpy as np
import pytest

from active_object_search.navigation import path as pathlib
from active_object_search.navigation.costmap import INSCRIBED, LETHAL, NO_INFORMATION
from active_object_search.navigation.planner import (GridPlanner, PlanError, PlannerOptions,
                                                     cell_multiplier)

GEOMETRIC = PlannerOptions(cost_factor=0.0)
S2 = math.sqrt(2.0)


def test_free_grid_octile_distance():
    planner = GridPlanner(np.zeros((5, 5), dtype=np.uint8), 1.0, GEOMETRIC)
    cells, cost = planner.plan((0, 0), (4, 2))
    assert cost == pytest.approx(2 * S2 + 2)            # 2 diagonal + 2 straight steps
    assert cells[0].tolist() == [0, 0] and cells[-1].tolist() == [4, 2]
    assert len(cells) == 5
    assert pathlib.polyline_length(cells) == pytest.approx(2 * S2 + 2)


def test_resolution_scales_cost():
    planner = GridPlanner(np.zeros((5, 5), dtype=np.uint8), 0.05, GEOMETRIC)
    _, cost = planner.plan((0, 0), (0, 4))
    assert cost == pytest.approx(0.2)


def test_detour_around_wall_through_gap():
    costs = np.zeros((7, 7), dtype=np.uint8)
    costs[0:6, 3] = LETHAL               # wall in column 3, gap at row 6
    planner = GridPlanner(costs, 1.0, GEOMETRIC)
    cells, cost = planner.plan((0, 0), (0, 6))
    # (0,0) -> (6,3): 3 diagonal + 3 straight, same again to (0,6)
    assert cost == pytest.approx(6 + 6 * S2)
    assert [6, 3] in cells.tolist()
    assert not np.any(costs[cells[:, 0], cells[:, 1]] == LETHAL)


def test_cost_gradient_prefers_cheaper_detour():
    costs = np.zeros((3, 5), dtype=np.uint8)
    costs[1, 1:4] = 100                   # f = 1 + 100 / 50 = 3 with cost_factor 1
    planner = GridPlanner(costs, 1.0, PlannerOptions(neutral_cost=50.0, cost_factor=1.0))
    cells, cost = planner.plan((1, 0), (1, 4))
    # straight: 2 + 3 + 3 + 2 = 10; detour along row 0 or 2: sqrt2 + 2 + sqrt2
    assert cost == pytest.approx(2 + 2 * S2)
    assert not any(r == 1 and 1 <= c <= 3 for r, c in cells.tolist())


def test_multiplier_formula():
    m = cell_multiplier(np.array([0, 50, 252, NO_INFORMATION], dtype=np.uint8),
                        PlannerOptions(neutral_cost=50.0, cost_factor=2.0, unknown_cost=25))
    assert m.tolist() == pytest.approx([1.0, 3.0, 1 + 2 * 252 / 50, 2.0])


def test_goal_errors_name_the_reason():
    costs = np.zeros((5, 5), dtype=np.uint8)
    costs[2, 2] = LETHAL
    costs[2, 3] = INSCRIBED
    costs[0, 4] = NO_INFORMATION
    planner = GridPlanner(costs, 1.0, GEOMETRIC)
    for goal, reason, words in [((2, 2), PlanError.IN_OBSTACLE, "inside an obstacle"),
                                ((2, 3), PlanError.TOO_CLOSE, "robot radius"),
                                ((0, 4), PlanError.UNKNOWN, "unknown space"),
                                ((9, 0), PlanError.OUTSIDE, "outside the map")]:
        with pytest.raises(PlanError) as err:
            planner.plan((4, 0), goal)
        assert err.value.reason == reason and words in str(err.value)


def test_unknown_allowed_is_planned_through_with_its_cost():
    costs = np.full((1, 4), NO_INFORMATION, dtype=np.uint8)
    costs[0, 0] = 0
    planner = GridPlanner(costs, 1.0, PlannerOptions(allow_unknown=True, cost_factor=1.0,
                                                     neutral_cost=50.0, unknown_cost=50))
    _, cost = planner.plan((0, 0), (0, 3))
    # f(free) = 1, f(unknown) = 2: edges 1.5 + 2 + 2
    assert cost == pytest.approx(5.5)


def test_disconnected_goal_is_unreachable():
    costs = np.zeros((5, 5), dtype=np.uint8)
    costs[:, 2] = LETHAL
    with pytest.raises(PlanError) as err:
        GridPlanner(costs, 1.0, GEOMETRIC).plan((0, 0), (0, 4))
    assert err.value.reason == PlanError.UNREACHABLE


def test_start_in_inscribed_zone_escapes_to_nearest_free_cell():
    costs = np.zeros((5, 5), dtype=np.uint8)
    costs[0, 0:2] = INSCRIBED
    planner = GridPlanner(costs, 1.0, PlannerOptions(cost_factor=0.0, start_escape_radius=1.0))
    cells, cost = planner.plan((0, 1), (4, 1))
    assert cells[0].tolist() == [0, 1] and cells[1].tolist() == [1, 1]
    assert cost == pytest.approx(3.0)       # from (1,1) to (4,1)


def test_goal_tolerance_moves_goal_to_nearest_free_cell():
    costs = np.zeros((5, 5), dtype=np.uint8)
    costs[2, 2] = LETHAL
    planner = GridPlanner(costs, 1.0, PlannerOptions(cost_factor=0.0, default_tolerance=1.0))
    cells, _ = planner.plan((0, 0), (2, 2))
    end = cells[-1].tolist()
    assert end != [2, 2] and math.hypot(end[0] - 2, end[1] - 2) == pytest.approx(1.0)


def test_prune_free_space_is_one_segment():
    costs = np.zeros((10, 10), dtype=np.uint8)
    planner = GridPlanner(costs, 1.0, GEOMETRIC)
    field = planner.navigation_function((9, 4))
    cells = field.path_from((0, 0))
    keep = pathlib.prune(cells, field.distance[cells[:, 0], cells[:, 1]],
                         cell_multiplier(costs, GEOMETRIC), planner.ok)
    assert keep.tolist() == [0, len(cells) - 1]


def test_prune_keeps_the_path_off_obstacles_and_not_longer():
    costs = np.zeros((7, 7), dtype=np.uint8)
    costs[0:6, 3] = LETHAL
    planner = GridPlanner(costs, 1.0, GEOMETRIC)
    field = planner.navigation_function((0, 6))
    cells = field.path_from((0, 0))
    keep = pathlib.prune(cells, field.distance[cells[:, 0], cells[:, 1]],
                         cell_multiplier(costs, GEOMETRIC), planner.ok)
    pruned = cells[keep]
    assert keep[0] == 0 and keep[-1] == len(cells) - 1 and len(keep) < len(cells)
    assert pathlib.polyline_length(pruned) <= pathlib.polyline_length(cells) + 1e-9
    # each straight segment stays on traversable cells (dense samples)
    for a, b in zip(pruned[:-1], pruned[1:]):
        t = np.linspace(0, 1, 200)[:, None]
        rc = np.floor(a + (b - a) * t + 0.5).astype(int)
        assert planner.ok[rc[:, 0], rc[:, 1]].all()


def test_resample_and_headings():
    pts = pathlib.resample(np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 0.5]]), 0.25)
    assert pts[:, 0].tolist() == pytest.approx([0, 0.25, 0.5, 0.75, 1, 1, 1])
    assert pts[-1].tolist() == [1.0, 0.5]
    yaw = pathlib.headings(np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]]), 3.0)
    assert yaw.tolist() == pytest.approx([0.0, math.pi / 2, 3.0])
