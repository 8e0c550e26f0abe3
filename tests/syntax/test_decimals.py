"""The vectorised decimal reader of frame tables (vhdsl/syntax/decimals.py) against
Python's float(), bit for bit, and its row counts against splitting the lines."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from vhdsl.syntax import decimals
from vhdsl.syntax.decimals import read_decimals

LOCAL_BVH = sorted((Path(__file__).resolve().parents[1] / "importers" / "data").glob("*.bvh"))
# The shared captures (copies of them are in tests/importers/data); any others there too.
SHARED_BVH = [p for p in sorted(Path("/work/shared/testdata/bvh").glob("*.bvh")) if p.name not in {q.name for q in LOCAL_BVH}]


def expected(data: bytes) -> tuple[np.ndarray, np.ndarray]:
    """float() of every word, and the words per non-blank line (LF, CRLF or CR)."""
    values = np.array([float(word) for word in data.split()], dtype=np.float64)
    lines = re.split(rb"\r\n|\r|\n", data)
    counts = np.array([len(line.split()) for line in lines if line.split()], dtype=np.int64)
    return values, counts


def assert_reads_as_float(data: bytes) -> None:
    read = read_decimals(data)
    assert read is not None, data[:200]
    values, counts = read
    want, want_counts = expected(data)
    assert values.dtype == np.float64 and values.shape == want.shape
    different = np.flatnonzero(values.view(np.int64) != want.view(np.int64))
    assert different.size == 0, [(data.split()[i], values[i], want[i]) for i in different[:5]]
    assert np.array_equal(counts, want_counts)


def random_number(rng: np.random.Generator, exponents: float = 0.1, long: float = 0.1, digits: int = 12) -> str:
    """A number of the language's syntax with random shape: signs, leading and
    trailing zeros, no integer or no fraction part, exponents, long mantissas."""
    sign = rng.choice(["", "", "-", "+"])
    whole = "".join(rng.choice(list("0123456789"), size=rng.integers(0, digits)))
    fraction = "".join(rng.choice(list("0123456789"), size=rng.integers(0, digits)))
    if rng.random() < 0.15:
        whole = "0" * int(rng.integers(1, 6)) + whole
    if rng.random() < 0.15:
        fraction += "0" * int(rng.integers(1, 6))
    if rng.random() < long:  # 17 and more significant digits
        whole = "".join(rng.choice(list("123456789"), size=rng.integers(15, 25)))
    if not whole and not fraction:
        whole = "0"
    point = rng.random()
    if not fraction and point < 0.5:
        text = whole
    elif not whole:
        text = "." + fraction
    else:
        text = whole + "." + fraction
    if rng.random() < exponents:
        text += rng.choice(["e", "E"]) + rng.choice(["", "-", "+"]) + str(rng.integers(0, 330))
    return sign + text


@pytest.mark.parametrize("seed", range(6))
def test_random_numbers_read_as_float_bit_for_bit(seed, monkeypatch):
    rng = np.random.default_rng(seed)
    # Even seeds: plain decimals only (a few long ones), so that the vectorised path
    # reads the chunks -- np.fromstring must not be called; odd seeds: exponents and
    # long mantissas in every chunk, read word by word or by np.fromstring.
    exponents, long, digits = (0.0, 0.01, 7) if seed % 2 == 0 else (0.1, 0.1, 12)
    if seed % 2 == 0:
        monkeypatch.setattr(decimals, "_read_all", None)
    separators = [" ", "  ", "\t", " \t "]
    breaks = ["\n", "\r\n", "\r", "\n\n", "\n \n"]
    rows = []
    for _ in range(400):
        row = "".join(random_number(rng, exponents, long, digits) + str(rng.choice(separators)) for _ in range(rng.integers(1, 40)))
        rows.append(str(rng.choice(["", " ", "\t"])) + row + str(rng.choice(breaks)))
    assert_reads_as_float("".join(rows).encode("ascii"))


EDGES = [
    "0", "-0", "+0", "0.", ".0", "-.0", ".5", "5.", "-5.", "+.5", "00000", "-0.000",
    "1e-300", "1e308", "2.5e-324", "1e-400", "-1e-400", "1e310", "123456789012345678901234567890",
    "9007199254740993", "9007199254740992", "9007199254740991", "0.1", "0.30000000000000004",
    "1.7976931348623157e308", "4.9406564584124654e-324", "999999999999999", "9999999999999999",
    "99999999999999999", "1234567.890123456", "0.000000000000001", ".000000000000001",
    "123456789012345.", "1234567890123456.", "-12.3456", "1E5", "1e+05", "-9.23872e-007",
    "0000000000000000000001.5", "1.50000000000000000000000",
]


def test_edge_numbers_read_as_float():
    for number in EDGES:
        assert_reads_as_float(number.encode())  # alone: first and last word of the text
    assert_reads_as_float((" ".join(EDGES) + "\n" + "\t".join(EDGES) + "\r\n").encode())


@pytest.mark.parametrize("word", ["1.2.3", "--1", "1-2", "+", "-", ".", "1e", "e5", "1e+", "-.", ".e1", "1..", "1e5.5", "1+", "++1", "1ee5", "E", "1e-"])
def test_a_word_that_is_not_a_number_gives_none(word):
    assert read_decimals(word.encode()) is None
    assert read_decimals(f"1 2 3\n4 {word} 6\n".encode()) is None
    many = ("1e5 " * 50 + word + "\n").encode()  # the chunk read by np.fromstring
    assert read_decimals(many) is None


def test_small_chunks_cut_at_line_breaks_give_the_same(monkeypatch):
    rng = np.random.default_rng(3)
    text = "".join(" ".join(random_number(rng) for _ in range(rng.integers(1, 9))) + str(rng.choice(["\n", "\r\n", "\r"])) for _ in range(300))
    text += " ".join(["1.25"] * 200) + "\n"  # a line longer than a chunk
    whole = read_decimals(text.encode())
    monkeypatch.setattr(decimals, "CHUNK", 64)
    assert_reads_as_float(text.encode())
    small = read_decimals(text.encode())
    assert np.array_equal(whole[0].view(np.int64), small[0].view(np.int64)) and np.array_equal(whole[1], small[1])


def test_empty_and_blank_texts():
    for text in [b"", b" ", b"\n\n", b"\r\n \t\r"]:
        values, counts = read_decimals(text)
        assert values.size == 0 and counts.size == 0


@pytest.mark.parametrize("path", LOCAL_BVH + SHARED_BVH, ids=lambda p: p.name)
def test_real_capture_rows_read_as_float(path):
    body = re.split(rb"Frame Time:[^\n]*\n", path.read_bytes(), maxsplit=1)[1]
    assert_reads_as_float(body)
