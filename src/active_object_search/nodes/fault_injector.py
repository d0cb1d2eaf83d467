"""fault_injector node (issue 17; docs/reliability.md, "Fault injection"): relays the
simulator's topics to the stack and applies a fault scenario on the way.

``sim.launch faults:=FILE`` remaps the simulator's outputs under ``/sim_raw``
(``/sim_raw/scan``, ``/sim_raw/tf``, ``/sim_raw/clock`` ...) and starts this node, which
subscribes there and publishes on the normal names (``faults.scenario.TOPICS``). The
scenario's message faults (``faults.injector.FaultInjector``) are applied in sim time of
the simulator's own clock (before any clock jump); driver actions (kill a node, a goal
that never succeeds, preempt and re-send, an unknown class) are only announced.

Parameters: ``~scenario`` (scenario file; empty = relay unchanged), ``~in_prefix``
(``sim_raw``), ``~odom_frame`` (``odom``), ``~base_frame`` (``base_footprint``),
``~diagnostics_period`` ([s] sim time, 1.0).

Out: the relayed topics; ``/diagnostics`` (status ``fault_injector``: one value per
fault, ``faults[i] kind topic`` = messages it changed, dropped, repeated, reordered or
delayed, clock jumps and driver actions passed; ``publish_error <topic>`` for a mangled
message that could not be serialised; WARN while a count grows); ``~events``
(std_msgs/String, one JSON object per fault start and end: ``fault``, ``kind``,
``event``, ``time``, ``topic``, ``driver``, ``params``), for the benchmark driver.

Camera and scan topics are subscribed only while the stack subscribes to their output
(checked every 0.5 s of sim time), so the simulator renders what it rendered without
the injector. A bad scenario file stops the node at start (exit 1, the error naming the
field), as does an empty ``~in_prefix`` or a ``~diagnostics_period`` that is not a
positive number; it is ``required`` in sim.launch, so the launch stops.
"""
from __future__ import annotations

import json
import threading
from typing import Any, Dict, List, Tuple

import rospy
from diagnostic_msgs.msg import DiagnosticArray, KeyValue
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import CameraInfo, Image, LaserScan, PointCloud2
from std_msgs.msg import String
from tf2_msgs.msg import TFMessage

from active_object_search.faults.injector import FaultInjector
from active_object_search.faults.mangle import message_time, shifted_time
from active_object_search.faults.scenario import (TOPICS, FaultScenarioError, Scenario,
                                                  load_scenario)
from active_object_search.nodes.diagnostics import drop_status

MESSAGE_CLASSES = {"sensor_msgs/LaserScan": LaserScan, "sensor_msgs/PointCloud2": PointCloud2,
                   "sensor_msgs/Image": Image, "sensor_msgs/CameraInfo": CameraInfo,
                   "nav_msgs/Odometry": Odometry, "tf2_msgs/TFMessage": TFMessage,
                   "rosgraph_msgs/Clock": Clock, "geometry_msgs/PoseStamped": PoseStamped}
#: relayed whether or not anyone listens (the rest only while the output has subscribers)
ALWAYS = ("clock", "tf", "odom")
QUEUE = {"clock": 50, "tf": 100, "odom": 50}


def injection_status(name: str, totals: Dict[str, int], previous: Dict[str, int],
                     scenario: str):
    """The DiagnosticStatus of the injected-fault counts (WARN while one grows)."""
    status = drop_status(name, totals, previous, hardware_id=scenario)
    if status.message.startswith("dropping input: "):
        status.message = "injecting: " + status.message[len("dropping input: "):]
    else:
        status.message = "ok (scenario %s)" % scenario
    status.values.insert(0, KeyValue(key="scenario", value=scenario))
    return status


