"""The thesis' own KB pipeline (5.3): run a place classifier over images that carry
COCO-style object annotations and apply Eq. 5.1 with P_i(r) from the classifier and
P_i(o) from the annotations (Eq. 5.2).

The place classifier is any callable ``image -> probabilities``: ``image`` an RGB uint8
array (H, W, 3), the result 60 probabilities over the room types in room-type id order,
or 205 Places205 outputs, which are cut to the 60 indoor types. Either way P_i(r) is the
CNN's distribution over all its places as it comes (Eq. 5.1): it is *not* renormalised to
the indoor types (the vision node does that for a robot image, 5.4.2, where only indoor
types can be true), so an image the CNN takes for an outdoor place weighs little in
Eq. 5.1, and the 60 values of one image sum to at most 1.
"""
from __future__ import annotations

import dataclasses
import json
import logging
import os
from typing import Callable, Dict, List, Mapping, Optional, Sequence, Tuple

import numpy as np

from active_object_search.core.vocab import UnknownNameError, objects, room_types
from active_object_search.kb.equations import kb_sums
from active_object_search.kb.sources import KbSourceError

PlaceClassifier = Callable[[np.ndarray], np.ndarray]
LOG = logging.getLogger(__name__)


@dataclasses.dataclass(frozen=True)
class CocoAnnotations:
    file_names: Tuple[str, ...]
    presence: np.ndarray  # (images, 61): 1 where the image has an annotation of the class


def read_coco_annotations(path: str) -> CocoAnnotations:
    """P_i(o) (Eq. 5.2) from a COCO ``instances_*.json``: 1 if image i has at least one
    annotation of class o. Category names must be COCO names; unused classes are ignored."""
    vocab = objects()
    try:
        with open(path, encoding="utf-8") as handle:
            data = json.load(handle)
    except (OSError, ValueError) as err:
        raise KbSourceError("cannot read COCO annotations %s: %s" % (path, err)) from err
    for key in ("images", "annotations", "categories"):
        if not isinstance(data.get(key), list):
            raise KbSourceError("%s: expected a list under %r" % (path, key))
    category_object: Dict[int, int] = {}
    for cat in data["categories"]:
        try:
            cls = vocab.lookup(str(cat["name"]))
        except UnknownNameError as err:
            raise KbSourceError("%s: category %r: %s" % (path, cat.get("name"), err)) from err
        except KeyError as err:
            raise KbSourceError("%s: category without a name: %r" % (path, cat)) from err
        if cls.object_id is not None:
            category_object[int(cat["id"])] = cls.object_id
    index: Dict[int, int] = {}
    names: List[str] = []
    for img in data["images"]:
        if int(img["id"]) in index:
            raise KbSourceError("%s: image id %s listed twice" % (path, img["id"]))
        index[int(img["id"])] = len(names)
        names.append(str(img["file_name"]))
    presence = np.zeros((len(names), len(vocab)))
    for ann in data["annotations"]:
        image_id, category = int(ann["image_id"]), int(ann["category_id"])
        if image_id not in index:
            raise KbSourceError("%s: annotation %s refers to unknown image %d"
                                % (path, ann.get("id"), image_id))
        if category in category_object:
            presence[index[image_id], category_object[category]] = 1.0
    return CocoAnnotations(tuple(names), presence)


def room_type_probabilities(output: np.ndarray) -> np.ndarray:
    """P_i(r) of Eq. 5.1 over the 60 room types from a classifier output (60 values as
    they are, or 205 Places205 outputs cut to the indoor types), not renormalised: what
    the CNN gives outdoor places is weight the image does not have. A clear error for
    non-finite or negative values or a sum above 1."""
    out = np.asarray(output, dtype=float).reshape(-1)
    rooms = room_types()
    if out.size == len(rooms.places205):
        out = out[rooms.places205_indices]
    elif out.size != len(rooms):
        raise ValueError("place classifier returned %d values; expected %d room-type "
                         "probabilities (or %d Places205 outputs)"
                         % (out.size, len(rooms), len(rooms.places205)))
    if not np.all(np.isfinite(out)) or np.any(out < 0):
        raise ValueError("place classifier returned non-finite or negative probabilities")
    if out.sum() > 1.0 + 1e-6:
        raise ValueError("place classifier returned room-type probabilities summing to "
                         "%.6g; a distribution over places sums to at most 1" % out.sum())
    return out


