"""ROS node of the simulator: stands in for the Turtlebot 2 and its drivers.

Owns ``/clock`` (sets nothing else in motion: every node runs on the simulated time it
publishes), steps the ROS-free :class:`~active_object_search.sim.simulator.Simulator`
and publishes what its drivers would: ``/scan``, ``/main_camera/rgb/image_raw``,
``/main_camera/depth_registered/points``, ``/door_camera/depth/points``, ``/odom`` and tf
``odom -> base_footprint`` plus the static sensor mounts. As on a Kobuki, the odometry is
relative to where the robot started (the first ``/odom`` pose is (0, 0, 0)); ground
truth, in world coordinates, only on ``/sim/...``; with ``~gt_map`` a latched
ground-truth ``/map`` in world coordinates and ``map -> odom`` (the start pose, or the
live correction with odometry noise: :func:`map_to_odom`).
The message conversions are plain functions (tested in test/python/test_sim_messages.py).
See docs/simulator.md.
"""
from __future__ import annotations

import json
import math
import sys
import threading
import time
from typing import Any, Dict, List, Optional, Sequence

import numpy as np
from scipy.spatial.transform import Rotation

import rospy
import tf2_ros
from geometry_msgs.msg import PoseStamped, TransformStamped, Twist
from nav_msgs.msg import OccupancyGrid, Odometry
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import CameraInfo, Image, LaserScan, PointCloud2, PointField
from std_msgs.msg import Int32, String, UInt32

from active_object_search import config_path
from active_object_search.core.geometry import compose, inverse, quaternion_from_yaw
from active_object_search.core.params import from_dict, load_yaml
from active_object_search.nodes.diagnostics import DropCounter
from active_object_search.sim.options import SimulatorOptions
from active_object_search.sim.robot import Pose
from active_object_search.sim.sensors import R_LINK_OPTICAL, DepthCamera, Lidar, rot_z
from active_object_search.sim.simulator import Simulator
from active_object_search.sim.world import World, load_world

#: height of base_link above base_footprint (Kobuki's URDF puts it at about 1 cm)
BASE_LINK_HEIGHT = 0.0102
#: stamp of the first step: tf and many nodes treat time 0 as "no time yet"
TIME_OFFSET = 1.0


# ------------------------------------------------------------------ conversions
def quaternion_from_matrix(rot: np.ndarray) -> np.ndarray:
    """(x, y, z, w) of a 3x3 rotation matrix."""
    return Rotation.from_matrix(rot).as_quat()


def make_transform(parent: str, child: str, xyz: Sequence[float], rot: np.ndarray,
                   stamp: rospy.Time) -> TransformStamped:
    t = TransformStamped()
    t.header.stamp = stamp
    t.header.frame_id = parent
    t.child_frame_id = child
    t.transform.translation.x, t.transform.translation.y, t.transform.translation.z = \
        (float(v) for v in xyz)
    q = quaternion_from_matrix(rot)
    (t.transform.rotation.x, t.transform.rotation.y, t.transform.rotation.z,
     t.transform.rotation.w) = (float(v) for v in q)
    return t


def planar_transform(parent: str, child: str, pose: Pose, stamp: rospy.Time) -> TransformStamped:
    return make_transform(parent, child, (pose.x, pose.y, 0.0), rot_z(pose.yaw), stamp)


def mount_transforms(lidar: Lidar, main: DepthCamera, door: DepthCamera,
                     stamp: rospy.Time) -> List[TransformStamped]:
    """Static tf of the sensor mounts, from the very mounts the ray casting uses."""
    lift = np.array([0.0, 0.0, BASE_LINK_HEIGHT])
    eye = np.eye(3)
    return [
        make_transform("base_footprint", "base_link", lift, eye, stamp),
        make_transform("base_link", "laser", lidar.mount - lift, eye, stamp),
        make_transform("base_link", "main_camera_link", main.mount - lift,
                       main.r_base_link, stamp),
        make_transform("main_camera_link", "main_camera_optical_frame", (0, 0, 0),
                       R_LINK_OPTICAL, stamp),
        make_transform("base_link", "door_camera_link", door.mount - lift,
                       door.r_base_link, stamp),
        make_transform("door_camera_link", "door_camera_optical_frame", (0, 0, 0),
                       R_LINK_OPTICAL, stamp),
    ]


