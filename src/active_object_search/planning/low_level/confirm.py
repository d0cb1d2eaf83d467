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
next images see it from the same place; when the robot stands farther from the voxel
than the class' full detection range, it first drives to the nearest reachable place
within it (:func:`approach_point`). Each voxel is looked at once.
"""
from __future__ import annotations

import dataclasses
import math
from typing import List, Optional, Sequence, Tuple

import numpy as np

from active_object_search.core.geometry import wrap_angle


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
                  min_peak: float = 0.0, cover: float = 0.0
                  ) -> Optional[Tuple[np.ndarray, float]]:
    """(centre (3,), probability) of the most likely voxel of ``object_map`` (a
    :class:`SearchObjectMap`) at ``threshold`` or above, where one image's sample gave
    the class ``min_peak`` or more, that no earlier look was for, or None. A look aims at
    its voxel's (x, y), so it covers, at every height, the voxels within one voxel of it
    in the plane and those within ``cover`` metres of it horizontally: a detection on a
    shelf's face leaves a column of voxels above the threshold, and looks that covered
    one voxel in 3D took 30 looks, about 600 s, in an R2V home
    (r2v_00_8d_b163af47_0001)."""
    p = np.asarray(object_map.prob, dtype=float)
    cand = np.nonzero((p >= threshold) & (object_map.peak >= min_peak))[0]
    if not len(cand):
        return None
    cand = cand[np.argsort(-p[cand], kind="stable")]
    res = object_map.resolution
    centres = object_map.centres(cand)
    done = np.asarray(looked, dtype=float).reshape(-1, 3)
    for i, c in zip(cand, centres):
        if len(done):
            d = done[:, :2] - c[:2]
            if ((np.abs(d).max(axis=1) <= res + 1e-9)
                    | (np.hypot(d[:, 0], d[:, 1]) <= cover + 1e-9)).any():
                continue
        return c, float(p[i])
    return None


def approach_point(grid, accessible: np.ndarray, path_dist: np.ndarray,
                   robot_xy: Sequence[float], target_xy: Sequence[float], near: float,
                   min_range: float, gain: float = 0.2,
                   max_angle: float = math.radians(8.0)) -> Optional[np.ndarray]:
    """Where to look again from (x, y), or None to look from where the robot stands: the
    accessible cell, reachable by ``path_dist`` (path length from the robot, inf where
    none), nearest to the robot along its path among those within ``near`` (the class'
    full detection range, horizontally) and beyond ``min_range`` (the depth camera's
    minimum) of ``target_xy``, seen from the target within ``max_angle`` of the robot's
    direction (the line of sight the detection came along: beside it, what hid the object
    from other views may hide it again). None when the robot is within ``near`` already
    or no cell is; when no cell lies within ``near``, the reachable cell nearest the
    target beyond ``min_range``, if it is at least ``gain`` closer than the robot."""
    here = math.hypot(robot_xy[0] - target_xy[0], robot_xy[1] - target_xy[1])
    if here <= near:
        return None
    rows, cols = np.nonzero((np.asarray(accessible) > 0) & np.isfinite(path_dist))
    if not len(rows):
        return None
    xy = grid.cell_to_world(np.stack([rows, cols], axis=1))
    d = np.hypot(xy[:, 0] - target_xy[0], xy[:, 1] - target_xy[1])
    robot_dir = math.atan2(robot_xy[1] - target_xy[1], robot_xy[0] - target_xy[0])
    off = np.arctan2(xy[:, 1] - target_xy[1], xy[:, 0] - target_xy[0]) - robot_dir
    along = np.abs(wrap_angle(off)) <= max_angle
    d = np.where(along, d, np.inf)
    band = (d <= near) & (d >= min_range)
    if band.any():
        i = np.nonzero(band)[0][np.argmin(path_dist[rows[band], cols[band]])]
        return xy[i]
    beyond = np.nonzero(np.isfinite(d) & (d >= min_range))[0]
    if not len(beyond):
        return None
    i = beyond[np.argmin(d[beyond])]
    return xy[i] if d[i] <= here - gain else None


def turn_command(heading: float, target: float, max_rate: float, gain: float = 2.0,
                 tolerance: float = 0.03) -> Optional[float]:
    """Angular velocity toward ``target`` (P control, at most ``max_rate``); None once
    within ``tolerance``."""
    err = wrap_angle(target - heading)
    if abs(err) <= tolerance:
        return None
    return float(np.clip(gain * err, -max_rate, max_rate))


class SecondLook:
    """One second look's progress, ROS-free: a drive within range (when the node sent
    one), then per heading of its :class:`ConfirmLook` a turn there and a wait for an
    image taken after the robot stopped. :meth:`update` says what the node does now:

    - ``("drive", 0)``: the drive is under way, keep waiting;
    - ``("cancel", 0)``: the drive ended (reached, failed, or over ``approach_timeout``):
      cancel it and call :meth:`update` again;
    - ``("wait", 0)``: nothing to send (no pose to plan from yet, or an image awaited);
    - ``("turn", w)``: send angular velocity w;
    - ``("stop", 0)``: at the heading (or turning for longer than ``turn_timeout``, a
      jam or no pose): stop, and the wait for an image begins;
    - ``("done", 0)``: every heading looked from; the search goes on.

    After a stop, the next heading comes once an image stamped at or after the stop
    came (:meth:`image`) or ``image_timeout`` passed without one. Times in seconds; a
    pose has ``x``, ``y`` and ``theta`` (or is None)."""

    def __init__(self, target: Sequence[float], now: float, approaching: bool, *,
                 step: float, images: int, half_fov: float, turn_rate: float,
                 turn_timeout: float, image_timeout: float, approach_timeout: float):
        self.target = (float(target[0]), float(target[1]))
        self.step, self.images, self.half_fov = step, images, half_fov
        self.turn_rate = turn_rate
        self.turn_timeout, self.image_timeout = turn_timeout, image_timeout
        self.approach_timeout = approach_timeout
        self.phase = "approach" if approaching else "plan"
        self.since = now
        self.look: Optional[ConfirmLook] = None
        self.image_seen = False

    def image(self, stamp: float) -> None:
        """An image stamped ``stamp`` was integrated."""
        if self.phase == "wait" and stamp >= self.since:
            self.image_seen = True

    def update(self, now: float, pose, driving: bool = False) -> Tuple[str, float]:
        """The action now; ``driving``: the drive's goal is still pending or active."""
        if self.phase == "approach":
            if driving and now - self.since <= self.approach_timeout:
                return "drive", 0.0
            self.phase = "plan"
            return "cancel", 0.0
        if self.phase == "plan":
            if pose is None:
                return "wait", 0.0
            self.look = ConfirmLook.plan((pose.x, pose.y), self.target, self.step,
                                         self.images, self.half_fov, pose.theta)
            self.phase, self.since = "turn", now
        if self.phase == "wait":
            if self.image_seen or now - self.since > self.image_timeout:
                self.look.advance()
                self.phase, self.since = "turn", now
            return "wait", 0.0
        if self.phase == "turn":
            heading = self.look.heading
            if heading is None:
                self.phase = "done"
                return "done", 0.0
            w = turn_command(pose.theta, heading, self.turn_rate) if pose is not None \
                else 0.0
            if w is not None and now - self.since > self.turn_timeout:
                w = None
            if w is None:
                self.phase, self.since, self.image_seen = "wait", now, False
                return "stop", 0.0
            return "turn", w
        return "done", 0.0
