"""The checked skeleton: units normalised to SI, placements, DH, mirroring, params."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tests.helpers import check_text

ARM = """
skeleton Arm(height = 2 m, body_mass = 80 kg) {
  joint l_shoulder root {
    at (10 cm, 1.5 m, -20 mm)
    orient (0, 0, 1) 90 deg
    dof rx [-180 deg, 60 deg], ry [-1 rad, 0.5 rad], tz [-1 cm, 2 cm]
    segment l_upperarm { length 0.2 H; direction (1, 1, 0); mass 0.025 BM; com 0.5; gyration 0.54 about proximal
      site l_mid at (0, -0.1, 0) m }
  }
  joint l_elbow of l_shoulder { dof rx [-150 deg, 0 deg] segment l_forearm { length 30 cm } }
  joint l_tool of l_elbow { dh a 5 cm, alpha 90 deg, d 2 cm, theta 30 deg }
}
"""


def _skeleton(text=ARM, params=None, name="Arm"):
    program, diagnostics, _ = check_text(text, params=params)
    assert program is not None, diagnostics
    return program.skeletons[name]


def test_units_are_normalised_to_si():
    sk = _skeleton()
    shoulder = sk.joint("l_shoulder")
    assert np.allclose(shoulder.offset, [0.1, 1.5, -0.02])
    rx, ry, tz = shoulder.dofs
    assert rx.limits == pytest.approx((-math.pi, math.radians(60)))
    assert ry.limits == pytest.approx((-1.0, 0.5))
    assert tz.limits == pytest.approx((-0.01, 0.02))
    assert tz.kind == "translation" and list(tz.axis) == [0, 0, 1]
    segment = shoulder.segments[0]
    assert segment.length == pytest.approx(0.4)  # 0.2 H with H = 2 m
    assert segment.mass == pytest.approx(2.0)  # 0.025 of 80 kg
    assert np.allclose(segment.direction, [math.sqrt(0.5), math.sqrt(0.5), 0])
    assert segment.gyration == pytest.approx(0.54) and segment.gyration_about == "proximal"


def test_rest_orientation_is_axis_angle():
    rotation = _skeleton().joint("l_shoulder").rest_rotation
    assert np.allclose(rotation, [[0, -1, 0], [1, 0, 0], [0, 0, 1]])


def test_at_end_is_the_parent_segment_end():
    sk = _skeleton()
    elbow = sk.joint("l_elbow")
    assert elbow.placement == "end"
    assert np.allclose(elbow.offset, 0.4 * np.array([math.sqrt(0.5), math.sqrt(0.5), 0]))


def test_dh_placement_matches_the_seed_matrix():
    tool = _skeleton().joint("l_tool")
    theta, alpha, a, d = math.radians(30), math.radians(90), 0.05, 0.02
    # Columns n, o, a and p of the seed's Eq. 2.
    expected = np.array(
        [
            [math.cos(theta), -math.cos(alpha) * math.sin(theta), math.sin(alpha) * math.sin(theta)],
            [math.sin(theta), math.cos(alpha) * math.cos(theta), -math.sin(alpha) * math.cos(theta)],
            [0, math.sin(alpha), math.cos(alpha)],
        ]
    )
    assert np.allclose(tool.rest_rotation, expected)
    assert np.allclose(tool.offset, [a * math.cos(theta), a * math.sin(theta), d])


def test_params_override_in_si():
    sk = _skeleton(params={"height": 1.5})
    assert sk.joint("l_shoulder").segments[0].length == pytest.approx(0.3)
    assert sk.params["height"] == 1.5


def test_unknown_override_is_reported():
    program, diagnostics, _ = check_text(ARM, params={"heigth": 1.5})
    assert program is None
    assert [d.code for d in diagnostics] == ["VH101"]


LEGS = """
skeleton Legs(height = 1.75 m) {
  joint pelvis root { dof tx, ty, tz }
  joint l_hip of pelvis {
    at (0.1, -0.05, 0.01) m
    orient (0, 1, 0) 10 deg
    dof rx [-120 deg, 20 deg], ry [-40 deg, 30 deg], rz [-20 deg, 45 deg], tx [-1 cm, 3 cm]
    segment l_thigh { length 0.4 m; direction (0.1, -1, 0.2); site l_knee_front at (0.01, -0.4, 0.05) m }
  }
  joint l_knee of l_hip { dof rx [0 deg, 150 deg] segment l_shank { length 0.4 m } }
  mirror l_hip
}
"""


def test_mirror_renames_and_reflects():
    sk = _skeleton(LEGS, name="Legs")
    assert [j.name for j in sk.joints] == ["pelvis", "l_hip", "l_knee", "r_hip", "r_knee"]
    left, right = sk.joint("l_hip"), sk.joint("r_hip")
    assert right.parent == "pelvis" and sk.joint("r_knee").parent == "r_hip"
    assert right.mirror_of == "l_hip"
    assert np.allclose(right.offset, left.offset * [-1, 1, 1])
    s = np.diag([-1.0, 1, 1])
    assert np.allclose(right.rest_rotation, s @ left.rest_rotation @ s)
    assert np.allclose(right.segments[0].direction, left.segments[0].direction * [-1, 1, 1])
    assert right.segments[0].name == "r_thigh"
    assert right.segments[0].sites[0].name == "r_knee_front"
    assert np.allclose(right.segments[0].sites[0].offset, [-0.01, -0.4, 0.05])
    # Limits are copied; rx keeps its axis, ry/rz/tx flip so equal values mirror.
    assert [d.limits for d in right.dofs] == [d.limits for d in left.dofs]
    assert [list(d.axis) for d in right.dofs] == [[1, 0, 0], [0, -1, 0], [0, 0, -1], [-1, 0, 0]]


def test_mirror_gives_mirror_image_poses():
    """Rotating both hips by the same values puts the knees at mirror-image points."""
    from vhdsl.semantic.skeleton import rotation_matrix

    sk = _skeleton(LEGS, name="Legs")
    q = {"rx": -0.4, "ry": 0.3, "rz": 0.2, "tx": 0.01}

    def knee(side):
        hip, knee = sk.joint(f"{side}_hip"), sk.joint(f"{side}_knee")
        rotation = hip.rest_rotation.copy()
        position = hip.offset.copy()
        for dof in hip.dofs:
            if dof.kind == "rotation":
                rotation = rotation @ rotation_matrix(dof.axis, q[dof.name])
            else:
                position = position + rotation @ (dof.axis * q[dof.name])
        return position + rotation @ knee.offset

    assert np.allclose(knee("r"), knee("l") * [-1, 1, 1])


def test_joints_are_listed_parents_first():
    text = "skeleton S { joint c of b { at (0,1,0) m } joint a root { } joint b of a { at (0,1,0) m } }"
    sk = _skeleton(text, name="S")
    assert [j.name for j in sk.joints] == ["a", "b", "c"]


def test_a_joint_may_not_hang_below_a_mirrored_one():
    """docs/language.md, "Mirroring": a hand-written joint under a mirrored copy is
    VH101, at the parent's name, with the `mirror` as a secondary span."""
    text = LEGS.replace("  mirror l_hip\n", "  mirror l_hip\n  joint r_toe of r_knee { dof rx segment r_foot { length 0.1 m } }\n")
    program, diagnostics, _ = check_text(text)
    assert program is None
    (d,) = diagnostics
    assert d.code == "VH101" and "r_knee" in d.message and d.labels and d.help


