"""Seeded furnishing of an imported layout from placement priors.

Per room of a type the priors know (kitchen, living_room, bedroom, shower):
1. R2V fixtures (cooking_counter, toilet, washing_basin, bathtub) become furniture where
   the plan draws them.
2. Floor furniture: every type that ProcTHOR puts on the floor of this room category
   (weight > 0) is drawn with the probability of its presence in the 30 AI2-THOR rooms of
   the category, biggest first; ProcTHOR's ``onEdge``/``inCorner`` flags put it against a
   wall (back to the wall), ``inMiddle`` anywhere. Sanitary types come only from the plan.
3. Small objects: on each receptacle, every type of ProcTHOR's receptacle list is drawn
   with its probability, when it has a COCO class and ProcTHOR allows it in the room
   category where the receptacle stands (the area's, in a room with two labels), so no
   spoon in a bedroom.
A piece is placed only where its footprint is free (no overlap, half a wall off the
outline, doorway clearance kept, out of every doorway's passage: its width by
``door_passage`` beyond the wall; the plan's fixtures are cut back out of it, see
layout.clear_of_passages) and where the room stays navigable for the robot:
every doorway of the room stays in one connected region of cells farther than the
robot radius from any obstacle (scipy.ndimage.distance_transform_edt / label).
"""
from __future__ import annotations

import dataclasses
import math
from typing import List, Optional, Tuple

import numpy as np
from matplotlib.path import Path as MplPath
from scipy import ndimage

from active_object_search.sim.importer.labels import (PRIOR_ROOM_KEYS, Priors, ThorType,
                                                      thor_extras, thor_map, priors)
from active_object_search.sim.importer.layout import Layout, RoomShape
from active_object_search.sim.importer.options import ImportOptions
from active_object_search.sim.world import DEFAULT_OBJECT_SIZE, DEFAULT_OBJECT_SIZES

SANITARY = ("Toilet", "Sink", "Bathtub")
WALL_MARGIN = 0.04  # m kept between a wall's face and a placed piece (before rounding)
_TRIES = 40


@dataclasses.dataclass
class PlacedFurniture:
    name: str
    thor_type: str
    kind: str
    coco: Optional[str]
    center: np.ndarray
    size: np.ndarray       # length along yaw, width, height
    yaw: float             # rad
    room: str
    color: Optional[Tuple[int, int, int]]
    fixture: bool = False


@dataclasses.dataclass
class PlacedObject:
    name: str
    thor_type: str
    coco: str
    support: str
    xy: np.ndarray
    yaw: float
    room: str


@dataclasses.dataclass
class Furnishing:
    furniture: List[PlacedFurniture]
    objects: List[PlacedObject]
    notes: List[str]


