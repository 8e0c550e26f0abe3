"""`original "..."`: the name an imported joint, segment or site had in its own file
survives parsing, `vhc fmt`, the checked model and the IR, and reaches the X3D and
VRML output (metadata, or a comment in VRML97)."""

from __future__ import annotations

import subprocess
import sys

from vhdsl.format import format_text
from vhdsl.ir.model import Model

from tests.helpers import check_text, positions

TEXT = r"""
skeleton S {
  joint mixamorig_Hips root { original "mixamorig:Hips"; at (0, 1, 0) m; dof rx
    segment hips { length 10 cm; original "Hips Bone"
      site hips_end at end original "End \"Site\" \\ 1" } }
  joint plain of mixamorig_Hips { at (0, 10, 0) cm }
}
"""


def test_originals_reach_the_model_and_the_ir():
    program, diagnostics, sources = check_text(TEXT)
    assert program is not None and not diagnostics
    skeleton = program.skeletons["S"]
    hips, plain = skeleton.joints
    assert (hips.original, plain.original) == ("mixamorig:Hips", None)
    assert hips.segments[0].original == "Hips Bone"
    assert hips.segments[0].sites[0].original == 'End "Site" \\ 1'
    ir = Model(program, diagnostics, sources).skeleton("S")
    assert [j.original for j in ir.joints] == ["mixamorig:Hips", None]
    assert ir.segments[0].original == "Hips Bone"
    assert ir.sites[0].original == 'End "Site" \\ 1'


def test_originals_survive_fmt():
    once = format_text(TEXT)
    assert 'original "mixamorig:Hips"' in once
    assert 'site hips_end at end original "End \\"Site\\" \\\\ 1"' in once
    assert format_text(once) == once
    a, _, _ = check_text(TEXT)
    b, _, _ = check_text(once)
    assert b.skeletons["S"].joints[0].segments[0].sites[0].original == a.skeletons["S"].joints[0].segments[0].sites[0].original


def test_an_original_given_twice_is_vh106():
    text = 'skeleton S { joint a root {\n original "A"\n original "B" } }'
    assert positions(text) == [("VH106", 3, 2)]


def test_originals_are_written_to_x3d_and_vrml(tmp_path):
    source = tmp_path / "o.vh"
    source.write_text(TEXT, encoding="utf-8")
    out = {}
    for ext in ("x3d", "x3dv", "wrl"):
        target = tmp_path / f"o.{ext}"
        result = subprocess.run([sys.executable, "-m", "vhdsl", "compile", str(source), "-o", str(target)], capture_output=True, text=True)
        assert result.returncode == 0, result.stderr
        out[ext] = target.read_text(encoding="utf-8")
    assert "<MetadataString containerField='metadata' name='original' value='\"mixamorig:Hips\"'/>" in out["x3d"]
    assert "value='\"End \\\"Site\\\" \\\\ 1\"'" in out["x3d"]
    assert 'metadata MetadataString { name "original" value [ "mixamorig:Hips" ] }' in out["x3dv"]
    assert '# joint mixamorig_Hips (original "mixamorig:Hips")' in out["wrl"]
    assert "# segment hips (original \"Hips Bone\")" in out["wrl"]
