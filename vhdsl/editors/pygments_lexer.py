"""A Pygments lexer for ``.vh`` (vhdsl), for Sphinx, MkDocs and anything else that
highlights code with Pygments.

The syntax follows ``grammar/vh.lark``; the lexer is registered under the
``pygments.lexers`` entry point (``vh = "vhdsl.editors.pygments_lexer:VhLexer"``), so
``pip install .`` makes ``pygments.lexers.get_lexer_by_name("vh")`` find it.

Token types, chosen to match the scopes of the TextMate grammar in
``editors/vscode/syntaxes/vh.tmLanguage.json``:

=====================================================  ==========================
construct                                              token
=====================================================  ==========================
``skeleton joint segment site motion``                 Keyword.Declaration
``use``                                                Keyword.Namespace
every other keyword (``of at end dh dof key`` ...)     Keyword
``step linear slerp bspline``, ``about com|proximal|   Keyword.Constant
distal``, ``carry all|position|none``, ``relative
first|rest``
units (``m cm mm in H deg rad s ms % cycle kg BM Hz``)    Keyword.Type (as Pygments'
                                                       CSS lexer does for units)
skeleton name (declared, or after ``motion .. of``)    Name.Class
joint name / motion name (declared)                    Name.Function
segment name (declared, or in ``at end of``)           Name.Entity
site name                                              Name.Label
joint references (parent after ``of``, ``mirror``,     Name.Variable
``l_hip.rx``, a mask's ``on``)
DOF names ``rx ry rz tx ty tz``                        Name.Attribute
DH parameter names ``alpha theta a d``                 Name.Property
skeleton parameters being declared                     Name.Variable
``table`` / ``profile`` names                          Name.Constant
``use`` module names                                   Name.Namespace
names inside expressions                               Name
numbers                                                Number.Integer, Number.Float
strings, escapes                                       String.Double, String.Escape
``//`` and ``/* */`` comments                          Comment.Single, .Multiline
``= + - * /``                                          Operator
``{ } ( ) [ ] , ; .`` and ``{|`` ``|}``                Punctuation
=====================================================  ==========================

Valid input never yields an ``Error`` token; a character no rule of the language
allows (``@``, a word inside a frame table, ...) does.
"""

from __future__ import annotations

import re

from pygments.lexer import RegexLexer, bygroups, default, include, words
from pygments.token import (
    Comment,
    Error,
    Keyword,
    Name,
    Number,
    Operator,
    Punctuation,
    String,
    Whitespace,
)

__all__ = ["VhLexer"]

#: Keywords that declare a named thing.
DECLARATION_KEYWORDS = ("skeleton", "joint", "segment", "site", "motion")
#: Every other keyword of grammar/vh.lark (``use`` aside).
OTHER_KEYWORDS = (
    "root", "of", "at", "end", "dh", "orient", "dof", "length", "direction", "mass",
    "com", "gyration", "about", "mirror", "table", "profile", "original", "duration", "loop",
    "once", "interpolate", "key", "rate", "channels", "frames",
    # the motion algebra (`from EXPR`)
    "from", "then", "crossfade", "carry", "speed", "trim", "to", "offset", "repeat",
    "stride", "reverse", "blend", "layer", "weight", "relative", "mask", "on", "retarget",
    # constraints (of a keyed, dense or derived motion)
    "plant", "pin", "reach", "floor", "moving", "body", "except", "translation", "chain",
)
KEYWORDS = ("use",) + DECLARATION_KEYWORDS + OTHER_KEYWORDS
INTERPOLATIONS = ("step", "linear", "slerp", "bspline")
GYRATION_REFS = ("com", "proximal", "distal")
CARRY_MODES = ("all", "position", "none")
LAYER_REFERENCES = ("first", "rest")
DH_NAMES = ("alpha", "theta", "a", "d")
DOF_AXES = ("rx", "ry", "rz", "tx", "ty", "tz")
#: Unit words (``%`` is matched on its own); longest first so ``ms`` beats ``m``.
UNITS = ("cycle", "deg", "rad", "cm", "mm", "in", "ms", "kg", "Hz", "BM", "m", "s", "H")

