"""Per-room figures of the hybrid map's Object-Probability-Maps, like thesis figures
7.16-7.20: for every visited room of the topology, in the room's own frame, the most likely
room type of each camera-seen cell of the room (figure 7.16), the Object-Probability-Map of
each chosen class (``data_2d`` of the ObjectProbabilityMap answer, Eq. 5.10-5.15, figure
7.19) with the class' true objects, and the top three of the room's average room type
(Eq. 5.10, figure 7.20). The data are ``mapping_offline --rooms-out``'s
(``hybrid_report.h`` ``writeRoomFigureData``; docs/mapping_benchmark.md)."""
from __future__ import annotations

from pathlib import Path
from typing import Dict, List, Optional, Sequence

import numpy as np
import yaml

from active_object_search.core import vocab
from active_object_search.core.geometry import Pose2D
from active_object_search.mapping_eval.outputs import FREE, OCCUPIED, read_map
from active_object_search.mapping_eval.score import labelled_by_class, world_to_map
from active_object_search.sim.world import World

C_UNKNOWN, C_OUTSIDE = (0.78, 0.78, 0.78), (0.93, 0.93, 0.93)


class RoomData:
    """One room directory of ``--rooms-out``."""

    def __init__(self, folder: Path):
        self.folder = Path(folder)
        self.meta = yaml.safe_load((self.folder / "room.yaml").read_text())
        self.room = int(self.meta["room"])
        nav = self.meta["navigation"]
        self.resolution = float(nav["resolution"])
        self.origin = np.array(nav["origin"], dtype=float)
        self.region = np.load(self.folder / "region.npy").astype(bool)
        self.best_type = np.load(self.folder / "room_type_best.npy")
        self.navigation = read_map(self.folder / "navigation_map.yaml").grid
        self.objects = {int(o["id"]): o for o in self.meta.get("objects") or []}

    def extent(self, shape, resolution: float, origin) -> List[float]:
        h, w = shape
        return [origin[0], origin[0] + w * resolution, origin[1], origin[1] + h * resolution]

    def nav_extent(self) -> List[float]:
        return self.extent(self.region.shape, self.resolution, self.origin)

    def opm(self, object_id: int):
        """(data_2d (size_y, size_x), extent) of one class."""
        o = self.objects[object_id]
        v = o["voxels"]
        data = np.load(self.folder / o["file"])
        return data, self.extent(data.shape, float(v["resolution"]), v["origin"][:2])

    def window(self, margin: float = 0.3) -> List[float]:
        """[x0, x1, y0, y1] around the room region."""
        rr, cc = np.nonzero(self.region)
        if len(rr) == 0:
            return self.nav_extent()
        return [self.origin[0] + cc.min() * self.resolution - margin,
                self.origin[0] + (cc.max() + 1) * self.resolution + margin,
                self.origin[1] + rr.min() * self.resolution - margin,
                self.origin[1] + (rr.max() + 1) * self.resolution + margin]

    def centre(self) -> np.ndarray:
        """Centre of mass of the room's free cells (room frame)."""
        rr, cc = np.nonzero(self.region & (self.navigation == FREE))
        if len(rr) == 0:
            rr, cc = np.nonzero(self.region)
        if len(rr) == 0:
            return np.array(self.meta["robot_pose"][:2], dtype=float)
        return self.origin + (np.array([cc.mean(), rr.mean()]) + 0.5) * self.resolution


def read_rooms(folder: Path) -> List[RoomData]:
    return [RoomData(p) for p in sorted(Path(folder).glob("room_*"),
                                        key=lambda p: int(p.name.split("_")[1]))
            if (p / "room.yaml").is_file()]


def world_room_of(room: RoomData, world: World, start: Pose2D) -> Optional[str]:
    """The world room holding most of the room's region cells, taking the room frame for
    the map frame of the first scan (start pose): a room entered for the first time has the
    frame of the room it was seen from (Eq. 5.16 is then the identity), so every room frame
    is room 0's up to the SLAM drift."""
    rr, cc = np.nonzero(room.region & (room.navigation == FREE))
    if len(rr) == 0:
        return None
    pts = room.origin + (np.column_stack([cc, rr])[::7] + 0.5) * room.resolution
    c, s = np.cos(start.theta), np.sin(start.theta)
    wx = start.x + c * pts[:, 0] - s * pts[:, 1]
    wy = start.y + s * pts[:, 0] + c * pts[:, 1]
    counts: Dict[str, int] = {}
    for x, y in zip(wx, wy):
        r = world.room_at(float(x), float(y))
        if r is not None:
            counts[r.name] = counts.get(r.name, 0) + 1
    return max(counts, key=counts.get) if counts else None


def figure_classes(world: World, limit: int = 4) -> List[int]:
    """The classes of the world's search settings (in setting order, each once), else
    spoon: the chosen objects of the figures."""
    objs = vocab.objects()
    out: List[int] = []
    for key in sorted(world.settings, key=lambda k: (len(str(k)), str(k))):
        oid = objs.lookup(world.settings[key].object_class).object_id
        if oid is not None and int(oid) not in out:
            out.append(int(oid))
    return out[:limit] or [int(objs.lookup("spoon").object_id)]


