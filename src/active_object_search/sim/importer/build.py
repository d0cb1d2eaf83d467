"""R2V plan text -> world file content (docs/world_format.md), validated by the
simulator's own loader and checked for navigability."""
from __future__ import annotations

import dataclasses
import math
from typing import Any, Dict, List, Optional

import numpy as np

from active_object_search.sim import world as sim_world
from active_object_search.sim.importer import checks
from active_object_search.sim.importer.furnish import Furnishing, furnish
from active_object_search.sim.importer.labels import PRIOR_ROOM_KEYS, label_map, priors, thor_map
from active_object_search.sim.importer.layout import Layout, PlanSkipped, build_layout
from active_object_search.sim.importer.options import ImportOptions, check_options
from active_object_search.sim.importer.r2v import parse_plan

#: search targets, preferred first (the thesis' searched classes, then other small ones)
TARGET_PREFERENCE = ("remote", "mouse", "knife", "spoon", "cup", "laptop", "book",
                     "bottle", "bowl", "cell phone", "clock", "vase", "potted plant",
                     "teddy bear", "apple", "fork", "toaster", "microwave", "sports ball",
                     "baseball bat", "tennis racket", "tv")


@dataclasses.dataclass
class ImportResult:
    name: str
    world: Dict[str, Any]        # the YAML mapping
    loaded: sim_world.World      # what the simulator's loader made of it
    layout: Layout
    notes: List[str]


def _r(v: float) -> float:
    return round(float(v), 3)


def _pt(p: np.ndarray) -> List[float]:
    return [_r(p[0]), _r(p[1])]


def world_dict(name: str, layout: Layout, furn: Furnishing, opts: ImportOptions,
               source: str) -> Dict[str, Any]:
    rooms = []
    for r in layout.rooms:
        entry: Dict[str, Any] = {"name": r.name, "room_type": r.room_type,
                                 "polygon": [_pt(p) for p in r.polygon]}
        if r.areas:
            entry["areas"] = [{"room_type": t, "polygon": [_pt(p) for p in poly]}
                              for t, poly in r.areas]
        rooms.append(entry)
    furniture = []
    for f in furn.furniture:
        e: Dict[str, Any] = {"name": f.name, "kind": f.kind, "center": _pt(f.center),
                             "size": [_r(v) for v in f.size],
                             "yaw": _r(math.degrees(f.yaw))}
        if f.coco:
            e["class"] = f.coco
        if f.color:
            e["color"] = list(f.color)
        furniture.append(e)
    objects = [{"name": o.name, "class": o.coco, "on_top_of": o.support,
                "position": _pt(o.xy), "yaw": _r(math.degrees(o.yaw))} for o in furn.objects]
    return {
        "name": name,
        "description": "R2V plan %s (%d rooms, %.4f m/px), furnished from ProcTHOR/AI2-THOR "
                       "priors" % (source, len(layout.rooms), layout.scale),
        "wall_height": opts.wall_height, "wall_thickness": opts.wall_thickness,
        "lintel_height": opts.lintel_height,
        "rooms": rooms,
        "doorways": [_doorway_entry(d, opts) for d in layout.doorways],
        "furniture": furniture, "objects": objects,
    }


def _doorway_entry(d, opts: ImportOptions) -> Dict[str, Any]:
    """A doorway of the world file; one wider than ``max_lintel_width`` has no lintel
    (lintel_height = wall_height: an open passage, which the doorway detection must not
    report and the benchmark does not expect)."""
    e: Dict[str, Any] = {"name": d.name, "rooms": list(d.rooms), "center": _pt(d.center),
                         "width": _r(d.width)}
    if d.width > opts.max_lintel_width:
        e["lintel_height"] = opts.wall_height
    return e


def _likely(coco: str) -> List[str]:
    """Room types where ProcTHOR gives a type of this COCO class weight 2."""
    pri = priors()
    out = []
    for rtype in PRIOR_ROOM_KEYS:
        if any(t.coco == coco and pri.room_weight(rtype, name) >= 2
               for name, t in thor_map().items()):
            out.append(rtype)
    return out


