"""`from <motion expression>`: parsing, checking (VH450–VH460), formatting and lowering
of composed motions, within a module and across modules."""

from __future__ import annotations

import numpy as np
import pytest

from tests.ir.support import ROOT, compile_text
from vhdsl.format import format_source
from vhdsl.ir import compose as C
from vhdsl.semantic import analyze_file, analyze_text
from vhdsl.source import SourceFile
from vhdsl.syntax.parser import parse_source

CLIPS = """use humanoid
motion reach of Humanoid {
    duration 1.2 s; once; interpolate slerp
    key 0 s { r_shoulder.rx = 0 deg; r_elbow.rx = -20 deg }
    key 1.2 s { r_shoulder.rx = -80 deg; r_shoulder.rz = 10 deg; r_elbow.rx = -30 deg }
}
motion sway of Humanoid {
    duration 2 s; loop
    key 0 s { vl5.rz = -5 deg; humanoid_root.tx = 0 m }
    key 1 s { vl5.rz = 5 deg; humanoid_root.tx = 2 cm }
}
"""


def problems(body: str, clips: str = CLIPS):
    _, diagnostics, _ = analyze_text(clips + body, "<test>")
    return [(d.code, f"{d.message} | {d.help}") for d in diagnostics if d.is_error]


def codes(body: str) -> list[str]:
    return [code for code, _ in problems(body)]


def test_a_composed_motion_lowers_to_the_same_ir_as_the_operations():
    model = compile_text(
        CLIPS
        + """
motion m of Humanoid { from sway repeat 2 then mirror reach speed 150 % crossfade 200 ms carry position }
motion n of Humanoid { from blend(reach 30 %, sway { 0 s = 0, 1 s = 100 % }) }
motion o of Humanoid { from layer(sway, reach weight 50 % relative rest) }
motion p of Humanoid { from mask(sway, reach on vl5) then reverse sway trim 10 % to 1.5 s offset 0.25 s }
"""
    )
    reach, sway = model.motion("reach"), model.motion("sway")
    expected = {
        "m": C.sequence(C.repeat(sway, 2), C.mirror(C.speed(reach, 1.5)), crossfade=0.2, carry="position"),
        "n": C.blend([reach, sway], [0.3, (np.array([0.0, 1.0]), np.array([0.0, 1.0]))]),
        "o": C.layer(sway, reach, weight=0.5, reference="rest"),
        "p": C.sequence(C.mask(sway, [(reach, "vl5")]), C.reverse(C.offset(C.trim(sway, 0.2, 1.5), 0.25))),  # prefixes bind loosest
    }
    for name, want in expected.items():
        got = model.motion(name)
        assert isinstance(got, C.ComposedMotionIR) and got.name == name
        assert got.duration == pytest.approx(want.duration) and got.loop == want.loop
        t = np.linspace(-0.5, want.duration + 0.5, 301)
        assert np.array_equal(got.values_at(t), want.values_at(t)), name
    assert model.motion("m").duration == pytest.approx(4.0 + 0.8 - 0.2)


def test_composition_works_across_modules(tmp_path):
    (tmp_path / "clips.vh").write_text(CLIPS)
    (tmp_path / "main.vh").write_text('use humanoid\nuse "./clips.vh"\nmotion both of Humanoid { from reach then sway }\n')
    program, diagnostics, _ = analyze_file(str(tmp_path / "main.vh"))
    assert program is not None, [d.message for d in diagnostics]
    assert program.local_motions == ["both"]
    both = program.motions["both"]
    assert both.composition.operation == "sequence" and both.duration == pytest.approx(3.2)


def test_composed_motions_may_use_each_other_in_any_order():
    model = compile_text(CLIPS + "motion b of Humanoid { from a speed 2 }\nmotion a of Humanoid { from reach then reach }\n")
    assert model.motion("b").duration == pytest.approx(1.2)
    assert list(model.program.local_motions) == ["reach", "sway", "b", "a"]


@pytest.mark.parametrize(
    "body, code, words",
    [
        ("motion m of Humanoid { from rech }", "VH450", "did you mean"),
        ("motion a of Humanoid { from b }\nmotion b of Humanoid { from a then reach }", "VH451", "made of itself"),
        ("motion m of Humanoid { from m }", "VH451", "made of itself"),
        ("motion m of Humanoid { from reach; duration 2 s }", "VH453", "timing settings"),
        ("motion m of Humanoid { from reach then sway crossfade 1.5 s }", "VH454", "does not fit"),
        ("motion m of Humanoid { from reach then sway crossfade 0.5 }", "VH110", "no unit"),
        ("motion m of Humanoid { from reach repeat 2.5 }", "VH455", "whole number"),
        ("motion m of Humanoid { from reach repeat 0 }", "VH455", "at least 1"),
        ("motion m of Humanoid { from reach trim 0.5 s to 2 s }", "VH456", "cannot trim"),
        ("motion m of Humanoid { from reach trim 80 % to 20 % }", "VH456", "cannot trim"),
        ("motion m of Humanoid { from reach offset -1 s }", "VH456", "later"),
        ("motion m of Humanoid { from reach speed 0 }", "VH457", "above 0"),
        ("motion m of Humanoid { from reach speed 2 s }", "VH111", "plain number"),
        ("motion m of Humanoid { from blend(reach -1, sway) }", "VH457", "negative"),
        ("motion m of Humanoid { from blend(reach 0, sway 0 %) }", "VH460", "all 0"),
        ("motion m of Humanoid { from blend(reach { 1 s = 1, 0 s = 0 }, sway) }", "VH460", "not after"),
        ("motion m of Humanoid { from mask(reach, sway on vl6) }", "VH101", "no joint `vl6`"),
        ("motion m of Humanoid { from reach repeat 2 stride (0, 1, 0) m }", "VH458", "y component"),
    ],
)
def test_bad_compositions_are_reported(body, code, words):
    found = problems(body)
    assert any(c == code and words in m for c, m in found), found


