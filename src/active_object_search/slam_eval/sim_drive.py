"""SLAM on the built-in simulator: a scripted drive through a world, the RBPF over its scans
and odometry (via slam_offline, the same core the node runs), the map compared with the
world's ground-truth occupancy.

The drive visits every room (its label point) through the doorways and comes back to the
start, on shortest paths over the ground-truth free space kept ``clearance`` away from
obstacles, followed by a pure-pursuit controller. Odometry drift comes from the simulator's
odometry noise model (set here; the simulator's default is noise-free).
"""
from __future__ import annotations

import dataclasses
import math
import subprocess
import tempfile
from pathlib import Path
from typing import Any, Callable, List, Optional, Sequence, Tuple

import numpy as np
import scipy.ndimage as ndi
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra

from .poses import relative, wrap


def free_space_graph(free: np.ndarray):
    """8-connected grid graph over the True cells of ``free`` (edge lengths in cells)."""
    h, w = free.shape
    idx = np.arange(h * w).reshape(h, w)
    rows, cols, vals = [], [], []
    for dy, dx, cost in ((0, 1, 1.0), (1, 0, 1.0), (1, 1, math.sqrt(2)), (1, -1, math.sqrt(2))):
        sa = (slice(max(0, -dy), h - max(0, dy)), slice(max(0, -dx), w - max(0, dx)))
        sb = (slice(max(0, dy), h + min(0, dy)), slice(max(0, dx), w + min(0, dx)))
        ok = free[sa] & free[sb]
        rows.append(idx[sa][ok])
        cols.append(idx[sb][ok])
        vals.append(np.full(int(ok.sum()), cost))
    r, c, v = np.concatenate(rows), np.concatenate(cols), np.concatenate(vals)
    return coo_matrix((np.concatenate([v, v]), (np.concatenate([r, c]), np.concatenate([c, r]))),
                      shape=(h * w, h * w)).tocsr()


class UnreachableWaypoints(ValueError):
    """Waypoints of a tour that no free cell connected to the start can stand in for."""

    def __init__(self, names: Sequence[str]):
        self.names = list(names)
        super().__init__("not reachable from the start through free space: "
                         + ", ".join(self.names))


@dataclasses.dataclass
class Tour:
    path: np.ndarray          # (K, 2) world xy, cell centres, start to end
    points: np.ndarray        # (M, 2) the reachable points that stand in for the waypoints
    visited: List[str]        # names of the waypoints the path goes through, in order
    unreachable: List[str]    # names of the waypoints left out (no reachable cell)
    narrow_m: float = 0.0     # length of the path closer than the preferred clearance


def _cell_centres(shape: Tuple[int, int], origin: np.ndarray, res: float) -> np.ndarray:
    h, w = shape
    yy, xx = np.mgrid[0:h, 0:w]
    return origin + (np.column_stack([xx.ravel(), yy.ravel()]) + 0.5) * res


def _free_graph(gt: np.ndarray, res: float, clearance: float, min_clearance: float,
                narrow_cost: float):
    """Clearance of every cell [m], the cells usable (>= min_clearance) and the graph over
    them, edges into a cell closer than ``clearance`` costing ``narrow_cost`` times more."""
    dist = ndi.distance_transform_edt(gt == 0) * res
    usable = dist >= min_clearance
    graph = free_space_graph(usable).tocoo()
    if min_clearance < clearance:
        narrow = (dist < clearance).ravel()
        scale = np.where(narrow[graph.row] | narrow[graph.col], narrow_cost, 1.0)
        graph = coo_matrix((graph.data * scale, (graph.row, graph.col)), shape=graph.shape)
    return dist, usable, graph.tocsr()


