"""High-level planner: movement matrix and doorway paths (listing 6.13), task generation
for every branch of figure 5.14 / listing 6.19, the result handling of 6.6.2 and a
session of searches."""
import numpy as np
import pytest

from active_object_search.core.options import HighLevelPlannerOptions
from active_object_search.planning.high_level.movement import movement
from active_object_search.planning.high_level.session import Finished, SearchSession
from active_object_search.planning.high_level.state import (SearchState, TaskResult,
                                                           follow_room_ids)
from active_object_search.planning.high_level.tasks import Task, TaskType, next_task
from active_object_search.planning.high_level.topological_map import (
    Doorway, TopologicalMap, TopologicalMapError, make_room)

INF = np.inf


def pose(x):
    return (float(x), 0.0, 0.0, 0.0, 0.0, 0.0, 1.0)


def chain_map(current=0, p=(0.1, 0.2, 0.6, 0.05), explored=(False,) * 4):
    """Rooms 0 - 1 - 2 in a row and 3 off room 1:
    d0: 0|1, d1: 1|2, d2: 1|3. Centre-to-doorway times: room 0: d0 4; room 1: d0 3,
    d1 5, d2 6; room 2: d1 2; room 3: d2 7. Traversing room 1: d0->d1 8, d1->d0 9,
    d0->d2 1, d2->d0 1, d1->d2 2, d2->d1 2."""
    nd = 3
    tt = [[-1.0] * nd for _ in range(nd)]
    tt[0][1], tt[1][0], tt[0][2], tt[2][0], tt[1][2], tt[2][1] = 8, 9, 1, 1, 2, 2
    rooms = (make_room(0, p[0], 100, 80, [0], [4], explored[0]),
             make_room(1, p[1], 200, 150, [0, 1, 2], [3, 5, 6], explored[1]),
             make_room(2, p[2], 300, 200, [1], [2], explored[2]),
             make_room(3, p[3], 50, 45, [2], [7], explored[3]))
    doors = (Doorway(0, 1, pose(10), pose(11), tuple(tt[0])),
             Doorway(1, 2, pose(12), pose(13), tuple(tt[1])),
             Doorway(1, 3, pose(14), pose(15), tuple(tt[2])))
    return TopologicalMap(current, rooms, doors)


def test_movement_matrix_by_hand():
    mv = movement(chain_map())
    # from 0: leave by d0 (4) into 1; on to 2: + traverse 1 d0->d1 (8) = 12; to 3: 4 + 1
    # from 1: to 0 by d0 3, to 2 by d1 5, to 3 by d2 6
    # from 2: leave by d1 (2); to 0: + traverse d1->d0 9 = 11; to 3: + d1->d2 2 = 4
    # from 3: leave by d2 (7); to 0: + d2->d0 1 = 8; to 2: + d2->d1 2 = 9
    expected = [[0, 4, 12, 5],
                [3, 0, 5, 6],
                [11, 2, 0, 4],
                [8, 7, 9, 0]]
    np.testing.assert_allclose(mv.times, expected)
    assert mv.doorways[0][2] == (0, 1) and mv.rooms[0][2] == (1, 2)
    assert mv.doorways[2][3] == (1, 2) and mv.rooms[2][3] == (1, 3)
    assert mv.doorways[1][1] == () and mv.rooms[3][1] == (1,)


def test_blocked_doorway_cuts_rooms_off():
    mv = movement(chain_map(), blocked={1})
    assert not mv.reachable(0, 2) and mv.times[2, 0] == INF
    assert mv.times[0, 3] == 5.0


def test_traversal_crosses_the_room_entered():
    # rooms 0, 1, 2; d0: 0|1, d1: 0|2. Traversing room 0 from d0 to d1 is cheap (1), but
    # after leaving room 0 through d0 the robot is in room 1, which d1 is not part of:
    # one graph node per doorway would give 0 -> 2 as 3 + 1 = 4 instead of 100
    tt0, tt1 = (-1.0, 1.0), (1.0, -1.0)
    rooms = (make_room(0, 0.1, 10, 10, [0, 1], [3, 100]),
             make_room(1, 0.1, 10, 10, [0], [2]),
             make_room(2, 0.1, 10, 10, [1], [2]))
    doors = (Doorway(0, 1, pose(0), pose(0), tt0), Doorway(0, 2, pose(0), pose(0), tt1))
    mv = movement(TopologicalMap(0, rooms, doors))
    assert mv.times[0, 2] == 100.0
    assert mv.times[1, 2] == 2 + 1  # into room 0 through d0, across it to d1


