"""The message-level faults as pure functions (docs/reliability.md, "Fault injection").

Each function takes a message (a generated ROS message or anything with the same
fields: ``ranges``, ``data``, ``header.stamp`` ...) and returns a *new* message; the input
is never changed, so a message can be mangled and also passed on unchanged (a duplicate).
Only the fields a function names are new objects; the others are shared with the input.
No ROS import: stamps are rebuilt with their own type (``genpy.Time`` or
``rospy.Time``) from nanoseconds.
"""
from __future__ import annotations

import copy
import math
from typing import Any, Iterable, List, Optional, Sequence, Tuple

import numpy as np

#: PointField datatypes the NaN burst can write (FLOAT32, FLOAT64)
_FLOAT_TYPES = {7: "f4", 8: "f8"}


def _copy(msg: Any) -> Any:
    return copy.copy(msg)


def _copy_header(msg: Any) -> Any:
    out = _copy(msg)
    out.header = _copy(msg.header)
    return out


def burst_indices(n: int, first: int, last: Optional[int]) -> range:
    """Indices first..last (inclusive; ``last`` None: to the end) clipped to ``n``."""
    stop = n if last is None else min(n, last + 1)
    return range(min(first, n), max(stop, min(first, n)))


# ------------------------------------------------------------------ NaN / inf bursts
def scan_nonfinite(msg: Any, first: int, last: Optional[int], value: float) -> Any:
    """LaserScan with ranges first..last (inclusive, clipped) set to ``value``."""
    out = _copy(msg)
    ranges = list(msg.ranges)
    for i in burst_indices(len(ranges), first, last):
        ranges[i] = value
    out.ranges = ranges
    return out


def cloud_field_offsets(msg: Any, fields: Sequence[str]) -> List[Tuple[int, str]]:
    """(byte offset in a point, numpy dtype) of each named float field; ValueError when
    a field is missing or no float32/float64."""
    by_name = {f.name: f for f in msg.fields}
    out = []
    for name in fields:
        f = by_name.get(name)
        if f is None:
            raise ValueError("cloud has no field %r (fields: %s)"
                             % (name, ", ".join(by_name) or "none"))
        if f.datatype not in _FLOAT_TYPES:
            raise ValueError("cloud field %r has datatype %d, not FLOAT32 or FLOAT64"
                             % (name, f.datatype))
        dtype = (">" if msg.is_bigendian else "<") + _FLOAT_TYPES[f.datatype]
        out.append((int(f.offset), dtype))
    return out


