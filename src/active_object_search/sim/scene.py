"""Triangle scene of a :class:`~active_object_search.sim.world.World` and ray casting
through Intel Embree (``embreex``), meshes built with ``trimesh``.

Every solid is an oriented box (:class:`BoxPrim`) that belongs to one :class:`Owner`
(a wall, a lintel, the floor, the ceiling, a piece of furniture or an object), so a ray
hit tells what was seen: the simulated vision backend reads the per-pixel owner image
of a camera frame to know which labelled things are visible, and how much of them.

:func:`cast_boxes_numpy` is a slow, independent slab-test path kept for tests that check
the Embree path against geometry worked out by hand.
"""
from __future__ import annotations

import colorsys
import dataclasses
import math
import zlib
from typing import List, Optional, Sequence, Tuple

import numpy as np
import trimesh
from embreex import rtcore_scene
from embreex.mesh_construction import TriangleMesh
from matplotlib.path import Path as MplPath

from active_object_search.sim.world import (Furniture, World, WorldObject,
                                            doorway_on_segment, wall_segments)

OWNER_KINDS = ("floor", "ceiling", "wall", "lintel", "furniture", "object")

DEFAULT_COLORS = {
    "floor": (176, 146, 108), "ceiling": (240, 240, 236), "wall": (226, 218, 196),
    "lintel": (120, 84, 52),
    "box": (196, 198, 204), "table": (150, 100, 58), "chair": (112, 74, 44),
    "shelf": (170, 130, 90),
}


@dataclasses.dataclass(frozen=True)
class Owner:
    """What a primitive belongs to. ``coco_class`` is set for objects and for furniture
    that is itself a COCO object (chair, couch, bed, tv, refrigerator ...)."""
    kind: str
    name: str
    coco_class: Optional[str]
    color: Tuple[int, int, int]


@dataclasses.dataclass(frozen=True)
class BoxPrim:
    """An oriented box: centre (x, y, z), size along its own axes, yaw about z."""
    center: np.ndarray
    size: np.ndarray
    yaw: float
    owner: int

    @property
    def z_range(self) -> Tuple[float, float]:
        return (float(self.center[2] - self.size[2] / 2.0),
                float(self.center[2] + self.size[2] / 2.0))


@dataclasses.dataclass
class Hits:
    """Result of a ray cast: distance in units of the direction vectors (inf where the
    ray hit nothing within range), owner index (-1: none), face normal (unit, facing
    whichever way the triangle does)."""
    distance: np.ndarray
    owner: np.ndarray
    normal: np.ndarray


def class_color(name: str) -> Tuple[int, int, int]:
    """A stable, saturated colour for a class name (so images are readable)."""
    hue = (zlib.crc32(name.encode("utf-8")) % 360) / 360.0
    rgb = colorsys.hsv_to_rgb(hue, 0.75, 0.9)
    return tuple(int(255 * c) for c in rgb)  # type: ignore[return-value]


def _furniture_boxes(item: Furniture, owner: int) -> List[BoxPrim]:
    """The boxes of one piece of furniture (see world.FURNITURE_KINDS)."""
    length, width, height = (float(v) for v in item.size)
    c, s = math.cos(item.yaw), math.sin(item.yaw)
    z0 = item.z_min

    def at(lx: float, ly: float, z: float, size: Sequence[float]) -> BoxPrim:
        x = item.center[0] + c * lx - s * ly
        y = item.center[1] + s * lx + c * ly
        return BoxPrim(np.array([x, y, z]), np.asarray(size, dtype=float), item.yaw, owner)

    if item.kind == "box":
        return [at(0.0, 0.0, z0 + height / 2.0, (length, width, height))]
    t, leg = item.top_thickness, item.leg_size

    def slab_on_legs(top: float) -> List[BoxPrim]:
        """A slab of thickness t whose top is at ``top`` above z0, on four corner legs."""
        return [at(0.0, 0.0, z0 + top - t / 2.0, (length, width, t))] + [
            at(sx * (length - leg) / 2.0, sy * (width - leg) / 2.0, z0 + (top - t) / 2.0,
               (leg, leg, top - t)) for sx in (-1, 1) for sy in (-1, 1)]

    if item.kind == "table":
        return slab_on_legs(height)
    if item.kind == "chair":
        seat = min(0.45, 0.55 * height)
        boxes = slab_on_legs(seat)
        back = height - seat
        boxes.append(at(-(length - leg) / 2.0, 0.0, z0 + seat + back / 2.0,
                        (leg, width, back)))
        return boxes
    if item.kind == "shelf":
        board = 0.02
        boxes = [at(-(length - board) / 2.0, 0.0, z0 + height / 2.0,
                    (board, width, height))]                       # back panel
        for sy in (-1, 1):                                          # side panels
            boxes.append(at(0.0, sy * (width - board) / 2.0, z0 + height / 2.0,
                            (length, board, height)))
        levels = max(2, int(round(height / 0.38)) + 1)
        for k in range(levels):                                     # shelf boards
            z = z0 + board / 2.0 + k * (height - board) / (levels - 1)
            boxes.append(at(0.0, 0.0, z, (length, width, board)))
        return boxes
    raise ValueError("unknown furniture kind %r" % item.kind)


