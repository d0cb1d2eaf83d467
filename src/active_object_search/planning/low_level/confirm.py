"""A second look at a suspected object (beyond the thesis; docs/low_level_planner.md,
"Confirming a detection").

The search's multi-image rule needs more than one detection of the class in a voxel:
with the Object-Map's sensor model (Eq. 5.5, ``v_hit`` 0.7) one image raises a voxel to
at most 0.7 x its best sample probability, under ``found_threshold`` 0.5 unless that
probability is above 0.71, which small cutlery seldom reaches (7.1.1). The vision gate
of 6.4 passes an image only after the robot has moved 0.3 m or turned 0.1 rad, so a
robot standing at a view pose takes one image there and the next view pose is chosen
at once: a first detection is followed by images from elsewhere, whose misses pull the
voxel back down. When an image leaves a voxel at ``probability`` or more (a detection
well above the prior, not a confusion of a similar class), the search stops and turns
on the spot in steps just over the gate's rotation, keeping the voxel in view, so the
next images see it from the same place. Each voxel is looked at once.
"""
from __future__ import annotations

import dataclasses
import math
from typing import List, Optional, Sequence, Tuple

import numpy as np

from active_object_search.core.geometry import wrap_angle
from active_object_search.planning.low_level.search_object_map import key_indices


@dataclasses.dataclass
class ConfirmLook:
    """The headings of one second look at ``target`` (x, y) from where the robot
    stands: toward the target first, then alternately ``step`` to either side, each
    ``offsets`` multiple of it (the target stays within ``half_fov`` of every heading,
    else the offset is left out)."""
    target: Tuple[float, float]
    headings: List[float]
    index: int = 0

    @classmethod
    def plan(cls, robot_xy: Sequence[float], target_xy: Sequence[float], step: float,
             images: int, half_fov: float,
             heading: Optional[float] = None) -> "ConfirmLook":
        """``heading``: the robot's now; within ``step`` of the bearing to the target
        the image just taken stands for the first one (the gate would pass no other)."""
        if not (step > 0.0 and images >= 1 and half_fov > 0.0):
            raise ValueError("ConfirmLook: step > 0, images >= 1 and half_fov > 0 "
                             "expected, got %r, %r, %r" % (step, images, half_fov))
        bearing = math.atan2(target_xy[1] - robot_xy[1], target_xy[0] - robot_xy[0])
        headings = [bearing]
        if heading is not None and abs(wrap_angle(bearing - heading)) < step:
            headings, images = [], images - 1
        k = 1
        while len(headings) < images:
            if k * step >= half_fov:
                # offsets wider than the view would lose the target: repeat the inner ones
                k = 1
            headings.append(wrap_angle(bearing + k * step))
            if len(headings) < images:
                headings.append(wrap_angle(bearing - k * step))
            k += 1
        return cls((float(target_xy[0]), float(target_xy[1])), headings)

    @property
    def heading(self) -> Optional[float]:
        """The heading to turn to now (None: the look is over)."""
        return self.headings[self.index] if self.index < len(self.headings) else None

    def advance(self) -> None:
        self.index += 1


def suspect_voxel(object_map, threshold: float,
                  looked: Sequence[Tuple[float, float, float]],
                  min_peak: float = 0.0) -> Optional[Tuple[np.ndarray, float]]:
    """(centre (3,), probability) of the most likely voxel of ``object_map`` (a
    :class:`SearchObjectMap`) at ``threshold`` or above, where one image's sample gave
    the class ``min_peak`` or more, that no earlier look was for (a look covers the
    voxels within one voxel of its centre), or None."""
    p = np.asarray(object_map.prob, dtype=float)
    cand = np.nonzero((p >= threshold) & (object_map.peak >= min_peak))[0]
    if not len(cand):
        return None
    cand = cand[np.argsort(-p[cand], kind="stable")]
    res = object_map.resolution
    centres = (key_indices(object_map.keys[cand]) + 0.5) * res
    done = np.asarray(looked, dtype=float).reshape(-1, 3)
    for i, c in zip(cand, centres):
        if len(done) and (np.abs(done - c).max(axis=1) <= res + 1e-9).any():
            continue
        return c, float(p[i])
    return None


def turn_command(heading: float, target: float, max_rate: float, gain: float = 2.0,
                 tolerance: float = 0.03) -> Optional[float]:
    """Angular velocity toward ``target`` (P control, at most ``max_rate``); None once
    within ``tolerance``."""
    err = wrap_angle(target - heading)
    if abs(err) <= tolerance:
        return None
    return float(np.clip(gain * err, -max_rate, max_rate))
