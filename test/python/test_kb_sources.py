"""The shipped KB sources: the scene mapping covers the labels it claims, the kin cover
every estimated room type, and the readers reject malformed files clearly."""
from __future__ import annotations

import collections
import csv

import numpy as np
import pytest

from active_object_search.core.vocab import objects, room_types
from active_object_search.kb import load_room_info
from active_object_search.kb.embeddings import read_phrases
from active_object_search.kb.sources import (KbSourceError, read_detections, read_kin,
                                             read_scene_mapping)
from active_object_search.kb.store import SourcePaths, kb_dir

PATHS = SourcePaths()


@pytest.fixture(scope="module")
def source_labels():
    # counted with the csv module, independently of read_detections
    with open(PATHS.detections, newline="", encoding="utf-8") as handle:
        return collections.Counter((r["dataset"], r["scene"]) for r in csv.DictReader(handle))


@pytest.fixture(scope="module")
def mapping():
    return read_scene_mapping(PATHS.mapping)


def test_mapping_covers_every_label_of_the_source(source_labels, mapping):
    assert set(mapping.targets) == set(source_labels)


def test_mapping_image_counts_match_the_source(source_labels, mapping):
    wrong = {k: (v, source_labels[k]) for k, v in mapping.claimed_images.items()
             if source_labels[k] != v}
    assert not wrong


def test_mapping_weights_and_reasons(mapping):
    rooms = room_types()
    for key, targets in mapping.targets.items():
        assert sum(w for _, w in targets) <= 1.0 + 1e-12
        renamed = any(rooms.name(r) != key[1] for r, _ in targets)
        if renamed or not targets:
            assert mapping.reasons[key].strip(), key


def test_every_room_type_gets_some_image(mapping):
    mapped = {r for targets in mapping.targets.values() for r, _ in targets}
    missing = set(range(len(room_types()))) - mapped
    assert not missing, [room_types().name(r) for r in missing]


def test_bathrooms_are_read_as_shower(mapping):
    rooms = room_types()
    assert mapping.targets[("mit_indoor67_val", "bathroom")] == ((rooms.room_id("shower"), 1.0),)


def test_detections_reader_matches_csv(source_labels):
    det = read_detections(PATHS.detections)
    assert len(det) == sum(source_labels.values())
    assert det.confidences.shape == (len(det), len(objects()))
    # spot check one value against the raw file, column looked up by name
    with open(PATHS.detections, newline="", encoding="utf-8") as handle:
        first = next(csv.DictReader(handle))
    for name in ("chair", "dining table", "tv"):
        assert det.confidences[0, objects().object_id(name)] == float(first[name])


def test_kin_cover_every_estimated_room_type():
    kin = read_kin(PATHS.kin)
    rooms = room_types()
    estimated = [r.name for r in load_room_info() if r.estimated]
    assert estimated, "the shipped KB flags room types with few images"
    assert not [n for n in estimated if rooms.room_id(n) not in kin]


def test_room_info_counts_are_the_mapping_weights(source_labels, mapping):
    expected = np.zeros(len(room_types()))
    for key, n in source_labels.items():
        for r, w in mapping.targets[key]:
            expected[r] += n * w
    info = load_room_info()
    np.testing.assert_allclose([r.images for r in info], expected)
    assert [r.estimated for r in info] == list(expected < 10.0)


def test_phrases_cover_every_room_type():
    assert len(read_phrases(kb_dir("room_type_phrases.tsv"))) == len(room_types())


HEADER = "# comment\n"


def test_mapping_reader_rejects_unknown_room_type(tmp_path):
    path = tmp_path / "m.tsv"
    path.write_text(HEADER + "ds\tkitchen\tkitchn:1\t3\t\n")
    with pytest.raises(KbSourceError, match="line 2.*kitchn.*valid room types"):
        read_scene_mapping(str(path))


@pytest.mark.parametrize("line,message", [
    ("ds\tk\tkitchen:1.5\t3\tr\n", "weight"),
    ("ds\tk\tkitchen:0.6;pantry:0.6\t3\tr\n", "more than 1"),
    ("ds\tk\tkitchen:1\t3\n", "5 tab-separated"),
    ("ds\tk\tkitchen:1\tthree\tr\n", "integer"),
    ("ds\tcookery\tkitchen:1\t3\t\n", "without a reason"),
])
def test_mapping_reader_errors(tmp_path, line, message):
    path = tmp_path / "m.tsv"
    path.write_text(HEADER + line)
    with pytest.raises(KbSourceError, match=message):
        read_scene_mapping(str(path))


def test_mapping_reader_rejects_duplicates(tmp_path):
    path = tmp_path / "m.tsv"
    path.write_text("ds\tkitchen\tkitchen:1\t3\t\nds\tkitchen\t-\t3\tr\n")
    with pytest.raises(KbSourceError, match="twice"):
        read_scene_mapping(str(path))


def test_unmapped_label_is_an_error(tmp_path):
    path = tmp_path / "m.tsv"
    path.write_text("ds\tkitchen\tkitchen:1\t1\t\n")
    with pytest.raises(KbSourceError, match="missing from the mapping.*ds/attic"):
        read_scene_mapping(str(path)).place_probabilities([("ds", "kitchen"), ("ds", "attic")])


def test_detections_reader_rejects_unknown_column(tmp_path):
    path = tmp_path / "d.csv"
    path.write_text("dataset,image,scene,persn\nds,a.jpg,kitchen,0\n")
    with pytest.raises(KbSourceError, match="column 4.*unknown object class"):
        read_detections(str(path))


def test_kin_reader_errors(tmp_path):
    path = tmp_path / "k.tsv"
    path.write_text("kitchenette\tkitchenette\tr\n")
    with pytest.raises(KbSourceError, match="own kin"):
        read_kin(str(path))
    path.write_text("kitchenette\tkichen\tr\n")
    with pytest.raises(KbSourceError, match="unknown room type"):
        read_kin(str(path))
