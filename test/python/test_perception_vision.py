"""Vision post-processing (thesis 5.4.1, 5.4.2, 6.4.3), motion gating and the one-slot
buffer (6.4)."""
import math
import threading

import numpy as np
import pytest

from active_object_search.core import vocab
from active_object_search.perception.gating import (LatestSlot, MotionGate,
                                                    MotionGateOptions, angular_velocity)
from active_object_search.perception.vision_postprocess import (
    BackendOutput, Intrinsics, PostprocessOptions, high_confidence_objects,
    intrinsics_from_cloud, max_over_boxes, postprocess, relevant_detections,
    room_type_probabilities, sample_valid_pixels, scale_boxes)


def pinhole_cloud(h=48, w=64, fx=50.0, fy=50.0, cx=32.0, cy=24.0, depth=2.0):
    """Organized optical-frame cloud of a plane at z = depth (pixel centres c + 0.5)."""
    v, u = np.mgrid[0:h, 0:w] + 0.5
    z = np.full((h, w), depth)
    return np.stack([(u - cx) / fx * z, (v - cy) / fy * z, z], axis=2).astype(np.float32)


def test_room_types_renormalised_over_the_indoor_categories():
    p = np.zeros(10)
    p[[1, 4, 7]] = [0.2, 0.1, 0.3]        # 0.4 of the mass is on outdoor categories
    out = room_type_probabilities(p, [4, 1, -1, 7])
    np.testing.assert_allclose(out, [0.1 / 0.6, 0.2 / 0.6, 0.0, 0.3 / 0.6], rtol=1e-6)
    np.testing.assert_allclose(room_type_probabilities(np.zeros(10), [4, 1, -1, 7]),
                               [1 / 3, 1 / 3, 0, 1 / 3], rtol=1e-6)
    with pytest.raises(ValueError):
        room_type_probabilities([np.nan, 1.0], [0, 1])


def test_places205_room_type_indices_cover_all_60_types():
    rt = vocab.room_types()
    p = np.zeros(205)
    p[rt.places205["kitchen"]] = 0.5
    p[rt.places205["abbey"]] = 0.5            # outdoor: removed
    out = room_type_probabilities(p, rt.places205_indices)
    assert out.shape == (60,)
    assert out[rt.room_id("kitchen")] == pytest.approx(1.0)


def test_relevant_detections_drop_unused_classes_and_unlikely_boxes():
    objs = vocab.objects()
    mapping = objs.darknet_to_object_id
    probs = np.zeros((3, 80))
    spoon = objs.darknet_index(objs.object_id("spoon"))
    unused = [i for i, m in enumerate(mapping) if m < 0][0]
    probs[0, spoon] = 0.7
    probs[1, unused] = 0.99                   # only an unused class: dropped
    probs[2, spoon] = 1e-6                    # nothing above 1e-5: dropped
    boxes = np.array([[0, 0, 10, 10], [1, 1, 5, 5], [2, 2, 3, 3]], float)
    b, p = relevant_detections(boxes, probs, mapping, 1e-5)
    assert b.tolist() == [[0, 0, 10, 10]]
    assert p.shape == (1, 61)
    assert p[0, objs.object_id("spoon")] == pytest.approx(0.7)
    assert p.sum() == pytest.approx(0.7)


def test_sampling_draws_only_valid_pixels_without_repeats():
    valid = np.zeros((10, 10), bool)
    valid[2, 3] = valid[7, 1] = valid[9, 9] = True
    rows, cols = sample_valid_pixels(valid, 100, np.random.default_rng(1))
    assert sorted(zip(rows.tolist(), cols.tolist())) == [(2, 3), (7, 1), (9, 9)]
    rows, cols = sample_valid_pixels(np.ones((20, 20), bool), 50, np.random.default_rng(2))
    assert len(set(zip(rows.tolist(), cols.tolist()))) == 50


def test_max_over_overlapping_boxes_per_class():
    # two boxes overlap on columns 4..5; class 0: 0.3 in A, 0.8 in B; class 1: 0.6 in A
    boxes = np.array([[0, 0, 6, 4], [4, 0, 10, 4]], float)
    probs = np.array([[0.3, 0.6], [0.8, 0.1]], np.float32)
    rows = np.array([1, 1, 1, 3])
    cols = np.array([1, 4, 8, 11])            # in A, in both, in B, in none
    out = max_over_boxes(rows, cols, boxes, probs)
    np.testing.assert_allclose(out, [[0.3, 0.6], [0.8, 0.6], [0.8, 0.1], [0.0, 0.0]])


