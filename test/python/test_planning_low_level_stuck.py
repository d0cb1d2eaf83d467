"""The low-level tasks' no-motion watchdog (6.7.3's "no movement for some time")."""
import math

from active_object_search.core.geometry import Pose2D
from active_object_search.planning.low_level.stuck import StuckWatchdog


def test_standing_robot_is_stuck_after_the_timeout_only():
    w = StuckWatchdog(20.0)
    w.reset(100.0, Pose2D(1.0, 2.0, 0.0))
    for t in range(100, 121):
        w.update(float(t), Pose2D(1.0, 2.0, 0.0))
    assert not w.stuck(120.0)          # 20 s exactly: not yet (strictly more)
    assert w.stuck(120.5)


def test_motion_or_a_turn_rearms_it_and_small_jitter_does_not():
    w = StuckWatchdog(20.0, 0.0, distance=0.1, angle=0.2)
    w.reset(0.0, Pose2D(0.0, 0.0, 0.0))
    w.update(15.0, Pose2D(0.09, 0.0, 0.19))     # 0.09 m, 0.19 rad: below both
    assert w.stuck(20.5)
    w.update(19.0, Pose2D(0.0, 0.11, 0.0))      # 0.11 m from the reference
    assert not w.stuck(38.0) and w.stuck(39.5)
    w.update(30.0, Pose2D(0.0, 0.11, -0.21))    # a turn of 0.21 rad, across 0 rad
    assert not w.stuck(49.0) and w.stuck(50.5)
    w.update(40.0, Pose2D(0.0, 0.11, math.pi - 0.05))  # wrap: far from -0.21
    assert not w.stuck(59.0)


def test_no_pose_keeps_counting_and_the_first_pose_becomes_the_reference():
    w = StuckWatchdog(5.0, now=0.0)
    w.update(3.0, None)
    assert w.stuck(5.5)                 # no pose since the reset: still counting
    w.update(6.0, Pose2D(1.0, 1.0, 0.0))
    assert not w.stuck(10.0) and w.stuck(11.5)


def test_a_move_goal_ended_by_someone_else_is_a_failed_goal():
    # issue 17's goal_never_succeeds fault cancels move_base goals from outside: they end
    # PREEMPTED (or RECALLED while pending); the loops must count them as failed goals
    from actionlib_msgs.msg import GoalStatus
    from active_object_search.planning.low_level.stuck import move_goal_failed
    for state in (GoalStatus.ABORTED, GoalStatus.REJECTED, GoalStatus.PREEMPTED,
                  GoalStatus.RECALLED, GoalStatus.LOST):
        assert move_goal_failed(state), state
    for state in (GoalStatus.PENDING, GoalStatus.ACTIVE, GoalStatus.SUCCEEDED,
                  GoalStatus.PREEMPTING, GoalStatus.RECALLING):
        assert not move_goal_failed(state), state
