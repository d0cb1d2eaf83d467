"""The message faults as pure functions (faults/mangle.py), on generated message classes
passed through serialisation, against results worked out by hand."""
import io
import math
import struct

import genpy
import numpy as np
from geometry_msgs.msg import TransformStamped
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from sensor_msgs import point_cloud2
from sensor_msgs.msg import Image, LaserScan, PointCloud2, PointField
from std_msgs.msg import Header
from tf2_msgs.msg import TFMessage

from active_object_search.faults import mangle


def wire(msg):
    """``msg`` as a subscriber receives it."""
    buf = io.BytesIO()
    msg.serialize(buf)
    out = type(msg)()
    out.deserialize(buf.getvalue())
    return out


def scan10(intensities=False):
    msg = LaserScan()
    msg.header.stamp = genpy.Time(12, 500_000_000)
    msg.header.frame_id = "laser"
    msg.angle_min, msg.angle_increment = -0.45, 0.1
    msg.angle_max = 0.45
    msg.range_min, msg.range_max = 0.02, 4.0
    msg.ranges = [1.0 + 0.25 * i for i in range(10)]
    if intensities:
        msg.intensities = [float(i) for i in range(10)]
    return wire(msg)


def cloud(width=3, height=2, rgb=True):
    fields = [PointField("x", 0, PointField.FLOAT32, 1),
              PointField("y", 4, PointField.FLOAT32, 1),
              PointField("z", 8, PointField.FLOAT32, 1)]
    if rgb:
        fields.append(PointField("rgb", 12, PointField.FLOAT32, 1))
    pts = [tuple([float(i), i + 0.5, 2.0] + ([7.0] if rgb else []))
           for i in range(width * height)]
    msg = point_cloud2.create_cloud(Header(frame_id="cam", stamp=genpy.Time(3)), fields,
                                    pts)
    msg.height, msg.width = height, width
    msg.row_step = msg.point_step * width
    return wire(msg)


