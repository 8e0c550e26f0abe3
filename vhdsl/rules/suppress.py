"""Inline suppression: ``// vhc: allow VH203`` in a .vh file.

Forms (codes separated by commas or spaces; a dotted name works too; words after the
codes are the reason, for the reader)::

    dof rx [-5 deg, 170 deg]   // vhc: allow VH203      <- this line

    // vhc: allow VH203, VH204                          <- the next line
    dof rx [-5 deg, 170 deg]

    // vhc: allow VH404 the fall pose hyperextends      <- the whole block
    key 40 % {
        l_knee.rx = -5 deg
    }

A comment after code on a line applies to that line; a comment on a line of its own
applies to the next line with code. When that line opens a ``{`` block that closes on
a later line, the comment applies to the whole block, through its ``}``. A finding is
suppressed when its primary position lies in the range and its code is listed.
Syntax (VH0xx) and tool (VH9xx) errors cannot be suppressed.
"""

from __future__ import annotations

import bisect
import re
from dataclasses import dataclass

from vhdsl.source import SourceFile

ALLOW = re.compile(r"//\s*vhc:\s*allow\b(.*)")
# Strings, comments, frame tables and braces: what decides lines and blocks. Whatever
# else is code. Tokens inside comments and strings are skipped as part of them.
TOKENS = re.compile(r'"(?:[^"\\\n]|\\.)*"|//[^\r\n]*|/\*.*?\*/|\{\|.*?\|\}|[{}]', re.DOTALL)


@dataclass(frozen=True)
class Suppression:
    """``codes`` (codes or names as written) allowed on lines ``first``..``last`` (1-based)."""

    codes: frozenset[str]
    first: int
    last: int
    comment_line: int

    def covers(self, code: str, name: str, line: int) -> bool:
        return self.first <= line <= self.last and (code in self.codes or name in self.codes)


def suppressions(source: SourceFile) -> list[Suppression]:
    """Every ``// vhc: allow`` comment in ``source``, resolved to a line range."""
    text = source.text
    if "vhc:" not in text:
        return []
    # Lines as SourceFile counts them: CRLF and a CR alone are line breaks too. Only
    # line numbers leave this function, so the shorter text's offsets do no harm.
    text = text.replace("\r\n", "\n").replace("\r", "\n")
    newlines = [i for i, c in enumerate(text) if c == "\n"]

    def line_of(offset: int) -> int:
        return bisect.bisect_left(newlines, offset) + 1

    comments: list[tuple[int, int, str]] = []  # (line, start offset, text)
    opens: list[tuple[int, int]] = []  # stack of (line, index into blocks)
    blocks: dict[int, list[int]] = {}  # line of `{` -> close lines of blocks opened there
    code_lines: set[int] = set()
    last = 0
    for match in TOKENS.finditer(text):
        _mark_code(text, last, match.start(), line_of, code_lines)
        last = match.end()
        token = match.group()
        if token.startswith("//"):
            comments.append((line_of(match.start()), match.start(), token))
        elif token.startswith("/*"):
            continue
        else:
            line = line_of(match.start())
            code_lines.add(line)
            if token == "{":
                blocks.setdefault(line, []).append(-1)
                opens.append((line, len(blocks[line]) - 1))
            elif token == "}" and opens:
                open_line, index = opens.pop()
                blocks[open_line][index] = line
    _mark_code(text, last, len(text), line_of, code_lines)

    out: list[Suppression] = []
    ordered_code_lines = sorted(code_lines)
    for line, start, comment in comments:
        match = ALLOW.match(comment)
        if not match:
            continue
        codes = frozenset(_codes(match.group(1)))
        if not codes:
            continue
        line_start = text.rfind("\n", 0, start) + 1
        trailing = bool(text[line_start:start].strip())
        if trailing:
            target = line
        else:
            i = bisect.bisect_right(ordered_code_lines, line)
            if i == len(ordered_code_lines):
                continue
            target = ordered_code_lines[i]
        end = max([c for c in blocks.get(target, []) if c > target], default=target)
        out.append(Suppression(codes, min(line, target), end, line))
    return out


def _codes(text: str) -> list[str]:
    """The codes (VHnnn) and dotted names at the start of ``text``; whatever follows
    the first other word is the reason, for the reader."""
    out = []
    for word in re.split(r"[\s,]+", text.strip()):
        if re.fullmatch(r"VH\d{3}|[a-z]+\.[a-z0-9-]+", word):
            out.append(word)
        elif word:
            break
    return out


def _mark_code(text: str, start: int, end: int, line_of, code_lines: set[int]) -> None:
    """Add the lines of the non-blank text in ``text[start:end]`` to ``code_lines``."""
    chunk = text[start:end]
    if not chunk.strip():
        return
    offset = start
    for piece in chunk.split("\n"):
        if piece.strip():
            code_lines.add(line_of(offset))
        offset += len(piece) + 1
