"""Rooms and doorways of an R2V plan, rebuilt on a metric raster.

1. Walls and doors are drawn as lines (``raster_wall`` thick) on a raster of
   ``RASTER_CELL`` metres; doors are drawn too, so every doorway is closed and each room
   is one 4-connected free region (scipy.ndimage.label). Regions touching the raster
   border are outside.
2. A label box names the region containing its centre (R2V marks rooms that way); a
   region with two labels becomes one room with two areas (split between the label
   centres). Regions without a label are not rooms.
3. Every wall cell goes to its nearest region (scipy.ndimage.distance_transform_edt), so
   neighbouring rooms meet on the wall centre line and share their outline there; the
   outline is the OpenCV contour of the region, simplified with cv2.approxPolyDP.
4. A door segment joins the two rooms found on either side of its middle; the doorway's
   centre is snapped between the two outlines, so the loader cuts the gap in both walls.
5. Rooms that no door path reaches from the largest group make the plan skipped, and so
   does a labelled room whose region leaks to the outside (its walls do not close).
"""
from __future__ import annotations

import dataclasses
import math
from typing import Dict, List, Optional, Tuple

import cv2
import numpy as np
from matplotlib.path import Path as MplPath
from scipy import ndimage
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from active_object_search.core.geometry import point_segment_distances
from active_object_search.sim.importer.labels import LabelMap
from active_object_search.sim.importer.options import ImportOptions
from active_object_search.sim.importer.r2v import Plan
from active_object_search.sim.world import polygon_area

#: raster cell of the room reconstruction (m); 2.5 cm is about one R2V pixel
RASTER_CELL = 0.025
#: R2V door types whose median length calibrates the scale (hinged doors: the short
#: types; types 3, 6 and 10 are about twice as long: sliding doors and windows)
HINGED_DOOR_TYPES = (1, 2)
#: room types that may lack a door in the plan: R2V draws many built-in cupboards as a
#: labelled closet without a door segment; such a closet is dropped, not the plan
DOORLESS_OK = ("closet",)
_PAD = 8  # raster cells of outside around the plan
#: a plan wider or deeper than this (m, after scaling) is refused before its raster is
#: allocated: a stray coordinate or a wrong scale, not a home (the 640 shared plans are
#: at most 47 m)
MAX_PLAN_EXTENT = 100.0


class PlanSkipped(Exception):
    """A plan that cannot become a world; ``reason`` is a short code for the summary."""

    def __init__(self, reason: str, detail: str):
        super().__init__("%s: %s" % (reason, detail))
        self.reason = reason
        self.detail = detail


@dataclasses.dataclass
class RoomShape:
    name: str
    room_type: str
    polygon: np.ndarray                      # (N, 2) m, counter-clockwise
    areas: List[Tuple[str, np.ndarray]]      # (room type, polygon) when two labels
    labels: List[str]                        # R2V labels inside
    area_m2: float


@dataclasses.dataclass
class DoorwayShape:
    name: str
    rooms: Tuple[str, str]
    center: np.ndarray   # (2,) m
    width: float
    yaw: float           # direction of the wall


@dataclasses.dataclass
class FixtureShape:
    category: str
    room: str
    center: np.ndarray   # (2,) m
    size: np.ndarray     # (2,) m along x, along y (axis-aligned in the plan)


@dataclasses.dataclass
class Layout:
    name: str
    scale: float                       # m per plan pixel
    rooms: List[RoomShape]
    doorways: List[DoorwayShape]
    fixtures: List[FixtureShape]
    notes: List[str]                   # what was dropped and why
    door_widths: List[float]           # scaled hinged interior door widths (m)


# ------------------------------------------------------------------ scale
def plan_scale(plan: Plan, opts: ImportOptions) -> float:
    """Metres per pixel: fixed, or the one making the median hinged door door_width."""
    if opts.scale_mode == "fixed":
        return opts.scale_m_per_px
    lengths = _segment_lengths(plan.doors)[np.isin(plan.door_types, HINGED_DOOR_TYPES)]
    lengths = lengths[lengths > 0]
    if len(lengths) == 0:
        return opts.scale_m_per_px
    return opts.door_width / float(np.median(lengths))


def _segment_lengths(seg: np.ndarray) -> np.ndarray:
    return np.hypot(seg[:, 2] - seg[:, 0], seg[:, 3] - seg[:, 1])


