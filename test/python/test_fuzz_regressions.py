"""Plain regression tests of the bugs the fuzz suite (test_fuzz_*.py) found, each with
the minimal failing example hypothesis reported (no hypothesis needed here)."""
from __future__ import annotations

import numpy as np
import pytest


def test_camera_beams_with_angles_that_do_not_line_up():
    # NaN increment: ValueError, a huge offset: OverflowError / IndexError from
    # move_base_server's /scan_costmap callback before; now no beam is the camera's
    from active_object_search.navigation.scan import camera_beams
    for cm_min, raw_min, inc in ((0.0, 0.0, float("nan")), (0.0, 1.0, 1e-310),
                                 (3.4028234663852886e+38, 0.0, 0.03125),
                                 (float("inf"), 0.0, 0.03125)):
        mask = camera_beams([1.0, 2.0], cm_min, [1.0, 5.0], raw_min, inc)
        assert mask.dtype == bool and not mask.any() and mask.shape == (2,)
    assert camera_beams([], 3.4028234663852886e+38, [], 0.0, 0.03125).shape == (0,)
    # lined-up scans are unchanged
    assert camera_beams([1.0, 2.0], 0.1, [1.0, 1.0, 5.0], 0.0, 0.1).tolist() == \
        [False, True]


def test_scan_trim_with_a_denormal_increment():
    # angle_increment 5e-324 with a 10 deg trim: OverflowError (an infinite beam count)
    # from filter_scan before; now the ValueError the scan_filter node counts as bad_scan
    from active_object_search.perception.scan_filter import (ScanFilterOptions,
                                                             filter_scan, trim_count)
    with pytest.raises(ValueError, match="too small"):
        trim_count(5e-324, 10.0)
    with pytest.raises(ValueError, match="too small"):
        filter_scan([1.0] * 10, 0.0, 5e-324, 0.1, 4.0, 0, ScanFilterOptions())
    assert trim_count(5e-324, 0.0) == 0


@pytest.mark.parametrize("inc", [0.0, -0.01, float("nan"), float("inf")])
def test_costmap_scan_checks_the_increment_without_a_trim(inc):
    # with trim_deg_each_side 0 (the default) costmap_scan took any increment: NaN gave a
    # NaN angle_min on /scan_costmap, 0 divided by zero in first_hits; now ValueError
    # (the scan_costmap node's bad_scan), as with a trim and in filter_scan
    from active_object_search.perception.scan_costmap import (ScanCostmapOptions,
                                                              costmap_scan)
    with pytest.raises(ValueError, match="angle_increment"):
        costmap_scan([1.0] * 10, 0.0, inc, 0.1, 4.0, np.array([[1.0, 0.0]]),
                     ScanCostmapOptions())


@pytest.mark.parametrize("angle_min", [float("nan"), float("inf"), 1e308])
def test_scan_cores_reject_non_finite_angles(angle_min):
    # angle_min NaN (a float32 field can hold it): filter_scan and costmap_scan returned
    # it, and /scan_filtered, /scan_costmap went out with a NaN angle_min; 1e308 with
    # beams after it overflowed angle_max to inf. Now ValueError (the nodes' bad_scan)
    from active_object_search.perception.scan_costmap import (ScanCostmapOptions,
                                                              costmap_scan)
    from active_object_search.perception.scan_filter import ScanFilterOptions, filter_scan
    with pytest.raises(ValueError, match="not finite as float32"):
        filter_scan([0.0] * 3, angle_min, 1e308, 0.0, 1.0, 0,
                    ScanFilterOptions(trim_deg_each_side=0.0))
    with pytest.raises(ValueError, match="not finite as float32"):
        costmap_scan([0.0] * 3, angle_min, 1e308, 0.02, 4.0, np.zeros((0, 2)),
                     ScanCostmapOptions())


def test_room_types_of_a_backend_without_place_categories():
    # no place categories and every room type unknown (-1): IndexError in
    # room_type_probabilities before; now the uniform distribution over the known types
    # (none here: all 0), as when the indoor mass is 0
    from active_object_search.perception.vision_postprocess import room_type_probabilities
    out = room_type_probabilities(np.zeros(0), np.full(60, -1))
    assert out.shape == (60,) and not out.any()
    assert room_type_probabilities([0.2, 0.6], [1, -1, 0]).tolist() == \
        pytest.approx([0.75, 0.0, 0.25])


