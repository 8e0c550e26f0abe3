"""The fast parse path (vhdsl/syntax/driver.py and the key-line reader in parser.py)
against lark's own LALR loop: the same AST, spans included, on generated key lines
in many layouts, on every example and stdlib file; and the same diagnostics on broken
input, because a failed fast parse is parsed again by lark's loop."""

from __future__ import annotations

import random
from pathlib import Path

import pytest

import vhdsl.syntax.parser as parser
from vhdsl.source import SourceFile

ROOT = Path(__file__).resolve().parents[2]


def slow_parse(text: str, path: str = "t.vh"):
    """lark's own loop and VhLexer, as parse_source ran before the fast path."""
    source = SourceFile(path, text)
    lark = parser.lark_parser()
    with parser._lock:
        parser._builder.source = source
        parser._builder.to_byte = None if source.is_ascii else source.char_to_byte
        parser._builder.depths = {}
        return lark.parse(text)


def fast_parse(text: str, path: str = "t.vh"):
    module, problems = parser.parse_source(SourceFile(path, text))
    assert not problems, problems
    return module


TAB, NEWLINE = "\t", "\n"
SKELETON = "skeleton S {\n  joint pelvis root {\n    dof tx, rx, ry, rz\n  }\n  joint knee of pelvis {\n    dof rx, ry, rz\n  }\n}\n"


def key_lines(rng: random.Random, n: int) -> list[str]:
    """Key lines in layouts the one-match reader takes and layouts it must leave to
    the token-by-token parse (comments, line breaks, expressions, signs)."""
    numbers = ["0", "1", "0.5", "12.25", ".5", "5.", "1e2", "2.5E-1", "007"]
    units = ["", " deg", "deg", " rad", " m", " cm", "%", " %", " s", " ms"]
    lines = []
    for _ in range(n):
        parts = []
        for _ in range(rng.randint(0, 4)):
            sign = rng.choice(["", "", "-", "- ", "-  "])
            value = rng.choice([f"{sign}{rng.choice(numbers)}{rng.choice(units)}", "2 * 3 deg", "(1 deg)", "+1 deg", "--1 deg", "x"])
            joint, axis = rng.choice(["pelvis", "knee", "rest", "key", "at"]), rng.choice(["rx", "ry", "rz", "tx"])
            before, after = rng.choice(["", " ", "  "]), rng.choice(["", " ", TAB])
            parts.append(f"{joint}.{axis}{before}={after}{value}")
        separators = [rng.choice([";", ",", " ;", "; ", ",  "]) for _ in parts]
        body = "".join(p + (s if i < len(parts) - 1 else "") for i, (p, s) in enumerate(zip(parts, separators)))
        if parts and rng.random() < 0.3:
            body += rng.choice([";", ",", " ;"])
        gap = rng.choice([" ", "", "  ", TAB, " /* c */ ", NEWLINE + "    "])
        time = f"{rng.choice(numbers)}{rng.choice(['', ' s', 's', ' ms', ' %', ' cycle'])}"
        end = rng.choice([" ", "", " // end" + NEWLINE])
        lines.append(f"  key {time}{rng.choice([' ', ''])}{{{gap}{body}{end}}}" + NEWLINE)
    return lines


def accepted(keys: list[str], head: str) -> list[str]:
    """The generated keys that lark's own loop accepts inside ``head`` (a motion's
    opening lines): the others are syntax errors, compared by another test."""
    ok = []
    for key in keys:
        try:
            slow_parse(SKELETON + head + key + "}\n")
        except Exception:
            continue
        ok.append(key)
    return ok


def spy_on_key_reader(monkeypatch) -> list:
    """What the key reader returns each time it is offered a key (None: it left the key
    to the token path; else a run of keys and its end), appended to the list returned,
    in order."""
    results = []
    name, read = parser._SHORTCUTS["KEY"]
    monkeypatch.setitem(parser._SHORTCUTS, "KEY", (name, lambda *args: results.append(read(*args)) or results[-1]))
    return results


