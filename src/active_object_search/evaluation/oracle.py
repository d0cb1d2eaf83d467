"""The oracle of a search episode (issue "search in real homes"): the time a robot that
knows where the object is would need to see it.

That is the shortest drive, at the navigation server's speed and turn limits, from the
start pose to the cheapest pose from which the object's centre is inside the main camera's
view cone and depth range with a free line of sight. A search's ``time / oracle`` tells how
far it is from the best any searcher could do in that home.

The model (docs/evaluation.md):
- the drivable space is the ground-truth footprint map (every obstacle from 0.02 m to the
  robot's height, table tops included) eroded by the robot radius plus the planner's
  padding; paths are shortest 8-connected grid paths (``scipy.sparse.csgraph.dijkstra``);
- a view pose stands on a drivable cell and faces the object; the object is seen when one
  of its sample points (its centre and its box's corners shrunk to 80 %), in the camera's
  optical frame, lies within the horizontal and vertical field of view and the depth
  range, and the first surface a ray from the camera to that point hits is the object
  itself (Embree ray cast through the simulator's scene);
- time = path length / max_vel_x + total turning / max_vel_theta, the turning being the
  turn from the start heading onto the path, the heading changes along the path sampled
  every ``turn_spacing`` metres, and the final turn to face the object. Because the turning
  time is never negative, candidates are taken in order of drive time and the search stops
  once the drive time alone exceeds the best total: the minimum is exact under the model.
"""
from __future__ import annotations

import dataclasses
import math
from typing import Optional, Tuple

import numpy as np
from scipy import ndimage
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra

from active_object_search.core.geometry import wrap_angle


@dataclasses.dataclass(frozen=True)
class OracleOptions:
    """Defaults are config/navigation.yaml's controller and costmap values."""
    max_vel_x: float = 0.4          # [m/s] navigation controller max_vel_x
    max_vel_theta: float = 0.5      # [rad/s] navigation controller max_vel_theta
    clearance: float = 0.23         # [m] costmap robot_radius 0.18 + footprint_padding 0.05
    resolution: float = 0.05        # [m] grid cell
    robot_height: float = 1.1       # [m] obstacles below it block the robot (5.2)
    turn_spacing: float = 0.25      # [m] path sampling for the heading changes

    def __post_init__(self):
        for name in ("max_vel_x", "max_vel_theta", "resolution", "turn_spacing"):
            if not getattr(self, name) > 0:
                raise ValueError("OracleOptions.%s must be > 0, got %r"
                                 % (name, getattr(self, name)))
        if self.clearance < 0:
            raise ValueError("OracleOptions.clearance must be >= 0, got %r" % self.clearance)


@dataclasses.dataclass(frozen=True)
class OracleResult:
    time_s: float                 # inf when no view pose can be reached
    path_m: float
    turn_rad: float
    view_pose: Optional[Tuple[float, float, float]]   # x, y, yaw in the world
    view_poses: int               # drivable, reachable poses that see the object


def drivable_cells(occupancy: np.ndarray, resolution: float, clearance: float) -> np.ndarray:
    """Cells whose centre is more than ``clearance`` from every cell that is not free
    (occupied or unknown) in a ternary grid."""
    free = occupancy == 0
    dist = ndimage.distance_transform_edt(free) * resolution
    return free & (dist > clearance)


def grid_graph(mask: np.ndarray, resolution: float):
    """Sparse 8-connected graph over the True cells of ``mask`` (edge = step length);
    returns (graph, flat index -> node, node -> (row, col))."""
    h, w = mask.shape
    node = np.full(mask.shape, -1, dtype=np.int64)
    cells = np.argwhere(mask)
    node[cells[:, 0], cells[:, 1]] = np.arange(len(cells))
    rows, cols, vals = [], [], []
    for dr, dc in ((0, 1), (1, 0), (1, 1), (1, -1)):
        r0, r1 = max(0, -dr), h - max(0, dr)
        c0, c1 = max(0, -dc), w - max(0, dc)
        a = node[r0:r1, c0:c1]
        b = node[r0 + dr:r1 + dr, c0 + dc:c1 + dc]
        ok = (a >= 0) & (b >= 0)
        rows.append(a[ok])
        cols.append(b[ok])
        vals.append(np.full(int(ok.sum()), resolution * math.hypot(dr, dc)))
    n = len(cells)
    graph = coo_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                       shape=(n, n)).tocsr()
    return graph, node, cells


def path_turning(points: np.ndarray, start_yaw: float, final_yaw: float,
                 spacing: float) -> float:
    """[rad] turning along a polyline: onto its first heading from ``start_yaw``, the
    heading changes between points resampled every ``spacing`` metres, then to
    ``final_yaw``. A path without length turns straight from start to final."""
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    if len(pts) >= 2:
        seg = np.hypot(*np.diff(pts, axis=0).T)
        s = np.concatenate([[0.0], np.cumsum(seg)])
        if s[-1] > 1e-9:
            samples = np.append(np.arange(0.0, s[-1], spacing), s[-1])
            pts = np.column_stack([np.interp(samples, s, pts[:, 0]),
                                   np.interp(samples, s, pts[:, 1])])
            d = np.diff(pts, axis=0)
            d = d[np.hypot(d[:, 0], d[:, 1]) > 1e-9]
            heads = np.arctan2(d[:, 1], d[:, 0])
            turns = abs(wrap_angle(heads[0] - start_yaw))
            turns += float(np.abs([wrap_angle(a) for a in np.diff(heads)]).sum())
            return turns + abs(wrap_angle(final_yaw - heads[-1]))
    return abs(wrap_angle(final_yaw - start_yaw))