class FreeSpace:
    """The planner of :func:`tour_through` kept for many queries on one map: the graph
    over the cells at least ``min_clearance`` clear of the ternary map ``gt``'s non-free
    cells, edges into cells closer than ``clearance`` costing ``narrow_cost`` times more.
    Points stand in by their nearest usable cell within ``max_snap`` [m]."""

    def __init__(self, gt: np.ndarray, origin: np.ndarray, res: float, clearance: float,
                 min_clearance: Optional[float] = None, narrow_cost: float = 10.0,
                 max_snap: float = 0.5):
        lo = clearance if min_clearance is None else min(min_clearance, clearance)
        self.clearance, self.min_clearance, self.max_snap = clearance, lo, max_snap
        self.dist, self.usable, self.graph = _free_graph(gt, res, clearance, lo, narrow_cost)
        self.centres = _cell_centres(self.usable.shape, np.asarray(origin, float), res)
        self._fidx = np.flatnonzero(self.usable.ravel())
        self._search: dict = {}

    def snap(self, xy, among: Optional[np.ndarray] = None) -> Optional[int]:
        """The usable cell (flat index) nearest to ``xy`` within ``max_snap``, only among
        the flat indices ``among`` when given; None when there is none."""
        ks = self._fidx if among is None else np.asarray(among)
        if len(ks) == 0:
            return None
        d2 = np.sum((self.centres[ks] - np.asarray(xy, float)) ** 2, axis=1)
        i = int(np.argmin(d2))
        return int(ks[i]) if d2[i] <= self.max_snap ** 2 else None

    def search(self, cell: int):
        """(costs [cells], predecessors) of the shortest paths from ``cell`` (cached)."""
        if cell not in self._search:
            self._search[cell] = dijkstra(self.graph, indices=cell, return_predecessors=True)
        return self._search[cell]

    def path_cells(self, a: int, b: int) -> Optional[List[int]]:
        """Flat cell indices of the shortest path from cell ``a`` to cell ``b``, both
        included; None when ``b`` cannot be reached from ``a``."""
        cost, pred = self.search(a)
        if not np.isfinite(cost[b]):
            return None
        seg = [b]
        while seg[-1] != a:
            seg.append(int(pred[seg[-1]]))
        return seg[::-1]

    def path(self, a: int, b: int) -> Optional[np.ndarray]:
        """World xy (K, 2) of :meth:`path_cells`; None when ``b`` cannot be reached."""
        cells = self.path_cells(a, b)
        return None if cells is None else self.centres[np.asarray(cells)]


