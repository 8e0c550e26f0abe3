"""Reading the dense frame table ``{| ... |}`` with numpy.

The table reaches the parser as one token; this module turns its text into a
(rows, columns) float64 array with :func:`vhdsl.syntax.decimals.read_decimals` (a
vectorised decimal parser over the text's bytes, bit for bit ``float()``; the table's
text is never split into a Python string per value), which also counts the values of
each row. Only when a value is not a number, or the rows differ in length, does it
walk the rows in Python, to point the diagnostic at the first bad row or number.
"""

from __future__ import annotations

import re

import numpy as np

from vhdsl.diagnostics import Diagnostic, diagnostic
from vhdsl.source import SourceFile, Span
from vhdsl.syntax.decimals import read_decimals

_NUMBER = re.compile(r"[+-]?(\d+(\.\d*)?|\.\d+)([eE][+-]?\d+)?$", re.ASCII)
# What a table may hold: ASCII digits, signs, points, exponents and ASCII white space.
# Python's float() also takes `1_0`, other scripts' digits and `inf`, and str.split()
# splits at Unicode spaces; the language takes none of them (docs/language.md).
_TABLE_BYTES = b"0123456789eE.+- \t\r\n\f\v"
_WORD = re.compile(r"[^ \t\r\n\f\v]+")
_LINE = re.compile(r"[^\r\n]*(?:\r\n?|\n|$)")


def read_frame_table(source: SourceFile, start_char: int, token: str) -> tuple[np.ndarray, Diagnostic | None]:
    """Parse the table token starting at character ``start_char``.

    Returns ``(values, None)`` with values of shape (rows, columns), or
    ``(empty, diagnostic)`` naming the first malformed row.
    """
    body = token[2:-2]
    data = body.encode("ascii") if body.isascii() else None
    if data is None or data.translate(None, _TABLE_BYTES):
        return np.empty((0, 0)), _locate_bad_number(source, start_char + 2, body)
    read = read_decimals(data)
    if read is None:
        return np.empty((0, 0)), _locate_bad_number(source, start_char + 2, body)
    flat, counts = read
    if counts.size == 0:
        return np.empty((0, 0)), None
    columns = int(counts[0])
    if not (counts == columns).all():
        return np.empty((0, 0)), _locate_ragged_row(source, start_char + 2, body)
    if not np.isfinite(flat).all():
        return np.empty((0, 0)), _locate_bad_number(source, start_char + 2, body, finite=True)
    return flat.reshape(len(counts), columns), None


def values_per_line(data: bytes) -> tuple[np.ndarray, np.ndarray]:
    """(values on each non-blank line, byte offset where that line starts), with numpy
    over the bytes and no Python loop per row: a value starts where a non-space follows
    a space, and the starts are summed line by line between the line breaks
    (``np.add.reduceat``). Memory: a few bytes per byte for the masks and one int64
    per *line* — not per byte, as a cumulative sum over the text would need, nor per
    value."""
    buffer = np.frombuffer(data, dtype=np.uint8)
    if buffer.size == 0:
        return np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64)
    space = buffer <= 32  # the table holds printable ASCII; anything below is white space
    starts = ~space
    starts[1:] &= space[:-1]
    # A row ends at LF, CRLF or a CR alone (a CR followed by LF is one break).
    breaks = buffer == 10
    if b"\r" in data:
        breaks[:-1] |= (buffer[:-1] == 13) & (buffer[1:] != 10)
        breaks[-1:] |= buffer[-1:] == 13
    line_starts = np.concatenate(([0], np.flatnonzero(breaks) + 1))
    line_starts = line_starts[line_starts < buffer.size]  # nothing after a final break
    # Each line's slice [start, next start) holds at least its own first byte.
    counts = np.add.reduceat(starts.view(np.uint8), line_starts, dtype=np.int64)
    nonblank = np.flatnonzero(counts)
    return counts[nonblank], line_starts[nonblank]


def _line_span(source: SourceFile, char: int, length: int) -> Span:
    return source.span(char, char + length)


def _locate_bad_number(source: SourceFile, offset: int, body: str, finite: bool = False) -> Diagnostic:
    for match in _WORD.finditer(body):
        word = match.group()
        if not _NUMBER.match(word) or (finite and not np.isfinite(float(word))):
            return diagnostic(
                "VH006",
                f"frame tables hold only finite numbers, not `{word[:40]}`" if _NUMBER.match(word) else f"frame tables hold only numbers, not `{word[:40]}`",
                _line_span(source, offset + match.start(), len(word)),
                label="not a number",
                help="write plain decimal numbers separated by spaces; units are given once in `channels`",
            )
    return diagnostic(
        "VH006",
        "a frame table value is not a finite number",
        _line_span(source, offset, 0),
        help="write plain decimal numbers; nan and inf are not allowed",
    )


def _locate_ragged_row(source: SourceFile, offset: int, body: str) -> Diagnostic:
    expected = None
    for match in _LINE.finditer(body):
        pos, line = match.start(), match.group().rstrip("\r\n")
        count = len(line.split())
        if count:
            if expected is None:
                expected = count
            elif count != expected:
                stripped = len(line) - len(line.lstrip())
                return diagnostic(
                    "VH407",
                    f"this frame has {count} values, but the first frame has {expected}",
                    _line_span(source, offset + pos + stripped, len(line.strip())),
                    label=f"expected {expected} values",
                    help="every row of a frame table holds one value per channel",
                )
    return diagnostic("VH407", "frame rows have different lengths", _line_span(source, offset, 0), help="every row of a frame table holds one value per channel")
