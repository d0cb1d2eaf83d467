"""Doorway-detection benchmark: drive the simulated robot through every doorway of a world
(there and back) on a route planned over the ground truth's free space and run the
doorway detection on every door camera frame, as the door_detection node does (same core,
same movement gate, the scan of the same instant, the sensor mounts the simulator uses).

Run it offline, with no ROS master, from the simulator's ROS-free core (Cartographer's
``offline_node`` idea); the last line is a ``key=value`` summary::

    scripts/ros_env rosrun active_object_search door_benchmark --world home
    # ... doorways_found=4/4 false_doorways=0 max_error_m=0.013 found_at_0deg=2/2
    #     found_at_35deg=2/2 odom_drift_m=0.652

The route (:func:`plan_route`) uses the planner of ``slam_eval/sim_drive`` on the
footprint map (everything the robot's body can hit) with its clearance (0.35 m preferred,
down to the robot's radius + 0.05 m in narrow places): from where the robot is, the
doorway whose nearer side is nearest along the planned path comes next, and is crossed
from that side to a point as far behind it and back. Each waypoint is reached by pure
pursuit along a path planned from the robot's pose (``sim_drive.drive``); after a contact
(backed off) or when the robot stops progressing or runs out of time, the waypoint is
skipped. Every missed doorway gets a line saying why: never reached (closest approach),
never under the lintel (no band rectangle near it in any frame), or its lintel seen but
rejected, by which check (size, clipped, laser) and how often.

Each case of ``--angles`` (default 0 and 35 deg) drives the route with a fresh simulator,
crossing every doorway along a line that far off its normal; ``doorways_found`` counts
over all cases. A detection counts for a doorway when it lies within ``--tolerance``
(0.10 m) of its centre; a detection farther than 0.5 m from every doorway is a false
doorway; detections in between are neither, but set ``max_error_m`` (the largest distance
of any detection to its nearest doorway within 0.5 m). ``odom_drift_m`` is the largest
distance between the odometry's dead reckoning and the true pose seen in any case (0 with
``--no-noise``, which switches off the sensor noise and the odometry drift).
"""
from __future__ import annotations

import argparse
import dataclasses
import math
import os
import sys
import time
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np

from active_object_search import config_path
from active_object_search.core.params import from_dict, load_yaml
from active_object_search.perception.door_detection import (DoorDetectionOptions,
                                                            detect_doorways)
from active_object_search.perception.gating import MotionGate, MotionGateOptions
from active_object_search.perception.options import options_from
from active_object_search.perception.scan_filter import scan_points


#: the simulator options that carry noise, and their noise-free values (--no-noise)
NOISE_FREE = {"lidar": {"range_noise": 0.0}, "main_camera": {"depth_noise": 0.0},
              "door_camera": {"depth_noise": 0.0},
              "odometry_noise": {"alpha1": 0.0, "alpha2": 0.0, "alpha3": 0.0,
                                 "alpha4": 0.0}}


def simulator_options(seed: int, noise: bool):
    """config/simulator.yaml's options with ``seed``; without ``noise`` every noise
    parameter is 0. (The odometry holds its own reference to the random generator, so
    dropping the simulator's generator left its drift on.)"""
    from active_object_search.sim.options import SimulatorOptions
    cfg = {k: (dict(v) if isinstance(v, dict) else v)
           for k, v in load_yaml(config_path("simulator.yaml")).get("simulator", {}).items()}
    cfg["seed"] = seed
    if not noise:
        for section, values in NOISE_FREE.items():
            cfg[section] = dict(cfg.get(section, {}), **values)
    return from_dict(SimulatorOptions, cfg, prefix="simulator")


def crossing_points(door, approach: float, angle_deg: float = 0.0
                    ) -> Tuple[np.ndarray, np.ndarray]:
    """The two ends of a crossing: ``approach`` m before and behind the doorway's centre
    on the line through it ``angle_deg`` off its normal (the first on the -normal side)."""
    heading = door.yaw + math.pi / 2 + math.radians(angle_deg)
    n = np.array([math.cos(heading), math.sin(heading)])
    return door.center - approach * n, door.center + approach * n


@dataclasses.dataclass
class Waypoint:
    door: int            # index into world.doorways
    kind: str            # "near" (the side nearer along the path), "far", "back" (near)
    xy: np.ndarray       # the reachable cell that stands in for the crossing's end
    cell: int            # its flat index in the planner's grid


