"""The movement matrix M of Eq. 5.30 and the doorway path behind each entry (listing 6.13,
thesis 5.5.7 "Times for movement" and 6.6.2 "Update of the topological map").

The time from room A to room B is the time to leave A from its centre through a doorway
(``RoomMsg.to_doorway_times``) plus the times to traverse the rooms on the way from the
doorway it was entered by to the doorway it is left by (``DoorwayMsg.traverse_times``);
the target room's own centre is not added (its search starts at its doorway), as the
thesis defines it. Thesis 6.6.2 builds a graph whose nodes are doorways; here a doorway
is two nodes, one per side ("at doorway d, entering room R"), so that a traversal edge
always crosses the room that was really entered (with one node per doorway a shortest
path could "traverse" the room it just left). Room centres are source nodes. All
shortest times come from ``scipy.sparse.csgraph.shortest_path`` (Dijkstra) with
predecessors, from which the doorway sequence and the rooms on the way are read.
"""
from __future__ import annotations

import dataclasses
from typing import AbstractSet, Dict, List, Tuple

import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import shortest_path

from active_object_search.planning.high_level.topological_map import TopologicalMap


@dataclasses.dataclass(frozen=True)
class Movement:
    """Listing 6.13's travel_times, travel_paths and travel_waypoints.

    ``times[a, b]``: M_{a,b} [s], 0 on the diagonal, inf where b cannot be reached.
    ``doorways[a][b]``: doorway indexes passed from a to b, in order (empty for a == b
    or unreachable b). ``rooms[a][b]``: the room entered through each of those doorways
    (the last one is b)."""
    times: np.ndarray
    doorways: Tuple[Tuple[Tuple[int, ...], ...], ...]
    rooms: Tuple[Tuple[Tuple[int, ...], ...], ...]

    def reachable(self, a: int, b: int) -> bool:
        return bool(np.isfinite(self.times[a, b]))


def movement(topo: TopologicalMap, blocked: AbstractSet[int] = frozenset()) -> Movement:
    """M and its paths for ``topo``; doorways in ``blocked`` (ones the low-level planner
    failed to pass) are left out of the graph."""
    n, nd = topo.n_rooms, len(topo.doorways)
    # node ids: 2*d + s is doorway d entered towards its side s (0: room1, 1: room2);
    # 2*nd + r is the centre of room r
    def side_node(d: int, room: int) -> int:
        door = topo.doorways[d]
        return 2 * d + (0 if room == door.room1 else 1)

    edges: Dict[Tuple[int, int], float] = {}

    def add(i: int, j: int, w: float) -> None:
        if w < 0.0 or not np.isfinite(w):
            return
        if w < edges.get((i, j), np.inf):
            edges[(i, j)] = w

    for room in topo.rooms:
        for d, t in zip(room.doorways, room.to_doorway_times):
            door = topo.doorways[d]
            if d in blocked or room.id not in (door.room1, door.room2):
                continue
            target = door.other_side(room.id)
            if target < 0:
                continue  # the other side is not a known room yet
            add(2 * nd + room.id, side_node(d, target), float(t))
    for a, door_a in enumerate(topo.doorways):
        if a in blocked or not door_a.traverse_times:
            continue
        for entered in (door_a.room1, door_a.room2):
            if entered < 0:
                continue
            for b in topo.rooms[entered].doorways:
                if b == a or b in blocked:
                    continue
                door_b = topo.doorways[b]
                if entered not in (door_b.room1, door_b.room2):
                    continue
                target = door_b.other_side(entered)
                if target < 0:
                    continue
                add(side_node(a, entered), side_node(b, target),
                    float(door_a.traverse_times[b]))

    size = 2 * nd + n
    if edges:
        (rows, cols), weights = zip(*edges.keys()), list(edges.values())
        graph = csr_matrix((np.asarray(weights, dtype=np.float64),
                            (np.asarray(rows), np.asarray(cols))), shape=(size, size))
    else:
        graph = csr_matrix((size, size), dtype=np.float64)
    dist, pred = shortest_path(graph, method="D", directed=True,
                               indices=np.arange(2 * nd, size), return_predecessors=True)

    times = np.full((n, n), np.inf)
    np.fill_diagonal(times, 0.0)
    door_paths: List[List[Tuple[int, ...]]] = [[() for _ in range(n)] for _ in range(n)]
    room_paths: List[List[Tuple[int, ...]]] = [[() for _ in range(n)] for _ in range(n)]
    # the room each side node enters
    node_room = np.full(size, -1)
    for d, door in enumerate(topo.doorways):
        node_room[2 * d], node_room[2 * d + 1] = door.room1, door.room2
    for a in range(n):
        for b in range(n):
            if a == b:
                continue
            candidates = [side_node(d, b) for d in topo.rooms[b].doorways
                          if b in (topo.doorways[d].room1, topo.doorways[d].room2)]
            if not candidates:
                continue
            best = min(candidates, key=lambda j: dist[a, j])
            if not np.isfinite(dist[a, best]):
                continue
            times[a, b] = dist[a, best]
            nodes = []
            j = best
            while j != 2 * nd + a and j >= 0:
                nodes.append(j)
                j = pred[a, j]
            nodes.reverse()
            door_paths[a][b] = tuple(j // 2 for j in nodes)
            room_paths[a][b] = tuple(int(node_room[j]) for j in nodes)
    return Movement(times, tuple(tuple(r) for r in door_paths),
                    tuple(tuple(r) for r in room_paths))
