"""Shared settings and strategies of the property-based fuzz suite (test_fuzz_*.py).

Every fuzz test runs under :func:`fuzz`: a fixed number of examples, no deadline, the
same examples on every run (``derandomize``) and no example database, so ``make test``
stays deterministic and bounded. Two environment variables widen a run by hand:

- ``FUZZ_EXAMPLES=20``: twenty times each test's number of examples;
- ``FUZZ_RANDOM=1``: fresh random examples instead of the fixed ones (a failure prints
  the ``@reproduce_failure`` blob that replays it).

The strategies build what a node can receive: ``f32`` values for float32 message fields
(what deserialisation gives), ``f64`` for float64 fields and core arguments, both with
NaN, +-inf, huge, tiny and denormal values mixed in; ``odd_text`` for names, with the
replacement character genpy puts for non-UTF-8 bytes, lone surrogates (non-UTF-8 bytes
decoded with surrogateescape, as in command-line arguments), NUL, control, combining and
right-to-left characters.
"""
from __future__ import annotations

import math
import os

import numpy as np
from hypothesis import HealthCheck, settings
from hypothesis import strategies as st

# Hypothesis also draws constants it finds in the project's loaded modules, so the same
# derandomized test got other examples under `make test` (every test module loaded) than
# run alone. Without that pool a failure of `make test` replays with the file alone.
# (An internal of the pinned hypothesis version: without it, only that pool stays.)
try:
    from hypothesis.internal.conjecture import providers as _providers
    _providers._get_local_constants = lambda: _providers._local_constants
except (ImportError, AttributeError):  # pragma: no cover - another hypothesis version
    pass

SCALE = float(os.environ.get("FUZZ_EXAMPLES", "1") or 1)
RANDOM = os.environ.get("FUZZ_RANDOM", "") not in ("", "0")


def fuzz(max_examples: int):
    """The settings of one fuzz test: ``max_examples`` (times FUZZ_EXAMPLES)."""
    return settings(max_examples=max(1, int(round(max_examples * SCALE))), deadline=None,
                    derandomize=not RANDOM, database=None, print_blob=True,
                    suppress_health_check=[HealthCheck.too_slow,
                                           HealthCheck.data_too_large,
                                           HealthCheck.filter_too_much])


NAN, INF = float("nan"), float("inf")
SPECIAL_F64 = [0.0, -0.0, NAN, INF, -INF, 1e308, -1e308, 5e-324, -5e-324, 2.2e-308,
               1e-300, 1e300, 3.4028235e38, -3.4028235e38, 1.4e-45, 1e-9, -1.0, 1.0,
               math.pi, -math.pi, 2 ** 53, -(2 ** 63)]
SPECIAL_F32 = [float(np.float32(v)) for v in
               (0.0, -0.0, NAN, INF, -INF, 3.4028235e38, -3.4028235e38, 1.4e-45, -1.4e-45,
                1.1754944e-38, 1e-30, 1e30, 1e-9, -1.0, 1.0, math.pi)]


def f64(lo: float = -10.0, hi: float = 10.0) -> st.SearchStrategy:
    """float64 values: mostly ordinary ones in [lo, hi], plus anything and specials."""
    return st.one_of(st.floats(lo, hi), st.sampled_from(SPECIAL_F64),
                     st.floats(allow_nan=True, allow_infinity=True))


def f32(lo: float = -10.0, hi: float = 10.0) -> st.SearchStrategy:
    """float32 values (a float32 message field after deserialisation)."""
    lo, hi = float(np.float32(lo)), float(np.float32(hi))
    return st.one_of(st.floats(lo, hi, width=32), st.sampled_from(SPECIAL_F32),
                     st.floats(allow_nan=True, allow_infinity=True, width=32))


def finite(lo: float = -10.0, hi: float = 10.0) -> st.SearchStrategy:
    return st.floats(lo, hi)


def uint(bits: int) -> st.SearchStrategy:
    """An unsigned integer field: small values mostly, the extremes sometimes."""
    top = 2 ** bits - 1
    return st.one_of(st.integers(0, 8), st.integers(0, top),
                     st.sampled_from([top, top // 2]))


def sint(bits: int) -> st.SearchStrategy:
    top = 2 ** (bits - 1) - 1
    return st.one_of(st.integers(-2, 8), st.integers(-top - 1, top),
                     st.sampled_from([top, -top - 1]))


ODD_CHARS = ["\ufffd", "\udcff", "\udc80", "\x00", "\x7f", "\u200b", "\u202e", "\u0301",
             "\ufeff", "\U0001f944", "\t", "\n", " ", "_", "-", "\u00e9", "\u0130",
             "\u00df"]


def odd_text(max_size: int = 24) -> st.SearchStrategy:
    """Strings as names arrive: any text, odd characters, non-UTF-8 bytes decoded with
    errors="replace" (genpy) or "surrogateescape" (sys.argv)."""
    return st.one_of(
        st.text(max_size=max_size),
        st.lists(st.sampled_from(ODD_CHARS) | st.characters(), max_size=max_size).map(
            "".join),
        st.binary(max_size=max_size).map(lambda b: b.decode("utf-8", "replace")),
        st.binary(max_size=max_size).map(lambda b: b.decode("utf-8", "surrogateescape")),
        st.binary(max_size=max_size).map(lambda b: b.decode("latin-1")))


def wire_text(max_size: int = 24) -> st.SearchStrategy:
    """``odd_text`` as a string field arrives: serialisation cannot carry surrogates, and
    genpy decodes bytes that are not UTF-8 to U+FFFD."""
    return odd_text(max_size).map(
        lambda s: s.encode("utf-8", "surrogatepass").decode("utf-8", "replace"))


def float_arrays(shape, elements: st.SearchStrategy) -> st.SearchStrategy:
    """numpy float64 arrays of ``shape`` (a tuple or a strategy of tuples)."""
    shapes = shape if isinstance(shape, st.SearchStrategy) else st.just(shape)
    return shapes.flatmap(lambda s: st.lists(elements, min_size=int(np.prod(s)),
                                             max_size=int(np.prod(s))).map(
        lambda v, s=s: np.array(v, dtype=float).reshape(s)))


def add_generated_messages() -> None:
    """pytest puts src/ first, whose package has no generated messages: add the devel
    space's package folder (on PYTHONPATH under scripts/ros_env) to the package's path,
    as test_planning_high_level_msgs.py does."""
    import active_object_search
    for entry in os.environ.get("PYTHONPATH", "").split(os.pathsep):
        folder = os.path.join(entry, "active_object_search")
        if os.path.isdir(os.path.join(folder, "msg")) and \
                folder not in active_object_search.__path__:
            active_object_search.__path__.append(folder)


def roundtrip(msg):
    """``msg`` serialised and deserialised: the values a subscriber really receives
    (float32 fields rounded, strings decoded as genpy does)."""
    from io import BytesIO
    buf = BytesIO()
    msg.serialize(buf)
    out = type(msg)()
    out.deserialize(buf.getvalue())
    return out


def assert_clear_error(err: BaseException) -> None:
    """A documented error must say what is wrong."""
    assert str(err).strip(), "%s without a message" % type(err).__name__
