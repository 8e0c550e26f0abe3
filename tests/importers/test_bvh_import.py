"""BVH import: every real file reads, the .vh it writes is canonical and checks, the
in-memory AST (spans into the .bvh) equals the parsed text, the rotation order means
what BVH means, and every quirk the issue lists is read."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import vhdsl
from vhdsl.format import format_text
from vhdsl.importers import ImportOptions, import_file, import_text
from vhdsl.semantic import analyze_file, analyze_text
from vhdsl.source import SourceFile
from vhdsl.syntax.parser import parse_source

TESTDATA = Path("/work/shared/testdata/bvh")
LOCAL = Path(__file__).parent / "data"
FILES = sorted(LOCAL.glob("*.bvh"))


def _motion(model):
    return model.motion(model.motion_names[0])


def _write(tmp_path, text: str, name: str = "case.bvh", newline: str = "\n") -> Path:
    path = tmp_path / name
    path.write_bytes(text.replace("\n", newline).encode("utf-8"))
    return path


@pytest.mark.parametrize("path", FILES, ids=lambda p: p.name)
def test_every_real_file_imports_to_a_canonical_module_that_checks(path):
    text, diagnostics, _ = import_text(path)
    assert text is not None and not [d for d in diagnostics if d.is_error], diagnostics
    assert format_text(text) == text, "vhc import must write what vhc fmt prints"
    program, problems, _ = analyze_text(text, "imported.vh")
    assert program is not None and not [d for d in problems if d.is_error], problems
    # The AST read in memory (spans into the .bvh) is the AST of the text.
    module, _, _ = import_file(path)
    parsed, errors = parse_source(SourceFile("imported.vh", text))
    assert not errors and parsed.items == module.items


@pytest.mark.parametrize("path", FILES, ids=lambda p: p.name)
def test_load_of_the_bvh_equals_load_of_the_imported_vh(path, tmp_path):
    text, _, _ = import_text(path)
    vh = tmp_path / "imported.vh"
    vh.write_text(text, encoding="utf-8")
    direct, imported = vhdsl.load(path), vhdsl.load(vh)
    a, b = direct.skeleton(), imported.skeleton()
    assert a.joint_names == b.joint_names and a.dof_names == b.dof_names
    np.testing.assert_array_equal(a.offsets, b.offsets)
    ma, mb = _motion(direct), _motion(imported)
    times = np.linspace(0, ma.duration, 7)
    np.testing.assert_array_equal(ma.sample(times=times).values, mb.sample(times=times).values)


def test_the_real_files_keep_their_structure():
    """Hierarchy facts straight from SOURCES.md."""
    cmu = vhdsl.load(LOCAL / "131_01.bvh")
    skeleton = cmu.skeleton()
    assert len(skeleton.joints) == 31
    assert _motion(cmu).tracks[0].times.shape == (994,)
    # Mixed orders: ZYX on most joints, ZXY on the arms, in the file's own order.
    orders = {"".join(skeleton.dofs[d].name.split(".")[1][1] for d in j.dofs) for j in skeleton.joints if len(j.dofs) == 3}
    assert orders == {"zyx", "zxy"}
    mixamo = vhdsl.load(LOCAL / "test_freebvh.bvh").skeleton()
    assert mixamo.joints[0].name == "mixamorig_Hips" and mixamo.joints[0].original == "mixamorig:Hips"
    sinusoidal = vhdsl.load(LOCAL / "sinusoidal.bvh").skeleton()
    assert sinusoidal.joint_names[-1] == "child3" and not sinusoidal.sites  # leaf JOINT, no End Site


def test_frame_numbers_are_copied_as_written(tmp_path):
    text, _, _ = import_text(LOCAL / "131_01.bvh")
    assert "rate 1 / .0083333 s" in text
    rows = text.split("frames {|\n", 1)[1].split("|}", 1)[0].split("\n")
    source_rows = (LOCAL / "131_01.bvh").read_text().split("Frame Time: .0083333", 1)[1].split()
    assert rows[0].split() == source_rows[: len(rows[0].split())]


def test_root_position_replaces_a_non_zero_offset():
    """walk01's root: OFFSET 0 103.511 0 and Yposition 103.511 at frame 0 — the root is
    103.511 cm up (as Blender and bvhio read it), not twice that."""
    model = vhdsl.load(LOCAL / "walk01.bvh")
    fk = model.skeleton().forward(_motion(model).sample(times=[0.0]).values)
    assert fk.positions[0, 0, 1] == pytest.approx(1.03511, abs=1e-12)
    text, _, _ = import_text(LOCAL / "walk01.bvh")
    assert "at (0, 103.511, 0) cm" in text


# ----------------------------------------------------------------------------- meaning

CHAIN = """HIERARCHY
ROOT base
{
  OFFSET 0 0 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT arm
  {
    OFFSET 10 0 0
    CHANNELS 3 Yrotation Zrotation Xrotation
    End Site
    {
      OFFSET 0 5 2
    }
  }
}
MOTION
Frames: 2
Frame Time: 0.5
1 2 3 30 40 50 60 70 80
0 0 0 0 0 0 0 0 0
"""


def _rot(axis: str, degrees: float) -> np.ndarray:
    c, s = math.cos(math.radians(degrees)), math.sin(math.radians(degrees))
    i, j = {"x": (1, 2), "y": (2, 0), "z": (0, 1)}[axis]
    out = np.eye(3)
    out[i, i], out[i, j], out[j, i], out[j, j] = c, -s, s, c
    return out


def test_channel_order_means_what_bvh_means(tmp_path):
    """BVH: a joint's local rotation is the product of its rotation channels in the
    order listed (R = R1·R2·R3, column vectors), after its position channels. vhdsl's
    DOFs in written order mean the same, so FK of the import is the BVH formula."""
    path = _write(tmp_path, CHAIN)
    model = vhdsl.load(path)
    assert [d.name for d in model.skeleton().dofs] == ["base.tx", "base.ty", "base.tz", "base.rz", "base.rx", "base.ry", "arm.ry", "arm.rz", "arm.rx"]
    fk = model.skeleton().forward(_motion(model).sample(times=[0.0]).values)
    base_r = _rot("z", 30) @ _rot("x", 40) @ _rot("y", 50)
    arm_r = _rot("y", 60) @ _rot("z", 70) @ _rot("x", 80)
    root = np.array([1.0, 2.0, 3.0])
    arm = root + base_r @ np.array([10.0, 0, 0])
    tip = arm + base_r @ arm_r @ np.array([0.0, 5, 2])
    np.testing.assert_allclose(fk.positions[0, 0] * 100, root, atol=1e-12)
    np.testing.assert_allclose(fk.positions[0, 1] * 100, arm, atol=1e-12)
    np.testing.assert_allclose(fk.site_positions[0, 0] * 100, tip, atol=1e-12)


# ----------------------------------------------------------------------------- quirks


def test_quirks_crlf_tabs_blank_lines_and_a_bare_frame_time(tmp_path):
    text = CHAIN.replace("  ", "\t").replace("MOTION\n", "\n\nMOTION\n\n").replace("Frame Time: 0.5", "Frame Time: .5")
    path = _write(tmp_path, text, newline="\r\n")
    model = vhdsl.load(path)
    motion = _motion(model)
    assert motion.rate == 2.0 and motion.tracks[0].values.shape == (2, 9)


def test_position_channels_on_a_non_root_joint_and_offsets_along_x(tmp_path):
    text = CHAIN.replace("CHANNELS 3 Yrotation Zrotation Xrotation", "CHANNELS 6 Xposition Yposition Zposition Yrotation Zrotation Xrotation")
    text = text.replace("1 2 3 30 40 50 60 70 80", "1 2 3 0 0 0 12 1 -1 0 0 0").replace("0 0 0 0 0 0 0 0 0", "0 0 0 0 0 0 0 0 0 0 0 0")
    model = vhdsl.load(_write(tmp_path, text))
    fk = model.skeleton().forward(_motion(model).sample(times=[0.0]).values)
    # The position channels replace the arm's OFFSET (10 0 0), as for a root.
    np.testing.assert_allclose(fk.positions[0, 1] * 100, [1 + 12, 2 + 1, 3 - 1], atol=1e-12)
    rest = model.skeleton().forward(np.zeros(len(model.skeleton().dofs)))
    np.testing.assert_allclose(rest.positions[0, 1] * 100, [10, 0, 0], atol=1e-12)


def test_translations_after_rotations_still_apply_first(tmp_path):
    text = CHAIN.replace("CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation", "CHANNELS 6 Zrotation Xrotation Yrotation Xposition Yposition Zposition")
    text = text.replace("1 2 3 30 40 50", "30 40 50 1 2 3")
    model = vhdsl.load(_write(tmp_path, text))
    assert [d.name for d in model.skeleton().dofs][:6] == ["base.tx", "base.ty", "base.tz", "base.rz", "base.rx", "base.ry"]
    fk = model.skeleton().forward(_motion(model).sample(times=[0.0]).values)
    np.testing.assert_allclose(fk.positions[0, 0] * 100, [1, 2, 3], atol=1e-12)


def test_names_that_are_not_vhdsl_names_keep_their_original(tmp_path):
    text = """HIERARCHY