def test_doorway_to_an_unknown_room_leads_nowhere():
    rooms = (make_room(0, 0.1, 10, 10, [0], [3]),)
    topo = TopologicalMap(0, rooms, (Doorway(0, -1, pose(0), pose(0), (-1.0,)),))
    assert movement(topo).times.tolist() == [[0.0]]


@pytest.mark.parametrize("field, rooms, doors, match", [
    ("current", None, None, "current_room"),
    ("prob", (make_room(0, 1.5, 1, 1),), (), "object_probability"),
    ("nan", (make_room(0, 0.5, float("nan"), 1),), (), "search_time"),
    ("door", (make_room(0, 0.5, 1, 1, [3], [1.0]),), (), "doorway index"),
    ("lens", (make_room(0, 0.5, 1, 1, [0], []),), (), "to_doorway_times"),
])
def test_invalid_maps_are_rejected(field, rooms, doors, match):
    with pytest.raises(TopologicalMapError, match=match):
        if field == "current":
            TopologicalMap(5, (make_room(0, 0.5, 1, 1),), ())
        else:
            TopologicalMap(0, rooms, doors)


# --- figure 5.14 / listing 6.19 ---------------------------------------------------

def state_for(topo, visited, explored, searched=None):
    st = SearchState()
    st.update_from_map(topo)
    st.visited = list(visited)
    st.explored = list(explored)
    st.searched = list(searched or [False] * topo.n_rooms)
    return st


def test_task_move_through_first_doorway():
    topo = chain_map(current=0)
    mv = movement(topo)
    st = state_for(topo, [True] * 4, [True] * 4)
    task = next_task([2, 1, 0, 3], topo, mv, st, 25)
    # the way to room 2 is d0 then d1: first doorway d0, into room 1, pose in room 0
    assert (task.type, task.doorway, task.target_room, task.target_object) == \
        (TaskType.MOVE_THROUGH_DOORWAY, 0, 1, 25)
    assert task.pose == pose(10)
    # from room 1 the same doorway is seen in room 1's frame (door2_pose)
    st.current_room = 2
    task = next_task([0], topo, mv, st, 25)
    assert (task.doorway, task.target_room, task.pose) == (1, 1, pose(13))


@pytest.mark.parametrize("visited, explored, expected", [
    (False, False, TaskType.PEEK),
    (False, True, TaskType.PEEK),
    (True, False, TaskType.EXPLORE),
    (True, True, TaskType.SEARCH),
])
def test_task_in_the_current_room(visited, explored, expected):
    topo = chain_map(current=1)
    st = state_for(topo, [True, visited, True, True], [True, explored, True, True])
    task = next_task([1, 2], topo, movement(topo), st, 7)
    assert (task.type, task.target_room, task.doorway, task.target_object) == \
        (expected, 1, -1, 7)


def test_empty_plan_is_not_a_task():
    topo = chain_map()
    with pytest.raises(ValueError):
        next_task([], topo, movement(topo), state_for(topo, [True] * 4, [True] * 4), 0)


# --- 6.6.2 result handling ---------------------------------------------------------

def test_results_update_the_state():
    topo = chain_map()
    st = SearchState()
    st.update_from_map(topo)
    # first room of a session: visited (the robot stands in it), others not
    assert st.visited == [True, False, False, False] and st.searched == [False] * 4
    move = Task(TaskType.MOVE_THROUGH_DOORWAY, 1, 0, pose(10), 0)
    st.apply_result(move, TaskResult.SUCCEEDED, 2)
    assert st.current_room == 1 and st.visited[1] is False  # peeked next
    st.apply_result(Task(TaskType.PEEK, 1, 0), TaskResult.SUCCEEDED, 2)
    assert st.visited[1]
    st.apply_result(Task(TaskType.EXPLORE, 1, 0), TaskResult.SUCCEEDED, 2)
    assert st.explored[1] and not st.searched[1]
    st.apply_result(Task(TaskType.SEARCH, 1, 0), TaskResult.SUCCEEDED, 2)
    assert st.searched[1]
    before = st.summary()
    for result in (TaskResult.OBJECT_FOUND, TaskResult.NEW_DOORWAY_FOUND):
        st.apply_result(Task(TaskType.EXPLORE, 2, 0), result, 2)
        assert st.summary() == before
    with pytest.raises(ValueError):
        st.apply_result(Task(TaskType.EXPLORE, 2, 0), 9, 2)