def keys_seen(results) -> int:
    """How many keys the reader was shown: one per refusal, a run's length per run."""
    return sum(len(result[0]) if result is not None else 1 for result in results)


@pytest.mark.parametrize("seed", range(6))
def test_generated_key_lines_parse_to_the_same_ast_with_spans(seed, monkeypatch):
    rng = random.Random(seed)
    head = "motion m of S {\n  duration 1 s\n"
    ok = accepted(key_lines(rng, 300), head)
    assert len(ok) > 100  # most generated lines are valid
    text = SKELETON + head + "".join(ok) + "}\n"
    results = spy_on_key_reader(monkeypatch)
    assert fast_parse(text).to_json() == slow_parse(text).to_json()
    taken = sum(len(result[0]) for result in results if result is not None)
    assert keys_seen(results) == len(ok) and 0 < taken < len(ok)  # both the key reader and the fallback were exercised
    assert sum(result is not None for result in results) > 1  # runs end at a key the reader leaves to the token path


def repository_parses():
    """(path, text, lark's AST as JSON) of every example, stdlib and test .vh file that
    lark's loop parses (error fixtures are left out: see the malformed tests)."""
    paths = sorted((ROOT / "examples").glob("*.vh")) + sorted((ROOT / "stdlib").glob("*.vh")) + sorted((ROOT / "tests").rglob("*.vh"))
    for path in paths:
        text = path.read_text(encoding="utf-8")
        try:
            expected = slow_parse(text, str(path)).to_json()
        except Exception:
            continue
        yield path, text, expected


def test_every_example_and_stdlib_file_parses_the_same():
    compared = 0
    for path, text, expected in repository_parses():
        assert fast_parse(text, str(path)).to_json() == expected, path
        compared += 1
    assert compared > 20


def test_non_ascii_text_takes_the_fast_path_with_byte_spans(monkeypatch):
    """A file that is not ASCII (in its comments and strings) is read by the fast loop
    and the readers as its bytes: byte spans, and strings decoded as written."""
    joints, keys = spy_on_joint_reader(monkeypatch), spy_on_key_reader(monkeypatch)
    text = (
        'use "./épaule — ü.vh"\n// é\nskeleton S {\n  joint pelvis root { dof tx, rx, ry, rz /* ∑ 😀 */ original "Bassin é" }\n'
        '  joint knee of pelvis { dof rx, ry, rz; segment s { site tip at end original "Pointe — ü" } }\n'
        '  joint odd of knee { at (1 mm + 1 mm, 0, 0) original "Œil" }\n}\n'
        "motion m of S {\n  duration 1 s // ∞\n  key 0.5 s { knee.rx = -5 deg /* ö */ }\n}\n"
    )
    fast = fast_parse(text)
    assert fast.to_json() == slow_parse(text).to_json()
    assert fast.items[0].target.value == "./épaule — ü.vh"
    assert [r is not None for r in joints] == [True, True, False] and all(keys)
@pytest.mark.parametrize(
    "line",
    [
        "key 0.5 s { knee.rx = 5 deg;; }",
        "key 0.5 s { knee.qx = 5 deg }",
        "key 0.5 s { knee.rx = 5 degx }",
        "key 0.5 s { knee.rx = 5 deg ",
        "key { knee.rx = 5 deg }",
        "key 0.5 s { knee.rx 5 deg }",
    ],
)
def test_broken_keys_get_lark_s_diagnostic(line):
    """A failed fast parse falls back to lark's loop: the diagnostic is exactly the one
    lark's loop gives (errors.syntax_diagnostic over its exception)."""
    from lark.exceptions import UnexpectedInput

    from vhdsl.syntax.errors import syntax_diagnostic

    text = SKELETON + "motion m of S {\n  duration 1 s\n  " + line + "\n}\n"
    source = SourceFile("t.vh", text)
    with pytest.raises(UnexpectedInput) as raised:
        slow_parse(text)
    expected = syntax_diagnostic(source, raised.value, parser.lark_parser())
    module, problems = parser.parse_source(SourceFile("t.vh", text))
    assert module is None and problems == [expected]


