"""The meaning check of key rows printed from columns (format/key_check.py): blocks of
rows shown to be their source's tokens are not parsed again, and a printer that
writes a wrong row is still caught."""

from __future__ import annotations

import os
import random
import subprocess
import sys
from pathlib import Path

import pytest

import vhdsl.format.key_rows as key_rows
from vhdsl.format import check_equivalent, format_source
from vhdsl.format.key_check import STAND_IN, same_tokens, stand_ins
from vhdsl.source import SourceFile

ROOT = Path(__file__).resolve().parents[2]
SKELETON = "skeleton S {\n  joint pelvis root { at (0, 1, 0) m; dof rx, ty }\n  joint knee of pelvis { at (0, -0.4, 0) m; dof rx }\n}\n"


INDENTS = ["  ", "\t", ""]


def keyed(rng: random.Random, keys: int) -> str:
    """A motion of one-line keys in an untidy layout (the rows are printed from columns)."""
    lines = []
    for k in range(keys):
        cells = [f"{dof}{rng.choice(['=', ' = ', ' ='])}{rng.choice(['', '-', '- '])}{rng.choice(['1', '2.5', '.5', '1e2', '3.'])}{rng.choice(['', ' deg', 'deg', ' cm'])}" for dof in rng.sample(["pelvis.rx", "pelvis.ty", "knee.rx"], rng.randint(1, 3))]
        body = rng.choice(["; ", ";", " , "]).join(cells) + rng.choice(["", ";", " ,"])
        lines.append(f"{rng.choice(INDENTS)}key {k}{rng.choice([' s', 's', ''])} {{{rng.choice(['', ' '])}{body} }}\n")
    return SKELETON + "motion m of S {\n  duration 100 s\n" + "".join(lines) + "}\n"


def formatted(text: str) -> tuple[SourceFile, str, list]:
    source = SourceFile("t.vh", text)
    tables: list = []
    out, problems = format_source(source, None, tables)
    assert not problems
    return source, out, tables


@pytest.mark.parametrize("seed", range(6))
def test_rows_printed_from_columns_are_checked_without_a_second_parse(seed):
    source, out, tables = formatted(keyed(random.Random(seed), 60))
    assert tables  # the rows were printed from the columns
    assert stand_ins(source.data, out, tables) is not None  # and shown to be the same tokens
    assert check_equivalent(source, out, tables=tables) is None
    assert check_equivalent(source, out) is None  # the full parse agrees


@pytest.mark.parametrize(
    "wrong",
    [
        lambda row: row.replace(b"pelvis", b"pelvic", 1),
        lambda row: row.replace(b"pelvis", b"pel vis", 1),
        lambda row: row.replace(b"= ", b"= -", 1),
        lambda row: row.replace(b" deg", b" rad", 1),
        lambda row: row.replace(b"key 7 ", b"key 8 ", 1),
        lambda row: row.replace(b"2.5", b"2 .5", 1),
        lambda row: row.replace(b"1e2", b"1 e2", 1),
        lambda row: row.replace(b"}\n", b"}\n  key 99 s { knee.rx = 1 }\n", 1),
    ],
)
def test_a_printer_that_writes_a_wrong_row_is_caught(wrong, monkeypatch):
    """A deliberately broken row builder: the check finds the difference (through the
    stand-ins or the full parse it falls back to), never passes it."""
    text = keyed(random.Random(3), 40).replace("key 7", "key 7 s { pelvis.rx = 1e2 deg; knee.rx = 2.5 deg } // a\n  key 7.5")
    real = key_rows.key_rows

    def broken(*args):
        rows, at = real(*args)
        changed = wrong(rows)
        assert changed != rows, "the case must change the rows"
        return changed, at  # the offsets of the real rows: the check must not trust them

    monkeypatch.setattr(key_rows, "key_rows", broken)
    source, out, tables = formatted(text)
    assert check_equivalent(source, out, tables=tables) is not None


def test_broken_rows_are_refused_by_vhc_fmt(tmp_path):
    """The safety net through the command: the file is left as it was (VH902)."""
    path = tmp_path / "a.vh"
    text = keyed(random.Random(1), 30)
    path.write_text(text)
    code = (
        "import sys, vhdsl.format.key_rows as k\n"
        "real = k.key_rows\n"
        "k.key_rows = lambda *a: (lambda r: (r[0].replace(b'knee.rx', b'knee.ry', 1), r[1]))(real(*a))\n"
        "from vhdsl.cli import main\n"
        f"sys.exit(main(['fmt', {str(path)!r}]))\n"
    )
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=120)
    assert result.returncode == 2, result.stderr
    assert "internal error[VH902]" in result.stderr
    assert path.read_text() == text


@pytest.mark.parametrize(
    ("source", "printed", "same"),
    [
        (b"key 1 s { a.rx = 1 deg }", b"key 1 s    { a.rx = 1 deg }", True),
        (b"key 1s {a.rx=-  1deg;}", b"key 1s { a.rx = -1deg }", True),
        (b"key 1 { a . rx = 1 , b.ry = 2 }\n\tkey 2 {c.tx=3}", b"key 1 { a.rx = 1; b.ry = 2 }\n  key 2 { c.tx = 3 }", True),
        (b"key 1 { a.rx = 1 }", b"key 1 { a.rx = 2 }", False),
        (b"key 1 { ab.rx = 1 }", b"key 1 { a b.rx = 1 }", False),
        (b"key 1 { a.rx = 1.5 }", b"key 1 { a.rx = 1 .5 }", False),
        (b"key 1 { a.rx = 1e5 }", b"key 1 { a.rx = 1 e5 }", False),
        (b"key 1 { a.rx = 1 deg }", b"key 1 { a.rx = 1deg }", False),  # no verdict: a full parse decides
        (b"key 1 { a.rx = 1 } key 2 { a.rx = 1 }", b"key 1 { a.rx = 1 }", False),
        (b"key 1 { a.rx = 1 /* c */ }", b"key 1 { a.rx = 1 /* c */ }", False),  # a comment: never here
    ],
)
def test_same_tokens(source, printed, same):
    assert same_tokens(source, printed) is same


def test_a_text_holding_the_stand_in_name_is_checked_in_full():
    source, out, tables = formatted(keyed(random.Random(2), 20).replace("duration 100 s", f"duration 100 s // {STAND_IN}0"))
    assert tables and stand_ins(source.data, out, tables) is None
    assert check_equivalent(source, out, tables=tables) is None
