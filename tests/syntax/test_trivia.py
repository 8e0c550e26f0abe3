"""The comments the formatter, the suppressions and the language server read
(:func:`vhdsl.syntax.lexer.trivia`) are exactly the comments inside the gaps the lexer
skips while parsing — one lexical scanner, read once per file."""

from __future__ import annotations

import re

import pytest

from tests.conftest import ROOT, example_files
from vhdsl.source import SourceFile
from vhdsl.syntax import lexer
from vhdsl.syntax.lexer import CODE, COMMENT, SPACE, scan_trivia, trivia

FILES = sorted(example_files()) + sorted((ROOT / "stdlib").rglob("*.vh"))
HOSTILE = (
    'use "./a // not a comment /* nor this */"\n'
    "/* a block\n   over lines, with // inside */ skeleton S { // one { brace\n"
    "    joint a root { dof rx }  /* é😀 */\n}\n"
    "motion m of S {\n    rate 10 Hz\n    channels a.rx deg\n    frames {| 1 // in a table\n 2 |}\n}\n"
    "// last, no newline"
)


def lexer_comments(text: str) -> list[tuple[int, int]]:
    """Byte ranges of the comments in the gaps of the lexer's own master pattern."""
    source = SourceFile("x.vh", text)
    out, position = [], 0
    inner = re.compile(f"{lexer.LINE_COMMENT}|{lexer.BLOCK_COMMENT}")
    while position < len(text):
        found = lexer._MASTER.match(text, position)
        assert found is not None, f"the lexer stops at {position}"
        if found.lastgroup == "gap":
            for comment in inner.finditer(text, found.start(), found.end()):
                out.append((source.char_to_byte(comment.start()), source.char_to_byte(comment.end())))
        position = found.end()
    return out


@pytest.mark.parametrize("path", FILES, ids=lambda p: p.name)
def test_trivia_finds_the_lexers_comments(path):
    text = path.read_text(encoding="utf-8")
    assert [(c.start, c.end) for c in scan_trivia(text.encode("utf-8")).comments] == lexer_comments(text)


def test_trivia_of_hostile_text_and_its_mask():
    found = scan_trivia(HOSTILE.encode("utf-8"))
    assert [(c.start, c.end) for c in found.comments] == lexer_comments(HOSTILE)
    texts = [c.text for c in found.comments]
    assert texts[0].startswith("/* a block") and texts[1] == "// one { brace" and texts[-1] == "// last, no newline"
    assert not any("not a comment" in t or "in a table" in t for t in texts)
    data, mask = HOSTILE.encode("utf-8"), found.mask
    assert all(mask[i] == COMMENT for c in found.comments for i in range(c.start, c.end))
    table = data.index(b"{|")
    assert all(mask[i] == CODE for i in range(table, data.index(b"|}") + 2)), "white space inside a table is part of the token"
    assert mask[data.index(b"\nmotion")] == SPACE
    code = found.code()
    assert len(code) == len(data) and b"one { brace" not in code and b"// not a comment" in code


def test_unterminated_tokens_run_on_as_an_editor_shows_them():
    found = scan_trivia(b'key 0 s { "open string // x\n /* open comment { } ')
    assert [c.text for c in found.comments] == ["/* open comment { } "]
    assert found.opaque == [(10, 27)]  # to the end of its line


def test_trivia_is_scanned_once_per_file():
    source = SourceFile("x.vh", HOSTILE)
    assert trivia(source) is trivia(source)
