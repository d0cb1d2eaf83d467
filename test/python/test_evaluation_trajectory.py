"""Episode bookkeeping of the whole-search evaluation: path length and its split by task,
the CSV round trip, the trajectory figure, and the map -> world relocation of a reported
object position, each against numbers worked out by hand."""
import math

import numpy as np
import pytest

from active_object_search.core.geometry import Pose2D
from active_object_search.evaluation.episode import (EpisodeSpec, judge_find,
                                                     map_point_to_world, position_error,
                                                     spec_for_setting)
from active_object_search.evaluation.trajectory import TrajectoryLog, plot_trajectory
from active_object_search.sim.world import load_world


def test_path_length_and_split_by_task():
    log = TrajectoryLog()
    # 3-4-5 triangle legs: (0,0) -> (3,0) exploring, (3,0) -> (3,4) through a doorway,
    # then back to (0,0) searching: 3 + 4 + 5 = 12 m
    assert log.append(0.0, 0.0, 0.0, "EXPLORE")
    assert log.append(1.0, 3.0, 0.0, "MOVE_THROUGH_DOORWAY")
    assert log.append(2.0, 3.0, 4.0, "SEARCH")
    assert log.append(3.0, 0.0, 0.0, "SEARCH")
    assert log.path_length() == pytest.approx(12.0)
    assert log.length_by_task() == pytest.approx(
        {"EXPLORE": 3.0, "MOVE_THROUGH_DOORWAY": 4.0, "SEARCH": 5.0})


def test_bad_poses_are_refused_and_do_not_bend_the_path():
    log = TrajectoryLog()
    log.append(0.0, 0.0, 0.0, "EXPLORE")
    assert not log.append(1.0, float("nan"), 0.0, "EXPLORE")
    assert not log.append(-1.0, 5.0, 0.0, "EXPLORE")     # older than the last pose
    assert log.append(2.0, 1.0, 0.0, "no such task")      # unknown task -> IDLE
    assert log.tasks == ["EXPLORE", "IDLE"]
    assert log.path_length() == pytest.approx(1.0)


def test_time_by_task():
    log = TrajectoryLog()
    for t, task in [(0.0, "PEEK"), (2.0, "PEEK"), (2.5, "SEARCH"), (7.5, "EXPLORE"),
                    (8.0, "SEARCH")]:
        log.append(t, t, 0.0, task)
    # PEEK 0-2.5, SEARCH 2.5-7.5, EXPLORE 7.5-8.0; the last pose starts no interval
    assert log.time_by_task() == pytest.approx({"PEEK": 2.5, "SEARCH": 5.0, "EXPLORE": 0.5})


def test_csv_round_trip_and_bad_file(tmp_path):
    log = TrajectoryLog()
    for i, task in enumerate(["PEEK", "EXPLORE", "SEARCH"]):
        log.append(0.5 * i, 0.1 * i, -0.2 * i, task, yaw=0.3 * i - 0.2)
    path = tmp_path / "t.csv"
    log.write_csv(path)
    back = TrajectoryLog.read_csv(path)
    assert back.tasks == log.tasks
    np.testing.assert_allclose(back.points(), log.points())
    np.testing.assert_allclose(back.yaws, [-0.2, 0.1, 0.4])
    # a file of the older format, without headings: read, headings nan
    path.write_text("stamp,x,y,task\n0,0,0,SEARCH\n1,1,0,SEARCH\n")
    old = TrajectoryLog.read_csv(path)
    assert old.path_length() == pytest.approx(1.0) and all(math.isnan(y) for y in old.yaws)
    path.write_text("stamp,x,y,task\n0,0,0,SEARCH\n1,nan,0,SEARCH\n")
    with pytest.raises(ValueError, match="line 3"):
        TrajectoryLog.read_csv(path)


def test_map_point_to_world_through_the_robot():
    # the room's map frame is the world shifted by (2, 1) and turned by +90 deg; a robot at
    # world (2, 3) heading 90 deg is at map (2, 0) heading 0 there; the map point (1, 0)
    # is world (2, 1) + R(90) (1, 0) = (2, 2)
    robot_world = Pose2D(2.0, 3.0, math.pi / 2)
    robot_map = Pose2D(2.0, 0.0, 0.0)
    assert map_point_to_world((1.0, 0.0), robot_map, robot_world) == pytest.approx((2.0, 2.0))
    assert map_point_to_world((2.0, 0.0), robot_map, robot_world) == pytest.approx((2.0, 3.0))


def test_position_error_against_the_nearest_object_of_the_class():
    world = load_world("home")
    spoons = [o for o in world.objects if o.coco_class == "spoon"]
    assert spoons
    s = spoons[0]
    assert position_error(world, "spoon", (s.position[0] + 0.3, s.position[1] + 0.4)) \
        <= 0.5 + 1e-9
    assert position_error(world, "no such class", (0.0, 0.0)) == math.inf


def test_a_find_far_from_every_object_of_its_class_is_a_wrong_find():
    # setting 2: the remote reported on the armchair, 0.93 m from the true one
    world = load_world("home")
    error = position_error(world, "remote", (4.773, 1.432))
    assert error == pytest.approx(math.hypot(5.62 - 4.773, 1.82 - 1.432), abs=1e-9)
    assert judge_find(error, 0.5) == (0, "wrong_position")
    assert judge_find(error, 1.0) == (1, "found")
    assert judge_find(0.138, 0.5) == (1, "found")
    assert judge_find(math.nan, 0.5) == (1, "found")     # no tf at the end: not judged
    with pytest.raises(ValueError, match="found_radius"):
        EpisodeSpec(found_radius=0)


