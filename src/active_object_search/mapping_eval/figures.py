"""Per-room PNG figures of the semantic room maps, like thesis figures 7.16-7.19: the
occupancy with the down-projected obstacles, the most likely room type per cell and the
object probability of one class (docs/mapping_benchmark.md says how to read them)."""
from __future__ import annotations

from pathlib import Path
from typing import Dict, Optional, Sequence

import numpy as np

from active_object_search.core import vocab
from active_object_search.core.geometry import Pose2D
from active_object_search.mapping_eval.outputs import (FREE, OCCUPIED, MappingOutput)
from active_object_search.mapping_eval.score import labelled_by_class, world_to_map
from active_object_search.sim.world import World

#: colours of the occupancy panel (RGB 0..1)
C_FREE, C_UNKNOWN, C_WALL, C_PROJECTED = (1.0, 1.0, 1.0), (0.78, 0.78, 0.78), \
    (0.0, 0.0, 0.0), (0.93, 0.45, 0.05)


def occupancy_rgb(out: MappingOutput) -> np.ndarray:
    """(H, W, 3): free white, unknown grey, SLAM-grid obstacles black, obstacles only the
    down-projection of the OctoMap added (table tops, shelves) orange."""
    nav = out.navigation.grid
    img = np.empty(nav.shape + (3,))
    img[:] = C_UNKNOWN
    img[nav == FREE] = C_FREE
    img[nav == OCCUPIED] = C_PROJECTED
    slam = _slam_on_nav(out)
    img[(nav == OCCUPIED) & (slam == OCCUPIED)] = C_WALL
    return img


def _slam_on_nav(out: MappingOutput) -> np.ndarray:
    """The SLAM grid resampled onto the navigation map's cells (-1 off its extent)."""
    nav, slam = out.navigation, out.slam
    centres = nav.cell_centres().reshape(-1, 2)
    r, c = slam.cell_of(centres)
    ok = (r >= 0) & (c >= 0) & (r < slam.grid.shape[0]) & (c < slam.grid.shape[1])
    vals = np.full(len(centres), -1, dtype=np.int8)
    vals[ok] = slam.grid[r[ok], c[ok]]
    return vals.reshape(nav.grid.shape)


def object_probability_grid(out: MappingOutput, object_id: int) -> np.ndarray:
    """(H, W) max over height of P(O_c^o | I, x) of one class per navigation cell (NaN
    where its object map touched no voxel)."""
    nav = out.navigation
    rows = out.object_cells[out.object_cells[:, 3] == object_id]
    grid = np.full(nav.grid.shape, np.nan)
    if len(rows) == 0:
        return grid
    r, c = nav.cell_of(rows[:, :2])
    ok = (r >= 0) & (c >= 0) & (r < grid.shape[0]) & (c < grid.shape[1])
    flat = np.full(grid.size, -np.inf)
    np.maximum.at(flat, r[ok] * grid.shape[1] + c[ok], rows[ok, 4].astype(float))
    flat[~np.isfinite(flat)] = np.nan
    return flat.reshape(grid.shape)


def figure_class(world: World, room_name: str, out: MappingOutput,
                 requested: Optional[str] = None) -> Optional[int]:
    """The class shown for a room: ``requested``; else the class searched in a setting
    of the world whose target lies in the room; else the class placed in the room whose
    object map holds the highest value."""
    objs = vocab.objects()
    if requested:
        return objs.object_id(requested)
    room = world.room(room_name)
    for setting in world.settings.values():
        try:
            target = world.object_named(setting.target)
        except KeyError:
            continue
        at = world.room_at(float(target.position[0]), float(target.position[1]))
        if at is not None and at.name == room.name:
            oid = objs.lookup(setting.object_class).object_id
            if oid is not None:
                return int(oid)
    best, best_val = None, -1.0
    for oid, items in labelled_by_class(world).items():
        if not any(world.room_at(float(i[1][0]), float(i[1][1])) is room for i in items):
            continue
        vals = out.object_cells[out.object_cells[:, 3] == oid, 4]
        v = float(vals.max()) if len(vals) else 0.0
        if v > best_val:
            best, best_val = oid, v
    return best


def _room_window(out: MappingOutput, world: World, start: Pose2D, room_name: str,
                 margin: float = 0.3):
    """(row slice, col slice, map-frame polygon) of a room on the navigation map."""
    nav = out.navigation
    poly = world_to_map(start, world.room(room_name).polygon)
    lo, hi = poly.min(axis=0) - margin, poly.max(axis=0) + margin
    r0, c0 = nav.cell_of(lo[None])
    r1, c1 = nav.cell_of(hi[None])
    h, w = nav.grid.shape
    rs = slice(int(np.clip(r0[0], 0, h)), int(np.clip(r1[0] + 1, 0, h)))
    cs = slice(int(np.clip(c0[0], 0, w)), int(np.clip(c1[0] + 1, 0, w)))
    return rs, cs, poly


