"""The thesis' KB pipeline (5.3): a place classifier over COCO-annotated images, then
Eq. 5.1, on a tiny dataset made here with fixed place probabilities."""
from __future__ import annotations

import json

import cv2
import numpy as np
import pytest

from active_object_search.core.vocab import objects, room_types
from active_object_search.kb import cli
from active_object_search.kb.coco import (kb_sums_from_coco, read_coco_annotations,
                                          room_type_probabilities)
from active_object_search.kb.matrix_io import read_matrix
from active_object_search.kb.sources import KbSourceError

ROOMS = room_types()
KITCHEN, BEDROOM, OFFICE = (ROOMS.room_id(n) for n in ("kitchen", "bedroom", "office"))


def fixed_probabilities(kitchen: float, bedroom: float, office: float) -> np.ndarray:
    p = np.zeros(len(ROOMS))
    p[[KITCHEN, BEDROOM, OFFICE]] = [kitchen, bedroom, office]
    return p


# each image is a flat colour; the test classifier reads the colour back to its
# fixed place probabilities
IMAGES = {
    "a.png": ((10, 0, 0), fixed_probabilities(0.6, 0.4, 0.0), ["spoon", "cup"]),
    "b.png": ((20, 0, 0), fixed_probabilities(0.3, 0.2, 0.5), ["laptop", "cup", "cup"]),
    "c.png": ((30, 0, 0), fixed_probabilities(0.0, 1.0, 0.0), ["bed"]),
    "d.png": ((40, 0, 0), fixed_probabilities(0.0, 0.0, 1.0), ["laptop", "car"]),
}
BY_RED = {colour[0]: probs for colour, probs, _ in IMAGES.values()}


def classifier(image: np.ndarray) -> np.ndarray:
    assert image.dtype == np.uint8 and image.ndim == 3 and image.shape[2] == 3
    return BY_RED[int(image[0, 0, 0])]  # RGB order: red first


@pytest.fixture()
def dataset(tmp_path):
    images_dir = tmp_path / "images"
    images_dir.mkdir()
    coco = {"images": [], "annotations": [], "categories": []}
    names = sorted({n for _, _, objs in IMAGES.values() for n in objs})
    for cid, name in enumerate(names, start=1):
        coco["categories"].append({"id": cid * 3, "name": name})
    cat_id = {c["name"]: c["id"] for c in coco["categories"]}
    for iid, (fname, (rgb, _, objs)) in enumerate(sorted(IMAGES.items()), start=7):
        cv2.imwrite(str(images_dir / fname), np.full((6, 8, 3), rgb[::-1], np.uint8))
        coco["images"].append({"id": iid, "file_name": fname, "width": 8, "height": 6})
        for name in objs:
            coco["annotations"].append({"id": len(coco["annotations"]) + 1,
                                        "image_id": iid, "category_id": cat_id[name],
                                        "bbox": [0, 0, 2, 2]})
    path = tmp_path / "instances.json"
    path.write_text(json.dumps(coco))
    return path, images_dir


def hand_kb():
    """Eq. 5.1 worked out by hand for the four images."""
    kb = np.full((len(ROOMS), len(objects())), np.nan)
    o = objects().object_id
    # kitchen: weights 0.6 (a), 0.3 (b); sum 0.9
    kb[KITCHEN] = 0.0
    kb[KITCHEN, o("spoon")] = 0.6 / 0.9
    kb[KITCHEN, o("cup")] = (0.6 + 0.3) / 0.9
    kb[KITCHEN, o("laptop")] = 0.3 / 0.9
    # bedroom: 0.4 (a), 0.2 (b), 1.0 (c); sum 1.6
    kb[BEDROOM] = 0.0
    kb[BEDROOM, o("spoon")] = 0.4 / 1.6
    kb[BEDROOM, o("cup")] = 0.6 / 1.6
    kb[BEDROOM, o("laptop")] = 0.2 / 1.6
    kb[BEDROOM, o("bed")] = 1.0 / 1.6
    # office: 0.5 (b), 1.0 (d); sum 1.5 (the car is not a used class)
    kb[OFFICE] = 0.0
    kb[OFFICE, o("cup")] = 0.5 / 1.5
    kb[OFFICE, o("laptop")] = 1.5 / 1.5
    return kb


