"""One whole search (an *episode*, thesis 7.3.1) on its own ROS master.

``run_episode`` starts ``launch/sim_search.launch`` on a free port (simulator, perception,
mapping node, navigation server and both planners), sends one ``search_object`` goal and
follows the search until it ends or its time limit passes. It records the ground-truth
path (``/sim/robot_pose``, world frame: evaluation only) labelled by the task the planner
reports in its feedback, and returns one row: found, search time (sim), path length,
rooms entered, the reported position's error against the nearest true object of the
class (a find farther than ``found_radius``, 0.5 m, is outcome ``wrong_position`` with
found 0), the real-time factor, and how the search ended. The episode's log, trajectory CSV
and PNG (thesis figure 7.27) and the high-level planner's ``/search/status`` lines
(``search_status.log``: each decision's room order, expected time and room attributes) go
to ``out_dir``.

The ROS client side runs in this process (``rospy.init_node`` once per process), so each
episode is its own process: ``scripts/search_episode`` for one, ``search_benchmark`` for
many.
"""
from __future__ import annotations

import collections
import dataclasses
import json
import math
import os
import shutil
import signal
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path
from typing import Callable, Deque, Dict, List, Optional, Tuple

import numpy as np

from active_object_search.evaluation.trajectory import TrajectoryLog, plot_trajectory

STRATEGIES = ("intelligent", "uninformed")
UNTIL = ("result", "all_rooms")

# record_episode's topic sets (docs/evaluation.md, "Recording an episode"): "mapping" is
# what the mapping node reads (record_mapping_bag's contract, docs/mapping_benchmark.md),
# "raw" what the perception nodes read (scan_filter, door_detection, vision with the sim
# backend), "truth" the simulator's ground truth (evaluation only). Clouds and images are
# the bulk of a bag (about 1.6 MB per second of sim time); ``--no-clouds`` leaves them out.
RECORD_TOPICS = {
    "mapping": ("/clock", "/tf", "/tf_static", "/scan_filtered",
                "/main_camera/depth_registered/points", "/vision/result",
                "/door_detection/doorways", "/current_high_level_task",
                "/exploration_finished"),
    "raw": ("/clock", "/tf", "/tf_static", "/scan", "/odom",
            "/main_camera/depth_registered/points", "/main_camera/rgb/image_raw",
            "/door_camera/depth/points"),
    "truth": ("/sim/robot_pose", "/sim/room", "/sim/world", "/sim/collisions"),
}
HEAVY_TOPICS = ("/main_camera/depth_registered/points", "/main_camera/rgb/image_raw",
                "/door_camera/depth/points")


def record_topics(sets, clouds: bool = True) -> List[str]:
    """The topics of the named sets (each once, in order); without the clouds and
    images when ``clouds`` is False. An unknown set is a ValueError naming the valid."""
    out: List[str] = []
    for name in sets:
        if name not in RECORD_TOPICS:
            raise ValueError("unknown topic set %r (valid: %s)"
                             % (name, ", ".join(RECORD_TOPICS)))
        for t in RECORD_TOPICS[name]:
            if t not in out and (clouds or t not in HEAVY_TOPICS):
                out.append(t)
    return out


def record_command(bag: str, topics: List[str]) -> List[str]:
    """``rosbag record`` of ``topics`` into ``bag`` (lz4-compressed chunks)."""
    return ["rosbag", "record", "-q", "--lz4", "-O", str(bag)] + list(topics)


