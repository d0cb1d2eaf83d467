"""Recovery behaviours on a simulated unicycle: limits, distances, refusals."""
import math

import numpy as np
import pytest

from active_object_search.core.geometry import Pose2D
from active_object_search.navigation.recovery import (BackupRecovery, ClearRecovery,
                                                      RotateRecovery)

from test_nav_controller import unicycle

DT = 0.1


def run(behavior, pose, t_max=60.0):
    behavior.start(pose)
    v = w = 0.0
    log = []
    t = 0.0
    while t < t_max:
        v_new, w_new, done = behavior.step(pose, DT, v, w)
        log.append((v_new, w_new))
        if done:
            return pose, log, t
        v, w = v_new, w_new
        pose = unicycle(pose, v, w, DT)
        t += DT
    return pose, log, None


def test_rotate_turns_once_within_limits():
    pose, log, t = run(RotateRecovery(0.5, 1.0), Pose2D(1.0, 2.0, 0.3))
    assert t is not None
    w = np.array([c[1] for c in log])
    assert np.all(np.abs(w) <= 0.5 + 1e-9)
    assert np.all(np.abs(np.diff(np.append(0.0, w))) <= 1.0 * DT + 1e-9)
    turned = float(np.sum(w[:-1]) * DT)
    assert turned == pytest.approx(2 * math.pi, abs=0.1)
    # 2 pi at 0.5 rad/s is 12.6 s, plus speeding up and braking
    assert 12.5 < t < 15.0
    assert (pose.x, pose.y) == (1.0, 2.0)


def test_backup_reverses_the_distance_when_free():
    pose, log, t = run(BackupRecovery(0.15, 0.1, 0.5, lambda pts: True), Pose2D(0, 0, 0))
    assert t is not None and all(v <= 0.0 for v, _ in log)
    assert pose.x == pytest.approx(-0.15, abs=0.02) and pose.y == 0.0


def test_backup_refuses_when_the_way_back_is_blocked():
    seen = []

    def is_free(pts):
        seen.append(pts)
        return False

    pose, log, t = run(BackupRecovery(0.15, 0.1, 0.5, is_free), Pose2D(1.0, 1.0, math.pi / 2))
    assert t == 0.0 and pose == Pose2D(1.0, 1.0, math.pi / 2)
    # the checked points lie behind the robot (facing +y: behind is -y), up to 0.15 m
    np.testing.assert_allclose(seen[0][-1], [1.0, 0.85], atol=1e-12)


def test_clear_calls_back_once_and_finishes():
    calls = []
    _, log, t = run(ClearRecovery(lambda: calls.append(1)), Pose2D())
    assert calls == [1] and t == 0.0 and log == [(0.0, 0.0)]