@pytest.mark.parametrize("enabled", [True, False])
@pytest.mark.parametrize("body", ["knee.rx = 5 deg", "knee.rx = "])
def test_the_collector_is_paused_during_a_parse_and_left_as_it_was(enabled, body, monkeypatch):
    """parse_source turns the cyclic collector off while it builds the AST (its full
    passes re-traversed every node built so far) and back on only if it was on,
    for a good parse and a failed one alike."""
    import gc

    seen = []
    name, read = parser._SHORTCUTS["KEY"]

    def spy(text, position):
        seen.append(gc.isenabled())
        return read(text, position)

    monkeypatch.setitem(parser._SHORTCUTS, "KEY", (name, spy))
    text = SKELETON + "motion m of S {\n  key 1 s { " + body + " }\n}\n"
    was = gc.isenabled()
    (gc.enable if enabled else gc.disable)()
    try:
        module, problems = parser.parse_source(SourceFile("t.vh", text))
        assert gc.isenabled() is enabled
    finally:
        (gc.enable if was else gc.disable)()
    assert (module is None) == bool(problems) == body.endswith("= ")
    assert seen and not any(seen)


def test_nodes_from_the_generated_makers_are_ordinary_nodes():
    """The hot paths' positional makers build what _make and the validating
    constructor build: equal, with the same fields set, dumpable and copyable."""
    from vhdsl.source import Span
    from vhdsl.syntax import ast

    span = Span("t.vh", 3, 9)
    made = parser._new_quantity(span, 5.0, "deg")
    built = ast.Quantity(span=span, value=5.0, unit="deg")
    assert made == built and made.span == built.span
    assert made.model_fields_set == built.model_fields_set == {"span", "value", "unit"}
    assert made.model_dump() == built.model_dump()
    assert made.model_copy() == made and repr(made) == repr(built)
    key = parser._new_key_decl(span, made, [])
    assert key.to_json() == ast.KeyDecl(span=span, time=built, assignments=[]).to_json()


def test_a_node_s_attributes_are_set_as_on_any_object():
    """ast.Node's __setattr__ is object's (so the makers set fields with plain stores,
    see vhdsl/syntax/nodes.py): a field assigned on a parsed node or a constructed one
    is stored and seen by ==, the dumps and the JSON form; a name that is not a field
    is stored too and seen by none of them; every node class keeps it."""
    from vhdsl.source import Span
    from vhdsl.syntax import ast
    from vhdsl.syntax.nodes import FIELDS

    assert all(cls.__setattr__ is object.__setattr__ and cls.__delattr__ is object.__delattr__ for cls in FIELDS)
    span = Span("t.vh", 3, 9)
    made = parser._new_quantity(span, 5.0, "deg")
    built = ast.Quantity(span=span, value=5.0, unit="deg")
    made.unit, built.unit = "rad", "rad"
    assert made == built and made.unit == "rad" and made.model_dump()["unit"] == built.model_dump()["unit"] == "rad"
    made.value = 6.0
    assert made != built and made.to_json()["value"] == 6.0
    made.value, made.note = 5.0, "not a field"
    assert made == built and made.to_json() == built.to_json() and made.model_dump() == built.model_dump()
    del made.note
    assert not hasattr(made, "note") and made.model_fields_set == {"span", "value", "unit"}
    joint = fast_parse(SKELETON).items[0].items[0]
    joint.name.value = "hips"
    assert joint.to_json()["name"]["value"] == "hips" and joint.name == ast.Ident(span=span, value="hips")


GAPS = ["", " ", "\t", "\n", "\r\n", "\r", " // c\n", "// x // y\n", "/* c */", "/***/", "/* a /* b **/", "/*\n*/", " /* * / */ "]