class FaultInjectorNode:
    def __init__(self) -> None:
        path = str(rospy.get_param("~scenario", ""))
        self.scenario = (load_scenario(path) if path else
                         Scenario("none", "relay only", "", ()))
        prefix = str(rospy.get_param("~in_prefix", "sim_raw")).strip("/")
        if not prefix:
            raise ValueError("~in_prefix: expected a namespace (the outputs would be "
                             "relayed onto themselves), got %r"
                             % rospy.get_param("~in_prefix"))
        self.period = float(rospy.get_param("~diagnostics_period", 1.0))
        if not (self.period > 0.0 and self.period < float("inf")):
            raise ValueError("~diagnostics_period: expected a number > 0 [s], got %r"
                             % self.period)
        self.injector = FaultInjector(self.scenario,
                                      str(rospy.get_param("~odom_frame", "odom")),
                                      str(rospy.get_param("~base_frame", "base_footprint")))
        self.lock = threading.Lock()
        self.pubs: Dict[str, rospy.Publisher] = {}
        self.inputs: Dict[str, str] = {}
        self.subs: Dict[str, Any] = {}
        for alias, topic in TOPICS.items():
            cls = MESSAGE_CLASSES[topic.type]
            out = topic.name.lstrip("/")
            self.pubs[alias] = rospy.Publisher(out, cls, queue_size=QUEUE.get(alias, 5))
            self.inputs[alias] = "%s/%s" % (prefix, out)
        self.pub_diag = rospy.Publisher("/diagnostics", DiagnosticArray, queue_size=10)
        self.pub_events = rospy.Publisher("~events", String, queue_size=50)
        self._reported: Dict[str, int] = {}
        self._next_diag = None
        self._next_check = None
        for alias in ALWAYS:
            self._subscribe(alias)
        rospy.loginfo("fault_injector: scenario %s (%d message faults, %d driver "
                      "actions), relaying %s/* -> /*" % (
                          self.scenario.name, len(self.scenario.message_faults),
                          len(self.scenario.driver_actions), prefix))

    # -------------------------------------------------------------- subscriptions
    def _subscribe(self, alias: str) -> None:
        cls = MESSAGE_CLASSES[TOPICS[alias].type]
        self.subs[alias] = rospy.Subscriber(
            self.inputs[alias], cls, self._on_message, callback_args=alias,
            queue_size=QUEUE.get(alias, 5), tcp_nodelay=True)

    def _update_subscriptions(self) -> None:
        for alias, pub in self.pubs.items():
            if alias in ALWAYS:
                continue
            wanted = pub.get_num_connections() > 0
            if wanted and alias not in self.subs:
                self._subscribe(alias)
            elif not wanted and alias in self.subs:
                self.subs.pop(alias).unregister()

    # -------------------------------------------------------------- relaying
    def _publish(self, pairs: List[Tuple[str, Any]]) -> None:
        for alias, msg in pairs:
            try:
                self.pubs[alias].publish(msg)
            except rospy.ROSSerializationException as err:
                # a mangled message the wire cannot carry: counted, never a dead callback
                self.injector.count("publish_error %s" % alias)
                rospy.logwarn_throttle(5.0, "fault_injector: cannot publish on %s: %s"
                                       % (alias, err))
            except rospy.ROSException:
                if rospy.is_shutdown():   # a relay callback while roslaunch stops the node:
                    return                # its topics are closed (a traceback per topic)
                raise

    def _on_message(self, msg: Any, alias: str) -> None:
        if alias == "clock":
            self._on_clock(msg)
            return
        with self.lock:
            self._publish([(alias, m) for m in self.injector.feed(alias, msg)])

    def _on_clock(self, msg: Clock) -> None:
        now = message_time(msg)
        with self.lock:
            self._publish(self.injector.tick(now))
            self._publish([("clock", m) for m in self.injector.feed("clock", msg, now)])
            for ev in self.injector.pop_events():
                text = json.dumps(ev, sort_keys=True)
                (rospy.logwarn if ev["event"] == "start" else rospy.loginfo)(
                    "fault_injector: %s" % text)
                self.pub_events.publish(String(text))
            if self._next_check is None or now >= self._next_check or now < self._next_check - 1.0:
                self._update_subscriptions()
                self._next_check = now + 0.5
            if self._next_diag is None or now >= self._next_diag or now < self._next_diag - 2 * self.period:
                self._next_diag = now + self.period
                self._publish_diagnostics(msg, now)

    def _publish_diagnostics(self, clock: Clock, now: float) -> None:
        totals = self.injector.counts()
        status = injection_status("fault_injector", totals, self._reported,
                                  self.scenario.name)
        self._reported = totals
        arr = DiagnosticArray()
        arr.header.stamp = shifted_time(clock.clock, self.injector.time_shift(now))
        arr.status = [status]
        self.pub_diag.publish(arr)


def main() -> None:
    rospy.init_node("fault_injector")
    try:
        FaultInjectorNode()
    except (FaultScenarioError, ValueError) as err:
        rospy.logfatal("fault_injector: %s" % err)
        raise SystemExit(1)
    rospy.spin()


if __name__ == "__main__":
    main()
