"""The command line by the conventions users bring from ruff and clig.dev: standard
input and output, folders everywhere, one wording for a missing file, colour that
honours NO_COLOR / FORCE_COLOR, `vhc rule`, --exit-zero, --statistics, completion
scripts, and the pre-commit hooks (validated by pre-commit itself)."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from tests.conftest import ROOT
from tests.test_cli import vhc

BAD = "use humanoid\nmotion m of Humanoid { duration 1 s; key 0 s { l_knee.rx = 10 } }\n"
WALK = ROOT / "examples" / "walk.vh"


def run_stdin(args, text, cwd, env=None):
    import os

    environment = dict(os.environ, PYTHONPATH=str(ROOT), **(env or {}))
    return subprocess.run([sys.executable, "-m", "vhdsl", *args], input=text, capture_output=True, text=True, cwd=cwd, env=environment, timeout=120)


@pytest.mark.parametrize("command", ["check", "lint"])
def test_standard_input_is_named_by_stdin_filename(command, tmp_path):
    result = run_stdin([command, "-", "--stdin-filename", "moves/m.vh", "--format", "concise"], BAD, tmp_path)
    assert result.returncode == 1
    out = result.stdout + result.stderr
    assert "moves/m.vh:2:60: error[VH110]" in out, out
    plain = run_stdin([command, "-", "--format", "concise"], BAD, tmp_path)
    assert "<stdin>:2:60: error[VH110]" in plain.stdout + plain.stderr


def test_stdin_filename_resolves_relative_uses(tmp_path):
    (tmp_path / "lib").mkdir()
    (tmp_path / "lib" / "s.vh").write_text("skeleton S { joint r root { dof rx [0 deg, 10 deg] } }\n")
    text = 'use "./s.vh"\nmotion m of S { duration 1 s; key 0 s { r.rx = 5 deg } }\n'
    assert run_stdin(["check", "-", "--stdin-filename", "lib/m.vh"], text, tmp_path).returncode == 0
    assert run_stdin(["check", "-"], text, tmp_path).returncode == 1  # from the current folder: no s.vh


def test_compile_reads_stdin_and_writes_stdout(tmp_path):
    text = WALK.read_text()
    piped = run_stdin(["compile", "-", "--stdin-filename", str(WALK), "-o", "-", "--target", "x3d"], text, tmp_path)
    assert piped.returncode == 0, piped.stderr
    vhc("compile", str(WALK), "-o", "walk.x3d", cwd=tmp_path)
    written = (tmp_path / "walk.x3d").read_text()
    # the same document; only the comment naming the source file may differ
    assert piped.stdout.splitlines()[5:] == written.splitlines()[5:]
    assert piped.stdout.startswith("<?xml")
    refused = vhc("compile", str(WALK), "-o", "-", cwd=tmp_path)
    assert refused.returncode == 2 and "--target" in refused.stderr


def test_check_and_compile_take_a_folder_like_lint(tmp_path):
    checked = vhc("check", str(ROOT / "examples"))
    linted = vhc("lint", "--format", "concise", "--select", "VH0,VH1,VH40", str(ROOT / "examples"))
    assert checked.returncode == 0 == linted.returncode
    assert f"{len(list((ROOT / 'examples').glob('*.vh')))} file(s) checked" in checked.stderr
    bad = tmp_path / "tree" / "deep"
    bad.mkdir(parents=True)
    (bad / "m.vh").write_text(BAD)
    found = vhc("check", "--format", "concise", str(tmp_path / "tree"))
    assert found.returncode == 1 and "deep/m.vh:2:60: error[VH110]" in found.stderr
    out = tmp_path / "out"
    result = vhc("compile", str(ROOT / "examples"), "-o", str(out), "--target", "vrml97")
    assert result.returncode == 0, result.stderr
    assert sorted(p.name for p in out.iterdir()) == sorted(p.with_suffix(".wrl").name for p in (ROOT / "examples").glob("*.vh"))
    assert (out / "walk.wrl").read_text().startswith("#VRML V2.0 utf8")
    needs_target = vhc("compile", str(ROOT / "examples"), "-o", str(tmp_path / "o2"))
    assert needs_target.returncode == 2 and "--target" in needs_target.stderr


@pytest.mark.parametrize(
    "args",
    [["check", "nope.vh"], ["lint", "nope.vh"], ["compile", "nope.vh", "-o", "x.x3d"], ["fmt", "nope.vh"], ["info", "nope.vh"], ["fk", "nope.vh", "--fps", "10"], ["parse", "nope.vh"]],
    ids=lambda a: a[0],
)
def test_one_wording_for_a_missing_file(args, tmp_path):
    result = vhc(*args, cwd=tmp_path)
    out = result.stdout + result.stderr
    assert result.returncode == 2, out
    assert "error[VH901]: cannot read `nope.vh`: it does not exist" in out, out
    assert "= help: check the path; a relative path is read from the current folder" in out, out
    assert "Traceback" not in out


def test_colour_follows_no_color_and_force_color(tmp_path):
    (tmp_path / "bad.vh").write_text(BAD)
    forced = vhc("check", "bad.vh", cwd=tmp_path, env={"FORCE_COLOR": "1"})
    assert "\x1b[1;31merror[VH110]\x1b[0m" in forced.stderr
    both = vhc("check", "bad.vh", cwd=tmp_path, env={"FORCE_COLOR": "1", "NO_COLOR": "1"})
    assert "\x1b[" not in both.stderr
    plain = vhc("check", "bad.vh", cwd=tmp_path)  # a pipe is not a terminal
    assert "\x1b[" not in plain.stderr
    # colour changes nothing but the escapes
    import re

    assert re.sub(r"\x1b\[[0-9;]*m", "", forced.stderr) == plain.stderr
    lint = vhc("lint", "bad.vh", "--format", "text", cwd=tmp_path, env={"FORCE_COLOR": "1"})
    assert "\x1b[1;31merror[VH110]" in lint.stdout


def test_colour_decision_on_a_terminal(monkeypatch):
    from vhdsl.diagnostics.render import wants_color

    class Tty:
        def isatty(self):
            return True

    for name in ("NO_COLOR", "FORCE_COLOR", "TERM"):
        monkeypatch.delenv(name, raising=False)
    assert wants_color(Tty()) and not wants_color(sys.stderr if not sys.stderr.isatty() else object())
    monkeypatch.setenv("NO_COLOR", "1")
    assert not wants_color(Tty())
    monkeypatch.delenv("NO_COLOR")
    monkeypatch.setenv("TERM", "dumb")
    assert not wants_color(Tty())


def test_exit_zero_and_statistics(tmp_path):
    (tmp_path / "bad.vh").write_text(BAD + BAD.replace("motion m", "motion n").replace("use humanoid\n", ""))
    failing = vhc("lint", "bad.vh", "--format", "concise", cwd=tmp_path)
    assert failing.returncode == 1
    assert vhc("lint", "bad.vh", "--exit-zero", cwd=tmp_path).returncode == 0
    assert vhc("lint", "nope.vh", "--exit-zero", cwd=tmp_path).returncode == 2  # I/O errors still count
    stats = vhc("lint", "bad.vh", "--statistics", cwd=tmp_path)
    assert stats.returncode == 1
    assert stats.stdout == "2  VH110  structure.missing-unit  [error]\n"
    data = json.loads(vhc("lint", "bad.vh", "--statistics", "--format", "json", cwd=tmp_path).stdout)
    assert data == [{"code": "VH110", "name": "structure.missing-unit", "severity": "error", "count": 2}]


def test_rule_prints_the_documentation_of_docs_rules_md():
    by_code = vhc("rule", "vh203")
    assert by_code.returncode == 0
    assert by_code.stdout.startswith("# VH203\n\n`anthropometry.range-of-motion`")
    for section in ("**What it does.**", "**Why.**", "**Example.**", "**Fix.**"):
        assert section in by_code.stdout, section
    rules_md = (ROOT / "docs" / "rules.md").read_text()
    body = rules_md.split("### VH203\n\n", 1)[1].split("\n### ", 1)[0].strip()
    assert body in by_code.stdout
    assert vhc("rule", "anthropometry.range-of-motion").stdout == by_code.stdout
    unknown = vhc("rule", "VH2O3")
    assert unknown.returncode == 2 and "did you mean `VH203`" in unknown.stderr
    data = json.loads(vhc("rule", "VH110", "--format", "json").stdout)
    assert data["name"] == "structure.missing-unit" and data["url"].endswith("rules.md#vh110")


def test_bash_completion_script_completes_commands_options_and_vh_files(tmp_path):
    script = vhc("completion", "bash")
    assert script.returncode == 0
    (tmp_path / "completion.bash").write_text(script.stdout)
    (tmp_path / "walk.vh").write_text("")
    (tmp_path / "walk.txt").write_text("")

    def complete(*words):
        line = " ".join(("vhc",) + words)
        shell = (
            f"source completion.bash; COMP_WORDS=({line}); COMP_CWORD={len(words)}; "
            f"COMP_LINE='{line}'; COMP_POINT={len(line)}; _shtab_vhc; printf '%s\\n' \"${{COMPREPLY[@]}}\""
        )
        return subprocess.run(["bash", "-c", shell], capture_output=True, text=True, cwd=tmp_path, timeout=60).stdout.split()

    assert complete("li") == ["lint"]
    assert "--exit-zero" in complete("lint", "--exit")
    assert complete("check", "wa") == ["walk.vh"]
    assert vhc("completion", "zsh").stdout.startswith("#compdef vhc")


def test_pre_commit_accepts_the_hooks_and_their_entries_work(tmp_path):
    manifest = ROOT / ".pre-commit-hooks.yaml"
    valid = subprocess.run([sys.executable, "-m", "pre_commit", "validate-manifest", str(manifest)], capture_output=True, text=True, timeout=120)
    assert valid.returncode == 0, valid.stdout + valid.stderr
    text = manifest.read_text()
    hooks = [block for block in text.split("\n- id: ")[1:]]
    assert [h.splitlines()[0] for h in hooks] == ["vhc-fmt", "vhc-lint"]
    assert all("require_serial: true" in h for h in hooks)
    # What pre-commit runs: the entry followed by the staged files.
    (tmp_path / "ugly.vh").write_text("skeleton S {joint r root {}}\n")
    for hook in hooks:
        entry = next(line.split(": ", 1)[1] for line in hook.splitlines() if line.strip().startswith("entry:"))
        args = entry.split()[1:]
        assert args[0] in ("fmt", "lint")
        vhc(*args, "ugly.vh", cwd=tmp_path)
    assert (tmp_path / "ugly.vh").read_text() == "skeleton S {\n    joint r root {}\n}\n"  # vhc-fmt rewrote it
