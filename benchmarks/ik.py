"""Inverse kinematics: vhdsl's solver against ikpy on the same targets, same run.

Run: ``python benchmarks/ik.py`` (``--targets N`` per chain, default 500: 1,000 in all;
needs ``pip install ikpy``, which brings scipy). Both solve position targets for two
chains of stdlib/humanoid.vh — the left arm (l_shoulder, l_elbow, l_radiocarpal: 5
DOFs, to the site l_hand_tip) and the left leg (l_hip, l_knee, l_talocrural,
l_midtarsal: 6 DOFs, to l_forefoot_tip) — with the DOF limits as bounds:

* targets: forward kinematics of random poses inside the limits (so every target is
  reachable), the same for both solvers; both start from the rest pose;
* **ikpy** (``Chain.inverse_kinematics``, scipy's bounded optimiser, one target per
  call): the chain is built link by link from the lowered skeleton (a fixed link per
  rest offset, a revolute link per DOF about the DOF's axis, the site as the last
  fixed link), and checked first against vhdsl's forward kinematics;
* **vhdsl** (:class:`vhdsl.ir.ik.Solver`, damped least squares with the limits as an
  active set): all targets of a chain in one vectorised call; and again with
  ``restarts=4`` (failed targets solved again from 4 seeded random poses, the best
  kept: row ``+rst4``) — both solvers are local, and the rest pose is a poor start for
  a target behind the back.

Reported per chain and solver: success rate (residual < 1e-4 m, and < 1e-6 m),
median and 95th-percentile residual, wall time, and that every result is inside the
limits.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402

import vhdsl  # noqa: E402
from vhdsl.ir.ik import Solver, Task  # noqa: E402

CHAINS = {
    "arm": (("l_shoulder", "l_elbow", "l_radiocarpal"), "l_hand_tip"),
    "leg": (("l_hip", "l_knee", "l_talocrural", "l_midtarsal"), "l_forefoot_tip"),
}


def _rpy(matrix: np.ndarray) -> np.ndarray:
    """URDF roll-pitch-yaw of a rotation matrix (R = Rz(y) Ry(p) Rx(r))."""
    pitch = np.arcsin(-np.clip(matrix[2, 0], -1.0, 1.0))
    roll = np.arctan2(matrix[2, 1], matrix[2, 2])
    yaw = np.arctan2(matrix[1, 0], matrix[0, 0])
    return np.array([roll, pitch, yaw])


def ikpy_chain(skeleton, joints, site):
    """The ikpy chain from the root's frame (at rest) through ``joints`` to ``site``."""
    from ikpy.chain import Chain
    from ikpy.link import OriginLink, URDFLink

    links = [OriginLink()]
    dofs = []
    first = skeleton.joints[skeleton.joint_index(joints[0])]
    # the root (and anything above the first joint) stays at rest: one fixed link
    above = skeleton.forward(np.zeros(len(skeleton.dofs)))
    parent = first.parent
    base_position = above.positions[0, parent]
    base_rotation = above.rotations[0, parent]
    links.append(URDFLink("base", base_position, _rpy(base_rotation), joint_type="fixed"))
    for name in joints:
        joint = skeleton.joints[skeleton.joint_index(name)]
        links.append(URDFLink(name, np.array(joint.offset), _rpy(np.array(joint.rest_rotation)), joint_type="fixed"))
        for d in joint.dofs:
            lo, hi = skeleton.dof_limits[d]
            links.append(URDFLink(skeleton.dof_names[d], np.zeros(3), np.zeros(3), rotation=np.array(skeleton.dof_axis[d]), bounds=(lo, hi)))
            dofs.append(d)
    i = skeleton.site_names.index(site)
    links.append(URDFLink(site, np.array(skeleton.site_offsets[i]), np.zeros(3), joint_type="fixed"))
    mask = [link.joint_type == "revolute" for link in links]
    return Chain(links, active_links_mask=mask, name=joints[0]), dofs, mask


