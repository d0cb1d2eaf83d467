"""Record the mapping node's input on the simulator, without a ROS master: the bag that
``mapping_offline`` reads (the contract of docs/mapping_benchmark.md).

The robot stands still for a second (so that the map frame, the odom frame at the first
scan, is the start pose), then visits every room of the world, nearest first: the tour
planning and the pure-pursuit driving are ``slam_eval.sim_drive``'s (``plan_tour``,
``drive``), and at each room's point it turns once on the spot, slowly enough for the
vision gate (6.4), so that the camera sees the room around it; then it looks at each
table and desk of the room from its nearest reachable side (close enough for the small
things on it, far enough for the top to be in view) and sweeps the camera across it. In a
world whose rooms form loops (a room reached through two different chains of doorways) it
then drives round each loop of the room graph (:func:`room_loops`), through every doorway
of the loop in turn, so the hybrid map closes it and switches into a known room through
another doorway than the one it left by. It ends back at the start. The simulator runs with its configured sensor and odometry noise
(config/simulator.yaml) and every sensor on; every step's output goes through the same
cores and message conversions as the live nodes:

- ``/scan_filtered``: the simulator's ``scan_msg``, then the scan_filter core
  (perception/scan_filter.py), as nodes/scan_filter.py builds its message;
- ``/tf``: ``odom -> base_footprint`` from the noisy odometry at the odometry rate and at
  every scan and cloud; ``/tf_static``: the simulator's ``mount_transforms``;
- ``/main_camera/depth_registered/points``: the simulator's ``cloud_msg`` (organized,
  NaN where no depth, x/y/z only: the mapping reads no colour);
- ``/vision/result``: the main camera frames that pass the vision gate (odometry pose and
  turn rate, section ``vision_gate``) through the ``sim`` backend and the shared
  post-processing, as nodes/vision.py builds the message;
- ``/door_detection/doorways``: the door camera frames that pass the door gate through
  the doorway detection core with the raw scan nearest in time moved to the cloud's
  instant through the odometry, as nodes/door_detection.py does.

Stamps are the simulator node's: sim time plus its ``TIME_OFFSET``.
"""
from __future__ import annotations

import collections
import dataclasses
import math
from typing import Callable, Deque, Dict, List, Optional, Tuple

import numpy as np

import rosbag
import rospy
from geometry_msgs.msg import Point, Pose as PoseMsg, PoseArray
from sensor_msgs.msg import LaserScan
from tf2_msgs.msg import TFMessage

from active_object_search import config_path
from active_object_search.core import vocab
from active_object_search.core.geometry import Pose2D, compose, inverse, quaternion_from_yaw
from active_object_search.core.params import load_yaml, param
from active_object_search.msg import DetectionSample, VisionResult
from active_object_search.nodes.simulator import (TIME_OFFSET, cloud_msg, mount_transforms,
                                                  options_from_params, planar_transform,
                                                  scan_msg)
from active_object_search.perception.backend import Frame
from active_object_search.perception.door_detection import (DoorDetectionOptions,
                                                            detect_doorways)
from active_object_search.perception.gating import (MotionGate, MotionGateOptions,
                                                    angular_velocity)
from active_object_search.perception.msg_conversion import filtered_scan_message
from active_object_search.perception.options import options_from
from active_object_search.perception.scan_filter import (ScanFilterOptions, filter_scan,
                                                         scan_points)
from active_object_search.perception.sim_detector import (SimBackend, SimDetector,
                                                          SimDetectorOptions)
from active_object_search.perception.vision_postprocess import (PostprocessOptions,
                                                                VisionOutput, postprocess)
from active_object_search.sim.render import label_point
from active_object_search.sim.simulator import SensorEvents, Simulator
from active_object_search.sim.world import World
from active_object_search.mapping_eval.loops import loop_waypoints, room_loops
from active_object_search.slam_eval.sim_drive import (UnreachableWaypoints, drive, plan_tour,
                                                     tour_through)

