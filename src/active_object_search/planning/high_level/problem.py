"""The ordering problem the planners solve: the not yet searched rooms, their P_r(o) and
E_r(o), the movement times between them and the start room (thesis 5.6.1)."""
from __future__ import annotations

import dataclasses
from typing import Sequence, Tuple

import numpy as np


@dataclasses.dataclass(frozen=True)
class OrderingProblem:
    """``rooms``: ids of the rooms still to search (the planners' nodes, in this order);
    ``p``, ``t``, ``e``, ``m`` are indexed by room id (full map size), ``start`` is r_0.
    Rooms the robot cannot reach (infinite M from the start) must not be in ``rooms``."""
    rooms: Tuple[int, ...]
    start: int
    p: np.ndarray
    t: np.ndarray
    e: np.ndarray
    m: np.ndarray

    @staticmethod
    def build(rooms: Sequence[int], start: int, p: Sequence[float], t: Sequence[float],
              e: Sequence[float], m) -> "OrderingProblem":
        m = np.asarray(m, dtype=np.float64)
        n = m.shape[0]
        if m.shape != (n, n):
            raise ValueError("movement matrix must be square, got shape %s" % (m.shape,))
        arrays = [np.asarray(v, dtype=np.float64) for v in (p, t, e)]
        for name, arr in zip(("p", "t", "e"), arrays):
            if arr.shape != (n,):
                raise ValueError("%s has %d values for %d rooms" % (name, arr.size, n))
        if not 0 <= start < n:
            raise ValueError("start room %d not among the %d rooms" % (start, n))
        rooms = tuple(int(r) for r in rooms)
        if len(set(rooms)) != len(rooms) or any(not 0 <= r < n for r in rooms):
            raise ValueError("rooms to search must be distinct ids 0..%d, got %s"
                             % (n - 1, rooms))
        return OrderingProblem(rooms, int(start), arrays[0], arrays[1], arrays[2], m)

    @property
    def size(self) -> int:
        return len(self.rooms)


@dataclasses.dataclass(frozen=True)
class Plan:
    """A search path (listing 6.16): rooms in search order and its Eq. 5.30 value."""
    order: Tuple[int, ...]
    expected_search_time: float
    method: str
    nodes: int = 0   # search-tree nodes expanded (branch and bound), 0 otherwise