def test_aborted_tasks_change_nothing_until_given_up():
    topo = chain_map()
    st = SearchState()
    st.update_from_map(topo)
    move = Task(TaskType.MOVE_THROUGH_DOORWAY, 1, 0, pose(10), 0)
    st.apply_result(move, TaskResult.ABORTED, 2)
    assert st.blocked == set() and st.current_room == 0
    st.apply_result(move, TaskResult.ABORTED, 2)
    assert st.blocked == {0} and st.given_up == ["doorway 0 into room 1"]
    search = Task(TaskType.SEARCH, 0, 0)
    st.apply_result(search, TaskResult.ABORTED, 2)
    assert not st.searched[0]
    st.apply_result(search, TaskResult.ABORTED, 2)
    assert st.searched[0]


def test_a_doorway_given_up_is_tried_again_after_another_task_succeeds():
    # run 23: the doorway back into the room still to search failed twice, was given up,
    # and the search ended without that room although the robot went on elsewhere
    topo = chain_map()
    st = SearchState()
    st.update_from_map(topo)
    move = Task(TaskType.MOVE_THROUGH_DOORWAY, 1, 0, pose(10), 0)
    other = Task(TaskType.MOVE_THROUGH_DOORWAY, 2, 0, pose(10), 1)
    st.apply_result(move, TaskResult.ABORTED, 2)
    st.apply_result(other, TaskResult.ABORTED, 2)
    st.apply_result(move, TaskResult.ABORTED, 2)
    assert st.blocked == {0} and st.given_up == ["doorway 0 into room 1"]
    search = Task(TaskType.SEARCH, 0, 0)
    st.apply_result(search, TaskResult.ABORTED, 2)   # a failure elsewhere changes nothing
    assert st.blocked == {0}
    assert not movement(topo, st.blocked).reachable(0, 1)
    st.apply_result(search, TaskResult.SUCCEEDED, 2)
    # both doorways get their two tries again; the search's own failure still counts
    assert st.blocked == set() and st.given_up == []
    assert st.aborts == {search.key: 1}
    assert movement(topo, st.blocked).reachable(0, 1)
    st.apply_result(move, TaskResult.ABORTED, 2)
    assert st.blocked == set()                       # one failure of two: not yet
    st.apply_result(move, TaskResult.ABORTED, 2)
    assert st.blocked == {0}


def test_a_doorway_that_leads_elsewhere_twice_is_a_dead_end():
    # r2v_00_71_39d36e1e_0002: the move through doorway 5 into room 6 "succeeded" and the
    # map then had the robot in room 5 (a second detection of room 5's door); the plan sent
    # it back and forth for 900 s. Here: in room 1, the move through d1 into room 2 ends
    # in room 3 twice
    st = SearchState()
    st.update_from_map(chain_map(current=1))
    move = Task(TaskType.MOVE_THROUGH_DOORWAY, 2, 0, pose(12), 1)
    back = Task(TaskType.MOVE_THROUGH_DOORWAY, 1, 0, pose(15), 2)
    st.apply_result(move, TaskResult.SUCCEEDED, 2)
    st.update_from_map(chain_map(current=3))
    assert st.misled == {1: 1} and st.dead_ends == set()
    st.apply_result(back, TaskResult.SUCCEEDED, 2)      # d2 back into room 1: as planned
    st.update_from_map(chain_map(current=1))
    assert st.misled == {1: 1}
    st.apply_result(move, TaskResult.SUCCEEDED, 2)
    st.update_from_map(chain_map(current=3))
    assert st.dead_ends == {1}
    assert st.given_up == ["doorway 1 into room 2 (it led into room 3)"]
    assert not movement(chain_map(current=3), st.closed_doorways()).reachable(3, 2)
    # a success elsewhere retries blocked doorways, not dead ends
    st.apply_result(back, TaskResult.SUCCEEDED, 2)
    st.update_from_map(chain_map(current=1))
    assert st.closed_doorways() == {1}
    # a move into the room it names counts nothing
    st2 = SearchState()
    st2.update_from_map(chain_map(current=1))
    st2.apply_result(move, TaskResult.SUCCEEDED, 2)
    st2.update_from_map(chain_map(current=2))
    assert st2.misled == {} and st2.current_room == 2
    st.new_search()
    assert st.closed_doorways() == set() and st.misled == {}