# ------------------------------------------------------------------ raster frame
@dataclasses.dataclass(frozen=True)
class _Frame:
    """Plan pixel -> world metre -> raster cell. World y points up (image y down)."""
    x0: float
    y1: float          # the largest plan y (maps to world y = 0)
    scale: float
    width: int
    height: int

    def to_world(self, px: np.ndarray) -> np.ndarray:
        px = np.atleast_2d(px)
        return np.column_stack([(px[:, 0] - self.x0) * self.scale,
                                (self.y1 - px[:, 1]) * self.scale])

    def world_to_cell(self, xy: np.ndarray) -> np.ndarray:
        """(col, row) float raster coordinates of world points (cell centres integer)."""
        xy = np.atleast_2d(xy)
        return np.column_stack([xy[:, 0] / RASTER_CELL + _PAD,
                                (self.height - 1 - _PAD) - xy[:, 1] / RASTER_CELL])

    def cell_to_world(self, cr: np.ndarray) -> np.ndarray:
        cr = np.atleast_2d(cr).astype(float)
        return np.column_stack([(cr[:, 0] - _PAD) * RASTER_CELL,
                                ((self.height - 1 - _PAD) - cr[:, 1]) * RASTER_CELL])


def _make_frame(plan: Plan, scale: float) -> _Frame:
    pts = [plan.walls[:, :2], plan.walls[:, 2:], plan.doors[:, :2], plan.doors[:, 2:]]
    pts += [np.array([b.box[:2], b.box[2:]]) for b in plan.labels + plan.fixtures]
    allp = np.vstack([p for p in pts if len(p)])
    x0, y0 = allp.min(axis=0)
    x1, y1 = allp.max(axis=0)
    width = int(math.ceil((x1 - x0) * scale / RASTER_CELL)) + 2 * _PAD + 1
    height = int(math.ceil((y1 - y0) * scale / RASTER_CELL)) + 2 * _PAD + 1
    return _Frame(float(x0), float(y1), scale, width, height)


def _draw_segments(img: np.ndarray, frame: _Frame, seg: np.ndarray, thickness: int,
                   extend: float) -> None:
    """Draw plan segments (px) as lines, each grown by ``extend`` metres at both ends."""
    if len(seg) == 0:
        return
    a = frame.to_world(seg[:, :2])
    b = frame.to_world(seg[:, 2:])
    d = b - a
    length = np.linalg.norm(d, axis=1, keepdims=True)
    unit = np.divide(d, length, out=np.zeros_like(d), where=length > 0)
    a = frame.world_to_cell(a - unit * extend)
    b = frame.world_to_cell(b + unit * extend)
    shift = 4
    for p, q in zip(np.round(a * (1 << shift)).astype(int), np.round(b * (1 << shift)).astype(int)):
        cv2.line(img, (int(p[0]), int(p[1])), (int(q[0]), int(q[1])), 1, thickness,
                 lineType=cv2.LINE_8, shift=shift)


