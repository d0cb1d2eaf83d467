"""High-level planner node (thin ROS adapter of planning.high_level, thesis 5.6 and 6.6).

Offers the ``search_object`` action (``SearchObject``): the goal names a COCO class; an
unknown name ends the goal ABORTED with the list of valid names. For an accepted goal it
repeats (thesis figure 6.8): ask ``/mapping/topological_map`` for the map of the searched
object, plan the room order (exact DP by default), generate the next high-level task,
send it to the low-level planner's ``/high_level_task`` action and take its result.
Feedback: task, room, elapsed sim time, room probabilities. Result: found, position,
search time, path length (summed from ``/odom``), message. Cancelling the goal cancels the
running HighLevelTask. Publishes ``/search/status`` (latched ``std_msgs/String``, one line
a step) and ``/current_high_level_task`` (latched ``HighLevelTaskGoal``; ``type`` -1 while
no task runs) for the mapping node. Waits for the mapping service and the low-level server
at most ``wait_timeout`` seconds of both sim and wall time, then ends the goal ABORTED saying which one
is missing. See docs/high_level_planner.md.
"""
from __future__ import annotations

import math
import threading
from typing import Callable, List, Optional

import actionlib
import rosgraph
import rospy
from actionlib_msgs.msg import GoalStatus, GoalStatusArray
from nav_msgs.msg import Odometry
from std_msgs.msg import String

from active_object_search import config_path
from active_object_search.core.options import HighLevelPlannerOptions
from active_object_search.core.steady_clock import SteadyClock, Timeout
from active_object_search.core.vocab import UnknownNameError, objects
from active_object_search.msg import (HighLevelTaskAction, HighLevelTaskGoal,
                                      SearchObjectAction, SearchObjectFeedback,
                                      SearchObjectResult)
from active_object_search.nodes.diagnostics import DropCounter
from active_object_search.nodes.steady_actionlib import SteadySimpleActionServer
from active_object_search.perception.options import options_from
from active_object_search.planning.high_level.session import Finished, SearchSession
from active_object_search.planning.high_level.state import TaskResult
from active_object_search.planning.high_level.tasks import Task
from active_object_search.planning.high_level.topological_map import (
    Doorway, Room, TopologicalMap, TopologicalMapError)
from active_object_search.srv import TopologicalMap as TopologicalMapSrv

NO_TASK = -1          # HighLevelTaskGoal.type on /current_high_level_task while idle
POLL = 0.1            # [s] sim time between checks while waiting
CANCEL_WAIT = 5.0     # [s] sim time for a cancelled HighLevelTask to end
FEEDBACK_PERIOD = 1.0  # [s] sim time between feedback / status updates during a task
STATUS_NAMES = {getattr(GoalStatus, n): n for n in (
    "PENDING", "ACTIVE", "PREEMPTED", "SUCCEEDED", "ABORTED", "REJECTED", "PREEMPTING",
    "RECALLING", "RECALLED", "LOST")}
DROP_REASONS = ("bad_topological_map", "map_service_error", "bad_odom", "task_failed",
                "room_state_realigned", "goal_rejected", "clock_jump")


def _pose_tuple(p) -> tuple:
    return (p.position.x, p.position.y, p.position.z, p.orientation.x, p.orientation.y,
            p.orientation.z, p.orientation.w)


def map_from_msg(resp) -> TopologicalMap:
    """A ``TopologicalMapResponse`` as the core's TopologicalMap (raises
    TopologicalMapError for inconsistent fields, NaN included)."""
    rooms = tuple(Room(int(r.id), float(r.object_probability), float(r.search_time),
                       float(r.expected_search_time), tuple(int(d) for d in r.doorways),
                       tuple(float(t) for t in r.to_doorway_times), bool(r.explored),
                       bool(r.visited)) for r in resp.rooms)
    doors = tuple(Doorway(int(d.room1), int(d.room2), _pose_tuple(d.door1_pose),
                          _pose_tuple(d.door2_pose),
                          tuple(float(t) for t in d.traverse_times)) for d in resp.doorways)
    return TopologicalMap(int(resp.current_room), rooms, doors)


def task_goal(task: Task) -> HighLevelTaskGoal:
    goal = HighLevelTaskGoal()
    goal.type = task.type
    goal.target_room = task.target_room
    goal.target_obj = task.target_object
    (goal.pose.position.x, goal.pose.position.y, goal.pose.position.z,
     goal.pose.orientation.x, goal.pose.orientation.y, goal.pose.orientation.z,
     goal.pose.orientation.w) = task.pose
    return goal


