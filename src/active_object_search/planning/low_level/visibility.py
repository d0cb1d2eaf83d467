"""P(vis_c | p) of Eq. 5.33: the visibility model of thesis 5.7.4, Eq. 5.34.

Eq. 5.34 is lost from the thesis; its text says the probability "depends on the angle
between the best view direction and the direction from robot to object". This package
uses a Gaussian of that angle, cut off at 90 degrees (docs/parameters.md):
``exp(-d^2 / (2 sigma^2))`` for ``|d| < pi/2``, 0 beyond. A cell without a best direction
(inside the dilated accessible area, nothing in front of it) is visible from anywhere.
"""
from __future__ import annotations

import numpy as np


def visibility_probability(view_bearing: np.ndarray, best_direction: np.ndarray,
                           sigma: float) -> np.ndarray:
    """Eq. 5.34 (lost; our Gaussian). ``view_bearing``: direction robot -> cell [rad];
    ``best_direction``: the cell's direction-map value (NaN: none)."""
    best = np.asarray(best_direction, dtype=float)
    d = (np.asarray(view_bearing, dtype=float) - best + np.pi) % (2 * np.pi) - np.pi
    vis = np.where(np.abs(d) < np.pi / 2, np.exp(-d * d / (2.0 * sigma * sigma)), 0.0)
    return np.where(np.isnan(best), 1.0, vis)