def map_to_odom(true_pose: Pose, odom_pose: Pose) -> Pose:
    """Perfect localisation: the map -> odom transform T = true * odom^-1, so that
    T * (odom -> base_footprint) is the true pose (gt_map with odometry drift). ``odom``
    is the pose in the odom frame (``Simulator.odom_pose``), so T is the start pose while
    the odometry has not drifted."""
    t = compose(true_pose, inverse(odom_pose))
    return Pose(t.x, t.y, t.theta)


def scan_msg(ranges: np.ndarray, lidar: Lidar, stamp: rospy.Time,
             frame: str = "laser") -> LaserScan:
    opt = lidar.options
    msg = LaserScan()
    msg.header.stamp = stamp
    msg.header.frame_id = frame
    msg.angle_min = float(lidar.angles[0])
    msg.angle_max = float(lidar.angles[-1])
    msg.angle_increment = lidar.angle_increment
    msg.time_increment = 0.0       # all beams are cast at the same instant
    msg.scan_time = 1.0 / opt.rate
    msg.range_min = float(opt.range_min)
    msg.range_max = float(opt.range_max)
    msg.ranges = np.asarray(ranges, dtype=np.float32).tolist()
    return msg


XYZ_FIELDS = [PointField("x", 0, PointField.FLOAT32, 1),
              PointField("y", 4, PointField.FLOAT32, 1),
              PointField("z", 8, PointField.FLOAT32, 1)]
XYZRGB_FIELDS = XYZ_FIELDS + [PointField("rgb", 12, PointField.FLOAT32, 1)]


def cloud_msg(points: np.ndarray, rgb: Optional[np.ndarray], stamp: rospy.Time,
              frame: str) -> PointCloud2:
    """Organized PointCloud2 (height x width) from (h, w, 3) points with NaN where no
    depth, optionally with PCL's packed ``rgb`` float field; built in one numpy buffer."""
    h, w = points.shape[:2]
    channels = 4 if rgb is not None else 3
    buf = np.empty((h, w, channels), dtype=np.float32)
    buf[..., :3] = points
    if rgb is not None:
        c = rgb.astype(np.uint32)
        packed = (c[..., 0] << 16) | (c[..., 1] << 8) | c[..., 2]
        buf[..., 3] = packed.view(np.float32)
    msg = PointCloud2()
    msg.header.stamp = stamp
    msg.header.frame_id = frame
    msg.height, msg.width = h, w
    msg.fields = XYZRGB_FIELDS if rgb is not None else XYZ_FIELDS
    msg.is_bigendian = False
    msg.point_step = 4 * channels
    msg.row_step = msg.point_step * w
    msg.is_dense = bool(np.isfinite(points).all())
    msg.data = buf.tobytes()
    return msg


def image_msg(rgb: np.ndarray, stamp: rospy.Time, frame: str) -> Image:
    msg = Image()
    msg.header.stamp = stamp
    msg.header.frame_id = frame
    msg.height, msg.width = rgb.shape[:2]
    msg.encoding = "rgb8"
    msg.is_bigendian = 0
    msg.step = 3 * msg.width
    msg.data = np.ascontiguousarray(rgb, dtype=np.uint8).tobytes()
    return msg


def camera_info_msg(cam: DepthCamera, stamp: rospy.Time, frame: str) -> CameraInfo:
    """Pinhole intrinsics of a simulated camera (no distortion), as openni2 publishes."""
    msg = CameraInfo()
    msg.header.stamp = stamp
    msg.header.frame_id = frame
    msg.width, msg.height = cam.options.width, cam.options.height
    msg.distortion_model = "plumb_bob"
    msg.D = [0.0] * 5
    msg.K = [cam.fx, 0.0, cam.cx, 0.0, cam.fy, cam.cy, 0.0, 0.0, 1.0]
    msg.R = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
    msg.P = [cam.fx, 0.0, cam.cx, 0.0, 0.0, cam.fy, cam.cy, 0.0, 0.0, 0.0, 1.0, 0.0]
    return msg


