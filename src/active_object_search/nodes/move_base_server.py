"""move_base-compatible navigation server (thin ROS adapter of navigation.navigator).

Offers ``move_base_msgs/MoveBaseAction`` on ``move_base`` with move_base's contract (empty
result; the outcome is the goal status and its text; feedback carries the current pose;
preemption and cancel stop the robot), ``move_base_simple/goal``, ``~make_plan``
(nav_msgs/GetPlan) and the global plan on ``~plan``. Inputs: ``/map`` (latched; may grow
or move its origin or frame: the active goal is re-planned), ``/scan_costmap`` (falling
back to ``/scan`` when it is silent) for the obstacle layer and the path check, tf
``<map frame> -> base_footprint`` for the pose. Output: ``/cmd_vel``. Runs on sim time.
"""
from __future__ import annotations

import collections
import math
import os
import threading
from typing import Optional

import actionlib
import numpy as np
import rospy
import tf2_ros
from geometry_msgs.msg import PoseStamped, Quaternion, Twist
from move_base_msgs.msg import (MoveBaseAction, MoveBaseActionGoal, MoveBaseFeedback,
                                MoveBaseResult)
from nav_msgs.msg import OccupancyGrid, Path
from nav_msgs.srv import GetPlan, GetPlanResponse
from sensor_msgs.msg import LaserScan
from std_msgs.msg import String

from active_object_search import config_path
from active_object_search.core.geometry import (Pose2D, compose, quaternion_from_yaw,
                                                yaw_from_quaternion)
from active_object_search.core.params import ParameterError, from_dict, load_yaml
from active_object_search.navigation.grid import GridMap
from active_object_search.navigation.navigator import (NavigationOptions, Navigator,
                                                       Outcome, merge_overrides)
from active_object_search.navigation.scan import camera_beams, scan_endpoints
from active_object_search.nodes.diagnostics import DropCounter
from active_object_search.nodes.steady_tf import SteadyBuffer
from active_object_search.nodes.steady_actionlib import SteadySimpleActionServer

_FLAT_SKIP = {"config", "global_frame", "robot_base_frame", "transform_tolerance", "trace",
              "debug_dir"}


def pose_msg_to_2d(pose) -> Pose2D:
    q = pose.orientation
    if not all(math.isfinite(v) for v in (pose.position.x, pose.position.y, q.x, q.y, q.z,
                                          q.w)):
        raise ValueError("pose has NaN/inf values")
    if abs(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w - 1.0) > 1e-2:
        raise ValueError("orientation is not a unit quaternion (%.3f %.3f %.3f %.3f)"
                         % (q.x, q.y, q.z, q.w))
    return Pose2D(pose.position.x, pose.position.y, yaw_from_quaternion(q.x, q.y, q.z, q.w))


def transform_to_2d(tf) -> Pose2D:
    t, q = tf.transform.translation, tf.transform.rotation
    return Pose2D(t.x, t.y, yaw_from_quaternion(q.x, q.y, q.z, q.w))


def pose_stamped(p: Pose2D, frame: str, stamp) -> PoseStamped:
    msg = PoseStamped()
    msg.header.frame_id = frame
    msg.header.stamp = stamp
    msg.pose.position.x, msg.pose.position.y = p.x, p.y
    msg.pose.orientation = Quaternion(*quaternion_from_yaw(p.theta))
    return msg


def costmap_scans_alive(now: float, last_costmap: Optional[float],
                        lidar_back: Optional[float], scan_timeout: float) -> bool:
    """Whether /scan_costmap is still coming, so a /scan alone is not the LIDAR's
    obstacles and the camera's marks stand: a /scan_costmap within 2 scan_timeout, counted
    from its last message or from the first /scan after a LIDAR gap, whichever is later
    (scan_costmap relays /scan, so it had nothing to send while the LIDAR was silent;
    before, the first /scan after a silence cleared every camera mark though its
    /scan_costmap came right after it). False before the first /scan_costmap."""
    if last_costmap is None:
        return False
    since = last_costmap if lidar_back is None else max(last_costmap, lidar_back)
    return now - since < 2.0 * scan_timeout


