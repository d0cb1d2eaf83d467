"""Fuzz suite (issue 17): names, option mappings and files as users and launch files give
them.

- ``core.vocab``: class and room-type names of any text (the U+FFFD genpy puts for
  non-UTF-8 bytes, lone surrogates from non-UTF-8 command lines, NUL, control, combining,
  right-to-left characters) -> the class, or UnknownNameError whose message can be
  written out as UTF-8; every spelling variant of a valid name (case, spaces,
  underscores, hyphens) -> the same class; any id -> a name or UnknownNameError.
- ``core.params.from_dict`` with every option dataclass of the package: mappings with
  wrong types, NaN, +-inf, huge integers, out-of-range values, unknown and non-string
  keys, and values that are no mapping at all -> an instance whose numbers are in their
  declared ranges, or ParameterError / ValueError (a ``__post_init__`` check) with a
  message.
- ``load_yaml`` / ``options_from`` / ``load_mapping`` on files of random bytes (not
  UTF-8 included), broken YAML, and YAML of adversarial mappings -> ParameterError.
- ``DetectionRanges`` from mappings and files -> ParameterError, or weights in [0, 1].
- ``sim.world``: a valid world with a few fields deleted, added (non-string keys too),
  or replaced by NaN, inf, huge coordinates, wrong types and odd text; the same as
  YAML text with random bytes -> a World whose geometry is finite, or WorldFormatError.

See fuzz_support.py for FUZZ_EXAMPLES / FUZZ_RANDOM.
"""
from __future__ import annotations

import copy
import dataclasses
import importlib
import math
import os
import tempfile

import numpy as np
import pytest
import yaml
from hypothesis import given
from hypothesis import strategies as st

from fuzz_support import assert_clear_error, f64, fuzz, odd_text
from active_object_search.core import vocab
from active_object_search.core.params import ParameterError, from_dict, load_yaml

pytestmark = pytest.mark.filterwarnings("ignore::RuntimeWarning")

_TMP = tempfile.TemporaryDirectory(prefix="fuzz_files_")


def _write(data: bytes, name: str = "f.yaml") -> str:
    path = os.path.join(_TMP.name, name)
    with open(path, "wb") as handle:
        handle.write(data)
    return path


def _encodable(err: BaseException) -> None:
    assert_clear_error(err)
    str(err).encode("utf-8")        # a log line can carry it


# ----------------------------------------------------------------- vocabularies
@fuzz(140)
@given(odd_text(30))
def test_any_name(name):
    objects, rooms = vocab.objects(), vocab.room_types()
    for lookup in (objects.lookup, objects.object_id, rooms.room_id):
        try:
            found = lookup(name)
        except vocab.UnknownNameError as err:
            _encodable(err)
        else:
            assert found is not None


@st.composite
def spellings(draw):
    cls = draw(st.sampled_from(vocab.objects().all_classes))
    name = draw(st.sampled_from([cls.name, cls.darknet_name]))
    words = name.replace("_", " ").split()
    glue = draw(st.lists(st.sampled_from([" ", "_", "-", "  ", " _ "]),
                         min_size=max(len(words) - 1, 0), max_size=max(len(words) - 1, 0)))
    text = words[0] + "".join(g + w for g, w in zip(glue, words[1:]))
    text = "".join(c.upper() if draw(st.booleans()) else c for c in text)
    pad = st.sampled_from(["", " ", "\t", "\n"])
    return cls, draw(pad) + text + draw(pad)


@fuzz(70)
@given(spellings())
def test_name_spellings(case):
    cls, text = case
    assert vocab.objects().lookup(text) == cls


@fuzz(40)
@given(st.integers(-2 ** 70, 2 ** 70) | st.integers(-3, 90))
def test_any_id(number):
    for name in (vocab.objects().name, vocab.room_types().name):
        try:
            assert name(number)
        except vocab.UnknownNameError as err:
            _encodable(err)


