"""actionlib servers that survive a sim clock jumping back (issue 17's ``clock_jump``: a
looped bag, a restarted simulator).

Two things in actionlib's Python servers break on such a jump:

- the status heartbeat is a ``rospy.Timer`` without ``reset``: its thread raises
  ``ROSTimeMovedBackwardsException`` and ends, so the server's ``status`` topic stops
  (a high-level planner then reads the low-level server as lost);
- ``SimpleActionServer`` takes a new goal only if its goal-id stamp is not older than
  the current (or next) goal's; after the jump every new goal is stamped before the
  goal that ran before it and is cancelled at once ("This goal was canceled because
  another goal was received"): the high-level planner saw each task RECALLED and gave
  every one up within two seconds of sim time. The ``ActionServer``'s ``last_cancel``
  stamp likewise cancels every goal stamped before it.

:class:`SteadySimpleActionServer` restarts the heartbeat with ``reset=True`` and, when
the current or next goal is stamped in the future of the clock (so the clock went back
since it came), lifts the new goal's stamp to theirs before the simple server compares
them (:func:`aligned_stamp`, ROS-free); a ``last_cancel`` in the future is cleared. Goal
ids are matched by their ``id`` string, so the stamp is only the order."""
from __future__ import annotations

from typing import Iterable, Optional, TypeVar

import actionlib
import rospy

T = TypeVar("T")


def aligned_stamp(stamp: T, others: Iterable[Optional[T]], now: T) -> T:
    """The stamp a new goal is ordered by: its own, or, when one of ``others`` (the
    server's current and next goal stamps, None for none) lies after ``now`` (the clock
    went back since it came) and after ``stamp``, the latest of those, so the new goal
    is not taken for an old one."""
    future = [o for o in others if o is not None and o > now]
    if not future:
        return stamp
    latest = max(future)
    return latest if stamp < latest else stamp


class SteadySimpleActionServer(actionlib.SimpleActionServer):
    """A SimpleActionServer for a sim clock that may jump back (module docstring).
    Create it with ``auto_start=False`` and call :meth:`start`."""

    def start(self) -> None:
        super().start()
        a = self.action_server
        if a.status_timer is not None:
            a.status_timer.shutdown()
            a.status_timer = rospy.Timer(rospy.Duration(1.0 / a.status_frequency),
                                         a.publish_status_async, reset=True)

    def internal_goal_callback(self, goal) -> None:
        now = rospy.Time.now()
        with self.action_server.lock:
            if self.action_server.last_cancel > now:
                self.action_server.last_cancel = rospy.Time()
            others = [h.get_goal_id().stamp for h in (self.current_goal, self.next_goal)
                      if h.get_goal()]
            gid = goal.get_goal_id()
            gid.stamp = aligned_stamp(gid.stamp, others, now)
        super().internal_goal_callback(goal)