@pytest.mark.parametrize("seed", range(4))
def test_keys_with_gaps_and_comments_between_any_tokens(seed, monkeypatch):
    """The key reader skips the lexer's gaps (white space, both comment forms, every
    line end) between any two tokens of a key: the same AST and spans as lark's loop,
    and it takes most of these keys (only sign and expression forms are left to the
    token path)."""
    rng = random.Random(100 + seed)

    def gap(required=False):
        found = rng.choice(GAPS)
        return found or (" " if required else "")

    keys = []
    for _ in range(150):
        parts = [f"key{gap(True)}{rng.choice(['0', '1.5', '.25', '2e1'])}{gap()}{rng.choice(['', 's', 'ms', '%'])}{gap()}{{{gap()}"]
        count = rng.randint(0, 3)
        for i in range(count):
            sign = rng.choice(["", "", f"-{gap()}"])
            unit = rng.choice(["", f"{gap(True)}deg", "deg", f"{gap()}%", f"{gap(True)}rad"])
            separator = (rng.choice([";", ","]) + gap()) if i < count - 1 or rng.random() < 0.3 else ""
            parts.append(f"{rng.choice(['pelvis', 'knee'])}{gap()}.{gap()}{rng.choice(['rx', 'ry', 'tz'])}{gap()}={gap()}{sign}{rng.choice(['5', '0.5', '12'])}{unit}{gap()}{separator}")
        parts.append("}\n")
        keys.append("  " + "".join(parts))
    ok = accepted(keys, "motion m of S {\n")
    assert len(ok) > 100
    results = spy_on_key_reader(monkeypatch)
    text = SKELETON + "motion m of S {\n" + "".join(ok) + "}\n"
    assert fast_parse(text).to_json() == slow_parse(text).to_json()
    assert keys_seen(results) == len(ok) and sum(len(r[0]) for r in results if r is not None) > 0.9 * len(ok)


def test_an_inlined_list_grows_in_place():
    """`list _item` rules (a motion's items, a skeleton's joints) splice into the
    list built so far without copying it, as lark's own filter does: a copy per item
    made a big motion's parse quadratic."""
    from vhdsl.syntax.driver import Inline, _splice

    grown = Inline(["a"])
    for pattern, rest in [((True, True), [Inline(["b"])]), ((True, False), ["c"]), ((True, False, True), ["d", Inline(["e"])])]:
        assert _splice(pattern, inline=True)([grown, *rest]) is grown
    assert grown == ["a", "b", "c", "d", "e"]
    plain = _splice((True, False), inline=False)([Inline(["x"]), "y"])
    assert type(plain) is list and plain == ["x", "y"]


# ---------------------------------------------------------------- the joint reader


def spy_on_joint_reader(monkeypatch) -> list:
    """What the joint reader returns for each joint it is offered (None: it left the
    joint to the token path), appended to the list returned, in order."""
    results = []
    name, read = parser._SHORTCUTS["JOINT"]
    monkeypatch.setitem(parser._SHORTCUTS, "JOINT", (name, lambda *args: results.append(read(*args)) or results[-1]))
    return results