@dataclasses.dataclass(frozen=True)
class EpisodeSpec:
    world: str = "home"
    object_class: str = "spoon"
    start: str = "1"
    strategy: str = "intelligent"
    setting: str = ""               # the world's setting name, when the episode is one
    seed: int = 0
    rate_factor: float = 0.0        # sim seconds per wall second, 0 = as fast as it goes
    time_limit: float = 1800.0      # [s] sim time given to the search
    wall_limit: float = 1500.0      # [s] wall time after which the episode is abandoned
    startup_timeout: float = 180.0  # [s] wall time for the stack to come up
    debug_views: bool = False       # low-level planner's view-decision dumps in OUT/views
    found_radius: float = 0.5       # [m] a find farther from every object of the class
                                    # is a wrong find (issue 15's rostest criterion)
    faults: str = ""                # fault scenario file (docs/reliability.md): the
                                    # stack runs with the fault_injector and the driver
                                    # kinds are executed here (fault_driver)
    autosave_period: float = 0.0    # [s] the mapping node saves its map into OUT/map
                                    # this often (0: no map_dir, nothing saved)
    until: str = "result"           # "result": the search's own end; "all_rooms": also
                                    # ends (the goal cancelled) once every room of the
                                    # world was entered (fault_benchmark's short task)
    record_bag: str = ""            # record_episode: a bag of these topics, from the
    record_topics: Tuple[str, ...] = ()  # goal to the end of the search

    def __post_init__(self):
        if self.strategy not in STRATEGIES:
            raise ValueError("strategy must be one of %s, got %r"
                             % (", ".join(STRATEGIES), self.strategy))
        for name in ("time_limit", "wall_limit", "startup_timeout", "found_radius"):
            if not getattr(self, name) > 0:
                raise ValueError("%s must be > 0, got %r" % (name, getattr(self, name)))
        if self.rate_factor < 0:
            raise ValueError("rate_factor must be >= 0, got %r" % self.rate_factor)
        if not (self.autosave_period >= 0 and math.isfinite(self.autosave_period)):
            raise ValueError("autosave_period must be >= 0, got %r" % self.autosave_period)
        if self.until not in UNTIL:
            raise ValueError("until must be one of %s, got %r"
                             % (", ".join(UNTIL), self.until))


def spec_for_setting(world, setting: str, world_name: Optional[str] = None,
                     **kw) -> EpisodeSpec:
    """The episode of one of the world's search settings (table 7.3 for ``home``);
    ``world_name`` is how the launch file is told the world (a name or a file path),
    by default the world's own name."""
    if setting not in world.settings:
        raise ValueError("world %s has no setting %r; its settings: %s"
                         % (world.name, setting, ", ".join(sorted(world.settings))))
    s = world.settings[setting]
    return EpisodeSpec(world=world_name or world.name, object_class=s.object_class,
                       start=s.start, setting=setting, **kw)


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("localhost", 0))
        return s.getsockname()[1]


def position_error(world, object_class: str, xy) -> float:
    """[m] distance in the plane from ``xy`` to the nearest object of the class."""
    best = math.inf
    for obj in world.objects:
        if obj.coco_class == object_class:
            best = min(best, math.hypot(obj.position[0] - xy[0], obj.position[1] - xy[1]))
    return best


def judge_find(error_m: float, found_radius: float) -> Tuple[int, str]:
    """(found, outcome) of a search that reported the object ``error_m`` from the nearest
    object of its class: found within ``found_radius``; farther, ``wrong_position`` with
    found 0 (the robot would lead a user to the wrong place: in setting 2 a detection's
    depth put the remote on the armchair in front of it, 0.93 m off). An error that
    could not be measured (no tf at the end) keeps the find."""
    if math.isfinite(error_m) and error_m > found_radius:
        return 0, "wrong_position"
    return 1, "found"


def run_episode(spec: EpisodeSpec, out_dir: Path,
                progress: Optional[Callable[[str], None]] = None) -> Dict[str, object]:
    """Runs one episode and returns its row (see the module docstring). Never raises for
    a failed search: a stack that does not come up, dies or runs out of time is a row with
    ``found=0`` and ``outcome`` saying what happened."""
    from active_object_search.sim.world import load_world
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    world = load_world(spec.world)
    port = free_port()
    os.environ["ROS_MASTER_URI"] = "http://localhost:%d" % port
    log_path = out_dir / "launch.log"
    cmd = ["roslaunch", "-p", str(port), "active_object_search", "sim_search.launch",
           "world:=" + spec.world, "start:=" + spec.start, "strategy:=" + spec.strategy,
           "rate_factor:=%g" % spec.rate_factor, "seed:=%d" % spec.seed, "headless:=true"]
    if spec.debug_views:
        cmd.append("debug_dir:=%s" % (out_dir.resolve() / "views"))
    if spec.faults:
        cmd.append("faults:=%s" % Path(spec.faults).resolve())
    if spec.autosave_period > 0:
        # a map left by an earlier episode in OUT would be loaded at the first scan
        shutil.rmtree(out_dir / "map", ignore_errors=True)
        cmd += ["map_dir:=%s" % (out_dir.resolve() / "map"),
                "autosave_period:=%g" % spec.autosave_period]
    wall0 = time.monotonic()
    # SIGTERM (kill, a benchmark's timeout) must stop the stack too: the launch runs in
    # its own session, and Python's default SIGTERM ends the process without `finally`
    if threading.current_thread() is threading.main_thread():
        _SIGNAL["signum"] = None
        signal.signal(signal.SIGTERM, _terminate)
    with open(log_path, "w") as log:
        # the C++ nodes' log lines in order with the rest, and not lost in a buffer when
        # a node is killed (the fault episodes read the log)
        env = dict(os.environ, ROSCONSOLE_STDOUT_LINE_BUFFERED="1")
        launch = subprocess.Popen(_with_default_sigint(cmd), stdout=log,
                                  stderr=subprocess.STDOUT, start_new_session=True, env=env)
        recorder: Dict[str, subprocess.Popen] = {}
        try:
            row = _follow(spec, world, launch, out_dir, progress or (lambda s: None),
                          recorder)
        finally:
            if "proc" in recorder:
                _stop(recorder["proc"])
            _stop(launch)
    row["wall_s"] = round(time.monotonic() - wall0, 1)
    row["log"] = str(log_path)
    with open(out_dir / "result.json", "w") as f:
        json.dump(row, f, indent=1, sort_keys=True)
    return row