#: the topics of the contract, in the order a step writes them
TOPIC_TF = "/tf"
TOPIC_TF_STATIC = "/tf_static"
TOPIC_SCAN = "/scan_filtered"
TOPIC_CLOUD = "/main_camera/depth_registered/points"
TOPIC_VISION = "/vision/result"
TOPIC_DOORS = "/door_detection/doorways"
TOPICS = (TOPIC_TF, TOPIC_TF_STATIC, TOPIC_SCAN, TOPIC_CLOUD, TOPIC_VISION, TOPIC_DOORS)
# with ``raw``: the perception nodes' own input as well (the simulator node's messages),
# so that scan_filter and door_detection can be replayed against the cores' output above
TOPIC_RAW_SCAN = "/scan"
TOPIC_DOOR_CLOUD = "/door_camera/depth/points"
RAW_TOPICS = (TOPIC_RAW_SCAN, TOPIC_DOOR_CLOUD)
DOOR_OPTICAL = "door_camera_optical_frame"

ROBOT_FRAME = "base_footprint"
ODOM_FRAME = "odom"
MAIN_OPTICAL = "main_camera_optical_frame"


@dataclasses.dataclass(frozen=True)
class RecorderOptions:
    seed: int = param(0, "", section="", doc="simulator, detector and sampling seed")
    start: str = param("", "", section="", doc="named start pose ('' = the first)")
    speed: float = param(0.3, "m/s", lo=0.05, hi=0.7, section="",
                         doc="cruise speed of the pure pursuit (slam_benchmark's)")
    clearance: float = param(0.35, "m", lo=0.0, section="",
                             doc="planned path kept this far from obstacles")
    spin_rate: float = param(0.4, "rad/s", lo=0.0, hi=3.0, section="",
                             doc="turn on the spot at each room (0: no turn); below the "
                                 "vision gate's 0.5 rad/s")
    stand_s: float = param(1.0, "s", lo=0.0, section="",
                           doc="standing still at the start and at the end")
    max_time: float = param(1500.0, "s", lo=0.0, lo_open=True, section="",
                            doc="the recording stops at this sim time")
    view_tables: bool = param(True, "", section="",
                              doc="after the turn, look at each table and desk of the room "
                                  "from its nearest reachable side")
    table_views: int = param(2, "", lo=1, hi=2, section="",
                             doc="viewpoints per table: the nearest, then the opposite")
    table_sweep: float = param(0.5, "rad", lo=0.0, hi=1.5, section="",
                               doc="the camera sweeps this far to each side of a table")
    max_scan_offset: float = param(0.2, "s", lo=0.0, section="",
                                   doc="door detection: the scan must be this close")
    drive_loops: bool = param(True, "", section="",
                              doc="after the rooms, drive round each loop of the room graph "
                                  "through its doorways")
    loop_offset: float = param(0.6, "m", lo=0.1, section="",
                               doc="a loop's waypoints lie this far before and behind each "
                                   "of its doorways")
    raw: bool = param(False, "", section="",
                      doc="also write the raw scans and every door camera cloud (the "
                          "perception nodes' input)")


