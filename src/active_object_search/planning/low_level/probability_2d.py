"""The 2D object probability map the search task plans on (thesis 6.7.4, listing 6.23),
and the uninformed baseline's uniform map (7.3.1).

Informed: the mapping node's 3D Object-Probability-Map (``ObjectProbabilityMap`` service)
is collapsed over z, skipping voxels the search's *own* 3D map has searched enough
(:meth:`SearchObjectMap.exhausted`: listing 6.23's ``threshold`` updates, or the class'
miss probability; the service's ``update_counts`` are not used, so cells
seen during exploration still count as unseen when the search starts) and the voxels
under such a seen voxel (:func:`collapse`), then sampled into
the navigation map's cells. A service column of edge ``r`` covers ``(r / res)^2``
navigation cells; each gets ``1 - (1 - P)^((res / r)^2)``, so the product of Eq. 5.33 over
the cells of one column gives the column's probability back.

Uninformed: every occupied cell of the navigation map, and every cell under a surface
the search's own map saw above the floor, gets the same probability, except columns
holding a voxel the search's own map has searched enough (the same rule).
"""
from __future__ import annotations

import dataclasses
from typing import Optional

import numpy as np

from active_object_search.navigation.grid import GridMap
from active_object_search.planning.low_level.search_object_map import (SearchObjectMap,
                                                                        key_indices,
                                                                        voxel_keys)
from active_object_search.planning.low_level.visibility import LEVELS


@dataclasses.dataclass
class ProbabilityGrid3D:
    """The fields of an ``ObjectProbabilityMap`` response."""
    resolution: float
    origin: np.ndarray          # (3,) corner of voxel (0, 0, 0)
    size: tuple                 # (size_x, size_y, size_z)
    data: np.ndarray            # flat, index x + size_x * (y + size_y * z)

    def __post_init__(self) -> None:
        sx, sy, sz = (int(v) for v in self.size)
        self.size = (sx, sy, sz)
        self.data = np.asarray(self.data, dtype=float).reshape(-1)
        self.origin = np.asarray(self.origin, dtype=float).reshape(3)
        if not (self.resolution > 0.0) or self.data.size != sx * sy * sz:
            raise ValueError("ObjectProbabilityMap: %d values for a %dx%dx%d grid at "
                             "resolution %r" % (self.data.size, sx, sy, sz,
                                                self.resolution))
        if not np.all(np.isfinite(self.data)):
            raise ValueError("ObjectProbabilityMap: non-finite probabilities")
        if not (np.isfinite(self.resolution) and np.all(np.isfinite(self.origin))):
            raise ValueError("ObjectProbabilityMap: non-finite geometry (resolution %r, "
                             "origin %s)" % (self.resolution, self.origin.tolist()))


def seen_heights(grid3: ProbabilityGrid3D, own: SearchObjectMap, threshold: int,
                 top: np.ndarray) -> np.ndarray:
    """(size_x * size_y,) per service column: the highest centre of an own voxel seen
    ``threshold`` times that lies in the column no higher than one voxel above the
    column's highest candidate (``top``: its centre z, -inf without candidates); -inf
    where there is none."""
    sx, sy, _ = grid3.size
    out = np.full(sx * sy, -np.inf)
    seen = own.exhausted(threshold)
    if not np.any(seen):
        return out
    c = own.centres()[seen]
    ij = np.floor((c[:, :2] - grid3.origin[:2]) / grid3.resolution).astype(np.int64)
    ok = (ij[:, 0] >= 0) & (ij[:, 0] < sx) & (ij[:, 1] >= 0) & (ij[:, 1] < sy)
    col = ij[ok, 1] * sx + ij[ok, 0]
    z = c[ok, 2]
    below = z <= top[col] + 1.5 * grid3.resolution
    np.maximum.at(out, col[below], z[below])
    return out


def visible_height(camera_height: float, max_tilt_deg: float, max_range: float) -> float:
    """Highest point a camera at ``camera_height`` whose view reaches ``max_tilt_deg``
    above the horizontal can see within ``max_range`` (a class' farthest detection):
    h + range x tan(tilt). Beyond the thesis (choice; docs/low_level_planner.md)."""
    return camera_height + max_range * np.tan(np.radians(max_tilt_deg))


