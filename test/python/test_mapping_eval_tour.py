"""mapping_benchmark --tour's checks without ROS: room-to-room crossings of a drive, the
ones not made back, and the runner's hybrid-map line picked out of its output."""
from active_object_search.mapping_eval.benchmark import (hybrid_line, not_crossed_back,
                                                         room_crossings)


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
