"""Forward kinematics: closed forms, a plain per-pose reference, the seed's frames,
bone lengths over every example motion, and Table 1 distances."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from tests.ir.support import EXAMPLES, compile_file, compile_text, fixture_skeleton, naive_forward, rodrigues
from vhdsl.ir.skeleton import SkeletonIR


def test_two_link_planar_arm_matches_the_closed_form(rng):
    arm = fixture_skeleton("arm2")  # l1 = 0.5 m, l2 = 0.3 m, both joints about z
    q = rng.uniform(-np.pi, np.pi, (500, 2))
    fk = arm.forward(q)
    q1, q12 = q[:, 0], q[:, 0] + q[:, 1]
    elbow = np.stack([0.5 * np.cos(q1), 0.5 * np.sin(q1), 0 * q1], axis=1)
    tip = elbow + np.stack([0.3 * np.cos(q12), 0.3 * np.sin(q12), 0 * q1], axis=1)
    assert np.abs(fk.positions[:, 0]).max() == 0.0
    assert np.abs(fk.positions[:, 1] - elbow).max() < 1e-14
    assert np.abs(fk.site_positions[:, 0] - tip).max() < 1e-14
    # The forearm's frame is turned by q1 + q2 about z.
    assert np.allclose(fk.rotations[:, 1, :2, 0], np.stack([np.cos(q12), np.sin(q12)], 1), atol=1e-14)


def test_dh_chain_matches_the_standard_dh_matrices(rng):
    """The seed's Eq. 2 and 3, written out here with 4x4 matrices."""
    chain = fixture_skeleton("dh")
    params = [(0.4, np.radians(90), 0.1, np.radians(10)), (0.3, np.radians(-30), 0.05, 0.0), (0.2, 0.0, 0.0, np.radians(-20))]

    def dh(a, alpha, d, theta):
        ct, st, ca, sa = np.cos(theta), np.sin(theta), np.cos(alpha), np.sin(alpha)
        return np.array([[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st], [0, sa, ca, d], [0, 0, 0, 1]])

    def joint_dof(kind, q):
        m = np.eye(4)
        if kind == "rz":
            m[:3, :3] = rodrigues((0, 0, 1), q)
        else:
            m[2, 3] = q
        return m

    q = rng.uniform(-3, 3, (50, 4))
    fk = chain.forward(q)
    for f in range(len(q)):
        t = joint_dof("rz", q[f, 0])
        expected = [t]
        for i, (a, alpha, d, theta) in enumerate(params):
            t = t @ dh(a, alpha, d, theta) @ joint_dof("rz" if i < 2 else "tz", q[f, i + 1])
            expected.append(t)
        for j, m in enumerate(expected):
            assert np.allclose(fk.positions[f, j], m[:3, 3], atol=1e-14)
            assert np.allclose(fk.rotations[f, j], m[:3, :3], atol=1e-14)


@pytest.mark.parametrize("name", ["tiny", "body17", "dh", "turned_root"])
def test_kernel_matches_a_plain_per_pose_reference(name, rng):
    skeleton = fixture_skeleton(name)
    q = rng.uniform(-4, 4, (40, len(skeleton.dofs)))
    fk = skeleton.forward(q)
    positions, rotations = naive_forward(skeleton, q)
    assert np.abs(fk.positions - positions).max() < 1e-13
    assert np.abs(fk.rotations - rotations).max() < 1e-13


def test_humanoid_matches_the_plain_reference(humanoid, rng):
    q = rng.uniform(-np.pi, np.pi, (30, len(humanoid.dofs)))
    positions, rotations = naive_forward(humanoid, q)
    fk = humanoid.forward(q)
    assert np.abs(fk.positions - positions).max() < 1e-13
    assert np.abs(fk.rotations - rotations).max() < 1e-13


def test_oblique_axes_take_the_general_path(rng):
    """The language only makes ±x/±y/±z axes; an IR built by hand may not."""
    tiny = fixture_skeleton("tiny")
    oblique = np.array([1.0, 2.0, -2.0]) / 3.0
    dofs = list(tiny.dofs)
    for d in (tiny.dof_index("l_hip.rz"), tiny.dof_index("l_slide.tz"), tiny.dof_index("pelvis.ty")):
        dofs[d] = dataclasses.replace(dofs[d], axis=oblique)
    skewed = SkeletonIR(tiny.name, tiny.joints, tuple(dofs), tiny.segments, tiny.sites, tiny.params, tiny.span)
    q = rng.uniform(-3, 3, (25, len(dofs)))
    qdot = rng.normal(size=q.shape)
    fk = skewed.forward(q, qdot)
    positions, rotations = naive_forward(skewed, q)
    assert np.abs(fk.positions - positions).max() < 1e-13
    assert np.abs(fk.rotations - rotations).max() < 1e-13
    h = 1e-6
    plus, minus = skewed.forward(q + h * qdot), skewed.forward(q - h * qdot)
    assert np.abs(fk.linear_velocities - (plus.positions - minus.positions) / (2 * h)).max() < 1e-6