class PathLength:
    """Distance driven, summed from odometry positions while a search runs."""

    def __init__(self):
        self.lock = threading.Lock()
        self.active = False
        self.total = 0.0
        self.last: Optional[tuple] = None

    def start(self) -> None:
        with self.lock:
            self.active, self.total, self.last = True, 0.0, None

    def stop(self) -> float:
        with self.lock:
            self.active = False
            return self.total

    def add(self, x: float, y: float) -> None:
        with self.lock:
            if not self.active:
                return
            if self.last is not None:
                self.total += math.hypot(x - self.last[0], y - self.last[1])
            self.last = (x, y)


def goal_error(vocab, goal) -> Optional[str]:
    """Why a SearchObject goal cannot be searched (an unknown class, a bad time limit),
    or None."""
    try:
        vocab.object_id(goal.object_class)
    except UnknownNameError as err:
        return str(err)
    t = float(goal.time_limit)
    if not math.isfinite(t) or t < 0.0:
        return "time_limit must be >= 0 (0: none), got %r" % goal.time_limit
    return None


class SearchActionServer(SteadySimpleActionServer):
    """A SimpleActionServer that refuses a goal it cannot search (``check(goal)`` gives
    a reason) REJECTED when it arrives, before the simple server would preempt the
    running search for it: a mistyped class sent during a search costs that search
    nothing (issue 17, the unknown_class fault). Steady across clock jumps back
    (steady_actionlib)."""

    def __init__(self, name, action, execute_cb, check: Callable[[object], Optional[str]],
                 on_reject: Callable[[str], None]):
        self._check = check
        self._on_reject = on_reject
        super().__init__(name, action, execute_cb=execute_cb, auto_start=False)

    def internal_goal_callback(self, goal) -> None:
        try:
            reason = self._check(goal.get_goal())
        except Exception as err:  # a goal that cannot even be read is refused too
            reason = "unreadable goal: %r" % err
        if reason is not None:
            result = SearchObjectResult()
            result.position.header.frame_id = "map"
            result.message = reason
            goal.set_rejected(result, reason)
            self._on_reject(reason)
            return
        super().internal_goal_callback(goal)


class Aborted(Exception):
    """The search cannot go on (the message says why)."""


class Preempted(Exception):
    """The search goal was cancelled."""


