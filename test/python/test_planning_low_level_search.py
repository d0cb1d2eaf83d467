"""Search-room cores against hand-computed numbers: Eq. 5.31-5.35 for one pose, the
detection kernel and visibility model, the termination rule, the search's own
Object-Map (Eq. 5.3-5.5) and update counts, listing 6.23, the uninformed map, seen maps,
object-found decisions."""
import dataclasses
import math

import numpy as np
import pytest

from active_object_search.core.geometry import Pose2D
from active_object_search.navigation.grid import GridMap
from active_object_search.planning.low_level import probability_2d as P2
from active_object_search.planning.low_level.detection_kernel import (angle_term,
                                                                      make_kernel,
                                                                      range_term)
from active_object_search.planning.low_level.next_best_view import ViewModel, best_view
from active_object_search.planning.low_level.object_found import (multi_image_found,
                                                                  single_image_found)
from active_object_search.planning.low_level.search_object_map import (
    SearchObjectMap, inverse_sensor_model, object_update, voxel_keys)
from active_object_search.planning.low_level.seen_maps import (PreviousPoses, SeenMaps,
                                                               sector_heading, sector_of)
from active_object_search.planning.low_level.view_value import (coverage_term,
                                                                search_finished,
                                                                travel_time)
from active_object_search.planning.low_level.visibility import visibility_probability

RES = 0.1
HALF_FOV = math.radians(29.0)
EDGE = math.radians(10.0)
SIGMA = math.radians(45.0)
MODEL = ViewModel(sectors=8, sample_spacing=0.1, half_fov=HALF_FOV, min_range=0.55,
                  full_range=1.5, max_range=3.5, edge=EDGE, seen_range=2.2,
                  visibility_sigma=SIGMA, v_b=0.002, omega=0.4, v=0.2, t_const=3.0)


def test_travel_time_eq_5_32():
    # from (0, 0) facing +y to (3, 4) facing +x: turn from 90 deg to the line's 53.13
    # deg, drive 5 m, turn to 0: (0.6435 + 0.9273) / 0.4 + 5 / 0.2 + 3
    line = math.atan2(4, 3)
    t = travel_time(Pose2D(0, 0, math.pi / 2), Pose2D(3, 4, 0), 0.4, 0.2, 3.0)
    assert t == pytest.approx((abs(math.pi / 2 - line) + line) / 0.4 + 25.0 + 3.0)
    # a known path length replaces the straight line
    t2 = travel_time(Pose2D(0, 0, math.pi / 2), Pose2D(3, 4, 0), 0.4, 0.2, 3.0, 7.0)
    assert t2 - t == pytest.approx(2.0 / 0.2)
    # turning on the spot: pi / omega + T_const
    assert travel_time(Pose2D(1, 1, 0), Pose2D(1, 1, math.pi), 0.4, 0.2, 3.0) == \
        pytest.approx(math.pi / 0.4 + 3.0)


def test_detection_kernel_terms():
    assert range_term(np.array([0.5, 0.55, 1.5, 2.5, 3.5, 4.0]), 0.55, 1.5,
                      3.5).tolist() == pytest.approx([0, 1, 1, 0.5, 0, 0])
    a = np.radians([0.0, 19.0, 24.0, 29.0, 40.0])
    assert angle_term(a, HALF_FOV, EDGE).tolist() == pytest.approx([1, 1, 0.5, 0, 0])
    k = make_kernel(0.0, RES, min_range=0.55, full_range=1.5, max_range=3.5,
                    half_fov=HALF_FOV, edge=EDGE)
    # every kernel cell lies ahead within the field of view and the range band
    r = np.hypot(k.offsets[:, 0], k.offsets[:, 1]) * RES
    assert (r >= 0.55).all() and (r < 3.5).all()
    assert (np.abs(k.bearings) < HALF_FOV).all()
    one_m = np.nonzero((k.offsets[:, 0] == 0) & (k.offsets[:, 1] == 10))[0]
    assert k.values[one_m] == pytest.approx([1.0])
    # the kernel of heading 90 deg is the heading-0 kernel turned: (0, 10) -> (10, 0)
    k90 = make_kernel(math.pi / 2, RES, min_range=0.55, full_range=1.5, max_range=3.5,
                      half_fov=HALF_FOV, edge=EDGE)
    assert len(k90.values) == len(k.values)
    assert np.any((k90.offsets[:, 0] == 10) & (k90.offsets[:, 1] == 0))


def test_visibility_model_eq_5_34_choice():
    v = visibility_probability(np.array([0.0, math.pi / 4, math.pi / 2, 0.0]),
                               np.array([0.0, 0.0, 0.0, np.nan]), SIGMA)
    assert v.tolist() == pytest.approx([1.0, math.exp(-0.5), 0.0, 1.0])


def test_coverage_term_and_termination():
    assert coverage_term(np.array([0, 3]), 0.002).tolist() == [-math.inf, 0.006]
    assert search_finished(0.0, 0.5)
    assert search_finished(0.3, -math.inf)
    assert search_finished(0.3, 0.0)
    assert not search_finished(0.3, 0.002)


def one_pose_setup():
    """Only cell (30, 10) accessible (the pose at (1.05, 3.05)), sectors 1..7 already
    visited there, so only heading 0 is left."""
    shape = (60, 60)
    grid = GridMap(np.zeros(shape, np.int16), RES)
    acc = np.zeros(shape, np.uint8)
    acc[30, 10] = 1
    prob = np.zeros(shape)
    direction = np.full(shape, np.nan)
    # A: 1 m straight ahead, best direction 0: vis 1, det 1
    prob[30, 20], direction[30, 20] = 0.5, 0.0
    # B: offset (3, 8): 0.854 m at 20.56 deg, best direction 0
    prob[33, 18], direction[33, 18] = 0.2, 0.0
    # C: 2.5 m ahead, best direction 60 deg: range term 0.5
    prob[30, 35], direction[30, 35] = 0.4, math.pi / 3
    # D: behind the robot, outside the field of view
    prob[30, 0], direction[30, 0] = 0.9, math.pi
    interest = np.zeros(shape, np.uint8)
    for cell, d in (((30, 15), 0.0), ((30, 40), 0.0), ((31, 16), math.pi / 4),
                    ((30, 17), math.pi / 2)):
        interest[cell], direction[cell] = 1, d
    prev = PreviousPoses(8)
    for s in range(1, 8):
        prev.add(1.05, 3.05, sector_heading(s, 8))
    dist = np.full(shape, np.inf)
    dist[30, 10] = 1.0
    return grid, acc, prob, direction, interest, prev, dist


