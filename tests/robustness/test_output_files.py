"""Writing outputs (``vhdsl/files.py``, ``vhc compile -o``, ``vhc fmt``): what each
kind of output path does. These run as whoever runs the tests — as root in CI, where
permission bits alone stop nothing, which is why read-only folders are refused by vhc
itself."""

from __future__ import annotations

import os
import stat
import subprocess
import sys
import threading
from pathlib import Path

import pytest

from vhdsl.cli import main
from vhdsl.files import OutputRefused, write_atomic

SKELETON = "skeleton S { joint a root { at (0, 1, 0) m; dof rx } }\n"


@pytest.fixture
def src(tmp_path) -> Path:
    path = tmp_path / "s.vh"
    path.write_text(SKELETON, encoding="utf-8")
    return path


def test_regular_file_replaced_with_its_mode(tmp_path):
    target = tmp_path / "out.txt"
    target.write_bytes(b"old")
    target.chmod(0o640)
    write_atomic(target, b"new")
    assert target.read_bytes() == b"new"
    assert stat.S_IMODE(target.stat().st_mode) == 0o640
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.txt"]  # no temporary left


def test_symlink_target_replaced_and_link_kept(tmp_path, src):
    real = tmp_path / "real" / "out.wrl"
    real.parent.mkdir()
    real.write_text("old")
    link = tmp_path / "link.wrl"
    link.symlink_to(real)
    assert main(["compile", str(src), "-o", str(link)]) == 0
    assert link.is_symlink() and os.readlink(link) == str(real)
    assert real.read_text().startswith("#VRML V2.0 utf8")


def test_fmt_through_a_symlink_keeps_the_link(tmp_path):
    real = tmp_path / "real.vh"
    real.write_text("skeleton S {joint a root {at (0,1,0) m}}\n")
    link = tmp_path / "link.vh"
    link.symlink_to(real)
    assert main(["fmt", "-q", str(link)]) == 0
    assert link.is_symlink()
    assert "joint a root {\n" in real.read_text()


def test_character_device_written_in_place(src):
    before = os.stat("/dev/null")
    assert main(["compile", str(src), "-o", "/dev/null", "--target", "vrml97"]) == 0
    after = os.stat("/dev/null")
    assert stat.S_ISCHR(after.st_mode) and after.st_rdev == before.st_rdev


def test_dev_stdout_in_a_subprocess(src):
    """`-o /dev/stdout` writes the world to standard output and leaves the device be."""
    run = subprocess.run(
        [sys.executable, "-m", "vhdsl", "compile", str(src), "-o", "/dev/stdout", "--target", "x3d"],
        capture_output=True,
    )
    assert run.returncode == 0, run.stderr
    assert run.stdout.startswith(b"<?xml")
    assert stat.S_ISCHR(os.stat("/dev/null").st_mode)


def test_fifo_written_in_place(tmp_path, src):
    fifo = tmp_path / "pipe.wrl"
    os.mkfifo(fifo)
    got = {}

    def reader():
        with open(fifo, "rb") as f:
            got["data"] = f.read()

    thread = threading.Thread(target=reader)
    thread.start()
    assert main(["compile", str(src), "-o", str(fifo)]) == 0
    thread.join(10)
    assert stat.S_ISFIFO(fifo.stat().st_mode)
    assert got["data"].startswith(b"#VRML V2.0 utf8")


def test_dash_is_standard_output(src):
    run = subprocess.run(
        [sys.executable, "-m", "vhdsl", "compile", str(src), "-o", "-", "--target", "vrml97"], capture_output=True
    )
    assert run.returncode == 0 and run.stdout.startswith(b"#VRML V2.0 utf8")
    assert not Path("-").exists()
    run = subprocess.run([sys.executable, "-m", "vhdsl", "compile", str(src), "-o", "-"], capture_output=True)
    assert run.returncode == 2 and b"--target" in run.stderr


def test_longest_legal_name(tmp_path, src):
    name = "n" * (255 - len(".wrl")) + ".wrl"
    assert main(["compile", str(src), "-o", str(tmp_path / name)]) == 0
    assert (tmp_path / name).read_text().startswith("#VRML")


def test_output_is_the_input_refused(tmp_path, src, capsys):
    before = src.read_bytes()
    assert main(["compile", str(src), "-o", str(src), "--target", "vrml97"]) == 2
    assert src.read_bytes() == before
    assert "it is the input file" in capsys.readouterr().err
    # also through another spelling of the same file, and for a used module
    other = tmp_path / "main.vh"
    other.write_text('use "./s.vh"\n')
    assert main(["compile", str(other), "-o", str(tmp_path / "." / "s.vh"), "--target", "vrml97"]) == 2
    assert src.read_bytes() == before


def test_read_only_folder_refused(tmp_path, src, capsys):
    folder = tmp_path / "ro"
    folder.mkdir()
    (folder / "old.wrl").write_text("old")
    folder.chmod(0o555)
    try:
        assert main(["compile", str(src), "-o", str(folder / "old.wrl")]) == 2
        err = capsys.readouterr().err
        assert "read-only" in err and "VH901" in err
        assert (folder / "old.wrl").read_text() == "old"
        assert sorted(p.name for p in folder.iterdir()) == ["old.wrl"]
    finally:
        folder.chmod(0o755)


def test_read_only_file_refused(tmp_path):
    target = tmp_path / "ro.txt"
    target.write_text("old")
    target.chmod(0o444)
    with pytest.raises(OutputRefused):
        write_atomic(target, b"new")
    assert target.read_text() == "old"


def test_folder_as_output_refused(tmp_path, src, capsys):
    assert main(["compile", str(src), "-o", str(tmp_path), "--target", "vrml97"]) == 2
    assert "folder" in capsys.readouterr().err


def test_failed_compile_leaves_the_output(tmp_path):
    bad = tmp_path / "bad.vh"
    bad.write_text("skeleton S { joint }")
    out = tmp_path / "out.wrl"
    out.write_text("keep")
    assert main(["compile", str(bad), "-o", str(out)]) == 1
    assert out.read_text() == "keep"
