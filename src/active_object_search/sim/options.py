"""Typed options of the simulator (filled from config/simulator.yaml and private params).

Thesis 5.2 gives the robot (Kobuki base, 0.7 m/s, 180 deg/s), the LIDAR (Hokuyo URG-04LX:
-120..120 deg, 0.36 deg, 0.02-4 m, +-10 mm, 10 Hz, at 0.15 m) and the cameras (ASUS Xtion
PRO LIVE: 58 x 45 deg, 0.55-3.5 m, main camera at about 1 m facing slightly down so that
-30..+15 deg are visible, door camera looking up, 5 Hz as used); the other values are
this package's choices (marked section "").
"""
from __future__ import annotations

import dataclasses
from typing import List

from active_object_search.core.params import param


@dataclasses.dataclass(frozen=True)
class LidarOptions:
    angle_min_deg: float = param(-120.0, "deg", lo=-180.0, hi=0.0, section="5.2")
    angle_max_deg: float = param(120.0, "deg", lo=0.0, hi=180.0, section="5.2")
    increment_deg: float = param(0.36, "deg", lo=0.01, hi=10.0, section="5.2")
    range_min: float = param(0.02, "m", lo=0.0, section="5.2")
    range_max: float = param(4.0, "m", lo=0.1, section="5.2")
    rate: float = param(10.0, "Hz", lo=0.1, hi=100.0, section="5.2")
    range_noise: float = param(0.01, "m (1 sigma)", lo=0.0, section="5.2")
    # hokuyo_node reports beams without a return as 0.0 (below range_min)
    no_return_value: float = param(0.0, "m", section="")
    mount_xyz: List[float] = param([0.0, 0.0, 0.15], "m", section="5.2")


@dataclasses.dataclass(frozen=True)
class CameraOptions:
    width: int = param(160, "px", lo=4, hi=1280, section="")
    height: int = param(120, "px", lo=4, hi=960, section="")
    hfov_deg: float = param(58.0, "deg", lo=1.0, hi=170.0, section="5.2")
    vfov_deg: float = param(45.0, "deg", lo=1.0, hi=170.0, section="5.2")
    range_min: float = param(0.55, "m", lo=0.0, section="5.2")
    range_max: float = param(3.5, "m", lo=0.1, section="5.2")
    rate: float = param(5.0, "Hz", lo=0.1, hi=60.0, section="6.1")
    # depth noise sigma = depth_noise * z^2 (structured-light sensors grow with z^2)
    depth_noise: float = param(0.0015, "1/m", lo=0.0, section="")
    mount_xyz: List[float] = param([0.05, 0.0, 1.0], "m", section="5.2")
    # pitch of the optical axis below the horizon (positive = down)
    pitch_down_deg: float = param(7.5, "deg", lo=-90.0, hi=90.0, section="5.2")


@dataclasses.dataclass(frozen=True)
class DoorCameraOptions(CameraOptions):
    """The upward-looking camera: the same sensor model as the main camera (all fields
    inherited), with its own resolution and mount. The mount is low, where a Turtlebot 2
    carries an extra sensor (on its top plate, 0.42 m): 1.55 m below a 2 m lintel it sees
    1.72 x 1.28 m of it (mounted at 1.05 m: 1.05 x 0.79 m, and a doorway crossed 35 deg
    off its normal was never seen whole)."""
    width: int = param(80, "px", lo=4, hi=1280, section="")
    height: int = param(60, "px", lo=4, hi=960, section="")
    mount_xyz: List[float] = param([-0.05, 0.0, 0.45], "m", section="5.2 (choice)")
    pitch_down_deg: float = param(-90.0, "deg", lo=-90.0, hi=90.0, section="5.2")


@dataclasses.dataclass(frozen=True)
class DriveOptions:
    max_linear: float = param(0.7, "m/s", lo=0.0, section="5.2")
    max_angular_deg: float = param(180.0, "deg/s", lo=0.0, section="5.2")
    max_linear_accel: float = param(1.0, "m/s^2", lo=0.0, lo_open=True, section="")
    max_angular_accel_deg: float = param(360.0, "deg/s^2", lo=0.0, lo_open=True, section="")
    cmd_timeout: float = param(0.6, "s", lo=0.0, section="")
    robot_radius: float = param(0.177, "m", lo=0.05, section="5.2")
    robot_height: float = param(1.1, "m", lo=0.1, section="5.2")
    collision_resolution: float = param(0.02, "m", lo=0.005, hi=0.2, section="")


@dataclasses.dataclass(frozen=True)
class OdometryNoiseOptions:
    """Four motion-noise parameters in the diffusion form (variance per unit motion, so
    the drift does not depend on the physics step): per step the rotation gets variance
    alpha1 |drot| + alpha2 |dtrans| and the translation alpha3 |dtrans| + alpha4 |drot|."""
    alpha1: float = param(0.0, "rad^2/rad", lo=0.0, section="")
    alpha2: float = param(0.0, "rad^2/m", lo=0.0, section="")
    alpha3: float = param(0.0, "m^2/m", lo=0.0, section="")
    alpha4: float = param(0.0, "m^2/rad", lo=0.0, section="")


@dataclasses.dataclass(frozen=True)
class SimulatorOptions:
    physics_rate: float = param(100.0, "Hz", lo=10.0, hi=1000.0, section="")
    odom_rate: float = param(50.0, "Hz", lo=1.0, hi=1000.0, section="")
    ground_truth_rate: float = param(10.0, "Hz", lo=0.1, hi=100.0, section="")
    map_resolution: float = param(0.05, "m", lo=0.01, hi=1.0, section="")
    ceiling: bool = param(True, "", section="")
    seed: int = param(0, "", section="")
    lidar: LidarOptions = dataclasses.field(default_factory=LidarOptions)
    main_camera: CameraOptions = dataclasses.field(default_factory=CameraOptions)
    door_camera: DoorCameraOptions = dataclasses.field(default_factory=DoorCameraOptions)
    drive: DriveOptions = dataclasses.field(default_factory=DriveOptions)
    odometry_noise: OdometryNoiseOptions = dataclasses.field(
        default_factory=OdometryNoiseOptions)
