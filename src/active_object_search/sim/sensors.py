"""Simulated sensors by ray casting: the Hokuyo URG-04LX LIDAR and the two RGB-D cameras
(thesis 5.2). Mount poses are given relative to ``base_footprint`` (z up from the
floor); the node publishes the same mounts as static tf, from the same functions.
"""
from __future__ import annotations

import dataclasses
import math
from typing import Optional

import numpy as np

from active_object_search.sim.options import CameraOptions, LidarOptions
from active_object_search.sim.scene import Scene

#: rotation from a camera link frame (x forward, y left, z up; REP-103) to its optical
#: frame (z forward, x right, y down): columns are the optical axes in the link frame
R_LINK_OPTICAL = np.array([[0.0, 0.0, 1.0],
                           [-1.0, 0.0, 0.0],
                           [0.0, -1.0, 0.0]])


def rot_z(yaw: float) -> np.ndarray:
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rot_y(pitch: float) -> np.ndarray:
    """Rotation about y; a positive angle tilts the x axis down (REP-103)."""
    c, s = math.cos(pitch), math.sin(pitch)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def beam_angles(options: LidarOptions) -> np.ndarray:
    """Beam angles (rad) of a scan: ``increment`` apart, centred in the angular range
    (the URG-04LX's 240 deg at 0.36 deg give 667 beams, -119.88..119.88 deg)."""
    inc = math.radians(options.increment_deg)
    span = math.radians(options.angle_max_deg - options.angle_min_deg)
    n = int(math.floor(span / inc + 1e-9)) + 1
    centre = math.radians(options.angle_max_deg + options.angle_min_deg) / 2.0
    return centre + (np.arange(n) - (n - 1) / 2.0) * inc


class Lidar:
    """A planar scanner at ``mount_xyz`` of ``base_footprint``, beams along its x/y."""

    def __init__(self, options: LidarOptions):
        self.options = options
        self.angles = beam_angles(options)
        self._dirs_local = np.column_stack([np.cos(self.angles), np.sin(self.angles),
                                            np.zeros_like(self.angles)])
        self.mount = np.asarray(options.mount_xyz, dtype=float)

    @property
    def angle_min(self) -> float:
        return float(self.angles[0])

    @property
    def angle_increment(self) -> float:
        return float(self.angles[1] - self.angles[0]) if len(self.angles) > 1 else 0.0

    def true_ranges(self, scene: Scene, x: float, y: float, yaw: float) -> np.ndarray:
        """Noise-free distance to the first surface along each beam (inf: none)."""
        rot = rot_z(yaw)
        origin = np.array([x, y, 0.0]) + rot @ self.mount
        return scene.cast(origin, self._dirs_local @ rot.T).distance

    def scan(self, scene: Scene, x: float, y: float, yaw: float,
             rng: Optional[np.random.Generator] = None) -> np.ndarray:
        """Ranges as the driver reports them: Gaussian range noise, and a beam whose
        return is below range_min or beyond range_max reported as ``no_return_value``."""
        ranges = self.true_ranges(scene, x, y, yaw)
        if rng is not None and self.options.range_noise > 0.0:
            finite = np.isfinite(ranges)
            ranges[finite] += rng.normal(0.0, self.options.range_noise, int(finite.sum()))
        valid = (ranges >= self.options.range_min) & (ranges <= self.options.range_max)
        return np.where(valid, ranges, self.options.no_return_value).astype(np.float32)


@dataclasses.dataclass
class CameraFrame:
    """One rendered camera frame, all arrays (height, width, ...):
    ``points``: float32 xyz in the optical frame, NaN where no depth in range;
    ``rgb``: uint8 colours of the surfaces (also beyond the depth range);
    ``owner``: index into ``Scene.owners`` of the surface seen (-1: nothing);
    ``depth``: true z-depth of the surface seen (inf: nothing), no noise, no range cut."""
    points: np.ndarray
    rgb: np.ndarray
    owner: np.ndarray
    depth: np.ndarray


class DepthCamera:
    """A pinhole RGB-D camera at ``mount_xyz`` pitched ``pitch_down_deg`` below the
    horizon; ``fx = (width / 2) / tan(hfov / 2)``, principal point at the image centre."""

    def __init__(self, options: CameraOptions):
        self.options = options
        w, h = options.width, options.height
        self.fx = (w / 2.0) / math.tan(math.radians(options.hfov_deg) / 2.0)
        self.fy = (h / 2.0) / math.tan(math.radians(options.vfov_deg) / 2.0)
        self.cx, self.cy = (w - 1) / 2.0, (h - 1) / 2.0
        u, v = np.meshgrid(np.arange(w), np.arange(h))
        # optical-frame rays with z = 1, so the cast distance is the z-depth
        self.rays_optical = np.stack([(u - self.cx) / self.fx, (v - self.cy) / self.fy,
                                      np.ones_like(u, dtype=float)], axis=-1).reshape(-1, 3)
        self.mount = np.asarray(options.mount_xyz, dtype=float)
        self.r_base_link = rot_y(math.radians(options.pitch_down_deg))
        self.r_base_optical = self.r_base_link @ R_LINK_OPTICAL
        self._rays_base = self.rays_optical @ self.r_base_optical.T
        self._unit_norm = np.linalg.norm(self.rays_optical, axis=1)

    def pose_in_world(self, x: float, y: float, yaw: float) -> np.ndarray:
        """4x4 pose of the optical frame in the world."""
        tf = np.eye(4)
        rot = rot_z(yaw)
        tf[:3, :3] = rot @ self.r_base_optical
        tf[:3, 3] = np.array([x, y, 0.0]) + rot @ self.mount
        return tf

    def render(self, scene: Scene, x: float, y: float, yaw: float,
               rng: Optional[np.random.Generator] = None) -> CameraFrame:
        opt = self.options
        rot = rot_z(yaw)
        origin = np.array([x, y, 0.0]) + rot @ self.mount
        dirs = self._rays_base @ rot.T
        hits = scene.cast(origin, dirs)
        depth = hits.distance
        z = depth.copy()
        if rng is not None and opt.depth_noise > 0.0:
            finite = np.isfinite(z)
            z[finite] += rng.normal(0.0, 1.0, int(finite.sum())) * opt.depth_noise \
                * z[finite] ** 2
        valid = (z >= opt.range_min) & (z <= opt.range_max)
        points = np.where(valid[:, None], self.rays_optical * z[:, None], np.nan)

        # colours: surface colour, Lambert-like shading by the viewing angle, 0.5 m floor
        # tiles, so that a person can read the image
        owner = hits.owner
        base = scene.owner_colors[np.maximum(owner, 0)].astype(np.float32)
        unit = dirs / (self._unit_norm[:, None])
        shade = 0.45 + 0.55 * np.abs(np.einsum("ij,ij->i", unit, hits.normal))
        hit_pts = origin + dirs * np.where(np.isfinite(depth), depth, 0.0)[:, None]
        tiles = ((np.floor(hit_pts[:, 0] / 0.5) + np.floor(hit_pts[:, 1] / 0.5)) % 2) == 0
        shade = np.where((owner == 0) & tiles, shade * 0.88, shade)
        rgb = np.where((owner >= 0)[:, None], base * shade[:, None], 0.0)
        h, w = opt.height, opt.width
        return CameraFrame(points.astype(np.float32).reshape(h, w, 3),
                           np.clip(rgb, 0, 255).astype(np.uint8).reshape(h, w, 3),
                           owner.reshape(h, w), depth.reshape(h, w))