def test_new_rooms_join_and_a_new_search_keeps_visits():
    small = TopologicalMap(0, (make_room(0, 0.3, 100, 80),), ())
    st = SearchState()
    st.update_from_map(small)
    st.explored[0] = st.searched[0] = True
    st.update_from_map(chain_map(explored=(False, False, True, False)))
    assert st.visited == [True, False, False, False]
    assert st.explored == [True, False, True, False]  # the map's explored flag counts
    # a room already known that the mapping node now reports explored
    st.update_from_map(chain_map(explored=(False, True, False, False)))
    assert st.explored == [True, True, True, False]
    st.blocked, st.aborts, st.given_up = {1}, {(0, 2, 1): 1}, ["doorway 1 into room 2"]
    st.new_search()
    assert st.searched == [False] * 4 and st.explored[0]
    # failures belong to one search: a doorway that failed is tried again in the next
    assert (st.blocked, st.aborts, st.given_up) == (set(), {}, [])


def test_session_runs_the_figure_5_14_flow_to_the_end():
    # robot in room 1 of the chain; room 2 has by far the highest probability; one pass
    # over the rooms, as in the thesis
    session = SearchSession(HighLevelPlannerOptions(search_passes=1))
    session.start(25)
    topo = chain_map(current=1)
    done = []
    for _ in range(40):
        step = session.step(topo)
        if isinstance(step, Finished):
            break
        done.append((step.name, step.target_room))
        if step.type == TaskType.MOVE_THROUGH_DOORWAY:
            topo = chain_map(current=step.target_room)
        session.report(step, TaskResult.SUCCEEDED)
    assert isinstance(step, Finished) and not step.found and step.complete
    # start room: explored then searched only when it comes up in the plan; room 2
    # (P 0.6, 5 s away) is planned first: move, peek, explore, search
    assert done[:4] == [("MOVE_THROUGH_DOORWAY", 2), ("PEEK", 2), ("EXPLORE", 2),
                        ("SEARCH", 2)]
    searched = [room for name, room in done if name == "SEARCH"]
    assert sorted(searched) == [0, 1, 2, 3]
    assert session.state.searched == [True] * 4


def run_to_the_end(session, topo, result=TaskResult.SUCCEEDED):
    searches = []
    for _ in range(80):
        step = session.step(topo)
        if isinstance(step, Finished):
            return step, searches
        if step.type == TaskType.SEARCH:
            searches.append(step.target_room)
        if step.type == TaskType.MOVE_THROUGH_DOORWAY:
            topo = chain_map(current=step.target_room)
        session.report(step, result)
    raise AssertionError("no end in 80 steps")


def test_a_second_pass_searches_every_room_again_then_ends():
    session = SearchSession(HighLevelPlannerOptions())  # search_passes 2
    session.start(25)
    end, searches = run_to_the_end(session, chain_map(current=1))
    # each of the 4 rooms searched twice (the first pass' order is the flow test's),
    # then the end says so
    assert sorted(searches) == [0, 0, 1, 1, 2, 2, 3, 3]
    assert sorted(searches[:4]) == [0, 1, 2, 3] and searches[0] == 2
    assert not end.found and end.complete
    assert end.message == "not found: all 4 rooms searched 2 times"
    assert session.state.searched == [True] * 4
    # a new search starts at pass 1 again
    session.start(25)
    assert session.passes == 1
    session3 = SearchSession(HighLevelPlannerOptions(search_passes=3))
    session3.start(25)
    assert len(run_to_the_end(session3, chain_map(current=1))[1]) == 12


