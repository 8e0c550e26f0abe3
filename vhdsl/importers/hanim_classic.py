"""The X3D classic encoding (``.x3dv``) and VRML97 (``.wrl``) -> the H-Anim scene model
(:mod:`.hanim_scene`), so that :mod:`.hanim` builds the skeleton and motions from one
model whatever the syntax.

A hand-written lexer and recursive-descent parser of the classic syntax (ISO/IEC
19776-2 and ISO/IEC 14772-1 share it): the header line, ``PROFILE``/``COMPONENT``/
``UNIT``/``META``, nodes with ``DEF``/``USE``, ``PROTO`` and ``EXTERNPROTO``
declarations (their interface's default values are filled into every instance; a PROTO
body is parsed and otherwise ignored: nothing in it is an instance), ``IS``, ``ROUTE``,
``IMPORT``/``EXPORT``, and Script interface declarations. Hand-written because the
syntax is small and the one thing a library would add — field types — is not needed:
a field's value is told apart by its first token (``[``, a number, a string,
``TRUE``/``FALSE``, ``NULL``, or a node), and H-Anim content only needs the values as
text, as the XML encoding gives them. A number list in ``[ ]`` (a skin's coordinates:
most of a big file) is taken in one regular-expression match, so the parser stays
linear and fast on large figures.

VRML97 H-Anim 1.1 figures use PROTOs named ``Humanoid``, ``Joint``, ``Segment``,
``Site`` and ``Displacer``; an instance of a PROTO or EXTERNPROTO of that name becomes
the X3D node (``HAnimJoint``, ...), and the 1.1 Humanoid's ``humanoidBody`` field is
X3D's ``skeleton``. Every problem is a diagnostic at its line and column (VH634-VH639).

The file is read as bytes (offsets are the byte spans of diagnostics); gzip is
undone before, by the importer registry (:func:`vhdsl.importers.read_source`).
"""

from __future__ import annotations

import re

from vhdsl.diagnostics import diagnostic
from vhdsl.importers.hanim_scene import Element, X3DError
from vhdsl.source import SourceFile, Span

_SKIP = re.compile(rb"(?:[ \t\r\n,]+|#[^\n\r]*)*")
_NUMBER = rb"[+-]?(?:0[xX][0-9a-fA-F]+|(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?)"
_TOKEN = re.compile(
    rb'(?P<string>"(?:[^"\\]|\\.)*")|(?P<number>' + _NUMBER + rb")(?![A-Za-z_])|(?P<punct>[\[\]{}.:])"
    rb"|(?P<id>[^\x00-\x20\"#',.\[\\\]{}:\x7f+\-0-9][^\x00-\x20\"#',.\[\\\]{}:\x7f]*)",
    re.S,
)
#: a whole MF value of numbers up to its ``]``: taken in one match (no comments in it)
#: (each number maximal, so that the match cannot split one number two ways and backtrack)
_NUMBERS = re.compile(rb"[ \t\r\n,]*(?:" + _NUMBER + rb"(?![A-Za-z0-9_.+\-])[ \t\r\n,]*)*\]")
_UNESCAPE = re.compile(rb"\\(.)", re.S)

ACCESS = {"field", "exposedField", "eventIn", "eventOut", "initializeOnly", "inputOutput", "inputOnly", "outputOnly"}
_WITH_VALUE = {"field", "exposedField", "initializeOnly", "inputOutput"}
#: VRML97 H-Anim 1.1 PROTO names (and X3D's own, which PROTO-based files also use)
H_ANIM_PROTOS = {
    "Humanoid": "HAnimHumanoid",
    "Joint": "HAnimJoint",
    "Segment": "HAnimSegment",
    "Site": "HAnimSite",
    "Displacer": "HAnimDisplacer",
    **{n: n for n in ("HAnimHumanoid", "HAnimJoint", "HAnimSegment", "HAnimSite", "HAnimDisplacer")},
}
#: H-Anim 1.1 field names that X3D renamed
FIELD_RENAMES = {("HAnimHumanoid", "humanoidBody"): "skeleton"}
MAX_DEPTH = 200  # nested nodes; an H-Anim figure nests about 40 deep


