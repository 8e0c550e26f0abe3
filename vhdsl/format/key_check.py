"""The meaning check of key table rows printed from columns, without parsing them.

``vhc fmt`` proves its result means what its input meant by parsing both and
comparing the ASTs (:func:`vhdsl.format.check_equivalent`). In a big keyed motion
nearly all of the result is table rows the printer wrote from a run's columns
(:mod:`.key_rows`); parsing them again would cost as much as parsing the input.
Instead, for each block of such rows (keys ``a`` to ``b`` of a run, the result's
characters ``start:end``, as :func:`.printer.format_module` reports them):

1. the block and the source of those keys (``run.starts[a]`` to ``run.ends[b]``, the
   parser's own offsets) are shown to be the same tokens by :func:`same_tokens`, on
   their bytes with numpy: both hold only the characters of simple keys (no comment,
   string or frame table can be in them), the same characters once white space is
   removed (``,`` read as ``;``, a separator before ``}`` dropped: the grammar keeps
   neither), and wherever one has white space between two characters and the other
   not, one of them is ``{ } = ;`` (a token of its own), or, where the result has
   none, ``.`` or ``-`` (the DOF's dot; a sign, its own token): so no token is split
   or joined;
2. both texts are then checked as usual with each block (and its source) replaced by
   the same one-key stand-in, ``key 0 { _vhc_rows_N.rx = 0 }``: equal ASTs there, and
   equal tokens in each block, make equal ASTs of the whole (a block is whole keys of
   one motion's body, and so is its stand-in).

Anything not shown so (a block whose tokens differ, a stand-in's name already in the
text) is no verdict: the caller then parses the whole result. A printer that writes a
wrong row is caught either way (tests/format/test_key_check.py breaks one).
"""

from __future__ import annotations

import numpy as np

#: The stand-in names' prefix; a text that holds it is checked in full instead.
STAND_IN = "_vhc_rows_"


def _table(chars: bytes) -> np.ndarray:
    table = np.zeros(256, dtype=bool)
    table[list(chars)] = True
    return table