@dataclasses.dataclass
class Route:
    waypoints: List[Waypoint]
    order: List[int]                  # doorway indices in visiting order
    lengths: List[float]              # planned path [m] to each doorway's near side
    unreachable: Dict[int, str]       # doorway index -> why it has no waypoints


#: fractions of ``approach`` tried in turn for a crossing end: in a small room with a
#: fixture (a 1.37 m restroom, its toilet 0.74 m long) no reachable cell lies within
#: ``max_snap`` of the point 0.8 m in, but one 0.4 m in does, past the wall
END_FRACTIONS = (1.0, 0.5)
#: [m] a crossing end's cell lies at least this far from the doorway's wall line, on the
#: end's side (half the wall and a cell)
END_SIDE_MIN = 0.1


def _crossing_end(space, reach: np.ndarray, door, approach: float, angle_deg: float,
                  k: int) -> Optional[int]:
    """The reachable cell standing in for end ``k`` (0: before, 1: behind) of a crossing:
    the one nearest to the point :func:`crossing_points` gives for ``approach``, or for
    the shorter approaches of ``END_FRACTIONS`` where there is none within the planner's
    ``max_snap``, among the cells on that end's side of the wall; None when none is."""
    normal = np.array([-math.sin(door.yaw), math.cos(door.yaw)])
    for frac in END_FRACTIONS:
        end = crossing_points(door, approach * frac, angle_deg)[k]
        side = np.sign(float((end - door.center) @ normal))
        v = (space.centres[reach] - door.center) @ normal
        cell = space.snap(end, reach[side * v >= END_SIDE_MIN])
        if cell is not None:
            return cell
    return None


def plan_route(world, space, start: Sequence[float], approach: float,
               angle_deg: float = 0.0) -> Route:
    """Waypoints through every doorway there and back, planned over ``space`` (a
    :class:`~active_object_search.slam_eval.sim_drive.FreeSpace` on the ground truth's
    free space with the robot's clearance): from where the robot is, the doorway whose
    nearer crossing end is nearest along the planned path comes next; its waypoints are
    that end, the far end (through the doorway) and the near end again. Each end is the
    cell reachable from the start nearest to :func:`crossing_points` (within the planner's
    ``max_snap``, on that end's side of the wall; half as far from the doorway where no
    cell is, :func:`_crossing_end`); a doorway with an end no such cell stands in for is
    ``unreachable``."""
    doors = list(world.doorways)
    route = Route([], [], [], {})
    pos = space.snap(start)
    if pos is None:
        route.unreachable = {i: "the start (%.2f, %.2f) has no cell %.2f m clear within "
                             "%.2f m" % (start[0], start[1], space.min_clearance,
                                         space.max_snap)
                             for i in range(len(doors))}
        return route
    reach = np.flatnonzero(np.isfinite(space.search(pos)[0]))
    ends: Dict[int, Tuple[int, int]] = {}
    for i, door in enumerate(doors):
        ca, cb = (_crossing_end(space, reach, door, approach, angle_deg, k) for k in (0, 1))
        if ca is None or cb is None:
            side = " and ".join(n for n, c in (("before", ca), ("behind", cb)) if c is None)
            route.unreachable[i] = ("no cell %.2f m clear within %.2f m of the point %.1f m "
                                    "%s it is reachable from the start"
                                    % (space.min_clearance, space.max_snap, approach, side))
        else:
            ends[i] = (ca, cb)
    left = sorted(ends)
    while left:
        best = None
        for i in left:
            for near, far in (ends[i], ends[i][::-1]):
                cells = space.path_cells(pos, near)
                length = _length(space.centres[np.asarray(cells)])
                if best is None or length < best[0] - 1e-9:
                    best = (length, i, near, far)
        length, i, near, far = best
        left.remove(i)
        route.order.append(i)
        route.lengths.append(length)
        for kind, cell in (("near", near), ("far", far), ("back", near)):
            route.waypoints.append(Waypoint(i, kind, space.centres[cell].copy(), cell))
        pos = near
    return route


def _length(xy: np.ndarray) -> float:
    return float(np.sum(np.hypot(*np.diff(xy, axis=0).T))) if len(xy) > 1 else 0.0