def _wait_done(client, seconds: float) -> bool:
    """Whether the goal has its result, waiting up to ``seconds`` of wall time (not
    ``wait_for_result``: it waits on sim time, which a clock jump back stretches)."""
    import actionlib
    end = time.monotonic() + seconds
    while client.simple_state != actionlib.SimpleGoalState.DONE:
        if time.monotonic() >= end:
            return False
        time.sleep(0.05)
    return True


_SIGNAL = {"signum": None}    # the SIGTERM received, for loops that may have eaten it


def _terminate(signum, frame) -> None:
    _SIGNAL["signum"] = signum
    raise SystemExit(128 + signum)


def _check_terminated() -> None:
    """Raise the SIGTERM's SystemExit again: rosgraph's is_master_online (and other ROS
    calls) catch every exception with a bare ``except``, SystemExit included, so a SIGTERM
    arriving inside one was swallowed and the episode waited out its startup timeout."""
    if _SIGNAL["signum"] is not None:
        raise SystemExit(128 + _SIGNAL["signum"])


def _with_default_sigint(cmd: List[str]) -> List[str]:
    """``cmd`` run with SIGINT at its default: a process started in the background by a
    non-interactive shell (``nohup ... &``) has SIGINT ignored, its children inherit that,
    and roslaunch then never sees the SIGINT that :func:`_stop` sends (the stack was
    killed after 20 s instead). Done by exec, not ``preexec_fn`` (episodes may run in a
    thread)."""
    reset = ("import os, signal, sys; signal.signal(signal.SIGINT, signal.SIG_DFL); "
             "os.execvp(sys.argv[1], sys.argv[1:])")
    return [sys.executable, "-c", reset] + list(cmd)


def _stop(launch: subprocess.Popen) -> None:
    if launch.poll() is not None:
        return
    try:
        os.killpg(launch.pid, signal.SIGINT)
        launch.wait(timeout=20)
    except subprocess.TimeoutExpired:
        os.killpg(launch.pid, signal.SIGKILL)
        launch.wait()
    except ProcessLookupError:
        pass


def _base_row(spec: EpisodeSpec) -> Dict[str, object]:
    return {"world": spec.world, "setting": spec.setting, "object": spec.object_class,
            "start": spec.start, "strategy": spec.strategy, "seed": spec.seed,
            "found": 0, "search_s": math.nan, "path_m": math.nan, "rooms_visited": 0,
            "position_error_m": math.nan, "collisions": 0, "realtime_factor": math.nan,
            "detections": 0, "detections_near": 0, "high_confidence": 0, "outcome": "",
            "message": ""}