def collapse(grid3: ProbabilityGrid3D, own: SearchObjectMap, threshold: int,
             max_z: float = np.inf, heights: bool = False):
    """Listing 6.23 on the service grid: (size_y, size_x) 1 - prod_z (1 - P) over the
    voxels the search has not seen yet.

    Voxels whose bottom lies above ``max_z`` (:func:`visible_height` at the class'
    detection range) are left out too (choice): no image that could detect the class
    shows them (the top of a 1.8 m fridge or a wall cabinet for a spoon seen up to 1.6 m
    by a camera at 1 m reaching 15 deg up: 1.43 m), so no view pose can search them and
    they only drew the search to poses facing them (docs/evaluation.md, run mp 2).

    The listing skips voxels the search's own map updated ``threshold`` times. This
    package also skips a voxel that has such a seen voxel above it in its column, up to
    one voxel above the column's highest candidate (choice): the camera looks down on a
    surface, so once the surface is seen, what lies under it (a counter's or a cabinet's
    inside, unknown voxels the mapping node counts as candidates, 5.5.5) can never be
    seen, and a surface at a voxel boundary (a 0.9 m counter on 0.1 m voxels) puts its
    samples into the free voxel above the candidate (run 24: the counters' ten voxels a
    column had no evidence at all, and 0.0155 of probability per 0.5 m block stayed on
    them from the first view to the last). It only acts once the top is seen
    ``threshold`` times (run 25 still viewed the counters for 240 s); the uninformed
    map's seen test is per column too.

    With ``heights`` also returns (size_y, size_x) the height the line of sight
    (:func:`visibility.line_of_sight`) aims at in each column: the centre of its highest
    kept voxel (NaN where none is kept). The camera looks down on the column, so an
    object in it shows first where its top candidate is; the mean height of the
    probability, used before, lay inside the counter (0.45 m in run 42: its unseen
    inside holds most of the column's voxels), and the counter's front hid that from
    every pose."""
    sx, sy, sz = grid3.size
    p = np.clip(grid3.data, 0.0, 1.0)
    nz = np.nonzero(p > 0.0)[0]
    k, rest = nz // (sx * sy), nz % (sx * sy)
    j, i = rest // sx, rest % sx
    centres = grid3.origin + (np.stack([i, j, k], axis=1) + 0.5) * grid3.resolution
    searched = own.exhausted_at(voxel_keys(centres, own.resolution), threshold)
    top = np.full(sx * sy, -np.inf)
    np.maximum.at(top, rest, centres[:, 2])
    hidden = centres[:, 2] <= seen_heights(grid3, own, threshold, top)[rest] + 1e-9
    keep = ~searched & ~hidden & (centres[:, 2] - 0.5 * grid3.resolution <= max_z)
    log_miss = np.zeros(sx * sy)
    with np.errstate(divide="ignore"):
        terms = np.log1p(-p[nz][keep])
    np.add.at(log_miss, rest[keep], terms)
    p2 = (1.0 - np.exp(log_miss)).reshape(sy, sx)
    if not heights:
        return p2
    z = np.full(sx * sy, -np.inf)
    np.maximum.at(z, rest[keep], centres[keep, 2])
    z[~np.isfinite(z)] = np.nan
    return p2, z.reshape(sy, sx)


def cell_centres(grid: GridMap) -> np.ndarray:
    rows, cols = np.indices(grid.shape)
    return grid.cell_to_world(np.stack([rows.ravel(), cols.ravel()], axis=1))


def _service_columns(grid3: ProbabilityGrid3D, grid: GridMap, shape):
    """Per ``grid`` cell the (iy, ix) service column over it, and which cells have one."""
    xy = cell_centres(grid)
    ix = np.floor((xy[:, 0] - grid3.origin[0]) / grid3.resolution).astype(int)
    iy = np.floor((xy[:, 1] - grid3.origin[1]) / grid3.resolution).astype(int)
    ok = (ix >= 0) & (ix < shape[1]) & (iy >= 0) & (iy < shape[0])
    return iy, ix, ok


def to_navigation_grid(p2: np.ndarray, grid3: ProbabilityGrid3D,
                       grid: GridMap) -> np.ndarray:
    """Sample the collapsed service map into ``grid``'s cells (same frame), with the
    per-cell exponent that keeps Eq. 5.33's product per column."""
    iy, ix, ok = _service_columns(grid3, grid, p2.shape)
    out = np.zeros(len(ok))
    scale = (grid.resolution / grid3.resolution) ** 2
    out[ok] = 1.0 - np.power(1.0 - p2[iy[ok], ix[ok]], scale)
    return out.reshape(grid.shape)


def heights_to_navigation_grid(z2: np.ndarray, grid3: ProbabilityGrid3D,
                               grid: GridMap, default: float) -> np.ndarray:
    """The per-column heights of :func:`collapse` on ``grid``'s cells (``default``
    where a cell has no column or the column none)."""
    iy, ix, ok = _service_columns(grid3, grid, z2.shape)
    out = np.full(len(ok), float(default))
    out[ok] = z2[iy[ok], ix[ok]]
    return np.where(np.isfinite(out), out, default).reshape(grid.shape)


