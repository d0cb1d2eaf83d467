"""The simulated vision backend (thesis 7.1.1): visibility by ray casting, the distance
curve, motion blur, false positives and the place classification."""
import dataclasses
import math

import numpy as np
import pytest

from active_object_search import config_path
from active_object_search.core import vocab
from active_object_search.core.params import load_options
from active_object_search.perception.backend import Frame
from active_object_search.perception.sim_detector import (SimBackend, SimDetector,
                                                          SimDetectorOptions,
                                                          distance_factor)
from active_object_search.perception.vision_postprocess import (PostprocessOptions,
                                                                postprocess)
from active_object_search.sim.options import CameraOptions
from active_object_search.sim.scene import Scene
from active_object_search.sim.sensors import DepthCamera
from active_object_search.sim.world import world_from_dict

CAM = CameraOptions()          # mount (0.05, 0, 1.0), pitched 7.5 deg down


def two_rooms(objects):
    """A kitchen [0,4]x[0,4] and an office [4,8]x[0,4], a full wall between them."""
    return world_from_dict({
        "name": "two_rooms",
        "rooms": [{"name": "a", "room_type": "kitchen",
                   "polygon": [[0, 0], [4, 0], [4, 4], [0, 4]]},
                  {"name": "b", "room_type": "office",
                   "polygon": [[4, 0], [8, 0], [8, 4], [4, 4]]}],
        "objects": objects})


def detector(world, **changes):
    opts = load_options(SimDetectorOptions, config_path("sim_detector.yaml"), "sim_detector")
    opts = dataclasses.replace(opts, **changes)
    return SimDetector(Scene(world), DepthCamera(CAM), opts, np.random.default_rng(7))


def classes_of(det, x, y, yaw, turn=0.0, draws=1):
    frame = det.camera.render(det.scene, x, y, yaw)
    pose = det.camera.pose_in_world(x, y, yaw)
    found = []
    for _ in range(draws):
        _, probs, sources = det.detect_objects(frame.owner, frame.depth, pose, turn)
        found.append([det.scene.owners[s].name if s >= 0 else None for s in sources])
    return found


def test_distance_factor_hand_values():
    assert distance_factor(0.3, 0.6, 1.4) == 1.0
    assert distance_factor(1.0, 0.6, 1.4) == pytest.approx(0.5)
    assert distance_factor(1.2, 0.6, 1.4) == pytest.approx(0.25)
    assert distance_factor(1.5, 0.6, 1.4) == 0.0


def test_object_behind_a_wall_is_never_reported():
    objects = [
        {"name": "remote_b", "class": "remote", "position": [4.4, 2.0, 0.9],
         "size": [0.15, 0.05, 0.05]},
        {"name": "mouse_a", "class": "mouse", "position": [2.5, 1.6, 0.9],
         "size": [0.1, 0.06, 0.04]}]
    sure = {"near": 100.0, "far": 200.0, "p_max": 1.0, "c_max": 0.9}
    changes = dict(false_positives_per_image=0.0, duplicate=0.0, visibility_exponent=0.0,
                   profiles={"remote": sure, "mouse": sure})
    det = detector(two_rooms(objects), **changes)
    # the camera at x = 1.05: the remote is 3.35 m ahead, behind the wall at x = 4 but
    # inside the frustum and the 0.55-3.5 m depth range (optical z of its centre
    # 3.35 cos 7.5 deg + 0.1 sin 7.5 deg = 3.33 m); the mouse is in the same room,
    # 1.5 m ahead
    found = classes_of(det, 1.0, 2.0, 0.0, draws=40)
    assert all("remote_b" not in f for f in found)
    assert all("mouse_a" in f for f in found)
    # the same objects in one open room (no wall): the remote is seen, so it was the wall
    open_room = world_from_dict({
        "name": "open", "objects": objects,
        "rooms": [{"name": "a", "room_type": "kitchen",
                   "polygon": [[0, 0], [8, 0], [8, 4], [0, 4]]}]})
    found = classes_of(detector(open_room, **changes), 1.0, 2.0, 0.0, draws=10)
    assert all("remote_b" in f for f in found)
    # out of the frustum (robot facing away): never reported either
    assert all(f == [] for f in classes_of(det, 3.0, 2.0, math.pi, draws=10))


def spoon_world(distance):
    # the spoon at camera height, straight ahead of the camera at x = 0.05 + 1.0
    return two_rooms([{"name": "spoon_a", "class": "spoon",
                       "position": [1.05 + distance, 2.0, 0.99],
                       "size": [0.17, 0.17, 0.02]}])


@pytest.mark.parametrize("distance,expect", [(0.9, 0.6), (1.3, 0.3), (1.45, 0.15),
                                             (1.7, 0.0)])
def test_spoon_detection_rate_follows_the_distance_curve(distance, expect):
    # config: spoon near 1.0 m, far 1.6 m, p_max 0.6 -> rate 0.6 f(d) (visibility off):
    # 0.6 inside near, 0.6 (1.6 - d) / 0.6 between, 0 beyond far
    det = detector(spoon_world(distance), false_positives_per_image=0.0, duplicate=0.0,
                   visibility_exponent=0.0)
    found = classes_of(det, 1.0, 2.0, 0.0, draws=400)
    rate = np.mean(["spoon_a" in f for f in found])
    assert rate == pytest.approx(expect, abs=0.08)