def _follow(spec, world, launch, out_dir: Path, progress,
            recorder: Optional[Dict] = None) -> Dict[str, object]:
    row = _base_row(spec)
    deadline = time.monotonic() + spec.startup_timeout
    import rosgraph
    while not rosgraph.is_master_online():
        _check_terminated()
        if launch.poll() is not None or time.monotonic() > deadline:
            row["outcome"] = "launch_failed"
            row["message"] = "sim_search.launch did not start (see the log)"
            return row
        time.sleep(0.5)

    import actionlib
    import rospy
    import tf2_ros
    from actionlib_msgs.msg import GoalStatus
    from geometry_msgs.msg import PoseStamped
    from std_msgs.msg import String, UInt32

    from active_object_search.core.geometry import Pose2D, yaw_from_quaternion
    from active_object_search.msg import SearchObjectAction, SearchObjectGoal

    rospy.init_node("search_episode", anonymous=True, disable_signals=True)
    traj = TrajectoryLog()
    state = {"task": "IDLE", "room": -1, "rooms": set(), "collisions": 0, "elapsed": 0.0,
             "last_print": -1e9, "last_key": None, "gt_pose": None}

    traj_lock = threading.Lock()   # the log is read once the search has ended

    recent_poses: Deque[Tuple[float, float, float, float]] = collections.deque(maxlen=300)

    def on_pose(msg: PoseStamped) -> None:
        p, q = msg.pose.position, msg.pose.orientation
        yaw = yaw_from_quaternion(q.x, q.y, q.z, q.w)
        with traj_lock:
            recent_poses.append((msg.header.stamp.to_sec(), p.x, p.y, yaw))
            if state.get("traj_closed"):
                return
            if traj.append(msg.header.stamp.to_sec(), p.x, p.y, state["task"], yaw):
                state["gt_pose"] = Pose2D(p.x, p.y, yaw)

    def on_room(msg: String) -> None:
        if msg.data:
            state["rooms"].add(msg.data)

    rospy.Subscriber("/sim/robot_pose", PoseStamped, on_pose, queue_size=100)
    rospy.Subscriber("/sim/room", String, on_room, queue_size=10)
    # the high-level planner's decisions (plan, expected time, each room's attributes)
    status_lines: List[str] = []
    rospy.Subscriber("/search/status", String,
                     lambda m: status_lines.append(m.data), queue_size=50)
    rospy.Subscriber("/sim/collisions", UInt32,
                     lambda m: state.__setitem__("collisions", int(m.data)), queue_size=5)
    from active_object_search.core import vocab
    from active_object_search.evaluation.detections import (TargetDetections,
                                                            camera_points_to_world)
    from active_object_search.msg import HighConfidenceObjects, VisionResult
    from active_object_search.perception.msg_conversion import transform_to_matrix
    target = vocab.objects().lookup(spec.object_class).object_id
    seen = TargetDetections(target, objects=[o.center[:2] for o in world.objects
                                             if o.coco_class == spec.object_class],
                            radius=spec.found_radius)
    tf_buffer = tf2_ros.Buffer(rospy.Duration(30.0))
    tf2_ros.TransformListener(tf_buffer)
    mounts: Dict[str, np.ndarray] = {}

    def sample_world_xy(msg):
        """The samples' world (x, y) from the true pose at the image's stamp (within
        0.15 s) and the camera mount, or None without them."""
        stamp = msg.header.stamp.to_sec()
        with traj_lock:
            near = min(recent_poses, key=lambda r: abs(r[0] - stamp), default=None)
        if near is None or abs(near[0] - stamp) > 0.15:
            return None
        frame = msg.header.frame_id
        if frame not in mounts:
            try:       # the mount is static: its latest transform holds at any stamp
                mounts[frame] = transform_to_matrix(tf_buffer.lookup_transform(
                    "base_footprint", frame, rospy.Time(0), rospy.Duration(0.5)))
            except (tf2_ros.LookupException, tf2_ros.ConnectivityException,
                    tf2_ros.ExtrapolationException):
                return None
        pts = np.array([[s.position.x, s.position.y, s.position.z] for s in msg.samples])
        return camera_points_to_world(pts, near[1:], mounts[frame])

    def on_vision(msg) -> None:
        probs = [s.probabilities[target] if len(s.probabilities) > target else math.nan
                 for s in msg.samples]
        hit = any(p >= seen.threshold for p in probs if p == p)
        seen.add_result(probs, sample_world_xy(msg) if hit else None)

    rospy.Subscriber("/vision/result", VisionResult, on_vision, queue_size=20)
    rospy.Subscriber("/vision/high_confidence_objects", HighConfidenceObjects,
                     lambda m: seen.add_high_confidence(m.object_types), queue_size=20)

    client = actionlib.SimpleActionClient("search_object", SearchObjectAction)
    while not client.wait_for_server(rospy.Duration(1.0)):
        _check_terminated()
        if launch.poll() is not None or time.monotonic() > deadline:
            row["outcome"] = "launch_failed"
            row["message"] = "no search_object action server (see the log)"
            return row

    def on_feedback(fb) -> None:
        state["task"], state["room"], state["elapsed"] = fb.current_task, fb.current_room, fb.elapsed
        key = (fb.current_task, fb.current_room)
        if key != state["last_key"] or fb.elapsed - state["last_print"] >= 30.0:
            state["last_key"], state["last_print"] = key, fb.elapsed
            progress("t=%6.1f s  task=%-20s room=%d  rooms_entered=%d"
                     % (fb.elapsed, fb.current_task, fb.current_room, len(state["rooms"])))

    goal = SearchObjectGoal(object_class=spec.object_class, time_limit=spec.time_limit)
    if spec.record_bag and recorder is not None:
        recorder["proc"] = subprocess.Popen(
            _with_default_sigint(record_command(spec.record_bag, list(spec.record_topics))),
            stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT, start_new_session=True)
        time.sleep(1.0)   # the recorder subscribes before the goal goes out
    driver = None
    if spec.faults:
        from active_object_search.evaluation.fault_driver import FaultDriver
        from active_object_search.faults.scenario import load_scenario
        driver = FaultDriver(load_scenario(spec.faults), spec, client, goal, on_feedback,
                             target, progress)
        driver.start()
    sim0 = rospy.Time.now().to_sec()
    wall0 = time.monotonic()
    client.send_goal(goal, feedback_cb=on_feedback)
    wall_deadline = wall0 + spec.wall_limit
    finished = all_rooms = False
    n_rooms = len(world.rooms)
    while time.monotonic() < wall_deadline and launch.poll() is None:
        _check_terminated()
        done = _wait_done(client, 0.5)
        if driver is not None:
            over = driver.poll(done)
            if done and not over:
                time.sleep(0.1)    # a preempted search waits to be sent again
            done = over
        if done:
            finished = True
            break
        if spec.until == "all_rooms" and len(state["rooms"]) >= n_rooms:
            all_rooms = True
            break
        if rospy.Time.now().to_sec() - sim0 > spec.time_limit + 60.0:
            break  # the planner should have ended the search at its time limit
    end_raw = driver.now() if driver is not None else math.nan
    if all_rooms:
        client.cancel_goal()
    with traj_lock:
        # no pose is appended while the log is measured, written and drawn (a pose
        # arriving in between left the figure one label short)
        state["traj_closed"] = True
    sim_s = rospy.Time.now().to_sec() - sim0
    wall_s = time.monotonic() - wall0
    row["realtime_factor"] = round(sim_s / wall_s, 3) if wall_s > 0 else math.nan
    row["collisions"] = state["collisions"]
    row["detections"], row["high_confidence"] = seen.detections, seen.high_confidence
    # a lower bound when some detections could not be placed: unknown if it is 0 then
    row["detections_near"] = (seen.detections_near
                              if seen.detections_near or not seen.unplaced else math.nan)
    row["rooms_visited"] = len(state["rooms"])
    row["path_m"] = round(traj.path_length(), 2)
    if all_rooms:
        row["outcome"] = "all_rooms_entered"
        row["message"] = "every room of %s entered (%d); search cancelled" % (
            world.name, n_rooms)
        row["search_s"] = round(sim_s, 1)
    elif not finished:
        client.cancel_goal()
        row["outcome"] = "crashed" if launch.poll() is not None else "wall_timeout"
        row["message"] = ("the stack ended during the search" if launch.poll() is not None
                          else "no result within %.0f s of wall time" % spec.wall_limit)
        row["search_s"] = round(sim_s, 1)
    else:
        result = client.get_result()
        status = client.get_state()
        row["status"] = int(status)
        row["message"] = result.message if result else client.get_goal_status_text()
        row["search_s"] = round(result.search_time, 1) if result else round(sim_s, 1)
        if result and result.found:
            world_xy = _to_world(tf_buffer, state["gt_pose"], result.position)
            if world_xy is not None:
                row["position_error_m"] = round(position_error(world, spec.object_class,
                                                               world_xy), 3)
                row["found_x"], row["found_y"] = round(world_xy[0], 3), round(world_xy[1], 3)
            row["found"], row["outcome"] = judge_find(float(row["position_error_m"]),
                                                      spec.found_radius)
        else:
            row["outcome"] = {GoalStatus.PREEMPTED: "preempted",
                              GoalStatus.ABORTED: "aborted",
                              GoalStatus.REJECTED: "rejected"}.get(status, "not_found")
    if driver is not None:
        driver.stop()
        _judge_faults(row, driver, launch, out_dir / "launch.log", end_raw, finished,
                      all_rooms, n_rooms)
    traj.write_csv(out_dir / "trajectory.csv")
    (out_dir / "search_status.log").write_text("".join(line + "\n" for line in status_lines))
    try:
        plot_trajectory(world, traj, str(out_dir / "trajectory.png"),
                        found=(row.get("found_x", math.nan), row.get("found_y", math.nan)),
                        title="%s: %s, start %s, %s search, %s" % (
                            world.name, spec.object_class, spec.start, spec.strategy,
                            row["outcome"]))
    except Exception as e:  # a figure must not lose the row
        row["message"] += " (trajectory figure failed: %s)" % e
    rospy.signal_shutdown("episode over")
    return row


