"""The search state kept per room across the searches of a session (listing 6.15) and
the handling of the low-level planner's results (thesis 6.6.2)."""
from __future__ import annotations

import dataclasses
from typing import Dict, List, Optional, Set, Tuple

from active_object_search.planning.high_level.tasks import Task, TaskType
from active_object_search.planning.high_level.topological_map import TopologicalMap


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
    ``max_task_aborts`` times in this search; ``aborts`` counts failures per task;
    ``given_up``: what was given up, for the result message."""
    current_room: int = 0
    visited: List[bool] = dataclasses.field(default_factory=list)
    explored: List[bool] = dataclasses.field(default_factory=list)
    searched: List[bool] = dataclasses.field(default_factory=list)
    blocked: Set[int] = dataclasses.field(default_factory=set)
    aborts: Dict[Tuple[int, int, int], int] = dataclasses.field(default_factory=dict)
    given_up: List[str] = dataclasses.field(default_factory=list)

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

    def update_from_map(self, topo: TopologicalMap) -> None:
        """Add rooms that are new in ``topo`` (not visited, explored as the map says, not
        searched) and take the robot's room from it. The first room of a session is the
        one the robot starts in: it counts as visited (it is explored next, not peeked)."""
        first = self.n_rooms == 0
        for room in topo.rooms[self.n_rooms:]:
            self.visited.append(first and room.id == topo.current_room)
            self.explored.append(bool(room.explored))
            self.searched.append(False)
        for room in topo.rooms:
            if room.explored:
                self.explored[room.id] = True  # the mapping node saw exploration finish
        self.current_room = topo.current_room

    def apply_result(self, task: Task, result: int, max_task_aborts: int) -> None:
        """Thesis 6.6.2. SUCCEEDED: a move enters ``task.target_room``, a peek makes the
        room visited, an exploration explored, a search searched. ABORTED: the state is
        unchanged, but after ``max_task_aborts`` failures of the same task it is given up
        (a doorway is blocked for this search, a room counts as peeked, explored or
        searched) so that replanning cannot send it forever. OBJECT_FOUND and
        NEW_DOORWAY_FOUND change nothing (the search ends / the new map is read)."""
        room = task.target_room
        if result == TaskResult.SUCCEEDED:
            if task.type == TaskType.MOVE_THROUGH_DOORWAY:
                self.current_room = room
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

    def unsearched(self) -> List[int]:
        return [r for r in range(self.n_rooms) if not self.searched[r]]

    def summary(self, room: Optional[int] = None) -> str:
        rooms = range(self.n_rooms) if room is None else [room]
        return ", ".join("%d:%s%s%s" % (r, "v" if self.visited[r] else "-",
                                        "e" if self.explored[r] else "-",
                                        "s" if self.searched[r] else "-") for r in rooms)
