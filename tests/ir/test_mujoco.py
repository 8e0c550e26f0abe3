"""FK, velocities and the whole-body COM against MuJoCo, an independent
implementation fed the same IR (written out as MJCF by vhdsl.backends.mjcf)."""

from __future__ import annotations

import numpy as np
import pytest

from vhdsl.backends.mjcf import to_mjcf

from tests.ir.support import fixture_skeleton

import mujoco  # noqa: E402 - a test dependency: CI installs it (no skipping)

POSES = 1000


def _mujoco_fk(skeleton, q, qdot=None):
    model = mujoco.MjModel.from_xml_string(to_mjcf(skeleton))
    data = mujoco.MjData(model)
    assert model.nq == len(skeleton.dofs)
    # MuJoCo's joints are the IR's DOFs, one-to-one and in order.
    assert [model.joint(i).name for i in range(model.njnt)] == skeleton.dof_names
    bodies = [model.body(name).id for name in skeleton.joint_names]
    n, J = len(q), len(bodies)
    xpos, xmat, com = np.empty((n, J, 3)), np.empty((n, J, 3, 3)), np.empty((n, 3))
    vel = np.empty((n, J, 6))
    for i in range(n):
        data.qpos[:] = q[i]
        if qdot is not None:
            data.qvel[:] = qdot[i]
        mujoco.mj_kinematics(model, data)
        mujoco.mj_comPos(model, data)
        xpos[i] = data.xpos[bodies]
        xmat[i] = data.xmat[bodies].reshape(J, 3, 3)
        com[i] = data.subtree_com[bodies[0]]
        if qdot is not None:
            mujoco.mj_comVel(model, data)
            for k, b in enumerate(bodies):
                # XBODY: the velocity of the body frame's origin (the joint), world axes.
                mujoco.mj_objectVelocity(model, data, mujoco.mjtObj.mjOBJ_XBODY, b, vel[i, k], 0)
    return xpos, xmat, com, vel


def test_humanoid_fk_matches_mujoco_on_1000_random_poses(humanoid, rng):
    # Far outside the limits too: FK does not care, and wide angles exercise every
    # quadrant of the half-angle trigonometry.
    q = rng.uniform(-np.pi, np.pi, (POSES, len(humanoid.dofs)))
    q[:, :3] = rng.uniform(-2.0, 2.0, (POSES, 3))  # root translation, metres
    fk = humanoid.forward(q)
    xpos, xmat, _, _ = _mujoco_fk(humanoid, q)
    assert np.abs(fk.positions - xpos).max() < 1e-9
    assert np.abs(fk.rotations - xmat).max() < 1e-9


def test_humanoid_velocities_match_mujoco(humanoid, rng):
    n = 200
    q = rng.uniform(-np.pi, np.pi, (n, len(humanoid.dofs)))
    qdot = rng.normal(0.0, 2.0, q.shape)
    fk = humanoid.forward(q, qdot)
    _, _, _, vel = _mujoco_fk(humanoid, q, qdot)
    assert np.abs(fk.angular_velocities - vel[..., :3]).max() < 1e-9
    assert np.abs(fk.linear_velocities - vel[..., 3:]).max() < 1e-9


def test_humanoid_whole_body_com_matches_mujoco(humanoid, rng):
    q = rng.uniform(-np.pi, np.pi, (200, len(humanoid.dofs)))
    fk = humanoid.forward(q)
    _, _, com, _ = _mujoco_fk(humanoid, q)
    # MuJoCo's massless bodies get 1e-12 kg (see mjcf.MIN_MASS): far below 1e-9 m.
    assert np.abs(fk.com - com).max() < 1e-9


@pytest.mark.parametrize("name", ["tiny", "dh", "body17", "turned_root"])
def test_fixtures_match_mujoco(name, rng):
    # tiny: rest rotation, translations after rotations, mirrored (negated) axes;
    # dh: Denavit-Hartenberg placement; body17: a second 17-joint tree.
    skeleton = fixture_skeleton(name)
    q = rng.uniform(-4.0, 4.0, (300, len(skeleton.dofs)))
    qdot = rng.normal(0.0, 1.0, q.shape)
    fk = skeleton.forward(q, qdot)
    xpos, xmat, _, vel = _mujoco_fk(skeleton, q, qdot)
    assert np.abs(fk.positions - xpos).max() < 1e-9
    assert np.abs(fk.rotations - xmat).max() < 1e-9
    assert np.abs(fk.angular_velocities - vel[..., :3]).max() < 1e-9
    assert np.abs(fk.linear_velocities - vel[..., 3:]).max() < 1e-9