@pytest.mark.parametrize("size", [(0, 0), (-1, 0), (640, 0)])
def test_postprocess_with_an_empty_image_size(size):
    # BackendOutput.image_size (0, 0): ZeroDivisionError in scale_boxes before; now
    # ValueError (the vision node counts a failed frame as processing_error)
    from active_object_search.core import vocab
    from active_object_search.perception.vision_postprocess import (BackendOutput,
                                                                    PostprocessOptions,
                                                                    postprocess)
    out = BackendOutput(np.zeros((0, 4)), np.zeros((0, 80)), np.ones(1), np.zeros(60, int),
                        size)
    with pytest.raises(ValueError, match="image of size"):
        postprocess(out, np.zeros((0, 0, 3)), vocab.objects().darknet_to_object_id,
                    PostprocessOptions(), np.random.default_rng(0))


@pytest.mark.parametrize("box", [[1e308, 0, 1e308, 5], [0, 0, 1e308, 5], [-1e308, 0, 3, 5]])
def test_high_confidence_object_of_a_huge_box(box):
    # a 0.95 box at x 1e308: scaled onto a wider cloud it overflowed to inf and
    # int(inf) raised OverflowError; a box reaching 1e308 put an object at x = +-inf on
    # /vision/high_confidence_objects. Now such a box gives no high-confidence object
    from active_object_search.core import vocab
    from active_object_search.perception.vision_postprocess import (BackendOutput,
                                                                    PostprocessOptions,
                                                                    postprocess)
    cloud = np.dstack(np.meshgrid(np.linspace(-1, 1, 6), np.linspace(-1, 1, 5))
                      + [np.full((5, 6), 2.0)])
    probs = np.zeros((1, 80))
    probs[0, 41] = 0.95                                  # cup
    out = BackendOutput(np.array([box], float), probs, np.ones(1), np.zeros(60, int),
                        (3, 5))
    res = postprocess(out, cloud, vocab.objects().darknet_to_object_id,
                      PostprocessOptions(min_box_depth_points=1), np.random.default_rng(0))
    assert res.object_positions.shape == (0, 3)
    out.boxes = np.array([[0.0, 0.0, 3.0, 5.0]])        # an ordinary box still counts
    res = postprocess(out, cloud, vocab.objects().darknet_to_object_id,
                      PostprocessOptions(min_box_depth_points=1), np.random.default_rng(0))
    assert res.object_positions.shape == (1, 3) and np.isfinite(res.object_positions).all()


@pytest.mark.parametrize("resolution, origin", [(0.1, [0.0, 0.0, float("nan")]),
                                                (float("inf"), [0.0, 0.0, 0.0]),
                                                (0.1, [float("-inf"), 0.0, 0.0])])
def test_service_map_with_non_finite_geometry(resolution, origin):
    # an ObjectProbabilityMap answer with origin z NaN (or an inf resolution) was
    # accepted and its probabilities silently fell off the navigation grid (all 0: the
    # search saw nothing to look for); now ValueError, the node's bad_service_map
    from active_object_search.planning.low_level.probability_2d import ProbabilityGrid3D
    with pytest.raises(ValueError, match="non-finite geometry"):
        ProbabilityGrid3D(resolution, origin, (1, 1, 1), [0.5])
    with pytest.raises(ValueError, match="non-finite geometry"):
        ProbabilityGrid3D(resolution, origin, (0, 0, 0), [])


@pytest.mark.parametrize("size", [(2 ** 32 - 1, 2 ** 32 - 1, 0), (2 ** 16, 2 ** 16, 0),
                                  (3, 2, 0)])
