"""Vocabularies: counts, id <-> name <-> darknet index, and error messages.

Expected indexes are read off the published lists, not the code: darknet's coco.names
puts fork, knife, spoon at rows 42, 43, 44 and toilet, tvmonitor at 61, 62; the 19
classes the search ignores (car .. kite) all come before row 44, so spoon is used class
44 - 19 = 25. Places205's categoryIndex gives kitchen 108 and shower 167; in the thesis'
Table 5.2 order kitchen and shower are room types 38 and 54.
"""
import os

import pytest

from active_object_search.core import vocab


def test_counts():
    assert len(vocab.objects()) == 61
    assert len(vocab.objects().all_classes) == 80
    assert len(vocab.room_types()) == 60


def test_object_ids_and_darknet_indexes():
    o = vocab.objects()
    assert o.lookup("spoon").darknet_index == 44
    assert o.object_id("spoon") == 25
    assert o.object_id("toilet") == 61 - 19
    assert o.object_id("person") == 0
    assert o.name(25) == "spoon"
    assert o.darknet_index(25) == 44
    assert o.darknet_to_object_id[44] == 25
    assert o.darknet_to_object_id[2] == -1  # car: not used


@pytest.mark.parametrize("spelling", ["tvmonitor", "TV", "tv", " Tv "])
def test_darknet_and_official_spellings(spelling):
    assert vocab.objects().object_id(spelling) == 62 - 19


@pytest.mark.parametrize("spelling", ["wine glass", "wine_glass", "Wine-Glass", "wineglass"])
def test_name_normalisation(spelling):
    assert vocab.objects().lookup(spelling).darknet_index == 40


def test_unknown_object_lists_valid_names():
    with pytest.raises(vocab.UnknownNameError) as err:
        vocab.objects().object_id("spork")
    message = str(err.value)
    assert "spork" in message and "spoon" in message and "toilet" in message


def test_unused_object_is_rejected_with_reason():
    with pytest.raises(vocab.UnknownNameError, match="not used"):
        vocab.objects().object_id("car")


def test_room_types_and_places_indexes():
    r = vocab.room_types()
    assert r.room_id("kitchen") == 38
    assert r.room_id("Living Room") == 41
    assert r.room_id("shower") == 54
    assert r.places205_indices[38] == 108
    assert r.places205_indices[54] == 167
    assert r.name(0) == "art_gallery"
    # sub-categories are reached by their head: /b/bakery/shop is 36 in Places205
    assert r.places205_indices[r.room_id("bakery")] == 36


def test_unknown_room_lists_valid_names():
    with pytest.raises(vocab.UnknownNameError) as err:
        vocab.room_types().room_id("garage")
    assert "kitchen" in str(err.value) and "garage" in str(err.value)


def test_id_out_of_range():
    with pytest.raises(vocab.UnknownNameError):
        vocab.objects().name(61)
    with pytest.raises(vocab.UnknownNameError):
        vocab.room_types().name(-1)


def test_bad_class_file_names_line(tmp_path):
    # errors name the line of the file (comments and blank lines counted), not the data row
    bad = tmp_path / "classes.txt"
    bad.write_text("# header\n\nperson\t1\tperson\n")
    with pytest.raises(ValueError, match="line 3: expected 4 tab-separated"):
        vocab.ObjectVocabulary(str(bad))
    bad.write_text("# header\nperson\t1\tperson\t1\nbicycle\t2\tbicycle\tyes\n")
    with pytest.raises(ValueError, match="line 3: class 'bicycle': used flag"):
        vocab.ObjectVocabulary(str(bad))
    bad.write_text("# a\n# b\nperson\tone\tperson\t1\n")
    with pytest.raises(ValueError, match="line 3: class 'person': coco id"):
        vocab.ObjectVocabulary(str(bad))


def test_duplicate_room_type_names_line(tmp_path):
    bad = tmp_path / "rooms.txt"
    bad.write_text("# header\nkitchen\n\nbedroom\nkitchen\n")
    with pytest.raises(ValueError, match="line 5: duplicate room type 'kitchen'"):
        vocab.RoomTypeVocabulary(str(bad))


def test_data_files_shipped_with_sources():
    from active_object_search import data_path
    readme = open(data_path("README.md")).read()
    for name in ("coco_classes.txt", "places205_indoor.txt", "places/"):
        assert name in readme
    assert os.path.isfile(data_path("places", "LICENSE_places365_MIT.txt"))