# ------------------------------------------------------------------ main entry
def build_layout(plan: Plan, labels: LabelMap, opts: ImportOptions) -> Layout:
    """Rooms, doorways and fixtures of ``plan``; raise :class:`PlanSkipped` with a
    reason when it cannot be a world."""
    if len(plan.walls) < 3:
        raise PlanSkipped("no_walls", "%d wall segments" % len(plan.walls))
    if not plan.labels:
        raise PlanSkipped("no_labels", "no room label boxes")
    scale = plan_scale(plan, opts)
    frame = _make_frame(plan, scale)
    extent = max(frame.width, frame.height) * RASTER_CELL
    if extent > MAX_PLAN_EXTENT:
        raise PlanSkipped("too_large", "the plan spans %.0f m at %.4f m/px (more than "
                          "%.0f m: a stray coordinate or a wrong scale)"
                          % (extent, scale, MAX_PLAN_EXTENT))
    notes: List[str] = []

    wall_img = np.zeros((frame.height, frame.width), np.uint8)
    thick = max(1, int(round(opts.raster_wall / RASTER_CELL)))
    _draw_segments(wall_img, frame, plan.walls, thick, opts.close_gaps)
    _draw_segments(wall_img, frame, plan.doors, thick, 0.0)
    wall = wall_img.astype(bool)
    regions, n_regions = ndimage.label(~wall)  # 4-connected
    # slivers (between a door drawn beside its wall, between doubled wall lines) are
    # wall, not space: they go to the neighbouring rooms like the wall cells
    sizes = np.bincount(regions.ravel(), minlength=n_regions + 1) * RASTER_CELL ** 2
    regions[sizes[regions] < opts.sliver_area] = 0
    border = np.unique(np.concatenate([regions[0], regions[-1], regions[:, 0],
                                       regions[:, -1]]))
    outside = set(int(v) for v in border if v > 0)

    # --- which region each label names
    region_labels: Dict[int, List[Tuple[str, str, np.ndarray]]] = {}
    for box in plan.labels:
        rtype = labels.room_type(box.category)
        corner = frame.world_to_cell(frame.to_world(np.array([box.box[:2], box.box[2:]])))
        region = _region_of_box(regions, corner)
        centre_w = frame.to_world(box.center)[0]
        if rtype is None:
            notes.append("dropped %s: %s" % (box.category, labels.drop[box.category]))
            continue
        if region == 0:
            notes.append("label %s lies on walls only; ignored" % box.category)
            continue
        if region in outside:
            raise PlanSkipped("open_room", "the walls around the %s label do not close "
                              "(its region reaches the outside)" % box.category)
        region_labels.setdefault(region, []).append((box.category, rtype, centre_w))
    if not region_labels:
        raise PlanSkipped("no_rooms", "no label inside a closed region")

    # --- wall cells go to the nearest region: neighbours meet on the wall centre line
    _, (ri, ci) = ndimage.distance_transform_edt(regions == 0, return_indices=True)
    owner = regions[ri, ci]

    rooms: List[RoomShape] = []
    room_of_region: Dict[int, str] = {}
    room_masks: Dict[str, np.ndarray] = {}
    counts: Dict[str, int] = {}
    for region in sorted(region_labels):
        mask = ndimage.binary_fill_holes(owner == region)
        area = float(mask.sum()) * RASTER_CELL ** 2
        entries = region_labels[region]
        if area < opts.min_room_area:
            notes.append("dropped %s: %.2f m2 < min_room_area" % (entries[0][0], area))
            continue
        poly = _mask_polygon(mask, frame, opts.simplify)
        if poly is None:
            raise PlanSkipped("bad_polygon", "the outline of the %s region is not a "
                              "simple polygon" % entries[0][0])
        types = [e[1] for e in entries]
        areas = _split_areas(mask, frame, entries, poly, opts.simplify) \
            if len(set(types)) > 1 else []
        if areas:   # the room's own type: that of its largest area
            main = max(areas, key=lambda a: abs(polygon_area(a[1])))[0]
        else:
            main = max(set(types), key=lambda t: (types.count(t), -types.index(t)))
        base = entries[types.index(main)][0]
        counts[base] = counts.get(base, 0) + 1
        name = "%s_%d" % (base, counts[base])
        rooms.append(RoomShape(name, main, poly, areas, [e[0] for e in entries], area))
        room_of_region[region] = name
        room_masks[name] = mask

    doorways, door_widths = _doorways(plan, frame, regions, room_of_region, rooms, thick,
                                      opts, notes)
    rooms, doorways = _reachable(rooms, doorways, notes)
    doorways = fit_doorways(rooms, doorways, opts, notes)
    fixtures = _fixtures(plan, frame, room_masks, {r.name for r in rooms}, opts, notes,
                         [passage_bounds(d, opts) for d in doorways])
    return Layout(plan.name, scale, rooms, doorways, fixtures, notes, door_widths)


def _region_of_box(regions: np.ndarray, corners: np.ndarray) -> int:
    """The free region at the box centre, else the most common one inside the box."""
    c0 = np.floor(corners.min(axis=0)).astype(int)
    c1 = np.ceil(corners.max(axis=0)).astype(int)
    h, w = regions.shape
    cx, cy = np.clip(np.round((c0 + c1) / 2.0).astype(int), 0, [w - 1, h - 1])
    if regions[cy, cx] > 0:
        return int(regions[cy, cx])
    sub = regions[max(0, c0[1]):min(h, c1[1] + 1), max(0, c0[0]):min(w, c1[0] + 1)]
    vals = sub[sub > 0]
    if len(vals) == 0:
        return 0
    return int(np.bincount(vals).argmax())


