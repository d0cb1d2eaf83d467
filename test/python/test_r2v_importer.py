"""R2V importer on small hand-made plans with known rooms and doors (issue 8 item 4).

Plans are drawn at 0.025 m per pixel (scale_mode fixed), so a 200 px wall is 5 m; the
expected rooms are worked out from the drawn wall centre lines."""
import io
import math
import os

import numpy as np
import pytest
import yaml

from active_object_search.sim.importer import cli
from active_object_search.sim.importer.build import import_plan
from active_object_search.sim.importer.labels import (LabelMapError, label_map,
                                                      parse_label_map)
from active_object_search.sim.importer.layout import (PlanSkipped, build_layout,
                                                      is_simple_polygon, plan_scale)
from active_object_search.sim.importer.options import ImportOptions
from active_object_search.sim.importer.r2v import R2VParseError, parse_plan
from active_object_search.sim.world import load_world

FIXED = ImportOptions(scale_mode="fixed", scale_m_per_px=0.025)


def wall(x0, y0, x1, y1):
    return "%d\t%d\t%d\t%d\twall\t1\t1" % (x0, y0, x1, y1)


def door(x0, y0, x1, y1, kind=1):
    return "%d\t%d\t%d\t%d\tdoor\t%d\t1" % (x0, y0, x1, y1, kind)


def label(cat, x, y):
    return "%d\t%d\t%d\t%d\t%s\t1\t1" % (x - 10, y - 5, x + 10, y + 5, cat)


def two_room_plan():
    """5 m x 4 m box split at x = 120 px (3 m): bedroom left (3 x 4 m), kitchen right
    (2 x 4 m); a 32 px (0.8 m) door in the partition, image y 60-92."""
    return "\n".join([
        wall(0, 0, 200, 0), wall(200, 0, 200, 160), wall(200, 160, 0, 160), wall(0, 160, 0, 0),
        wall(120, 0, 120, 60), wall(120, 92, 120, 160), door(120, 60, 120, 92),
        label("bedroom", 60, 80), label("kitchen", 160, 80)]) + "\n"


def three_room_plan(bath_door=True, toilet=True):
    """two_room_plan plus a bathroom 2 m x 2 m above the kitchen (image y -80..0)
    entered from the kitchen through a 0.8 m door at image x 144-176 on y = 0."""
    lines = [two_room_plan().strip(),
             wall(120, -80, 200, -80), wall(120, -80, 120, 0), wall(200, -80, 200, 0)]
    lines.append(door(144, 0, 176, 0) if bath_door else wall(144, 0, 176, 0))
    lines.append(label("bathroom", 160, -40))
    if toilet:
        lines.append("125\t-78\t145\t-50\ttoilet\t1\t1")  # 0.5 x 0.7 m in the corner
    return "\n".join(lines) + "\n"


def rooms_by_type(layout):
    return {r.room_type: r for r in layout.rooms}


# ------------------------------------------------------------------ parser
def test_parser_reads_segments_boxes_and_short_lines():
    plan = parse_plan("1 2 3 2 wall 1 1\n5 6 5 9 door 3\n0 0 9 9 kitchen 1 1\n"
                      "4 4 1 1 toilet 1 2\n1 1 1 1 point 2 1\n", "p")
    assert plan.walls.tolist() == [[1, 2, 3, 2]]
    assert plan.doors.tolist() == [[5, 6, 5, 9]] and plan.door_types.tolist() == [3]
    assert [b.category for b in plan.labels] == ["kitchen"]
    assert plan.fixtures[0].box.tolist() == [1, 1, 4, 4]   # corners ordered
    assert plan.unknown == ()
    assert parse_plan("0 0 1 1 hot_tub 1 1\n").unknown == ("hot_tub",)  # reported, ignored


def test_bad_options_are_refused():
    with pytest.raises(ValueError, match="scale_mode"):
        import_plan(two_room_plan(), "x", ImportOptions(scale_mode="guess"))


