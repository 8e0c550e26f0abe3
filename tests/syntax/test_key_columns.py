"""The key reader's columns (vhdsl/syntax/keys.py's read_run: a KeyRun) against what
read_key's nodes say, key by key, on generated keys in many layouts: white space only
(the byte scan), comments between tokens (the tokens' findall), either of them for
every chunk, and runs longer than a chunk."""

from __future__ import annotations

import random

import numpy as np
import pytest

from vhdsl.syntax import ast, keys
from vhdsl.syntax.keys import AXIS_NAMES, UNIT_NAMES, read_key, read_run

SPACES = ["", " ", "  ", "\t", "\n", "\r\n", "\n    "]
COMMENTS = [" // c\n", "/* c */", "/***/", " /* a\n b */ "]


def generated(rng: random.Random, count: int, comments: float) -> str:
    """``count`` keys (simple ones, and now and then one that is not), each gap white
    space or, with probability ``comments``, a comment."""

    def gap(required: bool = False) -> str:
        found = rng.choice(COMMENTS) if rng.random() < comments else rng.choice(SPACES)
        return found or (" " if required else "")

    out = []
    for _ in range(count):
        parts = [f"key{gap(True)}{rng.choice(['0', '1.5', '.25', '2e1', '3.', '1E-2', '007'])}{gap()}"]
        parts.append(rng.choice(["", f"{rng.choice(['s', 'ms', 'cycle'])}{gap(True)}", f"%{gap()}"]) + "{" + gap())
        n = rng.choice([0, 1, 1, 1, 2, 3])
        for i in range(n):
            sign = rng.choice(["", "", f"-{gap()}"])
            unit = rng.choice(["", f"{gap(True)}deg", "deg", f"{gap()}%", f"{gap(True)}rad", "cm", f"{gap(True)}H", "in"])
            number = rng.choice(["5", "0.5", "12", "1e2", "2.5E+1", ".75", "0", "1e400"])
            name = rng.choice(["pelvis", "knee", "l_hip2", "key", "e", "_x9"])
            separator = (rng.choice([";", ","]) + gap()) if i < n - 1 or rng.random() < 0.3 else ""
            parts.append(f"{name}{gap()}.{gap()}{rng.choice(AXIS_NAMES)}{gap()}={gap()}{sign}{number}{unit}{gap()}{separator}")
        if rng.random() < 0.03:
            parts.append("knee.rx = 2 * 3 deg")  # not simple: the run ends before this key
        parts.append("}")
        out.append("".join(parts) + gap())
    return "".join(out)


def expected_columns(text: str, position: int):
    """The columns read_key's nodes give, one key after the other (the reader's own
    loop before it had columns), and where the last key ends."""
    gap = __import__("re").compile(keys._GAP)
    cols = {name: [] for name in ("starts", "ends", "times", "time_units", "time_spans", "time_numbers", "first", "names", "axes", "values", "units", "spans", "numbers")}
    cols["first"].append(0)
    number = __import__("re").compile(keys._NUM)
    at, end = position, None
    while True:
        found = read_key(text, at, "t.vh")
        if found is None:
            break
        node, stop = found
        cols["starts"].append(node.span.start)
        cols["ends"].append(node.span.end)
        cols["times"].append(node.time.value)
        cols["time_units"].append(UNIT_NAMES.index(node.time.unit) if node.time.unit else -1)
        cols["time_spans"].append((node.time.span.start, node.time.span.end))
        cols["time_numbers"].append(number.match(text, node.time.span.start).end())
        for a in node.assignments:
            value = a.value.operand if isinstance(a.value, ast.Neg) else a.value
            cols["names"].append(a.target.joint.value)
            cols["axes"].append(AXIS_NAMES.index(a.target.dof))
            cols["values"].append(-value.value if isinstance(a.value, ast.Neg) else value.value)
            cols["units"].append(UNIT_NAMES.index(value.unit) if value.unit else -1)
            cols["spans"].append((a.span.start, a.span.end))
            cols["numbers"].append((value.span.start, number.match(text, value.span.start).end()))
        cols["first"].append(len(cols["names"]))
        end = stop
        at = gap.match(text, stop).end()
    return cols, end


def assert_same(run, end, text, position):
    cols, expected_end = expected_columns(text, position)
    assert end == expected_end and run.base == position and run.text == text[position:end]
    for name in ("starts", "ends", "times", "time_units", "time_spans", "time_numbers", "first", "axes", "units", "spans", "numbers"):
        assert getattr(run, name).tolist() == [list(v) if isinstance(v, tuple) else v for v in cols[name]], name
    assert np.array_equal(run.values, np.array(cols["values"], dtype=float)) and np.array_equal(np.signbit(run.values), np.signbit(cols["values"]))
    assert [run.names[j] for j in run.joints.tolist()] == cols["names"]
    assert list(run.names) == list(dict.fromkeys(cols["names"]))  # in order of first use
    assert (run.starts.dtype, run.joints.dtype, run.axes.dtype, run.units.dtype, run.time_units.dtype) == (np.int64, np.int32, np.int8, np.int8, np.int8)


@pytest.mark.parametrize("comments", [0.0, 0.02, 0.3])
@pytest.mark.parametrize("seed", range(4))
def test_columns_are_what_the_nodes_say(seed, comments, monkeypatch):
    rng = random.Random(seed * 10 + int(comments * 100))
    monkeypatch.setattr(keys, "CHUNK", rng.choice([1, 3, 7, 50]))
    text = "  " + generated(rng, 400, comments) + "}\n"
    gap = __import__("re").compile(keys._GAP)
    position, runs, longest = 2, 0, 0
    while text.startswith("key", position):
        found = read_run(text, position, "t.vh")
        if found is None:  # the key that is not simple: on after its `}`
            assert "2 * 3" in text[position : text.index("}", position)]
            position = gap.match(text, text.index("}", position) + 1).end()
            continue
        assert_same(*found, text, position)
        runs, longest = runs + 1, max(longest, len(found[0]))
        position = gap.match(text, found[1]).end()
    assert position == len(text) - 2 and runs > 3 and longest > keys.CHUNK


@pytest.mark.parametrize("seed", range(3))
def test_the_byte_scan_and_the_tokens_agree(seed, monkeypatch):
    """Every white-space-only chunk by the byte scan, and the same by the tokens."""
    rng = random.Random(500 + seed)
    text = generated(rng, 300, 0.0) + "}"
    scanned = []
    original = keys._plain_columns
    monkeypatch.setattr(keys, "_plain_columns", lambda *args: scanned.append(1) or original(*args))
    by_scan = read_run(text, 0, "t.vh")
    assert scanned
    monkeypatch.setattr(keys, "_plain_columns", lambda *args: None)
    by_tokens = read_run(text, 0, "t.vh")
    assert_same(*by_scan, text, 0)
    assert_same(*by_tokens, text, 0)


def test_a_run_starts_only_at_a_simple_key():
    assert read_run("key 1 s { knee.rx = 2 * 3 deg }", 0, "t.vh") is None
    assert read_run("joint x", 0, "t.vh") is None
    run, end = read_run("key 1 s {} key 2 s { a.rx = 1 } key 3 s { a.rx = 1 a.ry = 2 }", 0, "t.vh")
    assert len(run) == 2 and end == len("key 1 s {} key 2 s { a.rx = 1 }")
