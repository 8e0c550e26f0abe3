"""Inline suppression: `// vhc: allow CODE` for a line, the next line, or a block."""

from __future__ import annotations

from vhdsl.rules.config import Config
from vhdsl.rules.runner import lint_file
from vhdsl.rules.suppress import suppressions
from vhdsl.source import SourceFile

SKELETON = """\
skeleton Leg {
    joint pelvis root {
        at (0, 0.9, 0) m
        dof tx, ty, tz
    }
    joint l_hip of pelvis {
        at (0.1, 0, 0) m
        dof rx [-150 deg, 30 deg]%(hip)s
        segment l_thigh { length 0.45 m }
    }
%(before_knee)s    joint l_knee of l_hip {
        at end
%(before_dof)s        dof rx [-15 deg, 170 deg]%(knee)s
        segment l_calf {
            length 0.45 m
            site l_heel at end
        }
    }
}
"""


def codes(tmp_path, hip="", knee="", before_knee="", before_dof=""):
    path = tmp_path / "leg.vh"
    text = SKELETON % {"hip": hip, "knee": knee, "before_knee": before_knee, "before_dof": before_dof}
    path.write_text(text, encoding="utf-8")
    diagnostics, sources = lint_file(str(path), Config())
    return [(d.code, sources[d.span.path].location(d.span.start)[0]) for d in diagnostics]


def test_without_suppression_three_findings(tmp_path):
    assert codes(tmp_path) == [("VH203", 8), ("VH203", 13), ("VH203", 13)]


def test_trailing_comment_covers_its_line(tmp_path):
    assert codes(tmp_path, hip="   // vhc: allow VH203") == [("VH203", 13), ("VH203", 13)]


def test_own_line_comment_covers_the_next_line(tmp_path):
    assert codes(tmp_path, before_dof="        // vhc: allow VH203\n") == [("VH203", 8)]
    assert codes(tmp_path, before_dof="        // vhc: allow VH203\n\n        // why\n") == [("VH203", 8)]


def test_own_line_comment_covers_only_the_next_line(tmp_path):
    found = codes(tmp_path, knee="\n        // vhc: allow VH203")
    # ... and, covering nothing, is reported as unused (VH503) on its own line
    assert found == [("VH203", 8), ("VH203", 13), ("VH203", 13), ("VH503", 14)]


def test_comment_before_a_block_covers_the_block(tmp_path):
    found = codes(tmp_path, before_knee="    // vhc: allow VH203 a hypermobile knee, on purpose\n")
    assert found == [("VH203", 8)]


def test_the_reason_after_the_codes_is_not_a_code():
    from vhdsl.rules.suppress import _selectors

    assert _selectors(" VH203, VH204 style.unused-site because VH999 ...") == ["VH203", "VH204", "style.unused-site"]
    assert _selectors(" vh2 anthropometry, style: the reason") == ["VH2", "anthropometry"]


def test_dotted_names_and_lists_work(tmp_path):
    assert codes(tmp_path, hip="  // vhc: allow VH101, anthropometry.range-of-motion") == [("VH203", 13), ("VH203", 13)]


def test_other_codes_are_not_suppressed(tmp_path):
    found = codes(tmp_path, hip="  // vhc: allow VH204")
    assert [c for c in found if c[0] == "VH203"] == [("VH203", 8), ("VH203", 13), ("VH203", 13)]
    assert ("VH503", 8) in found  # and the allow that hid nothing is reported


def test_comments_inside_strings_and_block_comments_are_ignored():
    source = SourceFile(
        "x.vh",
        'use "./a // vhc: allow VH203"\n/* // vhc: allow VH203 */\nskeleton S {\n    joint p root {}  // vhc: allow VH101\n}\n',
    )
    found = suppressions(source)
    assert [(sorted(s.codes), s.first, s.last) for s in found] == [(["VH101"], 4, 4)]


def test_block_from_a_trailing_comment_on_the_opening_line():
    source = SourceFile("x.vh", "skeleton S {  // vhc: allow VH501\n    joint p root {}\n}\nskeleton T {}\n")
    assert [(s.first, s.last) for s in suppressions(source)] == [(1, 3)]


def test_prefixes_and_groups_suppress_like_select(tmp_path):
    assert codes(tmp_path, hip="   // vhc: allow VH2") == [("VH203", 13), ("VH203", 13)]
    assert codes(tmp_path, hip="   // vhc: allow anthropometry") == [("VH203", 13), ("VH203", 13)]
    assert codes(tmp_path, hip="   // vhc: allow VH20") == [("VH203", 13), ("VH203", 13)]
    assert codes(tmp_path, before_knee="    // vhc: allow anthropometry, the knee on purpose\n") == [("VH203", 8)]


def test_block_comment_form(tmp_path):
    assert codes(tmp_path, hip="   /* vhc: allow VH203 */") == [("VH203", 13), ("VH203", 13)]
    assert codes(tmp_path, before_dof="        /* vhc: allow VH203\n           a hypermobile knee */\n") == [("VH203", 8)]


def test_unknown_selectors_are_reported_with_a_suggestion(tmp_path):
    path = tmp_path / "leg.vh"
    path.write_text(SKELETON % {"hip": "   // vhc: allow VH2O3, anthropometry.range-of-movement", "knee": "", "before_knee": "", "before_dof": ""})
    diagnostics, sources = lint_file(str(path), Config())
    unknown = [d for d in diagnostics if d.code == "VH504"]
    assert [d.message for d in unknown] == [
        "`VH2O3` in this allow matches no code",
        "`anthropometry.range-of-movement` in this allow matches no code",
    ]
    assert unknown[1].help.startswith("did you mean `anthropometry.range-of-motion`")
    assert sources[unknown[0].span.path].location(unknown[0].span.start) == (8, 37)
    # the unknown selectors suppress nothing: the hip's VH203 is still there
    assert ("VH203", 8) in [(d.code, sources[d.span.path].location(d.span.start)[0]) for d in diagnostics]


def test_an_allow_for_a_rule_that_did_not_run_is_not_unused(tmp_path):
    path = tmp_path / "leg.vh"
    path.write_text(SKELETON % {"hip": "   // vhc: allow VH501", "knee": "", "before_knee": "", "before_dof": ""})
    everything = lint_file(str(path), Config())[0]
    assert "VH503" in [d.code for d in everything]
    only_limits = lint_file(str(path), Config(select=["VH2"]))[0]
    assert [d.code for d in only_limits] == ["VH203", "VH203", "VH203"]