def test_chunking_does_not_change_the_result(rng):
    skeleton = fixture_skeleton("tiny")
    q = rng.uniform(-3, 3, (1000, len(skeleton.dofs)))
    qdot = rng.normal(size=q.shape)
    whole = skeleton.forward(q, qdot)
    for chunk in (1, 7, 999, 5000):
        part = skeleton.forward(q, qdot, chunk=chunk)
        assert np.array_equal(part.positions, whole.positions)
        assert np.array_equal(part.rotations, whole.rotations)
        assert np.array_equal(part.linear_velocities, whole.linear_velocities)


def test_one_pose_rest_pose_and_bad_shapes():
    skeleton = fixture_skeleton("tiny")
    D = len(skeleton.dofs)
    one = skeleton.forward(np.zeros(D))
    assert one.positions.shape == (1, len(skeleton.joints), 3)
    assert one.rotations.shape == (1, len(skeleton.joints), 3, 3)
    rest = skeleton.rest_pose()
    assert np.array_equal(rest.positions, one.positions)
    # Rest pose: the pelvis at its offset, the neck at the end of the trunk segment.
    assert np.allclose(rest.positions[0, 0], [0, 0.95, 0])
    assert np.allclose(rest.positions[0, skeleton.joint_index("neck")], [0, 0.95 + 0.3 * 1.75, 0])
    assert len(skeleton.forward(np.zeros((0, D)))) == 0
    with pytest.raises(ValueError, match="one column per DOF"):
        skeleton.forward(np.zeros((3, D + 1)))
    with pytest.raises(ValueError, match="shape of q"):
        skeleton.forward(np.zeros((3, D)), np.zeros((2, D)))


def test_translations_act_along_the_axis_left_by_earlier_dofs():
    """`dof rx, tz, ry`: tz moves along the z axis left by rx, not the parent's."""
    model = compile_text(
        """
        skeleton S {
          joint base root { dof rx, tz, ry }
        }
        """
    )
    sk = model.skeleton()
    q = np.array([[np.pi / 2, 0.5, 0.3]])
    fk = sk.forward(q)
    # After rx = 90°, the local z axis points along world -y.
    assert np.allclose(fk.positions[0, 0], [0, -0.5, 0])
    assert np.allclose(fk.rotations[0, 0], rodrigues((1, 0, 0), np.pi / 2) @ rodrigues((0, 1, 0), 0.3))


def test_body_and_local_frames(rng):
    skeleton = fixture_skeleton("tiny")
    q = rng.uniform(-2, 2, (20, len(skeleton.dofs)))
    fk = skeleton.forward(q)
    # Body frame Σo: origin at the pelvis, axes parallel to the world.
    assert np.allclose(fk.body_positions, fk.positions - fk.positions[:, :1])
    assert np.array_equal(fk.body_rotations, fk.rotations)
    # Local: composing each joint's local transform with its parent's world transform
    # gives its world transform back.
    for j in range(1, len(skeleton.joints)):
        p = skeleton.parents[j]
        rebuilt = fk.positions[:, p] + np.einsum("nab,nb->na", fk.rotations[:, p], fk.local_positions[:, j])
        assert np.allclose(rebuilt, fk.positions[:, j], atol=1e-14)
        assert np.allclose(fk.rotations[:, p] @ fk.local_rotations[:, j], fk.rotations[:, j], atol=1e-14)
    assert np.allclose(fk.local_positions[:, 0], fk.positions[:, 0])
    # At rest a joint's local transform is its rest offset and rotation.
    rest = skeleton.rest_pose()
    assert np.allclose(rest.local_positions[0], skeleton.offsets)
    assert np.allclose(rest.local_rotations[0], skeleton.rest_rotations)


def test_sites_and_segment_points(rng):
    skeleton = fixture_skeleton("tiny")
    q = rng.uniform(-2, 2, (10, len(skeleton.dofs)))
    fk = skeleton.forward(q)
    for k, site in enumerate(skeleton.sites):
        expected = fk.positions[:, site.joint] + fk.rotations[:, site.joint] @ site.offset
        assert np.allclose(fk.site_positions[:, k], expected, atol=1e-14)
    # The heel is where it was written; the toe at the end of the foot.
    heel = skeleton.site_names.index("l_heel")
    assert np.allclose(skeleton.site_offsets[heel], [0, -0.05, -0.05])
    toe = skeleton.site_names.index("l_toe")
    assert np.allclose(skeleton.site_offsets[toe], [0, 0, 0.15])


