"""Top-down picture of a world: rooms coloured by room type, walls with doorway gaps,
lintels, furniture, labelled objects, start poses, and an optional trajectory coloured by
segment (the evaluation draws thesis-style trajectories with it, figures 7.25-7.29)."""
from __future__ import annotations

import math
from typing import Dict, Mapping, Optional, Sequence, Tuple

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402
from matplotlib.patches import FancyArrow, Polygon  # noqa: E402

from active_object_search.core.geometry import point_segment_distances  # noqa: E402
from active_object_search.sim.scene import BoxPrim, build_primitives  # noqa: E402
from active_object_search.sim.world import World  # noqa: E402

#: thesis colours of the search tasks (figures 7.26-7.29)
SEGMENT_COLORS: Dict[str, str] = {
    "exploration": "tab:blue", "doorway": "tab:red", "search": "tab:green",
    "start": "cyan", "found": "purple", "peek": "tab:orange",
}

#: pale colours of the room types the built-in worlds use; others cycle through tab20
_ROOM_TYPE_COLORS = {
    "living_room": "#d8efe9", "kitchen": "#c6d8ef", "kitchenette": "#b7cdee",
    "dining_room": "#cfe8c6", "bedroom": "#f2c6d3", "home_office": "#f4d7a6",
    "corridor": "#e3e3e3", "office": "#f7e6b5", "conference_room": "#e4d3f0",
    "shower": "#c9e3f5", "reception": "#f0cfb5", "engine_room": "#d9cbb8",
    "closet": "#e6f0c0", "lobby": "#efe3d0", "basement": "#d5d0c8",
}


def room_type_color(room_type_id: int) -> str:
    from active_object_search.core import vocab

    name = vocab.room_types().name(room_type_id)
    if name in _ROOM_TYPE_COLORS:
        return _ROOM_TYPE_COLORS[name]
    rgba = plt.get_cmap("tab20")(room_type_id % 20)
    return matplotlib.colors.to_hex([0.6 + 0.4 * c for c in rgba[:3]])


def _box_corners(box: BoxPrim) -> np.ndarray:
    c, s = math.cos(box.yaw), math.sin(box.yaw)
    hx, hy = box.size[0] / 2.0, box.size[1] / 2.0
    local = np.array([[-hx, -hy], [hx, -hy], [hx, hy], [-hx, hy]])
    return local @ np.array([[c, s], [-s, c]]) + box.center[:2]


def label_point(poly: np.ndarray, step: float = 0.1) -> np.ndarray:
    """A point well inside a polygon (the sampled point farthest from its edges), where
    the vertex mean of an L-shaped room may lie outside it."""
    from matplotlib.path import Path as MplPath

    lo, hi = poly.min(axis=0), poly.max(axis=0)
    gx, gy = np.meshgrid(np.arange(lo[0], hi[0], step) + step / 2,
                         np.arange(lo[1], hi[1], step) + step / 2)
    pts = np.column_stack([gx.ravel(), gy.ravel()])
    pts = pts[MplPath(poly).contains_points(pts)]
    if len(pts) == 0:
        return poly.mean(axis=0)
    dist = point_segment_distances(pts, poly, np.roll(poly, -1, axis=0))[0].min(axis=1)
    return pts[int(np.argmax(dist))]