def evaluate(detections: Sequence[Tuple[float, float, float]], doorways,
             tolerance: float, false_distance: float = 0.5):
    """(found flags per doorway, false detections, max error in m, max yaw error rad)."""
    centres = np.array([d.center for d in doorways]).reshape(-1, 2)
    found = np.zeros(len(centres), bool)
    false = 0
    max_err = 0.0
    max_yaw = 0.0
    for x, y, yaw in detections:
        dist = np.hypot(centres[:, 0] - x, centres[:, 1] - y)
        i = int(np.argmin(dist)) if len(dist) else -1
        if i < 0 or dist[i] > false_distance:
            false += 1
            continue
        max_err = max(max_err, float(dist[i]))
        if dist[i] <= tolerance:
            found[i] = True
        normal = doorways[i].yaw + math.pi / 2
        d = abs(math.atan2(math.sin(2 * (yaw - normal)), math.cos(2 * (yaw - normal)))) / 2
        max_yaw = max(max_yaw, d)
    return found, false, max_err, max_yaw


#: [m] a doorway the robot never came this close to (its centre) was never reached
REACHED_M = 1.0
#: [m] a band rectangle this close to a doorway's centre is that doorway's lintel
LINTEL_M = 0.5


class DoorChecker:
    """The door_detection node's work on each step of a drive (the movement gate on
    odom, the scan of the same instant, the core) and, per doorway, what the benchmark
    needs to say why one was missed: the robot's closest approach and the band
    rectangles seen near it with the check that decided each."""

    def __init__(self, sim, doorways, options: DoorDetectionOptions, gate: MotionGate,
                 verbose: bool = False):
        self.sim, self.options, self.gate, self.verbose = sim, options, gate, verbose
        self.centres = np.array([d.center for d in doorways]).reshape(-1, 2)
        self.closest = np.full(len(self.centres), np.inf)
        self.seen: List[List[Tuple[str, float, float, int, int]]] = [[] for _ in doorways]
        self.detections: List[Tuple[float, float, float]] = []
        self.last_scan: Optional[np.ndarray] = None
        self.frames = 0
        self.t_detect = 0.0
        self.drift = 0.0

    def __call__(self, ev) -> None:
        sim = self.sim
        truth = sim.pose
        if len(self.centres):
            d = np.hypot(self.centres[:, 0] - truth.x, self.centres[:, 1] - truth.y)
            np.minimum(self.closest, d, out=self.closest)
        dead = sim.odometry.pose        # dead reckoning from the known start
        self.drift = max(self.drift, math.hypot(dead.x - truth.x, dead.y - truth.y))
        if ev.scan is not None:
            self.last_scan = ev.scan
        if ev.door_frame is None or self.last_scan is None:
            return
        odom = sim.odom_pose            # what the node's gate sees on tf odom
        if not self.gate.check((odom.x, odom.y, odom.yaw)):
            return
        self.frames += 1
        cam, lidar = sim.door_camera, sim.lidar
        pts = ev.door_frame.points.astype(np.float64) @ cam.r_base_optical.T + cam.mount
        xy, _ = scan_points(self.last_scan, lidar.angle_min, lidar.angle_increment,
                            lidar.options.range_min, lidar.options.range_max)
        xy = xy + lidar.mount[:2]
        t0 = time.perf_counter()
        result = detect_doorways(pts, xy, self.options)
        self.t_detect += time.perf_counter() - t0
        c, s = math.cos(truth.yaw), math.sin(truth.yaw)
        for cand in result.checked:
            r = cand.rect
            wx = truth.x + c * r.center[0] - s * r.center[1]
            wy = truth.y + s * r.center[0] + c * r.center[1]
            if cand.verdict == "doorway":
                yaw = truth.yaw + math.atan2(r.normal[1], r.normal[0])
                self.detections.append((wx, wy, yaw))
                if self.verbose:
                    print("t=%.1f detection at (%.3f, %.3f) yaw %.1f deg"
                          % (sim.time, wx, wy, math.degrees(yaw)))
            if len(self.centres):
                dist = np.hypot(self.centres[:, 0] - wx, self.centres[:, 1] - wy)
                i = int(np.argmin(dist))
                if dist[i] <= LINTEL_M:
                    self.seen[i].append((cand.verdict, r.width, r.depth, cand.red_points,
                                         cand.green_points))


