"""World format and loader: field-naming errors, the built-in worlds, room queries."""
import copy
import math

import numpy as np
import pytest

from active_object_search.core import vocab
from active_object_search.sim.world import (BUILTIN_WORLDS, WorldFormatError, load_world,
                                            world_from_dict)

MINIMAL = {
    "name": "box",
    "rooms": [
        {"name": "a", "room_type": "kitchen", "polygon": [[0, 0], [4, 0], [4, 4], [0, 4]]},
        {"name": "b", "room_type": "bedroom", "polygon": [[4, 0], [7, 0], [7, 4], [4, 4]]},
    ],
    "doorways": [{"name": "d", "rooms": ["a", "b"], "center": [4, 2], "width": 0.8}],
    "furniture": [{"name": "t", "kind": "table", "center": [2, 2], "size": [1, 0.6, 0.75]}],
    "objects": [{"name": "s", "class": "spoon", "on_top_of": "t", "position": [2.1, 2.0]}],
    "start_poses": {"1": [1, 1, 90]},
    "settings": {"x": {"object": "spoon", "start": "1", "target": "s"}},
}


def _with(path, value):
    data = copy.deepcopy(MINIMAL)
    node = data
    for key in path[:-1]:
        node = node[key]
    if value is KeyError:
        del node[path[-1]]
    else:
        node[path[-1]] = value
    return data


def test_minimal_world_loads_and_derives_fields():
    w = world_from_dict(MINIMAL, "test")
    assert [r.name for r in w.rooms] == ["a", "b"]
    # object on the table: its bottom is the table top
    assert w.objects[0].position[2] == pytest.approx(0.75)
    assert w.objects[0].room == "a"
    # the doorway lies on the wall x = 4, which runs along y
    assert abs(math.sin(w.doorways[0].yaw)) == pytest.approx(1.0)
    assert w.start("1").yaw == pytest.approx(math.pi / 2)
    assert w.room_at(1.0, 1.0).name == "a" and w.room_at(5.0, 1.0).name == "b"
    assert w.room_at(9.0, 1.0) is None
    kitchen = vocab.room_types().room_id("kitchen")
    assert list(w.room_type_at(np.array([[1.0, 1.0], [9.0, 9.0]]))) == [kitchen, -1]


@pytest.mark.parametrize("path,value,field,words", [
    (("rooms", 0, "polygon"), [[0, 0], [1, 1]], "rooms[0].polygon", "at least 3"),
    (("rooms", 0, "polygon"), [[0, 0], [1, "x"], [0, 1]], "rooms[0].polygon[1][1]", "number"),
    (("rooms", 1, "room_type"), "spaceship", "rooms[1].room_type", "valid room types"),
    (("rooms", 1, "name"), "a", "rooms[1].name", "duplicate"),
    (("rooms", 0, "colour"), 1, "rooms[0]", "unknown field"),
    (("doorways", 0, "center"), [2, 2], "doorways[0].center", "on no wall"),
    (("doorways", 0, "rooms"), ["a", "c"], "doorways[0].rooms[1]", "unknown room"),
    (("doorways", 0, "width"), 0.1, "doorways[0].width", ">= 0.3"),
    (("furniture", 0, "kind"), "sofa", "furniture[0].kind", "valid kinds"),
    (("furniture", 0, "size"), [1, -1, 1], "furniture[0].size[1]", "> 0"),
    (("objects", 0, "class"), "spork", "objects[0].class", "valid classes"),
    (("objects", 0, "on_top_of"), "shelf", "objects[0].on_top_of", "unknown furniture"),
    (("objects", 0, "position"), [3.5, 3.5], "objects[0].position", "outside the top"),
    (("start_poses", "1"), [10, 10, 0], "start_poses.1", "outside every room"),
    (("settings", "x", "target"), "nothing", "settings.x.target", "unknown object"),
    (("settings", "x", "object"), "knife", "settings.x.target", "not a knife"),
    (("settings", "x", "start"), "9", "settings.x.start", "unknown start pose"),
    (("name",), KeyError, "world", "missing field(s) name"),
    # absurd coordinates and lengths are rejected at load (1e308 used to load and then
    # overflow the ground-truth grid's extent)
    (("rooms", 0, "polygon"), [[0, 0], [1e308, 0], [0, 4]], "rooms[0].polygon[1][0]",
     "within +-200 m"),
    (("doorways", 0, "center"), [4, -250], "doorways[0].center[1]", "within +-200 m"),
    (("furniture", 0, "center"), [1e308, 2], "furniture[0].center[0]", "within +-200 m"),
    (("furniture", 0, "size"), [1, 0.6, 1e308], "furniture[0].size[2]", "within +-200 m"),
    (("furniture", 0, "z"), 1e308, "furniture[0].z", "within +-200 m"),
    (("objects", 0, "size"), [0.1, 1e308, 0.1], "objects[0].size[1]", "within +-200 m"),
    (("start_poses", "1"), [1, -1e308, 0], "start_poses.1[1]", "within +-200 m"),
])
def test_bad_fields_are_named(path, value, field, words):
    with pytest.raises(WorldFormatError) as err:
        world_from_dict(_with(path, value), "bad.yaml")
    text = str(err.value)
    assert "bad.yaml" in text and field in text and words in text, text