def render_world(world: World, out_path: Optional[str] = None,
                 trajectory: Optional[np.ndarray] = None,
                 segments: Optional[Sequence[str]] = None,
                 segment_colors: Optional[Mapping[str, str]] = None,
                 title: Optional[str] = None, labels: bool = True,
                 dpi: int = 150) -> "plt.Figure":
    """Draw ``world`` (and a trajectory: (N, 2) points, ``segments[i]`` the label of the
    step from point i to i + 1) and save it to ``out_path`` when given."""
    owners, boxes = build_primitives(world)
    xmin, ymin, xmax, ymax = world.bounds(margin=0.3)
    width_in = 9.0
    height_in = max(3.0, width_in * (ymax - ymin) / (xmax - xmin)) + 0.8
    fig, ax = plt.subplots(figsize=(width_in, height_in))
    ax.set_aspect("equal")
    ax.set_xlim(xmin, xmax)
    ax.set_ylim(ymin, ymax)

    # rooms and room-type areas
    used_types: Dict[str, str] = {}
    for room in world.rooms:
        col = room_type_color(room.room_type_id)
        used_types[room.room_type] = col
        ax.add_patch(Polygon(room.polygon, closed=True, facecolor=col, edgecolor="none",
                             zorder=0))
        for area in room.areas:
            acol = room_type_color(area.room_type_id)
            used_types[area.room_type] = acol
            ax.add_patch(Polygon(area.polygon, closed=True, facecolor=acol,
                                 edgecolor="none", zorder=0.5))
        c = label_point(room.polygon)
        ax.text(c[0], c[1], room.name, fontsize=13, fontweight="bold", color="0.25",
                ha="center", va="center", alpha=0.55, zorder=1)

    # walls, lintels, furniture, objects from the same primitives the ray caster uses
    for box in boxes:
        owner = owners[box.owner]
        corners = _box_corners(box)
        if owner.kind == "wall":
            ax.add_patch(Polygon(corners, closed=True, facecolor="0.15", edgecolor="none",
                                 zorder=3))
        elif owner.kind == "lintel":
            ax.add_patch(Polygon(corners, closed=True, facecolor="none",
                                 edgecolor="#8b4513", hatch="////", lw=0.8, zorder=3))
        elif owner.kind == "furniture":
            z0, _ = box.z_range
            col = np.array(owner.color) / 255.0
            ax.add_patch(Polygon(corners, closed=True, facecolor=col,
                                 alpha=0.55 if z0 > 0.3 else 0.85,
                                 edgecolor="0.3", lw=0.5, zorder=4 if z0 > 0.3 else 5))
    for item in world.furniture:
        if labels:
            ax.text(item.center[0], item.center[1], item.name.replace("_", " "),
                    fontsize=5.5, ha="center", va="center", color="0.1", zorder=6)
    for obj in world.objects:
        col = np.array(owners[[o.name for o in owners].index(obj.name)].color) / 255.0
        ax.plot(obj.position[0], obj.position[1], "s", ms=3.5, color=col, mec="k",
                mew=0.4, zorder=7)
        if labels:
            ax.text(obj.position[0] + 0.05, obj.position[1] + 0.05, obj.coco_class,
                    fontsize=4.5, color="0.05", zorder=8)
    for door in world.doorways:
        ax.plot(door.center[0], door.center[1], "o", ms=4, color="#8b4513", zorder=8)

    # search setting targets, numbered by the first setting using them
    numbered: Dict[str, int] = {}
    for key in sorted(world.settings, key=lambda k: (len(k), k)):
        target = world.settings[key].target
        if target not in numbered:
            numbered[target] = len(numbered) + 1
    for target, num in numbered.items():
        obj = world.object_named(target)
        ax.plot(obj.position[0], obj.position[1], "o", ms=11, mfc="none", mec="red",
                mew=1.5, zorder=9)
        ax.text(obj.position[0] + 0.13, obj.position[1] - 0.25, "%d: %s" % (num, obj.coco_class),
                fontsize=8, color="red", fontweight="bold", zorder=9)

    for name, start in world.start_poses.items():
        ax.add_patch(FancyArrow(start.x, start.y, 0.35 * math.cos(start.yaw),
                                0.35 * math.sin(start.yaw), width=0.06, head_width=0.18,
                                head_length=0.14, color="cyan", ec="k", lw=0.5, zorder=10))
        ax.text(start.x - 0.2, start.y + 0.15, "S%s" % name, fontsize=8, color="teal",
                fontweight="bold", zorder=10)

    if trajectory is not None and len(trajectory) > 1:
        pts = np.asarray(trajectory, dtype=float)[:, :2]
        colors = dict(SEGMENT_COLORS)
        colors.update(segment_colors or {})
        labs = list(segments) if segments is not None else ["exploration"] * (len(pts) - 1)
        if len(labs) != len(pts) - 1:
            raise ValueError("segments: expected %d labels (one per step), got %d"
                             % (len(pts) - 1, len(labs)))
        segs = np.stack([pts[:-1], pts[1:]], axis=1)
        lc = LineCollection(segs, colors=[colors.get(lab, "k") for lab in labs],
                            linewidths=1.8, zorder=11)
        ax.add_collection(lc)
        ax.plot(pts[0, 0], pts[0, 1], "o", color=colors["start"], ms=7, mec="k", zorder=12)
        ax.plot(pts[-1, 0], pts[-1, 1], "o", color=colors["found"], ms=7, mec="k", zorder=12)

    handles = [plt.Rectangle((0, 0), 1, 1, color=c) for c in used_types.values()]
    ax.legend(handles, [t.replace("_", " ") for t in used_types], loc="upper center",
              bbox_to_anchor=(0.5, -0.09), ncol=min(6, len(used_types)), fontsize=7,
              frameon=False)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(title or "world %s: %s" % (world.name, world.description), fontsize=9)
    ax.grid(True, lw=0.3, alpha=0.4)
    fig.tight_layout()
    if out_path:
        fig.savefig(out_path, dpi=dpi)
        plt.close(fig)
    return fig