def _object_box(obj: WorldObject, owner: int) -> BoxPrim:
    return BoxPrim(obj.center.copy(), obj.size.astype(float), obj.yaw, owner)


def build_primitives(world: World) -> Tuple[List[Owner], List[BoxPrim]]:
    """Owners and boxes of a world: walls (with doorway gaps and lintels), furniture,
    objects. The floor and ceiling are quads added by :class:`Scene`."""
    owners: List[Owner] = [Owner("floor", "floor", None, DEFAULT_COLORS["floor"]),
                           Owner("ceiling", "ceiling", None, DEFAULT_COLORS["ceiling"])]
    boxes: List[BoxPrim] = []
    wall_owner = len(owners)
    owners.append(Owner("wall", "walls", None, DEFAULT_COLORS["wall"]))
    lintel_owner = {}
    for door in world.doorways:
        lintel_owner[door.name] = len(owners)
        owners.append(Owner("lintel", door.name, None, DEFAULT_COLORS["lintel"]))

    for wall in wall_segments(world):
        vec = wall.end - wall.start
        length = float(np.linalg.norm(vec))
        yaw = math.atan2(vec[1], vec[0])
        cuts = []
        for door in world.doorways:
            span = doorway_on_segment(door, wall)
            if span is not None:
                cuts.append((span[0], span[1], door))
        cuts.sort(key=lambda item: item[0])
        # solid pieces between cuts, in metres along the wall; the outer ends grow by
        # half the thickness so that corners close
        pieces, pos = [], 0.0
        for t0, t1, _ in cuts:
            if t0 * length > pos:
                pieces.append((pos, t0 * length))
            pos = max(pos, t1 * length)
        if pos < length:
            pieces.append((pos, length))
        half = wall.thickness / 2.0
        for a, b in pieces:
            a_ext = a - half if a == 0.0 else a
            b_ext = b + half if b == length else b
            mid = (a_ext + b_ext) / 2.0
            center = wall.start + vec / length * mid
            boxes.append(BoxPrim(np.array([center[0], center[1], wall.height / 2.0]),
                                 np.array([b_ext - a_ext, wall.thickness, wall.height]),
                                 yaw, wall_owner))
        for t0, t1, door in cuts:
            if door.lintel_height >= wall.height:
                continue
            mid = (t0 + t1) / 2.0 * length
            center = wall.start + vec / length * mid
            h = wall.height - door.lintel_height
            boxes.append(BoxPrim(np.array([center[0], center[1], door.lintel_height + h / 2.0]),
                                 np.array([(t1 - t0) * length, wall.thickness, h]),
                                 yaw, lintel_owner[door.name]))

    for item in world.furniture:
        color = item.color or (class_color(item.coco_class) if item.coco_class
                               and item.kind == "box" else DEFAULT_COLORS[item.kind])
        idx = len(owners)
        owners.append(Owner("furniture", item.name, item.coco_class, color))
        boxes.extend(_furniture_boxes(item, idx))
    for obj in world.objects:
        idx = len(owners)
        owners.append(Owner("object", obj.name, obj.coco_class,
                            obj.color or class_color(obj.coco_class)))
        boxes.append(_object_box(obj, idx))
    return owners, boxes


def box_transform(box: BoxPrim) -> np.ndarray:
    """4x4 pose of a box's centre in the world."""
    c, s = math.cos(box.yaw), math.sin(box.yaw)
    tf = np.eye(4)
    tf[:2, :2] = [[c, -s], [s, c]]
    tf[:3, 3] = box.center
    return tf


