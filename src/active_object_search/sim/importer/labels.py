"""The data files of the importer: R2V label -> room type, AI2-THOR type -> COCO class
and furniture geometry, and the ProcTHOR / AI2-THOR placement priors."""
from __future__ import annotations

import dataclasses
import functools
import json
import os
from typing import Dict, Mapping, Optional, Tuple

import yaml

from active_object_search import data_path
from active_object_search.core import vocab

#: ProcTHOR's four room categories, keyed by this package's room types
PRIOR_ROOM_KEYS: Dict[str, str] = {"kitchen": "inKitchens", "living_room": "inLivingRooms",
                                   "bedroom": "inBedrooms", "shower": "inBathrooms"}
#: AI2-THOR FloorPlan number ranges of each room category (askforalfred object lists)
ITHOR_RANGES: Dict[str, range] = {"kitchen": range(1, 31), "living_room": range(201, 231),
                                  "bedroom": range(301, 331), "shower": range(401, 431)}


class LabelMapError(ValueError):
    """A mapping data file with an unknown room type, COCO class or a malformed entry."""


@dataclasses.dataclass(frozen=True)
class LabelMap:
    rooms: Dict[str, str]   # R2V label -> room type (canonical name)
    drop: Dict[str, str]    # R2V label -> why the space is not part of the home

    def room_type(self, label: str) -> Optional[str]:
        """Room type of an R2V label, None for a dropped label; unknown labels raise."""
        if label in self.rooms:
            return self.rooms[label]
        if label in self.drop:
            return None
        raise LabelMapError("R2V label %r is in neither `rooms` nor `drop` of the label "
                            "map (known: %s)" % (label, ", ".join(sorted(
                                list(self.rooms) + list(self.drop)))))


def parse_label_map(data: Mapping, source: str = "<label map>") -> LabelMap:
    if not isinstance(data, Mapping) or "rooms" not in data:
        raise LabelMapError("%s: expected a mapping with `rooms` (and `drop`)" % source)
    rooms: Dict[str, str] = {}
    for label, rtype in (data.get("rooms") or {}).items():
        try:
            rooms[str(label)] = vocab.room_types().name(vocab.room_types().room_id(str(rtype)))
        except vocab.UnknownNameError as err:
            raise LabelMapError("%s: rooms.%s: %s" % (source, label, err)) from None
    drop = {str(k): str(v) for k, v in (data.get("drop") or {}).items()}
    both = set(rooms) & set(drop)
    if both:
        raise LabelMapError("%s: label(s) %s both mapped and dropped" % (source, sorted(both)))
    return LabelMap(rooms, drop)


@functools.lru_cache(maxsize=None)
def label_map(path: Optional[str] = None) -> LabelMap:
    path = path or data_path("r2v", "room_labels.yaml")
    with open(path, encoding="utf-8") as handle:
        return parse_label_map(yaml.safe_load(handle), path)


@dataclasses.dataclass(frozen=True)
class ThorType:
    """How one AI2-THOR object type becomes part of a simulated world."""
    name: str
    coco: Optional[str]                  # official COCO name, None when no COCO class
    kind: str                            # furniture kind, or "object" for small objects
    size: Tuple[float, float, float]     # length (along the wall), depth, height in m
    z: float                             # bottom height (wall-mounted things)
    color: Optional[Tuple[int, int, int]]


