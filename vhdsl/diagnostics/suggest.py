"""Suggestions for diagnostics: "did you mean" for unknown names and misspelt keywords.

Shared by every stage that reports a name it does not know (syntax, semantic, rules).

Bounded by design. A pool of at most :data:`MAX_COMPARED` candidates is compared
whole (difflib's ratio, cutoff 0.6, the three best). A bigger pool — the joints of a
100,000-joint skeleton — is first narrowed by a deletion index (the SymSpell idea):
each candidate is filed under itself and under every string one character shorter,
and a name looks itself up with one character deleted, or — when that finds nothing
and the name is at most :data:`LONG_NAME` long — two. That finds every candidate one
edit away (a wrong, missing or extra character, two neighbours swapped) and many two
edits away, in at most (length²) dictionary look-ups whatever the size of the pool;
only those few are ranked by difflib. So 10,000 misspelt names against
100,000 joints cost about 10,000 × 60 look-ups, not 10⁹ comparisons. A look-up of a
key is answered by bisecting the candidates one character longer, sorted from the
front and from the back (:class:`_Length`), until the look-ups have cost about as much
as indexing every deletion of those candidates, which is then done (700,000 keys for
100,000 joints, 2 CPU s): the 200 suggestions a file prints never build it, a file
with no unknown name builds nothing. A name further from every candidate of a big pool gets no suggestion, and a name that
no candidate is near in length (an edit changes a length by one) is not looked up at
all: 100,000 unknown parents `missingN` among joints `eN` cost nothing each.

A diagnostic need not compute its suggestion when it is made: give it a
:func:`suggestion` (``help=suggestion(name, suggester, otherwise)``), which runs only
when the help line is read, by a renderer or the language server. Of 10,000 misspelt
names, the text formats print 200 (:data:`vhdsl.diagnostics.render.MAX_PER_FILE`).
"""

from __future__ import annotations

import difflib
from bisect import bisect_left
from itertools import combinations
from typing import Iterable

#: Pools up to this size are compared whole; bigger ones go through the index.
MAX_COMPARED = 300
#: Names longer than this are looked up with one deletion only (two deletions cost
#: the square of the length in look-ups).
LONG_NAME = 24


class Suggester:
    """Candidate names for repeated "did you mean" look-ups. ``pool``: the candidates,
    sorted, each once (fixed when the suggester is made). What a name finds is defined
    by the deletion keys of the module docstring; how it is found (bisection or the
    index, per length) changes the cost only."""

    def __init__(self, candidates: Iterable[str]):
        self.pool = sorted(set(candidates))
        self._lowered: dict[str, str] | None = None
        self._lengths: frozenset[int] | None = None
        self._known: frozenset[str] | None = None
        self._by_length: dict[int, list[str] | _Length] | None = None

    @property
    def lowered(self) -> dict[str, str]:
        if self._lowered is None:
            self._lowered = {c.lower(): c for c in self.pool}
        return self._lowered

    def _filed(self, key: str):
        """The candidates filed under ``key``: ``key`` itself when it is one, and those
        one character longer that become ``key`` with one character deleted."""
        if self._by_length is None:
            self._known = frozenset(self.pool)
            self._by_length = {}
            for c in self.pool:  # sorted, so each group is too
                self._by_length.setdefault(len(c), []).append(c)
        longer = self._by_length.get(len(key) + 1)
        if longer.__class__ is list:  # first asked about: sorted back to front too
            longer = self._by_length[len(key) + 1] = _Length(longer)
        found = longer.filed(key) if longer is not None else []
        return [key, *found] if key in self._known else found

    def nearby(self, name: str) -> list[str]:
        """The candidates worth ranking against ``name``: the whole pool when it is
        small, else those filed under the name's deletion keys (module docstring)."""
        if len(self.pool) <= MAX_COMPARED or not name:
            return self.pool
        if self._lengths is None:
            self._lengths = frozenset(map(len, self.pool))
        # What the look-ups can find, by length: a candidate filed under `name` or one
        # of its one-deletions is 1 shorter to 1 longer; under a two-deletion, 2 or 1
        # shorter. With no candidate of such a length (`missing123` among `e1`..`e9999`)
        # the look-ups are skipped: they would find nothing.
        n, lengths = len(name), self._lengths
        one_edit = n - 1 in lengths or n in lengths or n + 1 in lengths
        two_edits = len(name) <= LONG_NAME and (n - 2 in lengths or n - 1 in lengths)
        if not one_edit and not two_edits:
            return []
        shorter = [name[:i] + name[i + 1 :] for i in range(len(name))]
        found = {c: None for v in [name, *shorter] for c in self._filed(v)} if one_edit else {}
        if not found and two_edits:
            # nothing one edit away: try two deletions from the name, each pair of
            # positions once (n(n-1)/2 look-ups; the set found is the same either way)
            found = {c: None for i, j in combinations(range(n), 2) for c in self._filed(name[:i] + name[i + 1 : j] + name[j + 1 :])}
        return sorted(found)

    def suggest(self, name: str) -> str:
        """A help line suggesting the closest candidate(s), or "" when none is close."""
        nearby = self.nearby(name)
        # difflib indexes ``name`` even for no candidate: skip it when there is none
        close = difflib.get_close_matches(name, nearby, n=3, cutoff=0.6) if nearby else []
        if not close and name.lower() in self.lowered:
            close = [self.lowered[name.lower()]]
        if not close:
            return ""
        if len(close) == 1:
            return f"did you mean `{close[0]}`?"
        return "did you mean " + ", ".join(f"`{c}`" for c in close[:-1]) + f" or `{close[-1]}`?"