def test_setting_spec_follows_table_7_3_and_rejects_bad_values():
    world = load_world("home")
    spec = spec_for_setting(world, "7", seed=3)
    assert (spec.object_class, spec.start, spec.setting, spec.seed) == ("spoon", "1", "7", 3)
    with pytest.raises(ValueError, match="settings: 1, 2"):
        spec_for_setting(world, "9")
    with pytest.raises(ValueError, match="strategy"):
        EpisodeSpec(strategy="random")
    with pytest.raises(ValueError, match="time_limit"):
        EpisodeSpec(time_limit=0)


def test_trajectory_figure_is_written(tmp_path):
    world = load_world("home")
    log = TrajectoryLog()
    for i, (x, task) in enumerate([(3.6, "PEEK"), (3.0, "EXPLORE"), (2.0, "SEARCH"),
                                   (1.5, "SEARCH")]):
        log.append(float(i), x, 3.05, task)
    out = tmp_path / "traj.png"
    plot_trajectory(world, log, str(out), found=(1.4, 3.0))
    assert out.stat().st_size > 10000
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_cli_usage_errors_are_one_line_and_exit_2(capsys):
    from active_object_search.evaluation.cli import main
    assert main(["--object", "unicorn"]) == 2
    err = capsys.readouterr().err
    assert "unknown object class 'unicorn'" in err and "Traceback" not in err
    assert main(["--start", "9"]) == 2
    assert "no start pose '9'" in capsys.readouterr().err
    assert main(["--setting", "12"]) == 2
    assert "no setting '12'" in capsys.readouterr().err
    assert main(["--world", "no_such_world"]) == 2
    assert "no_such_world" in capsys.readouterr().err


def test_result_line_keys():
    from active_object_search.evaluation.cli import result_line
    line = result_line({"found": 1, "search_s": 95.25, "path_m": 12.0, "rooms_visited": 2,
                        "position_error_m": float("nan"), "outcome": "found"})
    assert line.startswith("found=1 search_s=95.25 path_m=12 rooms_visited=2 "
                           "position_error_m=nan")


def test_feedback_descriptions_name_their_task():
    # the high-level planner's feedback says "EXPLORE room 0" or "MOVE_THROUGH_DOORWAY 1
    # into room 2" (planning.high_level.tasks.Task.describe); the figure colours by the type
    from active_object_search.evaluation.trajectory import task_name
    from active_object_search.planning.high_level.tasks import TaskType
    assert task_name("EXPLORE room 0") == "EXPLORE"
    assert task_name("MOVE_THROUGH_DOORWAY 1 into room 2") == "MOVE_THROUGH_DOORWAY"
    assert task_name("") == "IDLE" and task_name("waiting for the map") == "IDLE"
    for t in TaskType.NAMES.values():
        assert task_name(t + " room 3") == t
    log = TrajectoryLog()
    log.append(0.0, 0.0, 0.0, "SEARCH room 1")
    assert log.tasks == ["SEARCH"]


def test_target_detections_count_images_and_reports():
    from active_object_search.evaluation.detections import TargetDetections
    d = TargetDetections(25, threshold=0.3)
    d.add_result([0.0, 0.29, float("nan")])       # no sample reaches 0.3
    d.add_result([0.0, 0.31, 0.6])                 # one image, however many samples
    d.add_result([])
    d.add_high_confidence([25, 3, 25])
    d.add_high_confidence([])
    assert (d.images, d.detections, d.high_confidence) == (3, 1, 2)
    assert (d.detections_near, d.unplaced) == (0, 1)


def test_target_detections_near_the_object_and_camera_points_in_the_world():
    import math
    from active_object_search.evaluation.detections import (TargetDetections,
                                                            camera_points_to_world)
    # an optical frame (z ahead, x right, y down) 0.1 m ahead of base_footprint, 1 m up:
    # camera (x, y, z) -> base (z + 0.1, -x, 1 - y)
    mount = np.array([[0.0, 0.0, 1.0, 0.1], [-1.0, 0.0, 0.0, 0.0], [0.0, -1.0, 0.0, 1.0],
                      [0.0, 0.0, 0.0, 1.0]])
    # the robot at (2, 3) facing +y: a point 1.9 m ahead and 0.5 m right of the camera
    # lies at base (2.0, -0.5), world (2 + 0.5, 3 + 2.0)
    xy = camera_points_to_world([[0.5, 0.2, 1.9]], (2.0, 3.0, math.pi / 2), mount)
    np.testing.assert_allclose(xy, [[2.5, 5.0]], atol=1e-12)
    d = TargetDetections(25, threshold=0.3, objects=[[2.5, 5.3], [9.0, 9.0]], radius=0.5)
    d.add_result([0.6, 0.1], [[2.5, 5.0], [9.0, 9.0]])   # 0.3 m from the first object
    d.add_result([0.1, 0.6], [[2.5, 5.0], [4.0, 4.0]])   # the detecting sample is far
    d.add_result([0.6], [[2.5, 5.81]])                   # 0.51 m: not near
    d.add_result([0.2], None)                            # no detection, no position needed
    assert (d.images, d.detections, d.detections_near, d.unplaced) == (4, 3, 1, 0)
    with pytest.raises(ValueError):
        d.add_result([0.6, 0.6], [[0.0, 0.0]])
