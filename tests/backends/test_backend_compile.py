"""`vhc compile`: targets, selection, goldens, determinism, atomic writes, the seed's keys."""

from __future__ import annotations

import re
import shutil

import pytest

from tests.backends.conftest import FIXTURES, GOLDEN, vhc
from tests.conftest import ROOT

GOLDENS = [("small.wrl", []), ("small_hanim.wrl", ["--vrml-hanim"]), ("small.x3d", []), ("small_33.x3d", ["--x3d-version", "3.3"]), ("small.x3dv", [])]


@pytest.mark.parametrize("name,extra", GOLDENS)
def test_golden(name, extra, tmp_path, update_golden, compile_ok):
    """The small skeleton and motion in every target, byte for byte.
    Update with: python -m pytest tests/backends --update-golden"""
    out = tmp_path / name
    compile_ok("small.vh", "-o", out, *extra, cwd=FIXTURES)
    golden = GOLDEN / name
    if update_golden:
        GOLDEN.mkdir(exist_ok=True)
        shutil.copyfile(out, golden)
    assert golden.is_file(), f"no golden {golden}; run python -m pytest tests/backends --update-golden"
    assert out.read_bytes() == golden.read_bytes(), f"{name} differs from its golden file; if intended, run python -m pytest tests/backends --update-golden and review the diff"


@pytest.mark.parametrize("ext", ["wrl", "x3d", "x3dv"])
def test_output_is_the_same_whatever_the_hash_seed(ext, tmp_path):
    outputs = []
    for seed in ("0", "1", "12345"):
        out = tmp_path / f"walk_{seed}.{ext}"
        result = vhc("compile", ROOT / "examples" / "walk.vh", "-o", out, cwd=tmp_path, env={"PYTHONHASHSEED": seed})
        assert result.returncode == 0, result.stderr
        outputs.append(out.read_bytes())
    assert outputs[0] == outputs[1] == outputs[2]


def test_no_absolute_paths_and_no_timestamps(tmp_path):
    out = tmp_path / "walk.wrl"
    assert vhc("compile", ROOT / "examples" / "walk.vh", "-o", out).returncode == 0
    text = out.read_text()
    assert str(ROOT) not in text and str(tmp_path) not in text
    assert "walk.vh:" in text and "<stdlib>/humanoid.vh:" in text
    assert not re.search(r"20\d\d-\d\d-\d\d", text)


BROKEN = "skeleton B { joint a root { dof rq } }\n"


def test_error_input_leaves_an_existing_output_untouched(tmp_path):
    bad = tmp_path / "bad.vh"
    bad.write_text(BROKEN)
    out = tmp_path / "out.wrl"
    out.write_bytes(b"previous contents\n")
    result = vhc("compile", bad, "-o", out)
    assert result.returncode == 1
    assert "error[" in result.stderr and "Traceback" not in result.stderr
    assert out.read_bytes() == b"previous contents\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.vh", "out.wrl"]  # no temporary left


def test_error_input_creates_nothing(tmp_path):
    bad = tmp_path / "bad.vh"
    bad.write_text(BROKEN)
    for name in ("new.wrl", "new.x3d"):
        assert vhc("compile", bad, "-o", tmp_path / name).returncode == 1
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.vh"]


def test_write_is_atomic_replace(tmp_path):
    from vhdsl.files import write_atomic

    target = tmp_path / "w.txt"
    write_atomic(target, b"one")
    write_atomic(target, b"two")
    assert target.read_bytes() == b"two"
    with pytest.raises(TypeError):
        write_atomic(target, "not bytes")  # fails mid-write
    assert target.read_bytes() == b"two"
    assert [p.name for p in tmp_path.iterdir()] == ["w.txt"]


