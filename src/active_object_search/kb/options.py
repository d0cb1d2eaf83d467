"""Typed options of the knowledge-base tools (thesis 5.3, 5.5.3, 5.5.5)."""
from __future__ import annotations

import dataclasses

from active_object_search.core.params import param


@dataclasses.dataclass(frozen=True)
class KbBuildOptions:
    """Building KB (Eq. 5.1) from labelled photos with detections."""

    detection_threshold: float = param(
        0.5, "confidence", lo=0.0, hi=1.0, section="5.3",
        doc="P_i(o) = 1 (Eq. 5.2) when the detector's confidence for o is at least this; "
            "the shipped source keeps detections >= 0.5 only, so lower values change "
            "nothing")
    prior_images: float = param(
        5.0, "images", lo=0.0, lo_open=True,
        doc="weight of the prior row in pseudo-images: KB = (sum P_i(r) P_i(o) + a p0) / "
            "(sum P_i(r) + a); keeps every entry strictly inside (0, 1) (package's choice)")
    min_images: float = param(
        10.0, "images", lo=0.0,
        doc="room types with fewer effective images (sum of P_i(r)) are flagged estimated "
            "and their prior comes from related types (package's choice)")
    kin_weight: float = param(
        0.8, "", lo=0.0, hi=1.0,
        doc="share of the related types' rates in the prior of an estimated room type; the "
            "rest is the overall indoor rate (package's choice)")


@dataclasses.dataclass(frozen=True)
class KbStarOptions:
    """KB* (Eq. 5.12): per-cell object probability from the per-image KB."""

    n_v: float = param(
        40.0, "cells", lo=1.0, section="5.5.5",
        doc="N_v, cells visible in a typical photo of the source: 40 candidate columns of "
            "0.1 m, chosen so that home1's room probabilities after its exploration have "
            "the magnitude of the thesis' table 7.1 (the value of config/mapping.yaml n_v; "
            "package's choice, the thesis gives none; docs/parameters.md)")


@dataclasses.dataclass(frozen=True)
class RelatednessOptions:
    """Room-type relatedness and the Eq. 5.9 matrix P(R_c | R_I)."""

    v_eq: float = param(
        0.4, "", lo=0.0, hi=1.0, lo_open=True, hi_open=True, section="5.5.3",
        doc="V_eq, the diagonal P(R_c = R_I | R_I) (the value of config/mapping.yaml v_eq; "
            "package's choice, the thesis gives none)")
    embedding_weight: float = param(
        0.5, "", lo=0.0, hi=1.0,
        doc="share of the name-embedding similarity in the room-type similarity; the rest "
            "is the similarity of the KB object profiles (package's choice)")
    temperature: float = param(
        0.1, "", lo=0.0, lo_open=True,
        doc="off-diagonal weights are exp((S - 1) / temperature) before the symmetric "
            "normalisation: smaller concentrates P(R_c | R_I) on the closest types "
            "(package's choice)")
    sinkhorn_tolerance: float = param(
        1e-12, "", lo=0.0, lo_open=True,
        doc="largest row-sum error accepted from the symmetric Sinkhorn scaling")
    sinkhorn_max_iterations: int = param(100000, "", lo=1)