def tour_through(gt: np.ndarray, origin: np.ndarray, res: float, waypoints: np.ndarray,
                 clearance: float, *, names: Optional[Sequence[str]] = None,
                 regions: Optional[Sequence[Optional[np.ndarray]]] = None,
                 min_clearance: Optional[float] = None, narrow_cost: float = 10.0,
                 max_snap: float = 0.5) -> Tour:
    """The tour of :func:`plan_tour` with what it could and could not reach.

    The first waypoint is the start: the cell it snaps to (the nearest usable one, within
    ``max_snap``, else nothing is reachable) decides which cells are reachable. Every
    later waypoint is stood in for by a reachable cell: with ``regions[i]`` (a polygon,
    e.g. a room's outline) the reachable cell inside it
    nearest to the waypoint, among those at least ``clearance`` clear when there are any
    (so a room is visited at a point the robot can stand on, not at a label point on a
    table); without a region, the nearest reachable cell if it lies within ``max_snap``
    [m] (a doorway's centre stands for its own side of the wall, not the far one). A
    waypoint with no such cell is named in ``unreachable`` and left out. With ``min_clearance`` below ``clearance`` the
    path may pass cells down to ``min_clearance`` clear (a narrow doorway), each step
    there costing ``narrow_cost`` times its length, so it does only where it must."""
    waypoints = np.asarray(waypoints, dtype=float).reshape(-1, 2)
    names = list(names) if names is not None else [f"waypoint {i}" for i in range(len(waypoints))]
    if len(names) != len(waypoints):
        raise ValueError(f"{len(names)} names for {len(waypoints)} waypoints")
    if regions is not None and len(regions) != len(waypoints):
        raise ValueError(f"{len(regions)} regions for {len(waypoints)} waypoints")
    fs = FreeSpace(gt, origin, res, clearance, min_clearance, narrow_cost, max_snap)
    dist, usable, centres = fs.dist, fs.usable, fs.centres
    h, w = usable.shape
    if not usable.any():
        raise UnreachableWaypoints(names)
    start = fs.snap(waypoints[0])
    if start is None:  # the start itself is boxed in: nothing is reachable
        return Tour(waypoints[:0], waypoints[:0], [], list(names), 0.0)
    cost, _ = fs.search(start)
    reach = np.isfinite(cost)
    reach_open = reach & (dist.ravel() >= clearance)
    nodes, visited, unreachable = [start], [names[0]], []
    for i in range(1, len(waypoints)):
        cand = reach
        if regions is not None and regions[i] is not None:
            from matplotlib.path import Path as MplPath
            poly = np.asarray(regions[i], dtype=float)
            lo_xy, hi_xy = poly.min(axis=0), poly.max(axis=0)
            box = np.all((centres >= lo_xy) & (centres <= hi_xy), axis=1) & reach
            inside = np.zeros(h * w, dtype=bool)
            inside[box] = MplPath(poly).contains_points(centres[box])
            cand = inside & reach_open if (inside & reach_open).any() else inside
        ks = np.flatnonzero(cand)
        d2 = np.sum((centres[ks] - waypoints[i]) ** 2, axis=1)
        has_region = regions is not None and regions[i] is not None
        if len(ks) == 0 or (not has_region and d2.min() > max_snap ** 2):
            unreachable.append(names[i])
            continue
        nodes.append(int(ks[int(np.argmin(d2))]))
        visited.append(names[i])
    path: List[int] = []  # the tour returns to its start: one search per distinct source
    for a, b in zip(nodes[:-1], nodes[1:]):
        seg = fs.path_cells(a, b)
        path.extend(seg[1:] if path else seg)
    cells = np.asarray(path if path else nodes[:1])
    xy = centres[cells]
    narrow = dist.ravel()[cells] < clearance
    steps = np.hypot(*np.diff(xy, axis=0).T) if len(xy) > 1 else np.zeros(0)
    narrow_m = float(np.sum(steps * (narrow[1:] | narrow[:-1]))) if len(steps) else 0.0
    return Tour(xy, centres[np.asarray(nodes)], visited, unreachable, narrow_m)


def plan_tour(gt: np.ndarray, origin: np.ndarray, res: float, waypoints: np.ndarray,
              clearance: float, *, names: Optional[Sequence[str]] = None,
              regions: Optional[Sequence[Optional[np.ndarray]]] = None,
              min_clearance: Optional[float] = None, narrow_cost: float = 10.0,
              max_snap: float = 0.5, skip_unreachable: bool = False) -> np.ndarray:
    """Shortest path (world xy, (K, 2)) through the waypoints in order over the free cells
    of the ternary map ``gt`` that lie at least ``clearance`` from any non-free cell (see
    :func:`tour_through` for ``names``, ``regions``, ``min_clearance``, ``max_snap``). A
    waypoint nothing
    reachable stands in for raises :class:`UnreachableWaypoints` (a ValueError naming it),
    or with ``skip_unreachable`` is left out."""
    tour = tour_through(gt, origin, res, waypoints, clearance, names=names, regions=regions,
                        min_clearance=min_clearance, narrow_cost=narrow_cost,
                        max_snap=max_snap)
    if tour.unreachable and not skip_unreachable:
        raise UnreachableWaypoints(tour.unreachable)
    return tour.path


