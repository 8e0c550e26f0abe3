"""Renderers: the same diagnostics as rustc-style text, one-line concise text, or JSON.

Every renderer takes ``(diagnostics, sources)`` where ``sources`` maps a span's path to
its :class:`~vhdsl.source.SourceFile`, and returns a string. Spans become line:column
here and nowhere earlier.
"""

from __future__ import annotations

import json
import os
import unicodedata

from vhdsl.diagnostics.model import Diagnostic
from vhdsl.source import SourceFile, Span, printable_path


def wants_color(stream) -> bool:
    """Colour for ``stream``: never when ``NO_COLOR`` is set (no-color.org), always when
    ``FORCE_COLOR`` is set (and not ``0``), else only on a terminal that is not ``dumb``."""
    if os.environ.get("NO_COLOR"):
        return False
    force = os.environ.get("FORCE_COLOR")
    if force is not None and force not in ("", "0"):
        return True
    if os.environ.get("TERM") == "dumb":
        return False
    return bool(getattr(stream, "isatty", lambda: False)())


class _Paint:
    """ANSI SGR codes by role, or nothing at all (the same text either way)."""

    ROLES = {"error": "1;31", "warning": "1;33", "note": "1;36", "bold": "1", "gutter": "1;34", "help": "1;36"}

    def __init__(self, on: bool):
        self.on = on

    def __call__(self, role: str, text: str) -> str:
        if not self.on or not text:
            return text
        return f"\x1b[{self.ROLES[role]}m{text}\x1b[0m"


def _position(span: Span | None, sources: dict[str, SourceFile]):
    if span is None:
        return None
    source = sources.get(span.path)
    if source is None:
        return None
    return source.location(span.start)


def _width(text: str) -> int:
    """Terminal columns taken by ``text`` (wide CJK characters take two)."""
    return sum(2 if unicodedata.east_asian_width(c) in "WF" else 1 for c in text)


#: A source line longer than this many bytes is shown cut to a window around the span.
LONG_LINE = 160
_CONTEXT = 60  # bytes kept before the span (and after it, up to LONG_LINE in all)


def _boundary(data: bytes, offset: int) -> int:
    """``offset`` moved back to the start of the UTF-8 character it falls in."""
    while 0 < offset < len(data) and 0x80 <= data[offset] < 0xC0:
        offset -= 1
    return offset


def _underline(source: SourceFile, span: Span, char: str) -> tuple[int, str, str]:
    """(line, source line, marker line) for the first line of ``span``. A line longer
    than :data:`LONG_LINE` bytes is cut around the span, with ``…`` where it was cut,
    so a diagnostic on a 1 MB line stays one screen wide."""
    line = source.line_index(span.start) + 1
    starts = source.line_starts
    line_start = starts[line - 1]
    line_end = starts[line] if line < len(starts) else len(source.data)
    data = source.data
    while line_end > line_start and data[line_end - 1] in b"\r\n":
        line_end -= 1
    first, last = line_start, line_end
    if line_end - line_start > LONG_LINE:
        first = _boundary(data, max(line_start, span.start - _CONTEXT))
        last = _boundary(data, min(line_end, max(first + LONG_LINE, min(span.end, span.start + LONG_LINE) + _CONTEXT)))
    text = data[first:last].decode("utf-8", errors="replace")
    before = data[first : span.start].decode("utf-8", errors="replace")
    end = min(span.end, last)
    inside = data[span.start : max(end, span.start)].decode("utf-8", errors="replace")
    lead = "…" if first > line_start else ""
    text = lead + text + ("…" if last < line_end else "")
    pad = " " * len(lead) + "".join("\t" if c == "\t" else " " * _width(c) for c in before)
    return line, text, pad + char * max(1, _width(inside))


#: At most this many diagnostics are printed per file in the text, concise and GitHub
#: formats (``VHC_MAX_DIAGNOSTICS`` changes it, 0 = no limit); a summary line counts the
#: rest. The JSON and SARIF formats, read by tools, always carry every diagnostic.
MAX_PER_FILE = 200


def max_per_file() -> int:
    import os

    value = os.environ.get("VHC_MAX_DIAGNOSTICS", "")
    return int(value) if value.isdigit() else MAX_PER_FILE


def limit_per_file(diagnostics: list[Diagnostic], limit: int | None = None) -> tuple[list[Diagnostic], dict[str, int]]:
    """(the first ``limit`` diagnostics of each file, {file: how many were left out}).
    Diagnostics without a span count as the file ``""``; order is kept."""
    limit = max_per_file() if limit is None else limit
    if not limit or len(diagnostics) <= limit:
        return list(diagnostics), {}
    seen: dict[str, int] = {}
    shown, hidden = [], {}
    for d in diagnostics:
        path = d.span.path if d.span else ""
        seen[path] = seen.get(path, 0) + 1
        if seen[path] <= limit:
            shown.append(d)
        else:
            hidden[path] = hidden.get(path, 0) + 1
    return shown, hidden


