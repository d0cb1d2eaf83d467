"""How often the searched class was detected during an episode (search_episode's
``detections`` and ``high_confidence``), so a search that missed its object tells whether
the detector never reported it or the search never used what it reported."""
from __future__ import annotations

import numpy as np


class TargetDetections:
    """Counts images whose ``VisionResult`` samples give the searched class at least
    ``threshold`` (samples inside a box of that class carry its probability), and
    high-confidence reports of the class (``HighConfidenceObjects`` entries)."""

    def __init__(self, target: int, threshold: float = 0.3) -> None:
        self.target = int(target)
        self.threshold = threshold
        self.images = 0
        self.detections = 0
        self.high_confidence = 0

    def add_result(self, target_probabilities) -> None:
        """One image: the searched class' probability of each sample (NaN ignored)."""
        p = np.asarray(target_probabilities, dtype=float).reshape(-1)
        self.images += 1
        if np.any(np.nan_to_num(p, nan=0.0) >= self.threshold):
            self.detections += 1

    def add_high_confidence(self, object_types) -> None:
        self.high_confidence += int(np.count_nonzero(np.asarray(object_types, dtype=int)
                                                     == self.target))
