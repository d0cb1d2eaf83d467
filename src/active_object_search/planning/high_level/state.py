"""The search state kept per room across the searches of a session (listing 6.15) and
the handling of the low-level planner's results (thesis 6.6.2)."""
from __future__ import annotations

import dataclasses
import itertools
from typing import Dict, List, Optional, Sequence, Set, Tuple

from active_object_search.planning.high_level.tasks import Task, TaskType
from active_object_search.planning.high_level.topological_map import (TopologicalMap,
                                                                      attributes)


class TaskResult:
    """``HighLevelTask`` result numbers (listing 6.20)."""
    SUCCEEDED = 0
    ABORTED = 1
    OBJECT_FOUND = 2
    NEW_DOORWAY_FOUND = 3
    NAMES = {0: "SUCCEEDED", 1: "ABORTED", 2: "OBJECT_FOUND", 3: "NEW_DOORWAY_FOUND"}


@dataclasses.dataclass
class SearchState:
    """Listing 6.15, plus what this package adds to keep a search from looping.

    ``visited[r]``: the robot has had a first look at room r (a PEEK, an exploration or
    a search there, or it started there). ``explored[r]``, ``searched[r]``: as in the
    thesis. ``blocked``: doorways the low-level planner failed to pass
    ``max_task_aborts`` times since the last task that succeeded; ``aborts`` counts failures per task;
    ``given_up``: what was given up, for the result message. ``map_visited``: the
    mapping node's ``RoomMsg.visited`` of the last answer (the robot has been inside),
    used to follow room ids that a loop closure shifted (:meth:`update_from_map`);
    ``realigned`` counts the answers after which the ids had to be followed or the state
    restarted. ``unpeeked``: the (P_r, T_r, E_r) the map last gave each room while it was
    unvisited there (5.5.7's optimistic values); :meth:`planning_attributes` keeps them for
    a room the robot has entered but not had its first look at yet. ``misled``: per
    doorway, the moves through it that SUCCEEDED and left the robot in another room than
    the task's (the map's next answer); ``dead_ends``: doorways that did so
    ``max_task_aborts`` times, left out of the graph for the rest of the search (not
    retried after a success: the robot did pass them, the map leads it elsewhere; a
    real home, r2v_00_71_39d36e1e_0002, where a second doorway detection of a known
    room's door left a placeholder room behind it and the robot went back and forth
    through the door for 900 s)."""
    current_room: int = 0
    visited: List[bool] = dataclasses.field(default_factory=list)
    explored: List[bool] = dataclasses.field(default_factory=list)
    searched: List[bool] = dataclasses.field(default_factory=list)
    blocked: Set[int] = dataclasses.field(default_factory=set)
    aborts: Dict[Tuple[int, int, int], int] = dataclasses.field(default_factory=dict)
    given_up: List[str] = dataclasses.field(default_factory=list)
    map_visited: List[bool] = dataclasses.field(default_factory=list)
    realigned: int = 0
    unpeeked: Dict[int, Tuple[float, float, float]] = dataclasses.field(default_factory=dict)
    misled: Dict[int, int] = dataclasses.field(default_factory=dict)
    dead_ends: Set[int] = dataclasses.field(default_factory=set)
    # (doorway, target room, max_task_aborts) of a move that SUCCEEDED, checked against
    # the map's next answer
    pending_move: Optional[Tuple[int, int, int]] = None

    @property
    def n_rooms(self) -> int:
        return len(self.visited)

    def new_search(self) -> None:
        """Thesis 6.6.2: a new search sets every room to not searched and keeps the rest
        (the maps are not reset within a session); failures are forgotten."""
        self.searched = [False] * self.n_rooms
        self.blocked = set()
        self.aborts = {}
        self.given_up = []
        self.misled, self.dead_ends, self.pending_move = {}, set(), None

    def new_pass(self) -> None:
        """Another pass over the rooms (``search_passes``): every room not searched again.
        The session starts one only when nothing was given up."""
        self.searched = [False] * self.n_rooms

    def update_from_map(self, topo: TopologicalMap) -> None:
        """Add rooms that are new in ``topo`` and take the robot's room from it. A new
        room joins not searched, explored as the map says, and visited when it is the
        room a session starts in (it is explored next, not peeked) or when the map says
        the robot has been inside (a planner started while the mapping node had mapped
        more rooms than one).

        Room ids are not stable: a doorway that closes a loop removes the unvisited room
        that stood behind it and shifts the ids above it down (docs/interfaces.md). When
        the answer cannot continue the previous one (fewer rooms, or a room the robot had
        been inside now unvisited), the state follows the ids (:func:`follow_room_ids`);
        when no removal of unvisited rooms explains the answer (a restarted mapping
        node), the state starts over from the answer. Either way doorway failures are
        forgotten: doorway indexes may have shifted as well."""
        first = self.n_rooms == 0
        flags = [bool(room.visited) for room in topo.rooms]
        if not first and not _continues(self.map_visited, flags):
            self.realigned += 1
            kept = follow_room_ids(self.map_visited, flags, self.current_room,
                                   topo.current_room)
            self.blocked, self.aborts = set(), {}
            self.misled, self.dead_ends, self.pending_move = {}, set(), None
            if kept is None:
                self.visited, self.explored, self.searched = [], [], []
                self.unpeeked = {}
                first = True
            else:
                self.visited = [self.visited[i] for i in kept]
                self.explored = [self.explored[i] for i in kept]
                self.searched = [self.searched[i] for i in kept]
                self.unpeeked = {new: self.unpeeked[old] for new, old in enumerate(kept)
                                 if old in self.unpeeked}
        for room in topo.rooms[self.n_rooms:]:
            self.visited.append(bool(room.visited)
                                or (first and room.id == topo.current_room))
            self.explored.append(bool(room.explored))
            self.searched.append(False)
        for room in topo.rooms:
            if room.explored:
                self.explored[room.id] = True  # the mapping node saw exploration finish
            if not room.visited:
                self.unpeeked[room.id] = (room.object_probability, room.search_time,
                                          room.expected_search_time)
        self.map_visited = flags
        self.current_room = topo.current_room
        if self.pending_move is not None:
            door, target, limit = self.pending_move
            self.pending_move = None
            if topo.current_room != target and door < len(topo.doorways):
                self.misled[door] = self.misled.get(door, 0) + 1
                if self.misled[door] >= limit and door not in self.dead_ends:
                    self.dead_ends.add(door)
                    self.given_up.append("doorway %d into room %d (it led into room %d)"
                                         % (door, target, topo.current_room))

    def closed_doorways(self) -> Set[int]:
        """The doorways left out of the room graph: blocked and dead ends."""
        return self.blocked | self.dead_ends

    def planning_attributes(self, topo: TopologicalMap
                            ) -> Tuple[List[float], List[float], List[float]]:
        """(P_r(o), T_r, E_r(o)) of every room for Eq. 5.29. A room the robot has entered
        (the map has switched to it and measures it from what the door showed) but not
        yet had its first look at keeps the optimistic values it had while unvisited:
        5.5.7 sets them "to encourage the robot to peek into rooms", and without them the
        plan turned the robot round at the door, before the peek listing 6.19 generates,
        to come back later for it (runs 21 and 22)."""
        p, t, e = attributes(topo)
        for r in range(min(self.n_rooms, len(p))):
            if not self.visited[r] and topo.rooms[r].visited and r in self.unpeeked:
                p[r], t[r], e[r] = self.unpeeked[r]
        return p, t, e

    def apply_result(self, task: Task, result: int, max_task_aborts: int) -> None:
        """Thesis 6.6.2. SUCCEEDED: a move enters ``task.target_room``, a peek makes the
        room visited, an exploration explored, a search searched. ABORTED: the state is
        unchanged, but after ``max_task_aborts`` failures of the same task it is given up
        (a doorway is blocked until another task succeeds, a room counts as peeked,
        explored or searched) so that replanning cannot send it forever. OBJECT_FOUND and
        NEW_DOORWAY_FOUND change nothing (the search ends / the new map is read)."""
        room = task.target_room
        if result == TaskResult.SUCCEEDED:
            self._retry_doorways()
            if task.type == TaskType.MOVE_THROUGH_DOORWAY:
                self.current_room = room
                self.pending_move = (task.doorway, room, max_task_aborts)
            elif task.type == TaskType.PEEK:
                self.visited[room] = True
            elif task.type == TaskType.EXPLORE:
                self.visited[room] = self.explored[room] = True
            elif task.type == TaskType.SEARCH:
                self.visited[room] = self.explored[room] = self.searched[room] = True
        elif result == TaskResult.ABORTED:
            key = task.key
            self.aborts[key] = self.aborts.get(key, 0) + 1
            if self.aborts[key] < max_task_aborts:
                return
            if task.type == TaskType.MOVE_THROUGH_DOORWAY:
                self.blocked.add(task.doorway)
                self.given_up.append("doorway %d into room %d" % (task.doorway, room))
            elif task.type == TaskType.PEEK:
                self.visited[room] = True
                self.given_up.append("peek in room %d" % room)
            elif task.type == TaskType.EXPLORE:
                self.visited[room] = self.explored[room] = True
                self.given_up.append("exploration of room %d" % room)
            elif task.type == TaskType.SEARCH:
                self.visited[room] = self.explored[room] = self.searched[room] = True
                self.given_up.append("search of room %d" % room)
        elif result not in (TaskResult.OBJECT_FOUND, TaskResult.NEW_DOORWAY_FOUND):
            raise ValueError("unknown HighLevelTask result number %r" % result)

    def _retry_doorways(self) -> None:
        """A task has succeeded: the robot stands somewhere else and the maps have
        grown since a doorway failed, so doorways given up get their ``max_task_aborts``
        tries again (package choice; the thesis retries an aborted task for ever, 6.6.2).
        A doorway that failed ``max_task_aborts`` times with nothing succeeding in
        between stays blocked, so the search still ends. Before, a doorway back into the
        room still to be searched, which had failed twice while a navigation mark stood
        in it, ended the search with that room unsearched (run 23)."""
        if not self.blocked and not any(k[0] == TaskType.MOVE_THROUGH_DOORWAY
                                        for k in self.aborts):
            return
        self.aborts = {k: n for k, n in self.aborts.items()
                       if k[0] != TaskType.MOVE_THROUGH_DOORWAY}
        retried = {"doorway %d into" % d for d in self.blocked}
        self.given_up = [g for g in self.given_up
                         if not any(g.startswith(r + " ") for r in retried)]
        self.blocked = set()

    def unsearched(self) -> List[int]:
        return [r for r in range(self.n_rooms) if not self.searched[r]]

    def summary(self, room: Optional[int] = None) -> str:
        rooms = range(self.n_rooms) if room is None else [room]
        return ", ".join("%d:%s%s%s" % (r, "v" if self.visited[r] else "-",
                                        "e" if self.explored[r] else "-",
                                        "s" if self.searched[r] else "-") for r in rooms)


