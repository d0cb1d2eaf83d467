"""Message layout of the simulator node's conversions and consistency of its tf tree."""
import math

import numpy as np
import pytest

rospy = pytest.importorskip("rospy")
import sensor_msgs.point_cloud2 as pc2  # noqa: E402
import tf2_py  # noqa: E402

from active_object_search.core.params import ParameterError  # noqa: E402
from active_object_search.nodes import simulator as node  # noqa: E402
from active_object_search.sim.options import (CameraOptions, DoorCameraOptions,  # noqa: E402
                                              LidarOptions)
from active_object_search.sim.robot import Pose  # noqa: E402
from active_object_search.sim.scene import Scene  # noqa: E402
from active_object_search.sim.sensors import DepthCamera, Lidar  # noqa: E402
from active_object_search.sim.world import load_world  # noqa: E402

STAMP = rospy.Time(12, 500000000)


def test_scan_message_angles_and_no_return():
    lidar = Lidar(LidarOptions())
    ranges = np.full(len(lidar.angles), 1.5, dtype=np.float32)
    ranges[10] = 0.0
    msg = node.scan_msg(ranges, lidar, STAMP)
    n = len(msg.ranges)
    assert n == 667 and msg.header.frame_id == "laser" and msg.header.stamp == STAMP
    assert msg.angle_min == pytest.approx(math.radians(-119.88), abs=1e-6)
    assert msg.angle_increment == pytest.approx(math.radians(0.36), abs=1e-9)
    # REP: angle_max = angle_min + (n - 1) * angle_increment
    assert msg.angle_max == pytest.approx(msg.angle_min + (n - 1) * msg.angle_increment,
                                          abs=1e-6)
    assert (msg.range_min, msg.range_max) == pytest.approx((0.02, 4.0))
    assert msg.scan_time == pytest.approx(0.1)
    assert msg.ranges[10] < msg.range_min       # a no-return beam is invalid as in hokuyo_node


def test_organized_cloud_layout_nans_and_rgb():
    h, w = 120, 160
    pts = np.arange(h * w * 3, dtype=np.float32).reshape(h, w, 3)
    pts[5, 7] = np.nan
    rgb = np.zeros((h, w, 3), dtype=np.uint8)
    rgb[5, 8] = (255, 128, 1)
    msg = node.cloud_msg(pts, rgb, STAMP, "main_camera_optical_frame")
    assert (msg.height, msg.width, msg.point_step, msg.row_step) == (h, w, 16, 16 * w)
    assert [f.name for f in msg.fields] == ["x", "y", "z", "rgb"]
    assert len(msg.data) == h * w * 16 and not msg.is_dense
    back = np.array(list(pc2.read_points(msg, field_names=("x", "y", "z"),
                                         skip_nans=False)), dtype=np.float32)
    assert back.shape == (h * w, 3)
    flat = pts.reshape(-1, 3)
    finite = np.isfinite(flat).all(axis=1)
    assert np.array_equal(back[finite], flat[finite])
    assert np.isnan(back[5 * w + 7]).all()
    # organized: the point of pixel (row 5, col 8) sits at index 5 * width + 8
    packed = list(pc2.read_points(msg, field_names=("rgb",), uvs=[(8, 5)]))[0][0]
    as_int = np.array([packed], dtype=np.float32).view(np.uint32)[0]
    assert ((as_int >> 16) & 255, (as_int >> 8) & 255, as_int & 255) == (255, 128, 1)
    door = node.cloud_msg(pts[:60, :80], None, STAMP, "door_camera_optical_frame")
    assert door.point_step == 12 and [f.name for f in door.fields] == ["x", "y", "z"]


