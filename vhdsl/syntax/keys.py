"""The key reader: a motion's simple keys read by regex, one by one or as columns.

Keyed motions are the bulk of big files, and nearly every key is
`key TIME [UNIT] { joint.dof = [-]NUMBER [UNIT]; ... }`, on one line or (as `vhc fmt`
lays out a long key) over several, with comments anywhere between its tokens. That form
is read here by a few regex matches (the head, then one per assignment). Anything else
(an expression, a sign other than one `-`, a missing separator) does not match, and the
key is parsed token by token. Only for ASCII text, where character and byte offsets
agree.

Two outputs, from the same patterns:

* :func:`read_key` builds exactly the nodes and spans the rules key_decl, assignment,
  dof_ref, quantity and neg build (tests/syntax/test_fast_path.py compares the two);
* :func:`read_run` reads a run of consecutive simple keys into a :class:`KeyRun`:
  numpy columns (times, units, joints, axes, values) and each key's offset, with no
  node per key and no Python step per key: one match finds where the next
  :data:`CHUNK` keys end (the key pattern, its head and assignments atomic as
  read_key takes them), and their columns come from the bytes with numpy when their
  gaps are white space only (nearly always), else from one ``findall`` of their tokens
  (tests/syntax/test_key_columns.py holds both to read_key's nodes). A motion's items
  hold the run (see :class:`~.ast.MotionDecl`) and its KeyDecl nodes are built from
  the offsets by :func:`read_key` only when something walks them, so their spans are
  those of the token parse.

The gap between two tokens is the lexer's (white space, `//` and `/* */` comments),
written so that a failing match cannot backtrack through it in more than one way: a
line comment runs to its line's end, a block comment is the unrolled `/* ... */` (the
shortest, as the lexer's), and an optional unit is followed by its own gap rather than
sharing one with what comes next.

No lark here: a run read from the parse cache builds its keys without the parser.
"""

from __future__ import annotations

import functools
import re
import sys
from itertools import chain, compress

import numpy as np

from vhdsl.source import Span
from vhdsl.syntax import ast
from vhdsl.syntax.nodes import maker as _maker, new_span as _new_span

_NUM = r"(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?"
_UNIT = r"(?:(?:cycle|deg|rad|cm|mm|ms|kg|Hz|BM|in|m|s|H)(?![A-Za-z0-9_])|%)"
_GAP = r"(?:[ \t\r\n\f\ufeff]|//[^\r\n]*(?![^\r\n])|/\*[^*]*\*+(?:[^/*][^*]*\*+)*/)*"


