"""The check results cache (vhdsl/semantic/results.py): a hit prints exactly what a
fresh check prints, anything the check read that changes is a miss (an edited used
module, a new module that shadows the stdlib, another working folder, other
parameters), errors are never stored, a broken entry is a miss, and a hit imports
neither numpy nor pydantic."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from vhdsl.cli import main
from vhdsl.semantic import results

ROOT = Path(__file__).resolve().parents[2]
FILES = sorted((ROOT / "examples").glob("*.vh")) + sorted((ROOT / "stdlib").glob("*.vh"))

LIMBS = """skeleton Arm {
    joint shoulder root {
        dof rx [-90 deg, 90 deg]
        segment upper { length 0.3 m }
    }
}
"""
# The motion's key is inside the limits; the edited module narrows them (a warning
# would do as well: what matters is that the answer changes).
MAIN = """use "./limbs.vh"

motion wave of Arm {
    duration 1 s
    key 0 s { shoulder.rx = 10 deg }
    key 1 s { shoulder.rx = 40 deg }
}
"""


@pytest.fixture
def folder(tmp_path, monkeypatch):
    where = tmp_path / "cache"
    monkeypatch.setenv("VHC_CACHE_DIR", str(where))
    monkeypatch.delenv("VHC_NO_CACHE", raising=False)
    monkeypatch.delenv("VHPATH", raising=False)
    return where


def entries(folder: Path) -> list[Path]:
    return sorted(folder.glob("check-*.result")) if folder.is_dir() else []


def check(capsys, *argv) -> tuple[int, str, str]:
    status = main(["check", *argv])
    out = capsys.readouterr()
    return status, out.out, out.err


@pytest.mark.parametrize("path", FILES, ids=lambda p: p.name)
def test_a_hit_prints_what_a_fresh_check_prints(folder, capsys, monkeypatch, path):
    formats = (["--format", "json"], ["--format", "concise"], [])
    monkeypatch.setenv("VHC_NO_CACHE", "check")
    fresh = [check(capsys, *f, str(path)) for f in formats]  # (exit status, stdout, stderr) each
    monkeypatch.delenv("VHC_NO_CACHE")
    assert [check(capsys, *f, str(path)) for f in formats] == fresh  # a miss, stored
    assert len(entries(folder)) == 1
    seen = []
    real = results.lookup
    monkeypatch.setattr(results, "lookup", lambda *a: seen.append(real(*a)) or seen[-1])
    assert [check(capsys, *f, str(path)) for f in formats] == fresh
    assert len(seen) == 3 and all(hit is not None for hit in seen)


ONE_FRAME = """HIERARCHY
ROOT Hips
{
  OFFSET 0 0 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT Chest
  {
    OFFSET 0 50 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    End Site
    {
      OFFSET 0 120 0
    }
  }
}
MOTION
Frames: 1
Frame Time: 0.033333
0 90 0 0 0 0 0 0 0
"""


def test_warnings_are_kept_with_their_sources(folder, capsys, tmp_path, monkeypatch):
    """A warning's source line is printed from the stored source; the import options
    are part of the key (another --unit reads other numbers)."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "one.bvh").write_text(ONE_FRAME)
    fresh = check(capsys, "one.bvh")
    assert fresh[0] == 0 and "warning[VH613]" in fresh[2] and "17 | Frames: 1" in fresh[2]
    assert len(entries(folder)) == 1
    assert check(capsys, "one.bvh") == fresh
    mm = check(capsys, "--unit", "mm", "one.bvh")
    assert len(entries(folder)) == 2 and "VH610" in mm[2]  # 17 cm tall read in mm: implausibly small


def test_an_edited_used_module_is_a_miss(folder, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "limbs.vh").write_text(LIMBS)
    (tmp_path / "main.vh").write_text(MAIN)
    assert check(capsys, "main.vh")[0] == 0
    assert check(capsys, "main.vh")[0] == 0  # a hit
    (tmp_path / "limbs.vh").write_text(LIMBS.replace("90 deg]", "20 deg]"))
    status, _, err = check(capsys, "main.vh")
    assert status == 1 and "VH404" in err and "[-90 deg, 20 deg]" in err


def test_an_edited_module_two_uses_away_is_a_miss(folder, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "limbs.vh").write_text(LIMBS)
    (tmp_path / "middle.vh").write_text('use "./limbs.vh"\n')
    (tmp_path / "main.vh").write_text('use "./middle.vh"\nskeleton Solo { joint root root { dof tx } }\n')
    assert check(capsys, "main.vh")[0] == 0
    assert check(capsys, "main.vh")[0] == 0  # a hit
    (tmp_path / "limbs.vh").write_text("skeleton Broken {\n")  # a syntax error two uses away
    status, _, err = check(capsys, "main.vh")
    assert status == 1 and "limbs.vh" in err


