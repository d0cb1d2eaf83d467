"""The next best view of the search task (thesis 5.7.4, 6.7.4, listings 6.22, 6.24).

Sample poses lie at the centres of ``step`` x ``step`` cell blocks (``sample_spacing``),
or at the accessible cell nearest the centre, one per sector heading. A pose is a
candidate when its cell is accessible and no image was taken from its block and sector
before. For each candidate, Eq. 5.33 runs over the
detection kernel of its heading (figure 5.19) with the visibility model (Eq. 5.34, our
choice) and the 2D object probability map; Eq. 5.35 counts the not-fully-viewed border
cells whose counter the view would increase (inside the seen cone, outward direction in
the view's sector or a neighbour); Eq. 5.32 uses the path length from the robot; Eq. 5.31
picks the best.

Beyond the thesis (docs/low_level_planner.md, "What hides a surface"): with
``ViewModel.occlusion`` a (cell, pose) pair also needs a clear line of sight from the
camera over the surfaces the search has seen (:func:`visibility.line_of_sight`), and with
``require_coverage=False`` (the residual pass after the thesis' rule has ended a room's
search) poses without border cells of interest count with B = 0 instead of -inf.
"""
from __future__ import annotations

import dataclasses
import math
from typing import Optional

import numpy as np

from active_object_search.core.geometry import Pose2D
from active_object_search.navigation.grid import GridMap
from active_object_search.planning.low_level.detection_kernel import Kernel, make_kernel
from active_object_search.planning.low_level.seen_maps import (behind_cells, sector_heading,
                                                               sector_of)
from active_object_search.planning.low_level.view_value import (coverage_term,
                                                                 finding_probability,
                                                                 travel_times, view_value)
from active_object_search.planning.low_level.visibility import (line_of_sight, ray_samples,
                                                                 visibility_probability)


@dataclasses.dataclass(frozen=True)
class ViewModel:
    """What the view evaluation needs of the robot, camera and search options."""
    sectors: int
    sample_spacing: float
    half_fov: float
    min_range: float
    full_range: float
    max_range: float
    edge: float
    seen_range: float
    visibility_sigma: float
    v_b: float
    omega: float
    v: float
    t_const: float
    behind: float = 0.0        # [m] border coverage read this far behind the border
    occlusion: bool = False    # line of sight over the seen surfaces (beyond the thesis)
    camera_height: float = 1.0  # [m] where the line of sight starts
    voxel: float = 0.1         # [m] the search's 3D map: its voxels (the levels)
    transmission: float = 0.0  # of a view through one hiding line sample (0: opaque)


@dataclasses.dataclass
class BestView:
    pose: Optional[Pose2D]     # None: no candidate pose at all
    value: float               # Eq. 5.31 objective of the best pose (-inf: none)
    p_find: float              # P(o | p*)
    coverage: float            # B(p*)
    time: float                # T(p0, p*)
    candidates: int            # poses evaluated
    p_find_left: float = 0.0   # max P(o|p) over the candidates with B(p) > 0