def test_parser_names_the_bad_line():
    with pytest.raises(R2VParseError, match="p:2"):
        parse_plan("1 2 3 2 wall 1 1\n1 2 x 4 wall\n", "p")


def test_simple_polygon_check():
    assert is_simple_polygon(np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float))
    assert not is_simple_polygon(np.array([[0, 0], [1, 1], [1, 0], [0, 1]], float))


# ------------------------------------------------------------------ labels
def test_label_mapping_follows_the_issue():
    lm = label_map()
    expected = {"kitchen": "kitchen", "living_room": "living_room", "bedroom": "bedroom",
                "bathroom": "shower", "washing_room": "shower", "restroom": "shower",
                "corridor": "corridor", "entrance": "corridor", "closet": "closet"}
    for r2v, rtype in expected.items():
        assert lm.room_type(r2v) == rtype
    assert lm.room_type("balcony") is None and lm.room_type("PS") is None
    with pytest.raises(LabelMapError, match="garage"):
        lm.room_type("garage")
    with pytest.raises(LabelMapError, match="bathroomz"):
        parse_label_map({"rooms": {"bathroom": "bathroomz"}})


def test_thor_types_map_onto_coco():
    from active_object_search.sim.importer.labels import thor_map
    t = thor_map()
    assert t["RemoteControl"].coco == "remote" and t["ButterKnife"].coco == "knife"
    assert t["Television"].coco == "tv" and t["Sofa"].coco == "couch"
    assert t["HousePlant"].coco == "potted plant" and t["CoffeeTable"].coco is None


# ------------------------------------------------------------------ geometry
def test_scale_from_median_hinged_door():
    plan = parse_plan("\n".join([door(0, 0, 30, 0), door(0, 0, 40, 0), door(0, 0, 0, 80),
                                 door(0, 0, 200, 0, kind=3)]) + "\n")
    # hinged (types 1, 2) lengths 30, 40, 80 px -> median 40 px is 0.8 m (the mean, 50 px,
    # would give 0.016 m/px; with the type-3 door 200 px, the median would be 60 px)
    assert plan_scale(plan, ImportOptions(door_width=0.8)) == pytest.approx(0.02)
    assert plan_scale(plan, FIXED) == 0.025


def test_two_rooms_and_their_door():
    layout = build_layout(parse_plan(two_room_plan(), "two"), label_map(), FIXED)
    rooms = rooms_by_type(layout)
    assert set(rooms) == {"bedroom", "kitchen"}
    # outlines run on the wall centre lines: 3 x 4 m and 2 x 4 m (+- one raster cell)
    def area(p):
        return 0.5 * abs(np.dot(p[:, 0], np.roll(p[:, 1], -1)) - np.dot(p[:, 1], np.roll(p[:, 0], -1)))
    assert area(rooms["bedroom"].polygon) == pytest.approx(12.0, abs=0.4)
    assert area(rooms["kitchen"].polygon) == pytest.approx(8.0, abs=0.3)
    assert rooms["bedroom"].polygon[:, 0].min() == pytest.approx(0.0, abs=0.05)
    assert rooms["bedroom"].polygon[:, 0].max() == pytest.approx(3.0, abs=0.05)
    assert len(layout.doorways) == 1
    d = layout.doorways[0]
    assert set(d.rooms) == {rooms["bedroom"].name, rooms["kitchen"].name}
    # door at x = 120 px = 3 m; image y 76 px is world y (160 - 76) * 0.025 = 2.1 m
    assert d.center == pytest.approx([3.0, 2.1], abs=0.04)
    assert d.width == pytest.approx(0.8)
    assert abs(math.sin(d.yaw)) == pytest.approx(1.0)   # the wall runs along y


