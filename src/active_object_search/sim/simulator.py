"""The stepping simulator: world + scene + robot + sensors under one simulated clock.

ROS-free; the node (nodes/simulator.py) turns its outputs into messages and owns
``/clock``. Time advances only through :meth:`Simulator.step`; randomness comes from one
seeded generator, so a run is reproducible.

Frames: :attr:`Simulator.pose` is the true pose in the world; ``odometry.pose`` is the
dead-reckoned pose in the world (the odometry integrated from the known start pose, what
the offline evaluations compare with the truth); :attr:`Simulator.odom_pose` is what a
Kobuki's ``/odom`` reports: the same odometry in the ``odom`` frame, whose origin is the
start pose (:attr:`Simulator.odom_origin`), so it starts at (0, 0, 0).
"""
from __future__ import annotations

import dataclasses
import math
from typing import List, Optional

import numpy as np

from active_object_search.sim.options import SimulatorOptions
from active_object_search.sim.robot import CollisionMap, DiffDrive, Odometry, Pose
from active_object_search.sim.scene import Scene, ground_truth_map
from active_object_search.sim.sensors import CameraFrame, DepthCamera, Lidar
from active_object_search.sim.world import StartPose, World


@dataclasses.dataclass
class SensorEvents:
    """What fell due in one step (None: not due)."""
    time: float
    scan: Optional[np.ndarray] = None
    main_frame: Optional[CameraFrame] = None
    door_frame: Optional[CameraFrame] = None
    odom: bool = False
    ground_truth: bool = False
    new_collision: bool = False


class _Schedule:
    """Fires at the first physics step at or after each multiple of 1/rate of simulated
    time, so the mean rate is exact also when the physics rate is no multiple of it
    (30 Hz at 100 Hz physics: steps 4, 7, 10, 14, ...; 10 Hz: every 10th step)."""

    def __init__(self, rate: float, dt: float):
        self.rate_dt = rate * dt    # periods per step (<= 1 fires at most once a step)

    def _periods(self, step: int) -> int:
        return int(math.floor(step * self.rate_dt + 1e-9))

    def due(self, step: int) -> bool:
        return step > 0 and self._periods(step) > self._periods(step - 1)


class Simulator:
    def __init__(self, world: World, options: SimulatorOptions, start: StartPose,
                 rng: Optional[np.random.Generator] = None):
        rates = {"lidar.rate": options.lidar.rate,
                 "main_camera.rate": options.main_camera.rate,
                 "door_camera.rate": options.door_camera.rate,
                 "odom_rate": options.odom_rate,
                 "ground_truth_rate": options.ground_truth_rate}
        for name, rate in rates.items():
            if rate > options.physics_rate:
                raise ValueError("simulator.%s: %g Hz is above physics_rate %g Hz (a "
                                 "sensor fires at most once a physics step)"
                                 % (name, rate, options.physics_rate))
        self.world = world
        self.options = options
        self.rng = rng if rng is not None else np.random.default_rng(options.seed)
        self.scene = Scene(world, ceiling=options.ceiling)
        self.collision_map = CollisionMap(world, self.scene.boxes, options.drive)
        pose = Pose(start.x, start.y, start.yaw)
        #: the world pose of the odom frame's origin: where the robot started
        self.odom_origin = Pose(start.x, start.y, start.yaw)
        self.drive = DiffDrive(options.drive, self.collision_map, pose)
        self.odometry = Odometry(options.odometry_noise, pose, self.rng)
        self.lidar = Lidar(options.lidar)
        self.main_camera = DepthCamera(options.main_camera)
        self.door_camera = DepthCamera(options.door_camera)
        self.dt = 1.0 / options.physics_rate
        self.time = 0.0
        self.step_count = 0
        self.enabled = {"scan": True, "main": True, "door": True}
        self._sched = {
            "scan": _Schedule(options.lidar.rate, self.dt),
            "main": _Schedule(options.main_camera.rate, self.dt),
            "door": _Schedule(options.door_camera.rate, self.dt),
            "odom": _Schedule(options.odom_rate, self.dt),
            "gt": _Schedule(options.ground_truth_rate, self.dt),
        }
        self.start_in_collision = self.collision_map.collides(pose.x, pose.y)

    @property
    def pose(self) -> Pose:
        return self.drive.pose

    @property
    def odom_pose(self) -> Pose:
        """The odometry in the ``odom`` frame (origin = the start pose): (0, 0, 0) at the
        start, drift accumulating as in ``odometry.pose``. odom_origin * odom_pose =
        odometry.pose, which equals the true pose when the odometry noise is off."""
        return self.odometry.local

    @property
    def collisions(self) -> int:
        return self.drive.collisions

    def command(self, v: float, w: float) -> bool:
        return self.drive.command(v, w, self.time)

    def ground_truth_map(self, mode: str = "slice"):
        """The ternary ground-truth map: ``slice`` = obstacles at the LIDAR's height,
        ``footprint`` = every obstacle the robot's body (0.02 m .. robot height) would
        hit, table tops included (what thesis 5.5.1's 3D down-projection gives)."""
        if mode not in ("slice", "footprint"):
            raise ValueError("gt_map_mode: expected 'slice' or 'footprint', got %r" % mode)
        band = (0.02, self.options.drive.robot_height) if mode == "footprint" else None
        return ground_truth_map(self.world, self.scene.boxes, self.options.map_resolution,
                                slice_height=float(self.options.lidar.mount_xyz[2]),
                                band=band)

    def room_index(self) -> int:
        return int(self.world.room_index_at(np.array([[self.pose.x, self.pose.y]]))[0])

    def sense_now(self, which: List[str]) -> SensorEvents:
        """Render the named sensors ("scan", "main", "door") at the current time."""
        p = self.pose
        ev = SensorEvents(self.time)
        if "scan" in which:
            ev.scan = self.lidar.scan(self.scene, p.x, p.y, p.yaw, self.rng)
        if "main" in which:
            ev.main_frame = self.main_camera.render(self.scene, p.x, p.y, p.yaw, self.rng)
        if "door" in which:
            ev.door_frame = self.door_camera.render(self.scene, p.x, p.y, p.yaw, self.rng)
        return ev

    def step(self) -> SensorEvents:
        """Advance one physics step, then sense whatever is due at the new time."""
        before = self.drive.collisions
        dtrans, drot = self.drive.step(self.time, self.dt)
        self.odometry.update(dtrans, drot)
        self.step_count += 1
        self.time = self.step_count * self.dt
        due = [k for k in ("scan", "main", "door")
               if self.enabled[k] and self._sched[k].due(self.step_count)]
        ev = self.sense_now(due)
        ev.odom = self._sched["odom"].due(self.step_count)
        ev.ground_truth = self._sched["gt"].due(self.step_count)
        ev.new_collision = self.drive.collisions > before
        return ev

    def run_for(self, seconds: float) -> None:
        """Step for a span of simulated time (tests, benchmarks)."""
        for _ in range(int(math.ceil(seconds / self.dt - 1e-9))):
            self.step()
