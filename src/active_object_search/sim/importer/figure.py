"""Top-down pictures of a world (the simulator's render_world is not available yet):
walls as the simulator builds them (sim.scene.build_primitives, doorway gaps cut),
rooms tinted by type, furniture, objects, start poses and search targets."""
from __future__ import annotations

import math

import numpy as np

from active_object_search.sim import scene as sim_scene
from active_object_search.sim.world import World


def _rect(center, size, yaw) -> np.ndarray:
    c, s = math.cos(yaw), math.sin(yaw)
    hx, hy = size[0] / 2.0, size[1] / 2.0
    local = np.array([[-hx, -hy], [hx, -hy], [hx, hy], [-hx, hy]])
    return local @ np.array([[c, s], [-s, c]]) + np.asarray(center)[:2]


def plot_world(world: World, path: str, title: str = "") -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Polygon

    fig, ax = plt.subplots(figsize=(7, 7))
    cmap = plt.get_cmap("Pastel1")
    types = sorted({r.room_type for r in world.rooms})
    for room in world.rooms:
        ax.add_patch(Polygon(room.polygon, closed=True,
                             color=cmap(types.index(room.room_type) % 9), alpha=0.8, lw=0))
        for area in room.areas:
            ax.add_patch(Polygon(area.polygon, closed=True, fill=False, ls=":", lw=0.8,
                                 ec="grey"))
        c = room.polygon.mean(axis=0)
        ax.text(c[0], c[1], "%s\n%s" % (room.name, room.room_type), fontsize=6,
                ha="center", va="center", color="dimgrey")
    owners, boxes = sim_scene.build_primitives(world)
    for box in boxes:
        kind = owners[box.owner].kind
        z0, z1 = box.z_range
        if kind == "wall" and z0 <= 1.0 <= z1:
            ax.add_patch(Polygon(_rect(box.center, box.size, box.yaw), closed=True,
                                 color="black", lw=0))
    for item in world.furniture:
        ax.add_patch(Polygon(_rect(item.center, item.size, item.yaw), closed=True,
                             fc=np.array(item.color or (150, 120, 90)) / 255.0, ec="k",
                             lw=0.4))
    targets = {s.target for s in world.settings.values()}
    for obj in world.objects:
        mark = "*" if obj.name in targets else "."
        ax.plot(obj.position[0], obj.position[1], mark, color="crimson" if mark == "*"
                else "navy", ms=9 if mark == "*" else 3)
        if obj.name in targets:
            ax.text(obj.position[0], obj.position[1] + 0.15, obj.coco_class, fontsize=6,
                    color="crimson", ha="center")
    for start in world.start_poses.values():
        ax.plot(start.x, start.y, "^", color="green", ms=5)
    for door in world.doorways:
        ax.plot(door.center[0], door.center[1], "s", mfc="none", mec="orange", ms=4)
    xmin, ymin, xmax, ymax = world.bounds(margin=0.3)
    ax.set_xlim(xmin, xmax)
    ax.set_ylim(ymin, ymax)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(title or world.name, fontsize=8)
    fig.savefig(path, dpi=90, bbox_inches="tight")
    plt.close(fig)
