"""Commonsense checks on the shipped knowledge base (thesis 5.3) and the room-type
relatedness (5.5.3).

Written before the shipped matrices existed, from what a person would expect of homes,
offices and shops; they were not tuned to the output. Each check compares two entries of
the same column (same object, two room types) or of the same row (same room type, two
relatives), so it does not depend on how often the detector finds an object at all.
"""
from __future__ import annotations

import pytest

from active_object_search import kb
from active_object_search.core.vocab import objects, room_types


@pytest.fixture(scope="module")
def kb_matrix():
    return kb.load_kb()


@pytest.fixture(scope="module")
def rel():
    return kb.load_room_similarity()


def p(matrix, obj: str, room: str) -> float:
    return float(matrix[room_types().room_id(room), objects().object_id(obj)])


# (object, room type where it is more likely, room type where it is less likely)
MORE_LIKELY = [
    ("toilet", "shower", "kitchen"),          # from the issue
    ("spoon", "kitchen", "bedroom"),          # from the issue
    ("laptop", "office", "kitchen"),          # from the issue
    ("bed", "bedroom", "kitchen"),
    ("bed", "hotel_room", "office"),
    ("refrigerator", "kitchen", "bedroom"),
    ("oven", "kitchen", "living_room"),
    ("microwave", "kitchen", "bedroom"),
    ("couch", "living_room", "kitchen"),
    ("tv", "living_room", "shower"),
    ("keyboard", "office", "dining_room"),
    ("sink", "shower", "bedroom"),
    ("dining table", "dining_room", "bedroom"),
    ("book", "bookstore", "shower"),
    ("wine glass", "bar", "closet"),
    ("bowl", "kitchen", "office"),
    ("chair", "conference_room", "shower"),
    ("toothbrush", "shower", "office"),
]


@pytest.mark.parametrize("obj,likely,unlikely", MORE_LIKELY)
def test_object_more_likely_in_typical_room(kb_matrix, obj, likely, unlikely):
    assert p(kb_matrix, obj, likely) > p(kb_matrix, obj, unlikely), (
        "P(%s | %s) = %.4f should exceed P(%s | %s) = %.4f"
        % (obj, likely, p(kb_matrix, obj, likely), obj, unlikely,
           p(kb_matrix, obj, unlikely)))


def test_toilet_most_likely_in_shower(kb_matrix):
    # the 60 room types have no bathroom: bathrooms are what the shower type stands for
    column = kb_matrix[:, objects().object_id("toilet")]
    assert room_types().name(int(column.argmax())) == "shower"


def test_bed_most_likely_in_a_sleeping_room(kb_matrix):
    column = kb_matrix[:, objects().object_id("bed")]
    assert room_types().name(int(column.argmax())) in (
        "bedroom", "hotel_room", "dorm_room", "hospital_room", "nursery")


def rel_of(matrix, a: str, b: str) -> float:
    rt = room_types()
    return float(matrix[rt.room_id(a), rt.room_id(b)])


# (room type, a closely related type, an unrelated type)
MORE_RELATED = [
    ("kitchen", "kitchenette", "locker_room"),   # from the issue
    ("office", "home_office", "shower"),
    ("bedroom", "hotel_room", "supermarket"),
    ("classroom", "kindergarden_classroom", "bowling_alley"),
    ("dining_room", "dinette", "engine_room"),
    ("restaurant", "restaurant_kitchen", "jail_cell"),
    ("living_room", "parlor", "assembly_line"),
    ("conference_room", "conference_center", "shower"),
    ("bar", "restaurant", "closet"),
    ("clothing_store", "shoe_shop", "attic"),
]


@pytest.mark.parametrize("room,related,unrelated", MORE_RELATED)
def test_room_types_relatedness(rel, room, related, unrelated):
    assert rel_of(rel, room, related) > rel_of(rel, room, unrelated)


@pytest.mark.parametrize("room,related,unrelated", MORE_RELATED)
def test_sensor_model_follows_relatedness(room, related, unrelated):
    model = kb.load_relatedness()
    assert rel_of(model, room, related) > rel_of(model, room, unrelated)


def test_kitchen_among_closest_to_kitchenette(rel):
    rt = room_types()
    row = rel[rt.room_id("kitchenette")].copy()
    row[rt.room_id("kitchenette")] = -1.0
    top3 = [rt.name(int(i)) for i in row.argsort()[::-1][:3]]
    assert "kitchen" in top3, top3
