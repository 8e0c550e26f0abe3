"""Reading the dense frame table ``{| ... |}`` with numpy.

The table reaches the parser as one token; this module turns its text into a
(rows, columns) float64 array in one numpy call. Only when that fails does it walk the
rows in Python, to point the diagnostic at the first bad row or number.
"""

from __future__ import annotations

import io
import re

import numpy as np

from vhdsl.diagnostics import Diagnostic, diagnostic
from vhdsl.source import SourceFile, Span

_NUMBER = re.compile(r"[+-]?(\d+(\.\d*)?|\.\d+)([eE][+-]?\d+)?$", re.ASCII)
# What a table may hold: ASCII digits, signs, points, exponents and ASCII white space.
# Python's float() also takes `1_0`, other scripts' digits and `inf`, and str.split()
# splits at Unicode spaces; the language takes none of them (docs/language.md).
_TABLE_TEXT = re.compile(r"[0-9eE.+\- \t\r\n\f\v]*")
_WORD = re.compile(r"[^ \t\r\n\f\v]+")
_LINE = re.compile(r"[^\r\n]*(?:\r\n?|\n|$)")


def read_frame_table(source: SourceFile, start_char: int, token: str) -> tuple[np.ndarray, Diagnostic | None]:
    """Parse the table token starting at character ``start_char``.

    Returns ``(values, None)`` with values of shape (rows, columns), or
    ``(empty, diagnostic)`` naming the first malformed row.
    """
    body = token[2:-2]
    if not (body.isascii() and _TABLE_TEXT.fullmatch(body)):
        return np.empty((0, 0)), _locate_bad_number(source, start_char + 2, body)
    try:
        flat = np.array(body.split(), dtype=np.float64)
    except ValueError:
        return np.empty((0, 0)), _locate_bad_number(source, start_char + 2, body)
    if flat.size == 0:
        return np.empty((0, 0)), None
    counts = _values_per_line(body)
    columns = int(counts[0])
    if not (counts == columns).all():
        return np.empty((0, 0)), _locate_ragged_row(source, start_char + 2, body)
    if not np.isfinite(flat).all():
        return np.empty((0, 0)), _locate_bad_number(source, start_char + 2, body, finite=True)
    return flat.reshape(len(counts), columns), None


def _values_per_line(body: str) -> np.ndarray:
    """How many values each non-blank line holds, computed on the bytes with numpy
    (no Python loop per row): a value starts where a non-space follows a space."""
    data = np.frombuffer(body.encode("ascii", errors="replace"), dtype=np.uint8)
    space = (data == 32) | (data == 9) | (data == 13) | (data == 10) | (data == 12) | (data == 11)
    starts = ~space
    starts[1:] &= space[:-1]
    # A row ends at LF, CRLF or a CR alone (a CR followed by LF is one break).
    breaks = data == 10
    breaks[:-1] |= (data[:-1] == 13) & (data[1:] != 10)
    breaks[-1:] |= data[-1:] == 13
    line_id = np.cumsum(breaks)
    counts = np.bincount(line_id[starts], minlength=int(line_id[-1]) + 1)
    return counts[counts > 0]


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
