"""Reading a text of white-space separated decimal numbers with numpy, a few MB at a time.

:func:`read_decimals` gives every number of the text as float64 and how many numbers
each non-blank line holds. It is the frame table's reader (``frames.py``): about twice
as fast as numpy's own text parser (``np.fromstring``), because it never calls a
per-number C routine — it works on the text's bytes as arrays:

1. the white space (bytes ≤ 32) marks where each word starts and ends;
2. each word's last 16 bytes are gathered right-aligned into two little-endian
   64-bit words; the bytes before the word's start are masked off; within the table's
   characters (digits, signs, points, ``e``/``E``, ASCII white space) exactly the
   digits have bit 0x10 set, so a mask keeps the digits and zeroes the sign and the
   point, and three multiply-shift steps (the "eight digits at once" trick) turn each
   64-bit word into its 8-digit integer;
3. the point's column gives the count of fraction digits *k* and removes the point's
   zero from the integer, giving the word's digits as one integer *m*;
4. value = ±m / 10**k. When m < 2**53 and k ≤ 22 both are exact doubles and one
   IEEE division rounds correctly (Clinger's fast path), so the value is bit for bit
   what Python's ``float()`` gives for the word.

Every word outside that fast path — longer than 16 characters, an exponent, a sign
not at its start, two points, no digit, 16 digits above 2**53 — is checked against
the language's number syntax and read by ``float()`` on its own (a chunk with many
of them is read by ``np.fromstring``, which rounds the same way). A word that is not
a number makes the whole read return None: the caller then walks the text to point
a diagnostic at it.

Memory: the text is read in chunks of about 2 MB cut after a line break; each chunk
costs a few bytes per byte and a few int64 per word, so the peak is bounded by the
chunk, plus the result (one float64 per number).
"""

from __future__ import annotations

import re
import warnings

import numpy as np

# The language's numbers (docs/language.md), as bytes: ASCII digits only.
NUMBER = re.compile(rb"[+-]?(\d+(\.\d*)?|\.\d+)([eE][+-]?\d+)?")
CHUNK = 1 << 21

_U = np.uint64
_WIDTH = 16  # bytes gathered per word: two uint64
_ALL = 0xFFFFFFFFFFFFFFFF
# A word of n bytes, right-aligned in 16 bytes (byte 0 = lowest byte of the low
# word), occupies the top n bytes: keep those, zero the rest.
_KEEP_HIGH = np.array([_ALL ^ ((1 << (8 * (8 - n))) - 1) if n < 8 else _ALL for n in range(_WIDTH + 1)], dtype=np.uint64)
_KEEP_HIGH[0] = 0
_KEEP_LOW = np.array([0 if n <= 8 else _ALL ^ ((1 << (8 * (16 - n))) - 1) if n < 16 else _ALL for n in range(_WIDTH + 1)], dtype=np.uint64)
_POWERS = 10.0 ** np.arange(_WIDTH)  # exact doubles
_INTEGER_POWERS = np.array([10**k for k in range(_WIDTH)], dtype=np.uint64)
_EXACT = _U(1 << 53)
_SLOW_SHARE = 16  # more than 1 word in 16 outside the fast path: np.fromstring reads the chunk


def read_decimals(data: bytes) -> tuple[np.ndarray, np.ndarray] | None:
    """(every number of ``data`` as float64, the count of numbers on each non-blank
    line), or None when a word is not a number.

    ``data`` holds only the table's characters (ASCII digits, ``+-.eE`` and ASCII
    white space; the caller checks that). Lines end at LF, CRLF or a lone CR.
    """
    values: list[np.ndarray] = []
    counts: list[np.ndarray] = []
    position, size = 0, len(data)
    while position < size:
        stop = _chunk_end(data, position)
        chunk = _read_chunk(data[position:stop])
        if chunk is None:
            return None
        values.append(chunk[0])
        counts.append(chunk[1])
        position = stop
    if not values:
        return np.zeros(0), np.zeros(0, dtype=np.int64)
    return np.concatenate(values), np.concatenate(counts)


def _chunk_end(data: bytes, position: int) -> int:
    """Where the chunk from ``position`` ends: just after the last line break within
    CHUNK bytes (a line is never split), or after the first break beyond them when a
    line is longer, or the end."""
    if len(data) - position <= CHUNK:
        return len(data)
    limit = position + CHUNK
    cut = max(data.rfind(b"\n", position, limit), data.rfind(b"\r", position, limit))
    if cut < 0:
        breaks = [i for i in (data.find(b"\n", limit), data.find(b"\r", limit)) if i >= 0]
        return min(breaks) + 1 if breaks else len(data)
    return cut + 1


def _eight_digits(word: np.ndarray) -> np.ndarray:
    """Eight digit values (0–9 per byte, the first digit in the lowest byte) → the
    eight-digit integer: pairs, then fours, then eights, each a multiply and a shift."""
    word = (word * _U(10 * 256 + 1)) >> _U(8)
    word = ((word & _U(0x00FF00FF00FF00FF)) * _U(100 * 65536 + 1)) >> _U(16)
    return ((word & _U(0x0000FFFF0000FFFF)) * _U(10000 * (1 << 32) + 1)) >> _U(32)


