"""The joint tree in document order, without recursion.

A scene back end writes the tree as nested nodes: a joint's opening lines, then its
children's nodes, then its closing lines. :func:`walk` gives that order as a flat
sequence of (joint, depth, closing) — each joint once opening (before all of its
descendants) and once closing (after them) — from an explicit stack, so the depth of
a tree never meets Python's recursion limit, and the templates loop over the sequence
instead of calling a macro per level (a macro's result is a string its parent copies
again: depth × size of text for a deep chain).
"""

from __future__ import annotations

from typing import Iterator


def children_of(parents) -> dict[int, list[int]]:
    """Joint index -> its children in index order, from a parents array (−1 = root)."""
    children: dict[int, list[int]] = {}
    for j, p in enumerate(parents):
        children.setdefault(int(p), []).append(j)
    return children


def walk(children: dict[int, list[int]], roots: list[int]) -> Iterator[tuple[int, int, bool]]:
    """(joint, depth, closing) in document order: pre-order opening, post-order closing;
    ``roots`` at depth 0, children in the order ``children`` lists them."""
    stack = [(r, 0, False) for r in reversed(roots)]
    while stack:
        j, depth, closing = stack.pop()
        yield j, depth, closing
        if not closing:
            stack.append((j, depth, True))
            stack.extend((c, depth + 1, False) for c in reversed(children.get(j, ())))


__all__ = ["children_of", "walk"]
