"""Furnishing of an imported home respects the priors, never overlaps, keeps every room
reachable, and is reproducible for a seed (issue 8 item 4)."""
import json
import math

import numpy as np
import pytest

from active_object_search import data_path
from active_object_search.sim.importer.build import import_plan
from active_object_search.sim.importer.checks import check_world
from active_object_search.sim.importer.labels import thor_map
from active_object_search.sim.importer.options import ImportOptions
from active_object_search.sim.world import world_from_dict

FIXED = ImportOptions(scale_mode="fixed", scale_m_per_px=0.025)
S = 0.025          # m per px
Y1 = 300           # largest image y: world y = (Y1 - y) * S


def rect(x0, y0, x1, y1):
    return ["%d %d %d %d wall 1 1" % s for s in
            [(x0, y0, x1, y0), (x1, y0, x1, y1), (x1, y1, x0, y1), (x0, y1, x0, y0)]]


def home_plan():
    """living 5 x 4 m | kitchen 4 x 4 m on top; bedroom 4 x 3.5 m and bathroom 2 x 2 m
    below, each with a 0.8 m door; a 3.5 m counter in the kitchen, a toilet in the bath."""
    lines = rect(0, 0, 200, 160) + rect(200, 0, 360, 160) + rect(0, 160, 160, 300) + \
        rect(280, 160, 360, 240)
    # doors are drawn on top of the walls they open (R2V draws the wall through them too
    # in some plans; the importer must cut the gap either way)
    lines += ["200 60 200 92 door 1 1", "60 160 92 160 door 1 1", "300 160 332 160 door 1 1"]
    lines += ["90 70 110 80 living_room 1 1", "270 70 290 80 kitchen 1 1",
              "70 220 90 230 bedroom 1 1", "310 190 330 200 bathroom 1 1"]
    lines += ["210 4 350 28 cooking_counter 1 1", "336 200 356 236 toilet 1 1"]
    return "\n".join(lines) + "\n"


def _priors():
    with open(data_path("r2v", "priors", "procthor_placement_annotations.json")) as f:
        placement = json.load(f)
    with open(data_path("r2v", "priors", "procthor_receptacles.json")) as f:
        receptacles = json.load(f)
    return placement, receptacles


ROOM_KEY = {"kitchen": "inKitchens", "living_room": "inLivingRooms",
            "bedroom": "inBedrooms", "shower": "inBathrooms"}


def _corners(center, size, yaw):
    c, s = math.cos(yaw), math.sin(yaw)
    hx, hy = size[0] / 2, size[1] / 2
    local = np.array([[-hx, -hy], [hx, -hy], [hx, hy], [-hx, hy]])
    return local @ np.array([[c, s], [-s, c]]) + center


def _overlap(a, b, eps=0.01):
    """Separating-axis test of two convex quads, shrunk by eps."""
    for poly in (a, b):
        for k in range(4):
            edge = poly[(k + 1) % 4] - poly[k]
            axis = np.array([-edge[1], edge[0]]) / np.linalg.norm(edge)
            pa, pb = a @ axis, b @ axis
            if pa.max() - eps <= pb.min() or pb.max() - eps <= pa.min():
                return False
    return True


@pytest.fixture(scope="module")
def worlds():
    return [import_plan(home_plan(), "home_%d" % seed, FIXED, seed=seed)
            for seed in range(4)]


def test_home_imports_with_its_four_rooms(worlds):
    for r in worlds:
        assert sorted(x.room_type for x in r.loaded.rooms) == \
            ["bedroom", "kitchen", "living_room", "shower"]
        assert len(r.loaded.doorways) == 3


def test_fixtures_stand_where_the_plan_draws_them(worlds):
    # toilet box 336-356 x 200-236 px -> x 8.4-8.9 m, y (300-236)*S = 1.6 .. 2.5 m:
    # 0.9 m deep is more than a toilet's 0.8 m (FIXTURE_MAX_SIZE), so it shrinks to
    # y 1.6 .. 2.4, keeping the side next to the bathroom's bottom wall (y = 1.5 m)
    for r in worlds:
        toilets = [f for f in r.loaded.furniture if f.coco_class == "toilet"]
        assert len(toilets) == 1
        assert toilets[0].center == pytest.approx([8.65, 2.0], abs=0.04)
        assert toilets[0].size[:2] == pytest.approx([0.5, 0.8], abs=0.04)
        assert r.loaded.room_at(*toilets[0].center).room_type == "shower"
        counters = [f for f in r.loaded.furniture if f.name.startswith("countertop")]
        assert len(counters) == 1   # the plan's counter; no second one from the priors
        # counter 210-350 x 4-28 px -> centre (7.0, (300-16)*S = 7.1)
        assert counters[0].center == pytest.approx([7.0, 7.1], abs=0.08)


