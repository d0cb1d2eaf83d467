"""High-level planner: Eq. 5.30 by hand, greedy / branch and bound / exact DP against
brute force, ties, zero-probability rooms, thesis table 7.4 (thesis 5.6.1, 6.6.2, 7.3.2)."""
import itertools

import numpy as np
import pytest

from active_object_search.core.options import HighLevelPlannerOptions
from active_object_search.planning.high_level.branch_and_bound import (
    SearchBudgetExceeded, branch_and_bound_plan, completion_bound)
from active_object_search.planning.high_level.exact import exact_plan
from active_object_search.planning.high_level.expected_time import expected_search_time
from active_object_search.planning.high_level.greedy import greedy_plan
from active_object_search.planning.high_level.instances import random_problem
from active_object_search.planning.high_level.movement import movement
from active_object_search.planning.high_level.planner import (choose_method, plan_problem,
                                                             plan_rooms)
from active_object_search.planning.high_level.problem import OrderingProblem
from active_object_search.planning.high_level.state import SearchState, TaskResult
from active_object_search.planning.high_level.tasks import TaskType, next_task
from active_object_search.planning.high_level.topological_map import (
    Doorway, TopologicalMap, make_room)

METHODS = (greedy_plan, branch_and_bound_plan, exact_plan)


def brute_force(problem):
    best = None
    for order in itertools.permutations(problem.rooms):
        value = expected_search_time(order, problem.start, problem.p, problem.e, problem.m)
        if best is None or value < best[1] - 1e-12:
            best = (order, value)
    return best


def figure_5_13_problem():
    # start room 0 (searched), rooms 1..3 to search
    p = [0.0, 0.4, 0.3, 0.1]
    t = [0.0, 150.0, 60.0, 50.0]
    e = [0.0, 100.0, 50.0, 40.0]
    m = [[0, 10, 20, 5],
         [10, 0, 30, 25],
         [20, 30, 0, 15],
         [5, 25, 15, 0]]
    return OrderingProblem.build([1, 2, 3], 0, p, t, e, m)


def test_eq_5_30_by_hand():
    pr = figure_5_13_problem()
    # (1, 2): (M01 + E1) + (1 - P1)(M12 + E2) = 110 + 0.6 * 80 = 158
    assert expected_search_time([1, 2], 0, pr.p, pr.e, pr.m) == pytest.approx(158.0)
    # (2, 1): 70 + 0.7 * 130 = 161
    assert expected_search_time([2, 1], 0, pr.p, pr.e, pr.m) == pytest.approx(161.0)
    # (1, 2, 3): 158 + 0.6 * 0.7 * (15 + 40) = 181.1
    assert expected_search_time([1, 2, 3], 0, pr.p, pr.e, pr.m) == pytest.approx(181.1)
    # (3, 1, 2): (5 + 40) + 0.9 (25 + 100) + 0.9 * 0.6 (30 + 50) = 45 + 112.5 + 43.2
    assert expected_search_time([3, 1, 2], 0, pr.p, pr.e, pr.m) == pytest.approx(200.7)
    assert expected_search_time([], 0, pr.p, pr.e, pr.m) == 0.0


def test_two_rooms_greedy_is_not_optimal():
    pr = OrderingProblem.build([1, 2], 0, *(np.asarray(x)[:3] for x in (
        [0.0, 0.4, 0.3], [0.0, 150.0, 60.0], [0.0, 100.0, 50.0])),
        np.asarray(figure_5_13_problem().m)[:3, :3])
    # greedy: speed 0.4 / (10 + 150) = 0.0025 < 0.3 / (20 + 60) = 0.00375 -> room 2 first
    g = greedy_plan(pr)
    assert g.order == (2, 1) and g.expected_search_time == pytest.approx(161.0)
    for method in (branch_and_bound_plan, exact_plan):
        plan = method(pr)
        assert plan.order == (1, 2) and plan.expected_search_time == pytest.approx(158.0)


def test_three_rooms_all_methods_match_brute_force():
    pr = figure_5_13_problem()
    order, value = brute_force(pr)
    for method in (branch_and_bound_plan, exact_plan):
        plan = method(pr)
        assert plan.order == order
        assert plan.expected_search_time == pytest.approx(value, rel=1e-12)
    assert greedy_plan(pr).expected_search_time >= value - 1e-9


