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

The hybrid map keeps one set of maps per visited room (docs/hybrid_mapper.md).
:func:`score_rooms` scores each world room on the maps of the room the mapper was in
while the robot was there (:func:`assign_rooms`), so no figure counts a room's objects
against the maps of another room that only glimpsed them through a doorway.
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


def table_top_hits(nav: GridMap, footprint: Tuple[np.ndarray, np.ndarray]) -> int:
    """How many footprint cells are occupied in the navigation map (a cell off the map
    is not)."""
    rows, cols = footprint
    h, w = nav.grid.shape
    on = (rows >= 0) & (cols >= 0) & (rows < h) & (cols < w)
    return int((nav.grid[rows[on], cols[on]] == OCCUPIED).sum())


def table_top_recall(nav: GridMap, footprint: Tuple[np.ndarray, np.ndarray]) -> float:
    """Fraction of the footprint cells occupied in the navigation map (a cell off the
    map counts as not occupied; NaN: no footprint cell)."""
    if len(footprint[0]) == 0:
        return float("nan")
    return table_top_hits(nav, footprint) / len(footprint[0])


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


def class_scores(out: MappingOutput, world: World, start: Pose2D, ids: Sequence[int],
                 resolution: Optional[float] = None) -> Dict[int, Tuple[np.ndarray, np.ndarray]]:
    """Per class id the object map's values (Eq. 5.6) at the occupied voxels holding an
    object of the class (positives) and at the others (negatives); where the class's map
    never touched a voxel its value is the map's prior (the output's ``object_prior``)
    times the voxel's P(occ), as the map itself answers for it."""
    vox = out.occupied_voxels
    if len(vox) == 0:
        return {c: (np.zeros(0), np.zeros(0)) for c in ids}
    placed = labelled_by_class(world)
    res = resolution if resolution is not None else voxel_resolution(vox)
    world_xyz = np.column_stack([map_to_world(start, vox[:, :2]), vox[:, 2]])
    tree = cKDTree(vox[:, :3].astype(np.float64))
    cells = out.object_cells
    result = {}
    for c in ids:
        holds = np.zeros(len(vox), dtype=bool)
        for _, center, size, yaw in placed.get(c, []):
            holds |= in_box(world_xyz, center, size, yaw, grow=res / 2.0)
        score = np.zeros(len(vox))
        rows = cells[cells[:, 3] == c]
        touched = np.zeros(len(vox), dtype=bool)
        if len(rows):
            d, idx = tree.query(rows[:, :3].astype(np.float64), distance_upper_bound=res / 4.0)
            hit = np.isfinite(d)
            np.maximum.at(score, idx[hit], rows[hit, 4].astype(np.float64))
            touched[idx[hit]] = True
        score[~touched] = out.object_prior * vox[~touched, 3].astype(np.float64)  # Eq. 5.6
        result[c] = (score[holds], score[~holds])
    return result


def object_aucs(out: MappingOutput, world: World, start: Pose2D,
                classes: Optional[Sequence[int]] = None,
                resolution: Optional[float] = None) -> List[ClassAuc]:
    """Per class placed in the world (and in ``classes``, the ones the camera saw, when
    given) the ROC AUC of the object map over the occupied voxels."""
    placed = labelled_by_class(world)
    ids = sorted(placed) if classes is None else sorted(set(placed) & set(classes))
    objs = vocab.objects()
    per_class = class_scores(out, world, start, ids, resolution)
    return [ClassAuc(c, objs.name(c), len(p), len(n), roc_auc(p, n))
            for c, (p, n) in per_class.items()]


def never_detected(outputs: Sequence[MappingOutput], ids: Sequence[int]) -> List[int]:
    """The class ids whose object maps hold no value above twice the prior in any of the
    outputs: no detection raised them (one sure detection gives V_hit, 0.7; a miss only
    lowers a cell), so their AUC says what the drive showed the detector, not the map."""
    out = []
    for c in ids:
        best = 0.0
        for o in outputs:
            rows = o.object_cells[o.object_cells[:, 3] == c]
            if len(rows):
                best = max(best, float(rows[:, 4].max()))
        prior = max((o.object_prior for o in outputs), default=0.0)
        if best <= 2.0 * prior:
            out.append(int(c))
    return out


def mean_auc(aucs: Sequence[ClassAuc]) -> float:
    vals = [a.auc for a in aucs if np.isfinite(a.auc)]
    return float(np.mean(vals)) if vals else float("nan")


