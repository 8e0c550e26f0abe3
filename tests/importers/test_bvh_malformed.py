"""Every kind of malformed BVH is a diagnostic with its own code at the .bvh file's line
and column, never a traceback, and `vhc import` writes nothing when it fails."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from vhdsl.importers import ImportOptions, import_file

GOOD = """HIERARCHY
ROOT Hips
{
  OFFSET 0 0 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT Chest
  {
    OFFSET 0 50 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    End Site
    {
      OFFSET 0 120 0
    }
  }
}
MOTION
Frames: 3
Frame Time: 0.0333333
0 90 0 0 0 0 0 0 0
0 91 0 1 0 0 2 0 0
0 92 0 2 0 0 4 0 0
"""


def _positions(tmp_path, text: str, lenient: bool = False):
    path = tmp_path / "bad.bvh"
    path.write_text(text, encoding="utf-8")
    module, diagnostics, sources = import_file(path, ImportOptions(lenient=lenient))
    out = []
    for d in diagnostics:
        line, column = sources[d.span.path].location(d.span.start)
        out.append((d.code, line, column))
    return module, out, diagnostics


def test_the_good_file_is_good(tmp_path):
    module, positions, _ = _positions(tmp_path, GOOD)
    assert module is not None and positions == []


CASES = [
    # (name, replace this, with this, expected code, line, column)
    ("frame count too small", "Frames: 3", "Frames: 2", "VH606", 17, 9),
    ("frame count too large", "Frames: 3", "Frames: 30", "VH606", 17, 9),
    ("a row too short", "0 91 0 1 0 0 2 0 0", "0 91 0 1 0 0 2 0", "VH607", 20, 1),
    ("a row too long", "0 92 0 2 0 0 4 0 0", "  0 92 0 2 0 0 4 0 0 7", "VH607", 21, 3),
    ("a non-number in a row", "0 91 0 1 0 0 2 0 0", "0 91 0 1 nan 0 2 0 0", "VH608", 20, 10),
    ("a word in a row", "0 92 0 2 0 0 4 0 0", "0 92 0 2 0 0 4 0 x", "VH608", 21, 18),
    ("a non-number in an OFFSET", "OFFSET 0 50 0", "OFFSET 0 fifty 0", "VH608", 8, 14),
    ("missing MOTION", "MOTION\nFrames: 3\nFrame Time: 0.0333333\n0 90 0 0 0 0 0 0 0\n0 91 0 1 0 0 2 0 0\n0 92 0 2 0 0 4 0 0\n", "", "VH605", 15, 2),
    ("a `}` missing before MOTION", "    }\n  }\n}\nMOTION", "    }\n  }\nMOTION", "VH602", 15, 1),
    ("a `}` too many", "}\nMOTION", "}\n}\nMOTION", "VH602", 16, 1),
    ("the file ends inside the hierarchy", GOOD[GOOD.index("  }\n}\nMOTION") :], "", "VH602", 13, 6),
    ("an unknown channel", "CHANNELS 3 Zrotation Xrotation Yrotation", "CHANNELS 3 Zrotation Wrotation Yrotation", "VH603", 9, 26),
    ("a CHANNELS count that disagrees", "CHANNELS 3 Zrotation Xrotation Yrotation", "CHANNELS 4 Zrotation Xrotation Yrotation", "VH604", 9, 14),
    ("a channel twice", "CHANNELS 3 Zrotation Xrotation Yrotation", "CHANNELS 3 Zrotation Xrotation Zrotation", "VH611", 9, 36),
    ("a zero frame time", "Frame Time: 0.0333333", "Frame Time: 0", "VH609", 18, 13),
    ("a negative frame time", "Frame Time: 0.0333333", "Frame Time: -0.02", "VH609", 18, 13),
    ("a frame time that is not a number", "Frame Time: 0.0333333", "Frame Time: fast", "VH608", 18, 13),
    ("no frame time", "Frame Time: 0.0333333\n", "", "VH609", 17, 9),
    ("a frame count that is not a number", "Frames: 3", "Frames: three", "VH608", 17, 9),
    ("no OFFSET", "    OFFSET 0 50 0\n", "", "VH601", 8, 5),
    ("a second ROOT", "}\nMOTION", "}\nROOT Other\n{\n  OFFSET 0 0 0\n}\nMOTION", "VH601", 16, 1),
    ("not BVH at all", "HIERARCHY", "<X3D>", "VH612", 1, 1),
    ("no ROOT", "ROOT Hips", "JOINT Hips", "VH612", 2, 1),
]


@pytest.mark.parametrize("case", CASES, ids=[c[0] for c in CASES])
def test_each_malformed_kind_has_its_code_line_and_column(tmp_path, case):
    name, old, new, code, line, column = case
    assert old in GOOD, name
    module, positions, diagnostics = _positions(tmp_path, GOOD.replace(old, new, 1))
    assert module is None
    assert positions == [(code, line, column)], [d.message for d in diagnostics]
    assert all(d.help for d in diagnostics)


def test_lenient_reads_every_row_with_a_warning_naming_both_counts(tmp_path):
    module, positions, diagnostics = _positions(tmp_path, GOOD.replace("Frames: 3", "Frames: 2"), lenient=True)
    assert module is not None and positions == [("VH606", 17, 9)]
    assert not diagnostics[0].is_error and "2 frames" in diagnostics[0].message and "3 rows" in diagnostics[0].message
    frames = module.items[1].items[-1].values
    assert frames.shape == (3, 9)


def test_the_real_off_by_one_count_is_an_error_unless_lenient(tmp_path):
    """The assimp file's shape: `Frames:` one less than the rows (bvhio drops the last)."""
    text = (tmp_path.parent / "x").name and GOOD.replace("Frames: 3", "Frames: 2")
    _, positions, diagnostics = _positions(tmp_path, text)
    assert positions == [("VH606", 17, 9)] and diagnostics[0].is_error
    assert "--lenient" in diagnostics[0].help


