"""Reader for CARMEN laser logs (``FLASER`` lines), plain or gzip-compressed.

``FLASER n r_1..r_n x y theta odom_x odom_y odom_theta ipc_timestamp hostname logger_timestamp``:
n beams over 180 deg starting at -90 deg; x y theta is the (raw) odometry pose. Scans are kept
in file order: the Intel log's timestamps repeat and step backwards, so never sort them.
"""
from __future__ import annotations

import gzip
from dataclasses import dataclass
from pathlib import Path

import numpy as np


@dataclass(frozen=True)
class CarmenLog:
    stamps: np.ndarray    # (N,) ipc timestamps [s], file order
    odometry: np.ndarray  # (N, 3) x, y, theta [m, m, rad]
    ranges: np.ndarray    # (N, B) ranges [m]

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