_KEY_CHARS = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_.{}=;,-+% \t\r\n\f"
_SPACE = _table(b" \t\r\n\f")
_OWN_TOKEN = _table(b"{}=;")  # single-character tokens wherever a simple key has them
_JOINS = _table(b".-")  # white space after or before them may go (`a . rx`, `- 5`)
_WORD = _table(b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_")


def _solid(data: bytes, positions: np.ndarray | None = None) -> tuple[bytes, np.ndarray, np.ndarray | None]:
    """The characters of ``data`` that are not white space, separators normalised
    (``,`` as ``;``; a separator right before ``}`` dropped); the indices in them of
    the characters with white space right before them (ascending); and the index in
    them of the character at each of ``positions`` (byte offsets of solid characters)."""
    text = np.frombuffer(data, dtype=np.uint8)
    space = _SPACE[text]
    after_space = np.zeros(len(space), dtype=bool)
    after_space[1:] = space[:-1]
    begins = np.flatnonzero(space & ~after_space)  # where each run of white space starts
    ends = np.flatnonzero(~space & after_space)  # the solid character after each
    begins = begins[: len(ends)]  # a run at the very end is before nothing
    before = np.cumsum(ends - begins)  # white space up to each run's end
    spaced = ends - before  # an index in the solid characters
    if len(space) and space[0]:
        spaced = spaced[1:]  # white space at the very start is after nothing
    indices = None
    if positions is not None:
        positions = positions[~space[positions]]
        runs = np.searchsorted(ends, positions, side="right")
        indices = positions - np.where(runs > 0, before[np.maximum(runs - 1, 0)], 0)
    solid = data.translate(None, b" \t\r\n\f").replace(b",", b";")
    if b";}" in solid:
        letters = np.frombuffer(solid, dtype=np.uint8)
        dropped = np.flatnonzero((letters[:-1] == ord(";")) & (letters[1:] == ord("}")))
        keep = np.ones(len(letters), dtype=bool)
        keep[dropped] = False
        solid = letters[keep].tobytes()
        spaced = spaced - np.searchsorted(dropped, spaced)  # indices after the dropped ones move down
        spaced = np.unique(spaced)  # a `;` between white space and `}`: one space before `}`
        if indices is not None:
            indices = indices - np.searchsorted(dropped, indices)
    return solid, spaced, indices


_TO_SPACE = bytes(32 if c in b" \t\r\n\f" else c for c in range(256))
_IS_SPACE = bytes(1 if c in b" \t\r\n\f" else 0 for c in range(256))


def _collapsed(data: bytes) -> bytes:
    """``data`` with each run of white space one space, separators normalised as in
    :func:`_solid` (where the spaces around them allow: else the caller's slower
    comparison decides)."""
    space = np.frombuffer(data.translate(_IS_SPACE), dtype=bool)
    keep = ~space
    keep[1:] |= ~space[:-1]  # a white space character right after a solid one
    text = np.frombuffer(data.translate(_TO_SPACE), dtype=np.uint8)
    out = text[keep].tobytes()
    if b"," in out:
        out = out.replace(b",", b";")
    if b";" in out:
        out = out.replace(b"; }", b" }").replace(b";}", b"}")
    return out


def same_tokens(source: bytes, printed: bytes, token_ends=None) -> bool:
    """Whether ``printed`` is the same simple keys as ``source`` (whole simple keys
    with white space between them, as a KeyRun's parse found them), token for token:
    see the module's docstring. ``token_ends``: a function giving the offsets in
    ``source`` where the parse ended a token (its numbers' ends): white space may be
    put there. False is no verdict."""
    if not source or source.translate(None, _KEY_CHARS) or printed.translate(None, _KEY_CHARS):
        return False  # a character no simple key has (a comment's `/`, a string's `"`)
    if _collapsed(source) == _collapsed(printed):
        return True  # the same text once each run of white space is one space
    solid_a, spaced_a, ends = _solid(source, None if token_ends is None else token_ends())
    solid_b, spaced_b, _ = _solid(printed)
    if solid_a != solid_b or not solid_a:
        return False
    if np.array_equal(spaced_a, spaced_b):
        return True  # white space at the same places (its amount and kind do not count)
    at = np.setxor1d(spaced_a, spaced_b, assume_unique=True)  # >= 1: nothing is before 0
    letters = np.frombuffer(solid_a, dtype=np.uint8)
    before, after = letters[at - 1], letters[at]
    removed = np.isin(at, spaced_a, assume_unique=True)  # white space in the source, none printed
    safe = _OWN_TOKEN[before] | _OWN_TOKEN[after] | (removed & (_JOINS[before] | _JOINS[after]))
    if ends is not None:
        safe |= ~removed & np.isin(at, ends)  # after a token the parse ended (`1deg`)
    return bool(safe.all())


def stand_ins(source_data: bytes, formatted: str, tables: list) -> tuple[bytes, str] | None:
    """``source_data`` and ``formatted`` with each block of ``tables`` (run, a, b,
    start, end) and its source replaced by the same stand-in key, once every block is
    shown to be its source's tokens (:func:`same_tokens`); None when one is not."""
    if not tables or STAND_IN.encode() in source_data or STAND_IN in formatted:
        return None
    inputs, outputs = [], []
    for number, (run, a, b, start, end) in enumerate(tables):
        s, e = int(run.starts[a]), int(run.ends[b])
        if start > 0 and formatted[start - 1] not in " \n":
            return None  # the block must start a token as its source does
        if s > 0 and _WORD[source_data[s - 1]]:
            return None
        try:
            printed = formatted[start:end].encode("ascii")
        except UnicodeEncodeError:
            return None
        if not same_tokens(source_data[s:e], printed, lambda: _number_ends(run, a, b)):
            return None
        stand_in = f"key 0 {{ {STAND_IN}{number}.rx = 0 }}"
        inputs.append((s, e, stand_in.encode()))
        outputs.append((start, end, stand_in))
    reduced_source, reduced = _replace(source_data, inputs, b""), _replace(formatted, outputs, "")
    return None if reduced_source is None or reduced is None else (reduced_source, reduced)


def _number_ends(run, a: int, b: int) -> np.ndarray:
    """Where the numbers of keys ``a`` to ``b`` of ``run`` end, as offsets from key
    ``a``'s start (the parse's own offsets)."""
    s, e = int(run.starts[a]), int(run.ends[b])
    numbers = np.concatenate([run.time_numbers[a : b + 1], run.numbers[run.first[a] : run.first[b + 1], 1]]) - s
    return numbers[(numbers >= 0) & (numbers < e - s)]


def _replace(text, spans: list, empty):
    """``text`` with each (start, end, new) span replaced by ``new`` (``empty``: the
    empty text of ``text``'s type); None if two spans overlap."""
    pieces, position = [], 0
    for start, end, new in sorted(spans, key=lambda span: span[0]):
        if start < position:
            return None
        pieces += [text[position:start], new]
        position = end
    pieces.append(text[position:])
    return empty.join(pieces)
