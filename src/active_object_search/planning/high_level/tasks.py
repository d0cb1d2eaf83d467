"""High-level tasks (listing 6.14) and the generation of the next one from the search
path (thesis 5.6.2, figure 5.14, listing 6.19)."""
from __future__ import annotations

import dataclasses
from typing import TYPE_CHECKING, Sequence, Tuple

from active_object_search.planning.high_level.topological_map import (
    IDENTITY_POSE, Pose, TopologicalMap)

if TYPE_CHECKING:  # imported for the annotations only (state imports this module)
    from active_object_search.planning.high_level.movement import Movement
    from active_object_search.planning.high_level.state import SearchState


class TaskType:
    """``HighLevelTask`` goal types (listing 6.20)."""
    MOVE_THROUGH_DOORWAY = 0
    PEEK = 1
    EXPLORE = 2
    SEARCH = 3
    NAMES = {0: "MOVE_THROUGH_DOORWAY", 1: "PEEK", 2: "EXPLORE", 3: "SEARCH"}


@dataclasses.dataclass(frozen=True)
class Task:
    """Listing 6.14's Action: ``target_room`` is the room entered (move) or the current
    room; ``pose`` the doorway pose in the current room's frame (move only);
    ``doorway`` its index in the topological map (-1 for the other tasks)."""
    type: int
    target_room: int
    target_object: int
    pose: Pose = IDENTITY_POSE
    doorway: int = -1

    @property
    def name(self) -> str:
        return TaskType.NAMES[self.type]

    @property
    def key(self) -> Tuple[int, int, int]:
        """Identity of a task for counting its failures."""
        return (self.type, self.target_room, self.doorway)

    def describe(self) -> str:
        if self.type == TaskType.MOVE_THROUGH_DOORWAY:
            return "%s %d into room %d" % (self.name, self.doorway, self.target_room)
        return "%s room %d" % (self.name, self.target_room)


def next_task(order: Sequence[int], topo: TopologicalMap, movement: "Movement",
              state: "SearchState", target_object: int) -> Task:
    """Listing 6.19 / figure 5.14 for the non-empty search path ``order``:

    - the first room to search is not the current room: move through the first doorway
      on the way to it, into the room behind that doorway;
    - else the current room was not visited: peek;
    - else it was not explored: explore;
    - else: search it."""
    if not order:
        raise ValueError("next_task needs a non-empty search path (an empty one ends "
                         "the search)")
    current, target = state.current_room, order[0]
    if target != current:
        doorways = movement.doorways[current][target]
        if not doorways:
            raise ValueError("room %d cannot be reached from room %d" % (target, current))
        door = doorways[0]
        return Task(TaskType.MOVE_THROUGH_DOORWAY, movement.rooms[current][target][0],
                    target_object, topo.doorways[door].pose_in(current), door)
    if not state.visited[current]:
        return Task(TaskType.PEEK, current, target_object)
    if not state.explored[current]:
        return Task(TaskType.EXPLORE, current, target_object)
    return Task(TaskType.SEARCH, current, target_object)
