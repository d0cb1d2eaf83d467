"""planner_benchmark: planning time and plan quality of greedy (listing 6.17), branch and
bound (listing 6.18, with and without the completion bound) and the exact subset DP on
seeded random room-ordering problems (``instances.random_problem``).

Per room count it prints the mean planning time of each method (CPU time of this
process, ``time.process_time``: the machine it was written on shares two cores among
several users, which makes wall-clock figures swing by a factor of ten; the exact
method's wall-clock mean is printed beside it), the exact method's peak
memory (tracemalloc, numpy arrays included), the greedy plans' expected search time
relative to the optimum, and whether every method that ran found the optimum (brute
force up to ``--brute-max-rooms``). Last line: ``rooms_max=.. exact_ms_at_12=..
exact_ms_at_20=.. bnb_ms_at_12=.. greedy_gap_mean=.. agree=0|1``; ``bnb_ms_at_12`` is
the branch and bound the planner runs (with the completion bound).
"""
from __future__ import annotations

import argparse
import itertools
import time
import tracemalloc
from typing import Dict, List, Optional

import numpy as np

from active_object_search.planning.high_level.branch_and_bound import (
    SearchBudgetExceeded, branch_and_bound_plan)
from active_object_search.planning.high_level.exact import exact_plan
from active_object_search.planning.high_level.expected_time import expected_search_time
from active_object_search.planning.high_level.greedy import greedy_plan
from active_object_search.planning.high_level.instances import random_problem


def _timed(fn, *args, **kwargs):
    """(result, CPU ms of this process, wall ms)."""
    cpu, wall = time.process_time(), time.perf_counter()
    out = fn(*args, **kwargs)
    return out, (time.process_time() - cpu) * 1e3, (time.perf_counter() - wall) * 1e3


def _same(a: float, b: float) -> bool:
    return abs(a - b) <= 1e-9 * max(1.0, abs(b))


def run(rooms_list: List[int], instances: int, seed: int, bnb_max_rooms: int,
        bnb_max_nodes: int, thesis_bnb_max_rooms: int, brute_max_rooms: int) -> Dict:
    rng = np.random.default_rng(seed)
    exact_plan(random_problem(rng, 3))   # first-call costs (imports, numpy set-up)
    summary: Dict = {"agree": True, "gaps": [], "exact_ms": {}, "bnb_ms": {}}
    for rooms in rooms_list:
        times: Dict[str, List[float]] = {"greedy": [], "bnb": [], "bnb_lb": [], "exact": []}
        gaps, nodes_thesis, nodes_lb, over_budget = [], [], [], 0
        exact_wall: List[float] = []
        peak_mb: Optional[float] = None
        for index in range(instances):
            pr = random_problem(rng, rooms)
            exact, ms, wall = _timed(exact_plan, pr)
            times["exact"].append(ms)
            exact_wall.append(wall)
            if index == 0:
                tracemalloc.start()
                exact_plan(pr)
                peak_mb = tracemalloc.get_traced_memory()[1] / 1e6
                tracemalloc.stop()
            best = exact.expected_search_time
            ok = _same(expected_search_time(exact.order, pr.start, pr.p, pr.e, pr.m), best)
            greedy, ms, _ = _timed(greedy_plan, pr)
            times["greedy"].append(ms)
            gaps.append(greedy.expected_search_time / best - 1.0)
            ok &= greedy.expected_search_time >= best * (1 - 1e-12)
            if rooms <= bnb_max_rooms:
                bnb, ms, _ = _timed(branch_and_bound_plan, pr, lower_bound=True)
                times["bnb_lb"].append(ms)
                nodes_lb.append(bnb.nodes)
                ok &= _same(bnb.expected_search_time, best)
            if rooms <= thesis_bnb_max_rooms:
                try:
                    bnb, ms, _ = _timed(branch_and_bound_plan, pr, max_nodes=bnb_max_nodes)
                    times["bnb"].append(ms)
                    nodes_thesis.append(bnb.nodes)
                    ok &= _same(bnb.expected_search_time, best)
                except SearchBudgetExceeded:
                    over_budget += 1
            if rooms <= brute_max_rooms:
                brute = min(expected_search_time(o, pr.start, pr.p, pr.e, pr.m)
                            for o in itertools.permutations(pr.rooms))
                ok &= _same(brute, best)
            summary["agree"] &= bool(ok)
        summary["gaps"].extend(gaps)
        mean = {k: (float(np.mean(v)) if v else None) for k, v in times.items()}
        summary["exact_ms"][rooms] = mean["exact"]
        summary["bnb_ms"][rooms] = mean["bnb_lb"]

        def fmt(value: Optional[float]) -> str:
            return "-" if value is None else "%.2f" % value

        thesis = ("%s ms (%d/%d within %d nodes, mean %d nodes)" % (
            fmt(mean["bnb"]), len(times["bnb"]), instances, bnb_max_nodes,
            np.mean(nodes_thesis)) if nodes_thesis else
            ("none of %d within %d nodes" % (instances, bnb_max_nodes) if over_budget
             else "not run"))
        print("rooms=%2d instances=%d greedy %s ms | B&B+bound %s ms (mean %s nodes) | "
              "B&B thesis %s | exact %s ms (wall %s ms), peak %.1f MB | greedy gap mean %.4f "
              "max %.4f" % (rooms, instances, fmt(mean["greedy"]), fmt(mean["bnb_lb"]),
                            "%d" % np.mean(nodes_lb) if nodes_lb else "-", thesis,
                            fmt(mean["exact"]), fmt(float(np.mean(exact_wall))),
                            peak_mb or 0.0, float(np.mean(gaps)), float(np.max(gaps))), flush=True)
    return summary


def main(argv: Optional[List[str]] = None) -> None:
    parser = argparse.ArgumentParser(prog="planner_benchmark", description=__doc__.split(
        "\n\n")[0])
    parser.add_argument("--rooms", default="4,8,12,16,20",
                        help="comma-separated room counts (rooms to search)")
    parser.add_argument("--instances", type=int, default=5, help="per room count")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--bnb-max-rooms", type=int, default=12,
                        help="branch and bound with the completion bound up to this")
    parser.add_argument("--thesis-bnb-max-rooms", type=int, default=12,
                        help="listing 6.18's own pruning up to this many rooms")
    parser.add_argument("--bnb-max-nodes", type=int, default=1_000_000,
                        help="node budget of listing 6.18's own pruning")
    parser.add_argument("--brute-max-rooms", type=int, default=8)
    args = parser.parse_args(argv)
    try:
        rooms = [int(x) for x in args.rooms.split(",") if x.strip()]
    except ValueError:
        parser.error("--rooms: expected comma-separated integers, got %r" % args.rooms)
    if not rooms or min(rooms) < 1 or max(rooms) > 26:
        parser.error("--rooms: room counts must be 1..26")
    if args.instances < 1:
        parser.error("--instances must be >= 1")
    s = run(rooms, args.instances, args.seed, args.bnb_max_rooms, args.bnb_max_nodes,
            args.thesis_bnb_max_rooms, args.brute_max_rooms)

    def at(table: Dict, n: int) -> str:
        value = table.get(n)
        return "nan" if value is None else "%.2f" % value

    print("rooms_max=%d exact_ms_at_12=%s exact_ms_at_20=%s bnb_ms_at_12=%s "
          "greedy_gap_mean=%.4f agree=%d" % (max(rooms), at(s["exact_ms"], 12),
                                             at(s["exact_ms"], 20), at(s["bnb_ms"], 12),
                                             float(np.mean(s["gaps"])), int(s["agree"])))
