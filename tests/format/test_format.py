"""`vhc fmt` on the real files and on hand-written layouts: canonical, idempotent,
meaning kept (same AST, spans aside), every comment kept.

The stdlib and example files are in canonical form (CI also runs
``vhc fmt --check examples stdlib``); taking every line's indentation away and
formatting gives each of them back byte for byte.
"""

from __future__ import annotations

import textwrap

import pytest

from tests.conftest import example_files
from vhdsl.format import FormatError, check_equivalent, comment_texts, format_text
from vhdsl.source import SourceFile
from vhdsl.syntax.parser import parse_source

FILES = example_files()
IDS = [f"{p.parent.name}/{p.name}" for p in FILES]


def parse(text: str):
    module, diagnostics = parse_source(SourceFile("case.vh", text))
    assert module is not None, diagnostics
    return module


def fmt(text: str) -> str:
    return format_text(textwrap.dedent(text).lstrip("\n"))


def assert_sound(text: str) -> str:
    """Format ``text`` and check every invariant; return the result."""
    once = format_text(text)
    assert check_equivalent(SourceFile("case.vh", text), once) is None
    assert parse(once) == parse(text)
    assert comment_texts(once) == comment_texts(text)
    assert format_text(once) == once, "formatting is not idempotent"
    return once


# ---------------------------------------------------------------------- the real files


@pytest.mark.parametrize("path", FILES, ids=IDS)
def test_real_files_are_canonical(path):
    text = path.read_text(encoding="utf-8")
    assert format_text(text, str(path)) == text, f"run `vhc fmt {path}`"


@pytest.mark.parametrize("path", FILES, ids=IDS)
def test_real_files_keep_meaning_and_comments(path):
    assert_sound(path.read_text(encoding="utf-8"))


@pytest.mark.parametrize("path", FILES, ids=IDS)
def test_layout_does_not_depend_on_indentation(path):
    text = path.read_text(encoding="utf-8")
    flat = "".join(line.lstrip() for line in text.splitlines(True))
    assert flat != text
    assert format_text(flat, str(path)) == text


@pytest.mark.parametrize("path", FILES, ids=IDS)
def test_layout_does_not_depend_on_spacing_inside_lines(path):
    """Doubling every run of spaces outside comments changes nothing either."""
    import re

    text = path.read_text(encoding="utf-8")
    out = []
    for line in text.splitlines(True):
        code, sep, comment = line.partition("//")
        out.append(re.sub(r"(?<=\S) (?=\S)", "   ", code) + sep + comment)
    assert format_text("".join(out), str(path)) == text


# ---------------------------------------------------------------------- numbers and expressions


def test_numbers_are_printed_as_written():
    text = "skeleton S { joint a root { at (0.4049, -1.571, 1e-3) m; orient (0, 0, 1) 5. deg\n segment s { length .5 m; mass 1E+2 kg; com 0.50 } } }\n"
    out = assert_sound(text)
    for number in ["0.4049", "-1.571", "1e-3", "5. deg", ".5 m", "1E+2 kg", "com 0.50"]:
        assert number in out


def test_parentheses_the_user_wrote_are_kept_once():
    out = assert_sound("skeleton S(h = 1 m) { joint a root { segment s { length ((h)) * (2 + 3) / (4 * h) - -(1 m) } } }\n")
    assert "length (h) * (2 + 3) / (4 * h) - -(1 m)" in out


def test_operators_spaced_unary_minus_attached():
    out = assert_sound("skeleton S(h=1 m,w=2*3-1){joint a root{at(0,-h/2,0);dof rx[-5deg,+5deg]}}\n")
    assert "skeleton S(h = 1 m, w = 2 * 3 - 1) {" in out
    assert "at (0, -h / 2, 0)" in out
    assert "dof rx [-5 deg, 5 deg]" in out


# ---------------------------------------------------------------------- layout


def test_one_statement_per_line_no_semicolons_four_spaces():
    out = assert_sound("use humanoid;\nmotion m of Humanoid { duration 1 s; loop; interpolate linear; key 0 s { l_knee.rx = 1 deg } }\n")
    assert out == textwrap.dedent(
        """\
        use humanoid

        motion m of Humanoid {
            duration 1 s
            loop
            interpolate linear

            key 0 s { l_knee.rx = 1 deg }
        }
        """
    )


def test_blank_lines_collapse_to_one_and_stay_where_they_were():
    out = assert_sound("\n\nuse humanoid\n\n\n\nmotion m of Humanoid {\n\n  loop\n\n\n  once\n\n}\n\n\n")
    assert out == "use humanoid\n\nmotion m of Humanoid {\n    loop\n\n    once\n}\n"


