"""The real-homes benchmark's ROS-free parts (issue "search in real homes"): the failure
reason of a missed search, when the object first came into the camera's view along a
recorded trajectory (camera geometry worked by hand), the home sample and its jobs, the
oracle ratio and the summary line on hand-made rows."""
import math

import numpy as np
import pytest
import yaml

from active_object_search.evaluation import failures, homes
from active_object_search.evaluation.search_benchmark import analyse_row, main
from active_object_search.evaluation.trajectory import TrajectoryLog
from active_object_search.sim.options import CameraOptions
from active_object_search.sim.scene import Scene
from active_object_search.sim.sensors import DepthCamera
from active_object_search.sim.world import load_world, world_from_dict

CAM = DepthCamera(CameraOptions())   # mount (0.05, 0, 1.0), 7.5 deg down, 0.55-3.5 m


def two_rooms(cup_y=2.0):
    """Room a (x 0-6) with a cup at (5, cup_y) on nothing, room b (x 6-9) beside it."""
    return {
        "name": "two_rooms",
        "rooms": [{"name": "a", "room_type": "kitchen",
                   "polygon": [[0, 0], [6, 0], [6, 4], [0, 4]]},
                  {"name": "b", "room_type": "bedroom",
                   "polygon": [[6, 0], [9, 0], [9, 4], [6, 4]]}],
        "objects": [{"name": "cup_a", "class": "cup", "position": [5.0, cup_y, 0.9],
                     "size": [0.08, 0.08, 0.1]}],
        "start_poses": {"1": [1.0, cup_y, 0.0], "2": [8.0, 2.0, 180.0]},
        "settings": {"1": {"object": "cup", "start": "1", "target": "cup_a"},
                     "2": {"object": "cup", "start": "2", "target": "cup_a"}}}


def row(**kw):
    r = {"found": 0, "outcome": "not_found", "message": "", "detections": 0,
         "high_confidence": 0, "strategy": "intelligent"}
    r.update(kw)
    return r


def test_failure_reasons_in_their_order():
    reason = failures.failure_reason
    assert reason(row(found=1, outcome="found"), 3.0, True) == ""
    assert reason(row(outcome="crashed"), math.inf, False) == "crash"
    assert reason(row(outcome="launch_failed"), math.nan, False) == "crash"
    assert reason(row(outcome="wrong_position"), 2.0, True) == "wrong position"
    limit = "time limit of 1800.0 s sim time reached"
    assert reason(row(outcome="aborted", message=limit), 5.0, False) == "wrong room order"
    assert reason(row(outcome="aborted", message=limit), 5.0, True) == "time limit"
    assert reason(row(outcome="wall_timeout"), math.inf, True) == "time limit"
    assert reason(row(outcome="aborted", message="doorway 1 given up"), 5.0, True) \
        == "navigation failure"
    assert reason(row(detections=2), 5.0, True) == "detected, not confirmed"
    assert reason(row(high_confidence=1), 5.0, True) == "detected, not confirmed"
    assert reason(row(), math.inf, True) == "object never in view"
    assert reason(row(), 12.0, True) == "seen but not detected"
    # detections placed in the world count only within the found radius of the object
    assert reason(row(detections=3, detections_near=0), 12.0, True) \
        == "seen but not detected"
    assert reason(row(detections=3, detections_near=0.0), math.inf, True) \
        == "object never in view"
    assert reason(row(detections=3, detections_near=1), 12.0, True) \
        == "detected, not confirmed"
    # unknown (nan or '' from a CSV, absent in older ones): anywhere, as before
    for unknown in (math.nan, ""):
        assert reason(row(detections=3, detections_near=unknown), 12.0, True) \
            == "detected, not confirmed"


