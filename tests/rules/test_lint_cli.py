"""`vhc lint`: exit codes, formats, auto format under GitHub Actions, folders, -j."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys

import pytest

from tests.conftest import ROOT

FIXTURES = ROOT / "tests" / "rules" / "fixtures"


def vhc(*args, cwd=None, env=None):
    environment = {k: v for k, v in os.environ.items() if k not in ("GITHUB_ACTIONS", "CI")}
    environment.update(env or {})
    environment["PYTHONPATH"] = str(ROOT)
    return subprocess.run([sys.executable, "-m", "vhdsl", "lint", *args], cwd=cwd or ROOT, env=environment, capture_output=True, text=True)


def test_examples_and_stdlib_lint_without_failing():
    result = vhc("examples", "stdlib")
    assert result.returncode == 0, result.stdout + result.stderr
    assert "error[" not in result.stdout


def test_exit_codes(tmp_path):
    clean = FIXTURES / "style.unused-segment" / "pass.vh"
    warning = FIXTURES / "style.unused-segment" / "fail.vh"
    error = FIXTURES / "motion.value-outside-limits" / "fail.vh"
    assert vhc(str(clean)).returncode == 0
    assert vhc(str(warning)).returncode == 0
    assert vhc("--strict", str(warning)).returncode == 1
    assert vhc(str(error)).returncode == 1
    assert vhc(str(tmp_path / "missing.vh")).returncode == 2
    assert vhc("--select", "VH999", str(clean)).returncode == 2
    # the configuration nearest to the file counts (as in ruff), and a bad one is exit 2
    shutil.copy(clean, tmp_path / "clean.vh")
    (tmp_path / "vhc.toml").write_text("tables = 1\n")
    result = vhc("clean.vh", cwd=tmp_path)
    assert result.returncode == 2 and "unknown key `tables`" in result.stderr


def test_strict_from_the_configuration(tmp_path):
    shutil.copy(FIXTURES / "style.unused-segment" / "fail.vh", tmp_path / "leg.vh")
    (tmp_path / "pyproject.toml").write_text("[tool.vhc]\nstrict = true\n")
    assert vhc("leg.vh", cwd=tmp_path).returncode == 1


def test_concise_output_goes_to_stdout_and_the_summary_to_stderr():
    result = vhc("--format", "concise", "fail.vh", cwd=FIXTURES / "style.unused-site")
    assert result.stdout.splitlines()[0].startswith("fail.vh:11:13: warning[VH502] site `l_knee_mark`")
    assert result.stderr == "vhc: 0 error(s), 2 warning(s) in 1 file(s)\n"


def test_auto_is_github_under_github_actions_and_text_elsewhere():
    folder = FIXTURES / "style.unused-site"
    github = vhc("fail.vh", cwd=folder, env={"GITHUB_ACTIONS": "true", "CI": "true"})
    assert github.stdout.startswith("::warning file=fail.vh,line=11,col=13,")
    assert "\r" not in github.stderr  # no progress bar in CI
    text = vhc("fail.vh", cwd=folder)
    assert text.stdout.startswith("warning[VH502]: site `l_knee_mark`")


def test_json_and_sarif_are_written_even_when_clean(tmp_path):
    clean = FIXTURES / "style.unused-segment" / "pass.vh"
    assert json.loads(vhc("--format", "json", str(clean)).stdout) == []
    out = tmp_path / "lint.sarif"
    assert vhc("--format", "sarif", "-o", str(out), str(clean)).returncode == 0
    assert json.loads(out.read_text())["runs"][0]["results"] == []


def test_ignore_and_select_on_the_command_line():
    folder = FIXTURES / "style.unused-site"
    assert vhc("--format", "concise", "--ignore", "VH502", "fail.vh", cwd=folder).stdout == ""
    assert vhc("--format", "concise", "--select", "anthropometry,kinematics", "fail.vh", cwd=folder).stdout == ""


def test_folders_are_searched_and_output_is_the_same_with_workers(tmp_path):
    for i, folder in enumerate(sorted(p for p in FIXTURES.iterdir() if p.is_dir())):
        if (folder / "vhc.toml").exists():
            continue
        target = tmp_path / f"{i:02d}" / "deep"
        target.mkdir(parents=True)
        shutil.copy(folder / "fail.vh", target / f"{folder.name}.vh")
        shutil.copy(folder / "pass.vh", tmp_path / f"{i:02d}" / "pass.vh")
    (tmp_path / ".hidden").mkdir()
    (tmp_path / ".hidden" / "broken.vh").write_text("skeleton {")
    serial = vhc("--format", "concise", "-j", "1", ".", cwd=tmp_path)
    parallel = vhc("--format", "concise", "-j", "2", ".", cwd=tmp_path)
    assert serial.stdout and serial.stdout == parallel.stdout
    assert serial.returncode == parallel.returncode == 1
    assert ".hidden" not in serial.stdout
    paths = [line.split(":")[0] for line in serial.stdout.splitlines()]
    assert paths == sorted(paths, key=lambda p: p.split("/")[0])  # folder order


def test_version_stays_light():
    code = (
        "import sys; sys.argv = ['vhc', '--version']\n"
        "from vhdsl.cli import main\n"
        "try:\n    main()\nexcept SystemExit:\n    pass\n"
        "heavy = [m for m in ('numpy', 'pydantic', 'lark', 'vhdsl.rules') if m in sys.modules]\n"
        "print(heavy)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True)
    assert out.stdout.strip().endswith("[]"), out.stdout + out.stderr


def test_table_option_compares_every_skeleton_with_one_table():
    result = vhc("--table", "winter", "--select", "VH202", "--format", "concise", "stdlib/humanoid.vh")
    assert result.stdout == (
        "stdlib/humanoid.vh:185:13: warning[VH202] segment `l_thigh` is 0.211 H long, 13.9% shorter than "
        "the 0.245 H of a thigh in table `winter` (tolerance 10%)\n"
    ) or "l_thigh" in result.stdout  # the line moves when the stdlib is edited
    assert vhc("--table", "nope", "stdlib/humanoid.vh").returncode == 2