def _segment_ends(skeleton):
    ends = np.stack([s.end for s in skeleton.segments])
    return ends, skeleton.segment_joint


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.name)
def test_bone_lengths_stay_constant_over_every_example_motion(path):
    model = compile_file(path)
    assert model.motion_names, f"{path.name} has no motion"
    for name in model.motion_names:
        motion = model.motion(name)
        skeleton = motion.skeleton
        times = np.union1d(motion.times_at(120.0), motion.key_times())
        fk = skeleton.forward(motion.sample(times=times).values)
        rest = skeleton.rest_pose()
        # A joint without translation DOFs keeps its distance from its parent.
        fixed = [
            j.index for j in skeleton.joints if j.parent >= 0 and all(skeleton.dofs[d].kind == "rotation" for d in j.dofs)
        ]
        parents = skeleton.parents[fixed]
        lengths = np.linalg.norm(fk.positions[:, fixed] - fk.positions[:, parents], axis=-1)
        rest_lengths = np.linalg.norm(rest.positions[0, fixed] - rest.positions[0, parents], axis=-1)
        assert np.allclose(rest_lengths, np.linalg.norm(skeleton.offsets[fixed], axis=-1), atol=1e-14)
        assert np.abs(lengths - rest_lengths).max() < 1e-12, name
        # Every segment keeps its length, from its joint to its distal end.
        if skeleton.segments:
            ends, joints = _segment_ends(skeleton)
            tips = fk.segment_points(ends, joints)
            bone = np.linalg.norm(tips - fk.positions[:, joints], axis=-1)
            assert np.abs(bone - skeleton.segment_lengths).max() < 1e-12, name


def test_table_1_distances_at_height_1_8(humanoid, rng):
    from vhdsl.ir import lower_skeleton
    from vhdsl.semantic import analyze_file
    from tests.ir.support import HUMANOID

    program, _, _ = analyze_file(str(HUMANOID), {"height": 1.8})
    sk = lower_skeleton(program.skeletons["Humanoid"])
    assert sk.params["height"] == 1.8
    pairs = {
        ("l_hip", "l_knee"): 0.211,
        ("r_hip", "r_knee"): 0.211,
        ("l_knee", "l_talocrural"): 0.237,
        ("r_knee", "r_talocrural"): 0.237,
        ("l_shoulder", "l_elbow"): 0.202,
        ("r_shoulder", "r_elbow"): 0.202,
        ("l_elbow", "l_radiocarpal"): 0.151,
        ("r_elbow", "r_radiocarpal"): 0.151,
    }
    q = np.vstack([np.zeros(len(sk.dofs)), rng.uniform(-np.pi, np.pi, (100, len(sk.dofs)))])
    fk = sk.forward(q)
    for (a, b), fraction in pairs.items():
        distance = np.linalg.norm(fk.positions[:, sk.joint_index(a)] - fk.positions[:, sk.joint_index(b)], axis=-1)
        assert np.abs(distance - fraction * 1.8).max() < 1e-12, (a, b)
    # The hand (Table 1: 0.108 H) runs from the wrist to the hand tip site.
    tip = fk.site_positions[:, sk.site_names.index("l_hand_tip")]
    wrist = fk.positions[:, sk.joint_index("l_radiocarpal")]
    assert np.abs(np.linalg.norm(tip - wrist, axis=-1) - 0.108 * 1.8).max() < 1e-12
    # And the default figure is 1.75 m: the same fractions of the other height.
    default = humanoid.rest_pose()
    knee = default.positions[0, humanoid.joint_index("l_knee")]
    hip = default.positions[0, humanoid.joint_index("l_hip")]
    assert np.isclose(np.linalg.norm(knee - hip), 0.211 * 1.75)


def test_positions_only_gives_the_same_numbers_and_rotations_on_demand(rng):
    skeleton = fixture_skeleton("turned_root")
    q = rng.uniform(-3, 3, (3000, len(skeleton.dofs)))
    qdot = rng.normal(size=q.shape)
    full = skeleton.forward(q, qdot, chunk=512)
    lean = skeleton.forward(q, qdot, chunk=512, rotations=False)
    assert np.array_equal(lean.positions, full.positions)
    assert np.array_equal(lean.linear_velocities, full.linear_velocities)
    assert "_rotations" not in lean.__dict__
    assert np.array_equal(lean.rotations, full.rotations)  # a second pass
    assert np.array_equal(lean.site_positions, full.site_positions)


