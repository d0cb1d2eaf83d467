"""Fault scenarios: the YAML schema, its validation and the fault kinds (docs/reliability.md).

A scenario file is a mapping with an optional ``name`` and ``description`` and a list
``faults``; each entry is one timed fault::

    name: nan_scan
    faults:
      - kind: nan_burst        # what happens (FAULT_KINDS)
        topic: scan            # where (TOPICS; kinds that act on one topic only)
        start: 20.0            # [s] sim time on the simulator's /clock (starts at 1.0 s)
        duration: 5.0          # [s] the window [start, start + duration)
        first: 100             # kind-specific parameters
        last: 199

Two sorts of kinds: *message* kinds, which the ``fault_injector`` node applies to the
messages it relays from the simulator to the stack, and *driver* kinds (a node killed, a
``move_base`` goal that never succeeds, the search preempted and re-sent, an unknown
class requested), which only the benchmark driver can execute; they are validated here
and the node announces them on its events topic without acting on them.

Every error is a :class:`FaultScenarioError` whose message names the source, the field
(``faults[2].first``) and what was expected, as the world loader's do. ROS-free.
"""
from __future__ import annotations

import dataclasses
import math
import os
import re
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple

import yaml


class FaultScenarioError(ValueError):
    """A scenario file that does not follow the schema; the message names the field."""


@dataclasses.dataclass(frozen=True)
class Topic:
    """A topic the injector relays: the name the stack subscribes to, its type and
    what the message carries (``payload``: scan ranges, cloud or image bytes)."""
    alias: str
    name: str
    type: str
    payload: str   # "scan", "cloud", "image" or ""


#: The relayed topics (alias -> Topic). The simulator publishes them under the input
#: prefix (``/sim_raw/scan``), the injector on the name here.
TOPICS: Dict[str, Topic] = {t.alias: t for t in (
    Topic("scan", "/scan", "sensor_msgs/LaserScan", "scan"),
    Topic("main_cloud", "/main_camera/depth_registered/points", "sensor_msgs/PointCloud2",
          "cloud"),
    Topic("main_image", "/main_camera/rgb/image_raw", "sensor_msgs/Image", "image"),
    Topic("main_info", "/main_camera/rgb/camera_info", "sensor_msgs/CameraInfo", ""),
    Topic("door_cloud", "/door_camera/depth/points", "sensor_msgs/PointCloud2", "cloud"),
    Topic("door_info", "/door_camera/depth/camera_info", "sensor_msgs/CameraInfo", ""),
    Topic("odom", "/odom", "nav_msgs/Odometry", ""),
    Topic("tf", "/tf", "tf2_msgs/TFMessage", ""),
    Topic("clock", "/clock", "rosgraph_msgs/Clock", ""),
    # the simulator's true pose: no robot input, but the sim vision backend matches it to
    # each image by stamp, so it goes through the same clock (a clock_jump left it 30 s
    # ahead of the images and the detector dropped every frame: fault_benchmark 80aab7c)
    Topic("ground_truth", "/sim/robot_pose", "geometry_msgs/PoseStamped", ""),
)}

_BY_NAME = {t.name.lstrip("/"): t.alias for t in TOPICS.values()}

_ALL = tuple(a for a in TOPICS if a != "clock")
_PAYLOAD = ("scan", "main_cloud", "door_cloud", "main_image")
_CLOUDS_SCAN = ("scan", "main_cloud", "door_cloud")


@dataclasses.dataclass(frozen=True)
class Kind:
    """A fault kind: ``topics`` it may name (empty: it takes no topic), whether its
    window has a ``duration`` ("required", "optional" = until the end when absent, or
    "none" = an instant), its parameters (name -> default; ``REQUIRED`` when it has
    none) and whether the node executes it (``driver`` False) or the benchmark driver."""
    name: str
    topics: Tuple[str, ...]
    duration: str
    params: Dict[str, Any]
    driver: bool = False
    doc: str = ""


REQUIRED = object()

