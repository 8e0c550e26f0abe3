"""Source files and spans.

A :class:`Span` is a half-open byte range ``[start, end)`` into the UTF-8 encoding of
one :class:`SourceFile`. Spans stay byte offsets through every stage; they become
``line:column`` only when a diagnostic is printed (:meth:`SourceFile.location`).
Columns are 1-based and count characters (code points), not bytes, so a caret lines
up under non-ASCII names in a terminal. Lines end at LF, CRLF or a CR alone.
"""

from __future__ import annotations

import bisect
from dataclasses import dataclass, field
from pathlib import Path
from typing import NamedTuple


def printable_path(path: str) -> str:
    """``path`` as it may be printed anywhere — a terminal, a VRML or XML comment, JSON:
    control characters (newline, tab, escape, DEL, C1) become ``\\xNN`` / ``\\uNNNN``
    escapes, and bytes that are not UTF-8 (which Python keeps as lone surrogates) become
    ``\\xNN``. An ordinary path comes back unchanged."""
    if path.isprintable():
        return path
    out = []
    for c in path:
        code = ord(c)
        if 0xDC80 <= code <= 0xDCFF:  # an undecodable byte, kept by surrogateescape
            out.append(f"\\x{code - 0xDC00:02x}")
        elif c.isprintable() or c == " ":
            out.append(c)
        elif code < 0x100:
            out.append(f"\\x{code:02x}")
        else:
            out.append(f"\\u{code:04x}")
    return "".join(out)


def unreadable(path: str | Path) -> OSError | None:
    """None when ``path`` names a regular file; otherwise why it cannot be read as one:
    :class:`IsADirectoryError` for a folder, :class:`FileNotFoundError` for nothing
    there, or the system's own error (a name longer than the system allows, a
    component that is not a folder) — never raised, so that every command turns it
    into its one "cannot read" diagnostic."""
    try:
        target = Path(path)
        if target.is_file():
            return None
        if target.is_dir():
            return IsADirectoryError(21, "Is a directory", str(path))
        return FileNotFoundError(2, "No such file or directory", str(path))
    except OSError as error:
        return error
    except ValueError:  # an embedded NUL: no file can have that name
        return FileNotFoundError(2, "No such file or directory", str(path))


def is_folder(path: str | Path) -> bool:
    """Whether ``path`` names a folder; False (not an OSError) where the system cannot
    look, as :func:`unreadable` says why."""
    return isinstance(unreadable(path), IsADirectoryError)


class Span(NamedTuple):
    """Half-open byte range ``[start, end)`` in the file ``path``.

    Invariant: ``0 <= start <= end <= len(file bytes)``. An empty span (start == end)
    marks a position, e.g. end of input. A NamedTuple because the parser makes one per
    node: it is several times cheaper to build than a frozen dataclass.
    """

    path: str
    start: int
    end: int

    def to(self, other: "Span") -> "Span":
        """The smallest span covering ``self`` and ``other`` (same file)."""
        return Span(self.path, min(self.start, other.start), max(self.end, other.end))


@dataclass(eq=False, slots=True)
class SourceFile:
    """One source text with its path and a line index.

    Fields: ``path`` as given by the user (printed in diagnostics), ``text`` the
    decoded source, ``data`` its UTF-8 bytes. ``line_starts`` holds the byte offset of
    the first byte of every line (built lazily).
    """

    path: str
    text: str
    data: bytes = field(default=b"", repr=False)
    _line_starts: list[int] | None = field(default=None, repr=False)
    _ascii: bool | None = field(default=None, repr=False)
    _char_bytes: object = field(default=None, repr=False)
    _trivia: object = field(default=None, repr=False)  # vhdsl.syntax.lexer.trivia

    def __post_init__(self) -> None:
        if not self.data:
            self.data = self.text.encode("utf-8")

    @classmethod
    def read(cls, path: str | Path) -> "SourceFile":
        """Read a UTF-8 file; raises OSError or UnicodeDecodeError."""
        data = Path(path).read_bytes()
        return cls(str(path), data.decode("utf-8"), data)

    @property
    def is_ascii(self) -> bool:
        if self._ascii is None:
            self._ascii = len(self.data) == len(self.text)
        return self._ascii

    def char_to_byte(self, index: int) -> int:
        """Byte offset of character ``index`` (lark reports character offsets)."""
        if self.is_ascii:
            return index
        if self._char_bytes is None:
            # One pass over the text: the byte offset of every character, so that
            # converting each token's position is O(1) rather than O(n).
            import numpy as np

            points = np.frombuffer(self.text.encode("utf-32-le"), dtype=np.uint32)
            sizes = 1 + (points >= 0x80) + (points >= 0x800) + (points >= 0x10000)
            offsets = np.zeros(len(points) + 1, dtype=np.int64)
            np.cumsum(sizes, out=offsets[1:])
            self._char_bytes = offsets
        return int(self._char_bytes[index])

    def byte_to_char(self, offset: int) -> int:
        if self.is_ascii:
            return offset
        return len(self.data[:offset].decode("utf-8", errors="ignore"))

    def span(self, start_char: int, end_char: int) -> Span:
        """A span from character offsets."""
        if self.is_ascii:
            return Span(self.path, start_char, end_char)
        return Span(self.path, self.char_to_byte(start_char), self.char_to_byte(end_char))

    @property
    def line_starts(self) -> list[int]:
        """Byte offsets of the line starts. LF, CRLF and a CR alone each end a line."""
        if self._line_starts is None:
            import re

            self._line_starts = [0] + [m.end() for m in re.finditer(rb"\r\n?|\n", self.data)]
        return self._line_starts

    def line_index(self, offset: int) -> int:
        """0-based line number holding byte ``offset``."""
        return bisect.bisect_right(self.line_starts, offset) - 1

    def location(self, offset: int) -> tuple[int, int]:
        """1-based (line, column) of byte ``offset``; the column counts characters."""
        line = self.line_index(offset)
        start = self.line_starts[line]
        column = len(self.data[start:offset].decode("utf-8", errors="ignore")) + 1
        return line + 1, column

    def line_text(self, line: int) -> str:
        """Text of 1-based ``line`` without its line ending."""
        starts = self.line_starts
        start = starts[line - 1]
        end = starts[line] if line < len(starts) else len(self.data)
        return self.data[start:end].decode("utf-8", errors="replace").rstrip("\r\n")

    def snippet(self, span: Span) -> str:
        return self.data[span.start : span.end].decode("utf-8", errors="replace")
