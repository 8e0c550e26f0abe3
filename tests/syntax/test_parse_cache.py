"""The parse cache (vhdsl/syntax/cache.py): a hit is exactly a fresh parse, a changed
file is parsed again, a broken cache is a miss, and a warm `vhc check` never imports
lark or the IR."""

from __future__ import annotations

import os
import pickle
import subprocess
import sys
from pathlib import Path

import pytest

from vhdsl.semantic import analyze_file, analyze_text
from vhdsl.source import SourceFile
from vhdsl.syntax import cache
from vhdsl.syntax.parser import parse_source

ROOT = Path(__file__).resolve().parents[2]
FILES = sorted((ROOT / "examples").glob("*.vh")) + sorted((ROOT / "stdlib").glob("*.vh"))


@pytest.fixture
def folder(tmp_path, monkeypatch):
    where = tmp_path / "cache"
    monkeypatch.setenv("VHC_CACHE_DIR", str(where))
    monkeypatch.delenv("VHC_NO_CACHE", raising=False)
    return where


def entries(folder: Path) -> list[Path]:
    return sorted(folder.glob("*.pickle")) if folder.is_dir() else []


@pytest.mark.parametrize("path", FILES, ids=lambda p: p.name)
def test_a_hit_equals_a_fresh_parse(folder, path):
    source = SourceFile.read(path)
    fresh, errors = parse_source(source)
    assert fresh is not None and not errors
    first, _ = cache.parse(source)  # a miss: parsed and stored
    assert len(entries(folder)) == 1
    hit, errors = cache.parse(SourceFile.read(path))
    assert not errors
    assert hit is not first  # read back, not the same object
    assert hit == fresh
    assert hit.to_json() == fresh.to_json()  # spans included


def test_a_changed_file_is_parsed_again(folder, tmp_path):
    path = tmp_path / "m.vh"
    path.write_text("skeleton A { joint root root { dof tx } }\n")
    program, diagnostics, _ = analyze_file(path)
    assert not [d for d in diagnostics if d.is_error] and list(program.skeletons) == ["A"]
    path.write_text("skeleton B { joint root root { dof tx } }\n")
    program, diagnostics, _ = analyze_file(path)
    assert list(program.skeletons) == ["B"]
    assert len(entries(folder)) == 2
    # the same bytes shown under another path are another entry: spans carry the path
    module, _ = cache.parse(SourceFile("elsewhere.vh", path.read_text()))
    assert module.items[0].span.path == "elsewhere.vh"


def test_a_broken_entry_is_a_miss(folder, tmp_path):
    source = SourceFile.read(ROOT / "stdlib" / "humanoid.vh")
    fresh, _ = parse_source(source)
    cache.parse(source)
    (entry,) = entries(folder)
    for junk in (b"", b"not a pickle", entry.read_bytes()[:100]):
        entry.write_bytes(junk)
        module, errors = cache.parse(source)
        assert module == fresh and not errors
    # a valid pickle stored under another key is not trusted either
    entry.write_bytes(pickle.dumps(("another key", fresh)))
    assert cache._read(entry, cache.key(source.path, source.data)) is None
    assert cache.parse(source)[0] == fresh


def test_syntax_errors_and_text_in_memory_are_not_stored(folder, tmp_path):
    bad = tmp_path / "bad.vh"
    bad.write_text("skeleton A { joint }\n")
    _, diagnostics, _ = analyze_file(bad)
    assert any(d.code.startswith("VH0") for d in diagnostics)
    _, again, _ = analyze_file(bad)
    assert [d.code for d in again] == [d.code for d in diagnostics]
    analyze_text("skeleton A { joint root root { dof tx } }\n", "buffer.vh")
    assert entries(folder) == []


def test_a_big_file_is_parsed_not_cached(folder, tmp_path):
    """Reading a big file's pickled AST back is slower than parsing it: past
    cache.MAX_BYTES a file is parsed every time and never written to the cache."""
    big = tmp_path / "big.vh"
    joints = "".join(f"  joint j{i} of root {{ at (0, 0.001, 0) m; dof rx }}\n" for i in range(cache.MAX_BYTES // 40))
    big.write_text("skeleton S {\n  joint root root { dof rx }\n" + joints + "}\n")
    assert big.stat().st_size > cache.MAX_BYTES
    module, problems = cache.parse(SourceFile.read(big))
    assert module is not None and not problems and entries(folder) == []
    small = ROOT / "stdlib" / "humanoid.vh"
    assert cache.parse(SourceFile.read(small))[0] is not None and len(entries(folder)) == 1


def test_turned_off_or_unwritable(monkeypatch, tmp_path):
    source = SourceFile.read(ROOT / "examples" / "walk.vh")
    fresh, _ = parse_source(source)
    monkeypatch.setenv("VHC_CACHE_DIR", str(tmp_path / "c"))
    monkeypatch.setenv("VHC_NO_CACHE", "1")
    assert cache.parse(source)[0] == fresh
    assert not (tmp_path / "c").exists()
    monkeypatch.delenv("VHC_NO_CACHE")
    blocker = tmp_path / "file"
    blocker.write_text("a file where the folder should be")
    monkeypatch.setenv("VHC_CACHE_DIR", str(blocker / "below"))
    assert cache.parse(source)[0] == fresh
    # no home folder to find (HOME unset, no passwd entry): parsed, not cached
    monkeypatch.delenv("VHC_CACHE_DIR")
    monkeypatch.delenv("XDG_CACHE_HOME", raising=False)

    def no_home():
        raise RuntimeError("Could not determine home directory.")

    monkeypatch.setattr(Path, "home", staticmethod(no_home))
    assert cache.parse(source)[0] == fresh


def test_the_cache_stays_bounded(folder, monkeypatch, tmp_path):
    monkeypatch.setattr(cache, "MAX_ENTRIES", 8)
    for i in range(20):
        cache.parse(SourceFile(f"m{i}.vh", f"skeleton S{i} {{ joint root root {{ dof tx }} }}\n"))
        assert len(entries(folder)) <= 8
    assert not list(folder.glob(".*.tmp"))


def test_a_warm_check_imports_neither_lark_nor_the_ir(folder):
    """With the parse cache warm (and the check results cache off, so that the file
    is checked), `vhc check walk.vh` imports neither lark nor the parser nor the IR nor
    jinja2, nor what walk.vh does not use: the constraints, composition and the
    foreign-file importers."""
    env = dict(os.environ, PYTHONPATH=str(ROOT), VHC_CACHE_DIR=str(folder), VHC_NO_CACHE="check")
    walk = str(ROOT / "examples" / "walk.vh")
    unneeded = (
        "lark",
        "vhdsl.ir",
        "vhdsl.syntax.parser",
        "jinja2",
        "vhdsl.semantic.constraints",
        "vhdsl.semantic.compose",
        "vhdsl.importers.bvh",
        "vhdsl.importers.hanim",
        "vhdsl.rules",
        "vhdsl.format",
    )
    code = (
        "import sys\nfrom vhdsl.cli import main\n"
        f"status = main(['check', '-q', {walk!r}])\n"
        f"print(status, sorted(m for m in {unneeded!r} if m in sys.modules))\n"
    )
    cold = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    assert cold.stdout.split("\n")[0] == "0 ['lark', 'vhdsl.syntax.parser']"
    assert len(entries(folder)) == 2  # walk.vh and the stdlib humanoid it uses
    warm = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    assert warm.stdout.split("\n")[0] == "0 []"
