"""vision node (thesis 5.4.1-5.4.2, 6.4): main camera image + organized cloud + odometry
tf -> /vision/result (VisionResult) and /vision/high_confidence_objects.

Two threads (6.4): rospy's callbacks receive images and clouds, pair them by stamp and
gate them on odometry (section ``vision_gate``: >= 0.3 m or >= 0.1 rad since the last
processed image, none while turning faster than 0.5 rad/s); a pair that passes goes into
a one-slot buffer (an unprocessed older pair is replaced). The processing thread runs
the backend (``~backend``: ``cnn`` or ``sim``), the shared post-processing (section
``postprocess``) and publishes.

Parameters: ``~config`` (config/perception.yaml), ``~backend`` (sim), ``~seed`` (0),
``~robot_frame`` (base_footprint), ``~odom_frame`` (odom), ``~tf_timeout`` (0.1 s),
``~sync_tolerance`` (0.02 s between image and cloud stamps); sim backend:
``~sim_config`` (config/sim_detector.yaml), ``~simulator_config``
(config/simulator.yaml, for the camera model), ``~world`` (default: the simulator's
latched /sim/world), ground truth from /sim/robot_pose. Every dropped frame is counted
per reason on ``/diagnostics`` (status ``vision``, with a throttled warning):
``odom_tf`` (no robot pose in odom at the image's stamp), ``odom_not_finite`` (NaN/inf in
that pose), ``malformed_message`` (image or cloud unreadable), ``empty_message``,
``ground_truth`` (sim backend: no world or true pose near the stamp),
``processing_error`` (the backend raised). An image without a cloud of the same stamp
waits and is not counted.
"""
from __future__ import annotations

import collections
import math
import threading
from typing import Deque, Optional, Tuple

import numpy as np
import rospy
import tf2_ros
from geometry_msgs.msg import Point, PoseStamped
from sensor_msgs.msg import Image, PointCloud2
from std_msgs.msg import String

from active_object_search import config_path
from active_object_search.core import vocab
from active_object_search.core.geometry import yaw_from_quaternion
from active_object_search.msg import DetectionSample, HighConfidenceObjects, VisionResult
from active_object_search.nodes.diagnostics import DropCounter
from active_object_search.nodes.steady_tf import SteadyBuffer
from active_object_search.perception.backend import Frame
from active_object_search.perception.gating import (LatestSlot, MotionGate,
                                                    MotionGateOptions, angular_velocity)
from active_object_search.perception.options import options_from
from active_object_search.perception.msg_conversion import (cloud_to_array, image_to_rgb,
                                                            transform_to_matrix,
                                                            yaw_of_matrix)
from active_object_search.perception.vision_postprocess import (PostprocessOptions,
                                                                postprocess)


class GroundTruthPoses:
    """Recent true robot poses from the simulator (sim backend only)."""

    def __init__(self, keep: float = 2.0):
        self.keep = keep
        self.poses: Deque[Tuple[float, float, float, float]] = collections.deque()
        self.lock = threading.Lock()

    def on_pose(self, msg: PoseStamped) -> None:
        q = msg.pose.orientation
        yaw = yaw_from_quaternion(q.x, q.y, q.z, q.w)
        t = msg.header.stamp.to_sec()
        with self.lock:
            self.poses.append((t, msg.pose.position.x, msg.pose.position.y, yaw))
            while self.poses and t - self.poses[0][0] > self.keep:
                self.poses.popleft()

    def at(self, t: float, tolerance: float = 0.11) -> Tuple[float, float, float]:
        with self.lock:
            poses = list(self.poses)
        if not poses:
            raise LookupError("no ground-truth pose on /sim/robot_pose yet")
        best = min(poses, key=lambda p: abs(p[0] - t))
        if abs(best[0] - t) > tolerance:
            raise LookupError("nearest ground-truth pose is %.2f s from the image"
                              % abs(best[0] - t))
        return best[1], best[2], best[3]