def _mask_polygon(mask: np.ndarray, frame: _Frame, simplify: float) -> Optional[np.ndarray]:
    contours, _ = cv2.findContours(mask.astype(np.uint8), cv2.RETR_EXTERNAL,
                                   cv2.CHAIN_APPROX_NONE)
    if not contours:
        return None
    contour = max(contours, key=cv2.contourArea)
    approx = cv2.approxPolyDP(contour, simplify, True)[:, 0, :]
    if len(approx) < 3:
        return None
    poly = frame.cell_to_world(approx)
    if polygon_area(poly) < 0:
        poly = poly[::-1].copy()
    if not is_simple_polygon(poly):
        return None
    return poly


def is_simple_polygon(poly: np.ndarray) -> bool:
    """True when no two non-adjacent edges of the closed polygon cross properly
    (vectorised orientation test over all edge pairs; edges that only touch at a point
    pass)."""
    n = len(poly)
    if n < 3 or abs(polygon_area(poly)) < 1e-9:
        return False
    a = poly
    b = np.roll(poly, -1, axis=0)
    i, j = np.triu_indices(n, k=2)
    keep = ~((i == 0) & (j == n - 1))
    i, j = i[keep], j[keep]
    p, r = a[i], b[i] - a[i]
    q, s = a[j], b[j] - a[j]

    def cross(u: np.ndarray, v: np.ndarray) -> np.ndarray:
        return u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0]

    d1 = cross(r, q - p)
    d2 = cross(r, q + s - p)
    d3 = cross(s, p - q)
    d4 = cross(s, p + r - q)
    proper = (d1 * d2 < 0) & (d3 * d4 < 0)
    return not bool(proper.any())


def _split_areas(mask: np.ndarray, frame: _Frame, entries, poly: np.ndarray,
                 simplify: float) -> List[Tuple[str, np.ndarray]]:
    """Split a room with several labels between its label centres (nearest label)."""
    rows, cols = np.nonzero(mask)
    pts = frame.cell_to_world(np.column_stack([cols, rows]))
    centres = np.array([e[2] for e in entries])
    nearest = np.argmin(((pts[:, None, :] - centres[None]) ** 2).sum(axis=2), axis=1)
    types = [e[1] for e in entries]
    out: List[Tuple[str, np.ndarray]] = []
    room_path = MplPath(poly)
    for t in dict.fromkeys(types):
        sel = np.isin(nearest, [k for k, tt in enumerate(types) if tt == t])
        sub = np.zeros_like(mask)
        sub[rows[sel], cols[sel]] = True
        apoly = _mask_polygon(sub, frame, simplify)
        if apoly is None or not room_path.contains_point(apoly.mean(axis=0)):
            return []
        out.append((t, apoly))
    return out


def _closest_on_polygon(poly: np.ndarray, p: np.ndarray) -> Tuple[np.ndarray, float, float]:
    """Closest point of the outline to ``p``, its distance and the edge direction."""
    ab = np.roll(poly, -1, axis=0) - poly
    dist, t = point_segment_distances(p, poly, poly + ab)
    k = int(np.argmin(dist[0]))
    return poly[k] + t[0, k] * ab[k], float(dist[0, k]), math.atan2(ab[k, 1], ab[k, 0])


