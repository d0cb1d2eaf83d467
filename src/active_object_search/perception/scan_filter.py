"""Laser scan preprocessing for the mapping (thesis 6.2, figure 6.2, green and red).

Beams at both ends of the field of view see parts of the robot and are cut off; invalid
readings (NaN, inf, outside ``[range_min, range_max]``) are ignored (NaN in the output),
except in every fifth scan, where they are set to the maximum range so that the mapping
can clear space with them (the thesis' trade-off between "no echo" and "no return").
"""
from __future__ import annotations

import dataclasses
import math
from typing import Tuple

import numpy as np

from active_object_search.core.params import param


@dataclasses.dataclass(frozen=True)
class ScanFilterOptions:
    # Figure 6.2: the robot's own parts are visible at both ends of the 240 deg field.
    trim_deg_each_side: float = param(10.0, "deg", lo=0.0, hi=179.0, section="6.2",
                                      doc="degrees cut off at each end of the scan")
    max_range_every_nth: int = param(5, "scans", lo=0, section="6.2",
                                     doc="invalid readings of every n-th scan become "
                                         "range_max (0: never)")


@dataclasses.dataclass
class FilteredScan:
    angle_min: float
    angle_max: float
    ranges: np.ndarray      # float32; NaN = ignore this beam
    first_beam: int         # index of the first kept beam in the input scan
    set_to_max: int         # beams set to range_max in this scan
    ignored: int            # invalid beams left as NaN


def valid_mask(ranges: np.ndarray, range_min: float, range_max: float) -> np.ndarray:
    """Beams with a real echo: finite and inside [range_min, range_max)."""
    r = np.asarray(ranges, dtype=np.float64)
    with np.errstate(invalid="ignore"):
        return np.isfinite(r) & (r >= range_min) & (r < range_max)


def trim_count(angle_increment: float, trim_deg: float) -> int:
    """Number of beams that fall inside ``trim_deg`` at one end of the scan."""
    if angle_increment <= 0.0 or not math.isfinite(angle_increment):
        raise ValueError("scan angle_increment must be positive and finite, got %r"
                         % angle_increment)
    beams = math.radians(trim_deg) / angle_increment
    if not math.isfinite(beams):       # a denormal increment: an infinite beam count
        raise ValueError("scan angle_increment %r is too small to trim %g deg"
                         % (angle_increment, trim_deg))
    return int(math.floor(beams + 1e-9))


_FLOAT32_MAX = float(np.finfo(np.float32).max)


def check_angles(first: float, last: float, angle_min: float) -> None:
    """ValueError unless the first and last kept beams have angles that are finite as
    the float32 fields of the published LaserScan (a NaN or inf angle_min, or angles so
    large that they overflow: angle_increment 3.4e38 makes angle_max 6.8e38)."""
    if not (abs(first) <= _FLOAT32_MAX and abs(last) <= _FLOAT32_MAX):
        raise ValueError("scan angles are not finite as float32 (angle_min %r, kept beams "
                         "from %r to %r)" % (angle_min, first, last))


def filter_scan(ranges: np.ndarray, angle_min: float, angle_increment: float,
                range_min: float, range_max: float, scan_index: int,
                options: ScanFilterOptions) -> FilteredScan:
    """Thesis 6.2 scan_filter on one scan; ``scan_index`` counts scans from 0."""
    r = np.asarray(ranges, dtype=np.float64)
    if r.ndim != 1:
        raise ValueError("ranges must be one-dimensional, got shape %s" % (r.shape,))
    if not (math.isfinite(range_max) and range_max > 0.0):
        raise ValueError("scan range_max must be positive and finite, got %r" % range_max)
    k = trim_count(angle_increment, options.trim_deg_each_side)
    if 2 * k >= r.size:
        raise ValueError("trimming %d beams at each end leaves nothing of a %d-beam scan"
                         % (k, r.size))
    first = angle_min + k * angle_increment
    check_angles(first, first + (r.size - 2 * k - 1) * angle_increment, angle_min)
    kept = r[k:r.size - k]
    ok = valid_mask(kept, range_min, range_max)
    out = np.where(ok, kept, np.nan).astype(np.float32)
    n = options.max_range_every_nth
    set_to_max = 0
    if n > 0 and scan_index % n == 0:
        out[~ok] = np.float32(range_max)
        set_to_max = int((~ok).sum())
    return FilteredScan(angle_min=first,
                        angle_max=first + (kept.size - 1) * angle_increment,
                        ranges=out, first_beam=k, set_to_max=set_to_max,
                        ignored=int((~ok).sum()) - set_to_max)


def scan_angles(angle_min: float, angle_increment: float, count: int) -> np.ndarray:
    """Beam angles of a scan."""
    return angle_min + angle_increment * np.arange(count, dtype=np.float64)


def scan_points(ranges: np.ndarray, angle_min: float, angle_increment: float,
                range_min: float, range_max: float) -> Tuple[np.ndarray, np.ndarray]:
    """Valid beams as (N, 2) points in the scan frame, and the indexes of those beams."""
    r = np.asarray(ranges, dtype=np.float64)
    ok = valid_mask(r, range_min, range_max)
    idx = np.nonzero(ok)[0]
    a = angle_min + angle_increment * idx
    return np.stack([r[idx] * np.cos(a), r[idx] * np.sin(a)], axis=1), idx