def test_door_in_a_horizontal_wall():
    layout = build_layout(parse_plan(three_room_plan(), "three"), label_map(), FIXED)
    rooms = rooms_by_type(layout)
    bath = rooms["shower"]
    # bathroom x 120-200 px, image y -80..0: 2 x 2 m
    assert 0.5 * abs(np.dot(bath.polygon[:, 0], np.roll(bath.polygon[:, 1], -1))
                     - np.dot(bath.polygon[:, 1], np.roll(bath.polygon[:, 0], -1))) \
        == pytest.approx(4.0, abs=0.25)
    d = [d for d in layout.doorways if bath.name in d.rooms]
    assert len(d) == 1 and set(d[0].rooms) == {bath.name, rooms["kitchen"].name}
    # image x 144-176 -> 3.6-4.4 m, centre 4.0; image y 0 -> world y (160 - 0) * 0.025
    assert d[0].center == pytest.approx([4.0, 4.0], abs=0.04)
    assert d[0].width == pytest.approx(0.8)
    assert abs(math.cos(d[0].yaw)) == pytest.approx(1.0)   # the wall runs along x


def test_room_with_two_labels_becomes_two_areas():
    text = two_room_plan().replace("kitchen", "living_room") + label("kitchen", 30, 20) + "\n"
    layout = build_layout(parse_plan(text), label_map(), FIXED)
    left = [r for r in layout.rooms if len(r.labels) == 2][0]
    assert sorted(t for t, _ in left.areas) == ["bedroom", "kitchen"]


def test_unreachable_room_skips_the_plan():
    with pytest.raises(PlanSkipped) as err:
        build_layout(parse_plan(three_room_plan(bath_door=False)), label_map(), FIXED)
    assert err.value.reason == "unreachable_room" and "bathroom_1" in err.value.detail


def test_open_walls_skip_the_plan():
    text = two_room_plan().replace(wall(200, 0, 200, 160), wall(200, 0, 200, 100))
    with pytest.raises(PlanSkipped) as err:
        build_layout(parse_plan(text), label_map(), FIXED)
    assert err.value.reason == "open_room" and "kitchen" in err.value.detail


def test_balcony_without_door_is_dropped_not_skipped():
    text = two_room_plan() + "\n".join([wall(200, 0, 260, 0), wall(260, 0, 260, 160),
                                        wall(260, 160, 200, 160), label("balcony", 230, 80)])
    layout = build_layout(parse_plan(text), label_map(), FIXED)
    assert len(layout.rooms) == 2
    assert any("balcony" in n for n in layout.notes)


def test_single_room_home_is_skipped():
    text = "\n".join([wall(0, 0, 100, 0), wall(100, 0, 100, 100), wall(100, 100, 0, 100),
                      wall(0, 100, 0, 0), label("bedroom", 50, 50)])
    with pytest.raises(PlanSkipped) as err:
        build_layout(parse_plan(text), label_map(), FIXED)
    assert err.value.reason == "few_rooms"


# ------------------------------------------------------------------ whole import + CLI
def test_imported_world_loads_in_the_simulator(tmp_path):
    result = import_plan(three_room_plan(), "hand", FIXED, seed=3)
    path = tmp_path / "hand.yaml"
    path.write_text(yaml.safe_dump(result.world, sort_keys=False))
    world = load_world(str(path))
    assert len(world.rooms) == 3 and len(world.doorways) == 2
    assert len(world.start_poses) == 3
    for s in world.settings.values():
        target = world.object_named(s.target)
        start = world.start(s.start)
        assert world.room_at(start.x, start.y).name != target.room
        assert sum(1 for _, c, *_ in world.labelled() if c == s.object_class) == 1