def test_an_edited_module_in_vhpath_is_a_miss(folder, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    lib = tmp_path / "lib"
    lib.mkdir()
    (lib / "limbs.vh").write_text(LIMBS)
    monkeypatch.setenv("VHPATH", str(lib))
    (tmp_path / "main.vh").write_text(MAIN.replace('use "./limbs.vh"', "use limbs"))
    assert check(capsys, "main.vh")[0] == 0
    assert check(capsys, "main.vh")[0] == 0  # a hit
    (lib / "limbs.vh").write_text(LIMBS.replace("90 deg]", "20 deg]"))
    status, _, err = check(capsys, "main.vh")
    assert status == 1 and "VH404" in err


def test_other_parameters_and_another_vhdsl_are_misses(folder, capsys, tmp_path, monkeypatch):
    walk = str(ROOT / "examples" / "walk.vh")
    assert check(capsys, walk)[0] == 0
    # a parameter of the wrong kind: the stored clean answer must not be given
    status, _, err = check(capsys, "--param", "height=80kg", walk)
    assert status == 1 and err and "VH" in err
    assert check(capsys, "--param", "nothing=1m", walk)[0] == 1  # VH101: no such parameter
    assert len(entries(folder)) == 1
    # the same files under another vhdsl (version or code): a fresh check, stored apart
    monkeypatch.setattr(results, "_fingerprint", results.code_fingerprint() + b"\nanother vhdsl")
    calls = []
    import vhdsl.cli

    real = vhdsl.cli.analyze_path
    monkeypatch.setattr(vhdsl.cli, "analyze_path", lambda *a, **k: calls.append(a) or real(*a, **k))
    import vhdsl.commands.check as check_command

    monkeypatch.setattr(check_command, "analyze_path", vhdsl.cli.analyze_path)
    assert check(capsys, walk)[0] == 0
    assert len(calls) == 1 and len(entries(folder)) == 2


def test_a_module_that_shadows_the_stdlib_is_a_miss(folder, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    walk = ROOT / "examples" / "walk.vh"
    (tmp_path / "walk.vh").write_bytes(walk.read_bytes())
    shadow = tmp_path / "lib"
    shadow.mkdir()
    monkeypatch.setenv("VHPATH", str(shadow))
    assert check(capsys, "walk.vh")[0] == 0
    assert check(capsys, "walk.vh")[0] == 0  # a hit
    # A humanoid of its own in $VHPATH now comes before the stdlib's: without the
    # Humanoid skeleton the walk is an error, though no file the first check read changed.
    (shadow / "humanoid.vh").write_text(LIMBS)
    status, _, err = check(capsys, "walk.vh")
    assert status == 1 and "Humanoid" in err


def test_another_folder_or_other_parameters_are_other_entries(folder, capsys, tmp_path, monkeypatch):
    (tmp_path / "a").mkdir()
    (tmp_path / "a" / "limbs.vh").write_text(LIMBS)
    (tmp_path / "a" / "main.vh").write_text(MAIN)
    monkeypatch.chdir(tmp_path)
    check(capsys, "a/main.vh")
    monkeypatch.chdir(tmp_path / "a")
    check(capsys, "main.vh")
    assert len(entries(folder)) == 2
    walk = str(ROOT / "examples" / "walk.vh")
    check(capsys, walk)
    check(capsys, "--param", "height=1.6m", walk)
    assert len(entries(folder)) == 4


def test_errors_are_not_stored_and_broken_entries_are_misses(folder, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "limbs.vh").write_text(LIMBS.replace("90 deg]", "20 deg]"))
    (tmp_path / "main.vh").write_text(MAIN)
    first = check(capsys, "main.vh")
    assert first[0] == 1 and entries(folder) == []
    assert check(capsys, "main.vh") == first
    (tmp_path / "limbs.vh").write_text(LIMBS)
    clean = check(capsys, "main.vh")
    assert clean[0] == 0
    [entry] = entries(folder)
    for broken in (b"", b"not a pickle", entry.read_bytes()[:20]):
        entry.write_bytes(broken)
        assert check(capsys, "main.vh") == clean
        [entry] = entries(folder)


def test_turned_off_or_unwritable(capsys, tmp_path, monkeypatch):
    walk = str(ROOT / "examples" / "walk.vh")
    monkeypatch.setenv("VHC_CACHE_DIR", str(tmp_path / "c"))
    for value in ("1", "check"):
        monkeypatch.setenv("VHC_NO_CACHE", value)
        assert check(capsys, walk)[0] == 0
        assert not list((tmp_path / "c").glob("check-*")) if (tmp_path / "c").exists() else True
    monkeypatch.delenv("VHC_NO_CACHE")
    blocker = tmp_path / "file"
    blocker.write_text("a file where the folder should be")
    monkeypatch.setenv("VHC_CACHE_DIR", str(blocker / "below"))
    assert check(capsys, walk)[0] == 0
    assert check(capsys, walk)[0] == 0


def test_the_cache_stays_bounded(folder, capsys, tmp_path, monkeypatch):
    monkeypatch.setattr(results, "MAX_ENTRIES", 4)
    monkeypatch.chdir(tmp_path)
    for i in range(10):
        (tmp_path / f"m{i}.vh").write_text(f"skeleton S{i} {{ joint root root {{ dof tx }} }}\n")
        assert check(capsys, f"m{i}.vh")[0] == 0
        assert len(entries(folder)) <= 4
    assert not list(folder.glob(".*.tmp"))


def test_a_hit_imports_neither_numpy_nor_pydantic(folder):
    """The point of the cache: the second check of an unchanged file imports none of
    the semantic stage, numpy, pydantic (and the AST's classes), lark or the IR."""
    env = dict(os.environ, PYTHONPATH=str(ROOT), VHC_CACHE_DIR=str(folder))
    walk = str(ROOT / "examples" / "walk.vh")
    heavy = ("numpy", "pydantic", "lark", "jinja2", "vhdsl.syntax.ast", "vhdsl.semantic.loader", "vhdsl.ir")
    code = (
        "import sys\nfrom vhdsl.cli import main\n"
        f"status = main(['check', '-q', {walk!r}])\n"
        f"print(status, sorted(m for m in {heavy!r} if m in sys.modules))\n"
    )
    cold = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    assert cold.stdout.split("\n")[0] == "0 ['lark', 'numpy', 'pydantic', 'vhdsl.semantic.loader', 'vhdsl.syntax.ast']"
    warm = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    assert warm.stdout.split("\n")[0] == "0 []"
