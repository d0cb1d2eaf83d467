"""The low-level tasks' "no movement for some time" trigger (6.7.3, also used by
SEARCH and MOVE_THROUGH_DOORWAY): a goal counts as failed when the robot has neither
moved ``distance`` nor turned ``angle`` for ``timeout`` seconds (ROS-free; times in
seconds)."""
from __future__ import annotations

from typing import Optional

from active_object_search.core.geometry import Pose2D, wrap_angle


class StuckWatchdog:
    def __init__(self, timeout: float, now: float = 0.0, distance: float = 0.1,
                 angle: float = 0.2) -> None:
        """Counting from ``now`` with no reference pose yet (the first pose becomes it)."""
        self.timeout, self.distance, self.angle = float(timeout), float(distance), float(angle)
        self._since = float(now)
        self._ref: Optional[Pose2D] = None

    def reset(self, now: float, pose: Optional[Pose2D] = None) -> None:
        """Start counting again from ``now`` (a new goal, a goal given up)."""
        self._since, self._ref = float(now), pose

    def update(self, now: float, pose: Optional[Pose2D]) -> None:
        """A robot pose (None when there is none): motion since the reference re-arms."""
        if pose is None:
            return
        ref = self._ref
        if ref is None or pose.distance_to(ref) > self.distance or \
                abs(wrap_angle(pose.theta - ref.theta)) > self.angle:
            self.reset(now, pose)

    def stuck(self, now: float) -> bool:
        return now - self._since > self.timeout


#: how a move_base goal that the planner did not cancel can end without success: aborted
#: or rejected by move_base, cancelled by someone else (PREEMPTED while active, RECALLED
#: while pending; issue 17's goal_never_succeeds fault cancels them on /move_base/cancel),
#: or LOST with the server (actionlib_msgs/GoalStatus numbers). Each is a failed goal
#: (excluded, the next one tried); before, a goal preempted from outside was waited on
#: for ever in MOVE_THROUGH_DOORWAY, whose stuck check needs an active goal.
MOVE_FAILED_STATES = (4, 5, 2, 8, 9)   # ABORTED, REJECTED, PREEMPTED, RECALLED, LOST


def move_goal_failed(state: int) -> bool:
    """Whether a move_base goal the planner sent (and did not cancel) ended failed."""
    return state in MOVE_FAILED_STATES
