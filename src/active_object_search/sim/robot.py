"""Differential drive of the Kobuki base (thesis 5.2: 0.7 m/s, 180 deg/s) with velocity
and acceleration limits, collision checking of its round footprint, and odometry with
configurable drift."""
from __future__ import annotations

import dataclasses
import math
from typing import Optional, Sequence, Tuple

import numpy as np
from scipy import ndimage

from active_object_search.core.geometry import Pose2D, wrap_angle
from active_object_search.sim.options import DriveOptions, OdometryNoiseOptions
from active_object_search.sim.scene import BoxPrim, footprint_grid, grid_spec
from active_object_search.sim.world import World


@dataclasses.dataclass(frozen=True)
class Pose(Pose2D):
    """core.geometry's Pose2D, with the heading also readable as ``yaw`` (the name the
    simulator's users read it by): ``Pose(x, y, yaw)``."""

    @property
    def yaw(self) -> float:
        return self.theta


def integrate_unicycle(pose: Pose, v: float, w: float, dt: float) -> Pose:
    """Exact integration of constant (v, w) over dt (arc of radius v / w)."""
    if abs(w) < 1e-9:
        return Pose(pose.x + v * dt * math.cos(pose.yaw),
                    pose.y + v * dt * math.sin(pose.yaw), pose.yaw)
    yaw1 = pose.yaw + w * dt
    r = v / w
    return Pose(pose.x + r * (math.sin(yaw1) - math.sin(pose.yaw)),
                pose.y - r * (math.cos(yaw1) - math.cos(pose.yaw)), wrap_angle(yaw1))


class CollisionMap:
    """Distance (m) from each cell centre to the nearest obstacle whose height band
    overlaps the robot's (floor clearance .. robot height), on a fine grid; the robot
    collides when the distance at its centre is below its radius."""

    def __init__(self, world: World, boxes: Sequence[BoxPrim], options: DriveOptions,
                 floor_clearance: float = 0.02):
        self.resolution = options.collision_resolution
        self.radius = options.robot_radius
        self.origin, self.width, self.height = grid_spec(world, self.resolution, margin=1.0)
        occ = footprint_grid(boxes, floor_clearance, options.robot_height, self.origin,
                             self.width, self.height, self.resolution)
        # distance of free cells to the nearest occupied cell centre, minus half a cell
        self.distance = ndimage.distance_transform_edt(~occ) * self.resolution
        self.distance = np.maximum(self.distance - self.resolution / 2.0, 0.0)

    def clearance(self, x: float, y: float) -> float:
        """Bilinearly interpolated distance to the nearest obstacle (0 off the grid)."""
        fi = (x - self.origin[0]) / self.resolution - 0.5
        fj = (y - self.origin[1]) / self.resolution - 0.5
        if not (0.0 <= fi <= self.width - 1 and 0.0 <= fj <= self.height - 1):
            return 0.0
        i, j = min(int(fi), self.width - 2), min(int(fj), self.height - 2)
        a, b = fi - i, fj - j
        d = self.distance
        return float((1 - a) * (1 - b) * d[j, i] + a * (1 - b) * d[j, i + 1]
                     + (1 - a) * b * d[j + 1, i] + a * b * d[j + 1, i + 1])

    def collides(self, x: float, y: float) -> bool:
        return self.clearance(x, y) < self.radius