def surface_levels(own: SearchObjectMap, grid: GridMap) -> np.ndarray:
    """int64 (rows, cols): per cell, bit k set when the column of the search's own map over
    it holds a voxel k (z from k to k + 1 voxels; 0 .. 62) that the camera's samples hit
    and its rays did not clear (:meth:`SearchObjectMap.occupied`), a surface: what the
    line of sight (:func:`visibility.line_of_sight`) must not pass."""
    k = key_indices(own.keys)[:, 2] if len(own.keys) else np.zeros(0, dtype=np.int64)
    ok = (k >= 0) & (k < LEVELS) & own.occupied()
    bits = np.left_shift(np.int64(1), np.where(ok, k, 0))
    return _column_lookup(own, grid, ok, bits, np.bitwise_or)


def surface_top(own: SearchObjectMap, grid: GridMap) -> np.ndarray:
    """(rows, cols) the centre height of the highest voxel of the search's own map in the
    column over each cell (0 where none): where an object on that surface would be."""
    if not len(own.keys):
        return np.zeros(grid.shape)
    return _column_lookup(own, grid, np.ones(len(own.keys), dtype=bool),
                          np.maximum(own.centres()[:, 2], 0.0))


def informed_probability(grid3: ProbabilityGrid3D, own: SearchObjectMap, threshold: int,
                         grid: GridMap, max_z: float = np.inf,
                         default_height: Optional[float] = None):
    """The informed 2D map on ``grid``; with ``default_height`` also the height of each
    cell's probability (:func:`collapse`'s, ``default_height`` where none)."""
    if grid3.data.size == 0:
        # no voxels: 0 everywhere, without collapsing size_x * size_y columns (size_z 0
        # with 2^32 - 1 columns each way asked for exabytes)
        empty = np.zeros(grid.shape)
        return empty if default_height is None else \
            (empty, np.full(grid.shape, float(default_height)))
    if default_height is None:
        return to_navigation_grid(collapse(grid3, own, threshold, max_z), grid3, grid)
    p2, z2 = collapse(grid3, own, threshold, max_z, heights=True)
    return (to_navigation_grid(p2, grid3, grid),
            heights_to_navigation_grid(z2, grid3, grid, default_height))


def _column_lookup(own: SearchObjectMap, grid: GridMap, select: np.ndarray,
                   values: np.ndarray, combine=np.maximum) -> np.ndarray:
    """(rows, cols): ``values`` of the selected own voxels combined (``combine``, a numpy
    ufunc: the maximum, or the bitwise or of bit masks) over the column over each cell (0
    where none)."""
    out = np.zeros(grid.shape, dtype=np.asarray(values).dtype)
    if not np.any(select):
        return out
    col_keys = own.keys[select] >> 21          # drop the z bits: one key per column
    cols, inv = np.unique(col_keys, return_inverse=True)
    col_max = np.zeros(len(cols), dtype=np.asarray(values).dtype)
    combine.at(col_max, inv, values[select])
    xy = cell_centres(grid)
    cell_keys = voxel_keys(np.column_stack([xy, np.zeros(len(xy))]), own.resolution) >> 21
    at = np.clip(np.searchsorted(cols, cell_keys), 0, len(cols) - 1)
    found = cols[at] == cell_keys
    out.reshape(-1)[found] = col_max[at[found]]
    return out


def column_max_counts(own: SearchObjectMap, grid: GridMap) -> np.ndarray:
    """(rows, cols) the highest own update count in the voxel column over each cell."""
    return _column_lookup(own, grid, np.ones(len(own.keys), dtype=bool), own.counts)


def surface_columns(own: SearchObjectMap, grid: GridMap, min_z: float,
                    max_z: float = np.inf) -> np.ndarray:
    """bool (rows, cols): cells under an own voxel (a surface the camera's samples hit)
    whose centre lies above ``min_z`` (the floor excluded) and whose bottom lies no
    higher than ``max_z`` (what a detecting image can show, as in :func:`collapse`)."""
    if len(own.keys):
        z = own.centres()[:, 2]
        above = (z > min_z) & (z - 0.5 * own.resolution <= max_z)
    else:
        above = np.zeros(0, dtype=bool)
    return _column_lookup(own, grid, above, np.ones(len(own.keys), np.int64)) > 0


def uniform_probability(grid: GridMap, own: SearchObjectMap, value: float,
                        threshold: int, occupied_value: int = 50,
                        min_z: float = np.inf, max_z: float = np.inf) -> np.ndarray:
    """7.3.1: ``value`` on every occupied cell (of the navigation map, or under a surface
    the search's own map saw above ``min_z``: table tops the LIDAR misses) whose column
    was seen fewer than ``threshold`` times by the search's own map, 0 elsewhere."""
    occupied = grid.data >= occupied_value
    if np.isfinite(min_z):
        occupied = occupied | surface_columns(own, grid, min_z, max_z)
    seen = _column_lookup(own, grid, own.exhausted(threshold),
                          np.ones(len(own.keys), np.int64)) > 0
    return np.where(occupied & ~seen, value, 0.0)