def _judge_faults(row, driver, launch, log_path: Path, end_raw: float,
                  finished: bool, all_rooms: bool, world_rooms: int) -> None:
    """The fault episode's row fields (docs/reliability.md, "fault_benchmark"): read
    while the stack still runs (the nodes must answer, the log is the search's)."""
    from actionlib_msgs.msg import GoalStatus
    from active_object_search.evaluation import reliability
    missing = driver.missing_nodes() if launch.poll() is None else []
    text = log_path.read_text(errors="replace") if log_path.is_file() else ""
    events, tracebacks = reliability.launch_log_events(text)
    crashes, reasons = reliability.count_crashes(events, tracebacks, driver.kill_counts,
                                                 missing, launch.poll() is not None)
    report = driver.report(end_raw)
    losses = list(report["map_losses"])
    restarts = [ev.line for ev in events
                if ev.kind == "restarted" and ev.node == "mapping_node"]
    for k, ok in enumerate(reliability.restores_after(text, restarts)):
        if not ok:
            losses.append("mapping_node restart %d (log line %d) did not load its saved "
                          "map" % (k + 1, restarts[k] + 1))
    searched = finished and row.get("status") == GoalStatus.SUCCEEDED
    unknown_ok = driver.unknown_class_ok()
    reached = not report["faults_missed"]
    row.update({
        "scenario": driver.scenario.name,
        "task_s": round(end_raw - driver.raw0, 1) if math.isfinite(end_raw)
        and driver.raw0 is not None and math.isfinite(driver.raw0) else math.nan,
        "completed": int(reliability.completed(
            searched, all_rooms, bool(row.get("found")), int(row.get("rooms_visited", 0)),
            world_rooms, reached, unknown_ok)),
        "crashes": crashes, "crash_reasons": reasons,
        "map_loss": int(bool(losses)), "map_losses": losses,
        "faults_reached": int(reached),
    })
    for key in ("map_before", "map_after", "restart_s", "cancelled_move_goals",
                "preempted_states", "unknown_class", "faults_missed", "samples",
                "sample_errors", "notes"):
        row[key] = report[key]


def map_point_to_world(point_xy, robot_in_map, robot_in_world) -> tuple:
    """A point of a room's map frame in world coordinates, through the robot seen in
    both: world <- map = (world <- robot) * (map <- robot)^-1."""
    from active_object_search.core.geometry import compose, inverse
    world_from_map = compose(robot_in_world, inverse(robot_in_map))
    out = world_from_map.transform_points([[point_xy[0], point_xy[1]]])[0]
    return float(out[0]), float(out[1])


def _to_world(tf_buffer, gt_pose, position) -> Optional[tuple]:
    """The reported object position (in a room's map frame) in world coordinates, or None
    without the transforms to do it."""
    import rospy
    from active_object_search.core.geometry import Pose2D, yaw_from_quaternion
    if gt_pose is None:
        return None
    try:
        t = tf_buffer.lookup_transform(position.header.frame_id, "base_footprint",
                                       rospy.Time(0), rospy.Duration(2.0))
    except Exception:
        return None
    q = t.transform.rotation
    robot_in_map = Pose2D(t.transform.translation.x, t.transform.translation.y,
                          yaw_from_quaternion(q.x, q.y, q.z, q.w))
    return map_point_to_world((position.point.x, position.point.y), robot_in_map, gt_pose)
