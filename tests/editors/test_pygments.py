"""The Pygments lexer (vhdsl/editors/pygments_lexer.py): no Error token on valid .vh,
the expected token for each construct, and its registration as a Pygments plugin."""

from __future__ import annotations

import importlib.metadata
import re
from pathlib import Path

import pygments
import pygments.lexers
import pytest
from pygments.formatters import HtmlFormatter
from pygments.token import Comment, Error, Keyword, Name, Number, Operator, Punctuation, String, Whitespace

from vhdsl.editors import pygments_lexer
from vhdsl.editors.pygments_lexer import VhLexer

REPO = Path(__file__).resolve().parents[2]
SAMPLES = sorted((REPO / "editors" / "vscode" / "tests").glob("*.vh"))
# stdlib/ and examples/ as they are when the tests run
CORPUS = sorted(p for folder in ("stdlib", "examples") for p in (REPO / folder).rglob("*.vh"))
ENTRY_POINT = "vhdsl.editors.pygments_lexer:VhLexer"


def lex(text: str) -> list[tuple]:
    """(token type, text) pairs, white space left out."""
    return [(t, v) for t, v in VhLexer().get_tokens(text) if t not in Whitespace and v.strip()]


def token_of(text: str, word: str, nth: int = 1):
    """The token type the lexer gives the ``nth`` token spelled ``word``."""
    hits = [t for t, v in lex(text) if v == word]
    assert len(hits) >= nth, f"no token {word!r} (#{nth}) in {lex(text)}"
    return hits[nth - 1]


# ------------------------------------------------------------------ every file


def _label(path):
    return str(path.relative_to(REPO))


@pytest.mark.parametrize("path", SAMPLES + CORPUS, ids=_label)
def test_lexing_keeps_every_character(path):
    """Pygments' RegexLexer must not drop or invent text, valid input or not."""
    text = path.read_text(encoding="utf-8")
    lexer = VhLexer(stripnl=False, ensurenl=False)
    assert "".join(v for _, v in lexer.get_tokens(text)) == text


@pytest.mark.parametrize("path", SAMPLES, ids=_label)
def test_annotated_samples_are_valid_vh(path, vh_parse_error):
    """The samples the grammars are tested on must be real .vh (grammar/vh.lark)."""
    assert vh_parse_error(path.read_text(encoding="utf-8")) is None


@pytest.mark.parametrize("path", SAMPLES + CORPUS, ids=_label)
def test_no_error_token_on_valid_vh(path, vh_parse_error):
    text = path.read_text(encoding="utf-8")
    problem = vh_parse_error(text)
    if problem is not None and path not in SAMPLES:
        # Not valid .vh (a work in progress, or a deliberate error case): Error tokens
        # are then allowed; test_lexing_keeps_every_character still ran on it.
        return
    errors = []
    line = 1
    for token_type, value in VhLexer(stripnl=False).get_tokens(text):
        if token_type in Error:
            errors.append(f"{_label(path)}:{line}: Error token {value!r}")
        line += value.count("\n")
    assert not errors, "\n".join(errors)


# ------------------------------------------------------------------ constructs


def test_number_and_unit_are_separate_tokens():
    assert lex("80 deg") == [(Number.Integer, "80"), (Keyword.Type, "deg")]
    assert lex("80deg") == [(Number.Integer, "80"), (Keyword.Type, "deg")]
    assert lex("1.75 m") == [(Number.Float, "1.75"), (Keyword.Type, "m")]
    assert lex("45 %") == [(Number.Integer, "45"), (Keyword.Type, "%")]


@pytest.mark.parametrize("number", ["0", "42", "3.25", ".5", "2.", "1e3", "6.02E+23", "1.5e-3"])
def test_numbers(number):
    assert lex(f"length {number}") == [(Keyword, "length"), (Number.Integer if number.isdigit() else Number.Float, number)]


def test_every_unit_of_the_grammar(vh_words):
    for unit in sorted(vh_words.units):
        assert lex(f"mass 2 {unit}")[-1] == (Keyword.Type, unit), unit
        assert lex(f"mass 2{unit}")[-1] == (Keyword.Type, unit), unit


def test_unit_words_inside_names_are_names():
    assert lex("length 2 * mass_x")[-1] == (Name, "mass_x")
    assert lex("length 2 * m2")[-1] == (Name, "m2")
    assert token_of("length 2 ms", "ms") in Keyword.Type


def test_vector_with_a_unit():
    tokens = lex("at (0, 0.9, 0) m")
    assert tokens[0] == (Keyword, "at")
    assert tokens[-2:] == [(Punctuation, ")"), (Keyword.Type, "m")]
    assert lex("at (0 m, 9 cm, 0 mm)")[3] == (Keyword.Type, "m")


def test_joint_with_parent():
    tokens = lex("joint l_knee of l_hip {")
    kinds = [t for t, _ in tokens]
    assert [v for _, v in tokens] == ["joint", "l_knee", "of", "l_hip", "{"]
    assert kinds[0] in Keyword and kinds[0] is Keyword.Declaration
    assert kinds[1] is Name.Function
    assert kinds[2] is Keyword
    assert kinds[3] in Name
    assert kinds[4] is Punctuation


