"""Parser of R2V / FloorplanTransformation plan files (one element a line).

A line is ``x_min y_min x_max y_max category [n1 [n2]]`` in image pixels (x right,
y down). Walls and doors are line segments from (x_min, y_min) to (x_max, y_max); the
other categories are boxes: fixtures (``cooking_counter``, ``toilet``, ...) and room
labels (``bedroom``, ``kitchen``, ...), a small box inside the room it names.
"""
from __future__ import annotations

import dataclasses
from typing import List, Tuple

import numpy as np

SEGMENT_CATEGORIES = ("wall", "door")
FIXTURE_CATEGORIES = ("cooking_counter", "toilet", "washing_basin", "bathtub", "special")
#: R2V categories that are room labels (``stairs`` is both a label and an icon)
LABEL_CATEGORIES = ("bedroom", "bathroom", "restroom", "kitchen", "living_room",
                    "corridor", "washing_room", "balcony", "entrance", "closet", "PS",
                    "stairs")
IGNORED_CATEGORIES = ("point",)


class R2VParseError(ValueError):
    """A plan file line that is not ``x0 y0 x1 y1 category [n1 [n2]]``."""


@dataclasses.dataclass(frozen=True)
class Box:
    category: str
    box: np.ndarray  # (4,) x_min y_min x_max y_max in px

    @property
    def center(self) -> np.ndarray:
        return np.array([(self.box[0] + self.box[2]) / 2.0, (self.box[1] + self.box[3]) / 2.0])


@dataclasses.dataclass(frozen=True)
class Plan:
    """One parsed plan; segments are (N, 4) arrays x0 y0 x1 y1 in pixels."""
    name: str
    walls: np.ndarray
    doors: np.ndarray
    door_types: np.ndarray     # (M,) the n1 field of each door line (0 when absent)
    labels: Tuple[Box, ...]
    fixtures: Tuple[Box, ...]
    unknown: Tuple[str, ...]   # categories seen but not understood (reported, ignored)


def parse_plan(text: str, name: str = "<plan>") -> Plan:
    """Parse the text of one plan file; raise :class:`R2VParseError` naming the line."""
    walls: List[List[float]] = []
    doors: List[List[float]] = []
    door_types: List[int] = []
    labels: List[Box] = []
    fixtures: List[Box] = []
    unknown: List[str] = []
    for lineno, line in enumerate(text.splitlines(), start=1):
        fields = line.split()
        if not fields:
            continue
        if len(fields) < 5:
            raise R2VParseError("%s:%d: expected 'x0 y0 x1 y1 category [n1 n2]', got %r"
                                % (name, lineno, line.strip()))
        try:
            coords = [float(v) for v in fields[:4]]
        except ValueError:
            raise R2VParseError("%s:%d: coordinates are not numbers: %r"
                                % (name, lineno, line.strip())) from None
        if not np.all(np.isfinite(coords)):
            raise R2VParseError("%s:%d: non-finite coordinate in %r"
                                % (name, lineno, line.strip()))
        cat = fields[4]
        if cat == "wall":
            walls.append(coords)
        elif cat == "door":
            doors.append(coords)
            door_types.append(int(fields[5]) if len(fields) > 5 and fields[5].isdigit() else 0)
        elif cat in LABEL_CATEGORIES:
            labels.append(Box(cat, _ordered(coords)))
        elif cat in FIXTURE_CATEGORIES:
            fixtures.append(Box(cat, _ordered(coords)))
        elif cat in IGNORED_CATEGORIES:
            continue
        else:
            unknown.append(cat)
    return Plan(name, np.array(walls, dtype=float).reshape(-1, 4),
                np.array(doors, dtype=float).reshape(-1, 4),
                np.array(door_types, dtype=int), tuple(labels), tuple(fixtures),
                tuple(sorted(set(unknown))))


def _ordered(coords: List[float]) -> np.ndarray:
    x0, y0, x1, y1 = coords
    return np.array([min(x0, x1), min(y0, y1), max(x0, x1), max(y0, y1)])