class DiffDrive:
    """Velocity command -> limited, accelerated velocities -> pose, stopped by
    collisions. A command older than ``cmd_timeout`` counts as zero (as the Kobuki
    driver does)."""

    def __init__(self, options: DriveOptions, collision: Optional[CollisionMap],
                 pose: Pose):
        self.options = options
        self.collision = collision
        self.pose = Pose(pose.x, pose.y, pose.yaw)
        self.v = 0.0
        self.w = 0.0
        self.cmd = (0.0, 0.0)
        self.cmd_time = -math.inf
        self.collisions = 0
        self.in_collision = False

    def command(self, v: float, w: float, stamp: float) -> bool:
        """Store a velocity command; False (and ignored) when it is not finite."""
        if not (math.isfinite(v) and math.isfinite(w)):
            return False
        self.cmd = (v, w)
        self.cmd_time = stamp
        return True

    def _target(self, now: float) -> Tuple[float, float]:
        if now - self.cmd_time > self.options.cmd_timeout:
            return 0.0, 0.0
        vmax, wmax = self.options.max_linear, math.radians(self.options.max_angular_deg)
        return (float(np.clip(self.cmd[0], -vmax, vmax)),
                float(np.clip(self.cmd[1], -wmax, wmax)))

    def step(self, now: float, dt: float) -> Tuple[float, float]:
        """Advance by dt; returns the motion actually done (dtrans along the heading,
        drot), zero when a collision stopped the robot."""
        tv, tw = self._target(now)
        dv = self.options.max_linear_accel * dt
        dw = math.radians(self.options.max_angular_accel_deg) * dt
        self.v += float(np.clip(tv - self.v, -dv, dv))
        self.w += float(np.clip(tw - self.w, -dw, dw))
        new = integrate_unicycle(self.pose, self.v, self.w, dt)
        moved = math.hypot(new.x - self.pose.x, new.y - self.pose.y) > 0.0
        if moved and self.collision is not None and self.collision.collides(new.x, new.y) \
                and self.collision.clearance(new.x, new.y) < \
                self.collision.clearance(self.pose.x, self.pose.y) + 1e-9:
            # the step would bring the robot into (deeper) contact: stop it there
            if not self.in_collision:
                self.collisions += 1
            self.in_collision = True
            self.v = 0.0
            self.w = 0.0
            return 0.0, 0.0
        if self.in_collision and self.collision is not None and \
                self.collision.clearance(new.x, new.y) > self.options.robot_radius + 0.02:
            self.in_collision = False   # backed off: the next contact is a new collision
        dtrans = math.copysign(math.hypot(new.x - self.pose.x, new.y - self.pose.y),
                               self.v) if moved else 0.0
        drot = wrap_angle(new.yaw - self.pose.yaw)
        self.pose = new
        return dtrans, drot


def _advance(pose: Pose, dtrans: float, drot: float) -> Pose:
    """One odometry increment, at the midpoint heading as for a small arc."""
    mid = pose.yaw + drot / 2.0
    return Pose(pose.x + dtrans * math.cos(mid), pose.y + dtrans * math.sin(mid),
                wrap_angle(pose.yaw + drot))


class Odometry:
    """Wheel odometry integrating the done motion with drift (OdometryNoiseOptions); with
    all alphas zero it equals the true motion exactly.

    The same noisy increments are integrated twice: ``pose`` from the start pose given
    (world coordinates: dead reckoning from a known start), and ``local`` from (0, 0, 0)
    (the ``odom`` frame of a real base, whose origin is where it started). Integrating
    ``local`` on its own, rather than computing start^-1 * pose, keeps it exactly zero
    until the robot moves."""

    def __init__(self, options: OdometryNoiseOptions, pose: Pose,
                 rng: Optional[np.random.Generator] = None):
        self.options = options
        self.pose = Pose(pose.x, pose.y, pose.yaw)
        self.local = Pose(0.0, 0.0, 0.0)
        self.rng = rng or np.random.default_rng(0)

    def update(self, dtrans: float, drot: float) -> None:
        o = self.options
        if o.alpha1 or o.alpha2 or o.alpha3 or o.alpha4:
            sr = math.sqrt(o.alpha1 * abs(drot) + o.alpha2 * abs(dtrans))
            st = math.sqrt(o.alpha3 * abs(dtrans) + o.alpha4 * abs(drot))
            drot = drot + float(self.rng.normal(0.0, sr)) if sr > 0 else drot
            dtrans = dtrans + float(self.rng.normal(0.0, st)) if st > 0 else dtrans
        self.pose = _advance(self.pose, dtrans, drot)
        self.local = _advance(self.local, dtrans, drot)
