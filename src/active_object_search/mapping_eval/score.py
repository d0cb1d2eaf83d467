"""Scores of the semantic room maps against the world's ground truth (ROS-free).

The maps are in the best particle's map frame, the odom frame at the first scan; the
robot stood at the world's start pose then, so a map-frame point p is the world point
``start (+) p`` (:func:`map_to_world`). The figures (docs/mapping_benchmark.md):

- ``table_top_recall``: of the navigation-map cells whose centre lies in the footprint of
  a table or desk (furniture of kind ``table``) in a room the robot drove through, the
  fraction that are occupied;
- ``object_auc``: per object class placed in the world and seen by the camera, the area
  under the ROC curve of the object map's value ranking the occupied voxels that hold an
  object of that class (voxel centre in the object's box grown by half a voxel) above the
  other occupied voxels (a voxel the class's object map never touched scores 0); ties
  count half (Mann-Whitney); averaged over the classes;
- ``room_type_accuracy``: of the free navigation-map cells the camera updated and that lie
  in a room, the fraction whose most likely room type is the world's label there (the
  room's area type, else the room's type);
- doorways: a true doorway is found when a mapped doorway lies within ``tolerance`` of
  its centre; a mapped doorway farther than that from every true one is false.
"""
from __future__ import annotations

import dataclasses
import math
from typing import Dict, Iterable, List, Optional, Sequence, Tuple

import numpy as np
from scipy.spatial import cKDTree
from scipy.stats import rankdata

from active_object_search.core import vocab
from active_object_search.core.geometry import Pose2D
from active_object_search.mapping_eval.outputs import (FREE, OCCUPIED, GridMap,
                                                       MappingOutput)
from active_object_search.sim.world import World

DOORWAY_TOLERANCE = 0.3


# ------------------------------------------------------------------ frames
def map_to_world(start: Pose2D, xy: np.ndarray) -> np.ndarray:
    """World xy of map-frame points (..., 2): world = start (+) map."""
    xy = np.asarray(xy, dtype=float)
    c, s = math.cos(start.theta), math.sin(start.theta)
    x, y = xy[..., 0], xy[..., 1]
    return np.stack([start.x + c * x - s * y, start.y + s * x + c * y], axis=-1)


def world_to_map(start: Pose2D, xy: np.ndarray) -> np.ndarray:
    """Map-frame xy of world points (..., 2): map = start^-1 (+) world."""
    xy = np.asarray(xy, dtype=float)
    c, s = math.cos(start.theta), math.sin(start.theta)
    dx, dy = xy[..., 0] - start.x, xy[..., 1] - start.y
    return np.stack([c * dx + s * dy, -s * dx + c * dy], axis=-1)


def in_box(points_world: np.ndarray, center: np.ndarray, size: np.ndarray, yaw: float,
           grow: float = 0.0) -> np.ndarray:
    """Which world points (N, 2 or 3) lie in a box (centre, size along its yaw, grown by
    ``grow`` on every side); 2D points are tested against the footprint only."""
    p = np.asarray(points_world, dtype=float)
    d = p[:, :2] - np.asarray(center[:2], dtype=float)
    c, s = math.cos(yaw), math.sin(yaw)
    u, v = c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1]
    ok = (np.abs(u) <= size[0] / 2.0 + grow) & (np.abs(v) <= size[1] / 2.0 + grow)
    if p.shape[1] == 3 and len(center) == 3:
        ok &= np.abs(p[:, 2] - center[2]) <= size[2] / 2.0 + grow
    return ok


# ------------------------------------------------------------------ table tops
def rooms_driven(trajectory_map: np.ndarray, world: World, start: Pose2D) -> List[str]:
    """Names of the rooms the map-frame trajectory (K, >= 2: x, y ...) passes through."""
    if len(trajectory_map) == 0:
        return []
    idx = world.room_index_at(map_to_world(start, trajectory_map[:, :2]))
    return [world.rooms[i].name for i in sorted(set(idx.tolist())) if i >= 0]


