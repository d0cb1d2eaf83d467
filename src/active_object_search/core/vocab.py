"""Object classes and room types: the two vocabularies every component shares.

Object classes come from ``data/coco_classes.txt`` (80 COCO classes in YOLOv3 output
order; 61 flagged as used by the search, thesis Table 5.1). Object *ids* (the index into
``DetectionSample.probabilities``, ``HighConfidenceObjects.object_types``, the KB
columns ...) number the used classes 0..60 in file order; the *darknet index* is the row
0..79 of a YOLOv3 output.

Room types come from ``data/places205_indoor.txt`` (60 indoor Places205 categories,
thesis Table 5.2); room-type ids are line numbers 0..59. ``data/places/`` holds the full
Places205 and Places365 category indexes so that CNN outputs can be mapped onto them.

Name lookup accepts the official COCO name, the darknet spelling, and any mix of case,
spaces, underscores and hyphens ("Wine glass", "wine_glass", "tvmonitor", "tv").
An unknown name raises :class:`UnknownNameError` whose message lists every valid name.
"""
from __future__ import annotations

import dataclasses
import functools
from typing import Dict, List, Optional, Sequence, Tuple

from active_object_search import data_path


class UnknownNameError(ValueError):
    """A class or room-type name that is not in the vocabulary."""


def normalise_name(name: str) -> str:
    """Canonical key of a name: lower case, words joined by single underscores."""
    return "_".join(name.strip().lower().replace("-", " ").replace("_", " ").split())


@dataclasses.dataclass(frozen=True)
class ObjectClass:
    object_id: Optional[int]  # index among the used classes, None when not used
    darknet_index: int        # row of the YOLOv3 output (0..79)
    coco_id: int              # official COCO category id (1..90, with gaps)
    name: str                 # official COCO name, e.g. "wine glass"
    darknet_name: str         # coco.names spelling, e.g. "tvmonitor"

    @property
    def key(self) -> str:
        return normalise_name(self.name)


def _read_rows(path: str) -> List[Tuple[int, List[str]]]:
    """(file line number, 1-based; tab-separated fields) of each data row, skipping blank
    and ``#`` comment lines, so that errors name the line an editor shows."""
    rows = []
    with open(path, encoding="utf-8") as handle:
        for number, line in enumerate(handle, start=1):
            line = line.rstrip("\n")
            if not line.strip() or line.lstrip().startswith("#"):
                continue
            rows.append((number, line.split("\t")))
    return rows


class ObjectVocabulary:
    """The 80 COCO classes, of which the used ones get object ids 0..N-1."""

    def __init__(self, path: Optional[str] = None):
        self.path = path or data_path("coco_classes.txt")
        self.all_classes: List[ObjectClass] = []
        used: List[ObjectClass] = []
        for index, (line_number, row) in enumerate(_read_rows(self.path)):
            if len(row) != 4:
                raise ValueError("%s: line %d: expected 4 tab-separated columns "
                                 "(name, coco id, darknet name, used), got %r"
                                 % (self.path, line_number, row))
            name, coco_id, darknet_name, flag = row
            if flag not in ("0", "1"):
                raise ValueError("%s: line %d: class %r: used flag must be 0 or 1, got %r"
                                 % (self.path, line_number, name, flag))
            if not coco_id.strip().isdigit():
                raise ValueError("%s: line %d: class %r: coco id must be a whole number, "
                                 "got %r" % (self.path, line_number, name, coco_id))
            cls = ObjectClass(len(used) if flag == "1" else None, index, int(coco_id),
                              name, darknet_name)
            self.all_classes.append(cls)
            if flag == "1":
                used.append(cls)
        self.used: List[ObjectClass] = used
        self._by_key: Dict[str, ObjectClass] = {}
        for cls in self.all_classes:
            self._by_key[normalise_name(cls.name)] = cls
            self._by_key.setdefault(normalise_name(cls.darknet_name), cls)
            self._by_key.setdefault(normalise_name(cls.name).replace("_", ""), cls)
        # darknet index -> object id (-1 for unused classes), for vectorised filtering
        self.darknet_to_object_id = [(-1 if c.object_id is None else c.object_id)
                                     for c in self.all_classes]

    def __len__(self) -> int:
        return len(self.used)

    @property
    def names(self) -> List[str]:
        """Official names of the used classes, in object-id order."""
        return [c.name for c in self.used]

    def lookup(self, name: str) -> ObjectClass:
        """Any class (used or not) by name; raises UnknownNameError."""
        key = normalise_name(name)
        cls = self._by_key.get(key) or self._by_key.get(key.replace("_", ""))
        if cls is None:
            raise UnknownNameError("unknown object class %r; valid classes: %s"
                                   % (name, ", ".join(self.names)))
        return cls

    def object_id(self, name: str) -> int:
        """Object id of a used class; raises UnknownNameError for unknown or unused ones."""
        cls = self.lookup(name)
        if cls.object_id is None:
            raise UnknownNameError("object class %r is not used by the search (thesis "
                                   "Table 5.1); valid classes: %s"
                                   % (name, ", ".join(self.names)))
        return cls.object_id

    def name(self, object_id: int) -> str:
        if not 0 <= object_id < len(self.used):
            raise UnknownNameError("object id %d out of range 0..%d"
                                   % (object_id, len(self.used) - 1))
        return self.used[object_id].name

    def darknet_index(self, object_id: int) -> int:
        return self.used[object_id].darknet_index


