"""Message conversions of the perception nodes (perception/msg_conversion.py)."""
import math

import numpy as np
import pytest
from geometry_msgs.msg import Quaternion, Transform, Vector3
from sensor_msgs import point_cloud2
from sensor_msgs.msg import Image, PointField
from std_msgs.msg import Header

from active_object_search.perception.msg_conversion import (apply, cloud_to_array,
                                                            image_to_rgb,
                                                            transform_to_matrix,
                                                            yaw_of_matrix)


def test_organized_cloud_with_rgb_field_and_nan():
    fields = [PointField("x", 0, PointField.FLOAT32, 1),
              PointField("y", 4, PointField.FLOAT32, 1),
              PointField("z", 8, PointField.FLOAT32, 1),
              PointField("rgb", 12, PointField.FLOAT32, 1)]
    pts = [(float(i), float(i) + 0.5, 2.0, 0.0) for i in range(6)]
    pts[4] = (math.nan, math.nan, math.nan, 0.0)
    msg = point_cloud2.create_cloud(Header(frame_id="cam"), fields, pts)
    msg.height, msg.width = 2, 3
    msg.row_step = msg.point_step * 3
    arr = cloud_to_array(msg)
    assert arr.shape == (2, 3, 3)
    assert arr[0, 1].tolist() == [1.0, 1.5, 2.0]
    assert arr[1, 2].tolist() == [5.0, 5.5, 2.0]
    assert np.isnan(arr[1, 1]).all()


def test_cloud_without_z_or_truncated_is_rejected():
    fields = [PointField("x", 0, PointField.FLOAT32, 1),
              PointField("y", 4, PointField.FLOAT32, 1)]
    msg = point_cloud2.create_cloud(Header(), fields, [(1.0, 2.0)])
    with pytest.raises(ValueError, match="no z"):
        cloud_to_array(msg)
    msg = point_cloud2.create_cloud_xyz32(Header(), [(1.0, 2.0, 3.0), (4.0, 5.0, 6.0)])
    msg.data = msg.data[:-4]
    with pytest.raises(ValueError, match="bytes"):
        cloud_to_array(msg)


def test_image_encodings():
    px = np.arange(2 * 3 * 3, dtype=np.uint8).reshape(2, 3, 3)
    msg = Image(height=2, width=3, encoding="bgr8", step=9, data=px.tobytes())
    np.testing.assert_array_equal(image_to_rgb(msg), px[..., ::-1])
    msg = Image(height=2, width=3, encoding="rgb8", step=10,        # padded rows
                data=np.pad(px.reshape(2, 9), ((0, 0), (0, 1))).tobytes())
    np.testing.assert_array_equal(image_to_rgb(msg), px)
    with pytest.raises(ValueError, match="16UC1"):
        image_to_rgb(Image(height=1, width=1, encoding="16UC1", step=2, data=b"\0\0"))


def test_transform_matrix_of_a_known_transform():
    # 90 deg about z, then translation (1, 2, 3): (1, 0, 0) -> (1, 3, 3)
    h = math.sqrt(0.5)                       # (x, y, z, w) of 90 deg about z, by hand
    t = Transform(Vector3(1, 2, 3), Quaternion(0.0, 0.0, h, h))
    m = transform_to_matrix(t)
    np.testing.assert_allclose(apply(m, np.array([[1.0, 0.0, 0.0]])), [[1.0, 3.0, 3.0]],
                               atol=1e-12)
    assert yaw_of_matrix(m) == pytest.approx(math.pi / 2)
    with pytest.raises(ValueError):
        transform_to_matrix(Transform(Vector3(0, 0, 0), Quaternion(0, 0, 0, 0)))


def test_filtered_scan_message_keeps_the_kept_beams_and_their_intensities():
    # 10 beams from -0.45 rad by 0.1 rad; the core keeps beams 2..7 (trimmed 0.2 rad a
    # side): angle_min -0.25, 6 ranges and intensities 2..7
    from types import SimpleNamespace

    import numpy as np
    from sensor_msgs.msg import LaserScan

    from active_object_search.perception.msg_conversion import filtered_scan_message
    raw = LaserScan(angle_min=-0.45, angle_increment=0.1, range_min=0.02, range_max=4.0,
                    ranges=[1.0] * 10, intensities=[float(i) for i in range(10)],
                    scan_time=0.1, time_increment=0.001)
    raw.header.frame_id = "laser"
    out = SimpleNamespace(angle_min=-0.25, angle_max=0.25, first_beam=2,
                          ranges=np.full(6, 2.0))
    res = filtered_scan_message(raw, out)
    assert (res.angle_min, res.angle_max, res.angle_increment) == (-0.25, 0.25, 0.1)
    assert res.ranges == [2.0] * 6 and res.intensities == [2.0, 3.0, 4.0, 5.0, 6.0, 7.0]
    assert res.header.frame_id == "laser" and res.scan_time == 0.1
    raw.intensities = []          # no intensities (or not one per beam): none out
    assert list(filtered_scan_message(raw, out).intensities) == []
