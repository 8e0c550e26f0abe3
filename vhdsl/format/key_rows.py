"""The one-line rows of a key table, built from a run's columns in one numpy pass.

:meth:`vhdsl.format.printer._Printer.print_KeyRun` lays out a run of simple keys as
tables (one-line keys on consecutive lines): ``key T {`` with the times padded to the
table's widest, then the assignments, each but the last followed by ``;`` and padded to
its column's widest. :func:`key_rows` writes those rows for every key of a run at once:
each row is a sequence of pieces (the indent and ``key``, the time's number as written,
its unit, padding, ``{``, then per assignment the joint's name, ``.axis =``, the sign,
the number as written, its unit, ``;`` and padding, and ``}``), every piece a slice of
one byte pool (the file's bytes followed by the constant texts), gathered with one
index array a block of keys. No Python step per key.
"""

from __future__ import annotations

import numpy as np

from vhdsl.syntax.keys import AXIS_NAMES, UNIT_NAMES, KeyRun

#: Keys per gather: bounds the index arrays (8 bytes per output byte) of one block.
BLOCK = 65_536

_HEAD, _PER_ASSIGNMENT, _TAIL = 4, 6, 1  # pieces per key head, assignment and tail


class _Pool:
    """The byte pool: ``data`` then constant texts, each added once; ``add`` gives a
    text's offset in the pool."""

    def __init__(self, data: bytes):
        self.parts = [data]
        self.size = len(data)

    def add(self, text: bytes) -> int:
        offset = self.size
        self.parts.append(text)
        self.size += len(text)
        return offset

    def array(self) -> np.ndarray:
        return np.frombuffer(b"".join(self.parts), dtype=np.uint8)


