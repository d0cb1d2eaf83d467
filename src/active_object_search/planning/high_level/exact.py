"""The optimal search path by dynamic programming over subsets (beyond the thesis).

Eq. 5.30 splits at every step: the value still to come after searching the set S with
last room l is prod_{j in S}(1 - P_j) times a sum that depends only on S and l. So the
cost-to-go

    g(S, l) = min_{k not in S} Q(S) (M_{l,k} + E_k) + g(S + {k}, k),   Q(S) = prod_{j in S} (1 - P_j),
    g(all, l) = 0,

gives the optimum of Eq. 5.29 as min_k (M_{r0,k} + E_k) + g({k}, k) in O(n^2 2^n) time
(Held-Karp for the travelling salesman has the same shape). The search goes backwards
from the full set so that the first room, the one that matters for the next task, is an
explicit argmin (ties: the room listed first).

Layout (chosen for memory): states are grouped by |S| ("layers"); a layer's masks are in
increasing order and ``position[mask]`` (int32, 2^n entries) is the row of a mask within
its layer. Only (S, l) with l in S are stored, as an (|S|, rows) block whose row i is the
i-th set bit of S, so a layer of g holds C(n, s) * s float64 values and only two
layers of g exist at a time; the choices (the next room, int8) of every layer are kept
for reading the path back: n 2^(n-1) bytes in all. For 20 rooms that is 10.5 MB of
choices, 4 MB of positions and two g layers of at most 15 MB each, where a dense
(2^n, n) float64 table would take 168 MB. The inner step is vectorised with numpy over
the masks of a layer (in chunks that bound the temporaries) and over (l, k) pairs.
"""
from __future__ import annotations

from typing import List

import numpy as np

from active_object_search.planning.high_level.problem import OrderingProblem, Plan

MAX_EXACT_ROOMS = 26  # int32 positions and int8 choices; memory grows as n 2^n anyway
_CHUNK_ELEMENTS = 1 << 15  # (S, l) pairs per chunk: temporaries stay in cache
_CHOICE_BITS = np.int64(31)          # low mantissa bits that carry the next room
_VALUE_BITS = ~_CHOICE_BITS
_NO_CANDIDATE = np.iinfo(np.int64).max
_NO_PATH = 1e15                      # [s] stands in for an infinite movement time


def _popcount(values: np.ndarray) -> np.ndarray:
    v = values.astype(np.uint32)
    v = v - ((v >> 1) & 0x55555555)
    v = (v & 0x33333333) + ((v >> 2) & 0x33333333)
    v = (v + (v >> 4)) & 0x0F0F0F0F
    return ((v * 0x01010101) >> 24).astype(np.uint8)


def _set_bits(masks: np.ndarray, count: int) -> np.ndarray:
    """(count, len(masks)) array: row i holds the i-th lowest set bit of each mask (every
    mask has exactly ``count`` bits set)."""
    out = np.empty((count, masks.size), dtype=np.intp)
    rest = masks.copy()
    for i in range(count):
        low = rest & -rest
        out[i] = np.frexp(low.astype(np.float64))[1]   # 2^b = 0.5 * 2^(b+1), exact
        rest ^= low
    out -= 1
    return out


def _elements(masks: np.ndarray, s: int, n: int):
    """(elements of each mask, (s, c)), (the others, (n - s, c)) for masks of s bits."""
    if masks.size * n <= _CHUNK_ELEMENTS:
        bits = ((masks[:, None] >> np.arange(n)) & 1).astype(bool)   # (c, n)
        return (np.nonzero(bits)[1].reshape(-1, s).T,
                np.nonzero(~bits)[1].reshape(-1, n - s).T)
    return _set_bits(masks, s), _set_bits(~masks & ((1 << n) - 1), n - s)


