"""2D pose algebra shared by mapping, planners, perception and the simulator.

A pose ``(x, y, theta)`` is the rigid transform that maps points from the pose's own frame
into its parent frame: ``p_parent = R(theta) p_local + (x, y)``. Composition ``a * b``
(:func:`compose`) is "b expressed in a's frame, brought into a's parent".
"""
from __future__ import annotations

import dataclasses
import math
from typing import Iterable, Sequence, Tuple

import numpy as np


def wrap_angle(angle):
    """Angle(s) wrapped into [-pi, pi); arrays stay arrays, scalars become floats."""
    if isinstance(angle, np.ndarray):
        return (angle + math.pi) % (2.0 * math.pi) - math.pi
    return float((angle + math.pi) % (2.0 * math.pi) - math.pi)


@dataclasses.dataclass(frozen=True)
class Pose2D:
    x: float = 0.0
    y: float = 0.0
    theta: float = 0.0

    def __mul__(self, other: "Pose2D") -> "Pose2D":
        return compose(self, other)

    def inverse(self) -> "Pose2D":
        return inverse(self)

    def as_tuple(self) -> Tuple[float, float, float]:
        return (self.x, self.y, self.theta)

    def matrix(self) -> np.ndarray:
        """3x3 homogeneous matrix of the pose."""
        c, s = math.cos(self.theta), math.sin(self.theta)
        return np.array([[c, -s, self.x], [s, c, self.y], [0.0, 0.0, 1.0]])

    @staticmethod
    def from_matrix(m: np.ndarray) -> "Pose2D":
        return Pose2D(float(m[0, 2]), float(m[1, 2]), math.atan2(m[1, 0], m[0, 0]))

    def transform_points(self, points: np.ndarray) -> np.ndarray:
        """(N, 2) points in this pose's frame -> parent frame."""
        pts = np.asarray(points, dtype=float).reshape(-1, 2)
        c, s = math.cos(self.theta), math.sin(self.theta)
        rot = np.array([[c, -s], [s, c]])
        return pts @ rot.T + np.array([self.x, self.y])

    def distance_to(self, other: "Pose2D") -> float:
        return math.hypot(other.x - self.x, other.y - self.y)


def compose(a: Pose2D, b: Pose2D) -> Pose2D:
    """a * b."""
    c, s = math.cos(a.theta), math.sin(a.theta)
    return Pose2D(a.x + c * b.x - s * b.y, a.y + s * b.x + c * b.y,
                  wrap_angle(a.theta + b.theta))


def inverse(a: Pose2D) -> Pose2D:
    """a^-1, so that compose(a, inverse(a)) is the identity."""
    c, s = math.cos(a.theta), math.sin(a.theta)
    return Pose2D(-c * a.x - s * a.y, s * a.x - c * a.y, wrap_angle(-a.theta))


def relative(a: Pose2D, b: Pose2D) -> Pose2D:
    """b expressed in the frame of a: a^-1 * b."""
    return compose(inverse(a), b)


T_FLIP = Pose2D(0.0, 0.0, math.pi)
"""The 180 deg rotation T_flip of Eq. 5.16."""


def transfer_to_new_room(pose_old: Pose2D, door_old: Pose2D, door_new: Pose2D) -> Pose2D:
    """Eq. 5.16: P_new = P_D_new * T_flip * P_D_old^-1 * P_old.

    ``door_old`` and ``door_new`` are the poses of the same doorway in the old and the new
    room's map frame; each faces out of its own room, hence the flip.
    """
    return compose(compose(compose(door_new, T_FLIP), inverse(door_old)), pose_old)


def room_to_room_transform(door_old: Pose2D, door_new: Pose2D) -> Pose2D:
    """The transform taking old-room map coordinates to new-room map coordinates
    (the operator of Eq. 5.16 without the particle pose)."""
    return compose(compose(door_new, T_FLIP), inverse(door_old))


def circular_mean(angles: Iterable[float], weights: Sequence[float] = None) -> float:
    """Mean orientation as the angle of the mean of the unit vectors (Sec. 6.5.2,
    doorway running average). Raises ValueError for no angles or a zero resultant
    (e.g. two opposite angles), where no mean orientation exists."""
    a = np.asarray(list(angles), dtype=float)
    if a.size == 0:
        raise ValueError("circular_mean of no angles")
    w = np.ones_like(a) if weights is None else np.asarray(weights, dtype=float)
    if w.shape != a.shape:
        raise ValueError("circular_mean: %d weights for %d angles" % (w.size, a.size))
    sx, sy = float(np.sum(w * np.cos(a))), float(np.sum(w * np.sin(a)))
    if math.hypot(sx, sy) < 1e-12 * max(1.0, float(np.sum(np.abs(w)))):
        raise ValueError("circular_mean: the angles cancel out, no mean orientation")
    return math.atan2(sy, sx)


def yaw_from_quaternion(x: float, y: float, z: float, w: float) -> float:
    """Yaw (rotation about z) of a unit quaternion."""
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def quaternion_from_yaw(yaw: float) -> Tuple[float, float, float, float]:
    """(x, y, z, w) of a rotation by ``yaw`` about z."""
    return (0.0, 0.0, math.sin(yaw / 2.0), math.cos(yaw / 2.0))


def point_segment_distances(points: np.ndarray, starts: np.ndarray,
                            ends: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
    """Distances of (N, 2) ``points`` to M segments ``starts[j] -> ends[j]`` and the
    parameter t in [0, 1] of each closest point: two (N, M) arrays. A zero-length segment
    is its start point (t = 0)."""
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    a = np.asarray(starts, dtype=float).reshape(-1, 2)
    ab = np.asarray(ends, dtype=float).reshape(-1, 2) - a
    l2 = np.sum(ab * ab, axis=1)
    ap = pts[:, None, :] - a[None]
    t = np.where(l2 > 0.0, np.einsum("nmk,mk->nm", ap, ab) / np.where(l2 > 0.0, l2, 1.0), 0.0)
    t = np.clip(t, 0.0, 1.0)
    diff = ap - t[..., None] * ab[None]
    return np.hypot(diff[..., 0], diff[..., 1]), t
