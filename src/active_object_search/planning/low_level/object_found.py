"""Object-found decisions of the low-level planner (thesis 5.7.3, 5.7.4, 6.7.2-6.7.4).

Single image: a high-confidence detection of the searched class (HighConfidenceObjects,
confidence above ``threshold``); its position is the vision node's estimate. Multi image
(search task only): the search's own Object-Map holds a voxel above ``threshold``.
"""
from __future__ import annotations

from typing import Optional, Sequence

import numpy as np

from active_object_search.planning.low_level.search_object_map import SearchObjectMap


def single_image_found(object_types: Sequence[int], confidences: Sequence[float],
                       positions: np.ndarray, target: int,
                       threshold: float) -> Optional[int]:
    """Index of the most confident detection of ``target`` above ``threshold`` with a
    finite position, or None."""
    types = np.asarray(object_types, dtype=int).reshape(-1)
    conf = np.asarray(confidences, dtype=float).reshape(-1)
    pos = np.asarray(positions, dtype=float).reshape(-1, 3)
    n = min(len(types), len(conf), len(pos))
    if n == 0:
        return None
    ok = (types[:n] == target) & (conf[:n] > threshold) & np.all(np.isfinite(pos[:n]),
                                                                 axis=1)
    if not ok.any():
        return None
    return int(np.argmax(np.where(ok, conf[:n], -np.inf)))


def multi_image_found(object_map: SearchObjectMap, threshold: float,
                      min_detection: float = 0.0) -> Optional[np.ndarray]:
    """Centre of the most likely voxel when its probability exceeds ``threshold``,
    among the voxels where at least one image's sample gave the class ``min_detection``
    or more (beyond the thesis: weak shares alone, a similar class' in each of several
    images of the same fork, do not make a find; docs/low_level_planner.md)."""
    best = object_map.most_likely(min_detection)
    if best is None or not best[1] > threshold:
        return None
    return best[0]