ROOT mixamorig:Hips
{
  OFFSET 0 0 0
  CHANNELS 3 Zrotation Xrotation Yrotation
  JOINT Left Up Leg {
    OFFSET 1 0 0
    CHANNELS 3 Zrotation Xrotation Yrotation
  }
  JOINT 3rd.bone
  {
    OFFSET 0 1 0
    CHANNELS 3 Zrotation Xrotation Yrotation
  }
  JOINT Left_Up_Leg
  {
    OFFSET 0 2 0
    CHANNELS 1 Zrotation
  }
  JOINT root
  {
    OFFSET 0 3 0
    CHANNELS 1 Xrotation
  }
}
MOTION
Frames: 2
Frame Time: 0.1
0 0 0 0 0 0 0 0 0 0 0
1 2 3 4 5 6 7 8 9 10 11
"""
    path = _write(tmp_path, text)
    skeleton = vhdsl.load(path).skeleton()
    assert skeleton.joint_names == ["mixamorig_Hips", "Left_Up_Leg", "_3rd_bone", "Left_Up_Leg_2", "root"]
    assert [j.original for j in skeleton.joints] == ["mixamorig:Hips", "Left Up Leg", "3rd.bone", "Left_Up_Leg", None]
    out, _, _ = import_text(path)
    assert 'original "Left Up Leg"' in out and format_text(out) == out


def test_inches_are_a_unit(tmp_path):
    path = _write(tmp_path, CHAIN)
    a = vhdsl.load(path).skeleton()
    text, diagnostics, _ = import_text(path, ImportOptions(unit="in"))
    assert "at (10, 0, 0) in" in text and "base.tx in" in text
    program, _, _ = analyze_text(text, "x.vh")
    assert program.skeletons["Case"].joints[1].offset[0] == pytest.approx(0.254)
    del a, diagnostics


def test_a_single_frame_is_two_equal_frames_with_a_warning(tmp_path):
    text = CHAIN.replace("Frames: 2", "Frames: 1").replace("0 0 0 0 0 0 0 0 0\n", "")
    program, diagnostics, _ = analyze_file(_write(tmp_path, text))
    assert [d.code for d in diagnostics if d.code != "VH610"] == ["VH613"]
    assert program.motions["case"].frames.shape == (2, 9)