class HighLevelPlannerNode:
    def __init__(self) -> None:
        cfg = rospy.get_param("~config", config_path("planning.yaml"))
        self.options = options_from(HighLevelPlannerOptions, cfg, "high_level",
                                    rospy.get_param("~", {}))
        self.map_service = rospy.get_param("~topological_map_service",
                                           "/mapping/topological_map")
        self.task_action = rospy.get_param("~high_level_task_action", "/high_level_task")
        rospy.loginfo("high_level_planner: %s", self.options)
        self.vocab = objects()
        self.session = SearchSession(self.options)
        self.steady = SteadyClock()
        self.drops = DropCounter("high_level_planner", DROP_REASONS)
        self.path = PathLength()
        self.status_pub = rospy.Publisher("/search/status", String, queue_size=10,
                                          latch=True)
        self.task_pub = rospy.Publisher("/current_high_level_task", HighLevelTaskGoal,
                                        queue_size=1, latch=True)
        rospy.Subscriber("odom", Odometry, self.on_odom, queue_size=50)
        # the low-level server's status heartbeat (actionlib publishes it at 5 Hz of sim
        # time): a server that died during a task stops it
        self.task_silence: Optional[Timeout] = None
        rospy.Subscriber(self.task_action + "/status", GoalStatusArray,
                         self.on_task_status, queue_size=1)
        self.map_proxy = rospy.ServiceProxy(self.map_service, TopologicalMapSrv)
        self.client = actionlib.SimpleActionClient(self.task_action, HighLevelTaskAction)
        self.server = SearchActionServer("search_object", SearchObjectAction, self.execute,
                                         lambda g: goal_error(self.vocab, g),
                                         self.on_rejected)
        self.publish_idle()
        self.status("idle: send a goal to search_object (rosrun active_object_search "
                    "search_object <class>)")
        self.server.start()

    # -- small helpers ---------------------------------------------------------------
    def on_odom(self, msg: Odometry) -> None:
        x, y = msg.pose.pose.position.x, msg.pose.pose.position.y
        if not (math.isfinite(x) and math.isfinite(y)):
            self.drops.drop("bad_odom", "NaN/inf position")
            return
        self.path.add(x, y)

    def on_task_status(self, _msg: GoalStatusArray) -> None:
        self.task_silence = Timeout(self.options.wait_timeout, rospy.Time.now().to_sec())

    def on_rejected(self, reason: str) -> None:
        self.drops.drop("goal_rejected", reason)
        self.status("rejected: %s" % reason)

    def status(self, text: str) -> None:
        self.status_pub.publish(String(data=text))

    def publish_idle(self) -> None:
        idle = HighLevelTaskGoal()
        idle.type = NO_TASK
        idle.target_room = -1
        idle.target_obj = -1
        idle.pose.orientation.w = 1.0
        self.task_pub.publish(idle)

    def now(self) -> float:
        """[s] sim time made steady across jumps back (each one counted
        ``clock_jump``): the search time and the time limit go on counting."""
        jumps = self.steady.jumps
        t = self.steady(rospy.Time.now().to_sec())
        if self.steady.jumps != jumps:
            self.drops.drop("clock_jump", "sim time went back (%.1f s in all); the search "
                            "time goes on counting" % self.steady.offset)
        return t

    def elapsed(self) -> float:
        return self.now() - self.t0

    def sleep(self, seconds: float) -> None:
        """rospy.sleep on sim time; a jump back ends it early instead of raising (the
        next reading of :meth:`now` counts the jump)."""
        try:
            rospy.sleep(seconds)
        except rospy.exceptions.ROSTimeMovedBackwardsException:
            self.now()

    def check_goal(self) -> None:
        """Raise Preempted / Aborted for a cancelled goal or a spent time limit."""
        if self.server.is_preempt_requested():
            raise Preempted()
        if self.time_limit > 0.0 and self.elapsed() > self.time_limit:
            raise Aborted("time limit of %.1f s sim time reached" % self.time_limit)

    def wait_for(self, ready: Callable[[], bool], what: str) -> None:
        """Poll ``ready`` every POLL s of sim time until it holds, at most wait_timeout of
        both sim and wall time (core.steady_clock.Timeout)."""
        timeout = Timeout(self.options.wait_timeout, rospy.Time.now().to_sec())
        while not ready():
            self.check_goal()
            if timeout.expired(rospy.Time.now().to_sec()):
                raise Aborted("%s not available after %s" % (what, timeout.describe()))
            self.sleep(POLL)

    def service_up(self) -> bool:
        try:
            rosgraph.Master(rospy.get_name()).lookupService(self.map_service)
            return True
        except Exception:  # rosgraph raises MasterError/socket errors when it is not up
            return False

    # -- one step --------------------------------------------------------------------
    def get_map(self) -> TopologicalMap:
        """The map for the searched object; failed calls and inconsistent maps are
        counted and retried until wait_timeout."""
        last_error: List[str] = ["no answer"]

        def attempt() -> bool:
            if not self.service_up():
                last_error[0] = "service not advertised"
                return False
            try:
                resp = self.call_map_service()
            except (rospy.ServiceException, rospy.ROSException) as err:
                self.drops.drop("map_service_error", err)
                last_error[0] = str(err)
                return False
            if not resp.ok:
                raise Aborted("mapping node rejected the request: %s" % resp.message)
            try:
                self.topo = map_from_msg(resp)
            except TopologicalMapError as err:
                self.drops.drop("bad_topological_map", err)
                last_error[0] = str(err)
                return False
            return True

        try:
            self.wait_for(attempt, "topological map service %s" % self.map_service)
        except Aborted as err:
            raise Aborted("%s (last: %s)" % (err, last_error[0])) from None
        return self.topo

    def call_map_service(self):
        """One TopologicalMap call, made in a worker thread so that a mapping node that
        accepted the call but never answers cannot hang the search: the goal's
        cancellation and time limit are checked every POLL s of sim time, and after
        wait_timeout s without an answer the call counts as failed (rospy service calls
        have no timeout of their own; the worker ends with the connection)."""
        box: dict = {}

        def call() -> None:
            try:
                box["resp"] = self.map_proxy(object_id=self.session.object_id)
            except Exception as err:  # handed to the waiting thread below
                box["err"] = err

        worker = threading.Thread(target=call, daemon=True)
        worker.start()
        timeout = Timeout(self.options.wait_timeout, rospy.Time.now().to_sec())
        while worker.is_alive():
            self.check_goal()
            if timeout.expired(rospy.Time.now().to_sec()):
                raise rospy.ServiceException("no answer within %s" % timeout.describe())
            self.sleep(POLL)
        if "err" in box:
            raise box["err"]
        return box["resp"]

    def run_task(self, task: Task) -> tuple:
        """Send ``task`` and wait for its end; (result number, result or None)."""
        self.wait_for(lambda: self.client.wait_for_server(rospy.Duration(0.01)),
                      "low-level planner action %s" % self.task_action)
        self.task_pub.publish(task_goal(task))
        self.task_state = ""
        self.client.send_goal(task_goal(task), feedback_cb=self.on_task_feedback)
        try:
            # DONE only once the result arrived (the status topic can say SUCCEEDED first)
            self.task_silence = Timeout(self.options.wait_timeout, rospy.Time.now().to_sec())
            last_feedback = self.now()
            while self.client.simple_state != actionlib.SimpleGoalState.DONE:
                self.check_goal()
                self.sleep(POLL)
                silence = self.task_silence   # replaced by each status message
                if silence.expired(rospy.Time.now().to_sec()):
                    raise Aborted("low-level planner action %s lost during %s: no status "
                                  "for %s" % (self.task_action, task.describe(),
                                              silence.describe()))
                if self.now() - last_feedback >= FEEDBACK_PERIOD:
                    last_feedback = self.now()
                    self.feedback(task)
            state = self.client.get_state()
        except (Preempted, Aborted):
            self.client.cancel_goal()
            # let the low-level planner confirm (bounded) before the next goal is sent
            start = rospy.Time.now()
            while (self.client.simple_state != actionlib.SimpleGoalState.DONE
                   and (rospy.Time.now() - start).to_sec() < CANCEL_WAIT):
                self.sleep(POLL)
            raise
        finally:
            self.publish_idle()
        result = self.client.get_result()
        if state == GoalStatus.SUCCEEDED and result is not None:
            if result.result_number in TaskResult.NAMES:
                return result.result_number, result
            self.drops.drop("task_failed", "unknown result_number %d" % result.result_number)
        else:
            self.drops.drop("task_failed", "%s ended %s: %s" % (
                task.describe(), STATUS_NAMES.get(state, state),
                self.client.get_goal_status_text()))
        return TaskResult.ABORTED, result

    def on_task_feedback(self, fb) -> None:
        self.task_state = fb.state

    def feedback(self, task: Task) -> None:
        fb = SearchObjectFeedback()
        fb.current_task = task.describe()
        fb.current_room = self.session.state.current_room
        fb.elapsed = self.elapsed()
        fb.room_probabilities = [r.object_probability for r in self.topo.rooms]
        self.server.publish_feedback(fb)
        order, value, method = self.session.plan_summary()
        choice = self.session.last_choice
        self.status("[%7.1f s] %s: %s%s | plan %s (E %.0f s, %s) | rooms %s | P/E %s" % (
            fb.elapsed, self.name, task.describe(),
            " (%s)" % self.task_state if self.task_state else "",
            ",".join(map(str, order)) or "-", value, method, self.session.state.summary(),
            choice.attributes_text() if choice is not None else "-"))

    # -- the action ------------------------------------------------------------------
    def execute(self, goal) -> None:
        self.t0 = self.now()
        result = SearchObjectResult()
        result.position.header.frame_id = "map"
        try:
            object_id = self.vocab.object_id(goal.object_class)
        except UnknownNameError as err:
            result.message = str(err)
            self.status("rejected: %s" % err)
            self.server.set_aborted(result, str(err))
            return
        self.name = self.vocab.name(object_id)
        self.time_limit = float(goal.time_limit)
        if not math.isfinite(self.time_limit) or self.time_limit < 0.0:
            result.message = "time_limit must be >= 0 (0: none), got %r" % goal.time_limit
            self.server.set_aborted(result, result.message)
            return
        self.path.start()
        self.session.start(object_id)
        self.task_state = ""
        outcome = "aborted"
        try:
            finished = self.search(result)
            result.found = finished.found
            result.message = finished.message
            outcome = "succeeded" if finished.complete else "aborted"
        except Preempted:
            result.message = "preempted after %d tasks" % self.session.tasks_done
            outcome = "preempted"
        except Aborted as err:
            result.message = str(err)
        except rospy.ROSInterruptException:
            result.message = "node shut down"
        except Exception as err:  # a bug must end the goal with its reason, not hang it
            rospy.logerr("high_level_planner: search failed: %r", err, exc_info=True)
            result.message = "internal error: %r" % err
        result.search_time = self.elapsed()
        result.path_length = self.path.stop()
        self.status("[%7.1f s] %s: %s %s (path %.1f m)" % (
            result.search_time, self.name, "FOUND" if result.found else "not found",
            result.message, result.path_length))
        rospy.loginfo("search_object %s: %s: %s", self.name, outcome, result.message)
        {"succeeded": self.server.set_succeeded, "aborted": self.server.set_aborted,
         "preempted": self.server.set_preempted}[outcome](result, result.message)

    def search(self, result) -> Finished:
        while True:
            self.check_goal()
            self.topo = self.get_map()
            realigned = self.session.state.realigned
            step = self.session.step(self.topo)
            if self.session.state.realigned != realigned:
                self.drops.drop("room_state_realigned", "room ids changed (a loop closure "
                                "removed a room, or the mapping node restarted); rooms "
                                "now %s" % self.session.state.summary())
            if isinstance(step, Finished):
                return step
            self.feedback(step)
            number, task_result = self.run_task(step)
            rospy.loginfo("high_level_planner: %s -> %s", step.describe(),
                          TaskResult.NAMES[number])
            finished = self.session.report(step, number)
            if finished is not None:
                if task_result is not None:
                    result.position = task_result.object_position
                    if not result.position.header.frame_id:
                        result.position.header.frame_id = "map"
                return finished