def test_the_layout_adds_blank_lines_between_declarations_joints_and_before_keys():
    text = (
        "// header\nuse a\nuse b\nskeleton S { table seed\n// the root\njoint r root { }\njoint k of r { }\nmirror k }\n"
        "motion m of S { loop\n// first key\nkey 0 s { k.rx = 1 deg }\nkey 1 s { k.rx = 2 deg } }\n"
    )
    assert assert_sound(text) == textwrap.dedent(
        """\
        // header

        use a
        use b

        skeleton S {
            table seed

            // the root
            joint r root {}

            joint k of r {}

            mirror k
        }

        motion m of S {
            loop

            // first key
            key 0 s { k.rx = 1 deg }
            key 1 s { k.rx = 2 deg }
        }
        """
    )


def test_a_blank_line_the_user_put_among_leading_comments_is_kept_instead():
    out = assert_sound("skeleton S { table seed\n// about the table\n\n// the root\njoint r root { } }\n")
    assert out == "skeleton S {\n    table seed\n    // about the table\n\n    // the root\n    joint r root {}\n}\n"


def test_key_lines_are_kept_and_joined_with_semicolons():
    out = assert_sound(
        "use humanoid\nmotion m of Humanoid { key 0 % {\n"
        "l_hip.rx = 1 deg , l_knee.rx = 2 deg;\n r_hip.rx = 3 deg; }\n}\n"
    )
    assert "    key 0 % {\n        l_hip.rx = 1 deg; l_knee.rx = 2 deg;\n        r_hip.rx = 3 deg\n    }\n" in out


def test_one_line_keys_on_consecutive_lines_are_aligned_as_a_table():
    out = assert_sound(
        "use humanoid\nmotion m of Humanoid {\n"
        "key 0 s { l_hip.rx = 1 deg, l_knee.rx = 20 deg, vl5.rx = 1 deg }\n"
        "key 0.25 s { l_hip.rx = -10.5 deg, l_knee.rx = 2 deg, vl5.rx = 3 deg }\n"
        "\n"
        "key 1 s { l_hip.rx = 1 deg }\n"
        "}\n"
    )
    assert out.splitlines()[3:7] == [
        "    key 0 s    { l_hip.rx = 1 deg;     l_knee.rx = 20 deg; vl5.rx = 1 deg }",
        "    key 0.25 s { l_hip.rx = -10.5 deg; l_knee.rx = 2 deg;  vl5.rx = 3 deg }",
        "",
        "    key 1 s { l_hip.rx = 1 deg }",
    ]


def test_dof_lists_keep_their_lines_aligned_under_the_first():
    out = assert_sound("skeleton S { joint a root {\ndof rx [-1 deg, 1 deg], // flex\nrz, // bend\nry\n} }\n")
    assert out.splitlines()[2:5] == [
        "        dof rx [-1 deg, 1 deg],  // flex",
        "            rz,                  // bend",
        "            ry",
    ]


def test_channels_and_frames_table():
    out = assert_sound(
        "use humanoid\nmotion m of Humanoid { rate 30 Hz\nchannels l_hip.rx deg,\n l_knee.rx deg, vl5.rx deg,\n"
        "frames {| 1 -22.5 3\n\n 10.25 0 +4e-3\n|} }\n"
    )
    assert out.splitlines()[4:10] == [
        "    channels l_hip.rx deg,",
        "             l_knee.rx deg, vl5.rx deg",
        "    frames {|",
        "            1   -22.5       3",
        "        10.25       0   +4e-3",
        "    |}",
    ]


def test_params_continue_under_the_first():
    out = assert_sound("skeleton S(height = 1.75 m,  // tall\n body_mass = 70 kg) { }\n")
    assert out == "skeleton S(height = 1.75 m,  // tall\n           body_mass = 70 kg) {}\n"


def test_gyration_about_com_only_where_written():
    out = assert_sound("skeleton S { joint a root { segment s { gyration 0.3; gyration 0.4 about com } } }\n")
    assert "gyration 0.3\n" in out and "gyration 0.4 about com\n" in out


# ---------------------------------------------------------------------- comments


def test_trailing_comments_of_a_declaration_share_a_column():
    out = assert_sound(
        "skeleton S {\njoint a root { // the root\nat end // here\ndof rx [-100 deg, 100 deg] // long\n} }\n"
    )
    lines = out.splitlines()
    columns = {line.index("//") for line in lines if "//" in line}
    assert len(columns) == 1, out


def test_comments_without_a_canonical_place_move_before_their_statement():
    text = "skeleton S { joint a root {\n  at (0, /* x */ 1,\n  // y\n  0) m\n  dof rx /* z */, ry\n} }\n"
    out = assert_sound(text)
    assert out.splitlines()[2:7] == [
        "        /* x */",
        "        // y",
        "        at (0, 1, 0) m",
        "        /* z */",
        "        dof rx, ry",
    ]


