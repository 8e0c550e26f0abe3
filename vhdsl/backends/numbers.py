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
int64, their digits come up to four at a time from lookup tables into fixed columns
of one row per value (sign, integer digits, point, fraction digits, separator), and
a boolean selection drops the unused bytes — leading and trailing zeros, a positive
value's sign, an integer's point, spare separator bytes — using a precomputed keep
row per (sign, integer digits, fraction digits, separator) combination. On the
2-core machine this project targets it writes about 110 MB/s of angles (6 decimals,
SFRotation lists) and 200 MB/s of key fractions, against about 40 MB/s for the
fastest pure-Python formatting measured (``"%f " * n % tuple``), 12 MB/s for
``" ".join(map("%.6g".__mod__, ...))`` (benchmarks/mocap.py measures it side by side).

**Precision** (what the backends pass; see docs/backends.md):

* lengths (translations, centres, coordinates), metres: :func:`length_decimals`
  of the skeleton's height, 6 decimals (1 µm) for any body taller than 1 m and one more
  per factor of ten below that, so the rounding error stays below 5e-7·H;
* angles (radians) and unit-axis components: :data:`ANGLE_DECIMALS` = 6, i.e.
  ≤ 5e-7 rad, ≤ 5e-7·H of error at the end of a lever as long as the body;
* interpolator keys (cycle fractions): :data:`KEY_DECIMALS` = 8;
* masses, centres of mass and moments of inertia: :func:`general`, 6 significant
  digits (their size varies too much for a fixed number of decimals);
