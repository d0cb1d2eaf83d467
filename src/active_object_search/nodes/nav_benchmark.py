"""nav_benchmark: the simulator with its ground-truth map, the perception nodes that make
/scan_costmap (LIDAR + the camera's obstacles, thesis 6.2) and the move_base server on a
private ROS master; random reachable goals across all rooms (doorway centres included)
sent through the move_base action. Prints one line per goal (with what each collision
hit: ``name@z0-z1m``, the touched part's height band) and ends with
``succeeded=N/M collisions=N seconds_per_metre=X mean_time=S path_ratio=R plan_ms=P``.
``--bare-map`` leaves perception out (the server sees the ground-truth map and /scan
only); ``--homes DIR [--limit N]`` runs every world file of DIR in turn (a summary line
per world) and ends with one line ``homes=N failed=N succeeded=N/M collisions=N ...``.
The ROS-free parts (goal sampling, optimal length, collided part, summary) are in
:mod:`active_object_search.navigation.benchmark`.

    scripts/ros_env rosrun active_object_search nav_benchmark --world home --goals 30
    scripts/ros_env rosrun active_object_search nav_benchmark --homes DIR --limit 20 --goals 5
"""
from __future__ import annotations

import argparse
import dataclasses
import json
import math
import os
import signal
import socket
import subprocess
import sys
import tempfile
import time
from typing import List, Optional, Sequence


class BenchmarkError(RuntimeError):
    """A world that could not be run (launch, map or server missing)."""


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("localhost", 0))
        return s.getsockname()[1]


def parse_args(argv: Optional[Sequence[str]] = None) -> argparse.Namespace:
    ap = argparse.ArgumentParser(
        description=__doc__.split("\n\n")[0],
        formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--world", default="home", help="built-in name or world file")
    ap.add_argument("--homes", metavar="DIR",
                    help="run every world file of DIR (import_floorplans' output) instead")
    ap.add_argument("--limit", type=int, default=None,
                    help="with --homes: only the first N world files (sorted by name)")
    ap.add_argument("--goals", type=int, default=30, help="goals per world")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--rate-factor", type=float, default=2.0,
                    help="simulated seconds per wall second")
    ap.add_argument("--timeout", type=float, default=120.0,
                    help="sim seconds allowed per goal")
    ap.add_argument("--start", default="1")
    ap.add_argument("--bare-map", action="store_true",
                    help="no perception nodes: the ground-truth map and /scan only "
                         "(no camera obstacles)")
    ap.add_argument("--gt-map-mode", default="slice", choices=("slice", "footprint"),
                    help="the simulator's ground-truth /map: the LIDAR slice (as a "
                         "LIDAR SLAM map, default) or every obstacle the body can hit")
    ap.add_argument("--vision", action="store_true",
                    help="also run the vision node (CPU load as in the search)")
    ap.add_argument("--results-json", help=argparse.SUPPRESS)   # --homes' child runs
    args = ap.parse_args(argv)
    if args.goals < 1:
        ap.error("--goals must be at least 1, got %d" % args.goals)
    if args.limit is not None and args.limit < 1:
        ap.error("--limit must be at least 1, got %d" % args.limit)
    if args.limit is not None and not args.homes:
        ap.error("--limit needs --homes")
    return args


def check_world(world: str, start: str) -> Optional[str]:
    """None when the world loads and has the start pose, else why (one line)."""
    from active_object_search.sim.world import load_world
    try:
        load_world(world).start(start)
    except (ValueError, KeyError, OSError) as err:
        msg = str(err.args[0] if isinstance(err, KeyError) and err.args else err)
        return msg.strip().splitlines()[0] if msg.strip() else type(err).__name__
    return None


def main(argv: Optional[Sequence[str]] = None) -> int:
    args = parse_args(argv)
    from active_object_search.navigation.benchmark import summary_line, world_files
    if not args.homes:
        why = check_world(args.world, args.start)
        if why is not None:  # before anything is launched: one line, exit 1
            print("nav_benchmark: %s" % why, file=sys.stderr)
            return 1
        try:
            goals, plan_ms = run_world(args.world, args)
        except BenchmarkError as err:
            print("nav_benchmark: %s" % err, file=sys.stderr)
            return 1
        print(summary_line(goals, sum(g.collisions for g in goals)) + " plan_ms=%.1f" % plan_ms,
              flush=True)
        if args.results_json:
            with open(args.results_json, "w") as f:
                json.dump([dataclasses.asdict(g) for g in goals], f)
        return 0
    try:
        files = world_files(args.homes, args.limit)
    except OSError as err:
        print("nav_benchmark: %s" % err, file=sys.stderr)
        return 1
    everything: List = []
    failed = 0
    for wf in files:
        name = os.path.splitext(os.path.basename(wf))[0]
        why = check_world(wf, args.start)
        if why is None:
            goals, why = run_child(wf, args)
        if why is not None:   # one bad home is reported and counted, the others still run
            print("world %s: failed: %s" % (name, why), flush=True)
            failed += 1
            continue
        print("world %s: %s" % (name, summary_line(goals, sum(g.collisions for g in goals))),
              flush=True)
        everything.extend(goals)
    line = "homes=%d failed=%d " % (len(files) - failed, failed)
    print(line + summary_line(everything, sum(g.collisions for g in everything)))
    return 1 if failed else 0


