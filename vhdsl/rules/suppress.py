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

Comments, strings, frame tables and braces are found by one regular expression over
the text, the same tokens the lexer skips (``tests/rules/test_suppress.py`` checks it
against the lexer on the stdlib).
"""

from __future__ import annotations

import bisect
import re
from dataclasses import dataclass

from vhdsl.source import SourceFile, Span

ALLOW = re.compile(r"(?://|/\*)\s*vhc:\s*allow\b(.*?)(?:\*/)?\s*$", re.DOTALL)
# Strings, comments, frame tables and braces: what decides lines and blocks. Whatever
# else is code. Tokens inside comments and strings are skipped as part of them.
TOKENS = re.compile(r'"(?:[^"\\\n]|\\.)*"|//[^\r\n]*|/\*.*?\*/|\{\|.*?\|\}|[{}]', re.DOTALL)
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
        if token.startswith(("//", "/*")):
            comments.append((line_of(match.start()), match.start(), token))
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
        selectors = tuple(_selectors(match.group(1)))
        span = source.span(start, start + len(comment))
        if not selectors:
            continue
        unknown = tuple(s for s in selectors if not _known(s))
        line_start = text.rfind("\n", 0, start) + 1
        trailing = bool(text[line_start:start].strip())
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
