"""AST -> canonical text, with the comments of the source put back.

The printer walks the AST of one parsed file and writes each statement in the one
layout ``vhc fmt`` allows (the rules are listed in ``docs/editors.md``). What the AST
does not keep is read from the source through the spans: the text of every number
(``0.4049`` stays ``0.4049``), the parentheses the user wrote, the line breaks
between the elements of a list, blank lines between statements, and the comments
(:mod:`.comments`).

Comments are placed by position. A comment on its own line before a statement stays
there, at the statement's indentation; a comment at the end of a line stays at the end
of the line it was on (the statement's, or one line of a DOF list, channel list or key
body); the trailing comments of one top-level declaration line up in one column. A
comment the layout has no place for (inside an expression, or between two elements on
one line) moves to its own line just before its statement. None is ever dropped:
:func:`format_module` checks that every comment was printed exactly once.

The printer never looks at the input's indentation or at the spacing inside a line.
"""

from __future__ import annotations

import bisect
import re
from dataclasses import dataclass

import numpy as np

from vhdsl.format.comments import COMMENT, SPACE, Comment, trivia
from vhdsl.format.compare import child_nodes
from vhdsl.source import SourceFile
from vhdsl.syntax import ast
from vhdsl.syntax.keys import AXIS_NAMES, UNIT_NAMES, KeyRun

INDENT = 4
"""Spaces per block level."""

COMMENT_GAP = 2
"""Least number of spaces between code and a trailing comment."""

ALIGN_LIMIT = 48
"""Lines with more characters of code than this do not push the trailing-comment
column of their declaration to the right (their comments follow at COMMENT_GAP)."""

TABLE_GAP = 3
"""Spaces between the columns of a frame table."""

_NUMBER = re.compile(rb"(\d+(\.\d*)?|\.\d+)([eE][+-]?\d+)?")
_PRECEDENCE = {"+": 1, "-": 1, "*": 2, "/": 2}


def quote(text: str) -> str:
    """``text`` as a .vh string: `"` and `\\` escaped, everything else as is."""
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


class FormatterBug(Exception):
    """The printer lost or duplicated a comment: a bug in vhc, never the input's fault."""


@dataclass
class Line:
    """One output line: ``code`` at ``indent`` spaces, then ``trailing`` comment text.

    ``comment`` marks a line that is a comment of its own (never aligned); ``blank`` an
    empty line. ``group`` numbers the top-level declaration the line belongs to: the
    trailing comments of one group share a column. ``keys``: (run, a, b) when the
    line is keys ``a`` to ``b`` of a KeyRun as one-line table rows (``code`` then holds
    them all, indented, one per line, at indent 0), printed from the columns; it never
    takes a trailing comment.
    """

    indent: int
    code: str
    trailing: str | None = None
    group: int = 0
    comment: bool = False
    blank: bool = False
    keys: tuple | None = None

    def attach(self, text: str) -> None:
        """Add a comment at the end of this line (after any already there)."""
        if self.comment:
            self.code += " " + text
        else:
            self.trailing = text if self.trailing is None else self.trailing + " " + text


_MOTION_WIDTH = 96  # a longer `from` sequence gets one clip per line


def format_module(source: SourceFile, module: ast.Module, tables: list | None = None) -> str:
    """The canonical text of ``module``, parsed from ``source``.

    ``tables``, when given, receives one (run, a, b, start, end) per block of key
    table rows printed from a run's columns: keys ``a`` to ``b`` of KeyRun ``run`` are
    the text's characters ``start:end`` (from the first row's ``key`` to the last
    row's ``}``), for the meaning check (:mod:`.key_check`)."""
    printer = _Printer(source)
    printer.block(module.items, 0, len(source.data), 0, "module")
    lost = [c for c, done in zip(printer.comments, printer.claimed) if not done]
    if lost:
        raise FormatterBug(f"comment at byte {lost[0].start} was not placed: {lost[0].text[:40]!r}")
    return render(_set_off_header(printer.lines), tables)


def expression_text(source: SourceFile, expr) -> str:
    """One expression of ``source`` as vhc fmt prints it (numbers as written)."""
    return _Printer(source).expr(expr)


def expression_printer(source: SourceFile):
    """:func:`expression_text` for many expressions of one ``source``: one printer,
    so printing every key time of a file costs time linear in the file."""
    return _Printer(source).expr


def _set_off_header(lines: list[Line]) -> list[Line]:
    """The comment lines that open a file are its header: unless the user separated
    them already, a blank line sets them off from the first declaration. (Done on the
    finished lines so that a comment moved up out of the first statement counts too.)"""
    count = 0
    while count < len(lines) and lines[count].comment:
        count += 1
    if 0 < count < len(lines) and not lines[count].blank:
        return lines[:count] + [Line(0, "", blank=True)] + lines[count:]
    return lines


