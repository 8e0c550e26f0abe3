"""The joint reader: a whole ``joint NAME of PARENT { ... }`` read by a few regex
matches, for the fast loop (:mod:`.driver`'s shortcuts, registered in :mod:`.parser`).

Skeletons are the bulk of big structural files, and nearly every joint is written in
the same few statements: ``at`` a vector or ``end``, ``dof`` axes with limits,
``orient``, a ``segment`` of ``length``/``mass``/``com``/``gyration``/``direction``/
``site``, ``original``. Token by token, a joint of a dozen statements costs the scanner,
the LALR loop and a callback per token; here each statement is one match and its nodes
are built straight from the match's offsets — exactly the nodes and spans the grammar's
rules build (tests/syntax/test_fast_path.py compares both on every file of the repository
and on generated joints with random gaps, comments, numbers and units).

Each value is a plain expression: a number with an optional unit, or a name, with at
most one leading ``-``. Anything else — an operator, parentheses, a ``+`` sign, ``dh``,
a statement out of place, a syntax error — makes :func:`read_joint` return None and the
joint is parsed token by token (which words any diagnostic). Offsets are byte offsets:
a file that is not ASCII reaches the fast loop as its bytes read as Latin-1.

**Why it reads what the lexer reads.** The lexer types a word by what the parser's
state accepts; the patterns here accept a word only where that typing agrees: a name
where only a NAME is accepted (so ``joint of of root`` is a joint named ``of``), a
keyword where the grammar has one. Every piece is written so that a failing match
cannot backtrack into another reading: a name or keyword must end at a word boundary,
a number cannot be cut short (the lexer's longest match), an optional unit is taken
whenever one is there (``(?!UNIT)`` otherwise), and the gap is the key reader's: a line
comment runs to its line end, a block comment is the shortest ``/* ... */``.
"""

from __future__ import annotations

import re
import sys

from vhdsl.source import Span
from vhdsl.syntax import ast
from vhdsl.syntax.nodes import maker, new_span, recode, unquote

_W = r"(?![A-Za-z0-9_])"
# The lexer's gap: white space and comments. Written as a run of white space, then any
# comments each with the white space after it, all possessive: the regex engine takes
# a run of white space as one step (a loop over a three-way alternative costs about
# twice as much per match), and never gives back part of a gap, which nothing after a
# gap could start with anyway (a word, a number, punctuation).
_SPACE = r"[ \t\r\n\f\ufeff]*+"
_GAP = rf"{_SPACE}(?:(?://[^\r\n]*+|/\*[^*]*\*+(?:[^/*][^*]*\*+)*/){_SPACE})*+"
_NAME = rf"[A-Za-z_][A-Za-z0-9_]*{_W}"
# The lexer's NUMBER, and never a shorter reading of it (`1.5` of `1.5e3`, `1` of `1.`).
_NUMBER = r"(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?(?![0-9.]|[eE][+-]?[0-9])"
_UNIT = rf"(?:(?:cycle|deg|rad|cm|mm|ms|kg|Hz|BM|in|m|s|H){_W}|%)"
_STRING = r'"[^"\\\n]*(?:\\.[^"\\\n]*)*"'
_SEMI = rf"(?P<semi>;{_GAP})?"


def _value(tag: str) -> str:
    """An expression the reader builds itself: ``[-] NUMBER [UNIT]`` or ``[-] NAME``,
    and the gap after it. Its four groups (sign, number, unit, name) are consecutive."""
    return (
        rf"(?P<{tag}s>-{_GAP})?"
        rf"(?:(?P<{tag}n>{_NUMBER}){_GAP}(?:(?P<{tag}u>{_UNIT}){_GAP}|(?!{_UNIT}))|(?P<{tag}r>{_NAME}){_GAP})"
    )


def _vector(tag: str) -> str:
    """``( e , e , e ) [UNIT]`` and the gap after it: groups ``(`` then the three values,
    ``)`` and the unit, in that order."""
    return (
        rf"(?P<{tag}o>\(){_GAP}{_value(tag + 'a')},{_GAP}{_value(tag + 'b')},{_GAP}{_value(tag + 'c')}"
        rf"(?P<{tag}z>\)){_GAP}(?:(?P<{tag}u>{_UNIT}){_GAP}|(?!{_UNIT}))"
    )