def test_root_joint():
    assert lex("joint humanoid_root root {")[:3] == [
        (Keyword.Declaration, "joint"),
        (Name.Function, "humanoid_root"),
        (Keyword, "root"),
    ]
    # `root` is also a valid joint name.
    assert lex("joint root root {")[1:3] == [(Name.Function, "root"), (Keyword, "root")]


def test_declared_names():
    assert token_of("skeleton walker {", "walker") is Name.Class
    assert token_of("skeleton walker(height = 1.7 m) {", "walker") is Name.Class
    assert token_of("segment l_thigh {", "l_thigh") is Name.Entity
    assert token_of("site l_knee_crease at end", "l_knee_crease") is Name.Label
    motion = lex("motion walk of walker {")
    assert motion[:4] == [(Keyword.Declaration, "motion"), (Name.Function, "walk"), (Keyword, "of"), (Name.Class, "walker")]


def test_declaration_names_may_be_on_the_next_line():
    assert lex("joint\n  l_knee\n  of l_hip {")[:4] == [
        (Keyword.Declaration, "joint"),
        (Name.Function, "l_knee"),
        (Keyword, "of"),
        (Name.Variable, "l_hip"),
    ]


def test_references():
    assert lex("at end of l_thigh") == [(Keyword, "at"), (Keyword, "end"), (Keyword, "of"), (Name.Entity, "l_thigh")]
    assert lex("at end") == [(Keyword, "at"), (Keyword, "end")]
    assert lex("mirror l_hip") == [(Keyword, "mirror"), (Name.Variable, "l_hip")]
    assert lex("table winter") == [(Keyword, "table"), (Name.Constant, "winter")]
    assert lex("profile hanim_loa1") == [(Keyword, "profile"), (Name.Constant, "hanim_loa1")]


def test_use():
    assert lex("use tables.winter") == [(Keyword.Namespace, "use"), (Name.Namespace, "tables.winter")]
    assert lex('use "./a \\"b\\".vh"') == [
        (Keyword.Namespace, "use"),
        (String.Double, '"'),
        (String.Double, "./a "),
        (String.Escape, '\\"'),
        (String.Double, "b"),
        (String.Escape, '\\"'),
        (String.Double, ".vh"),
        (String.Double, '"'),
    ]


def test_skeleton_parameters():
    tokens = lex("skeleton s(height = 1.75 m, leg = (0.5 + 0) * height,) {")
    assert (Name.Variable, "height") in tokens
    assert (Name.Variable, "leg") in tokens
    assert [t for t, v in tokens if v == "height"] == [Name.Variable, Name]
    assert tokens[-1] == (Punctuation, "{")


def test_dof_axes_and_limits(vh_words):
    for axis in sorted(vh_words.dof_axes):
        assert lex(f"dof {axis}") == [(Keyword, "dof"), (Name.Attribute, axis)]
    tokens = lex("dof rx [-tx, 150 deg], tz")
    assert tokens[1] == (Name.Attribute, "rx")
    assert (Name, "tx") in tokens  # inside the limits, a name is a name
    assert tokens[-1] == (Name.Attribute, "tz")


def test_dof_list_over_lines_with_comments():
    tokens = lex("dof rx [-25 deg, 80 deg],   // flexion\n    rz [-35 deg, 35 deg]  /* side */\n  segment l5 {")
    assert [v for t, v in tokens if t is Name.Attribute] == ["rx", "rz"]
    assert (Comment.Single, "// flexion") in tokens and (Comment.Multiline, "/* side */") in tokens
    assert tokens[-3:] == [(Keyword.Declaration, "segment"), (Name.Entity, "l5"), (Punctuation, "{")]


def test_dh_parameters(vh_words):
    for name in sorted(vh_words.dh_names):
        assert lex(f"dh {name} 1 m")[:2] == [(Keyword, "dh"), (Name.Property, name)]
    tokens = lex("dh alpha 90 deg, a 0.1 m, d a * 2, theta -15 deg")
    assert [v for t, v in tokens if t is Name.Property] == ["alpha", "a", "d", "theta"]
    assert [v for t, v in tokens if t is Name] == ["a"]  # `d a * 2`: the value is the name a
    # a DH statement ends at the next keyword
    assert lex("dh a 1 m\n segment s {")[-3:] == [(Keyword.Declaration, "segment"), (Name.Entity, "s"), (Punctuation, "{")]


def test_dof_references_and_channels():
    assert lex("l_hip.rx = 20 deg") == [
        (Name.Variable, "l_hip"),
        (Punctuation, "."),
        (Name.Attribute, "rx"),
        (Operator, "="),
        (Number.Integer, "20"),
        (Keyword.Type, "deg"),
    ]
    tokens = lex("channels l_hip.rx deg, humanoid_root.ty m")
    assert tokens[0] == (Keyword, "channels")
    assert [v for t, v in tokens if t is Keyword.Type] == ["deg", "m"]


