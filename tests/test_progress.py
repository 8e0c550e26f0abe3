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


def test_vhc_compile_draws_its_bar_on_a_terminal_stderr_only(monkeypatch, tmp_path, capsys):
    """On a terminal the compile shows its stages on stderr (here from the start:
    DELAY 0), erases the bar before each line it prints, and the output is the same
    bytes as without a terminal; `-o -` keeps the bar out of the document."""
    import sys

    from tests.conftest import ROOT
    from vhdsl.cli import main

    walk = ROOT / "examples" / "walk.vh"
    assert main(["compile", str(walk), "-o", str(tmp_path / "plain.x3d")]) == 0
    assert "vhc: compiling" not in capsys.readouterr().err  # not a terminal: no bar
    monkeypatch.setattr(progress_module, "DELAY", 0.0)
    monkeypatch.delenv("VHC_NO_PROGRESS", raising=False)
    slow = progress_module.Progress.step

    def step(self, stage=""):  # each stage takes long enough for the bar to be drawn
        time.sleep(0.15)
        slow(self, stage)

    monkeypatch.setattr(progress_module.Progress, "step", step)
    terminal = Terminal()
    monkeypatch.setattr(sys, "stderr", terminal)
    assert main(["compile", str(walk), "-o", str(tmp_path / "bar.x3d")]) == 0
    assert main(["compile", str(walk), "-o", "-", "--target", "x3d"]) == 0
    err = terminal.getvalue()
    assert "vhc: compiling walk.vh [" in err and "] writing x3d " in err and "] saving " in err
    # every printed line starts on an erased line, never after a bar
    for line in err.split("\n")[:-1]:
        assert "vhc: wrote" not in line or line.rsplit("\r\x1b[2K", 1)[-1].startswith("vhc: wrote"), line
    assert (tmp_path / "bar.x3d").read_bytes() == (tmp_path / "plain.x3d").read_bytes()
    document = capsys.readouterr().out
    assert document.startswith("<?xml") and "compiling" not in document and "\x1b" not in document
