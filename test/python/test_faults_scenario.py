"""Fault scenario schema and validation (faults/scenario.py): the shipped scenarios load,
every kind validates, and each error names its field."""
import glob
import math
import os

import pytest

from active_object_search.faults.scenario import (FAULT_KINDS, FaultScenarioError,
                                                  load_scenario, scenario_from_dict)

ROOT = os.path.join(os.path.dirname(__file__), "..", "..")
SHIPPED = sorted(glob.glob(os.path.join(ROOT, "config", "faults", "*.yaml")))


def one(**entry):
    return scenario_from_dict({"faults": [entry]}, "s.yaml").faults[0]


def error(data):
    with pytest.raises(FaultScenarioError) as err:
        scenario_from_dict(data, "s.yaml")
    return str(err.value)


def error_of(**entry):
    return error({"faults": [entry]})


def test_shipped_scenarios_load_and_cover_every_kind():
    assert len(SHIPPED) >= 12
    kinds = set()
    for path in SHIPPED:
        s = load_scenario(path)
        assert s.name == os.path.splitext(os.path.basename(path))[0]
        assert s.description
        assert s.faults
        kinds.update(f.kind for f in s.faults)
    assert kinds == set(FAULT_KINDS)


def test_defaults_filled_and_window():
    f = one(kind="nan_burst", topic="/scan", start=20.0, duration=5.0, first=3, last=5)
    assert f.topic == "scan"                 # a topic name is accepted for its alias
    assert f.params == {"value": "nan", "first": 3, "last": 5,
                        "fields": ["x", "y", "z"], "every": 1}
    assert (f.start, f.end) == (20.0, 25.0)
    assert f.active(20.0) and f.active(24.999) and not f.active(25.0)
    assert not f.active(19.999)
    assert f.label == "faults[0] nan_burst scan"
    assert not f.driver


def test_yaml_nan_and_inf_values_are_accepted():
    assert one(kind="nan_burst", topic="scan", start=1, duration=1,
               value=math.inf).params["value"] == "inf"
    assert one(kind="nan_burst", topic="scan", start=1, duration=1,
               value=-math.inf).params["value"] == "-inf"
    assert one(kind="nan_burst", topic="scan", start=1, duration=1,
               value=math.nan).params["value"] == "nan"


def test_odom_jump_without_duration_lasts_to_the_end():
    f = one(kind="odom_jump", start=10, dx=0.5)
    assert f.end == math.inf and f.active(1e9)
    assert f.params == {"dx": 0.5, "dy": 0.0, "dyaw_deg": 0.0}


def test_driver_actions_are_validated_and_marked():
    s = scenario_from_dict({"faults": [
        {"kind": "kill_node", "start": 30, "node": "/mapping_node"},
        {"kind": "goal_never_succeeds", "start": 40, "duration": 10},
        {"kind": "preempt_search", "start": 50},
        {"kind": "unknown_class", "start": 5, "object_class": "spork"},
        {"kind": "silence", "topic": "scan", "start": 1, "duration": 1}]}, "s.yaml")
    assert [f.kind for f in s.driver_actions] == ["kill_node", "goal_never_succeeds",
                                                  "preempt_search", "unknown_class"]
    assert [f.kind for f in s.message_faults] == ["silence"]
    assert s.faults[2].params == {"resend_after": 1.0}
    assert s.name == "s"


def test_empty_faults_list_is_a_pass_through():
    assert scenario_from_dict({"faults": []}, "x.yaml").faults == ()
    assert scenario_from_dict({"faults": None}, "x.yaml").faults == ()