# ----------------------------------------------------------------- options
OPTION_MODULES = ("core.options", "perception.scan_filter", "perception.scan_costmap",
                  "perception.vision_postprocess", "perception.door_detection",
                  "perception.gating", "perception.sim_detector", "navigation.navigator",
                  "navigation.costmap", "navigation.planner", "navigation.controller",
                  "navigation.recovery", "sim.options", "sim.importer.options",
                  "kb.options")


def _option_classes():
    found = {}
    for name in OPTION_MODULES:
        module = importlib.import_module("active_object_search." + name)
        for value in vars(module).values():
            if isinstance(value, type) and dataclasses.is_dataclass(value) and \
                    value.__module__ == module.__name__ and \
                    all("unit" in f.metadata or dataclasses.is_dataclass(f.type) or
                        isinstance(f.type, str) for f in dataclasses.fields(value)) and \
                    any("unit" in f.metadata for f in dataclasses.fields(value)):
                found[value.__qualname__] = value
    return [found[k] for k in sorted(found)]


OPTION_CLASSES = _option_classes()

scalars = st.one_of(f64(-1e3, 1e3), st.integers(-10, 10),
                    st.sampled_from([10 ** 400, -10 ** 400, 2 ** 63, True, False, None, "",
                                     "1.0", ".nan", "exact"]),
                    odd_text(6))
values = st.recursive(scalars, lambda inner: st.lists(inner, max_size=4)
                      | st.dictionaries(st.text(max_size=4) | st.integers(), inner,
                                        max_size=3), max_leaves=6)


@st.composite
def option_mappings(draw):
    cls = draw(st.sampled_from(OPTION_CLASSES))
    fields = dataclasses.fields(cls)
    if draw(st.integers(0, 9)) == 0:               # no mapping at all
        return cls, draw(st.one_of(st.lists(values, max_size=3), st.text(max_size=5),
                                   st.integers(), st.floats()))
    data = {}
    chosen = draw(st.lists(st.sampled_from(fields), max_size=4, unique_by=lambda f: f.name))
    for f in chosen:
        default = getattr(cls(), f.name)
        if isinstance(default, (int, float)) and not isinstance(default, bool) and \
                draw(st.booleans()):                 # near the default: ranges, post-init
            data[f.name] = draw(st.sampled_from([
                default * 1e6, -default, default + 1, 0, 0.0, float("nan"), float("inf"),
                -float("inf"), type(default)(default)]))
        else:
            data[f.name] = draw(values)
    if draw(st.integers(0, 4)) == 0:                # unknown keys, not always strings
        data[draw(st.text(max_size=6) | st.integers() | st.none() | st.floats())] = 1
    return cls, data


def _in_range(cls, obj) -> None:
    for f in dataclasses.fields(cls):
        v = getattr(obj, f.name)
        lo, hi = f.metadata.get("lo"), f.metadata.get("hi")
        for x in (v if isinstance(v, (list, tuple)) else [v]):
            if isinstance(x, bool) or not isinstance(x, (int, float)):
                continue
            assert not math.isnan(x), (f.name, v)
            assert lo is None or x >= lo, (f.name, v)
            assert hi is None or x <= hi, (f.name, v)


@fuzz(210)
@given(option_mappings())
def test_from_dict(case):
    cls, data = case
    try:
        obj = from_dict(cls, data)
    except ValueError as err:                      # ParameterError, or a __post_init__
        _encodable(err)
        return
    assert isinstance(obj, cls)
    _in_range(cls, obj)


