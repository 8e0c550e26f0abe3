"""The lexer: one C-level regex scan per token, classified by the parser's state.

lark's own contextual lexer tries a regex per ignored gap and per token and rebuilds
tokens through several layers; for .vh that was about half of the parse time. This
lexer matches one master pattern per token (gaps, comments, numbers, words,
punctuation, strings and frame tables are alternatives of it) and decides the type of
a word from what the LALR state accepts, which is what the contextual lexer did:

* a word equal to a keyword (`joint`, `of`, `root`, ...) is that keyword where the
  parser accepts it, and a name elsewhere — so keywords are whole words and are not
  reserved where a name is expected;
* a unit word (`m`, `deg`, `H`, ...) is a UNIT where a unit may follow; likewise DOF
  axes, DH parameter names, gyration references, `loop`/`once` and interpolations
  where the grammar's word terminals are accepted;
* anything else is a NAME, and the parser reports it if it does not fit.

Errors are lark's own exceptions (UnexpectedCharacters with the accepted terminals),
so :mod:`vhdsl.syntax.errors` words them as before.
"""

from __future__ import annotations

import re
from typing import NamedTuple

from lark import Token
from lark.exceptions import UnexpectedCharacters
from lark.lexer import Lexer

# Word terminals of the grammar: (terminal, its words). Checked against the grammar by
# tests/syntax/test_lexer.py, so the two cannot drift apart.
WORD_TERMINALS = (
    ("UNIT", frozenset({"m", "cm", "mm", "in", "deg", "rad", "s", "ms", "kg", "Hz", "H", "BM", "cycle"})),
    ("DOF_AXIS", frozenset({"rx", "ry", "rz", "tx", "ty", "tz"})),
    ("DH_NAME", frozenset({"a", "alpha", "d", "theta"})),
    ("GYRATION_REF", frozenset({"com", "proximal", "distal"})),
    ("LOOP", frozenset({"loop", "once"})),
    ("INTERPOLATION", frozenset({"step", "linear", "slerp", "bspline"})),
    ("CARRY", frozenset({"all", "position", "none"})),
    ("RELATIVE", frozenset({"first", "rest"})),
)

# The tokens that hide other text: comments, frame tables and strings. The master
# pattern and :func:`trivia` are built from these same pieces, so the parser, the
# formatter and the suppressions agree on where a comment is.
LINE_COMMENT = r"//[^\r\n]*"
BLOCK_COMMENT = r"/\*(?:.|\n)*?\*/"
FRAME_TABLE = r"\{\|[^|]*\|\}"
STRING = r'"[^"\\\n]*(?:\\.[^"\\\n]*)*"'

_MASTER = re.compile(
    rf"""
      (?P<gap>(?:[ \t\r\n\f\ufeff]|{LINE_COMMENT}|{BLOCK_COMMENT})+)
    | (?P<table>{FRAME_TABLE})
    | (?P<number>(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?)
    | (?P<word>[A-Za-z_][A-Za-z0-9_]*)
    | (?P<string>{STRING})
    | (?P<punct>[{{}}()\[\],;.=+\-*/%])
    """,
    re.VERBOSE,
)


class VhLexer(Lexer):
    """A lark lexer (future interface 2: it sees the parser state)."""

    __future_interface__ = 2

    def __init__(self, lexer_conf):
        self.keywords: dict[str, str] = {}
        self.punctuation: dict[str, str] = {}
        for terminal in lexer_conf.terminals:
            pattern = terminal.pattern
            if pattern.type == "str":
                target = self.keywords if pattern.value[:1].isalpha() else self.punctuation
                target[pattern.value] = terminal.name
        self.punctuation["%"] = "UNIT"
        self._accepts: dict[int, frozenset[str]] = {}

    def _accepted(self, parser_state) -> frozenset[str]:
        position = parser_state.position
        accepts = self._accepts.get(position)
        if accepts is None:
            accepts = frozenset(parser_state.parse_conf.parse_table.states[position])
            self._accepts[position] = accepts
        return accepts

    def lex(self, lexer_state, parser_state):
        text = lexer_state.text
        if not isinstance(text, str):  # a lark TextSlice
            text = text.text

        def fail(position):
            raise UnexpectedCharacters(text, position, 0, 0, allowed=self._accepted(parser_state), state=parser_state)

        return scan(text, lambda: self._accepted(parser_state), self.keywords, self.punctuation, fail)


_new_token = str.__new__


def scan(text: str, accepted, keywords: dict[str, str], punctuation: dict[str, str], fail):
    """The tokens of ``text``, one master-pattern match each. ``accepted()`` gives the
    terminals the parser accepts now (asked for words and leading-dot numbers only);
    ``fail(position)`` raises for a character that starts no token. Shared by
    :class:`VhLexer` (inside lark's parser) and :mod:`.driver` (the fast path), so the
    two cannot classify a word differently.

    Tokens are built slot by slot (``Token`` is a str with slots): lark's constructor
    costs several times as much, and there is one per token."""
    match = _MASTER.match
    position, size = 0, len(text)
    while position < size:
        found = match(text, position)
        if found is None:
            fail(position)
        kind = found.lastgroup
        end = found.end()
        value = found.group()
        if kind == "gap":
            position = end
            continue
        if kind == "word":
            accepts = accepted()
            keyword = keywords.get(value)
            if keyword is not None and keyword in accepts:
                type_ = keyword
            else:
                type_ = "NAME"
                for terminal, words in WORD_TERMINALS:
                    if value in words and terminal in accepts:
                        type_ = terminal
                        break
        elif kind == "number":
            type_ = "NUMBER"
            if value[0] == "." and "NUMBER" not in accepted():
                # `knee.5` is `knee` `.` `5`, as the contextual lexer reads it: a
                # leading-dot number only where a number may stand.
                type_, value, end = punctuation["."], ".", position + 1
        elif kind == "punct":
            type_ = punctuation[value]
        elif kind == "string":
            type_ = "STRING"
        else:
            type_ = "FRAME_TABLE"
        token = _new_token(Token, value)
        token.type = type_
        token.value = value
        token.start_pos = position
        token.end_pos = end
        token.line = token.column = token.end_line = token.end_column = None
        resume = yield token
        # The fast path may consume a whole statement after this token and send
        # where scanning resumes.
        position = end if resume is None else resume


