"""The thesis' knowledge-base equations, one function each (thesis 5.3, 5.5.5).

All functions are vectorised over images, room types and objects and never modify their
arguments.
"""
from __future__ import annotations

from typing import Tuple

import numpy as np


def object_presence(confidences: np.ndarray, threshold: float) -> np.ndarray:
    """Eq. 5.2: P_i(o) = 1 if object o is in image i (detected with confidence >=
    ``threshold``), else 0. ``confidences`` is (images, objects); NaN counts as absent."""
    conf = np.asarray(confidences, dtype=float)
    with np.errstate(invalid="ignore"):
        return (conf >= threshold).astype(float)


def kb_sums(place_probabilities: np.ndarray,
            presence: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
    """Numerator and denominator of Eq. 5.1: (sum_i P_i(r) P_i(o), sum_i P_i(r)).

    ``place_probabilities`` is (images, room types), ``presence`` (images, objects).
    Returns ((room types, objects), (room types,)).
    """
    pr = np.asarray(place_probabilities, dtype=float)
    po = np.asarray(presence, dtype=float)
    if pr.ndim != 2 or po.ndim != 2 or pr.shape[0] != po.shape[0]:
        raise ValueError("Eq. 5.1: expected (images, room types) and (images, objects) "
                         "arrays with the same number of images, got %s and %s"
                         % (pr.shape, po.shape))
    if not (np.all(np.isfinite(pr)) and np.all(np.isfinite(po))):
        raise ValueError("Eq. 5.1: place probabilities and presences must be finite")
    if np.any(pr < 0):
        raise ValueError("Eq. 5.1: place probabilities must be non-negative")
    return pr.T @ po, pr.sum(axis=0)


def kb_eq_5_1(place_probabilities: np.ndarray, presence: np.ndarray) -> np.ndarray:
    """Eq. 5.1: KB[r, o] = sum_i P_i(r) P_i(o) / sum_i P_i(r).

    A room type whose place probabilities sum to 0 over all images has no defined value:
    its row is NaN (use :func:`smoothed_kb` to fill it).
    """
    return kb_ratio(*kb_sums(place_probabilities, presence))


def kb_ratio(numerator: np.ndarray, denominator: np.ndarray) -> np.ndarray:
    """The ratio of Eq. 5.1 from its sums (:func:`kb_sums`); NaN rows where the
    denominator is 0."""
    numerator = np.asarray(numerator, dtype=float)
    denominator = np.asarray(denominator, dtype=float)
    out = np.full(numerator.shape, np.nan)
    ok = denominator > 0
    out[ok] = numerator[ok] / denominator[ok, None]
    return out


def smoothed_kb(numerator: np.ndarray, denominator: np.ndarray, prior: np.ndarray,
                prior_images: float) -> np.ndarray:
    """Eq. 5.1 with ``prior_images`` pseudo-images distributed as ``prior``:
    (sum_i P_i(r) P_i(o) + a p0[r, o]) / (sum_i P_i(r) + a).

    With a > 0 and 0 < p0 < 1 every entry lies strictly inside (0, 1); with no images of
    a room type its row is the prior. (Package's choice: a Beta prior on each entry.)
    """
    if prior_images <= 0:
        raise ValueError("prior_images must be > 0, got %r" % prior_images)
    prior = np.broadcast_to(np.asarray(prior, dtype=float), np.shape(numerator))
    return ((np.asarray(numerator, dtype=float) + prior_images * prior)
            / (np.asarray(denominator, dtype=float)[:, None] + prior_images))


def kb_star_eq_5_12(kb: np.ndarray, n_v: float) -> np.ndarray:
    """Eq. 5.12: KB*[r, o] = 1 - (1 - KB[r, o])^(1 / N_v), the probability of an object
    of type o in one grid cell of room type r when a typical image shows N_v cells."""
    if not n_v >= 1:
        raise ValueError("Eq. 5.12: N_v must be >= 1 cell, got %r" % n_v)
    kb = np.asarray(kb, dtype=float)
    if np.any((kb < 0) | (kb > 1)):
        raise ValueError("Eq. 5.12: KB entries must lie in [0, 1]")
    # 1 - exp(log(1 - kb) / N_v), written to keep precision for small KB
    with np.errstate(divide="ignore"):
        return -np.expm1(np.log1p(-kb) / n_v)
