"""How often the searched class was detected during an episode (search_episode's
``detections``, ``detections_near`` and ``high_confidence``), so a search that missed its
object tells whether the detector never reported it or the search never used what it
reported."""
from __future__ import annotations

from typing import Optional, Sequence, Tuple

import numpy as np


class TargetDetections:
    """Counts images whose ``VisionResult`` samples give the searched class at least
    ``threshold`` (samples inside a box of that class carry its probability), those of
    them with such a sample within ``radius`` (horizontally, metres) of one of
    ``objects`` ((x, y) of the class' objects in the world), and high-confidence reports
    of the class (``HighConfidenceObjects`` entries). A detection elsewhere is a false
    positive or a similar class' share (a remote's probability in a mouse's box), not
    evidence the object itself was seen."""

    def __init__(self, target: int, threshold: float = 0.3,
                 objects: Optional[Sequence[Sequence[float]]] = None,
                 radius: float = 0.5) -> None:
        self.target = int(target)
        self.threshold = threshold
        self.objects = np.asarray(objects if objects is not None else [],
                                  dtype=float).reshape(-1, 2)
        self.radius = float(radius)
        self.images = 0
        self.detections = 0
        self.detections_near = 0
        self.unplaced = 0        # detections whose samples could not be put in the world
        self.high_confidence = 0

    def add_result(self, target_probabilities, world_xy=None) -> None:
        """One image: the searched class' probability of each sample (NaN ignored) and,
        when known, each sample's (x, y) in the world (None: the image's detection is
        counted in ``unplaced``, not near)."""
        p = np.nan_to_num(np.asarray(target_probabilities, dtype=float).reshape(-1),
                          nan=0.0)
        self.images += 1
        hit = p >= self.threshold
        if not hit.any():
            return
        self.detections += 1
        if world_xy is None:
            self.unplaced += 1
            return
        xy = np.asarray(world_xy, dtype=float).reshape(-1, 2)
        if len(xy) != len(p):
            raise ValueError("TargetDetections: %d positions for %d samples"
                             % (len(xy), len(p)))
        if not len(self.objects):
            return
        d = np.hypot(xy[hit, None, 0] - self.objects[None, :, 0],
                     xy[hit, None, 1] - self.objects[None, :, 1])
        if (d <= self.radius).any():
            self.detections_near += 1

    def add_high_confidence(self, object_types) -> None:
        self.high_confidence += int(np.count_nonzero(np.asarray(object_types, dtype=int)
                                                     == self.target))


def camera_points_to_world(points: np.ndarray, robot_pose: Tuple[float, float, float],
                           base_to_camera: np.ndarray) -> np.ndarray:
    """(N, 2) world (x, y) of (N, 3) points in the camera frame, for the robot's true
    pose (x, y, yaw) of base_footprint in the world and the 4x4 ``base_to_camera``
    (the camera frame's pose in base_footprint, the mount's static transform)."""
    pts = np.asarray(points, dtype=float).reshape(-1, 3)
    x, y, yaw = robot_pose
    c, s = np.cos(yaw), np.sin(yaw)
    world_base = np.array([[c, -s, 0.0, x], [s, c, 0.0, y], [0.0, 0.0, 1.0, 0.0],
                           [0.0, 0.0, 0.0, 1.0]])
    m = world_base @ np.asarray(base_to_camera, dtype=float).reshape(4, 4)
    return (pts @ m[:3, :3].T + m[:3, 3])[:, :2]