def test_intrinsics_fitted_from_the_cloud():
    k = intrinsics_from_cloud(pinhole_cloud(fx=60.0, fy=55.0, cx=30.0, cy=20.0))
    assert (k.fx, k.fy, k.cx, k.cy) == pytest.approx((60.0, 55.0, 30.0, 20.0), rel=1e-5)


def test_high_confidence_object_at_median_depth_along_box_centre_ray():
    cloud = pinhole_cloud(depth=3.0)
    cloud[10:20, 40:50, :] = pinhole_cloud(depth=1.5)[10:20, 40:50, :]   # the object
    cloud[10, 40:50] = np.nan
    k = Intrinsics(50.0, 50.0, 32.0, 24.0)
    # the box reaches 2 columns past the object: 90 valid object pixels at 1.5 m and 20
    # of the wall behind at 3.0 m; the median is 1.5 m, the mean would be 1.77 m
    boxes = np.array([[40, 10, 52, 20], [0, 0, 10, 10]], float)
    probs = np.zeros((2, 61), np.float32)
    probs[0, 7] = 0.95
    probs[1, 3] = 0.89                          # below 0.9: not reported
    pos, types, conf = high_confidence_objects(boxes, probs, cloud, k, PostprocessOptions())
    assert types.tolist() == [7]
    assert conf[0] == pytest.approx(0.95)
    # box centre (46, 15): direction ((46 - 32) / 50, (15 - 24) / 50, 1) * 1.5
    np.testing.assert_allclose(pos[0], [14 / 50 * 1.5, -9 / 50 * 1.5, 1.5], rtol=1e-5)


def test_postprocess_end_to_end_with_scaled_boxes():
    objs = vocab.objects()
    rt = vocab.room_types()
    cloud = pinhole_cloud(h=48, w=64, depth=2.0)
    cloud[:24] = np.nan                         # top half has no depth
    cup = objs.object_id("cup")
    probs = np.zeros((1, 80))
    probs[0, objs.darknet_index(cup)] = 0.5
    # a box over the image's right half at double resolution (128 x 96 image)
    out = BackendOutput(np.array([[64.0, 0.0, 128.0, 96.0]]), probs,
                        np.eye(205)[rt.places205["office"]], np.array(rt.places205_indices),
                        (128, 96))
    res = postprocess(out, cloud, objs.darknet_to_object_id,
                      PostprocessOptions(samples=200), np.random.default_rng(0))
    assert res.sample_points.shape == (200, 3)
    assert np.isfinite(res.sample_points).all()
    assert (res.sample_points[:, 1] >= 0).all()          # only the lower half (valid)
    right = res.sample_points[:, 0] > 0.0                # x > 0: right of cx = 32
    assert (res.sample_probabilities[right, cup] == pytest.approx(0.5))
    assert (res.sample_probabilities[~right] == 0).all()
    assert res.room_type_probabilities[rt.room_id("office")] == pytest.approx(1.0)
    assert res.object_positions.shape == (0, 3)
    np.testing.assert_allclose(scale_boxes(np.array([[64, 0, 128, 96]]), (128, 96), (48, 64)),
                               [[32, 0, 64, 48]])


def test_motion_gate_thresholds_of_section_6_4():
    gate = MotionGate(MotionGateOptions())
    assert gate.check((0.0, 0.0, 0.0))            # the first image is processed
    assert not gate.check((0.29, 0.0, 0.0))       # 0.29 m < 0.3 m
    assert gate.check((0.3, 0.0, 0.0))            # 0.3 m
    assert not gate.check((0.3, 0.0, 0.09))       # 0.09 rad < 0.1 rad
    assert gate.check((0.3, 0.0, 0.1))
    assert not gate.check((5.0, 0.0, 0.1), turn_rate=0.51)   # turning too fast
    assert gate.check((5.0, 0.0, 0.1), turn_rate=-0.5)
    assert gate.rejected_still == 2 and gate.rejected_turning == 1
    # rotation wraps around +-pi
    gate2 = MotionGate(MotionGateOptions())
    gate2.check((0, 0, math.pi - 0.02))
    assert not gate2.check((0, 0, -math.pi + 0.02))   # only 0.04 rad apart
    assert angular_velocity(math.pi - 0.05, -math.pi + 0.05, 0.2) == pytest.approx(0.5)