class _RoomGrid:
    """Raster of one room: inside, placeable cells, obstacles; navigability checks."""

    def __init__(self, room: RoomShape, doors: List[Tuple[np.ndarray, np.ndarray]],
                 opts: ImportOptions):
        self.res = opts.grid_resolution
        lo = room.polygon.min(axis=0) - 0.3
        hi = room.polygon.max(axis=0) + 0.3
        self.origin = lo
        self.w = int(math.ceil((hi[0] - lo[0]) / self.res))
        self.h = int(math.ceil((hi[1] - lo[1]) / self.res))
        xs = lo[0] + (np.arange(self.w) + 0.5) * self.res
        ys = lo[1] + (np.arange(self.h) + 0.5) * self.res
        self.gx, self.gy = np.meshgrid(xs, ys)
        pts = np.column_stack([self.gx.ravel(), self.gy.ravel()])
        self.inside = MplPath(room.polygon).contains_points(pts).reshape(self.h, self.w)
        wall_dist = ndimage.distance_transform_edt(self.inside) * self.res
        #: cells a piece may cover: its edges then stay half a wall plus a margin off
        #: the outline even where the raster rounds (see try_place)
        self.interior = wall_dist > opts.wall_thickness / 2.0 + WALL_MARGIN
        self.free = self.interior.copy()           # not occupied by furniture
        self.keep_clear = np.zeros_like(self.free)  # doorway clearance squares
        self.robot_radius = opts.robot_radius
        self.door_cells: List[Tuple[int, int]] = []
        for center, inward, width in doors:
            probe = center + inward * (opts.wall_thickness / 2.0 + opts.robot_radius + 0.05)
            self.door_cells.append(self.cell(probe))
            c = center + inward * opts.door_clearance / 2.0
            self.keep_clear |= (np.abs(self.gx - c[0]) <= opts.door_clearance / 2.0) & \
                               (np.abs(self.gy - c[1]) <= opts.door_clearance / 2.0)
            # the doorway's passage: its width, door_passage beyond the wall's face
            du, dv = self.gx - center[0], self.gy - center[1]
            u = np.abs(-inward[1] * du + inward[0] * dv)
            v = inward[0] * du + inward[1] * dv
            self.keep_clear |= (u <= width / 2.0) & \
                (v <= opts.wall_thickness / 2.0 + opts.door_passage) & \
                (v >= -opts.wall_thickness / 2.0)

    def keep_passable(self, clearance: float, doors: List[Tuple[np.ndarray, np.ndarray]],
                      opts: ImportOptions) -> bool:
        """Check navigability with ``clearance`` from now on (the doorways probed that
        far in, past the wall margin and a cell of rounding) when the room as it stands
        passes it; else keep the robot's radius. Returns whether it was taken."""
        if clearance <= self.robot_radius:
            return False
        keep = self.robot_radius, self.door_cells
        self.robot_radius = clearance
        self.door_cells = [self.cell(center + inward * (opts.wall_thickness / 2.0 + WALL_MARGIN
                                                        + clearance + self.res))
                           for center, inward, _ in doors]
        if self.navigable(self.free):
            return True
        self.robot_radius, self.door_cells = keep
        return False

    def cell(self, xy: np.ndarray) -> Tuple[int, int]:
        i = int(np.clip((xy[0] - self.origin[0]) // self.res, 0, self.w - 1))
        j = int(np.clip((xy[1] - self.origin[1]) // self.res, 0, self.h - 1))
        return j, i

    def footprint(self, center: np.ndarray, size: np.ndarray, yaw: float,
                  grow: float = 0.0) -> np.ndarray:
        c, s = math.cos(yaw), math.sin(yaw)
        dx, dy = self.gx - center[0], self.gy - center[1]
        lx, ly = c * dx + s * dy, -s * dx + c * dy
        return (np.abs(lx) <= size[0] / 2.0 + grow) & (np.abs(ly) <= size[1] / 2.0 + grow)

    def navigable(self, free: np.ndarray) -> bool:
        """Every doorway reachable from every other, and the reachable region holds
        most of the room's navigable cells."""
        ok = ndimage.distance_transform_edt(free) * self.res > self.robot_radius
        comps, n = ndimage.label(ok)
        if n == 0:
            return False
        if self.door_cells:
            ids = {int(comps[j, i]) for j, i in self.door_cells}
            if 0 in ids or len(ids) != 1:
                return False
            main = ids.pop()
        else:
            main = int(np.bincount(comps[comps > 0]).argmax())
        return bool((comps == main).sum() >= 0.6 * ok.sum())

    def try_place(self, center: np.ndarray, size: np.ndarray, yaw: float,
                  fixture: bool = False) -> bool:
        # grown by 3/4 of a cell: every cell the rectangle touches is covered, so two
        # pieces that overlap anywhere share a covered cell and the second is refused
        fp = self.footprint(center, size, yaw, grow=0.75 * self.res)
        if not fp.any():
            return False
        if not fixture and (not self.free[fp].all() or self.keep_clear[fp].any()):
            return False
        trial = self.free & ~fp
        if not fixture and not self.navigable(trial):
            return False
        self.free = trial
        return True


def _room_doors(layout: Layout, room: RoomShape
                ) -> List[Tuple[np.ndarray, np.ndarray, float]]:
    """(centre, inward unit normal, width) of each doorway of ``room``."""
    out = []
    path = MplPath(room.polygon)
    for d in layout.doorways:
        if room.name not in d.rooms:
            continue
        n = np.array([-math.sin(d.yaw), math.cos(d.yaw)])
        if not path.contains_point(d.center + 0.2 * n):
            n = -n
        out.append((d.center, n, d.width))
    return out


def _wall_pose(room: RoomShape, grid: _RoomGrid, t: ThorType, rng: np.random.Generator,
               opts: ImportOptions) -> Optional[Tuple[np.ndarray, np.ndarray, float]]:
    """A pose with the piece's back against a random outline edge long enough for it."""
    poly = room.polygon
    edges = np.roll(poly, -1, axis=0) - poly
    lengths = np.linalg.norm(edges, axis=1)
    usable = np.nonzero(lengths >= t.size[0] + 0.1)[0]
    if len(usable) == 0:
        return None
    k = int(rng.choice(usable, p=lengths[usable] / lengths[usable].sum()))
    along = edges[k] / lengths[k]
    inward = np.array([-along[1], along[0]])  # counter-clockwise outline: left is inside
    s = rng.uniform(t.size[0] / 2.0 + 0.05, lengths[k] - t.size[0] / 2.0 - 0.05)
    offset = opts.wall_thickness / 2.0 + WALL_MARGIN + opts.grid_resolution + t.size[1] / 2.0
    center = poly[k] + along * s + inward * offset
    if t.kind in ("shelf", "chair"):   # these face +yaw: open side / seat toward the room
        return center, np.array([t.size[1], t.size[0], t.size[2]]), math.atan2(inward[1], inward[0])
    return center, np.array(t.size), math.atan2(along[1], along[0])


def _free_pose(grid: _RoomGrid, t: ThorType, rng: np.random.Generator
               ) -> Optional[Tuple[np.ndarray, np.ndarray, float]]:
    cells = np.argwhere(grid.free & ~grid.keep_clear)
    if len(cells) == 0:
        return None
    j, i = cells[int(rng.integers(len(cells)))]
    yaw = float(rng.choice([0.0, math.pi / 2.0]))
    return np.array([grid.gx[j, i], grid.gy[j, i]]), np.array(t.size), yaw


def furnish(layout: Layout, rng: np.random.Generator, opts: ImportOptions,
            pri: Optional[Priors] = None) -> Furnishing:
    pri = pri or priors()
    types = thor_map()
    fixture_types, companions = thor_extras()
    furniture: List[PlacedFurniture] = []
    objects: List[PlacedObject] = []
    notes: List[str] = []
    for room in layout.rooms:
        grid = _RoomGrid(room, _room_doors(layout, room), opts)
        placed_here: List[PlacedFurniture] = []
        # 1. fixtures where the plan has them
        for fx in [f for f in layout.fixtures if f.room == room.name]:
            tname = fixture_types.get(fx.category)
            if tname is None:
                continue
            t = types[tname]
            size = np.array([fx.size[0], fx.size[1], t.size[2]])
            grid.try_place(fx.center, size, 0.0, fixture=True)
            item = PlacedFurniture("%s_%d" % (tname.lower(), len(furniture) + 1), tname,
                                   t.kind, t.coco, fx.center, size, 0.0, room.name,
                                   t.color, fixture=True)
            furniture.append(item)
            placed_here.append(item)
        if not grid.navigable(grid.free):
            notes.append("fixtures leave %s hard to cross" % room.name)
        # floor furniture leaves the route planners' clearance where the room has it
        grid.keep_passable(opts.furnish_clearance, _room_doors(layout, room), opts)
        # 2. floor furniture from the priors
        key = PRIOR_ROOM_KEYS.get(room.room_type)
        if key is not None:
            presence = pri.presence.get(room.room_type, {})
            cands = [name for name, t in types.items()
                     if t.kind != "object" and name not in SANITARY
                     and pri.room_weight(room.room_type, name) > 0
                     and presence.get(name, 0.0) > 0.0]
            if any(f.thor_type == "CounterTop" for f in placed_here):
                cands = [c for c in cands if c != "CounterTop"]
            cands.sort(key=lambda n: (-types[n].size[0] * types[n].size[1], n))
            for name in cands:
                if rng.random() >= presence[name]:
                    continue
                t = types[name]
                against_wall = pri.flag("onEdge", name) or pri.flag("inCorner", name) \
                    or not pri.flag("inMiddle", name)
                for _ in range(_TRIES):
                    pose = (_wall_pose(room, grid, t, rng, opts) if against_wall
                            else _free_pose(grid, t, rng))
                    if pose is None:
                        break
                    if grid.try_place(*pose):
                        item = PlacedFurniture("%s_%d" % (name.lower(), len(furniture) + 1),
                                               name, t.kind, t.coco, pose[0], pose[1],
                                               pose[2], room.name, t.color)
                        furniture.append(item)
                        placed_here.append(item)
                        break
        # 3. small objects on the receptacles, by the room type where the receptacle
        # stands (the area's type in a room with two labels: the counter in the kitchen
        # area of a living room carries kitchen things)
        for item in placed_here:
            here = _type_at(room, item.center)
            contents = dict(pri.receptacles.get(item.thor_type, {}))
            comp = companions.get(item.thor_type)
            for small, p in sorted(contents.items()):
                if len([o for o in objects if o.support == item.name]) >= \
                        opts.small_objects_per_receptacle:
                    break
                ts = types.get(small)
                if ts is None or ts.kind != "object" or ts.coco is None:
                    continue
                if pri.room_weight(here, small) <= 0:   # 0 where ProcTHOR has no such room
                    continue
                if rng.random() < p:
                    _put_on(item, small, ts.coco, objects, rng)
            if comp is not None and rng.random() < comp[1]:
                _put_on(item, comp[0], types[comp[0]].coco, objects, rng)
    return Furnishing(furniture, objects, notes)


def _type_at(room: RoomShape, xy: np.ndarray) -> str:
    """Room type at ``xy``: that of the area containing it, else the room's own."""
    for rtype, poly in room.areas:
        if MplPath(poly).contains_point(xy):
            return rtype
    return room.room_type


def _put_on(item: PlacedFurniture, small: str, coco: str, objects: List[PlacedObject],
            rng: np.random.Generator) -> None:
    """A point on the top of ``item`` at least 0.12 m from the objects already there."""
    osize = np.array(DEFAULT_OBJECT_SIZES.get(coco, DEFAULT_OBJECT_SIZE))
    half = np.maximum(item.size[:2] / 2.0 - osize[:2].max() / 2.0 - 0.02, 0.0)
    others = [o.xy for o in objects if o.support == item.name]
    c, s = math.cos(item.yaw), math.sin(item.yaw)
    for _ in range(_TRIES):
        local = rng.uniform(-half, half)
        xy = item.center + np.array([c * local[0] - s * local[1], s * local[0] + c * local[1]])
        if all(np.linalg.norm(xy - o) >= 0.12 for o in others):
            yaw = float(rng.uniform(-math.pi, math.pi)) if coco != "tv" else item.yaw
            objects.append(PlacedObject("%s_%d" % (coco.replace(" ", "_"), len(objects) + 1),
                                        small, coco, item.name, xy, yaw, item.room))
            return
