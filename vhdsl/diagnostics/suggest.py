"""Suggestions for diagnostics: "did you mean" for unknown names and misspelt keywords.

Shared by every stage that reports a name it does not know (syntax, semantic, rules).

Bounded by design: a :class:`Suggester` indexes its candidates once by length and by
first and last character, and compares a name with at most :data:`MAX_COMPARED` of
them (those of about its length sharing its first or last character, nearest length
first). So 10,000 misspelt names against 100,000 joints cost about 10,000 × 300
comparisons, not 10⁹. A typo that changes both the first and the last character, or
the length by more than :data:`LENGTH_SLACK`, gets no suggestion.
"""

from __future__ import annotations

import difflib
from typing import Iterable

#: How many candidates one suggestion compares at most.
MAX_COMPARED = 300
#: How much longer or shorter than the name a candidate may be.
LENGTH_SLACK = 3


class Suggester:
    """An index of candidate names for repeated "did you mean" look-ups."""

    def __init__(self, candidates: Iterable[str]):
        self.pool = sorted(set(candidates))
        self.lowered = {c.lower(): c for c in self.pool}
        self.by_key: dict[tuple, list[str]] = {}
        for c in self.pool:
            if c:
                self.by_key.setdefault(("first", c[0], len(c)), []).append(c)
                self.by_key.setdefault(("last", c[-1], len(c)), []).append(c)

    def nearby(self, name: str) -> list[str]:
        """The candidates worth comparing with ``name`` (at most MAX_COMPARED)."""
        if len(self.pool) <= MAX_COMPARED or not name:
            return self.pool
        found: dict[str, None] = {}
        for slack in range(LENGTH_SLACK + 1):
            for size in {len(name) - slack, len(name) + slack}:
                for key in (("first", name[0], size), ("last", name[-1], size)):
                    for c in self.by_key.get(key, ()):
                        found[c] = None
                        if len(found) >= MAX_COMPARED:
                            return sorted(found)
        return sorted(found)

    def suggest(self, name: str) -> str:
        """A help line suggesting the closest candidate(s), or "" when none is close."""
        close = difflib.get_close_matches(name, self.nearby(name), n=3, cutoff=0.6)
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