def exact_plan(problem: OrderingProblem) -> Plan:
    """Eq. 5.29 solved exactly (see the module docstring)."""
    rooms = problem.rooms
    n = len(rooms)
    if n == 0:
        return Plan((), 0.0, "exact")
    if n > MAX_EXACT_ROOMS:
        raise ValueError("exact planning of %d rooms needs n 2^n memory; at most %d "
                         "rooms are supported" % (n, MAX_EXACT_ROOMS))
    idx = np.asarray(rooms, dtype=np.intp)
    p = problem.p[idx]
    e = problem.e[idx]
    # a pair with no path (possible in a directed map) costs more than any real plan,
    # so inf * Q(S) = 0 * inf cannot turn into NaN
    m = np.where(np.isfinite(problem.m[np.ix_(idx, idx)]), problem.m[np.ix_(idx, idx)],
                 _NO_PATH)
    m0 = problem.m[problem.start, idx]
    m_flat = np.ascontiguousarray(m).ravel()
    if not (np.all(np.isfinite(m0)) and np.all(np.isfinite(e))):
        raise ValueError("every room to search must be reachable from the start room")
    keep = 1.0 - p  # factors of Q(S)
    bit = (np.int64(1) << np.arange(n, dtype=np.int64))

    all_masks = np.arange(1 << n, dtype=np.int64)
    sizes = _popcount(all_masks)
    order = np.argsort(sizes, kind="stable")           # masks grouped by |S|, ascending
    starts = np.concatenate(([0], np.cumsum(np.bincount(sizes, minlength=n + 1))))
    position = np.empty(1 << n, dtype=np.int32)
    position[order] = (np.arange(1 << n) - starts[sizes[order]]).astype(np.int32)
    del all_masks, sizes

    # every per-chunk array is (something, rows): numpy's inner loops then run along the
    # long axis of masks, not along the few rooms of one mask
    choices: List[np.ndarray] = [np.empty((0, 0), np.int8)] * (n + 1)
    g_next = np.zeros((n, 1))                          # layer n: g(all, l) = 0
    for s in range(n - 1, 0, -1):
        masks = order[starts[s]:starts[s + 1]]
        rows = masks.size
        g_layer = np.empty((s, rows))                  # [column of l in S, row of S]
        choice = np.empty((s, rows), dtype=np.int8)    # the next room k
        chunk = max(1, _CHUNK_ELEMENTS // s)
        for lo in range(0, rows, chunk):
            sub = masks[lo:lo + chunk]
            c = sub.size
            cols, comp = _elements(sub, s, n)                       # l in S, k not in S
            q = keep[cols].prod(axis=0)                             # Q(S)
            # the column of k = comp[j] in S+{k} is the number of elements of S below k,
            # which is k - j
            rank = comp - np.arange(n - s)[:, None]
            nxt_rows = position[sub[None, :] | bit[comp]]
            h = q * e[comp] + g_next[rank, nxt_rows]                # (n-s, c)
            # min_k q (M_lk + E_k) + g(S+k, k) = q min_k (M_lk + h_k / q); when Q(S) = 0
            # every remaining term is 0 and any k is optimal
            q_safe = np.where(q > 0.0, q, 1.0)
            h /= q_safe
            row_base = cols * n                                     # flat index of M[l, 0]
            # the running minimum carries its argmin: candidate values are >= 0, so
            # their float64 bit patterns order like the values as int64, and the lowest
            # 5 mantissa bits (2^-47 relative) are replaced by k; equal values then keep
            # the smallest k
            if c * s * (n - s) <= _CHUNK_ELEMENTS:
                # small layers: all k at once, fewer numpy calls
                cand = m_flat[row_base[None, :, :] + comp[:, None, :]]  # (n-s, s, c)
                cand += h[:, None, :]
                code = cand.view(np.int64)
                code &= _VALUE_BITS
                code |= comp[:, None, :]
                best = code.min(axis=0)
            else:
                best = np.full((s, c), _NO_CANDIDATE)
                for j in range(n - s):
                    cand = m_flat[row_base + comp[j]]               # M[l, k]
                    cand += h[j]
                    code = cand.view(np.int64)
                    code &= _VALUE_BITS
                    code |= comp[j]
                    np.minimum(best, code, out=best)
            choice[:, lo:lo + c] = best & _CHOICE_BITS
            best &= _VALUE_BITS
            g_layer[:, lo:lo + c] = best.view(np.float64) * q
        choices[s] = choice
        g_next = g_layer
    # layer 1: masks 1 << k in order, so row k, column 0 is g({k}, k)
    totals = m0 + e + g_next[0, :]
    first = int(np.argmin(totals))
    path = [first]
    mask, last = 1 << first, first
    for s in range(1, n):
        row = position[mask]
        col = bin(mask & ((1 << last) - 1)).count("1")
        nxt = int(choices[s][col, row])
        path.append(nxt)
        mask |= 1 << nxt
        last = nxt
    return Plan(tuple(rooms[i] for i in path), float(totals[first]), "exact")