def _doorways(plan: Plan, frame: _Frame, regions: np.ndarray, room_of_region: Dict[int, str],
              rooms: List[RoomShape], thick: int, opts: ImportOptions, notes: List[str]
              ) -> Tuple[List[DoorwayShape], List[float]]:
    """Doorways of the door segments. Every raster cell along a door is probed on both
    sides (the first region within 0.4 m); each run of cells with the same two distinct
    rooms becomes one doorway (a door drawn across a wall junction opens into two)."""
    by_name = {r.name: r for r in rooms}
    out: List[DoorwayShape] = []
    widths: List[float] = []
    h, w = regions.shape
    steps = np.arange(thick, int(0.4 / RASTER_CELL) + 1) * RASTER_CELL
    for k, seg in enumerate(plan.doors):
        a, b = frame.to_world(seg[:2])[0], frame.to_world(seg[2:])[0]
        length = float(np.linalg.norm(b - a))
        if length < 1e-6:
            continue
        along = (b - a) / length
        normal = np.array([-along[1], along[0]])
        n_along = max(1, int(round(length / RASTER_CELL)))
        ts = (np.arange(n_along) + 0.5) / n_along * length          # (A,)
        base = a[None] + ts[:, None] * along[None]                  # (A, 2)
        sides = []
        for sign in (1.0, -1.0):
            probe = base[:, None, :] + sign * steps[None, :, None] * normal[None, None, :]
            cr = np.round(frame.world_to_cell(probe.reshape(-1, 2))).astype(int)
            cr = np.clip(cr, 0, [w - 1, h - 1])
            vals = regions[cr[:, 1], cr[:, 0]].reshape(len(ts), len(steps))
            first = np.argmax(vals > 0, axis=1)
            sides.append(np.where(vals.any(axis=1), vals[np.arange(len(ts)), first], 0))
        pair = [(room_of_region.get(int(x)), room_of_region.get(int(y)))
                for x, y in zip(*sides)]
        runs: List[Tuple[int, int]] = []   # [start, end) index runs of one valid pair
        for i, (ra, rb) in enumerate(pair):
            valid = ra is not None and rb is not None and ra != rb
            if valid and runs and runs[-1][1] == i and pair[runs[-1][0]] == (ra, rb):
                runs[-1] = (runs[-1][0], i + 1)
            elif valid:
                runs.append((i, i + 1))
        for i0, i1 in runs:
            ra, rb = pair[i0]
            width = min((i1 - i0) / n_along * length, opts.max_door_width)
            if width < 0.3:
                if i1 - i0 == n_along:
                    notes.append("door %d between %s and %s is %.2f m wide; ignored"
                                 % (k, ra, rb, width))
                continue
            mid = a + along * (ts[i0] + ts[i1 - 1]) / 2.0
            pa, _, yaw_a = _closest_on_polygon(by_name[ra].polygon, mid)
            pb, _, yaw_b = _closest_on_polygon(by_name[rb].polygon, mid)
            center = (pa + pb) / 2.0
            half = opts.wall_thickness / 2.0
            yaw_door = math.atan2(along[1], along[0])
            if (np.linalg.norm(center - pa) > half or abs(math.sin(yaw_a - yaw_door)) > 0.1
                    or abs(math.sin(yaw_b - yaw_door)) > 0.1):
                notes.append("door %d between %s and %s does not lie on their shared "
                             "wall; ignored" % (k, ra, rb))
                continue
            if seg_is_hinged(plan, k) and i1 - i0 == n_along:
                widths.append(length)
            out.append(DoorwayShape("door_%d_%s_%s" % (len(out) + 1, ra, rb), (ra, rb),
                                    center, width, yaw_a))
    return out, widths


def seg_is_hinged(plan: Plan, k: int) -> bool:
    return int(plan.door_types[k]) in HINGED_DOOR_TYPES


def _reachable(rooms: List[RoomShape], doorways: List[DoorwayShape], notes: List[str]
               ) -> Tuple[List[RoomShape], List[DoorwayShape]]:
    """Keep the group of rooms joined by doorways that holds the most rooms; any other
    labelled room makes the plan skipped."""
    index = {r.name: i for i, r in enumerate(rooms)}
    n = len(rooms)
    if doorways:
        i = [index[d.rooms[0]] for d in doorways]
        j = [index[d.rooms[1]] for d in doorways]
        graph = coo_matrix((np.ones(len(i)), (i, j)), shape=(n, n))
    else:
        graph = coo_matrix((n, n))
    _, comp = connected_components(graph, directed=False)
    sizes = np.bincount(comp)
    areas = np.bincount(comp, weights=[r.area_m2 for r in rooms])
    best = max(range(len(sizes)), key=lambda c: (sizes[c], areas[c]))
    if sizes[best] < 2:
        raise PlanSkipped("few_rooms", "fewer than two rooms joined by doors (%d rooms, "
                          "%d doorways)" % (n, len(doorways)))
    lost = [r for r, c in zip(rooms, comp) if c != best]
    blocking = [r for r in lost if r.room_type not in DOORLESS_OK]
    if blocking:
        raise PlanSkipped("unreachable_room", "no door leads to %s"
                          % ", ".join(r.name for r in blocking))
    for r in lost:
        notes.append("dropped %s: no door in the plan (a built-in cupboard)" % r.name)
    gone = {r.name for r in lost}
    return ([r for r in rooms if r.name not in gone],
            [d for d in doorways if not (set(d.rooms) & gone)])