def test_view_value_of_one_pose_worked_out_by_hand():
    grid, acc, prob, direction, interest, prev, dist = one_pose_setup()
    robot = Pose2D(0.05, 3.05, math.pi / 2)
    best = best_view(grid, acc, prob, direction, interest, prev.visited(grid, 1), dist,
                     robot, MODEL)
    assert best.candidates == 1
    assert (best.pose.x, best.pose.y, best.pose.theta) == pytest.approx((1.05, 3.05, 0.0))
    bearing_b = math.atan2(3, 8)
    vis_b = math.exp(-bearing_b ** 2 / (2 * SIGMA ** 2))
    det_b = (HALF_FOV - bearing_b) / EDGE            # range 0.854 m: range term 1
    vis_c = math.exp(-(math.pi / 3) ** 2 / (2 * SIGMA ** 2))
    det_c = (3.5 - 2.5) / (3.5 - 1.5)
    p_find = 1 - (1 - 0.5) * (1 - 0.2 * vis_b * det_b) * (1 - 0.4 * vis_c * det_c)
    assert best.p_find == pytest.approx(p_find, rel=1e-6)
    # border cells of interest: (30, 15) sector 0 at 0.5 m, (31, 16) sector 1 (a
    # neighbour); (30, 40) lies beyond the 2.2 m seen range, (30, 17) faces sector 2
    assert best.coverage == pytest.approx(2 * 0.002)
    # Eq. 5.32: turn 90 deg onto the line, 1 m path, no final turn
    t = (math.pi / 2) / 0.4 + 1.0 / 0.2 + 3.0
    assert best.time == pytest.approx(t)
    assert best.value == pytest.approx((p_find + 0.004) / t, rel=1e-6)
    assert not search_finished(best.p_find, best.coverage)


def test_search_ends_when_the_border_is_fully_viewed_or_poses_are_used_up():
    grid, acc, prob, direction, interest, prev, dist = one_pose_setup()
    robot = Pose2D(0.05, 3.05, math.pi / 2)
    none_left = best_view(grid, acc, prob, direction, np.zeros_like(interest),
                          prev.visited(grid, 1), dist, robot, MODEL)
    assert none_left.value == -math.inf
    assert search_finished(none_left.p_find, none_left.coverage)
    prev.add(1.05, 3.05, 0.0)                       # the last heading visited too
    used_up = best_view(grid, acc, prob, direction, interest, prev.visited(grid, 1), dist,
                        robot, MODEL)
    assert used_up.pose is None and used_up.candidates == 0
    assert search_finished(used_up.p_find, used_up.coverage)


def test_a_coverage_pose_does_not_end_a_search_that_can_still_find():
    # the one-pose setup's pose (30, 10) sees the object cells but lies 1000 m of path
    # away; a second pose (30, 50), next to the robot, sees only a border cell of interest
    # at (30, 55): Eq. 5.31 picks the near coverage pose (P 0), yet the search goes on
    grid, acc, prob, direction, interest, prev, dist = one_pose_setup()
    dist[30, 10] = 1000.0
    acc[30, 50], dist[30, 50] = 1, 0.0
    interest[30, 55], direction[30, 55] = 1, 0.0
    robot = Pose2D(5.05, 3.05, 0.0)
    best = best_view(grid, acc, prob, direction, interest, prev.visited(grid, 1), dist,
                     robot, MODEL)
    assert (best.pose.x, best.pose.y, best.pose.theta) == pytest.approx((5.05, 3.05, 0.0))
    assert best.p_find == 0.0 and best.coverage == pytest.approx(0.002)
    assert best.value == pytest.approx(0.002 / 3.0)      # T = T_const: no turn, no path
    far = best_view(grid, acc, prob, direction, interest, prev.visited(grid, 1),
                    np.where(np.arange(60)[None, :] == 50, np.inf, dist), robot, MODEL)
    assert best.p_find_left == pytest.approx(far.p_find) and far.p_find > 0.5
    assert search_finished(best.p_find, best.coverage)          # the thesis' literal rule
    assert not search_finished(best.p_find_left, best.coverage)  # this package's reading


def test_sectors_and_seen_maps():
    assert sector_of(np.array([0.0, 0.39, 0.4, math.pi, -math.pi / 2]), 8).tolist() == \
        [0, 0, 1, 4, 6]
    grid = GridMap(np.zeros((40, 40), np.int16), RES)
    seen = SeenMaps(grid, 8, 2.2, HALF_FOV)
    seen.add_view(0.55, 2.05, 0.0)                  # at cell (20, 5) looking +x
    # (20, 15): 1 m ahead -> sectors 7, 0, 1 incremented; (20, 30): 2.5 m, too far
    assert seen.counts[:, 20, 15].tolist() == [1, 1, 0, 0, 0, 0, 0, 1]
    assert seen.counts[:, 20, 30].sum() == 0
    assert seen.counts[:, 20, 2].sum() == 0         # behind
    border = np.zeros(grid.shape, np.uint8)
    direction = np.full(grid.shape, np.nan)
    border[20, 15], direction[20, 15] = 1, 0.0
    border[21, 15], direction[21, 15] = 1, math.pi / 2   # its sector 2 was not counted
    assert seen.not_fully_viewed(border, direction, 1)[20:22, 15].tolist() == [0, 1]
    assert seen.not_fully_viewed(border, direction, 2)[20:22, 15].tolist() == [1, 1]
    # a map that grew by 10 cells on the left replays the views: same world cell
    bigger = GridMap(np.zeros((40, 50), np.int16), RES, Pose2D(-1.0, 0.0, 0.0))
    seen.set_grid(bigger)
    assert seen.counts[:, 20, 25].tolist() == [1, 1, 0, 0, 0, 0, 0, 1]


