"""The benchmark's ROS-free helpers: optimal length, goal sampling, summary line."""
import math
import os

import numpy as np
import pytest

from active_object_search.navigation.benchmark import (GoalResult, box_distance,
                                                       collided_part, optimal_length,
                                                       sample_goals, summary_line,
                                                       world_files)
from active_object_search.navigation.costmap import Costmap, CostmapOptions
from active_object_search.navigation.grid import GridMap

from test_nav_navigator import two_rooms


def test_optimal_length_free_space_is_the_straight_line():
    grid = GridMap(np.zeros((10, 20), dtype=np.int16), 0.1)
    costs = Costmap(grid, CostmapOptions()).costs(False)
    assert optimal_length(costs, grid, (0.15, 0.15), (1.85, 0.85)) == \
        pytest.approx(math.hypot(1.7, 0.7))


def test_optimal_length_through_doorway_and_unreachable():
    grid = two_rooms()
    costs = Costmap(grid, CostmapOptions()).costs(False)
    # (1, 2) -> (5, 2) straight through the doorway at y = 2: 4 m
    assert optimal_length(costs, grid, (1.0, 2.0), (5.0, 2.0)) == pytest.approx(4.0, abs=1e-6)
    # (1, 1) -> (5, 1) must pass the doorway cells (x centres 3.025, 3.075) at least the
    # inscribed radius 0.23 above the wall cell centres at y = 1.575, i.e. y >= 1.805:
    # lower bound: (1,1) -> (3.025, 1.805) -> (3.075, 1.805) -> (5,1)
    lower = math.hypot(2.025, 0.805) + 0.05 + math.hypot(1.925, 0.805)
    got = optimal_length(costs, grid, (1.0, 1.0), (5.0, 1.0))
    assert lower - 1e-6 <= got <= lower + 0.1
    data = grid.data.copy()
    data[32:48, 60:62] = 100
    closed = GridMap(data, grid.resolution)
    costs = Costmap(closed, CostmapOptions()).costs(False)
    assert optimal_length(costs, closed, (1.0, 2.0), (5.0, 2.0)) == math.inf


def test_sample_goals_cycle_rooms_and_doorway_and_are_reachable():
    grid = two_rooms()
    costs = Costmap(grid, CostmapOptions()).costs(False)

    def room_of(xy):
        return (np.asarray(xy)[:, 0] > 3.05).astype(int)

    goals = sample_goals(grid, (1.0, 1.0), room_of, ["left", "right"], [(3.05, 2.0)], 10,
                         np.random.default_rng(3))
    assert len(goals) == 10
    # rooms alternate; every fifth goal is the doorway unless the previous goal lies
    # within min_step (1 m) of it, then the room rule applies
    for g in goals:
        expected = ["left", "right"][g.index % 2]
        assert g.room in ((expected, "doorway") if g.index % 5 == 4 else (expected,))
    assert goals[4].room == "doorway"
    for g in goals:
        cell = grid.world_to_cell(np.array([[g.x, g.y]]))[0]
        assert costs[cell[0], cell[1]] < 128
        assert optimal_length(costs, grid, (1.0, 1.0), (g.x, g.y)) < math.inf
    for a, b in zip(goals[:-1], goals[1:]):
        assert math.hypot(a.x - b.x, a.y - b.y) >= 1.0


def test_summary_line():
    ok = GoalResult(0, "a", 0, 0, 0, "SUCCEEDED", seconds=10.0, travelled=2.0, optimal=1.6)
    ok2 = GoalResult(1, "a", 0, 0, 0, "SUCCEEDED", seconds=20.0, travelled=4.0, optimal=4.0)
    bad = GoalResult(2, "a", 0, 0, 0, "ABORTED", seconds=1.0, travelled=0.0, optimal=3.0)
    line = summary_line([ok, ok2, bad], 1)
    # 30 s over 6 m; ratios 1.25 and 1.0
    assert line == ("succeeded=2/3 collisions=1 seconds_per_metre=5.00 mean_time=15.0 "
                    "path_ratio=1.125")


def test_time_planner_uses_the_injected_clock():
    from active_object_search.navigation.benchmark import time_planner
    ticks = iter(range(100))
    goals = [GoalResult(0, "a", 5.0, 2.0, 0.0), GoalResult(1, "a", 1.0, 2.0, 0.0)]
    # each plan reads the clock twice, one tick (1 s) apart: 1000 ms per plan
    assert time_planner(two_rooms(), goals, (1.0, 2.0), lambda: float(next(ticks))) == 1000.0


class Box:
    def __init__(self, center, size, yaw, owner):
        self.center, self.size, self.yaw, self.owner = (np.array(center, float),
                                                        np.array(size, float), yaw, owner)


def test_box_distance_of_a_rotated_box():
    # 2 m x 0.5 m turned 90 deg: it spans x -0.25..0.25, y -1..1
    assert box_distance((0, 0), (2.0, 0.5), math.pi / 2, (0.0, 1.5)) == pytest.approx(0.5)
    assert box_distance((0, 0), (2.0, 0.5), math.pi / 2, (1.0, 0.0)) == pytest.approx(0.75)
    assert box_distance((0, 0), (2.0, 0.5), math.pi / 2, (0.1, 0.2)) == 0.0


def test_collided_part_names_the_nearest_box_in_the_robots_height_band():
    boxes = [Box((0, 0, 0.45), (1.0, 1.0, 0.1), 0.0, 0),     # seat z 0.40-0.50, x -0.5..0.5
             Box((2.0, 0, 0.2), (0.1, 0.1, 0.4), 0.0, 1),    # post z 0-0.4, x 1.95..2.05
             Box((0.7, 0, 1.25), (1.0, 1.0, 0.1), 0.0, 2)]   # a shelf above the robot
    names = ["bench_top", "post", "high_shelf"]
    # from (0.7, 0): seat 0.2 m, post 1.25 m, shelf 0 m but above the 1.1 m robot
    assert collided_part(boxes, names, (0.7, 0.0)) == "bench_top@0.40-0.50m"
    # from (2.3, 0): post 0.25 m, seat 1.8 m
    assert collided_part(boxes, names, (2.3, 0.0)) == "post@0.00-0.40m"
    assert collided_part([], [], (0.0, 0.0)) == "?"


def test_world_files_sorted_without_summary(tmp_path):
    for name in ("b.yaml", "a.yaml", "summary.yaml", "notes.txt"):
        (tmp_path / name).write_text("x")
    assert [os.path.basename(f) for f in world_files(str(tmp_path), None)] == ["a.yaml",
                                                                                "b.yaml"]
    assert [os.path.basename(f) for f in world_files(str(tmp_path), 1)] == ["a.yaml"]
    (tmp_path / "empty").mkdir()
    with pytest.raises(OSError, match="no world files"):
        world_files(str(tmp_path / "empty"), None)
    with pytest.raises(OSError, match="no such folder"):
        world_files(str(tmp_path / "missing"), None)


def test_nav_benchmark_homes_folder_errors_are_one_line(tmp_path, capsys):
    from active_object_search.nodes.nav_benchmark import main
    # checked before anything is launched
    assert main(["--homes", str(tmp_path / "missing")]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("nav_benchmark: --homes ") and \
        "no such folder" in err[0]
    assert main(["--homes", str(tmp_path), "--limit", "3"]) == 1
    assert "no world files" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["--world", "lab", "--limit", "3"])      # --limit needs --homes
    assert "--limit needs --homes" in capsys.readouterr().err
