"""Per-class detection ranges (core.detection_range) and their use in the search's own
object map: hand-worked numbers."""
import math

import numpy as np
import pytest

from active_object_search.core import vocab
from active_object_search.core.detection_range import (ClassRange, DetectionRanges,
                                                       attenuated_miss, blur_weight,
                                                       kernel_ranges, range_weight)
from active_object_search.core.params import ParameterError
from active_object_search.planning.low_level.search_object_map import SearchObjectMap


def test_range_weight_is_one_then_linear_then_zero():
    d = [0.3, 0.6, 1.0, 1.2, 1.4, 2.0]
    # near 0.6, far 1.4: (1.4 - d) / 0.8 between
    assert range_weight(d, 0.6, 1.4) == pytest.approx([1.0, 1.0, 0.5, 0.25, 0.0, 0.0])
    # near == far: a step
    assert range_weight([3.4, 3.5, 3.6], 3.5, 3.5) == pytest.approx([1.0, 1.0, 0.0])


def test_attenuated_miss_moves_only_misses_towards_the_prior():
    # prior 0.01, V_miss term 0.005 at weight 0.5 -> 0.01 + 0.5 * (0.005 - 0.01) = 0.0075
    out = attenuated_miss([0.005, 0.005, 0.005, 0.7], [1.0, 0.5, 0.0, 0.0], 0.01)
    assert out == pytest.approx([0.005, 0.0075, 0.01, 0.7])


def test_shipped_ranges_and_defaults():
    r = DetectionRanges.load()
    objs = vocab.objects()
    spoon = objs.object_id("spoon")
    assert (r.of(spoon).near, r.of(spoon).far) == (1.0, 1.6)
    person = objs.object_id("person")           # not listed: the camera's range
    assert (r.of(person).near, r.of(person).far) == (3.5, 3.5)
    assert r.weight(spoon, [1.3])[0] == pytest.approx(0.5)     # (1.6 - 1.3) / 0.6
    # darknet spelling of a listed COCO name
    r2 = DetectionRanges({"diningtable": {"near": 1.0, "far": 2.0}})
    assert r2.of(objs.object_id("dining table")).far == 2.0
    # nothing configured: no attenuation at any distance
    assert DetectionRanges().weight(spoon, [100.0])[0] == 1.0


@pytest.mark.parametrize("entries, message", [
    ({"spork": {"near": 1.0, "far": 2.0}}, "spork"),
    ({"spoon": {"near": 2.0, "far": 1.0}}, "far (1) below near (2)"),
    ({"spoon": {"near": 1.0}}, "exactly near and far"),
    ({"spoon": {"near": float("nan"), "far": 1.0}}, "number >= 0"),
    ({"default": {"near": -1.0, "far": 1.0}}, ">= 0"),
])
def test_bad_entries_name_the_problem(entries, message):
    with pytest.raises(ParameterError, match="detection_ranges.*" + message.replace(
            "(", r"\(").replace(")", r"\)")):
        DetectionRanges(entries)


def test_kernel_ranges_cut_to_the_class():
    # kernel full range 1.5 m, camera 3.5 m
    assert kernel_ranges(ClassRange(0.6, 1.4), 1.5, 3.5) == (0.6, 1.4)
    assert kernel_ranges(ClassRange(3.5, 3.5), 1.5, 3.5) == (1.5, 3.5)
    assert kernel_ranges(ClassRange(2.5, 4.5), 1.5, 3.5) == (1.5, 3.5)
    assert kernel_ranges(ClassRange(math.inf, math.inf), 1.5, 3.5) == (1.5, 3.5)


def eq53(prev, ism, prior):
    yes = ism * prev / prior
    no = (1 - ism) * (1 - prev) / (1 - prior)
    return yes / (yes + no)


def test_search_map_scales_misses_and_counts_by_the_weight():
    m = SearchObjectMap(0.1, 0.01, 0.7, 0.005)
    pts = np.array([[0.05, 0.05, 0.75], [1.05, 0.05, 0.75], [2.05, 0.05, 0.75]])
    # three detection-free samples in three voxels at weights 1, 0.5, 0
    m.integrate(pts, np.zeros(3), np.array([1.0, 0.5, 0.0]))
    keys_order = np.argsort(m.centres()[:, 0])
    prob = m.prob[keys_order]
    counts = m.counts[keys_order]
    # weight 1: ISM 0.005 -> Eq. 5.3 from the prior gives exactly 0.005
    # weight 0.5: ISM 0.0075 -> 0.0075; weight 0: the prior, nothing learnt
    assert prob == pytest.approx([0.005, 0.0075, 0.01])
    assert counts == pytest.approx([1.0, 0.5, 0.0])
    # a second identical image: Eq. 5.3 twice
    m.integrate(pts, np.zeros(3), np.array([1.0, 0.5, 0.0]))
    prob = m.prob[keys_order]
    assert prob == pytest.approx([eq53(0.005, 0.005, 0.01), eq53(0.0075, 0.0075, 0.01),
                                  0.01])
    assert prob[1] == pytest.approx(0.0056215, abs=1e-7)   # worked by hand
    assert m.counts[keys_order] == pytest.approx([2.0, 1.0, 0.0])


def test_search_map_keeps_a_far_detection():
    m = SearchObjectMap(0.1, 0.01, 0.7, 0.005)
    # p = 0.5 beyond the class' range: ISM 0.7 * 0.5 + 0.005 * 0.5 = 0.3525, untouched
    m.integrate(np.array([[0.05, 0.05, 0.75]]), np.array([0.5]), np.array([0.0]))
    assert m.prob[0] == pytest.approx(eq53(0.01, 0.3525, 0.01))
    assert m.prob[0] == pytest.approx(0.3525)


