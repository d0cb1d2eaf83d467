"""mapping_benchmark --tour's checks without ROS: room-to-room crossings of a drive, the
ones not made back, and the runner's hybrid-map line picked out of its output."""
import math
from types import SimpleNamespace

import numpy as np

from active_object_search.mapping_eval.benchmark import (hybrid_line, loops_driven,
                                                         not_crossed_back, room_crossings,
                                                         world_loops)
from active_object_search.mapping_eval.loops import loop_waypoints, room_loops


def test_crossings_of_an_out_and_back_drive_through_a_hub():
    # start in the hub, into the kitchen and back, into the hall and back; None = in a
    # door opening (outside every room polygon), which does not break a crossing
    rooms = ["hub", "hub", None, "kitchen", "kitchen", None, "hub", "hall", "hall", "hub"]
    c = room_crossings(rooms)
    assert c == {("hub", "kitchen"): 1, ("kitchen", "hub"): 1, ("hub", "hall"): 1,
                 ("hall", "hub"): 1}
    assert not_crossed_back(c) == []


def test_a_drive_that_does_not_return_is_named():
    c = room_crossings(["a", "b", "c", "b"])
    assert c == {("a", "b"): 1, ("b", "c"): 1, ("c", "b"): 1}
    assert not_crossed_back(c) == [("a", "b")]
    assert room_crossings([None, "a", None, "a"]) == {}


def test_hybrid_line_is_the_one_with_exactly_its_keys():
    out = ("particles=10 realtime_factor=1.0 peak_rss_mb=300\n"
           "hybrid_map: visited_rooms=3 topo_calls=20\n"
           "rooms=3 doorways=2 switches=4 topo_srv_ms_p95=12.50 opm_srv_ms_p95=3.25 "
           "save_load_identical=1\n")
    assert hybrid_line(out) == ("rooms=3 doorways=2 switches=4 topo_srv_ms_p95=12.50 "
                                "opm_srv_ms_p95=3.25 save_load_identical=1")
    assert hybrid_line("rooms=3 doorways=2 switches=4\n") is None
    assert hybrid_line("") is None


def test_a_loop_driven_round_is_found_and_its_crossings_need_no_way_back():
    # r2v_01_22's tour: kitchen -> bedroom_1 -> closet (and back) -> bedroom_2 -> kitchen
    # (round the loop) -> bathroom and back
    rooms = ["k", None, "b1", "c", "b1", None, "b2", "k", "ba", "k"]
    loops = loops_driven(rooms)
    assert loops == [["k", "b1", "b2"]]
    c = room_crossings(rooms)
    assert not_crossed_back(c) == [("b1", "b2"), ("b2", "k"), ("k", "b1")]
    assert not_crossed_back(c, loops) == []
    # out and back through a hub is no loop; two rooms are no loop either
    assert loops_driven(["hub", "a", "hub", "b", "hub"]) == []
    assert loops_driven(["a", "b", "a", "b"]) == []
    # twice round a triangle
    assert loops_driven(["a", "b", "c", "a", "b", "c", "a"]) == [["a", "b", "c"]] * 2


def test_world_loops_counts_independent_cycles_of_the_room_graph():
    def world(rooms, doors):
        return SimpleNamespace(rooms=[SimpleNamespace(name=r) for r in rooms],
                               doorways=[SimpleNamespace(rooms=d) for d in doors])
    # home: a hub and two rooms, no loop
    assert world_loops(world(["h1", "h2", "h3"], [("h1", "h2"), ("h1", "h3")])) == 0
    # a triangle, plus a second door between two of its rooms
    tri = [("k", "b1"), ("b1", "b2"), ("b2", "k")]
    assert world_loops(world(["k", "b1", "b2", "ba"], tri + [("k", "ba")])) == 1
    assert world_loops(world(["k", "b1", "b2"], tri + [("k", "b1")])) == 2


def _grid_world():
    """Three 2 m rooms in a row along x (a | b | c, walls at x = 2 and 4) and d above a and
    b (y > 2): doorways a-b and b-c in the walls x = 2 and 4 (wall yaw pi/2), a-d and b-d
    in the wall y = 2 (yaw 0), and a second a-b doorway."""
    def room_at(x, y):
        if y > 2.0:
            return SimpleNamespace(name="d") if 0.0 <= x <= 4.0 else None
        for name, x0 in (("a", 0.0), ("b", 2.0), ("c", 4.0)):
            if x0 <= x < x0 + 2.0 and y >= 0.0:
                return SimpleNamespace(name=name)
        return None

    def door(name, rooms, x, y, yaw):
        return SimpleNamespace(name=name, rooms=rooms, center=np.array([x, y]), yaw=yaw)
    doors = [door("ab", ("a", "b"), 2.0, 1.0, math.pi / 2), door("bc", ("b", "c"), 4.0, 1.0, math.pi / 2),
             door("ad", ("a", "d"), 1.0, 2.0, 0.0), door("bd", ("d", "b"), 3.0, 2.0, 0.0),
             door("ab2", ("b", "a"), 2.0, 0.4, math.pi / 2)]
    return SimpleNamespace(rooms=[SimpleNamespace(name=n) for n in "abcd"], doorways=doors,
                           room_at=room_at)


def test_room_loops_are_a_cycle_basis_through_the_doorways():
    w = _grid_world()
    loops = room_loops(w, "a")
    assert len(loops) == world_loops(w) == 2
    as_names = [[(r, d.name) for r, d in loop] for loop in loops]
    # the tree from a takes ab, ad, then bc; bd closes a -> d -> b -> a (d first: bd's
    # rooms are listed d, b), ab2 closes a -> b -> a
    assert [("a", "ad"), ("d", "bd"), ("b", "ab")] in as_names
    assert [("a", "ab"), ("b", "ab2")] in as_names
    for loop in loops:  # each doorway leads from its room into the next room of the loop
        for i, (room, d) in enumerate(loop):
            nxt = loop[(i + 1) % len(loop)][0]
            assert set(d.rooms) == {room, nxt}
    no_loop = SimpleNamespace(rooms=w.rooms[:3], doorways=w.doorways[:2], room_at=w.room_at)
    assert room_loops(no_loop) == []


def test_loop_waypoints_lie_before_and_behind_each_doorway():
    w = _grid_world()
    loop = next(lp for lp in room_loops(w, "a") if len(lp) == 3)
    pts = loop_waypoints(w, loop, 0.5)
    assert pts.shape == (6, 2)
    rooms = [w.room_at(*p).name for p in pts]
    # a -> (ad) -> d, d -> (bd) -> b, b -> (ab) -> a
    assert rooms == ["a", "d", "d", "b", "b", "a"]
    assert np.allclose(pts[0], [1.0, 1.5]) and np.allclose(pts[1], [1.0, 2.5])
    assert np.allclose(pts[2], [3.0, 2.5]) and np.allclose(pts[3], [3.0, 1.5])
    assert np.allclose(pts[4], [2.5, 1.0]) and np.allclose(pts[5], [1.5, 1.0])