@dataclasses.dataclass
class RecordSummary:
    """What the recording did, for the scorer and the report (JSON-able)."""
    world: str
    start: Tuple[float, float, float]
    sim_s: float = 0.0
    messages: Dict[str, int] = dataclasses.field(default_factory=dict)
    rooms_planned: List[str] = dataclasses.field(default_factory=list)
    rooms_unreachable: List[str] = dataclasses.field(default_factory=list)
    rooms_visited: List[str] = dataclasses.field(default_factory=list)
    tables_unreachable: List[str] = dataclasses.field(default_factory=list)
    #: the loops of the room graph driven round (rooms in driving order), and those the
    #: drive could not (a waypoint unreachable)
    loops_driven: List[List[str]] = dataclasses.field(default_factory=list)
    loops_not_driven: List[List[str]] = dataclasses.field(default_factory=list)
    #: object id -> most valid-depth pixels of it in one processed vision frame
    seen_pixels: Dict[int, int] = dataclasses.field(default_factory=dict)
    collisions: int = 0
    path_length_m: float = 0.0
    truth: List[Tuple[float, float, float, float]] = dataclasses.field(default_factory=list)
    odometry_final_error_m: float = 0.0
    #: world cells (row 0 = smallest y) where the main camera saw a surface above the
    #: ground margin, with the grid's origin and resolution: what the 3D map can know
    camera_surface: Optional[np.ndarray] = None
    camera_surface_origin: Tuple[float, float] = (0.0, 0.0)
    camera_surface_resolution: float = 0.05

    def to_json_dict(self) -> dict:
        """Everything as JSON types (the camera-surface grid as its shape and the flat
        indices of its set cells)."""
        d = dataclasses.asdict(self)
        grid = d.pop("camera_surface")
        d["seen_pixels"] = {str(k): v for k, v in self.seen_pixels.items()}
        if grid is not None:
            d["camera_surface_shape"] = list(grid.shape)
            d["camera_surface_cells"] = np.flatnonzero(grid).tolist()
        return d

    @staticmethod
    def from_json_dict(d: dict) -> "RecordSummary":
        d = dict(d)
        shape = d.pop("camera_surface_shape", None)
        cells = d.pop("camera_surface_cells", [])
        d["seen_pixels"] = {int(k): int(v) for k, v in d.get("seen_pixels", {}).items()}
        d["start"] = tuple(d["start"])
        d["camera_surface_origin"] = tuple(d["camera_surface_origin"])
        d["truth"] = [tuple(t) for t in d.get("truth", [])]
        names = {f.name for f in dataclasses.fields(RecordSummary)}
        unknown = set(d) - names
        if unknown:
            raise ValueError("recording summary: unknown keys %s" % sorted(unknown))
        s = RecordSummary(**d)
        if shape is not None:
            grid = np.zeros(int(np.prod(shape)), dtype=bool)
            grid[np.asarray(cells, dtype=int)] = True
            s.camera_surface = grid.reshape(shape)
        return s

    def seen_classes(self, min_pixels: int = 1) -> List[int]:
        return sorted(c for c, n in self.seen_pixels.items() if n >= min_pixels)


# ------------------------------------------------------------------ message builders
def stamp_of(sim_time: float) -> rospy.Time:
    """The simulator node's stamp of a sim time."""
    return rospy.Time.from_sec(TIME_OFFSET + sim_time)


def filtered_scan_msg(raw: LaserScan, index: int, options: ScanFilterOptions) -> LaserScan:
    """/scan_filtered of one /scan, as nodes/scan_filter.py builds it (ValueError from the
    core for a scan it rejects)."""
    out = filter_scan(raw.ranges, raw.angle_min, raw.angle_increment, raw.range_min,
                      raw.range_max, index, options)
    return filtered_scan_message(raw, out)


def vision_result_msg(res: VisionOutput, stamp: rospy.Time, frame: str,
                      odom_frame: str = ODOM_FRAME) -> VisionResult:
    """VisionResult of one post-processed image, as nodes/vision.py publishes it (image
    and cloud share the stamp in the simulator)."""
    msg = VisionResult()
    msg.header.stamp = stamp
    msg.header.frame_id = frame
    msg.camera_pose_stamp = stamp
    msg.odom_frame = odom_frame
    msg.room_type_probabilities = np.asarray(res.room_type_probabilities).tolist()
    for p, probs in zip(res.sample_points, res.sample_probabilities):
        s = DetectionSample()
        s.position = Point(float(p[0]), float(p[1]), float(p[2]))
        s.probabilities = np.asarray(probs).tolist()
        msg.samples.append(s)
    return msg