@st.composite
def yaml_files(draw) -> bytes:
    kind = draw(st.integers(0, 3))
    if kind == 0:
        return draw(st.binary(max_size=200))
    if kind == 1:                                   # valid YAML of odd mappings
        section = draw(st.sampled_from(["scan_filter", "vision_gate", "mapping", "robot"]))
        body = {section: draw(values)} if draw(st.booleans()) else draw(values)
        return yaml.safe_dump(body, allow_unicode=True).encode("utf-8", "surrogatepass")
    text = yaml.safe_dump({"scan_filter": {"trim_deg_each_side": 10.0},
                           "mapping": {"particles": 30}, "robot": {"radius": 0.18}})
    data = bytearray(text.encode())
    for at, byte in draw(st.dictionaries(st.integers(0, len(data) - 1),
                                         st.integers(0, 255), max_size=4)).items():
        data[at] = byte
    return bytes(data)


@fuzz(100)
@given(yaml_files())
def test_parameter_files(data):
    from active_object_search.core.options import load_mapping
    from active_object_search.perception.options import options_from
    from active_object_search.perception.scan_filter import ScanFilterOptions
    path = _write(data)
    for load in (load_yaml, lambda p: options_from(ScanFilterOptions, p, "scan_filter", {}),
                 load_mapping):
        try:
            load(path)
        except ParameterError as err:
            _encodable(err)


@st.composite
def detection_range_entries(draw):
    names = st.sampled_from(["default", "spoon", "cup", "remote", "person", "toaster"])
    if not draw(st.integers(0, 4)):
        names = names | odd_text(6)
    number = st.one_of(st.floats(0.0, 5.0), st.just(float("inf")), st.just(0.0))
    if not draw(st.integers(0, 3)):
        number = number | f64(0.0, 5.0) | st.sampled_from([True, "1", None, 10 ** 400])
    fields = st.fixed_dictionaries({"near": number, "far": number})
    if not draw(st.integers(0, 4)):
        fields = fields | st.dictionaries(st.sampled_from(["near", "far", "mid"]), number) \
            | values
    return draw(st.dictionaries(names, fields, max_size=4))


@fuzz(100)
@given(detection_range_entries(), st.lists(st.floats(0.0, 10.0) | st.just(float("inf")),
                                           max_size=5))
def test_detection_ranges(entries, distances):
    from active_object_search.core.detection_range import DetectionRanges
    try:
        ranges = DetectionRanges(entries)
    except ParameterError as err:
        _encodable(err)
        return
    for oid in range(61):
        w = ranges.weight(oid, np.array(distances + [0.0, 1.0]))
        assert np.isfinite(w).all() and ((w >= 0) & (w <= 1)).all(), (ranges.of(oid), w)


@fuzz(60)
@given(st.one_of(yaml_files(), detection_range_entries().map(
    lambda e: yaml.safe_dump({"detection_ranges": e}, allow_unicode=True).encode(
        "utf-8", "surrogatepass"))))
def test_detection_range_files(data):
    from active_object_search.core.detection_range import DetectionRanges
    try:
        DetectionRanges.load(_write(data))
    except ParameterError as err:
        _encodable(err)


# ----------------------------------------------------------------- worlds
MINIMAL_WORLD = {
    "name": "box",
    "wall_height": 2.5,
    "rooms": [
        {"name": "a", "room_type": "kitchen", "polygon": [[0, 0], [4, 0], [4, 4], [0, 4]],
         "areas": [{"room_type": "dining_room", "polygon": [[0, 0], [2, 0], [2, 2]]}]},
        {"name": "b", "room_type": "bedroom", "polygon": [[4, 0], [7, 0], [7, 4], [4, 4]]},
    ],
    "walls": [{"from": [1, 3], "to": [3, 3], "thickness": 0.1}],
    "doorways": [{"name": "d", "rooms": ["a", "b"], "center": [4, 2], "width": 0.8}],
    "furniture": [{"name": "t", "kind": "table", "center": [2, 2], "size": [1, 0.6, 0.75]},
                  {"name": "c", "kind": "chair", "class": "chair", "center": [5, 1],
                   "size": [0.5, 0.5, 0.9], "yaw": 90, "color": [10, 20, 30]}],
    "objects": [{"name": "s", "class": "spoon", "on_top_of": "t", "position": [2.1, 2.0]},
                {"name": "m", "class": "mouse", "position": [6, 3, 0], "size": [0.1, 0.1,
                                                                            0.05]}],
    "start_poses": {"1": [1, 1, 90], "2": [5, 2, 0]},
    "settings": {"x": {"object": "spoon", "start": "1", "target": "s",
                       "likely": ["kitchen"]}},
}