class VisionNode:
    def __init__(self) -> None:
        cfg = rospy.get_param("~config", config_path("perception.yaml"))
        private = rospy.get_param("~", {})
        self.gate = MotionGate(options_from(MotionGateOptions, cfg, "vision_gate", {}))
        self.post = options_from(PostprocessOptions, cfg, "postprocess", private)
        self.rng = np.random.default_rng(int(rospy.get_param("~seed", 0)))
        self.robot_frame = rospy.get_param("~robot_frame", "base_footprint")
        self.odom_frame = rospy.get_param("~odom_frame", "odom")
        self.timeout = rospy.Duration(float(rospy.get_param("~tf_timeout", 0.1)))
        self.sync = float(rospy.get_param("~sync_tolerance", 0.02))
        self.backend_name = str(rospy.get_param("~backend", "sim"))
        self.objects = vocab.objects()
        self.tf_buffer = SteadyBuffer(rospy.Duration(10.0))
        self.tf_listener = tf2_ros.TransformListener(self.tf_buffer)
        self.slot: LatestSlot = LatestSlot()
        self.lock = threading.Lock()
        self.gate_lock = threading.Lock()
        self.images: Deque[Image] = collections.deque(maxlen=5)
        self.clouds: Deque[PointCloud2] = collections.deque(maxlen=5)
        self.drops = DropCounter("vision", ("odom_tf", "odom_not_finite",
                                            "malformed_message", "empty_message",
                                            "ground_truth", "processing_error"))
        self.processed = 0
        self.ground_truth: Optional[GroundTruthPoses] = None
        self.backend = None
        self._sim_world: Optional[str] = rospy.get_param("~world", None)
        self._sim_cfg = rospy.get_param("~sim_config", config_path("sim_detector.yaml"))
        self._simulator_cfg = rospy.get_param("~simulator_config",
                                              config_path("simulator.yaml"))
        if self.backend_name == "cnn":
            from active_object_search.perception.cnn_backend import CnnBackend, CnnOptions
            self.backend = CnnBackend(options_from(CnnOptions, cfg, "cnn", private))
        elif self.backend_name == "sim":
            self.ground_truth = GroundTruthPoses()
            rospy.Subscriber("sim/robot_pose", PoseStamped, self.ground_truth.on_pose,
                             queue_size=20)
            if not self._sim_world:
                rospy.Subscriber("sim/world", String, self._on_world, queue_size=1)
        else:
            raise ValueError("vision: unknown backend %r (cnn, sim)" % self.backend_name)
        self.pub_result = rospy.Publisher("vision/result", VisionResult, queue_size=5)
        self.pub_objects = rospy.Publisher("vision/high_confidence_objects",
                                           HighConfidenceObjects, queue_size=5)
        rospy.Subscriber("main_camera/rgb/image_raw", Image, self.on_image, queue_size=2,
                         buff_size=2 ** 24)
        rospy.Subscriber("main_camera/depth_registered/points", PointCloud2, self.on_cloud,
                         queue_size=2, buff_size=2 ** 24)
        rospy.on_shutdown(self.slot.close)
        self.worker = threading.Thread(target=self.process_loop, name="vision_process",
                                       daemon=True)
        self.worker.start()
        rospy.loginfo("vision: backend %s", self.backend_name)

    # ------------------------------------------------------------ sim backend setup
    def _on_world(self, msg: String) -> None:
        self._sim_world = msg.data

    def _ensure_sim_backend(self) -> None:
        if self.backend is not None:
            return
        if not self._sim_world:
            raise LookupError("no world yet (set ~world or run the simulator, which "
                              "publishes /sim/world)")
        from active_object_search.core.params import from_dict, load_yaml
        from active_object_search.perception.sim_detector import (SimBackend, SimDetector,
                                                                  SimDetectorOptions)
        from active_object_search.sim.options import CameraOptions
        from active_object_search.sim.scene import Scene
        from active_object_search.sim.sensors import DepthCamera
        from active_object_search.sim.world import load_world
        try:
            world = load_world(self._sim_world)
            sim_cfg = load_yaml(self._simulator_cfg).get("simulator", {})
            camera = DepthCamera(from_dict(CameraOptions, sim_cfg.get("main_camera", {})))
            options = options_from(SimDetectorOptions, self._sim_cfg, "sim_detector", {})
            self.backend = SimBackend(SimDetector(Scene(world), camera, options,
                                                  self.rng))
        except (ValueError, KeyError, OSError) as err:
            # a bad world or config (e.g. an unknown class or room-type name) does not
            # get better with the next frame: say so once and stop the node
            rospy.logfatal("vision: cannot build the simulated detector: %s: %s"
                           % (type(err).__name__, err))
            rospy.signal_shutdown("vision: bad sim backend configuration")
            raise LookupError("sim backend configuration: %s" % err) from err
        rospy.loginfo("vision: simulated detector over world %s", world.name)

    # ------------------------------------------------------------ receiving thread
    def on_image(self, msg: Image) -> None:
        with self.lock:
            self.images.append(msg)
        self._try_pair()

    def on_cloud(self, msg: PointCloud2) -> None:
        with self.lock:
            self.clouds.append(msg)
        self._try_pair()

    def _try_pair(self) -> None:
        with self.lock:
            pair = None
            for img in reversed(self.images):
                for cloud in reversed(self.clouds):
                    if abs((img.header.stamp - cloud.header.stamp).to_sec()) <= self.sync:
                        pair = (img, cloud)
                        break
                if pair:
                    break
            if pair is None:
                return
            stamp = pair[0].header.stamp
            self.images = collections.deque((m for m in self.images
                                             if m.header.stamp > stamp), maxlen=5)
            self.clouds = collections.deque((m for m in self.clouds
                                             if m.header.stamp > stamp), maxlen=5)
        self._gate(*pair)

    def _pose(self, stamp: rospy.Time) -> Tuple[float, float, float]:
        m = transform_to_matrix(self.tf_buffer.lookup_transform(
            self.odom_frame, self.robot_frame, stamp, self.timeout))
        return float(m[0, 3]), float(m[1, 3]), yaw_of_matrix(m)

    def _gate(self, image: Image, cloud: PointCloud2) -> None:
        stamp = image.header.stamp
        try:
            pose = self._pose(stamp)
        except tf2_ros.TransformException as err:
            self.drops.drop("odom_tf", err)
            return
        window = self.gate.options.velocity_window
        turn = 0.0
        if stamp.to_sec() > window:
            try:
                before = self._pose(stamp - rospy.Duration(window))
                turn = angular_velocity(before[2], pose[2], window)
            except tf2_ros.TransformException:
                turn = 0.0          # no odometry that far back yet (start-up)
        with self.gate_lock:              # image and cloud callbacks run in two threads
            try:
                passed = self.gate.check(pose, turn, commit=False)
            except ValueError as err:     # NaN/inf in the odometry tf
                self.drops.drop("odom_not_finite", err)
                return
        if passed:
            self.slot.put((image, cloud, turn, pose))

    # ------------------------------------------------------------ processing thread
    def process_loop(self) -> None:
        # waits on the slot without a wall-clock timeout: put() wakes it, and the
        # shutdown hook closes the slot (see __init__)
        while not rospy.is_shutdown():
            item = self.slot.take()
            if item is None:
                if self.slot.closed:
                    break
                continue
            image, cloud, turn, pose = item
            with self.gate_lock:
                self.gate.commit(pose)    # the reference is what gets processed
            try:
                done = self.process(image, cloud, turn)
            except Exception as err:  # a backend failure must not kill the node
                self.drops.drop("processing_error", "%s: %s" % (type(err).__name__, err))
                done = False
            if not done:
                with self.gate_lock:
                    self.gate.revert(pose)

    def process(self, image: Image, cloud_msg: PointCloud2, turn: float) -> bool:
        """Process one gated pair; False when it was dropped (counted)."""
        try:
            rgb = image_to_rgb(image)
            cloud = cloud_to_array(cloud_msg)
        except ValueError as err:
            self.drops.drop("malformed_message", err)
            return False
        if rgb.size == 0 or cloud.size == 0:
            self.drops.drop("empty_message", "image %dx%d, cloud %dx%d"
                       % (image.width, image.height, cloud_msg.width, cloud_msg.height))
            return False
        true_pose = None
        if self.backend_name == "sim":
            try:
                self._ensure_sim_backend()
                true_pose = self.ground_truth.at(image.header.stamp.to_sec())
            except LookupError as err:
                self.drops.drop("ground_truth", err)
                return False
        frame = Frame(rgb, cloud, image.header.stamp.to_sec(), turn, true_pose)
        output = self.backend.process(frame)
        res = postprocess(output, cloud, self.objects.darknet_to_object_id, self.post,
                          self.rng)
        self.publish(res, image, cloud_msg)
        self.processed += 1
        return True

    def publish(self, res, image: Image, cloud_msg: PointCloud2) -> None:
        msg = VisionResult()
        msg.header.stamp = image.header.stamp
        msg.header.frame_id = cloud_msg.header.frame_id
        msg.camera_pose_stamp = cloud_msg.header.stamp
        msg.odom_frame = self.odom_frame
        msg.room_type_probabilities = res.room_type_probabilities.tolist()
        for p, probs in zip(res.sample_points, res.sample_probabilities):
            s = DetectionSample()
            s.position = Point(float(p[0]), float(p[1]), float(p[2]))
            s.probabilities = probs.tolist()
            msg.samples.append(s)
        self.pub_result.publish(msg)
        hc = HighConfidenceObjects()
        hc.header = msg.header
        hc.positions = [Point(float(p[0]), float(p[1]), float(p[2]))
                        for p in res.object_positions]
        hc.object_types = [int(t) for t in res.object_types]
        hc.confidences = [float(c) for c in res.object_confidences]
        self.pub_objects.publish(hc)


def main() -> None:
    rospy.init_node("vision")
    try:
        VisionNode()
    except (ValueError, FileNotFoundError) as err:
        rospy.logfatal("vision: %s" % err)
        raise SystemExit(1)
    rospy.spin()
