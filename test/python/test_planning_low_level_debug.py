"""The low-level planner's view-decision dump (``~debug_dir``) reads back as written."""
import math

import numpy as np

from active_object_search.core.geometry import Pose2D
from active_object_search.navigation.grid import GridMap
from active_object_search.planning.low_level.next_best_view import (BestView,
                                                                   save_view_decision)


def test_view_decision_round_trip(tmp_path):
    data = np.zeros((4, 5), dtype=np.int16)
    data[1, 2] = 100
    data[3, :] = -1
    grid = GridMap(data, 0.05, Pose2D(-1.0, 2.0, 0.5), "map")
    acc = data == 0
    prob = np.zeros((4, 5))
    prob[1, 2] = 2.5e-4
    visited = np.zeros((8, 2, 3), dtype=bool)
    visited[3, 1, 2] = True
    best = BestView(Pose2D(0.1, 0.2, math.pi / 4), 1.5e-4, 3e-4, 4e-5, 2.0, 160)
    path = tmp_path / "view_0001.npz"
    save_view_decision(str(path), grid, acc, prob, acc, visited, Pose2D(1, 2, 3), best, 42.5)
    z = np.load(path)
    assert z["grid"].dtype == np.int8 and z["grid"][1, 2] == 100 and z["grid"][3, 0] == -1
    assert tuple(z["origin"]) == (-1.0, 2.0, 0.5) and float(z["resolution"]) == 0.05
    assert z["probability"][1, 2] == np.float32(2.5e-4)
    assert z["visited"][3, 1, 2] and z["visited"].sum() == 1
    assert tuple(z["best"]) == (0.1, 0.2, math.pi / 4)
    assert (float(z["p_find"]), float(z["coverage"]), float(z["value"])) == (3e-4, 4e-5, 1.5e-4)
    assert float(z["stamp"]) == 42.5 and tuple(z["robot"]) == (1.0, 2.0, 3.0)
    # no pose found: NaN
    save_view_decision(str(path), grid, acc, prob, acc, visited, Pose2D(),
                       BestView(None, -math.inf, 0.0, -math.inf, math.inf, 0), 1.0)
    assert np.isnan(np.load(path)["best"]).all()
