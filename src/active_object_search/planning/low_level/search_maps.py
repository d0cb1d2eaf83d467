"""Border and direction maps of the search task (thesis 5.7.4, 6.7.4, figures 5.18,
5.20, 6.13).

The accessible map is dilated (``dilation`` metres, for a smoother result); the border is
that dilated area dilated once more with a 3x3 kernel, minus the dilated area. The
direction map is the direction away from the accessible area: the gradient (Sobel, x and
y) of the distance transform of the dilated accessible map's complement, so every cell
outside the dilated area gets the direction from its nearest accessible cell, the "best
direction" an object there is seen from (figure 5.18) and the outward direction of a
border cell (figure 5.20).
"""
from __future__ import annotations

import cv2
import numpy as np

from active_object_search.planning.low_level.accessibility import disk_kernel


def dilated_accessible(accessible: np.ndarray, dilation: float,
                       resolution: float) -> np.ndarray:
    return cv2.dilate(accessible.astype(np.uint8), disk_kernel(dilation, resolution))


def border_map(accessible: np.ndarray, dilation: float, resolution: float) -> np.ndarray:
    """uint8 border image of figure 6.13 (green)."""
    dilated = dilated_accessible(accessible, dilation, resolution)
    return (cv2.dilate(dilated, np.ones((3, 3), np.uint8)) - dilated).astype(np.uint8)


def direction_map(accessible: np.ndarray, dilation: float, resolution: float,
                  map_yaw: float = 0.0) -> np.ndarray:
    """[rad] outward direction (map frame) of every cell outside the dilated accessible
    area, NaN inside it and where the gradient vanishes (no accessible cell at all).
    ``map_yaw`` is the heading of the grid's x axis (its origin's yaw)."""
    dilated = dilated_accessible(accessible, dilation, resolution)
    if not dilated.any():
        return np.full(accessible.shape, np.nan)
    outside = (dilated == 0).astype(np.uint8)
    dist = cv2.distanceTransform(outside, cv2.DIST_L2, cv2.DIST_MASK_PRECISE)
    gx = cv2.Sobel(dist, cv2.CV_32F, 1, 0, ksize=3, borderType=cv2.BORDER_REPLICATE)
    gy = cv2.Sobel(dist, cv2.CV_32F, 0, 1, ksize=3, borderType=cv2.BORDER_REPLICATE)
    angle = np.arctan2(gy, gx).astype(float) + map_yaw
    angle = (angle + np.pi) % (2.0 * np.pi) - np.pi
    valid = (outside > 0) & (np.hypot(gx, gy) > 1e-6)
    return np.where(valid, angle, np.nan)
