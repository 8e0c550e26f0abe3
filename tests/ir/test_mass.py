"""Mass properties: the proximal radius of gyration moved to the COM, defaults, the
inertia tensor, and the whole-body COM (the seed: 5/9 of the height)."""

from __future__ import annotations

import numpy as np
import pytest

from tests.ir.support import FIXTURES, compile_text, fixture_skeleton
from vhdsl.ir.mass import AXIAL_RATIO, ROD_GYRATION, centre_of_mass, segment_mass_properties

DOWN = np.array([0.0, -1.0, 0.0])


def test_proximal_gyration_goes_through_the_parallel_axis_theorem():
    # Table 1's thigh: ρ = 0.540 about the proximal end, C = 0.455; l = 0.4 m, m = 7 kg.
    props = segment_mass_properties(0.4, DOWN, 7.0, 0.455, 0.540, "proximal")
    about_hip = 7.0 * (0.540 * 0.4) ** 2  # what Table 1's ρ means
    shift = 7.0 * (0.455 * 0.4) ** 2
    assert props.transverse == pytest.approx(about_hip - shift, rel=1e-14)
    # Moving back to the proximal end recovers m(ρl)².
    assert props.transverse + 7.0 * np.dot(props.com, props.com) == pytest.approx(about_hip, rel=1e-14)
    assert np.allclose(props.com, [0, -0.455 * 0.4, 0])
    assert props.assumed == ()


def test_gyration_about_the_com_and_about_the_distal_end():
    com = segment_mass_properties(0.3, DOWN, 2.0, 0.43, 0.3, "com")
    assert com.transverse == pytest.approx(2.0 * (0.3 * 0.3) ** 2)
    distal = segment_mass_properties(0.3, DOWN, 2.0, 0.43, 0.643, "distal")
    assert distal.transverse == pytest.approx(2.0 * ((0.643 * 0.3) ** 2 - ((1 - 0.43) * 0.3) ** 2))


def test_inertia_tensor_is_axially_symmetric_about_the_segment():
    direction = np.array([0.0, -0.6, 0.8])
    props = segment_mass_properties(0.11, direction, 1.0, 0.5, 0.69, "proximal")
    values, vectors = np.linalg.eigh(props.inertia)
    assert np.allclose(props.inertia, props.inertia.T)
    assert np.allclose(sorted(values), sorted([props.axial, props.transverse, props.transverse]))
    assert props.axial == pytest.approx(AXIAL_RATIO * props.transverse)
    axial = vectors[:, np.argmin(values)]
    assert abs(abs(axial @ direction) - 1.0) < 1e-12
    assert np.allclose(props.inertia @ direction, props.axial * direction)


def test_defaults_and_inconsistent_data_are_reported():
    bare = segment_mass_properties(0.5, DOWN, None, None, None)
    assert bare.mass == 0.0 and bare.com_fraction == 0.5 and bare.transverse == 0.0
    assert set(bare.assumed) == {"mass", "com", "gyration"}
    rod = segment_mass_properties(0.5, DOWN, 2.0, 0.5, None)
    assert rod.transverse == pytest.approx(2.0 * 0.5**2 / 12.0)  # a uniform rod
    assert ROD_GYRATION == pytest.approx(1 / np.sqrt(12))
    # The seed's hand: ρ = 0.587 about the proximal end but C = 0.6306 — no real body.
    # Its moment would be negative; the uniform rod stands in, so every principal
    # moment stays positive, and `assumed` says so.
    hand = segment_mass_properties(0.19, DOWN, 0.42, 0.6306, 0.587, "proximal")
    assert "gyration<com" in hand.assumed
    assert hand.transverse == pytest.approx(0.42 * 0.19**2 / 12.0)
    assert (np.linalg.eigvalsh(hand.inertia) > 0).all()


def test_humanoid_total_mass_and_com_height(humanoid):
    assert humanoid.total_mass == pytest.approx(70.0)
    # The seed: the whole-body COM lies at 5/9 of the height.
    assert humanoid.rest_com_height_fraction() == pytest.approx(5 / 9, abs=0.01)
    # It is the mass-weighted mean of the segment COMs, computed here by hand.
    rest = humanoid.rest_pose()
    coms = [rest.positions[0, s.joint] + rest.rotations[0, s.joint] @ s.com for s in humanoid.segments]
    masses = [s.mass for s in humanoid.segments]
    expected = np.average(coms, axis=0, weights=masses)
    assert np.allclose(humanoid.rest_com(), expected, atol=1e-15)
    # The figure stands on y = 0 and is `height` tall.
    low, high = humanoid.rest_vertical_extent()
    assert low == pytest.approx(0.0, abs=1e-12) and high == pytest.approx(1.75)
    # Every segment with mass has positive principal moments (Winter's consistent rows).
    for s in humanoid.segments:
        if s.mass > 0:
            assert (np.linalg.eigvalsh(s.inertia) > 0).all(), s.name
            assert "gyration<com" not in s.mass_properties.assumed, s.name


def test_com_fraction_does_not_depend_on_height_but_mass_scales():
    text = (FIXTURES / "body17.vh").read_text()
    small = compile_text(text, {"height": 1.5, "body_mass": 50.0}).skeleton()
    large = compile_text(text, {"height": 1.9}).skeleton()
    assert small.rest_com_height_fraction() == pytest.approx(large.rest_com_height_fraction(), rel=1e-12)
    assert small.total_mass == pytest.approx(50.0 / 70.0 * large.total_mass)


def test_whole_body_com_per_frame(rng):
    tiny = fixture_skeleton("tiny")
    fk = tiny.forward(rng.uniform(-2, 2, (50, len(tiny.dofs))))
    masses = tiny.segment_masses
    expected = (fk.segment_com_positions * masses[None, :, None]).sum(1) / masses.sum()
    assert np.allclose(fk.com, expected)
    assert np.isnan(centre_of_mass(np.zeros((4, 2, 3)), np.zeros(2))).all()


def test_segment_arrays_line_up_with_segments():
    tiny = fixture_skeleton("tiny")
    for k, s in enumerate(tiny.segments):
        assert tiny.segment_names[k] == s.name
        assert tiny.joint_names[tiny.segment_joint[k]] == s.joint_name
        assert np.array_equal(tiny.segment_inertias[k], s.inertia)
        assert np.allclose(tiny.segment_coms[k], s.com_fraction * s.length * s.direction)
    trunk = tiny.segments[0]
    assert trunk.mass == pytest.approx(35.0) and trunk.length == pytest.approx(0.3 * 1.75)
