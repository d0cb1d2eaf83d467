"""Poses for the scans the filter did not process, from the processed ones and odometry.

forward: the last processed pose composed with the odometry since.
backward: the next processed pose composed with the inverse of the odometry still to come.
blended: forward and backward interpolated by how far the scan lies between the two
processed scans, measured with the filter's own update trigger (translation + rotation
scaled by linearUpdate / angularUpdate); after the last processed scan it is forward.
"""
from __future__ import annotations

import numpy as np

from .poses import compose, relative, wrap


def _neighbours(n: int, processed_idx: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    processed_idx = np.asarray(processed_idx, dtype=int)
    if processed_idx.size == 0 or np.any(np.diff(processed_idx) <= 0):
        raise ValueError("processed scan indices must be non-empty and strictly increasing")
    if processed_idx[0] < 0 or processed_idx[-1] >= n:
        raise ValueError(f"processed scan indices must lie in [0, {n})")
    i = np.arange(n)
    prev = np.searchsorted(processed_idx, i, side="right") - 1  # last processed <= i
    nxt = np.searchsorted(processed_idx, i, side="left")        # first processed >= i
    return prev, nxt


def fill_forward(odometry: np.ndarray, processed_idx: np.ndarray,
                 processed_poses: np.ndarray) -> np.ndarray:
    """Pose of every scan: last processed pose (+) odometry since (before the first processed
    scan: the first processed pose (-) the odometry to it)."""
    odometry = np.asarray(odometry, dtype=float)
    processed_idx = np.asarray(processed_idx, dtype=int)
    poses = np.asarray(processed_poses, dtype=float)
    prev, nxt = _neighbours(len(odometry), processed_idx)
    k = np.where(prev >= 0, prev, 0)
    anchor = processed_idx[k]
    return compose(poses[k], relative(odometry[anchor], odometry))


def fill_backward(odometry: np.ndarray, processed_idx: np.ndarray,
                  processed_poses: np.ndarray) -> np.ndarray:
    """Pose of every scan: next processed pose (+) inverse of the odometry still to come
    (after the last processed scan: forward from it)."""
    odometry = np.asarray(odometry, dtype=float)
    processed_idx = np.asarray(processed_idx, dtype=int)
    poses = np.asarray(processed_poses, dtype=float)
    prev, nxt = _neighbours(len(odometry), processed_idx)
    k = np.minimum(nxt, len(processed_idx) - 1)
    anchor = processed_idx[k]
    return compose(poses[k], relative(odometry[anchor], odometry))


def fill_blended(odometry: np.ndarray, processed_idx: np.ndarray, processed_poses: np.ndarray,
                 linear_update: float = 1.0, angular_update: float = 0.5) -> np.ndarray:
    """Forward and backward fill-ins interpolated by the fraction of the motion (translation
    / linear_update + rotation / angular_update, summed along the odometry) between the
    previous and the next processed scan; angles interpolated on the circle."""
    odometry = np.asarray(odometry, dtype=float)
    processed_idx = np.asarray(processed_idx, dtype=int)
    n = len(odometry)
    prev, nxt = _neighbours(n, processed_idx)
    fwd = fill_forward(odometry, processed_idx, processed_poses)
    bwd = fill_backward(odometry, processed_idx, processed_poses)
    step = relative(odometry[:-1], odometry[1:])
    motion = np.hypot(step[:, 0], step[:, 1]) / linear_update + np.abs(step[:, 2]) / angular_update
    s = np.concatenate([[0.0], np.cumsum(motion)])
    valid = (prev >= 0) & (nxt < len(processed_idx))
    a = processed_idx[np.clip(prev, 0, None)]
    b = processed_idx[np.clip(nxt, None, len(processed_idx) - 1)]
    span = s[b] - s[a]
    idx_span = (b - a).astype(float)
    with np.errstate(invalid="ignore", divide="ignore"):
        frac = np.where(span > 1e-12, (s - s[a]) / span,
                        np.where(idx_span > 0, (np.arange(n) - a) / idx_span, 0.0))
    frac = np.where(valid, np.clip(frac, 0.0, 1.0), np.where(prev >= 0, 0.0, 1.0))
    out = (1.0 - frac)[:, None] * fwd + frac[:, None] * bwd
    out[:, 2] = wrap(fwd[:, 2] + frac * wrap(bwd[:, 2] - fwd[:, 2]))
    return out
