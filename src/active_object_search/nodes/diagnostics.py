"""Counted, logged drops of bad input, published on ``/diagnostics``.

Every node that drops an input (NaN, empty message, missing tf, malformed data) calls
``drops.drop(reason, detail)``: the drop is counted per reason, logged with a throttled
warning that carries the running count, and the counts go out periodically (on sim time)
as a ``diagnostic_msgs/DiagnosticArray`` whose status is WARN while a reason gained drops
since the previous report and OK otherwise; the reports go on when the sim clock jumps
back (a restarted simulator, a looped bag). ``rostopic echo /diagnostics`` shows them
without rviz or rqt.
"""
from __future__ import annotations

import collections
import threading
from typing import Dict, Iterable, Mapping

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue


def drop_status(name: str, totals: Mapping[str, int], previous: Mapping[str, int],
                hardware_id: str = "") -> DiagnosticStatus:
    """The DiagnosticStatus for drop ``totals`` (reason -> count since start), WARN when
    any reason grew since ``previous``. ROS-free apart from the message type."""
    grown = sorted(r for r, n in totals.items() if n > previous.get(r, 0))
    status = DiagnosticStatus()
    status.name = name
    status.hardware_id = hardware_id
    if grown:
        status.level = DiagnosticStatus.WARN
        status.message = "dropping input: " + ", ".join(
            "%s (+%d)" % (r, totals[r] - previous.get(r, 0)) for r in grown)
    else:
        status.level = DiagnosticStatus.OK
        status.message = "ok"
    status.values = [KeyValue(key=r, value=str(totals[r])) for r in sorted(totals)]
    return status


class DropCounter:
    """Per-reason drop counts of one node; thread-safe."""

    def __init__(self, name: str, reasons: Iterable[str] = (), period: float = 1.0,
                 publish: bool = True, log_period: float = 5.0, ros=None):
        """``ros`` stands in for rospy (clock and logging) in tests; publishing needs the
        real one."""
        if ros is None:
            import rospy as ros  # imported here so tests need no master
        self._rospy = ros
        self.name = name
        self.log_period = log_period
        self._lock = threading.Lock()
        self._totals: Dict[str, int] = collections.OrderedDict((r, 0) for r in reasons)
        self._reported: Dict[str, int] = {}
        self._last_log: Dict[str, float] = {}
        self._pub = None
        self._timer = None
        if publish:
            self._pub = ros.Publisher("/diagnostics", DiagnosticArray, queue_size=10)
            # reset: a sim clock that jumps back (a restarted simulator, a looped bag)
            # restarts the period instead of killing the timer thread
            self._timer = ros.Timer(ros.Duration(period), self._on_timer, reset=True)

    def drop(self, reason: str, detail: object = "", n: int = 1) -> int:
        """Count ``n`` drops for ``reason`` and log (throttled per reason, on ROS time);
        returns the running count."""
        with self._lock:
            self._totals[reason] = self._totals.get(reason, 0) + n
            total = self._totals[reason]
            now = self._rospy.get_rostime().to_sec()
            last = self._last_log.get(reason)
            due = last is None or now - last >= self.log_period or now < last
            if due:
                self._last_log[reason] = now
        if due:
            self._rospy.logwarn("%s: dropped %s (%d so far)%s" % (
                self.name, reason, total, (": %s" % detail) if detail != "" else ""))
        return total

    def __getitem__(self, reason: str) -> int:
        with self._lock:
            return self._totals.get(reason, 0)

    def totals(self) -> Dict[str, int]:
        with self._lock:
            return dict(self._totals)

    def status(self) -> DiagnosticStatus:
        """Current status; marks the current totals as reported."""
        with self._lock:
            totals = dict(self._totals)
            previous = dict(self._reported)
            self._reported = totals
        return drop_status(self.name, totals, previous)

    def _on_timer(self, _event=None) -> None:
        msg = DiagnosticArray()
        msg.header.stamp = self._rospy.Time.now()
        msg.status = [self.status()]
        if self._pub is not None:
            self._pub.publish(msg)

    def shutdown(self) -> None:
        if self._timer is not None:
            self._timer.shutdown()
