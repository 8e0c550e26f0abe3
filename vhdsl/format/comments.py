"""Comments and white space, for the printer: the lexer's trivia of a file.

The lexer drops comments (they are part of the ignored gap between tokens);
:func:`vhdsl.syntax.lexer.trivia` finds them again with the lexer's own patterns, once
per file. The printer reads :data:`CODE` / :data:`SPACE` / :data:`COMMENT` from its
mask to step over the gaps between tokens and to tell a line break in the code from
one inside a block comment.
"""

from __future__ import annotations

from vhdsl.syntax.lexer import CODE, COMMENT, SPACE, Comment, scan_trivia, trivia

__all__ = ["CODE", "COMMENT", "SPACE", "Comment", "scan", "trivia"]


def scan(data: bytes) -> tuple[list[Comment], bytearray]:
    """Every comment of ``data`` in source order, and the CODE/SPACE/COMMENT mask."""
    found = scan_trivia(data)
    return found.comments, found.mask