def structural_joints(rng: random.Random, n: int, gaps=("", " ", "  ", "\n    ")) -> list[str]:
    """Joints in the statements the joint reader takes, with random gaps (white space,
    both comment forms, every line end) between every two tokens, numbers, units,
    signs and names that are keywords elsewhere; and forms it must leave to the token
    path (operators, parentheses, `+`, `dh`, two signs, a missing separator)."""
    numbers = ["0", "1", "0.5", "12.25", ".5", "5.", "1e2", "2.5E-1", "007", "0.001"]
    units = ["", "m", "cm", "mm", "deg", "rad", "H", "BM", "kg", "%", "in", "s"]
    names = ["hip", "knee", "at", "end", "of", "root", "dof", "segment", "com", "m", "rx", "a", "site", "original", "_x9"]

    def gap(required=False):
        found = rng.choice(gaps)
        return found or (" " if required else "")

    def word(text):  # a word token: a gap that separates it from a word before and after
        return f"{gap(True)}{text}{gap(True)}"

    def value():
        sign = rng.choice(["", "", "", f"-{gap()}", f"+{gap()}", f"-{gap()}-"])
        if rng.random() < 0.15:
            return sign + word(rng.choice(names))
        if rng.random() < 0.05:
            return rng.choice(["1 mm + 2 mm", "(1 m)", "2 * height", "1 m / 2"])
        unit = rng.choice(units)
        return f"{sign}{rng.choice(numbers)}{gap(True) if unit and rng.random() < 0.5 else ''}{word(unit) if unit else gap()}"

    def vector():
        unit = word(rng.choice(units[1:])) if rng.random() < 0.5 else gap()
        return f"({gap()}{value()},{gap()}{value()},{gap()}{value()}){unit}"

    def target():
        return rng.choice([vector(), vector(), word("end"), f"{word('end')}of{word(rng.choice(names))}"])

    def semi():
        return rng.choice(["", "", f";{gap()}", ";;"]) if rng.random() < 0.97 else ""

    def segment_item():
        kind = rng.choice(["length", "mass", "com", "gyration", "direction", "site", "original"])
        if kind == "gyration":
            about = f"{word('about')}{rng.choice(['com', 'proximal', 'distal'])}" if rng.random() < 0.5 else ""
            return f"{word(kind)}{value()}{about}{gap(True)}{semi()}"
        if kind == "direction":
            return f"{word(kind)}{vector()}{semi()}"
        if kind == "site":
            original = f"{word('original')}\"Tip {rng.randint(0, 9)}\\\"x\"" if rng.random() < 0.3 else ""
            return f"{word(kind)}{rng.choice(names)}{word('at')}{target()}{original}{gap(True)}{semi()}"
        if kind == "original":
            return f"{word(kind)}\"the {rng.randint(0, 9)}\"{gap()}{semi()}"
        return f"{word(kind)}{value()}{gap(True)}{semi()}"

    def joint_item():
        kind = rng.choice(["at", "at", "dof", "dof", "segment", "orient", "original", "dh"])
        if kind == "at":
            return f"{word('at')}{target()}{gap(True)}{semi()}"
        if kind == "dof":
            specs = []
            for _ in range(rng.randint(1, 3)):
                limits = f"[{gap()}{value()},{gap()}{value()}]" if rng.random() < 0.6 else ""
                specs.append(f"{rng.choice(['rx', 'ry', 'rz', 'tx', 'ty', 'tz'])}{gap()}{limits}{gap()}")
            separator = rng.choice([",", ",", ", ", " ,"]) if rng.random() < 0.97 else " "
            return f"{word('dof')}{separator.join(specs)}{gap(True)}{semi()}"
        if kind == "segment":
            items = "".join(segment_item() for _ in range(rng.randint(0, 5)))
            return f"{word('segment')}{rng.choice(names)}{gap()}{{{gap()}{items}}}{gap()}"
        if kind == "orient":
            return f"{word('orient')}{vector()}{value()}{gap(True)}{semi()}"
        if kind == "original":
            return f"{word('original')}\"J {rng.randint(0, 9)}\"{gap()}{semi()}"
        return f"{word('dh')}a 1 m, alpha 90 deg{gap(True)}{semi()}"

    joints = []
    for i in range(n):
        parent = word("root") if i == 0 or rng.random() < 0.2 else f"{word('of')}{rng.choice(names)}"
        items = "".join(joint_item() for _ in range(rng.randint(0, 5)))
        joints.append(f"  joint{word(rng.choice(names) + str(i) if rng.random() < 0.8 else rng.choice(names))}{parent}{gap()}{{{gap()}{items}}}\n")
    return joints


def accepted_joints(joints: list[str]) -> list[str]:
    """The generated joints that lark's own loop accepts in a skeleton."""
    ok = []
    for joint in joints:
        try:
            slow_parse("skeleton S {\n" + joint + "}\n")
        except Exception:
            continue
        ok.append(joint)
    return ok


STRUCTURAL_GAPS = [
    "", " ", "\t", "\n", "\r\n", "\r", " // c\n", "// x // y\n", "/* c */", "/***/", "/* a /* b **/", "/*\n*/", " /* * / */ ",
    " // é — ∑\n", "/* 😀 */", "/* a *//* b */", " /* a */ // b\n  /**/\t", "\f ", "//\n//\n", "/* x */\r\n\t/* y */ ",
]


