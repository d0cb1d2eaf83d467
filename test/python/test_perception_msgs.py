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
