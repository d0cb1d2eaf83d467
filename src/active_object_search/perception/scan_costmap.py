"""Laser scan for the local planner with the main camera's obstacles (thesis 6.2,
figure 6.2, blue).

The main camera's cloud, in the robot frame, is cut to the obstacle heights (above a floor
margin, below the robot's height) and projected onto the floor. Each projected point is a
disc of radius ``point_radius``; every beam is shortened to the first intersection with
any disc: ``range = min(lidar range, distance to the first disc hit)``.
"""
from __future__ import annotations

import dataclasses
import math
from typing import Tuple

import numpy as np

from active_object_search.core.params import param
from active_object_search.perception.scan_filter import check_angles, trim_count, valid_mask


@dataclasses.dataclass(frozen=True)
class ScanCostmapOptions:
    floor_margin: float = param(0.05, "m", lo=0.0, section="6.2",
                                doc="points at or below this height are floor")
    robot_height: float = param(1.1, "m", lo=0.0, section="5.2",
                                doc="points at or above this height cannot be hit")
    point_radius: float = param(0.025, "m", lo=0.001, hi=0.5, section="",
                                doc="radius of a projected point (half the grid cell)")
    grid_cell: float = param(0.05, "m", lo=0.005, hi=0.5, section="",
                             doc="projected points are thinned to one per cell "
                             "(its point nearest the robot)")
    trim_deg_each_side: float = param(0.0, "deg", lo=0.0, hi=179.0, section="6.2",
                                      doc="beams cut at each end (0: keep all)")


def obstacle_points(points: np.ndarray, options: ScanCostmapOptions) -> np.ndarray:
    """(N, 3) cloud in the robot frame -> (M, 2) floor projection of obstacle points.

    Non-finite points are dropped; the others are kept when ``floor_margin < z <
    robot_height`` and thinned to one point per ``grid_cell``: the cell's point nearest
    the robot (the obstacle's edge the beams meet). A cell's centre instead moved an
    edge up to half a cell diagonal (0.035 m) towards the robot: over the frames of a
    drive the navigation's sticky camera marks took the nearest of those positions, a
    map cell in front of a desk top or a chair seat, and closed passages the robot
    fits through."""
    p = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    ok = np.isfinite(p).all(axis=1)
    p = p[ok]
    keep = (p[:, 2] > options.floor_margin) & (p[:, 2] < options.robot_height)
    xy = p[keep, :2]
    if xy.size == 0:
        return np.zeros((0, 2))
    cells = np.floor(xy / options.grid_cell).astype(np.int64)
    order = np.lexsort((np.hypot(xy[:, 0], xy[:, 1]), cells[:, 1], cells[:, 0]))
    cells = cells[order]
    first = np.ones(len(order), dtype=bool)
    first[1:] = np.any(cells[1:] != cells[:-1], axis=1)
    return xy[order[first]]


def first_hits(angle_min: float, angle_increment: float, count: int,
               discs: np.ndarray, radius: float) -> np.ndarray:
    """Distance along each beam to the first disc it hits (inf where none).

    ``discs`` are (M, 2) centres in the scan frame. A beam at angle a hits a disc at range
    rho, bearing phi when rho |sin(phi - a)| <= radius in front of the sensor; the hit
    distance is rho cos(phi - a) - sqrt(radius^2 - (rho sin(phi - a))^2)."""
    out = np.full(count, np.inf)
    if len(discs) == 0 or count == 0:
        return out
    rho = np.hypot(discs[:, 0], discs[:, 1])
    phi = np.arctan2(discs[:, 1], discs[:, 0])
    inside = rho <= radius   # the sensor itself sits inside such a disc: hit at 0
    half = np.where(inside, math.pi, np.arcsin(np.clip(radius / np.maximum(rho, 1e-12),
                                                       0.0, 1.0)))
    lo = np.ceil((phi - half - angle_min) / angle_increment - 1e-9).astype(np.int64)
    hi = np.floor((phi + half - angle_min) / angle_increment + 1e-9).astype(np.int64)
    lo = np.clip(lo, 0, count)
    hi = np.clip(hi, -1, count - 1)
    span = hi - lo + 1
    if span.max(initial=0) <= 0:
        return out
    for k in range(int(span.max())):          # loop over beam offsets, vectorised over discs
        sel = span > k
        beam = lo[sel] + k
        a = angle_min + angle_increment * beam
        d = phi[sel] - a
        lateral = rho[sel] * np.sin(d)
        along = rho[sel] * np.cos(d)
        ok = (np.abs(lateral) <= radius) & (along > 0.0)
        dist = along - np.sqrt(np.maximum(radius * radius - lateral * lateral, 0.0))
        dist = np.where(inside[sel], 0.0, dist)
        ok |= inside[sel]
        np.minimum.at(out, beam[ok], np.maximum(dist[ok], 0.0))
    return out


def costmap_scan(ranges: np.ndarray, angle_min: float, angle_increment: float,
                 range_min: float, range_max: float, discs_in_scan_frame: np.ndarray,
                 options: ScanCostmapOptions) -> Tuple[np.ndarray, float, int]:
    """Thesis 6.2 scan_costmap: returns (ranges, angle_min, beams shortened).

    A beam with a valid echo becomes min(echo, first camera hit); a beam without one
    becomes the camera hit when there is one, else stays as it was (invalid). Hits closer
    than ``range_min`` are reported as ``range_min`` so that they stay valid obstacles."""
    r = np.asarray(ranges, dtype=np.float64)
    k = trim_count(angle_increment, options.trim_deg_each_side)   # checks the increment
    if 2 * k >= r.size:
        raise ValueError("trimming %d beams at each end leaves nothing of a %d-beam scan"
                         % (k, r.size))
    r = r[k:r.size - k]
    first = angle_min + k * angle_increment
    check_angles(first, first + (r.size - 1) * angle_increment, angle_min)
    hits = first_hits(first, angle_increment, r.size, discs_in_scan_frame,
                      options.point_radius)
    hits = np.where(np.isfinite(hits), np.maximum(hits, range_min), np.inf)
    ok = valid_mask(r, range_min, range_max)
    camera = np.isfinite(hits) & (hits < range_max)
    out = r.copy()
    shorter = camera & (~ok | (hits < r))
    out[shorter] = hits[shorter]
    return out.astype(np.float32), first, int(shorter.sum())
