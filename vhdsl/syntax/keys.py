"""The key reader: a motion's simple keys read by regex, one by one or as columns.

Keyed motions are the bulk of big files, and nearly every key is
`key TIME [UNIT] { joint.dof = [-]NUMBER [UNIT]; ... }`, on one line or (as `vhc fmt`
lays out a long key) over several, with comments anywhere between its tokens. That form
is read here by a few regex matches (the head, then one per assignment). Anything else
(an expression, a sign other than one `-`, a missing separator) does not match, and the
key is parsed token by token. Only for ASCII text, where character and byte offsets
agree.

Two outputs, from the same matches:

* :func:`read_key` builds exactly the nodes and spans the rules key_decl, assignment,
  dof_ref, quantity and neg build (tests/syntax/test_fast_path.py compares the two);
* :func:`read_run` reads a run of consecutive simple keys into a :class:`KeyRun`:
  numpy columns (times, units, joints, axes, values) and each key's offset, with no
  node per key. A motion's items hold the run (see :class:`~.ast.MotionDecl`) and its
  KeyDecl nodes are built from the offsets by :func:`read_key` only when something
  walks them, so their spans are those of the token parse.

The gap between two tokens is the lexer's (white space, `//` and `/* */` comments),
written so that a failing match cannot backtrack through it in more than one way: a
line comment runs to its line's end, a block comment is the unrolled `/* ... */` (the
shortest, as the lexer's), and an optional unit is followed by its own gap rather than
sharing one with what comes next.

No lark here: a run read from the parse cache builds its keys without the parser.
"""

from __future__ import annotations

import re
import sys

import numpy as np

from vhdsl.source import Span
from vhdsl.syntax import ast
from vhdsl.syntax.nodes import maker as _maker, new_span as _new_span

_NUM = r"(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?"
_UNIT = r"(?:(?:cycle|deg|rad|cm|mm|ms|kg|Hz|BM|in|m|s|H)(?![A-Za-z0-9_])|%)"
_GAP = r"(?:[ \t\r\n\f\ufeff]|//[^\r\n]*(?![^\r\n])|/\*[^*]*\*+(?:[^/*][^*]*\*+)*/)*"
_KEY_HEAD = re.compile(rf"key(?![A-Za-z0-9_]){_GAP}(?P<number>{_NUM}){_GAP}(?:(?P<unit>{_UNIT}){_GAP})?\{{{_GAP}")
_ASSIGNMENT = re.compile(
    rf"(?P<name>[A-Za-z_][A-Za-z0-9_]*){_GAP}\.{_GAP}(?P<axis>[rt][xyz])(?![A-Za-z0-9_]){_GAP}={_GAP}"
    rf"(?P<minus>-{_GAP})?(?P<number>{_NUM}){_GAP}(?:(?P<unit>{_UNIT}){_GAP})?(?:(?P<sep>[;,]){_GAP})?"
)
_GAP_RE = re.compile(_GAP)
# A key's head and, when it has one, its first assignment (the groups of _ASSIGNMENT).
_KEY_FIRST = re.compile(_KEY_HEAD.pattern + rf"(?:{_ASSIGNMENT.pattern})?".replace("(?P<number>", "(?P<value>", 1).replace("(?P<unit>", "(?P<value_unit>", 1))

#: The units a key's numbers may carry, in the order of their ids in a run's columns
#: (-1: no unit).
UNIT_NAMES = ("cycle", "deg", "rad", "cm", "mm", "ms", "kg", "Hz", "BM", "in", "m", "s", "H", "%")
#: The axes, in the order of their ids in a run's columns.
AXIS_NAMES = ("rx", "ry", "rz", "tx", "ty", "tz")

# The words a key's units and axes can be, each kept once (a big motion would
# otherwise hold a copy of `deg` per key).
_UNITS = {unit: unit for unit in UNIT_NAMES}
_AXES = {axis: axis for axis in AXIS_NAMES}
_UNIT_ID = {unit: i for i, unit in enumerate(UNIT_NAMES)}
_UNIT_ID[""] = -1  # text[-1:-1] of a unit group that did not match
_AXIS_ID = {axis: i for i, axis in enumerate(AXIS_NAMES)}
_intern = sys.intern
_new_quantity = _maker(ast.Quantity)
_new_neg = _maker(ast.Neg)
_new_ident = _maker(ast.Ident)
_new_dof_ref = _maker(ast.DofRef)
_new_assignment = _maker(ast.Assignment)
_new_key_decl = _maker(ast.KeyDecl)


