"""costmap_2d-style cost grid: static layer + scan obstacle layer + inflation.

Cost values follow costmap_2d: 0 free, 1..252 inflated gradient, 253 inscribed (the
robot centre there means a collision), 254 lethal (an obstacle cell), 255 unknown.
"""
from __future__ import annotations

import dataclasses
import math
from typing import Optional

import numpy as np
from scipy import ndimage

from active_object_search.core.params import param
from active_object_search.navigation.grid import GridMap

FREE = 0
INSCRIBED = 253
LETHAL = 254
NO_INFORMATION = 255


@dataclasses.dataclass(frozen=True)
class CostmapOptions:
    robot_radius: float = param(0.18, "m", lo=0.0, lo_open=True, section="5.2",
                                doc="circular footprint radius (Turtlebot 2)")
    footprint_padding: float = param(0.05, "m", lo=0.0, doc="added to robot_radius as "
                                     "the inscribed radius of the inflation")
    inflation_radius: float = param(0.55, "m", lo=0.0, doc="costs fall to 0 beyond this")
    cost_scaling_factor: float = param(10.0, "1/m", lo=0.0,
                                       doc="exponential decay rate of the cost gradient")
    lethal_cost_threshold: int = param(65, "", lo=1, hi=100,
                                       doc="occupancy >= this is an obstacle")
    track_unknown_space: bool = param(True, doc="keep -1 cells unknown (else free)")
    obstacle_range: float = param(3.5, "m", lo=0.0, doc="scan hits marked up to this range")
    raytrace_range: float = param(4.0, "m", lo=0.0, doc="scan rays clear up to this range")
    camera_hfov_deg: float = param(58.0, "deg", lo=0.0, hi=360.0, section="5.2",
                                   doc="the main camera's horizontal field of view: only "
                                   "beams within it can clear what the camera marked")
    camera_clear_min_range: float = param(1.5, "m", lo=0.0,
                                          doc="camera marks closer than this to the "
                                          "sensor are not cleared: the camera (1.0 m "
                                          "high, view down to 30 deg below level, 5.2) "
                                          "sees anything above the LIDAR plane (0.15 m) "
                                          "only beyond (1.0 - 0.15) / tan 30 = 1.47 m")
    camera_clear_max_range: float = param(3.5, "m", lo=0.0, section="5.2",
                                          doc="nor beyond the camera's range")
    camera_point_radius: float = param(0.025, "m", lo=0.0,
                                       doc="scan_costmap's point_radius (perception.yaml): "
                                       "a camera beam stops at the near edge of a disc "
                                       "of this radius round the obstacle point, so the "
                                       "point is marked this much farther along it")
    map_obstacle_margin: float = param(0.1, "m", lo=0.0,
                                       doc="scan hits (LIDAR or camera) this close to "
                                       "an obstacle of the map are that obstacle (a "
                                       "wall, a doorway's jamb, a bed) and are not "
                                       "marked: the LIDAR's range noise and the camera's "
                                       "discs put them a cell in front of it, and kept "
                                       "they narrowed tight passages for good")

    @property
    def inscribed_radius(self) -> float:
        return self.robot_radius + self.footprint_padding


def inflation_cost(distance: np.ndarray, inscribed_radius: float, inflation_radius: float,
                   cost_scaling_factor: float) -> np.ndarray:
    """costmap_2d's InflationLayer::computeCost for distances (m) to the nearest obstacle:
    254 at 0, 253 within the inscribed radius, (253 - 1) * exp(-k (d - r_ins)) truncated
    to an integer up to the inflation radius, 0 beyond."""
    d = np.asarray(distance, dtype=float)
    factor = np.exp(-cost_scaling_factor * (d - inscribed_radius))
    cost = np.floor((INSCRIBED - 1) * factor)
    cost = np.where(d > inflation_radius, FREE, cost)
    cost = np.where(d <= inscribed_radius, INSCRIBED, cost)
    cost = np.where(d <= 0.0, LETHAL, cost)
    return cost.astype(np.uint8)


def static_costs(grid: GridMap, options: CostmapOptions) -> np.ndarray:
    """costmap_2d StaticLayer (trinary): occupancy -> 0 / 254 / 255."""
    data = grid.data
    out = np.zeros(data.shape, dtype=np.uint8)
    out[data >= options.lethal_cost_threshold] = LETHAL
    if options.track_unknown_space:
        out[data < 0] = NO_INFORMATION
    return out


