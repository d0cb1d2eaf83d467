"""The thesis' greedy search path, listing 6.17 (thesis 6.6.2)."""
from __future__ import annotations

import math

from active_object_search.planning.high_level.expected_time import expected_search_time
from active_object_search.planning.high_level.problem import OrderingProblem, Plan


def greedy_plan(problem: OrderingProblem) -> Plan:
    """Listing 6.17: repeatedly search next the room with the highest "search speed"
    P_r(o) / (M_{current, r} + T_r). As in the listing the divisor is the full search
    time T_r (the text says expected search time). Ties keep the first room in
    ``problem.rooms`` order (the listing's strict ``>``). Two cases the listing leaves
    undefined: when every remaining room has P_r(o) = 0 (no speed above 0) the quickest
    one (smallest M + T) is taken, and a zero divisor with P_r(o) > 0 counts as infinite
    speed."""
    remaining = list(problem.rooms)
    order = []
    current = problem.start
    while remaining:
        best, best_speed = None, 0.0
        for room in remaining:
            time = float(problem.m[current, room]) + float(problem.t[room])
            prob = float(problem.p[room])
            speed = (math.inf if prob > 0.0 else 0.0) if time <= 0.0 else prob / time
            if speed > best_speed:
                best, best_speed = room, speed
        if best is None:
            best = min(remaining, key=lambda r: float(problem.m[current, r])
                       + float(problem.t[r]))
        order.append(best)
        remaining.remove(best)
        current = best
    return Plan(tuple(order), expected_search_time(order, problem.start, problem.p,
                                                   problem.e, problem.m), "greedy")
