"""GitHub Actions annotations: one workflow command per diagnostic.

``::error file=examples/walk.vh,line=42,col=24,endLine=42,endColumn=30,title=VH203
(anthropometry.range-of-motion)::message`` — GitHub shows it on the line in the pull
request. Severities map to ``error``, ``warning`` and ``notice``. Values are escaped
as the workflow-command syntax requires (``%``, CR, LF; in properties also ``:`` and
``,``); the help line follows the message on a second line.
"""

from __future__ import annotations

from vhdsl.source import printable_path

from vhdsl.diagnostics.model import Diagnostic, Severity
from vhdsl.source import SourceFile

COMMANDS = {Severity.ERROR: "error", Severity.WARNING: "warning", Severity.NOTE: "notice"}


def escape_data(text: str) -> str:
    return text.replace("%", "%25").replace("\r", "%0D").replace("\n", "%0A")


def escape_property(text: str) -> str:
    return escape_data(text).replace(":", "%3A").replace(",", "%2C")


def render(diagnostics: list[Diagnostic], sources: dict[str, SourceFile]) -> str:
    from vhdsl.diagnostics.codes import CODES

    out = []
    for d in diagnostics:
        name = CODES[d.code].name if d.code in CODES else ""
        props = []
        if d.span is not None:
            props.append(("file", printable_path(d.span.path)))
            source = sources.get(d.span.path)
            if source is not None:
                line, col = source.location(d.span.start)
                end_line, end_col = source.location(d.span.end)
                props += [("line", str(line)), ("col", str(col)), ("endLine", str(end_line)), ("endColumn", str(end_col))]
        props.append(("title", f"{d.code} ({name})" if name else d.code))
        message = d.message + (f"\nhelp: {d.help}" if d.help else "")
        fields = ",".join(f"{k}={escape_property(v)}" for k, v in props)
        out.append(f"::{COMMANDS[d.severity]} {fields}::{escape_data(message)}")
    return "\n".join(out) + ("\n" if out else "")