class Scene:
    """Embree scene of a world. Build once (tens of ms), cast many times."""

    def __init__(self, world: World, ceiling: bool = True):
        self.world = world
        self.owners, self.boxes = build_primitives(world)
        vertices: List[np.ndarray] = []
        faces: List[np.ndarray] = []
        face_owner: List[np.ndarray] = []
        offset = 0
        for box in self.boxes:
            mesh = trimesh.creation.box(extents=box.size, transform=box_transform(box))
            vertices.append(np.asarray(mesh.vertices))
            faces.append(np.asarray(mesh.faces) + offset)
            face_owner.append(np.full(len(mesh.faces), box.owner, dtype=np.int32))
            offset += len(mesh.vertices)
        xmin, ymin, xmax, ymax = world.bounds(margin=1.0)
        quads = [(0.0, 0)] + ([(world.wall_height, 1)] if ceiling else [])
        for z, owner in quads:
            vertices.append(np.array([[xmin, ymin, z], [xmax, ymin, z],
                                      [xmax, ymax, z], [xmin, ymax, z]]))
            faces.append(np.array([[0, 1, 2], [0, 2, 3]]) + offset)
            face_owner.append(np.full(2, owner, dtype=np.int32))
            offset += 4
        self.vertices = np.vstack(vertices)
        self.faces = np.vstack(faces).astype(np.int32)
        self.face_owner = np.concatenate(face_owner)
        self.owner_colors = np.array([o.color for o in self.owners], dtype=np.uint8)
        self._embree = rtcore_scene.EmbreeScene()
        TriangleMesh(scene=self._embree, vertices=self.vertices.astype(np.float32),
                     indices=self.faces)

    @property
    def triangle_count(self) -> int:
        return len(self.faces)

    def owner_index(self, name: str) -> int:
        for i, owner in enumerate(self.owners):
            if owner.name == name:
                return i
        raise KeyError("no owner named %r in world %s" % (name, self.world.name))

    def cast(self, origins: np.ndarray, directions: np.ndarray,
             max_distance: Optional[float] = None) -> Hits:
        """First hits of rays ``origins + t * directions`` (t > 0, in units of the
        direction vectors; pass unit vectors for metres)."""
        o = np.ascontiguousarray(np.broadcast_to(origins, np.shape(directions)),
                                 dtype=np.float32)
        d = np.ascontiguousarray(directions, dtype=np.float32).reshape(-1, 3)
        o = o.reshape(-1, 3)
        n = len(d)
        if n == 0:
            return Hits(np.zeros(0), np.zeros(0, dtype=np.int32), np.zeros((0, 3)))
        kwargs = {}
        if max_distance is not None:
            kwargs["dists"] = np.full(n, max_distance, dtype=np.float32)
        res = self._embree.run(o, d, output=1, **kwargs)
        prim = res["primID"]
        hit = prim >= 0
        dist = np.where(hit, res["tfar"].astype(np.float64), np.inf)
        owner = np.where(hit, self.face_owner[np.maximum(prim, 0)], -1).astype(np.int32)
        normal = res["Ng"].astype(np.float64)
        norm = np.linalg.norm(normal, axis=1, keepdims=True)
        normal = np.divide(normal, norm, out=np.zeros_like(normal), where=norm > 0)
        return Hits(dist, owner, normal)


def cast_boxes_numpy(boxes: Sequence[BoxPrim], origins: np.ndarray,
                     directions: np.ndarray) -> np.ndarray:
    """Distance to the first box along each ray by the slab test (inf: no hit). Slow,
    independent of Embree and trimesh; for tests only."""
    o = np.broadcast_to(np.asarray(origins, dtype=float), np.shape(directions)).reshape(-1, 3)
    d = np.asarray(directions, dtype=float).reshape(-1, 3)
    best = np.full(len(d), np.inf)
    for box in boxes:
        c, s = math.cos(box.yaw), math.sin(box.yaw)
        rot_t = np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])
        lo_ = (o - box.center) @ rot_t.T
        ld = d @ rot_t.T
        half = box.size / 2.0
        with np.errstate(divide="ignore", invalid="ignore"):
            t1 = (-half - lo_) / ld
            t2 = (half - lo_) / ld
        tmin = np.where(ld == 0, np.where(np.abs(lo_) <= half, -np.inf, np.inf),
                        np.minimum(t1, t2))
        tmax = np.where(ld == 0, np.where(np.abs(lo_) <= half, np.inf, -np.inf),
                        np.maximum(t1, t2))
        near = tmin.max(axis=1)
        far = tmax.min(axis=1)
        ok = (far >= near) & (far > 0)
        t = np.where(near > 0, near, far)
        best = np.where(ok & (t < best), t, best)
    return best