def test_annotations_give_presence(dataset):
    path, _ = dataset
    ann = read_coco_annotations(str(path))
    assert ann.file_names == ("a.png", "b.png", "c.png", "d.png")
    o = objects().object_id
    assert ann.presence[1, o("cup")] == 1.0
    assert ann.presence.sum() == 6.0  # 2 + 2 (cup twice counts once) + 1 + 1 (car unused)


def test_classifier_pipeline_is_eq_5_1(dataset):
    path, images_dir = dataset
    sums = kb_sums_from_coco(read_coco_annotations(str(path)), str(images_dir),
                             classifier=classifier)
    assert sums.dropped == ()
    np.testing.assert_allclose(sums.denominator[[KITCHEN, BEDROOM, OFFICE]], [0.9, 1.6, 1.5])
    ok = sums.denominator > 0
    kb = np.full(sums.numerator.shape, np.nan)
    kb[ok] = sums.numerator[ok] / sums.denominator[ok, None]
    np.testing.assert_allclose(kb, hand_kb(), rtol=1e-12)


def test_unreadable_image_is_dropped(dataset):
    path, images_dir = dataset
    (images_dir / "c.png").write_bytes(b"not an image")
    sums = kb_sums_from_coco(read_coco_annotations(str(path)), str(images_dir),
                             classifier=classifier)
    assert sums.dropped == ("c.png",)
    np.testing.assert_allclose(sums.denominator[BEDROOM], 0.6)


def test_places205_output_is_cut_to_indoor_types_not_renormalised():
    raw = np.zeros(len(ROOMS.places205))
    raw[ROOMS.places205_indices[KITCHEN]] = 0.3
    raw[ROOMS.places205_indices[OFFICE]] = 0.1
    raw[[i for i in range(raw.size) if i not in ROOMS.places205_indices][0]] = 0.6
    p = room_type_probabilities(raw)
    assert p.shape == (60,)
    # Eq. 5.1 takes P_i(r) as the CNN gives it: 0.6 went to an outdoor place
    np.testing.assert_allclose(p[[KITCHEN, OFFICE]], [0.3, 0.1])
    assert p.sum() == pytest.approx(0.4)


def test_mostly_outdoor_image_weighs_little_in_eq_5_1():
    # image 1: kitchen 0.9 with a spoon; image 2: kitchen 0.1, outdoor 0.9, with a spoon
    # and a cup. Eq. 5.1: KB[kitchen, cup] = (0.1 * 1) / (0.9 + 0.1) = 0.1,
    # KB[kitchen, spoon] = 1. Renormalising image 2 to kitchen 1.0 gave 1 / 1.9 = 0.53.
    from active_object_search.kb.coco import CocoAnnotations
    outdoor = [i for i in range(len(ROOMS.places205)) if i not in ROOMS.places205_indices][0]
    raw = np.zeros((2, len(ROOMS.places205)))
    raw[0, ROOMS.places205_indices[KITCHEN]] = 0.9
    raw[0, outdoor] = 0.1
    raw[1, ROOMS.places205_indices[KITCHEN]] = 0.1
    raw[1, outdoor] = 0.9
    o = objects().object_id
    presence = np.zeros((2, len(objects())))
    presence[[0, 1], o("spoon")] = 1.0
    presence[1, o("cup")] = 1.0
    sums = kb_sums_from_coco(CocoAnnotations(("x.jpg", "y.jpg"), presence), "",
                             place_probabilities={"x.jpg": raw[0], "y.jpg": raw[1]})
    assert sums.denominator[KITCHEN] == pytest.approx(1.0)
    kb = sums.numerator[KITCHEN] / sums.denominator[KITCHEN]
    assert kb[o("cup")] == pytest.approx(0.1)
    assert kb[o("spoon")] == pytest.approx(1.0)


def test_all_outdoor_image_adds_nothing():
    p = room_type_probabilities(np.zeros(60))
    assert p.sum() == 0.0


@pytest.mark.parametrize("bad", [np.ones(7), np.full(60, np.nan), np.full(60, -0.01),
                                 np.full(60, 0.02)])   # the last sums to 1.2