def odometry_msg(pose: Pose, v: float, w: float, stamp: rospy.Time) -> Odometry:
    msg = Odometry()
    msg.header.stamp = stamp
    msg.header.frame_id = "odom"
    msg.child_frame_id = "base_footprint"
    msg.pose.pose.position.x = pose.x
    msg.pose.pose.position.y = pose.y
    o = msg.pose.pose.orientation
    o.x, o.y, o.z, o.w = quaternion_from_yaw(pose.yaw)
    msg.twist.twist.linear.x = v
    msg.twist.twist.angular.z = w
    cov = np.diag([0.01, 0.01, 1e6, 1e6, 1e6, 0.01]).ravel().tolist()
    msg.pose.covariance = cov
    msg.twist.covariance = np.diag([0.001, 1e6, 1e6, 1e6, 1e6, 0.001]).ravel().tolist()
    return msg


def occupancy_grid_msg(grid: np.ndarray, origin: np.ndarray, resolution: float,
                       stamp: rospy.Time, frame: str = "map") -> OccupancyGrid:
    msg = OccupancyGrid()
    msg.header.stamp = stamp
    msg.header.frame_id = frame
    msg.info.map_load_time = stamp
    msg.info.resolution = float(resolution)
    msg.info.height, msg.info.width = grid.shape
    msg.info.origin.position.x = float(origin[0])
    msg.info.origin.position.y = float(origin[1])
    msg.info.origin.orientation.w = 1.0
    msg.data = grid.astype(np.int8).ravel().tolist()
    return msg


def objects_json(world: World) -> str:
    """Ground truth of every labelled thing, as JSON (``/sim/objects``)."""
    items = []
    for name, cls, center, size, yaw in world.labelled():
        room = world.room_at(float(center[0]), float(center[1]))
        items.append({"name": name, "class": cls,
                      "center": [round(float(v), 4) for v in center],
                      "size": [round(float(v), 4) for v in size],
                      "yaw": round(float(yaw), 4), "room": room.name if room else None})
    return json.dumps({"world": world.name, "frame": "world", "objects": items})


def _deep_merge(base: Dict[str, Any], over: Dict[str, Any]) -> Dict[str, Any]:
    out = dict(base)
    for key, value in over.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = _deep_merge(out[key], value)
        else:
            out[key] = value
    return out


NODE_PARAMS = ("world", "start", "rate_factor", "gt_map", "gt_map_mode", "config", "noise")


def options_from_params(config: Dict[str, Any], private: Dict[str, Any],
                        noise: bool) -> SimulatorOptions:
    """The YAML section merged with private parameters of the same names."""
    over = {k: v for k, v in private.items() if k not in NODE_PARAMS}
    values = _deep_merge(config, over)
    if not noise:
        values = _deep_merge(values, {
            "lidar": {"range_noise": 0.0}, "main_camera": {"depth_noise": 0.0},
            "door_camera": {"depth_noise": 0.0},
            "odometry_noise": {"alpha1": 0.0, "alpha2": 0.0, "alpha3": 0.0, "alpha4": 0.0}})
    return from_dict(SimulatorOptions, values, prefix="simulator")