class _Parser:
    def __init__(self, source: SourceFile, vrml: bool):
        self.source = source
        self.data = source.data
        self.path = source.path
        self.pos = 0
        self.tok = None  # (kind, bytes, start, end) of the next token, or None at the end
        self.defs: dict[str, Element] = {}
        self.protos: dict[str, tuple[str, dict]] = {}  # name -> (tag, {field: default text})
        self.routes: list[Element] = []
        self.depth = 0
        self.vrml = vrml
        self.unit_notes: list[str] = []
        self._advance()

    # ------------------------------------------------------------------ tokens
    def _advance(self):
        self.pos = _SKIP.match(self.data, self.pos).end()
        if self.pos >= len(self.data):
            self.tok = None
            return
        m = _TOKEN.match(self.data, self.pos)
        if m is None:
            c = self.data[self.pos : self.pos + 1]
            if c == b'"':
                self.fail("VH635", "this string is not closed", self.pos, 1, help='close it with `"` (a `"` inside a string is written `\\"`)')
            shown = c.decode("latin-1")
            self.fail("VH634", f"unexpected character `{shown if shown.isprintable() else repr(shown)}`", self.pos, 1, help="the classic encoding has names, numbers, \"strings\", [ ] { } and . here")
        self.tok = (m.lastgroup, m.group(), m.start(), m.end())

    def next(self):
        tok = self.tok
        if tok is None:
            self.fail("VH634", "the file ends here, inside a node or a list", len(self.data), 0, help="close every `{` with `}` and every `[` with `]`")
        self.pos = tok[3]
        self._advance()
        return tok

    def at(self, kind: str, text: bytes | None = None) -> bool:
        return self.tok is not None and self.tok[0] == kind and (text is None or self.tok[1] == text)

    def expect(self, kind: str, text: bytes | None = None, what: str | None = None):
        if not self.at(kind, text):
            self.unexpected(what or (f"`{text.decode()}`" if text else {"id": "a name", "number": "a number", "string": "a string"}[kind]))
        return self.next()

    def unexpected(self, wanted: str):
        if self.tok is None:
            self.fail("VH634", f"the file ends where {wanted} belongs", len(self.data), 0, help="the file is cut short: close every `{` with `}` and every `[` with `]`")
        kind, text, start, end = self.tok
        shown = text[:40].decode("utf-8", errors="replace")
        self.fail("VH634", f"expected {wanted}, found `{shown}`", start, end - start, help="see the classic encoding's syntax (ISO/IEC 19776-2, VRML97): a node is `Type { field value ... }`")

    def fail(self, code: str, message: str, start: int, length: int, help: str):
        start = min(start, len(self.data))
        raise X3DError(diagnostic(code, message, Span(self.path, start, min(start + length, len(self.data))), help=help))

    def name(self, what: str = "a name") -> tuple[str, int, int]:
        kind, text, start, end = self.expect("id", what=what)
        return text.decode("utf-8", errors="replace"), start, end - start

    # ------------------------------------------------------------------ statements
    def scene(self) -> list:
        out: list[Element] = []
        while self.tok is not None:
            self.statement(out, "children")
        return out

    def statement(self, out: list, container: str):
        kind, text = self.tok[0], self.tok[1]
        if kind != "id":
            self.unexpected("a node, PROTO or ROUTE")
        if text == b"PROTO":
            self.proto()
        elif text == b"EXTERNPROTO":
            self.externproto()
        elif text == b"ROUTE":
            self.route()
        elif text in (b"PROFILE", b"COMPONENT", b"UNIT", b"META", b"IMPORT", b"EXPORT"):
            self.header_statement()
        else:
            node = self.node_statement(container)
            if node is not None:
                out.append(node)

    def header_statement(self):
        word = self.next()[1]
        if word == b"PROFILE":
            self.name("a profile name")
        elif word == b"COMPONENT":
            self.name("a component name")
            if self.at("punct", b":"):
                self.next()
                self.expect("number")
        elif word == b"UNIT":
            category, start, length = self.name("a unit category")
            self.name("a unit name")
            factor = self.expect("number")
            if float(_number(factor[1])) != 1.0:
                self.unit_notes.append(f"UNIT {category} (conversion factor {factor[1].decode()}) is not applied")
        elif word == b"META":
            self.expect("string")
            self.expect("string")
        elif word == b"IMPORT":
            self.name()
            self.expect("punct", b".")
            self.name()
            if self.at("id", b"AS"):
                self.next()
                self.name()
        else:  # EXPORT
            self.name()
            if self.at("id", b"AS"):
                self.next()
                self.name()

    def route(self):
        start = self.next()[2]
        a, _, _ = self.name("the node a ROUTE starts at")
        self.expect("punct", b".")
        af, _, _ = self.name("an output field")
        self.expect("id", b"TO", "`TO`")
        b, _, _ = self.name("the node a ROUTE goes to")
        self.expect("punct", b".")
        bf, _, _ = self.name("an input field")
        self.routes.append(Element("ROUTE", {"fromNode": a, "fromField": af, "toNode": b, "toField": bf}, start, [], 5))

    def interface(self, extern: bool) -> dict:
        """A PROTO's ``[ ... ]`` interface: {field: default value text} of its fields."""
        self.expect("punct", b"[")
        defaults: dict = {}
        while not self.at("punct", b"]"):
            access, start, length = self.name("a field declaration (field, exposedField, eventIn, ...)")
            if access not in ACCESS:
                self.fail("VH634", f"expected a field declaration, found `{access}`", start, length, help="a PROTO interface lists `field TYPE name value`, `exposedField ...`, `eventIn TYPE name`, `eventOut TYPE name`")
            self.name("a field type")
            field, _, _ = self.name("a field name")
            if access in _WITH_VALUE and not extern:
                holder = Element("#default", {}, start)
                self.value(holder, field)
                if field in holder.attrs:
                    defaults[field] = holder.attrs[field]
        self.next()
        return defaults

    def proto(self):
        self.next()
        name, _, _ = self.name("the PROTO's name")
        defaults = self.interface(extern=False)
        self.expect("punct", b"{")
        # the body is a template, not a scene: its DEFs, ROUTEs and nodes stay inside it
        saved = (self.defs, self.routes)
        self.defs, self.routes = dict(self.defs), []
        body: list = []
        while not self.at("punct", b"}"):
            if self.tok is None:
                self.unexpected("`}` (the end of the PROTO body)")
            self.statement(body, "children")
        self.next()
        self.defs, self.routes = saved
        self.protos[name] = (H_ANIM_PROTOS.get(name, name), defaults)

    def externproto(self):
        self.next()
        name, _, _ = self.name("the EXTERNPROTO's name")
        self.interface(extern=True)
        if self.at("punct", b"["):
            self.next()
            while not self.at("punct", b"]"):
                self.expect("string", what="a URL string")
            self.next()
        else:
            self.expect("string", what="the EXTERNPROTO's URL")
        self.protos.setdefault(name, (H_ANIM_PROTOS.get(name, name), {}))

    # ------------------------------------------------------------------ nodes
    def node_statement(self, container: str) -> Element | None:
        kind, text, start, end = self.tok
        if text == b"NULL":
            self.next()
            return None
        if text == b"USE":
            self.next()
            name, s, length = self.name("the name of a DEFed node")
            target = self.defs.get(name)
            if target is None:
                self.fail("VH631", f"USE `{name}` names no DEF before it in this file", s, length, help="DEF the node before it is USEd (the classic encoding reads in order)")
            return Element(target.tag, {"USE": name, "containerField": container}, start, [], 3)
        def_name = None
        if text == b"DEF":
            self.next()
            def_name, _, _ = self.name("the name to DEF")
        node = self.node(container)
        if def_name is not None:
            node.attrs["DEF"] = def_name
            self.defs[def_name] = node
        return node

    def node(self, container: str) -> Element:
        type_name, start, length = self.name("a node type")
        if type_name in ("TRUE", "FALSE", "IS", "ROUTE", "PROTO", "EXTERNPROTO", "TO"):
            self.fail("VH634", f"expected a node type, found `{type_name}`", start, length, help="a node is `Type { field value ... }`")
        tag, defaults = self.protos.get(type_name, (type_name, {}))
        if self.vrml and type_name in H_ANIM_PROTOS and type_name not in self.protos:
            tag = type_name  # an undeclared `Joint` in VRML97 is nothing H-Anim knows
        node = Element(tag, {"containerField": container}, start, [], length)
        self.expect("punct", b"{", "`{` (the node's fields)")
        self.depth += 1
        if self.depth > MAX_DEPTH:
            self.fail("VH639", f"nodes nested more than {MAX_DEPTH} deep", start, length, help="an H-Anim figure nests its joints a few dozen deep; this file is not one vhc imports")
        while not self.at("punct", b"}"):
            if self.tok is None or self.tok[0] != "id":
                self.unexpected("a field name or `}`")
            word = self.tok[1]
            if word == b"ROUTE":
                self.route()
            elif word == b"PROTO":
                self.proto()
            elif word == b"EXTERNPROTO":
                self.externproto()
            elif word.decode("utf-8", errors="replace") in ACCESS:  # a Script's own fields
                access = self.next()[1].decode()
                self.name("a field type")
                field, _, _ = self.name("a field name")
                if self.at("id", b"IS"):
                    self.next()
                    self.name()
                elif access in _WITH_VALUE:
                    self.value(Element("#script", {}, start), field)
            else:
                field, _, _ = self.name()
                field = FIELD_RENAMES.get((tag, field), field)
                if self.at("id", b"IS"):
                    self.next()
                    self.name("the interface field it IS")
                else:
                    self.value(node, field)
        self.next()
        self.depth -= 1
        for field, text in defaults.items():
            node.attrs.setdefault(FIELD_RENAMES.get((tag, field), field), text)
        return node

    def value(self, node: Element, field: str):
        """One field's value into ``node``: text in ``attrs[field]``, nodes as children."""
        if self.tok is None:
            self.unexpected(f"a value for `{field}`")
        kind, text, start, end = self.tok
        if kind == "punct" and text == b"[":
            fast = _NUMBERS.match(self.data, end)
            if fast is not None:
                node.attrs[field] = self.data[end : fast.end() - 1].decode("ascii").strip()
                self.pos = fast.end()
                self._advance()
                return
            self.next()
            parts: list[str] = []
            while not self.at("punct", b"]"):
                if self.tok is None:
                    self.unexpected("`]`")
                k, t = self.tok[0], self.tok[1]
                if k == "number":
                    parts.append(self.next()[1].decode("ascii"))
                elif k == "string":
                    parts.append(self.next()[1].decode("utf-8", errors="replace"))
                elif k == "id" and t in (b"TRUE", b"FALSE"):
                    parts.append(self.next()[1].decode().lower())
                elif k == "id":
                    child = self.node_statement(field)
                    if child is not None:
                        node.children.append(child)
                else:
                    self.unexpected("a value or `]`")
            self.next()
            if parts:
                node.attrs[field] = " ".join(parts)
            return
        if kind == "number":
            parts = [self.next()[1].decode("ascii")]
            while self.at("number"):
                parts.append(self.next()[1].decode("ascii"))
            node.attrs[field] = " ".join(parts)
        elif kind == "string":
            parts = [_string(self.next()[1])]
            if self.at("string"):  # an unbracketed MFString is one string; more is a list
                parts = ['"' + p.replace("\\", "\\\\").replace('"', '\\"') + '"' for p in parts]
                while self.at("string"):
                    parts.append(self.next()[1].decode("utf-8", errors="replace"))
            node.attrs[field] = " ".join(parts)
        elif kind == "id" and text in (b"TRUE", b"FALSE"):
            node.attrs[field] = self.next()[1].decode().lower()
        elif kind == "id":
            child = self.node_statement(field)
            if child is not None:
                node.children.append(child)
        else:
            self.unexpected(f"a value for `{field}`")