# ------------------------------------------------------------------ room types
def room_type_labels(nav: GridMap, world: World, start: Pose2D) -> np.ndarray:
    """(H, W) world room-type id at each cell centre (-1 outside every room)."""
    centres = map_to_world(start, nav.cell_centres()).reshape(-1, 2)
    return world.room_type_at(centres).reshape(nav.grid.shape)


def room_type_hits(out: MappingOutput, labels: np.ndarray) -> Tuple[int, int]:
    """(right, cells scored) over the free, camera-seen cells with a label >= 0."""
    cells = out.room_types_seen & (out.navigation.grid == FREE) & (labels >= 0)
    n = int(cells.sum())
    if n == 0:
        return 0, 0
    best = np.argmax(out.room_types[cells], axis=1)
    return int((best == labels[cells]).sum()), n


def room_type_accuracy(out: MappingOutput, labels: np.ndarray) -> Tuple[float, int]:
    """(accuracy, cells scored) over the free, camera-seen cells inside rooms."""
    hits, n = room_type_hits(out, labels)
    return (hits / n if n else float("nan")), n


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


# ------------------------------------------------------------------ room by room
#: a point outside every room polygon (a wall) within this distance of a room belongs to it
WALL_MARGIN = 0.3


def _segment_distance(pts: np.ndarray, polygon: np.ndarray) -> np.ndarray:
    """Distance of each point (N, 2) to a closed polygon's outline (M, 2)."""
    a = np.asarray(polygon, dtype=float)
    b = np.roll(a, -1, axis=0)
    ab = b - a                                            # (M, 2)
    ap = pts[:, None, :] - a[None, :, :]                  # (N, M, 2)
    t = np.clip((ap * ab).sum(-1) / np.maximum((ab * ab).sum(-1), 1e-12), 0.0, 1.0)
    d = ap - t[..., None] * ab[None, :, :]
    return np.sqrt((d * d).sum(-1)).min(axis=1)


def world_room_index(world: World, pts_world: np.ndarray,
                     margin: float = WALL_MARGIN) -> np.ndarray:
    """Index of the world room holding each (x, y) point; a point outside every room takes
    the nearest room within ``margin`` (its walls), else -1."""
    pts = np.atleast_2d(np.asarray(pts_world, dtype=float))[:, :2]
    idx = world.room_index_at(pts)
    out = np.flatnonzero(idx < 0)
    if len(out) and world.rooms:
        dist = np.stack([_segment_distance(pts[out], r.polygon) for r in world.rooms], axis=1)
        best = np.argmin(dist, axis=1)
        near = dist[np.arange(len(out)), best] <= margin
        idx[out[near]] = best[near]
    return idx


def fit_room_frame(trajectory: np.ndarray, truth: np.ndarray,
                   time_offset: float = 0.0) -> Optional[Pose2D]:
    """The world pose of a room's map frame that best lays the room's trajectory (K, 4:
    stamp, x, y, yaw in the room's frame) onto the true poses (T, 4: t, x, y, yaw at
    stamp = t + ``time_offset``, interpolated): the rotation is the circular mean of the
    heading differences, the translation the mean of truth - R map (least squares for that
    rotation), as SLAM trajectory evaluations align an estimate before scoring it. None
    without a trajectory pose inside the truth's time span."""
    traj = np.asarray(trajectory, dtype=float).reshape(-1, 4)
    tr = np.asarray(truth, dtype=float).reshape(-1, 4)
    if len(traj) == 0 or len(tr) == 0:
        return None
    t = tr[:, 0] + time_offset
    inside = (traj[:, 0] >= t[0]) & (traj[:, 0] <= t[-1])
    traj = traj[inside]
    if len(traj) == 0:
        return None
    tx = np.interp(traj[:, 0], t, tr[:, 1])
    ty = np.interp(traj[:, 0], t, tr[:, 2])
    tyaw = np.interp(traj[:, 0], t, np.unwrap(tr[:, 3]))
    d = tyaw - traj[:, 3]
    theta = math.atan2(float(np.sin(d).mean()), float(np.cos(d).mean()))
    c, s_ = math.cos(theta), math.sin(theta)
    mx = c * traj[:, 1] - s_ * traj[:, 2]
    my = s_ * traj[:, 1] + c * traj[:, 2]
    return Pose2D(float((tx - mx).mean()), float((ty - my).mean()), theta)