def room_tour(gt: np.ndarray, origin: np.ndarray, res: float, start: np.ndarray,
              rooms: Sequence[Tuple[str, np.ndarray]], clearance: float,
              min_clearance: Optional[float] = None, narrow_cost: float = 10.0) -> Tour:
    """From ``start`` to every room (name, outline polygon) and back to the start after
    each, visiting each room at its reachable point nearest its label point; rooms with no
    reachable cell are named in ``Tour.unreachable``, never an error."""
    from active_object_search.sim.render import label_point
    start = np.asarray(start, dtype=float)
    pts, names, regions = [start], ["start"], [None]
    for name, poly in rooms:
        pts += [np.asarray(label_point(np.asarray(poly, dtype=float))), start]
        names += [name, "start"]
        regions += [np.asarray(poly, dtype=float), None]
    tour = tour_through(gt, origin, res, np.asarray(pts), clearance, names=names,
                        regions=regions, min_clearance=min_clearance, narrow_cost=narrow_cost)
    tour.unreachable = [n for n in tour.unreachable if n != "start"]
    # an unreachable room leaves two returns to the start in a row: keep one
    keep = [i for i in range(len(tour.visited))
            if i == 0 or not (tour.visited[i] == tour.visited[i - 1] == "start")]
    tour.visited = [tour.visited[i] for i in keep]
    tour.points = tour.points[keep]
    return tour


@dataclasses.dataclass
class DriveLog:
    stamps: np.ndarray    # (N,)
    truth: np.ndarray     # (N, 3)
    odometry: np.ndarray  # (N, 3)
    ranges: np.ndarray    # (N, B)
    completed: bool = True  # False: stopped by max_time or a stall before the path's end
    collided: bool = False  # stopped after backing off from a contact (stop_on_collision)


def drive(sim, path: np.ndarray, speed: float = 0.3, lookahead: float = 0.25,
          max_time: float = 900.0, stall_s: Optional[float] = None,
          on_step: Optional[Callable[[Any], None]] = None,
          stop_on_collision: bool = False, stand_s: float = 0.0) -> DriveLog:
    """Pure pursuit along the path; records every scan with true pose and odometry.
    Stops at the path's end, at ``max_time`` (simulated) or, with ``stall_s``, when the
    pursuit has not advanced along the path for that long (``DriveLog.completed`` says
    which). A contact backs the robot off for 0.5 s; with ``stop_on_collision`` the drive
    then stops (``DriveLog.collided``). ``on_step`` gets every step's sensor events.
    ``stand_s``: after it stops, the robot is commanded to stand still for that long
    (simulated seconds, scans still recorded), as a real robot stops at its goal; it
    brakes at the drive's acceleration limit, so the first 0.3 s of the stand still move
    it (0.0435 m from 0.3 m/s in 0.01 s steps)."""
    stamps, truth, odom, ranges = [], [], [], []
    k = 0
    turn = 0.0
    backing = 0
    completed = False
    k_best, t_best = 0, sim.time

    collided = False

    def record(ev) -> None:
        if on_step is not None:
            on_step(ev)
        if ev.scan is not None:
            q, o = sim.pose, sim.odometry.pose
            stamps.append(sim.time)
            truth.append((q.x, q.y, q.yaw))
            odom.append((o.x, o.y, o.yaw))
            ranges.append(np.asarray(ev.scan, dtype=float))

    while sim.time < max_time:
        p = sim.pose
        while k < len(path) - 1 and math.hypot(path[k][0] - p.x, path[k][1] - p.y) < lookahead:
            k += 1
        if k > k_best:
            k_best, t_best = k, sim.time
        elif stall_s is not None and sim.time - t_best > stall_s:
            break
        tx, ty = path[k]
        d = math.hypot(tx - p.x, ty - p.y)
        if k == len(path) - 1 and d < 0.1:
            completed = True
            break
        err = wrap(math.atan2(ty - p.y, tx - p.x) - p.yaw)
        if sim.drive.in_collision:
            backing = 50  # contact: back off for 0.5 s, then go on
        if backing > 0:
            backing -= 1
            sim.command(-0.1, 0.0)
            ev = sim.step()
            record(ev)
            if backing == 0 and stop_on_collision:
                collided = True
                break
            continue
        if abs(err) > 1.2:
            # turn in place, keeping the turn's sense (a target straight behind flips sign)
            turn = turn or (1.0 if err > 0 else -1.0)
            v, w = 0.0, 1.2 * turn
        else:
            turn = 0.0
            w = max(-1.5, min(1.5, 2.5 * err))
            v = speed * math.cos(err) ** 2
        sim.command(v, w)
        record(sim.step())
    t_stop = sim.time
    while sim.time - t_stop < stand_s - 1e-9:
        sim.command(0.0, 0.0)
        record(sim.step())
    return DriveLog(np.asarray(stamps), np.asarray(truth), np.asarray(odom), np.asarray(ranges),
                    completed, collided)


