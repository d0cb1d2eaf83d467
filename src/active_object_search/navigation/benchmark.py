"""ROS-free parts of the navigation benchmark (scripts/nav_benchmark): goal sampling on
the inflated map, the optimal path length to compare with, what a collision hit, the
world files of a folder and the summary line."""
from __future__ import annotations

import dataclasses
import math
from typing import Callable, List, Optional, Sequence

import numpy as np

from active_object_search.navigation import path as pathlib
from active_object_search.navigation.costmap import Costmap, CostmapOptions
from active_object_search.navigation.grid import GridMap
from active_object_search.navigation.planner import (GridPlanner, PlanError, PlannerOptions,
                                                     cell_multiplier)


@dataclasses.dataclass
class GoalResult:
    index: int
    room: str
    x: float
    y: float
    yaw: float
    state: str = ""
    text: str = ""
    seconds: float = math.nan
    travelled: float = math.nan
    optimal: float = math.nan
    collisions: int = 0
    hit: List[str] = dataclasses.field(default_factory=list)   # what each collision hit

    @property
    def succeeded(self) -> bool:
        return self.state == "SUCCEEDED"


def optimal_length(costs: np.ndarray, grid: GridMap, start_xy, goal_xy) -> float:
    """Length (m) of the shortest collision-free path of the robot centre on the inflated
    grid (cost gradient ignored), after shortcut pruning; inf when unreachable."""
    opts = PlannerOptions(cost_factor=0.0, start_escape_radius=0.5)
    planner = GridPlanner(costs, grid.resolution, opts)
    cells = grid.world_to_cell(np.array([start_xy, goal_xy], dtype=float))
    try:
        field = planner.navigation_function(cells[1])
        path_cells, _ = planner.plan(cells[0], cells[1], field)
    except PlanError:
        return math.inf
    togo = field.distance[path_cells[:, 0], path_cells[:, 1]] / grid.resolution
    togo[~np.isfinite(togo)] = togo[np.isfinite(togo)].max() + 1.0
    keep = pathlib.prune(path_cells, togo, cell_multiplier(costs, opts), planner.ok)
    pts = grid.cell_to_world(path_cells[keep])
    pts[0], pts[-1] = start_xy, goal_xy
    return pathlib.polyline_length(pts)