def test_object_map_eq_5_3_to_5_5_and_own_update_counts():
    assert inverse_sensor_model(0.5, 0.7, 0.005) == pytest.approx(0.3525)
    m = SearchObjectMap(0.1, 0.01, 0.7, 0.005)
    # two samples in one voxel in one image: Eq. 5.5 takes the higher one, one update
    pts = np.array([[1.01, 2.01, 0.51], [1.08, 2.05, 0.55], [np.nan, 0, 0]])
    assert m.integrate(pts, np.array([0.2, 0.5, 1.0])) == 1    # the NaN sample skipped
    key = voxel_keys(np.array([[1.05, 2.05, 0.55]]), 0.1)
    assert m.counts_at(key).tolist() == [1]
    # from the prior the posterior equals the sensor model (Eq. 5.3 with Z of Eq. 5.4)
    assert m.prob[0] == pytest.approx(0.3525)
    m.integrate(pts[:2], np.array([0.5, 0.0]))
    hit = 0.3525 * 0.3525 / 0.01
    miss = 0.6475 * 0.6475 / 0.99
    assert m.prob[0] == pytest.approx(hit / (hit + miss))       # 0.967
    assert m.counts_at(key).tolist() == [2]
    # a sensor value equal to the prior changes nothing; V_miss lowers the probability:
    # 0.005 * 0.3 / 0.01 = 0.15 against 0.995 * 0.7 / 0.99 = 0.7035
    assert object_update(np.array([0.3]), np.array([0.01]), 0.01)[0] == pytest.approx(0.3)
    assert object_update(np.array([0.3]), np.array([0.005]), 0.01)[0] == \
        pytest.approx(0.15 / (0.15 + 0.995 * 0.7 / 0.99))
    # multi-image decision above 0.5; single-image one from high-confidence detections
    assert multi_image_found(m, 0.5) == pytest.approx([1.05, 2.05, 0.55])
    assert multi_image_found(m, 0.99) is None
    assert single_image_found([25, 3, 25], [0.95, 0.99, 0.97],
                              np.array([[1, 1, 1], [2, 2, 2], [3, 3, 3]]), 25, 0.9) == 2
    assert single_image_found([25], [0.95], np.array([[np.nan, 1, 1]]), 25, 0.9) is None
    assert single_image_found([3], [0.99], np.array([[1, 1, 1]]), 25, 0.9) is None


def test_a_find_needs_one_image_with_more_than_a_similar_class_share():
    # a fork seen in three images, each box giving the knife 0.1: Eq. 5.5 sensor
    # 0.7 x 0.1 + 0.005 x 0.9 = 0.0745; Eq. 5.3 from the prior 0.01: 0.0745, then
    # 0.0745^2 / 0.01 = 0.555 against 0.9255^2 / 0.99 = 0.8652 -> 0.3908, then
    # 0.0745 x 0.3908 / 0.01 = 2.911 against 0.9255 x 0.6092 / 0.99 = 0.5695 -> 0.8364
    m = SearchObjectMap(0.1, 0.01, 0.7, 0.005)
    fork = np.array([[2.75, 1.45, 0.77]])
    for _ in range(3):
        m.integrate(fork, np.array([0.1]))
    assert m.prob[0] == pytest.approx(0.8364, abs=1e-4)
    assert m.peak.tolist() == [0.1]
    assert multi_image_found(m, 0.5) == pytest.approx([2.75, 1.45, 0.75])
    assert multi_image_found(m, 0.5, 0.2) is None
    assert m.most_likely(0.2) is None
    # a real detection there, 0.3: sensor 0.2135 -> 17.86 against 0.1296 -> 0.9928
    m.integrate(fork, np.array([0.3]))
    assert m.peak.tolist() == [0.3]
    assert m.prob[0] == pytest.approx(0.9928, abs=1e-4)
    assert multi_image_found(m, 0.5, 0.2) == pytest.approx([2.75, 1.45, 0.75])
    # a second voxel, likelier, but from shares only: the find is the detected one
    other = np.array([[0.15, 1.55, 0.95]])
    for _ in range(6):
        m.integrate(other, np.array([0.12]))
    best, p = m.most_likely()
    assert best == pytest.approx([0.15, 1.55, 0.95]) and p > 0.9928
    assert multi_image_found(m, 0.5, 0.2) == pytest.approx([2.75, 1.45, 0.75])


def test_listing_6_23_collapse_skips_voxels_seen_often_enough():
    # a 2 x 1 x 2 service grid at 0.1 m from (0, 0, 0): column x=0 holds 0.5 (z=0) and
    # 0.2 (z=1); column x=1 holds 0.4 (z=1)
    grid3 = P2.ProbabilityGrid3D(0.1, np.zeros(3), (2, 1, 2), [0.5, 0.0, 0.2, 0.4])
    own = SearchObjectMap(0.1, 0.01, 0.7, 0.005)
    p2 = P2.collapse(grid3, own, threshold=2)
    assert p2 == pytest.approx(np.array([[1 - 0.5 * 0.8, 0.4]]))
    for _ in range(2):                       # voxel (0, 0, 0) seen twice: skipped
        own.integrate(np.array([[0.05, 0.05, 0.05]]), np.array([0.0]))
    p2 = P2.collapse(grid3, own, threshold=2)
    assert p2 == pytest.approx(np.array([[0.2, 0.4]]))
    # into a 0.05 m navigation grid: each column covers 4 cells of 1 - (1 - P)^(1/4)
    nav = GridMap(np.zeros((2, 4), np.int16), 0.05)
    cells = P2.to_navigation_grid(p2, grid3, nav)
    assert cells[:, :2] == pytest.approx(1 - 0.8 ** 0.25)
    assert 1 - np.prod(1 - cells[:, :2]) == pytest.approx(0.2)
    assert 1 - np.prod(1 - cells[:, 2:]) == pytest.approx(0.4)


def test_collapse_skips_what_lies_under_a_seen_surface():
    # one column of three candidates (centres 0.05, 0.15, 0.25 m, 0.3 each): a counter's
    # inside under its top; 1 - 0.7^3 = 0.657 while nothing is seen
    grid3 = P2.ProbabilityGrid3D(0.1, np.zeros(3), (1, 1, 3), [0.3, 0.3, 0.3])

    def seen_at(z, times=2):
        own = SearchObjectMap(0.1, 0.01, 0.7, 0.005)
        for _ in range(times):
            own.integrate(np.array([[0.05, 0.05, z]]), np.array([0.0]))
        return P2.collapse(grid3, own, threshold=2)[0, 0]

    assert seen_at(0.15, times=0) == pytest.approx(1 - 0.7 ** 3)
    # the middle voxel seen: it and the one under it are done, the top one is not
    assert seen_at(0.15) == pytest.approx(0.3)
    # the free voxel just above the top candidate (a surface at a voxel boundary puts its
    # samples there): the whole column is done
    assert seen_at(0.35) == pytest.approx(0.0)
    # two voxels above the top (a wall cabinet over the counter) says nothing of it
    assert seen_at(0.45) == pytest.approx(1 - 0.7 ** 3)
    # seen once of two: not yet
    assert seen_at(0.35, times=1) == pytest.approx(1 - 0.7 ** 3)


