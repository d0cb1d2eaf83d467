"""The search task's own 3D map and Object-Map of the searched class (thesis 5.7.4,
6.7.4, listing 6.21).

As in the thesis, the search task maps for the robot pose only (localisation is good
enough after exploration) and only the searched class, from the VisionResult samples
instead of the point cloud. Each voxel keeps its own update count (the number of images
whose samples fell into it), so cells seen during exploration are not already "seen
enough" when the search starts (the listing 6.23 threshold uses these counts, not the
mapping node's). The object probability follows the mapping's Eq. 5.3-5.5 with the
sample's probability of the searched class, a detection-free sample's evidence scaled by
the class' range weight (core.detection_range; an image counts for a voxel by the highest
weight of its samples there, so views from too far do not make a voxel "seen enough").

When is a voxel searched? Listing 6.23: after ``threshold`` updates (20, "set after
tests"; the ``updates`` rule, :meth:`SearchObjectMap.exhausted` without a detection
rate). With the class' per-image detection rate r (``detection_rates`` of
config/detection_ranges.yaml; beyond the thesis, docs/low_level_planner.md, "When is a
surface searched") each image instead adds its miss evidence -ln(1 - r w) (w: the
image's range weight there) and the voxel is searched once the probability that every
image so far missed an object in it, prod (1 - r w), falls to ``miss_probability``.
With ``direction_miss`` q > 0 (beyond the thesis; docs/low_level_planner.md, "Misses from
one side") the miss evidence is kept per direction sector of the camera as seen from the
voxel, and a clutter the search's own map cannot resolve (a cup 0.1 m in front of a mouse)
may hide the object from a whole sector with probability q: the probability that every
image missed is then prod over sectors s of (q + (1 - q) exp(-E_s)), so views from one side
alone never take it below q.
Voxels are stored sparsely in sorted arrays
keyed by their world indices (vectorised merges, no per-voxel loops).

Which voxels hide what lies behind them (the line of sight of the view evaluation,
beyond the thesis; docs/low_level_planner.md, "What hides a surface")? A voxel a sample
ended in is not yet an obstacle: samples placed a little off by the pose estimate land in
the free space in front of a surface (in `home` the wall above the counter, seen from
1-2 m, filled the voxel layer over the whole counter top). Given the camera position of
an image, :meth:`SearchObjectMap.integrate` also counts, per voxel, the images whose
sample rays passed through it without ending there, and :meth:`SearchObjectMap.occupied`
is OctoMap's occupancy rule over those counts: hits and passes weigh the log-odds of
liboctomap's default hit and miss probabilities (0.7 and 0.4).
"""
from __future__ import annotations

from typing import Optional, Tuple

import numpy as np

from active_object_search.core.detection_range import attenuated_miss
from active_object_search.planning.low_level.seen_maps import sector_of

_OFF = 1 << 20
_BITS = 21
# liboctomap's default sensor model (OcTree prob_hit 0.7, prob_miss 0.4) in log-odds
LOGODDS_HIT = float(np.log(0.7 / 0.3))
LOGODDS_MISS = float(np.log(0.4 / 0.6))


def voxel_keys(points: np.ndarray, resolution: float) -> np.ndarray:
    """int64 keys of the voxels holding (N, 3) points."""
    idx = np.floor(np.asarray(points, dtype=float) / resolution).astype(np.int64) + _OFF
    return (idx[:, 0] << (2 * _BITS)) | (idx[:, 1] << _BITS) | idx[:, 2]


def key_indices(keys: np.ndarray) -> np.ndarray:
    """(N, 3) integer voxel indices of ``keys``."""
    mask = (1 << _BITS) - 1
    k = np.asarray(keys, dtype=np.int64)
    return np.stack([(k >> (2 * _BITS)) & mask, (k >> _BITS) & mask, k & mask],
                    axis=1) - _OFF


def inverse_sensor_model(p: np.ndarray, v_hit: float, v_miss: float) -> np.ndarray:
    """Eq. 5.5 for one sample: V_hit P(O_s|I) + V_miss (1 - P(O_s|I))."""
    p = np.asarray(p, dtype=float)
    return v_hit * p + v_miss * (1.0 - p)