@pytest.mark.parametrize("rooms", [1, 2, 3, 5, 7, 8])
def test_exact_and_branch_and_bound_equal_brute_force(rooms):
    rng = np.random.default_rng(100 + rooms)
    for _ in range(4 if rooms < 8 else 2):
        pr = random_problem(rng, rooms)
        order, value = brute_force(pr)
        for method in (branch_and_bound_plan, exact_plan):
            plan = method(pr)
            assert plan.expected_search_time == pytest.approx(value, rel=1e-9)
            # the value it reports is Eq. 5.30 of the order it returns
            assert expected_search_time(plan.order, pr.start, pr.p, pr.e, pr.m) == \
                pytest.approx(plan.expected_search_time, rel=1e-9)
            assert sorted(plan.order) == sorted(pr.rooms)
        greedy = greedy_plan(pr)
        assert greedy.expected_search_time >= value * (1 - 1e-12)


@pytest.mark.parametrize("rooms, lower_bound", [(10, False), (10, True), (12, True)])
def test_exact_equals_branch_and_bound(rooms, lower_bound):
    # listing 6.18's own pruning takes millions of nodes at 12 rooms (minutes here), so
    # 12 rooms is checked with the admissible completion bound, which must not change
    # the optimum (checked against the thesis' pruning at 10 rooms)
    rng = np.random.default_rng(7 + rooms)
    pr = random_problem(rng, rooms)
    ex = exact_plan(pr)
    bb = branch_and_bound_plan(pr, lower_bound=lower_bound)
    assert ex.expected_search_time == pytest.approx(bb.expected_search_time, rel=1e-9)
    assert expected_search_time(ex.order, pr.start, pr.p, pr.e, pr.m) == \
        pytest.approx(ex.expected_search_time, rel=1e-9)
    assert expected_search_time(bb.order, pr.start, pr.p, pr.e, pr.m) == \
        pytest.approx(bb.expected_search_time, rel=1e-9)


def test_completion_bound_prunes_more_and_keeps_the_optimum():
    for seed in range(3):
        pr = random_problem(np.random.default_rng(seed), 8)
        plain = branch_and_bound_plan(pr)
        bounded = branch_and_bound_plan(pr, lower_bound=True)
        assert bounded.nodes < plain.nodes
        assert bounded.expected_search_time == pytest.approx(plain.expected_search_time,
                                                             rel=1e-12)


def test_exact_with_start_room_unsearched_and_certain_room():
    # the start room is itself to be searched (M = 0 to it); a room with P = 1 ends the
    # search (every later term is multiplied by 0)
    p = [0.1, 1.0, 0.5]
    e = [30.0, 20.0, 10.0]
    m = [[0, 5, 50], [5, 0, 40], [50, 40, 0]]
    pr = OrderingProblem.build([0, 1, 2], 0, p, e, e, m)
    order, value = brute_force(pr)
    # by hand: (0, 1, 2): 30 + 0.9 (5 + 20) + 0 = 52.5; (1, 0, 2): 25 + 0 = 25
    assert value == pytest.approx(25.0) and order[0] == 1
    for method in METHODS[1:]:
        assert method(pr).expected_search_time == pytest.approx(25.0)


def test_tie_keeps_the_first_room_in_every_method():
    # two identical rooms, symmetric movement: both orders 10 + 100 + 0.8 (5 + 100) = 194
    p, t, e = [0.0, 0.2, 0.2], [0.0, 120.0, 120.0], [0.0, 100.0, 100.0]
    m = [[0, 10, 10], [10, 0, 5], [10, 5, 0]]
    pr = OrderingProblem.build([1, 2], 0, p, t, e, m)
    for method in METHODS:
        plan = method(pr)
        assert plan.expected_search_time == pytest.approx(194.0)
        assert plan.order == (1, 2), method.__name__
    pr = OrderingProblem.build([2, 1], 0, p, t, e, m)
    for method in METHODS:
        assert method(pr).order == (2, 1), method.__name__


