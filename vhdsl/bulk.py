"""Working on big inputs: the cyclic garbage collector paused while a stage builds.

Parsing a file, checking it, printing it or emitting it allocates objects by the
million (AST nodes, model objects, template contexts) that all stay alive until the
stage ends. CPython's collector meanwhile runs a full collection each time the
long-lived objects grow by a quarter, and each one walks every object alive: on a
38 MB input that was 40 % of `vhc check`'s CPU time, and none of it freed anything.
:func:`paused_gc` switches the collector off for one such stage (of one file) and
back on after it; the few reference cycles the stage leaves behind are collected by
the next full collection. Nested uses are free; a collector already off (by the
caller) stays off. Standard library only: every stage may use it.

**After a stage.** A stage's objects are all new when the collector comes back on, so
its first young collection would walk every one of them (a second of a 5 MB `vhc
check`) and promote them to be walked again. The end of a stage moves them instead
(:func:`gc.freeze`, two list splices): into the oldest generation (then
:func:`gc.unfreeze`), which only a full collection walks; or, while a ``vhc`` command
runs (:func:`one_command`, around every command but the servers ``lsp`` and
``view``), into the permanent generation, which no collection walks, until the
command ends and gives them back. Frozen objects are still freed by reference
counting; only reference cycles among them wait for the collector. A process whose
own code froze objects (a pre-fork server) is left alone: nothing is moved, since
unfreezing would release its objects too.
"""

from __future__ import annotations

import gc
from contextlib import contextmanager
from typing import Iterator

_freezing = False  # inside one_command(): freeze a stage's survivors at its end


@contextmanager
def one_command() -> Iterator[None]:
    """One command of a process that runs commands (see the module docstring)."""
    global _freezing
    if _freezing or gc.get_freeze_count():  # nested, or someone else's frozen objects
        yield
        return
    _freezing = True
    try:
        yield
    finally:
        _freezing = False
        gc.unfreeze()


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
        # What the stage built goes straight past the young generations: frozen for the
        # rest of a command, else into the oldest generation (freeze, then unfreeze:
        # two list splices), where only a full collection walks it, rather than being
        # walked by the next young collection and again as it is promoted.
        if _freezing:
            gc.freeze()
        elif not gc.get_freeze_count():
            gc.freeze()
            gc.unfreeze()
        gc.enable()


__all__ = ["one_command", "paused_gc"]