def test_informed_probability_of_a_grid_without_voxels(size):
    # ObjectProbabilityMap size (4294967295, 4294967295, 0) with no data: ValueError
    # "Maximum allowed dimension exceeded", (65536, 65536, 0) MemoryError (32 GiB)
    # from collapse in the search loop; now 0 everywhere, as for a small empty grid
    from active_object_search.navigation.grid import GridMap
    from active_object_search.planning.low_level.probability_2d import (
        ProbabilityGrid3D, informed_probability)
    from active_object_search.planning.low_level.search_object_map import SearchObjectMap
    grid3 = ProbabilityGrid3D(0.1, [0.0, 0.0, 0.0], size, [])
    out = informed_probability(grid3, SearchObjectMap(0.1, 0.01, 0.7, 0.005), 1,
                               GridMap(np.zeros((4, 3), np.int8), 0.05))
    assert out.shape == (4, 3) and not out.any()


def test_room_types_of_huge_place_scores():
    # place score 1e308 for all 60 room types: the sum overflowed to inf and the
    # "renormalised" room types were all 0 on /vision/result; now they sum to 1
    from active_object_search.perception.vision_postprocess import room_type_probabilities
    out = room_type_probabilities(np.array([1e308]), np.zeros(60, int))
    assert out.sum() == pytest.approx(1.0) and out[0] == pytest.approx(1 / 60)


def test_search_map_sample_beyond_the_voxel_keys():
    # a VisionResult sample at z 104858 m (2^20 voxels of 0.1 m) went into the voxel at
    # z -104857 m, one at z 209716 m into (0.05, 0.15, 0.85): the keys' 21 bits per axis
    # overflowed into the next axis. Now such samples are skipped and counted
    from active_object_search.planning.low_level.search_object_map import SearchObjectMap
    own = SearchObjectMap(0.1, 0.01, 0.7, 0.005)
    bad = own.integrate(np.array([[0.0, 0.0, 104858.0], [0.0, 0.0, 209716.0],
                                  [0.0, 0.0, 0.85]]), np.array([0.9, 0.9, 0.0]))
    assert bad == 2 and len(own.keys) == 1
    assert own.centres()[0] == pytest.approx([0.05, 0.05, 0.85])
    assert own.prob[0] < own.prior        # only the real, detection-free sample counted


def test_parameter_file_that_is_not_utf8(tmp_path):
    # a parameter file holding the byte 0x80: UnicodeDecodeError from load_yaml (and
    # options_from, load_options) before; now ParameterError naming the file
    from active_object_search.core.params import ParameterError, load_yaml
    path = tmp_path / "bad.yaml"
    path.write_bytes(b"\x80")
    with pytest.raises(ParameterError, match="not UTF-8 text"):
        load_yaml(str(path))


@pytest.mark.parametrize("text, words", [(b"$", "top level"), (b"[", "not valid YAML"),
                                         (b"\x80", "not UTF-8")])
def test_detection_range_file_errors(tmp_path, text, words):
    # a detection_ranges file "$" (a string at the top): AttributeError 'str' object
    # has no attribute 'get'; "[": a bare yaml ParserError; the byte 0x80:
    # UnicodeDecodeError. Now ParameterError, as for the other parameter files
    from active_object_search.core.detection_range import DetectionRanges
    from active_object_search.core.params import ParameterError
    path = tmp_path / "ranges.yaml"
    path.write_bytes(text)
    with pytest.raises(ParameterError, match=words):
        DetectionRanges.load(str(path))


def test_world_file_that_is_not_utf8(tmp_path):
    # a world file holding the byte 0x80: UnicodeDecodeError from load_world before
    # (the simulator and the vision node's sim backend expect WorldFormatError)
    from active_object_search.sim.world import WorldFormatError, load_world
    path = tmp_path / "w.yaml"
    path.write_bytes(b"name: w\n\x80")
    with pytest.raises(WorldFormatError, match="not UTF-8 text"):
        load_world(str(path))


@pytest.mark.parametrize("values", [1, [1, 2], "ab", 0.5])
def test_from_dict_of_something_that_is_no_mapping(values):
    # a YAML section that is a number or a list: TypeError ('int' object is not
    # iterable, cannot convert dictionary update sequence element) from from_dict, a
    # string: a bare ValueError; now ParameterError naming the options
    from active_object_search.core.params import ParameterError, from_dict
    from active_object_search.sim.options import CameraOptions
    with pytest.raises(ParameterError, match="CameraOptions: expected a mapping"):
        from_dict(CameraOptions, values)


