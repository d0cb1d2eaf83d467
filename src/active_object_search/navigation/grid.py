"""Geometry of an occupancy grid (nav_msgs/OccupancyGrid without ROS).

Row ``r``, column ``c`` of ``data`` is the cell whose centre lies at
``origin * ((c + 0.5) * resolution, (r + 0.5) * resolution)``, as in ROS.
"""
from __future__ import annotations

import dataclasses
from typing import Tuple

import numpy as np

from active_object_search.core.geometry import Pose2D

UNKNOWN = -1


@dataclasses.dataclass(frozen=True)
class GridMap:
    """An occupancy grid: ``data`` int8 (rows, cols), -1 unknown, 0..100 occupancy."""
    data: np.ndarray
    resolution: float
    origin: Pose2D = Pose2D()
    frame_id: str = "map"

    def __post_init__(self) -> None:
        data = np.asarray(self.data)
        if data.ndim != 2 or data.size == 0:
            raise ValueError("GridMap: expected a non-empty 2D array, got shape %r"
                             % (data.shape,))
        if not (np.isfinite(self.resolution) and self.resolution > 0.0):
            raise ValueError("GridMap: resolution must be > 0, got %r" % self.resolution)
        object.__setattr__(self, "data", data.astype(np.int16, copy=False))

    @staticmethod
    def from_flat(data, width: int, height: int, resolution: float,
                  origin: Pose2D = Pose2D(), frame_id: str = "map") -> "GridMap":
        """From a row-major flat sequence (``OccupancyGrid.data``)."""
        flat = np.asarray(data, dtype=np.int16)
        if width <= 0 or height <= 0 or flat.size != width * height:
            raise ValueError("GridMap: %d cells for a %dx%d grid" % (flat.size, width, height))
        return GridMap(flat.reshape(height, width), resolution, origin, frame_id)

    @property
    def shape(self) -> Tuple[int, int]:
        return self.data.shape  # type: ignore[return-value]

    def same_geometry(self, other: "GridMap") -> bool:
        return (self.shape == other.shape and self.resolution == other.resolution
                and self.origin == other.origin and self.frame_id == other.frame_id)

    def world_to_cell(self, points: np.ndarray) -> np.ndarray:
        """(N, 2) world points -> (N, 2) integer (row, col); may lie outside the grid."""
        local = self.origin.inverse().transform_points(points) / self.resolution
        return np.stack([np.floor(local[:, 1]), np.floor(local[:, 0])], axis=1).astype(int)

    def cell_to_world(self, cells: np.ndarray) -> np.ndarray:
        """(N, 2) (row, col) -> (N, 2) world coordinates of the cell centres."""
        rc = np.asarray(cells, dtype=float).reshape(-1, 2)
        local = np.stack([rc[:, 1] + 0.5, rc[:, 0] + 0.5], axis=1) * self.resolution
        return self.origin.transform_points(local)

    def inside(self, cells: np.ndarray) -> np.ndarray:
        rc = np.asarray(cells).reshape(-1, 2)
        return ((rc[:, 0] >= 0) & (rc[:, 0] < self.shape[0])
                & (rc[:, 1] >= 0) & (rc[:, 1] < self.shape[1]))