def test_zero_probability_room_goes_last():
    # room 1: P = 0, E = 10; room 2: P = 0.5, E = 100; all movement times 1
    # (1, 2): 11 + 1 * 101 = 112; (2, 1): 101 + 0.5 * 11 = 106.5
    p, t, e = [0.0, 0.0, 0.5], [0.0, 10.0, 150.0], [0.0, 10.0, 100.0]
    m = [[0, 1, 1], [1, 0, 1], [1, 1, 0]]
    pr = OrderingProblem.build([1, 2], 0, p, t, e, m)
    for method in METHODS:
        plan = method(pr)
        assert plan.order == (2, 1), method.__name__
        assert plan.expected_search_time == pytest.approx(106.5)


def test_greedy_with_only_zero_probability_rooms_takes_the_quickest():
    # listing 6.17 defines no choice when no speed exceeds 0: the quickest room goes first
    p, t, e = [0.0, 0.0, 0.0], [0.0, 30.0, 10.0], [0.0, 30.0, 10.0]
    m = [[0, 5, 5], [5, 0, 2], [5, 2, 0]]
    pr = OrderingProblem.build([1, 2], 0, p, t, e, m)
    plan = greedy_plan(pr)
    # room 2 first (5 + 10 < 5 + 30): 15 + (2 + 30) = 47
    assert plan.order == (2, 1) and plan.expected_search_time == pytest.approx(47.0)


def test_branch_and_bound_budget():
    pr = random_problem(np.random.default_rng(3), 9)
    with pytest.raises(SearchBudgetExceeded):
        branch_and_bound_plan(pr, max_nodes=10)


def test_method_choice_and_fallback():
    opts = HighLevelPlannerOptions()
    assert opts.method == "exact"
    assert choose_method(opts, 20) == "exact" and choose_method(opts, 21) == "greedy"
    bnb = HighLevelPlannerOptions(method="branch_and_bound")
    assert choose_method(bnb, 10) == "branch_and_bound"
    assert choose_method(bnb, 11) == "greedy"
    assert choose_method(HighLevelPlannerOptions(method="greedy"), 3) == "greedy"


def test_exact_rejects_unreachable_rooms():
    m = [[0, np.inf], [np.inf, 0]]
    pr = OrderingProblem.build([1], 0, [0, 0.5], [0, 10], [0, 10], m)
    with pytest.raises(ValueError, match="reachable"):
        exact_plan(pr)


# --- thesis table 7.4 -------------------------------------------------------------
#
# The table gives, for runs (a) and (b) of setting 2 (a remote hidden in home1), each
# room's P(o), T and E(t), and Eq. 5.30 for the sequences home1-home2-home3 and
# home2-home1-home3. It does not give the movement times; they are derived here from
# the table's own two sequence values:
#  - the robot plans from home1: home3 is reached only through home1 (the home world,
#    figures 7.22 and 7.29), so its attributes are known once home1 was explored;
#  - movement is symmetric and goes through home1: M(1,2) = M(2,1) = x,
#    M(1,3) = M(3,1) = y, M(2,3) = M(3,2) = x + y;
#  - Eq. 5.30 of the two sequences is then linear in (x, y):
#      E123 = E1 + (1-P1)(x + E2) + (1-P1)(1-P2)(x + y + E3)
#      E213 = x + E2 + (1-P2)(x + E1) + (1-P2)(1-P1)(y + E3)
#    two equations for two unknowns, solved below.
# The topological map is then built so that the movement matrix gives exactly these
# times: home1's centre is x from the doorway to home2 and y from the doorway to home3,
# the other rooms' centres x and y from theirs, and traversing home1 between the
# doorways takes y (towards home3) and x (towards home2).
TABLE_7_4 = {
    # run: (P, T, E) of home1..home3, E(1-2-3), E(2-1-3), the thesis' first room
    "a": ((0.213, 0.158, 0.034), (728, 400, 232), (616, 360, 227), 1124, 1107, 1),
    "b": ((0.249, 0.153, 0.041), (684, 484, 256), (563, 438, 250), 1122, 1152, 0),
}