# ------------------------------------------------------------------ the node
class SimulatorNode:
    def __init__(self) -> None:
        private = rospy.get_param("~", {})
        world_name = str(rospy.get_param("~world", "home"))
        start_name = str(rospy.get_param("~start", "1"))
        self.rate_factor = float(rospy.get_param("~rate_factor", 1.0))
        if not math.isfinite(self.rate_factor) or self.rate_factor < 0.0:
            raise ValueError("~rate_factor: expected a number >= 0 (0 = as fast as "
                             "possible), got %r" % self.rate_factor)
        self.gt_map = bool(rospy.get_param("~gt_map", False))
        self.gt_map_mode = str(rospy.get_param("~gt_map_mode", "slice"))
        if self.gt_map_mode not in ("slice", "footprint"):
            raise ValueError("~gt_map_mode: expected 'slice' or 'footprint', got %r"
                             % self.gt_map_mode)
        noise = bool(rospy.get_param("~noise", True))
        cfg_file = str(rospy.get_param("~config", config_path("simulator.yaml")))
        config = load_yaml(cfg_file).get("simulator", {})
        self.options = options_from_params(config, private, noise)
        if not rospy.get_param("/use_sim_time", False):
            rospy.logwarn("simulator: /use_sim_time is not true; other nodes will not "
                          "follow the simulated /clock")
        self.world = load_world(world_name)
        start = self.world.start(start_name)
        self.sim = Simulator(self.world, self.options, start)
        if self.sim.start_in_collision:
            rospy.logwarn("simulator: start pose %s of world %s touches an obstacle"
                          % (start_name, self.world.name))
        self.odom_noise = noise and any(getattr(self.options.odometry_noise, a) > 0
                                        for a in ("alpha1", "alpha2", "alpha3", "alpha4"))
        self.lock = threading.Lock()
        self.drops = DropCounter("simulator", ("cmd_vel_not_finite",))

        latched = dict(queue_size=1, latch=True)
        self.pub_clock = rospy.Publisher("/clock", Clock, queue_size=10)
        self.pub_scan = rospy.Publisher("scan", LaserScan, queue_size=5)
        self.pub_image = rospy.Publisher("main_camera/rgb/image_raw", Image, queue_size=2)
        self.pub_cloud = rospy.Publisher("main_camera/depth_registered/points", PointCloud2,
                                         queue_size=2)
        self.pub_door = rospy.Publisher("door_camera/depth/points", PointCloud2,
                                        queue_size=2)
        self.pub_info = rospy.Publisher("main_camera/rgb/camera_info", CameraInfo,
                                        queue_size=2)
        self.pub_door_info = rospy.Publisher("door_camera/depth/camera_info", CameraInfo,
                                             queue_size=2)
        self.pub_odom = rospy.Publisher("odom", Odometry, queue_size=10)
        self.pub_gt_pose = rospy.Publisher("sim/robot_pose", PoseStamped, queue_size=5)
        self.pub_gt_room = rospy.Publisher("sim/room", String, **latched)
        self.pub_gt_room_id = rospy.Publisher("sim/room_id", Int32, **latched)
        self.pub_gt_objects = rospy.Publisher("sim/objects", String, **latched)
        self.pub_collisions = rospy.Publisher("sim/collisions", UInt32, **latched)
        self.pub_world = rospy.Publisher("sim/world", String, **latched)
        self.pub_map = rospy.Publisher("map", OccupancyGrid, **latched) if self.gt_map else None
        self.tf = tf2_ros.TransformBroadcaster()
        self.tf_static = tf2_ros.StaticTransformBroadcaster()
        rospy.Subscriber("cmd_vel", Twist, self._on_cmd_vel, queue_size=5)
        self._room = None

    # -------------------------------------------------------------- callbacks
    def _on_cmd_vel(self, msg: Twist) -> None:
        with self.lock:
            ok = self.sim.command(msg.linear.x, msg.angular.z)
        if not ok:
            self.drops.drop("cmd_vel_not_finite", "linear.x %r, angular.z %r"
                            % (msg.linear.x, msg.angular.z))

    # -------------------------------------------------------------- publishing
    def stamp(self) -> rospy.Time:
        return rospy.Time.from_sec(TIME_OFFSET + self.sim.time)

    def _publish_static(self) -> None:
        stamp = self.stamp()
        tfs = mount_transforms(self.sim.lidar, self.sim.main_camera, self.sim.door_camera,
                               stamp)
        if self.gt_map and not self.odom_noise:
            # the odom frame's origin is the start pose, which the map (= world) knows
            tfs.append(planar_transform("map", "odom", self.sim.odom_origin, stamp))
        self.tf_static.sendTransform(tfs)
        self.pub_world.publish(String(self.world.source))
        self.pub_gt_objects.publish(String(objects_json(self.world)))
        self.pub_collisions.publish(UInt32(0))
        if self.pub_map is not None:
            grid, origin = self.sim.ground_truth_map(self.gt_map_mode)
            self.pub_map.publish(occupancy_grid_msg(grid, origin,
                                                    self.options.map_resolution, stamp))

    def _publish_odom(self, stamp: rospy.Time) -> None:
        odom = self.sim.odom_pose
        self.pub_odom.publish(odometry_msg(odom, self.sim.drive.v, self.sim.drive.w, stamp))
        tfs = [planar_transform("odom", "base_footprint", odom, stamp)]
        if self.gt_map and self.odom_noise:
            tfs.append(planar_transform("map", "odom", map_to_odom(self.sim.pose, odom),
                                        stamp))
        self.tf.sendTransform(tfs)

    def _publish_ground_truth(self, stamp: rospy.Time) -> None:
        p = self.sim.pose
        msg = PoseStamped()
        msg.header.stamp = stamp
        msg.header.frame_id = "world"
        msg.pose.position.x, msg.pose.position.y = p.x, p.y
        o = msg.pose.orientation
        o.x, o.y, o.z, o.w = quaternion_from_yaw(p.yaw)
        self.pub_gt_pose.publish(msg)
        idx = self.sim.room_index()
        if idx != self._room:
            self._room = idx
            self.pub_gt_room.publish(String(self.world.rooms[idx].name if idx >= 0 else ""))
            self.pub_gt_room_id.publish(Int32(idx))

    def _update_enabled(self) -> None:
        """Render a camera only while someone listens (as openni2 does)."""
        en = self.sim.enabled
        en["scan"] = self.pub_scan.get_num_connections() > 0
        en["main"] = (self.pub_cloud.get_num_connections()
                      + self.pub_image.get_num_connections()
                      + self.pub_info.get_num_connections()) > 0
        en["door"] = (self.pub_door.get_num_connections()
                      + self.pub_door_info.get_num_connections()) > 0

    def spin(self) -> None:
        # publish the first clock before anything else so that listeners have a time
        self.pub_clock.publish(Clock(self.stamp()))
        self._publish_static()
        wall0 = time.monotonic()
        sim0 = self.sim.time
        next_check = 0.0
        while not rospy.is_shutdown():
            if self.sim.time >= next_check:
                self._update_enabled()
                next_check = self.sim.time + 0.5
            with self.lock:
                ev = self.sim.step()
            stamp = self.stamp()
            self.pub_clock.publish(Clock(stamp))
            if ev.odom:
                self._publish_odom(stamp)
            if ev.scan is not None:
                self.pub_scan.publish(scan_msg(ev.scan, self.sim.lidar, stamp))
            if ev.main_frame is not None:
                frame = "main_camera_optical_frame"
                if self.pub_cloud.get_num_connections():
                    self.pub_cloud.publish(cloud_msg(ev.main_frame.points, ev.main_frame.rgb,
                                                     stamp, frame))
                if self.pub_image.get_num_connections():
                    self.pub_image.publish(image_msg(ev.main_frame.rgb, stamp, frame))
                self.pub_info.publish(camera_info_msg(self.sim.main_camera, stamp, frame))
            if ev.door_frame is not None:
                self.pub_door.publish(cloud_msg(ev.door_frame.points, None, stamp,
                                                "door_camera_optical_frame"))
                self.pub_door_info.publish(camera_info_msg(self.sim.door_camera, stamp,
                                                           "door_camera_optical_frame"))
            if ev.ground_truth:
                self._publish_ground_truth(stamp)
            if ev.new_collision:
                rospy.logwarn("simulator: collision %d at (%.2f, %.2f)" % (
                    self.sim.collisions, self.sim.pose.x, self.sim.pose.y))
                self.pub_collisions.publish(UInt32(self.sim.collisions))
            if self.rate_factor > 0.0:
                ahead = (self.sim.time - sim0) / self.rate_factor - (time.monotonic() - wall0)
                if ahead > 0.0:
                    time.sleep(ahead)   # pacing the clock we own: wall time on purpose