def read_key(text: str, position: int, path: str, depths: dict | None = None, shift: int = 0):
    """The KeyDecl of the key at ``position`` of ``text`` and where it ends, or None
    to leave it to the token-by-token parse. Spans are offsets in ``text`` plus
    ``shift`` (``text`` may be a slice of the file). ``depths`` (the parser's
    expression depths) records each negated value's depth."""
    head = _KEY_HEAD.match(text, position)
    if head is None:
        return None
    # Offsets from `regs` (every group's span in one tuple) and strings by slicing:
    # this runs once per key and assignment of a big motion, so it avoids a call per group.
    (_, at), (time0, time1), (unit0, unit1) = head.regs
    assignments = []
    match = _ASSIGNMENT.match
    while text[at : at + 1] != "}":
        item = match(text, at)
        if item is None:
            return None
        (_, at), (name0, name1), (_, axis1), (minus0, minus1), (number0, number1), (vunit0, vunit1), (sep0, _) = item.regs
        stop = (vunit1 if vunit0 >= 0 else number1) + shift
        value = _new_quantity(_new_span(Span, (path, number0 + shift, stop)), float(text[number0:number1]), _UNITS[text[vunit0:vunit1]] if vunit0 >= 0 else None)
        if minus0 >= 0:
            value = _new_neg(_new_span(Span, (path, minus0 + shift, stop)), value)
            if depths is not None:
                depths[id(value)] = 2
        joint = _new_ident(_new_span(Span, (path, name0 + shift, name1 + shift)), _intern(text[name0:name1]))
        target = _new_dof_ref(_new_span(Span, (path, name0 + shift, axis1 + shift)), joint, _AXES[text[axis1 - 2 : axis1]])
        assignments.append(_new_assignment(_new_span(Span, (path, name0 + shift, stop)), target, value))
        if sep0 < 0 and text[at : at + 1] != "}":
            return None  # two assignments need a separator between them
    stop = (unit1 if unit0 >= 0 else time1) + shift
    time = _new_quantity(_new_span(Span, (path, time0 + shift, stop)), float(text[time0:time1]), _UNITS[text[unit0:unit1]] if unit0 >= 0 else None)
    return _new_key_decl(_new_span(Span, (path, position + shift, at + 1 + shift)), time, assignments), at + 1


class KeyRun:
    """Consecutive simple keys of one motion, as columns: what :func:`read_run` read.

    Fields (K keys, A assignments in all; every offset is a byte offset in the file,
    the source being ASCII):

    * ``path``: the file's path as its spans carry it;
    * ``text``: the run's source text, from its first key's ``key`` to its last key's
      ``}``; ``base``: the offset of ``text[0]`` in the file;
    * ``starts``, ``ends`` (K,) int64: each key's span (from its ``key`` to after its
      ``}``);
    * ``times`` (K,) float64: each key's time as written; ``time_units`` (K,) int8:
      its unit's index in :data:`UNIT_NAMES`, -1 for none; ``time_spans`` (K, 2)
      int64: the time's span (its number and unit); ``time_numbers`` (K,) int64: where
      the time's number ends (it starts the span);
    * ``first`` (K + 1,) int64: key ``k``'s assignments are ``first[k]:first[k + 1]``;
    * ``joints`` (A,) int32: the joint's index in ``names`` (a tuple of the names);
      ``axes`` (A,) int8: the axis' index in :data:`AXIS_NAMES`; ``spans`` (A, 2)
      int64: the assignment's span (from the joint's name to the value's end);
      ``numbers`` (A, 2) int64: the span of the value's number (after any `-`);
    * ``values`` (A,) float64: the number as written, negated when written with a
      `-` (the value the Neg node evaluates to before units); ``units`` (A,) int8.

    Invariant: ``read_key(text, starts[k] - base, path, shift=base)`` succeeds and
    gives key ``k`` exactly as the token parse would (:meth:`key`). Immutable once read.
    """

    __slots__ = ("path", "text", "base", "starts", "ends", "times", "time_units", "time_spans", "time_numbers", "first", "joints", "axes", "values", "units", "spans", "numbers", "names")

    def __len__(self) -> int:
        return len(self.starts)

    @property
    def span(self) -> Span:
        """From the first key's ``key`` to the last key's ``}``."""
        return Span(self.path, self.base, self.base + len(self.text))

    def key(self, index: int) -> ast.KeyDecl:
        """Key ``index`` as the KeyDecl node the token parse builds, spans included."""
        return read_key(self.text, int(self.starts[index]) - self.base, self.path, shift=self.base)[0]

    def keys(self) -> list[ast.KeyDecl]:
        """Every key of the run as KeyDecl nodes, in order."""
        text, path, base = self.text, self.path, self.base
        return [read_key(text, start, path, shift=base)[0] for start in (self.starts - base).tolist()]

    def __getstate__(self):
        return {name: getattr(self, name) for name in self.__slots__}

    def __setstate__(self, state):
        for name, value in state.items():
            setattr(self, name, value)