class RoomTypeVocabulary:
    """The 60 indoor room types, ids 0..59, with Places205/365 output indexes."""

    def __init__(self, path: Optional[str] = None,
                 places205_index: Optional[str] = None,
                 places365_index: Optional[str] = None):
        self.path = path or data_path("places205_indoor.txt")
        self.names: List[str] = []
        for line_number, row in _read_rows(self.path):
            name = row[0].strip()
            if name in self.names:
                raise ValueError("%s: line %d: duplicate room type %r"
                                 % (self.path, line_number, name))
            self.names.append(name)
        self._by_key = {normalise_name(n): i for i, n in enumerate(self.names)}
        self._by_key.update({normalise_name(n).replace("_", ""): i
                             for i, n in enumerate(self.names)})
        self.places205 = _places_index(places205_index
                                       or data_path("places", "categoryIndex_places205.txt"))
        self.places365 = _places_index(places365_index
                                       or data_path("places", "categories_places365.txt"))
        missing = [n for n in self.names if n not in self.places205]
        if missing:
            raise ValueError("room types not in the Places205 index: %s" % missing)
        # Places205 output index of each room type, in room-type order (Sec. 5.4.2)
        self.places205_indices = [self.places205[n] for n in self.names]

    def __len__(self) -> int:
        return len(self.names)

    def room_id(self, name: str) -> int:
        key = normalise_name(name)
        idx = self._by_key.get(key, self._by_key.get(key.replace("_", "")))
        if idx is None:
            raise UnknownNameError("unknown room type %r; valid room types: %s"
                                   % (name, ", ".join(self.names)))
        return idx

    def name(self, room_id: int) -> str:
        if not 0 <= room_id < len(self.names):
            raise UnknownNameError("room type id %d out of range 0..%d"
                                   % (room_id, len(self.names) - 1))
        return self.names[room_id]


def _places_index(path: str) -> Dict[str, int]:
    """``/k/kitchen 112`` lines -> {"kitchen": 112}; nested names keep their tail
    (``/b/bedroom`` -> bedroom, ``/d/dinette/home`` -> dinette/home, also reachable as
    ``dinette`` when no plain ``dinette`` exists)."""
    index: Dict[str, int] = {}
    with open(path, encoding="utf-8") as handle:
        for line in handle:
            parts = line.split()
            if len(parts) != 2:
                continue
            label = parts[0].split("/", 2)[2] if parts[0].count("/") >= 2 else parts[0]
            index[label] = int(parts[1])
    for label, value in list(index.items()):
        # the thesis names a sub-category by its head: bakery/shop -> bakery
        index.setdefault(label.split("/")[0], value)
    return index


@functools.lru_cache(maxsize=None)
def objects() -> ObjectVocabulary:
    """The package's object vocabulary (cached)."""
    return ObjectVocabulary()


@functools.lru_cache(maxsize=None)
def room_types() -> RoomTypeVocabulary:
    """The package's room-type vocabulary (cached)."""
    return RoomTypeVocabulary()


def validate_object_names(names: Sequence[str]) -> List[int]:
    """Object ids of several names, raising on the first unknown one."""
    vocab = objects()
    return [vocab.object_id(n) for n in names]