def _wall_along(rooms: Dict[str, RoomShape], door: DoorwayShape, tol: float = 0.05,
                join: float = 0.05) -> Tuple[Tuple[float, float], Tuple[float, float]]:
    """How far walls run from ``door``'s centre along its wall line, each way, as
    ((lo, hi) of the wall both its rooms share, (lo, hi) of the wall either has): the
    rooms' outline edges that lie along that line (both ends within ``tol`` of it),
    projected on it and joined where less than ``join`` apart, from the stretch holding
    the centre. Beyond the shared stretch the wall goes on between one of the rooms and a
    third one, behind a wall that meets the line there; beyond the other, a corner."""
    axis = np.array([math.cos(door.yaw), math.sin(door.yaw)])
    normal = np.array([-axis[1], axis[0]])
    per_room = []
    for name in door.rooms:
        poly = rooms[name].polygon
        spans = []
        for p, q in zip(poly, np.roll(poly, -1, axis=0)):
            dp, dq = p - door.center, q - door.center
            if abs(float(dp @ normal)) <= tol and abs(float(dq @ normal)) <= tol:
                spans.append(tuple(sorted((float(dp @ axis), float(dq @ axis)))))
        per_room.append(spans)

    def grow(spans, lo=0.0, hi=0.0):
        grown = True
        while grown:
            grown = False
            for u0, u1 in spans:
                if u0 <= hi + join and u1 >= lo - join and (u0 < lo or u1 > hi):
                    lo, hi = min(lo, u0), max(hi, u1)
                    grown = True
        return lo, hi

    a, b = grow(per_room[0]), grow(per_room[1])
    either = grow(per_room[0] + per_room[1])
    return (max(a[0], b[0]), min(a[1], b[1])), either


def fit_doorways(rooms: List[RoomShape], doorways: List[DoorwayShape], opts: ImportOptions,
                 notes: List[str]) -> List[DoorwayShape]:
    """Doorways the doorway detection can measure (issue 20; package's choice, not the
    plan's): neighbouring doorways of the same two rooms on one wall, less than
    ``2 door_wall_margin`` apart (a double door drawn as two leaves), become one; a
    doorway narrower than ``door_min_width`` is widened to it, and one with less than
    ``door_wall_margin`` of shared wall beside a jamb (a door at a corner: no wall there
    for the laser's green area) is moved along its wall, or narrowed (not below
    ``door_min_width``), to keep that much; both as far as the wall the two rooms share
    allows (the wall of either room along the doorway's line; a doorway stays within the
    wall its two rooms share). Openings wider than ``max_lintel_width`` (passages) are left as they are."""
    if opts.door_min_width <= 0.0 and opts.door_wall_margin <= 0.0:
        return doorways
    by_name = {r.name: r for r in rooms}
    m = opts.door_wall_margin
    doors = list(doorways)

    def along(d: DoorwayShape, e: DoorwayShape, same_rooms: bool = True) -> Optional[float]:
        """e's centre along d's wall from d's centre, when both lie on one wall line
        (and join the same rooms); else None."""
        if (same_rooms and set(d.rooms) != set(e.rooms)) or abs(math.sin(d.yaw - e.yaw)) > 0.1:
            return None
        ax = np.array([math.cos(d.yaw), math.sin(d.yaw)])
        off = e.center - d.center
        if abs(float(off @ np.array([-ax[1], ax[0]]))) > opts.wall_thickness / 2.0:
            return None
        return float(off @ ax)

    merged = True
    while merged:
        merged = False
        for i in range(len(doors)):
            for j in range(i + 1, len(doors)):
                d, e = doors[i], doors[j]
                u = along(d, e)
                if u is None or max(d.width, e.width) > opts.max_lintel_width:
                    continue
                gap = abs(u) - (d.width + e.width) / 2.0
                if gap >= 2.0 * m:
                    continue
                ax = np.array([math.cos(d.yaw), math.sin(d.yaw)])
                lo = min(-d.width / 2.0, u - e.width / 2.0)
                hi = max(d.width / 2.0, u + e.width / 2.0)
                notes.append("%s and %s (%.2f m apart) merged into one %.2f m doorway"
                             % (d.name, e.name, max(gap, 0.0), hi - lo))
                doors[i] = DoorwayShape(d.name, d.rooms, d.center + ax * (lo + hi) / 2.0,
                                        hi - lo, d.yaw)
                del doors[j]
                merged = True
                break
            if merged:
                break

    out: List[DoorwayShape] = []
    for k, d in enumerate(doors):
        if d.width > opts.max_lintel_width:
            out.append(d)
            continue
        (h_lo, h_hi), (w_lo, w_hi) = _wall_along(by_name, d)
        half_t = opts.wall_thickness / 2.0
        # hard bounds: the shared wall, short of the face of a wall meeting the line
        # there, and of any other doorway on the line; soft ones: the margin of wall
        h_lo, h_hi = h_lo + half_t, h_hi - half_t
        s_lo, s_hi = w_lo + m, w_hi - m
        for e in doors:
            u = along(d, e, same_rooms=False) if e is not d else None
            if u is None:
                continue
            if u > 0:
                h_hi = min(h_hi, u - e.width / 2.0 - 2.0 * half_t)
                s_hi = min(s_hi, u - e.width / 2.0 - m)
            else:
                h_lo = max(h_lo, u + e.width / 2.0 + 2.0 * half_t)
                s_lo = max(s_lo, u + e.width / 2.0 + m)
        s_lo, s_hi = max(s_lo, h_lo), min(s_hi, h_hi)
        hard, soft = h_hi - h_lo, max(0.0, s_hi - s_lo)
        if hard < 0.5 * d.width:   # the outlines do not show the door's wall: as drawn
            out.append(d)
            continue
        if d.width < opts.door_min_width:
            width = min(opts.door_min_width, hard)
        else:
            width = min(d.width, hard, max(soft, opts.door_min_width))
        extra = max(0.0, (width - soft) / 2.0)     # margins given up evenly
        lo, hi = max(h_lo, s_lo - extra), min(h_hi, s_hi + extra)
        u = float(np.clip(0.0, lo + width / 2.0, hi - width / 2.0))
        ax = np.array([math.cos(d.yaw), math.sin(d.yaw)])
        if abs(width - d.width) > 1e-6 or abs(u) > 1e-6:
            notes.append("%s: %.2f m wide -> %.2f m, moved %.2f m along its wall"
                         % (d.name, d.width, width, u))
        doors[k] = DoorwayShape(d.name, d.rooms, d.center + ax * u, width, d.yaw)
        out.append(doors[k])
    return [DoorwayShape("door_%d_%s_%s" % (k + 1, d.rooms[0], d.rooms[1]), d.rooms,
                         d.center, d.width, d.yaw) for k, d in enumerate(out)]