* the static rest pose of an X3D or VRML skeleton (joint centres and offsets, rest
  rotations and limit orientations, limits, sites, centres of mass): :func:`shortest`,
  the shortest text that reads back as the same double (Python's ``repr``), so that a
  figure read back (``vhc import``) has vhc's FK to the last bit, not to 1 µm. A
  skeleton has a few hundred of them: not a hot path.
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


def shortest(values, sep: str = " ") -> str:
    """Each value as the shortest decimal text that reads back as the same double
    (``repr``: ``0.1`` -> ``0.1``, ``1/3`` -> ``0.3333333333333333``), without a
    trailing ``.0`` and never ``-0``; deterministic (IEEE round-trip)."""
    out = []
    # tolist: Python floats, the same doubles, without a numpy scalar per value
    for v in np.asarray(values, dtype=float).ravel().tolist():
        if not math.isfinite(v):
            raise ValueError(f"cannot write {v} as a number")
        text = "0" if v == 0.0 else repr(v)
        out.append(text[:-2] if text.endswith(".0") else text)
    return sep.join(out)


def shortest_rows(values, sep: str = " ") -> list[str]:
    """:func:`shortest` of each row of ``values`` (N, k), one conversion for all of
    them: a joint tree's centres or limits without a numpy call per joint."""
    rows = np.asarray(values, dtype=float)
    if not len(rows):
        return []
    flat = rows.reshape(len(rows), -1)
    if not np.isfinite(flat).all():
        bad = flat[~np.isfinite(flat)][0]
        raise ValueError(f"cannot write {bad} as a number")
    out = []
    for row in flat.tolist():
        texts = []
        for v in row:
            text = "0" if v == 0.0 else repr(v)
            texts.append(text[:-2] if text.endswith(".0") else text)
        out.append(sep.join(texts))
    return out


def length_decimals(height: float) -> int:
    """Decimals for lengths in metres on a body ``height`` m tall: 6, plus one per
    factor of ten below 1 m (a 1 cm figure gets 8), at most :data:`MAX_DECIMALS`."""
    if not (height > 0.0) or not math.isfinite(height):
        return 6
    return int(min(MAX_DECIMALS, 6 + max(0, math.ceil(-math.log10(height)))))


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
    seps = tuple(s.encode("ascii") for s in (sep, group_sep, line_sep))
    group = max(1, int(group))
    period = group * line_groups if line_groups > 0 else group
    chunk = max(period, CHUNK - CHUNK % period)
    # Every chunk starts on a period boundary, so all share one separator pattern.
    text = b"".join([_fixed_chunk(v[i : i + chunk], decimals, seps, group, line_groups) for i in range(0, v.size, chunk)])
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


# Digit groups of 1..4 digits, as fixed-width byte strings: _DIGITS[k][x] is x in k digits.
_DIGITS = {k: np.array([f"{i:0{k}d}".encode("ascii") for i in range(10**k)], dtype=f"S{k}") for k in (1, 2, 3)}
_DIGITS[4] = _LUT4.view("S4")
#: Trailing zeros of x in [1, 10^4) (x = 0: 4, unused).
_TRAILING = np.array([4] + [len(str(i)) - len(str(i).rstrip("0")) for i in range(1, 10000)], dtype=np.int64)


def _groups(digits: int) -> list[int]:
    """Widths of the digit groups of a ``digits``-digit number, left to right: 4s, the
    remainder first (7 -> [3, 4])."""
    head = digits % 4
    return ([head] if head else []) + [4] * (digits // 4)


@lru_cache(maxsize=128)
def _layout(int_digits: int, decimals: int, seps: tuple[bytes, bytes, bytes], group: int, line_groups: int):
    """One row per value — ``-``, ``int_digits`` integer digits (right-aligned), ``.``,
    ``decimals`` fraction digits, the separator — as a structured dtype with a field
    per digit group, and the table of which bytes of a row to keep: row
    ((negative · (int_digits + 1) + integer digits used) · (decimals + 1) + fraction
    digits used) · 3 + separator kind."""
    sep_width = max(len(s) for s in seps)
    names, formats, offsets = ["sign"], ["S1"], [0]
    at = 1
    for n, k in enumerate(_groups(int_digits)):
        names.append(f"i{n}"), formats.append(f"S{k}"), offsets.append(at)
        at += k
    point = at
    names.append("point"), formats.append("S1"), offsets.append(point)
    at += 1
    frac0 = at
    for n, k in enumerate(_groups(decimals)):
        names.append(f"f{n}"), formats.append(f"S{k}"), offsets.append(at)
        at += k
    sep0 = at
    names.append("sep"), formats.append(f"S{sep_width}"), offsets.append(sep0)
    width = sep0 + sep_width
    dtype = np.dtype({"names": names, "formats": formats, "offsets": offsets, "itemsize": width})
    c = np.arange(width)
    neg = np.arange(2)[:, None, None, None, None]
    n_int = np.arange(int_digits + 1)[None, :, None, None, None]
    n_frac = np.arange(decimals + 1)[None, None, :, None, None]
    which = np.arange(3)[None, None, None, :, None]
    lengths = np.array([len(s) for s in seps])
    keep = (c == 0) & (neg == 1)
    keep = keep | ((c >= point - n_int) & (c < point))
    keep = keep | ((c == point) & (n_frac > 0)) | ((c >= frac0) & (c < frac0 + n_frac))
    keep = keep | ((c >= sep0) & (c < sep0 + lengths[which]))
    keep = np.ascontiguousarray(np.broadcast_to(keep, (2, int_digits + 1, decimals + 1, 3, width)).reshape(-1, width))
    period = group * line_groups if line_groups > 0 else group
    pattern = np.asarray(_separator_index(np.arange(period), group, line_groups), dtype=np.int64)
    padded = [s.ljust(sep_width, b" ") for s in seps]
    return dtype, keep.view(f"V{width}").ravel(), pattern, np.array([padded[k] for k in pattern.tolist()], dtype=f"S{sep_width}")


def _fixed_chunk(v: np.ndarray, decimals: int, seps: tuple[bytes, bytes, bytes], group: int, line_groups: int) -> bytes:
    """The text of ``v`` (whose first value starts a separator period), each value
    followed by its separator.

    Every value gets a row of fixed width (:func:`_layout`), filled one column group
    at a time from digit tables — the sign, the integer digits, the point, the
    fraction digits and the separator always at the same places — and a row of the
    keep table chosen by four small numbers (negative?, integer digits, fraction
    digits after the trailing zeros, which separator); one boolean selection over
    the whole chunk then drops the unused bytes (leading and trailing zeros, the sign
    of a positive value, the point of an integer, the spare separator bytes).
    """
    n = v.size
    scaled = np.rint(v * float(10**decimals))
    if np.abs(scaled).max() >= 9.0e15:  # beyond exact int64 digit extraction: rare, slow path
        return _fixed_slow(v, decimals, list(seps), group, line_groups, 0)
    decimals, scaled = _fewer_decimals(v, decimals, scaled)
    s = scaled.astype(np.int64)
    a = np.abs(s)
    integer = a // _P10[decimals] if decimals else a
    frac = a - integer * _P10[decimals] if decimals else None
    int_digits = len(str(int(integer.max())))
    dtype, keep_rows, pattern, sep_rows = _layout(int_digits, decimals, seps, group, line_groups)
    period = len(pattern)
    rows = -(-n // period) * period
    record = np.empty(rows, dtype=dtype)
    record["sign"] = b"-"
    record["point"] = b"."
    record["sep"].reshape(-1, period)[:] = sep_rows
    filled = record[:n]
    widths = _groups(int_digits)
    rest = integer
    for g in range(len(widths) - 1, -1, -1):
        if g:
            q = rest // 10000
            filled[f"i{g}"] = np.take(_DIGITS[4], rest - q * 10000)
            rest = q
        else:
            filled["i0"] = np.take(_DIGITS[widths[0]], rest)
    # integer digits used: 1 for 0..9, 2 for 10..99, ...
    n_int = np.ones(n, dtype=np.int64)
    for k in range(1, int_digits):
        n_int += integer >= _P10[k]
    key = (s < 0) * (int_digits + 1) + n_int
    key *= decimals + 1
    if decimals:
        # fraction digits used: up to the last non-zero group, less its trailing zeros
        widths = _groups(decimals)
        n_frac = np.zeros(n, dtype=np.int64)
        rest, end = frac, decimals
        for g in range(len(widths) - 1, -1, -1):
            if g:
                q = rest // 10000
                part = rest - q * 10000
                rest = q
            else:
                part = rest
            filled[f"f{g}"] = np.take(_DIGITS[widths[g]], part)
            n_frac = np.where((n_frac == 0) & (part != 0), end - np.take(_TRAILING, part), n_frac)
            end -= widths[g]
        key += n_frac
    key *= 3
    if n == rows:
        key.reshape(-1, period)[:] += pattern
    else:
        key += np.resize(pattern, n)
    keep = np.take(keep_rows, key).view(np.bool_)
    return filled.view(np.uint8)[keep].tobytes()


#: Fewer decimals tried for a chunk, fewest first (each saves digit columns).
_FEWER = (0, 2, 4, 6, 8)
_SAMPLE = 64


def _fewer_decimals(v: np.ndarray, decimals: int, scaled: np.ndarray) -> tuple[int, np.ndarray]:
    """(d, v rounded to d decimals and scaled) for the fewest d of :data:`_FEWER`
    below ``decimals`` at which every value of the chunk is the same number —
    ``rint(v·10^d)·10^(decimals−d) == rint(v·10^decimals)`` exactly (all below 2^53)
    — else (``decimals``, ``scaled``). The text is then the same (the dropped places
    are trailing zeros, which :func:`fixed` never writes), with fewer digit columns
    to fill and select: a capture table imported with 4–6 decimals and written with
    10 (BVH) costs little more than at its own precision. The first values are tried
    before the whole chunk, so text with all its decimals pays almost nothing."""
    for d in _FEWER:
        if d >= decimals:
            break
        factor, back = float(10**d), float(10 ** (decimals - d))
        head = scaled[:_SAMPLE]
        if not (np.rint(v[:_SAMPLE] * factor) * back == head).all():
            continue
        fewer = np.rint(v * factor)
        if (fewer * back == scaled).all():
            return d, fewer
    return decimals, scaled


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