def derive_movement(p, e, e123, e213):
    (p1, p2, _), (e1, e2, e3) = p, e
    k1, k2 = 1 - p1, 1 - p2
    a = np.array([[k1 + k1 * k2, k1 * k2],
                  [1 + k2, k1 * k2]])
    b = np.array([e123 - e1 - k1 * e2 - k1 * k2 * e3,
                  e213 - e2 - k2 * e1 - k1 * k2 * e3])
    x, y = np.linalg.solve(a, b)
    return x, y


def table_map(run):
    p, t, e, e123, e213, _ = TABLE_7_4[run]
    x, y = derive_movement(p, e, e123, e213)
    assert x > 0 and y > 0
    rooms = (make_room(0, p[0], t[0], e[0], [0, 1], [x, y], explored=True, visited=True),
             make_room(1, p[1], t[1], e[1], [0], [x]),
             make_room(2, p[2], t[2], e[2], [1], [y]))
    doorways = (Doorway(0, 1, (1, 0, 0, 0, 0, 0, 1), (2, 0, 0, 0, 0, 0, 1), (0.0, y)),
                Doorway(0, 2, (3, 0, 0, 0, 0, 0, 1), (4, 0, 0, 0, 0, 0, 1), (x, 0.0)))
    return TopologicalMap(0, rooms, doorways), (x, y)


@pytest.mark.parametrize("run", ["a", "b"])
def test_table_7_4(run):
    p, t, e, e123, e213, first = TABLE_7_4[run]
    topo, (x, y) = table_map(run)
    moves = movement(topo)
    np.testing.assert_allclose(moves.times, [[0, x, y], [x, 0, x + y], [y, x + y, 0]])
    # the package's Eq. 5.30 reproduces the table's two sequence values
    assert expected_search_time([0, 1, 2], 0, p, e, moves.times) == pytest.approx(e123)
    assert expected_search_time([1, 0, 2], 0, p, e, moves.times) == pytest.approx(e213)
    # "the other possible search sequences have a higher expected search time"
    for order in itertools.permutations([0, 1, 2]):
        if order[2] != 2:
            assert expected_search_time(order, 0, p, e, moves.times) > max(e123, e213)
    state = SearchState()
    state.update_from_map(topo)
    for method in ("exact", "branch_and_bound", "greedy"):
        choice = plan_rooms(topo, moves, state, HighLevelPlannerOptions(method=method))
        assert choice.plan.order[0] == first, (run, method)
        assert choice.plan.order[2] == 2
        assert choice.plan.expected_search_time == pytest.approx(min(e123, e213))
    task = next_task(plan_rooms(topo, moves, state, HighLevelPlannerOptions()).plan.order,
                     topo, moves, state, 13)
    if first == 1:   # run (a): drive to home2 through doorway 0
        assert (task.type, task.target_room, task.doorway) == \
            (TaskType.MOVE_THROUGH_DOORWAY, 1, 0)
        assert task.pose[0] == 1  # doorway 0's pose in home1's frame
    else:            # run (b): home1, explored, is searched where the robot is
        assert (task.type, task.target_room) == (TaskType.SEARCH, 0)


def test_one_way_pair_between_rooms_to_search():
    # room 2 cannot be reached from room 1 (a one-way map), only 1 from 2: the only
    # finite order is (2, 1): (10 + 50) + 0.7 (5 + 100) = 133.5
    p, t, e = [0.0, 0.4, 0.3], [0.0, 150.0, 60.0], [0.0, 100.0, 50.0]
    m = [[0, 10, 10], [10, 0, np.inf], [10, 5, 0]]
    pr = OrderingProblem.build([1, 2], 0, p, t, e, m)
    for method in (branch_and_bound_plan, exact_plan):
        plan = method(pr)
        assert plan.order == (2, 1) and plan.expected_search_time == pytest.approx(133.5)


