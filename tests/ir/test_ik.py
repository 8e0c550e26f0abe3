"""The IK solver (vhdsl/ir/ik.py): its Jacobian is the seed's Eq. 5 velocity map, it
meets reachable targets inside the DOF limits, and a binding limit is made up by the
other DOFs (limits as an active set, not clamping)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import vhdsl
from tests.helpers import world_point
from vhdsl.ir.ik import Solver, Task

ROOT = Path(__file__).resolve().parents[2]


_positions = world_point


@pytest.fixture(scope="module")
def humanoid():
    return vhdsl.load(ROOT / "examples" / "walk.vh").skeleton("Humanoid")


def test_jacobian_is_the_eq5_velocity_map(humanoid):
    rng = np.random.default_rng(11)
    limits = humanoid.dof_limits
    q = np.clip(rng.normal(0, 0.4, (6, len(humanoid.dofs))), limits[:, 0], limits[:, 1])
    qdot = rng.normal(0, 1, q.shape)
    fk = humanoid.forward(q, qdot)
    solver = Solver(humanoid)
    sites = np.arange(len(humanoid.site_names))
    points = [(int(humanoid.site_joint[s]), humanoid.site_offsets[s]) for s in sites]
    _, linear, angular, _ = solver.jacobian(q, points)
    assert np.allclose(np.einsum("nkcd,nd->nkc", linear, qdot), fk.site_velocities, atol=1e-12)
    assert np.allclose(np.einsum("nkcd,nd->nkc", angular, qdot), fk.angular_velocities[:, humanoid.site_joint], atol=1e-12)


def _arm(humanoid):
    allowed = np.zeros(len(humanoid.dofs), dtype=bool)
    for name in ("l_shoulder", "l_elbow", "l_radiocarpal"):
        allowed[list(humanoid.joints[humanoid.joint_index(name)].dofs)] = True
    return allowed


def test_reachable_targets_are_met_inside_the_limits(humanoid):
    rng = np.random.default_rng(5)
    limits = humanoid.dof_limits
    allowed = _arm(humanoid)
    n = 64
    # Goals made by forward kinematics of random arm poses inside the limits: reachable.
    q_goal = np.zeros((n, len(humanoid.dofs)))
    q_goal[:, allowed] = rng.uniform(limits[allowed, 0], limits[allowed, 1], (n, allowed.sum()))
    joint, offset = humanoid.point("l_hand_tip", "site")
    goal = _positions(humanoid, q_goal, "l_hand_tip", "site")
    result = Solver(humanoid).solve(np.zeros_like(q_goal), [Task(joint, offset, goal, np.ones(n), allowed)])
    assert (result.q >= limits[:, 0]).all() and (result.q <= limits[:, 1]).all()
    assert (result.q[:, ~allowed] == 0).all()
    met = result.position_error[:, 0] < 1e-5
    # From the rest pose, a local solver falls into local minima for some goals (arm
    # behind the back, limits binding): 44 of 64 here. A regression floor, not a claim.
    assert met.mean() >= 0.6
    assert np.allclose(_positions(humanoid, result.q[met], "l_hand_tip", "site"), goal[met], atol=1e-5)


def test_a_binding_limit_is_made_up_by_the_other_dofs(humanoid):
    """The knee cannot bend backwards; the goal behind the straight leg is reached with
    the hip alone (clamping the knee after an unconstrained step would stall)."""
    allowed = np.zeros(len(humanoid.dofs), dtype=bool)
    for name in ("l_hip", "l_knee"):
        allowed[list(humanoid.joints[humanoid.joint_index(name)].dofs)] = True
    q0 = np.zeros((1, len(humanoid.dofs)))
    q_goal = q0.copy()
    q_goal[0, humanoid.dof_index("l_hip.rx")] = 0.4  # extension: the foot goes back
    joint, offset = humanoid.point("l_talocrural", "joint")
    goal = _positions(humanoid, q_goal, "l_talocrural", "joint")
    result = Solver(humanoid).solve(q0, [Task(joint, offset, goal, np.ones(1), allowed)])
    assert result.position_error[0, 0] < 1e-5
    assert result.q[0, humanoid.dof_index("l_knee.rx")] >= 0.0
