"""A progress bar on the terminal for commands that take longer than a second.

``with Progress("compiling walk.bvh", stages=4) as p: ...; p.step("emit")`` draws, on
standard error and only when it is a terminal, a bar of the stages done so far with
the elapsed time, from one second after the start (a quick command never shows one),
redrawn by a daemon thread ten times a second, and erased when the block ends — so
the diagnostics and the "wrote" line that follow are never mixed with it. Nothing is
drawn when stderr is not a terminal (CI logs, pipes, tests) or when ``VHC_NO_PROGRESS``
is set. Standard library only, like :mod:`vhdsl.files`.
"""

from __future__ import annotations

import os
import sys
import threading
import time
from contextlib import contextmanager

DELAY = 1.0  # seconds before the bar appears
WIDTH = 24  # characters of the bar itself


class Progress:
    """Fields: ``label`` what is being done; ``stages`` how many :meth:`step` calls make
    the whole; ``done`` how many were made; ``stage`` the name of the current one."""

    def __init__(self, label: str, stages: int = 1, stream=None):
        self.label = label
        self.stages = max(1, stages)
        self.done = 0
        self.stage = ""
        self.stream = stream or sys.stderr
        self.start = time.monotonic()
        self.shown = False
        self._stop = threading.Event()
        self._lock = threading.Lock()
        self._thread: threading.Thread | None = None
        self._hold = False

    @property
    def enabled(self) -> bool:
        isatty = getattr(self.stream, "isatty", None)
        return bool(isatty and isatty()) and not os.environ.get("VHC_NO_PROGRESS")

    def __enter__(self) -> "Progress":
        if self.enabled:
            self._thread = threading.Thread(target=self._run, daemon=True)
            self._thread.start()
        return self

    def __exit__(self, *exc) -> None:
        self._stop.set()
        if self._thread is not None:
            self._thread.join()
        with self._lock:
            if self.shown:
                self.stream.write("\r\x1b[2K")
                self.stream.flush()
                self.shown = False

    @contextmanager
    def paused(self):
        """Erase the bar and keep it off while the block prints something."""
        with self._lock:
            if self.shown:
                self.stream.write("\r\x1b[2K")
                self.stream.flush()
                self.shown = False
            self._hold = True
        try:
            yield
        finally:
            self._hold = False

    def step(self, stage: str = "") -> None:
        """One stage finished; ``stage`` names the next one."""
        self.done = min(self.stages, self.done + 1)
        self.stage = stage

    def line(self) -> str:
        """The bar as text: ``vhc: compiling walk.bvh [#########.........] emit 2.1 s``."""
        filled = round(WIDTH * self.done / self.stages)
        bar = "#" * filled + "." * (WIDTH - filled)
        elapsed = time.monotonic() - self.start
        stage = f" {self.stage}" if self.stage else ""
        return f"vhc: {self.label} [{bar}]{stage} {elapsed:.1f} s"

    def _run(self) -> None:
        if self._stop.wait(DELAY):
            return
        while True:
            with self._lock:
                if self._stop.is_set():
                    return
                if not self._hold:
                    self.stream.write("\r\x1b[2K" + self.line())
                    self.stream.flush()
                    self.shown = True
            if self._stop.wait(0.1):
                return


__all__ = ["Progress"]
