"""nav_benchmark: the simulator with its ground-truth map and the move_base server on a
private ROS master; random reachable goals across all rooms (doorway centres included)
sent through the move_base action. Prints one line per goal and ends with
``succeeded=N/M collisions=N seconds_per_metre=X mean_time=S path_ratio=R plan_ms=P``.
The ROS-free parts (goal sampling, optimal length, summary) are in
:mod:`active_object_search.navigation.benchmark`.

    scripts/ros_env rosrun active_object_search nav_benchmark --world home --goals 30
"""
from __future__ import annotations

import argparse
import math
import os
import signal
import socket
import subprocess
import sys
import tempfile
import time
from typing import Optional, Sequence


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("localhost", 0))
        return s.getsockname()[1]


def main(argv: Optional[Sequence[str]] = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--world", default="home")
    ap.add_argument("--goals", type=int, default=30)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--rate-factor", type=float, default=2.0,
                    help="simulated seconds per wall second")
    ap.add_argument("--timeout", type=float, default=120.0,
                    help="sim seconds allowed per goal")
    ap.add_argument("--start", default="1")
    args = ap.parse_args(argv)
    if args.goals < 1:
        ap.error("--goals must be at least 1, got %d" % args.goals)
    from active_object_search.sim.world import load_world
    try:  # before anything is launched: a bad world or start is one line, exit 1
        load_world(args.world).start(args.start)
    except (ValueError, KeyError, OSError) as err:
        msg = str(err.args[0] if isinstance(err, KeyError) and err.args else err)
        print("nav_benchmark: %s" % msg.strip().splitlines()[0], file=sys.stderr)
        return 1

    port = free_port()
    os.environ["ROS_MASTER_URI"] = "http://localhost:%d" % port
    log = open(os.path.join(tempfile.gettempdir(), "nav_benchmark_%d.log" % port), "w")
    launch = subprocess.Popen(
        ["roslaunch", "-p", str(port), "active_object_search", "sim.launch",
         "world:=" + args.world, "gt_map:=true", "nav:=true", "start:=" + args.start,
         "rate_factor:=%g" % args.rate_factor, "seed:=%d" % args.seed],
        stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
    try:
        return run(args, launch)
    finally:
        os.killpg(launch.pid, signal.SIGINT)
        try:
            launch.wait(timeout=20)
        except subprocess.TimeoutExpired:
            os.killpg(launch.pid, signal.SIGKILL)


def run(args: argparse.Namespace, launch: subprocess.Popen) -> int:
    import numpy as np
    import rosgraph
    deadline = time.monotonic() + 60.0
    while not rosgraph.is_master_online():
        if time.monotonic() > deadline or launch.poll() is not None:
            print("nav_benchmark: the simulator launch did not start", file=sys.stderr)
            return 1
        time.sleep(0.5)
    import actionlib
    import rospy
    from geometry_msgs.msg import PoseStamped, Quaternion
    from move_base_msgs.msg import MoveBaseAction, MoveBaseGoal
    from nav_msgs.msg import OccupancyGrid
    from std_msgs.msg import UInt32

    from active_object_search.core.geometry import (Pose2D, quaternion_from_yaw,
                                                    yaw_from_quaternion)
    from active_object_search.navigation.benchmark import (optimal_length, sample_goals,
                                                           summary_line, time_planner)
    from active_object_search.navigation.costmap import Costmap, CostmapOptions
    from active_object_search.navigation.grid import GridMap
    from active_object_search.sim.world import load_world

    rospy.init_node("nav_benchmark")
    world = load_world(args.world)
    msg = rospy.wait_for_message("/map", OccupancyGrid, timeout=60.0)
    info = msg.info
    q = info.origin.orientation
    grid = GridMap.from_flat(msg.data, info.width, info.height, info.resolution,
                             Pose2D(info.origin.position.x, info.origin.position.y,
                                    yaw_from_quaternion(q.x, q.y, q.z, q.w)),
                             msg.header.frame_id)
    state = {"pose": None, "collisions": 0, "travelled": 0.0}

    def on_pose(p):
        xy = (p.pose.position.x, p.pose.position.y)
        if state["pose"] is not None:
            state["travelled"] += math.hypot(xy[0] - state["pose"][0], xy[1] - state["pose"][1])
        state["pose"] = xy

    rospy.Subscriber("/sim/robot_pose", PoseStamped, on_pose, queue_size=50)
    rospy.Subscriber("/sim/collisions", UInt32,
                     lambda m: state.__setitem__("collisions", int(m.data)), queue_size=5)
    client = actionlib.SimpleActionClient("move_base", MoveBaseAction)
    if not client.wait_for_server(rospy.Duration(60.0)):
        print("nav_benchmark: no move_base action server", file=sys.stderr)
        return 1
    while state["pose"] is None and not rospy.is_shutdown():
        rospy.sleep(0.1)
    rng = np.random.default_rng(args.seed)
    goals = sample_goals(grid, state["pose"], world.room_index_at,
                         [r.name for r in world.rooms],
                         [d.center for d in world.doorways], args.goals, rng)
    costs = Costmap(grid, CostmapOptions()).costs(False)
    start0 = state["pose"]
    names = {3: "SUCCEEDED", 4: "ABORTED", 2: "PREEMPTED", 5: "REJECTED"}
    print("world=%s goals=%d rate_factor=%g" % (args.world, len(goals), args.rate_factor))
    for g in goals:
        start = state["pose"]
        g.optimal = optimal_length(costs, grid, start, (g.x, g.y))
        goal = MoveBaseGoal()
        goal.target_pose.header.frame_id = grid.frame_id
        goal.target_pose.header.stamp = rospy.Time.now()
        goal.target_pose.pose.position.x, goal.target_pose.pose.position.y = g.x, g.y
        goal.target_pose.pose.orientation = Quaternion(*quaternion_from_yaw(g.yaw))
        c0, d0, t0 = state["collisions"], state["travelled"], rospy.Time.now()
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
        print("goal %2d %-8s (%5.2f, %5.2f) %-9s %5.1f s  %5.2f m (optimal %5.2f)  "
              "collisions %d  %s" % (g.index, g.room, g.x, g.y, g.state, g.seconds,
                                     g.travelled, g.optimal, g.collisions, g.text),
              flush=True)
    plan_ms = time_planner(grid, goals, start0, time.perf_counter)
    print("map %dx%d cells at %.3f m: %.1f ms per cold plan (inflation + graph + "
          "Dijkstra + pruning)" % (info.width, info.height, info.resolution, plan_ms))
    print(summary_line(goals, sum(g.collisions for g in goals)) + " plan_ms=%.1f" % plan_ms)
    return 0