def test_enumerated_words(vh_words):
    for kind in sorted(vh_words.interpolations):
        assert lex(f"interpolate {kind}") == [(Keyword, "interpolate"), (Keyword.Constant, kind)]
    for ref in sorted(vh_words.gyration_refs):
        assert lex(f"gyration 0.5 about {ref}")[-2:] == [(Keyword, "about"), (Keyword.Constant, ref)]
    for word in sorted(vh_words.loop_words):
        assert lex(word) == [(Keyword, word)]


def test_every_keyword_of_the_grammar(vh_words):
    lexer_words = set(pygments_lexer.KEYWORDS)
    assert vh_words.keywords == lexer_words, "keywords differ between grammar/vh.lark and the lexer"
    for word in sorted(vh_words.keywords):
        assert lex(word)[0][0] in Keyword, word


def test_key_with_assignments():
    tokens = lex("key 45% { l_hip.rx = -10 deg, root.ty = 0.9 m; }")
    assert tokens[:3] == [(Keyword, "key"), (Number.Integer, "45"), (Keyword.Type, "%")]
    assert (Name.Variable, "root") in tokens
    assert (Operator, "-") in tokens


def test_frame_table():
    tokens = lex("frames {|\n 0 -1.5 +2e3\n .5 1. 3 |}")
    assert tokens[0] == (Keyword, "frames")
    assert tokens[1] == (Punctuation, "{|")
    assert tokens[-1] == (Punctuation, "|}")
    assert all(t in Number for t, _ in tokens[2:-1])
    assert [v for _, v in tokens[2:-1]] == ["0", "-1.5", "+2e3", ".5", "1.", "3"]
    # numpy reads the table: anything but a number is an error there
    assert (Error, "x") in lex("frames {| 1 x |}")


def test_comments():
    assert lex("// joint x root {") == [(Comment.Single, "// joint x root {")]
    assert lex("/* a\n b */ use x")[0] == (Comment.Multiline, "/* a\n b */")
    assert lex("length 1 /* why */ m")[:2] == [(Keyword, "length"), (Number.Integer, "1")]


def test_operators_and_punctuation():
    kinds = {v: t for t, v in lex("length (a + b - c) * 2 / d;")}
    for op in "+-*/":
        assert kinds[op] is Operator
    for p in "(;":
        assert kinds[p] is Punctuation


def test_html_rendering():
    html = pygments.highlight("joint l_knee of l_hip { dof rx [0 deg, 150 deg] }", VhLexer(), HtmlFormatter())
    assert '<span class="kd">joint</span>' in html
    assert '<span class="kt">deg</span>' in html


# ------------------------------------------------------------------ registration


def test_lexer_class_attributes():
    assert VhLexer.name == "vh"
    assert VhLexer.aliases == ["vh", "vhdsl"]
    assert VhLexer.filenames == ["*.vh"]
    assert VhLexer.analyse_text("skeleton walker {\n}") > 0.5
    assert VhLexer.analyse_text("module top; endmodule") == 0.0


def test_pyproject_declares_the_entry_point():
    text = (REPO / "pyproject.toml").read_text(encoding="utf-8")
    section = re.search(r'^\[project\.entry-points\."pygments\.lexers"\]\n((?:[^\[\n].*\n?)*)', text, re.MULTILINE)
    assert section, 'pyproject.toml has no [project.entry-points."pygments.lexers"]'
    assert re.search(rf'^vh\s*=\s*"{re.escape(ENTRY_POINT)}"', section.group(1), re.MULTILINE)


def _installed_entry_point():
    for ep in importlib.metadata.entry_points(group="pygments.lexers"):
        if ep.name == "vh":
            return ep
    return None


def test_lexer_found_through_the_entry_point():
    """`pip install .` registers the entry point (CI installs the checkout before the
    tests, like test_installed.py relies on); without it this fails and says why."""
    ep = _installed_entry_point()
    assert ep is not None, "vhdsl's pygments.lexers entry point is not installed: run `pip install .`"
    assert ep.value == ENTRY_POINT
    assert ep.load().__name__ == "VhLexer"
    found = pygments.lexers.find_lexer_class_by_name("vh")
    assert found.__module__ == VhLexer.__module__ and found.__name__ == "VhLexer"
    assert pygments.lexers.get_lexer_by_name("vhdsl").name == "vh"
    assert pygments.lexers.get_lexer_for_filename("walker.vh").name == "vh"


def test_the_motion_algebra():
    tokens = lex("from walk repeat 4 carry none then blend(walk 30 %, run) then mask(walk, wave on vl5)")
    assert tokens[0] == (Keyword, "from")
    assert (Keyword.Constant, "none") in tokens
    assert [v for t, v in tokens if t is Keyword] == ["from", "repeat", "carry", "then", "blend", "then", "mask", "on"]
    assert (Name.Variable, "vl5") in tokens
    assert lex("layer(a, b weight 50 % relative first)")[-3:] == [(Keyword, "relative"), (Keyword.Constant, "first"), (Punctuation, ")")]
