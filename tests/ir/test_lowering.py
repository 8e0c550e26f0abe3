"""Lowering: the public array names and shapes, parents first, spans, mirroring and
DH placement reaching the IR unchanged."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tests.ir.support import compile_text, fixture_skeleton


def test_public_arrays_have_the_documented_names_and_shapes(humanoid):
    sk = humanoid
    J, D = len(sk.joint_names), len(sk.dof_names)
    assert (J, D) == (17, 37)
    assert sk.parents.shape == (J,) and sk.parents.dtype.kind == "i"
    assert sk.parents[0] == -1 and all(0 <= p < j for j, p in enumerate(sk.parents) if j > 0)
    assert sk.offsets.shape == (J, 3) and sk.rest_rotations.shape == (J, 3, 3)
    assert sk.dof_joint.shape == (D,) and sk.dof_axis.shape == (D, 3) and sk.dof_limits.shape == (D, 2)
    assert len(sk.dof_kind) == D and set(sk.dof_kind) == {"rotation", "translation"}
    assert np.allclose(np.linalg.norm(sk.dof_axis, axis=1), 1.0)
    for d, name in enumerate(sk.dof_names):
        joint, axis = name.split(".")
        assert sk.joint_names[sk.dof_joint[d]] == joint
        assert sk.dof_kind[d] == ("rotation" if axis[0] == "r" else "translation")
    # A joint's DOFs are contiguous, in written order.
    assert list(sk.dof_joint) == sorted(sk.dof_joint)
    assert sk.dof_names[:6] == [f"humanoid_root.{a}" for a in ("tx", "ty", "tz", "rx", "ry", "rz")]
    # The root is unlimited: ±inf, not NaN or a large number.
    assert np.all(np.isinf(sk.dof_limits[:6])) and np.all(sk.dof_limits[:6, 0] < 0)
    knee = sk.dof_index("l_knee.rx")
    assert np.allclose(sk.dof_limits[knee], [0.0, math.radians(135)])
    with pytest.raises(ValueError):
        sk.offsets[0, 0] = 1.0  # read-only: the kinematics plan trusts them


def test_every_element_keeps_its_source_span(humanoid):
    for element in humanoid.joints + humanoid.dofs + humanoid.segments + humanoid.sites:
        assert element.span is not None and element.span.end > element.span.start
        assert element.span.path.endswith("humanoid.vh")
    knee = humanoid.dofs[humanoid.dof_index("l_knee.rx")]
    assert knee.limits_span is not None
    assert humanoid.span.path.endswith("humanoid.vh")


def test_mirrored_joints_have_negated_axes_and_reflected_offsets():
    tiny = fixture_skeleton("tiny")
    for left, right in [("l_hip", "r_hip"), ("l_ankle", "r_ankle"), ("l_slide", "r_slide")]:
        l, r = tiny.joints[tiny.joint_index(left)], tiny.joints[tiny.joint_index(right)]
        assert r.mirror_of == left
        assert np.allclose(r.offset, l.offset * [-1, 1, 1])
        for dl, dr in zip(l.dofs, r.dofs):
            a, b = tiny.dofs[dl], tiny.dofs[dr]
            # Rotations: −S a (so equal values give mirror-image poses); translations: S a.
            expected = -(a.axis * [-1, 1, 1]) if a.kind == "rotation" else a.axis * [-1, 1, 1]
            assert np.allclose(b.axis, expected)
            assert b.limits == a.limits
    # ...and so the same values do give mirror images.
    q = np.zeros(len(tiny.dofs))
    for name, value in [("l_hip.rx", 0.4), ("l_hip.rz", 0.3), ("l_hip.ry", -0.2), ("l_ankle.rz", 0.1)]:
        q[tiny.dof_index(name)] = value
        q[tiny.dof_index("r" + name[1:])] = value
    fk = tiny.forward(q)
    l, r = fk.positions[0, tiny.joint_index("l_slide")], fk.positions[0, tiny.joint_index("r_slide")]
    assert np.allclose(r, l * [-1, 1, 1])


def test_rest_rotation_and_dh_placement_lower_to_offset_and_rotation():
    tiny = fixture_skeleton("tiny")
    hip = tiny.joints[tiny.joint_index("l_hip")]
    c, s = math.cos(math.radians(5)), math.sin(math.radians(5))
    assert np.allclose(hip.rest_rotation, [[c, -s, 0], [s, c, 0], [0, 0, 1]])
    dh = fixture_skeleton("dh")
    j1 = dh.joints[1]
    assert j1.placement == "dh"
    # Rz(10°) Tz(0.1) Tx(0.4) Rx(90°): offset (a cos θ, a sin θ, d).
    assert np.allclose(j1.offset, [0.4 * math.cos(math.radians(10)), 0.4 * math.sin(math.radians(10)), 0.1])


def test_joints_are_parents_first_even_when_written_out_of_order():
    model = compile_text(
        """
        skeleton S {
          joint c of b { at (0, 1, 0) m; dof rx }
          joint a root { dof ry }
          joint b of a { at (1, 0, 0) m; dof rz }
        }
        """
    )
    sk = model.skeleton()
    assert sk.joint_names == ["a", "b", "c"]
    assert list(sk.parents) == [-1, 0, 1]
    assert sk.dof_names == ["a.ry", "b.rz", "c.rx"]
    assert sk.segments == () and sk.sites == ()
    assert sk.segment_coms.shape == (0, 3) and sk.site_offsets.shape == (0, 3)
    assert math.isnan(sk.rest_com_height_fraction())


def test_the_ir_does_not_load_the_front_end():
    """Back ends read only the IR, so importing it must not drag in the parser."""
    import subprocess
    import sys

    from tests.ir.support import ROOT

    code = (
        "import sys, vhdsl.ir, vhdsl.backends.mjcf\n"
        "print(sorted(m for m in sys.modules if m.split('.')[0] in ('lark', 'pydantic') or m.startswith(('vhdsl.syntax', 'vhdsl.semantic'))))"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT)
    assert result.stdout.strip() == "[]", result.stdout + result.stderr


def test_motion_tracks_keep_the_spans_of_their_keys():
    model = compile_text(
        """
        skeleton S { joint a root { dof rx, ry, rz } joint b of a { at (1, 0, 0) m; dof rx } }
        motion m of S { duration 2 s; loop; interpolate slerp
          key 0 s { a.rx = 10 deg; b.rx = 5 deg }
          key 1 s { a.ry = 20 deg }
          key 2 s { a.rx = 10 deg; b.rx = 5 deg }
        }
        """
    )
    m = model.motion("m")
    assert m.span is not None and all(k.span is not None for k in m.keys)
    (track,) = m.tracks
    assert list(track.times) == [0.0] and track.spans == (m.keys[0].span,)  # the key at 2 s folds onto 0 s
    (joint,) = m.slerp_joints
    assert list(joint.times) == [0.0, 1.0] and joint.spans == (m.keys[0].span, m.keys[1].span)
