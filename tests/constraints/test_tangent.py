"""⊖/⊕ of the displacement map: a ball joint is displaced as one orientation, in the log
of its quaternion (the paper's ⊖/⊕ on S³), not per Euler angle; translations and
single-axis rotations by their values."""

from __future__ import annotations

import numpy as np
import pytest

import vhdsl
from vhdsl.ir import rotations as rot
from vhdsl.ir.displacement import Tangent
from vhdsl.semantic import analyze_text


@pytest.fixture(scope="module")
def skeleton():
    return vhdsl.load("stdlib/humanoid.vh").skeleton()


def _shoulder(skeleton):
    dofs = [skeleton.dof_index(f"l_shoulder.{a}") for a in ("rx", "rz", "ry")]
    return np.array(dofs), np.array(skeleton.dof_axis[dofs])


def test_every_ball_joint_of_the_humanoid_is_one_orientation(skeleton):
    names = {skeleton.joints[skeleton.dofs[int(dofs[0])].joint].name for dofs, _ in Tangent(skeleton).balls}
    assert {"l_shoulder", "r_shoulder", "l_hip", "r_hip", "skullbase"} <= names
    # a knee (one axis) is displaced by its angle
    knee = skeleton.dof_index("l_knee.rx")
    assert all(knee not in dofs for dofs, _ in Tangent(skeleton).balls)


def test_plus_turns_the_joint_frame_by_the_exponential(skeleton):
    tangent = Tangent(skeleton)
    dofs, axes = _shoulder(skeleton)
    q = np.zeros((1, len(skeleton.dofs)))
    q[0, dofs] = [-0.9, 0.4, 0.6]  # a raised, turned arm
    omega = np.zeros_like(q)
    omega[0, dofs[0]] = 0.3  # along the joint's first axis
    out = tangent.plus(q, omega)
    expected = rot.dof_rotation(axes, q[:, dofs]) @ rot.axis_angle_matrix(axes[0], 0.3)
    assert np.abs(rot.dof_rotation(axes, out[:, dofs]) - expected).max() <= 1e-12
    # per Euler angle it would be another orientation
    assert np.abs(rot.dof_rotation(axes, (q + omega)[:, dofs]) - expected).max() > 1e-2
    # other DOFs are displaced by their values
    others = np.setdiff1d(np.arange(len(skeleton.dofs)), dofs)
    assert np.array_equal(out[0, others], (q + omega)[0, others])


def test_minus_undoes_plus(skeleton):
    tangent = Tangent(skeleton)
    rng = np.random.default_rng(7)
    limits = skeleton.dof_limits
    q = rng.uniform(np.maximum(limits[:, 0], -1.0), np.minimum(limits[:, 1], 1.0), (200, len(skeleton.dofs)))
    omega = rng.uniform(-0.4, 0.4, q.shape)
    assert np.abs(tangent.minus(tangent.plus(q, omega), q) - omega).max() <= 1e-12


def test_a_solved_motion_is_its_source_plus_the_spline_in_the_quaternion_log():
    text = """use humanoid
motion lift of Humanoid {
    duration 1 s
    key 0 s { l_shoulder.rx = 0 deg }
    key 1 s { l_shoulder.rx = -90 deg }
}
motion reach of Humanoid {
    from lift

    reach l_hand_tip to (0.35, 1.2, 0.3) m at 0.5 s moving chain l_shoulder to l_radiocarpal
}
"""
    program, diagnostics, _ = analyze_text(text, "case.vh")
    assert program is not None, diagnostics
    from vhdsl.ir.model import solved_model

    motion = solved_model(program).motion("reach")
    tangent = motion.problem.tangent
    dofs, _ = _shoulder(motion.skeleton)
    t = np.array([0.1, 0.25, 0.8, 0.95])  # away from the constraint (no final step there)
    q, base = motion.values_at(t), motion.base.values_at(t)
    omega = motion.displacement(t)
    assert np.abs(omega[:, dofs]).max() > 0.05  # the shoulder is displaced, on all three axes
    assert np.abs(tangent.minus(q, base)[:, dofs] - omega[:, dofs]).max() <= 1e-12
    # and that is not the per-angle difference
    assert np.abs((q - base)[:, dofs] - omega[:, dofs]).max() > 1e-4