def table_footprint(nav: GridMap, world: World, start: Pose2D,
                    rooms: Optional[Iterable[str]] = None) -> Tuple[np.ndarray, np.ndarray]:
    """(rows, cols) of the navigation-map cells (on its lattice, extended beyond its
    extent where a table lies off the map) whose centre lies in the footprint of a table
    or desk standing in one of ``rooms`` (None: all rooms)."""
    wanted = None if rooms is None else set(rooms)
    rows, cols = [], []
    for item in world.furniture:
        if item.kind != "table":
            continue
        room = world.room_at(float(item.center[0]), float(item.center[1]))
        if wanted is not None and (room is None or room.name not in wanted):
            continue
        c, s = math.cos(item.yaw), math.sin(item.yaw)
        half = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1]]) * np.asarray(item.size[:2]) / 2
        corners = world_to_map(start, half @ np.array([[c, s], [-s, c]]) + item.center[:2])
        r0, c0 = nav.cell_of(corners.min(axis=0)[None])
        r1, c1 = nav.cell_of(corners.max(axis=0)[None])
        rr, cc = np.mgrid[r0[0]:r1[0] + 1, c0[0]:c1[0] + 1]
        centres = nav.origin + (np.stack([cc.ravel(), rr.ravel()], axis=1) + 0.5) * nav.resolution
        inside = in_box(map_to_world(start, centres), item.center, item.size, item.yaw)
        rows.append(rr.ravel()[inside])
        cols.append(cc.ravel()[inside])
    if not rows:
        return np.zeros(0, int), np.zeros(0, int)
    cells = np.unique(np.stack([np.concatenate(rows), np.concatenate(cols)], axis=1), axis=0)
    return cells[:, 0], cells[:, 1]


def table_top_recall(nav: GridMap, footprint: Tuple[np.ndarray, np.ndarray]) -> float:
    """Fraction of the footprint cells occupied in the navigation map (a cell off the
    map counts as not occupied; NaN: no footprint cell)."""
    rows, cols = footprint
    if len(rows) == 0:
        return float("nan")
    h, w = nav.grid.shape
    on = (rows >= 0) & (cols >= 0) & (rows < h) & (cols < w)
    return float((nav.grid[rows[on], cols[on]] == OCCUPIED).sum() / len(rows))


# ------------------------------------------------------------------ objects
def roc_auc(positive: np.ndarray, negative: np.ndarray) -> float:
    """Area under the ROC curve of scores of positives above negatives: the Mann-Whitney
    U statistic over n+ n-, ties counted half (average ranks). NaN without both."""
    pos = np.asarray(positive, dtype=float).ravel()
    neg = np.asarray(negative, dtype=float).ravel()
    n1, n0 = len(pos), len(neg)
    if n1 == 0 or n0 == 0:
        return float("nan")
    ranks = rankdata(np.concatenate([pos, neg]))
    return float((ranks[:n1].sum() - n1 * (n1 + 1) / 2.0) / (n1 * n0))


def voxel_resolution(voxels: np.ndarray) -> float:
    """The OctoMap resolution from the voxel centres: the smallest distance between two
    of them (they sit on a grid of that spacing)."""
    if len(voxels) < 2:
        raise ValueError("cannot tell the voxel resolution from %d voxel(s)" % len(voxels))
    d, _ = cKDTree(voxels[:, :3]).query(voxels[:, :3], k=2)
    d = d[:, 1]
    d = d[d > 1e-6]
    if len(d) == 0:
        raise ValueError("all occupied voxels share one centre")
    return float(d.min())


@dataclasses.dataclass
class ClassAuc:
    object_id: int
    name: str
    positives: int
    negatives: int
    auc: float            # NaN when the class has no positive (or no negative) voxel


def labelled_by_class(world: World) -> Dict[int, List[Tuple[str, np.ndarray, np.ndarray, float]]]:
    """Object id -> (name, centre xyz, size, yaw) of each labelled thing of a used class."""
    objs = vocab.objects()
    out: Dict[int, List[Tuple[str, np.ndarray, np.ndarray, float]]] = {}
    for name, cls, center, size, yaw in world.labelled():
        oid = objs.lookup(cls).object_id
        if oid is None:
            continue
        out.setdefault(int(oid), []).append((name, np.asarray(center, float),
                                             np.asarray(size, float), float(yaw)))
    return out