@pytest.mark.parametrize("seed", range(6))
def test_generated_joints_parse_to_the_same_ast_with_spans(seed, monkeypatch):
    """The joint reader builds exactly what lark's loop builds, spans included, on
    joints of every statement it reads, with gaps and comments between any tokens;
    it reads most of them and leaves the forms it does not read to the token path."""
    rng = random.Random(200 + seed)
    gaps = STRUCTURAL_GAPS if seed % 2 else ("", " ", " ", "\n    ")
    ok = accepted_joints(structural_joints(rng, 250, gaps))
    assert len(ok) > 80
    text = "skeleton S {\n" + "".join(ok) + "}\n"
    results = spy_on_joint_reader(monkeypatch)
    assert fast_parse(text).to_json() == slow_parse(text).to_json()
    taken = sum(1 for result in results if result is not None)
    assert len(results) == len(ok) and 0.4 * len(ok) < taken < len(ok)


@pytest.mark.parametrize("seed", range(3))
def test_broken_joints_get_lark_s_diagnostic(seed):
    """A joint the reader cannot finish, or finishes and lark's loop then rejects, is
    parsed again by lark's loop: the diagnostic is exactly lark's. The broken joints are
    generated joints with one token dropped, doubled or replaced."""
    from lark.exceptions import UnexpectedInput

    from vhdsl.syntax.errors import syntax_diagnostic

    rng = random.Random(300 + seed)
    compared = 0
    for joint in structural_joints(rng, 120):
        tokens = joint.split(" ")
        at = rng.randrange(len(tokens))
        tokens[at : at + 1] = rng.choice([[], [tokens[at]] * 2, ["}"], [";"], ["of"], ["1"], ["deg"], ["("]])
        text = "skeleton S {\n" + " ".join(tokens) + "}\n"
        try:
            slow_parse(text)
            continue  # still valid
        except UnexpectedInput as error:
            expected = [syntax_diagnostic(SourceFile("t.vh", text), error, parser.lark_parser())]
        except parser._StopParse as error:
            expected = [error.diagnostic]
        module, problems = parser.parse_source(SourceFile("t.vh", text))
        assert module is None and problems == expected, text
        compared += 1
    assert compared > 40


def test_the_readers_take_the_repository_s_files(monkeypatch):
    """Every example, stdlib and test .vh file (comments with non-ASCII text included):
    the joint reader takes most of their joints, and the AST is lark's."""
    joints = spy_on_joint_reader(monkeypatch)
    compared = 0
    for path, text, expected in repository_parses():
        assert fast_parse(text, str(path)).to_json() == expected, path
        compared += 1
    assert compared > 20
    assert sum(r is not None for r in joints) > 0.8 * len(joints) > 50


def test_a_big_parse_moves_what_it_built_to_the_oldest_generation(monkeypatch):
    """After a parse of parser.PROMOTE_AT characters or more with the collector on, the
    AST is in the collector's oldest generation (moved there without a traversal), the
    young generations hold nothing of it, and nothing stays frozen; with the collector
    off (as a command's stages pause it) the generations are left alone."""
    import gc

    monkeypatch.setattr(parser, "PROMOTE_AT", 200)
    was = gc.isenabled()
    gc.enable()
    try:
        def generation(node):
            return next((g for g in range(3) if any(o is node for o in gc.get_objects(generation=g))), None)

        gc.disable()
        paused = fast_parse(SKELETON * 2)
        assert generation(paused) == 0
        gc.enable()
        module, problems = parser.parse_source(SourceFile("t.vh", SKELETON * 2 + "skeleton {"))
        assert module is None and problems
        big = fast_parse(SKELETON * 2)
        assert generation(big) == generation(big.items[0].items[0].name) == 2
        assert gc.get_freeze_count() == 0 and gc.isenabled()
    finally:
        (gc.enable if was else gc.disable)()
