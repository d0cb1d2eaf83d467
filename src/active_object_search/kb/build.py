"""KB (Eq. 5.1) from labelled photos: the shipped knowledge base.

P_i(r) comes from each photo's human scene label through the scene mapping, P_i(o) from
the detector's confidences (Eq. 5.2). Every entry is smoothed with a prior of
``prior_images`` pseudo-images so that none is 0 or 1, and room types with fewer than
``min_images`` effective images take their prior from related types (``estimation_kin``)
and are flagged as estimated. See docs/knowledge_base.md.
"""
from __future__ import annotations

import dataclasses
from typing import Dict, Optional, Tuple

import numpy as np

from active_object_search.core.vocab import room_types
from active_object_search.kb.equations import (kb_ratio, kb_sums, object_presence,
                                               smoothed_kb)
from active_object_search.kb.options import KbBuildOptions
from active_object_search.kb.sources import Detections, KbSourceError, SceneMapping


@dataclasses.dataclass(frozen=True)
class KbBuild:
    kb: np.ndarray             # (60, 61) smoothed KB, strictly inside (0, 1)
    raw: np.ndarray            # (60, 61) Eq. 5.1 without smoothing (NaN: no images)
    images: np.ndarray         # (60,) effective images sum_i P_i(r)
    estimated: np.ndarray      # (60,) bool: fewer than min_images effective images
    overall_rate: np.ndarray   # (61,) overall indoor rate of each object
    kin: Dict[int, Tuple[int, ...]]


def overall_rate(numerator: np.ndarray, denominator: np.ndarray) -> np.ndarray:
    """Rate of each object over all mapped images, with a Jeffreys prior (half an image
    with, half without) so that it lies strictly inside (0, 1)."""
    return (numerator.sum(axis=0) + 0.5) / (denominator.sum() + 1.0)


def kb_from_sums(numerator: np.ndarray, denominator: np.ndarray,
                 kin: Dict[int, Tuple[int, ...]],
                 options: KbBuildOptions) -> KbBuild:
    """Smoothed KB from the sums of Eq. 5.1 (see the module docstring)."""
    n_rooms = numerator.shape[0]
    p_all = overall_rate(numerator, denominator)
    base = smoothed_kb(numerator, denominator, p_all, options.prior_images)
    estimated = denominator < options.min_images
    prior = np.broadcast_to(p_all, numerator.shape).copy()
    for room, related in sorted(kin.items()):
        if not related or not estimated[room]:
            continue  # kin only stand in for types with few images
        sparse = [r for r in related if estimated[r]]
        if sparse:
            names = room_types()
            raise KbSourceError("kin of %s must be well sampled, but %s have fewer than %g "
                                "images" % (names.name(room),
                                            ", ".join(names.name(r) for r in sparse),
                                            options.min_images))
        kin_rate = base[list(related)].mean(axis=0)
        prior[room] = options.kin_weight * kin_rate + (1.0 - options.kin_weight) * p_all
    kb = smoothed_kb(numerator, denominator, prior, options.prior_images)
    assert kb.shape == (n_rooms, numerator.shape[1])
    return KbBuild(kb, kb_ratio(numerator, denominator), denominator.copy(), estimated,
                   p_all, dict(kin))


def build_from_detections(detections: Detections, mapping: SceneMapping,
                          kin: Dict[int, Tuple[int, ...]],
                          options: Optional[KbBuildOptions] = None) -> KbBuild:
    """The shipped KB: Eq. 5.1 over the labelled photos, smoothed and estimated."""
    options = options or KbBuildOptions()
    place = mapping.place_probabilities(detections.labels())
    presence = object_presence(detections.confidences, options.detection_threshold)
    numerator, denominator = kb_sums(place, presence)
    return kb_from_sums(numerator, denominator, kin, options)