#: Every fault kind (name -> Kind); docs/reliability.md describes each.
FAULT_KINDS: Dict[str, Kind] = {k.name: k for k in (
    Kind("nan_burst", _CLOUDS_SCAN, "required",
         {"value": "nan", "first": 0, "last": None, "fields": ["x", "y", "z"],
          "every": 1},
         doc="beams (scan) or points (cloud) first..last (inclusive) set to NaN, inf "
             "or -inf"),
    Kind("empty", _PAYLOAD, "required", {"every": 1},
         doc="no beams / no points / no pixels (sizes 0, the rest of the message kept)"),
    Kind("truncate", _PAYLOAD, "required", {"fraction": None, "count": None, "every": 1},
         doc="the payload cut off (ranges to count beams, data to count bytes), sizes "
             "and angles kept, so they no longer fit"),
    Kind("wrong_size", _PAYLOAD, "required", {"delta": REQUIRED, "fill": 1.0, "every": 1},
         doc="scan: delta beams added (fill) or removed, angles kept; cloud / image: "
             "width declared delta larger, data kept"),
    Kind("silence", _ALL + ("clock",), "required", {"child_frames": None},
         doc="every message in the window dropped (tf: only child_frames when given)"),
    Kind("duplicate", _ALL, "required", {"copies": 1, "every": 1},
         doc="each message published 1 + copies times"),
    Kind("reorder", _ALL, "required", {"group": 2},
         doc="messages delivered in groups of `group`, each group reversed"),
    Kind("delay", _ALL, "required", {"delay": REQUIRED, "child_frames": None},
         doc="messages held for `delay` s of sim time (tf: only child_frames when "
             "given), order kept"),
    Kind("odom_jump", (), "optional", {"dx": 0.0, "dy": 0.0, "dyaw_deg": 0.0},
         doc="/odom and tf odom -> base_footprint jump by (dx, dy, dyaw) composed on "
             "the left, from start to the end of the window (absent: the run)"),
    Kind("clock_jump", (), "none", {"back": REQUIRED},
         doc="at start /clock and every relayed stamp go back by `back` s and run on "
             "from there (a looped bag)"),
    Kind("kill_node", (), "none", {"node": REQUIRED}, driver=True,
         doc="SIGKILL the node at start (roslaunch respawns it)"),
    Kind("goal_never_succeeds", (), "required", {}, driver=True,
         doc="move_base goals sent in the window never succeed"),
    Kind("preempt_search", (), "none", {"resend_after": 1.0}, driver=True,
         doc="the running search cancelled at start, the same search re-sent "
             "resend_after s later"),
    Kind("unknown_class", (), "none", {"object_class": REQUIRED}, driver=True,
         doc="a search for a class not in the vocabulary sent at start"),
)}

NONFINITE_VALUES = {"nan": math.nan, "inf": math.inf, "-inf": -math.inf}
COMMON_FIELDS = ("kind", "topic", "start", "duration")
_GRAPH_NAME = re.compile(r"^/?[A-Za-z][A-Za-z0-9_]*(/[A-Za-z][A-Za-z0-9_]*)*$")
_FIELD_NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")


@dataclasses.dataclass(frozen=True)
class Fault:
    """One validated scenario entry; ``params`` holds every parameter of its kind
    (defaults filled in); ``end`` is ``inf`` for a window until the end of the run and
    ``start`` for an instant."""
    index: int
    kind: str
    topic: Optional[str]
    start: float
    duration: Optional[float]
    params: Dict[str, Any]

    @property
    def end(self) -> float:
        if self.duration is None:
            return self.start if FAULT_KINDS[self.kind].duration == "none" else math.inf
        return self.start + self.duration

    @property
    def driver(self) -> bool:
        return FAULT_KINDS[self.kind].driver

    def active(self, t: float) -> bool:
        """Whether sim time ``t`` lies in the window [start, end)."""
        return self.start <= t < self.end

    @property
    def label(self) -> str:
        """``faults[i] kind topic``, the key of its count on /diagnostics."""
        return "faults[%d] %s%s" % (self.index, self.kind,
                                    " " + self.topic if self.topic else "")


@dataclasses.dataclass(frozen=True)
class Scenario:
    name: str
    description: str
    source: str
    faults: Tuple[Fault, ...]

    @property
    def message_faults(self) -> Tuple[Fault, ...]:
        return tuple(f for f in self.faults if not f.driver)

    @property
    def driver_actions(self) -> Tuple[Fault, ...]:
        return tuple(f for f in self.faults if f.driver)