def doorways_msg(doorways, stamp: rospy.Time, frame: str = ROBOT_FRAME) -> PoseArray:
    """/door_detection/doorways of one check, as nodes/door_detection.py publishes it."""
    out = PoseArray()
    out.header.stamp = stamp
    out.header.frame_id = frame
    for door in doorways:
        p = PoseMsg()
        p.position.x, p.position.y = door.x, door.y
        (p.orientation.x, p.orientation.y, p.orientation.z,
         p.orientation.w) = quaternion_from_yaw(door.yaw)
        out.poses.append(p)
    return out


# ------------------------------------------------------------------ the recorder
class _Tap:
    """The simulator as ``sim_drive.drive`` sees it, with every step's sensor events
    handed to ``on_step``."""

    def __init__(self, sim: Simulator, on_step: Callable[[SensorEvents], None]):
        self._sim = sim
        self._on_step = on_step

    def __getattr__(self, name: str):
        return getattr(self._sim, name)

    def step(self) -> SensorEvents:
        ev = self._sim.step()
        self._on_step(ev)
        return ev


Writer = Callable[[str, object, rospy.Time], None]


class MappingRecorder:
    """Steps the simulator along the tour and turns every step into the contract's
    messages, handed to ``write(topic, msg, stamp)`` in stamp order."""

    def __init__(self, world: World, options: RecorderOptions, write: Writer,
                 perception_config: Optional[str] = None,
                 simulator_config: Optional[str] = None,
                 sim_detector_config: Optional[str] = None):
        self.world = world
        self.options = options
        self.write = write
        sim_cfg = load_yaml(simulator_config or config_path("simulator.yaml"))
        sim_opts = options_from_params(sim_cfg.get("simulator", {}), {}, noise=True)
        sim_opts = dataclasses.replace(sim_opts, seed=options.seed)
        start = world.start(options.start) if options.start else \
            world.start_poses[sorted(world.start_poses)[0]]
        self.start = start
        self.sim = Simulator(world, sim_opts, start, rng=np.random.default_rng(options.seed))
        self.sim.enabled.update(scan=True, main=True, door=True)
        self.tap = _Tap(self.sim, self.on_step)
        cfg = perception_config or config_path("perception.yaml")
        self.scan_options = options_from(ScanFilterOptions, cfg, "scan_filter", {})
        self.vision_gate = MotionGate(options_from(MotionGateOptions, cfg, "vision_gate", {}))
        self.door_gate = MotionGate(options_from(MotionGateOptions, cfg, "door_gate", {}))
        self.door_options = options_from(DoorDetectionOptions, cfg, "door_detection", {})
        self.post = options_from(PostprocessOptions, cfg, "postprocess", {})
        self.rng = np.random.default_rng(options.seed + 1)
        det_opts = options_from(SimDetectorOptions,
                                sim_detector_config or config_path("sim_detector.yaml"),
                                "sim_detector", {})
        # the vision node builds its own Scene and camera from the same world and config;
        # the simulator's are the same objects
        self.detector = SimDetector(self.sim.scene, self.sim.main_camera, det_opts, self.rng)
        self.backend = SimBackend(self.detector)
        self.darknet_to_object_id = vocab.objects().darknet_to_object_id
        self.summary = RecordSummary(world.name, (start.x, start.y, start.yaw),
                                     messages={t: 0 for t in TOPICS + (
                                         RAW_TOPICS if options.raw else ())})
        self.scan_count = 0
        self.last_scan: Optional[Tuple[float, np.ndarray, Pose2D]] = None
        self.yaw_history: Deque[Tuple[float, float]] = collections.deque()
        self._last_truth_xy: Optional[Tuple[float, float]] = None
        self._visited: List[str] = []
        gt, gt_origin = self.sim.ground_truth_map("slice")
        self.summary.camera_surface = np.zeros(gt.shape, dtype=bool)
        self.summary.camera_surface_origin = (float(gt_origin[0]), float(gt_origin[1]))
        self.summary.camera_surface_resolution = float(sim_opts.map_resolution)

    # -------------------------------------------------------------- per step
    def _emit(self, topic: str, msg, stamp: rospy.Time) -> None:
        self.write(topic, msg, stamp)
        self.summary.messages[topic] += 1

    def write_static(self) -> None:
        stamp = stamp_of(self.sim.time)
        tfs = mount_transforms(self.sim.lidar, self.sim.main_camera, self.sim.door_camera,
                               stamp)
        self._emit(TOPIC_TF_STATIC, TFMessage(tfs), stamp)

    def _odom(self) -> Pose2D:
        o = self.sim.odom_pose
        return Pose2D(o.x, o.y, o.yaw)

    def _turn_rate(self, t: float, yaw: float) -> float:
        """Turn rate over the gate's velocity window before t (0 at start-up), as the
        vision node measures it from the tf odometry."""
        window = self.vision_gate.options.velocity_window
        if t <= window or not self.yaw_history:
            return 0.0
        target = t - window
        t0, yaw0 = min(self.yaw_history, key=lambda e: abs(e[0] - target))
        if abs(t0 - target) > 0.02:
            return 0.0
        return angular_velocity(yaw0, yaw, window)

    def on_step(self, ev: SensorEvents) -> None:
        t = self.sim.time
        stamp = stamp_of(t)
        odom = self._odom()
        self.yaw_history.append((t, odom.theta))
        while self.yaw_history and t - self.yaw_history[0][0] > 1.0:
            self.yaw_history.popleft()
        truth = self.sim.pose
        if self._last_truth_xy is not None:
            self.summary.path_length_m += math.hypot(truth.x - self._last_truth_xy[0],
                                                     truth.y - self._last_truth_xy[1])
        self._last_truth_xy = (truth.x, truth.y)
        sensing = ev.scan is not None or ev.main_frame is not None or ev.door_frame is not None
        if ev.odom or sensing:
            self._emit(TOPIC_TF, TFMessage([planar_transform(ODOM_FRAME, ROBOT_FRAME,
                                                             self.sim.odom_pose, stamp)]),
                       stamp)
        if ev.scan is not None:
            self._on_scan(ev.scan, t, stamp, odom)
            self.summary.truth.append((t, truth.x, truth.y, truth.yaw))
            room = self.world.room_at(truth.x, truth.y)
            if room is not None and room.name not in self._visited:
                self._visited.append(room.name)
        if ev.main_frame is not None:
            self._on_main(ev, t, stamp, odom)
        if ev.door_frame is not None:
            self._on_door(ev, t, stamp, odom)

    def _on_scan(self, ranges: np.ndarray, t: float, stamp: rospy.Time, odom: Pose2D) -> None:
        raw = scan_msg(ranges, self.sim.lidar, stamp)
        if self.options.raw:
            self._emit(TOPIC_RAW_SCAN, raw, stamp)
        self.last_scan = (t, np.asarray(ranges, dtype=np.float64), odom)
        index = self.scan_count
        self.scan_count += 1
        self._emit(TOPIC_SCAN, filtered_scan_msg(raw, index, self.scan_options), stamp)

    def _on_main(self, ev: SensorEvents, t: float, stamp: rospy.Time, odom: Pose2D) -> None:
        frame = ev.main_frame
        self._emit(TOPIC_CLOUD, cloud_msg(frame.points, None, stamp, MAIN_OPTICAL), stamp)
        self._mark_surface(frame.points)
        turn = self._turn_rate(t, odom.theta)
        if not self.vision_gate.check(odom.as_tuple(), turn):
            return
        truth = self.sim.pose
        output = self.backend.process(Frame(frame.rgb, frame.points, t, turn,
                                            (truth.x, truth.y, truth.yaw)))
        res = postprocess(output, frame.points, self.darknet_to_object_id, self.post,
                          self.rng)
        self._emit(TOPIC_VISION, vision_result_msg(res, stamp, MAIN_OPTICAL), stamp)
        self._count_seen(frame)

    def _mark_surface(self, points: np.ndarray, ground_margin: float = 0.05) -> None:
        """Cells where this cloud (at the true pose) shows a surface above the ground."""
        q = self.sim.pose
        tf = self.sim.main_camera.pose_in_world(q.x, q.y, q.yaw)
        p = points.reshape(-1, 3)
        p = p[np.isfinite(p).all(axis=1)].astype(np.float64) @ tf[:3, :3].T + tf[:3, 3]
        p = p[p[:, 2] > ground_margin]
        s = self.summary
        grid = s.camera_surface
        c = np.floor((p[:, 0] - s.camera_surface_origin[0]) / s.camera_surface_resolution)
        r = np.floor((p[:, 1] - s.camera_surface_origin[1]) / s.camera_surface_resolution)
        ok = (r >= 0) & (c >= 0) & (r < grid.shape[0]) & (c < grid.shape[1])
        grid[r[ok].astype(int), c[ok].astype(int)] = True

    def _count_seen(self, frame) -> None:
        """Which labelled things this processed frame showed with valid depth (at least
        the detector's ``min_pixels``)."""
        valid = np.isfinite(frame.points).all(axis=2)
        owners, counts = np.unique(frame.owner[valid], return_counts=True)
        for owner, n in zip(owners.tolist(), counts.tolist()):
            item = self.detector.labelled.get(owner)
            if item is None or n < self.detector.options.min_pixels:
                continue    # the sim detector needs min_pixels of a thing to consider it
            cls = int(item.object_id)
            self.summary.seen_pixels[cls] = max(self.summary.seen_pixels.get(cls, 0), int(n))

    def _on_door(self, ev: SensorEvents, t: float, stamp: rospy.Time, odom: Pose2D) -> None:
        if self.options.raw:
            self._emit(TOPIC_DOOR_CLOUD, cloud_msg(ev.door_frame.points, None, stamp,
                                                   DOOR_OPTICAL), stamp)
        pose = odom.as_tuple()
        if not self.door_gate.moved_enough(pose):
            return
        if self.last_scan is None or abs(self.last_scan[0] - t) > self.options.max_scan_offset:
            return                      # the node counts a no_scan drop
        cam, lidar = self.sim.door_camera, self.sim.lidar
        pts = ev.door_frame.points.astype(np.float64) @ cam.r_base_optical.T + cam.mount
        t_scan, ranges, odom_scan = self.last_scan
        xy, _ = scan_points(ranges, lidar.angle_min, lidar.angle_increment,
                            lidar.options.range_min, lidar.options.range_max)
        # laser -> base_footprint at the scan's time -> odom -> base_footprint now
        moved = compose(inverse(odom), odom_scan)
        laser = moved.transform_points(xy + lidar.mount[:2])
        result = detect_doorways(pts, laser, self.door_options)
        self.door_gate.check(pose)
        self._emit(TOPIC_DOORS, doorways_msg(result.doorways, stamp), stamp)

    # -------------------------------------------------------------- the tour
    def room_order(self) -> List[Tuple[str, np.ndarray]]:
        """Rooms by their label points, greedily nearest first from the start."""
        left = [(r.name, np.asarray(label_point(r.polygon), float)) for r in self.world.rooms]
        pos = np.array([self.start.x, self.start.y])
        order = []
        while left:
            k = int(np.argmin([np.hypot(*(p - pos)) for _, p in left]))
            order.append(left.pop(k))
            pos = order[-1][1]
        return order

    def room_tables(self, room_name: str) -> list:
        """Tables and desks (furniture of kind ``table``) standing in a room, nearest the
        room's point first."""
        items = [f for f in self.world.furniture if f.kind == "table"]
        room = self.world.room(room_name)
        items = [f for f in items
                 if self.world.room_at(float(f.center[0]), float(f.center[1])) is room]
        p = self.sim.pose
        return sorted(items, key=lambda f: math.hypot(f.center[0] - p.x, f.center[1] - p.y))

    def _stand(self, seconds: float) -> None:
        end = self.sim.time + seconds
        while self.sim.time < end - 1e-9 and self.sim.time < self.options.max_time:
            self.sim.command(0.0, 0.0)
            self.tap.step()

    def _spin(self) -> None:
        rate = self.options.spin_rate
        if rate <= 0.0:
            return
        end = self.sim.time + 2.0 * math.pi / rate + 0.5   # + the acceleration
        while self.sim.time < end and self.sim.time < self.options.max_time:
            self.sim.command(0.0, rate)
            self.tap.step()
        self._stand(0.5)

    def _turn_to(self, heading: float, tolerance: float = 0.05) -> None:
        """Turn on the spot (at spin_rate) to a world heading."""
        rate = max(self.options.spin_rate, 0.2)
        end = self.sim.time + 2.0 * math.pi / rate + 2.0
        while self.sim.time < min(end, self.options.max_time):
            err = math.atan2(math.sin(heading - self.sim.pose.yaw),
                             math.cos(heading - self.sim.pose.yaw))
            if abs(err) < tolerance:
                break
            self.sim.command(0.0, math.copysign(min(rate, 2.0 * abs(err) + 0.05), err))
            self.tap.step()
        self._stand(0.3)

    def table_viewpoints(self, item) -> np.ndarray:
        """Eight points around a table or desk, on its sides and corners, from which the
        main camera sees its top whole: the near edge far enough that the top lies above
        the camera's lowest ray (5 deg margin) and beyond its minimum range."""
        cam = self.sim.options.main_camera
        low = math.radians(cam.pitch_down_deg + cam.vfov_deg / 2.0 - 5.0)
        gap = max(cam.range_min + 0.05, (cam.mount_xyz[2] - item.top) / math.tan(low))
        pts = []
        for k in range(8):
            a = item.yaw + k * math.pi / 4.0
            half = (abs(math.cos(a - item.yaw)) * item.size[0]
                    + abs(math.sin(a - item.yaw)) * item.size[1]) / 2.0
            pts.append(np.asarray(item.center, float) + (half + gap) * np.array(
                [math.cos(a), math.sin(a)]))
        return np.asarray(pts)

    def _view_table(self, item, body: np.ndarray, origin: np.ndarray, res: float,
                    min_clearance: float) -> bool:
        """Drive to the reachable viewpoint of a table nearest the robot, face the table
        and sweep the camera across it; with ``table_views`` 2 then the same from the
        reachable viewpoint most nearly opposite (what stands on the top hides part of
        it from one side). False when no viewpoint is reachable."""
        p = self.sim.pose
        here = np.array([p.x, p.y])
        cands = self.table_viewpoints(item)
        tour = tour_through(body, origin, res, np.vstack([here, cands]),
                            self.options.clearance,
                            names=["here"] + [str(k) for k in range(len(cands))],
                            min_clearance=min_clearance, max_snap=0.3)
        if len(tour.points) < 2:
            return False
        ks = [int(n) for n in tour.visited[1:]]
        pts = tour.points[1:]
        first = int(np.argmin(np.hypot(*(pts - here).T)))
        order = [first]
        if self.options.table_views > 1 and len(ks) > 1:
            # the one whose side differs most from the first's (8 sides: 4 = opposite)
            apart = [min((k - ks[first]) % 8, (ks[first] - k) % 8) for k in ks]
            order.append(int(np.argmax(apart)))
        for i in order:
            if self.sim.time >= self.options.max_time:
                break
            self._go(pts[i], body, origin, res, min_clearance)
            q = self.sim.pose
            face = math.atan2(item.center[1] - q.y, item.center[0] - q.x)
            sweep = self.options.table_sweep
            for heading in (face, face + sweep, face - sweep, face):
                self._turn_to(heading)
        return True

    def _go(self, goal: np.ndarray, body: np.ndarray, origin: np.ndarray, res: float,
            min_clearance: float) -> bool:
        """Drive to ``goal`` (a reachable cell); False when the drive stalled."""
        p = self.sim.pose
        path = plan_tour(body, origin, res, np.array([[p.x, p.y], goal]),
                         self.options.clearance, min_clearance=min_clearance)
        log = drive(self.tap, path, speed=self.options.speed, max_time=self.options.max_time,
                    stall_s=60.0)
        return log.completed

    def _drive_loop(self, loop, body: np.ndarray, origin: np.ndarray, res: float,
                    min_clearance: float) -> bool:
        """Through each doorway of the loop in turn (loop_waypoints); False when a
        waypoint has no reachable cell within 0.5 m or a leg stalled."""
        for goal in loop_waypoints(self.world, loop, self.options.loop_offset):
            if self.sim.time >= self.options.max_time:
                return False
            p = self.sim.pose
            try:
                path = plan_tour(body, origin, res, np.array([[p.x, p.y], goal]),
                                 self.options.clearance, min_clearance=min_clearance)
            except UnreachableWaypoints:
                return False
            log = drive(self.tap, path, speed=self.options.speed,
                        max_time=self.options.max_time, stall_s=60.0)
            if not log.completed:
                return False
        return True

    def run(self) -> RecordSummary:
        """The whole recording: start, every reachable room (turning there), back."""
        self.write_static()
        self._stand(self.options.stand_s)
        # plan on everything the robot's body can hit (table tops, chair seats), as
        # slam_benchmark --sim-world does; rooms are visited at their reachable point
        # nearest the label point (sim_drive.tour_through)
        body, origin = self.sim.ground_truth_map("footprint")
        res = self.sim.options.map_resolution
        min_clearance = self.sim.options.drive.robot_radius + 0.05
        order = self.room_order()
        home = np.array([self.start.x, self.start.y])
        tour = tour_through(body, origin, res, np.vstack([home] + [p for _, p in order]),
                            self.options.clearance, names=["start"] + [n for n, _ in order],
                            regions=[None] + [self.world.room(n).polygon for n, _ in order],
                            min_clearance=min_clearance)
        self.summary.rooms_unreachable = list(tour.unreachable)
        start_room = self.world.room_at(self.start.x, self.start.y)
        loops = room_loops(self.world, start_room.name if start_room else None) \
            if self.options.drive_loops else []
        for name, point in zip(tour.visited[1:], tour.points[1:]):
            if self.sim.time >= self.options.max_time:
                break
            self.summary.rooms_planned.append(name)
            self._go(point, body, origin, res, min_clearance)
            self._spin()
            if self.options.view_tables:
                for item in self.room_tables(name):
                    if self.sim.time >= self.options.max_time:
                        break
                    if not self._view_table(item, body, origin, res, min_clearance):
                        self.summary.tables_unreachable.append(item.name)
        # then round each loop of the room graph (its rooms are all known by now)
        for loop in loops:
            if self.sim.time >= self.options.max_time:
                break
            names = [r for r, _ in loop]
            if self._drive_loop(loop, body, origin, res, min_clearance):
                self.summary.loops_driven.append(names)
            else:
                self.summary.loops_not_driven.append(names)
        if self.sim.time < self.options.max_time:
            self._go(tour.points[0], body, origin, res, min_clearance)
            self._stand(self.options.stand_s)
        self.sim.command(0.0, 0.0)
        s = self.summary
        s.sim_s = self.sim.time
        s.collisions = self.sim.collisions
        s.rooms_visited = list(self._visited)
        o, q = self.sim.odometry.pose, self.sim.pose
        s.odometry_final_error_m = math.hypot(o.x - q.x, o.y - q.y)
        return s


def record_bag(world: World, path: str, options: RecorderOptions = RecorderOptions(),
               **configs) -> RecordSummary:
    """Drive ``world``'s tour and write the contract's bag to ``path``."""
    with rosbag.Bag(path, "w") as bag:
        def write(topic: str, msg, stamp: rospy.Time) -> None:
            bag.write(topic, msg, t=stamp)
        return MappingRecorder(world, options, write, **configs).run()