def inflate(costs: np.ndarray, resolution: float, options: CostmapOptions) -> np.ndarray:
    """Inflate the lethal cells of a 0/254/255 cost grid (costmap_2d InflationLayer).

    Distances are Euclidean between cell centres (scipy's exact EDT). Unknown cells stay
    255 unless they fall within the inscribed radius (costmap_2d with inflate_unknown off).
    """
    lethal = costs == LETHAL
    if not lethal.any():
        return costs.copy()
    dist = ndimage.distance_transform_edt(~lethal, sampling=resolution)
    inflated = inflation_cost(dist, options.inscribed_radius, options.inflation_radius,
                              options.cost_scaling_factor)
    unknown = costs == NO_INFORMATION
    out = np.where(unknown & (inflated < INSCRIBED), NO_INFORMATION, inflated)
    return out.astype(np.uint8)


class ObstacleLayer:
    """Obstacles seen by the latest scans, on the grid of the current map.

    Each scan first clears the cells its rays cross (up to ``raytrace_range``), then marks
    its hits (up to ``obstacle_range``), like costmap_2d's ObstacleLayer. Hits the
    RGB-D camera added to ``/scan_costmap`` (thesis 6.2: table tops, chair seats above
    the LIDAR plane) go to a layer of their own, ``camera``: the LIDAR's beams pass
    under such an obstacle, so a ray clears a camera cell only where the camera looked
    along it (beam within ``camera_hfov_deg``) and could have seen the obstacle
    (``camera_clear_min_range`` .. ``camera_clear_max_range`` from the sensor).
    """

    def __init__(self, grid: GridMap, options: CostmapOptions,
                 near_map: Optional[np.ndarray] = None) -> None:
        self.grid = grid
        self.options = options
        self.lidar = np.zeros(grid.shape, dtype=bool)
        self.camera = np.zeros(grid.shape, dtype=bool)
        # cells within map_obstacle_margin of the map's obstacles: no marks there
        self.near_map = np.zeros(grid.shape, dtype=bool) if near_map is None else near_map

    @property
    def marked(self) -> np.ndarray:
        """Every obstacle cell (LIDAR or camera)."""
        return self.lidar | self.camera

    def copy_from(self, other: "ObstacleLayer") -> None:
        self.lidar = other.lidar & ~self.near_map
        self.camera = other.camera & ~self.near_map

    def clear(self, keep_within: Optional[float] = None, centre=None,
              all_camera: bool = False) -> None:
        """Forget obstacles (all, or those farther than ``keep_within`` from ``centre``;
        with ``all_camera`` every camera mark, near ones included)."""
        for layer, keep in ((self.lidar, keep_within),
                            (self.camera, None if all_camera else keep_within)):
            if keep is None or centre is None:
                layer[:] = False
                continue
            rows, cols = np.nonzero(layer)
            if rows.size == 0:
                continue
            xy = self.grid.cell_to_world(np.stack([rows, cols], axis=1))
            far = np.hypot(xy[:, 0] - centre[0], xy[:, 1] - centre[1]) > keep
            layer[rows[far], cols[far]] = False

    def update(self, sensor_xy, endpoints: np.ndarray, hit: np.ndarray,
               camera: Optional[np.ndarray] = None, sensor_yaw: Optional[float] = None
               ) -> None:
        """One scan in the grid's frame: ``endpoints`` (N, 2) of every beam (a beam
        without a return ends at its max range with ``hit`` False); ``camera`` (N,) True
        where the hit is the camera's (``sensor_yaw``: the sensor's heading, the
        camera's optical axis, needed to clear camera cells)."""
        endpoints = np.asarray(endpoints, dtype=float).reshape(-1, 2)
        hit = np.asarray(hit, dtype=bool).reshape(-1)
        camera = np.zeros(hit.shape, dtype=bool) if camera is None else \
            np.asarray(camera, dtype=bool).reshape(-1)
        if endpoints.shape[0] == 0:
            return
        origin = np.asarray(sensor_xy, dtype=float).reshape(1, 2)
        delta = endpoints - origin
        length = np.hypot(delta[:, 0], delta[:, 1])
        ok = np.isfinite(length)
        delta, length, hit, endpoints, camera = (delta[ok], length[ok], hit[ok],
                                                 endpoints[ok], camera[ok])
        if length.size == 0:
            return
        o = self.options
        # Clear: sample every ray at half-cell steps, stopping one cell short of a hit.
        clear_len = np.minimum(length, o.raytrace_range)
        clear_len = np.where(hit, clear_len - self.grid.resolution, clear_len)
        step = 0.5 * self.grid.resolution
        n = int(math.ceil(max(float(clear_len.max()), 0.0) / step)) + 1
        t = np.arange(n) * step
        unit = delta / np.maximum(length, 1e-9)[:, None]
        valid = t[None, :] <= clear_len[:, None]
        pts = origin[:, None, :] + unit[:, None, :] * t[None, :, None]
        cells = self.grid.world_to_cell(pts[valid])
        inside = self.grid.inside(cells)
        self.lidar[cells[inside, 0], cells[inside, 1]] = False
        if sensor_yaw is not None and self.camera.any():
            bearing = np.arctan2(unit[:, 1], unit[:, 0]) - sensor_yaw
            bearing = np.abs((bearing + math.pi) % (2.0 * math.pi) - math.pi)
            seen = bearing <= math.radians(o.camera_hfov_deg) / 2.0
            cam_ok = valid & seen[:, None] & (t[None, :] >= o.camera_clear_min_range) & \
                (t[None, :] <= o.camera_clear_max_range)
            cells = self.grid.world_to_cell(pts[cam_ok])
            cells = cells[self.grid.inside(cells)]
            self.camera[cells[:, 0], cells[:, 1]] = False
        # Mark (a camera hit at its obstacle point, camera_point_radius beyond the beam's end).
        mark = hit & (length <= o.obstacle_range)
        endpoints = np.where(camera[:, None], endpoints + unit * o.camera_point_radius,
                             endpoints)
        for layer, which in ((self.lidar, mark & ~camera), (self.camera, mark & camera)):
            cells = self.grid.world_to_cell(endpoints[which])
            cells = cells[self.grid.inside(cells)]
            cells = cells[~self.near_map[cells[:, 0], cells[:, 1]]]
            layer[cells[:, 0], cells[:, 1]] = True

    def camera_points(self) -> np.ndarray:
        """(N, 2) world centres of the camera's cells."""
        rows, cols = np.nonzero(self.camera)
        return self.grid.cell_to_world(np.stack([rows, cols], axis=1))