def cloud_nonfinite(msg: Any, first: int, last: Optional[int], value: float,
                    fields: Sequence[str] = ("x", "y", "z")) -> Any:
    """PointCloud2 with the named fields of points first..last (inclusive, row-major
    index over width x height, clipped) set to ``value``; the layout is kept. A point
    (or field) that the data does not hold whole is left alone."""
    offsets = [(off, np.array(value, dtype=dtype).tobytes()) for off, dtype in
               cloud_field_offsets(msg, fields)]
    data = bytearray(msg.data)
    width, height = int(msg.width), int(msg.height)
    row_step, point_step = int(msg.row_step), int(msg.point_step)
    indices = burst_indices(width * height, first, last)
    if indices.stop > indices.start:
        # only rows and columns that start inside the data (the sizes may promise
        # 2^64 points that a short message does not hold; a step of 0 repeats one)
        rows = min(height, -(-len(data) // row_step) if row_step else 1)
        cols = min(width, -(-len(data) // point_step) if point_step else 1)
        i0, i1 = indices.start, indices.stop - 1
        for r in range(i0 // width, min(i1 // width, rows - 1) + 1):
            c0 = i0 - r * width if r == i0 // width else 0
            c1 = min(i1 - r * width if r == i1 // width else width - 1, cols - 1)
            for c in range(c0, c1 + 1):
                base = r * row_step + c * point_step
                for off, raw in offsets:
                    at = base + off
                    if at + len(raw) <= len(data):
                        data[at:at + len(raw)] = raw
    out = _copy(msg)
    out.data = bytes(data)
    return out


# ------------------------------------------------------------------ empty
def scan_empty(msg: Any) -> Any:
    """LaserScan without beams (ranges and intensities empty, angles kept)."""
    out = _copy(msg)
    out.ranges = []
    out.intensities = []
    return out


def cloud_empty(msg: Any) -> Any:
    """PointCloud2 with no points: width, height, row_step 0 and no data (fields kept)."""
    out = _copy(msg)
    out.width = out.height = out.row_step = 0
    out.data = b""
    return out


def image_empty(msg: Any) -> Any:
    """Image with no pixels: width, height, step 0 and no data (encoding kept)."""
    out = _copy(msg)
    out.width = out.height = out.step = 0
    out.data = b""
    return out


# ------------------------------------------------------------------ truncated
def truncated_length(n: int, fraction: Optional[float], count: Optional[int]) -> int:
    """How many of ``n`` items a truncation keeps: floor(n * fraction) or min(count, n)."""
    if fraction is not None:
        return int(math.floor(n * fraction))
    return min(int(count), n)


def scan_truncate(msg: Any, fraction: Optional[float] = None,
                  count: Optional[int] = None) -> Any:
    """LaserScan whose ranges (and intensities, if any) stop after the kept beams;
    angle_min, angle_max, angle_increment unchanged, so they promise more beams."""
    out = _copy(msg)
    keep = truncated_length(len(msg.ranges), fraction, count)
    out.ranges = list(msg.ranges[:keep])
    out.intensities = list(msg.intensities[:keep])
    return out


def bytes_truncate(msg: Any, fraction: Optional[float] = None,
                   count: Optional[int] = None) -> Any:
    """PointCloud2 or Image whose data stops after the kept bytes (``count`` bytes, or
    floor(len * fraction)); width, height, steps unchanged."""
    out = _copy(msg)
    keep = truncated_length(len(msg.data), fraction, count)
    out.data = bytes(msg.data[:keep])
    return out


# ------------------------------------------------------------------ wrong size
def scan_wrong_size(msg: Any, delta: int, fill: float = 1.0) -> Any:
    """LaserScan with ``delta`` beams of range ``fill`` appended (delta > 0) or the last
    -delta beams removed (delta < 0), angles unchanged; intensities, if any, follow
    (0 for added beams)."""
    out = _copy(msg)
    ranges = list(msg.ranges)
    intens = list(msg.intensities)
    if delta > 0:
        ranges += [fill] * delta
        if intens:
            intens += [0.0] * delta
    else:
        ranges = ranges[:max(0, len(ranges) + delta)]
        intens = intens[:max(0, len(intens) + delta)]
    out.ranges = ranges
    out.intensities = intens
    return out


UINT32_MAX = 2 ** 32 - 1


def _uint32(value: int) -> int:
    """``value`` clipped to a uint32 field's range (or the message cannot be sent)."""
    return min(max(0, int(value)), UINT32_MAX)


def cloud_wrong_size(msg: Any, delta: int) -> Any:
    """PointCloud2 that declares ``delta`` more points per row (width + delta, row_step
    following; both clipped to the uint32 range) than its data holds."""
    out = _copy(msg)
    out.width = _uint32(int(msg.width) + delta)
    out.row_step = _uint32(out.width * int(msg.point_step))
    return out


def image_wrong_size(msg: Any, delta: int) -> Any:
    """Image that declares ``delta`` more pixels per row (width + delta, step following
    at the same bytes per pixel; both clipped to the uint32 range) than its data
    holds."""
    out = _copy(msg)
    bpp = int(msg.step) // int(msg.width) if int(msg.width) else 0
    out.width = _uint32(int(msg.width) + delta)
    out.step = _uint32(out.width * bpp)
    return out


# ------------------------------------------------------------------ odometry jumps
def jump_pose(x: float, y: float, yaw: float, dx: float, dy: float,
              dyaw: float) -> Tuple[float, float, float]:
    """The planar pose (x, y, yaw) after the jump J = (dx, dy, dyaw) composed on the
    left (J * pose: the odom frame's content moves by J)."""
    c, s = math.cos(dyaw), math.sin(dyaw)
    yaw2 = math.atan2(math.sin(yaw + dyaw), math.cos(yaw + dyaw))
    return dx + c * x - s * y, dy + s * x + c * y, yaw2


def _quat_mul_z(q: Any, dyaw: float) -> Tuple[float, float, float, float]:
    """(x, y, z, w) of rotation(z, dyaw) * q."""
    hz, hw = math.sin(dyaw / 2.0), math.cos(dyaw / 2.0)
    x, y, z, w = q.x, q.y, q.z, q.w
    return (hw * x - hz * y, hw * y + hz * x, hw * z + hz * w, hw * w - hz * z)


def _jumped(position: Any, orientation: Any, dx: float, dy: float, dyaw: float,
            make_position, make_orientation) -> Tuple[Any, Any]:
    c, s = math.cos(dyaw), math.sin(dyaw)
    p = make_position(position)
    p.x = dx + c * position.x - s * position.y
    p.y = dy + s * position.x + c * position.y
    q = make_orientation(orientation)
    q.x, q.y, q.z, q.w = _quat_mul_z(orientation, dyaw)
    return p, q


def odometry_jump(msg: Any, dx: float, dy: float, dyaw: float) -> Any:
    """nav_msgs/Odometry whose pose is J * pose (the twist, in the child frame, kept;
    the covariance kept)."""
    out = _copy(msg)
    out.pose = _copy(msg.pose)
    out.pose.pose = _copy(msg.pose.pose)
    p, q = _jumped(msg.pose.pose.position, msg.pose.pose.orientation, dx, dy, dyaw,
                   _copy, _copy)
    out.pose.pose.position, out.pose.pose.orientation = p, q
    return out


def transform_jump(t: Any, dx: float, dy: float, dyaw: float) -> Any:
    """geometry_msgs/TransformStamped whose transform is J * transform."""
    out = _copy(t)
    out.transform = _copy(t.transform)
    p, q = _jumped(t.transform.translation, t.transform.rotation, dx, dy, dyaw,
                   _copy, _copy)
    out.transform.translation, out.transform.rotation = p, q
    return out


def tf_jump(msg: Any, parent: str, child: str, dx: float, dy: float, dyaw: float
            ) -> Tuple[Any, int]:
    """TFMessage with every ``parent -> child`` transform jumped; (message, how many)."""
    out = _copy(msg)
    transforms, n = [], 0
    for t in msg.transforms:
        if (t.header.frame_id.lstrip("/") == parent
                and t.child_frame_id.lstrip("/") == child):
            transforms.append(transform_jump(t, dx, dy, dyaw))
            n += 1
        else:
            transforms.append(t)
    out.transforms = transforms
    return out, n


# ------------------------------------------------------------------ tf selections
def tf_split(msg: Any, child_frames: Optional[Iterable[str]]) -> Tuple[Any, Any]:
    """(selected, rest): two TFMessages, the transforms whose child frame is in
    ``child_frames`` (all when None) and the others; either may hold none."""
    wanted = None if child_frames is None else {c.lstrip("/") for c in child_frames}
    sel, rest = [], []
    for t in msg.transforms:
        (sel if wanted is None or t.child_frame_id.lstrip("/") in wanted
         else rest).append(t)
    a, b = _copy(msg), _copy(msg)
    a.transforms, b.transforms = sel, rest
    return a, b


# ------------------------------------------------------------------ time
def shifted_time(stamp: Any, seconds: float) -> Any:
    """``stamp`` moved back by ``seconds`` (same type; clipped at 0 ns, since ROS time
    cannot be negative)."""
    ns = int(stamp.secs) * 1_000_000_000 + int(stamp.nsecs) - int(round(seconds * 1e9))
    ns = max(0, ns)
    return type(stamp)(ns // 1_000_000_000, ns % 1_000_000_000)


def shift_stamps(msg: Any, seconds: float) -> Any:
    """A copy of ``msg`` with its time moved back by ``seconds``: the Clock's ``clock``,
    each TFMessage transform's stamp, or the header stamp; a zero stamp stays zero
    (it means "latest" to tf)."""
    if seconds == 0.0:
        return msg
    if hasattr(msg, "clock"):
        out = _copy(msg)
        out.clock = shifted_time(msg.clock, seconds)
        return out
    if hasattr(msg, "transforms"):
        out = _copy(msg)
        out.transforms = []
        for t in msg.transforms:
            t2 = _copy_header(t)
            if t.header.stamp.secs or t.header.stamp.nsecs:
                t2.header.stamp = shifted_time(t.header.stamp, seconds)
            out.transforms.append(t2)
        return out
    if hasattr(msg, "header"):
        if not (msg.header.stamp.secs or msg.header.stamp.nsecs):
            return msg
        out = _copy_header(msg)
        out.header.stamp = shifted_time(msg.header.stamp, seconds)
        return out
    return msg


def stamp_seconds(stamp: Any) -> float:
    """A stamp in seconds, rounded to the microsecond: ``Time.from_sec(1.2)`` holds
    1.199999999 s, and a window starting at 1.2 s must contain it."""
    return round(int(stamp.secs) + int(stamp.nsecs) * 1e-9, 6)


def message_time(msg: Any) -> Optional[float]:
    """The sim time a message belongs to (:func:`stamp_seconds`): the Clock's time, the
    latest stamp of a TFMessage, the header stamp; None when it carries none (zero
    stamps)."""
    if hasattr(msg, "clock"):
        return stamp_seconds(msg.clock)
    if hasattr(msg, "transforms"):
        stamps = [stamp_seconds(t.header.stamp) for t in msg.transforms]
        stamps = [s for s in stamps if s > 0.0]
        return max(stamps) if stamps else None
    if hasattr(msg, "header"):
        s = stamp_seconds(msg.header.stamp)
        return s if s > 0.0 else None
    return None