def test_comments_everywhere_are_all_kept():
    text = textwrap.dedent(
        """\
        /* header
           block */ use humanoid; // after use
        // before the skeleton
        skeleton S(height = 1.75 m, // h
           mass = (70 kg)) { // after brace
          joint a root { at (0, /* in vector */ 1, 0) H dof tx, ty, /* between */ tz // after tz
          // own line at the end of a block
          }
          segment_free_comment /* never mind */
        }
        """
    ).replace("segment_free_comment /* never mind */", "/* loose */")
    text += textwrap.dedent(
        """\
        motion m of S { // m
          key 0 % { a.tx = 1 cm /* in key */ }
          key 1 s { // after key brace
             // first
             a.tx = 1 cm; a.ty = 2 cm; // line
             a.tz = 3 cm /* end */
             // last
          } // after key
          key 2 s { /* only */ }
          frames {| 1 |} // table
        }
        /* end of file */
        """
    )
    out = assert_sound(text)
    assert out.count("\n") > text.count("\n") - 5


def test_line_comment_never_swallows_code():
    """Every `//` comment ends its line in the output."""
    text = "skeleton S { joint a root { at (0, // c\n 1, 0) m dof rx // d\n, ry } }\n"
    out = assert_sound(text)
    for line in out.splitlines():
        if "//" in line:
            assert "dof" not in line.split("//", 1)[1] and "at (" not in line.split("//", 1)[1]


def test_comment_like_text_in_strings_and_tables_is_not_a_comment():
    out = assert_sound('use "./a//b/*c*/.vh"\n')
    assert out == 'use "./a//b/*c*/.vh"\n'
    assert comment_texts(out) == comment_texts("")


# ---------------------------------------------------------------------- inputs


def test_syntax_errors_are_reported_not_formatted():
    with pytest.raises(FormatError) as error:
        format_text("skeleton { }")
    assert error.value.diagnostics[0].code == "VH001"


def test_empty_and_comment_only_files():
    assert format_text("") == ""
    assert format_text("\n\n  \n") == ""
    assert format_text("  // only a comment  \n\n\n// two\n") == "// only a comment\n\n// two\n"


def test_crlf_tabs_and_bom_are_normalised():
    text = "\ufeffskeleton S {\r\n\tjoint a root {\r\n\t\tat end // c\r\n\t}\r\n}\r\n"
    assert assert_sound(text) == "skeleton S {\n    joint a root {\n        at end  // c\n    }\n}\n"


@pytest.mark.parametrize("end", ["\r", "\r\r", "\n\r", "\r\n\r"])
def test_a_lone_cr_is_a_line_break(end):
    """A CR alone ends a line for the formatter as it does for positions and frame rows:
    comments it separates stay separate lines (joined, `// a // b` would be one comment)
    and a frame table's rows stay rows (joined, the table would change shape). Every
    file ending is tried against the same text with LF, which must format the same."""
    lines = [
        "use humanoid",
        "// first",
        "// second // with slashes",
        "motion m of Humanoid {",
        "    rate 10 Hz",
        "    channels pelvis.tx m",
        "    frames {|  13.",
        "  2",
        "|}",
        "}",
    ]
    text = end.join(lines) + end
    breaks = end.replace("\r\n", "\n").replace("\r", "\n")  # what each ending is, in LFs
    expected = format_text(breaks.join(lines) + breaks)
    assert assert_sound(text) == expected
    assert "// first\n" in expected and "\n// second // with slashes\n" in expected
    assert "13.\n" in expected and "|}" in expected


def test_non_ascii_comments_and_paths():
    out = assert_sound('use "./bras-épaule.vh" // épaule\nskeleton S { joint a root { at end // 肘\n} }\n')
    assert "// épaule" in out and "at end  // 肘" in out


def test_lint_suppressions_keep_their_effect(tmp_path):
    """`// vhc: allow` comments apply by line; formatting must not change what they cover."""
    from vhdsl.rules.config import Config
    from vhdsl.rules.runner import lint_file

    text = (
        "skeleton Leg(height = 1.75 m) { joint hip root { dof rx [-120 deg, 30 deg]\n"
        "  segment thigh { length 0.211 H\n site knee_mark at end // vhc: allow VH502\n } }\n"
        "// vhc: allow VH203\n  joint knee of hip { at end\n dof rx [0 deg, 170 deg] }\n"
        "joint ankle of knee { at (0, -0.4, 0) m dof rx [-20 deg, 50 deg],\n"
        "  rz [-90 deg, 90 deg] // vhc: allow VH203\n } }\n"
    )

    def findings(source: str):
        path = tmp_path / "leg.vh"
        path.write_text(source)
        diagnostics, _ = lint_file(str(path), Config())
        return sorted((d.code, d.message) for d in diagnostics)

    unsuppressed = text.replace("// vhc: allow VH203\n", "").replace(" // vhc: allow VH502", "").replace("] // vhc: allow VH203", "]")
    assert {code for code, _ in findings(unsuppressed)} == {"VH203", "VH502"}
    before = findings(text)
    assert before == []
    assert findings(assert_sound(text)) == before