def test_remote_is_detected_from_afar_and_cutlery_is_not():
    world = two_rooms([
        {"name": "remote_a", "class": "remote", "position": [3.2, 1.7, 0.95],
         "size": [0.17, 0.05, 0.03]},
        {"name": "fork_a", "class": "fork", "position": [3.2, 2.3, 0.95],
         "size": [0.17, 0.05, 0.03]}])
    det = detector(world, false_positives_per_image=0.0, duplicate=0.0)
    found = classes_of(det, 0.6, 2.0, 0.0, draws=200)      # both 2.6 m away
    assert np.mean(["remote_a" in f for f in found]) > 0.3
    assert not any("fork_a" in f for f in found)


def test_turning_fast_blurs_detections_away():
    world = two_rooms([{"name": "mouse_a", "class": "mouse", "position": [2.5, 2.0, 0.9],
                        "size": [0.1, 0.06, 0.04]}])
    det = detector(world, false_positives_per_image=0.0)
    assert all(f == [] for f in classes_of(det, 1.0, 2.0, 0.0, turn=1.0, draws=50))
    slow = classes_of(det, 1.0, 2.0, 0.0, turn=0.0, draws=50)
    assert np.mean(["mouse_a" in f for f in slow]) > 0.5


def test_false_positives_use_the_configured_classes():
    det = detector(two_rooms([]), false_positives_per_image=3.0)
    frame = det.camera.render(det.scene, 1.0, 2.0, 0.0)
    pose = det.camera.pose_in_world(1.0, 2.0, 0.0)
    allowed = {vocab.objects().lookup(n).darknet_index
               for n in det.options.false_positive_classes}
    n = 0
    images = 400
    for _ in range(images):
        boxes, probs, sources = det.detect_objects(frame.owner, frame.depth, pose, 0.0)
        assert sources == [-1] * len(sources)
        for p in probs:
            assert int(np.argmax(p)) in allowed
            assert p.max() <= det.options.false_positive_max_confidence
        n += len(probs)
    # Poisson(3) x 400 images: 1200, sigma sqrt(1200) = 34.6; +-4 sigma is +-11.5 %, so a
    # rate 0.85x or 1.15x the configured one fails (30 images at +-50 % passed 0.6x)
    assert abs(n - 3.0 * images) <= 4.0 * math.sqrt(3.0 * images), n


def test_places_kitchen_shares_with_kitchenette_and_wall_reads_as_closet():
    world = two_rooms([])
    det = detector(world)
    rt = vocab.room_types()
    frame = det.camera.render(det.scene, 0.5, 2.0, 0.0)     # looking across the kitchen
    p = det.place_probabilities(frame.owner, frame.depth, det.camera.pose_in_world(0.5, 2.0, 0.0))
    assert p.sum() == pytest.approx(1.0)
    assert int(np.argmax(p)) == rt.room_id("kitchen")
    assert p[rt.room_id("kitchen")] == pytest.approx(0.6, abs=0.1)
    similar = p[rt.room_id("kitchenette")] + p[rt.room_id("restaurant_kitchen")]
    assert similar == pytest.approx(0.3, abs=0.08)
    # 0.4 m in front of the wall at x = 4: mostly wall -> closet/corridor/shower/basement
    frame = det.camera.render(det.scene, 3.55, 2.0, 0.0)
    p = det.place_probabilities(frame.owner, frame.depth, det.camera.pose_in_world(3.55, 2.0, 0.0))
    assert int(np.argmax(p)) == rt.room_id("closet")
    wall = sum(p[rt.room_id(n)] for n in ("closet", "corridor", "shower", "basement"))
    assert wall > 0.6


def test_sim_backend_through_the_shared_postprocessing():
    world = two_rooms([{"name": "mouse_a", "class": "mouse", "position": [2.5, 2.0, 0.9],
                        "size": [0.1, 0.06, 0.04]}])
    det = detector(world, false_positives_per_image=0.0, duplicate=0.0,
                   profiles={"mouse": {"near": 5.0, "far": 9.0, "p_max": 1.0,
                                       "c_max": 0.99}},
                   visibility_exponent=0.0, confidence_sigma=0.0, confusion=0.0)
    cam_frame = det.camera.render(det.scene, 1.0, 2.0, 0.0)
    frame = Frame(cam_frame.rgb, cam_frame.points, 0.0, 0.0, (1.0, 2.0, 0.0))
    out = SimBackend(det).process(frame)
    res = postprocess(out, cam_frame.points, vocab.objects().darknet_to_object_id,
                      PostprocessOptions(samples=300), np.random.default_rng(0))
    mouse = vocab.objects().object_id("mouse")
    assert res.object_types.tolist() == [mouse]
    # the camera at (1.05, 2.0, 1.0) pitched 7.5 deg down sees the mouse's front face
    # (x = 2.45, centre height 0.92): its depth along the optical axis
    d = np.array([1.40, 0.0, -0.08])
    pitch = math.radians(7.5)
    z_optical = d[0] * math.cos(pitch) - d[2] * math.sin(pitch)
    assert res.object_positions[0, 2] == pytest.approx(z_optical, abs=0.02)
    assert res.object_positions[0, 0] == pytest.approx(0.0, abs=0.03)
    with pytest.raises(ValueError, match="true robot pose"):
        SimBackend(det).process(Frame(cam_frame.rgb, cam_frame.points, 0.0))


