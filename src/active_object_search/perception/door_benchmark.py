"""Doorway-detection benchmark: drive the simulated robot along a scripted route through
every doorway of a world (there and back) and run the doorway detection on every door
camera frame, as the door_detection node does (same core, same movement gate, the scan
of the same instant, the sensor mounts the simulator uses).

Run it offline, with no ROS master, from the simulator's ROS-free core (Cartographer's
``offline_node`` idea); the last line is a ``key=value`` summary::

    scripts/ros_env rosrun active_object_search door_benchmark --world home
    # ... doorways_found=4/4 false_doorways=0 max_error_m=0.009 found_at_0deg=2/2
    #     found_at_35deg=2/2 odom_drift_m=0.012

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
import math
import sys
import time
from typing import List, Optional, Sequence, Tuple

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


def route(world, start: Tuple[float, float], approach: float,
          angle_deg: float = 0.0) -> List[Tuple[float, float]]:
    """Waypoints: for each doorway (nearest first), a point ``approach`` m before it (on
    the side the robot is), one as far behind it, and back, on the line through its
    centre ``angle_deg`` off its normal."""
    out: List[Tuple[float, float]] = []
    pos = np.asarray(start, dtype=float)
    left = list(world.doorways)
    while left:
        door = min(left, key=lambda d: float(np.linalg.norm(d.center - pos)))
        left.remove(door)
        normal = np.array([math.cos(door.yaw + math.pi / 2), math.sin(door.yaw + math.pi / 2)])
        heading = door.yaw + math.pi / 2 + math.radians(angle_deg)
        n = np.array([math.cos(heading), math.sin(heading)])
        a, b = door.center - approach * n, door.center + approach * n
        if np.dot(pos - door.center, normal) > 0.0:   # the robot is on the +normal side
            a, b = b, a
        out += [tuple(a), tuple(b), tuple(a)]
        pos = a
    return out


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


def run_case(world, start_pose, angle_deg: float, tolerance: float, seed: int,
             noise: bool, verbose: bool):
    """One drive of the route at ``angle_deg``: (found flags, false count, max error m,
    max yaw error rad, max odometry drift m, text lines)."""
    from active_object_search.sim.simulator import Simulator

    sim = Simulator(world, simulator_options(seed, noise), start_pose)
    sim.enabled.update({"main": False, "scan": True, "door": True})
    cfg = config_path("perception.yaml")
    door_opts = options_from(DoorDetectionOptions, cfg, "door_detection", {})
    gate = MotionGate(options_from(MotionGateOptions, cfg, "door_gate", {}))
    cam, lidar = sim.door_camera, sim.lidar

    waypoints = route(world, (start_pose.x, start_pose.y), approach=0.8,
                      angle_deg=angle_deg)
    detections: List[Tuple[float, float, float]] = []
    last_scan: Optional[np.ndarray] = None
    frames = 0
    t_detect = 0.0
    drift = 0.0
    for gx, gy in waypoints:
        t_end = sim.time + 60.0
        while sim.time < t_end:
            p = sim.pose
            dist = math.hypot(gx - p.x, gy - p.y)
            if dist < 0.05:
                break
            err = math.atan2(gy - p.y, gx - p.x) - p.yaw
            err = math.atan2(math.sin(err), math.cos(err))
            w = max(-0.5, min(0.5, 1.5 * err))
            v = 0.0 if abs(err) > 0.3 else min(0.3, dist)
            sim.command(v, w)
            ev = sim.step()
            dead = sim.odometry.pose        # dead reckoning from the known start
            drift = max(drift, math.hypot(dead.x - sim.pose.x, dead.y - sim.pose.y))
            if ev.scan is not None:
                last_scan = ev.scan
            if ev.door_frame is None or last_scan is None:
                continue
            odom = sim.odom_pose          # what the node's gate sees on tf odom
            if not gate.check((odom.x, odom.y, odom.yaw)):
                continue
            frames += 1
            pts = ev.door_frame.points.astype(np.float64) @ cam.r_base_optical.T + cam.mount
            xy, _ = scan_points(last_scan, lidar.angle_min, lidar.angle_increment,
                                lidar.options.range_min, lidar.options.range_max)
            xy = xy + lidar.mount[:2]
            t0 = time.perf_counter()
            result = detect_doorways(pts, xy, door_opts)
            t_detect += time.perf_counter() - t0
            truth = sim.pose
            c, s = math.cos(truth.yaw), math.sin(truth.yaw)
            for d in result.doorways:
                wx = truth.x + c * d.x - s * d.y
                wy = truth.y + s * d.x + c * d.y
                detections.append((wx, wy, truth.yaw + d.yaw))
                if verbose:
                    print("t=%.1f detection at (%.3f, %.3f) yaw %.1f deg"
                          % (sim.time, wx, wy, math.degrees(truth.yaw + d.yaw)))
    sim.command(0.0, 0.0)
    found, false, max_err, max_yaw = evaluate(detections, world.doorways, tolerance)
    lines = ["%-24s centre (%.2f, %.2f)  %s" % (door.name, door.center[0], door.center[1],
                                                "found" if ok else "MISSED")
             for door, ok in zip(world.doorways, found)]
    lines.append("route: %d waypoints, %.1f s simulated, %d collisions; %d door frames "
                 "checked, %d detections, %.2f ms per check; max odometry drift %.3f m"
                 % (len(waypoints), sim.time, sim.collisions, frames, len(detections),
                    1e3 * t_detect / max(frames, 1), drift))
    return found, false, max_err, max_yaw, drift, lines


def run(world_name: str, start: Optional[str], tolerance: float, seed: int,
        noise: bool, verbose: bool, angles: Sequence[float] = (0.0, 35.0)) -> int:
    from active_object_search.sim.world import load_world

    world = load_world(world_name)
    start_pose = world.start(start) if start else next(iter(world.start_poses.values()))
    found_all: List[bool] = []
    per_angle: List[str] = []
    false = 0
    max_err = max_yaw = drift = 0.0
    for angle in angles:
        found, f, err, yaw, d, lines = run_case(world, start_pose, angle, tolerance, seed,
                                                noise, verbose)
        print("--- crossing %g deg off the doorway normals" % angle)
        for line in lines:
            print(line)
        found_all += found.tolist()
        per_angle.append("found_at_%gdeg=%d/%d" % (angle, int(found.sum()), len(found)))
        false += f
        max_err, max_yaw, drift = max(max_err, err), max(max_yaw, yaw), max(drift, d)
    print("max_yaw_error_deg=%.1f" % math.degrees(max_yaw))
    print("doorways_found=%d/%d false_doorways=%d max_error_m=%.3f %s odom_drift_m=%.3f"
          % (sum(found_all), len(found_all), false, max_err, " ".join(per_angle), drift))
    return 0 if all(found_all) and false == 0 else 1


def main(argv: Optional[Sequence[str]] = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--world", default="home", help="built-in world name or file")
    parser.add_argument("--start", default=None, help="named start pose (default: first)")
    parser.add_argument("--tolerance", type=float, default=0.10, help="metres")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--no-noise", action="store_true",
                        help="noise-free sensors and odometry")
    parser.add_argument("--angles", default="0,35",
                        help="comma-separated crossing angles off the doorway normals [deg]")
    parser.add_argument("--verbose", action="store_true")
    args = parser.parse_args(argv)
    try:
        angles = [float(a) for a in args.angles.split(",")]
    except ValueError:
        parser.error("--angles: expected comma-separated numbers, got %r" % args.angles)
    if not angles or any(not math.isfinite(a) or abs(a) >= 80.0 for a in angles):
        parser.error("--angles: each angle must be finite and below 80 deg in size")
    return run(args.world, args.start, args.tolerance, args.seed, not args.no_noise,
               args.verbose, angles)


if __name__ == "__main__":
    sys.exit(main())
