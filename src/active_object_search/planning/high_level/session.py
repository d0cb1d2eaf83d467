"""One object search as a sequence of high-level tasks (thesis 6.6.2, figure 6.8): read
the topological map, update the state, plan the room order, generate the next task,
take its result; the node drives it and owns the ROS side."""
from __future__ import annotations

import dataclasses
from typing import Optional, Tuple, Union

from active_object_search.core.options import HighLevelPlannerOptions
from active_object_search.planning.high_level.movement import Movement, movement
from active_object_search.planning.high_level.planner import RoomChoice, plan_rooms
from active_object_search.planning.high_level.state import SearchState, TaskResult
from active_object_search.planning.high_level.tasks import Task, next_task
from active_object_search.planning.high_level.topological_map import TopologicalMap


@dataclasses.dataclass(frozen=True)
class Finished:
    """The end of a search: ``found``, and why (for the action result's message).
    ``complete``: every room was searched (not found) or the object was found; false
    when rooms were given up or unreachable."""
    found: bool
    message: str
    complete: bool = True


Step = Union[Task, Finished]


class SearchSession:
    """The high-level planner's state across the searches of one session (the maps are
    kept between searches, so is the per-room state, thesis 6.6.2)."""

    def __init__(self, options: HighLevelPlannerOptions):
        self.options = options
        self.state = SearchState()
        self.object_id = -1
        self.last_choice: Optional[RoomChoice] = None
        self.last_movement: Optional[Movement] = None
        self.tasks_done = 0
        self.passes = 1

    def start(self, object_id: int) -> None:
        """A new search for object ``object_id``: every known room is not searched."""
        self.object_id = object_id
        self.state.new_search()
        self.last_choice = None
        self.tasks_done = 0
        self.passes = 1

    def step(self, topo: TopologicalMap) -> Step:
        """The next task for the map ``topo`` (the mapping node's answer for
        ``self.object_id``), or the end of the search when no room is left to search."""
        self.state.update_from_map(topo)
        moves = movement(topo, self.state.closed_doorways())
        choice = plan_rooms(topo, moves, self.state, self.options)
        if not choice.plan.order and not self.state.given_up and not choice.unreachable \
                and self.passes < self.options.search_passes:
            # every room searched, the object not seen: another pass, planned from the
            # maps' probabilities, which now hold the misses of the last one
            self.passes += 1
            self.state.new_pass()
            choice = plan_rooms(topo, moves, self.state, self.options)
        self.last_choice, self.last_movement = choice, moves
        if not choice.plan.order:
            parts = []
            if self.state.given_up:
                parts.append("gave up: " + ", ".join(self.state.given_up))
            if choice.unreachable:
                parts.append("cannot reach room(s) %s" % ", ".join(
                    str(r) for r in choice.unreachable))
            searched = sum(self.state.searched)
            if parts:
                return Finished(False, "not found after searching %d of %d rooms; %s"
                                % (searched, topo.n_rooms, "; ".join(parts)), False)
            return Finished(False, "not found: all %d rooms searched%s" % (
                topo.n_rooms, " %d times" % self.passes if self.passes > 1 else ""))
        return next_task(choice.plan.order, topo, moves, self.state, self.object_id)

    def report(self, task: Task, result: int) -> Optional[Finished]:
        """Take the low-level planner's result for ``task``; the end of the search when
        the object was found, None when the next step is to replan."""
        self.tasks_done += 1
        self.state.apply_result(task, result, self.options.max_task_aborts)
        if result == TaskResult.OBJECT_FOUND:
            return Finished(True, "found during %s" % task.describe())
        return None

    def plan_summary(self) -> Tuple[Tuple[int, ...], float, str]:
        """(room order, its Eq. 5.30 value, method) of the last plan."""
        if self.last_choice is None:
            return ((), 0.0, "")
        plan = self.last_choice.plan
        return plan.order, plan.expected_search_time, plan.method