def test_image_message_layout():
    rgb = np.zeros((120, 160, 3), dtype=np.uint8)
    rgb[1, 2] = (10, 20, 30)
    msg = node.image_msg(rgb, STAMP, "main_camera_optical_frame")
    assert (msg.height, msg.width, msg.encoding, msg.step) == (120, 160, "rgb8", 480)
    k = (1 * 160 + 2) * 3
    assert tuple(bytearray(msg.data[k:k + 3])) == (10, 20, 30)


def test_ground_truth_map_message_is_ternary_and_row_major_from_origin():
    grid = np.array([[0, 100, -1], [-1, 0, 100]], dtype=np.int8)
    msg = node.occupancy_grid_msg(grid, np.array([-1.0, 2.0]), 0.05, STAMP)
    assert (msg.info.width, msg.info.height) == (3, 2)
    assert list(msg.data) == [0, 100, -1, -1, 0, 100]
    assert msg.info.origin.position.x == -1.0 and msg.header.frame_id == "map"
    world = load_world("home")
    scene = Scene(world)
    from active_object_search.sim.scene import ground_truth_map
    g, _ = ground_truth_map(world, scene.boxes, 0.05, 0.15)
    assert set(np.unique(g).tolist()) == {-1, 0, 100}


def _matrix(t):
    from scipy.spatial.transform import Rotation
    m = np.eye(4)
    r = t.transform.rotation
    m[:3, :3] = Rotation.from_quat([r.x, r.y, r.z, r.w]).as_matrix()
    m[:3, 3] = [t.transform.translation.x, t.transform.translation.y,
                t.transform.translation.z]
    return m


def test_tf_tree_present_and_consistent_with_the_ray_casting_mounts():
    lidar = Lidar(LidarOptions())
    main = DepthCamera(CameraOptions())
    door = DepthCamera(DoorCameraOptions())
    buf = tf2_py.BufferCore()   # the C++ tf2 core, no master needed
    odom_pose = Pose(2.0, 1.0, 0.7)
    buf.set_transform(node.planar_transform("odom", "base_footprint", odom_pose, STAMP), "t")
    for t in node.mount_transforms(lidar, main, door, STAMP):
        buf.set_transform_static(t, "t")
    # every sensor frame is reachable from odom
    for frame in ("laser", "main_camera_optical_frame", "door_camera_optical_frame"):
        assert buf.can_transform_core("odom", frame, STAMP)[0]
    laser = _matrix(buf.lookup_transform_core("base_footprint", "laser", STAMP))
    assert laser[:3, 3] == pytest.approx([0.0, 0.0, 0.15])
    # the optical frame in odom equals the pose the camera renders from
    for cam, frame in ((main, "main_camera_optical_frame"), (door, "door_camera_optical_frame")):
        got = _matrix(buf.lookup_transform_core("odom", frame, STAMP))
        assert got == pytest.approx(cam.pose_in_world(2.0, 1.0, 0.7), abs=1e-9)
    # main camera: optical z points forward and 7.5 deg down (the -30..+15 deg band);
    # door camera: optical z points straight up
    m = _matrix(buf.lookup_transform_core("base_footprint", "main_camera_optical_frame", STAMP))
    assert math.degrees(math.asin(-m[2, 2])) == pytest.approx(7.5)
    d = _matrix(buf.lookup_transform_core("base_footprint", "door_camera_optical_frame", STAMP))
    assert d[:3, 2] == pytest.approx([0.0, 0.0, 1.0], abs=1e-9)


def test_odometry_message():
    msg = node.odometry_msg(Pose(1.0, 2.0, math.pi / 2), 0.3, -0.2, STAMP)
    assert (msg.header.frame_id, msg.child_frame_id) == ("odom", "base_footprint")
    q = msg.pose.pose.orientation
    assert 2 * math.atan2(q.z, q.w) == pytest.approx(math.pi / 2)
    assert (msg.twist.twist.linear.x, msg.twist.twist.angular.z) == (0.3, -0.2)


