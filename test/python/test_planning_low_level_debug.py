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


def test_image_log_row_names_the_most_likely_sample_and_voxel():
    from active_object_search.planning.low_level.next_best_view import (IMAGE_LOG_FIELDS,
                                                                       image_log_row)
    from active_object_search.planning.low_level.search_object_map import SearchObjectMap
    pts = np.array([[1.0, 2.0, 0.75], [1.5, 2.0, 0.75], [2.0, 0.0, 0.0]])
    probs = np.array([0.2, 0.8, np.nan])
    weights = np.array([1.0, 0.5, 1.0])
    own = SearchObjectMap(0.1, 0.01, 0.7, 0.005)
    own.integrate(pts[:2], probs[:2], weights[:2])
    row = image_log_row(12.5, Pose2D(0.5, 0.25, 1.0), pts, probs, weights,
                        own.most_likely(), 0.31)
    assert set(row) == set(IMAGE_LOG_FIELDS)
    assert row["samples"] == 3 and row["max_p"] == 0.8 and row["max_p_weight"] == 0.5
    assert row["turn_rate"] == 0.31
    assert (row["max_p_x"], row["max_p_y"], row["max_p_z"]) == (1.5, 2.0, 0.75)
    # Eq. 5.5 then 5.3 from the prior 0.01: sensor 0.7 * 0.8 + 0.005 * 0.2 = 0.561; a
    # first update from the prior returns the sensor value
    assert math.isclose(row["best_voxel_p"], 0.561, rel_tol=1e-9)
    assert math.isclose(row["best_voxel_x"], 1.55) and math.isclose(row["best_voxel_z"], 0.75)
    empty = image_log_row(1.0, Pose2D(), np.zeros((0, 3)), np.zeros(0), np.zeros(0), None)
    assert empty["samples"] == 0 and math.isnan(empty["max_p"]) and \
        math.isnan(empty["best_voxel_p"]) and math.isnan(empty["turn_rate"])
