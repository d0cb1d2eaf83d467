"""Navigability checks of a loaded world (issue item 3), on an occupancy raster built
from the simulator's own primitives (sim.scene.build_primitives: walls with the doorway
gaps cut, furniture, objects): every start pose reaches every room, and every search
target has a free robot position within ``viewpoint_distance``."""
from __future__ import annotations

import dataclasses
from typing import Dict, List, Optional, Tuple

import numpy as np
from scipy import ndimage

from active_object_search.sim import scene as sim_scene
from active_object_search.sim.world import World

#: obstacles are everything between the floor and this height (a robot base and mast);
#: lintels start at 2.0 m and do not block
OBSTACLE_BAND = (0.02, 1.9)


@dataclasses.dataclass
class NavGrid:
    origin: np.ndarray
    resolution: float
    navigable: np.ndarray    # bool (h, w): robot centre may be here
    components: np.ndarray   # int labels of navigable
    room_index: np.ndarray   # int (h, w): room of each cell, -1 outside

    def cell(self, xy: np.ndarray) -> Tuple[int, int]:
        i = int((xy[0] - self.origin[0]) // self.resolution)
        j = int((xy[1] - self.origin[1]) // self.resolution)
        return j, i

    def centres(self) -> Tuple[np.ndarray, np.ndarray]:
        h, w = self.navigable.shape
        xs = self.origin[0] + (np.arange(w) + 0.5) * self.resolution
        ys = self.origin[1] + (np.arange(h) + 0.5) * self.resolution
        return np.meshgrid(xs, ys)


def nav_grid(world: World, robot_radius: float, resolution: float = 0.05) -> NavGrid:
    _, boxes = sim_scene.build_primitives(world)
    origin, w, h = sim_scene.grid_spec(world, resolution)
    occ = sim_scene.footprint_grid(boxes, OBSTACLE_BAND[0], OBSTACLE_BAND[1], origin, w, h,
                                   resolution)
    inside = sim_scene.inside_rooms_grid(world, origin, w, h, resolution)
    free = inside & ~occ
    nav = ndimage.distance_transform_edt(free) * resolution > robot_radius
    comps, _ = ndimage.label(nav)
    xs = origin[0] + (np.arange(w) + 0.5) * resolution
    ys = origin[1] + (np.arange(h) + 0.5) * resolution
    gx, gy = np.meshgrid(xs, ys)
    rooms = world.room_index_at(np.column_stack([gx.ravel(), gy.ravel()])).reshape(h, w)
    return NavGrid(origin, resolution, nav, comps, rooms)


def check_world(world: World, robot_radius: float, viewpoint_distance: float,
                resolution: float = 0.05) -> List[str]:
    """Problems found (empty when the world passes)."""
    grid = nav_grid(world, robot_radius, resolution)
    problems: List[str] = []
    gx, gy = grid.centres()
    for name, start in world.start_poses.items():
        j, i = grid.cell(np.array([start.x, start.y]))
        comp = int(grid.components[j, i])
        if comp == 0:
            problems.append("start %s is not a free robot position" % name)
            continue
        reach = grid.components == comp
        for k, room in enumerate(world.rooms):
            if not (reach & (grid.room_index == k)).any():
                problems.append("start %s cannot reach room %s" % (name, room.name))
    for name, setting in world.settings.items():
        start = world.start(setting.start)
        j, i = grid.cell(np.array([start.x, start.y]))
        reach = grid.components == grid.components[j, i]
        target = world.object_named(setting.target)
        near = np.hypot(gx - target.position[0], gy - target.position[1]) <= viewpoint_distance
        if not (reach & near).any():
            problems.append("setting %s: no reachable free position within %.1f m of %s"
                            % (name, viewpoint_distance, setting.target))
    return problems


def has_viewpoint(grid: NavGrid, xy: np.ndarray, distance: float) -> bool:
    """A cell of the largest navigable component within ``distance`` of ``xy``."""
    if grid.components.max() == 0:
        return False
    main = int(np.bincount(grid.components[grid.components > 0]).argmax())
    gx, gy = grid.centres()
    near = np.hypot(gx - xy[0], gy - xy[1]) <= distance
    return bool((near & (grid.components == main)).any())


def doorway_distance(world: World, room: str, gx: np.ndarray, gy: np.ndarray
                     ) -> np.ndarray:
    """Per grid cell, the distance to the nearest doorway of ``room`` (the doorway's
    gap: its centre plus or minus half its width along its wall); inf without one."""
    out = np.full(np.shape(gx), np.inf)
    for d in world.doorways:
        if room not in d.rooms:
            continue
        ux, uy = np.cos(d.yaw), np.sin(d.yaw)
        dx, dy = gx - d.center[0], gy - d.center[1]
        t = np.clip(dx * ux + dy * uy, -d.width / 2.0, d.width / 2.0)
        out = np.minimum(out, np.hypot(dx - t * ux, dy - t * uy))
    return out


def start_poses_for(world: World, robot_radius: float, resolution: float = 0.05,
                    min_clearance: float = 0.0, door_distance: float = 0.0,
                    grid: Optional[NavGrid] = None) -> Dict[str, Tuple[float, float]]:
    """Per room, the navigable cell of the largest component farthest from the edge of
    the room's own navigable part (its obstacles and its doorways: measured over the
    whole component, a small closet's best cell lay in its door, where the next room's
    floor goes on, and the robot started there facing out), among the cells at least
    ``door_distance`` from the room's doorways; a room whose best cell lies less than
    ``min_clearance`` beyond the robot's radius from that edge gets none. ``grid``: the
    world's :func:`nav_grid` at ``robot_radius`` and ``resolution``, when the caller has
    it already."""
    if grid is None:
        grid = nav_grid(world, robot_radius, resolution)
    if grid.components.max() == 0:
        return {}
    main = int(np.bincount(grid.components[grid.components > 0]).argmax())
    gx, gy = grid.centres()
    out: Dict[str, Tuple[float, float]] = {}
    for k, room in enumerate(world.rooms):
        inside = (grid.components == main) & (grid.room_index == k)
        if not inside.any():
            continue
        # metres from the cell to the room's navigable edge, robot_radius from walls
        score = ndimage.distance_transform_edt(inside) * resolution
        if door_distance > 0.0:
            score = np.where(doorway_distance(world, room.name, gx, gy) >= door_distance,
                             score, 0.0)
        if score.max() <= 0 or score.max() < min_clearance:
            continue
        j, i = np.unravel_index(int(np.argmax(score)), score.shape)
        out[room.name] = (float(gx[j, i]), float(gy[j, i]))
    return out