def test_uninformed_uniform_probability_on_occupied_cells():
    d = np.zeros((4, 4), np.int16)
    d[0, :] = 100
    d[3, 3] = 100
    grid = GridMap(d, 0.1)
    own = SearchObjectMap(0.1, 0.01, 0.7, 0.005)
    for _ in range(3):                              # column over cell (0, 1) seen 3 times
        own.integrate(np.array([[0.15, 0.05, 0.75]]), np.array([0.0]))
    u = P2.uniform_probability(grid, own, 0.01, threshold=3)
    expected = np.zeros((4, 4))
    expected[0, :] = 0.01
    expected[3, 3] = 0.01
    expected[0, 1] = 0.0
    assert u == pytest.approx(expected)
    assert P2.uniform_probability(grid, own, 0.01, threshold=4)[0, 1] == 0.01


def test_bad_service_grid_is_an_error():
    with pytest.raises(ValueError, match="values for a"):
        P2.ProbabilityGrid3D(0.1, np.zeros(3), (2, 2, 2), [0.1] * 7)
    with pytest.raises(ValueError, match="non-finite"):
        P2.ProbabilityGrid3D(0.1, np.zeros(3), (1, 1, 1), [float("nan")])


def test_uninformed_map_adds_surfaces_seen_above_the_floor():
    # a table top at z = 0.75 over free cell (2, 2) and a floor sample at z = 0.02 over
    # (2, 1): only the table top counts with min_z 0.1 m; it is dropped again once its
    # column was seen threshold times
    grid = GridMap(np.zeros((4, 4), np.int16), 0.1)
    own = SearchObjectMap(0.1, 0.01, 0.7, 0.005)
    own.integrate(np.array([[0.25, 0.25, 0.75], [0.15, 0.25, 0.02]]), np.zeros(2))
    u = P2.uniform_probability(grid, own, 0.01, threshold=3, min_z=0.1)
    expected = np.zeros((4, 4))
    expected[2, 2] = 0.01
    assert u == pytest.approx(expected)
    assert not P2.uniform_probability(grid, own, 0.01, threshold=3).any()
    for _ in range(2):
        own.integrate(np.array([[0.25, 0.25, 0.75]]), np.zeros(1))
    assert not P2.uniform_probability(grid, own, 0.01, threshold=3, min_z=0.1).any()


def test_finding_probability_eq_5_33_per_pose():
    from active_object_search.planning.low_level.view_value import finding_probability
    # pose 0 sees cells (0.5, vis 1, det 1) and (0.2, vis 0.5, det 0.5); pose 2 one cell
    # (0.4, 1, 0.25); pose 1 sees none
    p = finding_probability(np.array([0.5, 0.2, 0.4]), np.array([1.0, 0.5, 1.0]),
                            np.array([1.0, 0.5, 0.25]), np.array([0, 0, 2]), 3)
    assert p == pytest.approx([1 - 0.5 * (1 - 0.05), 0.0, 0.1])


def test_sample_cells_take_the_accessible_cell_nearest_each_block_centre():
    from active_object_search.planning.low_level.next_best_view import sample_cells
    usable = np.zeros((10, 10), dtype=bool)
    usable[2, 2] = True           # block (0, 0): its centre (2, 2) itself
    usable[0, 0] = True           # ... a farther cell of the same block is not taken
    usable[5:10, 9] = True        # block (1, 1), centre (7, 7) blocked: a passage at col 9
    usable[7, 3] = True           # block (1, 0): centre (7, 2), one column off
    cells, blocks = sample_cells(usable, 5)
    got = {tuple(b): tuple(c) for c, b in zip(cells.tolist(), blocks.tolist())}
    # nearest to (7, 7) in the passage: (7, 9), distance 2
    assert got == {(0, 0): (2, 2), (1, 1): (7, 9), (1, 0): (7, 3)}
    assert sample_cells(np.zeros((4, 4), bool), 2)[0].shape == (0, 2)


def test_border_coverage_is_read_behind_the_border():
    from active_object_search.planning.low_level.seen_maps import behind_cells
    grid = GridMap(np.zeros((40, 40), np.int16), 0.05)
    direction = np.full(grid.shape, np.nan)
    direction[20, 10], direction[25, 10], direction[20, 35] = 0.0, math.pi / 2, 0.0
    rows, cols = np.array([20, 25, 20]), np.array([10, 10, 35])
    rb, cb = behind_cells(rows, cols, direction, 0.5, grid)      # 0.5 m = 10 cells
    assert list(zip(rb.tolist(), cb.tolist())) == [(20, 20), (35, 10), (20, 39)]  # clipped
    assert behind_cells(rows, cols, direction, 0.0, grid)[1].tolist() == [10, 10, 35]
    # border cell (20, 10) at (0.525, 1.025), outward +x, behind point (1.025, 1.025).
    # An oblique view 0.5 m away sees the border cell dead ahead at 60 deg (sector 1,
    # so sector 0 is counted as its neighbour) but the point behind at 30 deg bearing,
    # outside the 29 deg half field of view
    border = np.zeros(grid.shape, np.uint8)
    border[20, 10] = 1
    seen = SeenMaps(grid, 8, 1.0, HALF_FOV)
    for _ in range(2):
        seen.add_view(0.525 - 0.5 * math.cos(math.pi / 3), 1.025 - 0.5 * math.sin(math.pi / 3),
                      math.pi / 3)
    assert seen.not_fully_viewed(border, direction, 2)[20, 10] == 0          # at the border
    assert seen.not_fully_viewed(border, direction, 2, behind=0.5)[20, 10] == 1
    # two views straight at it from 0.25 m before the border see the point behind
    for _ in range(2):
        seen.add_view(0.275, 1.025, 0.0)
    assert seen.not_fully_viewed(border, direction, 2, behind=0.5)[20, 10] == 0