_TARGET = rf"(?:{_vector('v')}|(?P<end>end){_W}{_GAP}(?:of{_W}{_GAP}(?P<seg>{_NAME}){_GAP})?)"

_JOINT = re.compile(
    rf"joint{_W}{_GAP}(?P<name>{_NAME}){_GAP}(?:(?P<root>root){_W}|of{_W}{_GAP}(?P<parent>{_NAME})){_GAP}\{{{_GAP}"
)
_AT = re.compile(rf"at{_W}{_GAP}{_TARGET}{_SEMI}")
_ORIENT = re.compile(rf"orient{_W}{_GAP}{_vector('v')}{_value('e')}{_SEMI}")
_DOF = re.compile(rf"dof{_W}{_GAP}")
_SPEC = re.compile(
    rf"(?P<axis>[rt][xyz]){_W}{_GAP}(?:(?P<lo>\[){_GAP}{_value('l')},{_GAP}{_value('h')}(?P<hi>\]){_GAP})?"
    rf"(?:(?P<comma>,){_GAP}|(?P<semi>;){_GAP})?"
)
_SEGMENT = re.compile(rf"segment{_W}{_GAP}(?P<name>{_NAME}){_GAP}\{{{_GAP}")
_SCALAR = re.compile(rf"(?P<kw>length|mass|com){_W}{_GAP}{_value('e')}{_SEMI}")
_GYRATION = re.compile(
    rf"gyration{_W}{_GAP}{_value('e')}(?:about{_W}{_GAP}(?P<about>com|proximal|distal){_W}{_GAP})?{_SEMI}"
)
_DIRECTION = re.compile(rf"direction{_W}{_GAP}{_vector('v')}{_SEMI}")
_SITE = re.compile(
    rf"site{_W}{_GAP}(?P<name>{_NAME}){_GAP}at{_W}{_GAP}{_TARGET}"
    rf"(?:(?P<original>original){_W}{_GAP}(?P<string>{_STRING}){_GAP})?{_SEMI}"
)
_ORIGINAL = re.compile(rf"original{_W}{_GAP}(?P<string>{_STRING}){_GAP}{_SEMI}")


def _index(pattern: re.Pattern, *names: str) -> tuple[int, ...]:
    return tuple(pattern.groupindex[name] for name in names)


# Group numbers, looked up once: nodes are built from `Match.regs` (every group's
# offsets in one tuple), so a statement costs one call for all its offsets.
_AT_G = _index(_AT, "vo", "vas", "vbs", "vcs", "vz", "vu", "end", "seg", "semi")
_SITE_G = _index(_SITE, "name", "vo", "vas", "vbs", "vcs", "vz", "vu", "end", "seg", "original", "string", "semi")
_ORIENT_G = _index(_ORIENT, "vo", "vas", "vbs", "vcs", "vz", "vu", "es", "semi")
_DIRECTION_G = _index(_DIRECTION, "vo", "vas", "vbs", "vcs", "vz", "vu", "semi")
_SPEC_G = _index(_SPEC, "axis", "lo", "ls", "hs", "hi", "comma", "semi")
_SCALAR_G = _index(_SCALAR, "kw", "es", "semi")
_GYRATION_G = _index(_GYRATION, "es", "about", "semi")

_UNITS = {unit: unit for unit in ("cycle", "deg", "rad", "cm", "mm", "ms", "kg", "Hz", "BM", "in", "m", "s", "H", "%")}
_WORDS = {word: word for word in ("rx", "ry", "rz", "tx", "ty", "tz", "com", "proximal", "distal")}
_intern = sys.intern

_new_quantity = maker(ast.Quantity)
_new_name_ref = maker(ast.NameRef)
_new_neg = maker(ast.Neg)
_new_vector = maker(ast.Vector)
_new_end_ref = maker(ast.EndRef)
_new_ident = maker(ast.Ident)
_new_at = maker(ast.AtDecl)
_new_orient = maker(ast.OrientDecl)
_new_limits = maker(ast.Limits)
_new_dof_spec = maker(ast.DofSpec)
_new_dof_decl = maker(ast.DofDecl)
_new_segment = maker(ast.SegmentDecl)
_new_gyration = maker(ast.GyrationDecl)
_new_direction = maker(ast.DirectionDecl)
_new_site = maker(ast.SiteDecl)
_new_original = maker(ast.OriginalDecl)
_new_joint = maker(ast.JointDecl)
_SCALARS = {"length": maker(ast.LengthDecl), "mass": maker(ast.MassDecl), "com": maker(ast.ComDecl)}


