"""The one diagnostic for a setting written twice where it may stand once."""

from __future__ import annotations

from vhdsl.diagnostics import Diagnostic, Label, diagnostic


def given_twice(keyword: str, again, first) -> Diagnostic:
    """VH106 at ``again`` (the repeated item's span) for ``keyword``, labelling
    ``first`` (where it was first given): a motion's `duration`, a joint's `limit`, a
    constraint's `weight`, a derived motion's `from`, …"""
    return diagnostic(
        "VH106",
        f"`{keyword}` is given twice",
        again,
        label="again here",
        labels=[Label(first, "first given here")],
        help="keep one of them",
    )