@pytest.mark.parametrize("frames, chunk", [(0, None), (1, None), (135, None), (137, 136), (1000, 7), (5000, None), (9000, 4096)])
def test_layout_c_is_c_contiguous_and_equal_to_the_default(humanoid, rng, frames, chunk):
    """layout="C" gives the same numbers, element for element, as C-ordered arrays —
    across chunk sizes and frame counts that leave partial transposition blocks."""
    q = rng.uniform(-3, 3, (frames, len(humanoid.dofs)))
    qdot = rng.normal(size=q.shape)
    default = humanoid.forward(q, qdot, chunk=chunk)
    c = humanoid.forward(q, qdot, chunk=chunk, layout="C")
    for name in ("positions", "rotations", "linear_velocities", "angular_velocities"):
        a, b = getattr(default, name), getattr(c, name)
        assert b.flags.c_contiguous and b.shape == a.shape, name
        assert np.array_equal(a, b), name
    if frames:
        assert not default.rotations.flags.c_contiguous  # the default stays frames-last views
    # Derived quantities work on the C-ordered storage too (summation order may differ by an ulp).
    for name in ("com", "local_rotations", "local_positions", "site_positions", "com_velocity", "local_angular_velocities"):
        assert np.allclose(getattr(default, name), getattr(c, name), rtol=0, atol=1e-14), name
    lean = humanoid.forward(q, chunk=chunk, rotations=False, layout="C")
    assert np.array_equal(lean.positions, default.positions) and lean.positions.flags.c_contiguous
    assert np.array_equal(lean.rotations, default.rotations) and lean.rotations.flags.c_contiguous


@pytest.mark.parametrize("name", ["tiny", "body17", "dh", "turned_root", "arm2", "oblique"])
def test_layout_c_equals_the_default_on_every_kind_of_joint(name, rng):
    """layout="C" runs the kernel on a row-major scratch block seen through a
    (column, row) view: every step — rest rotations, translations, oblique axes, the
    constant root with and without q̇ — must give the default's numbers exactly."""
    if name == "oblique":
        tiny = fixture_skeleton("tiny")
        dofs = list(tiny.dofs)
        for d in (tiny.dof_index("l_hip.rz"), tiny.dof_index("l_slide.tz"), tiny.dof_index("pelvis.ty")):
            dofs[d] = dataclasses.replace(dofs[d], axis=np.array([1.0, 2.0, -2.0]) / 3.0)
        skeleton = SkeletonIR(tiny.name, tiny.joints, tuple(dofs), tiny.segments, tiny.sites, tiny.params, tiny.span)
    else:
        skeleton = fixture_skeleton(name)
    q = rng.uniform(-4, 4, (700, len(skeleton.dofs)))
    for qdot in (None, rng.normal(size=q.shape)):
        for chunk in (None, 64, 333):
            default = skeleton.forward(q, qdot, chunk=chunk)
            c = skeleton.forward(q, qdot, chunk=chunk, layout="C")
            for attr in ("positions", "rotations", "linear_velocities", "angular_velocities"):
                a, b = getattr(default, attr), getattr(c, attr)
                if qdot is None and attr.endswith("velocities"):
                    assert a is None and b is None
                    continue
                assert b.flags.c_contiguous and np.array_equal(a, b), (attr, chunk)


@pytest.mark.parametrize("frames", [1, 7, 8, 9, 16, 4080, 8192, 12288])
def test_layout_c_scratch_rows_are_an_odd_number_of_cache_lines(frames):
    from vhdsl.ir.kinematics import _scratch_rows

    row = _scratch_rows(frames)
    assert row >= frames and row % 8 == 0 and (row // 8) % 2 == 1
    assert row - frames < 16  # never more than two lines of padding


def test_an_unknown_layout_is_refused(humanoid):
    with pytest.raises(ValueError, match="layout must be one of 'frames-last', 'C'"):
        humanoid.forward(layout="F")


@pytest.mark.parametrize("name", ["tiny", "body17", "dh", "turned_root"])
def test_the_constant_root_shortcut_equals_the_general_path(name, rng):
    """Without q̇ the root's translations and first rotation skip the zero and unit
    entries of its constant rotation; with q̇ they take the general path. Both compute
    the same products in the same order, so the results are identical, bit for bit."""
    skeleton = fixture_skeleton(name)
    q = rng.uniform(-4, 4, (300, len(skeleton.dofs)))
    short = skeleton.forward(q)
    general = skeleton.forward(q, np.ones_like(q))
    assert np.array_equal(short.positions, general.positions)
    assert np.array_equal(short.rotations, general.rotations)