def test_furniture_and_objects_follow_the_priors(worlds):
    placement, receptacles = _priors()
    types = thor_map()
    for r in worlds:
        by_name = {f.name: f for f in r.loaded.furniture}
        for f in r.world["furniture"]:
            room = r.loaded.room_at(*f["center"])
            thor = next(t for t in types if f["name"].startswith(t.lower() + "_"))
            if thor in ("Toilet", "Sink", "Bathtub", "CounterTop") and \
                    any(ff.name == f["name"] for ff in r.loaded.furniture
                        if ff.name.startswith(("toilet", "countertop"))):
                continue   # plan fixtures
            assert placement[ROOM_KEY[room.room_type]][thor] > 0, (thor, room.room_type)
        for o in r.world["objects"]:
            support = by_name[o["on_top_of"]]
            room = r.loaded.room_at(*support.center)
            sup_type = next(t for t in types if support.name.startswith(t.lower() + "_"))
            allowed = {t for t in receptacles.get(sup_type, {})
                       if t in types and types[t].coco == o["class"]}
            if sup_type == "TVStand" and o["class"] == "tv":
                continue   # the companion rule of thor_types.yaml
            assert allowed, (o["class"], sup_type)
            assert any(placement[ROOM_KEY[room.room_type]].get(t, 0) > 0 for t in allowed)
        for item in r.loaded.labelled():
            if item[1] == "toilet":
                assert r.loaded.room_at(*item[2][:2]).room_type == "shower"
            if item[1] in ("spoon", "fork", "knife", "refrigerator"):
                assert r.loaded.room_at(*item[2][:2]).room_type == "kitchen"
            if item[1] == "bed":
                assert r.loaded.room_at(*item[2][:2]).room_type == "bedroom"


def test_no_overlaps_and_nothing_in_walls(worlds):
    for r in worlds:
        quads = [(f.name, _corners(f.center, f.size, f.yaw)) for f in r.loaded.furniture]
        for i in range(len(quads)):
            for j in range(i + 1, len(quads)):
                assert not _overlap(quads[i][1], quads[j][1]), (quads[i][0], quads[j][0])
        for f, (_, q) in zip(r.loaded.furniture, quads):
            room = r.loaded.room_at(*f.center)
            poly = room.polygon
            for p in q:  # every corner inside, at least half a wall off the outline
                a, b = poly, np.roll(poly, -1, axis=0)
                t = np.clip(((p - a) * (b - a)).sum(1) / ((b - a) ** 2).sum(1), 0, 1)
                dist = np.linalg.norm(a + t[:, None] * (b - a) - p, axis=1).min()
                assert dist >= FIXED.wall_thickness / 2 - 1e-6, f.name


def test_furnished_rooms_stay_reachable(worlds):
    for r in worlds:
        assert len(r.loaded.furniture) >= 6   # the home is furnished, not empty
        assert check_world(r.loaded, 0.18, 1.5) == []


def test_reachability_check_sees_a_blocked_doorway(worlds):
    data = dict(worlds[0].world)
    door = next(d for d in data["doorways"] if "bedroom" in " ".join(d["rooms"]))
    blocker = {"name": "blocker", "kind": "box", "center": door["center"],
               "size": [1.2, 0.6, 1.0]}
    data["furniture"] = list(data["furniture"]) + [blocker]
    problems = check_world(world_from_dict(data, "blocked"), 0.18, 1.5)
    assert any("bedroom" in p for p in problems)


def test_same_seed_same_home_other_seed_other_home(worlds):
    again = import_plan(home_plan(), "home_0", FIXED, seed=0)
    assert again.world == worlds[0].world
    layouts = {tuple(f["name"] for f in r.world["furniture"]) for r in worlds}
    assert len(layouts) > 1


