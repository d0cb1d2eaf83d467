"""The simulator's world model and its YAML loader (schema: docs/world_format.md).

A world is a set of rooms (2D polygons with room-type areas), walls generated along the
room outlines (plus optional extra wall segments) with doorway gaps and lintels, furniture
as oriented boxes of a few kinds, small labelled objects of a COCO class, named start
poses and named search settings. Everything is in metres and degrees in the file and in
metres and radians here; the world frame is the frame of the file's coordinates.

This module is ROS-free; :mod:`active_object_search.sim.scene` turns a :class:`World`
into triangles for ray casting.
"""
from __future__ import annotations

import dataclasses
import math
import os
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple

import numpy as np
import yaml
from matplotlib.path import Path as MplPath

from active_object_search import data_path
from active_object_search.core import vocab
from active_object_search.core.geometry import point_segment_distances

#: Furniture kinds and how they are built (see scene.py): a solid box, a top slab on
#: four legs (tables, desks: the LIDAR at 0.15 m sees only the legs), a chair (seat on
#: legs plus a backrest), open shelves (side boards and shelf boards).
FURNITURE_KINDS = ("box", "table", "chair", "shelf")

#: [m] largest coordinate (and length) a world file may give. A building fits (the
#: ground-truth grid of the 400 m square is 8000 x 8000 cells at 0.05 m); a bigger value
#: is a typo or a unit mix-up (millimetres) whose grid would not fit in memory, and 1e308
#: overflowed the grid's extent. Checked at load, naming the field.
MAX_COORDINATE_M = 200.0


class WorldFormatError(ValueError):
    """A world file that does not follow docs/world_format.md; the message names the
    offending field (``rooms[2].polygon``) and what is wrong with it."""


@dataclasses.dataclass(frozen=True)
class Area:
    """A room-type area inside a room (room type ids index data/places205_indoor.txt)."""
    room_type: str
    room_type_id: int
    polygon: np.ndarray  # (N, 2)


@dataclasses.dataclass(frozen=True)
class Room:
    name: str
    room_type: str        # the room's type where no area says otherwise
    room_type_id: int
    polygon: np.ndarray   # (N, 2), counter-clockwise after loading
    areas: Tuple[Area, ...]

    @property
    def area_m2(self) -> float:
        return abs(polygon_area(self.polygon))


@dataclasses.dataclass(frozen=True)
class Wall:
    """A wall segment from ``start`` to ``end`` (before doorway gaps are cut)."""
    start: np.ndarray
    end: np.ndarray
    thickness: float
    height: float


@dataclasses.dataclass(frozen=True)
class Doorway:
    """A gap of ``width`` in every wall passing through ``center``, with a lintel from
    ``lintel_height`` up to the wall height. ``yaw`` is the direction of the wall the
    doorway lies in (the passing direction is ``yaw + pi/2``)."""
    name: str
    rooms: Tuple[str, str]
    center: np.ndarray
    width: float
    lintel_height: float
    yaw: float


@dataclasses.dataclass(frozen=True)
class Furniture:
    """An oriented box on the floor (``z_min`` > 0 for wall-mounted things, e.g. a TV)."""
    name: str
    kind: str
    center: np.ndarray    # (2,)
    size: np.ndarray      # (3,) length along yaw, width, height
    yaw: float
    z_min: float
    coco_class: Optional[str]   # official COCO name when the furniture is a COCO object
    color: Optional[Tuple[int, int, int]]
    top_thickness: float
    leg_size: float

    @property
    def top(self) -> float:
        return self.z_min + float(self.size[2])


@dataclasses.dataclass(frozen=True)
class WorldObject:
    """A small labelled box; ``position`` is the centre of its bottom face."""
    name: str
    coco_class: str       # official COCO name (data/coco_classes.txt)
    position: np.ndarray  # (3,)
    size: np.ndarray      # (3,)
    yaw: float
    room: Optional[str]
    color: Optional[Tuple[int, int, int]]

    @property
    def center(self) -> np.ndarray:
        return self.position + np.array([0.0, 0.0, float(self.size[2]) / 2.0])


@dataclasses.dataclass(frozen=True)
class StartPose:
    name: str
    x: float
    y: float
    yaw: float


