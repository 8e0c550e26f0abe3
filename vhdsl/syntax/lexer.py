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

_MASTER = re.compile(
    r"""
      (?P<gap>(?:[ \t\r\n\f\ufeff]|//[^\r\n]*|/\*(?:.|\n)*?\*/)+)
    | (?P<table>\{\|[^|]*\|\})
    | (?P<number>(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?)
    | (?P<word>[A-Za-z_][A-Za-z0-9_]*)
    | (?P<string>"[^"\\\n]*(?:\\.[^"\\\n]*)*")
    | (?P<punct>[{}()\[\],;.=+\-*/%])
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
        match = _MASTER.match
        keywords, punctuation = self.keywords, self.punctuation
        position, size = 0, len(text)
        while position < size:
            found = match(text, position)
            if found is None:
                raise UnexpectedCharacters(text, position, 0, 0, allowed=self._accepted(parser_state), state=parser_state)
            kind = found.lastgroup
            end = found.end()
            value = found.group()
            if kind == "gap":
                position = end
                continue
            if kind == "word":
                accepts = self._accepted(parser_state)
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
                if value[0] == "." and "NUMBER" not in self._accepted(parser_state):
                    # `knee.5` is `knee` `.` `5`, as the contextual lexer reads it: a
                    # leading-dot number only where a number may stand.
                    type_, value, end = punctuation["."], ".", position + 1
            elif kind == "punct":
                type_ = punctuation[value]
            elif kind == "string":
                type_ = "STRING"
            else:
                type_ = "FRAME_TABLE"
            yield Token(type_, value, position, None, None, None, None, end)
            position = end
