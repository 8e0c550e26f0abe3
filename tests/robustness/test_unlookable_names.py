"""Names the system cannot even look up — longer than the file system allows, or
through a component that is a file — are files that cannot be read, in every command
and in a `use`: VH901/VH113 with a help line, never an OSError (the fuzz campaign found
`use` of a 300-letter module name ending in VH902)."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

import vhdsl
from vhdsl.diagnostics.model import CompileError

SK = "skeleton S { joint a root { at (0, 1, 0) m } }\n"


def too_long(folder, suffix=".vh") -> str:
    """A name one byte longer than the folder's file system allows."""
    return str(folder / ("n" * (os.pathconf(folder, "PC_NAME_MAX") + 1 - len(suffix)) + suffix))


def vhc(*args, cwd=None):
    run = subprocess.run([sys.executable, "-m", "vhdsl", *args], capture_output=True, text=True, cwd=cwd)
    return run.returncode, run.stdout, run.stderr


@pytest.mark.parametrize(
    "command",
    [["check"], ["lint"], ["fmt", "--check"], ["info"], ["fk", "--fps", "1"], ["compile", "-o", "OUT"], ["import"]],
)
@pytest.mark.parametrize("kind", ["too long", "under a file"])
def test_every_command_says_it_cannot_read(tmp_path, command, kind):
    (tmp_path / "file.vh").write_text(SK)
    suffix = ".bvh" if command == ["import"] else ".vh"
    name = too_long(tmp_path, suffix) if kind == "too long" else str(tmp_path / "file.vh" / ("x" + suffix))
    args = [str(tmp_path / "out.x3d") if a == "OUT" else a for a in command]
    status, out, err = vhc(*args, name)
    shown = out + err  # lint reports on stdout, as ruff does; the others on stderr
    assert status in (1, 2), shown
    assert "VH901" in shown and "cannot read" in shown and "= help:" in shown, shown
    assert "Traceback" not in shown and "VH902" not in shown
    assert not (tmp_path / "out.x3d").exists()


def test_json_output_stays_json(tmp_path):
    status, out, err = vhc("check", "--format", "json", too_long(tmp_path))
    missing = vhc("check", "--format", "json", str(tmp_path / "nothing.vh"))[0]
    assert status == missing and [d["code"] for d in json.loads(out)] == ["VH901"]


@pytest.mark.parametrize("use", ["use {long}\n", 'use "./{long}.vh"\n', "use {long}.{long}\n", 'use "./main.vh/x.vh"\n'])
def test_a_use_the_system_cannot_look_up_is_not_found(tmp_path, use):
    (tmp_path / "vhc.toml").write_text("")
    main = tmp_path / "main.vh"
    main.write_text(use.format(long="m" * (os.pathconf(tmp_path, "PC_NAME_MAX") + 1)) + SK)
    status, out, err = vhc("check", "--format", "json", str(main))
    found = json.loads(out)
    assert status == 1 and [d["code"] for d in found] == ["VH113"], err
    assert found[0]["line"] == 1 and found[0]["help"]


def test_the_api_raises_its_own_errors(tmp_path):
    with pytest.raises(FileNotFoundError):  # SourceNotFoundError is one
        vhdsl.load(str(tmp_path / "nothing.vh"))
    with pytest.raises(CompileError) as error:
        vhdsl.load(too_long(tmp_path))
    assert error.value.diagnostics[0].code == "VH901"
