"""low_level_planner node (thesis 5.7, 6.7): the ``HighLevelTask`` action server that
turns each high-level task into ``move_base`` goals (and ``cmd_vel`` turns for the peek)
and decides when the searched object is found. The algorithms are the ROS-free cores in
``active_object_search.planning.low_level``; this node only converts messages, keeps the
latest inputs and runs one task at a time in the action server's thread, on sim time.

Parameters: ``~config`` (config/planning.yaml), ``~mapping_config``
(config/mapping.yaml, for the Object-Map prior and sensor model), ``~strategy``
(``informed`` | ``uninformed``, 7.3.1), ``~global_frame`` (map), ``~robot_base_frame``
(base_footprint), ``~odom_frame`` (odom, the peek's frame), ``~tf_timeout`` (0.2 s),
``~turn_window`` (0.2 s: the odometry yaw change over it before an image is the image's
turn rate, as the vision gate's ``velocity_window``).
See docs/low_level_planner.md for topics, the fault handling and what is counted on
``/diagnostics``.
"""
from __future__ import annotations

import collections
import copy
import csv
import math
import os
import threading
from typing import Callable, Deque, Dict, Optional, Tuple

import actionlib
import numpy as np
import rospy
import tf2_ros
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import PointStamped, PoseArray, Quaternion, Twist
from move_base_msgs.msg import MoveBaseAction, MoveBaseGoal
from nav_msgs.msg import OccupancyGrid
from std_msgs.msg import Int16, String

from active_object_search import config_path
from active_object_search.core.geometry import Pose2D, quaternion_from_yaw, wrap_angle
from active_object_search.core.detection_range import (DetectionRanges, coverage_range,
                                                       kernel_ranges)
from active_object_search.core.options import load_mapping, load_planning
from active_object_search.core.steady_clock import Timeout
from active_object_search.msg import (HighConfidenceObjects, HighLevelTaskAction,
                                      HighLevelTaskFeedback, HighLevelTaskGoal,
                                      HighLevelTaskResult, RoomTransition, VisionResult)
from active_object_search.navigation.grid import GridMap
from active_object_search.nodes.diagnostics import DropCounter
from active_object_search.nodes.steady_tf import SteadyBuffer
from active_object_search.nodes.steady_actionlib import SteadySimpleActionServer
from active_object_search.perception.msg_conversion import apply, transform_to_matrix
from active_object_search.planning.low_level import probability_2d as prob2d
from active_object_search.planning.low_level.accessibility import compute_accessibility
from active_object_search.planning.low_level.confirm import (SecondLook, approach_point,
                                                             suspect_voxel)
from active_object_search.planning.low_level.distances import path_distances
from active_object_search.planning.low_level.doorway import (DoorwayState, DoorwayTask,
                                                             goal_changed, match_doorway,
                                                             no_goal_report)
from active_object_search.planning.low_level.frontiers import exploration_goal
from active_object_search.planning.low_level.msg_conversion import (doorways_from_msg,
                                                                   pose_to_2d,
                                                                   transform_msg_to_2d)
from active_object_search.planning.low_level.next_best_view import (IMAGE_LOG_FIELDS,
                                                                   ViewModel, best_view,
                                                                   image_log_row,
                                                                   save_view_decision)
from active_object_search.planning.low_level.object_found import (multi_image_found,
                                                                  single_image_found)
from active_object_search.planning.low_level.peek import PeekTask
from active_object_search.planning.low_level.search_maps import border_map, direction_map
from active_object_search.planning.low_level.visibility import transmission_to_points
from active_object_search.planning.low_level.search_object_map import SearchObjectMap
from active_object_search.planning.low_level.seen_maps import PreviousPoses, SeenMaps
from active_object_search.planning.low_level.stuck import StuckWatchdog, move_goal_failed
from active_object_search.planning.low_level.view_value import search_finished

N_OBJECTS = 61
DROP_REASONS = ("nan_pose", "pose_tf", "vision_tf", "vision_malformed", "bad_doorway",
                "bad_map", "bad_transition", "bad_detection", "bad_service_map",
                "bad_task")
_TF_ERRORS = (tf2_ros.LookupException, tf2_ros.ConnectivityException,
              tf2_ros.ExtrapolationException)
R = HighLevelTaskResult


class Preempted(Exception):
    pass


class TaskAborted(Exception):
    """The task cannot be executed; the message is the reason sent back."""


def grid_from_msg(msg: OccupancyGrid, default_frame: str) -> GridMap:
    info = msg.info
    return GridMap.from_flat(msg.data, info.width, info.height, info.resolution,
                             pose_to_2d(info.origin),
                             (msg.header.frame_id or default_frame).lstrip("/"))