def key_rows(run: KeyRun, data: bytes, table: np.ndarray, indent: int) -> tuple[bytes, np.ndarray]:
    """Every key of ``run`` as a one-line row of its table, each row ending in a line
    break, and where each row starts: row ``k`` is ``text[at[k]:at[k + 1] - 1]``.

    ``data``: the file's bytes (the run's numbers are read from them); ``table`` (K,)
    int64: the table each key belongs to, 0 for the first key and the same or one more
    for each next (the times' and cells' column
    widths are per table); ``indent``: spaces before ``key``. The rows are those the
    per-key layout prints (``key {time.ljust(w)} {{ {cells} }}``, each cell but the
    last with ``;`` and padded to its column), byte for byte."""
    keys, assignments = len(run), len(run.values)
    first = run.first
    key_of = np.repeat(np.arange(keys), np.diff(first))
    position = np.arange(assignments) - first[key_of]
    last = np.arange(assignments) == first[key_of + 1] - 1
    pool = _Pool(data)

    # The texts of units (" deg"), names and axes (".rx = "), by id; -1 (no unit) last.
    unit_texts = [b" " + unit.encode() for unit in UNIT_NAMES] + [b""]
    unit_at = np.array([pool.add(t) for t in unit_texts], dtype=np.int64)
    unit_len = np.array([len(t) for t in unit_texts], dtype=np.int64)
    names = [name.encode() for name in run.names]
    name_at = np.array([pool.add(n) for n in names] or [0], dtype=np.int64)
    name_len = np.array([len(n) for n in names] or [0], dtype=np.int64)
    axis_at = np.array([pool.add(b"." + a.encode() + b" = ") for a in AXIS_NAMES], dtype=np.int64)
    minus_at = pool.add(b"-")

    # Widths: each time's text, each cell's (name.axis = -number unit).
    time_start, time_end = run.time_spans[:, 0], run.time_numbers
    time_unit = run.time_units.astype(np.int64)
    time_len = time_end - time_start + unit_len[time_unit]
    table_index = table.astype(np.int64)
    table_starts = np.flatnonzero(np.diff(table_index, prepend=-1))
    time_width = np.maximum.reduceat(time_len, table_starts)
    time_pad = time_width[table_index] - time_len
    value_unit = run.units.astype(np.int64)
    sign = np.signbit(run.values).astype(np.int64)
    number_start, number_end = run.numbers[:, 0], run.numbers[:, 1]
    joints = run.joints.astype(np.int64)
    cell_len = name_len[joints] + 6 + sign + (number_end - number_start) + unit_len[value_unit]
    cell_pad = np.zeros(assignments, dtype=np.int64)
    inner = ~last
    if inner.any():
        group = table_index[key_of[inner]] * (int(position.max()) + 1) + position[inner]
        ids, inverse = np.unique(group, return_inverse=True)
        widest = np.zeros(len(ids), dtype=np.int64)
        np.maximum.at(widest, inverse.ravel(), cell_len[inner] + 1)
        cell_pad[inner] = widest[inverse.ravel()] - cell_len[inner] - 1
    spaces = int(max(time_pad.max(initial=0), cell_pad.max(initial=0)))
    head_at = pool.add(b" " * indent + b"key ")
    brace_at = pool.add(b" " * spaces + b" { ") + spaces  # pad p: from brace_at - p, p + 3 long
    semicolon_at = pool.add(b";" + b" " * (spaces + 1))  # ";", p spaces and " ": p + 2 long
    tail_at = pool.add(b" }\n")
    source = pool.array()

    # Slots: key k's pieces start at k * (HEAD + TAIL) + first[k] * PER_ASSIGNMENT.
    slots = keys * (_HEAD + _TAIL) + assignments * _PER_ASSIGNMENT
    at = np.empty(slots, dtype=np.int64)
    size = np.empty(slots, dtype=np.int64)
    key_slot = np.arange(keys) * (_HEAD + _TAIL) + first[:-1] * _PER_ASSIGNMENT
    at[key_slot], size[key_slot] = head_at, indent + 4
    at[key_slot + 1], size[key_slot + 1] = time_start, time_end - time_start
    at[key_slot + 2], size[key_slot + 2] = unit_at[time_unit], unit_len[time_unit]
    at[key_slot + 3], size[key_slot + 3] = brace_at - time_pad, time_pad + 3
    slot = key_of * (_HEAD + _TAIL) + _HEAD + np.arange(assignments) * _PER_ASSIGNMENT
    at[slot], size[slot] = name_at[joints], name_len[joints]
    at[slot + 1], size[slot + 1] = axis_at[run.axes.astype(np.int64)], 6
    at[slot + 2], size[slot + 2] = minus_at, sign
    at[slot + 3], size[slot + 3] = number_start, number_end - number_start
    at[slot + 4], size[slot + 4] = unit_at[value_unit], unit_len[value_unit]
    at[slot + 5], size[slot + 5] = semicolon_at, np.where(last, 0, cell_pad + 2)
    tail_slot = np.arange(keys) * (_HEAD + _TAIL) + _HEAD + first[1:] * _PER_ASSIGNMENT
    at[tail_slot], size[tail_slot] = tail_at, 3

    ends = np.cumsum(size)
    row_at = np.concatenate([[0], ends[tail_slot]]).astype(np.int64)
    out = []
    for k0 in range(0, keys, BLOCK):  # a block of keys at a time: bounded index arrays
        s0 = int(key_slot[k0])
        s1 = int(tail_slot[min(k0 + BLOCK, keys) - 1]) + 1
        out.append(_gather(source, at[s0:s1], size[s0:s1]))
    return b"".join(out), row_at


def _gather(source: np.ndarray, at: np.ndarray, size: np.ndarray) -> bytes:
    """The pieces ``source[at[i] : at[i] + size[i]]`` one after the other. The index
    of each output byte is a running sum: +1 a byte, and at each piece's first byte the
    jump from where the previous piece ended to where this one starts."""
    used = size > 0
    at, size = at[used].astype(np.int64), size[used]
    starts = np.cumsum(size) - size
    step = np.ones(int(starts[-1] + size[-1]), dtype=np.int32)
    jumps = at.copy()
    jumps[1:] -= at[:-1] + size[:-1] - 1
    step[starts] = jumps
    return source[np.cumsum(step, dtype=np.int32)].tobytes()
