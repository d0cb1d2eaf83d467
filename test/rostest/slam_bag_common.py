"""Helpers shared by the slam_node bag rostests (slam_node_check.py,
slam_node_bad_odometry_check.py) and the odometry relay (odometry_corruptor.py): planar
poses from tf, the systematic odometry error the relay applies, and the relation error of
the poses in a tf buffer."""
import math

import numpy as np
import rospy

BAG_END = 976052974.83  # last stamp in slam_intel_head.bag (rosbag info)


def yaw_of(q) -> float:
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def pose_of(tf) -> np.ndarray:
    t = tf.transform
    return np.array([t.translation.x, t.translation.y, yaw_of(t.rotation)])


def relative(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """b in the frame of a, the angle wrapped to [-pi, pi)."""
    c, s = math.cos(a[2]), math.sin(a[2])
    dx, dy = b[0] - a[0], b[1] - a[1]
    dth = (b[2] - a[2] + math.pi) % (2 * math.pi) - math.pi
    return np.array([c * dx + s * dy, -s * dx + c * dy, dth])


def compose(a: np.ndarray, u: np.ndarray) -> np.ndarray:
    c, s = math.cos(a[2]), math.sin(a[2])
    return np.array([a[0] + c * u[0] - s * u[1], a[1] + s * u[0] + c * u[1], a[2] + u[2]])


class OdometryCorruption:
    """A deterministic systematic odometry error: each increment between two consecutive
    odometry poses, in the robot frame, has its translation scaled by ``scale`` and gains
    ``drift`` rad of heading per metre it translates (a wheel diameter and a wheel base
    both miscalibrated). The first pose is kept; every later one is the corrupted poses'
    chain."""

    def __init__(self, scale: float, drift: float):
        self.scale, self.drift = scale, drift
        self._last_true = None
        self._last_out = None

    def __call__(self, pose: np.ndarray) -> np.ndarray:
        pose = np.asarray(pose, dtype=float)
        if self._last_true is None:
            out = pose.copy()
        else:
            u = relative(self._last_true, pose)
            dist = math.hypot(u[0], u[1])
            out = compose(self._last_out, np.array(
                [self.scale * u[0], self.scale * u[1], u[2] + self.drift * dist]))
        self._last_true, self._last_out = pose, out
        return out


def pose_at(buffer, target: str, source: str, stamp: float, held: str = None) -> np.ndarray:
    """Pose of ``source`` in ``target`` at ``stamp`` from ``buffer``. With ``held`` (a frame
    between them, e.g. odom for map -> base_link), target -> held is taken at ``stamp`` or
    at its latest sample if that is older, and composed with held -> source at ``stamp``: for
    a transform that holds its value between updates (slam_node's map -> odom), whose last
    sample can lie a tick before the end of a bag."""
    t = rospy.Time.from_sec(stamp)
    if held is None:
        return pose_of(buffer.lookup_transform(target, source, t))
    latest = buffer.lookup_transform(target, held, rospy.Time(0)).header.stamp
    outer = pose_of(buffer.lookup_transform(target, held, min(t, latest)))
    return compose(outer, pose_of(buffer.lookup_transform(held, source, t)))


def relation_errors(buffer, relations: np.ndarray, target: str, source: str = "base_link",
                    held: str = None):
    """Translational [m] and rotational [rad] error of each ground-truth relation (rows t1 t2
    x y z roll pitch yaw) with the poses of ``source`` in ``target`` that ``buffer`` holds at
    t1 and t2 (``held``: see pose_at): two arrays."""
    trans, rot = [], []
    for t1, t2, dx, dy, _, _, _, dyaw in relations:
        a = pose_at(buffer, target, source, t1, held)
        b = pose_at(buffer, target, source, t2, held)
        d = relative(a, b) - np.array([dx, dy, dyaw])
        trans.append(math.hypot(d[0], d[1]))
        rot.append(abs((d[2] + math.pi) % (2 * math.pi) - math.pi))
    return np.array(trans), np.array(rot)