class LowLevelPlanner:
    def __init__(self) -> None:
        path = rospy.get_param("~config", config_path("planning.yaml"))
        self.robot_opts, _, self.opts, self.search_opts = load_planning(path)
        self.map_opts = load_mapping(rospy.get_param("~mapping_config",
                                                     config_path("mapping.yaml")))[0]
        self.ranges = DetectionRanges.load(rospy.get_param(
            "~detection_ranges", config_path("detection_ranges.yaml")))
        self.strategy = str(rospy.get_param("~strategy", "informed"))
        if self.strategy not in ("informed", "uninformed"):
            raise ValueError("~strategy: expected informed or uninformed, got %r"
                             % self.strategy)
        self.global_frame = rospy.get_param("~global_frame", "map")
        self.base_frame = rospy.get_param("~robot_base_frame", "base_footprint")
        self.odom_frame = rospy.get_param("~odom_frame", "odom")
        self.tf_timeout = float(rospy.get_param("~tf_timeout", 0.2))
        self.turn_window = float(rospy.get_param("~turn_window", 0.2))
        if not self.turn_window > 0.0:
            raise ValueError("~turn_window must be > 0 s, got %r" % self.turn_window)
        self.debug_dir = str(rospy.get_param("~debug_dir", ""))
        self.debug_count = 0
        if self.debug_dir:
            os.makedirs(self.debug_dir, exist_ok=True)
        self.lock = threading.RLock()
        self.grid: Optional[GridMap] = None
        self.map_seq = 0
        self.doorways: Dict[int, Pose2D] = {}
        self.doorways_seen = False
        self.doorways_at = rospy.Time(0)
        self.transitions: Deque[Tuple[rospy.Time, Pose2D, int]] = collections.deque(
            maxlen=10)
        self.doorway_found_at: Optional[rospy.Time] = None
        self.detections: Deque[Tuple[rospy.Time, HighConfidenceObjects]] = \
            collections.deque(maxlen=20)
        # detections whose camera -> map transform was missing once: tried again without
        # a wait (a transform that never comes must not stall every control tick)
        self.tf_missed: "collections.OrderedDict" = collections.OrderedDict()
        self.visions: Deque[VisionResult] = collections.deque(maxlen=10)
        self.drops = DropCounter("low_level_planner", DROP_REASONS)

        self.tf_buffer = SteadyBuffer(cache_time=rospy.Duration(30.0))
        # recent robot poses (x, y, map frame), for the side of a doorway the robot
        # came from (compute_accessibility's came_from)
        self.trail = collections.deque(maxlen=200)
        self.tf_listener = tf2_ros.TransformListener(self.tf_buffer)
        self.cmd_pub = rospy.Publisher("cmd_vel", Twist, queue_size=1)
        self.explored_pub = rospy.Publisher("exploration_finished", Int16, queue_size=1,
                                            latch=True)
        self.status_pub = rospy.Publisher("~status", String, queue_size=1, latch=True)
        self.move_base = actionlib.SimpleActionClient("move_base", MoveBaseAction)
        rospy.Subscriber("map", OccupancyGrid, self.on_map, queue_size=1)
        rospy.Subscriber("mapping/doorways", PoseArray, self.on_doorways, queue_size=1)
        rospy.Subscriber("mapping/room_transition", RoomTransition, self.on_transition,
                         queue_size=5)
        rospy.Subscriber("mapping/doorway_found", rospy.AnyMsg, self.on_doorway_found,
                         queue_size=5)
        rospy.Subscriber("vision/high_confidence_objects", HighConfidenceObjects,
                         self.on_detections, queue_size=10)
        rospy.Subscriber("vision/result", VisionResult, self.on_vision, queue_size=5)
        self.server = SteadySimpleActionServer("high_level_task", HighLevelTaskAction,
                                                   execute_cb=self.execute,
                                                   auto_start=False)
        self.server.start()
        self._status("idle (strategy %s)" % self.strategy)
        rospy.loginfo("low_level_planner: ready (%s, strategy %s)", path, self.strategy)

    # ------------------------------------------------------------- callbacks
    def on_map(self, msg: OccupancyGrid) -> None:
        try:
            grid = grid_from_msg(msg, self.global_frame)
        except ValueError as err:
            self.drops.drop("bad_map", err)
            return
        with self.lock:
            self.grid = grid
            self.map_seq += 1

    def on_doorways(self, msg: PoseArray) -> None:
        doors, bad = doorways_from_msg(msg)
        if bad:
            self.drops.drop("bad_doorway", "%d doorway poses with NaN/inf" % bad, n=bad)
        with self.lock:
            self.doorways = doors
            self.doorways_seen = True
            self.doorways_at = rospy.Time.now()

    def on_transition(self, msg: RoomTransition) -> None:
        try:
            t = transform_msg_to_2d(msg.old_to_new)
        except ValueError as err:
            self.drops.drop("bad_transition", err)
            return
        with self.lock:
            self.transitions.append((rospy.Time.now(), t, int(msg.new_room)))

    def on_doorway_found(self, _msg) -> None:
        with self.lock:
            self.doorway_found_at = rospy.Time.now()

    def on_detections(self, msg: HighConfidenceObjects) -> None:
        with self.lock:
            self.detections.append((rospy.Time.now(), msg))

    def on_vision(self, msg: VisionResult) -> None:
        with self.lock:
            self.visions.append(msg)

    # --------------------------------------------------------------- helpers
    def _status(self, text: str) -> None:
        self.status_pub.publish(String(data=text))

    def robot_pose(self, stamp=None, frame: Optional[str] = None) -> Optional[Pose2D]:
        if frame is None:
            frame = self.grid.frame_id if self.grid is not None else self.global_frame
        try:
            tf = self.tf_buffer.lookup_transform(frame, self.base_frame,
                                                 stamp or rospy.Time(0),
                                                 rospy.Duration(self.tf_timeout))
        except _TF_ERRORS as err:
            rospy.loginfo_throttle(10.0, "low_level_planner: no robot pose (%s)" % err)
            return None
        try:
            pose = transform_msg_to_2d(tf.transform)
        except ValueError as err:
            self.drops.drop("nan_pose", err)
            return None
        if stamp is None:
            last = self.trail[-1] if self.trail else None
            if last is None or last[2] != frame or \
                    math.hypot(pose.x - last[0], pose.y - last[1]) >= 0.05:
                self.trail.append((pose.x, pose.y, frame))
        return pose

    def came_from(self, pose: Optional[Pose2D], frame: str,
                  distance: float = 0.6) -> Optional[Pose2D]:
        """The latest recorded robot position in ``frame`` at least ``distance`` from
        ``pose``: where the robot came from (None without one)."""
        if pose is None:
            return None
        for x, y, f in reversed(self.trail):
            if f != frame:
                break
            if math.hypot(x - pose.x, y - pose.y) >= distance:
                return Pose2D(x, y, 0.0)
        return None

    def _rate(self) -> rospy.Rate:
        """The control period; reset when sim time jumps back (a looped bag, issue 17's
        clock_jump), which a plain Rate raises as a ROSInterruptException that ended the
        task as preempted."""
        return rospy.Rate(self.opts.control_rate, reset=True)

    def tick(self, rate: rospy.Rate) -> None:
        """One control period on sim time; raises Preempted."""
        if self.server.is_preempt_requested() or rospy.is_shutdown():
            raise Preempted()
        try:
            rate.sleep()
        except rospy.ROSInterruptException:
            raise Preempted()
        if self.server.is_preempt_requested():
            raise Preempted()

    def wait_for(self, what: str, get: Callable[[], object], rate: rospy.Rate):
        """``get()`` until it returns something, at most ``wait_timeout`` of both sim and
        wall time (core.steady_clock.Timeout)."""
        timeout = Timeout(self.opts.wait_timeout, rospy.Time.now().to_sec())
        while True:
            value = get()
            if value is not None:
                return value
            if timeout.expired(rospy.Time.now().to_sec()):
                raise TaskAborted("no %s within %s" % (what, timeout.describe()))
            self.tick(rate)

    def stop_robot(self) -> None:
        self.cmd_pub.publish(Twist())

    def send_goal(self, pose: Pose2D) -> None:
        goal = MoveBaseGoal()
        goal.target_pose.header.frame_id = self.grid.frame_id
        goal.target_pose.header.stamp = rospy.Time.now()
        goal.target_pose.pose.position.x = pose.x
        goal.target_pose.pose.position.y = pose.y
        goal.target_pose.pose.orientation = Quaternion(*quaternion_from_yaw(pose.theta))
        self.move_base.send_goal(goal)

    def move_state(self) -> int:
        return self.move_base.get_state()

    def cancel_move(self) -> None:
        if self.move_state() in (GoalStatus.ACTIVE, GoalStatus.PENDING):
            self.move_base.cancel_goal()

    def found_since(self, start: rospy.Time, target: int) -> Optional[PointStamped]:
        """A high-confidence detection of ``target`` received since ``start``."""
        with self.lock:
            recent = [m for t, m in self.detections if t >= start]
        for msg in recent:
            pos = np.array([[p.x, p.y, p.z] for p in msg.positions]).reshape(-1, 3)
            if len(msg.object_types) != len(msg.confidences) or \
                    len(msg.object_types) != len(pos):
                self.drops.drop("bad_detection", "array lengths differ")
                continue
            i = single_image_found(msg.object_types, msg.confidences, pos, target,
                                   self.opts.high_confidence)
            if i is not None:
                found = self.point_in_map(msg.header, msg.positions[i])
                if found is not None:
                    return found
        return None

    def point_in_map(self, header, point) -> Optional[PointStamped]:
        """``point`` (in ``header.frame_id`` at its stamp) in the map frame; None when the
        transform is not there (counted): the detection stays among the recent ones and
        the next call tries again. (Before, the point was returned in the camera frame, and
        a search reported the object 2.5 m from where it was when map -> camera came 0.66 s
        late: fault_benchmark empty_scan at fae323b.)"""
        out = PointStamped(header=copy.deepcopy(header), point=copy.deepcopy(point))
        frame = self.grid.frame_id if self.grid is not None else self.global_frame
        key = (header.stamp, header.frame_id)
        wait = 0.0 if key in self.tf_missed else self.tf_timeout
        try:
            tf = self.tf_buffer.lookup_transform(frame, header.frame_id, header.stamp,
                                                 rospy.Duration(wait))
        except _TF_ERRORS as err:
            if key not in self.tf_missed:    # counted once per detection
                self.tf_missed[key] = True
                while len(self.tf_missed) > 2 * (self.detections.maxlen or 20):
                    self.tf_missed.popitem(last=False)
                self.drops.drop("vision_tf", "object position not yet in %s (tried again "
                                "without a wait): %s" % (frame, err))
            return None
        self.tf_missed.pop(key, None)
        xyz = apply(transform_to_matrix(tf), np.array([[point.x, point.y, point.z]]))[0]
        out.header.frame_id = frame
        out.point.x, out.point.y, out.point.z = (float(v) for v in xyz)
        return out

    def feedback(self, state: str, start: rospy.Time) -> None:
        self.server.publish_feedback(HighLevelTaskFeedback(
            state=state, elapsed=(rospy.Time.now() - start).to_sec()))
        self._status(state)

    # ----------------------------------------------------------------- tasks
    def execute(self, goal: HighLevelTaskGoal) -> None:
        start = rospy.Time.now()
        result = HighLevelTaskResult()
        names = {0: "MOVE_THROUGH_DOORWAY", 1: "PEEK", 2: "EXPLORE", 3: "SEARCH"}
        name = names.get(goal.type, "type %d" % goal.type)
        rospy.loginfo("low_level_planner: %s (room %d, object %d)", name, goal.target_room,
                      goal.target_obj)
        try:
            handler = {0: self.move_through_doorway, 1: self.peek, 2: self.explore,
                       3: self.search}.get(goal.type)
            if handler is None:
                raise TaskAborted("unknown task type %d (expected 0..3)" % goal.type)
            if goal.target_room < 0:
                raise TaskAborted("unknown room %d" % goal.target_room)
            if goal.type in (1, 3) and not 0 <= goal.target_obj < N_OBJECTS:
                raise TaskAborted("unknown object id %d (expected 0..%d)"
                                  % (goal.target_obj, N_OBJECTS - 1))
            number, text, position = handler(goal, start)
        except Preempted:
            self.cancel_move()
            self.stop_robot()
            self._status("%s preempted" % name)
            self.server.set_preempted(HighLevelTaskResult(result_number=R.ABORTED),
                                      "%s preempted" % name)
            return
        except TaskAborted as err:
            self.cancel_move()
            self.stop_robot()
            if goal.type not in (0, 1, 2, 3):
                self.drops.drop("bad_task", err)
            rospy.logwarn("low_level_planner: %s aborted: %s", name, err)
            self._status("%s aborted: %s" % (name, err))
            result.result_number = R.ABORTED
            self.server.set_succeeded(result, "ABORTED: %s" % err)
            return
        self.cancel_move()
        self.stop_robot()
        result.result_number = number
        if position is not None:
            result.object_position = position
        labels = {R.SUCCEEDED: "SUCCEEDED", R.OBJECT_FOUND: "OBJECT_FOUND",
                  R.NEW_DOORWAY_FOUND: "NEW_DOORWAY_FOUND"}
        self._status("%s: %s %s" % (name, labels.get(number, number), text))
        rospy.loginfo("low_level_planner: %s -> %s %s", name, labels.get(number, number),
                      text)
        self.server.set_succeeded(result, "%s: %s" % (labels.get(number, number), text))

    def _need_map_and_pose(self, rate) -> Pose2D:
        self.wait_for("map on /map", lambda: self.grid, rate)
        return self.wait_for("robot pose (tf %s -> %s)" % (self.global_frame,
                                                          self.base_frame),
                             self.robot_pose, rate)

    # ---- move through doorway (5.7.1, 6.7.1)
    def move_through_doorway(self, goal, start):
        rate = self._rate()
        try:
            door = pose_to_2d(goal.pose)
        except ValueError as err:
            self.drops.drop("nan_pose", "task doorway pose: %s" % err)
            raise TaskAborted("doorway pose unusable: %s" % err)
        self._need_map_and_pose(rate)
        with self.lock:
            doors = dict(self.doorways) if self.doorways_seen else None
        door_id = -1
        if doors is not None:
            found = match_doorway(doors, door, self.opts.doorway_match_distance)
            if found is None:
                raise TaskAborted("unknown doorway: none of the %d doorways in "
                                  "/mapping/doorways lies within %.2f m of the task pose"
                                  % (len(doors), self.opts.doorway_match_distance))
            door_id = found
            door = doors[door_id]
        task = DoorwayTask(door, door_id, self.opts.doorway_goal_distance,
                           self.opts.doorway_shift_step, self.opts.doorway_max_shift)
        failed: list = []
        retries = 0
        sent: Optional[Pose2D] = None
        seq = -1
        switched_at = start
        rematch = False
        watchdog = StuckWatchdog(self.opts.stuck_timeout, rospy.Time.now().to_sec())
        with self.lock:
            self.transitions.clear()
        while True:
            with self.lock:
                switches = list(self.transitions)
                self.transitions.clear()
                doors, doors_at = dict(self.doorways), self.doorways_at
                grid, map_seq = self.grid, self.map_seq
            for at, t, new_room in switches:
                task.room_switched(t)
                failed, sent, switched_at = [], None, at
                self.cancel_move()
                rematch = door_id >= 0     # ids are per room: find it again by pose
                rospy.loginfo("low_level_planner: room switch to %d, doorway followed",
                              new_room)
            # doorway estimates in the current room's frame only (none from before a
            # switch); after a switch the doorway is matched again by its re-expressed pose
            if rematch and doors_at > switched_at:
                found = match_doorway(doors, task.door, self.opts.doorway_match_distance)
                door_id = -1 if found is None else found
                rematch = False
            if door_id >= 0 and door_id in doors and doors_at > switched_at:
                task.update_doorway(doors[door_id])
            now, pose = rospy.Time.now().to_sec(), self.robot_pose()
            watchdog.update(now, pose)
            state = self.move_state()
            stuck = sent is not None and state in (GoalStatus.PENDING, GoalStatus.ACTIVE) \
                and watchdog.stuck(now)
            if stuck:
                # no motion for stuck_timeout (6.7.3's trigger, as in EXPLORE and SEARCH):
                # the goal counts as failed, whatever move_base still says of it
                self.cancel_move()
                watchdog.reset(now, pose)
                state = GoalStatus.ABORTED
            if sent is not None and state == GoalStatus.SUCCEEDED:
                if task.goal_reached() == DoorwayState.FINISHED:
                    return R.SUCCEEDED, "through doorway %d%s" % (
                        door_id, "" if task.switched else " (no room switch seen)"), None
                sent = None
            elif sent is not None and move_goal_failed(state):
                text = ("no motion for %.0f s" % self.opts.stuck_timeout) if stuck else \
                    self.move_base.get_goal_status_text()
                if retries >= self.opts.move_retries:
                    raise TaskAborted("move_base aborted the %s goal: %s"
                                      % (task.state.value, text))
                retries += 1
                failed.append(sent)
                sent = None
            if map_seq != seq or sent is None:
                seq = map_seq
                strict, lenient = self._goal_tests(grid, failed)
                # behind the doorway the map may still be unknown: then a goal off the
                # obstacles in unknown space is the best there is (move_base decides)
                target = task.goal(strict) or task.goal(lenient)
                if target is None and pose is not None and task.skip_approach(pose):
                    # no approach goal left, and the robot stands in front of the
                    # doorway closer than it: on to the goal behind it
                    rospy.loginfo("low_level_planner: doorway %d: no accessible approach "
                                  "goal, the robot stands %.2f m in front of it: on to "
                                  "the goal behind it", door_id,
                                  math.hypot(pose.x - task.door.x, pose.y - task.door.y))
                    target = task.goal(strict) or task.goal(lenient)
                if target is None:
                    acc = compute_accessibility(grid, Pose2D(), self.robot_opts.radius
                                                + self.opts.clearance)
                    raise TaskAborted("no accessible goal near doorway %d (%s): %s" % (
                        door_id, task.state.value,
                        no_goal_report(task, grid, acc.dilated_occupied, failed,
                                       0.5 * self.opts.doorway_shift_step)))
                if sent is None or goal_changed(sent, target, 0.1, 0.2):
                    if sent is None:
                        watchdog.reset(now, pose)
                    self.send_goal(target)
                    sent = target
            self.feedback("MOVE_THROUGH_DOORWAY %s" % task.state.value, start)
            self.tick(rate)

    def _goal_tests(self, grid: GridMap, failed):
        """(strict, lenient) goal tests: strict = a not-forbidden cell, lenient = no
        obstacle within the accessibility radius (unknown cells allowed); both reject
        goals next to failed ones."""
        acc = compute_accessibility(grid, Pose2D(), self.robot_opts.radius
                                    + self.opts.clearance)
        nf, blocked = acc.not_forbidden, acc.dilated_occupied

        def test(image, want):
            def ok(p: Pose2D) -> bool:
                if any(math.hypot(p.x - f.x, p.y - f.y) < 0.5 * self.opts.doorway_shift_step
                       for f in failed):
                    return False
                rc = grid.world_to_cell(np.array([[p.x, p.y]]))[0]
                return bool(grid.inside(rc.reshape(1, 2))[0] and image[rc[0], rc[1]] == want)
            return ok
        return test(nf, 1), test(blocked, 0)

    # ---- peek (5.7.2, 6.7.2)
    def peek(self, goal, start):
        rate = self._rate()
        # the turn is tracked in the odometry frame: smooth, no SLAM corrections
        odom_pose = lambda: self.robot_pose(frame=self.odom_frame)  # noqa: E731
        pose = self.wait_for("robot pose (tf %s -> %s)" % (self.odom_frame,
                                                          self.base_frame), odom_pose, rate)
        task = PeekTask(pose.theta, math.radians(self.opts.peek_angle_deg),
                        self.opts.peek_angular_velocity)
        while True:
            found = self.found_since(start, goal.target_obj)
            if found is not None:
                return R.OBJECT_FOUND, "high-confidence detection", found
            pose = odom_pose()
            if pose is None:
                self.stop_robot()
            else:
                w = task.command(pose.theta)
                if w is None:
                    return R.SUCCEEDED, "turned -%g/+%g deg" % (
                        self.opts.peek_angle_deg, self.opts.peek_angle_deg), None
                cmd = Twist()
                cmd.angular.z = w
                self.cmd_pub.publish(cmd)
            self.feedback("PEEK phase %d" % task.phase, start)
            self.tick(rate)

    # ---- explore (5.7.3, 6.7.3)
    def _blocked_doorways(self):
        with self.lock:
            return list(self.doorways.values()) if self.strategy == "informed" else []

    def explore(self, goal, start):
        rate = self._rate()
        self._need_map_and_pose(rate)
        radius = self.robot_opts.radius + self.opts.clearance
        excluded: list = []
        sent = None
        seq = -1
        failures = 0
        watchdog = StuckWatchdog(self.opts.stuck_timeout, rospy.Time.now().to_sec())
        while True:
            found = self.found_since(start, goal.target_obj)
            if found is not None:
                return R.OBJECT_FOUND, "high-confidence detection", found
            with self.lock:
                new_door = self.doorway_found_at is not None and \
                    self.doorway_found_at >= start
                grid, map_seq = self.grid, self.map_seq
            if new_door:
                return R.NEW_DOORWAY_FOUND, "", None
            pose = self.robot_pose()
            if pose is None:
                self.tick(rate)
                continue
            now = rospy.Time.now()
            watchdog.update(now.to_sec(), pose)
            replan = sent is None or map_seq != seq
            state = self.move_state()
            if sent is not None and state == GoalStatus.SUCCEEDED:
                sent, replan, failures = None, True, 0
            elif sent is not None and move_goal_failed(state):
                failures += 1
                excluded.append((sent.x, sent.y))
                rospy.loginfo("low_level_planner: exploration goal failed (%s)",
                              self.move_base.get_goal_status_text())
                if failures > 5 * max(1, self.opts.move_retries):
                    raise TaskAborted("move_base aborted %d exploration goals in a row: %s"
                                      % (failures, self.move_base.get_goal_status_text()))
                sent, replan = None, True
            elif sent is not None and watchdog.stuck(now.to_sec()):
                excluded.append((sent.x, sent.y))
                watchdog.reset(now.to_sec(), pose)
                sent, replan = None, True
            if replan:
                seq = map_seq
                acc = compute_accessibility(grid, pose, radius, self._blocked_doorways(),
                                            self.opts.door_block_half_width,
                                            came_from=self.came_from(pose, grid.frame_id))
                target = exploration_goal(
                    grid, acc, pose, robot_radius=self.robot_opts.radius,
                    goal_distance=self.opts.frontier_goal_distance,
                    border_band=self.robot_opts.radius,
                    border_penalty=self.opts.border_penalty,
                    min_cells=self.opts.min_frontier_cells, excluded=excluded,
                    excluded_radius=self.opts.failed_goal_radius, keep=sent,
                    keep_margin=self.opts.goal_change_distance)
                if target is None:
                    if sent is not None:
                        self.cancel_move()
                    self.explored_pub.publish(Int16(data=goal.target_room))
                    return R.SUCCEEDED, "no frontier left", None
                if sent is None or goal_changed(sent, target.pose,
                                                self.opts.goal_change_distance, math.pi):
                    self.send_goal(target.pose)
                    sent = target.pose
            self.feedback("EXPLORE", start)
            self.tick(rate)

    # ---- search (5.7.4, 6.7.4)
    def _view_model(self, target: int) -> ViewModel:
        r, s = self.robot_opts, self.search_opts
        # figure 5.19's kernel cut to the searched class' detection range
        full, top = kernel_ranges(self.ranges.of(target), s.kernel_full_range,
                                  r.camera_max_range)
        view, behind = coverage_range(self.ranges.of(target), s.seen_range,
                                      r.camera_max_range)
        return ViewModel(sectors=s.sectors, sample_spacing=s.sample_spacing,
                         half_fov=math.radians(r.camera_hfov_deg) / 2.0,
                         min_range=r.camera_min_range, full_range=full,
                         max_range=top, edge=math.radians(s.kernel_edge_deg),
                         seen_range=view, behind=behind,
                         visibility_sigma=math.radians(s.visibility_sigma_deg),
                         v_b=s.v_b, omega=s.omega, v=s.v, t_const=s.t_const,
                         occlusion=s.occlusion, camera_height=r.camera_height,
                         voxel=self.map_opts.resolution_3d,
                         transmission=s.occlusion_transmission)

    def _service_map(self, target: int, room: int) -> prob2d.ProbabilityGrid3D:
        from active_object_search.srv import ObjectProbabilityMap, ObjectProbabilityMapRequest
        proxy = rospy.ServiceProxy("mapping/object_probability_map", ObjectProbabilityMap)
        resp = proxy(ObjectProbabilityMapRequest(room_id=-1, object_id=target))
        if not resp.ok:
            raise TaskAborted("object_probability_map refused: %s" % resp.message)
        if resp.frame_id and self.grid is not None and \
                resp.frame_id.lstrip("/") != self.grid.frame_id:
            raise TaskAborted("object_probability_map in frame %r, map in %r"
                              % (resp.frame_id, self.grid.frame_id))
        try:
            return prob2d.ProbabilityGrid3D(
                resp.resolution, np.array([resp.origin.x, resp.origin.y, resp.origin.z]),
                (resp.size_x, resp.size_y, resp.size_z), resp.data)
        except ValueError as err:
            self.drops.drop("bad_service_map", err)
            raise TaskAborted(str(err))

    def _turn_rate(self, frame: str, stamp: rospy.Time) -> float:
        """The robot's turn rate [rad/s] at ``stamp``: the yaw change in ``frame`` over
        the vision gate's window before it (NaN without both poses)."""
        window = rospy.Duration(self.turn_window)
        if stamp.to_sec() <= window.to_sec():
            return math.nan
        now, before = self.robot_pose(stamp, frame), self.robot_pose(stamp - window, frame)
        if now is None or before is None:
            return math.nan
        return wrap_angle(now.theta - before.theta) / window.to_sec()

    def _integrate_vision(self, msg: VisionResult, target: int, own: SearchObjectMap,
                          seen: SeenMaps, prev: PreviousPoses) -> Optional[rospy.Time]:
        stamp = msg.camera_pose_stamp if msg.camera_pose_stamp != rospy.Time(0) \
            else msg.header.stamp
        try:
            tf = self.tf_buffer.lookup_transform(self.grid.frame_id, msg.header.frame_id,
                                                 stamp, rospy.Duration(self.tf_timeout))
        except _TF_ERRORS as err:
            self.drops.drop("vision_tf", err)
            return None
        pose = self.robot_pose(stamp)
        if pose is None:
            self.drops.drop("vision_tf", "no robot pose at the image stamp")
            return None
        n = len(msg.samples)
        probs = np.array([s.probabilities[target] if len(s.probabilities) == N_OBJECTS
                          else np.nan for s in msg.samples], dtype=float)
        if n and np.isnan(probs).all():
            self.drops.drop("vision_malformed", "samples without %d probabilities"
                            % N_OBJECTS)
            return None
        pts = np.array([[s.position.x, s.position.y, s.position.z] for s in msg.samples],
                       dtype=float).reshape(-1, 3)
        # range weight of each sample: its distance from the camera (the message frame),
        # times the share of the detection rate the image's motion blur leaves
        turn = self._turn_rate(msg.odom_frame or self.odom_frame, stamp)
        weights = self.ranges.weight(target, np.linalg.norm(pts, axis=1)) * \
            self.ranges.blur(turn)
        matrix = transform_to_matrix(tf)
        pts = apply(matrix, pts) if n else pts
        if n and self.search_opts.occlusion:
            # a miss says as much as the view shows of an object there: the line of
            # sight over the surfaces seen so far, the model the view value expects with
            voxel = self.map_opts.resolution_3d
            shown = transmission_to_points(
                prob2d.surface_levels(own, self.grid), self.grid, matrix[:3, 3], pts,
                voxel, 0.5 * voxel, self.search_opts.occlusion_transmission)
            weights = weights * np.where(np.isfinite(shown), shown, 1.0)
        # the camera position: the voxels its rays pass through are free (the line of sight)
        bad = own.integrate(pts, probs, weights, origin=matrix[:3, 3])
        if bad:
            self.drops.drop("vision_malformed", "%d NaN samples" % bad, n=bad)
        if self.debug_dir:
            self._log_image(image_log_row(stamp.to_sec(), pose, pts, probs, weights,
                                          own.most_likely(), turn))
        seen.add_view(pose.x, pose.y, pose.theta)
        prev.add(pose.x, pose.y, pose.theta)
        return stamp

    def search(self, goal, start):
        rate = self._rate()
        s = self.search_opts
        target = goal.target_obj
        self._need_map_and_pose(rate)
        grid3 = None
        if self.strategy == "informed":
            def fetch():
                try:
                    return self._service_map(target, goal.target_room)
                except rospy.ServiceException as err:
                    rospy.loginfo_throttle(5.0, "low_level_planner: waiting for "
                                           "object_probability_map (%s)" % err)
                    return None
            grid3 = self.wait_for("object_probability_map service", fetch, rate)
        # when a voxel is searched: listing 6.23's update count, or the class' miss
        # probability (docs/low_level_planner.md, "When is a surface searched")
        det_rate = self.ranges.rate(target) if s.exhaustion == "miss_probability" \
            else None
        own = SearchObjectMap(self.map_opts.resolution_3d, self.map_opts.object_prior,
                              self.map_opts.v_hit, self.map_opts.v_miss,
                              detection_rate=det_rate,
                              miss_probability=s.exhausted_miss_probability,
                              direction_sectors=s.sectors,
                              direction_miss=s.direction_miss)
        model = self._view_model(target)
        seen = SeenMaps(self.grid, s.sectors, model.seen_range,
                        math.radians(self.robot_opts.camera_hfov_deg) / 2.0)
        prev = PreviousPoses(s.sectors)
        radius = self.robot_opts.radius + self.opts.clearance
        with self.lock:
            self.visions.clear()
        sent = None
        reached_at = None
        failures, calcs = 0, 0
        watchdog = StuckWatchdog(self.opts.stuck_timeout, rospy.Time.now().to_sec())
        need_pose = True
        view_wait = 2.0 / self.robot_opts.camera_rate * 5
        # a second look at a suspected voxel (docs/low_level_planner.md, "Confirming a
        # detection") and the voxels looked at
        second, looked = None, []
        view_turning = False
        half_fov = math.radians(self.robot_opts.camera_hfov_deg) / 2.0
        while True:
            found = self.found_since(start, target)
            if found is not None:
                return R.OBJECT_FOUND, "high-confidence detection", found
            with self.lock:
                visions = list(self.visions)
                self.visions.clear()
                grid = self.grid
            seen.set_grid(grid)
            for msg in visions:
                stamp = self._integrate_vision(msg, target, own, seen, prev)
                if stamp is not None and reached_at is not None and stamp >= reached_at:
                    need_pose, reached_at = True, None
                if stamp is not None and second is not None:
                    second.image(stamp.to_sec())
            pos = multi_image_found(own, s.found_threshold, s.found_min_detection)
            if pos is not None:
                out = PointStamped()
                out.header.frame_id = grid.frame_id
                out.header.stamp = rospy.Time.now()
                out.point.x, out.point.y, out.point.z = (float(v) for v in pos)
                return R.OBJECT_FOUND, "multi-image object map above %.2f" % \
                    s.found_threshold, out
            pose = self.robot_pose()
            now = rospy.Time.now()
            watchdog.update(now.to_sec(), pose)
            if second is None and s.confirm_probability > 0.0 and pose is not None:
                suspect = suspect_voxel(own, s.confirm_probability, looked,
                                        s.found_min_detection, s.confirm_cover)
                if suspect is not None:
                    voxel, voxel_p = suspect
                    looked.append(tuple(float(c) for c in voxel))
                    if sent is not None:
                        self.cancel_move()
                        sent = None
                    reached_at, need_pose = None, False
                    look_target = (float(voxel[0]), float(voxel[1]))
                    spot = self._approach_spot(grid, pose, radius, look_target, model) \
                        if s.confirm_approach else None
                    if spot is not None:
                        self.send_goal(Pose2D(float(spot[0]), float(spot[1]), math.atan2(
                            look_target[1] - spot[1], look_target[0] - spot[0])))
                    second = SecondLook(
                        look_target, now.to_sec(), spot is not None,
                        step=math.radians(s.confirm_step_deg), images=s.confirm_images,
                        half_fov=half_fov, turn_rate=s.confirm_turn_rate,
                        turn_timeout=2.0 * view_wait, image_timeout=2.0 * view_wait,
                        approach_timeout=s.confirm_approach_timeout)
                    rospy.loginfo("low_level_planner: second look at (%.2f, %.2f, %.2f), "
                                  "P %.2f%s" % (voxel[0], voxel[1], voxel[2], voxel_p,
                                               "" if spot is None else
                                               ", from (%.2f, %.2f)" % tuple(spot)))
            if second is not None:
                act, w = second.update(now.to_sec(), pose, self.move_state() in (
                    GoalStatus.ACTIVE, GoalStatus.PENDING))
                if act == "cancel":
                    self.cancel_move()
                    act, w = second.update(now.to_sec(), pose)
                if act == "done":
                    second, need_pose = None, True
                elif act == "turn":
                    cmd = Twist()
                    cmd.angular.z = w
                    self.cmd_pub.publish(cmd)
                elif act == "stop":
                    self.stop_robot()
                self.feedback("SEARCH (%s, %d views, %d voxels)" % (
                    "to a second look" if act == "drive" else "second look",
                    len(prev.poses), len(own.keys)), start)
                self.tick(rate)
                continue
            state = self.move_state()
            if sent is not None and state == GoalStatus.SUCCEEDED and reached_at is None:
                # the goal's own block and sector: the robot may stop inside the goal
                # tolerance but in the next block, and the pose must not come back
                prev.add(sent.x, sent.y, sent.theta)
                reached_at, sent, failures = now, None, 0
            elif sent is not None and move_goal_failed(state):
                failures += 1
                prev.add(sent.x, sent.y, sent.theta)      # never choose it again
                if failures > 5 * max(1, self.opts.move_retries):
                    raise TaskAborted("move_base aborted %d view poses in a row: %s"
                                      % (failures, self.move_base.get_goal_status_text()))
                sent, need_pose = None, True
            elif sent is not None and watchdog.stuck(now.to_sec()):
                prev.add(sent.x, sent.y, sent.theta)
                sent, need_pose = None, True
            if reached_at is not None and (now - reached_at).to_sec() > view_wait:
                # no image came from the view pose (the vision gate lets none through
                # while standing): count the pose as viewed and go on
                rp = pose or Pose2D()
                prev.add(rp.x, rp.y, rp.theta)
                need_pose, reached_at = True, None
            if s.view_turn_rate > 0.0:
                # at the view pose, turn on slowly until its image came: the gate passes
                # one after 0.1 rad, sharper than those of the turn there (docs/
                # low_level_planner.md, "Blurred images miss less")
                if reached_at is not None:
                    cmd = Twist()
                    cmd.angular.z = s.view_turn_rate
                    self.cmd_pub.publish(cmd)
                    view_turning = True
                elif view_turning:
                    self.stop_robot()
                    view_turning = False
            if need_pose and pose is not None and sent is None and reached_at is None:
                need_pose = False
                if grid3 is not None and calcs % s.service_every == 0 and calcs > 0:
                    try:
                        grid3 = self._service_map(target, goal.target_room)
                    except (rospy.ServiceException, TaskAborted) as err:
                        rospy.logwarn_throttle(10.0, "low_level_planner: keeping the last "
                                               "object_probability_map (%s)" % err)
                calcs += 1
                best = self._next_view(grid, pose, radius, grid3, own, seen, prev, model)
                if best.pose is None or search_finished(best.p_find_left, best.coverage):
                    # the border is fully viewed: surfaces no view has shown yet (hidden
                    # behind others) may still be seen from poses that add no coverage
                    # (docs/low_level_planner.md, "What hides a surface")
                    residual = None
                    if s.residual_p_min > 0.0:
                        residual = self._next_view(grid, pose, radius, grid3, own, seen,
                                                   prev, model, require_coverage=False)
                    if residual is None or residual.pose is None or \
                            residual.p_find < s.residual_p_min:
                        return R.SUCCEEDED, "room searched (P*=%.3g, B*=%.3g, %d views)" % (
                            best.p_find_left, best.coverage, len(prev.poses)), None
                    rospy.loginfo("low_level_planner: border fully viewed, residual view "
                                  "P(o|p)=%.3g (%d views)" % (residual.p_find,
                                                               len(prev.poses)))
                    best = residual
                self.send_goal(best.pose)
                sent = best.pose
                watchdog.reset(now.to_sec(), pose)
            self.feedback("SEARCH (%d views, %d voxels)" % (len(prev.poses), len(own.keys)),
                          start)
            self.tick(rate)

    def _approach_spot(self, grid, pose, radius, target, model):
        """Where to drive for a second look at ``target`` (x, y), or None to look from
        here (docs/low_level_planner.md, "Confirming a detection")."""
        acc = compute_accessibility(grid, pose, radius, self._blocked_doorways(),
                                    self.opts.door_block_half_width,
                                    came_from=self.came_from(pose, grid.frame_id))
        if acc.start_cell is None:
            return None
        dist = path_distances(acc.accessible, acc.start_cell, grid.resolution)
        return approach_point(grid, acc.accessible, dist, (pose.x, pose.y), target,
                              model.full_range, model.min_range)

    def _next_view(self, grid, pose, radius, grid3, own, seen, prev, model,
                   require_coverage=True):
        s = self.search_opts
        acc = compute_accessibility(grid, pose, radius, self._blocked_doorways(),
                                    self.opts.door_block_half_width,
                                    came_from=self.came_from(pose, grid.frame_id))
        border = border_map(acc.accessible, s.border_dilation, grid.resolution)
        direction = direction_map(acc.accessible, s.border_dilation, grid.resolution,
                                  grid.origin.theta)
        interest = seen.not_fully_viewed(border, direction, s.border_seen_threshold,
                                         model.behind)
        # nothing above the camera's upper view edge at the class' farthest detection
        # range can be searched (docs/low_level_planner.md, "What a view can show")
        max_z = prob2d.visible_height(self.robot_opts.camera_height,
                                      self.robot_opts.camera_max_tilt_deg, model.max_range)
        camera_h = self.robot_opts.camera_height
        levels = prob2d.surface_levels(own, grid) if s.occlusion else None
        if grid3 is not None:
            prob, target_z = prob2d.informed_probability(
                grid3, own, s.update_count_threshold, grid, max_z=max_z,
                default_height=camera_h)
        else:
            # surfaces above the floor (voxel centres above the ground margin + half a
            # voxel) count as occupied too: table tops the LIDAR slice misses
            prob = prob2d.uniform_probability(
                grid, own, s.uniform_probability,
                s.update_count_threshold,
                min_z=self.map_opts.ground_margin + 0.5 * self.map_opts.resolution_3d,
                max_z=max_z)
            # an occupied cell's object lies on its seen surface; unseen: camera height
            top = prob2d.surface_top(own, grid) if s.occlusion else None
            target_z = None if top is None else np.where(top > 0.0, top, camera_h)
        if acc.start_cell is None:
            dist = np.full(grid.shape, np.inf)
        else:
            dist = path_distances(acc.accessible, acc.start_cell, grid.resolution)
        step = max(1, int(round(s.sample_spacing / grid.resolution)))
        visited = prev.visited(grid, step)
        best = best_view(grid, acc.accessible, prob, direction, interest, visited, dist,
                         pose, model, levels=levels, target_height=target_z,
                         require_coverage=require_coverage)
        if self.debug_dir:
            self._dump_view(grid, acc.accessible, prob, interest, visited, pose, best,
                            levels, target_z)
        return best

    def _log_image(self, row) -> None:
        """~debug_dir: one row per integrated search image in images.csv."""
        path = os.path.join(self.debug_dir, "images.csv")
        try:
            new = not os.path.exists(path)
            with open(path, "a", newline="") as f:
                writer = csv.DictWriter(f, fieldnames=IMAGE_LOG_FIELDS)
                if new:
                    writer.writeheader()
                writer.writerow(row)
        except OSError as err:
            self.drops.drop("debug_dump", err)

    def _dump_view(self, grid, accessible, prob, interest, visited, pose, best,
                   levels=None, target_z=None) -> None:
        """~debug_dir: one npz per view-pose decision (docs/low_level_planner.md)."""
        self.debug_count += 1
        path = os.path.join(self.debug_dir, "view_%04d.npz" % self.debug_count)
        try:
            save_view_decision(path, grid, accessible, prob, interest, visited, pose, best,
                               rospy.Time.now().to_sec(), levels, target_z)
        except OSError as err:
            self.drops.drop("debug_dump", err)


def main() -> None:
    rospy.init_node("low_level_planner")
    try:
        LowLevelPlanner()
    except ValueError as err:
        rospy.logfatal("low_level_planner: %s" % err)
        raise SystemExit(1)
    rospy.spin()
