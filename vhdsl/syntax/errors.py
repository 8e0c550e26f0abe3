"""Raw lark failures -> VH0xx diagnostics that say in words what was expected.

lark names terminals (``NAME``, ``LBRACE``, ``__ANON_3``); users should never see
those. :data:`TERMINAL_WORDS` gives each named terminal a phrase, and anonymous
keyword terminals are shown as the keyword itself in backticks.
"""

from __future__ import annotations

from lark import Lark
from lark.exceptions import UnexpectedCharacters, UnexpectedEOF, UnexpectedInput, UnexpectedToken

from vhdsl.diagnostics import Diagnostic, diagnostic
from vhdsl.diagnostics.suggest import did_you_mean
from vhdsl.source import SourceFile, Span
from vhdsl.syntax.lexer import WORD_TERMINALS

TERMINAL_WORDS = {
    "NAME": "a name",
    "NUMBER": "a number",
    "STRING": 'a quoted path such as "./limbs.vh"',
    "UNIT": "a unit (m, cm, mm, in, H, deg, rad, s, ms, %, cycle, kg, BM, Hz)",
    "DOF_AXIS": "a DOF (rx, ry, rz, tx, ty, tz)",
    "DH_NAME": "a Denavit–Hartenberg parameter (a, alpha, d, theta)",
    "GYRATION_REF": "`com`, `proximal` or `distal`",
    "INTERPOLATION": "an interpolation (step, linear, slerp, bspline)",
    "LOOP": "`loop` or `once`",
    "ROOT": "`root`",
    "FRAME_TABLE": "a frame table `{| ... |}`",
    "CARRY": "`all`, `position` or `none`",
    "RELATIVE": "`first` or `rest`",
    "$END": "the end of the file",
}

_JOINT_HINT = "a joint is either `joint NAME root { ... }` or `joint NAME of PARENT { ... }`"
# What may follow a value inside a key: the separator hint applies only there.
_AFTER_KEY_VALUE = {"SEMICOLON", "COMMA", "RBRACE", "PLUS", "MINUS", "STAR", "SLASH", "UNIT"}


_REFERENCE = "the syntax of each construct is in docs/language.md (formally, grammar/vh.lark)"


def _hint(token, expected: set[str], parser: Lark) -> str:
    """A hint for the most common slips, by what was found and what was expected; at
    least a pointer to the reference, so that every syntax error carries a hint."""
    found, text = token.type, str(token)
    if "ROOT" in expected and found in ("NAME", "LBRACE"):
        return _JOINT_HINT
    if found in ("NAME", "NUMBER") and {"SEMICOLON", "COMMA"} <= expected <= _AFTER_KEY_VALUE:
        return "separate the assignments of a key with `;` or `,`"
    if text == "segment" and "JOINT" in expected:
        return "a segment is declared inside the joint that moves it: `joint hip root { segment thigh { ... } }`"
    if expected == {"EQUAL"}:
        return "a parameter is written `name = value`, e.g. `height = 1.75 m`"
    if found == "NAME":
        suggestion = did_you_mean(text, _expected_words(expected, parser))
        if suggestion:
            return suggestion
    if "UNIT" in expected and found == "NAME":
        return "units are m, cm, mm, in, H (body height), deg, rad, s, ms, % or cycle, kg, BM (body mass) and Hz"
    if "DOF_AXIS" in expected:
        return "DOFs are rx, ry, rz (rotations) and tx, ty, tz (translations) about the joint's axes"
    return _REFERENCE


def _expected_words(expected: set[str], parser: Lark) -> list[str]:
    """The words that would fit here: keywords and the members of word terminals."""
    words: list[str] = []
    for terminal in parser.terminals:
        if terminal.name in expected and terminal.pattern.type == "str" and terminal.pattern.value.isalpha():
            words.append(terminal.pattern.value)
    for name, members in WORD_TERMINALS:
        if name in expected:
            words.extend(members)
    return words


def describe(name: str, parser: Lark) -> str:
    """A phrase for terminal ``name``: a keyword in backticks or a word from the table."""
    if name in TERMINAL_WORDS:
        return TERMINAL_WORDS[name]
    for terminal in parser.terminals:
        if terminal.name == name:
            pattern = terminal.pattern
            if pattern.type == "str":
                return f"`{pattern.value}`"
    return name.lower().replace("_", " ")


def _expected_phrase(names, parser: Lark) -> str:
    words = sorted({describe(n, parser) for n in names if not n.startswith("_")}, key=lambda w: (not w.startswith("`"), w))
    if not words:
        return "nothing more here"
    if len(words) > 8:
        # Many statement keywords may follow: name the other things, then a few keywords.
        keywords = [w for w in words if w.startswith("`") and w[1:-1].isalpha()]
        others = [w for w in words if w not in keywords]
        shown = ", ".join(f"`{k[1:-1]}`" for k in keywords[:4]) + (", ..." if len(keywords) > 4 else "")
        words = others + [f"a keyword ({shown})"]
    if len(words) == 1:
        return words[0]
    return ", ".join(words[:-1]) + " or " + words[-1]