def test_view_counts_the_border_where_its_counter_is_read():
    # candidate cell (20, 5) at (0.275, 1.025) heading 0; border cell (20, 10) 0.25 m
    # ahead; with behind 0.5 m it is counted at (20, 20), 0.75 m ahead
    grid = GridMap(np.zeros((40, 40), np.int16), 0.05)
    acc = np.zeros(grid.shape, np.uint8)
    acc[20, 5] = 1
    direction = np.full(grid.shape, np.nan)
    interest = np.zeros(grid.shape, np.uint8)
    interest[20, 10], direction[20, 10] = 1, 0.0
    prev = PreviousPoses(8)
    for s in range(1, 8):
        prev.add(0.275, 1.025, sector_heading(s, 8))
    dist = np.full(grid.shape, np.inf)
    dist[20, 5] = 0.0
    prob = np.zeros(grid.shape)
    prob[20, 22] = 0.1                                  # something to find, 0.85 m ahead
    robot = Pose2D(0.275, 1.025, 0.0)

    def coverage(seen_range, behind):
        import dataclasses
        model = dataclasses.replace(MODEL, sample_spacing=0.05, seen_range=seen_range,
                                    behind=behind)
        return best_view(grid, acc, prob, direction, interest, prev.visited(grid, 1), dist,
                         robot, model).coverage
    assert coverage(0.6, 0.0) == pytest.approx(0.002)      # border at 0.25 m
    assert coverage(0.6, 0.5) == -math.inf                 # its point behind at 0.75 m
    assert coverage(1.0, 0.5) == pytest.approx(0.002)


def test_a_voxel_is_searched_once_its_miss_probability_is_low_enough():
    # the spoon's rate r = 0.6, miss probability 0.02: -ln 0.02 = 3.912. At full range
    # weight each image adds -ln(1 - 0.6) = 0.916: 4 images 3.665 (not yet), 5 images
    # 4.581 (searched), where listing 6.23 would ask for 20
    grid3 = P2.ProbabilityGrid3D(0.1, np.zeros(3), (1, 1, 1), [0.3])
    own = SearchObjectMap(0.1, 0.01, 0.7, 0.005, detection_rate=0.6, miss_probability=0.02)
    at = np.array([[0.05, 0.05, 0.05]])
    for _ in range(4):
        own.integrate(at, np.array([0.0]))
    assert own.evidence[0] == pytest.approx(-4 * np.log(0.4))
    assert P2.collapse(grid3, own, threshold=20)[0, 0] == pytest.approx(0.3)
    own.integrate(at, np.array([0.0]))
    assert own.exhausted(20).tolist() == [True]
    assert P2.collapse(grid3, own, threshold=20)[0, 0] == 0.0
    # at range weight 0.5 an image adds -ln(1 - 0.3) = 0.357: 10 images 3.567, 11 images
    # 3.923 >= 3.912
    half = SearchObjectMap(0.1, 0.01, 0.7, 0.005, detection_rate=0.6, miss_probability=0.02)
    for n in range(1, 12):
        half.integrate(at, np.array([0.0]), np.array([0.5]))
        assert half.exhausted(20).tolist() == [n == 11]
    # without a rate: listing 6.23's 20 range-weighted updates, whatever the evidence
    thesis = SearchObjectMap(0.1, 0.01, 0.7, 0.005)
    for n in range(1, 21):
        thesis.integrate(at, np.array([0.0]))
        assert thesis.exhausted(20).tolist() == [n == 20]
    # a voxel never updated is never searched; a rate of 1 searches it at the first
    # full-weight image (evidence inf), not at a weight-0 one
    assert own.exhausted_at(voxel_keys(np.array([[5.0, 5.0, 0.5]]), 0.1), 20).tolist() \
        == [False]
    one = SearchObjectMap(0.1, 0.01, 0.7, 0.005, detection_rate=1.0)
    one.integrate(at, np.array([0.0]), np.array([0.0]))
    assert one.exhausted(20).tolist() == [False]
    one.integrate(at, np.array([0.0]))
    assert one.exhausted(20).tolist() == [True]
    for bad in (0.0, 1.5, float("nan")):
        with pytest.raises(ValueError, match="detection rate"):
            SearchObjectMap(0.1, 0.01, 0.7, 0.005, detection_rate=bad)
    with pytest.raises(ValueError, match="miss probability"):
        SearchObjectMap(0.1, 0.01, 0.7, 0.005, detection_rate=0.5, miss_probability=1.0)


def test_misses_from_one_side_leave_a_voxel_unsearched():
    # the mouse's rate r = 0.95, miss probability 0.02, q = 0.1 per sector of 8. One
    # full-weight image from the south-west (heading -135 deg seen from the voxel: sector
    # 5) leaves 0.05 of a miss; two leave 0.0025, which the plain rule calls searched.
    # With q: 0.1 + 0.9 x 0.0025 = 0.10225 however many more come from there; one image
    # from the south (sector 6) multiplies it by 0.1 + 0.9 x 0.05 = 0.145: 0.014826
    grid3 = P2.ProbabilityGrid3D(0.1, np.zeros(3), (1, 1, 1), [0.3])
    at = np.array([[0.05, 0.05, 0.05]])
    south_west = np.array([-0.95, -0.95, 1.0])
    south = np.array([0.05, -1.2, 1.0])
    plain = SearchObjectMap(0.1, 0.01, 0.7, 0.005, detection_rate=0.95,
                            miss_probability=0.02)
    sided = SearchObjectMap(0.1, 0.01, 0.7, 0.005, detection_rate=0.95,
                            miss_probability=0.02, direction_sectors=8,
                            direction_miss=0.1)
    for own in (plain, sided):
        own.integrate(at, np.array([0.0]), origin=south_west)
    assert sided.miss_chance()[0] == pytest.approx(0.145)
    for own in (plain, sided):
        own.integrate(at, np.array([0.0]), origin=south_west)
    assert plain.exhausted(20).tolist() == [True]
    assert sided.miss_chance()[0] == pytest.approx(0.10225)
    assert sided.sector_evidence[0, 5] == pytest.approx(-2 * np.log(0.05))
    assert sided.exhausted(20).tolist() == [False]
    assert P2.collapse(grid3, sided, threshold=20)[0, 0] == pytest.approx(0.3)
    for _ in range(10):
        sided.integrate(at, np.array([0.0]), origin=south_west)
    assert sided.miss_chance()[0] == pytest.approx(0.1)
    assert sided.exhausted(20).tolist() == [False]
    two = SearchObjectMap(0.1, 0.01, 0.7, 0.005, detection_rate=0.95,
                          miss_probability=0.02, direction_sectors=8, direction_miss=0.1)
    for origin in (south_west, south_west, south):
        two.integrate(at, np.array([0.0]), origin=origin)
    assert two.sector_evidence[0, 6] == pytest.approx(-np.log(0.05))
    assert two.miss_chance()[0] == pytest.approx(0.10225 * 0.145)
    assert two.exhausted(20).tolist() == [True]
    assert P2.collapse(grid3, two, threshold=20)[0, 0] == 0.0
    # without camera positions every image counts as one direction (sector 0)
    blind = SearchObjectMap(0.1, 0.01, 0.7, 0.005, detection_rate=0.95,
                            miss_probability=0.02, direction_miss=0.1)
    for _ in range(5):
        blind.integrate(at, np.array([0.0]))
    assert blind.sector_evidence[0, 0] == pytest.approx(-5 * np.log(0.05))
    assert blind.exhausted(20).tolist() == [False]
    for bad in ({"direction_sectors": 0}, {"direction_miss": 1.0},
                {"direction_miss": -0.1}):
        with pytest.raises(ValueError, match="direction"):
            SearchObjectMap(0.1, 0.01, 0.7, 0.005, detection_rate=0.5, **bad)


