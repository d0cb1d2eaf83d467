"""Which images are worth processing (thesis 6.4), and the one-slot hand-over buffer
between the vision node's receiving and processing threads.

An image is processed when the robot has moved at least ``min_translation`` or turned at
least ``min_rotation`` since the last processed image, and is not turning faster than
``max_angular_velocity`` (motion blur). The door detection uses the same gate without the
velocity limit ("the robot has moved considerably", 6.3).
"""
from __future__ import annotations

import dataclasses
import math
import threading
from typing import Generic, Optional, Tuple, TypeVar

from active_object_search.core.geometry import wrap_angle
from active_object_search.core.params import param

T = TypeVar("T")


@dataclasses.dataclass(frozen=True)
class MotionGateOptions:
    min_translation: float = param(0.3, "m", lo=0.0, section="6.4")
    min_rotation: float = param(0.1, "rad", lo=0.0, section="6.4")
    max_angular_velocity: float = param(0.5, "rad/s", lo=0.0, section="6.4",
                                        doc="no image while turning faster (motion blur)")
    velocity_window: float = param(0.2, "s", lo=0.01, section="",
                                   doc="the turn rate is measured over this odometry "
                                       "interval before the image")


def angular_velocity(yaw_before: float, yaw_now: float, dt: float) -> float:
    """Turn rate between two odometry yaws dt seconds apart (rad/s)."""
    if not dt > 0.0:
        raise ValueError("angular_velocity needs dt > 0, got %r" % dt)
    return wrap_angle(yaw_now - yaw_before) / dt


class MotionGate:
    """Decides on odometry poses (x, y, yaw) whether to process the next image."""

    def __init__(self, options: MotionGateOptions):
        self.options = options
        self._last: Optional[Tuple[float, float, float]] = None
        self._before: Optional[Tuple[float, float, float]] = None
        self.rejected_still = 0
        self.rejected_turning = 0

    def moved_enough(self, pose: Tuple[float, float, float]) -> bool:
        if self._last is None:
            return True
        x, y, yaw = pose
        lx, ly, lyaw = self._last
        return (math.hypot(x - lx, y - ly) >= self.options.min_translation
                or abs(wrap_angle(yaw - lyaw)) >= self.options.min_rotation)

    def check(self, pose: Tuple[float, float, float], turn_rate: float = 0.0,
              commit: bool = True) -> bool:
        """True when the image at ``pose`` should be processed; then the pose becomes
        the reference for the next decision, unless ``commit`` is False: a caller that
        hands images to another thread through a :class:`LatestSlot` commits the pose
        when the image is taken (:meth:`commit`), so that an image overwritten in the
        slot, never processed, is no reference (the processed images stay the gate's
        spacing apart; an overwritten reference let two processed images lie 0.18 m and
        0.08 rad apart in perception_sim.test)."""
        if not all(math.isfinite(v) for v in pose) or not math.isfinite(turn_rate):
            raise ValueError("MotionGate: non-finite pose %r or turn rate %r"
                             % (pose, turn_rate))
        if abs(turn_rate) > self.options.max_angular_velocity:
            self.rejected_turning += 1
            return False
        if not self.moved_enough(pose):
            self.rejected_still += 1
            return False
        if commit:
            self.commit(pose)
        return True

    def commit(self, pose: Tuple[float, float, float]) -> None:
        """The image at ``pose`` goes to processing: it is the reference from now on."""
        self._before = self._last
        self._last = (float(pose[0]), float(pose[1]), float(pose[2]))

    def revert(self, pose: Tuple[float, float, float]) -> None:
        """The image that passed at ``pose`` was dropped before it was processed (no
        ground truth yet, malformed message ...): the robot has not really seen from
        there, so the previous reference comes back, unless a later image has passed
        since. Without this a robot standing still after a dropped first frame would
        never get an image processed."""
        if self._last == (float(pose[0]), float(pose[1]), float(pose[2])):
            self._last, self._before = self._before, None


class LatestSlot(Generic[T]):
    """A one-item buffer: ``put`` replaces an unprocessed item (counted in
    ``overwritten``), ``take`` waits for an item or a timeout (None)."""

    def __init__(self) -> None:
        self._cond = threading.Condition()
        self._item: Optional[T] = None
        self._closed = False
        self.overwritten = 0

    def put(self, item: T) -> None:
        with self._cond:
            if self._item is not None:
                self.overwritten += 1
            self._item = item
            self._cond.notify()

    def take(self, timeout: Optional[float] = None) -> Optional[T]:
        with self._cond:
            if self._item is None and not self._closed:
                self._cond.wait(timeout)
            item, self._item = self._item, None
            return item

    def close(self) -> None:
        with self._cond:
            self._closed = True
            self._cond.notify_all()

    @property
    def closed(self) -> bool:
        return self._closed