def _expr(text: str, regs: tuple, i: int, path: str):
    """The expression of the four groups from ``regs[i]`` (see :func:`_value`) and
    where it ends: what the rules quantity, name_ref and neg build."""
    n0, n1 = regs[i + 1]
    if n0 >= 0:
        u0, u1 = regs[i + 2]
        if u0 >= 0:
            end = u1
            value = _new_quantity(new_span(Span, (path, n0, end)), float(text[n0:n1]), _UNITS[text[u0:u1]])
        else:
            end = n1
            value = _new_quantity(new_span(Span, (path, n0, end)), float(text[n0:n1]), None)
    else:
        r0, end = regs[i + 3]
        value = _new_name_ref(new_span(Span, (path, r0, end)), _intern(text[r0:end]))
    s0 = regs[i][0]
    if s0 >= 0:
        return _new_neg(new_span(Span, (path, s0, end)), value), end
    return value, end


def _target(text: str, regs: tuple, g: tuple, path: str):
    """A vector or an end_ref from the groups ``g`` = (``(``, three values, ``)``, unit,
    end, segment), and where it ends."""
    start = regs[g[0]][0]
    if start >= 0:
        a, _ = _expr(text, regs, g[1], path)
        b, _ = _expr(text, regs, g[2], path)
        c, _ = _expr(text, regs, g[3], path)
        u0, u1 = regs[g[5]]
        if u0 >= 0:
            end, unit = u1, _UNITS[text[u0:u1]]
        else:
            end, unit = regs[g[4]][1], None
        return _new_vector(new_span(Span, (path, start, end)), [a, b, c], unit), end
    start, end = regs[g[6]]
    s0, s1 = regs[g[7]]
    if s0 >= 0:
        segment = _new_ident(new_span(Span, (path, s0, s1)), _intern(text[s0:s1]))
        end = s1
    else:
        segment = None
    return _new_end_ref(new_span(Span, (path, start, end)), segment), end


def _stop(regs: tuple, semi: int, end: int) -> int:
    """A statement's end: its `;` if it has one, else its last part's ``end``."""
    s0 = regs[semi][0]
    return end if s0 < 0 else s0 + 1


def _read_segment(text: str, position: int, path: str):
    """The SegmentDecl at ``position`` and where the text after it starts, or None."""
    head = _SEGMENT.match(text, position)
    if head is None:
        return None
    (_, at), (n0, n1) = head.regs
    name = _new_ident(new_span(Span, (path, n0, n1)), _intern(text[n0:n1]))
    items = []
    while True:
        first = text[at : at + 1]
        if first == "}":
            return _new_segment(new_span(Span, (path, position, at + 1)), name, items), at + 1
        if first == "l" or first == "m" or first == "c":
            found = _SCALAR.match(text, at)
            if found is None:
                return None
            regs = found.regs
            value, end = _expr(text, regs, _SCALAR_G[1], path)
            k0, k1 = regs[_SCALAR_G[0]]
            items.append(_SCALARS[text[k0:k1]](new_span(Span, (path, at, _stop(regs, _SCALAR_G[2], end))), value))
        elif first == "s":
            found = _SITE.match(text, at)
            if found is None:
                return None
            regs = found.regs
            g = _SITE_G
            target, end = _target(text, regs, g[1:], path)
            o0 = regs[g[9]][0]
            if o0 >= 0:
                t0, end = regs[g[10]]
                original = _new_original(new_span(Span, (path, o0, end)), _string(text[t0:end]))
            else:
                original = None
            n0, n1 = regs[g[0]]
            items.append(
                _new_site(
                    new_span(Span, (path, at, _stop(regs, g[11], end))),
                    _new_ident(new_span(Span, (path, n0, n1)), _intern(text[n0:n1])),
                    target,
                    original,
                )
            )
        elif first == "g":
            found = _GYRATION.match(text, at)
            if found is None:
                return None
            regs = found.regs
            value, end = _expr(text, regs, _GYRATION_G[0], path)
            a0, a1 = regs[_GYRATION_G[1]]
            if a0 >= 0:
                about, end = _WORDS[text[a0:a1]], a1
            else:
                about = "com"
            items.append(_new_gyration(new_span(Span, (path, at, _stop(regs, _GYRATION_G[2], end))), value, about))
        elif first == "d":
            found = _DIRECTION.match(text, at)
            if found is None:
                return None
            regs = found.regs
            vector, end = _target(text, regs, _DIRECTION_G, path)
            items.append(_new_direction(new_span(Span, (path, at, _stop(regs, _DIRECTION_G[6], end))), vector))
        elif first == "o":
            found = _ORIGINAL.match(text, at)
            if found is None:
                return None
            items.append(_original(text, at, found, path))
        else:
            return None
        at = found.end()