def points(msg):
    return np.frombuffer(msg.data, dtype="<f4").reshape(-1, msg.point_step // 4)


def test_nan_burst_in_a_10_beam_scan_sets_exactly_indices_3_to_5():
    msg = scan10()
    out = wire(mangle.scan_nonfinite(msg, 3, 5, math.nan))
    nan = [i for i, r in enumerate(out.ranges) if math.isnan(r)]
    assert nan == [3, 4, 5]
    assert [out.ranges[i] for i in (0, 1, 2, 6, 7, 8, 9)] == [1.0, 1.25, 1.5, 2.5, 2.75,
                                                              3.0, 3.25]
    assert (out.angle_min, out.header.stamp) == (msg.angle_min, msg.header.stamp)
    assert not any(math.isnan(r) for r in msg.ranges)     # the input is not changed


def test_inf_burst_to_the_end_and_clipped():
    out = mangle.scan_nonfinite(scan10(), 8, None, math.inf)
    assert out.ranges[7] == 2.75 and out.ranges[8] == out.ranges[9] == math.inf
    out = mangle.scan_nonfinite(scan10(), 9, 40, -math.inf)
    assert out.ranges[9] == -math.inf and len(out.ranges) == 10
    out = mangle.scan_nonfinite(scan10(), 12, 20, math.nan)   # past the end: nothing
    assert list(out.ranges) == list(scan10().ranges)


def test_nan_burst_in_a_cloud_hits_the_named_fields_of_points_2_to_4():
    msg = cloud()
    out = wire(mangle.cloud_nonfinite(msg, 2, 4, math.nan, ["x", "y", "z"]))
    p = points(out)
    assert len(out.data) == len(msg.data) == 6 * 16
    assert np.isnan(p[2:5, :3]).all()
    assert (p[2:5, 3] == 7.0).all()                       # rgb untouched
    assert p[:2, :3].tolist() == [[0.0, 0.5, 2.0], [1.0, 1.5, 2.0]]
    assert p[5, :3].tolist() == [5.0, 5.5, 2.0]
    # read back the way the perception nodes read clouds
    xyz = list(point_cloud2.read_points(out, ("x", "y", "z")))
    assert [i for i, q in enumerate(xyz) if math.isnan(q[0])] == [2, 3, 4]


def test_nan_burst_in_a_cloud_with_padded_rows_and_only_z():
    msg = cloud(width=2, height=2, rgb=False)         # point_step 12
    # pad every row by 4 bytes: row_step 28
    raw = bytearray()
    for row in range(2):
        raw += msg.data[row * 24:(row + 1) * 24] + b"\xee" * 4
    msg.data, msg.row_step = bytes(raw), 28
    out = mangle.cloud_nonfinite(msg, 1, 2, math.inf, ["z"])
    z = [struct.unpack_from("<f", out.data, off)[0] for off in (8, 20, 28 + 8, 28 + 20)]
    assert z == [2.0, math.inf, math.inf, 2.0]
    assert out.data[24:28] == b"\xee" * 4 and out.data[52:56] == b"\xee" * 4


def test_nan_burst_big_endian_and_float64():
    msg = PointCloud2(height=1, width=2, point_step=8, row_step=16, is_bigendian=True,
                      fields=[PointField("x", 0, PointField.FLOAT64, 1)],
                      data=struct.pack(">dd", 1.0, 2.0))
    out = mangle.cloud_nonfinite(msg, 1, 1, -math.inf, ["x"])
    assert struct.unpack(">dd", out.data) == (1.0, -math.inf)


def test_nan_burst_on_a_cloud_promising_more_than_its_data_is_quick():
    # 2^64 points declared, 32 bytes held: only the two points in the data are written
    msg = PointCloud2(height=2 ** 32 - 1, width=2 ** 32 - 1, point_step=16,
                      row_step=2 ** 32 - 1, data=bytes(32),
                      fields=[PointField("x", 0, PointField.FLOAT32, 1)])
    out = mangle.cloud_nonfinite(msg, 1, None, math.nan, ["x"])
    assert math.isnan(struct.unpack_from("<f", out.data, 16)[0])
    assert struct.unpack_from("<f", out.data, 0)[0] == 0.0
    msg.point_step = msg.row_step = 0                    # every point at byte 0
    out = mangle.cloud_nonfinite(msg, 0, None, math.inf, ["x"])
    assert struct.unpack_from("<f", out.data, 0)[0] == math.inf


def test_nan_burst_on_a_missing_or_integer_field_is_a_value_error():
    import pytest
    with pytest.raises(ValueError, match="no field 'rgb'"):
        mangle.cloud_nonfinite(cloud(rgb=False), 0, 1, math.nan, ["rgb"])
    msg = cloud()
    msg.fields[3].datatype = PointField.UINT32
    with pytest.raises(ValueError, match="not FLOAT32"):
        mangle.cloud_nonfinite(msg, 0, 1, math.nan, ["rgb"])


def test_empty_messages():
    out = wire(mangle.scan_empty(scan10(intensities=True)))
    assert (list(out.ranges), list(out.intensities)) == ([], [])
    assert out.angle_max == np.float32(0.45)
    out = wire(mangle.cloud_empty(cloud()))
    assert (out.width, out.height, out.row_step, out.data) == (0, 0, 0, b"")
    assert [f.name for f in out.fields] == ["x", "y", "z", "rgb"]
    img = Image(height=2, width=3, encoding="rgb8", step=9, data=bytes(range(18)))
    out = wire(mangle.image_empty(img))
    assert (out.width, out.height, out.step, out.data, out.encoding) == (0, 0, 0, b"",
                                                                         "rgb8")


def test_truncated_cloud_has_the_expected_byte_length():
    msg = cloud()                                   # 6 points x 16 bytes = 96 bytes
    out = wire(mangle.bytes_truncate(msg, count=37))
    assert len(out.data) == 37 and out.data == msg.data[:37]
    assert (out.width, out.height, out.row_step) == (3, 2, 48)   # still promises 96
    assert len(mangle.bytes_truncate(msg, fraction=0.5).data) == 48
    assert len(mangle.bytes_truncate(msg, fraction=0.3).data) == 28   # floor(28.8)
    assert len(mangle.bytes_truncate(msg, count=500).data) == 96


def test_truncated_scan_keeps_its_angles():
    out = wire(mangle.scan_truncate(scan10(intensities=True), fraction=0.45))
    assert list(out.ranges) == [1.0, 1.25, 1.5, 1.75]        # floor(4.5)
    assert list(out.intensities) == [0.0, 1.0, 2.0, 3.0]
    assert (out.angle_min, out.angle_max) == (np.float32(-0.45), np.float32(0.45))
    assert len(mangle.scan_truncate(scan10(), count=0).ranges) == 0


def test_wrong_size_scan_and_cloud_and_image():
    out = wire(mangle.scan_wrong_size(scan10(), 3, fill=1.5))
    assert len(out.ranges) == 13 and list(out.ranges[10:]) == [1.5, 1.5, 1.5]
    assert list(out.intensities) == []
    out = wire(mangle.scan_wrong_size(scan10(intensities=True), -4))
    assert len(out.ranges) == 6 and len(out.intensities) == 6
    assert out.ranges[-1] == 2.25
    out = wire(mangle.scan_wrong_size(scan10(intensities=True), 2))
    assert list(out.intensities[10:]) == [0.0, 0.0]
    msg = cloud()
    out = wire(mangle.cloud_wrong_size(msg, 2))
    assert (out.width, out.row_step, len(out.data)) == (5, 80, 96)   # 2 x 80 != 96
    assert mangle.cloud_wrong_size(msg, -10).width == 0
    img = Image(height=2, width=3, encoding="rgb8", step=9, data=bytes(range(18)))
    out = mangle.image_wrong_size(img, -1)
    assert (out.width, out.step, len(out.data)) == (2, 6, 18)


def test_wrong_size_stays_within_uint32_fields():
    msg = PointCloud2(height=1, width=2 ** 32 - 1, point_step=16, row_step=0)
    out = wire(mangle.cloud_wrong_size(msg, 5))          # serialisable
    assert (out.width, out.row_step) == (2 ** 32 - 1, 2 ** 32 - 1)
    out = wire(mangle.cloud_wrong_size(PointCloud2(width=3, point_step=2 ** 31), 5))
    assert (out.width, out.row_step) == (8, 2 ** 32 - 1)
    out = wire(mangle.image_wrong_size(Image(width=2 ** 32 - 2, step=2 ** 32 - 2), 9))
    assert (out.width, out.step) == (2 ** 32 - 1, 2 ** 32 - 1)


def test_jump_pose_by_hand():
    x, y, yaw = mangle.jump_pose(1.0, 0.0, 0.0, 0.0, 0.0, math.pi / 2)
    assert (round(x, 12), round(y, 12), yaw) == (0.0, 1.0, math.pi / 2)
    x, y, yaw = mangle.jump_pose(1.0, 2.0, math.radians(170), 0.5, -0.5, math.radians(20))
    c, s = math.cos(math.radians(20)), math.sin(math.radians(20))
    assert math.isclose(x, 0.5 + c - 2 * s) and math.isclose(y, -0.5 + s + 2 * c)
    assert math.isclose(yaw, math.radians(-170))           # wrapped


def test_odometry_and_tf_jump_agree():
    odom = Odometry()
    odom.header.frame_id, odom.child_frame_id = "odom", "base_footprint"
    odom.pose.pose.position.x = 1.0
    q = odom.pose.pose.orientation
    q.z, q.w = math.sin(math.radians(15)), math.cos(math.radians(15))      # yaw 30 deg
    odom.twist.twist.linear.x = 0.2
    out = wire(mangle.odometry_jump(odom, 0.3, 0.1, math.radians(90)))
    p, q2 = out.pose.pose.position, out.pose.pose.orientation
    assert math.isclose(p.x, 0.3, abs_tol=1e-12) and math.isclose(p.y, 1.1)
    assert math.isclose(2 * math.atan2(q2.z, q2.w), math.radians(120))
    assert math.isclose(q2.x ** 2 + q2.y ** 2 + q2.z ** 2 + q2.w ** 2, 1.0)
    assert out.twist.twist.linear.x == 0.2
    assert odom.pose.pose.position.x == 1.0                # the input is not changed

    t = TransformStamped()
    t.header.frame_id, t.child_frame_id = "odom", "base_footprint"
    t.transform.translation.x = 1.0
    t.transform.rotation = odom.pose.pose.orientation
    other = TransformStamped()
    other.header.frame_id, other.child_frame_id = "map", "odom"
    other.transform.rotation.w = 1.0
    out, n = mangle.tf_jump(TFMessage([other, t]), "odom", "base_footprint", 0.3, 0.1,
                            math.radians(90))
    assert n == 1 and out.transforms[0] is other
    tr = out.transforms[1].transform
    assert (tr.translation.x, tr.translation.y) == (p.x, p.y)
    assert (tr.rotation.z, tr.rotation.w) == (q2.z, q2.w)


def test_tf_split_by_child_frame():
    a, b = TransformStamped(), TransformStamped()
    a.child_frame_id, b.child_frame_id = "base_footprint", "odom"
    sel, rest = mangle.tf_split(TFMessage([a, b]), ["/base_footprint"])
    assert sel.transforms == [a] and rest.transforms == [b]
    sel, rest = mangle.tf_split(TFMessage([a, b]), None)
    assert sel.transforms == [a, b] and rest.transforms == []


def test_shift_stamps_moves_every_stamp_back():
    assert mangle.shifted_time(genpy.Time(60, 0), 30.0) == genpy.Time(30, 0)
    assert mangle.shifted_time(genpy.Time(60, 250_000_000), 30.5) == genpy.Time(29, 750_000_000)
    assert mangle.shifted_time(genpy.Time(1, 0), 5.0) == genpy.Time(0, 0)
    clock = mangle.shift_stamps(Clock(genpy.Time(61, 0)), 30.0)
    assert clock.clock == genpy.Time(31, 0)
    t = TransformStamped()
    t.header.stamp = genpy.Time(61, 0)
    static = TransformStamped()                             # stamp 0: "latest", kept
    tf = mangle.shift_stamps(TFMessage([t, static]), 30.0)
    assert [x.header.stamp for x in tf.transforms] == [genpy.Time(31, 0), genpy.Time(0, 0)]
    assert t.header.stamp == genpy.Time(61, 0)
    msg = scan10()
    out = mangle.shift_stamps(msg, 2.5)
    assert out.header.stamp == genpy.Time(10, 0) and msg.header.stamp == genpy.Time(12, 500_000_000)
    assert out.header.frame_id == "laser"


def test_message_time():
    assert mangle.message_time(scan10()) == 12.5
    assert mangle.message_time(Clock(genpy.Time(3, 0))) == 3.0
    assert mangle.message_time(LaserScan()) is None
    t = TransformStamped()
    t.header.stamp = genpy.Time(4, 0)
    assert mangle.message_time(TFMessage([TransformStamped(), t])) == 4.0
    assert mangle.message_time(TFMessage([])) is None
