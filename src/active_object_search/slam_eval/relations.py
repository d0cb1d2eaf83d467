"""The relation-based SLAM error metric of Kümmerle et al. 2009 ("On measuring the accuracy
of SLAM algorithms"), as the benchmark data's README states it: for each ground-truth
relation (t1, t2, x, y, yaw), take the estimated poses nearest in time (within max_dt) to
t1 and t2, express pose 2 in the frame of pose 1, subtract the relation; translational
error sqrt(dx^2 + dy^2), rotational error |wrapped dyaw|; mean and sample std."""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .poses import relative, wrap


@dataclass(frozen=True)
class Relations:
    t1: np.ndarray
    t2: np.ndarray
    delta: np.ndarray  # (M, 3) x, y, yaw


@dataclass(frozen=True)
class RelationErrors:
    trans: np.ndarray  # (M,) [m]
    rot: np.ndarray    # (M,) [rad]

    @property
    def trans_mean(self) -> float:
        return float(np.mean(self.trans))

    @property
    def trans_std(self) -> float:
        return float(np.std(self.trans, ddof=1)) if len(self.trans) > 1 else 0.0

    @property
    def rot_mean_deg(self) -> float:
        return float(np.degrees(np.mean(self.rot)))

    @property
    def rot_std_deg(self) -> float:
        return float(np.degrees(np.std(self.rot, ddof=1))) if len(self.rot) > 1 else 0.0


def read_relations(path: str | Path) -> Relations:
    """Read ``t1 t2 x y z roll pitch yaw`` lines (z, roll, pitch ignored)."""
    a = np.loadtxt(path, ndmin=2)
    if a.shape[1] != 8:
        raise ValueError(f"{path}: expected 8 columns (t1 t2 x y z roll pitch yaw), got {a.shape[1]}")
    return Relations(a[:, 0], a[:, 1], a[:, [2, 3, 7]])


def nearest_index(stamps: np.ndarray, t: np.ndarray, max_dt: float = 0.1) -> np.ndarray:
    """Index of the stamp nearest to each t (stamps in any order; the first of equals wins).
    Raises ValueError when some t has no stamp within max_dt."""
    stamps = np.asarray(stamps, dtype=float)
    t = np.asarray(t, dtype=float)
    if len(stamps) == 0:
        raise ValueError("no pose stamps to match relation times against")
    order = np.argsort(stamps, kind="stable")
    sorted_stamps = stamps[order]
    pos = np.clip(np.searchsorted(sorted_stamps, t), 1, len(stamps) - 1) if len(stamps) > 1 \
        else np.zeros(len(t), dtype=int)
    if len(stamps) > 1:
        left, right = pos - 1, pos
        # among equal stamps searchsorted gives the first on the right side; on the left side
        # step back to the first of a run of equal stamps
        left = np.searchsorted(sorted_stamps, sorted_stamps[left], side="left")
        choose_left = np.abs(sorted_stamps[left] - t) <= np.abs(sorted_stamps[right] - t)
        pos = np.where(choose_left, left, right)
    idx = order[pos]
    dt = np.abs(stamps[idx] - t)
    if np.any(dt > max_dt):
        bad = int(np.argmax(dt > max_dt))
        raise ValueError(f"relation time {t[bad]:.6f} has no pose within {max_dt} s "
                         f"(nearest {dt[bad]:.3f} s away)")
    return idx


def relation_errors(stamps: np.ndarray, poses: np.ndarray, relations: Relations,
                    max_dt: float = 0.1) -> RelationErrors:
    """Errors of the trajectory (stamps (N,), poses (N, 3)) on every relation."""
    poses = np.asarray(poses, dtype=float)
    i1 = nearest_index(stamps, relations.t1, max_dt)
    i2 = nearest_index(stamps, relations.t2, max_dt)
    est = relative(poses[i1], poses[i2])
    d = est - relations.delta
    return RelationErrors(np.hypot(d[:, 0], d[:, 1]), np.abs(wrap(d[:, 2])))
