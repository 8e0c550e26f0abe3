"""Working on big inputs: the cyclic garbage collector paused while a stage builds.

Parsing a file, checking it, printing it or emitting it allocates objects by the
million (AST nodes, model objects, template contexts) that all stay alive until the
stage ends. CPython's collector meanwhile runs a full collection each time the
long-lived objects grow by a quarter, and each one walks every object alive: on a
38 MB input that was 40 % of `vhc check`'s CPU time, and none of it freed anything.
:func:`paused_gc` switches the collector off for one such stage (of one file) and
back on after it; the few reference cycles the stage leaves behind are collected by
the next collection after it. Nested uses are free; a collector already off (by the
caller) stays off. Standard library only: every stage may use it.
"""

from __future__ import annotations

import gc
from contextlib import contextmanager
from typing import Iterator


@contextmanager
def paused_gc() -> Iterator[None]:
    """No cyclic garbage collection inside the block (reference counting goes on)."""
    if not gc.isenabled():
        yield
        return
    gc.disable()
    try:
        yield
    finally:
        gc.enable()


__all__ = ["paused_gc"]