class _Reader:
    """Field access with errors that name the field (as the world loader's)."""

    def __init__(self, source: str):
        self.source = source

    def fail(self, path: str, problem: str) -> FaultScenarioError:
        return FaultScenarioError("%s: %s: %s" % (self.source, path, problem))

    def mapping(self, value: Any, path: str) -> Mapping[Any, Any]:
        if not isinstance(value, Mapping):
            raise self.fail(path, "expected a mapping, got %s" % type(value).__name__)
        return value

    def check_keys(self, value: Mapping[Any, Any], path: str, required: Sequence[str],
                   optional: Sequence[str]) -> None:
        missing = [k for k in required if k not in value]
        if missing:
            raise self.fail(path, "missing field(s) %s" % ", ".join(missing))
        unknown = sorted(set(value) - set(required) - set(optional), key=repr)
        if unknown:
            raise self.fail(path, "unknown field(s) %s; known: %s" % (
                ", ".join(map(repr, unknown)), ", ".join(list(required) + list(optional))))

    def number(self, value: Any, path: str, lo: Optional[float] = None,
               positive: bool = False, hi: Optional[float] = None) -> float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise self.fail(path, "expected a number, got %r" % (value,))
        try:
            v = float(value)
        except OverflowError:
            v = math.inf
        if not math.isfinite(v):
            raise self.fail(path, "expected a finite number, got %r" % (value,))
        if positive and v <= 0.0:
            raise self.fail(path, "expected a number > 0, got %r" % (value,))
        if lo is not None and v < lo:
            raise self.fail(path, "expected a number >= %g, got %r" % (lo, value))
        if hi is not None and v > hi:
            raise self.fail(path, "expected a number <= %g, got %r" % (hi, value))
        return v

    def integer(self, value: Any, path: str, lo: Optional[int] = None,
                nonzero: bool = False) -> int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise self.fail(path, "expected an integer, got %r" % (value,))
        if lo is not None and value < lo:
            raise self.fail(path, "expected an integer >= %d, got %r" % (lo, value))
        if nonzero and value == 0:
            raise self.fail(path, "expected a non-zero integer, got 0")
        return int(value)

    def string(self, value: Any, path: str) -> str:
        if isinstance(value, bool) or not isinstance(value, str):
            raise self.fail(path, "expected a string, got %r" % (value,))
        text = value.strip()
        if not text:
            raise self.fail(path, "expected a non-empty string")
        try:
            text.encode("utf-8")
        except UnicodeEncodeError:
            raise self.fail(path, "expected text, got %r (not encodable as UTF-8)"
                            % (value,)) from None
        return text

    def names(self, value: Any, path: str, pattern: "re.Pattern[str]") -> List[str]:
        if not isinstance(value, list) or not value:
            raise self.fail(path, "expected a non-empty list of names, got %r" % (value,))
        out = []
        for i, v in enumerate(value):
            name = self.string(v, "%s[%d]" % (path, i))
            if not pattern.match(name):
                raise self.fail("%s[%d]" % (path, i), "not a valid name: %r" % (name,))
            out.append(name)
        return out


def _topic(r: _Reader, value: Any, path: str, allowed: Sequence[str]) -> str:
    text = r.string(value, path)
    alias = text if text in TOPICS else _BY_NAME.get(text.lstrip("/"))
    if alias is None:
        raise r.fail(path, "unknown topic %r; known: %s (or their names: %s)" % (
            text, ", ".join(TOPICS), ", ".join(TOPICS[a].name for a in TOPICS)))
    if alias not in allowed:
        raise r.fail(path, "this kind does not apply to %s; it applies to: %s"
                     % (alias, ", ".join(allowed)))
    return alias


