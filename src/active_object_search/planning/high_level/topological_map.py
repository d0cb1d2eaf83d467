"""The topological map as the high-level planner reads it (thesis 5.5.7, listing 6.11).

A plain, ROS-free copy of a ``TopologicalMap`` service response: rooms (nodes) with their
high-level attributes and doorways (edges) with their movement times. The node converts
the service response with :func:`active_object_search.nodes.high_level_planner.map_from_msg`;
tests build instances by hand.
"""
from __future__ import annotations

import dataclasses
import math
from typing import List, Sequence, Tuple

# A pose as (x, y, z, qx, qy, qz, qw), in the map frame of the room it is given for.
Pose = Tuple[float, float, float, float, float, float, float]
IDENTITY_POSE: Pose = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0)


class TopologicalMapError(ValueError):
    """A topological map whose fields do not fit together."""


@dataclasses.dataclass(frozen=True)
class Room:
    """One room: ``RoomMsg`` (Eq. 5.21, 5.22, 5.28 attributes)."""
    id: int
    object_probability: float            # P_r(o), Eq. 5.21
    search_time: float                   # T_r [s], Eq. 5.22
    expected_search_time: float          # E_r(o) [s], Eq. 5.28
    doorways: Tuple[int, ...] = ()       # indexes into TopologicalMap.doorways
    to_doorway_times: Tuple[float, ...] = ()  # [s] room centre -> each of `doorways`
    explored: bool = False
    visited: bool = False


@dataclasses.dataclass(frozen=True)
class Doorway:
    """One doorway: ``DoorwayMsg``."""
    room1: int
    room2: int                           # -1 while the other side is not known
    door1_pose: Pose = IDENTITY_POSE     # in room1's frame
    door2_pose: Pose = IDENTITY_POSE     # in room2's frame
    traverse_times: Tuple[float, ...] = ()  # [s] to every doorway; < 0 where not shared

    def pose_in(self, room: int) -> Pose:
        """The doorway pose in ``room``'s map frame (room must be one of its sides)."""
        if room == self.room1:
            return self.door1_pose
        if room == self.room2:
            return self.door2_pose
        raise TopologicalMapError("doorway between rooms %d and %d has no pose in room %d"
                                  % (self.room1, self.room2, room))

    def other_side(self, room: int) -> int:
        """The room behind the doorway seen from ``room`` (-1 when unknown)."""
        if room == self.room1:
            return self.room2
        if room == self.room2:
            return self.room1
        raise TopologicalMapError("doorway between rooms %d and %d is not a doorway of "
                                  "room %d" % (self.room1, self.room2, room))


@dataclasses.dataclass(frozen=True)
class TopologicalMap:
    """Rooms (index = id), doorways and the robot's room."""
    current_room: int
    rooms: Tuple[Room, ...]
    doorways: Tuple[Doorway, ...] = ()

    def __post_init__(self):
        validate(self)

    @property
    def n_rooms(self) -> int:
        return len(self.rooms)


def _finite_nonneg(value: float) -> bool:
    return math.isfinite(value) and value >= 0.0


def validate(topo: TopologicalMap) -> None:
    """Raise :class:`TopologicalMapError` naming the first field that is inconsistent:
    ids not equal to indexes, probabilities outside [0, 1], NaN or negative times,
    doorway indexes out of range, a room listing a doorway that is not one of its own,
    a doorway joining a room to itself, NaN or infinite doorway poses, times lists of
    the wrong length."""
    n, nd = len(topo.rooms), len(topo.doorways)
    if n == 0:
        raise TopologicalMapError("topological map without rooms")
    if not 0 <= topo.current_room < n:
        raise TopologicalMapError("current_room %d is not one of the %d rooms"
                                  % (topo.current_room, n))
    for index, room in enumerate(topo.rooms):
        if room.id != index:
            raise TopologicalMapError("rooms[%d] has id %d (expected the index)"
                                      % (index, room.id))
        if not (math.isfinite(room.object_probability)
                and 0.0 <= room.object_probability <= 1.0):
            raise TopologicalMapError("room %d: object_probability %r outside [0, 1]"
                                      % (index, room.object_probability))
        for name in ("search_time", "expected_search_time"):
            if not _finite_nonneg(getattr(room, name)):
                raise TopologicalMapError("room %d: %s %r is not a finite time >= 0"
                                          % (index, name, getattr(room, name)))
        if len(room.doorways) != len(room.to_doorway_times):
            raise TopologicalMapError("room %d: %d doorways but %d to_doorway_times"
                                      % (index, len(room.doorways),
                                         len(room.to_doorway_times)))
        for d, t in zip(room.doorways, room.to_doorway_times):
            if not 0 <= d < nd:
                raise TopologicalMapError("room %d: doorway index %d out of range 0..%d"
                                          % (index, d, nd - 1))
            if not _finite_nonneg(t):
                raise TopologicalMapError("room %d: to_doorway_time %r to doorway %d is "
                                          "not a finite time >= 0" % (index, t, d))
            if index not in (topo.doorways[d].room1, topo.doorways[d].room2):
                raise TopologicalMapError("room %d lists doorway %d, which joins rooms %d "
                                          "and %d" % (index, d, topo.doorways[d].room1,
                                                      topo.doorways[d].room2))
    for index, door in enumerate(topo.doorways):
        for side in (door.room1, door.room2):
            if not -1 <= side < n:
                raise TopologicalMapError("doorway %d: room %d out of range -1..%d"
                                          % (index, side, n - 1))
        if door.room1 < 0:
            raise TopologicalMapError("doorway %d: room1 must be a known room" % index)
        if door.room1 == door.room2:
            raise TopologicalMapError("doorway %d joins room %d to itself"
                                      % (index, door.room1))
        for name in ("door1_pose", "door2_pose"):
            if not all(math.isfinite(v) for v in getattr(door, name)):
                raise TopologicalMapError("doorway %d: %s %r is not finite"
                                          % (index, name, getattr(door, name)))
        if door.traverse_times and len(door.traverse_times) != nd:
            raise TopologicalMapError("doorway %d: %d traverse_times for %d doorways"
                                      % (index, len(door.traverse_times), nd))
        for t in door.traverse_times:
            if math.isnan(t):
                raise TopologicalMapError("doorway %d: NaN traverse time" % index)


def attributes(topo: TopologicalMap) -> Tuple[List[float], List[float], List[float]]:
    """(P_r(o), T_r, E_r(o)) of every room, index = room id (listing 6.13's first three)."""
    return ([r.object_probability for r in topo.rooms],
            [r.search_time for r in topo.rooms],
            [r.expected_search_time for r in topo.rooms])


def make_room(room_id: int, p: float, t: float, e: float,
              doorways: Sequence[int] = (), to_doorway_times: Sequence[float] = (),
              explored: bool = False, visited: bool = False) -> Room:
    """Shorthand for tests and tools."""
    return Room(room_id, float(p), float(t), float(e), tuple(doorways),
                tuple(float(x) for x in to_doorway_times), explored, visited)