def run(targets: int, seed: int) -> int:
    model = vhdsl.load(ROOT / "examples" / "walk.vh")
    skeleton = model.skeleton("Humanoid")
    limits = skeleton.dof_limits
    rng = np.random.default_rng(seed)
    solver = Solver(skeleton)
    status = 0
    print(f"{targets} targets per chain, reachable (FK of random poses in the limits), start at rest")
    print(f"{'chain':5} {'solver':6} {'ok<1e-4m':>9} {'ok<1e-6m':>9} {'median m':>10} {'p95 m':>10} {'time s':>8} {'per target':>11} in-limits")
    for chain_name, (joints, site) in CHAINS.items():
        chain, dofs, mask = ikpy_chain(skeleton, joints, site)
        dofs = np.array(dofs)
        q_goal = np.zeros((targets, len(skeleton.dofs)))
        q_goal[:, dofs] = rng.uniform(limits[dofs, 0], limits[dofs, 1], (targets, len(dofs)))
        fk = skeleton.forward(q_goal)
        s = skeleton.site_names.index(site)
        goal = fk.site_positions[:, s]
        # the two kinematic models agree before anything is timed
        for k in range(5):
            angles = np.zeros(len(mask))
            angles[np.array(mask)] = q_goal[k, dofs]
            there = chain.forward_kinematics(angles)[:3, 3]
            assert np.allclose(there, goal[k], atol=1e-9), (chain_name, there, goal[k])

        allowed = np.zeros(len(skeleton.dofs), dtype=bool)
        allowed[dofs] = True
        start = time.perf_counter()
        result = solver.solve(np.zeros_like(q_goal), [Task(int(skeleton.site_joint[s]), skeleton.site_offsets[s], goal, np.ones(targets), allowed)])
        ours_time = time.perf_counter() - start
        ours = np.linalg.norm(skeleton.forward(result.q).site_positions[:, s] - goal, axis=1)
        ours_in = bool(((result.q >= limits[:, 0]) & (result.q <= limits[:, 1])).all())
        task = Task(int(skeleton.site_joint[s]), skeleton.site_offsets[s], goal, np.ones(targets), allowed)
        start = time.perf_counter()
        restarted = solver.solve(np.zeros_like(q_goal), [task], restarts=4)
        restart_time = time.perf_counter() - start
        again = np.linalg.norm(skeleton.forward(restarted.q).site_positions[:, s] - goal, axis=1)
        again_in = bool(((restarted.q >= limits[:, 0]) & (restarted.q <= limits[:, 1])).all())

        start = time.perf_counter()
        solved = np.zeros((targets, len(mask)))
        for k in range(targets):
            solved[k] = chain.inverse_kinematics(goal[k], initial_position=np.zeros(len(mask)))
        theirs_time = time.perf_counter() - start
        theirs = np.array([np.linalg.norm(chain.forward_kinematics(a)[:3, 3] - g) for a, g in zip(solved, goal)])
        active = solved[:, np.array(mask)]
        theirs_in = bool(((active >= limits[dofs, 0] - 1e-12) & (active <= limits[dofs, 1] + 1e-12)).all())

        rows = (("vhdsl", ours, ours_time, ours_in), ("+rst4", again, restart_time, again_in), ("ikpy", theirs, theirs_time, theirs_in))
        for label, residual, seconds, inside in rows:
            print(
                f"{chain_name:5} {label:6} {np.mean(residual < 1e-4):9.1%} {np.mean(residual < 1e-6):9.1%} "
                f"{np.median(residual):10.2e} {np.percentile(residual, 95):10.2e} {seconds:8.2f} {seconds / targets * 1e3:9.2f}ms {inside}"
            )
        if not (ours_in and again_in):
            status = 1
    return status


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--targets", type=int, default=500, help="targets per chain (default 500)")
    parser.add_argument("--seed", type=int, default=11)
    args = parser.parse_args()
    return run(args.targets, args.seed)


if __name__ == "__main__":
    sys.exit(main())