def sample_cells(usable: np.ndarray, step: int):
    """(n, 2) sample cells and their (n, 2) block indices: per ``step`` x ``step`` block,
    the ``usable`` cell nearest the block centre (the centre itself when usable), so a
    block whose centre is blocked still offers a pose in a narrow passage through it."""
    rows, cols = np.nonzero(usable)
    if not len(rows):
        return np.zeros((0, 2), dtype=int), np.zeros((0, 2), dtype=int)
    br, bc = rows // step, cols // step
    d2 = (rows - (br * step + step // 2)) ** 2 + (cols - (bc * step + step // 2)) ** 2
    block = br * (usable.shape[1] // step + 1) + bc
    order = np.lexsort((d2, block))
    first = order[np.r_[True, block[order][1:] != block[order][:-1]]]
    return (np.stack([rows[first], cols[first]], axis=1),
            np.stack([br[first], bc[first]], axis=1))


class PaddedMaps:
    """The maps a view evaluation reads, padded by the kernel radius so every kernel
    cell of every candidate is one flat index (no bounds checks on the hot path)."""

    def __init__(self, prob: np.ndarray, direction: np.ndarray, interest: np.ndarray,
                 border_sector: np.ndarray, pad: int,
                 levels: Optional[np.ndarray] = None,
                 target_height: Optional[np.ndarray] = None) -> None:
        self.pad = pad
        self.cols = prob.shape[1] + 2 * pad
        self.prob = np.pad(prob.astype(float), pad).ravel()
        self.direction = np.pad(direction.astype(float), pad,
                                constant_values=np.nan).ravel()
        self.interest = np.pad(interest > 0, pad).ravel()
        self.border_sector = np.pad(border_sector.astype(int), pad,
                                    constant_values=-1).ravel()
        self.levels = None if levels is None else \
            np.pad(np.asarray(levels, dtype=np.int64), pad).ravel()
        self.target_height = None if target_height is None else \
            np.pad(np.asarray(target_height, dtype=float), pad).ravel()

    def flat(self, cells: np.ndarray) -> np.ndarray:
        return (cells[:, 0] + self.pad) * self.cols + cells[:, 1] + self.pad

    def offsets(self, offsets: np.ndarray) -> np.ndarray:
        return offsets[:, 0] * self.cols + offsets[:, 1]


def evaluate_views(cells: np.ndarray, sector: int, kernel: Kernel, cone: Kernel,
                   maps: PaddedMaps, model: ViewModel, rays=None,
                   require_coverage: bool = True):
    """(P(o|p), |C_B_interest|) of Eq. 5.33 and 5.35 for candidate ``cells`` viewing
    along ``sector``; only kernel cells with a non-zero probability enter the product,
    only not-fully-viewed border cells the count. ``rays``: :func:`ray_samples` of the
    kernel's cells when the line of sight counts (``maps`` then carries the levels)."""
    base = maps.flat(cells)
    cidx = base[:, None] + maps.offsets(cone.offsets)[None, :]
    rows, cols = np.nonzero(maps.interest[cidx])
    ks = maps.border_sector[cidx[rows, cols]]
    near = (ks == sector) | (ks == (sector - 1) % model.sectors) | \
        (ks == (sector + 1) % model.sectors)
    n_interest = np.bincount(rows[near], minlength=len(cells))
    # B = -inf makes the objective -inf whatever P is: P only where B > 0
    live = np.nonzero(n_interest > 0)[0] if require_coverage else np.arange(len(cells))
    p_find = np.zeros(len(cells))
    if len(live):
        idx = base[live, None] + maps.offsets(kernel.offsets)[None, :]
        p = maps.prob[idx]
        rows, cols = np.nonzero(p > 0.0)
        vis = visibility_probability(kernel.bearings[cols], maps.direction[idx[rows, cols]],
                                     model.visibility_sigma)
        if rays is not None and maps.levels is not None and len(rows):
            ray_cells, ray_t, ray_valid = rays
            samples = base[live][rows][:, None] + \
                maps.offsets(ray_cells.reshape(-1, 2)).reshape(ray_t.shape)[cols]
            vis = vis * line_of_sight(maps.levels, samples, ray_t[cols], ray_valid[cols],
                                      model.camera_height,
                                      maps.target_height[idx[rows, cols]], model.voxel,
                                      0.5 * model.voxel, model.transmission)
        p_find[live] = finding_probability(p[rows, cols], vis, kernel.values[cols], rows,
                                           len(live))
    return p_find, n_interest


def best_view(grid: GridMap, accessible: np.ndarray, prob: np.ndarray,
              direction: np.ndarray, interest: np.ndarray, visited: np.ndarray,
              distances: np.ndarray, robot: Pose2D, model: ViewModel,
              chunk: int = 256, levels: Optional[np.ndarray] = None,
              target_height: Optional[np.ndarray] = None,
              require_coverage: bool = True) -> BestView:
    """Listing 6.22 with Eq. 5.31: the best accessible, unvisited sample pose.
    ``visited`` is ``PreviousPoses.visited(grid, step)``; ``distances`` the path lengths
    from the robot (inf where unreachable). With ``model.occlusion``, ``levels`` (seen
    surface voxels per cell, :func:`probability_2d.surface_levels`) and ``target_height`` (the
    height of each cell's probability) give the line of sight; ``require_coverage=False``
    lets poses without border cells of interest count with B = 0."""
    step = max(1, int(round(model.sample_spacing / grid.resolution)))
    cells, blocks = sample_cells((accessible > 0) & np.isfinite(distances), step)
    border_sector = np.where((interest > 0) & np.isfinite(direction),
                             sector_of(np.nan_to_num(direction), model.sectors), -1)
    counted = interest
    if model.behind > 0.0:
        # Eq. 5.35 counts a border cell where its counter is read: ``behind`` beyond it
        rows, cols = np.nonzero(border_sector >= 0)
        rb, cb = behind_cells(rows, cols, direction, model.behind, grid)
        counted = np.zeros(interest.shape, dtype=np.uint8)
        shifted = np.full(interest.shape, -1, dtype=int)
        counted[rb, cb], shifted[rb, cb] = 1, border_sector[rows, cols]
        border_sector = shifted
    yaw0 = grid.origin.theta
    occlude = model.occlusion and levels is not None and target_height is not None
    maps = PaddedMaps(prob, direction, counted, border_sector,
                      int(math.ceil(max(model.max_range, model.seen_range)
                                    / grid.resolution)) + 2,
                      levels=levels if occlude else None,
                      target_height=target_height if occlude else None)
    best = BestView(None, -math.inf, 0.0, -math.inf, math.inf, 0)
    p_left = 0.0
    centres = grid.cell_to_world(cells) if len(cells) else np.zeros((0, 2))
    for s in range(model.sectors):
        free = ~visited[s, blocks[:, 0], blocks[:, 1]] if len(cells) else np.zeros(0, bool)
        cs, xy = cells[free], centres[free]
        if not len(cs):
            continue
        heading = sector_heading(s, model.sectors)
        kernel = make_kernel(heading, grid.resolution, min_range=model.min_range,
                             full_range=model.full_range, max_range=model.max_range,
                             half_fov=model.half_fov, edge=model.edge, map_yaw=yaw0)
        cone = make_kernel(heading, grid.resolution, min_range=0.0,
                           full_range=model.seen_range, max_range=model.seen_range + 1e-6,
                           half_fov=model.half_fov, edge=1e-9, map_yaw=yaw0)
        # the target's own column (one 3D voxel) does not hide it
        rays = ray_samples(kernel.offsets, grid.resolution, model.voxel) if occlude \
            else None
        for i in range(0, len(cs), chunk):
            part = cs[i:i + chunk]
            p_find, n_int = evaluate_views(part, s, kernel, cone, maps, model, rays,
                                           require_coverage)
            b = coverage_term(n_int, model.v_b)
            if not require_coverage:
                b = np.maximum(b, 0.0)
            t = travel_times(robot, xy[i:i + chunk, 0], xy[i:i + chunk, 1],
                             np.full(len(part), heading), model.omega, model.v,
                             model.t_const, distances[part[:, 0], part[:, 1]])
            value = view_value(p_find, b, t)
            best.candidates += len(part)
            gate = b > 0.0 if require_coverage else np.ones(len(b), dtype=bool)
            if np.any(gate):
                p_left = max(p_left, float(np.max(p_find[gate])))
            j = int(np.argmax(value))
            if value[j] > best.value:
                best = BestView(Pose2D(float(xy[i + j, 0]), float(xy[i + j, 1]), heading),
                                float(value[j]), float(p_find[j]), float(b[j]),
                                float(t[j]), best.candidates)
    best.p_find_left = p_left
    return best


def save_view_decision(path: str, grid: GridMap, accessible: np.ndarray, prob: np.ndarray,
                       interest: np.ndarray, visited: np.ndarray, robot: Pose2D,
                       best: BestView, stamp: float, levels: Optional[np.ndarray] = None,
                       target_height: Optional[np.ndarray] = None) -> None:
    """One view-pose decision as an npz (the low-level planner's ``~debug_dir``): the
    navigation grid (int8), its resolution and origin (x, y, theta), the accessible map,
    the probability map of Eq. 5.33 (float32), the interesting border cells, the visited
    sample poses, the robot pose, the chosen pose (NaN when none), its P(o|p), B(p) and
    Eq. 5.31 value, the sim time, and with the line of sight the surface voxel bit masks
    (int64) and the probability's heights (float32)."""
    bp = best.pose or Pose2D(math.nan, math.nan, math.nan)
    extra = {}
    if levels is not None:
        extra["surface_levels"] = np.asarray(levels, dtype=np.int64)
    if target_height is not None:
        extra["target_height"] = np.asarray(target_height, dtype=np.float32)
    np.savez_compressed(
        path, grid=np.asarray(grid.data).astype(np.int8), resolution=grid.resolution,
        origin=np.array(grid.origin.as_tuple()), accessible=np.asarray(accessible),
        probability=np.asarray(prob, dtype=np.float32), interest=np.asarray(interest),
        visited=np.asarray(visited), robot=np.array(robot.as_tuple()),
        best=np.array(bp.as_tuple()), p_find=best.p_find, coverage=best.coverage,
        value=best.value, stamp=stamp, **extra)


IMAGE_LOG_FIELDS = ("stamp", "robot_x", "robot_y", "robot_theta", "samples", "max_p",
                    "max_p_x", "max_p_y", "max_p_z", "max_p_weight", "best_voxel_p",
                    "best_voxel_x", "best_voxel_y", "best_voxel_z", "turn_rate")


def image_log_row(stamp: float, robot: Pose2D, points: np.ndarray, probs: np.ndarray,
                  weights: np.ndarray, best_voxel, turn_rate: float = math.nan) -> dict:
    """One integrated image of the search as a row of the ``~debug_dir``'s images.csv:
    the robot pose, the sample with the searched class' highest probability (its map
    position and the miss weight it was integrated with) and the search map's most
    likely voxel after the image (``SearchObjectMap.most_likely()``; NaN when none),
    and the robot's turn rate at the image [rad/s] (its misses' blur)."""
    pts = np.asarray(points, dtype=float).reshape(-1, 3)
    p = np.asarray(probs, dtype=float).reshape(-1)
    w = np.asarray(weights, dtype=float).reshape(-1)
    row = dict.fromkeys(IMAGE_LOG_FIELDS, math.nan)
    row.update(stamp=stamp, robot_x=robot.x, robot_y=robot.y, robot_theta=robot.theta,
               samples=len(p), turn_rate=turn_rate)
    finite = np.isfinite(p)
    if finite.any():
        i = int(np.argmax(np.where(finite, p, -np.inf)))
        row.update(max_p=p[i], max_p_x=pts[i, 0], max_p_y=pts[i, 1], max_p_z=pts[i, 2],
                   max_p_weight=w[i] if i < len(w) else math.nan)
    if best_voxel is not None:
        (bx, by, bz), bp = best_voxel
        row.update(best_voxel_p=bp, best_voxel_x=bx, best_voxel_y=by, best_voxel_z=bz)
    return row