@dataclasses.dataclass(frozen=True)
class SearchSetting:
    """A named search: the searched class, the start pose and the placed target object."""
    name: str
    object_class: str
    start: str
    target: str
    likely: Tuple[str, ...]


@dataclasses.dataclass(frozen=True)
class World:
    name: str
    description: str
    source: str
    wall_height: float
    wall_thickness: float
    rooms: Tuple[Room, ...]
    walls: Tuple[Wall, ...]
    doorways: Tuple[Doorway, ...]
    furniture: Tuple[Furniture, ...]
    objects: Tuple[WorldObject, ...]
    start_poses: Dict[str, StartPose]
    settings: Dict[str, SearchSetting]

    # ---------------------------------------------------------------- queries
    def room(self, name: str) -> Room:
        for room in self.rooms:
            if room.name == name:
                return room
        raise KeyError("world %s has no room %r (rooms: %s)"
                       % (self.name, name, ", ".join(r.name for r in self.rooms)))

    def start(self, name: str) -> StartPose:
        try:
            return self.start_poses[str(name)]
        except KeyError:
            raise KeyError("world %s has no start pose %r (start poses: %s)"
                           % (self.name, name, ", ".join(self.start_poses))) from None

    def room_index_at(self, points: np.ndarray) -> np.ndarray:
        """Index into ``rooms`` of the room containing each (x, y) point, -1 outside all
        rooms; a point in a doorway gap counts for the first room listing it."""
        pts = np.atleast_2d(np.asarray(points, dtype=float))
        out = np.full(len(pts), -1, dtype=int)
        for i, room in enumerate(self.rooms):
            inside = MplPath(room.polygon).contains_points(pts)
            out[(out < 0) & inside] = i
        return out

    def room_at(self, x: float, y: float) -> Optional[Room]:
        idx = int(self.room_index_at(np.array([[x, y]]))[0])
        return self.rooms[idx] if idx >= 0 else None

    def room_type_at(self, points: np.ndarray) -> np.ndarray:
        """Room type id at each (x, y) point (area type, else the room's type), -1
        outside all rooms."""
        pts = np.atleast_2d(np.asarray(points, dtype=float))
        rooms = self.room_index_at(pts)
        out = np.full(len(pts), -1, dtype=int)
        for i, room in enumerate(self.rooms):
            sel = rooms == i
            if not sel.any():
                continue
            types = np.full(int(sel.sum()), room.room_type_id, dtype=int)
            assigned = np.zeros(len(types), dtype=bool)
            for area in room.areas:
                inside = MplPath(area.polygon).contains_points(pts[sel]) & ~assigned
                types[inside] = area.room_type_id
                assigned |= inside
            out[sel] = types
        return out

    def bounds(self, margin: float = 0.0) -> Tuple[float, float, float, float]:
        """(xmin, ymin, xmax, ymax) of all rooms and walls, grown by ``margin``."""
        pts = [r.polygon for r in self.rooms]
        pts += [np.vstack([w.start, w.end]) for w in self.walls]
        allp = np.vstack(pts)
        half = self.wall_thickness / 2.0 + margin
        return (float(allp[:, 0].min() - half), float(allp[:, 1].min() - half),
                float(allp[:, 0].max() + half), float(allp[:, 1].max() + half))

    def furniture_named(self, name: str) -> Furniture:
        for item in self.furniture:
            if item.name == name:
                return item
        raise KeyError("world %s has no furniture %r" % (self.name, name))

    def object_named(self, name: str) -> WorldObject:
        for item in self.objects:
            if item.name == name:
                return item
        raise KeyError("world %s has no object %r" % (self.name, name))

    def labelled(self) -> List[Tuple[str, str, np.ndarray, np.ndarray, float]]:
        """Every COCO-labelled thing (objects and furniture with a class) as
        (name, coco_class, centre xyz, size xyz, yaw)."""
        out = []
        for obj in self.objects:
            out.append((obj.name, obj.coco_class, obj.center, obj.size, obj.yaw))
        for item in self.furniture:
            if item.coco_class:
                c = np.array([item.center[0], item.center[1],
                              item.z_min + item.size[2] / 2.0])
                out.append((item.name, item.coco_class, c, item.size, item.yaw))
        return out


