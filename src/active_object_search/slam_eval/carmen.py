"""Reader for CARMEN laser logs (``FLASER`` lines), plain or gzip-compressed.

``FLASER n r_1..r_n x y theta odom_x odom_y odom_theta ipc_timestamp hostname logger_timestamp``:
x y theta is the (raw) odometry pose. A FLASER line does not say where its beams point, so
``beam_layout`` infers it from n (the same table as the C++ reader, ``flaserBeamLayout``).
Scans are kept in file order: the Intel log's timestamps repeat and step backwards, so never
sort them.
"""
from __future__ import annotations

import gzip
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np


@dataclass(frozen=True)
class BeamLayout:
    angle_min: float        # first beam [rad], laser frame
    angle_increment: float  # between beams [rad]
    known: bool             # the count is one of the table's (else a guess: 180 deg)


def beam_layout(beams: int) -> BeamLayout:
    """Beam angles of an n-beam FLASER line (GMapping's CARMEN reader uses the same table):
    180/181 beams 1 deg apart from -90 deg (SICK at 1 deg; 180: the Intel log, -90..89);
    360/361 beams 0.5 deg apart from -90 deg (SICK at 0.5 deg over 180 deg; 361: the MIT
    CSAIL log, -90..+90); 540/541 beams 0.5 deg apart from -135 deg (270 deg); 682/683/769
    beams 360/1024 deg apart centred on 0 (Hokuyo URG steps); any other count over 180 deg,
    -90..+90 inclusive, with ``known`` False."""
    deg = math.pi / 180.0
    if beams in (180, 181):
        return BeamLayout(-90.0 * deg, 1.0 * deg, True)
    if beams in (360, 361):
        return BeamLayout(-90.0 * deg, 0.5 * deg, True)
    if beams in (540, 541):
        return BeamLayout(-135.0 * deg, 0.5 * deg, True)
    if beams in (682, 683, 769):
        inc = 360.0 / 1024.0 * deg
        return BeamLayout(-0.5 * (beams - 1) * inc, inc, True)
    return BeamLayout(-90.0 * deg, math.pi / (beams - 1) if beams > 1 else 0.0, False)


@dataclass(frozen=True)
class CarmenLog:
    stamps: np.ndarray    # (N,) ipc timestamps [s], file order
    odometry: np.ndarray  # (N, 3) x, y, theta [m, m, rad]
    ranges: np.ndarray    # (N, B) ranges [m]

    @property
    def layout(self) -> BeamLayout:
        """The beam angles inferred from the beam count (``beam_layout``)."""
        return beam_layout(self.ranges.shape[1])

    @property
    def duration(self) -> float:
        """Log duration [s]: last minus first timestamp."""
        return float(self.stamps[-1] - self.stamps[0]) if len(self.stamps) else 0.0


class CarmenFormatError(ValueError):
    pass


def read_carmen(path: str | Path) -> CarmenLog:
    """Read every FLASER line of a CARMEN log; raises CarmenFormatError naming the line."""
    path = Path(path)
    opener = gzip.open if path.suffix == ".gz" else open
    stamps: list[float] = []
    odom: list[tuple[float, float, float]] = []
    ranges: list[list[float]] = []
    with opener(path, "rt") as f:
        for line_no, line in enumerate(f, 1):
            if not line.startswith("FLASER "):
                continue
            tok = line.split()
            try:
                n = int(tok[1])
                if n < 1:
                    raise CarmenFormatError(f"beam count {n} is not positive")
                if len(tok) < 2 + n + 7:
                    raise CarmenFormatError(f"expected {2 + n + 7} fields, got {len(tok)}")
                r = [float(v) for v in tok[2:2 + n]]
                x, y, th = (float(v) for v in tok[2 + n:5 + n])
                stamp = float(tok[8 + n])
            except (ValueError, IndexError) as e:
                raise CarmenFormatError(f"{path}:{line_no}: malformed FLASER line: {e}") from e
            if ranges and len(r) != len(ranges[0]):
                raise CarmenFormatError(
                    f"{path}:{line_no}: {len(r)} beams, earlier lines had {len(ranges[0])}")
            stamps.append(stamp)
            odom.append((x, y, th))
            ranges.append(r)
    if not stamps:
        raise CarmenFormatError(f"{path}: no FLASER lines")
    return CarmenLog(np.asarray(stamps), np.asarray(odom, dtype=float),
                     np.asarray(ranges, dtype=float))
