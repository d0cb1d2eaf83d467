"""Readers of the knowledge base's source files (``data/kb/``).

- the detections CSV: real photos with a human scene label and the confidences of a
  COCO-trained detector (``sources/indoor_scene_coco80_detections.csv``);
- the scene mapping: (dataset, scene label) -> room types with weights P_i(r)
  (``scene_to_room_type.tsv``);
- the estimation kin: related room types for types with few images
  (``estimation_kin.tsv``).

Every reader raises :class:`KbSourceError` naming the file, the line and what was expected.
"""
from __future__ import annotations

import csv
import dataclasses
from typing import Dict, Iterator, List, Sequence, Tuple

import numpy as np

from active_object_search.core.vocab import UnknownNameError, objects, room_types


class KbSourceError(ValueError):
    """A knowledge-base source file that does not have the expected content."""


@dataclasses.dataclass(frozen=True)
class Detections:
    """Per-image scene labels and per-object detector confidences (used classes only)."""

    datasets: Tuple[str, ...]
    images: Tuple[str, ...]
    scenes: Tuple[str, ...]
    confidences: np.ndarray  # (images, 61 used objects), 0 where not detected

    def __len__(self) -> int:
        return len(self.images)

    def labels(self) -> List[Tuple[str, str]]:
        return list(zip(self.datasets, self.scenes))


def read_detections(path: str) -> Detections:
    """The detections CSV: columns ``dataset, image, scene`` then one column per COCO
    class (official names); classes the search does not use are dropped."""
    vocab = objects()
    try:
        handle = open(path, newline="", encoding="utf-8")
    except OSError as err:
        raise KbSourceError("cannot read detections file %s: %s" % (path, err)) from err
    with handle:
        reader = csv.reader(handle)
        try:
            header = next(reader)
        except StopIteration:
            raise KbSourceError("%s: empty file" % path) from None
        if header[:3] != ["dataset", "image", "scene"]:
            raise KbSourceError("%s: expected the columns to start with dataset,image,scene, "
                                "got %r" % (path, header[:3]))
        columns, ids = [], []
        for col, name in enumerate(header[3:], start=3):
            try:
                cls = vocab.lookup(name)
            except UnknownNameError as err:
                raise KbSourceError("%s: column %d: %s" % (path, col + 1, err)) from err
            if cls.object_id is not None:
                columns.append(col)
                ids.append(cls.object_id)
        if sorted(ids) != list(range(len(vocab))):
            missing = sorted(set(range(len(vocab))) - set(ids))
            raise KbSourceError("%s: no column for used classes %s"
                                % (path, [vocab.name(i) for i in missing]))
        datasets, images, scenes, rows = [], [], [], []
        for line_no, row in enumerate(reader, start=2):
            if len(row) != len(header):
                raise KbSourceError("%s: line %d: expected %d fields, got %d"
                                    % (path, line_no, len(header), len(row)))
            try:
                values = [float(row[c]) for c in columns]
            except ValueError as err:
                raise KbSourceError("%s: line %d: %s" % (path, line_no, err)) from err
            datasets.append(row[0])
            images.append(row[1])
            scenes.append(row[2])
            rows.append(values)
    conf = np.zeros((len(rows), len(vocab)))
    if rows:
        conf[:, ids] = np.asarray(rows, dtype=float)
    if not np.all(np.isfinite(conf)) or np.any(conf < 0) or np.any(conf > 1):
        raise KbSourceError("%s: confidences must be finite numbers in [0, 1]" % path)
    return Detections(tuple(datasets), tuple(images), tuple(scenes), conf)


@dataclasses.dataclass(frozen=True)
class SceneMapping:
    """(dataset, scene) -> [(room-type id, weight)], with the image counts and reasons
    the mapping file claims. Labels mapped to "-" have an empty list."""

    targets: Dict[Tuple[str, str], Tuple[Tuple[int, float], ...]]
    claimed_images: Dict[Tuple[str, str], int]
    reasons: Dict[Tuple[str, str], str]

    def place_probabilities(self, labels: Sequence[Tuple[str, str]]) -> np.ndarray:
        """P_i(r) of Eq. 5.1 from each image's scene label: (images, 60 room types).
        Raises when a label is not in the mapping (the file must cover the source)."""
        missing = sorted(set(labels) - set(self.targets))
        if missing:
            raise KbSourceError("scene labels missing from the mapping file: %s"
                                % ", ".join("%s/%s" % m for m in missing))
        out = np.zeros((len(labels), len(room_types())))
        for i, label in enumerate(labels):
            for room, weight in self.targets[label]:
                out[i, room] = weight
        return out


