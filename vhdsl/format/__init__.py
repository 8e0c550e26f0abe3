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
def format_source(source: SourceFile, parsed=None, tables: list | None = None) -> tuple[str | None, list[Diagnostic]]:
    """(formatted text, []) or (None, [the syntax error]). Never raises for bad input.

    ``parsed`` is ``parse_source(source)``'s result when the caller has it already (a
    big file is then parsed once, not once per step). ``tables``, when given, receives
    the blocks of key rows printed from columns (:func:`.printer.format_module`), for
    :func:`check_equivalent`."""
    from vhdsl.format import printer
    from vhdsl.syntax.parser import parse_source

    module, diagnostics = parsed if parsed is not None else parse_source(source)
    if module is None:
        return None, diagnostics
    return printer.format_module(source, module, tables), []


def format_text(text: str, path: str = "<input>") -> str:
    """The canonical form of ``text``; raises :class:`FormatError` if it does not parse."""
    formatted, diagnostics = format_source(SourceFile(path, text))
    if formatted is None:
        raise FormatError(diagnostics)
    return formatted


def comment_texts(text: str | SourceFile) -> Counter:
    """The comments of ``text`` (a SourceFile's scanned once: its cached trivia) as a
    multiset of their texts (``//`` comments without trailing white space), for
    checking that formatting kept every one."""
    from vhdsl.syntax.lexer import scan_trivia, trivia

    found = trivia(text) if isinstance(text, SourceFile) else scan_trivia(text.encode("utf-8"))
    return Counter(c.text for c in found.comments)


@paused_gc()
def check_equivalent(original: SourceFile, formatted: str, before=None, tables: list | None = None) -> str | None:
    """None when ``formatted`` parses to the same AST as ``original`` and holds the
    same comments; otherwise what differs (a formatter bug). ``before``: the AST of
    ``original`` when the caller has it (saves parsing it again). ``tables``: the
    blocks of key rows :func:`format_source` reported; those shown to be their
    source's tokens are not parsed again (:mod:`.key_check`): both texts are checked
    with a stand-in key for each."""
    from vhdsl.format.key_check import stand_ins

    reduced = stand_ins(original.data, formatted, tables) if tables else None
    if reduced is not None:
        data, text = reduced
        return _check_parsed(SourceFile(original.path, data.decode("utf-8"), data), text, None)
    return _check_parsed(original, formatted, before)


def _check_parsed(original: SourceFile, formatted: str, before) -> str | None:
    """:func:`check_equivalent` by parsing ``formatted`` in full."""
    from vhdsl.format.compare import same_ast
    from vhdsl.syntax.parser import parse_source

    if before is None:
        before, _ = parse_source(original)
    after, problems = parse_source(SourceFile(original.path, formatted))
    if after is None:
        return f"the formatted text does not parse: {problems[0].message}"
    if not same_ast(before, after):
        return "the formatted text parses to a different AST"
    kept, written = comment_texts(original), comment_texts(formatted)  # one scan each
    lost = kept - written
    extra = written - kept
    if lost or extra:
        return f"comments differ: lost {sorted(lost)[:3]}, added {sorted(extra)[:3]}"
    return None


__all__ = ["FormatError", "check_equivalent", "comment_texts", "format_source", "format_text"]