def _original(text: str, position: int, found: re.Match, path: str):
    """original_decl's value: the OriginalDecl of original_name (its span without the
    `;`, as the rule passes it on)."""
    t0, t1 = found.span("string")
    return _new_original(new_span(Span, (path, position, t1)), _string(text[t0:t1]))


def _string(token: str) -> str:
    """A STRING token's text; a file that is not ASCII is read as Latin-1 (see
    parser.parse_source), so a string that is not ASCII is decoded back."""
    value = unquote(token)
    return value if value.isascii() else recode(value)


def read_joint(text: str, position: int, path: str):
    """The JointDecl of the joint at ``position`` (its ``joint`` keyword) and where the
    text after it starts, or None to leave the joint to the token-by-token parse."""
    head = _JOINT.match(text, position)
    if head is None:
        return None
    (_, at), (n0, n1), (r0, _), (p0, p1) = head.regs
    name = _new_ident(new_span(Span, (path, n0, n1)), _intern(text[n0:n1]))
    parent = None if r0 >= 0 else _new_ident(new_span(Span, (path, p0, p1)), _intern(text[p0:p1]))
    items = []
    append = items.append
    while True:
        first = text[at : at + 1]
        if first == "}":
            return _new_joint(new_span(Span, (path, position, at + 1)), name, parent, items), at + 1
        if first == "a":
            found = _AT.match(text, at)
            if found is None:
                return None
            regs = found.regs
            target, end = _target(text, regs, _AT_G, path)
            append(_new_at(new_span(Span, (path, at, _stop(regs, _AT_G[8], end))), target))
            at = found.end()
        elif first == "d":
            found = _DOF.match(text, at)
            if found is None:
                return None
            start, at = at, found.end()
            specs = []
            while True:
                found = _SPEC.match(text, at)
                if found is None:
                    return None
                regs = found.regs
                g = _SPEC_G
                a0, a1 = regs[g[0]]
                axis = _WORDS[text[a0:a1]]
                if regs[g[1]][0] >= 0:
                    lo, _ = _expr(text, regs, g[2], path)
                    hi, _ = _expr(text, regs, g[3], path)
                    l0, end = regs[g[1]][0], regs[g[4]][1]
                    specs.append(_new_dof_spec(new_span(Span, (path, a0, end)), axis, _new_limits(new_span(Span, (path, l0, end)), lo, hi)))
                else:
                    end = a1
                    specs.append(_new_dof_spec(new_span(Span, (path, a0, end)), axis, None))
                at = found.end()
                if regs[g[5]][0] < 0:  # no comma: the last spec
                    break
            append(_new_dof_decl(new_span(Span, (path, start, _stop(regs, g[6], end))), specs))
        elif first == "s":
            read = _read_segment(text, at, path)
            if read is None:
                return None
            item, segment_end = read
            append(item)
            found = _AFTER.match(text, segment_end)
            at = found.end()
        elif first == "o":
            if text.startswith("orient", at):
                found = _ORIENT.match(text, at)
                if found is None:
                    return None
                regs = found.regs
                g = _ORIENT_G
                vector, _ = _target(text, regs, g, path)
                angle, end = _expr(text, regs, g[6], path)
                append(_new_orient(new_span(Span, (path, at, _stop(regs, g[7], end))), vector, angle))
                at = found.end()
            else:
                found = _ORIGINAL.match(text, at)
                if found is None:
                    return None
                append(_original(text, at, found, path))
                at = found.end()
        else:
            return None


_AFTER = re.compile(_GAP)