def read_run(text: str, position: int, path: str):
    """The :class:`KeyRun` of the simple keys from ``position`` on, and where its last
    key ends; None when the key at ``position`` is not simple (the token parse reads
    it). The run stops before the first key that is not simple (or at whatever is not
    a key): the parse goes on from there."""
    # One match for a key's head and its first assignment, one more per further
    # assignment; offsets from `regs` and strings by slicing (this runs once per key).
    first_match, assignment_match, gap_match = _KEY_FIRST.match, _ASSIGNMENT.match, _GAP_RE.match
    unit_id, axis_id = _UNIT_ID, _AXIS_ID
    names: dict[str, int] = {}
    starts, ends, times, time_units, time_spans, time_numbers, first = [], [], [], [], [], [], [0]
    joints, axes, values, units, spans, numbers = [], [], [], [], [], []
    at = position
    end = None
    while True:
        head = first_match(text, at)
        if head is None:
            break
        regs = head.regs
        (start, at), (time0, time1), (unit0, unit1) = regs[:3]
        item = regs[3:] if regs[3][0] >= 0 else None
        count = len(joints)
        while item is not None or text[at : at + 1] != "}":
            if item is None:
                found = assignment_match(text, at)
                if found is None:
                    break
                item = found.regs
                at = item[0][1]
                item = item[1:]
            (name0, name1), (_, axis1), (minus0, _), (number0, number1), (vunit0, vunit1), (sep0, _) = item
            item = None
            name = text[name0:name1]
            joint = names.get(name)
            if joint is None:
                joint = names[name] = len(names)
            joints.append(joint)
            axes.append(axis_id[text[axis1 - 2 : axis1]])
            number = float(text[number0:number1])
            values.append(-number if minus0 >= 0 else number)
            units.append(unit_id[text[vunit0:vunit1]])
            spans += (name0, vunit1 if vunit0 >= 0 else number1)
            numbers += (number0, number1)
            if sep0 < 0 and text[at : at + 1] != "}":
                break  # two assignments need a separator between them
        if text[at : at + 1] != "}":  # not a simple key: the run ends before it
            del joints[count:], axes[count:], values[count:], units[count:], spans[2 * count :], numbers[2 * count :]
            break
        at += 1
        starts.append(start)
        ends.append(at)
        times.append(float(text[time0:time1]))
        time_units.append(unit_id[text[unit0:unit1]])
        time_spans += (time0, unit1 if unit0 >= 0 else time1)
        time_numbers.append(time1)
        first.append(len(joints))
        end = at
        at = gap_match(text, at).end()
    if end is None:
        return None
    run = KeyRun()
    run.path, run.base, run.text = path, position, text[position:end]
    run.starts = np.array(starts, dtype=np.int64)
    run.ends = np.array(ends, dtype=np.int64)
    run.time_spans = np.array(time_spans, dtype=np.int64).reshape(-1, 2)
    run.time_numbers = np.array(time_numbers, dtype=np.int64)
    run.spans = np.array(spans, dtype=np.int64).reshape(-1, 2)
    run.numbers = np.array(numbers, dtype=np.int64).reshape(-1, 2)
    run.times = np.array(times, dtype=np.float64)
    run.time_units = np.array(time_units, dtype=np.int8)
    run.first = np.array(first, dtype=np.int64)
    run.joints = np.array(joints, dtype=np.int32)
    run.axes = np.array(axes, dtype=np.int8)
    run.values = np.array(values, dtype=np.float64)
    run.units = np.array(units, dtype=np.int8)
    run.names = tuple(_intern(name) for name in names)
    return run, end