def object_samples(centre: np.ndarray, size: np.ndarray, yaw: float = 0.0,
                   shrink: float = 0.8) -> np.ndarray:
    """The object's centre and the 8 corners of its box (``size`` along its ``yaw``)
    shrunk towards the centre: the points whose line of sight is tested (a knife half
    hidden behind bottles is seen)."""
    signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    local = signs * (shrink * np.asarray(size, dtype=float) / 2.0)
    c, s = math.cos(yaw), math.sin(yaw)
    rot = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    return np.vstack([centre, centre + local @ rot.T])


def visible_from(scene, camera, target_owner: int, samples: np.ndarray,
                 xy: np.ndarray, yaw: Optional[np.ndarray] = None
                 ) -> Tuple[np.ndarray, np.ndarray]:
    """For robot positions ``xy`` (N, 2) facing the first of ``samples`` (the object's
    centre), or with the headings ``yaw`` (N,) when given: whether any sample lies in the
    view cone and depth range with the object as the first surface on its ray, and the
    yaws."""
    opt = camera.options
    centre = samples[0]
    if yaw is None:
        yaw = np.arctan2(centre[1] - xy[:, 1], centre[0] - xy[:, 0])
    yaw = np.asarray(yaw, dtype=float).reshape(len(xy))
    c, s = np.cos(yaw), np.sin(yaw)
    mx, my, mz = camera.mount
    origin = np.column_stack([xy[:, 0] + c * mx - s * my, xy[:, 1] + s * mx + c * my,
                              np.full(len(xy), mz)])
    n, m = len(xy), len(samples)
    v = samples[None, :, :] - origin[:, None, :]                      # (n, m, 3)
    # into the optical frame: base axes rotated by -yaw, then base -> optical
    base = np.stack([c[:, None] * v[..., 0] + s[:, None] * v[..., 1],
                     -s[:, None] * v[..., 0] + c[:, None] * v[..., 1], v[..., 2]], axis=-1)
    optical = base @ camera.r_base_optical
    z = optical[..., 2]
    with np.errstate(divide="ignore", invalid="ignore"):
        ok = ((z >= opt.range_min) & (z <= opt.range_max)
              & (np.abs(optical[..., 0] / z) <= math.tan(math.radians(opt.hfov_deg) / 2))
              & (np.abs(optical[..., 1] / z) <= math.tan(math.radians(opt.vfov_deg) / 2)))
    ok = ok.reshape(-1)
    idx = np.flatnonzero(ok)
    if len(idx):
        vv = v.reshape(-1, 3)[idx]
        oo = np.repeat(origin, m, axis=0)[idx]
        hits = scene.cast(oo, vv / np.linalg.norm(vv, axis=1)[:, None])
        ok[idx] = hits.owner == target_owner
    return ok.reshape(n, m).any(axis=1), yaw


def oracle(world, scene, camera, start_xy_yaw: Tuple[float, float, float],
           target_name: str, options: OracleOptions = OracleOptions()) -> OracleResult:
    """The oracle time of finding ``target_name`` (a world object) from the start pose."""
    from active_object_search.sim.scene import ground_truth_map
    target = world.object_named(target_name)
    owner = scene.owner_index(target_name)
    grid, origin = ground_truth_map(world, scene.boxes, options.resolution,
                                    band=(0.02, options.robot_height))
    res = options.resolution
    mask = drivable_cells(grid, res, options.clearance)
    x0, y0, yaw0 = start_xy_yaw
    start = np.floor((np.array([x0, y0]) - origin) / res).astype(int)[::-1]  # row, col
    if not mask.any():
        return OracleResult(math.inf, math.inf, math.inf, None, 0)
    if not (0 <= start[0] < mask.shape[0] and 0 <= start[1] < mask.shape[1]
            and mask[start[0], start[1]]):
        # the start stands closer to an obstacle than the clearance: leave from the
        # nearest drivable cell, as the planner's start escape does
        cells = np.argwhere(mask)
        start = cells[np.argmin(np.hypot(*(cells - start).T))]
    graph, node, cells = grid_graph(mask, res)
    dist, pred = dijkstra(graph, directed=False, indices=int(node[start[0], start[1]]),
                          return_predecessors=True)
    centres = origin[None, :] + (cells[:, ::-1] + 0.5) * res
    centre = np.asarray(target.center, dtype=float)
    samples = object_samples(centre, target.size, float(target.yaw))
    near = np.isfinite(dist) & (np.hypot(*(centres - centre[:2]).T)
                                <= camera.options.range_max + np.linalg.norm(camera.mount[:2]))
    cand = np.flatnonzero(near)
    seen, yaws = visible_from(scene, camera, owner, samples, centres[cand])
    cand, yaws = cand[seen], yaws[seen]
    if len(cand) == 0:
        return OracleResult(math.inf, math.inf, math.inf, None, 0)
    order = np.argsort(dist[cand], kind="stable")
    best = (math.inf, math.inf, math.inf, None)
    start_node = int(node[start[0], start[1]])
    for k in order:
        n, yaw = int(cand[k]), float(yaws[k])
        if dist[n] / options.max_vel_x >= best[0]:
            break  # the drive alone is slower than the best total: nothing better follows
        chain = [n]
        while chain[-1] != start_node:
            chain.append(int(pred[chain[-1]]))
        # the path starts at the exact start position instead of its cell's centre
        pts = np.vstack([[x0, y0], centres[chain[::-1][1:]]])
        length = float(np.hypot(*np.diff(pts, axis=0).T).sum())
        turn = path_turning(pts, yaw0, yaw, options.turn_spacing)
        total = length / options.max_vel_x + turn / options.max_vel_theta
        if total < best[0]:
            best = (total, length, turn, (float(centres[n, 0]), float(centres[n, 1]), yaw))
    return OracleResult(best[0], best[1], best[2], best[3], len(cand))
