"""The expected search time of a search path, Eq. 5.30 (thesis 5.6.1)."""
from __future__ import annotations

from typing import Sequence

import numpy as np


def expected_search_time(path: Sequence[int], start_room: int, p: Sequence[float],
                         e: Sequence[float], m: np.ndarray) -> float:
    """Eq. 5.30: E(t | p, r_0) = sum_i prod_{j<i} (1 - P_{r_j}(o)) (M_{r_{i-1}, r_i} + E_{r_i}(o)).

    ``path`` lists the rooms r_1..r_k in search order, ``start_room`` is r_0, ``p`` and
    ``e`` the rooms' P_r(o) and E_r(o) (index = room id), ``m`` the movement matrix."""
    total, still_searching, previous = 0.0, 1.0, start_room
    for room in path:
        if still_searching == 0.0:
            break   # a room with P = 1 ended the search: the rest weighs 0 (no 0 * inf)
        total += still_searching * (float(m[previous, room]) + float(e[room]))
        still_searching *= 1.0 - float(p[room])
        previous = room
    return total