def test_bounded_coordinates_still_load():
    # the bound is on the coordinates, not the yaw: 200 m and a yaw of 720 deg are fine
    data = _with(("start_poses", "1"), [1, 1, 720])
    data["walls"] = [{"from": [-200, 10], "to": [200, 10]}]
    w = world_from_dict(data, "test")
    assert w.start("1").yaw == pytest.approx(4 * math.pi)


def test_unknown_world_name_and_bad_yaml(tmp_path):
    with pytest.raises(WorldFormatError, match="built-in world"):
        load_world("atlantis")
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: [unclosed\n")
    with pytest.raises(WorldFormatError, match="not valid YAML"):
        load_world(str(bad))


@pytest.mark.parametrize("name", BUILTIN_WORLDS)
def test_builtin_worlds_load(name):
    w = load_world(name)
    assert len(w.rooms) == {"home": 3, "lab": 5, "institute": 5}[name]
    for door in w.doorways:
        assert 0.7 <= door.width <= 1.0
        assert door.lintel_height == pytest.approx(2.0)
    assert w.wall_height == pytest.approx(2.5)
    # every start pose lies inside a room and every object inside some room
    assert all(o.room is not None for o in w.objects)
    # each doorway joins the two rooms it names: points 0.3 m to either side lie in them
    for door in w.doorways:
        normal = np.array([-math.sin(door.yaw), math.cos(door.yaw)])
        sides = {w.room_at(*(door.center + 0.3 * normal)).name,
                 w.room_at(*(door.center - 0.3 * normal)).name}
        assert sides == set(door.rooms), door.name


def test_home_matches_thesis_table_7_3():
    w = load_world("home")
    home1, home2, home3 = (w.room(n) for n in ("home1", "home2", "home3"))
    # home1 the largest, home2 about half of it, home3 the smallest (7.2.1)
    assert home1.area_m2 > home2.area_m2 > home3.area_m2
    assert 0.4 <= home2.area_m2 / home1.area_m2 <= 0.6
    # home1 connects to both other rooms, they do not connect to each other
    pairs = {frozenset(d.rooms) for d in w.doorways}
    assert pairs == {frozenset({"home1", "home2"}), frozenset({"home1", "home3"})}
    expected = {"1": ("1", "remote"), "2": ("3", "remote"), "3": ("1", "mouse"),
                "4": ("3", "mouse"), "5": ("1", "knife"), "6": ("2", "knife"),
                "7": ("1", "spoon"), "8": ("2", "spoon")}
    assert {k: (s.start, s.object_class) for k, s in w.settings.items()} == expected
    rt = vocab.room_types()

    def type_at(name):
        obj = w.object_named(name)
        return rt.name(int(w.room_type_at(obj.position[None, :2])[0]))

    assert type_at(w.settings["1"].target) == "living_room"
    assert type_at(w.settings["3"].target) == "home_office"
    assert w.object_named(w.settings["3"].target).room == "home2"
    assert type_at(w.settings["5"].target) == "kitchen"
    assert type_at(w.settings["7"].target) == "dining_room"
    # the spoon lies on the dining table; start 1 in home1, one of 2/3 inside home2
    assert w.object_named("spoon_1").position[2] == pytest.approx(
        w.furniture_named("dining_table").top)
    assert w.room_at(w.start("1").x, w.start("1").y).name == "home1"
    assert "home2" in {w.room_at(w.start(s).x, w.start(s).y).name for s in ("2", "3")}
    # knives hidden behind bottles: seen from the room (+x), a bottle stands in front
    knife = w.object_named("knife_1")
    bottles = [o for o in w.objects if o.coco_class == "bottle"]
    assert any(b.position[0] > knife.position[0]
               and abs(b.position[1] - knife.position[1]) < 0.1 for b in bottles)


@pytest.mark.parametrize("name", BUILTIN_WORLDS)
def test_builtin_worlds_are_drivable(name):
    """All start poses lie in one connected free space of the robot's disc, every room
    has some of it, and every setting's target is within 1 m of it."""
    from scipy import ndimage

    from active_object_search.sim.options import DriveOptions
    from active_object_search.sim.robot import CollisionMap
    from active_object_search.sim.scene import Scene, inside_rooms_grid

    w = load_world(name)
    opts = DriveOptions()
    cmap = CollisionMap(w, Scene(w).boxes, opts)
    labels, _ = ndimage.label(cmap.distance >= opts.robot_radius, structure=np.ones((3, 3)))

    def cell(x, y):
        return (int((y - cmap.origin[1]) / cmap.resolution),
                int((x - cmap.origin[0]) / cmap.resolution))

    comps = {labels[cell(p.x, p.y)] for p in w.start_poses.values()}
    assert len(comps) == 1 and 0 not in comps
    reach = labels == comps.pop()
    for room in w.rooms:
        single = type(w)(**{**w.__dict__, "rooms": (room,), "doorways": ()})
        inside = inside_rooms_grid(single, cmap.origin, cmap.width, cmap.height,
                                   cmap.resolution)
        assert (inside & reach).sum() * cmap.resolution ** 2 > 0.25 * room.area_m2, room.name
    far = ndimage.distance_transform_edt(~reach) * cmap.resolution
    for setting in w.settings.values():
        obj = w.object_named(setting.target)
        assert far[cell(*obj.position[:2])] <= 1.0, setting.name