def test_a_search_given_up_is_not_passed_again():
    session = SearchSession(HighLevelPlannerOptions(max_task_aborts=1))
    session.start(25)
    session.state.update_from_map(chain_map(current=1))
    session.state.visited = session.state.explored = [True] * 4
    search0 = Task(TaskType.SEARCH, 0, 25)
    session.state.apply_result(search0, TaskResult.ABORTED, 1)   # given up
    assert session.state.searched == [True, False, False, False]
    # with a room given up the search ends after one pass, naming it
    session.state.searched = [True] * 4
    end = session.step(chain_map(current=1))
    assert isinstance(end, Finished) and not end.complete
    assert "search of room 0" in end.message and session.passes == 1


def test_session_object_found_and_unreachable_rooms():
    session = SearchSession(HighLevelPlannerOptions(max_task_aborts=1))
    session.start(25)
    topo = chain_map(current=1)
    step = session.step(topo)
    assert step.type == TaskType.MOVE_THROUGH_DOORWAY and step.doorway == 1
    assert session.report(step, TaskResult.ABORTED) is None
    # doorway 1 is given up: room 2 cannot be reached, the plan goes on without it
    step = session.step(topo)
    assert step.target_room != 2
    finished = session.report(step, TaskResult.OBJECT_FOUND)
    assert finished.found and "found during" in finished.message
    # with everything reachable searched, the end names what was left out
    session.state.searched = [True, True, False, True]
    end = session.step(topo)
    assert isinstance(end, Finished) and not end.found and not end.complete
    assert "cannot reach room(s) 2" in end.message and "doorway 1" in end.message


# --- rooms removed by a loop closure (docs/interfaces.md: ids above shift down) -------

def plain_map(current, visited):
    """Rooms without doorways whose RoomMsg.visited flags are ``visited``."""
    return TopologicalMap(current, tuple(make_room(i, 0.1, 10, 10, visited=v)
                                         for i, v in enumerate(visited)), ())


def test_loop_closure_shifts_the_room_state_with_the_ids():
    # old map: 0 (robot), 1 unvisited, 2 visited and searched, 3 unvisited; the loop
    # closure removes room 1 (never entered), old 2 and 3 become 1 and 2
    st = SearchState()
    st.update_from_map(plain_map(0, [True, False, True, False]))
    st.visited[2] = st.explored[2] = st.searched[2] = True
    st.blocked, st.aborts = {5}, {(0, 1, 5): 1}
    st.update_from_map(plain_map(0, [True, True, False]))
    assert st.n_rooms == 3
    assert st.visited == [True, True, False] and st.searched == [False, True, False]
    assert st.explored == [False, True, False]
    # doorway indexes may have shifted too: failures are forgotten, not misapplied
    assert st.blocked == set() and st.aborts == {}
    assert st.realigned == 1


def test_loop_closure_and_a_new_room_between_two_answers():
    # the same number of rooms, but room 1 was removed and a new room appended: old
    # room 2 (visited) cannot be the new, unvisited room 2, so it moved to id 1
    st = SearchState()
    st.update_from_map(plain_map(0, [True, False, True]))
    st.visited[2] = st.explored[2] = st.searched[2] = True
    st.update_from_map(plain_map(0, [True, True, False]))
    assert st.searched == [False, True, False] and st.visited == [True, True, False]


def test_a_room_entered_between_two_answers_keeps_its_id():
    st = SearchState()
    st.update_from_map(plain_map(0, [True, False]))
    st.update_from_map(plain_map(1, [True, True]))
    assert st.realigned == 0 and st.visited == [True, False]  # peeked next


def test_a_map_that_lost_visited_rooms_restarts_the_state():
    # a restarted mapping node: the old visited rooms cannot be found again; the state
    # starts over from the answer instead of indexing rooms that are gone
    st = SearchState()
    st.update_from_map(plain_map(0, [True, True, False]))
    st.searched = [True, True, False]
    st.update_from_map(plain_map(0, [True]))
    assert (st.visited, st.explored, st.searched) == ([True], [False], [False])
    assert st.realigned == 1
    # the room the robot stands in counts as visited after a restart even when the new
    # mapping node has not marked it yet
    st.update_from_map(plain_map(0, [False, False]))
    assert st.visited == [True, False] and st.realigned == 2