def run_child(world_file: str, args: argparse.Namespace):
    """One world of --homes in a child nav_benchmark (rospy keeps one master per
    process): its goal lines pass through; (goal results, None) or (None, why)."""
    from active_object_search.navigation.benchmark import GoalResult
    fd, path = tempfile.mkstemp(prefix="nav_benchmark_", suffix=".json")
    os.close(fd)
    cmd = [sys.executable, os.path.abspath(sys.argv[0]), "--world", world_file,
           "--goals", str(args.goals), "--seed", str(args.seed),
           "--rate-factor", "%g" % args.rate_factor, "--timeout", "%g" % args.timeout,
           "--start", args.start, "--gt-map-mode", args.gt_map_mode,
           "--results-json", path] + (["--bare-map"] if args.bare_map else []) + \
        (["--vision"] if args.vision else [])
    try:
        proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                              universal_newlines=True)
        for line in proc.stdout.splitlines():
            if line.startswith(("goal ", "world=")):
                print("  " + line, flush=True)
        if proc.returncode != 0:
            err = [l for l in proc.stderr.splitlines() if l.strip()]
            return None, (err[-1] if err else "exit status %d" % proc.returncode)
        with open(path) as f:
            return [GoalResult(**d) for d in json.load(f)], None
    finally:
        os.unlink(path)


def run_world(world: str, args: argparse.Namespace):
    """Launch sim (+ perception) + server for one world on a private master, drive the
    goals; (goal results, ms per cold plan). BenchmarkError when it cannot run."""
    port = free_port()
    os.environ["ROS_MASTER_URI"] = "http://localhost:%d" % port
    log_path = os.path.join(tempfile.gettempdir(), "nav_benchmark_%d.log" % port)
    log = open(log_path, "w")
    cmd = ["roslaunch", "-p", str(port), "active_object_search", "sim.launch",
           "world:=" + world, "gt_map:=true", "gt_map_mode:=" + args.gt_map_mode,
           "nav:=true", "start:=" + args.start, "rate_factor:=%g" % args.rate_factor,
           "seed:=%d" % args.seed]
    if not args.bare_map:
        cmd += ["perception:=true", "doors:=false",
                "vision:=%s" % ("true" if args.vision else "false")]
    # the server logs each change of its controller's state with the pose (~trace):
    # the log then traces every failed goal
    launch = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT,
                              start_new_session=True,
                              env=dict(os.environ, AOS_NAV_TRACE="true"))
    try:
        return run(world, args, launch, log_path)
    finally:
        os.killpg(launch.pid, signal.SIGINT)
        try:
            launch.wait(timeout=20)
        except subprocess.TimeoutExpired:
            os.killpg(launch.pid, signal.SIGKILL)
        log.close()


