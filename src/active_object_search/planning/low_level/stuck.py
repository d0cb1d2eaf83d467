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