def test_search_map_rejects_mismatched_weights():
    m = SearchObjectMap(0.1, 0.01, 0.7, 0.005)
    with pytest.raises(ValueError, match="2 weights"):
        m.integrate(np.zeros((3, 3)), np.zeros(3), np.ones(2))


def test_coverage_range_is_cut_to_the_class():
    from active_object_search.core.detection_range import coverage_range
    # the thesis' 2.2 m of a 3.5 m camera (6.7.4): in view to 3.5 m, 1.3 m behind
    assert coverage_range(ClassRange(3.5, 3.5), 2.2, 3.5) == pytest.approx((3.5, 1.3))
    # seen farther than the camera reaches: the camera's range
    assert coverage_range(ClassRange(2.5, 4.5), 2.2, 3.5) == pytest.approx((3.5, 1.3))
    # spoon, far 1.4: 1.4 and 1.4 * (1 - 2.2 / 3.5) = 0.52
    assert coverage_range(ClassRange(0.6, 1.4), 2.2, 3.5) == pytest.approx((1.4, 0.52))


def test_detection_rates_per_class_with_a_default():
    from active_object_search.core import vocab
    objs = vocab.objects()
    r = DetectionRanges({"spoon": {"near": 1.0, "far": 1.6}},
                        {"default": 0.85, "spoon": 0.6})
    assert r.rate(objs.object_id("spoon")) == 0.6
    assert r.rate(objs.object_id("mouse")) == 0.85
    # without the section every rate is 1 (the figure 5.19 kernel's assumption)
    assert DetectionRanges({}).rate(objs.object_id("spoon")) == 1.0
    for bad in ({"spoon": 0.0}, {"spoon": 1.2}, {"spoon": True}, {"spoon": "x"},
                {"spoon": 10 ** 400}, {"default": float("nan")}):
        with pytest.raises(ParameterError, match="detection_rates"):
            DetectionRanges({}, bad)
    with pytest.raises(ParameterError, match="detection_rates"):
        DetectionRanges({}, {"spork": 0.5})
    with pytest.raises(ParameterError, match="detection_rates"):
        DetectionRanges({}, [0.5])


def test_shipped_detection_rates_mirror_the_simulated_detector():
    # the planner's rates are the simulated detector's p_max (its calibration here)
    import yaml
    from active_object_search import config_path
    from active_object_search.core import vocab
    objs = vocab.objects()
    sim = yaml.safe_load(open(config_path("sim_detector.yaml")))["sim_detector"]
    shipped = DetectionRanges.load()
    for name, prof in sim["profiles"].items():
        if name in ("spoon", "fork", "knife", "remote", "mouse", "cell phone",
                    "wine glass", "scissors", "toothbrush"):
            assert shipped.rate(objs.object_id(name)) == prof["p_max"], name
    assert shipped.default_rate == sim["default"]["p_max"]


def test_blur_weight_falls_linearly_with_the_turn_rate():
    assert blur_weight(0.0, 1.0) == 1.0
    assert blur_weight(0.47, 1.0) == pytest.approx(0.53)
    assert blur_weight(-0.25, 0.5) == pytest.approx(0.5)       # either direction
    assert blur_weight(1.5, 1.0) == 0.0
    assert blur_weight(math.nan, 1.0) == 1.0                   # unknown: a full miss
    assert blur_weight(0.4, math.inf) == 1.0
    # without the section: no blur
    assert DetectionRanges({}).blur(0.5) == 1.0
    assert DetectionRanges({}, None, 1.0).blur(0.3) == pytest.approx(0.7)
    for bad in (0.0, -1.0, True, "x", float("nan"), 10 ** 400):
        with pytest.raises(ParameterError, match="detection_blur"):
            DetectionRanges({}, None, bad)


def test_detection_blur_section_is_loaded_and_checked(tmp_path):
    f = tmp_path / "ranges.yaml"
    f.write_text("detection_ranges:\n  default: {near: 3.5, far: 3.5}\n"
                 "detection_blur:\n  rate: 2.0\n")
    assert DetectionRanges.load(str(f)).blur(0.5) == pytest.approx(0.75)
    f.write_text("detection_ranges:\n  default: {near: 3.5, far: 3.5}\n"
                 "detection_blur:\n  rate: 2.0\n  extra: 1\n")
    with pytest.raises(ParameterError, match="detection_blur needs exactly rate"):
        DetectionRanges.load(str(f))


def test_blurred_misses_need_more_images_to_search_a_voxel():
    # spoon rate 0.6, searched at a miss probability of 0.02: 5 sharp images
    # (0.4^4 = 0.0256, 0.4^5 = 0.0102), but at 0.47 rad/s (b = 0.53, r b = 0.318) 11
    # (0.682^10 = 0.0217, 0.682^11 = 0.0148)
    def images_until_searched(weight):
        m = SearchObjectMap(0.1, 0.01, 0.7, 0.3, detection_rate=0.6, miss_probability=0.02)
        n = 0
        while n == 0 or not m.exhausted(20)[0]:
            m.integrate(np.array([[0.05, 0.05, 0.05]]), np.array([0.0]), np.array([weight]))
            n += 1
        return n
    assert images_until_searched(1.0) == 5
    assert images_until_searched(blur_weight(0.47, 1.0)) == 11


def test_shipped_blur_rate_mirrors_the_simulated_detector():
    import yaml
    from active_object_search import config_path
    sim = yaml.safe_load(open(config_path("sim_detector.yaml")))["sim_detector"]
    assert DetectionRanges.load().blur_rate == sim["blur_rate"]