def test_bad_classifier_output_is_an_error(bad):
    with pytest.raises(ValueError):
        room_type_probabilities(bad)


def test_cli_exact_with_precomputed_probabilities(dataset, tmp_path):
    path, images_dir = dataset
    probs = tmp_path / "places.csv"
    lines = ["file_name," + ",".join(ROOMS.names)]
    for fname, (_, p, _) in sorted(IMAGES.items()):
        lines.append(fname + "," + ",".join("%r" % v for v in p))
    probs.write_text("\n".join(lines) + "\n")
    out = tmp_path / "out"
    assert cli.main(["build-coco", "--annotations", str(path), "--images", str(images_dir),
                     "--place-probs", str(probs), "--exact", "--out", str(out)]) == 0
    kb = read_matrix(str(out / "kb.csv"), "room_type", ROOMS.names, objects().names)
    np.testing.assert_allclose(kb, hand_kb(), rtol=1e-6, equal_nan=True)


def test_cli_with_classifier_module_smoothed(dataset, tmp_path):
    path, images_dir = dataset
    out = tmp_path / "out"
    assert cli.main(["build-coco", "--annotations", str(path), "--images", str(images_dir),
                     "--classifier", "%s:make_classifier" % __name__, "--out", str(out),
                     "--min-images", "1"]) == 0
    kb = read_matrix(str(out / "kb.csv"), "room_type", ROOMS.names, objects().names)
    assert np.all(kb > 0) and np.all(kb < 1)
    hand = hand_kb()
    # smoothing keeps the order of Eq. 5.1 within a room type
    o = objects().object_id
    assert kb[OFFICE, o("laptop")] > kb[OFFICE, o("cup")] > kb[OFFICE, o("spoon")]
    assert hand[OFFICE, o("laptop")] > hand[OFFICE, o("cup")] > hand[OFFICE, o("spoon")]


def make_classifier():
    return classifier


def test_missing_place_probabilities_is_an_error(dataset):
    path, images_dir = dataset
    with pytest.raises(KbSourceError, match="no place probabilities"):
        kb_sums_from_coco(read_coco_annotations(str(path)), str(images_dir),
                          place_probabilities={"a.png": np.ones(60)})


def test_vision_backend_places_cnn_plugs_in(dataset, tmp_path):
    # the vision backend's Places CNN with random weights written here in its checkpoint
    # format: the pipeline runs it and gets 60 room-type probabilities per image
    import torch  # imported here: only this test needs it

    from active_object_search.kb.coco import places_cnn_classifier
    from active_object_search.perception.cnn.places import ResNet18
    torch.manual_seed(0)
    checkpoint = tmp_path / "places365_resnet18.pth"
    torch.save({"state_dict": ResNet18(365).state_dict()}, str(checkpoint))
    classify = places_cnn_classifier(str(checkpoint))
    path, images_dir = dataset
    sums = kb_sums_from_coco(read_coco_annotations(str(path)), str(images_dir),
                             classifier=classify)
    # each image adds the softmax mass of the Places365 categories among the 60 types
    # (55 of them; not renormalised): worked out from the network's own softmax
    from active_object_search.perception.cnn.places import read_categories, room_type_indices
    from active_object_search.perception.cnn_backend import default_categories
    idx = room_type_indices(read_categories(default_categories("resnet18")), ROOMS.names)
    assert (idx < 0).sum() == 5            # dinette, game_room, kitchenette, parlor, veranda
    shares = []
    for name in ("a.png", "b.png", "c.png", "d.png"):
        p = classify(cv2.cvtColor(cv2.imread(str(images_dir / name)), cv2.COLOR_BGR2RGB))
        shares.append(p.sum())
        assert p[idx < 0].tolist() == [0.0] * 5
    assert all(0.0 < s < 1.0 for s in shares)
    np.testing.assert_allclose(sums.denominator.sum(), sum(shares), rtol=1e-9)
    # cup is in images a and b: its column sums to their indoor weight
    np.testing.assert_allclose(sums.numerator[:, objects().object_id("cup")].sum(),
                               shares[0] + shares[1], rtol=1e-9)