def read_scene_mapping(path: str) -> SceneMapping:
    """Parse ``scene_to_room_type.tsv`` (format in its header comment)."""
    rooms = room_types()
    targets: Dict[Tuple[str, str], Tuple[Tuple[int, float], ...]] = {}
    claimed: Dict[Tuple[str, str], int] = {}
    reasons: Dict[Tuple[str, str], str] = {}
    for line_no, fields in tsv_rows(path):
        if len(fields) != 5:
            raise KbSourceError("%s: line %d: expected 5 tab-separated fields (dataset, "
                                "scene, room types, images, reason), got %d"
                                % (path, line_no, len(fields)))
        dataset, scene, spec, count, reason = fields
        key = (dataset, scene)
        if key in targets:
            raise KbSourceError("%s: line %d: %s/%s listed twice" % (path, line_no, *key))
        parsed: List[Tuple[int, float]] = []
        if spec != "-":
            for item in spec.split(";"):
                name, sep, weight = item.partition(":")
                try:
                    room = rooms.room_id(name)
                    w = float(weight)
                except (UnknownNameError, ValueError) as err:
                    raise KbSourceError("%s: line %d: bad room type %r: %s"
                                        % (path, line_no, item, err)) from err
                if not sep or not 0.0 < w <= 1.0:
                    raise KbSourceError("%s: line %d: weight of %r must be in (0, 1]"
                                        % (path, line_no, item))
                parsed.append((room, w))
            if len({r for r, _ in parsed}) != len(parsed):
                raise KbSourceError("%s: line %d: a room type is repeated" % (path, line_no))
            if sum(w for _, w in parsed) > 1.0 + 1e-9:
                raise KbSourceError("%s: line %d: weights sum to more than 1"
                                    % (path, line_no))
        try:
            claimed[key] = int(count)
        except ValueError as err:
            raise KbSourceError("%s: line %d: image count %r is not an integer"
                                % (path, line_no, count)) from err
        if not reason.strip() and spec != "-" and len(parsed) == 1 \
                and rooms.name(parsed[0][0]) != scene:
            raise KbSourceError("%s: line %d: %s is mapped onto a type of another name "
                                "without a reason" % (path, line_no, scene))
        targets[key] = tuple(parsed)
        reasons[key] = reason
    return SceneMapping(targets, claimed, reasons)


def read_kin(path: str) -> Dict[int, Tuple[int, ...]]:
    """Parse ``estimation_kin.tsv``: room-type id -> ids of its related types."""
    rooms = room_types()
    kin: Dict[int, Tuple[int, ...]] = {}
    for line_no, fields in tsv_rows(path):
        if len(fields) != 3:
            raise KbSourceError("%s: line %d: expected 3 tab-separated fields (room type, "
                                "kin, reason), got %d" % (path, line_no, len(fields)))
        try:
            room = rooms.room_id(fields[0])
            related = () if fields[1] == "-" else tuple(
                rooms.room_id(n) for n in fields[1].split(";"))
        except UnknownNameError as err:
            raise KbSourceError("%s: line %d: %s" % (path, line_no, err)) from err
        if room in kin:
            raise KbSourceError("%s: line %d: %s listed twice" % (path, line_no, fields[0]))
        if room in related:
            raise KbSourceError("%s: line %d: %s is its own kin" % (path, line_no, fields[0]))
        kin[room] = related
    return kin


def tsv_rows(path: str) -> Iterator[Tuple[int, List[str]]]:
    """(line number, tab-separated fields) of each non-blank, non-comment line."""
    try:
        handle = open(path, encoding="utf-8")
    except OSError as err:
        raise KbSourceError("cannot read %s: %s" % (path, err)) from err
    with handle:
        for line_no, line in enumerate(handle, start=1):
            line = line.rstrip("\n")
            if not line.strip() or line.startswith("#"):
                continue
            yield line_no, line.split("\t")