def write_carmen(log: DriveLog, path: Path) -> None:
    with open(path, "w") as f:
        f.write("# simulated drive (active_object_search simulator)\n")
        for t, o, r in zip(log.stamps, log.odometry, log.ranges):
            rs = " ".join(f"{v:.4f}" for v in r)
            f.write(f"FLASER {len(r)} {rs} {o[0]:.6f} {o[1]:.6f} {o[2]:.6f} "
                    f"{o[0]:.6f} {o[1]:.6f} {o[2]:.6f} {t:.6f} sim {t:.6f}\n")


def map_iou(slam: np.ndarray, slam_origin: np.ndarray, gt: np.ndarray, gt_origin: np.ndarray,
            res: float) -> dict[str, float]:
    """IoU of the free cells and of the occupied cells (exact, and with one cell of
    tolerance) of two ternary maps (row 0 = lowest y) on the ground truth's cells."""
    off = np.round((slam_origin - gt_origin) / res).astype(int)
    aligned = np.full(gt.shape, -1, dtype=np.int16)
    h, w = slam.shape
    y0, x0 = max(0, off[1]), max(0, off[0])
    y1, x1 = min(gt.shape[0], off[1] + h), min(gt.shape[1], off[0] + w)
    if y1 > y0 and x1 > x0:
        aligned[y0:y1, x0:x1] = slam[y0 - off[1]:y1 - off[1], x0 - off[0]:x1 - off[0]]
    out = {}
    for name, v in (("free", 0), ("occupied", 100)):
        a, b = aligned == v, gt == v
        out[f"iou_{name}"] = float((a & b).sum() / max(1, (a | b).sum()))
    a, b = aligned == 100, gt == 100
    grow = np.ones((3, 3), dtype=bool)
    a_hit = a & ndi.binary_dilation(b, grow)
    b_hit = b & ndi.binary_dilation(a, grow)
    # matched = cells of either map within one cell of the other's; IoU = matched / union
    out["iou_occupied_tol1"] = float((a_hit.sum() + b_hit.sum()) / max(1, a.sum() + b.sum()))
    out["occupied_precision_tol1"] = float(a_hit.sum() / max(1, a.sum()))
    free_s = aligned == 0
    out["free_precision"] = float((free_s & (gt == 0)).sum() / max(1, free_s.sum()))
    known_gt = gt >= 0
    out["coverage"] = float(((aligned >= 0) & known_gt).sum() / max(1, known_gt.sum()))
    return out


def align_rigid(src: np.ndarray, dst: np.ndarray) -> Tuple[float, np.ndarray]:
    """The rotation (rad) and translation (2,) that best map the points ``src`` (N, 2)
    onto ``dst`` (N, 2) in the least-squares sense (Kabsch / Umeyama without scale):
    dst ~ R(theta) src + t."""
    ca, cb = src.mean(axis=0), dst.mean(axis=0)
    h = (src - ca).T @ (dst - cb)
    theta = math.atan2(h[0, 1] - h[1, 0], h[0, 0] + h[1, 1])
    c, s_ = math.cos(theta), math.sin(theta)
    rot = np.array([[c, -s_], [s_, c]])
    return theta, cb - rot @ ca