# ---------------------------------------------------------------------- comments
#
# The parser drops comments with the white space between tokens; the formatter, the
# suppressions (`// vhc: allow`) and the language server need them back. They take
# them from here, once per file (:func:`trivia` caches its result on the SourceFile),
# found by the lexer's own pieces of pattern. Past the tokens of a valid file the scan
# is tolerant, as an editor shows a file being typed: an unterminated block comment or
# frame table runs to the end of the file, an unterminated string to the end of its line.

CODE, SPACE, COMMENT = 0, 1, 2
"""The classes of :attr:`Trivia.mask`: a byte of a token, of white space between
tokens, of a comment."""

# The lookahead names the bytes every alternative starts with: the regex engine then
# skips to the next of them at C speed instead of trying each alternative at every byte
# (twice as fast over a file of code; the same matches).
_TRIVIA = re.compile(
    rf"(?=[/\"{{])(?:(?P<comment>{LINE_COMMENT}|{BLOCK_COMMENT}|/\*(?:.|\n)*)"
    rf"|(?P<opaque>{FRAME_TABLE}|\{{\|[^|]*|{STRING}|\"[^\"\\\n]*(?:\\.[^\"\\\n]*)*))".encode("ascii"),
)
_SPACES = bytes(SPACE if b in b" \t\r\n\f" else CODE for b in range(256))
_BOM = "\ufeff".encode("utf-8")


class Comment(NamedTuple):
    """One comment: the half-open byte range ``[start, end)`` and its ``text`` as
    written (for ``//`` comments without trailing white space or ``\\r``)."""

    start: int
    end: int
    text: str

    @property
    def is_line(self) -> bool:
        """A ``//`` comment: nothing may follow it on its line."""
        return self.text.startswith("//")


class Trivia:
    """What the parser skips in one file: ``comments`` in source order and ``opaque``,
    the byte ranges of the strings and frame tables (tokens that may hold comment
    markers, braces and white space). :attr:`mask` classifies every byte."""

    __slots__ = ("data", "comments", "opaque", "_mask", "_code")

    def __init__(self, data: bytes, comments: list[Comment], opaque: list[tuple[int, int]]):
        self.data, self.comments, self.opaque, self._mask, self._code = data, comments, opaque, None, None

    @property
    def mask(self) -> bytearray:
        """One byte per source byte: :data:`CODE`, :data:`SPACE` or :data:`COMMENT`
        (built on first use, by slices: no Python loop per byte)."""
        if self._mask is None:
            data = self.data
            mask = bytearray(data.translate(_SPACES))
            at = data.find(_BOM)
            while at >= 0:  # the lexer's gaps skip a byte-order mark as white space
                mask[at : at + 3] = b"\x01\x01\x01"
                at = data.find(_BOM, at + 3)
            for start, end in self.opaque:
                mask[start:end] = bytes(end - start)
            for comment in self.comments:
                mask[comment.start : comment.end] = bytes([COMMENT]) * (comment.end - comment.start)
            self._mask = mask
        return self._mask

    def code(self, end: int | None = None) -> bytes:
        """The bytes up to ``end`` with every comment blanked to spaces (for readers
        that look for keywords and braces in text that may not parse). The whole
        file's is built once (completion asks for it at every keystroke, and a big
        file has thousands of comments); a prefix of it is a slice."""
        if self._code is None:
            data = bytearray(self.data)
            for comment in self.comments:
                data[comment.start : comment.end] = b" " * (comment.end - comment.start)
            self._code = bytes(data)
        return self._code if end is None else self._code[:end]


def scan_trivia(data: bytes) -> Trivia:
    """The comments and opaque tokens of ``data`` (UTF-8 bytes), in one regex pass."""
    comments: list[Comment] = []
    opaque: list[tuple[int, int]] = []
    if b"/" not in data and b'"' not in data and b"{|" not in data:
        # Every match starts with one of these: none, nothing to find (a search for
        # each is at memchr speed, the pattern's scan of a big file is not).
        return Trivia(data, comments, opaque)
    for match in _TRIVIA.finditer(data):
        start, end = match.span()
        if match.lastgroup == "comment":
            text = data[start:end].decode("utf-8", errors="replace")
            comments.append(Comment(start, end, text.rstrip() if text.startswith("//") else text))
        else:
            opaque.append((start, end))
    return Trivia(data, comments, opaque)


def trivia(source) -> Trivia:
    """The :class:`Trivia` of a SourceFile, scanned once and kept on it."""
    found = source._trivia
    if found is None:
        found = source._trivia = scan_trivia(source.data)
    return found