# ------------------------------------------------------------------ 2D rasters
def grid_spec(world: World, resolution: float, margin: float = 0.5
              ) -> Tuple[np.ndarray, int, int]:
    """Origin (x, y) and size (width, height in cells) of a grid covering the world."""
    xmin, ymin, xmax, ymax = world.bounds(margin=margin)
    width = int(math.ceil((xmax - xmin) / resolution))
    height = int(math.ceil((ymax - ymin) / resolution))
    return np.array([xmin, ymin]), width, height


def footprint_grid(boxes: Sequence[BoxPrim], z_lo: float, z_hi: float,
                   origin: np.ndarray, width: int, height: int, resolution: float,
                   grow: float = 0.0) -> np.ndarray:
    """Bool (height, width) grid: cells whose centre lies in the footprint, grown by
    ``grow`` on each side, of a box that overlaps the height band [z_lo, z_hi] (a slice
    when z_lo == z_hi). ``grow`` = half a cell marks every cell a box reaches into."""
    grid = np.zeros((height, width), dtype=bool)
    for box in boxes:
        b0, b1 = box.z_range
        if b1 < z_lo or b0 > z_hi:
            continue
        c, s = math.cos(box.yaw), math.sin(box.yaw)
        hx, hy = box.size[0] / 2.0 + grow, box.size[1] / 2.0 + grow
        ext_x = abs(c) * hx + abs(s) * hy
        ext_y = abs(s) * hx + abs(c) * hy
        i0 = max(0, int(math.floor((box.center[0] - ext_x - origin[0]) / resolution)))
        i1 = min(width, int(math.ceil((box.center[0] + ext_x - origin[0]) / resolution)) + 1)
        j0 = max(0, int(math.floor((box.center[1] - ext_y - origin[1]) / resolution)))
        j1 = min(height, int(math.ceil((box.center[1] + ext_y - origin[1]) / resolution)) + 1)
        if i1 <= i0 or j1 <= j0:
            continue
        xs = origin[0] + (np.arange(i0, i1) + 0.5) * resolution - box.center[0]
        ys = origin[1] + (np.arange(j0, j1) + 0.5) * resolution - box.center[1]
        gx, gy = np.meshgrid(xs, ys)
        lx = c * gx + s * gy
        ly = -s * gx + c * gy
        grid[j0:j1, i0:i1] |= (np.abs(lx) <= hx) & (np.abs(ly) <= hy)
    return grid


def inside_rooms_grid(world: World, origin: np.ndarray, width: int, height: int,
                      resolution: float) -> np.ndarray:
    """Bool (height, width) grid of cell centres inside a room polygon or a doorway gap."""
    xs = origin[0] + (np.arange(width) + 0.5) * resolution
    ys = origin[1] + (np.arange(height) + 0.5) * resolution
    gx, gy = np.meshgrid(xs, ys)
    pts = np.column_stack([gx.ravel(), gy.ravel()])
    inside = np.zeros(len(pts), dtype=bool)
    for room in world.rooms:
        inside |= MplPath(room.polygon).contains_points(pts)
    for door in world.doorways:
        c, s = math.cos(door.yaw), math.sin(door.yaw)
        rel = pts - door.center
        along = c * rel[:, 0] + s * rel[:, 1]
        across = -s * rel[:, 0] + c * rel[:, 1]
        inside |= (np.abs(along) <= door.width / 2.0) & \
                  (np.abs(across) <= world.wall_thickness)
    return inside.reshape(height, width)


def ground_truth_map(world: World, boxes: Sequence[BoxPrim], resolution: float = 0.05,
                     slice_height: float = 0.15,
                     band: Optional[Tuple[float, float]] = None
                     ) -> Tuple[np.ndarray, np.ndarray]:
    """Ternary navigation map: 100 where an obstacle cuts the plane z = slice_height
    (the LIDAR's view; with ``band`` = (z_lo, z_hi): every obstacle overlapping that
    height band, i.e. the robot's footprint view with table tops), 0 free inside rooms
    and doorway gaps, -1 unknown outside; row 0 is the lowest y (OccupancyGrid order).
    Returns (int8 grid, origin xy)."""
    origin, width, height = grid_spec(world, resolution)
    z_lo, z_hi = band if band is not None else (slice_height, slice_height)
    # a cell is occupied when an obstacle reaches into it (so a 5 mm gap between a
    # cabinet and the wall does not show as a free cell)
    occupied = footprint_grid(boxes, z_lo, z_hi, origin, width, height, resolution,
                              grow=resolution / 2.0 - 1e-9)
    inside = inside_rooms_grid(world, origin, width, height, resolution)
    grid = np.full((height, width), -1, dtype=np.int8)
    grid[inside] = 0
    grid[occupied] = 100
    return grid, origin
