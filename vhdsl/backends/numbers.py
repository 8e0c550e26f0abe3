"""Numbers as text, one vectorised call per array.

Every numeric field a backend writes goes through :func:`fixed` (arrays of any size:
key values, key times, coordinates) or :func:`general` (a handful of values: masses,
inertia tensors). A template never formats a number itself, so the precision rules
live here and nowhere else.

**Fixed-point text** (:func:`fixed`): each value is rounded to ``decimals`` places
(half to even, IEEE ``rint``) and written in plain decimal notation — no exponent,
no trailing zeros, no trailing point, and never ``-0`` (a value that rounds to zero
prints as ``0``). ``1.5670000000000002`` with 6 decimals prints ``1.567``, ``-1e-9``
prints ``0``. The result is exactly what ``f"{round(v, d):.{d}f}"`` would give
after stripping, but computed without a Python loop: the rounded values become
int64, their digits come four at a time from a 10,000-entry lookup table, and a
boolean mask over a (values × columns) byte matrix drops the leading zeros, the
trailing zeros and the unused separator bytes in one selection (each value's text is
one contiguous run of its row, so the mask is two comparisons). On the 2-core
machine this project targets it writes about 90 MB/s, against about 30 MB/s for the
fastest pure-Python formatting measured (``"%f" % tuple``), 12 MB/s for
``" ".join(map("%.6g".__mod__, ...))``.

**Precision** (what the backends pass; see docs/backends.md):

* lengths (translations, centres, coordinates), metres: :func:`length_decimals`
  of the skeleton's height, 6 decimals (1 µm) for any body taller than 1 m and one more
  per factor of ten below that, so the rounding error stays below 5e-7·H;
* angles (radians) and unit-axis components: :data:`ANGLE_DECIMALS` = 6, i.e.
  ≤ 5e-7 rad, ≤ 5e-7·H of error at the end of a lever as long as the body;
* interpolator keys (cycle fractions): :data:`KEY_DECIMALS` = 8;
* masses, centres of mass and moments of inertia: :func:`general`, 6 significant
  digits (their size varies too much for a fixed number of decimals).
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

ANGLE_DECIMALS = 6
KEY_DECIMALS = 8
MAX_DECIMALS = 12
CHUNK = 1 << 15  # values per pass: the byte matrix and masks stay in cache (measured best)

_LUT4 = np.frombuffer("".join(f"{i:04d}" for i in range(10000)).encode("ascii"), dtype=np.uint32).copy()
_P10 = 10 ** np.arange(19, dtype=np.int64)


def length_decimals(height: float) -> int:
    """Decimals for lengths in metres on a body ``height`` m tall: 6, plus one per
    factor of ten below 1 m (a 1 cm figure gets 8), at most :data:`MAX_DECIMALS`."""
    if not (height > 0.0) or not math.isfinite(height):
        return 6
    return int(min(MAX_DECIMALS, 6 + max(0, math.ceil(-math.log10(height)))))


@lru_cache(maxsize=None)
def _fraction_lengths(digits: int) -> np.ndarray:
    """For x in [0, 10^digits): how many places x needs as a ``digits``-place
    fraction once trailing zeros go (0 -> 0, 5 -> digits, 50 -> digits - 1)."""
    x = np.arange(10**digits, dtype=np.int64)
    zeros = np.zeros(len(x), dtype=np.int8)
    for k in range(1, digits + 1):
        zeros += (x % _P10[k]) == 0
    out = (digits - zeros).astype(np.int8)
    out[0] = 0
    out.setflags(write=False)
    return out


def _fraction_length(fraction: np.ndarray, decimals: int) -> np.ndarray:
    if decimals <= 6:
        return np.take(_fraction_lengths(decimals), fraction)
    low = fraction % _P10[6]
    high = fraction // _P10[6]
    return np.where(low != 0, (decimals - 6) + np.take(_fraction_lengths(6), low), np.take(_fraction_lengths(decimals - 6), high))


def _check(v: np.ndarray) -> None:
    if not np.isfinite(v).all():
        bad = v[~np.isfinite(v)][0]
        raise ValueError(f"cannot write {bad!r}: VRML and X3D numbers must be finite")


def fixed(values, decimals: int, *, group: int = 1, sep: str = " ", group_sep: str = " ", line_groups: int = 0, line_sep: str = "\n") -> str:
    """``values`` (any shape, flattened in C order) as fixed-point text.

    Values are separated by ``sep`` inside a group of ``group`` (3 for SFVec3f,
    4 for SFRotation), groups by ``group_sep``, and every ``line_groups``-th group
    boundary by ``line_sep`` instead (0: never). Nothing follows the last value.
    """
    v = np.ascontiguousarray(values, dtype=np.float64).ravel()
    if not 0 <= decimals <= MAX_DECIMALS:
        raise ValueError(f"decimals must be in [0, {MAX_DECIMALS}], not {decimals}")
    if v.size == 0:
        return ""
    _check(v)
    seps = [s.encode("ascii") for s in (sep, group_sep, line_sep)]
    group = max(1, int(group))
    period = group * line_groups if line_groups > 0 else group
    chunk = max(period, CHUNK - CHUNK % period)
    parts = [_fixed_chunk(v[i : i + chunk], decimals, seps, group, line_groups, i) for i in range(0, v.size, chunk)]
    text = b"".join(parts)
    # The last value's separator is always written by its chunk; drop it here.
    last = _separator_index(v.size - 1, group, line_groups)
    return text[: len(text) - len(seps[last])].decode("ascii")


def _separator_index(i, group: int, line_groups: int):
    """Which separator follows value i: 0 inside a group, 1 between groups, 2 at a line end."""
    i = np.asarray(i)
    end_of_group = (i + 1) % group == 0
    out = np.where(end_of_group, 1, 0)
    if line_groups > 0:
        out = np.where(end_of_group & (((i + 1) // group) % line_groups == 0), 2, out)
    return out if out.ndim else int(out)


def _fixed_chunk(v: np.ndarray, decimals: int, seps: list[bytes], group: int, line_groups: int, start: int) -> bytes:
    n_values = v.size
    scaled = np.rint(v * float(10**decimals))
    if np.abs(scaled).max() >= 9.0e15:  # beyond exact int64 digit extraction: rare, slow path
        return _fixed_slow(v, decimals, seps, group, line_groups, start)
    n = scaled.astype(np.int64)
    a = np.abs(n)
    total = max(decimals + 1, len(str(int(a.max()))))
    n_chunks = -(-total // 4)
    width_digits = 4 * n_chunks
    digits = np.empty((n_values, n_chunks), dtype=np.uint32)
    rest = a
    for c in range(n_chunks - 1, 0, -1):
        q = rest // 10000
        digits[:, c] = np.take(_LUT4, rest - q * 10000)
        rest = q
    digits[:, 0] = np.take(_LUT4, rest)
    digit_bytes = digits.view(np.uint8).reshape(n_values, width_digits)

    # Row layout: [spare for "-"] [integer digits, right-aligned] [.] [fraction digits]
    # [room for the separator]. Each value's text is one contiguous run of its row:
    # the sign goes just before its first digit and the separator right after its last.
    int_cols = width_digits - decimals
    point = 1 + int_cols
    sep_width = max(len(s) for s in seps)
    width = point + 1 + decimals + sep_width
    matrix = np.empty((n_values, width), dtype=np.uint8)
    matrix[:, 1:point] = digit_bytes[:, :int_cols]
    matrix[:, point] = ord(".")
    matrix[:, point + 1 : point + 1 + decimals] = digit_bytes[:, int_cols:]
    integer = a // _P10[decimals]
    n_int = np.searchsorted(_P10[1 : int_cols + 1], integer, side="right") + 1
    first = point - n_int  # column of the first integer digit
    rows = np.arange(n_values) * width
    flat = matrix.reshape(-1)
    negative = n < 0
    flat[rows[negative] + first[negative] - 1] = ord("-")
    begin = first - negative
    if decimals:
        n_frac = _fraction_length(a - integer * _P10[decimals], decimals).astype(np.int64)
        end = point + np.where(n_frac > 0, n_frac + 1, 0)
    else:
        end = np.full(n_values, point, dtype=np.int64)
    which = np.resize(_separator_pattern(group, line_groups, start), n_values)
    lengths = np.array([len(s) for s in seps], dtype=np.int64)
    table = np.zeros((3, sep_width), dtype=np.uint8)
    for k, s in enumerate(seps):
        table[k, : len(s)] = np.frombuffer(s, dtype=np.uint8)
    for k in range(sep_width):
        flat[rows + end + k] = table[which, k]
    stop = end + lengths[which]
    cols = np.arange(width)
    keep = (cols >= begin[:, None]) & (cols < stop[:, None])
    return matrix[keep].tobytes()


def _separator_pattern(group: int, line_groups: int, start: int) -> np.ndarray:
    """:func:`_separator_index` over one period, rotated to begin at value ``start``."""
    period = group * line_groups if line_groups > 0 else group
    pattern = _separator_index(np.arange(period), group, line_groups)
    return np.roll(pattern, -(start % period))


def _fixed_slow(v, decimals, seps, group, line_groups, start) -> bytes:
    out = []
    which = _separator_index(np.arange(start, start + v.size), group, line_groups)
    for x, w in zip(v.tolist(), which.tolist()):
        text = f"{round(x, decimals):.{decimals}f}"
        if "." in text:
            text = text.rstrip("0").rstrip(".")
        if text in ("-0", ""):
            text = "0"
        out.append(text.encode("ascii") + seps[w])
    return b"".join(out)


def general(values, digits: int = 6, *, sep: str = " ") -> str:
    """A few values with ``digits`` significant digits (``%g``), never ``-0``; for
    small arrays (masses, inertia tensors) whose magnitudes vary widely."""
    v = np.asarray(values, dtype=np.float64).ravel()
    _check(v)
    out = []
    for x in v.tolist():
        text = f"{x:.{digits}g}"
        if float(text) == 0.0:
            text = "0"
        out.append(text)
    return sep.join(out)


#: Products of inertia smaller than this fraction of the largest principal moment are
#: written as 0: below the three significant digits the anthropometric tables give, and
#: what a frame turned by a rounded angle (the seed's ``-1.571 rad``) leaves behind —
#: without it such noise writes negative entries into a field whose range is [0, ∞).
INERTIA_NOISE = 1e-3


def inertia(tensor) -> str:
    """A 3×3 inertia tensor (kg·m², row-major) as :func:`general` writes it, with the
    products of inertia below :data:`INERTIA_NOISE` of the largest moment set to 0."""
    t = np.array(tensor, dtype=np.float64).reshape(3, 3)
    scale = float(np.abs(np.diag(t)).max(initial=0.0))
    off = ~np.eye(3, dtype=bool)
    t[off & (np.abs(t) <= INERTIA_NOISE * scale)] = 0.0
    return general(t)


def one(value: float, decimals: int) -> str:
    """A single value, same rules as :func:`fixed`."""
    return fixed(np.array([value], dtype=float), decimals)


__all__ = ["ANGLE_DECIMALS", "INERTIA_NOISE", "KEY_DECIMALS", "fixed", "general", "inertia", "length_decimals", "one"]
