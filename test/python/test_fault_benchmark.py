"""fault_benchmark's ROS-free parts (issue 17 item 3): the launch log read for deaths,
restarts and tracebacks, the crash count, the map judgement before and after a fault,
the restore check of a respawned mapping node, the scenarios moved to --fault-at (and
still valid), the job list, the per-scenario table and the last line, on hand-made input
with the values worked out by hand."""
import math
from types import SimpleNamespace

import pytest
import yaml

from active_object_search.evaluation import fault_benchmark as fb
from active_object_search.evaluation import reliability as rel
from active_object_search.faults.scenario import load_scenario, scenario_from_dict

# lines as roslaunch 1.16 writes them (pmon.py, nodeprocess.py)
LOG = """\
process[mapping_node-8]: started with pid [27201]
[INFO] [1797.1, 1.0]: mapping_node: first scan processed
\x1b[31m[mapping_node-8] process has died [pid 27201, exit code -9, cmd bin/mapping_node __name:=mapping_node].
log file: log/mapping_node-8*.log
[mapping_node-8] restarting process
\x1b[1mprocess[mapping_node-8]: started with pid [27300]
[INFO] [1797.5, 33.0]: mapping: saved map run/map loaded: 2 rooms, current room 1
[vision-7] process has finished cleanly
[ERROR] [1797.9, 40.0]: bad callback: <bound method X.cb>
Traceback (most recent call last):
  File "x.py", line 1, in cb
[move_base-3] process has died [pid 27195, exit code 1, cmd bin/move_base_server].
"""


def test_launch_log_events():
    events, tracebacks = rel.launch_log_events(LOG)
    assert [(e.kind, e.node, e.exit_code, e.line) for e in events] == [
        ("died", "mapping_node", -9, 2), ("restarted", "mapping_node", None, 4),
        ("died", "vision", 0, 7), ("died", "move_base", 1, 11)]
    assert tracebacks == [9]
    events, _ = rel.launch_log_events(
        "=====REQUIRED process [simulator-2] has died!\nprocess has died [pid 5, exit code 1")
    assert [(e.node, e.exit_code) for e in events] == [("simulator", None)]


def test_crash_count_spares_the_injected_kill_only():
    events, tracebacks = rel.launch_log_events(LOG)
    n, reasons = rel.count_crashes(events, tracebacks, {"mapping_node": 1})
    # vision (exit 0 mid-search is a death too), move_base, the traceback
    assert n == 3
    assert reasons[0].startswith("vision died (exit code 0")
    assert reasons[1].startswith("move_base died (exit code 1")
    assert reasons[2] == "1 traceback(s) in the launch log (first at line 10)"
    # without the kill the mapping node's death counts; a missing node and a launch
    # that ended count one each
    n, reasons = rel.count_crashes(events, [], {}, missing=["/low_level_planner"],
                                   launch_ended=True)
    assert n == 5 and "/low_level_planner not running at the end" in reasons
    assert reasons[-1] == "the launch ended during the search"
    assert rel.count_crashes([], [], {}) == (0, [])
    assert rel.base_name("/ns/mapping_node") == "mapping_node"


def test_restores_after_each_restart():
    events, _ = rel.launch_log_events(LOG)
    restarts = [e.line for e in events if e.kind == "restarted"]
    assert rel.restores_after(LOG, restarts) == [True]
    fresh = LOG.replace("mapping: saved map run/map loaded: 2 rooms",
                        "mapping_node: no saved map in run/map yet: a new map")
    assert rel.restores_after(fresh, restarts) == [False]
    refused = LOG.replace("mapping: saved map run/map loaded: 2 rooms, current room 1",
                          "mapping: saved map refused, starting a new map: truncated")
    assert rel.restores_after(refused, restarts) == [False]
    # two restarts, the map loaded after the first only
    two = LOG + "[mapping_node-8] restarting process\n"
    events, _ = rel.launch_log_events(two)
    assert rel.restores_after(two, [e.line for e in events if e.kind == "restarted"]) \
        == [True, False]


def room(visited, explored, t):
    return SimpleNamespace(visited=visited, explored=explored, search_time=t)