world_values = st.one_of(
    f64(-300.0, 300.0), st.integers(-3, 10),
    st.sampled_from([1e308, -1e308, 201.0, 10 ** 400, True, None, [], {}, [[0, 0]],
                     [1, 2], [1, 2, 3], ["a", "b"], [["a"], "b"], [{"x": 1}, "a"],
                     {1: 2, "x": 3}, "kitchen", "spoon", "table", "a", "1"]),
    odd_text(8), st.lists(f64(-5.0, 5.0), max_size=4),
    st.lists(st.lists(f64(-5.0, 5.0), max_size=3), max_size=4))


def _paths(node, prefix=()):
    yield prefix
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _paths(v, prefix + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _paths(v, prefix + (i,))


PATHS = [p for p in _paths(MINIMAL_WORLD) if p]


def _at(data, path):
    for key in path:
        data = data[key]
    return data


MAPPINGS = [p for p in _paths(MINIMAL_WORLD) if isinstance(_at(MINIMAL_WORLD, p), dict)]


@st.composite
def worlds(draw):
    """The minimal world with 1-3 edits: a value replaced, a key deleted, keys added."""
    data = copy.deepcopy(MINIMAL_WORLD)
    for _ in range(draw(st.integers(1, 3))):
        op = draw(st.integers(0, 5))
        if op == 1:                                 # unknown keys into a mapping
            try:
                node = _at(data, draw(st.sampled_from(MAPPINGS)))
            except (KeyError, IndexError, TypeError):
                continue                            # an earlier edit removed it
            if isinstance(node, dict):
                for key in draw(st.lists(st.text(max_size=5) | st.integers(), min_size=1,
                                         max_size=2)):
                    node[key] = draw(world_values)
            continue
        path = draw(st.sampled_from(PATHS))
        try:
            parent = _at(data, path[:-1])
            parent[path[-1]]
        except (KeyError, IndexError, TypeError):
            continue                                # an earlier edit removed it
        if not isinstance(parent, (dict, list)):
            continue
        if op == 0 and isinstance(parent, dict):
            del parent[path[-1]]
        else:
            parent[path[-1]] = draw(world_values)
    return data


@fuzz(210)
@given(worlds())
def test_world_from_dict(data):
    from active_object_search.sim.world import WorldFormatError, world_from_dict
    try:
        world = world_from_dict(data, "fuzz")
    except WorldFormatError as err:
        _encodable(err)
        return
    assert all(np.isfinite(v) for v in world.bounds(1.0))
    for room in world.rooms:
        assert np.isfinite(room.polygon).all() and room.area_m2 > 0
    for item in world.furniture:
        assert np.isfinite(item.center).all() and (item.size > 0).all()
    for obj in world.objects:
        assert np.isfinite(obj.position).all() and obj.coco_class
    assert world.room_index_at(np.array([[1.0, 1.0]])).shape == (1,)


@fuzz(70)
@given(st.one_of(worlds().map(lambda d: yaml.safe_dump(d, allow_unicode=True).encode(
    "utf-8", "surrogatepass")), yaml_files()), st.data())
def test_world_files(text, data):
    from active_object_search.sim.world import WorldFormatError, load_world
    raw = bytearray(text)
    if raw and data.draw(st.booleans()):
        for at, byte in data.draw(st.dictionaries(st.integers(0, len(raw) - 1),
                                                  st.integers(0, 255), max_size=3)).items():
            raw[at] = byte
    try:
        load_world(_write(bytes(raw), "w.yaml"))
    except WorldFormatError as err:
        _encodable(err)