def _params(r: _Reader, kind: Kind, e: Mapping[Any, Any], path: str,
            topic: Optional[str], start: float) -> Dict[str, Any]:
    """The kind's parameters from entry ``e`` (defaults filled in), each checked."""
    p: Dict[str, Any] = {}
    for key, default in kind.params.items():
        if key in e:
            p[key] = e[key]
        elif default is REQUIRED:
            raise r.fail(path, "missing field(s) %s (kind %s)" % (key, kind.name))
        else:
            p[key] = default
    f = lambda key: "%s.%s" % (path, key)   # noqa: E731
    if "every" in p:
        p["every"] = r.integer(p["every"], f("every"), lo=1)
    k = kind.name
    if k == "nan_burst":
        value = p["value"]
        if isinstance(value, float) and not math.isfinite(value):   # YAML .nan / .inf
            value = "nan" if math.isnan(value) else ("inf" if value > 0 else "-inf")
        if value not in NONFINITE_VALUES:
            raise r.fail(f("value"), "expected nan, inf or -inf, got %r" % (p["value"],))
        p["value"] = value
        p["first"] = r.integer(p["first"], f("first"), lo=0)
        if p["last"] is not None:
            p["last"] = r.integer(p["last"], f("last"), lo=0)
            if p["last"] < p["first"]:
                raise r.fail(f("last"), "expected an index >= first (%d), got %d"
                             % (p["first"], p["last"]))
        if "fields" in e and topic == "scan":
            raise r.fail(f("fields"), "a scan has no fields (only clouds do)")
        p["fields"] = r.names(p["fields"], f("fields"), _FIELD_NAME)
    elif k == "truncate":
        if (p["fraction"] is None) == (p["count"] is None):
            raise r.fail(path, "give exactly one of fraction, count (kind truncate)")
        if p["fraction"] is not None:
            p["fraction"] = r.number(p["fraction"], f("fraction"), lo=0.0, hi=1.0)
            if p["fraction"] >= 1.0:
                raise r.fail(f("fraction"), "expected a number < 1 (1 keeps everything),"
                             " got %r" % (e["fraction"],))
        else:
            p["count"] = r.integer(p["count"], f("count"), lo=0)
    elif k == "wrong_size":
        p["delta"] = r.integer(p["delta"], f("delta"), nonzero=True)
        if "fill" in e and topic != "scan":
            raise r.fail(f("fill"), "only a scan takes fill (the added beams' range)")
        p["fill"] = r.number(p["fill"], f("fill"))
    elif k in ("silence", "delay"):
        if p["child_frames"] is not None:
            if topic != "tf":
                raise r.fail(f("child_frames"), "only topic tf takes child_frames")
            p["child_frames"] = r.names(p["child_frames"], f("child_frames"),
                                        _GRAPH_NAME)
            p["child_frames"] = [n.lstrip("/") for n in p["child_frames"]]
        if k == "delay":
            p["delay"] = r.number(p["delay"], f("delay"), positive=True)
    elif k == "duplicate":
        p["copies"] = r.integer(p["copies"], f("copies"), lo=1)
    elif k == "reorder":
        p["group"] = r.integer(p["group"], f("group"), lo=2)
    elif k == "odom_jump":
        p["dx"] = r.number(p["dx"], f("dx"), lo=-100.0, hi=100.0)
        p["dy"] = r.number(p["dy"], f("dy"), lo=-100.0, hi=100.0)
        p["dyaw_deg"] = r.number(p["dyaw_deg"], f("dyaw_deg"), lo=-360.0, hi=360.0)
        if p["dx"] == 0.0 and p["dy"] == 0.0 and p["dyaw_deg"] == 0.0:
            raise r.fail(path, "a jump needs a non-zero dx, dy or dyaw_deg")
    elif k == "clock_jump":
        p["back"] = r.number(p["back"], f("back"), positive=True)
        if p["back"] >= start:
            raise r.fail(f("back"), "expected a number < start (%g): the clock would go "
                         "to %g s, and ROS time cannot be 0 or negative"
                         % (start, start - p["back"]))
    elif k == "kill_node":
        name = r.string(p["node"], f("node"))
        if not _GRAPH_NAME.match(name):
            raise r.fail(f("node"), "not a valid ROS node name: %r" % (name,))
        p["node"] = name
    elif k == "preempt_search":
        p["resend_after"] = r.number(p["resend_after"], f("resend_after"), lo=0.0)
    elif k == "unknown_class":
        name = r.string(p["object_class"], f("object_class"))
        from active_object_search.core import vocab
        try:
            vocab.objects().lookup(name)
        except vocab.UnknownNameError:
            pass
        else:
            raise r.fail(f("object_class"), "%r is a known class; this fault needs one "
                         "the vocabulary does not have" % (name,))
        p["object_class"] = name
    return p