def passage_bounds(door: DoorwayShape, opts: ImportOptions) -> Tuple[np.ndarray, np.ndarray]:
    """(lo, hi) world bounds of a doorway's passage: its width along the wall, the wall
    and ``opts.door_passage`` on each side (axis-aligned; the bounding box of it for a
    doorway in a slanted wall)."""
    half_u = door.width / 2.0
    half_v = opts.wall_thickness / 2.0 + opts.door_passage
    c, s = abs(math.cos(door.yaw)), abs(math.sin(door.yaw))
    ext = np.array([c * half_u + s * half_v, s * half_u + c * half_v])
    return door.center - ext, door.center + ext


def clear_of_passages(lo: np.ndarray, hi: np.ndarray,
                      passages: List[Tuple[np.ndarray, np.ndarray]]
                      ) -> Optional[Tuple[np.ndarray, np.ndarray]]:
    """The box [lo, hi] cut back out of every passage box it overlaps, by the one cut
    (one side moved to the passage's edge) that keeps most of its area; None when a
    passage covers it whole."""
    lo, hi = np.array(lo, float), np.array(hi, float)
    for plo, phi in passages:
        if np.any(hi <= plo) or np.any(lo >= phi):
            continue
        best = None
        for axis in (0, 1):
            for side in ("hi", "lo"):
                a, b = lo.copy(), hi.copy()
                if side == "hi":
                    b[axis] = plo[axis]
                else:
                    a[axis] = phi[axis]
                if b[axis] <= a[axis]:
                    continue
                area = float(np.prod(b - a))
                if best is None or area > best[0]:
                    best = (area, a, b)
        if best is None:
            return None
        lo, hi = best[1], best[2]
    return lo, hi