def miss_reason(i: int, checker: DoorChecker, skipped: Sequence[str],
                unreachable: Optional[str], options: DoorDetectionOptions) -> str:
    """Why doorway ``i`` was missed: never reached, never under the lintel, or its lintel
    seen but rejected (by which check, how often), or detected too far off."""
    tail = "; skipped: " + ", ".join(skipped) if skipped else ""
    if unreachable:
        return "never reached: %s" % unreachable
    seen = checker.seen[i]
    closest = float(checker.closest[i])
    if not seen:
        if closest > REACHED_M:
            return "never reached: closest approach %.2f m%s" % (closest, tail)
        return ("never under the lintel: no band rectangle within %.1f m of its centre "
                "(closest approach %.2f m)%s" % (LINTEL_M, closest, tail))
    parts = []
    by = {}
    for v, w, d, red, green in seen:
        by.setdefault(v, []).append((w, d, red, green))
    if "doorway" in by:
        parts.append("detected %d times but every one over the tolerance"
                     % len(by["doorway"]))
    if "size" in by:
        ws = [w for w, _, _, _ in by["size"]]
        ds = [d for _, d, _, _ in by["size"]]
        rules = []
        if max(ws) > options.max_width:
            rules.append("w up to %.2f > max_width %.2f m" % (max(ws), options.max_width))
        if min(ws) < options.min_width:
            rules.append("w down to %.2f < min_width %.2f m" % (min(ws), options.min_width))
        if max(ds) > options.max_depth:
            rules.append("d up to %.2f > max_depth %.2f m" % (max(ds), options.max_depth))
        if min(ds) < options.min_depth:
            rules.append("d down to %.2f < min_depth %.2f m" % (min(ds), options.min_depth))
        parts.append("size %d (%s)" % (len(ws), ", ".join(rules)))
    if "clipped" in by:
        ws = [w for w, _, _, _ in by["clipped"]]
        parts.append("clipped %d (w %.2f-%.2f m seen)" % (len(ws), min(ws), max(ws)))
    if "laser" in by:
        reds = [red for _, _, red, _ in by["laser"]]
        greens = [g for _, _, _, g in by["laser"]]
        parts.append("laser %d (red %d-%d, needs < %d; green %d-%d, needs > %d)"
                     % (len(reds), min(reds), max(reds), options.max_red_points,
                        min(greens), max(greens), options.min_green_points))
    return "lintel seen but rejected: %s%s" % ("; ".join(parts), tail)


def has_lintel(world, i: int) -> bool:
    """Whether doorway ``i`` has a lintel (one from lintel_height up to the wall height,
    scene.py); one without is an open passage the detection cannot and must not
    report, so the benchmark expects only the others (a detection at a passage is a
    false doorway)."""
    return world.doorways[i].lintel_height < world.wall_height


@dataclasses.dataclass
class CaseResult:
    found: np.ndarray              # (D,) bool per doorway with a lintel
    false: int
    max_err: float
    max_yaw: float
    drift: float
    lines: List[str]
    reasons: Dict[int, str]        # doorway index -> why it was missed