# The patterns are compiled on first use, not at import: a check whose ASTs come from
# the parse cache imports this module (KeyRun, the names below) but reads no key, and
# compiling the four patterns was most of the module's import (about 19 of 25 ms).
@functools.cache
def _key_patterns() -> tuple[re.Pattern, re.Pattern]:
    """The patterns of :func:`read_key`: a key's head and one assignment."""
    head = re.compile(rf"key(?![A-Za-z0-9_]){_GAP}(?P<number>{_NUM}){_GAP}(?:(?P<unit>{_UNIT}){_GAP})?\{{{_GAP}")
    assignment = re.compile(
        rf"(?P<name>[A-Za-z_][A-Za-z0-9_]*){_GAP}\.{_GAP}(?P<axis>[rt][xyz])(?![A-Za-z0-9_]){_GAP}={_GAP}"
        rf"(?P<minus>-{_GAP})?(?P<number>{_NUM}){_GAP}(?:(?P<unit>{_UNIT}){_GAP})?(?:(?P<sep>[;,]){_GAP})?"
    )
    return head, assignment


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
    head_pattern, assignment_pattern = _key_patterns()
    head = head_pattern.match(text, position)
    if head is None:
        return None
    # Offsets from `regs` (every group's span in one tuple) and strings by slicing:
    # this runs once per key and assignment of a big motion, so it avoids a call per group.
    (_, at), (time0, time1), (unit0, unit1) = head.regs
    assignments = []
    match = assignment_pattern.match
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
    a key): the parse goes on from there.

    No Python code runs per key: :func:`_run_pattern` (one match) finds where the next
    :data:`CHUNK` keys end, and :func:`_plain_columns` finds their columns in the
    bytes with numpy when their gaps are white space only, else :func:`_columns` from
    one ``findall`` of their tokens."""
    plain_run = _run_pattern(CHUNK, True).match
    names: dict[str, int] = {}
    parts: list[dict] = []
    at = position
    while True:
        # Keys with no comment in them (nearly all) are matched with gaps of white
        # space only, and their columns found by a scan of the bytes with numpy; keys
        # with comments go through the tokens (one findall a chunk).
        found = plain_run(text, at)
        if found is not None:
            stop = found.end()
            part = _plain_columns(text, at, stop, names)
            if part is None:  # not as the byte scan expects (it checks): by the tokens
                part = _columns(_tokens(True), text, at, stop, names)
        else:
            # Every run ends here, where no simple key follows: the full pattern (the
            # costlier to compile, about 5x the plain one) is compiled only when a key
            # head does follow the gap, as it must for the pattern to match.
            if not text.startswith("key", _gap().match(text, at).end()):
                break
            found = _run_pattern(CHUNK, False).match(text, at)
            if found is None:
                break
            stop = found.end()
            part = _columns(_tokens(False), text, at, stop, names)
        parts.append(part)
        at = stop
    if not parts:
        return None
    run = KeyRun()
    for field in _COLUMNS:
        setattr(run, field, np.concatenate([part[field] for part in parts]))
    counts = np.concatenate([[0]] + [part["counts"] for part in parts])
    run.first = np.cumsum(counts, dtype=np.int64)
    end = int(run.ends[-1])
    run.path, run.base, run.text = path, position, text[position:end]
    run.names = tuple(_intern(name) for name in names)
    return run, end


#: Keys per chunk (one match of :func:`_run_pattern`): bounds what a chunk's columns
#: hold at once (the tokens' strings: about 1 kB a key) at a few Python steps a chunk.
CHUNK = 16_384

_COLUMNS = ("starts", "ends", "times", "time_units", "time_spans", "time_numbers", "joints", "axes", "values", "units", "spans", "numbers")

# A simple key as read_key reads it, for the run's one match: the head and each
# assignment atomic (read_key takes each one's first match and never goes back into
# it), an assignment without a separator only before the `}`.
_HEAD_CORE = rf"key(?![A-Za-z0-9_]){_GAP}{_NUM}{_GAP}(?:{_UNIT}{_GAP})?\{{{_GAP}"
_ASSIGNMENT_CORE = rf"[A-Za-z_][A-Za-z0-9_]*{_GAP}\.{_GAP}[rt][xyz](?![A-Za-z0-9_]){_GAP}={_GAP}(?:-{_GAP})?{_NUM}{_GAP}(?:{_UNIT}{_GAP})?"
_SIMPLE_KEY = rf"(?>{_HEAD_CORE})(?:(?>{_ASSIGNMENT_CORE})(?>[;,]{_GAP}|(?=\}})))*+\}}"


def _token_pattern(gap: str) -> re.Pattern:
    """The tokens of a run of simple keys with gaps ``gap``, every character in a
    group, in text order: a head (groups 0-5: `key` and its gap, the time, a gap, the
    unit, a gap, `{` and its gap), an assignment (6-15: the joint, `.` with its gaps,
    the axis, `=` with its gaps, `-` with its gap, the number, a gap, the unit, a gap,
    the separator with its gap), a `}` with the gap after it (16) or a gap alone
    (17: before a chunk's first key). A group that did not take part is empty."""
    head = rf"(key(?![A-Za-z0-9_]){gap})({_NUM})({gap})(?:({_UNIT})({gap}))?(\{{{gap})"
    assignment = rf"([A-Za-z_][A-Za-z0-9_]*)({gap}\.{gap})([rt][xyz])(?![A-Za-z0-9_])({gap}={gap})((?:-{gap})?)({_NUM})({gap})(?:({_UNIT})({gap}))?((?:[;,]{gap})?)"
    close = rf"(\}}{gap})"
    return re.compile(rf"{head}|{assignment}|{close}|((?:{_GAP_ITEM})+)")


_GAP_ITEM = r"[ \t\r\n\f\ufeff]|//[^\r\n]*(?![^\r\n])|/\*[^*]*\*+(?:[^/*][^*]*\*+)*/"
_SPACE = r"[ \t\r\n\f]*"


@functools.cache
def _gap() -> re.Pattern:
    """White space and comments (any number, maybe none)."""
    return re.compile(_GAP)


@functools.cache
def _tokens(plain: bool) -> re.Pattern:
    """:func:`_token_pattern` with gaps of white space only (``plain``) or any gaps;
    compiled on first use (see :func:`_key_patterns`)."""
    return _token_pattern(_SPACE if plain else _GAP)


_WIDTH = 18


@functools.lru_cache(maxsize=4)
def _run_pattern(chunk: int, plain: bool) -> re.Pattern:
    """One to ``chunk`` simple keys, each with the gap after it (``plain``: gaps of
    white space only; else any gap, one before the first key too)."""
    if plain:
        key = _SIMPLE_KEY.replace(_GAP, _SPACE)
        return re.compile(rf"(?:{key}{_SPACE}){{1,{chunk}}}+")
    return re.compile(rf"(?>{_GAP})(?:{_SIMPLE_KEY}(?>{_GAP})){{1,{chunk}}}+")


def _columns(pattern: re.Pattern, text: str, start: int, stop: int, names: dict) -> dict:
    """The columns of the simple keys in ``text[start:stop]`` (whole keys, each with
    the gap after it, as :func:`_run_pattern` matched them) from the tokens of
    ``pattern`` (:func:`_token_pattern`), whose groups cover every character, so each
    group's offset is a cumulative sum of the lengths; ``names`` maps each joint name
    to its index in the run's ``names`` (in order of first use), new ones added."""
    tokens = pattern.findall(text, start, stop)
    lengths = np.fromiter(map(len, chain.from_iterable(tokens)), dtype=np.int64, count=len(tokens) * _WIDTH)
    offsets = (np.cumsum(lengths) - lengths + start).reshape(-1, _WIDTH)
    lengths = lengths.reshape(-1, _WIDTH)
    head, assignment, close = lengths[:, 0] > 0, lengths[:, 6] > 0, lengths[:, 16] > 0
    if int(offsets[-1, -1] + lengths[-1, -1]) != stop or head.sum() != close.sum() or not (head | assignment | close | (lengths[:, 17] > 0)).all():
        raise AssertionError("the key tokens do not cover the run")  # the run and token patterns disagree: a bug
    columns = list(zip(*tokens))
    heads, assignments = head.tolist(), assignment.tolist()

    def strings(group: int, rows: list) -> list[str]:
        return list(compress(columns[group], rows))

    h, a = offsets[head], offsets[assignment]
    hl, al = lengths[head], lengths[assignment]
    time_ends = h[:, 1] + hl[:, 1]
    number_ends = a[:, 11] + al[:, 11]
    for name in dict.fromkeys(strings(6, assignments)):
        names.setdefault(name, len(names))
    numbers = np.array(list(map(float, strings(11, assignments))), dtype=np.float64)
    key_of = np.cumsum(head)[assignment] - 1
    return {
        "starts": h[:, 0],
        "ends": offsets[close, 16] + 1,
        "times": np.array(list(map(float, strings(1, heads))), dtype=np.float64),
        "time_units": np.array(list(map(_UNIT_ID.__getitem__, strings(3, heads))), dtype=np.int8),
        "time_spans": np.stack([h[:, 1], np.where(hl[:, 3] > 0, h[:, 3] + hl[:, 3], time_ends)], axis=1),
        "time_numbers": time_ends,
        "joints": np.array(list(map(names.__getitem__, strings(6, assignments))), dtype=np.int32),
        "axes": np.array(list(map(_AXIS_ID.__getitem__, strings(8, assignments))), dtype=np.int8),
        "values": np.where(al[:, 10] > 0, -numbers, numbers),
        "units": np.array(list(map(_UNIT_ID.__getitem__, strings(13, assignments))), dtype=np.int8),
        "spans": np.stack([a[:, 6], np.where(al[:, 13] > 0, a[:, 13] + al[:, 13], number_ends)], axis=1),
        "numbers": np.stack([a[:, 11], number_ends], axis=1),
        "counts": np.bincount(key_of, minlength=int(head.sum())).astype(np.int64),
    }


_WORD = np.zeros(256, dtype=bool)
for _c in b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_":
    _WORD[_c] = True
_SPACE_BYTE = np.zeros(256, dtype=bool)
for _c in b" \t\r\n\f":
    _SPACE_BYTE[_c] = True
_DIGIT_DOT_E = np.zeros(256, dtype=bool)
for _c in b"0123456789.eE":
    _DIGIT_DOT_E[_c] = True
# A unit's bytes as one integer (little-endian; at most 5 bytes), sorted, and the
# unit's id for each.
_UNIT_CODES = np.array([int.from_bytes(name.encode(), "little") for name in UNIT_NAMES], dtype=np.int64)
_UNIT_ORDER = np.argsort(_UNIT_CODES)
_UNIT_SORTED = _UNIT_CODES[_UNIT_ORDER]


def _plain_columns(text: str, start: int, stop: int, names: dict) -> dict | None:
    """The columns of the simple keys in ``text[start:stop]`` whose gaps are white
    space only (as the plain run pattern matched them: whole keys, each with the gap
    after it), from the bytes with numpy: every `{`, `=` and `}` there is a key's
    open brace, an assignment's and a key's close, and each token is found from them
    by skipping white space and runs of word or number bytes. None (nothing changed)
    when a check of what it found fails, so that the tokens decide."""
    try:
        b = np.frombuffer(text[start:stop].encode("ascii"), dtype=np.uint8)
    except UnicodeEncodeError:
        return None
    n = len(b)
    index = np.arange(n + 1)
    space = np.append(_SPACE_BYTE[b], False)
    word = np.append(_WORD[b], False)
    numeric = np.append(_DIGIT_DOT_E[b], False)
    sign = np.append((b == 43) | (b == 45), False)
    numeric[1:] |= sign[1:] & ((b == 101) | (b == 69))  # an exponent's sign
    padded = np.append(b, np.uint8(0))

    def next_where(mask_not: np.ndarray) -> np.ndarray:
        """Per position, the first position at or after it where ``mask_not`` is False."""
        return np.minimum.accumulate(np.where(mask_not, n, index)[::-1])[::-1]

    def previous_where(mask_not: np.ndarray) -> np.ndarray:
        """Per position, the last position at or before it where ``mask_not`` is False (-1: none)."""
        return np.maximum.accumulate(np.where(mask_not, -1, index))

    next_solid, previous_solid = next_where(space), previous_where(space)
    next_nonword, previous_nonword = next_where(word), previous_where(word)
    next_nonnumber = next_where(numeric)
    opens, closes, equals = np.flatnonzero(b == 123), np.flatnonzero(b == 125), np.flatnonzero(b == 61)
    if len(opens) != len(closes) or not len(opens):
        return None
    starts = np.concatenate([[0], next_solid[closes[:-1] + 1]])
    time0 = next_solid[starts + 3]

    def unit_after(number_end):
        """(unit start, unit end, has unit, unit id) for the unit after each number end."""
        u0 = next_solid[number_end]
        first = padded[u0]
        percent = first == 37
        has = percent | (_WORD[first] & ~((first >= 48) & (first <= 57)))
        u1 = np.where(percent, u0 + 1, next_nonword[np.minimum(u0, n)])
        u1 = np.where(has, u1, u0)
        width = u1 - u0
        code = np.zeros(len(u0), dtype=np.int64)
        for i in range(5):
            code |= np.where(i < width, padded[np.minimum(u0 + i, n)].astype(np.int64), 0) << (8 * i)
        at = np.clip(np.searchsorted(_UNIT_SORTED, code), 0, len(_UNIT_SORTED) - 1)
        ok = ~has | ((_UNIT_SORTED[at] == code) & (width <= 5))
        return u0, u1, has, np.where(has, _UNIT_ORDER[at], -1), ok

    time1 = next_nonnumber[time0]
    tu0, tu1, t_has, t_unit, t_ok = unit_after(time1)
    time_end = np.where(t_has, tu1, time1)
    axis_end = previous_solid[equals - 1] + 1
    dot = previous_solid[axis_end - 3]
    name_end = previous_solid[dot - 1] + 1
    name_start = previous_nonword[name_end - 1] + 1
    after_equals = next_solid[equals + 1]
    minus = padded[after_equals] == 45
    number0 = np.where(minus, next_solid[np.minimum(after_equals + 1, n)], after_equals)
    number1 = next_nonnumber[number0]
    vu0, vu1, v_has, v_unit, v_ok = unit_after(number1)
    value_end = np.where(v_has, vu1, number1)
    follows = padded[next_solid[value_end]]
    axis_kind, axis_letter = padded[axis_end - 2], padded[axis_end - 1]
    key_of = np.searchsorted(opens, equals) - 1
    checks = (
        (padded[starts] == 107)
        .all()
        and (padded[next_solid[time_end]] == 123).all()
        and (opens < closes).all()
        and (opens[1:] > closes[:-1]).all()
        and t_ok.all()
        and v_ok.all()
        and (padded[dot] == 46).all()
        and ((axis_kind == 114) | (axis_kind == 116)).all()
        and ((axis_letter >= 120) & (axis_letter <= 122)).all()
        and ((follows == 59) | (follows == 44) | (follows == 125)).all()
        and (key_of >= 0).all()
        and (equals < closes[np.maximum(key_of, 0)]).all()
        and (time1 > time0).all()
        and (number1 > number0).all()
    )
    if not checks:
        return None
    # The numbers, in text order, as the bytes between them become white space.
    edges = np.zeros(n + 1, dtype=np.int64)
    firsts = np.concatenate([time0, number0])
    np.add.at(edges, firsts, 1)
    np.add.at(edges, np.concatenate([time1, number1]), -1)
    keep = np.cumsum(edges[:-1]) > 0
    found = np.where(keep, b, np.uint8(32)).astype(np.uint8).tobytes().split()
    if len(found) != len(firsts):
        return None
    values = np.array(list(map(float, found)), dtype=np.float64)
    rank = np.empty(len(firsts), dtype=np.int64)
    rank[np.argsort(firsts, kind="stable")] = np.arange(len(firsts))
    times, numbers = values[rank[: len(time0)]], values[rank[len(time0) :]]
    # The joints' names: each distinct name's bytes (padded) once, in order of first use.
    joints = np.zeros(len(equals), dtype=np.int32)
    if len(equals):
        width = int((name_end - name_start).max())
        grid = padded[np.minimum(name_start[:, None] + np.arange(width), n)]
        grid = np.where(np.arange(width) < (name_end - name_start)[:, None], grid, np.uint8(0))
        rows = np.ascontiguousarray(grid).view(np.dtype((np.void, width))).ravel()
        _, first_use, inverse = np.unique(rows, return_index=True, return_inverse=True)
        ids = np.empty(len(first_use), dtype=np.int32)
        for u in np.argsort(first_use, kind="stable").tolist():
            k = int(first_use[u])
            ids[u] = names.setdefault(text[start + int(name_start[k]) : start + int(name_end[k])], len(names))
        joints = ids[inverse.ravel()]
    return {
        "starts": starts + start,
        "ends": closes + 1 + start,
        "times": times,
        "time_units": t_unit.astype(np.int8),
        "time_spans": np.stack([time0, time_end], axis=1) + start,
        "time_numbers": time1 + start,
        "joints": joints,
        "axes": ((axis_kind == 116) * 3 + (axis_letter.astype(np.int64) - 120)).astype(np.int8),
        "values": np.where(minus, -numbers, numbers),
        "units": v_unit.astype(np.int8),
        "spans": np.stack([name_start, value_end], axis=1) + start,
        "numbers": np.stack([number0, number1], axis=1) + start,
        "counts": np.bincount(key_of, minlength=len(opens)).astype(np.int64),
    }