def test_stature_warning_names_the_unit_that_fits(tmp_path):
    path = tmp_path / "tall.bvh"
    path.write_text(GOOD, encoding="utf-8")
    _, diagnostics, sources = import_file(path, ImportOptions(unit="m"))
    (warning,) = diagnostics
    assert warning.code == "VH610" and not warning.is_error
    assert sources[str(path)].location(warning.span.start) == (2, 6)
    assert "170 m" in warning.message and "--unit cm" in warning.help
    _, diagnostics, _ = import_file(path, ImportOptions(unit="cm"))
    assert diagnostics == []


def _vhc(*args):
    return subprocess.run([sys.executable, "-m", "vhdsl", *args], capture_output=True, text=True)


def test_vhc_import_reports_and_writes_nothing(tmp_path):
    bad = tmp_path / "bad.bvh"
    bad.write_text(GOOD.replace("Frames: 3", "Frames: 4"), encoding="utf-8")
    out = tmp_path / "out.vh"
    out.write_text("precious\n", encoding="utf-8")
    result = _vhc("import", str(bad), "-o", str(out))
    assert result.returncode == 1 and "Traceback" not in result.stderr
    assert "error[VH606]: the header says 4 frames, but 3 rows follow" in result.stderr
    assert "bad.bvh:17:9" in result.stderr and "^" in result.stderr
    assert out.read_text(encoding="utf-8") == "precious\n"
    result = _vhc("import", str(bad), "--format", "json")
    assert result.returncode == 1
    assert json.loads(result.stderr)["diagnostics"][0]["code"] == "VH606" if result.stderr.startswith("{") else "VH606" in result.stderr


def test_every_command_reads_bvh_and_points_into_it(tmp_path):
    bad = tmp_path / "bad.bvh"
    text = GOOD.replace("Xrotation Yrotation\n  JOINT", "Xrotation Qrotation\n  JOINT")
    bad.write_text(text, encoding="utf-8")
    where = f"bad.bvh:5:{text.splitlines()[4].index('Qrotation') + 1}"
    for command in (["check"], ["lint"], ["info"], ["fk", "--times", "0"], ["compile", "-o", str(tmp_path / "x.x3d")]):
        result = _vhc(*command, str(bad))
        assert result.returncode == 1, (command, result.stderr)
        output = result.stdout + result.stderr
        assert "error[VH603]" in output and where in output, (command, output)
    assert not (tmp_path / "x.x3d").exists()
    good = tmp_path / "good.bvh"
    good.write_text(GOOD, encoding="utf-8")
    for command in (["check"], ["lint"], ["info"], ["fk", "--times", "0"], ["compile", "-o", str(tmp_path / "x.x3d")]):
        result = _vhc(*command, str(good))
        assert result.returncode == 0, (command, result.stderr)


def test_lint_on_a_folder_picks_up_bvh_beside_vh(tmp_path):
    (tmp_path / "good.bvh").write_text(GOOD, encoding="utf-8")
    (tmp_path / "bad.bvh").write_text(GOOD.replace("Frames: 3", "Frames: 5"), encoding="utf-8")
    (tmp_path / "plain.vh").write_text("skeleton S { joint a root { } }\n", encoding="utf-8")
    result = _vhc("lint", str(tmp_path), "--format", "concise")
    output = result.stdout + result.stderr
    assert result.returncode == 1 and "Traceback" not in output
    assert "bad.bvh:17:9" in output and "VH606" in output
    assert "3 file(s)" in output, output