def _found(token, parser: Lark) -> str:
    if token.type == "$END":
        return "the end of the file"
    text = str(token)
    if len(text) > 30:
        text = text[:27] + "..."
    kind = describe(token.type, parser)
    if kind.startswith("`"):
        return f"`{text}`"
    return f"{kind} `{text}`"


def syntax_diagnostic(source: SourceFile, error: UnexpectedInput, parser: Lark) -> Diagnostic:
    """One diagnostic for a lark failure, with a real span and the expected words."""
    if isinstance(error, UnexpectedToken):
        token = error.token
        unclosed = _unclosed(source, token)
        if unclosed is not None:
            return unclosed
        expected = set(error.accepts or error.expected)
        if token.type == "$END":
            end = len(source.text)
            span = source.span(end, end)
            return diagnostic(
                "VH003",
                f"the file ends here, but {_expected_phrase(expected, parser)} was expected",
                span,
                label="unexpected end of file",
                help=_open_block_hint(source),
            )
        span = source.span(token.start_pos, token.end_pos)
        hint = _hint(token, expected, parser)
        return diagnostic(
            "VH001",
            f"expected {_expected_phrase(expected, parser)}, found {_found(token, parser)}",
            span,
            label="unexpected here",
            help=hint,
        )
    if isinstance(error, UnexpectedCharacters):
        position = error.pos_in_stream
        text = source.text
        char = text[position] if position < len(text) else ""
        unclosed = _unclosed_at(source, position)
        if unclosed is not None:
            return unclosed
        expected = set(error.allowed or ())
        end = position + 1
        shown = char if char.isprintable() and not char.isspace() else repr(char)
        if char.isalpha() or char == "_":
            while end < len(text) and (text[end].isalnum() or text[end] == "_"):
                end += 1
            shown = text[position:end]
        return diagnostic(
            "VH002",
            f"expected {_expected_phrase(expected, parser)}, found `{shown}`",
            source.span(position, end),
            label="unexpected here",
            help=_char_hint(shown, expected),
        )
    if isinstance(error, UnexpectedEOF):
        end = len(source.text)
        return diagnostic("VH003", "the file ends in the middle of a declaration", source.span(end, end))
    return diagnostic("VH001", "the input is not a .vh module", Span(source.path, 0, 0))


# What an opening that is never closed looks like: (opener, message, help).
_OPENERS = (
    ("/*", "this block comment is never closed", "close it with `*/`"),
    ("{|", "this frame table is never closed", "end the table with `|}`; frame tables hold only numbers"),
    ('"', "this string is never closed", 'close the path with `"` on the same line'),
)


def _unclosed_at(source: SourceFile, position: int) -> Diagnostic | None:
    """VH004 when an unclosed `/*`, `{|` or `"` starts at character ``position``."""
    for opener, message, help in _OPENERS:
        if source.text.startswith(opener, position):
            span = source.span(position, position + len(opener))
            return diagnostic("VH004", message, span, label="opened here", help=help)
    return None


def _unclosed(source: SourceFile, token) -> Diagnostic | None:
    """An unclosed `/*` or `{|` lexes as `/` or `{`; say what really happened."""
    if token.type == "$END" or token.type == "STRING":
        return None
    return _unclosed_at(source, token.start_pos)


def _char_hint(shown: str, expected) -> str:
    if "UNIT" in expected:
        return "units are m, cm, mm, in, H (body height), deg, rad, s, ms, % or cycle, kg, BM (body mass) and Hz"
    if "DOF_AXIS" in expected:
        return "DOFs are rx, ry, rz (rotations) and tx, ty, tz (translations) about the joint's axes"
    if shown == "#":
        return "comments start with `//` or are enclosed in `/* */`"
    return "remove it; names are made of ASCII letters, digits and `_`"


def _open_block_hint(source: SourceFile) -> str:
    """What is still open at the end of the file, from a plain count of the brackets
    (brackets in comments are rare enough for a hint)."""
    text = source.text
    for opener, closer, what in (("{", "}", "block"), ("(", ")", "parenthesis"), ("[", "]", "bracket")):
        depth = text.count(opener) - text.count(closer)
        if depth > 0:
            plural = {"block": "blocks", "parenthesis": "parentheses", "bracket": "brackets"}[what]
            return f"{depth} {what if depth == 1 else plural} still open: add `{closer}`"
    return "the file ends in the middle of a declaration: finish it, or remove it"