def hidden_summary(hidden: dict[str, int], limit: int | None = None) -> str:
    """One line per file whose diagnostics were cut (empty when none were)."""
    limit = max_per_file() if limit is None else limit
    return "".join(
        f"vhc: {n} more diagnostic(s) in {printable_path(path) or 'the command'} not shown "
        f"(the first {limit} per file are; VHC_MAX_DIAGNOSTICS=0 shows all)\n"
        for path, n in hidden.items()
    )


def render_text(diagnostics: list[Diagnostic], sources: dict[str, SourceFile], *, color: bool = False) -> str:
    """rustc-style: header, ``--> file:line:col``, the line, the span underlined, help.
    ``color`` adds ANSI colours (severity, gutter, markers) and changes nothing else."""
    out: list[str] = []
    paint = _Paint(color)
    for d in diagnostics:
        level = d.severity.value
        out.append(f"{paint(level, f'{level}[{d.code}]')}{paint('bold', ': ' + printable_path(d.message))}")
        source = sources.get(d.span.path) if d.span else None
        if d.span is None or source is None:
            if d.span is not None:
                out.append(f"  {paint('gutter', '-->')} {printable_path(d.span.path)}")
            if d.help:
                out.append(f"  {paint('gutter', '=')} {paint('help', 'help')}: {d.help}")
            out.append("")
            continue
        rows = [(d.span, "^", d.label)] + [(l.span, "-", l.message) for l in d.labels if l.span.path == d.span.path]
        lines = [source.location(s.start)[0] for s, _, _ in rows]
        gutter = " " * len(str(max(lines)))
        line, col = source.location(d.span.start)
        bar = paint("gutter", "|")
        out.append(f"{gutter}{paint('gutter', '-->')} {printable_path(d.span.path)}:{line}:{col}")
        out.append(f"{gutter} {bar}")
        printed_line = None
        for s, char, message in sorted(rows, key=lambda r: (source.location(r[0].start)[0], r[1] != "^", r[0].start)):
            n, text, marker = _underline(source, s, char)
            if n != printed_line:  # several labels on one line share its source text
                out.append(f"{paint('gutter', str(n).rjust(len(gutter)) + ' |')} {text}")
                printed_line = n
            role = level if char == "^" else "gutter"
            out.append(f"{gutter} {bar} {paint(role, marker + (' ' + message if message else ''))}")
        for l in d.labels:
            if l.span.path != d.span.path and l.span.path in sources:
                n, c = sources[l.span.path].location(l.span.start)
                out.append(f"{gutter} {paint('gutter', '=')} {paint('note', 'note')}: {l.message} at {printable_path(l.span.path)}:{n}:{c}")
        if d.help:
            out.append(f"{gutter} {paint('gutter', '=')} {paint('help', 'help')}: {d.help}")
        out.append("")
    return "\n".join(out)


def render_concise(diagnostics: list[Diagnostic], sources: dict[str, SourceFile]) -> str:
    """One line each: ``path:line:col: severity[CODE] message``."""
    out = []
    for d in diagnostics:
        pos = _position(d.span, sources)
        path = printable_path(d.span.path) if d.span else ""
        where = f"{path}:{pos[0]}:{pos[1]}" if pos else (path or "vhc")
        out.append(f"{where}: {d.severity.value}[{d.code}] {printable_path(d.message)}")
    return "\n".join(out) + ("\n" if out else "")


def to_dict(d: Diagnostic, sources: dict[str, SourceFile]) -> dict:
    """A JSON-ready dict: code, name, severity, message, path, line, column, end, help."""
    from vhdsl.diagnostics.codes import CODES

    entry: dict = {
        "code": d.code,
        "name": CODES[d.code].name if d.code in CODES else d.code,
        "severity": d.severity.value,
        "message": printable_path(d.message),
    }
    if d.span is not None:
        entry["path"] = printable_path(d.span.path)
        pos = _position(d.span, sources)
        if pos:
            end = sources[d.span.path].location(d.span.end)
            entry.update(line=pos[0], column=pos[1], end_line=end[0], end_column=end[1])
        entry["span"] = [d.span.start, d.span.end]
    if d.label:
        entry["label"] = d.label
    if d.labels:
        entry["labels"] = [
            {"path": printable_path(l.span.path), "span": [l.span.start, l.span.end], "message": l.message} for l in d.labels
        ]
    if d.help:
        entry["help"] = d.help
    return entry


def render_json(diagnostics: list[Diagnostic], sources: dict[str, SourceFile]) -> str:
    return json.dumps([to_dict(d, sources) for d in diagnostics], indent=2, ensure_ascii=False, allow_nan=False) + "\n"


def render_github(diagnostics: list[Diagnostic], sources: dict[str, SourceFile]) -> str:
    """GitHub Actions workflow commands (``::error file=...::message``): annotations."""
    from vhdsl.diagnostics.render_github import render

    return render(diagnostics, sources)


def render_sarif(diagnostics: list[Diagnostic], sources: dict[str, SourceFile]) -> str:
    """A SARIF 2.1.0 log (code scanning, IDEs)."""
    from vhdsl.diagnostics.render_sarif import render

    return render(diagnostics, sources)


RENDERERS = {
    "text": render_text,
    "concise": render_concise,
    "json": render_json,
    "github": render_github,
    "sarif": render_sarif,
}
