"""The episode driver's side of a fault scenario (issue 17 items 1 and 3;
docs/reliability.md, "fault_benchmark").

``run_episode`` with ``EpisodeSpec.faults`` starts the stack with ``faults:=FILE`` (the
``fault_injector`` node applies the message faults) and hands this class the search: it
follows the injector's ``~events`` and executes the *driver* kinds when their start
passes (raw sim time of the simulator's own ``/sim_raw/clock``):

- ``kill_node``: SIGKILL the node's process (its pid from the node's XML-RPC
  ``getPid``); roslaunch respawns it; the restart is the first answer of a new pid;
- ``goal_never_succeeds``: every ``move_base`` goal sent in the window is cancelled on
  ``/move_base/cancel`` as soon as it is seen on ``/move_base/goal`` (it ends
  PREEMPTED or RECALLED, never SUCCEEDED);
- ``preempt_search``: the running ``search_object`` goal cancelled, the same search
  sent again ``resend_after`` s later;
- ``unknown_class``: a search for the unknown class sent on a second client while the
  search runs; it must be refused at once with a text naming the valid classes, and the
  running search must go on.

It also samples ``/mapping/topological_map`` every ``sample_period`` s of wall time
(rooms, doorways, visited, explored, the visited rooms' T_r) for the map judgement, and
records the nodes up at the start for the check at the end. ``report()`` gives what
``reliability`` judges.
"""
from __future__ import annotations

import json
import math
import os
import signal
import threading
import time
import xmlrpc.client
from typing import Any, Dict, List, Optional

from active_object_search.evaluation import reliability

UNKNOWN_CLASS_WAIT = 10.0   # [s] raw sim time for the refusal of an unknown class


class _TimeoutTransport(xmlrpc.client.Transport):
    def __init__(self, timeout: float):
        super().__init__()
        self._timeout = timeout

    def make_connection(self, host):
        conn = super().make_connection(host)
        conn.timeout = self._timeout
        return conn


def _xmlrpc(uri: str, timeout: float = 2.0):
    return xmlrpc.client.ServerProxy(uri, transport=_TimeoutTransport(timeout))


def node_pid(name: str, caller: str = "/fault_driver") -> Optional[int]:
    """The pid of a running node (None when it is not registered or does not answer)."""
    import rosgraph
    try:
        uri = rosgraph.Master(caller).lookupNode(name)
        code, _msg, pid = _xmlrpc(uri).getPid(caller)
        return int(pid) if code == 1 else None
    except Exception:   # not registered, refused, timed out: not running
        return None


def graph_nodes(caller: str = "/fault_driver") -> List[str]:
    """Every node the master knows (publishers, subscribers, services)."""
    import rosgraph
    pubs, subs, srvs = rosgraph.Master(caller).getSystemState()
    names = set()
    for group in (pubs, subs, srvs):
        for _topic, nodes in group:
            names.update(nodes)
    return sorted(names)