def render_views(world: World, out_path: Optional[str] = None,
                 poses: Optional[Sequence[Tuple[str, float, float, float]]] = None,
                 dpi: int = 110) -> "plt.Figure":
    """What the simulated main camera sees (RGB and depth, NaN black) and what the door
    camera sees, from each start pose (or the given (label, x, y, yaw) poses) and from
    under the first doorway."""
    from active_object_search.sim.options import CameraOptions, DoorCameraOptions
    from active_object_search.sim.scene import Scene
    from active_object_search.sim.sensors import DepthCamera

    scene = Scene(world)
    main_cam = DepthCamera(CameraOptions(depth_noise=0.0))
    door_cam = DepthCamera(DoorCameraOptions(depth_noise=0.0))
    views = list(poses) if poses is not None else [
        ("start %s" % k, p.x, p.y, p.yaw) for k, p in world.start_poses.items()]
    door = world.doorways[0] if world.doorways else None
    rows = len(views) + (1 if door is not None else 0)
    fig, axes = plt.subplots(rows, 3, figsize=(10, 2.6 * rows), squeeze=False)
    for r, (label, x, y, yaw) in enumerate(views):
        frame = main_cam.render(scene, x, y, yaw)
        door_frame = door_cam.render(scene, x, y, yaw)
        axes[r, 0].imshow(frame.rgb)
        axes[r, 0].set_title("%s: RGB" % label, fontsize=8)
        axes[r, 1].imshow(frame.points[..., 2], cmap="viridis", vmin=0.0, vmax=3.5)
        axes[r, 1].set_title("depth z [0.55, 3.5] m (NaN white)", fontsize=8)
        axes[r, 2].imshow(door_frame.points[..., 2], cmap="magma", vmin=0.5, vmax=1.6)
        axes[r, 2].set_title("door camera depth", fontsize=8)
    if door is not None:
        r = rows - 1
        yaw = door.yaw + math.pi / 2
        x, y = door.center
        frame = main_cam.render(scene, x - 1.5 * math.cos(yaw), y - 1.5 * math.sin(yaw), yaw)
        axes[r, 0].imshow(frame.rgb)
        axes[r, 0].set_title("1.5 m before %s" % door.name, fontsize=8)
        axes[r, 1].imshow(frame.points[..., 2], cmap="viridis", vmin=0.0, vmax=3.5)
        axes[r, 1].set_title("depth", fontsize=8)
        door_frame = door_cam.render(scene, x + 0.05 * math.cos(yaw),
                                     y + 0.05 * math.sin(yaw), yaw)
        axes[r, 2].imshow(door_frame.points[..., 2], cmap="magma", vmin=0.5, vmax=1.6)
        axes[r, 2].set_title("door camera under it: lintel 0.95 m, ceiling 1.45 m",
                             fontsize=8)
    for ax in axes.ravel():
        ax.set_xticks([])
        ax.set_yticks([])
    fig.suptitle("world %s: simulated camera views" % world.name, fontsize=10)
    fig.tight_layout()
    if out_path:
        fig.savefig(out_path, dpi=dpi)
        plt.close(fig)
    return fig


def main(argv: Optional[Sequence[str]] = None) -> int:
    import argparse

    from active_object_search.sim.world import WorldFormatError, load_world

    parser = argparse.ArgumentParser(description="Draw a simulator world top-down.")
    parser.add_argument("--world", default="home", help="built-in name or world file")
    parser.add_argument("--out", required=True, help="PNG file to write")
    parser.add_argument("--trajectory", help="CSV of x,y[,segment] rows to overlay")
    parser.add_argument("--no-labels", action="store_true", help="omit name labels")
    parser.add_argument("--dpi", type=int, default=150)
    parser.add_argument("--views", help="also write the camera views from the start "
                        "poses and a doorway to this PNG")
    args = parser.parse_args(argv)
    try:
        world = load_world(args.world)
    except WorldFormatError as err:
        parser.error(str(err))
    traj = segs = None
    if args.trajectory:
        rows = [line.strip().split(",") for line in open(args.trajectory, encoding="utf-8")
                if line.strip() and not line.startswith("#")]
        traj = np.array([[float(r[0]), float(r[1])] for r in rows])
        if all(len(r) > 2 for r in rows):
            segs = [r[2].strip() for r in rows[:-1]]
    render_world(world, args.out, traj, segs, labels=not args.no_labels, dpi=args.dpi)
    print("wrote %s" % args.out)
    if args.views:
        render_views(world, args.views)
        print("wrote %s" % args.views)
    return 0