def test_map_summary_and_shrinking():
    s = rel.summarize_map(40.0, [room(True, True, 100.0), room(True, False, 50.0),
                                 room(False, False, 900.0), room(True, False, math.nan)],
                          [1, 2])
    # visited rooms' T_r: 100 + 50 (NaN counts 0); the unvisited room's optimistic T_r not
    assert (s.rooms, s.doorways, s.visited, s.explored, s.area) == (4, 2, 3, 1, 150.0)
    same = rel.MapSummary(50.0, 4, 2, 3, 1, 136.0)       # 136 >= 0.9 * 150 = 135
    assert rel.map_shrank(s, same) == []
    less = rel.MapSummary(50.0, 3, 1, 1, 1, 134.0)
    assert rel.map_shrank(s, less) == ["rooms 4 -> 3", "doorways 2 -> 1", "visited 3 -> 1",
                                       "mapped extent (sum of T_r) 150.0 -> 134.0 s"]
    # a doorway found between the answers cuts the room's region at it: no loss
    # (empty_cloud at 80aab7c: one room of 330 s before, two rooms and 170.5 s after)
    one = rel.MapSummary(29.8, 1, 0, 1, 0, 330.0)
    cut = rel.MapSummary(39.6, 2, 1, 1, 0, 170.5)
    assert rel.map_shrank(one, cut) == []
    assert rel.map_shrank(one, rel.MapSummary(39.6, 1, 0, 1, 0, 170.5)) == [
        "mapped extent (sum of T_r) 330.0 -> 170.5 s"]


def test_judge_map_over_fault_windows():
    samples = [rel.MapSummary(t, 2, 1, 1, 0, a) for t, a in
               ((10.0, 50.0), (20.0, 80.0), (31.0, 90.0), (44.0, 20.0), (50.0, 100.0))]
    # a message fault 30..40 s (+2 s settle): 20 s (80) against 44 s (20): lost
    before, after, losses = rel.judge_map(samples, [(30.0, 42.0)])
    assert (before.time, after.time) == (20.0, 44.0)
    assert losses == ["mapped extent (sum of T_r) 80.0 -> 20.0 s"]
    # a window without an answer after it gives no judgement
    assert rel.judge_map(samples, [(30.0, 60.0)]) == (None, None, [])


def test_fault_windows_of_a_kill_reach_back_one_autosave():
    sc = scenario_from_dict({"faults": [
        {"kind": "kill_node", "start": 30.0, "node": "/mapping_node"},
        {"kind": "nan_burst", "topic": "scan", "start": 30.0, "duration": 5.0},
        {"kind": "preempt_search", "start": 30.0},
        {"kind": "odom_jump", "start": 30.0, "dx": 0.1}]}, "s.yaml")
    # killed at 30.5, back at 34.0; autosave 10 s, settle 2 s
    assert rel.fault_windows(sc, {0: 30.5}, {0: 34.0}, 10.0) == [
        (18.5, 36.0), (30.0, 37.0), (30.0, 32.0)]
    # a kill without a restart has no window (it is a loss and a crash elsewhere)
    assert rel.fault_windows(sc, {0: 30.5}, {}, 10.0)[0] == (30.0, 37.0)


def test_shift_scenario_moves_every_start_by_one_offset():
    data = {"faults": [{"kind": "silence", "topic": "scan", "start": 60.0, "duration": 5.0},
                       {"kind": "kill_node", "start": 120.0, "node": "/a"}]}
    moved = rel.shift_scenario(data, 30.0)
    assert [f["start"] for f in moved["faults"]] == [30.0, 90.0]
    assert data["faults"][0]["start"] == 60.0          # the input unchanged
    # a clock jump back 30 s cannot start before 31 s (ROS time must stay > 0)
    jump = {"faults": [{"kind": "clock_jump", "start": 60.0, "back": 30.0}]}
    assert rel.shift_scenario(jump, 20.0)["faults"][0]["start"] == 31.0
    assert rel.shift_scenario({"faults": []}, 20.0) == {"faults": []}


def test_every_shipped_scenario_moved_still_validates(tmp_path):
    available = fb.shipped_scenarios()
    assert len(available) >= 12
    files = fb.write_scenarios(list(available), available, tmp_path, 30.0)
    assert list(files)[0] == fb.BASELINE
    assert load_scenario(str(files[fb.BASELINE])).faults == ()
    for name in available:
        sc = load_scenario(str(files[name]))
        starts = [f.start for f in sc.faults]
        assert min(starts) == (31.0 if name == "clock_jump" else 30.0), name
        assert sc.name == name
    kill = yaml.safe_load(files["kill_mapping"].read_text())
    assert kill["faults"][0] == {"kind": "kill_node", "start": 30.0, "node": "/mapping_node"}