def object_aucs(out: MappingOutput, world: World, start: Pose2D,
                classes: Optional[Sequence[int]] = None,
                resolution: Optional[float] = None) -> List[ClassAuc]:
    """Per class placed in the world (and in ``classes``, the ones the camera saw, when
    given) the ROC AUC of the object map over the occupied voxels."""
    vox = out.occupied_voxels
    placed = labelled_by_class(world)
    ids = sorted(placed) if classes is None else sorted(set(placed) & set(classes))
    objs = vocab.objects()
    if len(vox) == 0:
        return [ClassAuc(c, objs.name(c), 0, 0, float("nan")) for c in ids]
    res = resolution if resolution is not None else voxel_resolution(vox)
    world_xyz = np.column_stack([map_to_world(start, vox[:, :2]), vox[:, 2]])
    tree = cKDTree(vox[:, :3].astype(np.float64))
    cells = out.object_cells
    result = []
    for c in ids:
        holds = np.zeros(len(vox), dtype=bool)
        for _, center, size, yaw in placed[c]:
            holds |= in_box(world_xyz, center, size, yaw, grow=res / 2.0)
        score = np.zeros(len(vox))
        rows = cells[cells[:, 3] == c]
        if len(rows):
            d, idx = tree.query(rows[:, :3].astype(np.float64), distance_upper_bound=res / 4.0)
            hit = np.isfinite(d)
            np.maximum.at(score, idx[hit], rows[hit, 4].astype(np.float64))
        result.append(ClassAuc(c, objs.name(c), int(holds.sum()), int((~holds).sum()),
                               roc_auc(score[holds], score[~holds])))
    return result


def mean_auc(aucs: Sequence[ClassAuc]) -> float:
    vals = [a.auc for a in aucs if np.isfinite(a.auc)]
    return float(np.mean(vals)) if vals else float("nan")


# ------------------------------------------------------------------ room types
def room_type_labels(nav: GridMap, world: World, start: Pose2D) -> np.ndarray:
    """(H, W) world room-type id at each cell centre (-1 outside every room)."""
    centres = map_to_world(start, nav.cell_centres()).reshape(-1, 2)
    return world.room_type_at(centres).reshape(nav.grid.shape)


def room_type_accuracy(out: MappingOutput, labels: np.ndarray) -> Tuple[float, int]:
    """(accuracy, cells scored) over the free, camera-seen cells inside rooms."""
    cells = out.room_types_seen & (out.navigation.grid == FREE) & (labels >= 0)
    n = int(cells.sum())
    if n == 0:
        return float("nan"), 0
    best = np.argmax(out.room_types[cells], axis=1)
    return float((best == labels[cells]).sum() / n), n


# ------------------------------------------------------------------ doorways
def doorway_match(doorways_map: np.ndarray, world: World, start: Pose2D,
                  tolerance: float = DOORWAY_TOLERANCE) -> Tuple[np.ndarray, int]:
    """(found flag per true doorway, false doorways) of map-frame doorway xy (N, 2)."""
    truth = np.array([d.center for d in world.doorways], dtype=float).reshape(-1, 2)
    found = np.zeros(len(truth), dtype=bool)
    det = map_to_world(start, np.asarray(doorways_map, dtype=float).reshape(-1, 2))
    if len(truth) == 0:
        return found, len(det)
    false = 0
    for p in det:
        dist = np.hypot(truth[:, 0] - p[0], truth[:, 1] - p[1])
        near = dist <= tolerance
        found |= near
        false += int(not near.any())
    return found, false


# ------------------------------------------------------------------ all of it
@dataclasses.dataclass
class Scores:
    table_top_recall: float
    table_cells: int
    rooms_driven: List[str]
    object_auc: float
    class_aucs: List[ClassAuc]
    room_type_accuracy: float
    room_type_cells: int
    doorways_found: int
    doorways_total: int
    doorways_false: int
    doorway_flags: List[bool]


def score(out: MappingOutput, world: World, start: Pose2D,
          seen_classes: Optional[Sequence[int]] = None,
          rooms: Optional[Sequence[str]] = None) -> Scores:
    """Every figure of the benchmark; ``rooms`` (the rooms driven) defaults to those the
    output's trajectory passes through."""
    driven = list(rooms) if rooms is not None else rooms_driven(out.trajectory[:, 1:3],
                                                                  world, start)
    foot = table_footprint(out.navigation, world, start, driven)
    aucs = object_aucs(out, world, start, seen_classes)
    acc, n_rt = room_type_accuracy(out, room_type_labels(out.navigation, world, start))
    doors = np.array([[d.x, d.y] for d in out.doorways]).reshape(-1, 2)
    found, false = doorway_match(doors, world, start)
    return Scores(table_top_recall(out.navigation, foot), len(foot[0]), driven,
                  mean_auc(aucs), aucs, acc, n_rt, int(found.sum()), len(found), false,
                  found.tolist())
