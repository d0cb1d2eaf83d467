"""Sim time made monotone across jumps back (ROS-free).

A simulator restarted or a bag looped sets ``/clock`` back (issue 17's ``clock_jump``);
durations measured as differences of sim time then come out negative or short by the
jump, and ``rospy.sleep`` raises ``ROSTimeMovedBackwardsException``. A
:class:`SteadyClock` fed every sim time read adds each jump back to an offset, so its
readings keep counting from where they were (the high-level planner's search time and
time limit use it)."""
from __future__ import annotations

import math
import time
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


class Timeout:
    """A wait that ends once ``seconds`` have passed on both clocks: sim time (its steps
    forward summed, a jump back ignored) and the wall's monotonic clock.

    Sim time alone is no measure of a wait for another node: before the stack is up the
    simulator runs free (``rate_factor: 0``, at 30 times real time when nothing else
    runs), and in fault_benchmark's empty_scan run 1 at 6dcaa61 the high-level planner's
    30 s of sim time for the mapping node's service were 1.6 s of wall time; the node
    offered it 0.15 s later. Wall time alone would cut a wait short when sim time runs
    slower than real time."""

    def __init__(self, seconds: float, sim_now: float, wall=None) -> None:
        self.seconds = float(seconds)
        self._wall = wall if wall is not None else time.monotonic
        self._wall0 = self._wall()
        self._sim_last = float(sim_now)
        self.sim_elapsed = 0.0

    def wall_elapsed(self) -> float:
        return self._wall() - self._wall0

    def expired(self, sim_now: float) -> bool:
        t = float(sim_now)
        if math.isfinite(t):
            if t > self._sim_last:
                self.sim_elapsed += t - self._sim_last
            self._sim_last = t
        return self.sim_elapsed > self.seconds and self.wall_elapsed() > self.seconds

    def describe(self) -> str:
        """"wait_timeout 5.0 s (51.2 s sim time, 5.0 s wall time)": for messages."""
        return "wait_timeout %.1f s (%.1f s sim time, %.1f s wall time)" % (
            self.seconds, self.sim_elapsed, self.wall_elapsed())
