"""Byte offsets <-> LSP positions.

vhdsl spans are byte offsets into the UTF-8 source; an LSP position is a 0-based line
and a character offset counted in the code units of the negotiated encoding: UTF-16
by default (a character outside the Basic Multilingual Plane, such as an emoji,
counts 2), or UTF-8 bytes or UTF-32 code points when client and server agreed on
those. Lines end at ``\\n`` (a ``\\r`` before it belongs to the line's text).
"""

from __future__ import annotations

from vhdsl.source import SourceFile

UTF8, UTF16, UTF32 = "utf-8", "utf-16", "utf-32"


def _units(text: str, encoding: str) -> int:
    if encoding == UTF8:
        return len(text.encode("utf-8"))
    if encoding == UTF32:
        return len(text)
    return len(text) + sum(1 for c in text if ord(c) > 0xFFFF)


def position(source: SourceFile, offset: int, encoding: str = UTF16) -> tuple[int, int]:
    """(line, character) of byte ``offset`` (clamped to the file)."""
    offset = max(0, min(offset, len(source.data)))
    line = source.line_index(offset)
    start = source.line_starts[line]
    if source.is_ascii:  # one byte, one unit in every encoding
        return line, offset - start
    return line, _units(source.data[start:offset].decode("utf-8", errors="ignore"), encoding)


def offset(source: SourceFile, line: int, character: int, encoding: str = UTF16) -> int:
    """Byte offset of (line, character); past the end of a line is its end, past the
    last line is the end of the file (as the protocol asks)."""
    starts = source.line_starts
    if line < 0:
        return 0
    if line >= len(starts):
        return len(source.data)
    start = starts[line]
    end = starts[line + 1] - 1 if line + 1 < len(starts) else len(source.data)
    text = source.data[start:end].decode("utf-8", errors="replace")
    units, byte = 0, start
    for char in text:
        if units >= character:
            break
        units += _units(char, encoding)
        byte += len(char.encode("utf-8"))
    return min(byte, end)


def end_position(source: SourceFile, encoding: str = UTF16) -> tuple[int, int]:
    """The position just past the last character of the file."""
    return position(source, len(source.data), encoding)