def scenario_from_dict(data: Any, source: str = "<scenario>") -> Scenario:
    """Build and validate a :class:`Scenario` from the parsed YAML of a scenario file."""
    r = _Reader(source)
    top = r.mapping(data, "scenario")
    r.check_keys(top, "scenario", ["faults"], ["name", "description"])
    default_name = os.path.splitext(os.path.basename(source))[0] or "scenario"
    name = r.string(top["name"], "name") if "name" in top else default_name
    description = (r.string(top["description"], "description")
                   if top.get("description") is not None else "")
    entries = top["faults"]
    if entries is None:
        entries = []
    if not isinstance(entries, list):
        raise r.fail("faults", "expected a list, got %s" % type(entries).__name__)
    faults = []
    for i, entry in enumerate(entries):
        path = "faults[%d]" % i
        e = r.mapping(entry, path)
        if "kind" not in e:
            raise r.fail(path, "missing field(s) kind")
        kname = r.string(e["kind"], path + ".kind")
        if kname not in FAULT_KINDS:
            raise r.fail(path + ".kind", "unknown kind %r; known: %s"
                         % (kname, ", ".join(FAULT_KINDS)))
        kind = FAULT_KINDS[kname]
        required = ["kind", "start"] + (["topic"] if kind.topics else []) + (
            ["duration"] if kind.duration == "required" else [])
        optional = (["duration"] if kind.duration == "optional" else []) + list(kind.params)
        r.check_keys(e, path, required, optional)
        topic = (_topic(r, e["topic"], path + ".topic", kind.topics)
                 if kind.topics else None)
        start = r.number(e["start"], path + ".start", lo=0.0)
        duration = None
        if "duration" in e and e["duration"] is not None:
            duration = r.number(e["duration"], path + ".duration", positive=True)
        elif kind.duration == "required":
            raise r.fail(path + ".duration", "expected a number > 0, got None")
        params = _params(r, kind, e, path, topic, start)
        faults.append(Fault(i, kname, topic, start, duration, params))
    return Scenario(name, description, source, tuple(faults))


def load_scenario(path: str) -> Scenario:
    """Load and validate a scenario file (errors: :class:`FaultScenarioError`)."""
    try:
        with open(path, encoding="utf-8") as handle:
            data = yaml.safe_load(handle)
    except OSError as err:
        raise FaultScenarioError("cannot read scenario file %s: %s" % (path, err)) from err
    except yaml.YAMLError as err:
        raise FaultScenarioError("scenario file %s is not valid YAML: %s"
                                 % (path, err)) from err
    except UnicodeDecodeError as err:
        raise FaultScenarioError("scenario file %s is not UTF-8 text: %s"
                                 % (path, err)) from err
    return scenario_from_dict(data, path)


def describe(scenario: Scenario) -> str:
    """One line per fault: when, what, where and its parameters."""
    lines = ["%s: %d faults (%d message, %d driver)%s" % (
        scenario.name, len(scenario.faults), len(scenario.message_faults),
        len(scenario.driver_actions),
        " - " + scenario.description if scenario.description else "")]
    for f in scenario.faults:
        window = ("at %g s" % f.start if f.end == f.start else
                  "%g s to the end" % f.start if math.isinf(f.end) else
                  "%g-%g s" % (f.start, f.end))
        params = " ".join("%s=%s" % (k, v) for k, v in f.params.items() if v is not None)
        lines.append("  [%d] %s %s%s%s %s" % (f.index, window, f.kind,
                                             " " + f.topic if f.topic else "",
                                             " (driver)" if f.driver else "", params))
    return "\n".join(lines)


def main(argv: Optional[Sequence[str]] = None) -> int:
    """``python -m active_object_search.faults FILE...``: validate scenario
    files, print each one's faults; exit status 1 (the error naming the field) when one
    does not validate."""
    import sys
    files = list(sys.argv[1:] if argv is None else argv)
    if not files:
        print("usage: python -m active_object_search.faults FILE...",
              file=sys.stderr)
        return 2
    status = 0
    for path in files:
        try:
            print(describe(load_scenario(path)))
        except FaultScenarioError as err:
            print("error: %s" % err, file=sys.stderr)
            status = 1
    return status
