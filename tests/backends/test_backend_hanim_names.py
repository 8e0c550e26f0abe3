"""The H-Anim name table (vhdsl/hanim/names.json) against the two X3D XML Schemas it
was taken from (tests/backends/schemas), and its use by the X3D back end."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from functools import lru_cache

import pytest

from tests.backends.conftest import HERE
from tests.conftest import ROOT
from vhdsl import hanim

XS = "{http://www.w3.org/2001/XMLSchema}"
SCHEMAS = HERE / "schemas"
ENUMS = {  # kind -> (3.3 simpleType, 4.0 simpleType)
    "joint": ("jointNames", "hanimJointNameValues"),
    "segment": ("segmentNames", "hanimSegmentNameValues"),
}


@lru_cache(maxsize=None)
def _schema(version: str):
    return ET.parse(SCHEMAS / f"x3d-{version}.xsd").getroot()


def enumeration(version: str, type_name: str) -> dict[str, list[str]]:
    """{value: [its aliases]} of a simpleType's enumeration."""
    node = next(s for s in _schema(version).iter(XS + "simpleType") if s.get("name") == type_name)
    return {
        e.get("value"): [a.get("fixed") for a in e.iter(XS + "attribute") if a.get("name") == "alias"]
        for e in node.iter(XS + "enumeration")
    }


@pytest.mark.parametrize("kind", hanim.KINDS)
def test_every_2006_name_is_in_the_table_once_and_maps_to_a_2_0_name(kind):
    old = enumeration("3.3", ENUMS[kind][0])
    new = enumeration("4.0", ENUMS[kind][1])
    assert list(hanim.names_2006(kind)) == list(old)  # all 94, in the standard's order
    mapped = [hanim.name_2_0(kind, name) for name in old]
    assert all(m in new for m in mapped)
    assert len(set(mapped)) == len(mapped)  # one 2.0 name per 2006 name
    for name, m in zip(old, mapped):
        assert hanim.name_2006(kind, m) == name


@pytest.mark.parametrize("kind", hanim.KINDS)
def test_the_pairs_are_the_schema_aliases_where_it_gives_them(kind):
    """A 2006 name that 2.0 renamed is an alias of its 2.0 name in x3d-4.0.xsd, except
    for the three the schema leaves out (names.json's notes say which)."""
    new = enumeration("4.0", ENUMS[kind][1])
    unlisted = {"HumanoidRoot", "l_metatarsal"}
    for old in hanim.names_2006(kind):
        m = hanim.name_2_0(kind, old)
        assert m == old or old in new[m] or old in unlisted, (old, m, new[m])


def test_known_pairs():
    assert hanim.name_2006("joint", "humanoid_root") == "HumanoidRoot"
    assert hanim.name_2006("joint", "l_talocrural") == "l_ankle"
    assert hanim.name_2006("joint", "r_radiocarpal") == "r_wrist"
    assert hanim.name_2006("joint", "l_metatarsophalangeal_2") == "l_midtarsal"
    assert hanim.name_2006("joint", "l_carpometacarpal_2") == "l_index0"
    assert hanim.name_2006("segment", "l_tarsal_proximal_phalanx_2") == "l_middistal"
    assert hanim.name_2006("segment", "l_carpal") == "l_hand"
    assert hanim.name_2006("joint", "l_knee") == "l_knee"
    assert hanim.name_2006("joint", "l_ankle") == "l_ankle"  # already a 2006 name
    assert hanim.name_2006("joint", "l_talocalcaneonavicular") is None  # LOA-4, not in 2006
    assert hanim.name_2006("joint", "base") is None
    assert hanim.name_2_0("joint", "HumanoidRoot") == "humanoid_root"
    assert hanim.name_2_0("joint", "l_midtarsal") == "l_metatarsophalangeal_2"
    assert hanim.name_2_0("joint", "l_talocrural") == "l_talocrural"
    assert hanim.name_2_0("joint", "mixamorig:Hips") is None


def test_an_loa_claim_writes_2_0_names_for_1_1_aliases(tmp_path, compile_ok):
    """HAnimLOA1 written with 1.1 names (l_ankle, l_midtarsal, l_wrist) still claims
    LOA 1, so X3D 4.0 writes the 2.0 names and keeps the .vh names as metadata."""
    text = (ROOT / "stdlib" / "hanim_loa1.vh").read_text(encoding="utf-8")
    for side in "lr":
        text = text.replace(f"{side}_talocrural", f"{side}_ankle").replace(f"{side}_metatarsophalangeal_2", f"{side}_midtarsal")
        text = text.replace(f"{side}_radiocarpal", f"{side}_wrist")
    source = tmp_path / "loa1_old_names.vh"
    source.write_text(text, encoding="utf-8")
    out = tmp_path / "loa1.x3d"
    compile_ok(source, "-o", out)
    humanoid = ET.parse(out).getroot().find(".//HAnimHumanoid")
    assert humanoid.get("loa") == "1"
    joints = {j.get("DEF"): j for j in humanoid.iter("HAnimJoint") if j.get("DEF")}
    assert joints["hanim_l_ankle"].get("name") == "l_talocrural"
    assert joints["hanim_r_midtarsal"].get("name") == "r_metatarsophalangeal_2"
    assert joints["hanim_l_wrist"].find("MetadataString").get("value") == '"l_wrist"'
    assert joints["hanim_l_knee"].get("name") == "l_knee"


def test_rotation_helpers_compose_back_in_every_axis_order():
    """vhdsl/hanim/rotations.py: Tait-Bryan angles for every axis order and the one- or
    two-axis split compose back to the rotation, at gimbal lock too."""
    import itertools

    import numpy as np

    from vhdsl.hanim.rotations import _about, about_axes, euler, quaternion

    rng = np.random.default_rng(11)
    for order in itertools.permutations(range(3)):
        angles = rng.uniform(-3, 3, (300, 3))
        angles[:, 1] = np.clip(angles[:, 1], -1.5, 1.5)
        angles[:10, 1] = np.pi / 2
        m = _about(order[0], angles[:, 0]) @ _about(order[1], angles[:, 1]) @ _about(order[2], angles[:, 2])
        got = euler(m, order)
        back = _about(order[0], got[:, 0]) @ _about(order[1], got[:, 1]) @ _about(order[2], got[:, 2])
        assert np.abs(back - m).max() < 1e-12
    for axes in [(0,), (2,), (0, 2), (2, 0), (1, 0)]:
        angles = rng.uniform(-3, 3, (200, len(axes)))
        m = _about(axes[0], angles[:, 0])
        for n, axis in enumerate(axes[1:], start=1):
            m = m @ _about(axis, angles[:, n])
        assert about_axes(m, axes)[1].max() < 1e-12
    assert about_axes(_about(1, np.array([0.3])), (0, 2))[1].max() > 0.1  # not about x, z
    q = quaternion(_about(0, np.array([np.pi]))[0])
    assert np.allclose(np.abs(q), [0, 1, 0, 0])