def test_first_in_view_along_a_drive_towards_the_cup():
    world = world_from_dict(two_rooms())
    scene = Scene(world)
    # facing +x from x, the camera is at x + 0.05, 1.0 m high, pitched 7.5 deg down. The
    # cup's sample corners nearest to it lie at 4.968 and 0.91 or 0.99 m high; a point D
    # ahead and dz below the camera has depth D cos(7.5) + dz sin(7.5), so the corner at
    # 0.99 m is within 3.5 m for D <= (3.5 - 0.01 sin 7.5) / cos 7.5 = 3.529, i.e. from
    # x = 4.968 - 0.05 - 3.529 = 1.389 on: the poses at x = 1.0 and 1.25 are out of
    # range, the one at 1.5 (1.0 s after the first) is the first in view
    xs = [1.0, 1.25, 1.5, 1.75, 2.0]
    stamps = [10.0, 10.5, 11.0, 11.5, 12.0]
    xy = np.array([[x, 2.0] for x in xs])
    t = failures.first_in_view(world, scene, CAM, "cup", stamps, xy, [0.0] * 5)
    assert t == pytest.approx(1.0)
    # the same drive facing away (-x): never in view
    assert failures.first_in_view(world, scene, CAM, "cup", stamps, xy,
                                  [math.pi] * 5) == math.inf
    # headings not recorded: unknown
    assert math.isnan(failures.first_in_view(world, scene, CAM, "cup", stamps, xy,
                                             [math.nan] * 5))
    # turned 40 deg left at x = 2: the cup is 40 deg off the axis, outside the 29 deg
    # half field of view, so only the straight poses see it
    yaws = [0.0, 0.0, math.radians(40), math.radians(40), 0.0]
    assert failures.first_in_view(world, scene, CAM, "cup", stamps, xy, yaws) \
        == pytest.approx(2.0)
    # poses closer than step_s to the last kept one are skipped: with 1.5 s the poses
    # at 10.0 and 11.5 s are tested, the one at 11.0 s (x = 1.5) is not
    assert failures.first_in_view(world, scene, CAM, "cup", stamps, xy, [0.0] * 5,
                                  step_s=1.5) == pytest.approx(1.5)


def test_a_wall_hides_the_cup():
    data = two_rooms()
    data["furniture"] = [{"name": "screen", "kind": "box", "center": [3.0, 2.0],
                          "size": [0.1, 3.9, 2.0]}]
    world = world_from_dict(data)
    xy = np.array([[2.0, 2.0]])
    assert failures.first_in_view(world, Scene(world), CAM, "cup", [0.0], xy, [0.0]) \
        == math.inf


def test_entered_room():
    world = world_from_dict(two_rooms())
    assert failures.entered_room(world, "b", np.array([[1.0, 1.0], [6.5, 1.0]]))
    assert not failures.entered_room(world, "b", np.array([[1.0, 1.0], [5.9, 1.0]]))
    assert not failures.entered_room(world, None, np.array([[6.5, 1.0]]))
    assert not failures.entered_room(world, "no_such_room", np.array([[6.5, 1.0]]))


def write_homes(tmp_path, n):
    for i in range(n):
        (tmp_path / ("r2v_%02d.yaml" % i)).write_text(yaml.safe_dump(
            dict(two_rooms(), name="r2v_%02d" % i)))
    (tmp_path / "summary.yaml").write_text("imported: []\n")   # not a world


def test_home_sample_and_jobs(tmp_path):
    write_homes(tmp_path, 6)
    every = homes.home_files(tmp_path)
    assert [p.name for p in every] == ["r2v_%02d.yaml" % i for i in range(6)]
    pick = homes.home_files(tmp_path, limit=3, seed=4)
    assert len(pick) == 3 and pick == sorted(pick) and set(pick) <= set(every)
    assert pick == homes.home_files(tmp_path, limit=3, seed=4)      # reproducible
    assert homes.home_files(tmp_path, limit=10) == every
    jobs = homes.home_jobs(pick, ["intelligent", "uninformed"], 1, 7, 600.0, 500.0, 0.0)
    assert len(jobs) == 3 * 2 * 2       # homes x settings x strategies
    assert len({j["name"] for j in jobs}) == len(jobs)
    assert {j["rooms"] for j in jobs} == {2} and all(j["analyse"] for j in jobs)
    assert {(j["setting"], j["start"]) for j in jobs} == {("1", "1"), ("2", "2")}
    one = homes.home_jobs(pick, ["intelligent"], 2, 7, 600.0, 500.0, 0.0,
                          settings_per_home=1)
    assert [(j["setting"], j["seed"]) for j in one] == [("1", 7), ("1", 8)] * 3
    with pytest.raises(ValueError, match="holds no"):
        homes.home_files(_empty(tmp_path))
    with pytest.raises(ValueError, match="not a directory"):
        homes.home_files(tmp_path / "missing")