def run_case(world, start_pose, angle_deg: float, tolerance: float, seed: int,
             noise: bool, verbose: bool, clearance: float = 0.35,
             approach: float = 0.8, detection: Optional[dict] = None) -> CaseResult:
    """One drive of the planned route (:func:`plan_route`) at ``angle_deg``: a fresh
    simulator, each waypoint reached by pure pursuit along a path planned from where the
    robot is (sim_drive's planner and drive); after a contact (backed off) or when the
    robot makes no progress or runs out of time the waypoint is skipped."""
    from active_object_search.sim.simulator import Simulator
    from active_object_search.slam_eval.sim_drive import FreeSpace, drive

    sim = Simulator(world, simulator_options(seed, noise), start_pose)
    sim.enabled.update({"main": False, "scan": True, "door": True})
    cfg = config_path("perception.yaml")
    door_opts = options_from(DoorDetectionOptions, cfg, "door_detection", detection or {})
    gate = MotionGate(options_from(MotionGateOptions, cfg, "door_gate", {}))
    body, origin = sim.ground_truth_map("footprint")
    space = FreeSpace(body, origin, sim.options.map_resolution, clearance,
                      min_clearance=sim.options.drive.robot_radius + 0.05)
    plan = plan_route(world, space, (start_pose.x, start_pose.y), approach, angle_deg)
    checker = DoorChecker(sim, world.doorways, door_opts, gate, verbose)
    skipped: Dict[int, List[str]] = {}
    planned = 0.0
    for wp in plan.waypoints:
        p = sim.pose
        here = space.snap((p.x, p.y))
        path = space.path(here, wp.cell) if here is not None else None
        why = None
        if path is None:
            why = "no path from (%.2f, %.2f)" % (p.x, p.y)
        else:
            path = np.vstack([[p.x, p.y], path])
            length = _length(path)
            planned += length
            log = drive(sim, path, max_time=sim.time + 30.0 + 3.0 * length / 0.3,
                        stall_s=15.0, on_step=checker, stop_on_collision=True)
            if log.collided:
                why = "collision at (%.2f, %.2f)" % (sim.pose.x, sim.pose.y)
            elif not log.completed:
                why = "timeout at (%.2f, %.2f)" % (sim.pose.x, sim.pose.y)
        if why:
            skipped.setdefault(wp.door, []).append("%s %s" % (wp.kind, why))
            if verbose:
                print("t=%.1f %s: %s waypoint skipped, %s"
                      % (sim.time, world.doorways[wp.door].name, wp.kind, why))
    sim.command(0.0, 0.0)
    expected = [i for i in range(len(world.doorways)) if has_lintel(world, i)]
    found, false, max_err, max_yaw = evaluate(checker.detections,
                                              [world.doorways[i] for i in expected],
                                              tolerance)
    reasons = {i: miss_reason(i, checker, skipped.get(i, []), plan.unreachable.get(i),
                              door_opts)
               for k, i in enumerate(expected) if not found[k]}
    verdict = {i: "found" if found[k] else "MISSED: " + reasons[i]
               for k, i in enumerate(expected)}
    lines = ["%-24s centre (%.2f, %.2f) w %.2f  %s"
             % (door.name, door.center[0], door.center[1], door.width,
                verdict.get(i, "no lintel (a passage; not expected)"))
             for i, door in enumerate(world.doorways)]
    n_skip = sum(len(v) for v in skipped.values())
    lines.append("route: %d doorways in planned-path order, %d waypoints (%d skipped), "
                 "%.1f m planned, %.1f s simulated, %d collisions; %d door frames checked, "
                 "%d detections, %.2f ms per check; max odometry drift %.3f m"
                 % (len(plan.order), len(plan.waypoints), n_skip, planned, sim.time,
                    sim.collisions, checker.frames, len(checker.detections),
                    1e3 * checker.t_detect / max(checker.frames, 1), checker.drift))
    return CaseResult(found, false, max_err, max_yaw, checker.drift, lines, reasons)


@dataclasses.dataclass
class WorldResult:
    name: str
    found: int
    doorways: int
    false: int
    max_err: float
    max_yaw: float
    drift: float
    per_angle: List[str]
    missed: List[str]              # "name at A deg: reason"


def run_world(world, start: Optional[str], tolerance: float, seed: int, noise: bool,
              verbose: bool, angles: Sequence[float] = (0.0, 35.0),
              stream=None, detection: Optional[dict] = None) -> WorldResult:
    """Every case of ``angles`` on one loaded world; prints each case's lines."""
    stream = stream if stream is not None else sys.stdout
    start_pose = world.start(start) if start else next(iter(world.start_poses.values()))
    found_all: List[bool] = []
    per_angle: List[str] = []
    missed: List[str] = []
    false = 0
    max_err = max_yaw = drift = 0.0
    for angle in angles:
        case = run_case(world, start_pose, angle, tolerance, seed, noise, verbose,
                        detection=detection)
        print("--- crossing %g deg off the doorway normals" % angle, file=stream)
        for line in case.lines:
            print(line, file=stream)
        found_all += case.found.tolist()
        per_angle.append("found_at_%gdeg=%d/%d" % (angle, int(case.found.sum()),
                                                  len(case.found)))
        missed += ["%s at %g deg: %s" % (world.doorways[i].name, angle, r)
                   for i, r in sorted(case.reasons.items())]
        false += case.false
        max_err, max_yaw = max(max_err, case.max_err), max(max_yaw, case.max_yaw)
        drift = max(drift, case.drift)
    return WorldResult(world.name, sum(found_all), len(found_all), false, max_err, max_yaw,
                       drift, per_angle, missed)


