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


def plan_tour(gt: np.ndarray, origin: np.ndarray, res: float, waypoints: np.ndarray,
              clearance: float) -> np.ndarray:
    """Shortest path (world xy, (K, 2)) through the waypoints in order over the free cells
    of the ternary map ``gt`` that lie at least ``clearance`` from any non-free cell."""
    free = ndi.distance_transform_edt(gt == 0) * res >= clearance
    h, w = free.shape
    graph = free_space_graph(free)
    fy, fx = np.nonzero(free)

    def snap(p):
        cx, cy = (p - origin) / res - 0.5
        k = int(np.argmin((fx - cx) ** 2 + (fy - cy) ** 2))
        return int(fy[k] * w + fx[k])

    nodes = [snap(p) for p in waypoints]
    path = []
    for a, b in zip(nodes[:-1], nodes[1:]):
        _, pred = dijkstra(graph, indices=a, return_predecessors=True)
        if pred[b] < 0 and a != b:
            raise ValueError("waypoints not connected through free space")
        seg = [b]
        while seg[-1] != a:
            seg.append(int(pred[seg[-1]]))
        path.extend(seg[::-1][1:] if path else seg[::-1])
    path = np.asarray(path)
    return origin + (np.column_stack([path % w, path // w]) + 0.5) * res


@dataclasses.dataclass
class DriveLog:
    stamps: np.ndarray    # (N,)
    truth: np.ndarray     # (N, 3)
    odometry: np.ndarray  # (N, 3)
    ranges: np.ndarray    # (N, B)


def drive(sim, path: np.ndarray, speed: float = 0.3, lookahead: float = 0.25,
          max_time: float = 900.0) -> DriveLog:
    """Pure pursuit along the path; records every scan with true pose and odometry."""
    stamps, truth, odom, ranges = [], [], [], []
    k = 0
    turn = 0.0
    backing = 0

    def record(ev) -> None:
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
        tx, ty = path[k]
        d = math.hypot(tx - p.x, ty - p.y)
        if k == len(path) - 1 and d < 0.1:
            break
        err = wrap(math.atan2(ty - p.y, tx - p.x) - p.yaw)
        if sim.drive.in_collision:
            backing = 50  # contact: back off for 0.5 s, then go on
        if backing > 0:
            backing -= 1
            sim.command(-0.1, 0.0)
            ev = sim.step()
            record(ev)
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
    return DriveLog(np.asarray(stamps), np.asarray(truth), np.asarray(odom), np.asarray(ranges))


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


def run(world_name: str, runner: str, particles: int, seed: int, out_dir: Path,
        params: dict[str, str]) -> dict[str, float]:
    from active_object_search.sim.options import OdometryNoiseOptions, SimulatorOptions
    from active_object_search.sim.simulator import Simulator
    from active_object_search.sim.world import load_world
    from active_object_search.sim.render import label_point
    from .plot import read_pgm_map

    world = load_world(world_name)
    noise = OdometryNoiseOptions(alpha1=0.02, alpha2=0.005, alpha3=0.005, alpha4=0.001)
    options = dataclasses.replace(SimulatorOptions(), seed=seed, odometry_noise=noise)
    start = world.start_poses[sorted(world.start_poses)[0]]
    sim = Simulator(world, options, start, rng=np.random.default_rng(seed))
    sim.enabled.update(main=False, door=False)
    gt, gt_origin = sim.ground_truth_map("slice")
    res = options.map_resolution
    pts = [np.array([start.x, start.y])]
    for room in world.rooms:
        pts.append(np.asarray(label_point(room.polygon)))
        pts.append(np.array([start.x, start.y]))
    # plan on everything the robot's body can hit (table tops, chair seats), map at the
    # LIDAR's height
    body, _ = sim.ground_truth_map("footprint")
    path = plan_tour(body, gt_origin, res, np.asarray(pts), clearance=0.35)
    log = drive(sim, path)
    lid = options.lidar
    with tempfile.TemporaryDirectory() as tmp:
        clf = Path(tmp) / "sim.clf"
        write_carmen(log, clf)
        traj_f, map_f = Path(tmp) / "traj.txt", Path(tmp) / "map.pgm"
        cmd = [runner, "--log", str(clf), "--seed", str(seed), "--trajectory", str(traj_f),
               "--map", str(map_f), "--angle-min-deg", str(lid.angle_min_deg),
               "--angle-increment-deg", str(lid.increment_deg),
               "--initial-x", str(log.odometry[0, 0]), "--initial-y", str(log.odometry[0, 1]),
               "--initial-theta", str(log.odometry[0, 2]), "--particles", str(particles),
               "--maxRange", str(lid.range_max - 0.01), "--maxUrange", str(lid.range_max - 0.01)]
        for k, v in params.items():
            cmd += [f"--{k}", v]
        proc = subprocess.run(cmd, capture_output=True, text=True)
        if proc.returncode != 0:
            raise RuntimeError(f"slam_offline failed: {proc.stderr}")
        traj = np.loadtxt(traj_f, ndmin=2)
        img, mres, mox, moy = read_pgm_map(map_f)
    slam = np.where(img == 0, 100, np.where(img == 254, 0, -1))[::-1]  # rows south-up
    figures = map_iou(slam, np.array([mox, moy]), gt, gt_origin, res)
    out_dir.mkdir(parents=True, exist_ok=True)
    overlay_png(slam, np.array([mox, moy]), gt, gt_origin, res, log.truth,
                out_dir / "slam_sim_map.png")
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
    return figures