class MoveBaseServer:
    def __init__(self) -> None:
        path = rospy.get_param("~config", config_path("navigation.yaml"))
        private = {}
        for key in rospy.get_param_names():
            prefix = rospy.get_name() + "/"
            if key.startswith(prefix) and "/" not in key[len(prefix):]:
                name = key[len(prefix):]
                if name not in _FLAT_SKIP:
                    private[name] = rospy.get_param(key)
        self.options: NavigationOptions = from_dict(
            NavigationOptions, merge_overrides(load_yaml(path), private))
        self.global_frame = rospy.get_param("~global_frame", "map")
        self.base_frame = rospy.get_param("~robot_base_frame", "base_footprint")
        self.transform_tolerance = float(rospy.get_param("~transform_tolerance", 0.5))
        self.nav = Navigator(self.options)
        self.lock = threading.RLock()
        self.map_frame = self.global_frame
        self.goal_msg: Optional[PoseStamped] = None
        self.drops = DropCounter("move_base_server", ("scan_tf", "scan_nan_beams",
                                                      "scan_empty", "pose_tf", "bad_goal",
                                                      "bad_map", "scan_unpaired"))
        self.raw_scans = collections.OrderedDict()   # stamp -> /scan message
        self.pending_costmap = {}                     # stamp -> unpaired /scan_costmap
        self.last_costmap_scan = rospy.Time(0)
        self.last_raw_scan: Optional[rospy.Time] = None
        self.lidar_back: Optional[rospy.Time] = None   # the first /scan after a LIDAR gap
        self.idle_zero_ticks = 0
        self.no_pose_since: Optional[rospy.Time] = None
        self.last_plan_count = -1

        self.tf_buffer = SteadyBuffer(cache_time=rospy.Duration(30.0))
        self.tf_listener = tf2_ros.TransformListener(self.tf_buffer)
        self.cmd_pub = rospy.Publisher("cmd_vel", Twist, queue_size=1)
        self.plan_pub = rospy.Publisher("~plan", Path, queue_size=1, latch=True)
        self.status_pub = rospy.Publisher("~nav_status", String, queue_size=1, latch=True)
        self.costmap_pub = rospy.Publisher("~costmap", OccupancyGrid, queue_size=1)
        self.last_costmap_pub = rospy.Time(0)
        self.last_state = ""
        self.trace = bool(rospy.get_param("~trace", False))
        # ~debug_dir: one npz per recovery start (map, obstacle layers, pose, goal, why)
        self.debug_dir = str(rospy.get_param("~debug_dir", ""))
        self.dumps = 0
        if self.debug_dir:
            os.makedirs(self.debug_dir, exist_ok=True)
            self.nav.on_recovery = self._dump_recovery
        self.goal_pub = rospy.Publisher("move_base/goal", MoveBaseActionGoal, queue_size=1)

        self.server = SteadySimpleActionServer("move_base", MoveBaseAction,
                                                   auto_start=False)
        self.server.register_goal_callback(self.on_goal)
        self.server.register_preempt_callback(self.on_preempt)
        rospy.Subscriber("map", OccupancyGrid, self.on_map, queue_size=1)
        rospy.Subscriber("scan_costmap", LaserScan, self.on_scan, callback_args=True,
                         queue_size=1)
        rospy.Subscriber("scan", LaserScan, self.on_scan, callback_args=False, queue_size=5)
        rospy.Subscriber("move_base_simple/goal", PoseStamped, self.on_simple_goal,
                         queue_size=1)
        rospy.Service("~make_plan", GetPlan, self.on_make_plan)
        self.server.start()
        period = 1.0 / self.options.server.controller_frequency
        # reset: a sim clock that jumps back (a looped bag, issue 17's clock_jump) would
        # otherwise end the timer's thread, and with it all control
        self.timer = rospy.Timer(rospy.Duration(period), self.on_timer, reset=True)
        rospy.loginfo("move_base_server: ready (%s, max_vel_x %.2f m/s, max_vel_theta "
                      "%.2f rad/s)", path, self.options.controller.max_vel_x,
                      self.options.controller.max_vel_theta)

    # --------------------------------------------------------------- helpers
    def _dump_recovery(self, pose: Pose2D, why: str, behaviour: str) -> None:
        """~debug_dir: what the navigator saw when a recovery started (tracing a goal
        that fails; read with numpy.load)."""
        cm, goal = self.nav.costmap, self.nav.goal
        if cm is None:
            return
        self.dumps += 1
        path = os.path.join(self.debug_dir, "recovery_%04d.npz" % self.dumps)
        o = cm.grid.origin
        try:
            np.savez_compressed(
                path, map=cm.grid.data.astype(np.int8), resolution=cm.grid.resolution,
                origin=np.array([o.x, o.y, o.theta]), lidar=cm.obstacles.lidar,
                camera=cm.obstacles.camera, pose=np.array([pose.x, pose.y, pose.theta]),
                goal=np.array([goal.x, goal.y, goal.theta]) if goal is not None
                else np.full(3, np.nan),
                plan=self.nav.plan if self.nav.plan is not None else np.zeros((0, 2)),
                time=rospy.Time.now().to_sec(), why=why, behaviour=behaviour)
        except OSError as err:
            rospy.logwarn_throttle(10.0, "move_base_server: cannot write %s: %s", path, err)

    def _lookup(self, target: str, source: str, stamp, timeout: float = 0.1) -> Pose2D:
        tf = self.tf_buffer.lookup_transform(target, source, stamp, rospy.Duration(timeout))
        return transform_to_2d(tf)

    def robot_pose(self) -> Optional[Pose2D]:
        try:
            tf = self.tf_buffer.lookup_transform(self.map_frame, self.base_frame,
                                                 rospy.Time(0), rospy.Duration(0.05))
        except (tf2_ros.LookupException, tf2_ros.ConnectivityException,
                tf2_ros.ExtrapolationException) as err:
            self.drops.drop("pose_tf", "no robot pose %s -> %s (%s)"
                            % (self.map_frame, self.base_frame, err))
            return None
        age = (rospy.Time.now() - tf.header.stamp).to_sec()
        if age > self.transform_tolerance and tf.header.stamp != rospy.Time(0):
            self.drops.drop("pose_tf", "robot pose is %.2f s old (transform_tolerance "
                            "%.2f)" % (age, self.transform_tolerance))
            return None
        return transform_to_2d(tf)

    def goal_in_map(self, msg: PoseStamped) -> Pose2D:
        """The goal in the map frame; ValueError/tf errors when it cannot be."""
        goal = pose_msg_to_2d(msg.pose)
        frame = msg.header.frame_id or self.map_frame
        if frame.lstrip("/") == self.map_frame.lstrip("/"):
            return goal
        stamp = msg.header.stamp
        try:
            tf = self._lookup(self.map_frame, frame, stamp, 0.2)
        except tf2_ros.ExtrapolationException:
            tf = self._lookup(self.map_frame, frame, rospy.Time(0), 0.2)
        return compose(tf, goal)

    def publish_cmd(self, v: float, w: float) -> None:
        t = Twist()
        t.linear.x, t.angular.z = v, w
        self.cmd_pub.publish(t)

    def publish_plan(self) -> None:
        if self.nav.plan is None:
            poses = np.zeros((0, 3))
        else:
            yaw = self.nav.follower.goal_yaw
            poses = self.nav.dense_plan(self.nav.plan, yaw)
        self.plan_pub.publish(self.path_msg(poses))

    def path_msg(self, poses: np.ndarray) -> Path:
        msg = Path()
        msg.header.frame_id = self.map_frame
        msg.header.stamp = rospy.Time.now()
        msg.poses = [pose_stamped(Pose2D(*p), self.map_frame, msg.header.stamp)
                     for p in poses]
        return msg

    def _status(self, text: str) -> None:
        self.status_pub.publish(String(data="%s; drops %s" % (text, self.drops.totals())))

    # ------------------------------------------------------------- callbacks
    def on_map(self, msg: OccupancyGrid) -> None:
        info = msg.info
        try:
            grid = GridMap.from_flat(msg.data, info.width, info.height, info.resolution,
                                     pose_msg_to_2d(info.origin),
                                     msg.header.frame_id or self.global_frame)
        except ValueError as err:
            self.drops.drop("bad_map", err)
            return
        with self.lock:
            self.map_frame = grid.frame_id.lstrip("/")
            self.nav.set_map(grid)
            if self.goal_msg is not None and self.nav.outcome == Outcome.ACTIVE:
                try:
                    self.nav.update_goal(self.goal_in_map(self.goal_msg))
                except (ValueError, tf2_ros.TransformException) as err:
                    rospy.logwarn("move_base_server: goal not re-expressed in the new "
                                  "map frame (%s); keeping it" % err)
        rospy.loginfo("move_base_server: map %dx%d at %.3f m in %s" % (
            info.width, info.height, info.resolution, self.map_frame))

    def _camera_mask(self, msg: LaserScan, raw: LaserScan) -> np.ndarray:
        """The /scan_costmap beams the camera shortened, from the /scan message of the
        same stamp."""
        return camera_beams(msg.ranges, msg.angle_min, raw.ranges, raw.angle_min,
                            msg.angle_increment)

    def on_scan(self, msg: LaserScan, from_costmap: bool) -> None:
        """/scan_costmap is paired with the /scan of its stamp (either may come first)
        to tell the camera's hits from the LIDAR's; one left unpaired for 0.5 s is used
        with all its hits as the LIDAR's (counted ``scan_unpaired``)."""
        now = rospy.Time.now()
        todo = []
        with self.lock:
            if from_costmap:
                self.last_costmap_scan = now
                raw = self.raw_scans.get(msg.header.stamp)
                if raw is not None:
                    todo.append((msg, self._camera_mask(msg, raw)))
                else:
                    self.pending_costmap[msg.header.stamp] = msg
            else:
                if self.last_raw_scan is not None and \
                        (now - self.last_raw_scan).to_sec() > self.options.server.scan_timeout:
                    self.lidar_back = now     # /scan_costmap had nothing to relay till now
                self.last_raw_scan = now
                self.raw_scans[msg.header.stamp] = msg
                while len(self.raw_scans) > 20:
                    self.raw_scans.popitem(last=False)
                cm = self.pending_costmap.pop(msg.header.stamp, None)
                if cm is not None:
                    todo.append((cm, self._camera_mask(cm, msg)))
                alive = costmap_scans_alive(
                    now.to_sec(), self.last_costmap_scan.to_sec()
                    if self.last_costmap_scan != rospy.Time(0) else None,
                    self.lidar_back.to_sec() if self.lidar_back is not None else None,
                    self.options.server.scan_timeout)
                if not alive:   # else /scan_costmap already holds the LIDAR's obstacles
                    todo.append((msg, None))
                    if self.last_costmap_scan != rospy.Time(0) and self.nav.costmap is not None \
                            and self.nav.costmap.obstacles.camera.any():
                        # the camera costmap went silent: nothing keeps its marks true
                        self.nav.costmap.obstacles.camera[:] = False
                        self.nav.costmap.invalidate()
            for k in [k for k in self.pending_costmap
                      if (msg.header.stamp - k).to_sec() > 0.5]:
                todo.append((self.pending_costmap.pop(k), None))
                self.drops.drop("scan_unpaired", "no /scan at the /scan_costmap stamp "
                                "%.3f" % k.to_sec())
        for m, camera in todo:
            self._use_scan(m, camera, from_costmap=m is not msg or from_costmap)

    def _use_scan(self, msg: LaserScan, camera: Optional[np.ndarray],
                  from_costmap: bool) -> None:
        if len(msg.ranges) == 0:
            self.drops.drop("scan_empty", "scan_costmap" if from_costmap else "scan")
            return
        try:
            sensor = self._lookup(self.map_frame, msg.header.frame_id, msg.header.stamp, 0.1)
        except tf2_ros.TransformException as err:
            self.drops.drop("scan_tf", "no tf %s -> %s at the scan's stamp (%s)"
                            % (self.map_frame, msg.header.frame_id, err))
            return
        ends, hit, nan = scan_endpoints(msg.ranges, msg.angle_min, msg.angle_increment,
                                        msg.range_min, msg.range_max, sensor,
                                        self.options.costmap.raytrace_range)
        if nan:
            self.drops.drop("scan_nan_beams", n=nan)
            if camera is not None:   # scan_endpoints dropped the NaN beams
                camera = camera[~np.isnan(np.asarray(msg.ranges, dtype=float))]
        with self.lock:
            self.nav.add_scan((sensor.x, sensor.y), ends, hit, msg.header.stamp.to_sec(),
                              camera, sensor.theta)

    def on_simple_goal(self, msg: PoseStamped) -> None:
        action_goal = MoveBaseActionGoal()
        action_goal.header.stamp = rospy.Time.now()
        action_goal.goal.target_pose = msg
        self.goal_pub.publish(action_goal)

    def wait_for_pose(self) -> Optional[Pose2D]:
        """The robot pose, waiting up to planner_patience (sim time) for a fresh one: on
        a loaded machine map -> base_footprint can be late for a moment, which is no
        reason to reject a goal (move_base also retries its start pose)."""
        end = rospy.Time.now() + rospy.Duration(self.options.server.planner_patience)
        pose = self.robot_pose()
        while pose is None and rospy.Time.now() < end and not rospy.is_shutdown():
            try:
                rospy.sleep(0.05)
            except rospy.exceptions.ROSTimeMovedBackwardsException:
                end = rospy.Time.now() + rospy.Duration(self.options.server.planner_patience)
            pose = self.robot_pose()
        return pose

    def on_goal(self) -> None:
        waited = self.wait_for_pose()
        with self.server.action_server.lock, self.server.lock, self.lock:
            goal = self.server.accept_new_goal()
            msg = goal.target_pose
            pose = self.robot_pose() or waited
            try:
                target = self.goal_in_map(msg)
            except (ValueError, tf2_ros.TransformException) as err:
                self.drops.drop("bad_goal", err)
                self._reject("Goal rejected: %s" % err)
                return
            if pose is None:
                self._reject("Goal rejected: no robot pose (tf %s -> %s)"
                             % (self.map_frame, self.base_frame))
                return
            self.goal_msg = msg
            step = self.nav.set_goal(target, pose, rospy.Time.now().to_sec())
            if step.outcome == Outcome.ABORTED:
                rospy.logwarn("move_base_server: goal (%.2f, %.2f) aborted: %s"
                              % (target.x, target.y, step.text))
                self.server.set_aborted(MoveBaseResult(), step.text)
                self.goal_msg = None
                self.publish_cmd(0.0, 0.0)
            else:
                rospy.loginfo("move_base_server: new goal (%.2f, %.2f, %.2f) in %s"
                              % (target.x, target.y, target.theta, self.map_frame))
            self.publish_plan()

    def _reject(self, text: str) -> None:
        """ABORT the goal just accepted, stop the robot, log and publish why."""
        self.nav.cancel()
        self.goal_msg = None
        self.publish_cmd(0.0, 0.0)
        self.idle_zero_ticks = 5
        rospy.logwarn("move_base_server: %s" % text)
        self.publish_plan()
        self.server.set_aborted(MoveBaseResult(), text)
        self._status("rejected: " + text)

    def on_preempt(self) -> None:
        with self.server.action_server.lock, self.server.lock, self.lock:
            if self.server.is_new_goal_available():
                return          # on_goal takes over
            self.nav.cancel()
            self.goal_msg = None
            self.publish_cmd(0.0, 0.0)
            self.idle_zero_ticks = 5
            if self.server.is_active():
                self.server.set_preempted(MoveBaseResult(), "Goal cancelled.")
            self.publish_plan()

    def on_make_plan(self, req) -> GetPlanResponse:
        with self.lock:
            try:
                if req.start.header.frame_id:
                    start = self.goal_in_map(req.start)
                else:
                    start = self.robot_pose()
                    if start is None:
                        raise ValueError("no robot pose")
                goal = self.goal_in_map(req.goal)
            except (ValueError, tf2_ros.TransformException) as err:
                rospy.logwarn("move_base_server: make_plan refused: %s" % err)
                return GetPlanResponse(plan=self.path_msg(np.zeros((0, 3))))
            poses, why = self.nav.make_plan(start, goal)
        if poses is None:
            rospy.loginfo("move_base_server: make_plan found no plan: %s" % why)
            poses = np.zeros((0, 3))
        return GetPlanResponse(plan=self.path_msg(poses))

    def on_timer(self, _event) -> None:
        # actionlib calls on_goal/on_preempt holding its two locks; take them in the same
        # order here before ours, or a goal arriving during a step deadlocks the node
        with self.server.action_server.lock, self.server.lock, self.lock:
            if not self.server.is_active() or self.nav.outcome != Outcome.ACTIVE:
                if self.idle_zero_ticks > 0:
                    self.idle_zero_ticks -= 1
                    self.publish_cmd(0.0, 0.0)
                return
            now = rospy.Time.now()
            pose = self.robot_pose()
            if pose is None:
                self.publish_cmd(0.0, 0.0)
                if self.no_pose_since is None:
                    self.no_pose_since = now
                elif (now - self.no_pose_since).to_sec() > 5.0:
                    self.nav.cancel()
                    self.publish_plan()
                    self.server.set_aborted(MoveBaseResult(), "No robot pose (tf %s -> %s) "
                                            "for 5 s." % (self.map_frame, self.base_frame))
                    self.no_pose_since = None
                return
            self.no_pose_since = None
            step = self.nav.step(pose, now.to_sec())
            self.publish_cmd(step.v, step.w)
            if self.nav.plan_count != self.last_plan_count:
                self.last_plan_count = self.nav.plan_count
                self.publish_plan()
            if step.outcome == Outcome.SUCCEEDED:
                self.idle_zero_ticks = 5
                self.goal_msg = None
                self.publish_plan()       # empty (the goal has ended), before the result
                self.server.set_succeeded(MoveBaseResult(), step.text)
                self._status("succeeded")
            elif step.outcome == Outcome.ABORTED:
                self.idle_zero_ticks = 5
                self.goal_msg = None
                rospy.logwarn("move_base_server: aborted: %s" % step.text)
                self.publish_plan()
                self.server.set_aborted(MoveBaseResult(), step.text)
                self._status("aborted: " + step.text)
            else:
                fb = MoveBaseFeedback()
                fb.base_position = pose_stamped(pose, self.map_frame, now)
                self.server.publish_feedback(fb)
                if step.state.startswith("recovery"):
                    rospy.loginfo_throttle(2.0, "move_base_server: " + step.state)
            if step.state != self.last_state and self.trace:   # one line a change
                rospy.loginfo("move_base_server: %s at (%.2f, %.2f, %.2f)"
                               % (step.state, pose.x, pose.y, pose.theta))
                self.last_state = step.state
            self._publish_costmap(now)

    def _publish_costmap(self, now) -> None:
        """~costmap (nav_msgs/OccupancyGrid, 1 Hz while someone listens): the master
        grid the planner uses, costs 0..254 scaled to 0..100 as costmap_2d's publisher
        does (unknown -1), for rviz and for tracing a failed goal."""
        if self.costmap_pub.get_num_connections() == 0 or \
                (now - self.last_costmap_pub).to_sec() < 1.0 or self.nav.costmap is None:
            return
        self.last_costmap_pub = now
        cm = self.nav.costmap
        costs = cm.costs(True)
        data = np.where(costs == 255, -1, (costs.astype(np.int32) * 100) // 254)
        g = cm.grid
        msg = OccupancyGrid()
        msg.header.frame_id = self.map_frame
        msg.header.stamp = now
        msg.info.resolution = g.resolution
        msg.info.height, msg.info.width = costs.shape
        msg.info.origin = pose_stamped(g.origin, self.map_frame, now).pose
        msg.data = data.astype(np.int8).ravel().tolist()
        self.costmap_pub.publish(msg)


def main() -> None:
    rospy.init_node("move_base")
    try:
        MoveBaseServer()
    except ParameterError as err:
        rospy.logfatal("move_base_server: bad parameters: %s" % err)
        raise SystemExit(1)
    rospy.spin()
