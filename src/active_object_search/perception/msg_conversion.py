"""Pure conversions between ROS messages and the perception cores' numpy types.

No rospy here (the message classes are plain Python); each function has a unit test.
"""
from __future__ import annotations

import math

import numpy as np

from sensor_msgs.msg import Image, LaserScan, PointCloud2, PointField

_NP_TYPES = {PointField.INT8: "i1", PointField.UINT8: "u1", PointField.INT16: "i2",
             PointField.UINT16: "u2", PointField.INT32: "i4", PointField.UINT32: "u4",
             PointField.FLOAT32: "f4", PointField.FLOAT64: "f8"}


def check_cloud_layout(msg: PointCloud2) -> None:
    """Raise ValueError when the cloud's header cannot describe its data (no x / y / z
    field or one of an unsupported type, steps that do not fit the width, fewer bytes
    than height x row_step): the checks of :func:`cloud_to_array` without reading the
    points, cheap enough for every message (door_detection runs it before its motion
    gate, so a bad cloud is counted while the robot stands)."""
    fields = {f.name: f for f in msg.fields}
    missing = [n for n in "xyz" if n not in fields]
    if missing:
        raise ValueError("point cloud has no %s field(s) (fields: %s)"
                         % (", ".join(missing), ", ".join(fields) or "none"))
    for n in "xyz":
        f = fields[n]
        if f.datatype not in _NP_TYPES or f.count != 1:
            raise ValueError("point field %s: unsupported datatype %d / count %d"
                             % (n, f.datatype, f.count))
    h, w = int(msg.height), int(msg.width)
    if msg.point_step <= 0 or msg.row_step < w * msg.point_step:
        raise ValueError("point cloud with point_step %d, row_step %d for width %d"
                         % (msg.point_step, msg.row_step, w))
    need = msg.row_step * h
    if len(msg.data) < need:
        raise ValueError("point cloud data has %d bytes, %d x %d points need %d"
                         % (len(msg.data), h, w, need))


def cloud_to_array(msg: PointCloud2) -> np.ndarray:
    """x, y, z of a PointCloud2 as float32 (height, width, 3) (NaN kept), in one
    vectorised read of the buffer through a structured dtype; ValueError as
    :func:`check_cloud_layout`."""
    check_cloud_layout(msg)
    fields = {f.name: f for f in msg.fields}
    order = ">" if msg.is_bigendian else "<"
    names, formats, offsets = [], [], []
    for n in "xyz":
        f = fields[n]
        names.append(n)
        formats.append(order + _NP_TYPES[f.datatype])
        offsets.append(f.offset)
    dtype = np.dtype({"names": names, "formats": formats, "offsets": offsets,
                      "itemsize": msg.point_step})
    h, w = int(msg.height), int(msg.width)
    need = msg.row_step * h
    rows = np.frombuffer(bytes(msg.data[:need]), dtype=np.uint8).reshape(h, msg.row_step)
    packed = np.ascontiguousarray(rows[:, :w * msg.point_step]).view(dtype).reshape(h, w)
    out = np.empty((h, w, 3), np.float32)
    for i, n in enumerate("xyz"):
        out[..., i] = packed[n]
    return out


def image_to_rgb(msg: Image) -> np.ndarray:
    """(H, W, 3) uint8 RGB from an rgb8, bgr8, rgba8, bgra8 or mono8 image."""
    enc = msg.encoding.lower()
    channels = {"rgb8": 3, "bgr8": 3, "rgba8": 4, "bgra8": 4, "mono8": 1}.get(enc)
    if channels is None:
        raise ValueError("image encoding %r not supported (rgb8, bgr8, rgba8, bgra8, mono8)"
                         % msg.encoding)
    h, w = int(msg.height), int(msg.width)
    if msg.step < w * channels or len(msg.data) < msg.step * h:
        raise ValueError("image %dx%d %s with step %d and %d bytes is truncated"
                         % (w, h, enc, msg.step, len(msg.data)))
    rows = np.frombuffer(bytes(msg.data[:msg.step * h]), np.uint8).reshape(h, msg.step)
    px = rows[:, :w * channels].reshape(h, w, channels)
    if channels == 1:
        return np.repeat(px, 3, axis=2)
    if enc.startswith("bgr"):
        px = px[..., 2::-1]
    return np.ascontiguousarray(px[..., :3])


def quaternion_to_matrix(x: float, y: float, z: float, w: float) -> np.ndarray:
    """3x3 rotation of a unit quaternion (normalised here)."""
    n = math.sqrt(x * x + y * y + z * z + w * w)
    if n == 0.0 or not math.isfinite(n):
        raise ValueError("invalid quaternion (%g, %g, %g, %g)" % (x, y, z, w))
    x, y, z, w = x / n, y / n, z / n, w / n
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def transform_to_matrix(transform) -> np.ndarray:
    """4x4 matrix of a geometry_msgs/Transform (or TransformStamped)."""
    t = getattr(transform, "transform", transform)
    m = np.eye(4)
    q = t.rotation
    m[:3, :3] = quaternion_to_matrix(q.x, q.y, q.z, q.w)
    m[:3, 3] = [t.translation.x, t.translation.y, t.translation.z]
    return m


def yaw_of_matrix(m: np.ndarray) -> float:
    """Heading (rotation about z) of a 3x3 or 4x4 transform."""
    return math.atan2(m[1, 0], m[0, 0])


def apply(m: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Points (..., 3) through a 4x4 transform."""
    p = np.asarray(points, dtype=np.float64)
    return p @ m[:3, :3].T + m[:3, 3]


def filtered_scan_message(raw: LaserScan, out) -> LaserScan:
    """/scan_filtered for ``raw`` and the scan filter core's result ``out``
    (perception.scan_filter.filter_scan): the kept beams, their angles, and the matching
    intensities when the raw scan has one per beam."""
    res = LaserScan()
    res.header = raw.header
    res.angle_min = out.angle_min
    res.angle_max = out.angle_max
    res.angle_increment = raw.angle_increment
    res.time_increment = raw.time_increment
    res.scan_time = raw.scan_time
    res.range_min = raw.range_min
    res.range_max = raw.range_max
    res.ranges = out.ranges.tolist()
    if len(raw.intensities) == len(raw.ranges):
        res.intensities = list(raw.intensities[out.first_beam:
                                               out.first_beam + out.ranges.size])
    return res