def render(lines: list[Line], tables: list | None = None) -> str:
    """Join the lines, putting each group's trailing comments in one column;
    ``tables`` (see :func:`format_module`) receives where each line of key rows went."""
    columns: dict[int, int] = {}
    for line in lines:
        if line.trailing is not None and not line.comment:
            width = line.indent + len(line.code)
            if width <= ALIGN_LIMIT:
                columns[line.group] = max(columns.get(line.group, 0), width + COMMENT_GAP)
    # Lines too wide for their group's column align with the wide lines right next to
    # them (a run of one-line keys with comments, say), at their own widest + gap.
    wide_column: dict[int, int] = {}
    run: list[int] = []
    for index, line in enumerate(lines + [Line(0, "")]):
        is_wide = line.trailing is not None and not line.comment and line.indent + len(line.code) > ALIGN_LIMIT
        if is_wide:
            run.append(index)
            continue
        if run:
            column = max(lines[i].indent + len(lines[i].code) for i in run) + COMMENT_GAP
            wide_column.update({i: column for i in run})
            run = []
    out = []
    offset = 0  # where the next line starts in the text
    for index, line in enumerate(lines):
        if line.blank:
            out.append("")
            offset += 1
            continue
        text = " " * line.indent + line.code
        if line.trailing is not None:
            column = wide_column.get(index, columns.get(line.group, len(text) + COMMENT_GAP))
            text = text + " " * max(COMMENT_GAP, column - len(text)) + line.trailing
        if line.keys is not None and tables is not None:
            first = 0
            while text[first] == " ":  # the rows' indentation
                first += 1
            tables.append((*line.keys, offset + first, offset + len(text)))
        offset += len(text) + 1
        out.append(text)
    return "\n".join(out) + "\n" if out else ""


def _added_blank(kind: str, items, index: int) -> str | None:
    """The blank line the layout puts before ``items[index]`` (and its leading
    comments) when the user wrote none there: "before", or None.

    - top-level declarations are separated (consecutive `use` lines are not);
    - in a skeleton, every joint and mirror after the first statement;
    - in a motion, the first key after the settings (duration, loop, ...), and the
      first constraint after the keys or the `from`.
    """
    item = items[index]
    if index == 0:
        return None
    if kind == "module":
        return None if isinstance(item, ast.UseDecl) and isinstance(items[index - 1], ast.UseDecl) else "before"
    if kind == "skeleton" and isinstance(item, (ast.JointDecl, ast.MirrorDecl)):
        return "before"
    if kind == "motion" and isinstance(item, _KEYS) and not isinstance(items[index - 1], _KEYS):
        return "before"
    if kind == "motion" and isinstance(item, _CONSTRAINTS) and not isinstance(items[index - 1], _CONSTRAINTS):
        return "before"
    return None


_CONSTRAINTS = (ast.PlantDecl, ast.PinDecl, ast.ReachDecl, ast.FloorDecl)
_KEYS = (ast.KeyDecl, KeyRun)
#: Statements whose grammar ends with their own ``}``: their span ends there (the
#: printer's :meth:`_Printer.compound` and keys rely on it too).
_BRACED = (ast.KeyDecl, ast.JointDecl, ast.SegmentDecl, ast.SkeletonDecl, ast.MotionDecl)
_BRACED_TYPES = frozenset(_BRACED)
_EXPRESSIONS = frozenset({ast.Quantity, ast.NameRef, ast.BinOp, ast.Neg})


_LONE_CR = re.compile(rb"\r(?!\n)")