def assign_rooms(rooms: Dict[int, MappingOutput], world: World, start: Pose2D,
                 frames: Optional[Dict[int, Pose2D]] = None) -> Dict[str, int]:
    """World room name -> the mapped room whose own trajectory (best particle, processed
    scans) lies in that world room most often; world rooms no trajectory entered are left
    out. ``frames``: the world pose of each room's frame (default ``start``)."""
    counts: Dict[str, Dict[int, int]] = {}
    for rid, out in rooms.items():
        if len(out.trajectory) == 0:
            continue
        frame = (frames or {}).get(rid, start)
        idx = world.room_index_at(map_to_world(frame, out.trajectory[:, 1:3]))
        for i, n in zip(*np.unique(idx[idx >= 0], return_counts=True)):
            counts.setdefault(world.rooms[int(i)].name, {})[rid] = int(n)
    return {name: max(sorted(c), key=lambda r: c[r]) for name, c in counts.items()}


def _owned(out_points_map: np.ndarray, world: World, start: Pose2D,
           owned_rooms: Sequence[int]) -> np.ndarray:
    """Which map-frame points (N, >= 2) lie in (or in the walls of) one of the world rooms
    with the given indices."""
    if len(out_points_map) == 0:
        return np.zeros(0, dtype=bool)
    idx = world_room_index(world, map_to_world(start, out_points_map[:, :2]))
    return np.isin(idx, np.asarray(list(owned_rooms), dtype=int))


@dataclasses.dataclass
class RoomsScores:
    scores: "Scores"                     # the pooled figures, as :func:`score` gives them
    assignment: Dict[str, int]           # world room -> mapped room
    per_room: Dict[int, "Scores"]        # each mapped room on its own world rooms
    false_obstacles: int = 0             # occupied navigation cells far from any true obstacle
    occupied_cells: int = 0              # occupied navigation cells scored for that


def score_rooms(rooms: Dict[int, MappingOutput], world: World, start: Pose2D,
                seen_classes: Optional[Sequence[int]] = None,
                driven: Optional[Sequence[str]] = None,
                resolution: Optional[float] = None,
                frames: Optional[Dict[int, Pose2D]] = None,
                robot_height: float = 1.1,
                obstacle_distance: Optional[Tuple[np.ndarray, np.ndarray, float]] = None
                ) -> RoomsScores:
    """The benchmark's figures over the hybrid map: each world room the robot drove
    through is scored on its mapped room's maps (:func:`assign_rooms`), restricted to
    what lies in that world room or its walls; the counts are pooled over the rooms
    (table cells, room-type cells, the voxels of each class's AUC); the doorways of
    every mapped room count (a doorway mapped from both sides is found twice, not false).
    ``frames``: the world pose of each room's frame (:func:`fit_room_frame`; default
    ``start``, exact for the first room, every later room's frame carries the drift at its
    entry). ``obstacle_distance``: :func:`true_obstacle_distance` of the world, computed
    here when not given."""
    assignment = assign_rooms(rooms, world, start, frames)
    if driven is not None:
        wanted = set(driven)
        assignment = {k: v for k, v in assignment.items() if k in wanted}
    index = {r.name: i for i, r in enumerate(world.rooms)}
    placed = labelled_by_class(world)
    ids = sorted(placed) if seen_classes is None else sorted(set(placed) & set(seen_classes))
    objs = vocab.objects()
    table_hit = table_n = rt_hit = rt_n = 0
    pos: Dict[int, List[np.ndarray]] = {c: [] for c in ids}
    neg: Dict[int, List[np.ndarray]] = {c: [] for c in ids}
    per_room: Dict[int, Scores] = {}
    doors = []
    truth = obstacle_distance if obstacle_distance is not None \
        else true_obstacle_distance(world, robot_height)
    n_false = n_occ = 0
    if resolution is None:
        many = [o.occupied_voxels for o in rooms.values() if len(o.occupied_voxels) >= 2]
        resolution = voxel_resolution(max(many, key=len)) if many else None
    for rid, out in sorted(rooms.items()):
        frame = (frames or {}).get(rid, start)
        # doorways in world coordinates (doorway_match maps through the start pose)
        doors.append(world_to_map(start, map_to_world(
            frame, np.array([[d.x, d.y] for d in out.doorways]).reshape(-1, 2))))
        names = sorted(n for n, r in assignment.items() if r == rid)
        if not names:
            continue
        owned = [index[n] for n in names]
        foot = table_footprint(out.navigation, world, frame, names)
        recall = table_top_recall(out.navigation, foot)
        table_n += len(foot[0])
        table_hit += table_top_hits(out.navigation, foot)
        labels = room_type_labels(out.navigation, world, frame)
        cell_owned = _owned(out.navigation.cell_centres().reshape(-1, 2), world, frame,
                            owned).reshape(labels.shape)
        labels = np.where(cell_owned, labels, -1)
        f, n = false_obstacle_counts(out, world, frame, owned, truth)
        n_false += f
        n_occ += n
        hits, n_rt = room_type_hits(out, labels)
        acc = hits / n_rt if n_rt else float("nan")
        rt_n += n_rt
        rt_hit += hits
        keep = _owned(out.occupied_voxels, world, frame, owned)
        sub = dataclasses.replace(out, occupied_voxels=out.occupied_voxels[keep])
        per_class = (class_scores(sub, world, frame, ids, resolution)
                     if len(sub.occupied_voxels) and resolution is not None else {})
        aucs = []
        for c, (p, n) in per_class.items():
            pos[c].append(p)
            neg[c].append(n)
            aucs.append(ClassAuc(c, objs.name(c), len(p), len(n), roc_auc(p, n)))
        found, false = doorway_match(doors[-1], world, start)
        per_room[rid] = Scores(recall, len(foot[0]), names, mean_auc(aucs), aucs, acc, n_rt,
                               int(found.sum()), len(found), false, found.tolist())
    class_aucs = []
    for c in ids:
        p = np.concatenate(pos[c]) if pos[c] else np.zeros(0)
        n = np.concatenate(neg[c]) if neg[c] else np.zeros(0)
        class_aucs.append(ClassAuc(c, objs.name(c), len(p), len(n), roc_auc(p, n)))
    found, false = doorway_match(np.vstack(doors) if doors else np.zeros((0, 2)), world, start)
    pooled = Scores(table_hit / table_n if table_n else float("nan"), table_n,
                    sorted(assignment), mean_auc(class_aucs), class_aucs,
                    rt_hit / rt_n if rt_n else float("nan"), rt_n, int(found.sum()),
                    len(found), false, found.tolist())
    return RoomsScores(pooled, assignment, per_room, n_false, n_occ)