def run(world_name: str, args: argparse.Namespace, launch: subprocess.Popen,
        log_path: str):
    import numpy as np
    import rosgraph
    deadline = time.monotonic() + 60.0
    while not rosgraph.is_master_online():
        if time.monotonic() > deadline or launch.poll() is not None:
            raise BenchmarkError("the simulator launch did not start (log %s)" % log_path)
        time.sleep(0.5)
    import actionlib
    import rospy
    from geometry_msgs.msg import PoseStamped, Quaternion
    from move_base_msgs.msg import MoveBaseAction, MoveBaseGoal
    from nav_msgs.msg import OccupancyGrid
    from sensor_msgs.msg import LaserScan
    from std_msgs.msg import UInt32

    from active_object_search.core.geometry import (Pose2D, quaternion_from_yaw,
                                                    yaw_from_quaternion)
    from active_object_search.navigation.benchmark import (collided_part, optimal_length,
                                                           sample_goals, time_planner)
    from active_object_search.navigation.costmap import Costmap, CostmapOptions
    from active_object_search.navigation.grid import GridMap
    from active_object_search.sim.scene import build_primitives, ground_truth_map
    from active_object_search.sim.world import load_world

    rospy.init_node("nav_benchmark")
    world = load_world(world_name)
    owners, boxes = build_primitives(world)
    owner_names = [o.name for o in owners]
    try:
        msg = rospy.wait_for_message("/map", OccupancyGrid, timeout=60.0)
    except rospy.ROSException:
        raise BenchmarkError("no /map within 60 s (log %s)" % log_path) from None
    info = msg.info
    q = info.origin.orientation
    grid = GridMap.from_flat(msg.data, info.width, info.height, info.resolution,
                             Pose2D(info.origin.position.x, info.origin.position.y,
                                    yaw_from_quaternion(q.x, q.y, q.z, q.w)),
                             msg.header.frame_id)
    # goals and optimal lengths on what the robot's body can reach (table tops and
    # chair seats included): the LIDAR-slice /map shows a desk as four legs and would
    # put goals under it
    body, body_origin = ground_truth_map(world, boxes, info.resolution, band=(0.02, 1.1))
    reach = GridMap(body.astype(np.int16), info.resolution,
                    Pose2D(float(body_origin[0]), float(body_origin[1]), 0.0), grid.frame_id)
    state = {"pose": None, "collisions": 0, "travelled": 0.0, "hits": []}

    def on_pose(p):
        xy = (p.pose.position.x, p.pose.position.y)
        if state["pose"] is not None:
            state["travelled"] += math.hypot(xy[0] - state["pose"][0], xy[1] - state["pose"][1])
        state["pose"] = xy

    rospy.Subscriber("/sim/robot_pose", PoseStamped, on_pose, queue_size=50)

    def on_collisions(m):
        if int(m.data) > state["collisions"] and state["pose"] is not None:
            state["hits"].append(collided_part(boxes, owner_names, state["pose"]))
        state["collisions"] = int(m.data)

    rospy.Subscriber("/sim/collisions", UInt32, on_collisions, queue_size=5)
    client = actionlib.SimpleActionClient("move_base", MoveBaseAction)
    if not client.wait_for_server(rospy.Duration(60.0)):
        raise BenchmarkError("no move_base action server (log %s)" % log_path)
    if not args.bare_map:
        try:   # the server falls back to /scan until the camera costmap runs
            rospy.wait_for_message("/scan_costmap", LaserScan, timeout=60.0)
        except rospy.ROSException:
            raise BenchmarkError("no /scan_costmap within 60 s (log %s)" % log_path) from None
    while state["pose"] is None and not rospy.is_shutdown():
        rospy.sleep(0.1)
    # the server rejects goals while it has no robot pose: wait for the whole tf chain
    # (map -> odom is latched by the simulator, odom -> base_footprint streams), as a
    # move_base client on a robot waits for localisation, and give the server's own
    # listener a second more
    import tf2_ros
    tf_buffer = tf2_ros.Buffer()
    tf2_ros.TransformListener(tf_buffer)
    deadline = time.monotonic() + 60.0
    while not tf_buffer.can_transform(grid.frame_id, "base_footprint", rospy.Time(0)):
        if time.monotonic() > deadline:
            raise BenchmarkError("no tf %s -> base_footprint within 60 s (log %s)"
                                 % (grid.frame_id, log_path))
        time.sleep(0.1)
    time.sleep(1.0)
    rng = np.random.default_rng(args.seed)
    goals = sample_goals(reach, state["pose"], world.room_index_at,
                         [r.name for r in world.rooms],
                         [d.center for d in world.doorways], args.goals, rng)
    costs = Costmap(reach, CostmapOptions()).costs(False)
    start0 = state["pose"]
    names = {3: "SUCCEEDED", 4: "ABORTED", 2: "PREEMPTED", 5: "REJECTED"}
    print("world=%s goals=%d rate_factor=%g map=%s%s log=%s" % (
        world.name, len(goals), args.rate_factor, args.gt_map_mode,
        " bare (no perception)" if args.bare_map else " + scan_costmap", log_path),
        flush=True)
    for g in goals:
        if rospy.is_shutdown():   # Ctrl-C: stop, rather than time out every goal left
            raise BenchmarkError("interrupted")
        start = state["pose"]
        g.optimal = optimal_length(costs, reach, start, (g.x, g.y))
        goal = MoveBaseGoal()
        goal.target_pose.header.frame_id = grid.frame_id
        goal.target_pose.header.stamp = rospy.Time.now()
        goal.target_pose.pose.position.x, goal.target_pose.pose.position.y = g.x, g.y
        goal.target_pose.pose.orientation = Quaternion(*quaternion_from_yaw(g.yaw))
        c0, d0, t0 = state["collisions"], state["travelled"], rospy.Time.now()
        h0 = len(state["hits"])
        client.send_goal(goal)
        if not client.wait_for_result(rospy.Duration(args.timeout)):
            client.cancel_goal()
            client.wait_for_result(rospy.Duration(5.0))
            g.state, g.text = "TIMEOUT", "no result within %.0f s" % args.timeout
        else:
            g.state = names.get(client.get_state(), str(client.get_state()))
            g.text = client.get_goal_status_text()
        g.seconds = (rospy.Time.now() - t0).to_sec()
        g.travelled = state["travelled"] - d0
        g.collisions = state["collisions"] - c0
        g.hit = list(state["hits"][h0:])
        print("goal %2d %-8s (%5.2f, %5.2f) %-9s %5.1f s  %5.2f m (optimal %5.2f)  "
              "collisions %d%s  %s" % (g.index, g.room, g.x, g.y, g.state, g.seconds,
                                       g.travelled, g.optimal, g.collisions,
                                       " (%s)" % ", ".join(g.hit) if g.hit else "", g.text),
              flush=True)
    plan_ms = time_planner(grid, goals, start0, time.perf_counter)
    print("map %dx%d cells at %.3f m: %.1f ms per cold plan (inflation + graph + "
          "Dijkstra + pruning)" % (info.width, info.height, info.resolution, plan_ms))
    return goals, plan_ms

