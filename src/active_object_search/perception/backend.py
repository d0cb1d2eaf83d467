"""The interface every vision backend implements, and the factory that picks one by
name (parameter ``backend`` of the vision node: ``cnn`` or ``sim``)."""
from __future__ import annotations

import abc
import dataclasses
from typing import Optional, Tuple

import numpy as np

from active_object_search.perception.vision_postprocess import BackendOutput


@dataclasses.dataclass
class Frame:
    """One image to process, with what a backend may need besides the pixels."""
    image: np.ndarray            # (H, W, 3) uint8 RGB
    cloud: np.ndarray            # (h, w, 3) float32 organized cloud, optical frame, NaN
    stamp: float                 # seconds (sim time)
    turn_rate: float = 0.0       # rad/s from odometry when the image was taken
    # true robot pose (x, y, yaw) in the simulator's world at the image's time; only
    # the simulated backend uses it (the node fills it from ground truth in that mode)
    true_robot_pose: Optional[Tuple[float, float, float]] = None


class VisionBackend(abc.ABC):
    name = "abstract"

    @abc.abstractmethod
    def process(self, frame: Frame) -> BackendOutput:
        """Detections (80 darknet classes) and place probabilities for one frame."""
