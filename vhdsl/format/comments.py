"""Comments and white space, recovered from the source bytes.

The lexer drops comments (they are part of the ignored gap between tokens), so the
formatter finds them again here with a small scanner that follows the lexical rules of
``grammar/vh.lark``: ``//`` to the end of the line, ``/* ... */`` up to the first
``*/``, and neither inside a string (``"..."``) or a frame table (``{| ... |}``), which
are single tokens.

Besides the comments, :func:`scan` returns a mask with one byte per source byte:
:data:`CODE` for bytes of tokens, :data:`SPACE` for white space between tokens and
:data:`COMMENT` for bytes inside comments. The printer uses it to step over the gaps
between tokens and to tell a line break in the code from one inside a block comment.
"""

from __future__ import annotations

from dataclasses import dataclass

CODE, SPACE, COMMENT = 0, 1, 2

_SPACE_BYTES = frozenset(b" \t\r\n\f")
_BOM = "\ufeff".encode("utf-8")


@dataclass(frozen=True, slots=True)
class Comment:
    """One comment: the half-open byte range ``[start, end)`` and its ``text`` as
    written (for ``//`` comments without trailing white space or ``\\r``)."""

    start: int
    end: int
    text: str

    @property
    def is_line(self) -> bool:
        """A ``//`` comment: nothing may follow it on its line."""
        return self.text.startswith("//")


def scan(data: bytes) -> tuple[list[Comment], bytearray]:
    """Every comment of ``data`` in source order, and the CODE/SPACE/COMMENT mask.

    Unterminated strings, tables and block comments run to the end of their line or
    of the file; such a file does not parse, so the formatter never relies on them.
    """
    comments: list[Comment] = []
    mask = bytearray(len(data))  # CODE everywhere until proven otherwise
    n = len(data)
    i = 0
    while i < n:
        byte = data[i]
        if byte in _SPACE_BYTES:
            mask[i] = SPACE
            i += 1
        elif byte == 0xEF and data.startswith(_BOM, i):
            mask[i : i + 3] = b"\x01\x01\x01"
            i += 3
        elif byte == 0x2F and i + 1 < n and data[i + 1] == 0x2F:  # //
            # A line comment ends at LF or at CR (a CR-only file's line break).
            end = _line_end(data, i)
            text = data[i:end].decode("utf-8", errors="replace").rstrip()
            comments.append(Comment(i, end, text))
            mask[i:end] = bytes([COMMENT]) * (end - i)
            i = end
        elif byte == 0x2F and i + 1 < n and data[i + 1] == 0x2A:  # /*
            close = data.find(b"*/", i + 2)
            end = n if close < 0 else close + 2
            comments.append(Comment(i, end, data[i:end].decode("utf-8", errors="replace")))
            mask[i:end] = bytes([COMMENT]) * (end - i)
            i = end
        elif byte == 0x22:  # "
            i = _string_end(data, i)
        elif byte == 0x7B and i + 1 < n and data[i + 1] == 0x7C:  # {|
            bar = data.find(b"|", i + 2)
            i = n if bar < 0 else min(n, bar + 2)
        else:
            i += 1
    return comments, mask


def _line_end(data: bytes, start: int) -> int:
    """The offset of the first CR or LF at or after ``start`` (the end of the data if none)."""
    ends = [e for e in (data.find(b"\n", start), data.find(b"\r", start)) if e >= 0]
    return min(ends) if ends else len(data)


def _string_end(data: bytes, start: int) -> int:
    """The offset just past the string token starting at ``start``."""
    i, n = start + 1, len(data)
    while i < n:
        byte = data[i]
        if byte == 0x5C:  # backslash: the next character is escaped
            i += 2
        elif byte == 0x22:
            return i + 1
        elif byte == 0x0A:
            return i
        else:
            i += 1
    return n