@pytest.mark.parametrize("values", [{None: 1}, {1: 2}, {1: 2, "x": 3}])
def test_from_dict_with_keys_that_are_no_strings(values):
    # YAML keys null or 1: TypeError from joining (or sorting int with str) the unknown
    # names before; now the ParameterError that names them
    from active_object_search.core.params import ParameterError, from_dict
    from active_object_search.sim.options import CameraOptions
    with pytest.raises(ParameterError, match="unknown parameter"):
        from_dict(CameraOptions, values)


def test_options_from_a_section_that_is_no_mapping(tmp_path):
    # "scan_filter: 1.0" in config/perception.yaml: TypeError 'float' object is not
    # iterable from options_from (every perception node) before; now ParameterError
    from active_object_search.core.params import ParameterError
    from active_object_search.perception.options import options_from
    from active_object_search.perception.scan_filter import ScanFilterOptions
    path = tmp_path / "perception.yaml"
    path.write_text("scan_filter: 1.0\n")
    with pytest.raises(ParameterError, match="section scan_filter must be a mapping"):
        options_from(ScanFilterOptions, str(path), "scan_filter", {})


def test_load_options_from_a_file_with_a_number_as_section(tmp_path):
    # mapping.yaml reading "0: 0.0": TypeError while listing the sections that are
    # there (load_mapping, load_planning); now the ParameterError naming them
    from active_object_search.core.options import load_mapping
    from active_object_search.core.params import ParameterError
    path = tmp_path / "mapping.yaml"
    path.write_text("0: 0.0\n")
    with pytest.raises(ParameterError, match=r"no section 'mapping' \(sections: 0\)"):
        load_mapping(str(path))


def test_detection_range_without_a_far_limit():
    # near 0 (or 1), far .inf, a valid entry ("inf: no limit"): (inf - d) / (inf - near)
    # gave NaN weights, and the search's own map skipped every sample of that class as
    # malformed; now weight 1 (the limit), as for the default near = far = inf
    from active_object_search.core.detection_range import DetectionRanges, range_weight
    for near in (0.0, 1.0):
        assert range_weight(np.array([0.0, 0.5, 2.0, 1e9]), near, float("inf")).tolist() \
            == [1.0, 1.0, 1.0, 1.0]
    ranges = DetectionRanges({"spoon": {"near": 0.0, "far": float("inf")}})
    assert ranges.weight(next(iter(ranges.by_id)), np.array([0.5, 2.0])).tolist() == [1, 1]


def test_from_dict_with_an_integer_beyond_the_float_range():
    # min_translation: 1000...0 (400 digits) in YAML: OverflowError int too large to
    # convert to float from from_dict; now ParameterError naming the field
    from active_object_search.core.params import ParameterError, from_dict
    from active_object_search.perception.gating import MotionGateOptions
    with pytest.raises(ParameterError, match="min_translation: .* too large"):
        from_dict(MotionGateOptions, {"min_translation": 10 ** 400})


def test_detection_range_with_an_integer_beyond_the_float_range():
    # near: 1000...0 (400 digits) was accepted and the first weight raised OverflowError
    # in numpy; now ParameterError when the ranges are read
    from active_object_search.core.detection_range import DetectionRanges
    from active_object_search.core.params import ParameterError
    with pytest.raises(ParameterError, match="near must be a number"):
        DetectionRanges({"spoon": {"near": 10 ** 400, "far": 10 ** 400}})
    assert DetectionRanges({"spoon": {"near": 2, "far": float("inf")}}).by_id


def _minimal_world():
    return {"name": "box",
            "rooms": [{"name": "a", "room_type": "kitchen",
                       "polygon": [[0, 0], [4, 0], [4, 4], [0, 4]]},
                      {"name": "b", "room_type": "bedroom",
                       "polygon": [[4, 0], [7, 0], [7, 4], [4, 4]]}],
            "doorways": [{"name": "d", "rooms": ["a", "b"], "center": [4, 2],
                          "width": 0.8}]}