def main() -> None:
    rospy.init_node("high_level_planner")
    HighLevelPlannerNode()
    rospy.spin()


# -- the search_object command-line client ----------------------------------------------

def progress_line(fb) -> str:
    """One progress line of the CLI for a SearchObject feedback."""
    probs = " ".join("%d:%.2f" % (i, p) for i, p in enumerate(fb.room_probabilities))
    return "[%8.1f s] room %d  %-40s P(o) %s" % (fb.elapsed, fb.current_room,
                                                 fb.current_task, probs or "-")


def result_line(name: str, state: int, result, text: str) -> str:
    """The CLI's last line for the goal's final state and result."""
    if result is None:
        return "result: %s %s: %s" % (STATUS_NAMES.get(state, state), name, text)
    pos = result.position.point
    where = ("at (%.2f, %.2f, %.2f) in frame %s" % (pos.x, pos.y, pos.z,
                                                    result.position.header.frame_id)
             if result.found else "")
    return "result: %s %s %s after %.1f s sim time, path %.1f m: %s" % (
        "FOUND" if result.found else "NOT FOUND (%s)" % STATUS_NAMES.get(state, state),
        name, where, result.search_time, result.path_length, result.message)


def cli_main(argv: Optional[List[str]] = None) -> None:
    import argparse
    import sys
    parser = argparse.ArgumentParser(
        prog="search_object", description="Ask the high-level planner to find an object "
        "of a COCO class; prints a line per step and the result. Exit status: 0 found, "
        "1 not found, 2 rejected or failed, 3 cancelled.")
    parser.add_argument("object_class", nargs="+", help='COCO name, e.g. spoon or "wine glass"')
    parser.add_argument("--time-limit", type=float, default=0.0,
                        help="[s] sim time, 0 = none (default)")
    parser.add_argument("--action", default="search_object", help="action name")
    parser.add_argument("--wait", type=float, default=30.0,
                        help="[s] sim time to wait for the action server (default 30)")
    args = parser.parse_args(rospy.myargv(argv if argv is not None else sys.argv)[1:])
    name = " ".join(args.object_class)
    if not math.isfinite(args.time_limit) or args.time_limit < 0:
        parser.error("--time-limit must be >= 0")
    try:
        objects().object_id(name)
    except UnknownNameError as err:
        print("search_object: %s" % err, file=sys.stderr)
        sys.exit(2)
    rospy.init_node("search_object_cli", anonymous=True)
    client = actionlib.SimpleActionClient(args.action, SearchObjectAction)
    if not client.wait_for_server(rospy.Duration(args.wait)):
        print("search_object: no action server %s after %.0f s" % (args.action, args.wait),
              file=sys.stderr)
        sys.exit(2)
    from active_object_search.msg import SearchObjectGoal
    last = [None]

    def on_feedback(fb) -> None:
        key = (fb.current_task, fb.current_room)
        if key != last[0]:
            last[0] = key
            print(progress_line(fb), flush=True)

    client.send_goal(SearchObjectGoal(object_class=name, time_limit=args.time_limit),
                     feedback_cb=on_feedback)
    rospy.on_shutdown(client.cancel_goal)
    print("searching for %s%s" % (name, " (limit %.0f s)" % args.time_limit
                                  if args.time_limit else ""), flush=True)
    client.wait_for_result()
    state = client.get_state()
    result = client.get_result()
    print(result_line(name, state, result, client.get_goal_status_text()), flush=True)
    if result is not None and result.found:
        sys.exit(0)
    sys.exit({GoalStatus.SUCCEEDED: 1, GoalStatus.PREEMPTED: 3}.get(state, 2))