# ------------------------------------------------------------------ false obstacles
#: an occupied cell within this distance of a true obstacle is not a false one
FALSE_OBSTACLE_TOLERANCE = 0.1


def true_obstacle_distance(world: World, robot_height: float = 1.1,
                           resolution: float = 0.05) -> Tuple[np.ndarray, np.ndarray, float]:
    """(distance grid [m], origin, resolution): per world cell the distance to the nearest
    cell an obstacle the robot's body would hit occupies (0.02 m .. ``robot_height``,
    table tops included: the simulator's ``footprint`` ground truth)."""
    from scipy.ndimage import distance_transform_edt
    from active_object_search.sim.scene import build_primitives, ground_truth_map
    _, boxes = build_primitives(world)
    grid, origin = ground_truth_map(world, boxes, resolution, band=(0.02, robot_height))
    return distance_transform_edt(grid != 100) * resolution, np.asarray(origin, float), resolution


def false_obstacle_counts(out: MappingOutput, world: World, frame: Pose2D,
                          owned_rooms: Sequence[int], truth: Tuple[np.ndarray, np.ndarray, float],
                          tolerance: float = FALSE_OBSTACLE_TOLERANCE) -> Tuple[int, int]:
    """(false, occupied): of the navigation map's occupied cells in the given world rooms
    (or their walls), those farther than ``tolerance`` from every true obstacle (an
    obstacle that is not there: depth noise or a stale voxel projected down)."""
    dist, origin, res = truth
    occ = out.navigation.grid == OCCUPIED
    centres = out.navigation.cell_centres()[occ]
    if len(centres) == 0:
        return 0, 0
    keep = _owned(centres, world, frame, owned_rooms)
    w = map_to_world(frame, centres[keep])
    ij = np.floor((w - origin) / res).astype(int)
    h, wd = dist.shape
    on = (ij[:, 0] >= 0) & (ij[:, 1] >= 0) & (ij[:, 0] < wd) & (ij[:, 1] < h)
    d = np.full(len(w), np.inf)
    d[on] = dist[ij[on, 1], ij[on, 0]]
    return int((d > tolerance).sum()), int(len(w))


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
