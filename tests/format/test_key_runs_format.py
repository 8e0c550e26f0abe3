"""The formatter on runs of simple keys: printed from the columns
(format/printer.py's print_KeyRun) when the run is a plain key table, else from the
nodes, the output byte for byte what the per-key path prints, and the meaning check
(format/compare.py's same_keys) telling equal runs from different ones."""

from __future__ import annotations

import random

import pytest

import vhdsl.syntax.parser as parser
from vhdsl.format import check_equivalent, format_text
from vhdsl.format.compare import same_ast
from vhdsl.format.printer import _Printer
from vhdsl.source import SourceFile
from vhdsl.syntax import ast
from vhdsl.syntax.keys import KeyRun

SKELETON = "skeleton S(height = 1.8 m) {\n  joint pelvis root { at (0, 1, 0) m; dof tx, ty, rx, ry }\n  joint knee of pelvis { at (0, -0.4, 0) m; dof rx }\n}\n"
DOFS = ["pelvis.tx", "pelvis.ty", "pelvis.rx", "pelvis.ry", "knee.rx"]


def motion(rng: random.Random, keys: int, plain: bool) -> str:
    """A keyed motion; ``plain``: every key on one line (the layout printed from the
    columns), else with comments and line breaks inside some keys too."""
    lines = ["motion m of S {\n", rng.choice(["  duration 10 s\n", "  // settings\n  duration 10 s; interpolate linear\n"])]
    for k in range(keys):
        cells = []
        for dof in rng.sample(DOFS, rng.randint(1, 3)):
            sign = rng.choice(["", "", "-", "- "])
            number = rng.choice(["0", "1.5", "12", ".25", "3.", "1e2", "007", "0.0001"])
            unit = rng.choice(["deg", " deg", " rad", " cm", "mm", " m", " H", ""])
            cells.append(f"{dof} {rng.choice(['=', ' = ', '='])}{sign}{number}{unit}")
        separator = rng.choice(["; ", ";", ", ", " ;  "])
        body = separator.join(cells) + rng.choice(["", ";", " ,"])
        if not plain and rng.random() < 0.2:
            body = body.replace(separator, separator + rng.choice(["\n      ", " /* c */ ", " // c\n"]), 1)
        time = f"{k * 0.01:.2f}".rstrip("0").rstrip(".") or "0"
        key = f"key {time}{rng.choice([' s', 's', ' %', ' ms', ''])} {{{rng.choice([' ', '', '  '])}{body}{rng.choice([' ', ''])}}}"
        end = rng.choice(["\n"] * 8 + ["\n\n", " ", "\r\n", " // after\n" if not plain else "\n"])
        lines.append(rng.choice(["  ", "    ", "\t"]) + key + end)
    lines.append(rng.choice(["}\n", "  // end\n}\n"]))
    return SKELETON + "".join(lines)


def per_key(monkeypatch):
    monkeypatch.setitem(parser._SHORTCUTS, "KEY", ("key_decl", parser._read_key))


@pytest.mark.parametrize("seed", range(10))
def test_runs_print_as_the_nodes_do(seed, monkeypatch):
    rng = random.Random(seed)
    text = motion(rng, 120, plain=seed % 2 == 0)
    printed = []
    original = _Printer.print_KeyRun
    monkeypatch.setattr(_Printer, "print_KeyRun", lambda self, run, indent: printed.append(len(run)) or original(self, run, indent))
    with_runs = format_text(text)
    assert check_equivalent(SourceFile("t.vh", text), with_runs) is None
    if seed % 2 == 0:
        assert sum(printed) == 120  # every key printed from its columns
    monkeypatch.undo()
    per_key(monkeypatch)
    assert with_runs == format_text(text)


def test_the_meaning_check_compares_runs_by_their_columns():
    def module(body: str):
        found, problems = parser.parse_source(SourceFile("t.vh", SKELETON + "motion m of S {\n" + body + "}\n"))
        assert not problems
        return found

    base = "  key 0 s { pelvis.rx = 5 deg; knee.rx = -2 deg }\n  key 1 s { pelvis.tx = 1 cm }\n"
    assert same_ast(module(base), module(base.replace("  key 1", "\n\n key 1").replace("; ", " ,")))
    for changed in [
        base.replace("5 deg", "5 rad"),
        base.replace("-2 deg", "2 deg"),
        base.replace("-2 deg", "-2.5 deg"),
        base.replace("knee.rx", "pelvis.ry"),
        base.replace("knee.rx", "knees.rx"),
        base.replace("1 s", "1 ms"),
        base.replace("key 1 s", "key 2 s"),
        base.replace(" pelvis.tx = 1 cm ", " pelvis.tx = 1 cm; knee.rx = 0 deg "),
        base.replace("-2 deg", "-0 deg").replace("1 cm", "0 cm"),
        base + "  key 2 s { pelvis.tx = 1 cm }\n",
    ]:
        assert not same_ast(module(base), module(changed)), changed
    assert not same_ast(module("  key 0 s { pelvis.rx = 0 deg }\n"), module("  key 0 s { pelvis.rx = -0 deg }\n"))