def _empty(tmp_path):
    d = tmp_path / "empty"
    d.mkdir()
    return d


def test_analyse_adds_the_oracle_and_the_reason(tmp_path):
    path = tmp_path / "r2v_one.yaml"
    path.write_text(yaml.safe_dump(dict(two_rooms(), name="r2v_one")))
    world = load_world(str(path))
    # setting 1 starts at (1, 2) facing the cup (setting 2 starts in room b): the oracle
    # drives along +x to a grid cell from which the cup is in range, x >= 1.389 (above)
    from active_object_search.evaluation.oracle import oracle
    st = world.start("1")
    orc = oracle(world, Scene(world), CAM, (st.x, st.y, st.yaw), "cup_a")
    assert 1.389 <= orc.view_pose[0] < 1.6 and abs(orc.view_pose[1] - 2.0) < 0.05
    log = TrajectoryLog()
    for t, x in zip([0.0, 0.5, 1.0, 1.5], [1.0, 1.25, 1.5, 1.75]):
        log.append(t, x, 2.0, "EXPLORE", 0.0)
    log.write_csv(tmp_path / "trajectory.csv")
    r = row(search_s=100.0, setting="1")
    analyse_row(r, {"world": str(path), "setting": "1"}, tmp_path / "trajectory.csv")
    assert r["oracle_s"] == pytest.approx(orc.time_s, abs=0.01)
    assert r["time_to_oracle"] == pytest.approx(100.0 / orc.time_s, rel=1e-2)
    assert r["in_view_s"] == pytest.approx(1.0)
    assert r["target_room_entered"] == 1
    assert r["reason"] == "seen but not detected"
    assert (r["t_explore"], r["t_search"], r["t_doorway"]) == (1.5, 0.0, 0.0)
    # a world that cannot be analysed keeps its row and says why
    bad = row(search_s=5.0)
    analyse_row(bad, {"world": str(tmp_path / "gone.yaml"), "setting": "1"},
                tmp_path / "trajectory.csv")
    assert bad["reason"] == "analysis failed" and "analysis failed" in bad["message"]


def home_row(home, rooms, strategy, t, oracle_s, found=1, obj="cup", reason=""):
    return {"home": home, "rooms": rooms, "strategy": strategy, "search_s": t,
            "oracle_s": oracle_s, "time_to_oracle": t / oracle_s, "found": found,
            "object": obj, "setting": "1", "path_m": 1.0, "reason": reason}