def _digits_of(word: np.ndarray) -> np.ndarray:
    """Each byte's digit value, 0 for every byte that is not a digit (bit 0x10)."""
    digit = ((word >> _U(4)) & _U(0x0101010101010101)) * _U(0xFF)
    return word & _U(0x0F0F0F0F0F0F0F0F) & digit


def _read_chunk(data: bytes) -> tuple[np.ndarray, np.ndarray] | None:
    """(values, numbers per non-blank line) of a chunk of whole lines, or None."""
    text = np.frombuffer(data, dtype=np.uint8)
    size = text.size
    space = text <= 32
    # Word boundaries: a start where white space turns into text, an end (exclusive)
    # where text turns into white space; they alternate.
    edge = np.empty(size + 1, dtype=bool)
    edge[0] = not space[0]
    edge[size] = not space[-1]
    np.not_equal(space[:-1], space[1:], out=edge[1:size])
    bounds = np.flatnonzero(edge)
    starts, ends = bounds[0::2], bounds[1::2]
    words = starts.size
    length = ends - starts
    # Each word's last 16 bytes (white space before the text's start).
    padded = np.empty(size + _WIDTH, dtype=np.uint8)
    padded[:_WIDTH] = 32
    padded[_WIDTH:] = text
    gathered = np.lib.stride_tricks.sliding_window_view(padded, _WIDTH)[ends].view("<u8")  # little-endian on any machine
    kept = np.minimum(length, _WIDTH)
    low = _digits_of(gathered[:, 0] & _KEEP_LOW[kept])
    high = _digits_of(gathered[:, 1] & _KEEP_HIGH[kept])
    mantissa = _eight_digits(low) * _U(100_000_000) + _eight_digits(high)
    # The point: its owner word and the digits after it.
    points = np.flatnonzero(text == 46)
    if points.size == words and (points >= starts).all() and (points < ends).all():
        owner = np.arange(words)  # the usual table: one point in every word
    else:
        owner = np.searchsorted(ends, points, side="right")
    fraction = np.zeros(words, dtype=np.int64)
    has_point = np.zeros(words, dtype=bool)
    fraction[owner] = ends[owner] - 1 - points
    has_point[owner] = True
    first = text[starts]
    negative = first == 45
    digits = length - (negative | (first == 43)) - has_point
    plain = (length <= _WIDTH) & (digits >= 1)
    plain[owner[1:][owner[1:] == owner[:-1]]] = False  # two points
    # A sign anywhere but at a word's start, or an exponent: not the fast path.
    odd = (text == 45) | (text == 43)
    odd[1:] &= ~space[:-1]
    odd |= text >= 65
    odd = np.flatnonzero(odd)
    if odd.size:
        plain[np.searchsorted(ends, odd, side="right")] = False
    # The point's column holds a zero digit: m' = left·10^(k+1) + right.
    scale = _INTEGER_POWERS[np.minimum(fraction, _WIDTH - 1)]
    right = mantissa % scale
    mantissa = np.where(has_point, (mantissa - right) // _U(10) + right, mantissa)
    plain &= mantissa < _EXACT
    values = mantissa.astype(np.float64)
    values /= _POWERS[np.minimum(fraction, _WIDTH - 1)]
    np.negative(values, out=values, where=negative)
    slow = np.flatnonzero(~plain)
    if slow.size * _SLOW_SHARE > words:
        values = _read_all(data, words)
        if values is None:
            return None
    else:
        for word in slow.tolist():
            token = data[starts[word] : ends[word]]
            if not NUMBER.fullmatch(token):
                return None
            values[word] = float(token)
    return values, _per_line(text, starts)


def _read_all(data: bytes, words: int) -> np.ndarray | None:
    """The chunk by numpy's parser (which rounds as ``float()`` does), after every
    word is checked against the number syntax."""
    for token in data.split():
        if not NUMBER.fullmatch(token):
            return None
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        try:
            values = np.fromstring(data, dtype=np.float64, sep=" ")
        except (ValueError, DeprecationWarning):
            return None
    return values if values.size == words else None


def _per_line(text: np.ndarray, starts: np.ndarray) -> np.ndarray:
    """Numbers on each non-blank line: the word starts before each line break,
    differenced (one binary search per line, none per byte)."""
    breaks = text == 10
    if (text == 13).any():
        breaks[:-1] |= (text[:-1] == 13) & (text[1:] != 10)
        breaks[-1] |= text[-1] == 13
    before = np.searchsorted(starts, np.flatnonzero(breaks))
    counts = np.diff(before, prepend=0, append=starts.size)
    return counts[counts > 0]


__all__ = ["CHUNK", "NUMBER", "read_decimals"]
