"""Cells the robot can reach on a ternary navigation map (thesis 6.7.3, figure 6.11).

Three binary images are made from the map (free, occupied, unknown). The free image is
opened with a disk the size of the robot, the occupied image dilated with the same disk,
the unknown image dilated with a 3x3 kernel (so it overlaps the free cells it borders).
Not-forbidden cells are the opened free cells minus the dilated occupied cells; the
accessible cells are the not-forbidden cells connected to the robot (OpenCV connected
components, 8-connected, the flood fill of the thesis). Doorways can be blocked by virtual
obstacles first (figure 5.17): a wall segment across each doorway.

Images are uint8 0/1 arrays shaped like the map (row = y cell, column = x cell).
"""
from __future__ import annotations

import dataclasses
import math
from typing import Iterable, Optional, Tuple

import cv2
import numpy as np
from scipy import ndimage

from active_object_search.core.geometry import Pose2D
from active_object_search.navigation.grid import GridMap

OCCUPIED_VALUE = 50
"""Occupancy values >= this are obstacles; 0..49 free; < 0 unknown (ternary maps use
0 / 100 / -1)."""


def disk_kernel(radius_m: float, resolution: float) -> np.ndarray:
    """uint8 disk of cells whose centres lie within ``radius_m`` of the centre cell's."""
    r = max(0, int(math.floor(radius_m / resolution + 1e-9)))
    yy, xx = np.mgrid[-r:r + 1, -r:r + 1]
    return ((xx * xx + yy * yy) * resolution * resolution
            <= radius_m * radius_m + 1e-12).astype(np.uint8)


def classify(grid: GridMap) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(free, occupied, unknown) uint8 images of a ternary (or 0..100) map."""
    d = grid.data
    return ((d >= 0) & (d < OCCUPIED_VALUE)).astype(np.uint8), \
        (d >= OCCUPIED_VALUE).astype(np.uint8), (d < 0).astype(np.uint8)


def block_doorways(occupied: np.ndarray, grid: GridMap, doorways: Iterable[Pose2D],
                   half_width: float) -> np.ndarray:
    """A copy of ``occupied`` with a virtual wall across every doorway (figure 5.17):
    the segment through the doorway centre perpendicular to its heading, ``half_width``
    to each side, two cells thick so no 8-connected path slips through."""
    out = occupied.copy()
    for door in doorways:
        if not all(math.isfinite(v) for v in door.as_tuple()):
            continue
        side = np.array([-math.sin(door.theta), math.cos(door.theta)])
        centre = np.array([door.x, door.y])
        ends = np.stack([centre - half_width * side, centre + half_width * side])
        rc = grid.world_to_cell(ends)
        cv2.line(out, (int(rc[0, 1]), int(rc[0, 0])), (int(rc[1, 1]), int(rc[1, 0])),
                 color=1, thickness=2)
    return out


@dataclasses.dataclass
class Accessibility:
    """The images of figure 6.11 for one map and robot cell."""
    free: np.ndarray
    occupied: np.ndarray
    unknown: np.ndarray
    filtered_free: np.ndarray
    dilated_occupied: np.ndarray
    dilated_unknown: np.ndarray
    not_forbidden: np.ndarray
    accessible: np.ndarray
    start_cell: Optional[Tuple[int, int]]   # flood-fill seed (robot cell or nearest)


def _inside(mask: np.ndarray, cell: Tuple[int, int], value: bool) -> bool:
    """``cell`` lies on ``mask`` and ``mask`` there is ``value``."""
    r, c = cell
    return 0 <= r < mask.shape[0] and 0 <= c < mask.shape[1] and bool(mask[r, c]) == value


def nearest_cell(mask: np.ndarray, cell: Tuple[int, int],
                 max_cells: float) -> Optional[Tuple[int, int]]:
    """``cell`` if set in ``mask``, else the nearest set cell within ``max_cells``."""
    r, c = cell
    if not (0 <= r < mask.shape[0] and 0 <= c < mask.shape[1]) or not mask.any():
        return None
    if mask[r, c]:
        return (r, c)
    idx = ndimage.distance_transform_edt(mask == 0, return_distances=False,
                                         return_indices=True)
    nr, nc = int(idx[0][r, c]), int(idx[1][r, c])
    if math.hypot(nr - r, nc - c) <= max_cells + 1e-9:
        return (nr, nc)
    return None


def compute_accessibility(grid: GridMap, robot: Pose2D, robot_radius: float,
                          doorways: Iterable[Pose2D] = (), door_half_width: float = 0.6,
                          escape_radius: float = 0.3,
                          came_from: Optional[Pose2D] = None) -> Accessibility:
    """Figure 6.11 (a)-(h) with ``robot_radius`` as the kernel's radius (the thesis'
    kernel diameter is the robot diameter). The flood fill starts at the robot's cell,
    or at the nearest not-forbidden cell within ``escape_radius`` when the robot stands
    closer to an obstacle than its radius.

    ``came_from`` (package addition): a pose the robot passed before this one. A doorway
    is reported while the robot stands under its lintel, and its virtual wall then runs
    through the robot: the nearest not-forbidden cell may lie on either side, and on the
    new room's side the room's EXPLORE ended at once with "no frontier left" and its
    SEARCH with no view pose (task_benchmark, the robot 0.13 m from the doorway). With
    ``came_from`` the seed is the nearest cell, within ``escape_radius``, of the region
    holding the not-forbidden cell nearest to ``came_from``: the side it came from."""
    free, occupied, unknown = classify(grid)
    occupied = block_doorways(occupied, grid, doorways, door_half_width)
    kernel = disk_kernel(robot_radius, grid.resolution)
    filtered_free = cv2.morphologyEx(free, cv2.MORPH_OPEN, kernel)
    dilated_occupied = cv2.dilate(occupied, kernel)
    dilated_unknown = cv2.dilate(unknown, np.ones((3, 3), np.uint8))
    not_forbidden = (filtered_free & (1 - dilated_occupied)).astype(np.uint8)
    cell = grid.world_to_cell(np.array([[robot.x, robot.y]]))[0]
    robot_cell = (int(cell[0]), int(cell[1]))
    _, labels = cv2.connectedComponents(not_forbidden, connectivity=8)
    start = None
    if came_from is not None and not _inside(not_forbidden, robot_cell, True):
        back = grid.world_to_cell(np.array([[came_from.x, came_from.y]]))[0]
        before = nearest_cell(not_forbidden, (int(back[0]), int(back[1])), math.inf)
        if before is not None:
            start = nearest_cell((labels == labels[before]).astype(np.uint8), robot_cell,
                                 escape_radius / grid.resolution)
    if start is None:
        start = nearest_cell(not_forbidden, robot_cell, escape_radius / grid.resolution)
    accessible = np.zeros_like(not_forbidden)
    if start is not None:
        accessible = (labels == labels[start]).astype(np.uint8)
    return Accessibility(free, occupied, unknown, filtered_free, dilated_occupied,
                         dilated_unknown, not_forbidden, accessible, start)
