"""Peek (thesis 5.7.2, 6.7.2): turn to -angle, then to +angle, then back to the start.

The rotation is tracked by summing wrapped yaw differences, so the turn needs no
absolute heading and passes through +-pi without a jump.
"""
from __future__ import annotations

from typing import Optional

from active_object_search.core.geometry import wrap_angle


class PeekTask:
    """Angular-velocity commands for the peek; ``command(yaw)`` returns the velocity to
    send, or None when the turn is complete."""

    def __init__(self, start_yaw: float, angle: float, angular_velocity: float,
                 tolerance: float = 0.05) -> None:
        self.targets = [-angle, angle, 0.0]
        self.speed = abs(angular_velocity)
        self.tolerance = tolerance
        self.turned = 0.0              # [rad] rotation since the start, signed
        self._last_yaw = start_yaw
        self.phase = 0

    def command(self, yaw: float) -> Optional[float]:
        self.turned += wrap_angle(yaw - self._last_yaw)
        self._last_yaw = yaw
        while self.phase < len(self.targets):
            error = self.targets[self.phase] - self.turned
            if abs(error) > self.tolerance:
                # a final stretch shorter than one control period is not overshot much:
                # the caller's rate and the speed set the overshoot
                return self.speed if error > 0 else -self.speed
            self.phase += 1
        return None

    @property
    def done(self) -> bool:
        return self.phase >= len(self.targets)
