"""Constrained motions: the hierarchical displacement map of Lee & Shin (1999).

The seed's §3: a motion m(t) is edited into m_g(t) = m(t) ⊕ ω(t) that meets the
constraints C, where the displacement ω is a multi-level cubic B-spline, refined level
by level until C holds. Here:

1. The motion is evaluated on a grid of frames at ``rate`` Hz (default
   :data:`DEFAULT_RATE`); a constraint acts at the grid frames that cover its time or
   interval (widened outwards to whole frames, so it also holds between them).
2. Level l has uniform knots spaced h_l = duration / (4 · 2^l) (periodic for a loop).
   At every frame that carries a constraint, or where the current motion leaves a DOF's
   limits, the IK solver (:mod:`vhdsl.ir.ik`: damped least squares on the whole tree,
   limits as box constraints, started from the current pose — the previous level's
   result, so each level is warm-started) finds the pose that meets the constraints;
   the difference from the current pose is fitted by the level's B-spline (penalised
   least squares, each DOF only at the frames of the constraints that may move it: see
   :func:`fit_level`) and added to ω. Knots are never finer than the grid.
3. Refinement stops when every constraint holds within :data:`SOLVE_TOLERANCE` at every
   frame and no DOF leaves its limits, at the latest at the level whose knot spacing
   reaches the frame spacing (plus :data:`EXTRA_PASSES` passes at that level).

⊖ / ⊕ (:class:`Tangent`): the displacement of a joint's orientation lives in the log of
the quaternion, the paper's ⊖/⊕ on S³. A joint with three orthogonal rotation DOFs (a
ball joint: shoulder, hip, vertebra) is displaced as one orientation: R_new ⊖ R_old =
log(R_oldᵀ R_new), a rotation vector in the joint's frame, whose components along the
joint's three axes are the displacement's coordinates for its DOFs, and R ⊕ v =
R · exp(v), decomposed back into the DOFs (on the branch that continues them). A joint
with one rotation DOF turns about one fixed axis, so its unit quaternion is
(cos q/2, sin q/2 · a) and the log of the relative rotation is (q_new − q_old)/2 · a:
its displacement in the quaternion log is the angle difference, and ⊕ adds it back
(so do joints of two rotation DOFs, whose orientations are not closed under the
exponential). Translations are displaced directly. ω is a cubic B-spline and exp and
the decomposition are smooth away from gimbal lock, so m ⊕ ω is C² wherever m is.

The result is a :class:`DisplacedMotionIR`, a :class:`~vhdsl.ir.motion.MotionIR` that
samples as m(t) ⊕ ω(t) (within the limits: a value is never outside them) and exposes
the grid as one track, so every back end and command takes it like any other motion.
Constraints that cannot be met become diagnostics (VH435 unreachable, VH436 conflict):
never a silent partial result.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from vhdsl.diagnostics import Label, diagnostic
from vhdsl.ir import rotations as rot
from vhdsl.ir import sampling
from vhdsl.ir.ik import Solver, Task
from vhdsl.ir.motion import MotionIR, Track

DEFAULT_RATE = 120.0  # Hz: the grid the constraints are solved on
SOLVE_TOLERANCE = 1e-5  # m (rad for orientations) at the grid frames
REPORT_TOLERANCE = 1e-4  # m: a constraint missed by more than this is an error
COARSE_INTERVALS = 4  # knot intervals of the first level
EXTRA_PASSES = 6  # more passes at the finest level before giving up
LIMIT_SLACK = 1e-9  # rad or m


# ---------------------------------------------------------------------------- B-splines


def _basis(t: np.ndarray, h: float, count: int, periodic: bool):
    """Uniform cubic B-spline basis at ``t``: (indices (N, 4), weights (N, 4)) into
    ``count`` control points; interval i uses control points i .. i+3 (mod count when
    periodic)."""
    x = np.asarray(t, dtype=float) / h
    intervals = count if periodic else count - 3
    i = np.floor(x).astype(np.int64)
    if periodic:
        u = x - i
        i = np.mod(i, intervals)
    else:
        i = np.clip(i, 0, intervals - 1)
        u = x - i
    u2, u3 = u * u, u * u * u
    weights = np.stack([(1 - u) ** 3, 3 * u3 - 6 * u2 + 4, -3 * u3 + 3 * u2 + 3 * u + 1, u3], axis=1) / 6.0
    index = i[:, None] + np.arange(4)[None, :]
    if periodic:
        index = np.mod(index, count)
    return index, weights


@dataclass(frozen=True)
class Level:
    """One level of the displacement: knot spacing ``h`` s and ``control`` (C, D)."""

    h: float
    control: np.ndarray
    periodic: bool

    def __call__(self, t: np.ndarray) -> np.ndarray:
        index, weights = _basis(t, self.h, len(self.control), self.periodic)
        return np.einsum("nk,nkd->nd", weights, self.control[index])


SMOOTHING = 1e-3  # α: weight of the control points' second differences against the data
MARGIN = 2  # knots beyond the data over which a level returns to 0
DENSE_PERIODIC = 2048  # a cyclic system up to this many control points is solved densely


def fit_level(t: np.ndarray, values: np.ndarray, h: float, duration: float, periodic: bool, mask: np.ndarray | None = None) -> Level:
    """:func:`_fit` for each group of DOFs that have data at the same frames: ``mask``
    (F, D) bool says where a DOF's value is data (a constraint that may move it acts
    there, or it is outside its limits); elsewhere it is free. Without this, a DOF
    that one constraint moves would be asked to stay at 0 at the frames of another
    constraint that does not move it (the arm during a floor contact, outside its
    reach), and its displacement would be a step at the edges of its own interval."""
    if mask is None:
        return _fit(t, values, h, duration, periodic)
    columns, group = np.unique(np.packbits(mask, axis=0), axis=1, return_inverse=True)
    group = np.asarray(group).ravel()
    control = None
    for g in range(columns.shape[1]):
        dofs = np.flatnonzero(group == g)
        rows = mask[:, dofs[0]]
        if not rows.any():
            continue
        level = _fit(t[rows], values[np.ix_(rows, dofs)], h, duration, periodic)
        if control is None:
            control = np.zeros((len(level.control), values.shape[1]))
        control[:, dofs] = level.control
    if control is None:
        return _fit(t[:0], values[:0], h, duration, periodic)
    return Level(h, control, periodic)


def _fit(t: np.ndarray, values: np.ndarray, h: float, duration: float, periodic: bool) -> Level:
    """The cubic B-spline with knot spacing ``h`` that fits ``values`` (F, D) at times
    ``t`` (F,) by penalised least squares:

        min_c  Σ_f |Σ_k B_k(t_f) c_k − r_f|²  +  α ρ Σ_k |c_k − 2 c_{k+1} + c_{k+2}|²

    The penalty is the discrete ∫|ω''|² of the level (for a uniform cubic B-spline ω''
    at the knots is Δ²c / h²), ρ the data rows per control point (so α does not
    depend on the rate), α = :data:`SMOOTHING`. Control points farther than
    :data:`MARGIN` knots from every datum are held at 0, so a level adds nothing far
    from the frames that ask for it and returns to 0 smoothly beside them. Lee & Shin
    fit each level by the multilevel B-spline approximation (a weighted average, no
    system); least squares leaves far less for the finer levels at the edges of a
    constraint's interval, and the finest levels are what would otherwise turn those
    edges into corners. The normal matrix is banded (bandwidth 3): O(F) per level."""
    intervals = max(1, int(round(duration / h)))
    count = intervals if periodic else intervals + 3
    index, weights = _basis(t, h, count, periodic)
    bands = np.zeros((4, count))  # bands[k, i] = A[i + k, i] (mod count when periodic)
    rhs = np.zeros((count, values.shape[1]))
    for a in range(4):
        np.add.at(rhs, index[:, a], weights[:, a, None] * values)
        for b in range(a, 4):
            np.add.at(bands[b - a], index[:, a], weights[:, a] * weights[:, b])
    touched = np.zeros(count, dtype=bool)
    touched[index.ravel()] = True
    near = touched.copy()
    for s in range(1, MARGIN + 1):
        if periodic:
            near |= np.roll(touched, s) | np.roll(touched, -s)
        else:
            near[s:] |= touched[:-s]
            near[:-s] |= touched[s:]
    rho = max(1.0, len(t) / max(1, int(touched.sum())))
    # The penalty's (1, −2, 1) rows, summed into the bands: diagonal 1, 4, …, 4, 1 etc.
    rows = count if periodic else count - 2
    penalty = np.zeros((3, count))
    start = np.arange(rows)
    v = np.array([1.0, -2.0, 1.0])
    for a in range(3):
        for b in range(a, 3):
            np.add.at(penalty[b - a], np.mod(start + a, count), v[a] * v[b])
    bands[:3] += SMOOTHING * rho * penalty
    bands[0] += np.where(near, 1e-12 * rho, 1e6 * rho)  # far from the data: 0
    if periodic and count > DENSE_PERIODIC:
        return _average_fit(t, values, h, count, index, weights)
    if periodic:
        control = _solve_cyclic(bands, rhs)
    else:
        control = _solve_banded(bands, rhs)
    control[~near] = 0.0
    return Level(h, control, periodic)


def _solve_banded(bands: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """Solve A x = rhs for a symmetric positive-definite A given by its lower
    ``bands`` (p+1, n), bands[k, i] = A[i + k, i]: banded Cholesky, O(n p²), the
    columns of ``rhs`` (n, D) at once. (numpy has no banded solver; the loop runs over
    control points, a few scalar operations each.)"""
    p1, n = bands.shape
    p = p1 - 1
    A = bands.tolist()
    L = [[0.0] * n for _ in range(p1)]  # L[k][i] = L[i + k, i]
    for i in range(n):
        s = A[0][i]
        for k in range(1, min(p, i) + 1):
            s -= L[k][i - k] ** 2
        d = s ** 0.5
        L[0][i] = d
        for k in range(1, min(p, n - 1 - i) + 1):
            s = A[k][i]
            for j in range(1, p - k + 1):
                if i - j < 0:
                    break
                s -= L[k + j][i - j] * L[j][i - j]
            L[k][i] = s / d
    Lb = np.array(L)
    y = np.array(rhs, dtype=float)
    for i in range(n):  # forward: L y = rhs
        for k in range(1, min(p, i) + 1):
            y[i] -= Lb[k, i - k] * y[i - k]
        y[i] /= Lb[0, i]
    for i in range(n - 1, -1, -1):  # back: Lᵀ x = y
        for k in range(1, min(p, n - 1 - i) + 1):
            y[i] -= Lb[k, i] * y[i + k]
        y[i] /= Lb[0, i]
    return y


def _solve_cyclic(bands: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """The same for a cyclic band (a loop's periodic spline), solved densely (at most
    :data:`DENSE_PERIODIC` control points: a cycle is short)."""
    p1, n = bands.shape
    full = np.zeros((n, n))
    i = np.arange(n)
    for k in range(p1):
        full[np.mod(i + k, n), i] += bands[k]
        if k:
            full[i, np.mod(i + k, n)] += bands[k]
    return np.linalg.solve(full, rhs)


def _average_fit(t, values, h, count, index, weights) -> Level:
    """The multilevel B-spline approximation of Lee, Wolberg & Shin (1997), Lee &
    Shin's own fit: each datum asks each of its four control points for
    φ = w r / Σ w², a control point takes the w²-weighted mean of what it is asked.
    Used for a cycle longer than :data:`DENSE_PERIODIC` control points."""
    w2 = weights * weights
    share = weights / w2.sum(axis=1, keepdims=True)
    numerator = np.zeros((count, values.shape[1]))
    denominator = np.zeros(count)
    np.add.at(numerator, index.ravel(), (w2 * share)[..., None].reshape(-1, 1) * np.repeat(values, 4, axis=0))
    np.add.at(denominator, index.ravel(), w2.ravel())
    control = np.divide(numerator, denominator[:, None], out=np.zeros_like(numerator), where=denominator[:, None] > 0)
    return Level(h, control, True)


@dataclass(frozen=True)
class Displacement:
    """ω(t): the sum of its levels, (N, D) at times already folded into the motion."""

    levels: tuple[Level, ...]
    n_dofs: int

    def __call__(self, t: np.ndarray) -> np.ndarray:
        out = np.zeros((len(t), self.n_dofs))
        for level in self.levels:
            out += level(t)
        return out


# ---------------------------------------------------------------------------- ⊖ and ⊕


def _log(matrices: np.ndarray) -> np.ndarray:
    """Rotation vectors (…, 3) of rotation matrices (…, 3, 3): the log of the unit
    quaternion times two, taken on the hemisphere w ≥ 0 (angles in [0, π])."""
    q = rot.matrix_to_quaternion(matrices)
    q = np.where(q[..., :1] < 0.0, -q, q)
    s = np.linalg.norm(q[..., 1:], axis=-1, keepdims=True)
    angle = 2.0 * np.arctan2(s, q[..., :1])
    # angle / s → 2 as s → 0 (the series of 2·atan(s)/s), so small rotations stay exact
    scale = np.where(s > 1e-12, angle / np.where(s > 1e-12, s, 1.0), 2.0)
    return scale * q[..., 1:]


def _exp(vectors: np.ndarray) -> np.ndarray:
    """Rotation matrices (…, 3, 3) of rotation vectors (…, 3)."""
    angle = np.linalg.norm(vectors, axis=-1, keepdims=True)
    half = 0.5 * angle
    # sin(θ/2)/θ → 1/2 as θ → 0
    scale = np.where(angle > 1e-12, np.sin(half) / np.where(angle > 1e-12, angle, 1.0), 0.5)
    q = np.concatenate([np.cos(half), scale * vectors], axis=-1)
    return rot.quaternion_to_matrix(q)


class Tangent:
    """⊖ and ⊕ of one skeleton's poses (see the module docstring): ``minus(q, q_ref)``
    is the displacement ω (N, D) with ``plus(q_ref, ω)`` = q; ``plus`` clips nothing.
    ``balls`` are the joints displaced as one orientation: (DOF indices (3,), axes
    (3, 3)), every other DOF is displaced by its value."""

    def __init__(self, skeleton):
        self.balls = []
        for joint in skeleton.joints:
            dofs = [d for d in joint.dofs if skeleton.dof_kind[d] == "rotation"]
            if len(dofs) != 3:
                continue
            axes = np.array(skeleton.dof_axis[dofs], dtype=float)
            if np.allclose(axes @ axes.T, np.eye(3), atol=1e-12):
                self.balls.append((np.array(dofs), axes))

    def minus(self, q: np.ndarray, reference: np.ndarray) -> np.ndarray:
        out = q - reference
        for dofs, axes in self.balls:  # a loop over ball joints, not frames
            relative = np.swapaxes(rot.dof_rotation(axes, reference[:, dofs]), -1, -2) @ rot.dof_rotation(axes, q[:, dofs])
            out[:, dofs] = _log(relative) @ axes.T  # the rotation vector's coordinates on the joint's axes
        return out

    def plus(self, reference: np.ndarray, omega: np.ndarray) -> np.ndarray:
        out = reference + omega
        for dofs, axes in self.balls:
            w = omega[:, dofs]
            rows = np.flatnonzero(np.any(w != 0.0, axis=1))  # elsewhere the sum is exact
            if not len(rows):
                continue
            turned = rot.dof_rotation(axes, reference[rows][:, dofs]) @ _exp(w[rows] @ axes)
            # The branch nearest the per-angle sum continues the DOFs' own path.
            out[np.ix_(rows, dofs)] = rot.euler_from_matrix(turned, axes, None, out[rows][:, dofs])
        return out


# ---------------------------------------------------------------------------- the motion


@dataclass(frozen=True, eq=False)
class DisplacedMotionIR(MotionIR):
    """``base`` ⊕ ``displacement``, clipped into the limits (see the module docstring).
    ``rate`` is the solving grid's rate; ``constraints`` the checked constraints; the
    single track holds the grid frames (what the back ends key on)."""

    base: MotionIR | None = None
    displacement: Displacement | None = None
    constraints: tuple = field(default=())

    problem: object = None

    def values_at(self, t: np.ndarray) -> np.ndarray:
        t = np.asarray(t, dtype=float).ravel()
        folded = sampling.motion_time(t, self.duration, self.loop)
        tangent = self.problem.tangent if self.problem is not None else Tangent(self.skeleton)
        values = tangent.plus(self.base.values_at(t), self.displacement(folded))
        limits = self.skeleton.dof_limits
        values = np.clip(values, limits[:, 0], limits[:, 1])
        if self.problem is not None and len(t):
            values = self.problem.finish(folded, values)
        return values

    # key_times(): a grid at ``rate`` including the duration (MotionIR's frame-table rule),
    # so a loop's frames span the whole cycle for the back ends that play frames.


# ---------------------------------------------------------------------------- solving


class _Problem:
    """The constraints of one motion as IK tasks on its grid."""

    def __init__(self, base: MotionIR, constraints, rate: float):
        self.base = base
        self.skeleton = sk = base.skeleton
        self.constraints = list(constraints)
        self.duration = base.duration
        self.loop = base.loop
        count = max(1, int(round(self.duration * rate)))
        self.rate = count / self.duration if self.duration > 0 else rate
        self.times = np.arange(count + (0 if self.loop else 1)) / self.rate
        self.solver = Solver(sk)
        self.tangent = Tangent(sk)
        self.tasks = [self._task(c) for c in self.constraints]
        self._chain_plants()

    def _chain_plants(self) -> None:
        """A plant that starts where another constraint already acts (the toe planted
        as the planted ankle's interval ends) stays where the edited motion puts it
        then, not where the source did: the source's foot may have slid, and the two
        goals would disagree at the frame they share (a jump in the solution there).
        Its goal is the point after solving the constraints acting at its first frame
        (one frame, from the source's pose); plants are taken in time order, so a
        chain of hand-offs follows the edited foot."""
        order = sorted(range(len(self.tasks)), key=lambda i: self.constraints[i].start)
        for i in order:
            c, task = self.constraints[i], self.tasks[i]
            if c.kind != "plant":
                continue
            frame = int(np.flatnonzero(self.frames(c.start, c.start))[0])
            others = [t for j, t in enumerate(self.tasks) if j != i and t.weight[frame] > 0]
            if not others:
                continue
            q = self.base.values_at(self.times[frame : frame + 1])
            q = self.solver.solve(q, [_rows(t, np.array([frame])) for t in others], tolerance=1e-9).q
            fk = self.skeleton.forward(q)
            task.goal[:] = fk.positions[0, task.joint] + fk.rotations[0, task.joint] @ task.offset

    def _point(self, name: str, kind: str) -> tuple[int, np.ndarray]:
        return self.skeleton.point(name, kind)

    def _allowed(self, c) -> np.ndarray:
        """The DOFs constraint ``c`` may move (see Constraint.moving)."""
        sk = self.skeleton
        ancestor = self.solver.ancestor
        allowed = np.zeros(len(sk.dofs), dtype=bool)
        joint, _ = self._point(c.target, c.target_kind)
        everything = range(len(sk.joints))
        if c.moving == "chains":
            joints = set()
            for upper, lower in c.chains:
                top, bottom = sk.joint_index(upper), sk.joint_index(lower)
                joints.update(j for j in everything if ancestor[bottom, j] and ancestor[j, top])
        else:
            joints = {j for j in everything if ancestor[joint, j]}
            if c.anchor is not None:
                anchor, _ = self._point(c.anchor, c.anchor_kind)
                joints.update(j for j in everything if ancestor[anchor, j])
        for j in joints:
            for d in sk.joints[j].dofs:
                if sk.joints[j].parent < 0 and sk.dof_kind[d] == "translation" and not (c.moving == "body" and c.root_translation):
                    continue
                allowed[d] = True
        if c.root_translation:
            for d in sk.joints[0].dofs:
                if sk.dof_kind[d] == "translation":
                    allowed[d] = True
        return allowed

    def frames(self, start: float, end: float) -> np.ndarray:
        """Grid frames covering [start, end], widened outwards to whole frames."""
        lo = np.floor(start * self.rate + 1e-9) / self.rate
        hi = np.ceil(end * self.rate - 1e-9) / self.rate
        active = (self.times >= lo - 1e-9) & (self.times <= hi + 1e-9)
        if self.loop and hi >= self.duration - 1e-9:
            active |= self.times <= (hi - self.duration) + 1e-9
        return active

    def _task(self, c) -> Task:
        n = len(self.times)
        joint, offset = self._point(c.target, c.target_kind)
        active = self.frames(c.start, c.end)
        weight = np.where(active, c.weight, 0.0)
        anchor = None
        if c.kind == "plant":
            q = self.base.values_at(np.array([c.start]))
            fk = self.skeleton.forward(q)
            goal = fk.positions[0, joint] + fk.rotations[0, joint] @ offset
        elif c.kind == "floor":
            goal = np.zeros(3)
        else:
            goal = np.array(c.point, dtype=float)
            if c.anchor is not None:
                anchor = self._point(c.anchor, c.anchor_kind)
        orientation = None
        if c.orientation is not None:
            orientation = np.broadcast_to(np.asarray(c.orientation, dtype=float), (n, 3, 3))
        return Task(joint, offset, np.broadcast_to(goal, (n, 3)).copy(), weight, self._allowed(c), anchor, orientation, c.kind == "floor")

    def tasks_at(self, t: np.ndarray) -> list[Task]:
        """The tasks at any (folded) times ``t``: a constraint acts where the grid
        frames that carry it do (its interval widened to whole frames)."""
        index = np.clip(np.round(t * self.rate).astype(np.int64), 0, len(self.times) - 1)
        if self.loop:
            index = np.mod(np.round(t * self.rate).astype(np.int64), len(self.times))
        out = []
        for task in self.tasks:
            lo_hi = task.weight > 0
            # Inside the widened interval: both neighbouring grid frames carry it.
            below = np.clip(np.floor(t * self.rate + 1e-9).astype(np.int64), 0, len(self.times) - 1)
            above = np.clip(np.ceil(t * self.rate - 1e-9).astype(np.int64), 0, len(self.times) - 1)
            if self.loop:
                below, above = np.mod(below, len(self.times)), np.mod(above, len(self.times))
            active = lo_hi[below] & lo_hi[above]
            weight = np.where(active, task.weight[index], 0.0)
            orientation = None if task.orientation is None else task.orientation[index]
            out.append(Task(task.joint, task.offset, task.goal[index], weight, task.allowed, task.anchor, orientation, task.floor))
        return out

    def finish(self, t: np.ndarray, q: np.ndarray) -> np.ndarray:
        """The last step at the sampled times: a few Gauss–Newton steps from m ⊕ ω
        (already within SOLVE_TOLERANCE at the grid frames) where a constraint acts.
        Between grid frames this removes what a C² displacement cannot follow where the
        original motion itself is not smooth (slerp or linear keys); it converges to
        1e-12 m, so that finite differences of the result stay smooth."""
        tasks = self.tasks_at(t)
        rows = np.zeros(len(t), dtype=bool)
        for task in tasks:
            rows |= task.weight > 0
        if not rows.any():
            return q
        rows = np.flatnonzero(rows)
        result = self.solver.solve(q[rows], [_rows(task, rows) for task in tasks], iterations=8, tolerance=1e-12)
        out = q.copy()
        out[rows] = result.q
        return out

    def errors(self, q: np.ndarray, rows: np.ndarray | None = None):
        """(position error (F, T), orientation error (F, T)) of the tasks at ``q``."""
        tasks = self.tasks if rows is None else [_rows(t, rows) for t in self.tasks]
        result = self.solver.solve(q, tasks, iterations=0)
        return result.position_error, result.orientation_error


def _rows(task: Task, rows) -> Task:
    from vhdsl.ir.ik import _slice

    return _slice(task, rows)


def solve(base: MotionIR, constraints, name: str, span, rate: float | None = None):
    """Edit ``base`` to meet ``constraints`` (checked :class:`~vhdsl.semantic.model.
    Constraint` objects). Returns (DisplacedMotionIR, diagnostics); with an error in
    the diagnostics the motion must not be used."""
    problem = _Problem(base, constraints, float(rate or DEFAULT_RATE))
    sk = problem.skeleton
    lo, hi = sk.dof_limits[:, 0], sk.dof_limits[:, 1]
    times = problem.times
    q_base = base.values_at(times)
    D = len(sk.dofs)
    levels: list[Level] = []
    displacement = Displacement((), D)
    constrained = np.zeros(len(times), dtype=bool)
    data = np.zeros((len(times), D), dtype=bool)  # where a DOF's displacement is data
    for task in problem.tasks:
        constrained |= task.weight > 0
        data |= (task.weight > 0)[:, None] & task.allowed[None, :]
    duration = problem.duration
    finest = 1.0 / problem.rate
    h = duration / COARSE_INTERVALS
    extra = 0
    while True:
        omega = displacement(times)
        q_now = problem.tangent.plus(q_base, omega)
        outside_dofs = (q_now < lo[None] - LIMIT_SLACK) | (q_now > hi[None] + LIMIT_SLACK)
        outside = outside_dofs.any(axis=1)
        rows = np.flatnonzero(constrained | outside)
        if len(rows) == 0:
            break
        # Warm start: every level starts from the motion as the levels so far left it.
        result = problem.solver.solve(q_now[rows], [_rows(t, rows) for t in problem.tasks])
        before_pos, before_ori = result.initial_position_error, result.initial_orientation_error
        ok = (before_pos.max(initial=0.0) <= SOLVE_TOLERANCE) and (before_ori.max(initial=0.0) <= SOLVE_TOLERANCE) and not outside.any()
        if ok:
            break
        if h < finest * 0.999:
            extra += 1
            if extra > EXTRA_PASSES:
                break
        # What is left, in ω's coordinates: the IK pose ⊖ the source, less ω so far.
        residual = problem.tangent.minus(result.q, q_base[rows]) - omega[rows]
        level = fit_level(times[rows], residual, max(h, finest), duration, problem.loop, data[rows] | outside_dofs[rows])
        levels.append(level)
        displacement = Displacement(tuple(levels), D)
        h /= 2.0
    q_final = np.clip(problem.tangent.plus(q_base, displacement(times)), lo, hi)
    diagnostics = _diagnose(problem, q_final, name, span)
    # The track lists the DOFs that move: the source's and those the displacement moves.
    moved = np.zeros(D, dtype=bool)
    for track in tuple(base.tracks) + tuple(base.slerp_joints):
        moved[np.asarray(track.dofs)] = True
    for level in levels:
        moved |= np.abs(level.control).max(axis=0) > 1e-12
    for task in problem.tasks:  # the final step may move what its tasks allow
        moved |= task.allowed
    track_dofs = np.flatnonzero(moved)
    motion = DisplacedMotionIR(
        name,
        sk,
        base.duration,
        base.loop,
        "bspline",
        span,
        (Track(track_dofs, times, q_final[:, track_dofs], None, (span,) * len(times)),),
        (),
        None,
        problem.rate,
        None,
        None,
        base=base,
        displacement=displacement,
        constraints=tuple(constraints),
        problem=problem,
    )
    return motion, diagnostics


def _diagnose(problem: _Problem, q: np.ndarray, name: str, span) -> list:
    """VH435 / VH436 for each constraint missed by more than REPORT_TOLERANCE."""
    pos, ori = problem.errors(q)
    out = []
    for t, (c, task) in enumerate(zip(problem.constraints, problem.tasks)):
        miss = np.maximum(pos[:, t], ori[:, t] * problem.skeleton.height if np.isfinite(problem.skeleton.height) else ori[:, t])
        worst = int(np.argmax(miss))
        if miss[worst] <= REPORT_TOLERANCE:
            continue
        when = problem.times[worst]
        # Alone at that frame: reachable means another constraint is in the way.
        alone = problem.solver.solve(q[worst : worst + 1], [_rows(task, np.array([worst]))])
        if alone.position_error.max() <= REPORT_TOLERANCE and alone.orientation_error.max() <= REPORT_TOLERANCE:
            others = [o for o, other in zip(problem.constraints, problem.tasks) if o is not c and other.weight[worst] > 0]
            out.append(
                diagnostic(
                    "VH436",
                    f"`{c.target}` misses its goal by {miss[worst] * 1000:.3g} mm at {when:.4g} s: the other constraints there pull it away",
                    c.span,
                    labels=[Label(o.span, "also holds then") for o in others[:3]],
                    help="each of these can be met alone but not together; give one a larger `weight`, separate their intervals or move a goal",
                )
            )
        else:
            far = max(alone.position_error.max(), 0.0)
            what = f"{far * 1000:.3g} mm" if alone.position_error.max() > REPORT_TOLERANCE else f"{np.degrees(alone.orientation_error.max()):.3g} deg"
            out.append(
                diagnostic(
                    "VH435",
                    f"`{c.target}` cannot reach its goal at {when:.4g} s: it stays {what} away with every allowed DOF within its limits",
                    c.span,
                    help="move the goal within reach, let more of the body move (`moving body`), or check the DOF limits",
                )
            )
    return out


__all__ = ["DisplacedMotionIR", "Displacement", "Level", "Tangent", "fit_level", "solve", "DEFAULT_RATE", "SOLVE_TOLERANCE"]
