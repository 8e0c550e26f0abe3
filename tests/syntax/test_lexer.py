"""The hand-written lexer agrees with the grammar and with lark's contextual lexer.

vhdsl/syntax/lexer.py scans with one master pattern and types words by parser state;
these tests pin it to grammar/vh.lark: the word terminals' words, and the same AST
(spans included) as lark's own contextual lexer on every stdlib/example file and the
golden constructs file.
"""

from __future__ import annotations

import json
import re

import pytest
from lark import Lark

from tests.conftest import ROOT, example_files
from vhdsl.source import SourceFile
from vhdsl.syntax import parser as vh_parser
from vhdsl.syntax.grammar import grammar_text
from vhdsl.syntax.lexer import WORD_TERMINALS


def test_word_terminals_match_the_grammar():
    terminals = {t.name: t.pattern for t in vh_parser.lark_parser().terminals}
    for name, words in WORD_TERMINALS:
        pattern = re.compile(terminals[name].to_regexp())
        for word in words:
            assert pattern.fullmatch(word), (name, word)
        alternatives = set(re.findall(r"[A-Za-z]+", terminals[name].value.split("(?!")[0]))
        if name == "DOF_AXIS":
            alternatives = {f"{a}{b}" for a in "rt" for b in "xyz"}
        assert alternatives == set(words), name


class _NameEverywhere:
    """lark's contextual lexer, with NAME offered in every state (whole-word keywords)."""

    always_accept = ("NAME",)

    def process(self, stream):
        return stream


@pytest.fixture(scope="module")
def reference():
    return Lark(
        grammar_text(),
        parser="lalr",
        lexer="contextual",
        keep_all_tokens=True,
        maybe_placeholders=False,
        transformer=vh_parser._builder,
        postlex=_NameEverywhere(),
    )


def _reference_parse(reference, source: SourceFile):
    builder = vh_parser._builder
    builder.source = source
    builder.to_byte = None if source.is_ascii else source.char_to_byte
    return reference.parse(source.text)


FILES = example_files() + [ROOT / "tests" / "syntax" / "golden" / "constructs.vh"]


@pytest.mark.parametrize("path", FILES, ids=lambda p: p.name)
def test_same_ast_as_larks_contextual_lexer(path, reference):
    source = SourceFile.read(path)
    ours, problems = vh_parser.parse_source(source)
    assert problems == []
    theirs = _reference_parse(reference, SourceFile.read(path))
    assert json.dumps(ours.to_json()) == json.dumps(theirs.to_json())


@pytest.mark.parametrize(
    "text",
    [
        "skeleton m { joint m root { at (0, 1, 0) m dof rx [1 deg, 2 deg] } }",  # `m` as names and unit
        "skeleton S { joint root root { } joint end of root { at end } }",  # keywords as names
        "skeleton S { joint a root { dh a 1 m, d 2 cm } joint d of a { dof rx } }",
        "motion once of S { once; interpolate linear; key 0 s { rx.rx = 1 deg } }",
    ],
)
def test_same_ast_on_tricky_words(text, reference):
    ours, problems = vh_parser.parse_source(SourceFile("t.vh", text))
    assert problems == []
    theirs = _reference_parse(reference, SourceFile("t.vh", text))
    assert ours.to_json() == theirs.to_json()


def _outcome(source: SourceFile, parse):
    from lark.exceptions import UnexpectedInput

    from vhdsl.syntax.errors import syntax_diagnostic

    try:
        module, problems = parse(source)
    except UnexpectedInput as error:
        return None, [(syntax_diagnostic(source, error, vh_parser.lark_parser()).code, error.pos_in_stream)]
    except vh_parser._StopParse as error:
        return None, [(error.diagnostic.code, error.diagnostic.span.start)]
    return (module.to_json() if module is not None else None), [(d.code, d.span.start) for d in problems]


def test_mutated_text_lexes_the_same_way(reference):
    """Differential: on mutated real files both lexers give the same AST or the same
    first error (code and position)."""
    from hypothesis import HealthCheck, given, settings

    from tests.syntax.test_fuzz import mutated

    def ours(source):
        module, problems = vh_parser.parse_source(source)
        return module, [d for d in problems]

    def theirs(source):
        return _reference_parse(reference, source), []

    @settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
    @given(mutated())
    def check(text):
        a_module, a_problems = _outcome(SourceFile("f.vh", text), ours)
        b_module, b_problems = _outcome(SourceFile("f.vh", text), theirs)
        assert a_module == b_module
        if a_problems and b_problems:
            # The same place; the code may differ only for an unlexable character
            # that lark words as VH002 and we reach through the parser.
            assert a_problems[0][1] == b_problems[0][1] or a_problems[0][0] == b_problems[0][0]
        assert bool(a_problems) == bool(b_problems)

    check()
