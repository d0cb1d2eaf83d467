"""The thesis' depth-first branch and bound over the search tree of Figure 5.13 with the
greedy plan as first cutoff, listing 6.18 (thesis 6.6.2)."""
from __future__ import annotations

from typing import List, Mapping, Optional, Sequence, Tuple

from active_object_search.planning.high_level.greedy import greedy_plan
from active_object_search.planning.high_level.problem import OrderingProblem, Plan


class SearchBudgetExceeded(RuntimeError):
    """Branch and bound expanded more nodes than allowed."""

    def __init__(self, max_nodes: int):
        super().__init__("branch and bound expanded more than %d nodes" % max_nodes)
        self.max_nodes = max_nodes


def completion_bound(still: float, rest: Sequence[int], p: Sequence[float],
                     entry: Mapping[int, float]) -> float:
    """A lower bound on what the rooms ``rest`` still add to Eq. 5.30 after a partial
    plan with prod (1 - P) = ``still``: room k is searched at the latest after all the
    others of ``rest``, so it adds at least still * prod_{j in rest, j != k} (1 - P_j) *
    entry[k], entry[k] being the cheapest way into k plus E_k."""
    keep = [1.0 - p[k] for k in rest]
    zeros = keep.count(0.0)
    if zeros > 1:
        return 0.0
    whole = 1.0
    for x in keep:
        if x != 0.0:
            whole *= x
    if zeros == 1:   # only the certain room has other rooms' factors != 0 before it
        return still * whole * entry[rest[keep.index(0.0)]]
    return still * sum(whole / x * entry[k] for k, x in zip(rest, keep))


def branch_and_bound_plan(problem: OrderingProblem, max_nodes: Optional[int] = None,
                          lower_bound: bool = False) -> Plan:
    """Listing 6.18: expand search actions depth first in ``problem.rooms`` order; a
    partial plan whose Eq. 5.30 value already reaches the cutoff is discarded (every term
    of Eq. 5.30 is >= 0, so a partial value is a lower bound); the cutoff starts at the
    greedy plan's value and drops with every better complete plan. When no plan beats the
    greedy one, the greedy plan is the optimum and is returned (the listing would return
    an empty plan with infinite time there). ``max_nodes`` bounds the expanded nodes (for
    benchmarks): past it :class:`SearchBudgetExceeded` is raised.

    ``lower_bound`` (beyond the thesis) also discards a partial plan when its value plus
    a bound on what the remaining rooms R must still add reaches the cutoff: room k of R
    is searched after at most all the others of R, so it adds at least
    Q(S) prod_{j in R, j != k} (1 - P_j) (min_j M_{j,k} + E_k). Same optimum, far fewer
    nodes."""
    greedy = greedy_plan(problem)
    rooms = list(problem.rooms)
    if not rooms:
        return Plan((), 0.0, "branch_and_bound")
    p = [float(x) for x in problem.p]
    e = [float(x) for x in problem.e]
    m = problem.m.tolist()
    cutoff = [greedy.expected_search_time]
    best: List[Optional[Tuple[int, ...]]] = [None]
    nodes = [0]
    # cheapest way into each room (from the start or another room to search) plus E_k
    entry = {k: e[k] + min([m[problem.start][k]] + [m[j][k] for j in rooms if j != k])
             for k in rooms}

    def expand(last: int, value: float, still: float, remaining: List[int],
               prefix: Tuple[int, ...]) -> None:
        # value: Eq. 5.30 of prefix; still: prod (1 - P) over prefix
        for i, room in enumerate(remaining):
            # still = 0: a room with P = 1 ended the search, nothing is added
            new_value = value + still * (m[last][room] + e[room]) if still > 0.0 else value
            nodes[0] += 1
            if max_nodes is not None and nodes[0] > max_nodes:
                raise SearchBudgetExceeded(max_nodes)
            if new_value >= cutoff[0]:
                continue
            if len(remaining) == 1:
                cutoff[0] = new_value
                best[0] = prefix + (room,)
                continue
            rest = remaining[:i] + remaining[i + 1:]
            new_still = still * (1.0 - p[room])
            if lower_bound and (new_value + completion_bound(new_still, rest, p, entry)
                                >= cutoff[0]):
                continue
            expand(room, new_value, new_still, rest, prefix + (room,))

    expand(problem.start, 0.0, 1.0, rooms, ())
    if best[0] is None:
        return Plan(greedy.order, greedy.expected_search_time, "branch_and_bound", nodes[0])
    return Plan(best[0], cutoff[0], "branch_and_bound", nodes[0])
