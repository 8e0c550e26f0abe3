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
100,000 joints cost about 10,000 × 60 look-ups, not 10⁹ comparisons. The index is
built on the first suggestion, so a file with no unknown name never pays for it. A
name further from every candidate of a big pool gets no suggestion, and a name that
no candidate is near in length (an edit changes a length by one) is not looked up at
all: 100,000 unknown parents `missingN` among joints `eN` cost nothing each.

A diagnostic need not compute its suggestion when it is made: give it a
:func:`suggestion` (``help=suggestion(name, suggester, otherwise)``), which runs only
when the help line is read, by a renderer or the language server. Of 10,000 misspelt
names, the text formats print 200 (:data:`vhdsl.diagnostics.render.MAX_PER_FILE`).
"""

from __future__ import annotations

import difflib
from itertools import combinations
from typing import Iterable

#: Pools up to this size are compared whole; bigger ones go through the index.
MAX_COMPARED = 300
#: Names longer than this are looked up with one deletion only (two deletions cost
#: the square of the length in look-ups).
LONG_NAME = 24


class Suggester:
    """An index of candidate names for repeated "did you mean" look-ups."""

    def __init__(self, candidates: Iterable[str]):
        self.pool = sorted(set(candidates))
        self._lowered: dict[str, str] | None = None
        self._deletions: dict[str, list[str]] | None = None
        self._lengths: frozenset[int] | None = None

    @property
    def lowered(self) -> dict[str, str]:
        if self._lowered is None:
            self._lowered = {c.lower(): c for c in self.pool}
        return self._lowered

    def _index(self) -> dict[str, list[str]]:
        if self._deletions is None:
            index: dict[str, list[str]] = {}
            for c in self.pool:
                index.setdefault(c, []).append(c)
                for i in range(len(c)):  # a repeated letter files c twice: harmless
                    index.setdefault(c[:i] + c[i + 1 :], []).append(c)
            self._deletions = index
        return self._deletions

    def nearby(self, name: str) -> list[str]:
        """The candidates worth ranking against ``name``: the whole pool when it is
        small, else those the deletion index finds (see the module docstring)."""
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
        index = self._index()
        shorter = [name[:i] + name[i + 1 :] for i in range(len(name))]
        found = {c: None for v in [name, *shorter] for c in index.get(v, ())} if one_edit else {}
        if not found and two_edits:
            # nothing one edit away: try two deletions from the name, each pair of
            # positions once (n(n-1)/2 look-ups; the set found is the same either way)
            found = {c: None for i, j in combinations(range(n), 2) for c in index.get(name[:i] + name[i + 1 : j] + name[j + 1 :], ())}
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