def test_cli_summary_counts_and_last_line(tmp_path):
    src = tmp_path / "plans" / "aa" / "bb"
    src.mkdir(parents=True)
    (src / "0001.txt").write_text(three_room_plan())
    (src / "0002.txt").write_text(three_room_plan(bath_door=False))
    cfg = tmp_path / "fixed.yaml"
    cfg.write_text("scale_mode: fixed\nscale_m_per_px: 0.025\n")
    out = io.StringIO()
    argv = ["--r2v", str(tmp_path / "plans"), "--out", str(tmp_path / "out"), "--seed", "0",
            "--config", str(cfg), "--figures", "1"]
    import contextlib
    with contextlib.redirect_stdout(out):
        assert cli.main(argv) == 0
    last = out.getvalue().strip().splitlines()[-1]
    fields = dict(kv.split("=") for kv in last.split())
    assert fields["imported"] == "1" and fields["skipped"] == "1"
    assert float(fields["rooms_per_home"]) == 3.0
    summary = yaml.safe_load((tmp_path / "out" / "summary.yaml").read_text())
    assert summary["skipped_plans"][0]["reason"] == "unreachable_room"
    world_file = summary["imported_plans"][0]["world"]
    assert os.path.isfile(tmp_path / "out" / world_file)
    picture = tmp_path / "out" / "figures" / world_file.replace(".yaml", ".png")
    assert picture.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"   # render_world's picture


def test_absurd_extent_is_skipped_before_the_raster_is_made():
    # one stray coordinate 10^6 px = 25 km away at 0.025 m/px
    text = two_room_plan() + wall(0, 0, 1000000, 0) + "\n"
    with pytest.raises(PlanSkipped) as err:
        build_layout(parse_plan(text), label_map(), FIXED)
    assert err.value.reason == "too_large"


def test_cli_skips_an_undecodable_file_and_refuses_bad_options(tmp_path, capsys):
    src = tmp_path / "plans"
    src.mkdir()
    (src / "0001.txt").write_text(three_room_plan())
    (src / "0002.txt").write_bytes(b"0 0 10 0 wall 1 1\n\xff\xfe garbage\n")
    cfg = tmp_path / "fixed.yaml"
    cfg.write_text("scale_mode: fixed\nscale_m_per_px: 0.025\n")
    out = tmp_path / "out"
    assert cli.main(["--r2v", str(src), "--out", str(out), "--config", str(cfg)]) == 0
    summary = yaml.safe_load((out / "summary.yaml").read_text())
    assert summary["imported"] == 1 and summary["skipped"] == 1
    assert summary["skipped_plans"][0]["reason"] == "parse_error"
    assert "UTF-8" in summary["skipped_plans"][0]["detail"]
    for bad in ("scale_mode: guess\n", "door_widht: 0.8\n", "- 1\n- 2\n"):
        cfg.write_text(bad)
        with pytest.raises(SystemExit) as exit_:
            cli.main(["--r2v", str(src), "--out", str(out), "--config", str(cfg)])
        assert exit_.value.code == 2   # argparse's usage error, not a traceback
    err = capsys.readouterr().err
    assert "scale_mode" in err and "door_widht" in err and "mapping" in err


# ------------------------------------------------------------------ fitting doorways
def _rooms_side_by_side(height=4.0):
    """Room a: x 0-3, room b: x 3-5, both y 0-``height``; their shared wall is x = 3."""
    from active_object_search.sim.importer.layout import RoomShape
    a = np.array([[0.0, 0.0], [3.0, 0.0], [3.0, height], [0.0, height]])
    b = np.array([[3.0, 0.0], [5.0, 0.0], [5.0, height], [3.0, height]])
    return [RoomShape("a", "bedroom", a, [], [], 3.0 * height),
            RoomShape("b", "kitchen", b, [], [], 2.0 * height)]


def _door(y, width, name="d"):
    from active_object_search.sim.importer.layout import DoorwayShape
    return DoorwayShape(name, ("a", "b"), np.array([3.0, y]), width, math.pi / 2.0)


def test_fit_widens_a_narrow_door_and_keeps_wall_beside_it():
    from active_object_search.sim.importer.layout import fit_doorways
    # a 0.5 m door 0.15 m from the corner (y 0.15-0.65): widened to door_min_width 0.7 m
    # and moved up so door_wall_margin 0.3 m of wall stays below it: y 0.3-1.0, centre 0.65
    notes = []
    (d,) = fit_doorways(_rooms_side_by_side(), [_door(0.4, 0.5)], ImportOptions(), notes)
    assert d.width == pytest.approx(0.7)
    assert d.center == pytest.approx([3.0, 0.65])
    assert d.name == "door_1_a_b" and len(notes) == 1
    # as drawn with both off
    (d,) = fit_doorways(_rooms_side_by_side(), [_door(0.4, 0.5)],
                        ImportOptions(door_min_width=0.0, door_wall_margin=0.0), [])
    assert d.width == pytest.approx(0.5) and d.center == pytest.approx([3.0, 0.4])