class _Printer:
    """Prints statements into ``lines``, claiming each comment as it places it."""

    def __init__(self, source: SourceFile):
        # A CR alone is a line break like LF and CRLF (as for positions and frame rows);
        # the printer reads breaks as LF, so it sees each lone CR as one. Same length:
        # every span and comment offset still points at the same byte.
        self.data = _LONE_CR.sub(b"\n", source.data) if b"\r" in source.data else source.data
        found = trivia(source)  # scanned once per file, shared with its other readers
        self.comments, self.mask = found.comments, found.mask
        self.starts = [c.start for c in self.comments]
        self.claimed = [False] * len(self.comments)
        self.lines: list[Line] = []
        self.group = 0
        self._ends: dict[int, int] = {}
        self._extents: dict[int, tuple[int, int, int]] = {}
        self._key_texts: dict[int, str] = {}

    # ------------------------------------------------------------------ source helpers
    def next_code(self, pos: int) -> int | None:
        """The first code byte at or after ``pos``."""
        mask, n = self.mask, len(self.mask)
        while pos < n and mask[pos]:
            pos += 1
        return pos if pos < n else None

    def prev_code(self, pos: int) -> int | None:
        """The last code byte before ``pos``."""
        mask = self.mask
        pos -= 1
        while pos >= 0 and mask[pos]:
            pos -= 1
        return pos if pos >= 0 else None

    def find_code(self, byte: bytes, pos: int) -> int:
        """The first code byte equal to ``byte`` at or after ``pos``."""
        while True:
            pos = self.data.index(byte, pos)
            if self.mask[pos] == 0:
                return pos
            pos += 1

    def line_break(self, start: int, end: int) -> bool:
        """Whether the code between ``start`` and ``end`` has a line break (a break
        inside a block comment does not count)."""
        data, mask = self.data, self.mask
        pos = data.find(b"\n", start, end)
        while pos >= 0:
            if mask[pos] == SPACE:
                return True
            pos = data.find(b"\n", pos + 1, end)
        return False

    def blank_between(self, start: int, end: int) -> bool:
        """Whether the white space between ``start`` and ``end`` holds an empty line."""
        return self.data.count(b"\n", start, end) >= 2

    def open_comments(self, start: int, end: int) -> list[int]:
        """Indices of the comments not yet placed that start in ``[start, end)``."""
        starts = self.starts
        if not starts:  # asked once per statement and gap: most files have few comments
            return []
        first = bisect.bisect_left(starts, start)
        last = bisect.bisect_left(starts, end, first)
        if first == last:
            return []
        claimed = self.claimed
        return [i for i in range(first, last) if not claimed[i]]

    def take(self, index: int) -> Comment:
        if self.claimed[index]:
            raise FormatterBug(f"comment at byte {self.comments[index].start} placed twice")
        self.claimed[index] = True
        return self.comments[index]

    # ------------------------------------------------------------------ extents
    def extent(self, expr) -> tuple[int, int, int]:
        """(start, end, parentheses) of an expression, counting the parentheses the
        user wrote around it (the AST drops them, and a node's span may stop short of
        a closing one)."""
        key = id(expr)
        found = self._extents.get(key)
        if found is not None:
            return found
        kind = type(expr)  # every node class derives from Node directly: no subclasses
        if kind is ast.BinOp:
            start, end = self.extent(expr.left)[0], self.extent(expr.right)[1]
        elif kind is ast.Neg:
            start, end = expr.span.start, self.extent(expr.operand)[1]
        else:
            start, end = expr.span.start, expr.span.end
        parens = 0
        data, mask, n = self.data, self.mask, len(self.mask)
        while True:  # prev_code(start) is "(" and next_code(end) is ")": one more pair
            before = start - 1
            while before >= 0 and mask[before]:
                before -= 1
            if before < 0 or data[before] != 0x28:
                break
            after = end
            while after < n and mask[after]:
                after += 1
            if after >= n or data[after] != 0x29:
                break
            start, end, parens = before, after + 1, parens + 1
        found = self._extents[key] = (start, end, parens)
        return found

    def end_of(self, node) -> int:
        """The byte after the last character of ``node``, closing parentheses included."""
        key = id(node)
        end = self._ends.get(key)
        if end is not None:
            return end
        kind = type(node)
        if kind in _EXPRESSIONS:
            end = self.extent(node)[1]
        elif kind in _BRACED_TYPES or kind is KeyRun:
            end = node.span.end  # its own closing `}` ends it: nothing inside reaches past
        else:
            start, end = node.span.start, node.span.end
            data = self.data
            if data.find(b'"', start, end) < 0 and bisect.bisect_left(self.starts, start) == bisect.bisect_left(self.starts, end):
                # No string or comment inside, so every parenthesis in the span is code:
                # the statement's text balances them, and the ones its span leaves open
                # close right after it (around a trailing expression).
                for _ in range(data.count(b"(", start, end) - data.count(b")", start, end)):
                    end = self.find_code(b")", end) + 1
            else:
                for item in child_nodes(node):
                    end = max(end, self.end_of(item))
        self._ends[key] = end
        return end

    # ------------------------------------------------------------------ output
    def emit(self, line: Line) -> Line:
        line.group = self.group
        self.lines.append(line)
        return line

    def blank(self) -> None:
        if self.lines and not self.lines[-1].blank:
            self.lines.append(Line(0, "", blank=True))

    def hoist(self, start: int, end: int, indent: int) -> None:
        """Put the comments left in ``[start, end)`` on their own lines, here: the
        layout had no place for them inside the statement."""
        for index in self.open_comments(start, end):
            self.emit(Line(indent, self.take(index).text, comment=True))

    def emit_all(self, lines: list[Line]) -> Line:
        for line in lines:
            self.emit(line)
        return lines[-1]

    # ------------------------------------------------------------------ blocks
    def block(self, items, start: int, end: int, indent: int, kind: str = "") -> None:
        """Print the statements ``items`` found in ``[start, end)`` at ``indent``,
        with the comments and blank lines between them. ``kind`` ("module",
        "skeleton", "motion" or "") selects the blank lines the layout adds."""
        state = {"end": start, "line": None, "any": False}

        def gap(upto: int, wanted: str | None) -> str | None:
            """Place the comments before ``upto``; return the blank line still owed."""
            indices = self.open_comments(state["end"], upto)
            if not indices:  # the usual case, the same as below with no comment
                return None if wanted is None or self.blank_between(state["end"], upto) else wanted
            edges = [state["end"]] + [p for i in indices for p in (self.comments[i].start, self.comments[i].end)] + [upto]
            if any(self.blank_between(a, b) for a, b in zip(edges[::2], edges[1::2])):
                wanted = None  # the user's blank lines are kept, and none is added
            for index in indices:
                comment = self.take(index)
                line = state["line"]
                if line is not None and not self.line_break(state["end"], comment.start):
                    line.attach(comment.text)
                else:
                    if state["any"] and (wanted == "before" or self.blank_between(state["end"], comment.start)):
                        self.blank()
                    if wanted == "before":
                        wanted = None
                    state["line"] = self.emit(Line(indent, comment.text, comment=True))
                    state["any"] = True
                state["end"] = comment.end
            return wanted

        if any(isinstance(item, ast.KeyDecl) for item in items):
            self.plan_key_tables(items)
        for index, item in enumerate(items):
            owed = gap(item.span.start, _added_blank(kind, items, index))
            if state["any"] and (owed or self.blank_between(state["end"], item.span.start)):
                self.blank()
            if kind == "module":
                self.group += 1
            state["line"] = self.statement(item, indent)
            state["any"] = True
            state["end"] = self.end_of(item)
        gap(end, None)

    def compound(self, node, header: list[Line], open_brace: int, items, indent: int, kind: str = "") -> Line:
        """A statement with a ``{ ... }`` body: ``header`` lines, then the body."""
        close = node.span.end - 1
        self.hoist(node.span.start, open_brace, indent)
        last = self.emit_all(header)
        after = open_brace + 1
        for index in self.open_comments(after, items[0].span.start if items else close):
            if self.line_break(after, self.comments[index].start):
                break
            comment = self.take(index)
            last.attach(comment.text)
            after = comment.end
        if not items and not self.open_comments(after, close):
            last.code += "}"
            return last
        self.block(items, after, close, indent + INDENT, kind)
        return self.emit(Line(indent, "}"))

    # ------------------------------------------------------------------ lists
    def list_lines(self, elements, texts, first_indent: int, cont_indent: int, prefix: str, sep: str, line_end: str, suffix: str) -> list[Line]:
        """Elements of a list, with a line break wherever the source has one between two
        elements. A comment after an element at the end of its line stays there; a
        comment on a line of its own between elements stays on its own line."""
        lines: list[Line] = []
        current = [texts[0]]
        for i in range(len(elements) - 1):
            start, end = self.end_of(elements[i]), elements[i + 1].span.start
            if not self.line_break(start, end):
                current.append(texts[i + 1])
                continue
            line = Line(cont_indent if lines else first_indent, (prefix if not lines else "") + sep.join(current) + line_end)
            lines.append(line)
            self.gap_comments(start, end, line, cont_indent, lines)
            current = [texts[i + 1]]
        lines.append(Line(cont_indent if lines else first_indent, (prefix if not lines else "") + sep.join(current) + suffix))
        return lines

    def gap_comments(self, start: int, end: int, line: Line | None, indent: int, lines: list[Line]) -> None:
        """Place the comments of a gap that ends a line: those before the first line
        break trail ``line``; the others become comment lines at ``indent`` (one per
        source line), appended to ``lines``."""
        target, position = line, start
        for index in self.open_comments(start, end):
            comment = self.comments[index]
            if target is None or self.line_break(position, comment.start):
                target = Line(indent, comment.text, comment=True)
                lines.append(target)
            else:
                target.attach(comment.text)
            self.take(index)
            position = comment.end

    # ------------------------------------------------------------------ statements
    def statement(self, node, indent: int) -> Line:
        method = getattr(self, "print_" + type(node).__name__)
        return method(node, indent)

    def simple(self, node, indent: int, code: str) -> Line:
        self.hoist(node.span.start, self.end_of(node), indent)
        return self.emit(Line(indent, code))

    def listed(self, node, indent: int, lines: list[Line]) -> Line:
        self.hoist(node.span.start, self.end_of(node), indent)
        return self.emit_all(lines)

    def print_UseDecl(self, node: ast.UseDecl, indent: int) -> Line:
        target = node.target.value if node.kind == "module" else self.text(node.target.span)
        return self.simple(node, indent, f"use {target}")

    def print_TableDecl(self, node, indent):
        return self.simple(node, indent, f"table {node.name.value}")

    def print_ProfileDecl(self, node, indent):
        return self.simple(node, indent, f"profile {node.name.value}")

    def print_MirrorDecl(self, node, indent):
        return self.simple(node, indent, f"mirror {node.joint.value}")

    def print_SkeletonDecl(self, node: ast.SkeletonDecl, indent: int) -> Line:
        open_brace = self.find_code(b"{", self.end_of(node.params[-1]) if node.params else node.name.span.end)
        if node.params:
            texts = [f"{p.name.value} = {self.expr(p.default)}" for p in node.params]
            prefix = f"skeleton {node.name.value}("
            header = self.list_lines(node.params, texts, indent, indent + len(prefix), prefix, ", ", ",", ") {")
        else:
            header = [Line(indent, f"skeleton {node.name.value} {{")]
        return self.compound(node, header, open_brace, node.items, indent, "skeleton")

    def print_JointDecl(self, node: ast.JointDecl, indent: int) -> Line:
        parent = f"of {node.parent.value}" if node.parent is not None else "root"
        open_brace = self.find_code(b"{", (node.parent or node.name).span.end)
        return self.compound(node, [Line(indent, f"joint {node.name.value} {parent} {{")], open_brace, node.items, indent)

    def print_SegmentDecl(self, node: ast.SegmentDecl, indent: int) -> Line:
        open_brace = self.find_code(b"{", node.name.span.end)
        return self.compound(node, [Line(indent, f"segment {node.name.value} {{")], open_brace, node.items, indent)

    def print_MotionDecl(self, node: ast.MotionDecl, indent: int) -> Line:
        open_brace = self.find_code(b"{", node.skeleton.span.end)
        header = Line(indent, f"motion {node.name.value} of {node.skeleton.value} {{")
        items = ast.motion_items(node)
        if any(type(item) is KeyRun for item in items) and not self.runs_print_alone(items):
            items = node.items  # every key as a node, laid out by the general code
        return self.compound(node, [header], open_brace, items, indent, "motion")

    def print_AtDecl(self, node, indent):
        return self.simple(node, indent, f"at {self.target(node.target)}")

    def print_DhDecl(self, node: ast.DhDecl, indent: int) -> Line:
        texts = [f"{p.name} {self.expr(p.value)}" for p in node.params]
        return self.listed(node, indent, self.list_lines(node.params, texts, indent, indent + 3, "dh ", ", ", ",", ""))

    def print_OrientDecl(self, node, indent):
        return self.simple(node, indent, f"orient {self.vector(node.axis)} {self.expr(node.angle)}")

    def print_DofDecl(self, node: ast.DofDecl, indent: int) -> Line:
        texts = [d.axis + (f" [{self.expr(d.limits.lo)}, {self.expr(d.limits.hi)}]" if d.limits else "") for d in node.dofs]
        return self.listed(node, indent, self.list_lines(node.dofs, texts, indent, indent + 4, "dof ", ", ", ",", ""))

    def print_LengthDecl(self, node, indent):
        return self.simple(node, indent, f"length {self.expr(node.value)}")

    def print_DirectionDecl(self, node, indent):
        return self.simple(node, indent, f"direction {self.vector(node.value)}")

    def print_MassDecl(self, node, indent):
        return self.simple(node, indent, f"mass {self.expr(node.value)}")

    def print_ComDecl(self, node, indent):
        return self.simple(node, indent, f"com {self.expr(node.value)}")

    def print_GyrationDecl(self, node: ast.GyrationDecl, indent: int) -> Line:
        code = f"gyration {self.expr(node.value)}"
        after = self.next_code(self.end_of(node.value))
        # `about com` is the default; print it only where the user wrote it.
        if node.about != "com" or (after is not None and self.data.startswith(b"about", after)):
            code += f" about {node.about}"
        return self.simple(node, indent, code)

    def print_SiteDecl(self, node, indent):
        original = f" original {quote(node.original.name)}" if node.original is not None else ""
        return self.simple(node, indent, f"site {node.name.value} at {self.target(node.target)}{original}")

    def print_OriginalDecl(self, node, indent):
        return self.simple(node, indent, f"original {quote(node.name)}")

    def print_FromDecl(self, node: ast.FromDecl, indent: int) -> Line:
        flat = f"from {self.motion_expr(node.source)}"
        if len(flat) + indent <= _MOTION_WIDTH or not isinstance(node.source, ast.SequenceExpr):
            return self.simple(node, indent, flat)
        # A long sequence: one clip per line, each `then` under the first.
        parts = []
        seq = node.source
        while isinstance(seq, ast.SequenceExpr):
            parts.append("then " + self.motion_expr(seq.second, 1) + self.seam(seq))
            seq = seq.first
        lines = [Line(indent, "from " + self.motion_expr(seq, 0))] + [Line(indent + 4, p) for p in reversed(parts)]
        return self.listed(node, indent, lines)

    # -- motion expressions: `then` (0) < prefixes (1) < postfix warps (2) < atoms (3)
    def seam(self, node: ast.SequenceExpr) -> str:
        text = f" crossfade {self.expr(node.crossfade.value)}" if node.crossfade is not None else ""
        return text + (f" carry {node.carry.mode}" if node.carry is not None else "")

    def motion_expr(self, node, level: int = 0) -> str:
        """A motion expression, parenthesised where its context binds tighter."""
        if isinstance(node, ast.SequenceExpr):
            second = self.motion_expr(node.second, 1)
            if isinstance(node.second, ast.RepeatExpr) and node.second.carry is not None:
                second = f"({second})"  # its `carry` would otherwise be read as the repeat's
            text, own = f"{self.motion_expr(node.first, 0)} then {second}{self.seam(node)}", 0
        elif isinstance(node, (ast.MirrorExpr, ast.ReverseExpr)):
            word = "mirror" if isinstance(node, ast.MirrorExpr) else "reverse"
            text, own = f"{word} {self.motion_expr(node.motion, 1)}", 1
        elif isinstance(node, ast.SpeedExpr):
            text, own = f"{self.motion_expr(node.motion, 2)} speed {self.expr(node.factor)}", 2
        elif isinstance(node, ast.TrimExpr):
            text, own = f"{self.motion_expr(node.motion, 2)} trim {self.expr(node.start)} to {self.expr(node.end)}", 2
        elif isinstance(node, ast.OffsetExpr):
            text, own = f"{self.motion_expr(node.motion, 2)} offset {self.expr(node.shift)}", 2
        elif isinstance(node, ast.RepeatExpr):
            text = f"{self.motion_expr(node.motion, 2)} repeat {self.expr(node.count)}"
            text += f" stride {self.vector(node.stride.value)}" if node.stride is not None else ""
            text += f" carry {node.carry.mode}" if node.carry is not None else ""
            own = 2
        elif isinstance(node, ast.BlendExpr):
            text, own = "blend(" + ", ".join(self.blend_item(i) for i in node.items) + ")", 3
        elif isinstance(node, ast.LayerExpr):
            text = f"layer({self.motion_expr(node.base)}, {self.motion_expr(node.additive)}"
            text += f" weight {self.expr(node.weight.value)}" if node.weight is not None else ""
            text += f" relative {node.relative.to}" if node.relative is not None else ""
            text, own = text + ")", 3
        elif isinstance(node, ast.MaskExpr):
            parts = [f"{self.motion_expr(p.motion)} on {p.joint.value}" for p in node.parts]
            text, own = f"mask({', '.join([self.motion_expr(node.base)] + parts)})", 3
        elif isinstance(node, ast.RetargetExpr):
            pairs = [f"{p.target.value} = {p.source.value}" for p in node.pairs]
            text, own = f"retarget({', '.join([self.motion_expr(node.motion)] + pairs)})", 3
        else:
            text, own = node.name.value, 3
        return f"({text})" if own < level else text

    def blend_item(self, item: ast.BlendItem) -> str:
        text = self.motion_expr(item.motion)
        if item.keys is not None:
            text += " { " + ", ".join(f"{self.expr(k.time)} = {self.expr(k.weight)}" for k in item.keys) + " }"
        elif item.weight is not None:
            text += f" {self.expr(item.weight)}"
        return text

    def print_DurationDecl(self, node, indent):
        return self.simple(node, indent, f"duration {self.expr(node.value)}")

    def print_LoopDecl(self, node, indent):
        return self.simple(node, indent, node.mode)

    def print_InterpolateDecl(self, node, indent):
        return self.simple(node, indent, f"interpolate {node.kind}")

    def print_RateDecl(self, node, indent):
        return self.simple(node, indent, f"rate {self.expr(node.value)}")

    def print_ChannelsDecl(self, node: ast.ChannelsDecl, indent: int) -> Line:
        texts = [f"{self.dof_ref(c.target)} {c.unit}" for c in node.channels]
        return self.listed(node, indent, self.list_lines(node.channels, texts, indent, indent + 9, "channels ", ", ", ",", ""))

    def print_FramesDecl(self, node: ast.FramesDecl, indent: int) -> Line:
        start = self.next_code(node.span.start + len("frames"))
        end = self.data.index(b"|}", start) + 2
        rows = [line.split() for line in self.data[start + 2 : end - 2].decode("ascii", errors="replace").split("\n")]
        rows = [row for row in rows if row]
        self.hoist(node.span.start, self.end_of(node), indent)
        if not rows:
            return self.emit(Line(indent, "frames {| |}"))
        width = max(len(cell) for row in rows for cell in row)
        self.emit(Line(indent, "frames {|"))
        for row in rows:
            self.emit(Line(indent + INDENT, (" " * TABLE_GAP).join(cell.rjust(width) for cell in row)))
        return self.emit(Line(indent, "|}"))

    # ------------------------------------------------------------------ constraints
    def print_PlantDecl(self, node: ast.PlantDecl, indent: int) -> Line:
        return self.simple(node, indent, f"plant {node.target.value} {self.interval(node.interval)}{self.options(node.options)}")

    def print_PinDecl(self, node: ast.PinDecl, indent: int) -> Line:
        code = f"pin {node.target.value} at {self.point(node.point)} {self.interval(node.interval)}{self.options(node.options)}"
        return self.simple(node, indent, code)

    def print_ReachDecl(self, node: ast.ReachDecl, indent: int) -> Line:
        when = f"at {self.expr(node.when.time)}" if isinstance(node.when, ast.AtTime) else self.interval(node.when)
        code = f"reach {node.target.value} to {self.point(node.point)} {when}"
        if node.orientation is not None:
            code += f" orient {self.vector(node.orientation.axis)} {self.expr(node.orientation.angle)}"
        return self.simple(node, indent, code + self.options(node.options))

    def print_FloorDecl(self, node: ast.FloorDecl, indent: int) -> Line:
        code = "floor " + ", ".join(t.value for t in node.targets)
        if node.interval is not None:
            code += " " + self.interval(node.interval)
        return self.simple(node, indent, code + self.options(node.options))

    def interval(self, node: ast.Interval) -> str:
        return f"from {self.expr(node.start)} to {self.expr(node.end)}"

    def point(self, node) -> str:
        if isinstance(node, ast.Vector):
            return self.vector(node)
        return node.anchor.value + (f" + {self.vector(node.offset)}" if node.offset is not None else "")

    def options(self, options) -> str:
        out = []
        for option in options:
            if isinstance(option, ast.WeightOption):
                out.append(f"weight {self.expr(option.value)}")
            elif option.kind == "root":
                out.append("moving root translation")
            elif option.kind == "chain":
                out.append(f"moving chain {option.start.value} to {option.end.value}")
            else:
                out.append("moving body" + ("" if option.root_translation else " except root translation"))
        return "".join(" " + o for o in out)

    # ------------------------------------------------------------------ keys
    def runs_print_alone(self, items) -> bool:
        """Whether every run of simple keys among a motion's ``items`` can be printed
        from its columns by :meth:`print_KeyRun`: no comment inside a key (between
        keys they may be), every key with at least one assignment, and no key beside
        the run (whose table would take the run's rows in)."""
        for index, item in enumerate(items):
            if type(item) is not KeyRun:
                continue
            if any(isinstance(other, ast.KeyDecl) for other in items[max(index - 1, 0) : index] + items[index + 1 : index + 2]):
                return False
            start, end = item.base, item.base + len(item.text)
            if (np.diff(item.first) == 0).any():
                return False
            found = np.array([self.comments[i].start for i in self.open_comments(start, end)], dtype=np.int64)
            inside = np.searchsorted(item.starts, found, side="right") - 1
            if (found < item.ends[inside]).any():  # a comment inside a key
                return False
        return True

    def breaks(self, start: int, end: int) -> np.ndarray:
        """The offsets of the line breaks in ``[start, end)``."""
        return np.flatnonzero(np.frombuffer(self.data, dtype=np.uint8, count=end - start, offset=start) == 10) + start

    def print_KeyRun(self, run: KeyRun, indent: int) -> Line:
        """A run of keys (:meth:`runs_print_alone`) from its columns, as
        :meth:`plan_key_tables`, :meth:`print_KeyDecl` and :meth:`block` lay out
        their nodes: a table per block of one-line keys on consecutive lines, a key
        written over several lines on as many (its assignments broken where the
        source breaks them), the comments between keys and the user's blank lines
        kept. The one-line rows come from :func:`.key_rows.key_rows` (one numpy pass);
        the rows with nothing after them on their line but the next row are emitted
        together as one :class:`Line` holding them all (``keys`` says which)."""
        from vhdsl.format.key_rows import key_rows

        text, base = run.text, run.base
        breaks = self.breaks(base, base + len(text))
        gaps = np.searchsorted(breaks, run.starts[1:]) - np.searchsorted(breaks, run.ends[:-1])
        # Per key only numpy arrays here (no Python list of a million ints); Python
        # steps are per table and per key with a comment after it.
        ends, starts = run.ends, run.starts
        # The comments between keys (none is inside one: runs_print_alone), by gap; a
        # table ends where joins_table ends one: at a blank line, or at a comment
        # after a line break (a comment on its own line).
        blank = gaps >= 2
        # A key over several lines is printed on its own, as print_KeyDecl does.
        inside = np.searchsorted(run.starts, breaks, side="right") - 1
        multi = np.zeros(len(run), dtype=bool)
        multi[inside[breaks < run.ends[inside]]] = True
        split = blank | multi[:-1] | multi[1:]
        comments: dict[int, list[int]] = {}
        for index in self.open_comments(base, base + len(text)):
            g = int(np.searchsorted(starts, self.comments[index].start, side="right")) - 1
            comments.setdefault(g, []).append(index)
        for g, indices in comments.items():
            position = int(ends[g])
            for index in indices:
                if self.line_break(position, self.comments[index].start):
                    split[g] = True
                    break
                position = self.comments[index].end
        table = np.concatenate([[0], np.cumsum(split)])
        rows, row_at = key_rows(run, self.data, table, indent)
        rows = rows.decode("ascii")
        tables = [0, *(np.flatnonzero(split) + 1).tolist(), len(run)]
        alone = sorted(set(comments) | {len(run) - 1})  # rows that get a Line of their own
        line = None
        if multi.any():
            broken = np.append(np.searchsorted(breaks, run.spans[1:, 0]) > np.searchsorted(breaks, run.spans[:-1, 1]), False).tolist()
        for top, bottom in zip(tables[:-1], tables[1:]):
            if multi[top]:
                line = self.key_lines(self.key_time(run, top), self.key_cells(run, top), broken, int(run.first[top]), int(run.first[top + 1]), indent)
                if top in comments:
                    self.between_keys(line, int(ends[top]), int(starts[top + 1]), comments[top], indent)
                elif top + 1 < len(run) and blank[top]:
                    self.blank()
                continue
            k = top
            for special in alone[bisect.bisect_left(alone, top) : bisect.bisect_left(alone, bottom)]:
                if k < special:  # rows k .. special - 1 together, as one Line
                    self.emit(Line(0, rows[int(row_at[k]) : int(row_at[special]) - 1], keys=(run, k, special - 1)))
                line = self.emit(Line(indent, rows[int(row_at[special]) + indent : int(row_at[special + 1]) - 1]))
                if special in comments:
                    self.between_keys(line, int(ends[special]), int(starts[special + 1]), comments[special], indent)
                k = special + 1
            if k < bottom:
                line = self.emit(Line(0, rows[int(row_at[k]) : int(row_at[bottom]) - 1], keys=(run, k, bottom - 1)))
            if bottom - 1 not in comments and bottom < len(run) and blank[bottom - 1]:
                self.blank()
        return line

    def key_time(self, run: KeyRun, k: int) -> str:
        """Key ``k``'s time as printed: its number as written, and its unit."""
        t0, t1, u = int(run.time_spans[k, 0]), int(run.time_numbers[k]), int(run.time_units[k])
        return run.text[t0 - run.base : t1 - run.base] + ("" if u < 0 else " " + UNIT_NAMES[u])

    def key_cells(self, run: KeyRun, k: int) -> dict:
        """Key ``k``'s assignments as printed (``name.axis = -number unit``), by their
        index among the run's assignments."""
        out = {}
        for i in range(int(run.first[k]), int(run.first[k + 1])):
            n0, n1, u = int(run.numbers[i, 0]) - run.base, int(run.numbers[i, 1]) - run.base, int(run.units[i])
            sign = "-" if np.signbit(run.values[i]) else ""
            unit = "" if u < 0 else " " + UNIT_NAMES[u]
            out[i] = f"{run.names[run.joints[i]]}.{AXIS_NAMES[run.axes[i]]} = {sign}{run.text[n0:n1]}{unit}"
        return out

    def key_lines(self, time: str, cells: dict[int, str], broken: list[bool], a0: int, a1: int, indent: int) -> Line:
        """A key written over several lines, from its assignments' texts ``cells[a0:a1]``
        (``broken[i]``: the source breaks the line after assignment ``i``), as
        :meth:`print_KeyDecl` prints it: `key T {`, the assignments on the lines the
        source gives them, `;` between them, then `}`."""
        self.emit(Line(indent, f"key {time} {{"))
        current = []
        for i in range(a0, a1):
            current.append(cells[i])
            if i == a1 - 1 or broken[i]:
                self.emit(Line(indent + INDENT, "; ".join(current) + (";" if i < a1 - 1 else "")))
                current = []
        return self.emit(Line(indent, "}"))

    def between_keys(self, line: Line, end: int, start: int, indices, indent: int) -> None:
        """The gap between two keys of a run, from the end ``end`` of the one printed
        as ``line`` to the start ``start`` of the next, as :meth:`block` places it: a
        comment on the key's line trails it, one on a line of its own keeps its line
        (after a blank line where the user left one), and a blank line before the next
        key where there is one."""
        for index in indices:
            comment = self.take(index)
            if not self.line_break(end, comment.start):
                line.attach(comment.text)
            else:
                if self.blank_between(end, comment.start):
                    self.blank()
                line = self.emit(Line(indent, comment.text, comment=True))
            end = comment.end
        if self.blank_between(end, start):
            self.blank()

    def key_is_one_line(self, node: ast.KeyDecl) -> bool:
        open_brace = self.find_code(b"{", self.end_of(node.time))
        return bool(node.assignments) and not self.line_break(open_brace, node.span.end)

    def plan_key_tables(self, items) -> None:
        """Runs of one-line keys on consecutive lines form a table: the `{` and every
        assignment but the last line up in columns."""
        runs: list[list[ast.KeyDecl]] = []
        previous = None
        for item in items:
            if not isinstance(item, ast.KeyDecl) or not self.key_is_one_line(item):
                previous = None
                continue
            if previous is not None and self.joins_table(previous, item):
                runs[-1].append(item)
            else:
                runs.append([item])
            previous = item
        for run in runs:
            times = [self.expr(key.time) for key in run]
            cells = [[self.assignment(a) + (";" if i < len(key.assignments) - 1 else "") for i, a in enumerate(key.assignments)] for key in run]
            widths: dict[int, int] = {}
            for row in cells:
                for i, cell in enumerate(row[:-1]):
                    widths[i] = max(widths.get(i, 0), len(cell))
            time_width = max(len(t) for t in times)
            for key, time, row in zip(run, times, cells):
                body = " ".join(cell.ljust(widths[i]) if i < len(row) - 1 else cell for i, cell in enumerate(row))
                self._key_texts[id(key)] = f"key {time.ljust(time_width)} {{ {body} }}"

    def joins_table(self, previous: ast.KeyDecl, key: ast.KeyDecl) -> bool:
        """Whether ``key`` continues the table of the one-line key before it: the next
        line, no comment line between, and no comment inside that would move out."""
        start, end = self.end_of(previous), key.span.start
        if self.blank_between(start, end) or self.open_comments(key.span.start, key.span.end):
            return False
        position = start
        for index in self.open_comments(start, end):
            if self.line_break(position, self.comments[index].start):
                return False
            position = self.comments[index].end
        return True

    def print_KeyDecl(self, node: ast.KeyDecl, indent: int) -> Line:
        if id(node) in self._key_texts or self.key_is_one_line(node):
            code = self._key_texts.get(id(node))
            if code is None:
                code = f"key {self.expr(node.time)} {{ {'; '.join(self.assignment(a) for a in node.assignments)} }}"
            return self.simple(node, indent, code)
        open_brace = self.find_code(b"{", self.end_of(node.time))
        close = node.span.end - 1
        if not node.assignments and not self.open_comments(open_brace, close):
            return self.simple(node, indent, f"key {self.expr(node.time)} {{}}")
        header = Line(indent, f"key {self.expr(node.time)} {{")
        body: list[Line] = []
        inner = indent + INDENT
        # Comments right after `{` trail the header; comment lines before the first
        # assignment, between lines and before `}` keep lines of their own.
        first = node.assignments[0].span.start if node.assignments else close
        self.gap_comments(open_brace + 1, first, header, inner, body)
        if node.assignments:
            texts = [self.assignment(a) for a in node.assignments]
            body.extend(self.list_lines(node.assignments, texts, inner, inner, "", "; ", ";", ""))
            self.gap_comments(self.end_of(node.assignments[-1]), close, body[-1], inner, body)
        self.hoist(node.span.start, close, indent)
        self.emit(header)
        for line in body:
            self.emit(line)
        return self.emit(Line(indent, "}"))

    # ------------------------------------------------------------------ pieces
    def text(self, span) -> str:
        return self.data[span.start : span.end].decode("utf-8")

    def dof_ref(self, ref: ast.DofRef) -> str:
        return f"{ref.joint.value}.{ref.dof}"

    def assignment(self, node: ast.Assignment) -> str:
        return f"{self.dof_ref(node.target)} = {self.expr(node.value)}"

    def target(self, target) -> str:
        if isinstance(target, ast.EndRef):
            return "end" if target.segment is None else f"end of {target.segment.value}"
        return self.vector(target)

    def vector(self, vector: ast.Vector) -> str:
        text = "(" + ", ".join([self.expr(c) for c in vector.components]) + ")"
        return text + (f" {vector.unit}" if vector.unit else "")

    def number(self, quantity: ast.Quantity) -> str:
        """The number exactly as written; a repr only for a node built in code."""
        match = _NUMBER.match(self.data, quantity.span.start)
        if match:
            written = match.group()
            if float(written) == quantity.value:
                return written.decode("ascii")
        return repr(quantity.value)

    def expr(self, node, need_parens: bool = False) -> str:
        """An expression with the parentheses the user wrote (one pair at most) or the
        grammar needs."""
        kind = type(node)
        if kind is ast.Quantity:
            text = self.number(node) + (" " + node.unit if node.unit else "")
        elif kind is ast.NameRef:
            text = node.name
        elif kind is ast.Neg:
            text = "-" + self.expr(node.operand, isinstance(node.operand, (ast.BinOp, ast.Neg)))
        else:
            precedence = _PRECEDENCE[node.op]
            left = self.expr(node.left, isinstance(node.left, ast.BinOp) and _PRECEDENCE[node.left.op] < precedence)
            right = self.expr(node.right, isinstance(node.right, ast.BinOp) and _PRECEDENCE[node.right.op] <= precedence)
            text = f"{left} {node.op} {right}"
        if need_parens or self.extent(node)[2]:
            return f"({text})"
        return text