def room_opm_figure(room: RoomData, world: World, start: Pose2D, path: Path,
                    object_ids: Sequence[int], world_room: Optional[str] = None) -> Path:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import LogNorm
    from matplotlib.patches import Patch

    rooms_vocab, objs = vocab.room_types(), vocab.objects()
    object_ids = [o for o in object_ids if o in room.objects]
    n = 2 + len(object_ids)
    cols = 3
    rows = (n + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(5.6 * cols, 5.0 * rows), squeeze=False)
    axes = axes.ravel()
    win = room.window()
    ext = room.nav_extent()
    outside = ~room.region
    label = "room %d%s" % (room.room, " (%s)" % world_room if world_room else "")

    def frame(ax, title: str) -> None:
        ax.contour(room.region.astype(float), levels=[0.5], colors=[(0.1, 0.3, 0.9)],
                   linewidths=1.0, origin="lower", extent=ext)
        for d in room.meta.get("doorways") or []:
            x, y, yaw = d["pose"]
            ax.annotate("", xy=(x + 0.35 * np.cos(yaw), y + 0.35 * np.sin(yaw)), xytext=(x, y),
                        arrowprops=dict(arrowstyle="->", color="m", lw=1.5))
            ax.text(x, y, " d%d->r%d" % (d["id"], d["other_room"]), color="m", fontsize=7)
        rx, ry, _ = room.meta["robot_pose"]
        ax.set_xlim(win[:2])
        ax.set_ylim(win[2:])
        ax.set_aspect("equal")
        ax.set_title(title, fontsize=9)
        ax.set_xlabel("x [m] (room frame)")
        ax.set_ylabel("y [m]")

    # (a) most likely room type of the room's camera-seen cells (figure 7.16)
    ax = axes[0]
    best = room.best_type
    seen = (best != 255) & room.region
    img = np.empty(best.shape + (3,))
    img[:] = C_UNKNOWN
    img[outside] = C_OUTSIDE
    types = sorted(set(best[seen].tolist()), key=lambda t: -int((best[seen] == t).sum()))
    cmap = plt.get_cmap("tab10")
    handles = []
    for k, t in enumerate(types[:9]):
        img[seen & (best == t)] = cmap(k)[:3]
        handles.append(Patch(color=cmap(k)[:3], label="%s (%.0f %%)" % (
            rooms_vocab.name(int(t)), 100.0 * float((best[seen] == t).mean()))))
    if len(types) > 9:
        img[seen & ~np.isin(best, types[:9])] = (0.45, 0.45, 0.45)
        handles.append(Patch(color=(0.45, 0.45, 0.45), label="%d other types" % (len(types) - 9)))
    img[room.navigation == OCCUPIED] = (0.0, 0.0, 0.0)
    ax.imshow(img, origin="lower", extent=ext, interpolation="nearest")
    ax.legend(handles=handles, fontsize=6.5, loc="upper center", bbox_to_anchor=(0.5, -0.12),
              ncol=2)
    frame(ax, "%s: most likely room type (camera-seen cells of the room)" % label)

    # (b..) the Object-Probability-Map of each chosen class (figure 7.19)
    labelled = labelled_by_class(world)
    for k, oid in enumerate(object_ids):
        ax = axes[1 + k]
        data, oext = room.opm(oid)
        base = np.where(room.navigation == OCCUPIED, 0.35,
                        np.where(room.navigation == FREE, 1.0, 0.8))
        ax.imshow(base, origin="lower", extent=ext, cmap="gray", vmin=0, vmax=1,
                  interpolation="nearest")
        pos = data[data > 0]
        if len(pos):
            vmin = max(float(np.percentile(pos, 1)), 1e-9)
            vmax = max(float(pos.max()), vmin * 10)
            im = ax.imshow(np.ma.masked_less_equal(data, 0.0), origin="lower", extent=oext,
                           interpolation="nearest", cmap="viridis",
                           norm=LogNorm(vmin=vmin, vmax=vmax))
            fig.colorbar(im, ax=ax, fraction=0.046, pad=0.04,
                         label="P(%s) per 0.1 m column (log)" % objs.name(oid))
        for _, center, _size, _yaw in labelled.get(oid, []):
            p = world_to_map(start, np.asarray(center[:2])[None])[0]
            ax.plot(p[0], p[1], "x", color="red", ms=8, mew=2)
        o = room.objects[oid]
        frame(ax, "Object-Probability-Map of %s: P_r = %.3f, E_r = %.0f s, T_r = %.0f s\n"
                  "(true %s: red x; 0 outside the room and over free floor)"
              % (objs.name(oid), float(o["object_probability"]),
                 float(o["expected_search_time"]), float(o["search_time"]), objs.name(oid)))

    # (last) the average room type of the room, top three (figure 7.20)
    ax = axes[1 + len(object_ids)]
    avg = np.asarray(room.meta["average_room_type"], dtype=float)
    top = np.argsort(-avg)[:3]
    ax.bar(range(3), avg[top], color=[cmap(k) for k in range(3)])
    ax.set_xticks(range(3))
    ax.set_xticklabels([rooms_vocab.name(int(t)) for t in top], fontsize=8)
    ax.set_ylim(0, 1)
    for i, t in enumerate(top):
        ax.text(i, avg[t] + 0.02, "%.2f" % avg[t], ha="center", fontsize=8)
    ax.set_title("%s: average room type (Eq. 5.10) over %d camera cells, top 3"
                 % (label, int(room.meta.get("camera_cells", 0))), fontsize=9)
    for ax in axes[2 + len(object_ids):]:
        ax.axis("off")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(str(path), dpi=80)
    plt.close(fig)
    return path


def opm_figures(rooms_dir: Path, world: World, start: Pose2D, folder: Path,
                object_ids: Optional[Sequence[int]] = None,
                prefix: Optional[str] = None) -> Dict[int, Path]:
    """One PNG per visited room, ``opm_<world>_room<id>.png``."""
    ids = list(object_ids) if object_ids else figure_classes(world)
    out: Dict[int, Path] = {}
    for room in read_rooms(rooms_dir):
        name = "opm_%s_room%d.png" % (prefix or world.name, room.room)
        out[room.room] = room_opm_figure(room, world, start, Path(folder) / name, ids,
                                         world_room_of(room, world, start))
    return out