@pytest.mark.parametrize("entry, field, words", [
    ({"topic": "scan", "start": 1, "duration": 1}, "faults[0]", "missing field(s) kind"),
    ({"kind": "nan", "topic": "scan", "start": 1, "duration": 1}, "faults[0].kind",
     "unknown kind 'nan'"),
    ({"kind": "nan_burst", "start": 1, "duration": 1}, "faults[0]",
     "missing field(s) topic"),
    ({"kind": "nan_burst", "topic": "lidar", "start": 1, "duration": 1},
     "faults[0].topic", "unknown topic 'lidar'"),
    ({"kind": "nan_burst", "topic": "odom", "start": 1, "duration": 1},
     "faults[0].topic", "does not apply to odom"),
    ({"kind": "nan_burst", "topic": "scan", "start": -1, "duration": 1},
     "faults[0].start", "expected a number >= 0"),
    ({"kind": "nan_burst", "topic": "scan", "start": "ten", "duration": 1},
     "faults[0].start", "expected a number"),
    ({"kind": "nan_burst", "topic": "scan", "start": 1}, "faults[0]",
     "missing field(s) duration"),
    ({"kind": "nan_burst", "topic": "scan", "start": 1, "duration": 0},
     "faults[0].duration", "expected a number > 0"),
    ({"kind": "nan_burst", "topic": "scan", "start": 1, "duration": math.inf},
     "faults[0].duration", "expected a finite number"),
    ({"kind": "nan_burst", "topic": "scan", "start": 1, "duration": 1, "first": 5,
      "last": 3}, "faults[0].last", "expected an index >= first (5)"),
    ({"kind": "nan_burst", "topic": "scan", "start": 1, "duration": 1, "first": 1.5},
     "faults[0].first", "expected an integer"),
    ({"kind": "nan_burst", "topic": "scan", "start": 1, "duration": 1, "value": 3.0},
     "faults[0].value", "expected nan, inf or -inf"),
    ({"kind": "nan_burst", "topic": "scan", "start": 1, "duration": 1,
      "fields": ["x"]}, "faults[0].fields", "a scan has no fields"),
    ({"kind": "nan_burst", "topic": "main_cloud", "start": 1, "duration": 1,
      "fields": ["x", "1z"]}, "faults[0].fields[1]", "not a valid name"),
    ({"kind": "nan_burst", "topic": "scan", "start": 1, "duration": 1, "every": 0},
     "faults[0].every", "expected an integer >= 1"),
    ({"kind": "nan_burst", "topic": "scan", "start": 1, "duration": 1, "lats": 3},
     "faults[0]", "unknown field(s) 'lats'"),
    ({"kind": "truncate", "topic": "scan", "start": 1, "duration": 1}, "faults[0]",
     "exactly one of fraction, count"),
    ({"kind": "truncate", "topic": "scan", "start": 1, "duration": 1, "fraction": 1.0},
     "faults[0].fraction", "expected a number < 1"),
    ({"kind": "wrong_size", "topic": "scan", "start": 1, "duration": 1}, "faults[0]",
     "missing field(s) delta"),
    ({"kind": "wrong_size", "topic": "scan", "start": 1, "duration": 1, "delta": 0},
     "faults[0].delta", "expected a non-zero integer"),
    ({"kind": "wrong_size", "topic": "main_cloud", "start": 1, "duration": 1,
      "delta": 2, "fill": 1.0}, "faults[0].fill", "only a scan takes fill"),
    ({"kind": "silence", "topic": "scan", "start": 1, "duration": 1,
      "child_frames": ["laser"]}, "faults[0].child_frames", "only topic tf"),
    ({"kind": "delay", "topic": "tf", "start": 1, "duration": 1}, "faults[0]",
     "missing field(s) delay"),
    ({"kind": "delay", "topic": "tf", "start": 1, "duration": 1, "delay": -0.5},
     "faults[0].delay", "expected a number > 0"),
    ({"kind": "delay", "topic": "clock", "start": 1, "duration": 1, "delay": 0.5},
     "faults[0].topic", "does not apply to clock"),
    ({"kind": "reorder", "topic": "scan", "start": 1, "duration": 1, "group": 1},
     "faults[0].group", "expected an integer >= 2"),
    ({"kind": "duplicate", "topic": "scan", "start": 1, "duration": 1, "copies": 0},
     "faults[0].copies", "expected an integer >= 1"),
    ({"kind": "odom_jump", "start": 1}, "faults[0]", "non-zero dx, dy or dyaw_deg"),
    ({"kind": "odom_jump", "start": 1, "topic": "odom", "dx": 1}, "faults[0]",
     "unknown field(s) 'topic'"),
    ({"kind": "odom_jump", "start": 1, "dyaw_deg": 400}, "faults[0].dyaw_deg",
     "expected a number <= 360"),
    ({"kind": "clock_jump", "start": 10, "back": 10}, "faults[0].back",
     "expected a number < start (10)"),
    ({"kind": "clock_jump", "start": 10, "duration": 5, "back": 1}, "faults[0]",
     "unknown field(s) 'duration'"),
    ({"kind": "kill_node", "start": 10}, "faults[0]", "missing field(s) node"),
    ({"kind": "kill_node", "start": 10, "node": "mapping node"}, "faults[0].node",
     "not a valid ROS node name"),
    ({"kind": "unknown_class", "start": 10, "object_class": "spoon"},
     "faults[0].object_class", "'spoon' is a known class"),
    ({"kind": "preempt_search", "start": 10, "resend_after": -1},
     "faults[0].resend_after", "expected a number >= 0"),
])
def test_errors_name_the_field(entry, field, words):
    msg = error_of(**entry)
    assert msg.startswith("s.yaml: %s: " % field), msg
    assert words in msg, msg


