"""Sim time made monotone across jumps back (ROS-free).

A simulator restarted or a bag looped sets ``/clock`` back (issue 17's ``clock_jump``);
durations measured as differences of sim time then come out negative or short by the
jump, and ``rospy.sleep`` raises ``ROSTimeMovedBackwardsException``. A
:class:`SteadyClock` fed every sim time read adds each jump back to an offset, so its
readings keep counting from where they were (the high-level planner's search time and
time limit use it)."""
from __future__ import annotations

import math
from typing import Optional


class SteadyClock:
    def __init__(self) -> None:
        self.offset = 0.0          # [s] summed jumps back
        self.jumps = 0
        self._last: Optional[float] = None

    def __call__(self, t: float) -> float:
        """The steady reading for sim time ``t`` [s]; a ``t`` below the previous one is a
        jump back by the difference (NaN is ignored: the last reading is returned)."""
        t = float(t)
        if not math.isfinite(t):
            return (self._last if self._last is not None else 0.0) + self.offset
        if self._last is not None and t < self._last:
            self.offset += self._last - t
            self.jumps += 1
        self._last = t
        return t + self.offset