def room_figure(out: MappingOutput, world: World, start: Pose2D, room_name: str,
                path: Path, object_id: Optional[int] = None) -> Optional[Path]:
    """Write the three panels of one room; None when the room lies off the map."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Patch, Polygon

    nav = out.navigation
    rs, cs, poly = _room_window(out, world, start, room_name)
    if rs.stop <= rs.start or cs.stop <= cs.start:
        return None
    res = nav.resolution
    extent = [nav.origin[0] + cs.start * res, nav.origin[0] + cs.stop * res,
              nav.origin[1] + rs.start * res, nav.origin[1] + rs.stop * res]
    occ = occupancy_rgb(out)[rs, cs]
    rooms_vocab = vocab.room_types()
    fig, axes = plt.subplots(1, 3, figsize=(16, 6.4))

    def frame(ax, title: str) -> None:
        ax.add_patch(Polygon(poly, closed=True, fill=False, ec=(0.1, 0.3, 0.9), lw=1.2,
                             ls="--"))
        ax.set_title(title, fontsize=10)
        ax.set_xlabel("x [m] (map frame)")
        ax.set_aspect("equal")

    # 1: occupancy and the down-projected obstacles
    ax = axes[0]
    ax.imshow(occ, origin="lower", extent=extent, interpolation="nearest")
    for item in world.furniture:
        if item.kind == "table":
            _draw_box(ax, start, item.center, item.size, item.yaw, (0.1, 0.3, 0.9))
    traj = out.trajectory
    if len(traj):
        ax.plot(traj[:, 1], traj[:, 2], color=(0.1, 0.5, 0.1), lw=0.8)
    ax.set_xlim(extent[:2])
    ax.set_ylim(extent[2:])
    ax.set_ylabel("y [m] (map frame)")
    ax.legend(handles=[Patch(color=C_WALL, label="SLAM grid obstacle"),
                       Patch(color=C_PROJECTED, label="3D obstacle projected down"),
                       Patch(color=C_UNKNOWN, label="unknown"),
                       Patch(fc="none", ec=(0.1, 0.3, 0.9), label="true table / desk top")],
              fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=2)
    frame(ax, "%s: navigation map" % room_name)

    # 2: most likely room type of the camera-seen cells
    ax = axes[1]
    seen = out.room_types_seen[rs, cs]
    best = np.argmax(out.room_types[rs, cs], axis=2)
    img = np.empty(seen.shape + (3,))
    img[:] = C_UNKNOWN
    types = sorted(set(best[seen].tolist()), key=lambda t: -int((best[seen] == t).sum()))
    cmap = plt.get_cmap("tab10")
    handles = []
    for k, t in enumerate(types[:10]):
        col = cmap(k)[:3]
        img[seen & (best == t)] = col
        share = float((best[seen] == t).mean())
        handles.append(Patch(color=col, label="%s (%.0f %%)" % (rooms_vocab.name(t),
                                                                 100 * share)))
    if len(types) > 10:
        img[seen & ~np.isin(best, types[:10])] = (0.5, 0.5, 0.5)
        handles.append(Patch(color=(0.5, 0.5, 0.5), label="%d other types" % (len(types) - 10)))
    img[nav.grid[rs, cs] == OCCUPIED] = C_WALL
    ax.imshow(img, origin="lower", extent=extent, interpolation="nearest")
    for r in world.rooms:
        if r.name == room_name:
            for area in r.areas:
                a = world_to_map(start, area.polygon)
                ax.add_patch(Polygon(a, closed=True, fill=False, ec="k", lw=0.8, ls=":"))
    ax.legend(handles=handles, fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.13),
              ncol=2)
    frame(ax, "most likely room type (unseen: grey; areas dotted)")

    # 3: object probability of one class
    ax = axes[2]
    ax.imshow(occ * 0.35 + 0.65, origin="lower", extent=extent, interpolation="nearest")
    if object_id is not None:
        prob = object_probability_grid(out, object_id)[rs, cs]
        vmax = float(np.nanmax(prob)) if np.isfinite(prob).any() else 1.0
        im = ax.imshow(np.ma.masked_invalid(prob), origin="lower", extent=extent,
                       interpolation="nearest", cmap="viridis", vmin=0.0,
                       vmax=max(vmax, 1e-6))
        fig.colorbar(im, ax=ax, fraction=0.046, pad=0.04, label="max over height of "
                     "P(O | I, x)")
        for _, center, size, yaw in labelled_by_class(world).get(object_id, []):
            p = world_to_map(start, np.asarray(center[:2])[None])[0]
            ax.plot(p[0], p[1], "x", color="red", ms=8, mew=2)
        title = "P(%s) (true positions: red x)" % vocab.objects().name(object_id)
    else:
        title = "no object class placed in this room"
    frame(ax, title)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(str(path), dpi=110)
    plt.close(fig)
    return path


def _draw_box(ax, start: Pose2D, center, size, yaw, color) -> None:
    from matplotlib.patches import Polygon
    c, s = np.cos(yaw), np.sin(yaw)
    half = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1]]) * np.asarray(size[:2]) / 2.0
    corners = half @ np.array([[c, s], [-s, c]]) + np.asarray(center[:2])
    ax.add_patch(Polygon(world_to_map(start, corners), closed=True, fill=False, ec=color,
                         lw=1.0))


def room_figures(out: MappingOutput, world: World, start: Pose2D, rooms: Sequence[str],
                 folder: Path, requested_class: Optional[str] = None) -> Dict[str, Path]:
    """One PNG per room (``mapping_<world>_<room>.png``)."""
    written: Dict[str, Path] = {}
    for name in rooms:
        oid = figure_class(world, name, out, requested_class)
        p = room_figure(out, world, start, name,
                        Path(folder) / ("mapping_%s_%s.png" % (world.name, name)), oid)
        if p is not None:
            written[name] = p
    return written