def parse_thor_map(data: Mapping, source: str = "<thor map>") -> Dict[str, ThorType]:
    out: Dict[str, ThorType] = {}
    if not isinstance(data, Mapping) or "types" not in data:
        raise LabelMapError("%s: expected a mapping with `types`" % source)
    for name, entry in data["types"].items():
        where = "%s: types.%s" % (source, name)
        if not isinstance(entry, Mapping):
            raise LabelMapError("%s: expected a mapping" % where)
        coco = entry.get("coco")
        if coco is not None:
            try:
                coco = vocab.objects().lookup(str(coco)).name
            except vocab.UnknownNameError as err:
                raise LabelMapError("%s.coco: %s" % (where, err)) from None
        kind = str(entry.get("kind", "object"))
        if kind not in ("object", "box", "table", "chair", "shelf"):
            raise LabelMapError("%s.kind: unknown kind %r" % (where, kind))
        size = entry.get("size")
        if size is None and kind != "object":
            raise LabelMapError("%s.size: furniture needs a size" % where)
        if size is not None and (len(size) != 3 or min(size) <= 0):
            raise LabelMapError("%s.size: expected three positive numbers" % where)
        color = entry.get("color")
        out[str(name)] = ThorType(str(name), coco, kind,
                                  tuple(float(v) for v in size) if size else (0.0, 0.0, 0.0),
                                  float(entry.get("z", 0.0)),
                                  tuple(int(v) for v in color) if color else None)
    return out


@functools.lru_cache(maxsize=None)
def thor_map(path: Optional[str] = None) -> Dict[str, ThorType]:
    path = path or data_path("r2v", "thor_types.yaml")
    with open(path, encoding="utf-8") as handle:
        return parse_thor_map(yaml.safe_load(handle), path)


@dataclasses.dataclass(frozen=True)
class Priors:
    """ProcTHOR placement annotations and receptacles, AI2-THOR room object lists."""
    placement: Dict[str, Dict[str, object]]    # annotation key -> type -> value
    receptacles: Dict[str, Dict[str, float]]   # receptacle type -> small type -> p
    presence: Dict[str, Dict[str, float]]      # room type -> type -> fraction of iTHOR rooms

    def room_weight(self, room_type: str, thor_type: str) -> int:
        """ProcTHOR weight 0-2 of a type in a room type (0 where ProcTHOR has no such
        room category or no annotation)."""
        key = PRIOR_ROOM_KEYS.get(room_type)
        if key is None:
            return 0
        value = self.placement.get(key, {}).get(thor_type)
        return int(value) if isinstance(value, (int, float)) else 0

    def flag(self, key: str, thor_type: str) -> bool:
        return bool(self.placement.get(key, {}).get(thor_type))


@functools.lru_cache(maxsize=None)
def priors(folder: Optional[str] = None) -> Priors:
    folder = folder or data_path("r2v", "priors")
    with open(os.path.join(folder, "procthor_placement_annotations.json")) as handle:
        placement = json.load(handle)
    with open(os.path.join(folder, "procthor_receptacles.json")) as handle:
        rec_raw = json.load(handle)
    receptacles = {k: {t: float(v["p"]) for t, v in inner.items()}
                   for k, inner in rec_raw.items()}
    presence: Dict[str, Dict[str, float]] = {}
    lists_dir = os.path.join(folder, "ithor_object_lists")
    for rtype, numbers in ITHOR_RANGES.items():
        counts: Dict[str, int] = {}
        n = 0
        for num in numbers:
            path = os.path.join(lists_dir, "FloorPlan%d-objects.json" % num)
            if not os.path.isfile(path):
                continue
            with open(path) as handle:
                types = set(json.load(handle))
            n += 1
            for t in types:
                counts[t] = counts.get(t, 0) + 1
        presence[rtype] = {t: c / n for t, c in counts.items()} if n else {}
    return Priors(placement, receptacles, presence)


@functools.lru_cache(maxsize=None)
def thor_extras(path: Optional[str] = None) -> Tuple[Dict[str, str], Dict[str, Tuple[str, float]]]:
    """(R2V fixture category -> THOR type, furniture type -> (companion type, p))."""
    path = path or data_path("r2v", "thor_types.yaml")
    with open(path, encoding="utf-8") as handle:
        data = yaml.safe_load(handle)
    types = thor_map(path)
    fixtures = {str(k): str(v) for k, v in (data.get("fixtures") or {}).items()}
    companions = {str(k): (str(v[0]), float(v[1]))
                  for k, v in (data.get("companions") or {}).items()}
    for name in list(fixtures.values()) + [v[0] for v in companions.values()] + list(companions):
        if name not in types:
            raise LabelMapError("%s: %s is used but not defined under `types`" % (path, name))
    return fixtures, companions