def test_top_level_errors():
    assert error([1, 2]).startswith("s.yaml: scenario: expected a mapping")
    assert "missing field(s) faults" in error({"name": "x"})
    assert "unknown field(s) 'fault'" in error({"faults": [], "fault": []})
    assert error({"faults": {"kind": "empty"}}).startswith("s.yaml: faults: expected a list")
    assert error({"faults": [3]}).startswith("s.yaml: faults[0]: expected a mapping")
    assert error({"faults": [], "name": ""}).startswith("s.yaml: name: expected a non-empty")
    msg = error({"faults": [{"kind": "empty", "topic": "scan", "start": 1, "duration": 1},
                            {"kind": "empty", "topic": "odom", "start": 1, "duration": 1}]})
    assert msg.startswith("s.yaml: faults[1].topic: "), msg


def test_load_errors(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("faults: [\n")
    with pytest.raises(FaultScenarioError, match="not valid YAML"):
        load_scenario(str(bad))
    bad.write_bytes(b"faults: []\nname: \xff\n")
    with pytest.raises(FaultScenarioError, match="not UTF-8"):
        load_scenario(str(bad))
    with pytest.raises(FaultScenarioError, match="cannot read"):
        load_scenario(str(tmp_path / "missing.yaml"))
    bad.write_text("faults:\n  - kind: silence\n    topic: scan\n    start: 1\n")
    with pytest.raises(FaultScenarioError) as err:
        load_scenario(str(bad))
    assert str(err.value).startswith("%s: faults[0]: missing field(s) duration" % bad)


def test_check_command(tmp_path, capsys):
    from active_object_search.faults.scenario import main
    assert main(SHIPPED) == 0
    out = capsys.readouterr().out
    assert "nan_scan: 1 faults (1 message, 0 driver)" in out
    assert "  [0] 60-70 s nan_burst scan value=nan first=200 last=466" in out
    assert "  [0] at 120 s kill_node (driver) node=/mapping_node" in out
    assert "  [0] 60 s to the end odom_jump dx=0.3 dy=0.1 dyaw_deg=10.0" in out
    bad = tmp_path / "bad.yaml"
    bad.write_text("faults: [{kind: x, start: 1}]\n")
    assert main([str(bad), SHIPPED[0]]) == 1
    cap = capsys.readouterr()
    assert cap.err.startswith("error: %s: faults[0].kind: unknown kind 'x'" % bad)
    assert main([]) == 2


def test_sim_launch_sends_every_relayed_topic_through_the_injector():
    """With a scenario, sim.launch remaps each of the simulator's outputs in TOPICS to
    /sim_raw, where the fault_injector relays it with the scenario's clock: the ground
    truth too (a clock_jump left /sim/robot_pose on the old clock, and the sim detector,
    which matches it to each image by stamp, dropped every frame after the jump)."""
    import xml.etree.ElementTree as ET
    from active_object_search import PACKAGE_ROOT
    from active_object_search.faults.scenario import TOPICS
    root = ET.parse(os.path.join(PACKAGE_ROOT, "launch", "sim.launch")).getroot()
    sim = [n for n in root.iter("node") if n.get("name") == "simulator"][0]
    remaps = {r.get("from"): r.get("to") for r in sim.iter("remap")
              if r.get("if") == "$(eval faults != '')"}
    assert "/sim/robot_pose" in {t.name for t in TOPICS.values()}
    for topic in TOPICS.values():
        assert remaps.get(topic.name) == "/sim_raw" + topic.name, topic.name