def endpoint_precision(poses: np.ndarray, ranges: np.ndarray, angles: np.ndarray,
                       valid: np.ndarray, gt: np.ndarray, origin: np.ndarray,
                       res: float) -> float:
    """Share of the scan endpoints (beams ``valid``) placed from ``poses`` (N, 3) that fall
    within one cell (3 x 3) of an obstacle of the ternary map ``gt``; endpoints outside
    the map count as misses."""
    near = ndi.binary_dilation(gt == 100, np.ones((3, 3), dtype=bool))
    a = poses[:, 2:3] + angles[None, :]
    ex = poses[:, 0:1] + ranges * np.cos(a)
    ey = poses[:, 1:2] + ranges * np.sin(a)
    cx = np.floor((ex[valid] - origin[0]) / res).astype(int)
    cy = np.floor((ey[valid] - origin[1]) / res).astype(int)
    inb = (cx >= 0) & (cy >= 0) & (cx < gt.shape[1]) & (cy < gt.shape[0])
    return float(near[cy[inb], cx[inb]].sum() / max(1, len(cx)))


def overlay_png(slam: np.ndarray, slam_origin: np.ndarray, gt: np.ndarray,
                gt_origin: np.ndarray, res: float, truth: np.ndarray, out_png: Path,
                scale: int = 3) -> None:
    """SLAM map on the ground truth's cells: free white, unknown grey, SLAM walls black,
    ground-truth obstacles red underneath, the true path blue (north up)."""
    import cv2
    off = np.round((slam_origin - gt_origin) / res).astype(int)
    img = np.full(gt.shape + (3,), 180, dtype=np.uint8)
    img[gt == 100] = (120, 120, 255)
    h, w = slam.shape
    ys, xs = np.nonzero(slam >= 0)
    gy, gx = ys + off[1], xs + off[0]
    ok = (gy >= 0) & (gx >= 0) & (gy < gt.shape[0]) & (gx < gt.shape[1])
    vals = slam[ys[ok], xs[ok]]
    free = vals == 0
    img[gy[ok][free], gx[ok][free]] = (255, 255, 255)
    img[gy[ok][~free], gx[ok][~free]] = (0, 0, 0)
    img = np.ascontiguousarray(img[::-1])
    img = cv2.resize(img, None, fx=scale, fy=scale, interpolation=cv2.INTER_NEAREST)
    px = ((truth[:, 0] - gt_origin[0]) / res * scale).astype(np.int32)
    py = ((gt.shape[0] - (truth[:, 1] - gt_origin[1]) / res) * scale).astype(np.int32)
    cv2.polylines(img, [np.stack([px, py], 1).reshape(-1, 1, 2)], False, (200, 80, 0), 1,
                  cv2.LINE_AA)
    cv2.imwrite(str(out_png), img)


class SimBenchmarkError(RuntimeError):
    """A simulated SLAM run that cannot be done (no start pose, no reachable room, the
    runner failing); the message is one line naming the world."""


#: how long the robot stands at the tour's end [s], and the temporalUpdate [s] the filter
#: runs with (a --param temporalUpdate overrides it; -1 turns it off). slam_gmapping's
#: default is -1: a scan is processed only after 1 m or 0.5 rad of odometry, so the pose
#: at the end of a drive is the last processed pose plus up to 1 m of raw odometry (with
#: the simulator's noise, alpha3 0.005 m^2/m: 0.071 m standard deviation along the track
#: after 1 m). At 0.3 m/s the linear trigger comes every 3.3 s, so 4 s fires only where
#: the robot is slow or standing; 5 s standing is more than 4 s, so the stand always
#: holds an update, and one made after the robot has come to rest (it brakes in 0.3 s).
STAND_S = 5.0
TEMPORAL_UPDATE_S = 4.0