def test_options_from_params_merges_and_turns_noise_off():
    cfg = {"lidar": {"range_noise": 0.02}, "seed": 3}
    opts = node.options_from_params(cfg, {"world": "home", "lidar": {"rate": 20.0}}, True)
    assert (opts.lidar.range_noise, opts.lidar.rate, opts.seed) == (0.02, 20.0, 3)
    quiet = node.options_from_params({"odometry_noise": {"alpha1": 0.1}}, {}, False)
    assert quiet.odometry_noise.alpha1 == 0.0 and quiet.lidar.range_noise == 0.0
    with pytest.raises(ParameterError, match="unknown parameter"):
        node.options_from_params({"lidar": {"rnage_noise": 0.0}}, {}, True)


def test_objects_json_lists_labelled_things_with_rooms():
    import json
    data = json.loads(node.objects_json(load_world("home")))
    by_name = {o["name"]: o for o in data["objects"]}
    assert by_name["remote_1"]["class"] == "remote" and by_name["remote_1"]["room"] == "home1"
    assert by_name["bed"]["class"] == "bed" and by_name["bed"]["room"] == "home2"


def test_map_to_odom_composes_to_the_true_pose():
    true, odom = Pose(3.0, -1.0, 2.0), Pose(2.5, 0.4, 1.6)
    corr = node.map_to_odom(true, odom)
    buf = tf2_py.BufferCore()
    buf.set_transform(node.planar_transform("map", "odom", corr, STAMP), "t")
    buf.set_transform(node.planar_transform("odom", "base_footprint", odom, STAMP), "t")
    got = _matrix(buf.lookup_transform_core("map", "base_footprint", STAMP))
    assert got[:2, 3] == pytest.approx([3.0, -1.0], abs=1e-9)
    assert math.atan2(got[1, 0], got[0, 0]) == pytest.approx(2.0, abs=1e-9)


def test_camera_info_projects_the_cloud_back_onto_its_pixels():
    world = load_world("home")
    scene = Scene(world)
    cam = DepthCamera(CameraOptions(depth_noise=0.0))
    frame = cam.render(scene, 3.6, 3.05, 0.0, None)
    info = node.camera_info_msg(cam, STAMP, "main_camera_optical_frame")
    k = np.array(info.K).reshape(3, 3)
    pts = frame.points.reshape(-1, 3)
    ok = np.isfinite(pts).all(axis=1)
    uvw = pts[ok] @ k.T
    u, v = uvw[:, 0] / uvw[:, 2], uvw[:, 1] / uvw[:, 2]
    vv, uu = np.divmod(np.nonzero(ok)[0], cam.options.width)
    assert np.abs(u - uu).max() < 1e-3 and np.abs(v - vv).max() < 1e-3
    assert (info.width, info.height) == (160, 120)


def test_node_ends_cleanly_on_an_absurd_world(tmp_path, monkeypatch):
    # a world coordinate of 1e308 loaded and then raised OverflowError (not caught) when
    # the ground-truth map was built; now the load rejects it and main() logs the field
    import yaml
    from active_object_search.sim.world import world_file
    data = yaml.safe_load(open(world_file("home")))
    data["furniture"][0]["center"] = [1e308, 1.0]
    bad = tmp_path / "absurd.yaml"
    bad.write_text(yaml.safe_dump(data))
    params = {"~world": str(bad), "~gt_map": True}
    fatal = []
    monkeypatch.setattr(node.rospy, "init_node", lambda *a, **k: None)
    monkeypatch.setattr(node.rospy, "get_param",
                        lambda name, default=None: params.get(name, {} if name == "~"
                                                               else default))
    monkeypatch.setattr(node.rospy, "logfatal", fatal.append)
    monkeypatch.setattr(node.rospy, "logwarn", lambda *a: None)
    with pytest.raises(SystemExit) as end:
        node.main()
    assert end.value.code == 1
    assert len(fatal) == 1
    assert "furniture[0].center[0]" in fatal[0] and "within +-200 m" in fatal[0], fatal