def test_motion_gate_revert_after_a_dropped_frame():
    gate = MotionGate(MotionGateOptions())
    assert gate.check((0.0, 0.0, 0.0))
    assert gate.check((1.0, 0.0, 0.0))
    gate.revert((1.0, 0.0, 0.0))                  # dropped: (0, 0, 0) is the reference again
    assert not gate.check((0.2, 0.0, 0.0))        # 0.2 m from (0, 0, 0)
    assert gate.check((1.0, 0.0, 0.0))            # 1 m from it
    first = MotionGate(MotionGateOptions())
    assert first.check((2.0, 2.0, 0.0))
    first.revert((2.0, 2.0, 0.0))                 # the very first frame was dropped
    assert first.check((2.0, 2.0, 0.0))           # standing still, it is processed again
    late = MotionGate(MotionGateOptions())
    late.check((0.0, 0.0, 0.0))
    late.check((1.0, 0.0, 0.0))
    late.revert((0.0, 0.0, 0.0))                  # a later image passed since: no change
    assert not late.check((1.1, 0.0, 0.0))


def test_motion_gate_reference_is_the_image_taken_not_one_overwritten():
    # the vision node: the receiving thread checks without committing and puts passing
    # images into a LatestSlot; the processing thread commits what it takes. An image
    # overwritten in the slot was never processed, so it must not be the reference.
    gate, slot, processed = MotionGate(MotionGateOptions()), LatestSlot(), []

    def arrive(pose):
        if gate.check(pose, commit=False):
            slot.put(pose)

    def take():
        pose = slot.take(timeout=0.01)
        if pose is not None:
            gate.commit(pose)
            processed.append(pose)

    arrive((0.0, 0.0, 0.0))
    take()                                        # A processed
    arrive((0.0, 0.0, 0.12))                      # B: 0.12 rad from A, waits (busy)
    arrive((0.0, 0.0, 0.01))                      # C: 0.11 rad from B, 0.01 from A
    take()
    assert processed == [(0.0, 0.0, 0.0), (0.0, 0.0, 0.12)]   # C did not replace B
    arrive((0.0, 0.0, 0.2))                       # D: 0.08 rad from B: not enough
    arrive((0.35, 0.0, 0.2))                      # E: 0.35 m from B
    take()
    assert processed[-1] == (0.35, 0.0, 0.2) and slot.overwritten == 0
    for a, b in zip(processed, processed[1:]):   # every pair the gate's spacing apart
        assert (math.hypot(b[0] - a[0], b[1] - a[1]) >= 0.3
                or abs(b[2] - a[2]) >= 0.1 - 1e-12)
    # with commit on check (the old wiring) the same arrivals processed A and C
    old, kept = MotionGate(MotionGateOptions()), []
    for pose in [(0.0, 0.0, 0.0), (0.0, 0.0, 0.12), (0.0, 0.0, 0.01)]:
        if old.check(pose):
            kept = kept[:1] + [pose] if kept else [pose]
    assert kept == [(0.0, 0.0, 0.0), (0.0, 0.0, 0.01)]


def test_latest_slot_keeps_only_the_newest_item():
    slot = LatestSlot()
    slot.put(1)
    slot.put(2)
    assert slot.overwritten == 1
    assert slot.take(timeout=0.01) == 2
    assert slot.take(timeout=0.01) is None
    got = []
    t = threading.Thread(target=lambda: got.append(slot.take(timeout=5.0)))
    t.start()
    slot.put(3)
    t.join(5.0)
    assert got == [3]


def test_latest_slot_close_wakes_a_waiting_take():
    # the vision node's processing thread waits without a timeout; shutdown closes it
    slot = LatestSlot()
    got = []
    t = threading.Thread(target=lambda: got.append(slot.take()))
    t.start()
    slot.close()
    t.join(5.0)                      # a bound on a hang, not a speed check
    assert not t.is_alive() and got == [None] and slot.closed
    slot.put(4)                      # an item put after close is still handed out once
    assert slot.take() == 4 and slot.take() is None
