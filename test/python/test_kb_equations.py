"""Eq. 5.1, 5.2, 5.12 and the smoothing/estimation of the KB on hand-computed inputs."""
from __future__ import annotations

import numpy as np
import pytest

from active_object_search.kb.build import kb_from_sums, overall_rate
from active_object_search.kb.equations import (kb_eq_5_1, kb_star_eq_5_12, kb_sums,
                                               object_presence, smoothed_kb)
from active_object_search.kb.options import KbBuildOptions
from active_object_search.kb.sources import KbSourceError

# three images, two room types, two objects
PLACE = np.array([[0.8, 0.2],
                  [0.5, 0.5],
                  [0.0, 1.0]])
PRESENCE = np.array([[1.0, 0.0],
                     [1.0, 1.0],
                     [0.0, 1.0]])


def test_eq_5_1_hand_computed():
    kb = kb_eq_5_1(PLACE, PRESENCE)
    # room 0: (0.8*1 + 0.5*1 + 0) / (0.8 + 0.5 + 0) = 1.3 / 1.3 = 1
    #         (0.8*0 + 0.5*1 + 0) / 1.3 = 0.5 / 1.3
    # room 1: (0.2*1 + 0.5*1 + 0) / (0.2 + 0.5 + 1.0) = 0.7 / 1.7
    #         (0 + 0.5 + 1.0) / 1.7 = 1.5 / 1.7
    expected = np.array([[1.0, 0.5 / 1.3],
                         [0.7 / 1.7, 1.5 / 1.7]])
    np.testing.assert_allclose(kb, expected, rtol=1e-12)


def test_eq_5_1_room_without_images_is_nan():
    place = np.array([[1.0, 0.0], [1.0, 0.0]])
    kb = kb_eq_5_1(place, PRESENCE[:2])
    np.testing.assert_allclose(kb[0], [1.0, 0.5])
    assert np.all(np.isnan(kb[1]))


def test_eq_5_1_rejects_bad_input():
    with pytest.raises(ValueError, match="same number of images"):
        kb_eq_5_1(PLACE, PRESENCE[:2])
    with pytest.raises(ValueError, match="finite"):
        kb_eq_5_1(np.array([[np.nan, 1.0]]), np.array([[1.0, 0.0]]))
    with pytest.raises(ValueError, match="non-negative"):
        kb_eq_5_1(np.array([[-0.1, 1.0]]), np.array([[1.0, 0.0]]))


def test_eq_5_2_threshold():
    conf = np.array([[0.0, 0.49, 0.5, 0.93, np.nan]])
    np.testing.assert_array_equal(object_presence(conf, 0.5), [[0, 0, 1, 1, 0]])


def test_eq_5_12_hand_computed():
    kb = np.array([[0.75, 0.0], [0.19, 1.0]])
    star = kb_star_eq_5_12(kb, 2.0)
    # 1 - sqrt(0.25) = 0.5; 1 - sqrt(1) = 0; 1 - sqrt(0.81) = 0.1; 1 - sqrt(0) = 1
    np.testing.assert_allclose(star, [[0.5, 0.0], [0.1, 1.0]], atol=1e-15)
    np.testing.assert_allclose(kb_star_eq_5_12(kb, 1.0), kb, atol=1e-15)


def test_eq_5_12_inverts_the_image_probability():
    # an image of N_v independent cells contains the object with probability KB again
    kb = np.array([[1e-4, 0.3, 0.9]])
    star = kb_star_eq_5_12(kb, 1000.0)
    np.testing.assert_allclose(1.0 - (1.0 - star) ** 1000, kb, rtol=1e-9)


def test_eq_5_12_rejects_bad_input():
    with pytest.raises(ValueError, match="N_v"):
        kb_star_eq_5_12(np.array([[0.5]]), 0.5)
    with pytest.raises(ValueError, match=r"\[0, 1\]"):
        kb_star_eq_5_12(np.array([[1.5]]), 10.0)


def test_smoothed_kb_hand_computed():
    num = np.array([[2.0, 0.0]])
    den = np.array([4.0])
    prior = np.array([0.1, 0.3])
    # (2 + 1*0.1) / (4 + 1) = 0.42, (0 + 0.3) / 5 = 0.06
    np.testing.assert_allclose(smoothed_kb(num, den, prior, 1.0), [[0.42, 0.06]])


@pytest.mark.parametrize("seed", range(5))
def test_smoothing_bounds(seed):
    rng = np.random.default_rng(seed)
    n_img, n_rooms, n_obj = 40, 6, 7
    place = (rng.random((n_img, n_rooms)) < 0.3).astype(float)
    place[:, 5] = 0.0                      # a room type without any image
    presence = (rng.random((n_img, n_obj)) < 0.4).astype(float)
    presence[:, 0] = 1.0                   # an object in every image
    presence[:, 1] = 0.0                   # an object in no image
    num, den = kb_sums(place, presence)
    build = kb_from_sums(num, den, {}, KbBuildOptions(prior_images=0.5, min_images=3))
    assert np.all(build.kb > 0.0) and np.all(build.kb < 1.0)
    assert np.all(build.overall_rate > 0.0) and np.all(build.overall_rate < 1.0)
    assert build.estimated[5]
    # the room without images is its prior: the overall rate
    np.testing.assert_allclose(build.kb[5], build.overall_rate)


def test_overall_rate_hand_computed():
    num = np.array([[1.0, 0.0], [2.0, 3.0]])
    den = np.array([2.0, 3.0])
    # (3 + 0.5) / (5 + 1), (3 + 0.5) / 6
    np.testing.assert_allclose(overall_rate(num, den), [3.5 / 6, 3.5 / 6])


def test_estimated_room_uses_kin_prior_hand_computed():
    # rooms: 0 and 1 well sampled, 2 with one image, estimated from kin 0
    num = np.array([[8.0, 2.0], [1.0, 9.0], [1.0, 0.0]])
    den = np.array([10.0, 10.0, 1.0])
    opts = KbBuildOptions(prior_images=2.0, min_images=5.0, kin_weight=0.5)
    build = kb_from_sums(num, den, {2: (0,)}, opts)
    p_all = np.array([(10 + 0.5) / 22, (11 + 0.5) / 22])
    kin0 = (num[0] + 2 * p_all) / (10 + 2)
    prior2 = 0.5 * kin0 + 0.5 * p_all
    np.testing.assert_allclose(build.kb[2], (num[2] + 2 * prior2) / (1 + 2))
    np.testing.assert_allclose(build.kb[0], kin0)
    np.testing.assert_array_equal(build.estimated, [False, False, True])
    np.testing.assert_allclose(build.raw[2], [1.0, 0.0])


def test_kin_must_be_well_sampled():
    num = np.array([[1.0], [1.0], [5.0]])
    den = np.array([1.0, 1.0, 10.0])
    with pytest.raises(KbSourceError, match="well sampled"):
        kb_from_sums(num, den, {0: (1,)}, KbBuildOptions(min_images=5.0))


def test_kin_ignored_for_well_sampled_room():
    num = np.array([[8.0, 2.0], [1.0, 9.0]])
    den = np.array([10.0, 10.0])
    opts = KbBuildOptions(prior_images=2.0, min_images=5.0)
    with_kin = kb_from_sums(num, den, {1: (0,)}, opts)
    without = kb_from_sums(num, den, {}, opts)
    np.testing.assert_array_equal(with_kin.kb, without.kb)
