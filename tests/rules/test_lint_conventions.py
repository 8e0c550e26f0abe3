"""`vhc lint` by ruff's conventions: the configuration nearest to each file, a broken
pyproject.toml is an error, exclude / extend-exclude / per-file-ignores, .gitignore."""

from __future__ import annotations

import subprocess
import sys

from tests.rules.test_lint_cli import vhc
from tests.rules.test_suppress import SKELETON

#: VH203 twice on line 13 (the knee's 170 deg) and once on line 8 (the hip's -150 deg).
LEG = SKELETON % {"hip": "", "knee": "", "before_knee": "", "before_dof": ""}


def tree(root, files: dict[str, str]):
    for name, text in files.items():
        path = root / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")


def findings(result) -> list[str]:
    """``path code`` of each concise line."""
    return sorted(f"{line.split(':')[0]} {line.split('[')[1].split(']')[0]}" for line in result.stdout.splitlines())


def test_each_file_gets_its_nearest_configuration(tmp_path):
    tree(
        tmp_path,
        {
            "pyproject.toml": "[tool.vhc]\nselect = ['VH2']\n",
            "top.vh": LEG,
            "team/vhc.toml": "ignore = ['VH203']\n",
            "team/leg.vh": LEG,
            "team/deeper/leg.vh": LEG,
            "other/pyproject.toml": "[project]\nname = 'x'\n",  # no [tool.vhc]: not a configuration
            "other/leg.vh": LEG,
        },
    )
    result = vhc("--format", "concise", ".", cwd=tmp_path)
    got = findings(result)
    assert got.count("top.vh VH203") == 3
    assert got.count("other/leg.vh VH203") == 3  # from the pyproject.toml above it
    assert not [f for f in got if f.startswith("team/")]
    # the same from another current folder, and for one file named directly
    assert findings(vhc("--format", "concise", "leg.vh", cwd=tmp_path / "team")) == []
    # --config names one file for every path
    explicit = vhc("--format", "concise", "--config", str(tmp_path / "pyproject.toml"), "team", cwd=tmp_path)
    assert findings(explicit).count("team/leg.vh VH203") == 3


def test_a_broken_pyproject_is_an_error(tmp_path):
    tree(tmp_path, {"pyproject.toml": "[tool.vhc\nselect = 1\n", "motions/leg.vh": LEG})
    result = vhc("motions", cwd=tmp_path)
    assert result.returncode == 2
    assert "pyproject.toml` is not valid TOML" in result.stderr and "Traceback" not in result.stderr


def test_exclude_extend_exclude_and_explicit_files(tmp_path):
    tree(
        tmp_path,
        {
            "vhc.toml": "extend-exclude = ['generated', 'motions/old_*.vh']\n",
            "generated/leg.vh": LEG,
            "motions/old_walk.vh": LEG,
            "motions/walk.vh": LEG,
            "build/lib/leg.vh": LEG,  # excluded by default, as by ruff
        },
    )
    result = vhc("--format", "concise", ".", cwd=tmp_path)
    assert {f.split()[0] for f in findings(result)} == {"motions/walk.vh"}
    assert "1 file(s)" in result.stderr
    # a file named on the command line is linted even when excluded
    assert findings(vhc("--format", "concise", "generated/leg.vh", cwd=tmp_path))
    # `exclude` replaces the defaults
    (tmp_path / "vhc.toml").write_text("exclude = []\n")
    everything = {f.split()[0] for f in findings(vhc("--format", "concise", ".", cwd=tmp_path))}
    assert everything == {"generated/leg.vh", "motions/old_walk.vh", "motions/walk.vh", "build/lib/leg.vh"}


def test_per_file_ignores(tmp_path):
    tree(
        tmp_path,
        {
            "pyproject.toml": "[tool.vhc.per-file-ignores]\n'falls/*.vh' = ['anthropometry']\n'**/stunt.vh' = ['VH203']\n",
            "falls/leg.vh": LEG,
            "a/b/stunt.vh": LEG,
            "leg.vh": LEG,
        },
    )
    assert {f.split()[0] for f in findings(vhc("--format", "concise", ".", cwd=tmp_path))} == {"leg.vh"}
    (tmp_path / "pyproject.toml").write_text("[tool.vhc.per-file-ignores]\n'*.vh' = ['VH999']\n")
    bad = vhc(".", cwd=tmp_path)
    assert bad.returncode == 2 and "`VH999` matches no rule" in bad.stderr


def test_gitignore_is_respected(tmp_path):
    subprocess.run(["git", "init", "-q", str(tmp_path)], check=True)
    tree(
        tmp_path,
        {
            ".gitignore": "out/\n*.gen.vh\n",
            "out/lib/leg.vh": LEG,
            "src/.gitignore": "!keep.gen.vh\n",
            "src/walk.gen.vh": LEG,
            "src/keep.gen.vh": LEG,
            "src/leg.vh": LEG,
        },
    )
    linted = {f.split()[0] for f in findings(vhc("--format", "concise", ".", cwd=tmp_path))}
    assert linted == {"src/keep.gen.vh", "src/leg.vh"}
    # from a subfolder, the repository's .gitignore above still counts
    assert {f.split()[0] for f in findings(vhc("--format", "concise", ".", cwd=tmp_path / "src"))} == {"keep.gen.vh", "leg.vh"}
    (tmp_path / "vhc.toml").write_text("respect-gitignore = false\n")
    assert "out/lib/leg.vh" in {f.split()[0] for f in findings(vhc("--format", "concise", ".", cwd=tmp_path))}


def test_stdin_is_configured_by_its_filename(tmp_path):
    tree(tmp_path, {"team/vhc.toml": "ignore = ['VH203']\n"})
    import os

    from tests.conftest import ROOT

    env = dict(os.environ, PYTHONPATH=str(ROOT))
    run = lambda *args: subprocess.run(  # noqa: E731
        [sys.executable, "-m", "vhdsl", "lint", "--format", "concise", *args], input=LEG, capture_output=True, text=True, cwd=tmp_path, env=env
    )
    assert run("-", "--stdin-filename", "team/leg.vh").stdout == ""
    assert run("-", "--stdin-filename", "leg.vh").stdout.count("VH203") == 3
