"""Recovery behaviours in the move_base spirit, run in order before giving up.

``clear`` forgets the scan obstacle layer (the next scans mark what is really there),
``rotate`` turns the robot once on the spot within the rotation limits (new scans all
around clear and mark the layer), ``backup`` reverses a short distance when the cost grid
behind the robot is free. After each behaviour the navigator tries to plan again.
"""
from __future__ import annotations

import dataclasses
import math
from typing import Callable, List, Optional

import numpy as np

from active_object_search.core.geometry import Pose2D, wrap_angle
from active_object_search.core.params import param
from active_object_search.navigation.controller import limit_acceleration, stopping_speed


@dataclasses.dataclass(frozen=True)
class RecoveryOptions:
    recovery_behavior_enabled: bool = param(True)
    clearing_rotation_allowed: bool = param(True)
    backup_distance: float = param(0.15, "m", lo=0.0)
    backup_speed: float = param(0.1, "m/s", lo=0.0, lo_open=True)
    recovery_behaviors: List[str] = param(["clear", "rotate", "backup"],
                                     doc="order of the behaviours tried")
    conservative_reset_dist: float = param(3.0, "m", lo=0.0,
                                           doc="move_base's: the clear behaviour keeps "
                                           "the obstacles within half of this of the "
                                           "robot (what the camera saw of a desk beside "
                                           "it is not forgotten)")
    clear_camera_marks: bool = param(False, doc="the clear behaviour also forgets every "
                                     "camera mark, near ones included: for a map that "
                                     "carries what the camera sees below the robot's "
                                     "height (the mapping node's /map, 5.5.1), where a "
                                     "stale mark nearer than camera_clear_min_range "
                                     "could never be cleared by looking and held a goal "
                                     "next to it until the goal was aborted")


class RecoveryBehavior:
    """One behaviour: ``step`` returns (v, w, done)."""
    name = "none"

    def start(self, pose: Pose2D) -> None:
        pass

    def step(self, pose: Pose2D, dt: float, v: float, w: float):
        raise NotImplementedError


class ClearRecovery(RecoveryBehavior):
    name = "clear"

    def __init__(self, clear: Callable[[], None]) -> None:
        self._clear = clear

    def step(self, pose, dt, v, w):
        self._clear()
        return 0.0, 0.0, True


class RotateRecovery(RecoveryBehavior):
    """One full turn on the spot (rotate_recovery), braking in time to stop at 2 pi."""
    name = "rotate"

    def __init__(self, max_vel_theta: float, acc_lim_theta: float,
                 acc_lim_x: float = 0.5) -> None:
        self.max_w, self.acc, self.acc_x = max_vel_theta, acc_lim_theta, acc_lim_x
        self.turned = 0.0
        self._last: Optional[float] = None

    def start(self, pose):
        self.turned, self._last = 0.0, pose.theta

    def step(self, pose, dt, v, w):
        if self._last is not None:
            self.turned += abs(wrap_angle(pose.theta - self._last))
        self._last = pose.theta
        left = 2.0 * math.pi - self.turned
        v_new = limit_acceleration(0.0, v, self.acc_x, dt)
        if left <= 0.05:
            w_new = limit_acceleration(0.0, w, self.acc, dt)
            return v_new, w_new, abs(w_new) < 1e-3 and abs(v_new) < 1e-3
        target = min(self.max_w, max(0.1, stopping_speed(left, 0.8 * self.acc)))
        return v_new, limit_acceleration(target, w, self.acc, dt), False


class BackupRecovery(RecoveryBehavior):
    """Reverse ``distance`` at ``speed`` if ``is_free(points)`` says the way back is
    clear; gives up after twice the expected time (a wheel stuck on something)."""
    name = "backup"

    def __init__(self, distance: float, speed: float, acc_lim_x: float,
                 is_free: Callable[[np.ndarray], bool]) -> None:
        self.distance, self.speed, self.acc = distance, speed, acc_lim_x
        self.is_free = is_free
        self._start: Optional[Pose2D] = None
        self._elapsed = 0.0
        self._allowed = True

    def start(self, pose):
        self._start, self._elapsed = pose, 0.0
        s = np.linspace(0.0, self.distance, 5)
        back = np.stack([pose.x - s * math.cos(pose.theta),
                         pose.y - s * math.sin(pose.theta)], axis=1)
        self._allowed = self.distance > 0.0 and bool(self.is_free(back))

    def step(self, pose, dt, v, w):
        if not self._allowed:
            return 0.0, 0.0, True
        self._elapsed += dt
        moved = self._start.distance_to(pose) if self._start else 0.0
        if moved >= self.distance or self._elapsed > 2.0 * self.distance / self.speed + 1.0:
            v_new = limit_acceleration(0.0, v, self.acc, dt)
            return v_new, 0.0, abs(v_new) < 1e-3
        return limit_acceleration(-self.speed, v, self.acc, dt), 0.0, False
