"""2D poses, Eq. 5.16 room transfer and the circular mean, on hand-computed cases."""
import math

import numpy as np
import pytest

from active_object_search.core.geometry import (Pose2D, circular_mean, compose, inverse,
                                                quaternion_from_yaw, relative,
                                                room_to_room_transform,
                                                transfer_to_new_room, wrap_angle,
                                                yaw_from_quaternion)


def close(a, b, tol=1e-9):
    return (abs(a.x - b.x) < tol and abs(a.y - b.y) < tol
            and abs(wrap_angle(a.theta - b.theta)) < tol)


def test_wrap_angle():
    assert wrap_angle(3 * math.pi / 2) == pytest.approx(-math.pi / 2)
    assert wrap_angle(-3 * math.pi / 2) == pytest.approx(math.pi / 2)
    assert wrap_angle(0.25) == pytest.approx(0.25)
    np.testing.assert_allclose(wrap_angle(np.array([2 * math.pi, 7.0])),
                               [0.0, 7.0 - 2 * math.pi], atol=1e-12)


def test_compose_by_hand():
    # a frame at (1, 0) turned 90 deg: its local (1, 0) is the parent's (1, 1)
    assert close(compose(Pose2D(1, 0, math.pi / 2), Pose2D(1, 0, 0)),
                 Pose2D(1, 1, math.pi / 2))


def test_inverse_by_hand():
    # R(90)^T (-(1, 2)) = (-2, 1)
    assert close(inverse(Pose2D(1, 2, math.pi / 2)), Pose2D(-2, 1, -math.pi / 2))
    p = Pose2D(0.3, -1.2, 2.5)
    assert close(compose(p, inverse(p)), Pose2D())
    assert close(relative(p, compose(p, Pose2D(1, 2, 3))), Pose2D(1, 2, 3))


def test_matrix_round_trip_and_points():
    p = Pose2D(1.0, 2.0, math.pi / 2)
    assert close(Pose2D.from_matrix(p.matrix()), p)
    np.testing.assert_allclose(p.transform_points([[1.0, 0.0], [0.0, 1.0]]),
                               [[1.0, 3.0], [0.0, 2.0]], atol=1e-12)


def test_eq_5_16_room_transfer_by_hand():
    # The doorway stands at (2, 0) facing +x (out of the old room); in the new room's
    # frame the same doorway is at (5, 1) facing +y (out of the new room). The robot is
    # 0.5 m before the doorway, 0.2 m to its left, heading 0.1 rad: relative to the door
    # (-0.5, 0.2, 0.1); the flip gives (0.5, -0.2, 0.1 + pi); rotating by 90 deg and
    # adding (5, 1) gives (5.2, 1.5) with heading 0.1 + 3 pi / 2 = 0.1 - pi / 2.
    new = transfer_to_new_room(Pose2D(1.5, 0.2, 0.1), Pose2D(2, 0, 0),
                               Pose2D(5, 1, math.pi / 2))
    assert close(new, Pose2D(5.2, 1.5, 0.1 - math.pi / 2))
    # the doorway itself maps onto the new doorway, flipped
    t = room_to_room_transform(Pose2D(2, 0, 0), Pose2D(5, 1, math.pi / 2))
    assert close(compose(t, Pose2D(2, 0, 0)), Pose2D(5, 1, math.pi / 2 + math.pi))


def test_eq_5_16_there_and_back_is_identity():
    d_old, d_new = Pose2D(3.0, -1.0, 0.4), Pose2D(-2.0, 4.0, -2.0)
    p = Pose2D(2.5, -0.8, 1.0)
    back = transfer_to_new_room(transfer_to_new_room(p, d_old, d_new), d_new, d_old)
    assert close(back, p)


def test_circular_mean_by_hand():
    assert circular_mean([math.radians(350), math.radians(10)]) == pytest.approx(0.0, abs=1e-12)
    assert circular_mean([0.0, math.pi / 2]) == pytest.approx(math.pi / 4)
    # weights 3:1 between 0 and 90 deg: atan2(1, 3)
    assert circular_mean([0.0, math.pi / 2], [3, 1]) == pytest.approx(math.atan2(1, 3))
    assert abs(circular_mean([math.pi - 0.1, -math.pi + 0.1])) == pytest.approx(math.pi)


def test_circular_mean_rejects_undefined():
    with pytest.raises(ValueError):
        circular_mean([])
    with pytest.raises(ValueError, match="cancel"):
        circular_mean([0.0, math.pi])
    with pytest.raises(ValueError, match="weights"):
        circular_mean([0.0, 1.0], [1.0])


def test_quaternion_yaw():
    q = quaternion_from_yaw(0.7)
    assert q == pytest.approx((0.0, 0.0, math.sin(0.35), math.cos(0.35)))
    assert yaw_from_quaternion(*q) == pytest.approx(0.7)


def test_point_segment_distances_by_hand():
    from active_object_search.core.geometry import point_segment_distances
    # segment (0,0)-(4,0); (1,2) is 2 above t = 0.25; (6,3) is past the end: 3-4-5
    # triangle; the zero-length segment at (1,1) is a point
    d, t = point_segment_distances([[1, 2], [6, 3]], [[0, 0], [1, 1]], [[4, 0], [1, 1]])
    np.testing.assert_allclose(d, [[2.0, 1.0], [math.hypot(2, 3), math.hypot(5, 2)]])
    np.testing.assert_allclose(t, [[0.25, 0.0], [1.0, 0.0]])