def _fixtures(plan: Plan, frame: _Frame, room_masks: Dict[str, np.ndarray], kept: set,
              opts: ImportOptions, notes: List[str],
              passages: Optional[List[Tuple[np.ndarray, np.ndarray]]] = None
              ) -> List[FixtureShape]:
    """R2V fixture boxes clipped to their room's inside (half a wall off the outline)
    and cut back out of the doorways' ``passages`` (:func:`passage_bounds`)."""
    out: List[FixtureShape] = []
    margin = int(math.ceil((opts.wall_thickness / 2.0 + 0.02) / RASTER_CELL))
    inner = {name: ndimage.binary_erosion(m, iterations=margin)
             for name, m in room_masks.items() if name in kept}
    dist = {name: ndimage.distance_transform_edt(m) for name, m in inner.items()}
    for box in plan.fixtures:
        if box.category == "special":
            continue  # R2V's catch-all icon (appliance spaces); its kind is unknown
        corners = frame.world_to_cell(frame.to_world(np.array([box.box[:2], box.box[2:]])))
        c0 = np.floor(corners.min(axis=0)).astype(int)
        c1 = np.ceil(corners.max(axis=0)).astype(int)
        best, best_n = None, 0
        for name, m in inner.items():
            sub = m[c0[1]:c1[1] + 1, c0[0]:c1[0] + 1]
            if sub.sum() > best_n:
                best, best_n = name, int(sub.sum())
        if best is None:
            notes.append("%s fixture outside every room; dropped" % box.category)
            continue
        sub = inner[best][c0[1]:c1[1] + 1, c0[0]:c1[0] + 1]
        rows, cols = np.nonzero(sub)
        lo = frame.cell_to_world(np.array([[cols.min() + c0[0], rows.max() + c0[1]]]))[0]
        hi = frame.cell_to_world(np.array([[cols.max() + c0[0], rows.min() + c0[1]]]))[0]
        lo, hi = lo - RASTER_CELL / 2.0, hi + RASTER_CELL / 2.0
        lo, hi = _clamp_fixture(box.category, lo, hi, dist[best], frame)
        cut = clear_of_passages(lo, hi, passages or [])
        if cut is None or (cut[1] - cut[0]).min() < 0.2:
            notes.append("%s fixture stands in a doorway's passage in %s; dropped"
                         % (box.category, best))
            continue
        if not (np.allclose(cut[0], lo) and np.allclose(cut[1], hi)):
            notes.append("%s fixture cut back out of a doorway's passage in %s"
                         % (box.category, best))
        lo, hi = cut
        size = hi - lo
        if size.min() < 0.2:
            notes.append("%s fixture thinner than 0.2 m inside %s; dropped" % (box.category, best))
            continue
        out.append(FixtureShape(box.category, best, (lo + hi) / 2.0, size))
    return out


#: largest real size (long side, short side, m) of each fixture: R2V icon boxes often
#: take in the space around the fixture (a wash room's whole wall for its basin); a
#: larger box shrinks to this size, keeping its side nearest a wall
FIXTURE_MAX_SIZE = {"toilet": (0.8, 0.5), "washing_basin": (1.0, 0.6),
                    "cooking_counter": (10.0, 0.7), "bathtub": (1.8, 1.0)}


def _clamp_fixture(category: str, lo: np.ndarray, hi: np.ndarray, dist: np.ndarray,
                   frame: _Frame) -> Tuple[np.ndarray, np.ndarray]:
    long_max, short_max = FIXTURE_MAX_SIZE.get(category, (10.0, 10.0))
    size = hi - lo
    limit = np.where(size >= size.max(), long_max, short_max) \
        if size[0] != size[1] else np.array([long_max, short_max])
    lo, hi = lo.copy(), hi.copy()
    for axis in (0, 1):
        if size[axis] <= limit[axis]:
            continue
        # which end of this axis is nearer a wall: sample the distance-to-outline at
        # the middle of both box sides
        mid = (lo + hi) / 2.0
        a, b = mid.copy(), mid.copy()
        a[axis], b[axis] = lo[axis], hi[axis]
        cr = np.round(frame.world_to_cell(np.array([a, b]))).astype(int)
        cr[:, 0] = np.clip(cr[:, 0], 0, dist.shape[1] - 1)
        cr[:, 1] = np.clip(cr[:, 1], 0, dist.shape[0] - 1)
        da, db = dist[cr[:, 1], cr[:, 0]]
        if da <= db:
            hi[axis] = lo[axis] + limit[axis]
        else:
            lo[axis] = hi[axis] - limit[axis]
    return lo, hi