def test_greedy_choice_rule_by_hand():
    # listing 6.17 step by step (speed = P / (M_{current,k} + T_k)):
    #  from room 0: room 1 0.3 / (100 + 100) = 0.00150, room 2 0.3 / (10 + 140) = 0.00200,
    #  room 3 0.2 / (50 + 200) = 0.00080 -> room 2;
    #  from room 2: room 1 0.3 / (400 + 100) = 0.00060, room 3 0.2 / (10 + 200) = 0.00095
    #  -> room 3; then room 1.
    # Dividing by E instead of T (room 1: 0.3 / 120 = 0.0025 > room 2: 0.3 / 140) or
    # leaving M out (room 1: 0.3 / 100) puts room 1 first; keeping M from the start room
    # at step two (room 1: 0.00150 > room 3: 0.00080) gives (2, 1, 3).
    p, t, e = [0.0, 0.3, 0.3, 0.2], [0.0, 100.0, 140.0, 200.0], [0.0, 20.0, 130.0, 180.0]
    m = [[0, 100, 10, 50],
         [100, 0, 400, 60],
         [10, 400, 0, 10],
         [50, 60, 10, 0]]
    plan = greedy_plan(OrderingProblem.build([1, 2, 3], 0, p, t, e, m))
    assert plan.order == (2, 3, 1)
    # Eq. 5.30: (10 + 130) + 0.7 (10 + 180) + 0.7 * 0.8 (60 + 20) = 140 + 133 + 44.8
    assert plan.expected_search_time == pytest.approx(317.8)


def test_completion_bound_by_hand():
    # remaining rooms 1 and 2 (P 0.5 and 0.2), cheapest ways in plus E: 10 and 20 s,
    # Q(S) = 0.5: room 1 comes at the latest after room 2, adding at least
    # 0.5 * 0.8 * 10 = 4, room 2 at least 0.5 * 0.5 * 20 = 5
    p = [0.0, 0.5, 0.2]
    entry = {1: 10.0, 2: 20.0}
    assert completion_bound(0.5, [1, 2], p, entry) == pytest.approx(9.0)
    # a certain room (P = 1): only it can add something (0.5 * 0.5 * 20)
    assert completion_bound(0.5, [1, 2], [0.0, 0.5, 1.0], entry) == pytest.approx(5.0)
    assert completion_bound(0.5, [1, 2], [0.0, 1.0, 1.0], entry) == 0.0
    assert completion_bound(0.5, [2], p, entry) == pytest.approx(10.0)


def test_certain_room_before_a_one_way_pair():
    # room 1 (P = 1) has no path to room 2 (a one-way map); after room 1 the search has
    # ended, so the term behind it weighs 0 (not 0 * inf = NaN):
    # (1, 2): (5 + 10) + 0 = 15; (2, 1): (5 + 10) + 0.5 (5 + 10) = 22.5
    p, t, e = [0.0, 1.0, 0.5], [0.0, 10.0, 10.0], [0.0, 10.0, 10.0]
    m = [[0, 5, 5], [5, 0, np.inf], [5, 5, 0]]
    pr = OrderingProblem.build([1, 2], 0, p, t, e, m)
    assert expected_search_time([1, 2], 0, p, e, np.asarray(m)) == 15.0
    assert expected_search_time([2, 1], 0, p, e, np.asarray(m)) == pytest.approx(22.5)
    for method in METHODS:
        plan = method(pr)
        assert plan.order == (1, 2) and plan.expected_search_time == 15.0, method.__name__


def test_plan_rooms_uses_the_configured_method_from_the_robots_room():
    # two rooms joined by doorway 0; the robot is in room 1, which is searched; room 0
    # is 6 s from room 1's centre: Eq. 5.30 of (0,) from room 1 is 6 + 150 = 156
    rooms = (make_room(0, 0.25, 200, 150, [0], [4]), make_room(1, 0.5, 120, 100, [0], [6]))
    topo = TopologicalMap(1, rooms, (Doorway(0, 1, traverse_times=(-1.0,)),))
    state = SearchState()
    state.update_from_map(topo)
    state.searched[1] = True
    choice = plan_rooms(topo, movement(topo), state, HighLevelPlannerOptions())
    assert choice.plan.order == (0,) and choice.plan.expected_search_time == 156.0
    # the status line names each room still to search with its P_r(o) and E_r(o)
    assert choice.attributes_text() == "0:0.25/150s"
    # the method option is what runs: on the two-room example greedy takes room 2 first
    # (161 s), the exact DP and branch and bound room 1 (158 s)
    pr = OrderingProblem.build([1, 2], 0, [0.0, 0.4, 0.3], [0.0, 150.0, 60.0],
                               [0.0, 100.0, 50.0], np.asarray(figure_5_13_problem().m)[:3, :3])
    for method, order in (("exact", (1, 2)), ("branch_and_bound", (1, 2)),
                          ("greedy", (2, 1))):
        plan = plan_problem(pr, HighLevelPlannerOptions(method=method))
        assert (plan.method, plan.order) == (method, order)
    # the node's branch and bound prunes with the completion bound (fewer nodes)
    pr = random_problem(np.random.default_rng(1), 7)
    node_bnb = plan_problem(pr, HighLevelPlannerOptions(method="branch_and_bound"))
    assert node_bnb.nodes == branch_and_bound_plan(pr, lower_bound=True).nodes
    assert node_bnb.nodes < branch_and_bound_plan(pr).nodes