def test_world_doorway_room_that_is_a_list():
    # doorways[0].rooms [["a"], "b"]: TypeError unhashable type 'list' from the room
    # name check; now the WorldFormatError naming the field
    from active_object_search.sim.world import WorldFormatError, world_from_dict
    data = _minimal_world()
    data["doorways"][0]["rooms"] = [["a"], "b"]
    with pytest.raises(WorldFormatError, match=r"doorways\[0\].rooms\[0\]: unknown room"):
        world_from_dict(data, "test")


def test_world_with_unknown_keys_of_two_types():
    # a world with the unknown top-level keys '' and 0: TypeError ('<' between int and
    # str) while sorting them for the message; now the WorldFormatError listing both
    from active_object_search.sim.world import WorldFormatError, world_from_dict
    data = _minimal_world()
    data[""], data[0] = 0.0, 0.0
    with pytest.raises(WorldFormatError, match="unknown field"):
        world_from_dict(data, "test")


def test_scan_angles_beyond_float32():
    # angle_increment 3.4e38 (float32 max): angle_max 6.8e38 was returned, and
    # publishing /scan_filtered or /scan_costmap raised OverflowError (float too large
    # to pack with f format) in the node's callback; now ValueError (bad_scan)
    from active_object_search.perception.scan_costmap import (ScanCostmapOptions,
                                                              costmap_scan)
    from active_object_search.perception.scan_filter import ScanFilterOptions, filter_scan
    inc = 3.4028234663852886e+38
    with pytest.raises(ValueError, match="not finite as float32"):
        filter_scan([1.0] * 3, 0.0, inc, 0.0, 4.0, 0,
                    ScanFilterOptions(trim_deg_each_side=0))
    with pytest.raises(ValueError, match="not finite as float32"):
        costmap_scan([1.0] * 3, 0.0, inc, 0.02, 4.0, np.zeros((0, 2)), ScanCostmapOptions())


def test_world_with_an_integer_beyond_the_float_range():
    # rooms[0].polygon[0][0] 1000...0 (400 digits): OverflowError int too large to
    # convert to float from the world loader; now the WorldFormatError naming the field
    from active_object_search.sim.world import WorldFormatError, world_from_dict
    data = _minimal_world()
    data["rooms"][0]["polygon"][0][0] = 10 ** 400
    with pytest.raises(WorldFormatError, match=r"rooms\[0\].polygon\[0\]\[0\]: expected a "
                                               "finite number"):
        world_from_dict(data, "test")


@pytest.mark.parametrize("q", [(-2.0, 1e308, 1.3407807929942597e+154,
                                1.3407807929942597e+154), (0.0, 0.0, 0.0, 0.0)])
def test_room_transition_with_a_non_unit_quaternion(q):
    # RoomTransition.old_to_new with the rotation (-2, 1e308, 1.3e154, 1.3e154): yaw NaN
    # (inf - inf) went into the low-level planner's transitions; a zero quaternion gave
    # yaw 0. Now ValueError, the node's bad_transition, as pose_to_2d does for poses
    from geometry_msgs.msg import Quaternion, Transform, Vector3
    from active_object_search.planning.low_level.msg_conversion import transform_msg_to_2d
    with pytest.raises(ValueError, match="unit quaternion"):
        transform_msg_to_2d(Transform(Vector3(0.0, 0.0, 0.0), Quaternion(*q)))
    p = transform_msg_to_2d(Transform(Vector3(1.0, 2.0, 0.0), Quaternion(0, 0, 1.0, 0)))
    assert (p.x, p.y) == (1.0, 2.0) and abs(abs(p.theta) - np.pi) < 1e-9


def test_world_name_with_a_lone_surrogate(tmp_path):
    # a room named "\udc80" (valid YAML escape): accepted, and the next error naming the
    # rooms (or any log line with the name) raised UnicodeEncodeError when written out;
    # now the WorldFormatError naming the field, in plain ASCII
    from active_object_search.sim.world import WorldFormatError, load_world
    path = tmp_path / "w.yaml"
    path.write_text('name: w\nrooms:\n  - {name: "\\udc80", room_type: kitchen, '
                    'polygon: [[0, 0], [4, 0], [4, 4]]}\n')
    with pytest.raises(WorldFormatError, match=r"rooms\[0\].name: expected text") as err:
        load_world(str(path))
    str(err.value).encode("utf-8")