@pytest.mark.parametrize(
    "args,code,message",
    [
        (["examples/walk.vh", "-o", "x.txt"], 2, "cannot tell the target"),
        (["examples/walk.vh", "-o", "x.wrl", "--motion", "nope"], 2, "no motion `nope`"),
        (["examples/walk.vh", "-o", "x.wrl", "--fps", "0"], 2, "--fps must be a positive"),
        (["examples/walk.vh", "-o", "x.wrl", "--x3d-version", "3.3"], 2, "x3d and x3dv targets only"),
        (["examples/missing.vh", "-o", "x.wrl"], 2, "does not exist"),
        (["examples/walk.vh", "-o", "no/such/dir/x.wrl"], 2, "cannot write"),
    ],
)
def test_usage_and_io_errors(args, code, message, tmp_path):
    shutil.copytree(ROOT / "examples", tmp_path / "examples")
    result = vhc("compile", *args, cwd=tmp_path)
    assert result.returncode == code
    assert message in result.stderr
    assert "Traceback" not in result.stderr
    assert not (tmp_path / "x.wrl").exists() and not (tmp_path / "x.txt").exists()


def test_target_option_overrides_the_extension(tmp_path, compile_ok):
    out = tmp_path / "world.txt"
    compile_ok(ROOT / "examples" / "walk.vh", "-o", out, "--target", "x3d")
    assert out.read_text().startswith("<?xml")


def test_reserved_names_are_refused_for_vrml(tmp_path):
    src = tmp_path / "r.vh"
    src.write_text("skeleton R { joint TRUE root { dof rx } }\n")
    result = vhc("compile", src, "-o", tmp_path / "r.wrl")
    assert result.returncode == 1 and "reserved word" in result.stderr
    assert not (tmp_path / "r.wrl").exists()
    # X3D writes DEF hanim_TRUE, which is fine.
    assert vhc("compile", src, "-o", tmp_path / "r.x3d").returncode == 0


def test_all_motions_enable_only_the_first(tmp_path, compile_ok):
    src = tmp_path / "two.vh"
    src.write_text(
        (FIXTURES / "small.vh").read_text()
        + "motion still of Small { duration 1 s  once  key 0 s { base.ty = 0 cm } key 1 s { base.ty = 5 cm } }\n"
    )
    out = tmp_path / "two.wrl"
    compile_ok(src, "-o", out, "--all-motions")
    text = out.read_text()
    assert "DEF wave-TIMER TimeSensor" in text and "DEF still-TIMER TimeSensor" in text
    assert text.count("enabled FALSE") == 1
    assert "DEF still-START ProximitySensor" in text


def _mf(text: str, node_def: str, field: str) -> list[float]:
    block = text[text.index(f"DEF {node_def} ") :]
    body = block[block.index(field) + len(field) :]
    body = body[body.index("[") + 1 : body.index("]")]
    return [float(x) for x in body.replace(",", " ").split()]


def test_seed_right_leg_keeps_the_seeds_13_keys(tmp_path, compile_ok):
    """The seed's PositionInterpolator (DIGEST.md §4), in metres."""
    out = tmp_path / "leg.wrl"
    compile_ok(ROOT / "examples" / "seed_right_leg.vh", "-o", out)
    text = out.read_text()
    keys = _mf(text, "r_leg-seed_right_leg-POS-INTERP", "key")
    values = _mf(text, "r_leg-seed_right_leg-POS-INTERP", "keyValue")
    assert keys == [0, 0.39, 0.42, 0.45, 0.48, 0.51, 0.54, 0.57, 0.6, 0.63, 0.66, 0.69, 0.72]
    seed_cm = [
        (156.7, -261, 2.336), (156.7, -261, 2.336), (153.4, -258.4, 2.336), (140.6, -249.9, 2.336),
        (126.9, -244.8, 2.336), (113.8, -251.1, 2.336), (103.5, -260.1, 2.336), (105.9, -257.8, 2.336),
        (118.4, -248, 2.336), (131, -245.5, 2.336), (145.4, -252.9, 2.336), (155.8, -260.3, 2.336),
        (156.7, -261, 2.336),
    ]
    assert values == [round(v / 100, 6) for row in seed_cm for v in row]
    # Written exactly as the digits in the paper, moved two places: 1.567 -2.61 0.02336.
    assert "1.567 -2.61 0.02336, 1.567 -2.61 0.02336, 1.534 -2.584 0.02336" in text
    assert "cycleInterval 3.333" in text and "loop TRUE" in text
    assert "ROUTE r_leg-seed_right_leg-POS-INTERP.value_changed TO r_leg.set_translation" in text