def sample_goals(grid: GridMap, start_xy, room_of: Callable[[np.ndarray], np.ndarray],
                 room_names: Sequence[str], doorways: Sequence[Sequence[float]], n: int,
                 rng: np.random.Generator, costmap_options: CostmapOptions = CostmapOptions(),
                 clearance_cost: int = 128, min_step: float = 1.0) -> List[GoalResult]:
    """``n`` goals reachable from ``start_xy`` on the inflated map, cycling through the
    rooms (so consecutive goals cross doorways); every fifth goal is a doorway centre
    (when one is free). Goals keep a margin from obstacles (inflated cost below
    ``clearance_cost``) and lie ``min_step`` from the previous goal."""
    costs = Costmap(grid, costmap_options).costs(False)
    planner = GridPlanner(costs, grid.resolution, PlannerOptions(cost_factor=0.0))
    start = grid.world_to_cell(np.array([start_xy], dtype=float))[0]
    field = planner.navigation_function(planner.start_cell(start))
    ok = np.isfinite(field.distance) & (costs < clearance_cost)
    rows, cols = np.nonzero(ok)
    xy = grid.cell_to_world(np.stack([rows, cols], axis=1))
    rooms = np.asarray(room_of(xy))
    door_xy = [np.asarray(d, dtype=float) for d in doorways]
    door_ok = [d for d in door_xy
               if ok[tuple(grid.world_to_cell(d.reshape(1, 2))[0])]] if door_xy else []
    goals: List[GoalResult] = []
    prev = np.asarray(start_xy, dtype=float)
    for i in range(n):
        choice: Optional[np.ndarray] = None
        room_name = ""
        if door_ok and i % 5 == 4:
            d = door_ok[(i // 5) % len(door_ok)]
            if np.hypot(*(d - prev)) >= min_step:
                choice, room_name = d, "doorway"
        if choice is None:
            room = i % len(room_names)
            mask = (rooms == room) & (np.hypot(xy[:, 0] - prev[0], xy[:, 1] - prev[1])
                                      >= min_step)
            if not mask.any():
                mask = rooms == room
            if not mask.any():
                mask = np.ones(len(xy), dtype=bool)
            idx = np.nonzero(mask)[0]
            choice = xy[int(rng.choice(idx))]
            room_name = room_names[room]
        yaw = float(rng.uniform(-math.pi, math.pi))
        goals.append(GoalResult(i, room_name, float(choice[0]), float(choice[1]), yaw))
        prev = choice
    return goals


def box_distance(center, size, yaw: float, xy) -> float:
    """Distance (m) from the point ``xy`` to the footprint rectangle of a box (centre,
    size along its own axes, yaw); 0 inside."""
    c, s = math.cos(yaw), math.sin(yaw)
    gx, gy = float(xy[0]) - float(center[0]), float(xy[1]) - float(center[1])
    lx, ly = c * gx + s * gy, -s * gx + c * gy
    return math.hypot(max(abs(lx) - size[0] / 2.0, 0.0), max(abs(ly) - size[1] / 2.0, 0.0))


def collided_part(boxes, names: Sequence[str], xy, z_band=(0.02, 1.1)) -> str:
    """What the robot at ``xy`` touched: ``name@z0-z1`` of the nearest box (``boxes``:
    objects with ``center``, ``size``, ``yaw``, ``owner``; ``names`` by owner) whose
    height band overlaps the robot's ``z_band`` (the simulator's collision model:
    floor clearance .. robot height)."""
    best, label = math.inf, "?"
    for b in boxes:
        z0 = float(b.center[2] - b.size[2] / 2.0)
        z1 = float(b.center[2] + b.size[2] / 2.0)
        if z1 < z_band[0] or z0 > z_band[1]:
            continue
        d = box_distance(b.center, b.size, b.yaw, xy)
        if d < best:
            best, label = d, "%s@%.2f-%.2fm" % (names[b.owner], z0, z1)
    return label


def summary_line(results: Sequence[GoalResult], collisions: int) -> str:
    """The benchmark's last line: succeeded=N/M collisions=N seconds_per_metre=X ..."""
    ok = [r for r in results if r.succeeded]
    travelled = sum(r.travelled for r in ok)
    seconds = sum(r.seconds for r in ok)
    ratios = [r.travelled / r.optimal for r in ok if r.optimal > 0.05 and
              math.isfinite(r.optimal)]
    spm = seconds / travelled if travelled > 0 else math.nan
    return ("succeeded=%d/%d collisions=%d seconds_per_metre=%.2f mean_time=%.1f "
            "path_ratio=%.3f" % (len(ok), len(results), collisions, spm,
                                 seconds / len(ok) if ok else math.nan,
                                 float(np.mean(ratios)) if ratios else math.nan))


def time_planner(grid: GridMap, goals: Sequence[GoalResult], start_xy,
                 clock: Callable[[], float]) -> float:
    """Mean milliseconds of one cold plan as the server makes it for a new goal (costmap
    inflation, graph, Dijkstra from the goal, pruning) over the goals, measured with
    ``clock`` (seconds)."""
    from active_object_search.core.geometry import Pose2D
    from active_object_search.navigation.navigator import Navigator
    total = 0.0
    prev = Pose2D(float(start_xy[0]), float(start_xy[1]), 0.0)
    for g in goals:
        nav = Navigator()
        t0 = clock()
        nav.set_map(grid)
        nav.make_plan(prev, Pose2D(g.x, g.y, g.yaw))
        total += clock() - t0
        prev = Pose2D(g.x, g.y, g.yaw)
    return 1000.0 * total / max(len(goals), 1)


def world_files(folder: str, limit: Optional[int]) -> List[str]:
    """The world files (``*.yaml`` but import_floorplans' ``summary.yaml``) of a folder,
    sorted by name, the first ``limit``; OSError naming the folder when there are none."""
    import os
    if not os.path.isdir(folder):
        raise OSError("--homes %s: no such folder" % folder)
    files = sorted(f for f in os.listdir(folder)
                   if f.endswith(".yaml") and f != "summary.yaml")
    if not files:
        raise OSError("--homes %s: no world files (*.yaml) in it" % folder)
    files = files[:limit] if limit is not None else files
    return [os.path.join(folder, f) for f in files]
