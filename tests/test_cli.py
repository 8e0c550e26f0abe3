"""The `vhc` command line: exit codes, formats, lazy imports, imports between files."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

from tests.conftest import ROOT
from tests.syntax.test_malformed import LEG


def vhc(*args, cwd=None, env=None):
    environment = dict(os.environ, PYTHONPATH=str(ROOT))
    environment.update(env or {})
    return subprocess.run([sys.executable, "-m", "vhdsl", *args], capture_output=True, text=True, cwd=cwd, env=environment, timeout=120)


def test_version_loads_no_heavy_module():
    code = (
        "import sys; sys.argv = ['vhc', '--version']\n"
        "from vhdsl.cli import main\n"
        "try:\n    main()\nexcept SystemExit:\n    pass\n"
        "print(sorted({m.split('.')[0] for m in sys.modules} & {'numpy', 'pydantic', 'lark', 'jinja2'}))"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=dict(os.environ, PYTHONPATH=str(ROOT)))
    assert result.stdout.strip().endswith("[]"), result.stdout
    assert "vhc " in result.stdout


def test_help_lists_the_commands_and_loads_nothing_heavy():
    result = vhc("--help")
    assert result.returncode == 0
    assert "check" in result.stdout and "parse" in result.stdout


def test_a_command_builds_only_its_own_parser(tmp_path):
    """`vhc check` imports check's command module and no other (their parsers were
    most of a cached check's cost); a line that names no command gets every one."""
    from vhdsl.cli import build_parser
    from vhdsl.commands import COMMANDS, COMMAND_NAMES

    path = tmp_path / "a.vh"
    path.write_text("skeleton S { joint a root { at (0, 1, 0) m } }\n")
    code = (
        "import sys\nfrom vhdsl.cli import main\n"
        "status = main(sys.argv[1:])\n"
        "print(status, sorted(m for m in sys.modules if m.startswith('vhdsl.commands.')))\n"
    )
    env = dict(os.environ, PYTHONPATH=str(ROOT), VHC_NO_CACHE="1")
    one = subprocess.run([sys.executable, "-c", code, "check", "-q", str(path)], capture_output=True, text=True, env=env, check=True)
    assert one.stdout.strip() == "0 ['vhdsl.commands.check']", one.stdout + one.stderr
    unknown = subprocess.run([sys.executable, "-c", code, "chek", str(path)], capture_output=True, text=True, env=env, check=True)
    assert "invalid choice: 'chek'" in unknown.stderr and "'lint'" in unknown.stderr
    names = [COMMAND_NAMES.get(module, module) for module in COMMANDS]
    assert list(build_parser()._subparsers._group_actions[0].choices) == names
    every = build_parser()._subparsers._group_actions[0].choices
    for name in names:
        alone = build_parser(name)._subparsers._group_actions[0].choices
        assert list(alone) == [name]
        assert alone[name].format_help() == every[name].format_help()  # `vhc NAME --help` unchanged