def test_follow_room_ids_prefers_the_robots_room_at_its_new_id():
    # old rooms: 0 unvisited, 1 visited (the robot's), 2 unvisited; the new answer has
    # two visited rooms: either 0 was removed and 2 entered, or 2 was removed and 0
    # entered; the robot's new id tells which
    assert follow_room_ids([False, True, False], [True, True], 1, 0) == [1, 2]
    assert follow_room_ids([False, True, False], [True, True], 1, 1) == [0, 1]
    assert follow_room_ids([True, True], [True, False], 0, 0) is None


def test_session_steps_on_after_a_room_is_removed():
    session = SearchSession(HighLevelPlannerOptions())
    session.start(25)
    assert session.step(chain_map(current=1)).type == TaskType.MOVE_THROUGH_DOORWAY
    # room 3 (never entered) is gone: the map has rooms 0..2 and doorways 0..1
    rooms = tuple(make_room(i, 0.1 * (i + 1), 100, 80, [0] if i == 0 else
                            ([0, 1] if i == 1 else [1]), [4] if i != 1 else [3, 5])
                  for i in range(3))
    tt = ((-1.0, 8.0), (9.0, -1.0))
    topo = TopologicalMap(1, rooms, (Doorway(0, 1, pose(10), pose(11), tt[0]),
                                     Doorway(1, 2, pose(12), pose(13), tt[1])))
    step = session.step(topo)
    assert session.state.n_rooms == 3 and step.type == TaskType.MOVE_THROUGH_DOORWAY


def test_rooms_first_seen_already_visited_are_not_peeked_again():
    # a planner (re)started while the mapping node has mapped several rooms: a room the
    # robot has been inside (RoomMsg.visited) counts as visited
    st = SearchState()
    st.update_from_map(plain_map(1, [True, True, False]))
    assert st.visited == [True, True, False]


@pytest.mark.parametrize("door, match", [
    (Doorway(0, 1, (float("nan"),) + pose(0)[1:], pose(0), ()), "door1_pose"),
    (Doorway(0, 1, pose(0), pose(0)[:6] + (float("inf"),), ()), "door2_pose"),
    (Doorway(1, 1, pose(0), pose(0), ()), "joins room 1 to itself"),
])
def test_invalid_doorways_are_rejected(door, match):
    rooms = (make_room(0, 0.5, 1, 1, [0] if door.room1 == 0 else [], [1.0] if
                       door.room1 == 0 else []), make_room(1, 0.5, 1, 1, [0], [1.0]))
    with pytest.raises(TopologicalMapError, match=match):
        TopologicalMap(0, rooms, (door,))


def test_a_room_listing_a_doorway_of_other_rooms_is_rejected():
    rooms = (make_room(0, 0.5, 1, 1, [0], [1.0]), make_room(1, 0.5, 1, 1, [0], [1.0]),
             make_room(2, 0.5, 1, 1, [0], [1.0]))
    with pytest.raises(TopologicalMapError, match="room 2 lists doorway 0"):
        TopologicalMap(0, rooms, (Doorway(0, 1, pose(0), pose(0), ()),))


def test_movement_times_are_directed():
    # the chain map with traversing room 1 from d1 to d0 made slow (50 instead of 9):
    # 2 -> 0 is 2 (to d1) + 50 = 52; following edges backwards (an undirected graph)
    # would give 2 + 2 (d1 -> d2) + 6 (room 1's centre to d2, backwards) + 3 = 13
    import dataclasses
    topo = chain_map()
    slow = list(topo.doorways[1].traverse_times)
    slow[0] = 50.0
    doors = (topo.doorways[0], dataclasses.replace(topo.doorways[1],
                                                   traverse_times=tuple(slow)),
             topo.doorways[2])
    mv = movement(TopologicalMap(0, topo.rooms, doors))
    assert mv.times[2, 0] == 52.0
    assert mv.times[0, 2] == 12.0   # the other way is unchanged: 4 + 8


@pytest.mark.parametrize("rooms, doors, match", [
    ((make_room(1, 0.5, 1, 1),), (), r"rooms\[0\] has id 1"),
    ((make_room(0, 0.5, 1, 1, [0], [1.0]), make_room(1, 0.5, 1, 1, [0], [1.0])),
     (Doorway(0, 1, pose(0), pose(0), (float("nan"),)),), "NaN traverse time"),
])
def test_ids_and_traverse_times_are_checked(rooms, doors, match):
    with pytest.raises(TopologicalMapError, match=match):
        TopologicalMap(0, rooms, doors)