def test_x3d_humanoid_lists_every_joint_segment_and_site(tmp_path, compile_ok):
    import xml.etree.ElementTree as ET

    out = tmp_path / "walk.x3d"
    compile_ok(ROOT / "examples" / "walk.vh", "-o", out)
    root = ET.parse(out).getroot()
    humanoid = root.find(".//HAnimHumanoid")
    assert humanoid.get("version") == "2.0" and humanoid.get("loa") == "-1"
    joints = [e.get("name") for e in humanoid.iter("HAnimJoint") if e.get("name")]
    listed = [e.get("USE") for e in humanoid.findall("HAnimJoint[@containerField='joints']")]
    assert len(joints) == 17 and listed == ["hanim_" + n for n in joints]
    assert len(humanoid.findall("HAnimSegment[@containerField='segments']")) == 17
    assert len(humanoid.findall("HAnimSite[@containerField='sites']")) == 5
    knee = next(e for e in humanoid.iter("HAnimJoint") if e.get("name") == "l_knee")
    assert knee.get("llimit") == "0 0 0" and knee.get("ulimit") == "2.356194490192345 0 0"  # 135 deg, round-trip digits
    r_hip = next(e for e in humanoid.iter("HAnimJoint") if e.get("name") == "r_hip")
    # Mirrored: rz on -z with [-30, 45] deg becomes [-45, 30] deg about +z; ry likewise.
    import math

    assert [float(x) for x in r_hip.get("llimit").split()] == [math.radians(-120), math.radians(-45), math.radians(-45)]
    assert [float(x) for x in r_hip.get("ulimit").split()] == [math.radians(30), math.radians(45), math.radians(30)]
    assert root.get("version") == "4.0" and root.find("head/component").get("name") == "HAnim"


def test_x3d_33_uses_the_h_anim_component(tmp_path, compile_ok):
    import xml.etree.ElementTree as ET

    out = tmp_path / "walk.x3d"
    compile_ok(ROOT / "examples" / "walk.vh", "-o", out, "--x3d-version", "3.3")
    root = ET.parse(out).getroot()
    assert root.get("version") == "3.3" and root.find("head/component").get("name") == "H-Anim"
    humanoid = root.find(".//HAnimHumanoid")
    # X3D 3.3 gives ISO/IEC 19774:2006 the HAnimHumanoid version "2.0" (its schema has no other)
    assert humanoid.get("version") == "2.0" and humanoid.get("loa") is None
    joints = {e.get("DEF"): e for e in humanoid.iter("HAnimJoint") if e.get("DEF")}
    # 2.0 names become 2006 names; shared names stay; the .vh name is kept as metadata
    assert joints["hanim_humanoid_root"].get("name") == "HumanoidRoot"
    assert joints["hanim_l_talocrural"].get("name") == "l_ankle"
    assert joints["hanim_r_radiocarpal"].get("name") == "r_wrist"
    assert joints["hanim_l_midtarsal"].get("name") == "l_midtarsal"
    assert joints["hanim_l_knee"].get("name") == "l_knee" and joints["hanim_l_knee"].find("MetadataString") is None
    meta = joints["hanim_l_talocrural"].find("MetadataString")
    assert (meta.get("containerField"), meta.get("name"), meta.get("value")) == ("metadata", "vhdsl_name", '"l_talocrural"')
    segments = {e.get("DEF"): e.get("name") for e in humanoid.iter("HAnimSegment") if e.get("DEF")}
    assert segments["hanim_l_talus"] == "l_hindfoot" and segments["hanim_l_carpal"] == "l_hand"
    assert segments["hanim_l_thigh"] == "l_thigh"