def run(world_name: str, runner: str, particles: int, seed: int, out_dir: Path,
        params: dict[str, str], *, clearance: float = 0.35,
        min_clearance: Optional[float] = None,
        png_name: str = "slam_sim_map.png") -> dict[str, Any]:
    """Drive the world's room tour, run ``runner`` (slam_offline) over it, score the map.
    ``min_clearance`` (default: the robot's radius + 0.05 m) is how close the tour may
    pass obstacles where ``clearance`` leaves no way (see :func:`tour_through`). Returns
    the figures; ``unreachable`` lists the rooms the tour could not reach."""
    from active_object_search.sim.options import OdometryNoiseOptions, SimulatorOptions
    from active_object_search.sim.simulator import Simulator
    from active_object_search.sim.world import load_world
    from .plot import read_pgm_map

    world = load_world(world_name)
    if not world.start_poses:
        raise SimBenchmarkError(f"world {world.name}: no start pose")
    noise = OdometryNoiseOptions(alpha1=0.02, alpha2=0.005, alpha3=0.005, alpha4=0.001)
    options = dataclasses.replace(SimulatorOptions(), seed=seed, odometry_noise=noise)
    start = world.start_poses[sorted(world.start_poses)[0]]
    sim = Simulator(world, options, start, rng=np.random.default_rng(seed))
    sim.enabled.update(main=False, door=False)
    gt, gt_origin = sim.ground_truth_map("slice")
    res = options.map_resolution
    if min_clearance is None:
        min_clearance = options.drive.robot_radius + 0.05
    # plan on everything the robot's body can hit (table tops, chair seats), map at the
    # LIDAR's height
    body, _ = sim.ground_truth_map("footprint")
    tour = room_tour(body, gt_origin, res, np.array([start.x, start.y]),
                     [(r.name, r.polygon) for r in world.rooms], clearance, min_clearance)
    if len(tour.visited) < 2:
        raise SimBenchmarkError(f"world {world.name}: no room reachable from start pose "
                                f"{start.name} with {min_clearance:.2f} m clearance "
                                f"(unreachable: {', '.join(tour.unreachable)})")
    planned = float(np.sum(np.hypot(*np.diff(tour.path, axis=0).T)))
    # generous time: three times the planned length at the cruise speed, plus turns; at
    # the end the robot stands STAND_S, in which the filter's temporalUpdate (the default
    # TEMPORAL_UPDATE_S here) processes a scan of the robot at rest
    log = drive(sim, tour.path, max_time=max(900.0, 3.0 * planned / 0.3 + 120.0), stall_s=60.0,
                stand_s=STAND_S)
    if len(log.stamps) < 2:
        raise SimBenchmarkError(f"world {world.name}: the drive recorded {len(log.stamps)} scans")
    lid = options.lidar
    with tempfile.TemporaryDirectory() as tmp:
        clf = Path(tmp) / "sim.clf"
        write_carmen(log, clf)
        traj_f, map_f = Path(tmp) / "traj.txt", Path(tmp) / "map.pgm"
        # The map frame is laid at the first scan's true pose: the figures compare it with
        # the world frame, and the odometry is already off when the first scan comes (in
        # home 2.1 deg after the first 0.1 s turn), which would turn the whole map by that.
        first = log.truth[0]
        cmd = [runner, "--log", str(clf), "--seed", str(seed), "--trajectory", str(traj_f),
               "--map", str(map_f), "--angle-min-deg", str(lid.angle_min_deg),
               "--angle-increment-deg", str(lid.increment_deg),
               "--initial-x", repr(float(first[0])), "--initial-y", repr(float(first[1])),
               "--initial-theta", repr(float(first[2])), "--particles", str(particles),
               "--maxRange", str(lid.range_max - 0.01), "--maxUrange", str(lid.range_max - 0.01)]
        for k, v in {"temporalUpdate": repr(TEMPORAL_UPDATE_S), **params}.items():
            cmd += [f"--{k}", v]
        proc = subprocess.run(cmd, capture_output=True, text=True)
        if proc.returncode != 0:
            last = (proc.stderr.strip().splitlines() or ["no message"])[-1]
            raise SimBenchmarkError(f"world {world.name}: slam_offline failed "
                                    f"(exit {proc.returncode}): {last}")
        traj = np.loadtxt(traj_f, ndmin=2)
        img, mres, mox, moy = read_pgm_map(map_f)
    slam = np.where(img == 0, 100, np.where(img == 254, 0, -1))[::-1]  # rows south-up
    figures = map_iou(slam, np.array([mox, moy]), gt, gt_origin, res)
    out_dir.mkdir(parents=True, exist_ok=True)
    overlay_png(slam, np.array([mox, moy]), gt, gt_origin, res, log.truth, out_dir / png_name)
    # the smoothed path against the truth, as it is and after the best rigid alignment
    # (the map frame is fixed by the first scan only: an offset the filter settles on in
    # the first metres moves the whole map, which the world-frame figures count)
    idx = traj[:, 0].astype(int)
    slam_p, true_p = traj[:, 2:5], log.truth[idx]
    figures["path_err_mean_m"] = float(np.mean(np.hypot(*(slam_p[:, :2] - true_p[:, :2]).T)))
    figures["path_err_max_m"] = float(np.max(np.hypot(*(slam_p[:, :2] - true_p[:, :2]).T)))
    theta, shift = align_rigid(slam_p[:, :2], true_p[:, :2])
    c, s_ = math.cos(theta), math.sin(theta)
    aligned = np.column_stack([slam_p[:, :2] @ np.array([[c, s_], [-s_, c]]) + shift,
                               slam_p[:, 2] + theta])
    figures["align_rot_deg"] = math.degrees(theta)
    figures["align_shift_m"] = float(np.hypot(*shift))
    figures["path_err_aligned_mean_m"] = float(
        np.mean(np.hypot(*(aligned[:, :2] - true_p[:, :2]).T)))
    angles = np.radians(lid.angle_min_deg + lid.increment_deg * np.arange(log.ranges.shape[1]))
    rng_ = log.ranges[idx]
    valid = (rng_ > lid.range_min) & (rng_ < lid.range_max - 0.01)
    for key, poses in (("scan_precision_true_tol1", true_p), ("scan_precision_tol1", slam_p),
                       ("scan_precision_aligned_tol1", aligned)):
        figures[key] = endpoint_precision(poses, rng_, angles, valid, gt, gt_origin, res)
    last = traj[-1]
    i_last = int(last[0])
    # final pose: last processed pose + odometry since (the forward fill-in)
    from .poses import compose
    final = compose(last[2:5], relative(log.odometry[i_last], log.odometry[-1]))
    figures["final_pose_err_m"] = float(math.hypot(*(final[:2] - log.truth[-1, :2])))
    figures["final_yaw_err_deg"] = float(abs(math.degrees(wrap(final[2] - log.truth[-1, 2]))))
    figures["odom_final_err_m"] = float(math.hypot(*(log.odometry[-1, :2] - log.truth[-1, :2])))
    figures["odom_final_yaw_err_deg"] = float(abs(math.degrees(wrap(log.odometry[-1, 2] - log.truth[-1, 2]))))
    figures["path_length_m"] = float(np.sum(np.hypot(*np.diff(log.truth[:, :2], axis=0).T)))
    figures["drive_s"] = float(log.stamps[-1] - log.stamps[0]) if len(log.stamps) else 0.0
    figures["scans"] = float(len(log.stamps))
    figures["planned_length_m"] = planned
    figures["narrow_m"] = tour.narrow_m
    figures["rooms"] = float(len(world.rooms))
    figures["rooms_visited"] = float(len(set(tour.visited) - {"start"}))
    figures["drive_completed"] = float(log.completed)
    figures["collisions"] = float(sim.drive.collisions)
    figures["unreachable"] = list(tour.unreachable)
    figures["world"] = world.name
    return figures