def classify_images(paths: Sequence[str], classifier: PlaceClassifier
                    ) -> Tuple[np.ndarray, List[int]]:
    """Place probabilities (images, 60) for image files; unreadable files are dropped,
    logged and their indexes returned (their rows are 0: they add nothing to Eq. 5.1)."""
    import cv2  # only this pipeline reads images

    probs = np.zeros((len(paths), len(room_types())))
    dropped: List[int] = []
    for i, path in enumerate(paths):
        bgr = cv2.imread(path, cv2.IMREAD_COLOR)
        if bgr is None:
            LOG.warning("cannot read image %s: dropped", path)
            dropped.append(i)
            continue
        probs[i] = room_type_probabilities(classifier(cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB)))
    return probs, dropped


@dataclasses.dataclass(frozen=True)
class CocoKb:
    numerator: np.ndarray    # (60, 61) sum_i P_i(r) P_i(o)
    denominator: np.ndarray  # (60,) sum_i P_i(r)
    dropped: Tuple[str, ...]  # image files that could not be read


def kb_sums_from_coco(annotations: CocoAnnotations, images_dir: str,
                      classifier: Optional[PlaceClassifier] = None,
                      place_probabilities: Optional[Mapping[str, np.ndarray]] = None
                      ) -> CocoKb:
    """Sums of Eq. 5.1 over a COCO-style dataset. P_i(r) comes from ``classifier`` run on
    each image, or from ``place_probabilities`` (file name -> classifier output) computed
    earlier; exactly one of them must be given."""
    if (classifier is None) == (place_probabilities is None):
        raise ValueError("give exactly one of a place classifier or precomputed place "
                         "probabilities")
    names = annotations.file_names
    if classifier is not None:
        place, dropped_idx = classify_images([os.path.join(images_dir, n) for n in names],
                                             classifier)
    else:
        assert place_probabilities is not None
        missing = [n for n in names if n not in place_probabilities]
        if missing:
            raise KbSourceError("no place probabilities for %d images, e.g. %s"
                                % (len(missing), ", ".join(missing[:5])))
        place = np.stack([room_type_probabilities(place_probabilities[n]) for n in names]) \
            if names else np.zeros((0, len(room_types())))
        dropped_idx = []
    numerator, denominator = kb_sums(place, annotations.presence)
    return CocoKb(numerator, denominator, tuple(names[i] for i in dropped_idx))


def read_place_probabilities(path: str) -> Dict[str, np.ndarray]:
    """A CSV of precomputed classifier outputs: header ``file_name,<room types...>`` (or
    any header), then ``file_name,p_1,...`` per image."""
    out: Dict[str, np.ndarray] = {}
    try:
        with open(path, encoding="utf-8") as handle:
            lines = [line.rstrip("\n") for line in handle if line.strip()]
    except OSError as err:
        raise KbSourceError("cannot read place probabilities %s: %s" % (path, err)) from err
    for line_no, line in enumerate(lines[1:], start=2):
        fields = line.split(",")
        try:
            out[fields[0]] = np.array([float(v) for v in fields[1:]])
        except ValueError as err:
            raise KbSourceError("%s: line %d: %s" % (path, line_no, err)) from err
    return out


def places_cnn_classifier(checkpoint: str, config: Optional[str] = None) -> PlaceClassifier:
    """The vision backend's Places CNN (``perception.cnn.places``) as a place classifier
    for this pipeline: architecture, category list and preprocessing from the ``cnn``
    section of ``config`` (default ``config/perception.yaml``), weights from
    ``checkpoint``; its softmax over all its places (205 or 365) cut to the 60 room types
    (0 for a type the category list lacks), not renormalised (Eq. 5.1 takes the CNN's
    distribution as it comes; the vision node renormalises for robot images, 5.4.2). For
    ``scripts/kb build-coco --classifier
    active_object_search.kb.coco:places_cnn_classifier --classifier-arg CHECKPOINT``."""
    from active_object_search import config_path
    from active_object_search.core.params import load_options
    from active_object_search.perception.cnn.places import (PlacesClassifier,
                                                            PlacesPreprocess,
                                                            room_type_indices)
    from active_object_search.perception.cnn_backend import CnnOptions, default_categories

    options = load_options(CnnOptions, config or config_path("perception.yaml"), "cnn")
    places = PlacesClassifier(
        options.places_architecture, checkpoint,
        options.places_categories or default_categories(options.places_architecture),
        PlacesPreprocess(options.places_input, options.places_scale, options.places_mean,
                         options.places_std, options.places_bgr))
    indices = room_type_indices(places.categories, room_types().names)
    known = indices >= 0

    def classify(rgb: np.ndarray) -> np.ndarray:
        softmax = np.asarray(places.classify(rgb), dtype=float)
        out = np.zeros(len(indices))
        out[known] = softmax[indices[known]]
        return out

    return classify