def main() -> None:
    rospy.init_node("simulator")
    try:
        node = SimulatorNode()
    except (ValueError, KeyError) as err:
        rospy.logfatal("simulator: %s" % err)
        raise SystemExit(1)
    try:
        node.spin()
    except rospy.ROSInterruptException:
        pass


if __name__ == "__main__":
    main()


# ------------------------------------------------------------------ offline / benchmark
def offline_run(sim: Simulator, seconds: float, v: float = 0.15, w: float = 0.5
                ) -> Dict[str, float]:
    """Drive ``sim`` for ``seconds`` of simulated time with every sensor on and build and
    serialise every message the node would publish (no master needed): the node's own
    cost without the transport. Returns counts and wall times."""
    import io

    sim.enabled.update(scan=True, main=True, door=True)
    counts = {"steps": 0, "scan": 0, "cloud": 0, "image": 0, "door": 0, "odom": 0,
              "bytes": 0}
    t_sense = 0.0
    wall0 = time.perf_counter()
    n = int(math.ceil(seconds / sim.dt - 1e-9))

    def out(msg: Any) -> None:
        buf = io.BytesIO()
        msg.serialize(buf)
        counts["bytes"] += buf.tell()

    for _ in range(n):
        sim.command(v, w)
        t0 = time.perf_counter()
        ev = sim.step()
        t_sense += time.perf_counter() - t0
        stamp = rospy.Time.from_sec(TIME_OFFSET + sim.time)
        out(Clock(stamp))
        counts["steps"] += 1
        if ev.odom:
            odom = sim.odom_pose
            out(odometry_msg(odom, sim.drive.v, sim.drive.w, stamp))
            out(planar_transform("odom", "base_footprint", odom, stamp))
            counts["odom"] += 1
        if ev.scan is not None:
            out(scan_msg(ev.scan, sim.lidar, stamp))
            counts["scan"] += 1
        if ev.main_frame is not None:
            out(cloud_msg(ev.main_frame.points, ev.main_frame.rgb, stamp,
                          "main_camera_optical_frame"))
            out(image_msg(ev.main_frame.rgb, stamp, "main_camera_optical_frame"))
            counts["cloud"] += 1
            counts["image"] += 1
        if ev.door_frame is not None:
            out(cloud_msg(ev.door_frame.points, None, stamp, "door_camera_optical_frame"))
            counts["door"] += 1
    wall = time.perf_counter() - wall0
    result = {k: float(v_) for k, v_ in counts.items()}
    result.update(sim_seconds=sim.time, wall_seconds=wall, step_seconds=t_sense,
                  real_time_factor=sim.time / wall if wall > 0 else float("inf"))
    return result