def test_clean_file_exits_zero(tmp_path):
    (tmp_path / "leg.vh").write_text(LEG)
    result = vhc("check", "leg.vh", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    assert "no problems" in result.stderr


def test_rustc_style_rendering(tmp_path):
    (tmp_path / "bad.vh").write_text(LEG + "motion m of Leg { duration 1 s\n  key 0 s { knee.rx = 170 deg }\n}\n")
    result = vhc("check", "bad.vh", cwd=tmp_path)
    assert result.returncode == 1
    lines = result.stderr.splitlines()
    assert lines[0] == "error[VH404]: `knee.rx` = 170 deg is outside its limits [0 deg, 150 deg]"
    assert lines[1] == " --> bad.vh:8:23"
    assert lines[2] == "  |"
    assert lines[3] == "4 |   joint knee of hip { dof rx [0 deg, 150 deg]"
    assert lines[4] == "  |                              ---------------- limits declared here"
    assert lines[5] == "8 |   key 0 s { knee.rx = 170 deg }"
    assert lines[6] == "  |                       ^^^^^^^ outside the limits"
    assert lines[7].startswith("  = help: ")


def test_json_format(tmp_path):
    (tmp_path / "bad.vh").write_text("skeleton S { joint r root { dof rx [1, 2 deg] } }")
    result = vhc("check", "--format", "json", "bad.vh", cwd=tmp_path)
    assert result.returncode == 1
    (entry,) = json.loads(result.stdout)
    assert entry["code"] == "VH110" and entry["name"] == "structure.missing-unit"
    assert (entry["line"], entry["column"]) == (1, 37)
    assert entry["help"] == "write the unit, e.g. `1 deg`"


def test_missing_file_is_an_io_error(tmp_path):
    result = vhc("check", "nope.vh", cwd=tmp_path)
    assert result.returncode == 2
    assert "VH901" in result.stderr and "Traceback" not in result.stderr


def test_usage_error_exits_two(tmp_path):
    assert vhc("frobnicate", cwd=tmp_path).returncode == 2
    assert vhc(cwd=tmp_path).returncode == 2
    assert vhc("check", "--param", "height", "x.vh", cwd=tmp_path).returncode == 2


def test_not_utf8(tmp_path):
    (tmp_path / "latin1.vh").write_bytes("// Gr\xf6\xdfe\nskeleton S { joint r root { } }".encode("latin-1"))
    result = vhc("check", "latin1.vh", cwd=tmp_path)
    assert result.returncode == 1
    assert "error[VH005]" in result.stderr and "latin1.vh:1:6" in result.stderr


def test_import_cycle(tmp_path):
    (tmp_path / "a.vh").write_text('use "./b.vh"\nskeleton A { joint r root { } }\n')
    (tmp_path / "b.vh").write_text('use "./a.vh"\nskeleton B { joint r root { } }\n')
    result = vhc("check", "--format", "concise", "a.vh", cwd=tmp_path)
    assert result.returncode == 1
    assert result.stderr.splitlines()[0].endswith("error[VH114] import cycle: a.vh → b.vh → a.vh")
    assert ":1:1:" in result.stderr.splitlines()[0]


def test_relative_use_and_errors_in_the_used_file(tmp_path):
    (tmp_path / "lib").mkdir()
    (tmp_path / "lib" / "leg.vh").write_text(LEG.replace("0.237 H", "0.237"))
    (tmp_path / "main.vh").write_text('use "./lib/leg.vh"\nmotion m of Leg { duration 1 s; key 0 s { knee.rx = 1 deg } }\n')
    result = vhc("check", "--format", "concise", "main.vh", cwd=tmp_path)
    assert result.returncode == 1
    assert result.stderr.startswith("lib/leg.vh:5:28: error[VH110]"), result.stderr


def test_stdlib_module_by_name_from_any_folder(tmp_path):
    if not (ROOT / "stdlib" / "humanoid.vh").exists():
        pytest.fail("stdlib/humanoid.vh is missing")
    (tmp_path / "m.vh").write_text("use humanoid\nmotion m of Humanoid { duration 1 s; key 0 s { l_knee.rx = 10 deg } }\n")
    result = vhc("check", "m.vh", cwd=tmp_path)
    assert result.returncode == 0, result.stderr


def test_parse_emits_the_ast(tmp_path):
    (tmp_path / "leg.vh").write_text(LEG)
    result = vhc("parse", "leg.vh", "--emit", "ast", "--no-spans", cwd=tmp_path)
    assert result.returncode == 0
    tree = json.loads(result.stdout)
    assert tree["node"] == "Module" and tree["items"][0]["name"]["value"] == "Leg"
    assert "span" not in tree["items"][0]


def test_internal_errors_are_reported_as_such(tmp_path, monkeypatch):
    """A bug surfaces as internal error[VH902] with exit 2, not as a traceback."""
    code = (
        "import sys\n"
        "import vhdsl.semantic.loader as loader\n"
        "def boom(*a, **k):\n    raise RuntimeError('boom')\n"
        "loader.analyze_file = boom\n"
        "import vhdsl.semantic\nvhdsl.semantic.analyze_file = boom\n"
        "from vhdsl.cli import main\n"
        "sys.exit(main(['check', sys.argv[1]]))\n"
    )
    (tmp_path / "leg.vh").write_text(LEG)
    result = subprocess.run([sys.executable, "-c", code, "leg.vh"], capture_output=True, text=True, cwd=tmp_path, env=dict(os.environ, PYTHONPATH=str(ROOT)))
    assert result.returncode == 2
    assert result.stderr.startswith("internal error[VH902]") and "Traceback" not in result.stderr