def test_fit_moves_a_wide_door_off_the_corner_and_narrows_one_on_a_short_wall():
    from active_object_search.sim.importer.layout import fit_doorways
    # 1.6 m door at y 2.3-3.9 of a 4 m wall: 0.1 m to the top corner; moved 0.2 m down
    # (y 2.1-3.7), width kept
    (d,) = fit_doorways(_rooms_side_by_side(), [_door(3.1, 1.6)], ImportOptions(), [])
    assert d.width == pytest.approx(1.6)
    assert d.center == pytest.approx([3.0, 2.9])
    # 1.5 m door on a 1.6 m wall (y 0.05-1.55): narrowed to 1.6 - 2 x 0.3 = 1.0 m, centred
    (d,) = fit_doorways(_rooms_side_by_side(1.6), [_door(0.8, 1.5)], ImportOptions(), [])
    assert d.width == pytest.approx(1.0)
    assert d.center == pytest.approx([3.0, 0.8])
    # a 0.9 m door on a 1.0 m wall: not narrowed below door_min_width 0.7 m, centred
    (d,) = fit_doorways(_rooms_side_by_side(1.0), [_door(0.45, 0.9)], ImportOptions(), [])
    assert d.width == pytest.approx(0.7)
    assert d.center == pytest.approx([3.0, 0.5])


def test_fit_merges_the_two_leaves_of_a_double_door_and_leaves_passages():
    from active_object_search.sim.importer.layout import fit_doorways
    # leaves y 1.1-1.9 and 2.0-2.8 (0.1 m apart, under 2 x 0.3 m): one 1.7 m doorway,
    # centre 1.95, with 1.1 m and 1.2 m of wall beside it (not moved)
    out = fit_doorways(_rooms_side_by_side(), [_door(1.5, 0.8, "x"), _door(2.4, 0.8, "y")],
                       ImportOptions(), [])
    assert len(out) == 1
    assert out[0].width == pytest.approx(1.7)
    assert out[0].center == pytest.approx([3.0, 1.95])
    # 0.8 m apart: two doorways, each keeping 0.3 m of wall towards the other at most
    out = fit_doorways(_rooms_side_by_side(), [_door(1.0, 0.8, "x"), _door(2.6, 0.8, "y")],
                       ImportOptions(), [])
    assert [o.width for o in out] == pytest.approx([0.8, 0.8])
    assert [o.center[1] for o in out] == pytest.approx([1.0, 2.6])
    # a 2.2 m opening (over max_lintel_width 1.9 m, no lintel) at the corner stays
    (d,) = fit_doorways(_rooms_side_by_side(), [_door(2.85, 2.2)], ImportOptions(), [])
    assert d.width == pytest.approx(2.2) and d.center == pytest.approx([3.0, 2.85])


def test_fit_keeps_a_door_within_the_wall_its_rooms_share():
    from active_object_search.sim.importer.layout import RoomShape, fit_doorways
    # b (x 3-5, y 0-2) and c (x 3-5, y 2-4) both lie beside a (x 0-3, y 0-4); the a-b
    # door drawn at y 1.1-2.1 runs 0.1 m past the b-c wall (y = 2) into c's wall. It
    # ends at that wall's face, y 2 - 0.06: moved 0.16 m down (y 0.94-1.94), width kept
    rooms = [RoomShape("a", "bedroom", np.array([[0.0, 0], [3, 0], [3, 4], [0, 4]]), [], [], 12),
             RoomShape("b", "closet", np.array([[3.0, 0], [5, 0], [5, 2], [3, 2]]), [], [], 4),
             RoomShape("c", "kitchen", np.array([[3.0, 2], [5, 2], [5, 4], [3, 4]]), [], [], 4)]
    (d,) = fit_doorways(rooms, [_door(1.6, 1.0)], ImportOptions(), [])
    assert d.width == pytest.approx(1.0)
    assert d.center == pytest.approx([3.0, 1.44])