def test_the_meaning_check_takes_runs_split_otherwise_to_the_nodes():
    """Equal keys split into runs of other sizes (a value in parentheses is not a
    simple key, and its AST is that of the bare value) are equal, as the nodes say."""

    def module(body: str):
        found, problems = parser.parse_source(SourceFile("t.vh", SKELETON + "motion m of S {\n" + body + "}\n"))
        assert not problems
        return found

    keys = ["key 0 s { knee.rx = 1 deg }", "key 1 s { knee.rx = 2 deg }", "key 2 s { knee.rx = 3 deg }", "key 3 s { knee.rx = 4 deg }"]
    one, two = list(keys), list(keys)
    one[1] = one[1].replace("2 deg", "(2 deg)")
    two[2] = two[2].replace("3 deg", "(3 deg)")
    a, b = module("".join(f"  {k}\n" for k in one)), module("".join(f"  {k}\n" for k in two))
    sizes = lambda m: [len(i) if type(i) is KeyRun else "node" for i in ast.motion_items(m.items[1])]
    assert (sizes(a), sizes(b)) == ([1, "node", 2], [2, "node", 1])
    assert same_ast(a, b) and a == b
    two[3] = two[3].replace("4 deg", "5 deg")
    assert not same_ast(a, module("".join(f"  {k}\n" for k in two)))


GAPS_BETWEEN_KEYS = ["\n", "\n", "\n\n", " // after\n", "\n  // own line\n", "\n\n  // own line\n\n", " /* b */\n", "\n  /* a */ /* b */\n", "\n  /* two\n lines */\n", "\n// one\n// two\n", " // t\n\n", "\n\n\n"]


@pytest.mark.parametrize("seed", range(8))
def test_runs_with_comments_between_keys_print_as_the_nodes_do(seed, monkeypatch):
    """Comments between keys (at a key's end, on lines of their own, with blank lines
    around them) are placed by print_KeyRun as the node path places them, keys over
    several lines (odd seeds) are laid out as print_KeyDecl lays them out, and every
    key is still printed from the columns."""
    rng = random.Random(1000 + seed)
    lines = ["motion m of S {\n  duration 10 s\n  // before the keys\n"]
    for k in range(150):
        cells = [f"{dof} = {rng.choice(['', '-'])}{rng.choice(['1', '2.5', '10', '.5'])} {rng.choice(['deg', 'rad', 'cm'])}" for dof in rng.sample(DOFS, rng.randint(1, 3))]
        if seed % 2 and rng.random() < 0.4:  # over several lines, as benchmarks/lsp.py writes keys
            body = "".join(cell + (rng.choice([";\n        ", "; "]) if i < len(cells) - 1 else rng.choice(["", ";"])) for i, cell in enumerate(cells))
            opening = rng.choice([" ", "\n        "])
            lines.append(f"  key {k * 0.05:.2f} s {{{opening}{body}\n  }}" + rng.choice(GAPS_BETWEEN_KEYS))
        else:
            lines.append(f"  key {k * 0.05:.2f} s {{ {'; '.join(cells)} }}" + rng.choice(GAPS_BETWEEN_KEYS))
    lines.append("  // after the keys\n}\n")
    text = SKELETON + "".join(lines)
    printed = []
    original = _Printer.print_KeyRun
    monkeypatch.setattr(_Printer, "print_KeyRun", lambda self, run, indent: printed.append(len(run)) or original(self, run, indent))
    with_runs = format_text(text)
    assert check_equivalent(SourceFile("t.vh", text), with_runs) is None
    assert sum(printed) == 150
    monkeypatch.undo()
    per_key(monkeypatch)
    assert with_runs == format_text(text)
    assert with_runs.count("//") == text.count("//") and with_runs.count("/*") == text.count("/*")