def test_the_uninformed_map_uses_the_same_rule():
    # one occupied cell; r = 0.5, miss probability 0.2: -ln 0.2 = 1.609, an image adds
    # -ln 0.5 = 0.693: 2 images 1.386 keep the cell, 3 images 2.079 drop it
    d = np.zeros((1, 2), np.int16)
    d[0, 1] = 100
    grid = GridMap(d, 0.1)
    own = SearchObjectMap(0.1, 0.01, 0.7, 0.005, detection_rate=0.5, miss_probability=0.2)
    for n in range(1, 4):
        own.integrate(np.array([[0.15, 0.05, 0.75]]), np.array([0.0]))
        assert P2.uniform_probability(grid, own, 0.01, threshold=20)[0, 1] == \
            (0.0 if n == 3 else 0.01)


def test_voxels_above_what_a_detecting_image_shows_are_left_out():
    # camera at 1.0 m reaching 15 deg up, spoon seen up to 1.6 m: 1 + 1.6 tan 15 deg =
    # 1.4287 m; for the camera's 3.5 m: 1.9378 m
    assert P2.visible_height(1.0, 15.0, 1.6) == pytest.approx(1.0 + 1.6 * 0.2679492)
    assert P2.visible_height(1.0, 15.0, 3.5) == pytest.approx(1.9378222)
    # one column at 0.1 m: 0.3 on a counter (centre 0.85 m) and 0.4 on a fridge top
    # (centre 1.85 m, bottom 1.8 m): 1 - 0.7 x 0.6 = 0.58 without the limit, 0.3 with it
    grid3 = P2.ProbabilityGrid3D(0.1, np.zeros(3), (1, 1, 19), [0.0] * 8 + [0.3] +
                                 [0.0] * 9 + [0.4])
    own = SearchObjectMap(0.1, 0.01, 0.7, 0.005)
    assert P2.collapse(grid3, own, 20)[0, 0] == pytest.approx(0.58)
    assert P2.collapse(grid3, own, 20, max_z=1.4287)[0, 0] == pytest.approx(0.3)
    # a limit of 1.8 m keeps the fridge voxel (its bottom is not above it), 1.79 drops it
    assert P2.collapse(grid3, own, 20, max_z=1.8 + 1e-9)[0, 0] == pytest.approx(0.58)
    assert P2.collapse(grid3, own, 20, max_z=1.79)[0, 0] == pytest.approx(0.3)
    # the uninformed map: a surface seen at 1.85 m does not make its free cell a
    # candidate under the spoon's limit; one at 0.75 m does
    grid = GridMap(np.zeros((1, 2), np.int16), 0.1)
    top = SearchObjectMap(0.1, 0.01, 0.7, 0.005)
    top.integrate(np.array([[0.05, 0.05, 1.85], [0.15, 0.05, 0.75]]), np.zeros(2))
    u = P2.uniform_probability(grid, top, 0.01, 20, min_z=0.1, max_z=1.4287)
    assert u.tolist() == [[0.0, 0.01]]
    assert P2.uniform_probability(grid, top, 0.01, 20, min_z=0.1).tolist() == [[0.01, 0.01]]


def test_line_of_sight_over_seen_surfaces():
    from active_object_search.planning.low_level.visibility import (line_of_sight,
                                                                     ray_samples)
    # camera at 1.0 m in cell (0, 0) of a 1 x 30 strip of 0.05 m cells, the target 20
    # cells (1.0 m) east at 0.86 m: at cell 10 (t 0.5) the line is at 0.93 m, at cell 16
    # (t 0.8) at 0.888 m
    cells, t, valid = ray_samples(np.array([[0, 20]]), 0.05, 0.1)
    # samples every 0.05 m from cell 1 up to, not into, the last 0.1 m: cells 1..17
    assert cells[0, valid[0], 1].tolist() == list(range(1, 18))
    assert t[0, valid[0]] == pytest.approx(np.arange(1, 18) / 20.0)
    sample_idx = cells[:, :, 1]

    def mask(*voxels):
        return sum(1 << k for k in voxels)

    def visible(at, bits, tolerance=0.05, transmission=0.0):
        levels = np.zeros(30, dtype=np.int64)
        levels[at] = bits
        return line_of_sight(levels, sample_idx, t, valid, 1.0, np.array([0.86]), 0.1,
                             tolerance, transmission)[0]

    bottle = mask(9, 10, 11)                   # 0.9-1.2 m
    assert visible(10, bottle) == 0.0          # 0.93 + 0.05 m lies in voxel 9: hidden
    assert visible(10, mask(*range(9))) == 1.0  # a counter whose top voxel is 0.8-0.9 m
    assert visible(10, mask(15, 16, 17)) == 1.0  # a wall cabinet above the line
    # at cell 16 the line (0.888 m) grazes a counter top in voxel 8: half a voxel of
    # tolerance (0.938 m, voxel 9) keeps it visible, none hides it
    assert visible(16, mask(8)) == 1.0
    assert visible(16, mask(8), tolerance=0.0) == 0.0
    assert visible(19, mask(*range(20))) == 1.0  # the target's own column (last 0.1 m)
    # partly hiding surfaces: each hiding sample lets the transmission through
    levels = np.zeros(30, dtype=np.int64)
    levels[10:12] = bottle
    assert line_of_sight(levels, sample_idx, t, valid, 1.0, np.array([0.86]), 0.1, 0.05,
                         0.5)[0] == pytest.approx(0.25)


