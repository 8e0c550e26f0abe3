"""`vhc fmt` on the command line: rewrite, --check, --diff, folders, stdin, errors."""

from __future__ import annotations

import os
import subprocess
import sys

from tests.conftest import ROOT

MESSY = "skeleton S {joint a root {at end;dof rx [-1 deg,1 deg] // c\n}}\n"
TIDY = "skeleton S {\n    joint a root {\n        at end\n        dof rx [-1 deg, 1 deg]  // c\n    }\n}\n"


def vhc(*args, cwd=None, stdin=None):
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    return subprocess.run(
        [sys.executable, "-m", "vhdsl", *args], capture_output=True, text=True, cwd=cwd, env=env, input=stdin, timeout=120
    )


def test_rewrites_files_in_place_and_keeps_their_mode(tmp_path):
    path = tmp_path / "a.vh"
    path.write_text(MESSY)
    path.chmod(0o640)
    result = vhc("fmt", str(path))
    assert result.returncode == 0, result.stderr
    assert path.read_text() == TIDY
    assert path.stat().st_mode & 0o777 == 0o640
    assert "1 file(s) reformatted" in result.stderr
    assert [p.name for p in tmp_path.iterdir()] == ["a.vh"], "no temporary file is left behind"
    again = vhc("fmt", str(path))
    assert again.returncode == 0 and "0 file(s) reformatted, 1 already formatted" in again.stderr


def test_check_lists_files_that_would_change_and_writes_nothing(tmp_path):
    (tmp_path / "messy.vh").write_text(MESSY)
    (tmp_path / "tidy.vh").write_text(TIDY)
    result = vhc("fmt", "--check", str(tmp_path))
    assert result.returncode == 1
    assert result.stdout == f"would reformat {tmp_path / 'messy.vh'}\n"
    assert (tmp_path / "messy.vh").read_text() == MESSY
    assert vhc("fmt", "--check", str(tmp_path / "tidy.vh")).returncode == 0


def test_diff_prints_a_unified_diff(tmp_path):
    path = tmp_path / "a.vh"
    path.write_text(MESSY)
    result = vhc("fmt", "--diff", str(path))
    assert result.returncode == 1
    assert result.stdout.startswith(f"--- a/{path}\n+++ b/{path}\n@@")
    assert "+        dof rx [-1 deg, 1 deg]  // c\n" in result.stdout
    assert path.read_text() == MESSY


def test_a_file_with_a_syntax_error_is_reported_and_left_alone(tmp_path):
    bad, good = tmp_path / "bad.vh", tmp_path / "good.vh"
    bad.write_text("skeleton S { joint a root { dof rq } }\n")
    good.write_text(MESSY)
    result = vhc("fmt", str(bad), str(good))
    assert result.returncode == 1
    assert "error[VH001]" in result.stderr and "bad.vh:1:" in result.stderr
    assert bad.read_text() == "skeleton S { joint a root { dof rq } }\n"
    assert good.read_text() == TIDY, "the other files are still formatted"


def test_missing_file_is_an_io_error(tmp_path):
    result = vhc("fmt", str(tmp_path / "nope.vh"))
    assert result.returncode == 2 and "VH901" in result.stderr


def test_standard_input_to_standard_output():
    result = vhc("fmt", "-", stdin=MESSY)
    assert result.returncode == 0 and result.stdout == TIDY and result.stderr == ""
    assert vhc("fmt", "--check", "-", stdin=MESSY).returncode == 1
    assert vhc("fmt", "--check", "-", stdin=TIDY).returncode == 0


def test_folders_are_searched_for_vh_files_hidden_ones_skipped(tmp_path):
    (tmp_path / "sub").mkdir()
    (tmp_path / ".hidden").mkdir()
    (tmp_path / "sub" / "b.vh").write_text(MESSY)
    (tmp_path / ".hidden" / "c.vh").write_text(MESSY)
    (tmp_path / "notes.txt").write_text(MESSY)
    assert vhc("fmt", str(tmp_path)).returncode == 0
    assert (tmp_path / "sub" / "b.vh").read_text() == TIDY
    assert (tmp_path / ".hidden" / "c.vh").read_text() == MESSY
    assert (tmp_path / "notes.txt").read_text() == MESSY


def test_the_repository_files_are_formatted():
    """What CI checks: `vhc fmt --check examples stdlib`."""
    result = vhc("fmt", "--check", "examples", "stdlib", cwd=ROOT)
    assert result.returncode == 0, result.stdout + result.stderr


def test_a_result_that_would_change_the_meaning_is_not_written(tmp_path, monkeypatch):
    """The safety net: if the printer ever dropped something, the file stays as it was."""
    path = tmp_path / "a.vh"
    path.write_text(MESSY)
    code = (
        "import sys, vhdsl.format.printer as p\n"
        "real = p.format_module\n"
        "p.format_module = lambda s, m, t=None: real(s, m, t).replace('// c', '')\n"
        "from vhdsl.cli import main\n"
        f"sys.exit(main(['fmt', {str(path)!r}]))\n"
    )
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=120)
    assert result.returncode == 2
    assert "internal error[VH902]" in result.stderr and "comments differ" in result.stderr
    assert path.read_text() == MESSY
