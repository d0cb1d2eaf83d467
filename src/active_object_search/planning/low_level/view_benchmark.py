"""view_benchmark: what one next-best-view decision (``best_view``) costs, with and without
the line of sight, and for the residual pass (docs/low_level_planner.md, "What hides a
surface"). The room is synthetic: ``--width`` x ``--depth`` m at 0.05 m, a counter 0.6 m
deep along the west wall with a wall cabinet over it and bottles on it (a row of seen
surface 0.9-1.2 m), a table in the middle, the object's probability on both tops, every
border cell of interest, no pose visited, 8 sectors, the spoon's kernel (1.6 m); the robot
0.8 m west of the room's centre. Prints one line per variant: the candidates, the best
pose and its P(o|p), and the CPU seconds of the best of ``--repeat`` runs.

    scripts/ros_env rosrun active_object_search view_benchmark
"""
from __future__ import annotations

import argparse
import dataclasses
import math
import sys
import time

import numpy as np

from active_object_search.core.geometry import Pose2D
from active_object_search.navigation.grid import GridMap
from active_object_search.planning.low_level.accessibility import compute_accessibility
from active_object_search.planning.low_level.distances import path_distances
from active_object_search.planning.low_level.next_best_view import ViewModel, best_view
from active_object_search.planning.low_level.search_maps import border_map, direction_map

RES = 0.05


def column_mask(bottom: float, top: float, voxel: float = 0.1) -> int:
    """Bit mask of the voxels from ``bottom`` to ``top`` (a surface in each)."""
    k0, k1 = int(round(bottom / voxel)), int(round(top / voxel))
    return sum(1 << k for k in range(k0, k1))


def synthetic_room(width: float, depth: float):
    rows, cols = int(round(depth / RES)) + 2, int(round(width / RES)) + 2
    data = np.zeros((rows, cols), np.int16)
    data[0, :] = data[-1, :] = data[:, 0] = data[:, -1] = 100
    levels = np.zeros((rows, cols), np.int64)
    levels[data > 0] = column_mask(0.0, 2.0)                    # walls seen to 2 m
    prob = np.zeros((rows, cols))
    top = np.zeros((rows, cols))
    counter = (slice(1, rows - 1), slice(1, 1 + int(0.6 / RES)))
    data[counter] = 100
    levels[counter] = column_mask(0.8, 0.9) | column_mask(1.5, 2.2)  # top, wall cabinet
    top[counter] = 0.95
    prob[counter] = 0.002
    # bottles: 0.1 m columns to 1.2 m in the counter's middle third
    r0, r1 = rows // 3, 2 * rows // 3
    bottles = (slice(r0, r1), slice(1 + int(0.3 / RES), 1 + int(0.4 / RES)))
    levels[bottles] |= column_mask(0.9, 1.2)
    tr, tc = rows // 2, cols // 2 + int(0.5 / RES)
    table = (slice(tr - 8, tr + 8), slice(tc - 12, tc + 12))
    data[table] = 100
    levels[table] = column_mask(0.7, 0.8)
    top[table] = 0.8
    prob[table] = 0.002
    target = np.where(prob > 0.0, top, 1.0)
    return GridMap(data, RES), levels, prob, target


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--width", type=float, default=7.0, help="[m] room width (x)")
    ap.add_argument("--depth", type=float, default=8.5, help="[m] room depth (y)")
    ap.add_argument("--repeat", type=int, default=3, help="runs per variant (best kept)")
    args = ap.parse_args(argv)
    if not (args.width >= 2.0 and args.depth >= 2.0 and args.repeat >= 1):
        print("view_benchmark: --width and --depth of at least 2 m and --repeat >= 1",
              file=sys.stderr)
        return 2
    grid, levels, prob, target = synthetic_room(args.width, args.depth)
    robot = Pose2D(grid.shape[1] * RES / 2 - 0.8, grid.shape[0] * RES / 2, 0.0)
    acc = compute_accessibility(grid, robot, 0.3)
    accessible = acc.accessible
    direction = direction_map(accessible, 0.15, RES)
    interest = border_map(accessible, 0.15, RES)
    dist = path_distances(accessible, tuple(acc.start_cell), RES)
    visited = np.zeros((8, grid.shape[0] // 5 + 1, grid.shape[1] // 5 + 1), dtype=bool)
    model = ViewModel(sectors=8, sample_spacing=0.25, half_fov=math.radians(29.0),
                      min_range=0.55, full_range=1.0, max_range=1.6,
                      edge=math.radians(10.0), seen_range=1.6,
                      visibility_sigma=math.radians(45.0), v_b=1e-4, omega=0.4, v=0.2,
                      t_const=3.0, occlusion=False)
    variants = (("thesis", model, True),
                ("occlusion", dataclasses.replace(model, occlusion=True), True),
                ("occlusion_residual", dataclasses.replace(model, occlusion=True), False))
    for name, m, gate in variants:
        best_s, best = math.inf, None
        for _ in range(args.repeat):
            t0 = time.process_time()
            best = best_view(grid, accessible, prob, direction, interest, visited, dist,
                             robot, m, levels=levels, target_height=target,
                             require_coverage=gate)
            best_s = min(best_s, time.process_time() - t0)
        print("variant=%s candidates=%d best_p=%.4f best=(%.2f,%.2f,%.0f) cpu_s=%.3f"
              % (name, best.candidates, best.p_find, best.pose.x, best.pose.y,
                 math.degrees(best.pose.theta), best_s))
    return 0