def occlusion_setup():
    """One object cell (30, 20) at 0.9 m and a wall of seen surface 1.2 m high at column
    15, rows 28-32, between it and the poses west of it (all views along heading 0)."""
    shape = (60, 60)
    grid = GridMap(np.zeros(shape, np.int16), RES)
    acc = np.zeros(shape, np.uint8)
    prob = np.zeros(shape)
    direction = np.full(shape, np.nan)
    prob[30, 20] = 0.5
    interest = np.zeros(shape, np.uint8)
    interest[30, 21], direction[30, 21] = 1, 0.0
    interest[25, 21], direction[25, 21] = 1, 0.0
    levels = np.zeros(shape, dtype=np.int64)
    levels[28:33, 15] = sum(1 << k for k in range(12))    # 0-1.2 m
    target_z = np.full(shape, 0.9)
    return grid, acc, prob, direction, interest, levels, target_z


def test_a_hidden_object_is_not_counted_and_a_clear_view_wins():
    grid, acc, prob, direction, interest, levels, target_z = occlusion_setup()
    acc[30, 10] = 1
    acc[27, 10] = 1
    dist = np.full(grid.shape, np.inf)
    dist[30, 10], dist[27, 10] = 0.0, 0.3
    prev = PreviousPoses(8)
    for cell in ((30, 10), (27, 10)):
        for s in range(1, 8):
            prev.add(cell[1] * RES + 0.05, cell[0] * RES + 0.05, sector_heading(s, 8))
    robot = Pose2D(1.05, 3.05, 0.0)
    model = dataclasses.replace(MODEL, occlusion=True, camera_height=1.0, voxel=0.1)
    blind = best_view(grid, acc, prob, direction, interest, prev.visited(grid, 1), dist,
                      robot, MODEL)
    seeing = best_view(grid, acc, prob, direction, interest, prev.visited(grid, 1), dist,
                       robot, model, levels=levels, target_height=target_z)
    # without the line of sight the straight view wins: P = 0.5 (range 1 m, on its axis)
    assert (blind.pose.x, blind.pose.y) == pytest.approx((1.05, 3.05))
    assert blind.p_find == pytest.approx(0.5)
    # with it the wall (surfaces 0-1.2 m; the line at 0.95 m, + 0.05 m: voxel 9 or 10)
    # hides the object from (30, 10); from (27, 10) (offset (3, 10)) the line's sample at
    # column 15 lies in row 28, inside the wall, too: both hidden, P 0
    assert seeing.p_find == 0.0
    acc[26, 12], dist[26, 12] = 1, 0.5
    for s in range(1, 8):
        prev.add(1.25, 2.65, sector_heading(s, 8))
    seeing = best_view(grid, acc, prob, direction, interest, prev.visited(grid, 1), dist,
                       robot, model, levels=levels, target_height=target_z)
    # from (26, 12), offset (4, 8): 0.894 m at atan(4/8) = 26.57 deg off the axis, the
    # angle term (29 - 26.57) / 10; the line's samples every 0.1 m reach column 15 at
    # t = 0.335, row 26 + rint(1.34) = 27: south of the wall, visible
    bearing = math.atan2(4, 8)
    det = (HALF_FOV - bearing) / EDGE
    assert (seeing.pose.x, seeing.pose.y) == pytest.approx((1.25, 2.65))
    assert seeing.p_find == pytest.approx(0.5 * det, rel=1e-6)


def test_residual_pass_counts_poses_without_border_cells():
    # the one-pose setup with every border cell fully viewed: the thesis' rule ends the
    # search; the residual pass counts the pose with B = 0: value P / T
    grid, acc, prob, direction, interest, prev, dist = one_pose_setup()
    robot = Pose2D(0.05, 3.05, math.pi / 2)
    none = np.zeros_like(interest)
    gated = best_view(grid, acc, prob, direction, none, prev.visited(grid, 1), dist,
                      robot, MODEL)
    assert gated.value == -math.inf and search_finished(gated.p_find_left, gated.coverage)
    residual = best_view(grid, acc, prob, direction, none, prev.visited(grid, 1), dist,
                         robot, MODEL, require_coverage=False)
    full = best_view(grid, acc, prob, direction, interest, prev.visited(grid, 1), dist,
                     robot, MODEL)
    assert residual.p_find == pytest.approx(full.p_find) and residual.p_find > 0.5
    assert residual.coverage == 0.0
    t = (math.pi / 2) / 0.4 + 1.0 / 0.2 + 3.0
    assert residual.value == pytest.approx(full.p_find / t)
    assert residual.p_find_left == pytest.approx(full.p_find)


def test_heights_for_the_line_of_sight():
    # column x=0 holds 0.75 at z centre 0.05 and 0.5 at 0.15: the line of sight aims at
    # the higher one, 0.15 m, whatever the lower one holds
    grid3 = P2.ProbabilityGrid3D(0.1, np.zeros(3), (2, 1, 2), [0.75, 0.0, 0.5, 0.0])
    own = SearchObjectMap(0.1, 0.01, 0.7, 0.005)
    p2, z2 = P2.collapse(grid3, own, threshold=2, heights=True)
    assert p2[0, 0] == pytest.approx(1 - 0.25 * 0.5) and p2[0, 1] == 0.0
    assert z2[0, 0] == pytest.approx(0.15)
    assert np.isnan(z2[0, 1])
    # voxels above max_z are not kept: then the lower one, 0.05 m
    _, low = P2.collapse(grid3, own, threshold=2, max_z=0.09, heights=True)
    assert low[0, 0] == pytest.approx(0.05)
    nav = GridMap(np.zeros((2, 4), np.int16), 0.05)
    prob, target = P2.informed_probability(grid3, own, 2, nav, default_height=1.0)
    assert target[:, :2] == pytest.approx(z2[0, 0]) and target[:, 2:] == pytest.approx(1.0)
    assert 1 - np.prod(1 - prob[:, :2]) == pytest.approx(p2[0, 0])
    # the search's own surfaces: samples at 0.93 and 1.17 m over (0.02, 0.02): voxels 9
    # and 11 of that 0.1 m column, on its four 0.05 m cells; the highest centre 1.15 m
    own.integrate(np.array([[0.02, 0.02, 0.93], [0.02, 0.02, 1.17]]), np.zeros(2))
    levels = P2.surface_levels(own, nav)
    assert (levels[:, :2] == (1 << 9) | (1 << 11)).all() and (levels[:, 2:] == 0).all()
    top = P2.surface_top(own, nav)
    assert top[:, :2] == pytest.approx(1.15) and top[:, 2:] == pytest.approx(0.0)