def run(world_name: str, start: Optional[str], tolerance: float, seed: int,
        noise: bool, verbose: bool, angles: Sequence[float] = (0.0, 35.0),
        detection: Optional[dict] = None) -> int:
    world, why = _load(world_name, start)
    if world is None:
        print("door_benchmark: %s" % why, file=sys.stderr)
        return 1
    r = run_world(world, start, tolerance, seed, noise, verbose, angles,
                  detection=detection)
    print("max_yaw_error_deg=%.1f" % math.degrees(r.max_yaw))
    print("doorways_found=%d/%d false_doorways=%d max_error_m=%.3f %s odom_drift_m=%.3f"
          % (r.found, r.doorways, r.false, r.max_err, " ".join(r.per_angle), r.drift))
    return 0 if r.found == r.doorways and r.false == 0 else 1


def _load(world_name: str, start: Optional[str]):
    """(world, None), or (None, why in one line) when it does not load or lacks the start
    pose (or has none)."""
    from active_object_search.sim.world import load_world
    try:
        world = load_world(world_name)
        if start:
            world.start(start)
        elif not world.start_poses:
            return None, "world %s: no start pose" % world.name
    except (ValueError, KeyError, OSError) as err:
        msg = str(err.args[0] if isinstance(err, KeyError) and err.args else err)
        return None, (msg.strip().splitlines() or [type(err).__name__])[0]
    return world, None


#: the kinds of miss reasons the --homes summary counts (a reason naming several checks
#: counts for each)
REASON_KINDS = ("never reached", "never under the lintel", "size", "clipped", "laser",
                "over the tolerance")


def reason_kinds(reason: str) -> List[str]:
    if reason.startswith("lintel seen but rejected"):
        body = reason.split("; skipped:")[0]
        out = [k for k in ("size", "clipped", "laser") if " %s " % k in " " + body
               .replace(":", " ").replace(";", " ") + " "]
        return out + (["over the tolerance"] if "over the tolerance" in body else [])
    return [k for k in REASON_KINDS[:2] if reason.startswith(k)]


def _home_job(job):
    """One world of --homes (in a worker process with --jobs): (name, result or None,
    why, printed lines)."""
    import io
    path, start, tolerance, seed, noise, angles, detection = job
    name = os.path.splitext(os.path.basename(path))[0]
    world, why = _load(path, start)
    if world is None:
        return name, None, why, ""
    out = io.StringIO()
    try:
        r = run_world(world, start, tolerance, seed, noise, False, angles, stream=out,
                      detection=detection)
    except (ValueError, RuntimeError) as err:   # one bad home is reported, not fatal
        return name, None, "%s: %s" % (type(err).__name__, str(err).splitlines()[0]), ""
    return name, r, None, out.getvalue()


def run_homes(folder: str, limit: Optional[int], start: Optional[str], tolerance: float,
              seed: int, noise: bool, angles: Sequence[float], jobs: int = 1,
              quiet: bool = False, detection: Optional[dict] = None) -> int:
    """``--homes``: every world file of ``folder`` (navigation.benchmark.world_files, as
    nav_benchmark --homes), one line per world (its missed doorways and why below it
    unless ``quiet``), then one summary line. The benchmark is ROS-free, so each world
    runs in this process (or in a pool of ``jobs`` worker processes)."""
    from active_object_search.navigation.benchmark import world_files
    try:
        files = world_files(folder, limit)
    except OSError as err:
        print("door_benchmark: %s" % err, file=sys.stderr)
        return 1
    t0 = time.time()
    jobs_in = [(f, start, tolerance, seed, noise, tuple(angles), detection) for f in files]
    if jobs > 1:
        import multiprocessing
        with multiprocessing.get_context("spawn").Pool(jobs) as pool:
            results = pool.imap(_home_job, jobs_in)
            rows = _report_homes(results, quiet)
    else:
        rows = _report_homes(map(_home_job, jobs_in), quiet)
    ok = [r for r in rows if r is not None]
    failed = len(rows) - len(ok)
    kinds = {k: 0 for k in REASON_KINDS}
    for r in ok:
        for m in r.missed:
            for k in reason_kinds(m.split(": ", 1)[1]):
                kinds[k] += 1
    print("missed doorway crossings by reason: " + " ".join(
        "%s=%d" % (k.replace(" ", "_"), n) for k, n in kinds.items()))
    print("worlds_failed=%d wall_s=%.0f" % (failed, time.time() - t0))
    found, total = sum(r.found for r in ok), sum(r.doorways for r in ok)
    false = sum(r.false for r in ok)
    max_err = max([r.max_err for r in ok], default=0.0)
    print("homes=%d doorways_found=%d/%d false_doorways=%d max_error_m=%.3f"
          % (len(ok), found, total, false, max_err))
    return 0 if ok and not failed and found == total and false == 0 else 1