def test_branch_and_bound_goes_on_after_a_certain_room():
    # room 1 (P = 1, E = 10, but T = 1000 s) has no path to rooms 2 and 3. Greedy (divisor
    # T) searches it last: (2, 3, 1) = 15 + 0.5 * 15 + 0.25 * 15 = 26.25, so branch and
    # bound expands below room 1 first, where the product is 0 and every later term must
    # add 0: (1, 2, 3) = 5 + 10 = 15 (ties keep room 2 before room 3)
    p, t, e = [0.0, 1.0, 0.5, 0.5], [0.0, 1000.0, 10.0, 10.0], [0.0, 10.0, 10.0, 10.0]
    m = [[0, 5, 5, 5], [5, 0, np.inf, np.inf], [5, 5, 0, 5], [5, 5, 5, 0]]
    pr = OrderingProblem.build([1, 2, 3], 0, p, t, e, m)
    assert greedy_plan(pr).expected_search_time == pytest.approx(26.25)
    for plan in (branch_and_bound_plan(pr), branch_and_bound_plan(pr, lower_bound=True),
                 exact_plan(pr)):
        assert plan.order == (1, 2, 3) and plan.expected_search_time == 15.0


def test_a_room_entered_but_not_peeked_keeps_its_optimistic_attributes():
    # run 22: room 0 (the start, P 0.71, E 136 s) and behind doorway 0 an unvisited room 1
    # with 5.5.7's optimistic P 1, E 22 s; the robot goes to peek into it
    door = (Doorway(0, 1, traverse_times=(-1.0,)),)
    before = TopologicalMap(0, (make_room(0, 0.71, 150, 136, [0], [5], visited=True),
                                make_room(1, 1.0, 30, 22, [0], [0])), door)
    state = SearchState()
    state.update_from_map(before)
    choice = plan_rooms(before, movement(before), state, HighLevelPlannerOptions())
    assert choice.plan.order == (1, 0)            # Eq. 5.30: 5 + 22 = 27 s (P 1)
    # inside, the map measures room 1 from what the door showed: P 0.23, E 100 s, 5 s
    # to the doorway (M between the rooms 5 s). With those, (0, 1) = 5 + 136 + 0.29 (5 +
    # 100) = 171.45 s beats (1, 0) = 100 + 0.77 (5 + 136) = 208.57 s: the robot would
    # turn round at the door
    inside = TopologicalMap(1, (make_room(0, 0.71, 150, 136, [0], [5], visited=True),
                                make_room(1, 0.23, 120, 100, [0], [5], visited=True)),
                            door)
    state.apply_result(next_task(choice.plan.order, before, movement(before), state, 25),
                       TaskResult.SUCCEEDED, 2)
    state.update_from_map(inside)
    moves = movement(inside)
    choice = plan_rooms(inside, moves, state, HighLevelPlannerOptions())
    assert choice.plan.order == (1, 0) and choice.plan.expected_search_time == 22.0
    assert next_task(choice.plan.order, inside, moves, state, 25).type == TaskType.PEEK
    # after the peek the measured values count, and Eq. 5.30 takes the robot back
    state.apply_result(next_task(choice.plan.order, inside, moves, state, 25),
                       TaskResult.SUCCEEDED, 2)
    choice = plan_rooms(inside, moves, state, HighLevelPlannerOptions())
    assert choice.plan.order == (0, 1)
    assert choice.plan.expected_search_time == pytest.approx(5 + 136 + 0.29 * 105)