def test_x3d_33_writes_no_name_2006_lacks_and_says_so_once(tmp_path):
    """small.vh's joints (base, l_arm, ...) are not H-Anim names: no `name`, the .vh
    name as metadata, and one note (VH740) on stderr; the output is still written."""
    import xml.etree.ElementTree as ET

    from tests.backends.conftest import vhc

    out = tmp_path / "small.x3d"
    result = vhc("compile", FIXTURES / "small.vh", "-o", out, "--x3d-version", "3.3")
    assert result.returncode == 0, result.stderr
    assert result.stderr.count("note[VH740]") == 1 and "`base`, `body`, `l_arm`" in result.stderr
    joints = list(ET.parse(out).getroot().iter("HAnimJoint"))
    assert [j.get("name") for j in joints if j.get("DEF")] == [None] * 5
    assert [j.find("MetadataString").get("value") for j in joints if j.get("DEF")] == ['"base"', '"l_arm"', '"l_hand"', '"r_arm"', '"r_hand"']
    four = tmp_path / "small40.x3d"
    result = vhc("compile", FIXTURES / "small.vh", "-o", four)
    assert result.returncode == 0 and "VH740" not in result.stderr
    assert "MetadataString" not in four.read_text()


def test_hanim_loa1_is_loa1_by_the_2_0_names(tmp_path, compile_ok):
    """stdlib HAnimLOA1 claims LOA 1: its 4.0 output names exactly the 18 LOA-1 joints
    of HAnim 2.0 (foot: l_metatarsophalangeal_2), and its 3.3 output the 2006 names."""
    import xml.etree.ElementTree as ET

    loa1 = [
        "humanoid_root", "sacroiliac", "l_hip", "l_knee", "l_talocrural", "l_metatarsophalangeal_2",
        "r_hip", "r_knee", "r_talocrural", "r_metatarsophalangeal_2", "vl5", "skullbase",
        "l_shoulder", "l_elbow", "l_radiocarpal", "r_shoulder", "r_elbow", "r_radiocarpal",
    ]
    out = tmp_path / "loa1.x3d"
    compile_ok(ROOT / "stdlib" / "hanim_loa1.vh", "-o", out)
    humanoid = ET.parse(out).getroot().find(".//HAnimHumanoid")
    assert humanoid.get("loa") == "1"
    assert sorted(j.get("name") for j in humanoid.iter("HAnimJoint") if j.get("DEF")) == sorted(loa1)
    assert "l_tarsal_proximal_phalanx_2" in {s.get("name") for s in humanoid.iter("HAnimSegment")}
    old = tmp_path / "loa1_33.x3d"
    compile_ok(ROOT / "stdlib" / "hanim_loa1.vh", "-o", old, "--x3d-version", "3.3")
    names = {j.get("name") for j in ET.parse(old).getroot().iter("HAnimJoint") if j.get("DEF")}
    assert {"HumanoidRoot", "l_ankle", "l_midtarsal", "r_wrist", "vl5"} <= names and len(names) == 18


def test_hanim_loa1_profile_sets_loa(tmp_path, compile_ok):
    out = tmp_path / "loa1.x3d"
    compile_ok(ROOT / "stdlib" / "hanim_loa1.vh", "-o", out)
    assert "loa='1'" in out.read_text()


def test_bone_styles(tmp_path, compile_ok):
    for style in ("seed", "box", "none"):
        out = tmp_path / f"{style}.wrl"
        compile_ok(ROOT / "examples" / "walk.vh", "-o", out, "--bone", style)
        text = out.read_text()
        assert ("USE vh-BONE" in text) == (style != "none")
    assert "5 5 5, 5 5 -5, 5 -5 -5, 5 -5 5" in (tmp_path / "seed.wrl").read_text()
