"""Sectors, seen maps, the not-fully-viewed border map and the previous-pose map of the
search task (thesis 6.7.4, figure 5.21).

360 degrees are split into ``sectors``; sector ``s`` is centred on heading
``s * 2 pi / sectors``. Every processed image increments, in the seen maps of the
camera's sector and its two neighbours, the cells within ``seen_range`` in the camera's
horizontal field of view. A border cell is fully viewed when the seen map of its own
outward direction's sector has reached the threshold at the point ``behind`` metres
beyond it (:func:`behind_cells`). The maps keep the history of
camera poses, so a map whose geometry changed (a growing SLAM map) is rebuilt exactly.
"""
from __future__ import annotations

import math
from typing import List, Tuple

import numpy as np

from active_object_search.navigation.grid import GridMap


def sector_of(angle, sectors: int):
    """Sector index of heading(s) ``angle`` [rad]."""
    w = 2.0 * math.pi / sectors
    return np.mod(np.round(np.asarray(angle, dtype=float) / w).astype(int), sectors)


def sector_heading(sector: int, sectors: int) -> float:
    a = sector * 2.0 * math.pi / sectors
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def cone_cells(grid: GridMap, x: float, y: float, yaw: float, max_range: float,
               half_fov: float) -> np.ndarray:
    """(n, 2) (row, col) cells inside the grid whose centres lie within ``max_range`` of
    (x, y) and within ``half_fov`` of ``yaw``."""
    res = grid.resolution
    n = int(math.ceil(max_range / res)) + 1
    centre = grid.world_to_cell(np.array([[x, y]]))[0]
    dr, dc = np.mgrid[-n:n + 1, -n:n + 1]
    cells = np.stack([dr.ravel() + centre[0], dc.ravel() + centre[1]], axis=1)
    cells = cells[grid.inside(cells)]
    pts = grid.cell_to_world(cells)
    vx, vy = pts[:, 0] - x, pts[:, 1] - y
    r = np.hypot(vx, vy)
    off = (np.arctan2(vy, vx) - yaw + np.pi) % (2 * np.pi) - np.pi
    keep = (r <= max_range) & (np.abs(off) <= half_fov) & (r > 0.0)
    return cells[keep]


class SeenMaps:
    """Per-sector counters of how often each cell was in view (6.7.4)."""

    def __init__(self, grid: GridMap, sectors: int, seen_range: float,
                 half_fov: float) -> None:
        self.sectors = sectors
        self.seen_range = seen_range
        self.half_fov = half_fov
        self.history: List[Tuple[float, float, float]] = []
        self.grid = grid
        self.counts = np.zeros((sectors,) + grid.shape, dtype=np.int32)

    def _apply(self, x: float, y: float, yaw: float) -> None:
        cells = cone_cells(self.grid, x, y, yaw, self.seen_range, self.half_fov)
        s = int(sector_of(yaw, self.sectors))
        for k in sorted({(s - 1) % self.sectors, s, (s + 1) % self.sectors}):
            self.counts[k, cells[:, 0], cells[:, 1]] += 1

    def add_view(self, x: float, y: float, yaw: float) -> None:
        self.history.append((x, y, yaw))
        self._apply(x, y, yaw)

    def set_grid(self, grid: GridMap) -> None:
        """Move to a new map geometry (replays the view history when it changed)."""
        if grid.same_geometry(self.grid):
            self.grid = grid
            return
        self.grid = grid
        self.counts = np.zeros((self.sectors,) + grid.shape, dtype=np.int32)
        for view in self.history:
            self._apply(*view)

    def not_fully_viewed(self, border: np.ndarray, direction: np.ndarray,
                         threshold: int, behind: float = 0.0) -> np.ndarray:
        """uint8: border cells whose seen count in their outward direction's sector is
        below ``threshold`` (the thesis' not_fully_viewed_border_map), the count read
        ``behind`` metres beyond the cell along that direction (:func:`behind_cells`)."""
        rows, cols = np.nonzero((border > 0) & np.isfinite(direction))
        out = np.zeros(border.shape, dtype=np.uint8)
        k = sector_of(direction[rows, cols], self.sectors)
        rb, cb = behind_cells(rows, cols, direction, behind, self.grid)
        low = self.counts[k, rb, cb] < threshold
        out[rows[low], cols[low]] = 1
        return out


def behind_cells(rows: np.ndarray, cols: np.ndarray, direction: np.ndarray, behind: float,
                 grid: GridMap) -> Tuple[np.ndarray, np.ndarray]:
    """The cells ``behind`` metres beyond border cells (rows, cols) along their outward
    direction (map frame, ``direction`` map), clipped to the grid. 6.7.4 cuts the seen
    maps to 2.2 m of the camera's 3.5 m because "not the border is of interest, but the
    area behind the border": a border cell counts as viewed when the point 1.3 m behind
    it was in view, which also asks an oblique view to see that point, not only the
    border (choice: docs/low_level_planner.md)."""
    if behind <= 0.0 or not len(rows):
        return rows, cols
    ang = direction[rows, cols] - grid.origin.theta      # grid frame: cols x, rows y
    steps = behind / grid.resolution
    rb = np.clip(np.rint(rows + np.sin(ang) * steps).astype(int), 0, grid.shape[0] - 1)
    cb = np.clip(np.rint(cols + np.cos(ang) * steps).astype(int), 0, grid.shape[1] - 1)
    return rb, cb


class PreviousPoses:
    """Poses images were taken at, per sector (the thesis' previous_pose_maps), kept as
    world poses and rasterised on the sample grid of each evaluation."""

    def __init__(self, sectors: int) -> None:
        self.sectors = sectors
        self.poses: List[Tuple[float, float, float]] = []

    def add(self, x: float, y: float, yaw: float) -> None:
        self.poses.append((x, y, yaw))

    def visited(self, grid: GridMap, step: int) -> np.ndarray:
        """bool (sectors, rows // step + 1, cols // step + 1): sample blocks of ``step``
        cells (and sectors) that hold a previous pose."""
        shape = (self.sectors, grid.shape[0] // step + 1, grid.shape[1] // step + 1)
        out = np.zeros(shape, dtype=bool)
        if not self.poses:
            return out
        p = np.asarray(self.poses, dtype=float)
        cells = grid.world_to_cell(p[:, :2])
        ok = grid.inside(cells)
        s = sector_of(p[ok, 2], self.sectors)
        out[s, cells[ok, 0] // step, cells[ok, 1] // step] = True
        return out
