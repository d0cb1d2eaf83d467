"""aligned_stamp (nodes/steady_actionlib.py): after the sim clock went back (issue 17's
clock_jump), a new goal is stamped before the goal that ran before it; actionlib's
SimpleActionServer would cancel it as an old one. Its stamp is lifted to the latest
goal stamp that lies in the clock's future, and left alone otherwise."""
from active_object_search.nodes.steady_actionlib import aligned_stamp


def test_a_goal_after_a_jump_back_is_ordered_after_the_old_ones():
    # the running task came at 31 s, the clock went back to 1 s, the new goal is at 1.5 s
    assert aligned_stamp(1.5, [31.0, None], now=1.6) == 31.0
    assert aligned_stamp(1.5, [31.0, 20.0], now=1.6) == 31.0


def test_without_a_jump_nothing_changes():
    # an old goal (stamped before the current one, which is not in the future) stays
    # old, so the simple server still refuses goals that really are out of date
    assert aligned_stamp(5.0, [10.0, None], now=12.0) == 5.0
    assert aligned_stamp(15.0, [10.0], now=15.0) == 15.0
    assert aligned_stamp(2.0, [], now=3.0) == 2.0
    assert aligned_stamp(2.0, [None, None], now=3.0) == 2.0
    # a newer goal than the one in the future keeps its own stamp
    assert aligned_stamp(40.0, [31.0], now=1.6) == 40.0