def _string(raw: bytes) -> str:
    return _UNESCAPE.sub(rb"\1", raw[1:-1]).decode("utf-8", errors="replace")


def _number(raw: bytes) -> float:
    return float(int(raw, 16)) if raw.lower().lstrip(b"+-").startswith(b"0x") else float(raw)


_HEADER = re.compile(rb"#(VRML|X3D) V(\d+(?:\.\d+)?)[^\n\r]*")


def parse_classic(source: SourceFile, suffix_vrml: bool) -> tuple[Element, str]:
    """(the scene model's root, the syntax: "VRML97" or "X3D classic")."""
    data = source.data
    header = _HEADER.match(data)
    if header is not None:
        vrml = header.group(1) == b"VRML"
        version = header.group(2).decode()
        if vrml and version != "2.0":
            raise X3DError(
                diagnostic(
                    "VH636",
                    f"VRML {version} is not a version vhc reads (VRML97 is `#VRML V2.0 utf8`)",
                    Span(source.path, 0, header.end()),
                    help="VRML 1.0 has no H-Anim; convert the file to VRML97 or X3D first (e.g. with view3dscene)",
                )
            )
    else:
        vrml, version = suffix_vrml, ("2.0" if suffix_vrml else "3.3")
    parser = _Parser(source, vrml)
    nodes = parser.scene()
    scene = Element("Scene", {}, 0, nodes + parser.routes)
    x3d = Element("X3D", {"version": version}, 0, [scene])
    root = Element("#document", {}, 0, [x3d])
    root.notes = parser.unit_notes
    return root, ("VRML97" if vrml else "X3D classic")