def benchmark_main(argv: Optional[Sequence[str]] = None) -> int:
    """``sim_benchmark``: the simulator's own real-time factor with all sensors on, on
    one core; the last line is ``key=value`` pairs ending in ``real_time_factor=X``
    (``scans_per_s`` and ``clouds_per_s``: messages built per wall second). A bad world,
    start or config file is a one-line error and exit status 1."""
    import argparse
    import os

    parser = argparse.ArgumentParser(description=benchmark_main.__doc__)
    parser.add_argument("--world", default="home")
    parser.add_argument("--start", default="1")
    parser.add_argument("--seconds", type=float, default=30.0, help="simulated seconds")
    parser.add_argument("--config", default=config_path("simulator.yaml"))
    parser.add_argument("--all-cores", action="store_true",
                        help="do not pin the process to one CPU core")
    args = parser.parse_args(argv)
    if not args.seconds > 0:
        parser.error("--seconds must be positive, got %g" % args.seconds)
    try:
        opts = options_from_params(load_yaml(args.config).get("simulator", {}), {}, True)
        world = load_world(args.world)
        start = world.start(args.start)
    except (ValueError, KeyError, OSError) as err:
        msg = str(err.args[0] if isinstance(err, KeyError) and err.args else err)
        print("sim_benchmark: %s" % msg.strip().splitlines()[0], file=sys.stderr)
        return 1
    if not args.all_cores and hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})
    t0 = time.perf_counter()
    sim = Simulator(world, opts, start)
    setup = time.perf_counter() - t0
    res = offline_run(sim, args.seconds)
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else -1
    print("world %s: %d boxes, %d triangles, setup %.3f s"
          % (world.name, len(sim.scene.boxes), sim.scene.triangle_count, setup))
    print("simulated %.1f s in %.2f s wall (%.2f s stepping + ray casting, the rest "
          "building and serialising messages)" % (res["sim_seconds"], res["wall_seconds"],
                                                  res["step_seconds"]))
    print("messages: %d scans, %d clouds %dx%d, %d images, %d door clouds %dx%d, %d odom; "
          "%.1f MB serialised" % (res["scan"], res["cloud"], opts.main_camera.width,
                                  opts.main_camera.height, res["image"], res["door"],
                                  opts.door_camera.width, opts.door_camera.height,
                                  res["odom"], res["bytes"] / 1e6))
    print("world=%s cores=%d sim_seconds=%.1f wall_seconds=%.3f scans_per_s=%.2f "
          "clouds_per_s=%.2f real_time_factor=%.2f"
          % (world.name, cores, res["sim_seconds"], res["wall_seconds"],
             res["scan"] / res["wall_seconds"], res["cloud"] / res["wall_seconds"],
             res["real_time_factor"]))
    return 0
