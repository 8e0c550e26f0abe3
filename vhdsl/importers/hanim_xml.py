"""X3D XML (``.x3d``) -> the H-Anim scene model (:mod:`.hanim_scene`), with expat from
the standard library: every element becomes an :class:`Element` at the byte offset of
its ``<``; a file that is not well-formed XML is VH630 at the place expat stops."""

from __future__ import annotations

from xml.parsers import expat

from vhdsl.diagnostics import diagnostic
from vhdsl.importers.hanim_scene import Element, X3DError
from vhdsl.source import SourceFile, Span


def parse_xml(source: SourceFile) -> Element:
    """The element tree with byte offsets."""
    root = Element("#document", {}, 0)
    stack = [root]
    parser = expat.ParserCreate()

    def start(tag, attrs):
        e = Element(tag, attrs, parser.CurrentByteIndex)
        stack[-1].children.append(e)
        stack.append(e)

    def end(tag):
        stack.pop()

    parser.StartElementHandler = start
    parser.EndElementHandler = end
    try:
        parser.Parse(source.data, True)
    except expat.ExpatError as error:
        offset = _byte_offset(source.data, error.lineno, error.offset)
        raise X3DError(diagnostic("VH630", f"this is not well-formed XML: {expat.ErrorString(error.code)}", Span(source.path, offset, offset + 1), help="an X3D XML file must be well-formed XML; check the tag or attribute here"))
    return root


def _byte_offset(data: bytes, line: int, column: int) -> int:
    """expat's (1-based line, 0-based byte column) as a byte offset."""
    pos = 0
    for _ in range(line - 1):
        nxt = data.find(b"\n", pos)
        if nxt < 0:
            break
        pos = nxt + 1
    return min(pos + column, max(len(data) - 1, 0))
