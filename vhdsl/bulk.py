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

**One command.** A stage's objects are all new when the collector comes back on, so
its first young collection walks every one of them (a second of a 5 MB `vhc check`).
While a ``vhc`` command runs (:func:`one_command`, around every command but ``lsp``
and ``view``, the servers), the end of a stage moves what is alive into the
collector's permanent generation (:func:`gc.freeze`), which no collection walks. Those
objects are still freed by reference counting; only the reference cycles among them
wait, until the command ends and gives them back to the collector
(:func:`gc.unfreeze`). A server never freezes: its edits would pile up their cycles.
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
    if _freezing:  # nested: the outer one gives the objects back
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
        if _freezing:
            gc.freeze()
        gc.enable()


__all__ = ["one_command", "paused_gc"]