_NAME = r"[A-Za-z_][A-Za-z0-9_]*"
_END_OF_WORD = r"(?![A-Za-z0-9_])"
_KEYWORD = words(KEYWORDS, suffix=_END_OF_WORD).get()
# A name inside an expression; a keyword is never one, so it ends the expression state.
_VALUE_NAME = rf"(?!{_KEYWORD}){_NAME}"
_FLOAT = r"(?:\d+\.\d*|\.\d+)(?:[eE][+-]?\d+)?|\d+[eE][+-]?\d+"
_UNIT = words(UNITS, suffix=_END_OF_WORD).get()


class VhLexer(RegexLexer):
    """Lexer for ``.vh`` files: skeletons, joints, segments and motions of vhdsl."""

    name = "vh"
    aliases = ["vh", "vhdsl"]
    filenames = ["*.vh"]
    mimetypes = ["text/x-vhdsl"]

    flags = re.MULTILINE

    tokens = {
        "whitespace": [
            (r"\s+", Whitespace),
            (r"//[^\n]*", Comment.Single),
            (r"/\*[\s\S]*?(?:\*/|\Z)", Comment.Multiline),
        ],
        "root": [
            include("whitespace"),
            (r'"', String.Double, "string"),
            (r"\{\|", Punctuation, "frame-table"),
            # Declarations, with the names they introduce or refer to.
            (rf"(use)(\s+)({_NAME}(?:\.{_NAME})*)", bygroups(Keyword.Namespace, Whitespace, Name.Namespace)),
            (rf"(skeleton)(\s+)({_NAME})(\s*)(\()",
             bygroups(Keyword.Declaration, Whitespace, Name.Class, Whitespace, Punctuation), "parameters"),
            (rf"(skeleton)(\s+)({_NAME})", bygroups(Keyword.Declaration, Whitespace, Name.Class)),
            (rf"(joint)(\s+)({_NAME})(\s+)(root){_END_OF_WORD}",
             bygroups(Keyword.Declaration, Whitespace, Name.Function, Whitespace, Keyword)),
            (rf"(joint)(\s+)({_NAME})(\s+)(of)(\s+)({_NAME})",
             bygroups(Keyword.Declaration, Whitespace, Name.Function, Whitespace, Keyword, Whitespace,
                      Name.Variable)),
            (rf"(joint)(\s+)({_NAME})", bygroups(Keyword.Declaration, Whitespace, Name.Function)),
            (rf"(segment)(\s+)({_NAME})", bygroups(Keyword.Declaration, Whitespace, Name.Entity)),
            (rf"(site)(\s+)(?!at{_END_OF_WORD})({_NAME})", bygroups(Keyword.Declaration, Whitespace, Name.Label)),
            (rf"(motion)(\s+)({_NAME})(\s+)(of)(\s+)({_NAME})",
             bygroups(Keyword.Declaration, Whitespace, Name.Function, Whitespace, Keyword, Whitespace,
                      Name.Class)),
            (rf"(motion)(\s+)({_NAME})", bygroups(Keyword.Declaration, Whitespace, Name.Function)),
            (rf"(end)(\s+)(of)(\s+)({_NAME})", bygroups(Keyword, Whitespace, Keyword, Whitespace, Name.Entity)),
            (rf"(mirror)(\s+)({_NAME})", bygroups(Keyword, Whitespace, Name.Variable)),
            (rf"(table|profile)(\s+)({_NAME})", bygroups(Keyword, Whitespace, Name.Constant)),
            (rf"(interpolate)(\s+)({'|'.join(INTERPOLATIONS)}){_END_OF_WORD}",
             bygroups(Keyword, Whitespace, Keyword.Constant)),
            (rf"(about)(\s+)({'|'.join(GYRATION_REFS)}){_END_OF_WORD}",
             bygroups(Keyword, Whitespace, Keyword.Constant)),
            (rf"(carry)(\s+)({'|'.join(CARRY_MODES)}){_END_OF_WORD}",
             bygroups(Keyword, Whitespace, Keyword.Constant)),
            (rf"(relative)(\s+)({'|'.join(LAYER_REFERENCES)}){_END_OF_WORD}",
             bygroups(Keyword, Whitespace, Keyword.Constant)),
            (rf"(on)(\s+)({_NAME})", bygroups(Keyword, Whitespace, Name.Variable)),
            (rf"dof{_END_OF_WORD}", Keyword, "dof"),
            (rf"dh{_END_OF_WORD}", Keyword, "dh"),
            # JOINT.DOF, in a key's assignments and in `channels` (where a unit follows).
            (rf"({_NAME})(\.)({'|'.join(DOF_AXES)}){_END_OF_WORD}",
             bygroups(Name.Variable, Punctuation, Name.Attribute), "unit"),
            (words(("use",), suffix=_END_OF_WORD), Keyword.Namespace),
            (words(DECLARATION_KEYWORDS, suffix=_END_OF_WORD), Keyword.Declaration),
            (words(OTHER_KEYWORDS, suffix=_END_OF_WORD), Keyword),
            (r"=", Operator),
            include("value"),
            (r"[{}\[\],;.]", Punctuation),
        ],
        # Pieces of an expression. A vector's `)` may carry a unit, like a number.
        "value": [
            (_FLOAT, Number.Float, "unit"),
            (r"\d+", Number.Integer, "unit"),
            (r"\)", Punctuation, "unit"),
            (r"\(", Punctuation),
            (r"%", Keyword.Type),
            (r"[-+*/]", Operator),
            (_VALUE_NAME, Name),
        ],
        # The optional unit right after a number, a vector or a channel.
        "unit": [
            (rf"(\s*)({_UNIT})", bygroups(Whitespace, Keyword.Type), "#pop"),
            (r"(\s*)(%)", bygroups(Whitespace, Keyword.Type), "#pop"),
            default("#pop"),
        ],
        "string": [
            (r"\\.", String.Escape),
            (r'[^"\\\n]+', String.Double),
            (r'"', String.Double, "#pop"),
            (r"\n", Whitespace, "#pop"),  # STRING cannot span lines
        ],
        # skeleton NAME ( PARAM = EXPR, ... )
        "parameters": [
            include("whitespace"),
            (rf"({_NAME})(\s*)(=)", bygroups(Name.Variable, Whitespace, Operator)),
            (r"\)", Punctuation, "#pop"),
            (r"\(", Punctuation, "parens"),
            (r",", Punctuation),
            include("value"),
            default("#pop"),
        ],
        "parens": [
            include("whitespace"),
            (r"\)", Punctuation, "#pop"),
            (r"\(", Punctuation, "#push"),
            include("value"),
            default("#pop"),
        ],
        # dof AXIS [LO, HI], AXIS ...: axis names outside the brackets only.
        "dof": [
            include("whitespace"),
            (words(DOF_AXES, suffix=_END_OF_WORD), Name.Attribute),
            (r"\[", Punctuation, "limits"),
            (r",", Punctuation),
            default("#pop"),
        ],
        "limits": [
            include("whitespace"),
            (r"\]", Punctuation, "#pop"),
            (r",", Punctuation),
            include("value"),
            default("#pop"),
        ],
        # dh NAME EXPR, NAME EXPR ...: `a` and `d` are DH names only where one is due.
        "dh": [
            include("whitespace"),
            (words(DH_NAMES, suffix=_END_OF_WORD), Name.Property, "dh-value"),
            (r",", Punctuation),
            default("#pop"),
        ],
        "dh-value": [
            include("whitespace"),
            include("value"),
            default("#pop"),
        ],
        # {| numbers |}: one token for the parser, read by numpy; only numbers belong.
        "frame-table": [
            (r"\|\}", Punctuation, "#pop"),
            (r"\s+", Whitespace),
            (rf"[+-]?(?:{_FLOAT})(?=[\s|])", Number.Float),
            (r"[+-]?\d+(?=[\s|])", Number.Integer),
            (r"[^\s|]+|\|", Error),
        ],
    }

    def analyse_text(text):
        """A skeleton or motion declaration at the start of a line is a strong hint."""
        if re.search(rf"^\s*(?:skeleton\s+{_NAME}\s*[({{]|motion\s+{_NAME}\s+of\s+{_NAME})", text, re.MULTILINE):
            return 0.8
        if re.search(r"^\s*joint\s+\w+\s+(?:root|of\s+\w+)\s*\{", text, re.MULTILINE):
            return 0.5
        return 0.0