def test_motions_of_another_skeleton_cannot_be_composed():
    other = "skeleton Tiny { joint root root { dof tx, tz, ry } }\nmotion hop of Tiny { key 0 s { root.tx = 0 m }\nkey 1 s { root.tx = 1 m } }\n"
    found = problems("motion m of Humanoid { from blend(reach, hop) }", CLIPS + other)
    assert [c for c, _ in found] == ["VH452"] and "drives skeleton `Tiny`" in found[0][1]


def test_a_root_that_cannot_carry_over_is_reported():
    clips = "skeleton Arm { joint base root { dof rz } joint hand of base { at (0, 0.3, 0) m; dof rx } }\nmotion lift of Arm { key 0 s { hand.rx = 0 deg }\nkey 1 s { hand.rx = 40 deg } }\n"
    found = problems("motion m of Arm { from lift then lift }", clips)
    assert [c for c, _ in found] == ["VH458"] and "carry none" in found[0][1]
    assert problems("motion m of Arm { from lift then lift carry none }", clips) == []


def test_a_skeleton_without_mirror_images_cannot_be_mirrored():
    clips = "skeleton Arm { joint base root { dof tx, tz, ry } joint hand of base { at (0, 0.3, 0) m; orient (0, 0, 1) 30 deg; dof rx } }\nmotion lift of Arm { key 0 s { hand.rx = 0 deg }\nkey 1 s { hand.rx = 40 deg } }\n"
    found = problems("motion m of Arm { from mirror lift }", clips)
    assert [c for c, _ in found] == ["VH459"] and "hand.rx" in found[0][1]


FORMS = """motion m of Humanoid {
    from walk then mirror reach speed 80 % crossfade 0.3 s carry position
}

motion n of Humanoid {
    from blend(walk 30 %, reach { 0 s = 1, 1 s = 0 }, run)
}

motion o of Humanoid {
    from layer(walk, breathe weight 50 % relative rest)
        then mask(walk, reach on vl5, wave on r_shoulder)
}

motion p of Humanoid {
    from (walk then run) repeat 4 stride (0, 0, 1.3) m carry none trim 10 % to 2 s offset 0.2 s
}

motion q of Humanoid {
    from reverse (walk then run)
}

motion r of Humanoid {
    from walk then (run repeat 2 carry none)
}
"""


def fmt(text: str) -> str:
    printed, diagnostics = format_source(SourceFile("<fmt>", text))
    assert printed is not None, [d.message for d in diagnostics]
    return printed


def test_the_formatter_prints_motion_expressions_canonically():
    source = SourceFile("<fmt>", FORMS)
    module, errors = parse_source(source)
    assert not errors
    assert fmt(FORMS) == FORMS  # already canonical: unchanged
    messy = FORMS.replace("    from walk then mirror", "  from   walk\nthen   mirror").replace("(walk 30 %,", "( walk 30 % ,").replace("{ 0 s = 1, 1 s = 0 }", "{0 s=1,1 s=0,}")
    assert fmt(messy) == FORMS
    long = "motion s of Humanoid {\n    from " + " then ".join(["walk speed 80 %"] * 6) + "\n}\n"
    printed = fmt(long)
    assert printed.splitlines()[1] == "    from walk speed 80 %" and printed.splitlines()[2] == "        then walk speed 80 %"
    reparsed, errors = parse_source(SourceFile("<fmt>", printed))
    original, _ = parse_source(SourceFile("<fmt>", long))
    assert not errors and reparsed == original


def test_precedence_postfix_binds_tighter_than_prefix_and_then():
    module, errors = parse_source(SourceFile("<p>", "motion m of S { from mirror a speed 2 then b repeat 3 carry none }"))
    assert not errors
    expr = module.items[0].items[0].source
    assert type(expr).__name__ == "SequenceExpr" and expr.carry is None
    assert type(expr.first).__name__ == "MirrorExpr" and type(expr.first.motion).__name__ == "SpeedExpr"
    assert type(expr.second).__name__ == "RepeatExpr" and expr.second.carry.mode == "none"


def test_the_example_composes_a_used_modules_walk():
    program, diagnostics, _ = analyze_file(str(ROOT / "examples" / "composition.vh"))
    assert program is not None, [d.message for d in diagnostics]
    operations = set()

    def walk(node):
        operations.add(node.operation)
        for child in node.operands:
            walk(child)

    for name in program.local_motions:
        if program.motions[name].composition is not None:
            walk(program.motions[name].composition)
    assert operations >= {"sequence", "repeat", "blend", "layer", "mask", "speed", "reverse", "trim", "offset", "mirror", "motion"}
    assert "walk" not in program.local_motions and "walk" in program.motions
