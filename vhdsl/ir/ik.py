"""Inverse kinematics on the whole tree, vectorised over frames.

The task (the seed's Eq. 4, T_0^0 T_1^0 … T_n^{n−1} = T_n^0): points fixed on the
skeleton (a site, or a joint's origin) reach goal points, and optionally a joint's
frame reaches a goal orientation. Every frame is solved at once: the arrays below are
(N, ...) and the loops run over iterations, never over frames.

**Jacobian.** Column d of the Jacobian is the seed's Eq. 5 for q̇ = e_d: the velocity
propagation V^i = Ŝ^i_{i−1} V^{i−1} + n^i φ̇^i adds, for a rotation DOF with world axis
w_d = R a_d pivoting at o_d, ω = w_d and v = w_d × (p − o_d) to every point p below it;
for a translation DOF with world direction u_d, v = u_d. :func:`jacobian` assembles
those columns from one forward-kinematics pass (tests/ir/test_ik.py checks J q̇
against :meth:`~vhdsl.ir.kinematics.KinematicPlan.forward`'s velocities).

**Step.** Damped least squares (Levenberg–Marquardt): Δq = (JᵀWJ + λ²I)⁻¹ JᵀW e with
λ² = λ₀² + μ |e|², so that the step is a Gauss–Newton step near a solution (fast
convergence) and short far away or near a singularity. Only the DOFs the constraints
allow move (the others' columns are left out).

**Limits** are box constraints, handled by an active set, not by clamping alone: a DOF
whose step would cross a limit is put on the limit and the step is solved again for
the remaining DOFs with the rest of the error (up to :data:`ACTIVE_SET_PASSES` times),
so the other DOFs make up for the one that is stopped. The result never leaves the box.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vhdsl.ir import rotations as rot

POSITION_TOLERANCE = 1e-6  # m: a point is on its goal when this close
ORIENTATION_TOLERANCE = 1e-6  # rad
MAX_ITERATIONS = 100
STALL_ITERATIONS = 20  # a frame that improves by < 0.1 % for this long is given up
ACTIVE_SET_PASSES = 4
DAMPING = 1e-6  # λ₀²: keeps JᵀWJ invertible in a singular pose
ADAPTIVE_DAMPING = 1e-2  # μ: λ² grows with the squared error
CHUNK = 2048  # frames per block: (N, points, D, 3) Jacobians stay a few MB


@dataclass
class Task:
    """One row block of the IK problem, for every frame.

    ``joint`` the joint the point is fixed to, ``offset`` (3,) the point in that joint's
    frame; ``goal`` (N, 3) world goal (NaN rows: inactive at that frame); ``weight``
    (N,) ≥ 0 (0: inactive); ``anchor`` (joint, offset) when the goal is relative to
    another point (``goal`` is then the world offset from it); ``orientation`` (N, 3, 3)
    goal rotation of ``joint``'s frame or None; ``floor`` True for y ≥ goal_y only (the
    row acts where the point is below); ``allowed`` (D,) bool, the DOFs this task may
    move."""

    joint: int
    offset: np.ndarray
    goal: np.ndarray
    weight: np.ndarray
    allowed: np.ndarray
    anchor: tuple[int, np.ndarray] | None = None
    orientation: np.ndarray | None = None
    floor: bool = False


@dataclass
class Result:
    """``q`` (N, D) the solution (inside the limits); ``position_error`` (N, T) the
    distance of each task's point from its goal (0 where inactive; a floor's depth
    below it), ``orientation_error`` (N, T) rad; ``iterations`` used; ``initial_*``
    the same errors at the start (q0 put inside the limits)."""

    q: np.ndarray
    position_error: np.ndarray
    orientation_error: np.ndarray
    iterations: int
    initial_position_error: np.ndarray | None = None
    initial_orientation_error: np.ndarray | None = None


class Solver:
    """IK for one lowered skeleton (:class:`~vhdsl.ir.skeleton.SkeletonIR`)."""

    def __init__(self, skeleton):
        self.skeleton = skeleton
        self.n_dofs = len(skeleton.dofs)
        self.limits = np.array(skeleton.dof_limits, dtype=float)
        self.kind_rotation = np.array([k == "rotation" for k in skeleton.dof_kind])
        self.axes = np.array(skeleton.dof_axis, dtype=float)
        parents = skeleton.parents
        J = len(parents)
        # below[d, j]: DOF d moves joint j (d belongs to j or to one of its ancestors).
        dof_joint = np.array(skeleton.dof_joint)
        ancestor = np.eye(J, dtype=bool)
        for j in range(J):  # parents first: a joint's row extends its parent's
            if parents[j] >= 0:
                ancestor[j] |= ancestor[parents[j]]
        self.ancestor = ancestor  # ancestor[j, a]: a is j or above j
        self.below = ancestor[:, dof_joint].T  # (D, J)
        self.joint_dofs = [list(j.dofs) for j in skeleton.joints]

    # ------------------------------------------------------------------ Jacobian
    def dof_frames(self, fk, needed=None) -> tuple[np.ndarray, np.ndarray]:
        """World axis (N, D, 3) and pivot (N, D, 3) of every DOF (of the joints that
        have a DOF in ``needed``, when given), from the joints' final frames: the frame
        before DOF k is R_j (Π_{m ≥ k} X_m)ᵀ, and the origin before a rotation moves
        back by the translations after it."""
        R = fk.rotations  # (N, J, 3, 3)
        P = fk.positions
        n = R.shape[0]
        axes = np.zeros((n, self.n_dofs, 3))
        pivots = np.zeros((n, self.n_dofs, 3))
        q = self._q
        for j, dofs in enumerate(self.joint_dofs):
            if not dofs or (needed is not None and not needed[dofs].any()):
                continue
            frame = R[:, j]
            origin = P[:, j].copy()
            for d in reversed(dofs):  # undo the DOFs from the last one back
                a = self.axes[d]
                if self.kind_rotation[d]:
                    frame = frame @ rot.axis_angle_matrix(a, q[:, d]).swapaxes(-1, -2)
                    axes[:, d] = frame @ a
                    pivots[:, d] = origin
                else:
                    u = frame @ a
                    axes[:, d] = u
                    origin = origin - u * q[:, d, None]
                    pivots[:, d] = origin
        return axes, pivots

    def jacobian(self, q: np.ndarray, points, needed: np.ndarray | None = None) -> tuple:
        """For ``points`` [(joint, offset (3,))]: world positions (N, K, 3), position
        Jacobians (N, K, 3, D), angular Jacobians of their joints (N, K, 3, D) and the
        joints' rotations (N, K, 3, 3). With ``needed`` (D,) bool only those columns are
        computed (the others are 0)."""
        self._q = q
        fk = self.skeleton.forward(q)
        axes, pivots = self.dof_frames(fk, needed)
        joints = np.array([j for j, _ in points], dtype=np.int64)
        offsets = np.array([o for _, o in points], dtype=float).reshape(len(points), 3)
        R = fk.rotations[:, joints]  # (N, K, 3, 3)
        p = fk.positions[:, joints] + np.einsum("nkij,kj->nki", R, offsets)
        cols = np.arange(self.n_dofs) if needed is None else np.flatnonzero(needed)
        mask = self.below[cols][:, joints].T  # (K, C)
        rotation = self.kind_rotation[cols][None, None, :, None]
        arm = p[:, :, None, :] - pivots[:, None, cols, :]  # (N, K, C, 3)
        w = np.broadcast_to(axes[:, None, cols], arm.shape)
        linear = np.zeros((len(q), len(points), self.n_dofs, 3))
        angular = np.zeros_like(linear)
        linear[:, :, cols] = np.where(rotation, np.cross(w, arm), w) * mask[None, :, :, None]
        angular[:, :, cols] = np.where(rotation, w, 0.0) * mask[None, :, :, None]
        return p, linear.swapaxes(-1, -2), angular.swapaxes(-1, -2), R

    # ------------------------------------------------------------------ solve
    def solve(
        self,
        q0: np.ndarray,
        tasks: list[Task],
        free: np.ndarray | None = None,
        iterations: int = MAX_ITERATIONS,
        tolerance: float = POSITION_TOLERANCE,
        restarts: int = 0,
    ) -> Result:
        """Solve every frame of ``q0`` (N, D) for ``tasks`` (rows active per frame by
        their weights). ``free`` (N, D) bool: the DOFs that may move per frame (default:
        the union of the allowed DOFs of the tasks active at that frame).

        ``restarts`` > 0 solves the frames that failed again from that many random poses
        inside the limits (seeded: deterministic) and keeps the best: for one-off
        targets only, never for motion editing, where the solution must stay near the
        pose it started from."""
        result = self._chunked(q0, tasks, free, iterations, tolerance)
        rng = np.random.default_rng(0)
        for _ in range(restarts):
            failed = ~self._converged(result.position_error, result.orientation_error, tolerance)
            if not failed.any():
                break
            rows = np.flatnonzero(failed)
            mask = free[rows] if free is not None else None
            start = result.q[rows].copy()
            moving = np.zeros(self.n_dofs, dtype=bool)
            for task in tasks:
                moving |= task.allowed
            lo, hi = self.limits[moving, 0], self.limits[moving, 1]
            start[:, moving] = rng.uniform(np.maximum(lo, -np.pi), np.minimum(hi, np.pi), (len(rows), moving.sum()))
            again = self._solve(start, [_slice(task, rows) for task in tasks], mask, iterations, tolerance)
            better = (again.position_error.sum(axis=1) + again.orientation_error.sum(axis=1)) < (
                result.position_error[rows].sum(axis=1) + result.orientation_error[rows].sum(axis=1)
            )
            keep = rows[better]
            result.q[keep] = again.q[better]
            result.position_error[keep] = again.position_error[better]
            result.orientation_error[keep] = again.orientation_error[better]
        return result

    def _chunked(self, q0, tasks, free, iterations, tolerance) -> Result:
        """:meth:`_solve` over blocks of :data:`CHUNK` frames, so that the Jacobians
        of a long motion stay bounded in memory (a loop over blocks, not frames)."""
        n = len(q0)
        if n <= CHUNK:
            return self._solve(q0, tasks, free, iterations, tolerance)
        parts = []
        for start in range(0, n, CHUNK):
            rows = np.arange(start, min(n, start + CHUNK))
            parts.append(self._solve(q0[rows], [_slice(t, rows) for t in tasks], None if free is None else free[rows], iterations, tolerance))
        return Result(
            np.concatenate([p.q for p in parts]),
            np.concatenate([p.position_error for p in parts]),
            np.concatenate([p.orientation_error for p in parts]),
            max(p.iterations for p in parts),
            np.concatenate([p.initial_position_error for p in parts]),
            np.concatenate([p.initial_orientation_error for p in parts]),
        )

    def _solve(self, q0, tasks, free, iterations, tolerance) -> Result:
        q = np.clip(np.array(q0, dtype=float), self.limits[:, 0], self.limits[:, 1])
        n, D = q.shape
        if free is None:
            free = np.zeros((n, D), dtype=bool)
            for task in tasks:
                free |= (task.weight > 0)[:, None] & task.allowed[None, :]
        points = []
        for task in tasks:
            points.append((task.joint, task.offset))
            if task.anchor is not None:
                points.append(task.anchor)
        # Frames leave the loop when they converge or stop improving (unreachable).
        todo = np.arange(n)
        best = np.full(n, np.inf)
        stalled = np.zeros(n, dtype=np.int64)
        used = 0
        for used in range(1, iterations + 1):
            sub = [_slice(task, todo) for task in tasks]
            error, jac, weights, pos_err, ori_err = self._residual(q[todo], sub, points)
            if used == 1:
                initial = (pos_err.copy(), ori_err.copy())
            total = pos_err.sum(axis=1) + ori_err.sum(axis=1)
            improved = total < best[todo] * (1.0 - 1e-3)
            stalled[todo] = np.where(improved, 0, stalled[todo] + 1)
            best[todo] = np.minimum(best[todo], total)
            keep = ~self._converged(pos_err, ori_err, tolerance) & (stalled[todo] < STALL_ITERATIONS)
            if not keep.any():
                break
            todo, error, jac, weights = todo[keep], error[keep], jac[keep], weights[keep]
            q[todo] = self._step(q[todo], error, jac, weights, free[todo])
        error, jac, weights, pos_err, ori_err = self._residual(q, tasks, points)
        if iterations < 1:
            initial = (pos_err, ori_err)
        return Result(q, pos_err, ori_err, used, *initial)

    @staticmethod
    def _converged(pos_err, ori_err, tolerance: float = POSITION_TOLERANCE) -> np.ndarray:
        return (pos_err <= tolerance).all(axis=1) & (ori_err <= tolerance * ORIENTATION_TOLERANCE / POSITION_TOLERANCE).all(axis=1)

    def _residual(self, q, tasks, points):
        """The stacked error e (N, M), Jacobian (N, M, D), row weights (N, M), and each
        task's position / orientation error (N, T)."""
        needed = np.zeros(self.n_dofs, dtype=bool)
        for task in tasks:
            needed |= task.allowed
        p, lin, ang, R = self.jacobian(q, points, needed)
        rows_e, rows_j, rows_w = [], [], []
        n = q.shape[0]
        pos_err = np.zeros((n, len(tasks)))
        ori_err = np.zeros((n, len(tasks)))
        k = 0
        for t, task in enumerate(tasks):
            here, jac = p[:, k], lin[:, k]
            k += 1
            goal = np.nan_to_num(task.goal)
            if task.anchor is not None:
                goal = goal + p[:, k]
                jac = jac - lin[:, k]
                k += 1
            e = goal - here
            weight = task.weight.copy()
            if task.floor:
                # y ≥ goal_y: only the vertical row, and only where the point is below.
                below = e[:, 1] > 0.0
                e = np.where(below[:, None], e * np.array([0.0, 1.0, 0.0]), 0.0)
                weight = np.where(below, weight, 0.0)
            active = weight > 0
            pos_err[:, t] = np.where(active, np.linalg.norm(e, axis=1), 0.0)
            rows_e.append(e)
            rows_j.append(jac)
            rows_w.append(np.repeat(weight[:, None], 3, axis=1))
            if task.orientation is not None:
                # Rotation error as a world rotation vector: log(R_goal R_now^T).
                delta = task.orientation @ R[:, k - 1 - (task.anchor is not None)].swapaxes(-1, -2)
                v = rotation_vector(delta)
                ori_err[:, t] = np.where(active, np.linalg.norm(v, axis=1), 0.0)
                rows_e.append(v)
                rows_j.append(ang[:, k - 1 - (task.anchor is not None)])
                rows_w.append(np.repeat(weight[:, None], 3, axis=1))
        error = np.concatenate(rows_e, axis=1)
        jac = np.concatenate(rows_j, axis=1)
        weights = np.concatenate(rows_w, axis=1)
        return error, jac, weights, pos_err, ori_err

    def _step(self, q, error, jac, weights, active):
        """One damped least-squares step with the limits as an active set, solved in
        the columns of the DOFs that move at some frame (usually a few chains)."""
        cols = np.flatnonzero(active.any(axis=0))
        if len(cols) == 0:
            return q
        lo, hi = self.limits[cols, 0], self.limits[cols, 1]
        qc = q[:, cols]
        jc = jac[:, :, cols]
        free = active[:, cols].copy()
        k = len(cols)
        eye = np.eye(k)
        damping = DAMPING + ADAPTIVE_DAMPING * np.einsum("nm,nm->n", error * weights, error)
        fixed = np.zeros_like(qc)
        dq = fixed
        for _ in range(ACTIVE_SET_PASSES):
            J = jc * free[:, None, :]
            residual = error - (jc @ fixed[..., None])[..., 0]
            JW = J * weights[:, :, None]
            normal = JW.swapaxes(1, 2) @ J + damping[:, None, None] * eye + (~free)[:, :, None] * eye
            rhs = (JW.swapaxes(1, 2) @ residual[..., None])[..., 0]
            step = np.linalg.solve(normal, rhs[..., None])[..., 0] * free
            dq = fixed + step
            target = qc + dq
            crossed = free & ((target < lo - 1e-12) | (target > hi + 1e-12))
            if not crossed.any():
                break
            # Stop the crossing DOFs on their limits and solve again for the others.
            fixed = np.where(crossed, np.clip(target, lo, hi) - qc, fixed)
            free &= ~crossed
        out = q.copy()
        out[:, cols] = np.clip(qc + dq, lo, hi)
        return out


def _slice(task: Task, rows: np.ndarray) -> Task:
    return Task(
        task.joint,
        task.offset,
        task.goal[rows],
        task.weight[rows],
        task.allowed,
        task.anchor,
        None if task.orientation is None else task.orientation[rows],
        task.floor,
    )


def rotation_vector(matrix: np.ndarray) -> np.ndarray:
    """log of rotation matrices (…, 3, 3) as rotation vectors (…, 3), angle·axis."""
    q = rot.matrix_to_quaternion(matrix)
    q = np.where(q[..., :1] < 0, -q, q)  # the shorter arc
    w = np.clip(q[..., 0], -1.0, 1.0)
    v = q[..., 1:]
    s = np.linalg.norm(v, axis=-1)
    angle = 2.0 * np.arctan2(s, w)
    scale = np.where(s > 1e-12, angle / np.where(s > 1e-12, s, 1.0), 2.0)
    return v * scale[..., None]


__all__ = ["Solver", "Task", "Result", "rotation_vector", "POSITION_TOLERANCE"]