class FaultDriver:
    def __init__(self, scenario, spec, client, goal, feedback_cb, object_id: int,
                 progress, sample_period: float = 2.0):
        import rospy
        from actionlib_msgs.msg import GoalID
        from rosgraph_msgs.msg import Clock
        from std_msgs.msg import String
        self.scenario = scenario
        self.spec = spec
        self.client = client
        self.goal = goal
        self.feedback_cb = feedback_cb
        self.object_id = object_id
        self.progress = progress
        self.sample_period = sample_period
        self.lock = threading.Lock()
        self.raw_now: Optional[float] = None
        self.events: List[Dict[str, Any]] = []      # as received
        self._pending: List[Dict[str, Any]] = []
        self.started: Dict[int, float] = {}         # fault index -> raw start time
        self.killed: Dict[int, float] = {}
        self.killed_pid: Dict[int, int] = {}
        self.restarted: Dict[int, float] = {}
        self.kill_counts: Dict[str, int] = {}
        self.samples: List[reliability.MapSummary] = []
        self.sample_errors = 0
        self.cancelled_goals = 0
        self.never_succeed_until: Optional[float] = None
        self.preempt: Optional[Dict[str, Any]] = None
        self.preempted_states: List[int] = []
        self.unknown: List[Dict[str, Any]] = []
        self.notes: List[str] = []
        self.raw0: Optional[float] = None
        self.nodes_at_start: List[str] = []
        self._stop = threading.Event()
        rospy.Subscriber("/sim_raw/clock", Clock, self._on_clock, queue_size=10)
        rospy.Subscriber("/fault_injector/events", String, self._on_event, queue_size=50)
        kinds = {f.kind for f in scenario.faults}
        if "goal_never_succeeds" in kinds:
            from move_base_msgs.msg import MoveBaseActionGoal
            self.cancel_pub = rospy.Publisher("/move_base/cancel", GoalID, queue_size=10)
            rospy.Subscriber("/move_base/goal", MoveBaseActionGoal, self._on_move_goal,
                             queue_size=10)
        self._sampler = threading.Thread(target=self._sample_loop, daemon=True)

    # -- inputs ----------------------------------------------------------------------
    def _on_clock(self, msg) -> None:
        with self.lock:
            self.raw_now = msg.clock.to_sec()

    def _on_event(self, msg) -> None:
        try:
            ev = json.loads(msg.data)
        except ValueError:
            return
        with self.lock:
            self.events.append(ev)
            if ev.get("event") == "start":
                self.started.setdefault(int(ev["fault"]), float(ev["time"]))
                if ev.get("driver"):
                    self._pending.append(ev)

    def _on_move_goal(self, msg) -> None:
        with self.lock:
            active = (self.never_succeed_until is not None and self.raw_now is not None
                      and self.raw_now < self.never_succeed_until)
        if active:
            from actionlib_msgs.msg import GoalID
            self.cancel_pub.publish(GoalID(id=msg.goal_id.id))
            with self.lock:
                self.cancelled_goals += 1

    def now(self) -> float:
        """[s] the simulator's own clock (before any clock jump), NaN before the first."""
        with self.lock:
            return math.nan if self.raw_now is None else self.raw_now

    # -- the map samples ---------------------------------------------------------------
    def _sample_loop(self) -> None:
        import rospy
        from active_object_search.srv import TopologicalMap as TopologicalMapSrv
        proxy = rospy.ServiceProxy("/mapping/topological_map", TopologicalMapSrv,
                                   persistent=False)
        while not self._stop.is_set():
            t = self.now()
            try:
                resp = proxy(object_id=self.object_id)
                if resp.ok and math.isfinite(t):
                    s = reliability.summarize_map(t, resp.rooms, resp.doorways)
                    with self.lock:
                        self.samples.append(s)
            except Exception:   # node down or restarting: counted, sampling goes on
                with self.lock:
                    self.sample_errors += 1
            self._stop.wait(self.sample_period)

    # -- the search ----------------------------------------------------------------------
    def start(self) -> None:
        """Call right before the search goal is first sent."""
        try:
            self.nodes_at_start = [n for n in graph_nodes() if not n.startswith(
                "/search_episode")]
        except Exception as err:
            self.notes.append("node list at start failed: %s" % err)
        deadline = time.monotonic() + 10.0
        while math.isnan(self.now()) and time.monotonic() < deadline:
            time.sleep(0.05)
        self.raw0 = self.now()
        if math.isnan(self.raw0):
            # no /sim_raw/clock yet (its connection can take longer under load): before
            # the first fault /clock is the simulator's own clock, so the task time
            # starts there (truncated_cloud, wrong_size_scan had no task_s before)
            import rospy
            t = rospy.Time.now().to_sec()
            first = min((f.start for f in self.scenario.faults), default=math.inf)
            if 0.0 < t < first:
                self.raw0 = t
                self.notes.append("no /sim_raw/clock within 10 s: the task time starts "
                                  "at /clock's %.1f s" % t)
        self._sampler.start()

    def poll(self, done: bool) -> bool:
        """One step of the episode's wait loop; ``done``: the goal has a result. Runs
        the due driver actions; returns whether the search is over (False while a
        preempted search waits to be sent again)."""
        with self.lock:
            pending, self._pending = self._pending, []
        for ev in pending:
            self._execute(ev)
        self._check_restarts()
        self._check_unknown()
        if self.preempt is not None:
            p = self.preempt
            if p["state"] == "cancelled" and done:
                self.preempted_states.append(self.client.get_state())
                p["state"] = "waiting"
                p["resend_at"] = self.now() + p["resend_after"]
                self.progress("fault driver: search preempted (%s), re-sent in %.1f s"
                              % (self.client.get_goal_status_text(), p["resend_after"]))
            if p["state"] == "waiting" and self.now() >= p["resend_at"]:
                self.client.send_goal(self.goal, feedback_cb=self.feedback_cb)
                p["state"] = "resent"
                p["resent_at"] = self.now()
                self.progress("fault driver: search re-sent")
                return False
            if p["state"] in ("cancelled", "waiting"):
                return False
        return done

    def _execute(self, ev: Dict[str, Any]) -> None:
        kind, index = ev.get("kind"), int(ev.get("fault", -1))
        params = ev.get("params") or {}
        t = self.now()
        if kind == "kill_node":
            node = str(params.get("node", ""))
            pid = node_pid(node)
            if pid is None:
                self.notes.append("kill_node: %s not running at %.1f s" % (node, t))
                return
            try:
                os.kill(pid, signal.SIGKILL)
            except OSError as err:
                self.notes.append("kill_node: %s (pid %d): %s" % (node, pid, err))
                return
            self.killed[index], self.killed_pid[index] = t, pid
            base = reliability.base_name(node)
            self.kill_counts[base] = self.kill_counts.get(base, 0) + 1
            self.progress("fault driver: %s (pid %d) SIGKILLed at %.1f s" % (node, pid, t))
        elif kind == "goal_never_succeeds":
            fault = self.scenario.faults[index]
            with self.lock:
                self.never_succeed_until = fault.end
            self.progress("fault driver: move_base goals cancelled until %.1f s" % fault.end)
        elif kind == "preempt_search":
            if self.client.simple_state == 2:      # SimpleGoalState.DONE: nothing runs
                self.notes.append("preempt_search: no search running at %.1f s" % t)
                return
            self.client.cancel_goal()
            self.preempt = {"state": "cancelled", "at": t,
                            "resend_after": float(params.get("resend_after", 1.0))}
            self.progress("fault driver: search cancelled at %.1f s" % t)
        elif kind == "unknown_class":
            import actionlib
            import rospy
            from active_object_search.msg import SearchObjectAction, SearchObjectGoal
            other = actionlib.SimpleActionClient("search_object", SearchObjectAction)
            other.wait_for_server(rospy.Duration(5.0))
            name = str(params.get("object_class", ""))
            other.send_goal(SearchObjectGoal(object_class=name, time_limit=0.0))
            self.unknown.append({"client": other, "sent": t, "class": name,
                                 "state": None, "text": ""})
            self.progress("fault driver: search for unknown class %r sent at %.1f s"
                          % (name, t))

    def _check_restarts(self) -> None:
        for index, pid in list(self.killed_pid.items()):
            if index in self.restarted:
                continue
            node = str(self.scenario.faults[index].params["node"])
            new = node_pid(node)
            if new is not None and new != pid:
                self.restarted[index] = self.now()
                self.progress("fault driver: %s back (pid %d) at %.1f s"
                              % (node, new, self.restarted[index]))

    def _check_unknown(self) -> None:
        from actionlib_msgs.msg import GoalStatus
        for u in self.unknown:
            if u["state"] is not None:
                continue
            state = u["client"].get_state()
            if state in (GoalStatus.REJECTED, GoalStatus.ABORTED, GoalStatus.SUCCEEDED,
                         GoalStatus.PREEMPTED, GoalStatus.RECALLED, GoalStatus.LOST):
                result = u["client"].get_result()
                u["state"] = state
                u["text"] = (result.message if result is not None and result.message
                             else u["client"].get_goal_status_text())
                u["answered"] = self.now()
            elif self.now() - u["sent"] > UNKNOWN_CLASS_WAIT:
                u["state"] = -1
                u["text"] = "no answer within %.0f s" % UNKNOWN_CLASS_WAIT

    def stop(self) -> None:
        self._stop.set()

    # -- what happened ----------------------------------------------------------------------
    def missing_nodes(self) -> List[str]:
        """Nodes up at the start that do not answer now."""
        return [n for n in self.nodes_at_start if node_pid(n) is None]

    def unknown_class_ok(self) -> Optional[bool]:
        """None without such a fault; else whether every unknown-class search was
        refused (REJECTED or ABORTED) with the valid classes named."""
        from actionlib_msgs.msg import GoalStatus
        if not any(f.kind == "unknown_class" for f in self.scenario.faults):
            return None
        if not self.unknown:
            return False
        return all(u["state"] in (GoalStatus.REJECTED, GoalStatus.ABORTED)
                   and "valid classes" in u["text"] for u in self.unknown)

    def faults_reached(self, end_raw: float) -> List[int]:
        """Indexes of the scenario's faults that did not start before ``end_raw``."""
        missed = []
        for f in self.scenario.faults:
            t = self.started.get(f.index)
            if t is None or t > end_raw:
                missed.append(f.index)
            elif f.kind == "kill_node" and f.index not in self.killed:
                missed.append(f.index)
        return missed

    def report(self, end_raw: float) -> Dict[str, Any]:
        with self.lock:
            samples = list(self.samples)
        windows = reliability.fault_windows(self.scenario, self.killed, self.restarted,
                                            float(self.spec.autosave_period))
        before, after, losses = reliability.judge_map(samples, windows)
        for index in self.killed:
            if index not in self.restarted:
                losses.append("%s killed at %.1f s and not back"
                              % (self.scenario.faults[index].params["node"],
                                 self.killed[index]))
        return {
            "samples": len(samples), "sample_errors": self.sample_errors,
            "map_before": before.as_dict() if before else None,
            "map_after": after.as_dict() if after else None,
            "map_losses": losses,
            "killed": {str(k): v for k, v in self.killed.items()},
            "restarted": {str(k): v for k, v in self.restarted.items()},
            "restart_s": {str(k): round(self.restarted[k] - v, 2)
                          for k, v in self.killed.items() if k in self.restarted},
            "cancelled_move_goals": self.cancelled_goals,
            "preempted_states": self.preempted_states,
            "unknown_class": [{k: u[k] for k in ("class", "sent", "state", "text")}
                              for u in self.unknown],
            "faults_missed": self.faults_reached(end_raw),
            "events": len(self.events),
            "notes": self.notes,
        }
