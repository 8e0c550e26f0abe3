"""Inline suppression: ``// vhc: allow VH203`` (or ``/* vhc: allow VH203 */``) in a .vh file.

Forms (selectors separated by commas or spaces; words after them are the reason, for
the reader)::

    dof rx [-5 deg, 170 deg]   // vhc: allow VH203      <- this line

    // vhc: allow VH203, VH204                          <- the next line
    dof rx [-5 deg, 170 deg]

    // vhc: allow VH404 the fall pose hyperextends      <- the whole block
    key 40 % {
        l_knee.rx = -5 deg
    }

A selector is what ``--select`` takes: a code (``VH203``), a code prefix (``VH2``), a
dotted name (``anthropometry.range-of-motion``) or a group (``anthropometry``). The
first word that is none of these starts the reason.

A comment after code on a line applies to that line; a comment on a line of its own
applies to the next line with code. When that line opens a ``{`` block that closes on
a later line, the comment applies to the whole block, through its ``}``. A finding is
suppressed when its primary position lies in the range and a selector matches its code.
Syntax (VH0xx) and tool (VH9xx) errors cannot be suppressed.

The runner reports what an allow gets wrong, as ruff's RUF100 does: a selector that
matches no code (VH504, ``style.unknown-allow``) and an allow that suppressed nothing
in a run where its rules ran (VH503, ``style.unused-allow``).

Comments come from the lexer (:func:`vhdsl.syntax.lexer.trivia`, scanned once per
file and shared with the formatter); braces inside strings, frame tables and comments
do not open blocks.
"""

from __future__ import annotations

import bisect
import re
from dataclasses import dataclass

from vhdsl.source import SourceFile, Span

ALLOW = re.compile(r"(?://|/\*)\s*vhc:\s*allow\b(.*?)(?:\*/)?\s*$", re.DOTALL)
CODE_LIKE = re.compile(r"VH\w{1,4}", re.IGNORECASE)
NAME_LIKE = re.compile(r"[a-z]+\.[a-z0-9-]+")


@dataclass(frozen=True)
class Suppression:
    """``selectors`` (as written) allowed on lines ``first``..``last`` (1-based), from
    the comment at ``span``; ``unknown`` the selectors that match no code."""

    selectors: tuple[str, ...]
    first: int
    last: int
    comment_line: int
    span: Span | None = None
    unknown: tuple[str, ...] = ()

    @property
    def codes(self) -> frozenset[str]:
        return frozenset(self.selectors)

    def matching(self, code: str, name: str) -> bool:
        from vhdsl.rules.config import matches

        return any(matches(s, code, name) for s in self.selectors if s not in self.unknown)

    def covers(self, code: str, name: str, line: int) -> bool:
        return self.first <= line <= self.last and self.matching(code, name)


def suppressions(source: SourceFile) -> list[Suppression]:
    """Every ``vhc: allow`` comment in ``source``, resolved to a line range."""
    if b"vhc:" not in source.data:
        return []
    from vhdsl.syntax.lexer import CODE, trivia

    found = trivia(source)
    allows = [c for c in found.comments if ALLOW.match(c.text)]
    if not allows:
        return []
    data, mask = source.data, found.mask
    opaque_starts = [start for start, _ in found.opaque]

    def line_of(offset: int) -> int:  # 1-based, as SourceFile counts lines
        return source.line_index(offset) + 1

    # Lines with code: a line whose bytes are not all white space and comment. A token
    # that spans lines (a frame table, a block comment) counts on its first line.
    code_lines: set[int] = set()
    for match in _CODE_RUN.finditer(bytes(mask)):
        code_lines.add(line_of(match.start()))
    # Blocks: the line of each `{` -> the lines of the `}` that close blocks opened there.
    opens: list[tuple[int, int]] = []
    blocks: dict[int, list[int]] = {}
    for match in _BRACE.finditer(data):
        at = match.start()
        if mask[at] != CODE or _in_opaque(found.opaque, opaque_starts, at):
            continue
        line = line_of(at)
        if match.group() == b"{":
            blocks.setdefault(line, []).append(-1)
            opens.append((line, len(blocks[line]) - 1))
        elif opens:
            open_line, index = opens.pop()
            blocks[open_line][index] = line

    out: list[Suppression] = []
    ordered_code_lines = sorted(code_lines)
    for comment in allows:
        start = comment.start
        line = line_of(start)
        selectors = tuple(_selectors(ALLOW.match(comment.text).group(1)))
        span = Span(source.path, start, start + len(comment.text.encode("utf-8")))
        if not selectors:
            continue
        unknown = tuple(s for s in selectors if not _known(s))
        line_start = source.line_starts[line - 1]
        trailing = any(b == CODE for b in mask[line_start:start])
        if trailing:
            target = line
        else:
            i = bisect.bisect_right(ordered_code_lines, line)
            if i == len(ordered_code_lines):
                out.append(Suppression(selectors, line, line, line, span, unknown))
                continue
            target = ordered_code_lines[i]
        end = max([c for c in blocks.get(target, []) if c > target], default=target)
        out.append(Suppression(selectors, min(line, target), end, line, span, unknown))
    return out


_CODE_RUN = re.compile(rb"\x00+")  # runs of CODE bytes in the mask
_BRACE = re.compile(rb"[{}]")


def _in_opaque(opaque: list[tuple[int, int]], starts: list[int], at: int) -> bool:
    """Whether byte ``at`` lies inside a string or frame table."""
    i = bisect.bisect_right(starts, at) - 1
    return i >= 0 and opaque[i][0] <= at < opaque[i][1]


def _selectors(text: str) -> list[str]:
    """The selectors at the start of ``text``: codes and code prefixes (anything that
    looks like ``VHn``, known or not, so a typo is reported rather than read as the
    reason), dotted names, and group names; the first other word starts the reason."""
    from vhdsl.rules.base import GROUPS

    out = []
    for word in re.split(r"[\s,]+", text.strip()):
        if CODE_LIKE.fullmatch(word):
            out.append(word.upper())
        elif NAME_LIKE.fullmatch(word) or word in GROUPS.values():
            out.append(word)
        elif word:
            break
    return out


def _known(selector: str) -> bool:
    """Whether ``selector`` matches at least one code vhc has."""
    from vhdsl.diagnostics.codes import CODES
    from vhdsl.rules.base import all_rules
    from vhdsl.rules.config import matches

    all_rules()
    return any(matches(selector, row.code, row.name) for row in CODES.values())
