"""The terminal progress bar: drawn only on a terminal, only after the delay, erased
when the work ends and while something is printed; never on a pipe."""

from __future__ import annotations

import io
import time

from vhdsl import progress as progress_module
from vhdsl.progress import Progress


class Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_a_bar_is_drawn_on_a_terminal_and_erased_at_the_end(monkeypatch):
    monkeypatch.setattr(progress_module, "DELAY", 0.05)
    monkeypatch.delenv("VHC_NO_PROGRESS", raising=False)
    stream = Terminal()
    with Progress("compiling walk.bvh", stages=2, stream=stream) as bar:
        bar.step("writing x3d")
        time.sleep(0.3)
        with bar.paused():
            printed_at = len(stream.getvalue())
            stream.write("warning[VH610]: ...\n")
            time.sleep(0.25)
            assert stream.getvalue()[printed_at:] == "warning[VH610]: ...\n"  # nothing drawn meanwhile
        time.sleep(0.2)
    text = stream.getvalue()
    assert "vhc: compiling walk.bvh [############............] writing x3d" in text
    assert text.endswith("\r\x1b[2K")


def test_nothing_is_drawn_before_the_delay_or_off_a_terminal(monkeypatch):
    monkeypatch.delenv("VHC_NO_PROGRESS", raising=False)
    quick = Terminal()
    with Progress("importing x.bvh", stream=quick):
        pass
    assert quick.getvalue() == ""
    monkeypatch.setattr(progress_module, "DELAY", 0.0)
    pipe = io.StringIO()
    with Progress("importing x.bvh", stream=pipe):
        time.sleep(0.15)
    assert pipe.getvalue() == ""