def add_search(data: Dict[str, Any], loaded: sim_world.World, opts: ImportOptions,
               rng: np.random.Generator) -> None:
    """Start poses (one per room with ``start_clearance``, ``start_door_distance`` from its
    doorways, farthest from obstacles) and settings: a class present once in the world,
    searched from a start in another room."""
    # a search target may lie in any room the robot can stand in; a start needs room
    # to turn (start_clearance)
    grid = checks.nav_grid(loaded, opts.robot_radius, opts.grid_resolution)
    reachable = checks.start_poses_for(loaded, opts.robot_radius, opts.grid_resolution,
                                       grid=grid)
    starts = checks.start_poses_for(loaded, opts.robot_radius, opts.grid_resolution,
                                    opts.start_clearance, opts.start_door_distance, grid)
    if len(starts) < 2:
        raise PlanSkipped("no_start", "fewer than two rooms have a free robot position")
    # numbered like the built-in worlds ("1" is the default of sim.launch start:=);
    # start "k" lies in the k-th room that has a free robot position
    # ("1" in the largest room, usually the living room)
    area = {r.name: r.area_m2 for r in loaded.rooms}
    order = sorted(starts, key=lambda room: (-area[room], room))
    starts = {room: starts[room] for room in order}
    start_of_room = {room: str(k + 1) for k, room in enumerate(order)}
    data["start_poses"] = {start_of_room[room]: [_r(x), _r(y), 0.0]
                           for room, (x, y) in starts.items()}
    counts: Dict[str, int] = {}
    for _, cls, _, _, _ in loaded.labelled():
        counts[cls] = counts.get(cls, 0) + 1
    viewable = [o for o in loaded.objects
                if o.room in reachable and checks.has_viewpoint(grid, o.position[:2],
                                                             opts.viewpoint_distance)]

    def rank(o: sim_world.WorldObject):
        return (TARGET_PREFERENCE.index(o.coco_class)
                if o.coco_class in TARGET_PREFERENCE else 99, o.name)

    unique = sorted((o for o in viewable if counts[o.coco_class] == 1), key=rank)
    if not unique:
        # no class occurs once: keep one object of the preferred small-object class
        # (no furniture of that class) and take the other instances out of the world
        pool = sorted((o for o in viewable if not any(
            f.coco_class == o.coco_class for f in loaded.furniture)), key=rank)
        if not pool:
            raise PlanSkipped("no_target", "no viewable small object to search for")
        keep = pool[0]
        data["objects"] = [e for e in data["objects"]
                           if e["class"] != keep.coco_class or e["name"] == keep.name]
        unique = [keep]
    settings: Dict[str, Any] = {}
    for obj in unique[:opts.settings_per_world]:
        others = sorted(r for r in starts if r != obj.room)
        start = start_of_room[others[int(rng.integers(len(others)))]]
        s: Dict[str, Any] = {"object": obj.coco_class, "start": start, "target": obj.name}
        likely = _likely(obj.coco_class)
        if likely:
            s["likely"] = likely
        settings[str(len(settings) + 1)] = s
    data["settings"] = settings


def import_plan(text: str, name: str, opts: Optional[ImportOptions] = None,
                seed: int = 0, source: str = "") -> ImportResult:
    """Import one plan; raise :class:`PlanSkipped` with a reason when it cannot be."""
    opts = opts or ImportOptions()
    check_options(opts)
    plan = parse_plan(text, name)
    layout = build_layout(plan, label_map(), opts)
    rng = np.random.default_rng(seed)
    furn = furnish(layout, rng, opts)
    data = world_dict(name, layout, furn, opts, source or name)
    try:
        loaded = sim_world.world_from_dict(data, name)
    except sim_world.WorldFormatError as err:
        raise PlanSkipped("loader_rejects", str(err)) from None
    add_search(data, loaded, opts, rng)
    loaded = sim_world.world_from_dict(data, name)
    problems = checks.check_world(loaded, opts.robot_radius, opts.viewpoint_distance,
                                  opts.grid_resolution)
    if problems:
        raise PlanSkipped("not_navigable", "; ".join(problems[:3]))
    return ImportResult(name, data, loaded, layout, layout.notes + furn.notes)