class Costmap:
    """Static layer of one map + obstacle layer + inflation, recomputed on demand."""

    def __init__(self, grid: GridMap, options: CostmapOptions) -> None:
        self.grid = grid
        self.options = options
        self.static = static_costs(grid, options)
        self.static_inflated = inflate(self.static, grid.resolution, options)
        lethal = self.static == LETHAL
        near = np.zeros(grid.shape, dtype=bool)
        if lethal.any() and options.map_obstacle_margin > 0.0:
            near = ndimage.distance_transform_edt(~lethal, sampling=grid.resolution) <= \
                options.map_obstacle_margin + 1e-9
        self.obstacles = ObstacleLayer(grid, options, near)
        self._combined: Optional[np.ndarray] = None
        self._map_points: Optional[np.ndarray] = None   # map_points_near's cache
        self.version = 0

    def invalidate(self) -> None:
        self._combined = None
        self.version += 1

    def map_points_near(self, xy, radius: float) -> np.ndarray:
        """(N, 2) world centres of the map's obstacle cells within ``radius`` (a square
        window) of ``xy``."""
        if self._map_points is None:
            rows, cols = np.nonzero(self.static == LETHAL)
            self._map_points = self.grid.cell_to_world(np.stack([rows, cols], axis=1)) \
                if rows.size else np.zeros((0, 2))
        pts = self._map_points
        if not len(pts):
            return pts
        near = (np.abs(pts[:, 0] - xy[0]) <= radius) & (np.abs(pts[:, 1] - xy[1]) <= radius)
        return pts[near]

    def costs(self, with_obstacles: bool = True) -> np.ndarray:
        """The inflated master grid (uint8), with or without the scan obstacles."""
        marked = self.obstacles.marked
        if not with_obstacles or not marked.any():
            return self.static_inflated
        if self._combined is None:
            master = self.static.copy()
            master[marked & (master != LETHAL)] = LETHAL
            self._combined = inflate(master, self.grid.resolution, self.options)
        return self._combined

    def add_scan(self, sensor_xy, endpoints: np.ndarray, hit: np.ndarray,
                 camera: Optional[np.ndarray] = None,
                 sensor_yaw: Optional[float] = None) -> None:
        self.obstacles.update(sensor_xy, endpoints, hit, camera, sensor_yaw)
        self.invalidate()

    def clear_obstacles(self, keep_within: Optional[float] = None, centre=None,
                        all_camera: bool = False) -> None:
        self.obstacles.clear(keep_within, centre, all_camera)
        self.invalidate()

    def cost_at(self, xy: np.ndarray, with_obstacles: bool = True) -> np.ndarray:
        """Costs at (N, 2) world points; points outside the grid read NO_INFORMATION."""
        cells = self.grid.world_to_cell(np.asarray(xy, dtype=float).reshape(-1, 2))
        inside = self.grid.inside(cells)
        out = np.full(cells.shape[0], NO_INFORMATION, dtype=np.uint8)
        grid = self.costs(with_obstacles)
        out[inside] = grid[cells[inside, 0], cells[inside, 1]]
        return out
