"""The anthropometric tables: sources, kinds, and the parallel-axis identity."""

from __future__ import annotations

import pytest

from vhdsl.anthropometry import (
    SEGMENT_KINDS,
    TABLES,
    joint_kind,
    load_table,
    parallel_axis_gap,
    profiles,
    rom_table,
    segment_kind,
)
from vhdsl.rules.anthropometry.parallel_axis import ParallelAxis

TOLERANCE = ParallelAxis.tolerance


@pytest.mark.parametrize("name", TABLES)
def test_every_table_cites_its_source(name):
    table = load_table(name)
    assert table.name == name and table.source and table.notes
    kinds = set(SEGMENT_KINDS.values())
    assert set(table.segments) <= kinds
    for norm in table.segments.values():
        for value in vars(norm).values():
            assert value is None or 0 < value <= 1.2


def test_rom_and_profiles_cite_their_sources():
    assert rom_table()["source"] and profiles()["source"]
    assert profiles()["profiles"]["seed"] == {"title": "the seed paper's skeleton", "joints": 17, "dofs": 37}
    assert len(profiles()["profiles"]["hanim_loa1"]["joints"]) == 18


def test_winter_rows_satisfy_the_parallel_axis_identity():
    for kind, norm in load_table("winter").segments.items():
        if norm.gyration_com is None:
            continue
        assert abs(parallel_axis_gap(norm.com, norm.gyration_com, norm.gyration_proximal)) < TOLERANCE, kind
        assert abs(parallel_axis_gap(norm.com, norm.gyration_com, norm.gyration_distal, "distal")) < TOLERANCE, kind


def test_the_seeds_com_breaks_the_identity_against_winters_rho_cg():
    """The seed's C for hand, upper arm, thigh and shank cannot go with its (Winter's)
    proximal radii and Winter's radii about the COM; the forearm's can."""
    seed, winter = load_table("seed"), load_table("winter")
    broken = {
        kind
        for kind in ("hand", "forearm", "upper_arm", "thigh", "shank")
        if abs(parallel_axis_gap(seed.segments[kind].com, winter.segments[kind].gyration_com, seed.segments[kind].gyration_proximal))
        > TOLERANCE
    }
    assert broken == {"hand", "upper_arm", "thigh", "shank"}
    # and the hand's and upper arm's are impossible outright: rho_prox < C
    assert seed.segments["hand"].gyration_proximal < seed.segments["hand"].com
    assert seed.segments["upper_arm"].gyration_proximal < seed.segments["upper_arm"].com


def test_the_seeds_radii_are_winters_proximal_radii():
    seed, winter = load_table("seed"), load_table("winter")
    for kind in ("hand", "forearm", "upper_arm", "thigh", "shank", "trunk"):
        assert seed.segments[kind].gyration_proximal == winter.segments[kind].gyration_proximal


@pytest.mark.parametrize(
    "name, kind",
    [("l_thigh", "thigh"), ("r_calf", "shank"), ("l_upperarm", "upper_arm"), ("l_carpal", "hand"), ("skull", "head_neck"), ("l5", "thorax_abdomen"), ("l_widget", None)],
)
def test_segment_kinds_from_names(name, kind):
    assert segment_kind(name) == kind


def test_kind_overrides_win():
    assert segment_kind("l_femur_bone", {"femur_bone": "thigh"}) == "thigh"
    assert segment_kind("l_thigh", {"l_thigh": ""}) is None
    assert joint_kind("l_talocrural") == "ankle" and joint_kind("l_ankle_joint", {"ankle_joint": "ankle"}) == "ankle"


# de Leva (1996), J. Biomech. 29(9):1223-1230, Table 4: mean segment lengths (mm) and
# statures, as published (checked against two independent transcriptions; see the
# tables' notes). The tables store length / stature.
DE_LEVA_MM = {
    "de_leva": (1741.0, {"upper_arm": 281.7, "forearm": 268.9, "thigh": 422.2, "shank": 434.0}),
    "de_leva_female": (1735.0, {"upper_arm": 275.1, "forearm": 264.3, "thigh": 368.5, "shank": 432.3}),
}


@pytest.mark.parametrize("name", sorted(DE_LEVA_MM))
def test_de_leva_lengths_are_the_published_table_4(name):
    stature, lengths = DE_LEVA_MM[name]
    table = load_table(name)
    for kind, mm in lengths.items():
        assert table.segments[kind].length == pytest.approx(mm / stature, abs=5e-5), kind
    assert "Table 4" in table.source and any("281.7" in note for note in table.notes)


def test_the_stdlib_uses_winters_consistent_rows():
    """stdlib/humanoid.vh takes each limb segment's mass, C and proximal radius from one
    row of Winter's Table 4.1, so that no segment needs a replaced moment."""
    import vhdsl
    from tests.conftest import ROOT

    winter = load_table("winter")
    skeleton = vhdsl.load(ROOT / "stdlib" / "humanoid.vh").skeleton()
    checked = set()
    for s in skeleton.segments:
        kind = segment_kind(s.name)
        assert "gyration<com" not in s.mass_properties.assumed, s.name
        if kind in ("hand", "forearm", "upper_arm", "thigh", "shank", "foot"):
            norm = winter.segments[kind]
            assert s.com_fraction == pytest.approx(norm.com), s.name
            assert s.mass == pytest.approx(norm.mass * 70.0), s.name
            checked.add(kind)
    assert checked == {"hand", "forearm", "upper_arm", "thigh", "shank", "foot"}
