"""Room-type relatedness and the room-type sensor-model matrix P(R_c | R_I) of Eq. 5.9
(thesis 5.5.3).

The thesis weighted the off-diagonal entries by ConceptNet relatedness (Divisi2). Here the
similarity S of two room types combines two real sources (docs/knowledge_base.md):

- the cosine similarity of sentence embeddings of the type names (all-MiniLM-L6-v2,
  computed once and shipped as ``room_name_embeddings.npy``), and
- the similarity of the types' object profiles in the KB (cosine of their log-lifts
  log KB[r] - mean over types of log KB).

The Eq. 5.9 matrix is V_eq on the diagonal and (1 - V_eq) D off it, where D is the
symmetric doubly stochastic matrix (zero diagonal) obtained from the weights
exp((S - 1) / temperature) by symmetric Sinkhorn scaling. So the matrix is symmetric, its
rows are distributions P(R_c | R_I), and a uniform image classification maps onto the
uniform prior of Eq. 5.7 (its columns sum to 1 too).
"""
from __future__ import annotations

import numpy as np

from active_object_search.kb.options import RelatednessOptions


def cosine_similarity(vectors: np.ndarray) -> np.ndarray:
    """Cosine similarity of the rows of ``vectors``, exactly symmetric, 1 on the diagonal."""
    v = np.asarray(vectors, dtype=float)
    norms = np.linalg.norm(v, axis=1)
    if np.any(norms == 0) or not np.all(np.isfinite(v)):
        raise ValueError("cosine similarity: every vector must be finite and non-zero")
    u = v / norms[:, None]
    sim = u @ u.T
    sim = 0.5 * (sim + sim.T)
    np.fill_diagonal(sim, 1.0)
    return np.clip(sim, -1.0, 1.0)


def embedding_similarity(embeddings: np.ndarray) -> np.ndarray:
    """Name similarity in [0, 1]: cosine of the embeddings, negative values cut to 0."""
    return np.clip(cosine_similarity(embeddings), 0.0, 1.0)


def profile_similarity(kb: np.ndarray) -> np.ndarray:
    """Object-profile similarity in [0, 1]: cosine of the log-lift profiles
    log KB[r, o] - mean_r' log KB[r', o] (which objects are more or less common in r than
    in the average room type), cut at 0."""
    kb = np.asarray(kb, dtype=float)
    if np.any(kb <= 0) or np.any(kb >= 1) or not np.all(np.isfinite(kb)):
        raise ValueError("profile similarity needs KB entries strictly inside (0, 1)")
    log_kb = np.log(kb)
    return np.clip(cosine_similarity(log_kb - log_kb.mean(axis=0, keepdims=True)), 0.0, 1.0)


def combined_similarity(name_similarity: np.ndarray, kb_similarity: np.ndarray,
                        embedding_weight: float) -> np.ndarray:
    """S = w S_names + (1 - w) S_profile, symmetric with 1 on the diagonal."""
    if not 0.0 <= embedding_weight <= 1.0:
        raise ValueError("embedding_weight must be in [0, 1], got %r" % embedding_weight)
    s = embedding_weight * np.asarray(name_similarity) \
        + (1.0 - embedding_weight) * np.asarray(kb_similarity)
    s = 0.5 * (s + s.T)
    np.fill_diagonal(s, 1.0)
    return s


def symmetric_sinkhorn(weights: np.ndarray, tolerance: float,
                       max_iterations: int) -> np.ndarray:
    """The symmetric doubly stochastic matrix diag(d) W diag(d) for a symmetric,
    non-negative W with zero diagonal and positive off-diagonal entries (Sinkhorn-Knopp,
    symmetric form: d <- sqrt(d / (W d)))."""
    w = np.asarray(weights, dtype=float)
    if w.ndim != 2 or w.shape[0] != w.shape[1] or w.shape[0] < 3:
        raise ValueError("symmetric Sinkhorn: need a square matrix of size >= 3")
    if not np.allclose(w, w.T, rtol=0, atol=1e-15) or np.any(w < 0):
        raise ValueError("symmetric Sinkhorn: weights must be symmetric and non-negative")
    d = np.ones(w.shape[0]) / np.sqrt(w.sum(axis=1))
    for _ in range(max_iterations):
        d = np.sqrt(d / (w @ d))
        rows = d * (w @ d)
        if np.max(np.abs(rows - 1.0)) < tolerance:
            break
    else:
        raise RuntimeError("symmetric Sinkhorn did not converge in %d iterations"
                           % max_iterations)
    out = d[:, None] * w * d[None, :]
    return 0.5 * (out + out.T)


def sensor_model_eq_5_9(similarity: np.ndarray,
                        options: RelatednessOptions = RelatednessOptions()) -> np.ndarray:
    """The |R| x |R| matrix P(R_c | R_I) of Eq. 5.9: V_eq on the diagonal, off-diagonal
    mass 1 - V_eq spread by relatedness (rows = R_I, columns = R_c; symmetric, rows and
    columns sum to 1)."""
    s = np.asarray(similarity, dtype=float)
    if s.ndim != 2 or s.shape[0] != s.shape[1]:
        raise ValueError("Eq. 5.9: similarity must be square, got %s" % (s.shape,))
    if not 0.0 < options.v_eq < 1.0:
        raise ValueError("Eq. 5.9: V_eq must be in (0, 1), got %r" % options.v_eq)
    w = np.exp((s - 1.0) / options.temperature)
    w = 0.5 * (w + w.T)
    np.fill_diagonal(w, 0.0)
    d = symmetric_sinkhorn(w, options.sinkhorn_tolerance, options.sinkhorn_max_iterations)
    model = (1.0 - options.v_eq) * d
    np.fill_diagonal(model, options.v_eq)
    return model