def test_at_end_of_a_named_segment_is_mirrored_too():
    text = """skeleton S {
      joint pelvis root { segment pelvis_seg { length 0.1 m; direction (0, 1, 0) } }
      joint l_hip of pelvis { at (0.1, 0, 0) m; segment l_a { length 0.3 m; direction (1, -1, 0) } segment l_b { length 1 m } }
      joint l_knee of l_hip { at end of l_a }
      mirror l_hip
    }"""
    sk = _skeleton(text, name="S")
    assert np.allclose(sk.joint("r_knee").offset, sk.joint("l_knee").offset * [-1, 1, 1])


def test_two_used_modules_with_one_skeleton_name(tmp_path):
    from vhdsl.semantic import analyze_file

    (tmp_path / "x1.vh").write_text("skeleton Arm { joint r root { } }")
    (tmp_path / "x2.vh").write_text("skeleton Arm { joint q root { } }")
    (tmp_path / "main.vh").write_text('use "./x1.vh"\nuse "./x2.vh"\n')
    program, diagnostics, sources = analyze_file(tmp_path / "main.vh")
    assert program is None
    (d,) = diagnostics
    assert d.code == "VH102" and sources[d.span.path].location(d.span.start) == (2, 5)


def test_param_of_the_wrong_kind_is_refused():
    from vhdsl.semantic.units import MASS, Value

    program, diagnostics, _ = check_text(ARM, params={"height": Value(80.0, MASS)})
    assert program is None
    assert [(d.code, d.span) for d in diagnostics] == [("VH111", None)]
    assert "parameter `height`" in diagnostics[0].message


def test_unit_on_a_plain_vector_is_refused():
    for text in ("skeleton S { joint r root { orient (0, 0, 1) m 90 deg } }", "skeleton S { joint r root { at (0, 1, 0) deg } }"):
        program, diagnostics, _ = check_text(text)
        assert [d.code for d in diagnostics] == ["VH111"], text
