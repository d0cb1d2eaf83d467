"""The loops of a world's room graph, for the mapping recorder's tour (ROS-free): which
loops there are and the waypoints that drive round one, through each of its doorways in
turn (docs/mapping_benchmark.md "Hybrid map tours")."""
from __future__ import annotations

import collections
import math
from typing import Dict, List, Optional, Tuple

import numpy as np


def room_loops(world, start_room: Optional[str] = None) -> List[List[Tuple[str, object]]]:
    """Independent loops of the world's room graph (rooms as nodes, doorways as edges, two
    doorways between the same rooms included): a breadth-first spanning tree from
    ``start_room`` (default the first room); each doorway not in it closes one loop, the
    tree path between its rooms and it. Each loop is a list of (room, doorway from that
    room into the next one), starting at the room nearest the tree's root."""
    names = [r.name for r in world.rooms]
    if not names:
        return []
    root = start_room if start_room in names else names[0]
    adj: Dict[str, List[Tuple[str, object]]] = {n: [] for n in names}
    for d in world.doorways:
        a, b = d.rooms
        if a in adj and b in adj and a != b:
            adj[a].append((b, d))
            adj[b].append((a, d))
    parent: Dict[str, Tuple[Optional[str], Optional[object]]] = {}
    depth: Dict[str, int] = {}
    tree = set()
    for r0 in [root] + names:
        if r0 in parent:
            continue
        parent[r0], depth[r0] = (None, None), 0
        queue = collections.deque([r0])
        while queue:
            u = queue.popleft()
            for v, d in adj[u]:
                if v not in parent:
                    parent[v], depth[v] = (u, d), depth[u] + 1
                    tree.add(id(d))
                    queue.append(v)

    def up(r: str) -> List[Tuple[str, object]]:  # (room, doorway to its parent) to the root
        out = []
        while parent[r][0] is not None:
            out.append((r, parent[r][1]))
            r = parent[r][0]
        return out + [(r, None)]
    loops = []
    for d in world.doorways:
        a, b = d.rooms
        if id(d) in tree or a not in adj or b not in adj or a == b:
            continue
        pa, pb = up(a), up(b)
        ra, rb = [r for r, _ in pa], [r for r, _ in pb]
        common = next(r for r in ra if r in rb)  # the lowest common ancestor
        down_a = pa[:ra.index(common) + 1]       # a ... common
        down_b = pb[:rb.index(common)]           # b ... below common
        # common -> ... -> a, through d into b, b -> ... -> common
        loop: List[Tuple[str, object]] = []
        chain = list(reversed(down_a))           # common first
        for i in range(len(chain) - 1):
            loop.append((chain[i][0], chain[i + 1][1]))
        loop.append((a, d))
        for r, door in down_b:
            loop.append((r, door))
        loops.append(loop)
    return loops


def loop_waypoints(world, loop: List[Tuple[str, object]], offset: float) -> np.ndarray:
    """Points ``offset`` before and behind each doorway of a loop, in driving order: the
    robot goes through each doorway in turn, from its room into the next."""
    pts = []
    for room, d in loop:
        n = np.array([-math.sin(d.yaw), math.cos(d.yaw)])  # passing direction
        c = np.asarray(d.center, float)
        at = world.room_at(float(c[0] - 0.4 * n[0]), float(c[1] - 0.4 * n[1]))
        if at is None or at.name != room:
            n = -n
        pts += [c - offset * n, c + offset * n]
    return np.asarray(pts)