# ------------------------------------------------------------------ geometry helpers
def polygon_area(poly: np.ndarray) -> float:
    """Signed area (shoelace formula), positive for counter-clockwise."""
    x, y = poly[:, 0], poly[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))


def _point_segment_distance(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> Tuple[float, float]:
    """Distance of ``p`` to segment ab and the parameter t in [0, 1] of the closest point."""
    dist, t = point_segment_distances(p, a, b)
    return float(dist[0, 0]), float(t[0, 0])


def wall_segments(world: World) -> List[Wall]:
    """Walls along every room outline edge plus the file's extra walls (duplicated edges
    of neighbouring rooms are kept: they coincide and do no harm to ray casting)."""
    walls: List[Wall] = []
    for room in world.rooms:
        poly = room.polygon
        for i in range(len(poly)):
            walls.append(Wall(poly[i].copy(), poly[(i + 1) % len(poly)].copy(),
                              world.wall_thickness, world.wall_height))
    walls.extend(world.walls)
    return walls


def doorway_on_segment(door: Doorway, wall: Wall, tol: float = 0.02) -> Optional[Tuple[float, float]]:
    """The (t0, t1) span of ``wall`` that ``door`` cuts, or None when it is not on it."""
    dist, t = _point_segment_distance(door.center, wall.start, wall.end)
    if dist > max(tol, wall.thickness / 2.0):
        return None
    direction = wall.end - wall.start
    length = float(np.linalg.norm(direction))
    if length == 0.0:
        return None
    # the door must run along the wall, not across it
    if abs(math.sin(math.atan2(direction[1], direction[0]) - door.yaw)) > 0.1:
        return None
    half = door.width / 2.0 / length
    return max(0.0, t - half), min(1.0, t + half)


# ------------------------------------------------------------------ loading
class _Reader:
    """Field access with error messages that name the field path."""

    def __init__(self, source: str):
        self.source = source

    def fail(self, path: str, problem: str) -> "WorldFormatError":
        return WorldFormatError("%s: %s: %s" % (self.source, path, problem))

    def mapping(self, value: Any, path: str) -> Mapping[str, Any]:
        if not isinstance(value, Mapping):
            raise self.fail(path, "expected a mapping, got %s" % type(value).__name__)
        return value

    def check_keys(self, value: Mapping[str, Any], path: str, required: Sequence[str],
                   optional: Sequence[str]) -> None:
        missing = [k for k in required if k not in value]
        if missing:
            raise self.fail(path, "missing field(s) %s" % ", ".join(missing))
        unknown = sorted(set(value) - set(required) - set(optional), key=repr)  # 0 and ''
        if unknown:
            raise self.fail(path, "unknown field(s) %s; known: %s" % (
                ", ".join(map(str, unknown)), ", ".join(list(required) + list(optional))))

    def number(self, value: Any, path: str, lo: Optional[float] = None,
               hi: Optional[float] = None, positive: bool = False,
               metres: bool = False) -> float:
        """A finite number in [lo, hi]; ``metres``: also within +-MAX_COORDINATE_M."""
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise self.fail(path, "expected a number, got %r" % (value,))
        try:
            v = float(value)
        except OverflowError:          # an integer beyond the float range (10 ** 400)
            v = math.inf
        if not math.isfinite(v):
            raise self.fail(path, "expected a finite number, got %r" % (value,))
        if metres and abs(v) > MAX_COORDINATE_M:
            raise self.fail(path, "expected a length or coordinate within +-%g m, got %r"
                            % (MAX_COORDINATE_M, value))
        if positive and v <= 0.0:
            raise self.fail(path, "expected a number > 0, got %r" % (value,))
        if lo is not None and v < lo:
            raise self.fail(path, "expected a number >= %g, got %r" % (lo, value))
        if hi is not None and v > hi:
            raise self.fail(path, "expected a number <= %g, got %r" % (hi, value))
        return v

    def string(self, value: Any, path: str) -> str:
        if isinstance(value, bool) or not isinstance(value, (str, int)):
            raise self.fail(path, "expected a string, got %r" % (value,))
        text = str(value).strip()
        if not text:
            raise self.fail(path, "expected a non-empty string")
        try:
            text.encode("utf-8")   # a lone surrogate ("\udc80" in YAML) cannot be written
        except UnicodeEncodeError:
            raise self.fail(path, "expected text, got %r (not encodable as UTF-8)"
                            % (value,)) from None
        return text

    def vector(self, value: Any, path: str, n: int, positive: bool = False,
               metres: bool = True) -> np.ndarray:
        """``n`` numbers; ``metres`` (default): each one a bounded coordinate or length."""
        if not isinstance(value, (list, tuple)) or len(value) != n:
            raise self.fail(path, "expected a list of %d numbers, got %r" % (n, value))
        return np.array([self.number(v, "%s[%d]" % (path, i), positive=positive,
                                     metres=metres)
                         for i, v in enumerate(value)])

    def polygon(self, value: Any, path: str) -> np.ndarray:
        if not isinstance(value, (list, tuple)) or len(value) < 3:
            raise self.fail(path, "expected a list of at least 3 [x, y] points, got %r"
                            % (value,))
        poly = np.array([self.vector(p, "%s[%d]" % (path, i), 2)
                         for i, p in enumerate(value)])
        area = polygon_area(poly)
        if abs(area) < 1e-6:
            raise self.fail(path, "polygon has zero area")
        return poly if area > 0 else poly[::-1].copy()

    def color(self, value: Any, path: str) -> Optional[Tuple[int, int, int]]:
        if value is None:
            return None
        vec = self.vector(value, path, 3, metres=False)
        if (vec < 0).any() or (vec > 255).any():
            raise self.fail(path, "expected three values 0..255, got %r" % (value,))
        return (int(vec[0]), int(vec[1]), int(vec[2]))

    def listing(self, value: Any, path: str) -> List[Any]:
        if value is None:
            return []
        if not isinstance(value, list):
            raise self.fail(path, "expected a list, got %s" % type(value).__name__)
        return value


def _room_type(reader: _Reader, value: Any, path: str) -> Tuple[str, int]:
    name = reader.string(value, path)
    try:
        rid = vocab.room_types().room_id(name)
    except vocab.UnknownNameError as err:
        raise reader.fail(path, str(err)) from None
    return vocab.room_types().name(rid), rid


def _coco_class(reader: _Reader, value: Any, path: str) -> str:
    name = reader.string(value, path)
    try:
        return vocab.objects().lookup(name).name
    except vocab.UnknownNameError as err:
        raise reader.fail(path, str(err)) from None


def _unique(reader: _Reader, names: Sequence[str], path: str) -> None:
    seen = set()
    for i, n in enumerate(names):
        if n in seen:
            raise reader.fail("%s[%d].name" % (path, i), "duplicate name %r" % n)
        seen.add(n)


#: default sizes (length, width, height in m) of objects whose file entry gives none
DEFAULT_OBJECT_SIZES: Dict[str, Tuple[float, float, float]] = {
    "remote": (0.18, 0.05, 0.03), "mouse": (0.11, 0.06, 0.04), "knife": (0.22, 0.03, 0.02),
    "spoon": (0.17, 0.04, 0.02), "fork": (0.19, 0.03, 0.02), "cup": (0.08, 0.08, 0.10),
    "bottle": (0.08, 0.08, 0.30), "wine glass": (0.07, 0.07, 0.20),
    "bowl": (0.16, 0.16, 0.07), "book": (0.22, 0.16, 0.04), "laptop": (0.34, 0.24, 0.22),
    "keyboard": (0.44, 0.14, 0.03), "cell phone": (0.15, 0.07, 0.01),
    "potted plant": (0.30, 0.30, 0.50), "vase": (0.12, 0.12, 0.25),
    "clock": (0.30, 0.05, 0.30), "microwave": (0.48, 0.36, 0.28),
    "toaster": (0.28, 0.18, 0.20), "scissors": (0.18, 0.07, 0.01),
    "teddy bear": (0.25, 0.20, 0.35), "backpack": (0.32, 0.20, 0.45),
    "handbag": (0.35, 0.15, 0.28), "umbrella": (0.08, 0.08, 0.90),
    "suitcase": (0.45, 0.25, 0.65), "toothbrush": (0.18, 0.02, 0.02),
    "hair drier": (0.22, 0.08, 0.20), "apple": (0.08, 0.08, 0.08),
    "banana": (0.20, 0.05, 0.04), "orange": (0.08, 0.08, 0.08),
    "sports ball": (0.22, 0.22, 0.22), "tv": (1.00, 0.08, 0.60),
    "tie": (0.40, 0.08, 0.01), "cake": (0.25, 0.25, 0.10), "pizza": (0.30, 0.30, 0.03),
    "sandwich": (0.12, 0.10, 0.05), "donut": (0.10, 0.10, 0.04),
    "carrot": (0.18, 0.03, 0.03), "broccoli": (0.15, 0.15, 0.15),
    "hot dog": (0.18, 0.06, 0.05), "tennis racket": (0.68, 0.27, 0.03),
    "frisbee": (0.27, 0.27, 0.03), "cat": (0.45, 0.20, 0.30), "dog": (0.70, 0.30, 0.55),
}
DEFAULT_OBJECT_SIZE = (0.15, 0.15, 0.15)


def world_from_dict(data: Any, source: str = "<world>") -> World:
    """Build and validate a :class:`World` from the parsed YAML of a world file."""
    r = _Reader(source)
    top = r.mapping(data, "world")
    r.check_keys(top, "world", ["name", "rooms"],
                 ["description", "wall_height", "wall_thickness", "lintel_height",
                  "walls", "doorways", "furniture", "objects", "start_poses", "settings"])
    name = r.string(top["name"], "name")
    wall_height = r.number(top.get("wall_height", 2.5), "wall_height", lo=0.5, hi=10.0)
    wall_thickness = r.number(top.get("wall_thickness", 0.12), "wall_thickness",
                              lo=0.01, hi=1.0)
    lintel_default = r.number(top.get("lintel_height", 2.0), "lintel_height",
                              lo=0.5, hi=wall_height)

    rooms: List[Room] = []
    room_list = r.listing(top["rooms"], "rooms")
    if not room_list:
        raise r.fail("rooms", "a world needs at least one room")
    for i, entry in enumerate(room_list):
        p = "rooms[%d]" % i
        e = r.mapping(entry, p)
        r.check_keys(e, p, ["name", "room_type", "polygon"], ["areas"])
        rtype, rid = _room_type(r, e["room_type"], p + ".room_type")
        poly = r.polygon(e["polygon"], p + ".polygon")
        areas = []
        for j, aentry in enumerate(r.listing(e.get("areas"), p + ".areas")):
            ap = "%s.areas[%d]" % (p, j)
            a = r.mapping(aentry, ap)
            r.check_keys(a, ap, ["room_type", "polygon"], [])
            atype, aid = _room_type(r, a["room_type"], ap + ".room_type")
            apoly = r.polygon(a["polygon"], ap + ".polygon")
            if not MplPath(poly).contains_points(apoly.mean(axis=0, keepdims=True))[0]:
                raise r.fail(ap + ".polygon", "area centre lies outside room %s"
                             % e["name"])
            areas.append(Area(atype, aid, apoly))
        rooms.append(Room(r.string(e["name"], p + ".name"), rtype, rid, poly, tuple(areas)))
    _unique(r, [x.name for x in rooms], "rooms")
    room_names = {x.name for x in rooms}

    walls = []
    for i, entry in enumerate(r.listing(top.get("walls"), "walls")):
        p = "walls[%d]" % i
        e = r.mapping(entry, p)
        r.check_keys(e, p, ["from", "to"], ["thickness", "height"])
        a, b = r.vector(e["from"], p + ".from", 2), r.vector(e["to"], p + ".to", 2)
        if np.linalg.norm(b - a) < 1e-6:
            raise r.fail(p, "wall has zero length")
        walls.append(Wall(a, b, r.number(e.get("thickness", wall_thickness),
                                         p + ".thickness", positive=True, metres=True),
                          r.number(e.get("height", wall_height), p + ".height",
                                   positive=True, metres=True)))

    partial = World(name, "", source, wall_height, wall_thickness, tuple(rooms),
                    tuple(walls), (), (), (), {}, {})
    all_walls = wall_segments(partial)

    doorways = []
    for i, entry in enumerate(r.listing(top.get("doorways"), "doorways")):
        p = "doorways[%d]" % i
        e = r.mapping(entry, p)
        r.check_keys(e, p, ["name", "rooms", "center", "width"], ["lintel_height"])
        dname = r.string(e["name"], p + ".name")
        pair = e["rooms"]
        if not isinstance(pair, list) or len(pair) != 2:
            raise r.fail(p + ".rooms", "expected a list of two room names, got %r" % (pair,))
        for j, rn in enumerate(pair):
            # (a list or mapping is no name, and unhashable)
            if not isinstance(rn, (str, int)) or rn not in room_names:
                raise r.fail("%s.rooms[%d]" % (p, j), "unknown room %r (rooms: %s)"
                             % (rn, ", ".join(sorted(room_names))))
        width = r.number(e["width"], p + ".width", lo=0.3, hi=3.0)
        center = r.vector(e["center"], p + ".center", 2)
        lintel = r.number(e.get("lintel_height", lintel_default), p + ".lintel_height",
                          lo=0.5, hi=wall_height)
        # the doorway's direction is that of the nearest wall through its centre
        best = None
        for w in all_walls:
            dist, _ = _point_segment_distance(center, w.start, w.end)
            if dist <= w.thickness / 2.0 + 0.02 and (best is None or dist < best[0]):
                best = (dist, w)
        if best is None:
            raise r.fail(p + ".center", "doorway centre %s lies on no wall (a doorway "
                         "must be placed on a room outline edge or an extra wall)"
                         % center.tolist())
        d = best[1].end - best[1].start
        yaw = math.atan2(d[1], d[0])
        doorways.append(Doorway(dname, (str(pair[0]), str(pair[1])), center, width,
                                lintel, yaw))
    _unique(r, [d.name for d in doorways], "doorways")

    furniture = []
    for i, entry in enumerate(r.listing(top.get("furniture"), "furniture")):
        p = "furniture[%d]" % i
        e = r.mapping(entry, p)
        r.check_keys(e, p, ["name", "kind", "center", "size"],
                     ["yaw", "z", "class", "color", "top_thickness", "leg_size"])
        kind = r.string(e["kind"], p + ".kind")
        if kind not in FURNITURE_KINDS:
            raise r.fail(p + ".kind", "unknown kind %r; valid kinds: %s"
                         % (kind, ", ".join(FURNITURE_KINDS)))
        size = r.vector(e["size"], p + ".size", 3, positive=True)
        top_t = r.number(e.get("top_thickness", 0.04), p + ".top_thickness", positive=True,
                         metres=True)
        leg = r.number(e.get("leg_size", 0.05), p + ".leg_size", positive=True,
                       metres=True)
        if kind in ("table", "chair") and (top_t >= size[2] or 2 * leg >= min(size[:2])):
            raise r.fail(p + ".size", "%s of size %s cannot hold a %.2f m top on %.2f m "
                         "legs" % (kind, size.tolist(), top_t, leg))
        cls = _coco_class(r, e["class"], p + ".class") if "class" in e else None
        furniture.append(Furniture(
            r.string(e["name"], p + ".name"), kind, r.vector(e["center"], p + ".center", 2),
            size, math.radians(r.number(e.get("yaw", 0.0), p + ".yaw")),
            r.number(e.get("z", 0.0), p + ".z", lo=0.0, metres=True), cls,
            r.color(e.get("color"), p + ".color"), top_t, leg))
    _unique(r, [f.name for f in furniture], "furniture")
    by_furniture = {f.name: f for f in furniture}

    objects = []
    for i, entry in enumerate(r.listing(top.get("objects"), "objects")):
        p = "objects[%d]" % i
        e = r.mapping(entry, p)
        r.check_keys(e, p, ["name", "class", "position"], ["size", "yaw", "on_top_of", "color"])
        cls = _coco_class(r, e["class"], p + ".class")
        size = (r.vector(e["size"], p + ".size", 3, positive=True) if "size" in e
                else np.array(DEFAULT_OBJECT_SIZES.get(cls, DEFAULT_OBJECT_SIZE)))
        pos_raw = e["position"]
        if "on_top_of" in e:
            support_name = r.string(e["on_top_of"], p + ".on_top_of")
            if support_name not in by_furniture:
                raise r.fail(p + ".on_top_of", "unknown furniture %r" % support_name)
            support = by_furniture[support_name]
            xy = r.vector(pos_raw, p + ".position", 2)
            # a point of the support's footprint: rotate into its frame
            c, s = math.cos(support.yaw), math.sin(support.yaw)
            local = np.array([[c, s], [-s, c]]) @ (xy - support.center)
            if (np.abs(local) > support.size[:2] / 2.0 + 1e-6).any():
                raise r.fail(p + ".position", "%s lies outside the top of %s"
                             % (xy.tolist(), support_name))
            position = np.array([xy[0], xy[1], support.top])
        else:
            position = r.vector(pos_raw, p + ".position", 3)
        room_idx = int(partial.room_index_at(position[None, :2])[0])
        objects.append(WorldObject(
            r.string(e["name"], p + ".name"), cls, position, size,
            math.radians(r.number(e.get("yaw", 0.0), p + ".yaw")),
            rooms[room_idx].name if room_idx >= 0 else None,
            r.color(e.get("color"), p + ".color")))
    _unique(r, [o.name for o in objects], "objects")

    starts: Dict[str, StartPose] = {}
    smap = r.mapping(top.get("start_poses") or {}, "start_poses")
    for key, value in smap.items():
        p = "start_poses.%s" % key
        vec = r.vector(value, p, 3, metres=False)   # x, y [m], yaw [deg]
        for j in range(2):
            r.number(vec[j], "%s[%d]" % (p, j), metres=True)
        if partial.room_index_at(vec[None, :2])[0] < 0:
            raise r.fail(p, "start pose %s lies outside every room" % vec[:2].tolist())
        starts[str(key)] = StartPose(str(key), float(vec[0]), float(vec[1]),
                                     math.radians(vec[2]))

    settings: Dict[str, SearchSetting] = {}
    object_names = {o.name: o for o in objects}
    for key, value in r.mapping(top.get("settings") or {}, "settings").items():
        p = "settings.%s" % key
        e = r.mapping(value, p)
        r.check_keys(e, p, ["object", "start", "target"], ["likely"])
        cls = _coco_class(r, e["object"], p + ".object")
        start = r.string(e["start"], p + ".start")
        if start not in starts:
            raise r.fail(p + ".start", "unknown start pose %r (start poses: %s)"
                         % (start, ", ".join(starts)))
        target = r.string(e["target"], p + ".target")
        if target not in object_names:
            raise r.fail(p + ".target", "unknown object %r" % target)
        if object_names[target].coco_class != cls:
            raise r.fail(p + ".target", "object %r is a %s, not a %s"
                         % (target, object_names[target].coco_class, cls))
        likely = tuple(_room_type(r, x, "%s.likely[%d]" % (p, j))[0]
                       for j, x in enumerate(r.listing(e.get("likely"), p + ".likely")))
        settings[str(key)] = SearchSetting(str(key), cls, start, target, likely)

    return World(name, str(top.get("description", "")), source, wall_height,
                 wall_thickness, tuple(rooms), tuple(walls), tuple(doorways),
                 tuple(furniture), tuple(objects), starts, settings)


BUILTIN_WORLDS = ("home", "lab", "institute")


def world_file(name_or_path: str) -> str:
    """The file of a built-in world name (``home``) or the given path itself."""
    if os.path.sep in name_or_path or name_or_path.endswith((".yaml", ".yml")):
        return os.path.abspath(os.path.expanduser(name_or_path))
    path = data_path("worlds", name_or_path + ".yaml")
    if not os.path.isfile(path):
        raise WorldFormatError("unknown world %r: neither a built-in world (%s) nor a "
                               "path to a .yaml file" % (name_or_path,
                                                         ", ".join(BUILTIN_WORLDS)))
    return path


def load_world(name_or_path: str) -> World:
    """Load a built-in world by name or a world file by path."""
    path = world_file(name_or_path)
    try:
        with open(path, encoding="utf-8") as handle:
            data = yaml.safe_load(handle)
    except OSError as err:
        raise WorldFormatError("cannot read world file %s: %s" % (path, err)) from err
    except yaml.YAMLError as err:
        raise WorldFormatError("world file %s is not valid YAML: %s" % (path, err)) from err
    except UnicodeDecodeError as err:
        raise WorldFormatError("world file %s is not UTF-8 text: %s" % (path, err)) from err
    return world_from_dict(data, path)