def test_forced_receptacle_contents_still_obey_the_room_priors():
    """With ProcTHOR's receptacle lists forced to p = 1, the room weights alone decide:
    ProcTHOR gives Spoon and Knife weight 2 in kitchens and 0 in living rooms, and
    RemoteControl 0 in kitchens and 2 in living rooms; so the kitchen counter carries a
    spoon and a knife but no remote, the sofa a remote but no spoon. A toilet made
    certain in kitchens by the priors still comes only from the plan."""
    import copy
    import dataclasses
    from active_object_search.sim.importer.furnish import furnish
    from active_object_search.sim.importer.labels import label_map, priors
    from active_object_search.sim.importer.layout import build_layout
    from active_object_search.sim.importer.r2v import parse_plan

    base = priors()
    placement = copy.deepcopy(base.placement)
    placement["inKitchens"]["Toilet"] = 2
    receptacles = dict(base.receptacles)
    forced = {"Spoon": 1.0, "Knife": 1.0, "RemoteControl": 1.0}
    receptacles["CounterTop"] = receptacles["Sofa"] = forced
    presence = copy.deepcopy(base.presence)
    presence["living_room"]["Sofa"] = 1.0
    presence["kitchen"]["Toilet"] = 1.0
    pri = dataclasses.replace(base, placement=placement, receptacles=receptacles,
                              presence=presence)
    layout = build_layout(parse_plan(home_plan()), label_map(), FIXED)
    for seed in range(3):
        furn = furnish(layout, np.random.default_rng(seed), FIXED, pri)
        kinds = {f.name: f.thor_type for f in furn.furniture}
        on = {}
        for o in furn.objects:
            on.setdefault(kinds[o.support], set()).add(o.coco)
        assert on["CounterTop"] == {"spoon", "knife"}
        sofas = [f for f in furn.furniture if f.thor_type == "Sofa"]
        assert len(sofas) == 1 and sofas[0].room.startswith("living_room")
        assert on["Sofa"] == {"remote"}
        toilets = [f for f in furn.furniture if f.thor_type == "Toilet"]
        assert [t.room for t in toilets] == ["bathroom_1"]   # the plan's, nothing else


def test_receptacle_in_a_kitchen_area_carries_kitchen_things():
    """A bedroom with a second (kitchen) label near its top-left corner and a counter
    drawn there: the counter stands in the kitchen area, so with its receptacle list
    forced to p = 1 it carries a spoon and a knife (kitchen weight 2) but no remote
    (kitchen weight 0, bedroom weight 1), whatever the room's own type."""
    import copy
    import dataclasses
    from active_object_search.sim.importer.furnish import furnish
    from active_object_search.sim.importer.labels import label_map, priors
    from active_object_search.sim.importer.layout import build_layout
    from active_object_search.sim.importer.r2v import parse_plan

    plan = "\n".join(rect(0, 0, 200, 160) + [
        "120 0 120 60 wall 1 1", "120 92 120 160 wall 1 1", "120 60 120 92 door 1 1",
        "50 75 70 85 bedroom 1 1", "20 15 40 25 kitchen 1 1", "150 75 170 85 living_room 1 1",
        # counter x 4-60 px, image y 4-28 px: world x 0.1-1.5 m, y 3.3-3.9 m, next to
        # the kitchen label (0.75, 3.5 m), far from the bedroom label (1.5, 2.0 m)
        "4 4 60 28 cooking_counter 1 1"]) + "\n"
    base = priors()
    receptacles = dict(base.receptacles)
    receptacles["CounterTop"] = {"Spoon": 1.0, "Knife": 1.0, "RemoteControl": 1.0}
    pri = dataclasses.replace(base, receptacles=receptacles)
    layout = build_layout(parse_plan(plan), label_map(), FIXED)
    left = [r for r in layout.rooms if len(r.labels) == 2][0]
    assert sorted(t for t, _ in left.areas) == ["bedroom", "kitchen"]
    for seed in range(3):
        furn = furnish(layout, np.random.default_rng(seed), FIXED, pri)
        counter = [f for f in furn.furniture if f.thor_type == "CounterTop"]
        assert len(counter) == 1 and counter[0].room == left.name
        assert {o.coco for o in furn.objects if o.support == counter[0].name} == \
            {"spoon", "knife"}


def _passage_plan():
    """home_plan with the living room - kitchen door 1.75 m wide (px y 40-110 on x 200)
    and a washing basin drawn 0.55 m into the bathroom door's passage: basin px 310-350 x
    166-190 -> x 7.75-8.75, y (300-190)*S = 2.75 .. 3.35 m; the bathroom door x 7.5-8.3
    on the wall y = 3.5 m."""
    text = home_plan().replace("200 60 200 92 door 1 1", "200 40 200 110 door 1 1")
    return text + "310 166 350 190 washing_basin 1 1\n"


def _passages(world, opts):
    """Each doorway's passage as a quad: its width by the wall and door_passage on each
    side."""
    out = []
    for d in world.doorways:
        size = (d.width, opts.wall_thickness + 2 * opts.door_passage)
        out.append((d.name, _corners(d.center, size, d.yaw)))
    return out


def test_furniture_and_fixtures_keep_out_of_doorway_passages():
    """Issue 20 item 4: no furniture and no plan fixture within 0.5 m in front of or
    behind a doorway, across its whole width; the basin drawn into the bathroom door's
    passage is cut back to its part beside the door: x 8.3 (the door's edge) .. 8.75,
    y 2.75 .. 3.35 (the cut across x keeps 0.45 x 0.6 m, the one across y 1.0 x 0.19 m)."""
    text = _passage_plan()
    for seed in range(4):
        r = import_plan(text, "passage_%d" % seed, FIXED, seed=seed)
        wide = [d for d in r.loaded.doorways if d.width > 1.5]
        assert len(wide) == 1 and wide[0].width == pytest.approx(1.75, abs=0.05)
        basins = [f for f in r.loaded.furniture if f.name.startswith("sink")]
        assert len(basins) == 1
        assert basins[0].center == pytest.approx([8.525, 3.05], abs=0.03)
        assert basins[0].size[:2] == pytest.approx([0.45, 0.6], abs=0.04)
        assert any("cut back out of a doorway's passage" in n for n in r.notes)
        for f in r.loaded.furniture:
            quad = _corners(f.center, f.size, f.yaw)
            for name, passage in _passages(r.loaded, FIXED):
                assert not _overlap(quad, passage), (seed, f.name, name)


