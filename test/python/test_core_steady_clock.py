"""SteadyClock: sim time that jumps back 30 s at 60 s (issue 17's clock_jump) keeps a
duration measured across the jump right."""
import math

from active_object_search.core.steady_clock import SteadyClock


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