def test_confidence_falls_with_distance_and_rate_with_hidden_share():
    # remote profile near 2.5 m, far 4.5 m: at 3.4 m f = 0.55, so the detection rate
    # falls to 0.55 and the confidence to about sqrt(0.55) = 0.74 of the close-up values
    sure = {"near": 2.5, "far": 4.5, "p_max": 1.0, "c_max": 0.9}
    world = world_from_dict({
        "name": "long", "rooms": [{"name": "a", "room_type": "kitchen",
                                   "polygon": [[0, 0], [8, 0], [8, 4], [0, 4]]}],
        "objects": [{"name": "remote_a", "class": "remote", "position": [5.0, 2.0, 0.95],
                     "size": [0.2, 0.2, 0.1]}]})
    det = detector(world, false_positives_per_image=0.0, duplicate=0.0, confusion=0.0,
                   profiles={"remote": sure})
    oid = det.scene.owner_index("remote_a")

    def confidences(x):
        frame = det.camera.render(det.scene, x, 2.0, 0.0)
        pose = det.camera.pose_in_world(x, 2.0, 0.0)
        out = []
        for _ in range(300):
            _, probs, sources = det.detect_objects(frame.owner, frame.depth, pose, 0.0)
            out += [p.max() for p, s in zip(probs, sources) if s == oid]
        return np.array(out)
    near = confidences(3.95)                  # camera 1.0 m from the remote's centre
    far = confidences(1.55)                   # 3.4 m
    assert len(near) > 0.85 * 300
    assert len(far) == pytest.approx(0.55 * 300, abs=0.15 * 300)
    assert np.median(far) == pytest.approx(0.74 * np.median(near), abs=0.1)
    # half of a mouse hidden behind a box: detection rate ~ p_max v with v ~ 0.5
    world = two_rooms([{"name": "mouse_a", "class": "mouse", "position": [2.5, 2.0, 0.9],
                        "size": [0.1, 0.2, 0.1]}])
    world_hidden = world_from_dict({
        "name": "hidden",
        "rooms": [{"name": "a", "room_type": "kitchen",
                   "polygon": [[0, 0], [4, 0], [4, 4], [0, 4]]}],
        "furniture": [{"name": "blocker", "kind": "box", "center": [2.3, 1.95],
                       "size": [0.05, 0.1, 1.2]}],
        "objects": [{"name": "mouse_a", "class": "mouse", "position": [2.5, 2.0, 0.9],
                     "size": [0.1, 0.2, 0.1]}]})
    sure = {"mouse": {"near": 5.0, "far": 9.0, "p_max": 1.0, "c_max": 0.9}}
    rates = []
    for w in (world, world_hidden):
        d = detector(w, false_positives_per_image=0.0, duplicate=0.0, profiles=sure)
        rates.append(np.mean(["mouse_a" in f for f in classes_of(d, 1.0, 2.0, 0.0,
                                                                   draws=300)]))
    assert rates[0] > 0.85
    assert rates[1] == pytest.approx(0.5 * rates[0], abs=0.15)


def test_places_of_a_view_spanning_two_areas_are_mixed():
    # one room, its left half a kitchen area, its right half living room; the camera at
    # x = 4 looks along +y at the boundary, so each type fills half of the view: votes
    # 1/2 each (squaring keeps them equal), so each keeps own_share / 2 = 0.3 (7.1.1:
    # "mixed types when an image spans two areas"); from x = 2 the view is all kitchen
    world = world_from_dict({
        "name": "split", "rooms": [{
            "name": "a", "room_type": "living_room",
            "polygon": [[0, 0], [8, 0], [8, 4], [0, 4]],
            "areas": [{"room_type": "kitchen",
                       "polygon": [[0, 0], [4, 0], [4, 4], [0, 4]]}]}]})
    det = detector(world)
    rt = vocab.room_types()
    kitchen, living = rt.room_id("kitchen"), rt.room_id("living_room")

    def places(x):
        frame = det.camera.render(det.scene, x, 0.5, math.pi / 2)
        return det.place_probabilities(frame.owner, frame.depth,
                                       det.camera.pose_in_world(x, 0.5, math.pi / 2))
    p = places(4.0)
    assert p[kitchen] == pytest.approx(0.3, abs=0.08)
    assert p[living] == pytest.approx(0.3, abs=0.08)
    p = places(2.0)
    assert p[kitchen] == pytest.approx(0.6, abs=0.1)
    assert p[living] < 0.1
