"""The room order for the next step: the problem built from the map and the state, the
method chosen by the options, with the fallback past a room count (thesis 5.6.1, 6.6.2)."""
from __future__ import annotations

import dataclasses
from typing import Tuple

import numpy as np

from active_object_search.core.options import HighLevelPlannerOptions
from active_object_search.planning.high_level.branch_and_bound import branch_and_bound_plan
from active_object_search.planning.high_level.exact import exact_plan
from active_object_search.planning.high_level.greedy import greedy_plan
from active_object_search.planning.high_level.movement import Movement
from active_object_search.planning.high_level.problem import OrderingProblem, Plan
from active_object_search.planning.high_level.state import SearchState
from active_object_search.planning.high_level.topological_map import TopologicalMap

METHODS = {"greedy": greedy_plan, "branch_and_bound": branch_and_bound_plan,
           "exact": exact_plan}


def choose_method(options: HighLevelPlannerOptions, rooms: int) -> str:
    """The configured method, or greedy past its room limit."""
    if options.method == "exact" and rooms > options.exact_max_rooms:
        return "greedy"
    if options.method == "branch_and_bound" and rooms > options.branch_and_bound_max_rooms:
        return "greedy"
    return options.method


def plan_problem(problem: OrderingProblem, options: HighLevelPlannerOptions) -> Plan:
    method = choose_method(options, problem.size)
    if method == "branch_and_bound":
        # listing 6.18 with the admissible completion bound: the same optimum, usable
        # for a few more rooms than the thesis' pruning alone
        return branch_and_bound_plan(problem, lower_bound=True)
    return METHODS[method](problem)


@dataclasses.dataclass(frozen=True)
class RoomChoice:
    """The plan, the rooms left out of it because they cannot be reached, and the
    problem it solves (the rooms' P_r(o) and E_r(o), for the status line)."""
    plan: Plan
    unreachable: Tuple[int, ...]
    problem: OrderingProblem

    def attributes_text(self) -> str:
        """'room:P_r/E_r' of each room still to search ("0:0.031/412s 2:4e-04/95s")."""
        pr = self.problem
        return " ".join("%d:%.2g/%.0fs" % (r, pr.p[r], pr.e[r]) for r in pr.rooms) or "-"


def plan_rooms(topo: TopologicalMap, movement: Movement, state: SearchState,
               options: HighLevelPlannerOptions) -> RoomChoice:
    """Eq. 5.29 over the rooms not searched yet that the robot can reach (attributes:
    :meth:`SearchState.planning_attributes`)."""
    p, t, e = state.planning_attributes(topo)
    start = state.current_room
    todo = state.unsearched()
    reachable = tuple(r for r in todo if np.isfinite(movement.times[start, r]))
    unreachable = tuple(r for r in todo if r not in reachable)
    problem = OrderingProblem.build(reachable, start, p, t, e, movement.times)
    return RoomChoice(plan_problem(problem, options), unreachable, problem)