def test_a_start_needs_room_to_turn_beyond_the_robot_radius():
    # a 4 m x 4 m room and a 0.5 m wide closet off it: the closet's best cell lies at
    # most 0.25 - 0.18 = 0.07 m beyond the radius from its side walls, the room's at its
    # centre, nearly 2 - 0.18 m from every wall
    from active_object_search.sim.importer import checks
    from active_object_search.sim.world import world_from_dict
    data = {
        "name": "closet",
        "rooms": [
            {"name": "a", "room_type": "bedroom", "polygon": [[0, 0], [4, 0], [4, 4], [0, 4]]},
            {"name": "c", "room_type": "closet",
             "polygon": [[4, 1.75], [5, 1.75], [5, 2.25], [4, 2.25]]},
        ],
        "doorways": [{"name": "d", "rooms": ["a", "c"], "center": [4, 2], "width": 0.5}],
        "furniture": [], "objects": [],
        "start_poses": {"1": [2, 2, 0]}, "settings": {},
    }
    world = world_from_dict(data, "closet")
    every = checks.start_poses_for(world, 0.18, 0.05)
    assert set(every) == {"a", "c"}
    assert every["a"] == pytest.approx((2.0, 2.0), abs=0.2)
    roomy = checks.start_poses_for(world, 0.18, 0.05, min_clearance=0.15)
    assert set(roomy) == {"a"} and roomy["a"] == every["a"]
    assert set(checks.start_poses_for(world, 0.18, 0.05, min_clearance=1.9)) == set()
    assert ImportOptions().start_clearance == 0.15
    # a closet 0.6 m deep and 1.2 m wide behind a 1.0 m door (r2v_00_3c_6b5b5a00_0002's
    # closet_3, turned): its start lies inside it, 0.18 m (the radius) or more beyond
    # the door's line x = 4, not in the door, where room a's floor goes on (measured over
    # the whole floor, its best cell was x = 4.015)
    data["rooms"][1]["polygon"] = [[4, 1.4], [4.6, 1.4], [4.6, 2.6], [4, 2.6]]
    data["doorways"][0]["width"] = 1.0
    deep = checks.start_poses_for(world_from_dict(data, "closet"), 0.18, 0.05)
    assert 4.18 <= deep["c"][0] < 4.6
    # 0.5 m from its door: no cell of that closet is (its navigable part ends 0.18 m
    # short of its back wall at x = 4.6), so it gets no start; room a keeps its own
    apart = checks.start_poses_for(world_from_dict(data, "closet"), 0.18, 0.05,
                                   door_distance=0.5)
    assert set(apart) == {"a"}
    # a 1 m deep closet behind a 0.8 m door: its start lies 0.5 m or more from the door
    data["rooms"][1]["polygon"] = [[4, 1.5], [5, 1.5], [5, 2.5], [4, 2.5]]
    data["doorways"][0]["width"] = 0.8
    square = world_from_dict(data, "closet")
    far = checks.start_poses_for(square, 0.18, 0.05, door_distance=0.5)
    assert 4.5 <= far["c"][0] < 5.0
    # the distance to the door's gap (x = 4, y 1.6 to 2.4): straight in front of it, and
    # beyond its end, to the jamb
    gx, gy = np.array([4.3, 4.3]), np.array([2.0, 3.0])
    np.testing.assert_allclose(checks.doorway_distance(square, "c", gx, gy),
                               [0.3, math.hypot(0.3, 0.6)], atol=1e-9)
    assert ImportOptions().start_door_distance == 0.5