class _Length:
    """The candidates of one length L, for "which of them become ``key`` (length L - 1)
    with one character deleted". Such a candidate, deleting at position i, shares
    ``key[:i]`` as a prefix and ``key[i:]`` as the end after position i: so for any
    split s it begins with ``key[:s]`` (when i >= s) or ends with ``key[s:]`` (when
    i < s). A query bisects the candidates sorted (``first``) and sorted back to
    front (``last``) at the split where those two ranges are smallest, and tests
    only what they hold. A pool whose names share long beginnings and ends
    (``a_000_b`` .. ``a_999_b``) makes the ranges big; so once the queries have cost
    as much as an index of every deletion of every candidate would, that index
    (:meth:`index`) is built and answers from then on (half as much, in fact: a
    file's every suggestion, as JSON gives them, then costs at most about 1.5 times
    the index alone). Either way the same
    candidates are found; a few queries (the 200 diagnostics a file prints) never
    pay for an index of 100,000 names."""

    __slots__ = ("first", "last", "spent", "deletions")

    def __init__(self, candidates: list[str]):
        self.first = candidates  # sorted
        self.last = sorted(c[::-1] for c in candidates)
        self.spent = 0  # work of the queries so far, in candidates' characters
        self.deletions: dict[str, list[str]] | None = None

    def filed(self, key: str) -> list[str]:
        if self.deletions is not None:
            return self.deletions.get(key, [])
        m, first, last, back = len(key), self.first, self.last, key[::-1]

        def ranges(s: int):
            return _prefixed(first, key[:s]), _prefixed(last, back[: m - s])

        # The prefix range shrinks as s grows, the suffix range grows: bisect for the
        # first s where the prefix's is the smaller; it or the s before it is within
        # twice the best split's size (log m splits tried, not m + 1).
        lo_s, hi_s = 0, m
        while lo_s < hi_s:
            mid = (lo_s + hi_s) // 2
            (a, b), (c, d) = ranges(mid)
            if b - a <= d - c:
                hi_s = mid
            else:
                lo_s = mid + 1
        tried = [ranges(s) for s in {lo_s, max(0, lo_s - 1)}]
        (lo, hi), (rlo, rhi) = min(tried, key=lambda r: (r[0][1] - r[0][0]) + (r[1][1] - r[1][0]))
        size = (hi - lo) + (rhi - rlo)
        # In the index's unit (one deletion filed): a split tried costs about 5 of them.
        self.spent += 5 * (m.bit_length() + 2) + size * (m + 1)
        if self.spent > len(first) * (m + 1) // 2:  # half the whole index: build it
            return self.index().get(key, [])
        near = set(first[lo:hi])
        near.update(r[::-1] for r in last[rlo:rhi])
        return [c for c in near if any(c[:i] + c[i + 1 :] == key for i in range(len(c)))]

    def index(self) -> dict[str, list[str]]:
        """Every candidate filed under each of its one-deletions (built once)."""
        if self.deletions is None:
            self.deletions = index = {}
            for c in self.first:
                for i in range(len(c)):  # a repeated letter files c twice: harmless
                    index.setdefault(c[:i] + c[i + 1 :], []).append(c)
        return self.deletions


def _prefixed(ordered: list[str], prefix: str) -> tuple[int, int]:
    """The range of the sorted ``ordered`` whose strings begin with ``prefix`` (a
    superset of it when the prefix ends in the last code point, which is fine here:
    what the range holds is tested one by one)."""
    if not prefix:
        return 0, len(ordered)
    lo = bisect_left(ordered, prefix)
    last = ord(prefix[-1])
    hi = bisect_left(ordered, prefix[:-1] + chr(last + 1), lo) if last < 0x10FFFF else len(ordered)
    return lo, hi


def did_you_mean(name: str, candidates: "Iterable[str] | Suggester") -> str:
    """A help line suggesting the closest candidate(s), or "" when none is close.
    Pass a :class:`Suggester` when asking about many names against the same pool."""
    suggester = candidates if isinstance(candidates, Suggester) else Suggester(candidates)
    return suggester.suggest(name)


class Suggestion:
    """``did_you_mean(name, candidates) or otherwise``, computed when called: the help
    of a diagnostic that is read only if the diagnostic is shown (see
    :class:`~vhdsl.diagnostics.model.Diagnostic`). Fields: ``name``, ``candidates``
    (a :class:`Suggester`, whose pool is fixed when it is made; any other iterable is
    copied here, so a dict that grows later does not change the answer), ``otherwise``
    (the help line when no candidate is close)."""

    __slots__ = ("name", "candidates", "otherwise")

    def __init__(self, name: str, candidates: "Iterable[str] | Suggester", otherwise: str = ""):
        self.name = name
        self.candidates = candidates if isinstance(candidates, Suggester) else tuple(candidates)
        self.otherwise = otherwise

    def __call__(self) -> str:
        return did_you_mean(self.name, self.candidates) or self.otherwise


def suggestion(name: str, candidates: "Iterable[str] | Suggester", otherwise: str = "") -> Suggestion:
    """A deferred ``did_you_mean(name, candidates) or otherwise``, for ``help=``."""
    return Suggestion(name, candidates, otherwise)
