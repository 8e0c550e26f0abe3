"""`vhc fmt`: the one canonical layout of a .vh file.

Entry points: :func:`format_source` (a SourceFile -> the formatted text, or the
syntax error) and :func:`format_text` (text -> text, raising on a syntax error).
:func:`check_equivalent` proves a result keeps the meaning (same AST, spans aside)
and every comment; ``vhc fmt`` runs it before it writes anything.

The layout rules are listed in ``docs/editors.md``; :mod:`.printer` applies them and
:mod:`.comments` recovers the comments the parser drops.
"""

from __future__ import annotations

from collections import Counter

from vhdsl.bulk import paused_gc
from vhdsl.diagnostics import Diagnostic
from vhdsl.source import SourceFile


class FormatError(Exception):
    """The input cannot be formatted because it does not parse; ``diagnostics`` says why."""

    def __init__(self, diagnostics: list[Diagnostic]):
        super().__init__(diagnostics[0].message if diagnostics else "syntax error")
        self.diagnostics = diagnostics


@paused_gc()  # the AST and the output lines, built without full collections (vhdsl.bulk)
def format_source(source: SourceFile, parsed=None) -> tuple[str | None, list[Diagnostic]]:
    """(formatted text, []) or (None, [the syntax error]). Never raises for bad input.

    ``parsed`` is ``parse_source(source)``'s result when the caller has it already (a
    big file is then parsed once, not once per step)."""
    from vhdsl.format.printer import format_module
    from vhdsl.syntax.parser import parse_source

    module, diagnostics = parsed if parsed is not None else parse_source(source)
    if module is None:
        return None, diagnostics
    return format_module(source, module), []


def format_text(text: str, path: str = "<input>") -> str:
    """The canonical form of ``text``; raises :class:`FormatError` if it does not parse."""
    formatted, diagnostics = format_source(SourceFile(path, text))
    if formatted is None:
        raise FormatError(diagnostics)
    return formatted


def comment_texts(text: str) -> Counter:
    """The comments of ``text`` as a multiset of their texts (``//`` comments without
    trailing white space), for checking that formatting kept every one."""
    from vhdsl.syntax.lexer import scan_trivia

    return Counter(c.text for c in scan_trivia(text.encode("utf-8")).comments)


@paused_gc()
def check_equivalent(original: SourceFile, formatted: str, before=None) -> str | None:
    """None when ``formatted`` parses to the same AST as ``original`` and holds the
    same comments; otherwise what differs (a formatter bug). ``before``: the AST of
    ``original`` when the caller has it (saves parsing it again)."""
    from vhdsl.format.compare import same_ast
    from vhdsl.syntax.parser import parse_source

    if before is None:
        before, _ = parse_source(original)
    after, problems = parse_source(SourceFile(original.path, formatted))
    if after is None:
        return f"the formatted text does not parse: {problems[0].message}"
    if not same_ast(before, after):
        return "the formatted text parses to a different AST"
    kept, written = comment_texts(original.text), comment_texts(formatted)  # one scan each
    lost = kept - written
    extra = written - kept
    if lost or extra:
        return f"comments differ: lost {sorted(lost)[:3]}, added {sorted(extra)[:3]}"
    return None


__all__ = ["FormatError", "check_equivalent", "comment_texts", "format_source", "format_text"]
