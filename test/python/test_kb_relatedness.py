"""Room-type similarity and the Eq. 5.9 matrix P(R_c | R_I) (thesis 5.5.3)."""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from active_object_search import kb
from active_object_search.kb.options import RelatednessOptions
from active_object_search.kb.relatedness import (combined_similarity, cosine_similarity,
                                                 profile_similarity, sensor_model_eq_5_9,
                                                 symmetric_sinkhorn)

OPTS = RelatednessOptions()


def test_cosine_similarity_hand_computed():
    v = np.array([[1.0, 0.0], [1.0, 1.0], [0.0, 2.0]])
    s = cosine_similarity(v)
    r = 1 / np.sqrt(2)
    np.testing.assert_allclose(s, [[1, r, 0], [r, 1, r], [0, r, 1]], atol=1e-15)


def test_profile_similarity_hand_computed():
    # log-lift profiles: rows 0 and 1 share their pattern, row 2 is its opposite
    kb_rows = np.exp(np.array([[-1.0, -3.0], [-1.5, -3.5], [-3.0, -1.0]]))
    s = profile_similarity(kb_rows)
    # column means of log KB: (-11/6, -15/6); centred rows: (5/6, -3/6), (2/6, -6/6),
    # (-7/6, 9/6); cosines then cut at 0
    a, b, c = np.array([5, -3]), np.array([2, -6]), np.array([-7, 9])
    cos = lambda x, y: x @ y / np.linalg.norm(x) / np.linalg.norm(y)  # noqa: E731
    expected = np.array([[1, cos(a, b), 0], [cos(a, b), 1, 0], [0, 0, 1]])
    np.testing.assert_allclose(s, expected, atol=1e-12)


def test_sinkhorn_three_types_is_one_half():
    # the only symmetric doubly stochastic 3x3 matrix with zero diagonal has 0.5 off it
    w = np.array([[0, 1.0, 5.0], [1.0, 0, 0.2], [5.0, 0.2, 0]])
    d = symmetric_sinkhorn(w, 1e-13, 100000)
    np.testing.assert_allclose(d, 0.5 * (1 - np.eye(3)), atol=1e-10)


def test_sinkhorn_keeps_a_doubly_stochastic_matrix():
    w = np.array([[0, 0.5, 0.25, 0.25], [0.5, 0, 0.25, 0.25],
                  [0.25, 0.25, 0, 0.5], [0.25, 0.25, 0.5, 0]])
    np.testing.assert_allclose(symmetric_sinkhorn(w, 1e-14, 1000), w, atol=1e-12)


def test_sensor_model_four_types_hand_computed():
    # S has one block of two close pairs; weights exp((S-1)/T)
    s = np.array([[1, 0.9, 0.1, 0.1], [0.9, 1, 0.1, 0.1],
                  [0.1, 0.1, 1, 0.9], [0.1, 0.1, 0.9, 1]])
    opts = RelatednessOptions(v_eq=0.6, temperature=0.1)
    m = sensor_model_eq_5_9(s, opts)
    # every row of W is (e^-1, e^-9, e^-9) in the same pattern, so it is already doubly
    # stochastic after one scale: close pair e^-1 / (e^-1 + 2 e^-9)
    near = np.exp(-1) / (np.exp(-1) + 2 * np.exp(-9))
    far = np.exp(-9) / (np.exp(-1) + 2 * np.exp(-9))
    expected = 0.4 * np.array([[0, near, far, far], [near, 0, far, far],
                               [far, far, 0, near], [far, far, near, 0]])
    np.fill_diagonal(expected, 0.6)
    np.testing.assert_allclose(m, expected, atol=1e-12)


def test_combined_similarity_weights():
    a = np.array([[1, 0.2], [0.2, 1]])
    b = np.array([[1, 0.6], [0.6, 1]])
    np.testing.assert_allclose(combined_similarity(a, b, 0.25), [[1, 0.5], [0.5, 1]])


@pytest.fixture(scope="module")
def shipped():
    return kb.load_relatedness()


def test_shipped_sensor_model_symmetric_with_v_eq_diagonal(shipped):
    assert shipped.shape == (60, 60)
    np.testing.assert_array_equal(shipped, shipped.T)
    np.testing.assert_allclose(np.diag(shipped), OPTS.v_eq)
    assert np.all(shipped > 0)


def test_shipped_diagonal_dominates_every_row(shipped):
    # an image of type r must make its cells more likely r than any other type: V_eq
    # above the largest off-diagonal entry, (1 - V_eq) max D, i.e. V_eq > m / (1 + m)
    off = shipped - np.diag(np.diag(shipped))
    assert np.all(np.diag(shipped) > off.max(axis=1))
    m = (off / (1.0 - OPTS.v_eq)).max()
    assert OPTS.v_eq > m / (1.0 + m)


def test_shipped_sensor_model_rows_are_distributions(shipped):
    np.testing.assert_allclose(shipped.sum(axis=1), 1.0, atol=1e-6)
    np.testing.assert_allclose(shipped.sum(axis=0), 1.0, atol=1e-6)


def test_uniform_classification_keeps_the_uniform_prior(shipped):
    # Eq. 5.9 with P(R_I | I) uniform gives P(R_c | I) = 1/|R|, the prior of Eq. 5.7
    uniform = np.full(60, 1 / 60)
    np.testing.assert_allclose(uniform @ shipped, uniform, atol=1e-7)


def test_shipped_similarity_symmetric_in_unit_range():
    s = kb.load_room_similarity()
    np.testing.assert_array_equal(s, s.T)
    np.testing.assert_array_equal(np.diag(s), 1.0)
    assert np.all((s >= 0) & (s <= 1))


def test_other_v_eq_recomputed():
    m = kb.load_relatedness(v_eq=0.6)
    np.testing.assert_allclose(np.diag(m), 0.6)
    np.testing.assert_allclose(m.sum(axis=1), 1.0, atol=1e-9)
    np.testing.assert_allclose(m, m.T, atol=1e-15)


@pytest.mark.parametrize("v_eq", [0.0, 1.0])
def test_v_eq_out_of_range(v_eq):
    with pytest.raises(ValueError, match="V_eq"):
        sensor_model_eq_5_9(np.eye(4), _opts(v_eq))


def _opts(v_eq: float) -> RelatednessOptions:
    # bypass the options' own range check to reach the equation's
    o = RelatednessOptions()
    object.__setattr__(o, "v_eq", v_eq)
    return o


def test_other_v_eq_rescaled_equals_recomputed():
    recomputed = sensor_model_eq_5_9(kb.load_room_similarity(),
                                     dataclasses.replace(OPTS, v_eq=0.55))
    np.testing.assert_allclose(kb.load_relatedness(v_eq=0.55), recomputed, atol=1e-7)
    np.testing.assert_allclose(kb.load_relatedness(temperature=OPTS.temperature),
                               kb.load_relatedness(), atol=1e-7)
