"""Positions and printing: line ends, long lines, the per-file diagnostics limit, and
file names that cannot be printed as they are."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

from vhdsl.cli import main
from vhdsl.diagnostics import diagnostic
from vhdsl.diagnostics.render import LONG_LINE, MAX_PER_FILE, render_text
from vhdsl.source import SourceFile, Span, printable_path

BAD_LINE = "skeleton S { joint a root { at (0, 1, 0) m; dof rq } }"


@pytest.mark.parametrize("end", ["\n", "\r\n", "\r"])
def test_every_line_end_counts(end, tmp_path, capsys):
    text = end.join(["// one", "// two", "", BAD_LINE, ""])
    path = tmp_path / "f.vh"
    path.write_bytes(text.encode())
    assert main(["check", "--format", "json", str(path)]) == 1
    (d,) = json.loads(capsys.readouterr().out)
    assert (d["line"], d["column"]) == (4, BAD_LINE.index("rq") + 1)
    source = SourceFile("f", text)
    assert source.line_text(4) == BAD_LINE


def test_comment_ends_at_a_lone_cr(tmp_path, capsys):
    """In a CR-only file a `//` comment ends at the CR: the code after it is read."""
    text = "// a comment\rskeleton S { joint a root { at (0, 1, 0) m } }\r"
    path = tmp_path / "f.vh"
    path.write_bytes(text.encode())
    assert main(["info", str(path)]) == 0
    assert "S" in capsys.readouterr().out
    assert main(["fmt", "--check", "-q", str(path)]) == 1  # fmt writes LF


def test_long_line_is_cut_around_the_span():
    filler = "// " + "x" * 1_000_000
    text = "skeleton S { joint a root { at (0, 1, 0) m; dof rq } }" + " " * 500_000 + filler
    source = SourceFile("f.vh", text)
    start = text.index("rq")
    out = render_text([diagnostic("VH001", "bad", Span("f.vh", start, start + 2), help="h")], {"f.vh": source})
    assert len(out) < 2 * LONG_LINE + 400
    code_line, marker = [l for l in out.splitlines() if l.startswith(("1 |", "  |")) and l.strip(" |")][:2]
    assert "dof rq" in code_line and code_line.endswith("…")
    assert code_line.index("rq") == marker.index("^^")
    # and far into the line: cut on both sides, the caret still under the span
    far = text + " bad"
    source = SourceFile("f.vh", far)
    start = far.rindex("bad")
    out = render_text([diagnostic("VH001", "bad", Span("f.vh", start, start + 3), help="h")], {"f.vh": source})
    code_line, marker = [l for l in out.splitlines() if l.startswith(("1 |", "  |")) and l.strip(" |")][:2]
    assert "…" in code_line and code_line.index("bad") == marker.index("^^^")
    assert len(out) < 2 * LONG_LINE + 400


def test_diagnostics_per_file_limit(tmp_path):
    joints = "\n".join(f"    joint j{i} of nowhere{i} {{ at (0, 0, 0) m }}" for i in range(MAX_PER_FILE + 50))
    path = tmp_path / "many.vh"
    path.write_text(f"skeleton S {{\n    joint r root {{ at (0, 1, 0) m }}\n{joints}\n}}\n")
    run = subprocess.run([sys.executable, "-m", "vhdsl", "check", str(path)], capture_output=True, text=True)
    assert run.returncode == 1
    assert run.stderr.count("error[VH101]") == MAX_PER_FILE
    assert f"50 more diagnostic(s) in {path} not shown" in run.stderr
    run = subprocess.run([sys.executable, "-m", "vhdsl", "check", "--format", "json", str(path)], capture_output=True, text=True)
    assert len(json.loads(run.stdout)) == MAX_PER_FILE + 50  # tools get everything
    env = dict(os.environ, VHC_MAX_DIAGNOSTICS="0")
    run = subprocess.run([sys.executable, "-m", "vhdsl", "check", str(path)], capture_output=True, text=True, env=env)
    assert run.stderr.count("error[VH101]") == MAX_PER_FILE + 50 and "not shown" not in run.stderr


def test_printable_path():
    assert printable_path("plain/é.vh") == "plain/é.vh"
    assert printable_path("a\nb\tc\x1b.vh") == "a\\x0ab\\x09c\\x1b.vh"
    assert printable_path("bad\udcff.vh") == "bad\\xff.vh"


HOSTILE_NAMES = [b"new\nline.vh", b"tab\tand\x1besc.vh", b"bad\xffbyte.vh", b"dash--dash.vh"]


@pytest.mark.parametrize("name", HOSTILE_NAMES, ids=["newline", "control", "non-utf8", "dashes"])
def test_hostile_file_names(name, tmp_path):
    folder = os.fsencode(tmp_path)
    path = os.path.join(folder, name)
    with open(path, "wb") as f:
        f.write(b"skeleton S { joint a root { at (0, 1, 0) m; dof rx } }\n")
    shown = printable_path(os.fsdecode(name))
    for fmt in ("text", "concise", "json"):
        bad = os.path.join(folder, b"x" + name)
        with open(bad, "wb") as f:
            f.write(b"skeleton S { joint }")
        run = subprocess.run([sys.executable, "-m", "vhdsl", "check", "--format", fmt, bad], capture_output=True)
        assert run.returncode == 1, run.stderr
        out = (run.stdout + run.stderr).decode("utf-8")
        assert "Traceback" not in out
        if fmt == "json":
            assert json.loads(run.stdout)[0]["path"].endswith("x" + shown)
        else:
            assert "x" + shown in out
    for ext in (b".wrl", b".x3d", b".x3dv"):
        out = os.path.join(folder, b"out" + ext)
        run = subprocess.run([sys.executable, "-m", "vhdsl", "compile", path, "-o", out], capture_output=True, cwd=folder)
        assert run.returncode == 0, run.stderr
        text = open(out, "rb").read().decode("utf-8")
        assert shown in text
        if ext == b".x3d":
            import xml.dom.minidom

            xml.dom.minidom.parseString(text)  # well-formed, comments included
        else:
            # every comment stays on its line: no line starts with the name's tail
            assert not any(l.startswith(("line.vh", "and")) for l in text.splitlines())


def test_fmt_stdin_not_utf8():
    run = subprocess.run([sys.executable, "-m", "vhdsl", "fmt", "-"], input=b"skeleton S \xff {}", capture_output=True)
    assert run.returncode == 1
    assert b"error[VH005]" in run.stderr and b"Traceback" not in run.stderr