def _report_homes(results, quiet: bool) -> List[Optional[WorldResult]]:
    rows: List[Optional[WorldResult]] = []
    for name, r, why, _text in results:
        if r is None:
            print("world %s: failed: %s" % (name, why), flush=True)
            rows.append(None)
            continue
        print("world %s: doorways_found=%d/%d false_doorways=%d max_error_m=%.3f %s"
              % (name, r.found, r.doorways, r.false, r.max_err, " ".join(r.per_angle)),
              flush=True)
        if not quiet:
            for m in r.missed:
                print("  missed %s" % m, flush=True)
        rows.append(r)
    return rows


def main(argv: Optional[Sequence[str]] = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--world", default="home", help="built-in world name or file")
    parser.add_argument("--homes", metavar="DIR",
                        help="every world file of DIR (import_floorplans' output) in turn, "
                             "a line per world and one summary line")
    parser.add_argument("--limit", type=int, default=None,
                        help="with --homes: only the first N world files (sorted by name)")
    parser.add_argument("--jobs", type=int, default=1,
                        help="with --homes: worlds run in this many processes at once")
    parser.add_argument("--quiet", action="store_true",
                        help="with --homes: no line per missed doorway")
    parser.add_argument("--start", default=None, help="named start pose (default: first)")
    parser.add_argument("--tolerance", type=float, default=0.10, help="metres")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--no-noise", action="store_true",
                        help="noise-free sensors and odometry")
    parser.add_argument("--angles", default="0,35",
                        help="comma-separated crossing angles off the doorway normals [deg]")
    parser.add_argument("--detection", action="append", default=[], metavar="NAME=VALUE",
                        help="a door_detection option over config/perception.yaml's "
                             "(e.g. laser_jambs=true); repeatable")
    parser.add_argument("--verbose", action="store_true")
    args = parser.parse_args(argv)
    detection = {}
    names = {f.name for f in dataclasses.fields(DoorDetectionOptions)}
    for item in args.detection:
        key, sep, value = item.partition("=")
        if not sep or key not in names:
            parser.error("--detection %s: expected NAME=VALUE with NAME an option of "
                         "door_detection (%s)" % (item, ", ".join(sorted(names))))
        import yaml
        try:
            detection[key] = yaml.safe_load(value)
        except yaml.YAMLError:
            parser.error("--detection %s: the value is not a YAML scalar" % item)
    try:
        options_from(DoorDetectionOptions, config_path("perception.yaml"), "door_detection",
                     detection)
    except (TypeError, ValueError) as err:
        parser.error("--detection: %s" % err)
    try:
        angles = [float(a) for a in args.angles.split(",")]
    except ValueError:
        parser.error("--angles: expected comma-separated numbers, got %r" % args.angles)
    if not angles or any(not math.isfinite(a) or abs(a) >= 80.0 for a in angles):
        parser.error("--angles: each angle must be finite and below 80 deg in size")
    if args.limit is not None and args.limit < 1:
        parser.error("--limit must be at least 1, got %d" % args.limit)
    if args.jobs < 1:
        parser.error("--jobs must be at least 1, got %d" % args.jobs)
    if (args.limit is not None or args.jobs != 1 or args.quiet) and not args.homes:
        parser.error("--limit, --jobs and --quiet need --homes")
    if args.homes:
        return run_homes(args.homes, args.limit, args.start, args.tolerance, args.seed,
                         not args.no_noise, angles, args.jobs, args.quiet, detection)
    return run(args.world, args.start, args.tolerance, args.seed, not args.no_noise,
               args.verbose, angles, detection)


if __name__ == "__main__":
    sys.exit(main())