def test_miss_weight_by_the_line_of_sight_to_each_sample():
    from active_object_search.planning.low_level.visibility import transmission_to_points
    # the strip of test_line_of_sight_over_seen_surfaces as a grid: camera over cell 0's
    # centre at 1.0 m, samples over cell 20's centre (1.0 m east) at 0.86 m; the line is
    # sampled at cells 1..17 and is at 0.93 m over cell 10
    grid = GridMap(np.zeros((1, 30), np.int16), 0.05)
    levels = np.zeros((1, 30), dtype=np.int64)
    bottle = (1 << 9) | (1 << 10) | (1 << 11)
    cam = np.array([0.025, 0.025, 1.0])
    target = np.array([[1.025, 0.025, 0.86]])
    assert transmission_to_points(levels, grid, cam, target, 0.1, 0.05, 0.5).tolist() == [1.0]
    levels[0, 10:12] = bottle                  # two hiding samples: 0.5 ** 2
    assert transmission_to_points(levels, grid, cam, target, 0.1, 0.05, 0.5) == \
        pytest.approx([0.25])
    assert transmission_to_points(levels, grid, cam, target, 0.1, 0.05, 0.0).tolist() == [0.0]
    # a bottle in the last 0.1 m (cells 18, 19: the target's own voxel) hides nothing; a
    # NaN sample gets 1 (the map drops it); a line leaving the grid is not hidden there
    levels[0, 10:12] = 0
    levels[0, 18:20] = bottle
    pts = np.array([[1.025, 0.025, 0.86], [np.nan, 0.0, 0.9], [1.025, -0.5, 0.86]])
    assert transmission_to_points(levels, grid, cam, pts, 0.1, 0.05, 0.5).tolist() == \
        [1.0, 1.0, 1.0]


def test_rays_that_pass_through_a_hit_voxel_clear_it():
    from active_object_search.planning.low_level.search_object_map import (LOGODDS_HIT,
                                                                           LOGODDS_MISS)
    assert LOGODDS_HIT == pytest.approx(0.8473, abs=1e-4)      # ln(0.7 / 0.3)
    assert LOGODDS_MISS == pytest.approx(-0.4055, abs=1e-4)    # ln(0.4 / 0.6)
    own = SearchObjectMap(0.1, 0.01, 0.7, 0.005)
    # image A, camera 1 m south of voxel (5, 0, 10): one sample ends in it (a pose error
    # put a wall's point there); its ray passes voxels (5, -10..-1, 10) only
    own.integrate(np.array([[0.55, 0.05, 1.05]]), np.zeros(1),
                  origin=np.array([0.55, -0.96, 1.05]))
    phantom = voxel_keys(np.array([[0.55, 0.05, 1.05]]), 0.1)
    assert own.hits.tolist() == [1] and own.occupied().tolist() == [True]
    assert own.passes_at(voxel_keys(np.array([[0.55, -0.45, 1.05]]), 0.1)).tolist() == [1]
    # images B, C, D look east along y = 0.05 from x = 0.02 to a wall sample at 1.03 m:
    # 1.01 m sampled every 0.05 m from 0.07 to 0.97 m, voxels x 0..9 passed once each,
    # the wall's voxel x = 10 hit (and not passed)
    ray = (np.array([[1.03, 0.05, 1.05]]), np.zeros(1))
    own.integrate(*ray, origin=np.array([0.02, 0.05, 1.05]))
    passed = voxel_keys(np.column_stack([np.arange(10) * 0.1 + 0.05, np.full(10, 0.05),
                                         np.full(10, 1.05)]), 0.1)
    assert own.passes_at(passed).tolist() == [1] * 10
    wall = voxel_keys(ray[0], 0.1)
    assert own.passes_at(wall).tolist() == [0]
    own.integrate(*ray, origin=np.array([0.02, 0.05, 1.05]))
    # one hit, two passes: 0.8473 - 0.8109 = 0.036 > 0, still a surface
    at = np.searchsorted(own.keys, phantom)
    assert own.occupied()[at].tolist() == [True]
    own.integrate(*ray, origin=np.array([0.02, 0.05, 1.05]))
    # three passes: 0.8473 - 1.2164 < 0, free; the wall (three hits) stays
    occ = dict(zip(own.keys.tolist(), own.occupied().tolist()))
    assert occ[int(phantom[0])] is False and occ[int(wall[0])] is True
    # the line of sight's bit masks: voxel 10 over x 0.5-0.6 gone, over 1.0-1.1 kept
    nav = GridMap(np.zeros((2, 24), np.int16), 0.05)
    levels = P2.surface_levels(own, nav)
    assert (levels[:, 10:12] == 0).all() and (levels[:, 20:22] == 1 << 10).all()
    # without camera positions every hit voxel hides, as before
    plain = SearchObjectMap(0.1, 0.01, 0.7, 0.005)
    for _ in range(3):
        plain.integrate(np.array([[0.55, 0.05, 1.05], [1.03, 0.05, 1.05]]), np.zeros(2))
    assert plain.occupied().tolist() == [True, True] and not len(plain.pass_keys)


def test_view_benchmark_cli(capsys):
    from active_object_search.planning.low_level.view_benchmark import main
    assert main(["--width", "1"]) == 2
    assert "at least 2 m" in capsys.readouterr().err
    assert main(["--width", "3", "--depth", "3", "--repeat", "1"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert [line.split()[0] for line in lines] == \
        ["variant=thesis", "variant=occlusion", "variant=occlusion_residual"]
