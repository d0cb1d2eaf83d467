"""SteadyClock: sim time that jumps back 30 s at 60 s (issue 17's clock_jump) keeps a
duration measured across the jump right."""
import math

from active_object_search.core.steady_clock import SteadyClock, Timeout


def test_a_jump_back_is_added_to_the_offset():
    c = SteadyClock()
    assert c(10.0) == 10.0
    assert c(60.0) == 60.0
    assert c(30.0) == 60.0            # back 30 s: the reading goes on from 60
    assert c(35.0) == 65.0            # and counts on
    assert (c.jumps, c.offset) == (1, 30.0)
    assert c(35.0) == 65.0            # equal time is no jump
    assert c(20.0) == 65.0 and c.jumps == 2
    assert c(math.nan) == 65.0 and c.jumps == 2


def test_forward_jumps_count_as_time():
    c = SteadyClock()
    c(1.0)
    assert c(100.0) == 100.0 and c.jumps == 0


class FakeWall:
    def __init__(self) -> None:
        self.t = 100.0

    def __call__(self) -> float:
        return self.t


def test_a_timeout_needs_both_clocks():
    # 30 s: sim time running 30 times faster (the free-running simulator before the stack
    # is up) is 30 s of sim time after 1 s of wall time: not yet expired
    wall = FakeWall()
    t = Timeout(30.0, 0.0, wall)
    wall.t += 1.0
    assert not t.expired(30.5)
    wall.t += 29.5                    # 30.5 s of wall time
    assert t.expired(900.0)
    assert t.describe() == "wait_timeout 30.0 s (900.0 s sim time, 30.5 s wall time)"
    # sim time slower than the wall's: 40 s of wall time, 20 s of sim time
    slow = Timeout(30.0, 5.0, wall)
    wall.t += 40.0
    assert not slow.expired(25.0)
    assert slow.expired(35.5)


def test_a_timeout_ignores_a_clock_jump_back():
    # 10 s forward, back 50 s (a looped bag), 15 s forward again: 25 s of sim time
    wall = FakeWall()
    t = Timeout(20.0, 100.0, wall)
    wall.t += 60.0
    assert not t.expired(110.0)
    assert not t.expired(60.0)
    assert not t.expired(math.nan)
    assert t.expired(75.0)
    assert t.sim_elapsed == 25.0