def object_update(previous: np.ndarray, sensor: np.ndarray, prior: float) -> np.ndarray:
    """Eq. 5.3 with the normaliser Z of Eq. 5.4."""
    hit = sensor * previous / prior
    miss = (1.0 - sensor) * (1.0 - previous) / (1.0 - prior)
    return hit / (hit + miss)


class SearchObjectMap:
    """Sparse voxels: sorted keys, update counts and P(O_c^o | I, x, occ_c)."""

    def __init__(self, resolution: float, prior: float, v_hit: float,
                 v_miss: float, detection_rate: Optional[float] = None,
                 miss_probability: float = 0.02, direction_sectors: int = 8,
                 direction_miss: float = 0.0) -> None:
        if not (resolution > 0.0 and 0.0 < prior < 1.0):
            raise ValueError("SearchObjectMap: resolution > 0 and 0 < prior < 1 expected, "
                             "got %r, %r" % (resolution, prior))
        if detection_rate is not None and not 0.0 < detection_rate <= 1.0:
            raise ValueError("SearchObjectMap: detection rate in (0, 1] expected, got %r"
                             % (detection_rate,))
        if not 0.0 < miss_probability < 1.0:
            raise ValueError("SearchObjectMap: miss probability in (0, 1) expected, got %r"
                             % (miss_probability,))
        if int(direction_sectors) < 1 or not 0.0 <= direction_miss < 1.0:
            raise ValueError("SearchObjectMap: direction sectors >= 1 and direction miss "
                             "in [0, 1) expected, got %r, %r"
                             % (direction_sectors, direction_miss))
        self.direction_sectors = int(direction_sectors)
        self.direction_miss = float(direction_miss)
        self.detection_rate = detection_rate
        self.miss_probability = miss_probability
        self.resolution = resolution
        self.prior = prior
        self.v_hit = v_hit
        self.v_miss = v_miss
        self.keys = np.zeros(0, dtype=np.int64)
        self.counts = np.zeros(0, dtype=float)
        # sum of -ln(1 - r w) (r: the rate) per direction sector of the camera seen from
        # the voxel; :attr:`evidence` is its sum over the sectors
        self.sector_evidence = np.zeros((0, self.direction_sectors), dtype=float)
        self.prob = np.zeros(0, dtype=float)
        self.peak = np.zeros(0, dtype=float)         # highest sample probability so far
        self.hits = np.zeros(0, dtype=np.int64)      # images whose samples ended here
        self.pass_keys = np.zeros(0, dtype=np.int64)  # voxels sample rays passed through
        self.pass_counts = np.zeros(0, dtype=np.int64)
        self.images = 0

    def integrate(self, points: np.ndarray, p_target: np.ndarray,
                  weights: Optional[np.ndarray] = None,
                  origin: Optional[np.ndarray] = None) -> int:
        """One image: (N, 3) sample points in the map frame with the searched class'
        probability each and optionally its range weight (1 when None); non-finite
        samples, and samples beyond the keys' reach (+-2^20 voxels, which would alias
        to other voxels), are skipped (their number is returned). ``origin``: the
        camera's position in the map frame; with it the voxels the sample rays pass
        through are counted (:meth:`occupied`)."""
        pts = np.asarray(points, dtype=float).reshape(-1, 3)
        p = np.asarray(p_target, dtype=float).reshape(-1)
        w = np.ones(len(p)) if weights is None else \
            np.asarray(weights, dtype=float).reshape(-1)
        if len(pts) != len(p) or len(w) != len(p):
            raise ValueError("SearchObjectMap.integrate: %d points, %d probabilities, %d "
                             "weights" % (len(pts), len(p), len(w)))
        with np.errstate(invalid="ignore"):
            inside = np.all(np.abs(pts / self.resolution) < _OFF - 1, axis=1)
        good = inside & np.isfinite(p) & np.isfinite(w)      # (inside: finite too)
        bad = int(np.count_nonzero(~good))
        pts, p, w = pts[good], np.clip(p[good], 0.0, 1.0), np.clip(w[good], 0.0, 1.0)
        self.images += 1
        if not len(pts):
            return bad
        keys, inv = np.unique(voxel_keys(pts, self.resolution), return_inverse=True)
        if origin is not None and np.all(np.isfinite(origin)):
            self._count_passes(np.asarray(origin, dtype=float).reshape(3), pts, keys)
        sensor = np.zeros(len(keys))
        seen = np.zeros(len(keys))
        # Eq. 5.5: the highest sample of the voxel (misses scaled by the range weight)
        term = attenuated_miss(inverse_sensor_model(p, self.v_hit, self.v_miss), w,
                               self.prior)
        np.maximum.at(sensor, inv, term)
        np.maximum.at(seen, inv, w)
        peak = np.zeros(len(keys))
        np.maximum.at(peak, inv, p)
        new = ~np.isin(keys, self.keys)
        if new.any():
            all_keys = np.concatenate([self.keys, keys[new]])
            order = np.argsort(all_keys, kind="stable")
            self.keys = all_keys[order]
            self.counts = np.concatenate([self.counts,
                                          np.zeros(int(new.sum()))])[order]
            self.sector_evidence = np.concatenate(
                [self.sector_evidence,
                 np.zeros((int(new.sum()), self.direction_sectors))])[order]
            self.prob = np.concatenate([self.prob, np.full(int(new.sum()),
                                                           self.prior)])[order]
            self.hits = np.concatenate([self.hits,
                                        np.zeros(int(new.sum()), np.int64)])[order]
            self.peak = np.concatenate([self.peak, np.zeros(int(new.sum()))])[order]
        at = np.searchsorted(self.keys, keys)
        self.counts[at] += seen
        self.hits[at] += 1
        self.peak[at] = np.maximum(self.peak[at], peak)
        if self.detection_rate is not None:
            with np.errstate(divide="ignore"):      # r w = 1: certain, evidence inf
                miss = -np.log1p(-self.detection_rate * seen)
            self.sector_evidence[at, self._sectors(keys, origin)] += miss
        self.prob[at] = object_update(self.prob[at], sensor, self.prior)
        return bad

    @property
    def evidence(self) -> np.ndarray:
        """Per stored voxel: the miss evidence of all images, sum of -ln(1 - r w)."""
        return self.sector_evidence.sum(axis=1)

    def _sectors(self, keys: np.ndarray, origin: Optional[np.ndarray]) -> np.ndarray:
        """Direction sector of the camera seen from each voxel of ``keys`` (sector s
        centred on heading s 2 pi / sectors, as the seen maps'); 0 for all without a
        camera position (all images then count as one direction)."""
        if origin is None or self.direction_sectors == 1 or \
                not np.all(np.isfinite(origin)):
            return np.zeros(len(keys), dtype=np.int64)
        o = np.asarray(origin, dtype=float).reshape(3)
        c = (key_indices(keys) + 0.5) * self.resolution
        return sector_of(np.arctan2(o[1] - c[:, 1], o[0] - c[:, 0]), self.direction_sectors)

    def miss_chance(self) -> np.ndarray:
        """Per stored voxel: the probability that every image so far missed an object in
        it, prod (1 - r w) = exp(-evidence); with ``direction_miss`` q > 0 prod over
        direction sectors of (q + (1 - q) exp(-E_s)) (a sector never looked from: 1)."""
        if self.direction_miss <= 0.0:
            return np.exp(-self.evidence)
        q = self.direction_miss
        return np.exp(np.sum(np.log(q + (1.0 - q) * np.exp(-self.sector_evidence)),
                             axis=1))

    def _count_passes(self, origin: np.ndarray, pts: np.ndarray,
                      hit_keys: np.ndarray) -> None:
        """+1 for every voxel the rays camera -> sample of one image pass through (each
        ray sampled every half voxel, stopping half a voxel before its end), except the
        voxels a sample of the same image ended in (as OctoMap's computeUpdate: a voxel
        hit in a scan is not also cleared by it)."""
        step = 0.5 * self.resolution
        ray = pts - origin[None, :]
        length = np.linalg.norm(ray, axis=1)
        n = np.floor((length - step) / step).astype(np.int64)
        n = np.maximum(n, 0)
        if not n.sum():
            return
        which = np.repeat(np.arange(len(pts)), n)
        k = np.arange(int(n.sum())) - np.repeat(np.cumsum(n) - n, n) + 1
        t = (k * step) / length[which]
        along = origin[None, :] + ray[which] * t[:, None]
        passed = np.unique(voxel_keys(along, self.resolution))
        passed = passed[~np.isin(passed, hit_keys, assume_unique=True)]
        new = ~np.isin(passed, self.pass_keys, assume_unique=True)
        if new.any():
            all_keys = np.concatenate([self.pass_keys, passed[new]])
            order = np.argsort(all_keys, kind="stable")
            self.pass_keys = all_keys[order]
            self.pass_counts = np.concatenate(
                [self.pass_counts, np.zeros(int(new.sum()), np.int64)])[order]
        self.pass_counts[np.searchsorted(self.pass_keys, passed)] += 1

    def passes_at(self, keys: np.ndarray) -> np.ndarray:
        """Images whose sample rays passed through ``keys`` (0 where none did)."""
        keys = np.asarray(keys, dtype=np.int64)
        if not len(self.pass_keys):
            return np.zeros(len(keys), dtype=np.int64)
        at = np.clip(np.searchsorted(self.pass_keys, keys), 0, len(self.pass_keys) - 1)
        return np.where(self.pass_keys[at] == keys, self.pass_counts[at], 0)

    def occupied(self) -> np.ndarray:
        """bool per stored voxel: a surface that hides what lies behind it, by OctoMap's
        rule: hits x logit(0.7) + passes x logit(0.4) > 0 (a voxel hit once needs fewer
        than 2.09 passes per hit to stay; without camera positions every hit voxel)."""
        return self.hits * LOGODDS_HIT + self.passes_at(self.keys) * LOGODDS_MISS > 0.0

    def exhausted(self, threshold: int) -> np.ndarray:
        """bool per stored voxel: searched enough. Without a detection rate listing
        6.23's rule, ``threshold`` updates (range-weighted); with one, the probability
        that every image missed an object there (:meth:`miss_chance`) is at most
        ``miss_probability`` (``threshold`` unused)."""
        if self.detection_rate is None:
            return self.counts >= threshold
        if self.direction_miss <= 0.0:
            return self.evidence >= -np.log(self.miss_probability)
        return self.miss_chance() <= self.miss_probability

    def exhausted_at(self, keys: np.ndarray, threshold: int) -> np.ndarray:
        """:meth:`exhausted` for ``keys`` (False for voxels never updated)."""
        keys = np.asarray(keys, dtype=np.int64)
        if not len(self.keys):
            return np.zeros(len(keys), dtype=bool)
        at = np.clip(np.searchsorted(self.keys, keys), 0, len(self.keys) - 1)
        return (self.keys[at] == keys) & self.exhausted(threshold)[at]

    def counts_at(self, keys: np.ndarray) -> np.ndarray:
        """Update counts of ``keys`` (0 for voxels never updated)."""
        keys = np.asarray(keys, dtype=np.int64)
        if not len(self.keys):
            return np.zeros(len(keys))
        at = np.clip(np.searchsorted(self.keys, keys), 0, len(self.keys) - 1)
        return np.where(self.keys[at] == keys, self.counts[at], 0)

    def centres(self, which=None) -> np.ndarray:
        """(n, 3) voxel centres (of the stored voxels ``which`` indexes, or all)."""
        keys = self.keys if which is None else self.keys[which]
        return (key_indices(keys) + 0.5) * self.resolution

    def most_likely(self, min_peak: float = 0.0) -> Optional[Tuple[np.ndarray, float]]:
        """(centre, probability) of the most likely voxel among those where one image's
        sample gave the class at least ``min_peak``; None when there is none."""
        ok = self.peak >= min_peak              # peaks are >= 0: all voxels for 0
        if not ok.any():
            return None
        i = int(np.argmax(np.where(ok, self.prob, -np.inf)))
        return self.centres([i])[0], float(self.prob[i])
