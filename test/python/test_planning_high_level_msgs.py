"""High-level planner node's conversions: TopologicalMap response -> core map, Task ->
HighLevelTask goal, the CLI's lines (no ROS master needed)."""
import math
import os

import pytest

import active_object_search

# pytest puts src/ first, whose package has no generated messages: add the devel
# space's package folder (on PYTHONPATH under scripts/ros_env) to the package's path
for _entry in os.environ.get("PYTHONPATH", "").split(os.pathsep):
    _folder = os.path.join(_entry, "active_object_search")
    if os.path.isdir(os.path.join(_folder, "msg")) and _folder not in active_object_search.__path__:
        active_object_search.__path__.append(_folder)
pytest.importorskip("active_object_search.msg", reason="needs the built workspace "
                    "(run through scripts/ros_env)")

from active_object_search.msg import (DoorwayMsg, RoomMsg, SearchObjectFeedback,
                                      SearchObjectResult)
from active_object_search.nodes.high_level_planner import (map_from_msg, progress_line,
                                                          result_line, task_goal)
from active_object_search.planning.high_level.movement import movement
from active_object_search.planning.high_level.tasks import Task, TaskType
from active_object_search.planning.high_level.topological_map import TopologicalMapError
from active_object_search.srv import TopologicalMapResponse


def response(current=1, nan=False):
    resp = TopologicalMapResponse(ok=True, current_room=current)
    resp.rooms = [RoomMsg(id=0, object_probability=0.25, doorways=[0], to_doorway_times=[4],
                          search_time=200, expected_search_time=150, explored=True,
                          visited=True),
                  RoomMsg(id=1, object_probability=0.5, doorways=[0],
                          to_doorway_times=[float("nan") if nan else 6], search_time=120,
                          expected_search_time=100)]
    door = DoorwayMsg(room1=0, room2=1, traverse_times=[-1.0])
    door.door1_pose.position.x, door.door1_pose.orientation.w = 3.0, 1.0
    door.door2_pose.position.y, door.door2_pose.orientation.z = -2.0, 1.0
    resp.doorways = [door]
    return resp


def test_map_from_msg():
    topo = map_from_msg(response())
    assert topo.current_room == 1 and topo.n_rooms == 2
    assert topo.rooms[0].explored and not topo.rooms[1].explored
    assert topo.rooms[1].object_probability == 0.5
    assert topo.doorways[0].pose_in(0) == (3.0, 0, 0, 0, 0, 0, 1.0)
    assert topo.doorways[0].pose_in(1) == (0, -2.0, 0, 0, 0, 1.0, 0)
    assert movement(topo).times.tolist() == [[0, 4], [6, 0]]


def test_nan_in_the_map_is_rejected():
    with pytest.raises(TopologicalMapError, match="to_doorway_time"):
        map_from_msg(response(nan=True))
    with pytest.raises(TopologicalMapError, match="current_room"):
        map_from_msg(response(current=-1))


def test_task_goal():
    goal = task_goal(Task(TaskType.MOVE_THROUGH_DOORWAY, 2, 25, (1, 2, 0, 0, 0, 0.6, 0.8), 4))
    assert (goal.type, goal.target_room, goal.target_obj) == (0, 2, 25)
    assert (goal.pose.position.x, goal.pose.position.y, goal.pose.orientation.z,
            goal.pose.orientation.w) == (1, 2, 0.6, 0.8)


def test_cli_lines():
    fb = SearchObjectFeedback(current_task="EXPLORE room 0", current_room=0, elapsed=12.5,
                              room_probabilities=[0.25, 0.5])
    line = progress_line(fb)
    assert line.startswith("[    12.5 s] room 0  EXPLORE room 0")
    assert line.endswith("P(o) 0:0.25 1:0.50")
    res = SearchObjectResult(found=True, search_time=80.0, path_length=3.25,
                             message="found during SEARCH room 1")
    res.position.header.frame_id = "map"
    res.position.point.x, res.position.point.y = 1.0, 2.0
    assert result_line("spoon", 3, res, "") == (
        "result: FOUND spoon at (1.00, 2.00, 0.00) in frame map after 80.0 s sim time, "
        "path 3.2 m: found during SEARCH room 1")
    res.found = False
    assert result_line("spoon", 4, res, "").startswith("result: NOT FOUND (ABORTED) spoon")
    assert result_line("spoon", 5, None, "no server") == "result: REJECTED spoon: no server"
    assert not math.isnan(res.search_time)