def test_passage_rule_is_what_keeps_the_wide_doorway_free():
    """The same plan with door_passage 0: furniture stands in the 1.75 m doorway's
    passage for some seed (the 0.9 m door_clearance square covers only the middle of
    it) and the basin is not cut, so the test above can fail."""
    import dataclasses
    loose = dataclasses.replace(FIXED, door_passage=0.0)
    text = _passage_plan()
    hits = 0
    for seed in range(4):
        r = import_plan(text, "passage_%d" % seed, loose, seed=seed)
        basin = [f for f in r.loaded.furniture if f.name.startswith("sink")][0]
        assert basin.size[0] == pytest.approx(1.0, abs=0.04)
        for f in r.loaded.furniture:
            quad = _corners(f.center, f.size, f.yaw)
            hits += any(_overlap(quad, p) for _, p in _passages(r.loaded, FIXED))
    assert hits > 0


def test_openings_wider_than_max_lintel_width_get_no_lintel():
    """Issue 20 item 2: the living room - kitchen opening drawn 2.2 m wide (px y 30-118)
    is a passage inside one room (lintel_height = wall_height, no lintel box in the
    scene); the 0.8 m doors keep their lintel at 2.0 m."""
    from active_object_search.sim.scene import build_primitives
    text = home_plan().replace("200 60 200 92 door 1 1", "200 30 200 118 door 1 1")
    r = import_plan(text, "arch", FIXED, seed=0)
    w = r.loaded
    wide = [d for d in w.doorways if d.width > FIXED.max_lintel_width]
    assert len(wide) == 1 and wide[0].width == pytest.approx(2.2, abs=0.05)
    assert wide[0].lintel_height == w.wall_height == 2.5
    assert sorted(d.lintel_height for d in w.doorways if d is not wide[0]) == [2.0, 2.0]
    owners, prims = build_primitives(w)
    lintels = {o.name for o in owners if o.kind == "lintel"}
    boxes = [owners[b.owner].name for b in prims if owners[b.owner].kind == "lintel"]
    assert wide[0].name in lintels and wide[0].name not in boxes
    assert len(set(boxes)) == 2   # each doorway's lintel in each room's wall through it


def test_furniture_keeps_the_route_planners_clearance_where_the_room_has_it():
    """A 3 x 3 m room with doorways in the middle of its bottom and top walls; a box at
    x 0.6-2.85, y 1.3-1.7 (to the interior's edge on the right) leaves the passage beside it, free cells x 0.125-0.525 (0.05 m
    cells: interior from 0.1 m off the outline, the footprint grown by 0.0375 m): nine
    cells, so its middle lies 0.25 m from the nearest blocked cell centre. That passes the
    robot's radius 0.18 m and fails furnish_clearance 0.25 m (a clearance must be
    exceeded)."""
    from active_object_search.sim.importer.furnish import _RoomGrid
    from active_object_search.sim.importer.layout import RoomShape
    room = RoomShape("r", "bedroom", np.array([[0.0, 0], [3, 0], [3, 3], [0, 3]]), [], [], 9.0)
    doors = [(np.array([1.5, 0.0]), np.array([0.0, 1.0]), 0.8),
             (np.array([1.5, 3.0]), np.array([0.0, -1.0]), 0.8)]
    box = (np.array([1.725, 1.5]), np.array([2.25, 0.4, 0.8]), 0.0)
    opts = ImportOptions()
    plain = _RoomGrid(room, doors, opts)
    assert plain.try_place(*box)
    strict = _RoomGrid(room, doors, opts)
    assert strict.keep_passable(0.25, doors, opts)
    assert not strict.try_place(*box)
    # a room that has not the clearance keeps the robot's radius: a 0.5 m wide corridor
    narrow = RoomShape("n", "corridor", np.array([[0.0, 0], [0.5, 0], [0.5, 3], [0, 3]]),
                       [], [], 1.5)
    ndoors = [(np.array([0.25, 0.0]), np.array([0.0, 1.0]), 0.5)]
    grid = _RoomGrid(narrow, ndoors, opts)
    assert not grid.keep_passable(0.25, ndoors, opts)
    assert grid.robot_radius == opts.robot_radius