def test_summary_line_and_tables_by_hand(tmp_path):
    rows = [home_row("a", 3, "intelligent", 100.0, 50.0),              # x2
            home_row("a", 3, "uninformed", 300.0, 50.0),
            home_row("b", 5, "intelligent", 400.0, 100.0, found=0,     # x4, a miss
                     reason="time limit"),
            home_row("b", 5, "uninformed", 500.0, 100.0),
            home_row("c", 5, "intelligent", 90.0, 10.0, obj="spoon"),  # x9
            home_row("c", 5, "uninformed", 100.0, 10.0, obj="spoon", found=0,
                     reason="object never in view")]
    # intelligent: found 2 of 3, time / oracle 2, 4, 9 -> median 4; mean times
    # (100 + 400 + 90) / 3 over (300 + 500 + 100) / 3 = 590 / 900
    line = homes.homes_summary_line(rows)
    assert line.startswith("homes=3 episodes=6 found_rate=0.667 time_to_oracle_median=4.00 "
                           "time_ratio=0.656 ")
    assert "found_rate_uninformed=0.667 time_to_oracle_median_uninformed=6.00" in line
    by_rooms = homes.breakdown_table(rows, "rooms", "rooms")
    assert "| 5 | intelligent | 2 | 2 | 50 % | 6.5 | 245.0 |" in by_rooms
    assert "| 3 | uninformed | 1 | 1 | 100 % | 6.0 | 300.0 |" in by_rooms
    reasons = failures.reason_table(rows)
    assert "| time limit | 1 | 0 |" in reasons
    assert "| object never in view | 0 | 1 |" in reasons
    paths = homes.plot_home_figures(rows, tmp_path)
    assert paths[0].stat().st_size > 5000


def test_benchmark_refuses_a_directory_without_homes(tmp_path, capsys):
    assert main(["--homes", str(_empty(tmp_path)), "--out", str(tmp_path / "o")]) == 2
    assert "holds no r2v_*.yaml world" in capsys.readouterr().err


def test_summary_made_again_from_the_csv(tmp_path, capsys):
    from active_object_search.evaluation import summary
    rows = [home_row("a", 3, "intelligent", 100.0, 50.0),
            home_row("a", 3, "uninformed", 300.0, 50.0, found=0, reason="time limit")]
    for r in rows:
        r.update(world="w", start="1", run=0, seed=0)
    summary.write_csv(rows, tmp_path / "episodes.csv")
    back = summary.read_csv(tmp_path / "episodes.csv")
    assert back[1]["found"] == 0 and back[0]["time_to_oracle"] == pytest.approx(2.0)
    assert math.isnan(back[0]["position_error_m"])          # an empty cell
    assert main(["--summarize", "--out", str(tmp_path)]) == 0
    last = capsys.readouterr().out.strip().splitlines()[-1]
    assert last.startswith("homes=1 episodes=2 found_rate=1.000 time_to_oracle_median=2.00 "
                           "time_ratio=0.333 ")
    assert (tmp_path / "summary.md").read_text().count("| time limit | 0 | 1 |") == 1
    assert main(["--summarize", "--out", str(tmp_path / "none")]) == 2


def test_summarize_analyses_the_trajectories_again(tmp_path, capsys):
    # a row of an older benchmark: no in-view time, no reason, no task times
    from active_object_search.evaluation import summary
    path = tmp_path / "r2v_one.yaml"
    path.write_text(yaml.safe_dump(dict(two_rooms(), name="r2v_one")))
    r = home_row("r2v_one", 2, "intelligent", 30.0, 1.5, found=0)
    r.update(world=str(path), start="1", run=0, seed=0, outcome="not_found", reason="")
    summary.write_csv([r], tmp_path / "episodes.csv")
    ep = tmp_path / "episodes" / "r2v_one_s1_intelligent_r0"
    ep.mkdir(parents=True)
    log = TrajectoryLog()
    for t, x, task in [(0.0, 1.0, "EXPLORE"), (0.5, 1.25, "EXPLORE"), (1.0, 1.5, "SEARCH"),
                       (3.0, 1.5, "SEARCH")]:
        log.append(t, x, 2.0, task, 0.0)
    log.write_csv(ep / "trajectory.csv")
    assert main(["--summarize", "--out", str(tmp_path)]) == 0
    text = (tmp_path / "summary.md").read_text()
    # in view from x = 1.5 on (1.0 s), never detected: "seen but not detected"
    assert "| seen but not detected | 1 |" in text
    # EXPLORE 0-1 s, SEARCH 1-3 s
    assert "| intelligent | 1 | 1.0 | 0.0 | 0.0 | 2.0 | 0.0 |" in text