def _continues(old: Sequence[bool], new: Sequence[bool]) -> bool:
    """Whether room i of the previous answer can be room i of the new one for every i:
    no fewer rooms, and no room the robot had been inside unvisited again."""
    return len(new) >= len(old) and not any(o and not n for o, n in zip(old, new))


def follow_room_ids(old: Sequence[bool], new: Sequence[bool], old_current: int,
                    new_current: int, max_tries: int = 100000) -> Optional[List[int]]:
    """The old ids of the rooms that keep their place in the new answer, in new-id order
    (rooms above them in ``new`` are new), or None when no removal explains it.

    ``old`` and ``new`` are the answers' ``RoomMsg.visited`` flags. Only rooms the robot
    was never inside are removed (a loop closure drops the unvisited room behind the
    matched doorway), the others keep their order, and a room once visited stays
    visited. Among the removals that fit, the fewest are taken, preferring those that
    put the robot's old room at its new id, then the lowest ids. Rooms never visited
    have no state but "not visited, not explored, not searched", so which of two such
    rooms was removed changes nothing."""
    removable = [i for i, v in enumerate(old) if not v]
    tries = 0
    for count in range(max(0, len(old) - len(new)), len(removable) + 1):
        fits: List[List[int]] = []
        for removed in itertools.combinations(removable, count):
            tries += 1
            if tries > max_tries:
                return fits[0] if fits else None
            gone = set(removed)
            kept = [i for i in range(len(old)) if i not in gone]
            if len(kept) > len(new) or any(old[i] and not new[j]
                                           for j, i in enumerate(kept)):
                continue
            if old_current in gone:
                continue  # the robot's room cannot be the one removed
            if old_current in kept and kept.index(old_current) == new_current:
                return kept
            fits.append(kept)
        if fits:
            return fits[0]
    return None