def test_pick_scenarios_and_jobs(tmp_path):
    available = fb.shipped_scenarios()
    assert fb.pick_scenarios(None, available) == list(available)
    assert fb.pick_scenarios("nan_scan, kill_mapping.yaml,baseline,nan_scan",
                             available) == ["nan_scan", "kill_mapping"]
    with pytest.raises(ValueError, match="no scenario 'nope'"):
        fb.pick_scenarios("nope", available)
    files = fb.write_scenarios(["nan_scan"], available, tmp_path, 30.0)
    jobs = fb.fault_jobs(files, 2, "home", "2", "remote", "3", 5, 600.0, 420.0, 0.0,
                         10.0, "all_rooms")
    assert [j["name"] for j in jobs] == ["baseline_r0", "baseline_r1", "nan_scan_r0",
                                         "nan_scan_r1"]
    assert [j["seed"] for j in jobs] == [5, 6, 5, 6]
    assert jobs[2]["faults"] == str(files["nan_scan"].resolve())
    assert jobs[2]["autosave_period"] == 10.0 and jobs[2]["until"] == "all_rooms"


def row(scenario, completed=1, crashes=0, map_loss=0, task_s=100.0):
    return {"scenario": scenario, "completed": completed, "crashes": crashes,
            "map_loss": map_loss, "task_s": task_s, "found": 0, "outcome": "x"}


def test_table_and_line_by_hand():
    rows = [row("baseline", task_s=100.0), row("baseline", task_s=120.0),
            row("nan_scan", task_s=121.0), row("nan_scan", task_s=99.0),
            row("kill", task_s=165.0), row("kill", completed=0, crashes=1, map_loss=1,
                                           task_s=math.nan),
            row("odd", task_s=88.0)]
    table = {t["scenario"]: t for t in rel.scenario_table(rows)}
    # baseline median 110; nan_scan median 110 -> 1.0; kill 165 (NaN left out) -> 1.5;
    # odd 88 -> 0.8; overhead median of (1.0, 1.5, 0.8) = 1.0
    assert table["baseline"]["overhead"] == pytest.approx(1.0)
    assert table["nan_scan"]["overhead"] == pytest.approx(1.0)
    assert table["kill"]["overhead"] == pytest.approx(1.5)
    assert table["odd"]["overhead"] == pytest.approx(0.8)
    assert (table["kill"]["completed"], table["kill"]["crashes"],
            table["kill"]["map_loss"]) == (1, 1, 1)
    assert rel.summary_line(rows) == ("scenarios=3 runs=5 completed=4 crashes=1 "
                                      "map_loss=1 overhead_median=1.00")
    md = rel.markdown_table(rows)
    assert md.splitlines()[2].startswith("| baseline | 2 | 2 | 0 | 0 | 0 | 110.0 | 1.00 |")
    # no baseline: no overhead
    assert rel.summary_line(rows[2:]).endswith("overhead_median=nan")


def test_csv(tmp_path):
    r = dict(row("kill"), run=0, crash_reasons=["a died"], map_before={"rooms": 2})
    fb.write_csv([r], tmp_path / "e.csv")
    text = (tmp_path / "e.csv").read_text().splitlines()
    assert text[0].startswith("scenario,run,seed,completed")
    assert '"[""a died""]"' in text[1] and '"{""rooms"": 2}"' in text[1]


def test_cli_usage_errors(capsys, tmp_path):
    assert fb.main(["--runs", "0", "--out", str(tmp_path)]) == 2
    assert "--runs must be >= 1" in capsys.readouterr().err
    assert fb.main(["--scenarios", "nope", "--out", str(tmp_path)]) == 2
    assert "no scenario 'nope'" in capsys.readouterr().err
    assert fb.main(["--setting", "99", "--out", str(tmp_path)]) == 2
    assert "no setting '99'" in capsys.readouterr().err


def test_completed_needs_the_object_or_every_room_of_the_world():
    # tf_drop of the --runs 1 run: SUCCEEDED "all 1 rooms searched", 1 of 3 rooms entered
    assert rel.completed(True, False, False, 1, 3, True, None) is False
    assert rel.completed(True, False, False, 3, 3, True, None) is True     # all entered
    assert rel.completed(True, False, True, 1, 3, True, None) is True      # found
    assert rel.completed(False, True, False, 3, 3, True, None) is True     # all_rooms stop
    assert rel.completed(False, False, True, 1, 3, True, None) is False    # not SUCCEEDED
    assert rel.completed(True, False, True, 1, 3, False, None) is False    # a fault missed
    assert rel.completed(True, False, True, 1, 3, True, False) is False    # unknown class
