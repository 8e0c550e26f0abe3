"""Whether keyed rotations are inside a joint's limits, decided in rotation space.

An H-Anim file keys a joint's orientation (an SFRotation, or HAnimMotion's Euler
channels), written with a few decimals. The importer turns each key into angles about
the joint's DOF axes and must decide whether the motion stays inside the joint's
``llimit``/``ulimit``. Deciding it on the decomposed angles is wrong near gimbal lock
(the middle angle at ±π/2): there the decomposition is ill-conditioned (a rounding of
1e-6 in the file moves the outer angles by far more) and only their sum or difference
is determined, so the split the decomposition picks may lie outside the limits while
another split of the same rotation lies inside.

So :func:`inside` finds, for every key, the angles inside the limit box whose composed
rotation is nearest (geodesic angle) to the key's, and reports that distance: a key is
inside the limits when the distance is no more than the file's rounding
(:func:`rounding`, :func:`tolerance`). Angles that are inside already are returned
unchanged (the key stays exact); the others are refined from the decomposition (both
Tait-Bryan sets, moved by ±2π into the box, clipped) by a projected Gauss-Newton
iteration on the rotation error: vectorised over keys, a fixed number of steps.
"""

from __future__ import annotations

import re

import numpy as np

from vhdsl.hanim.rotations import about_axes, axis_turns, euler

STEPS = 12  # Gauss-Newton steps: the start is within a few rounding errors of the answer
DAMPING = 1e-12  # keeps the step finite at exact gimbal lock (a rank-2 Jacobian)
FLOOR = 1e-12  # rad: arithmetic noise below any written digits
_DECIMALS = re.compile(r"\.(\d+)")
_EXPONENT = re.compile(r"(?:\.(\d*))?[eE]([-+]?\d+)")


def rounding(text: str | None) -> float:
    """Half a unit in the last decimal place the text's numbers are written to (the
    most decimals any number has, an exponent counted: ``1.5e-07`` has 8), or 0 when
    every number is an integer. A writer with a fixed number of decimals strips
    trailing zeros (``1.22173`` at 6 decimals), so the most decimals is its precision;
    one with a fixed number of significant digits gets a tolerance too small for its
    larger numbers (which makes the importer drop limits, never keep wrong ones)."""
    if not text:
        return 0.0
    most = max(map(len, _DECIMALS.findall(text)), default=None)
    if "e" in text or "E" in text:  # exponents are rare: only those numbers looked at
        for fraction, exponent in _EXPONENT.findall(text):
            digits = len(fraction) - int(exponent)
            most = digits if most is None else max(most, digits)
    return 0.0 if most is None else 0.5 * 10.0 ** -most


def tolerance(key_rounding: float, limit_rounding: float, *, euler_keys: int = 0) -> float:
    """How far (rad, geodesic) a key read from the file may be from the written motion's
    own rotation, and an in-limit rotation from the one the written limits allow:

    * an SFRotation key (``euler_keys`` 0) with every number rounded by ``u``: the angle
      by ``u`` and the axis by up to √3·u, which turns the rotation by up to 2·√3·u
      more, so (1 + 2√3)·u;
    * ``euler_keys`` Euler angles each rounded by ``u`` (rad): euler_keys·u;
    * three limits rounded by ``v``: 3·v; plus :data:`FLOOR`."""
    keys = euler_keys * key_rounding if euler_keys else (1 + 2 * np.sqrt(3)) * key_rounding
    return float(keys + 3 * limit_rounding + FLOOR)


def turns_about(axes: tuple[int, ...], angles: np.ndarray) -> np.ndarray:
    """(N, 3, 3): R = R_axes[0](angles[:, 0]) · R_axes[1](angles[:, 1]) · ..."""
    out = np.broadcast_to(np.eye(3), (len(angles), 3, 3)).copy()
    for n, axis in enumerate(axes):
        out = out @ axis_turns(axis, angles[:, n])
    return out


def distance(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(N,) geodesic angle (rad) between rotations a and b (N, 3, 3), well conditioned
    at small angles (from the skew part, not from the trace alone)."""
    e = a.transpose(0, 2, 1) @ b
    s = 0.5 * np.linalg.norm(_vee(e), axis=1)
    c = 0.5 * (np.trace(e, axis1=1, axis2=2) - 1.0)
    return np.arctan2(s, c)


def _starts(turns: np.ndarray, axes: tuple[int, ...], lo: np.ndarray, hi: np.ndarray) -> tuple[list, np.ndarray]:
    """([start angles (N, n)], free (N,)): the decompositions (for three axes both
    Tait-Bryan sets, (a, b, c) and (a ± π, π − b, c ± π)), each moved by ±2π into the
    box where that fits, and the distance of the first from the key (what the axes
    cannot carry: 0 for three)."""
    if len(axes) == 3:
        first = euler(turns, axes)
        other = first + np.array([np.pi, 0.0, np.pi])
        other[:, 1] = np.pi - first[:, 1]
        other = np.where(other > np.pi, other - 2 * np.pi, other)
        starts = [first, other]
    else:
        starts = [about_axes(turns, axes)[0]]
    free = distance(turns_about(axes, starts[0]), turns)
    return [_wrap(s, lo, hi) for s in starts], free


def inside(turns: np.ndarray, axes: tuple[int, ...], lo, hi) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(angles (N, n), distance (N,), free (N,)) for rotations ``turns`` (N, 3, 3)
    written as turns about ``axes`` (n of 0 = x, 1 = y, 2 = z, in order) within the
    box ``lo``..``hi`` (n,) rad: the in-box angles whose rotation is nearest, its
    geodesic distance from the key, and the distance of the best angles without the
    box (0 for three axes; for fewer, what the other axes carry)."""
    turns = np.asarray(turns, dtype=float).reshape(-1, 3, 3)
    lo, hi = np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)
    starts, free = _starts(turns, axes, lo, hi)
    fits = [((s >= lo) & (s <= hi)).all(axis=1) for s in starts]
    best, done = starts[0].copy(), fits[0].copy()
    for start, ok in zip(starts[1:], fits[1:]):  # a key inside in a decomposition keeps it (the first such)
        take = ok & ~done
        best[take], done = start[take], done | ok
    need = ~done
    best_distance = distance(turns_about(axes, best), turns)
    if need.any():  # refined from every start; the nearest result is kept
        found = None
        for start in starts:
            angles = _refine(turns[need], axes, np.clip(start[need], lo, hi), lo, hi)
            d = distance(turns_about(axes, angles), turns[need])
            if found is None:
                found = [angles, d]
            else:
                better = d < found[1] - FLOOR
                found = [np.where(better[:, None], angles, found[0]), np.where(better, d, found[1])]
        best[need], best_distance[need] = found
    return best, best_distance, free


def beyond(turns: np.ndarray, axes: tuple[int, ...], lo, hi, off) -> float:
    """How far (rad) the worst key is from every in-box rotation, beyond what the axes
    cannot carry anyway and its own tolerance ``off`` (N,): ≤ 0 when every key is
    inside (:func:`inside`). Keys inside already by their decomposition are not
    refined, and the others are tried worst first, so an order whose motion leaves
    the box is found out after a few keys."""
    turns = np.asarray(turns, dtype=float).reshape(-1, 3, 3)
    lo, hi = np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)
    off = np.broadcast_to(np.asarray(off, dtype=float), (len(turns),))
    starts, free = _starts(turns, axes, lo, hi)
    outside = np.stack([(np.maximum(lo - s, 0) + np.maximum(s - hi, 0)).sum(axis=1) for s in starts])
    need = np.flatnonzero(outside.min(axis=0) > 0)
    need = need[np.argsort(-outside.min(axis=0)[need], kind="stable")]
    worst = -np.inf
    for part in (need[:32], need[32:]):
        if not len(part):
            continue
        _, d, f = inside(turns[part], axes, lo, hi)
        worst = max(worst, float((d - f - off[part]).max()))
        if worst > 0:
            break
    return worst


def _refine(turns: np.ndarray, axes, angles: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """Projected Gauss-Newton on the body-frame rotation error r = log(R(θ)ᵀ M): each
    step solves J dθ = r (J's column m: DOF m's axis in the end frame) by damped least
    squares, holding an angle at its bound where the step would push it out, and clips.
    A key whose step has become negligible is left alone (it has converged)."""
    n = len(axes)
    eye = np.eye(n)
    angles = angles.copy()
    active = np.arange(len(angles))
    for _ in range(STEPS):
        if not len(active):
            break
        theta, target = angles[active], turns[active]
        after = np.broadcast_to(np.eye(3), (len(theta), 3, 3))
        columns = [None] * n
        for m in range(n - 1, -1, -1):  # (R_{m+1} ... R_n)ᵀ e_axis
            columns[m] = after[:, axes[m], :]
            after = axis_turns(axes[m], theta[:, m]) @ after
        J = np.stack(columns, axis=2)  # (K, 3, n)
        r = _log(after.transpose(0, 2, 1) @ target)
        gradient = (J.transpose(0, 2, 1) @ r[..., None])[..., 0]
        held = np.zeros(theta.shape, dtype=bool)
        for _pass in range(2):
            keep = ~held
            Jf = J * keep[:, None, :]
            A = Jf.transpose(0, 2, 1) @ Jf + DAMPING * eye + held[:, :, None] * eye
            step = np.linalg.solve(A, (gradient * keep)[..., None])[..., 0]
            held = held | ((theta <= lo) & (step < 0)) | ((theta >= hi) & (step > 0))
        step = np.where(held, 0.0, step)
        moved = np.clip(theta + step, lo, hi)
        angles[active] = moved
        active = active[np.abs(moved - theta).max(axis=1) > FLOOR * 1e-3]
    return angles


def _wrap(a: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """Each angle moved by ±2π where that brings it nearer lo..hi (the same rotation):
    inside where it fits, else the nearer side (a middle angle of π − b past π stays
    just past the limit, not a turn away)."""
    def outside(x):
        return np.maximum(lo - x, 0) + np.maximum(x - hi, 0)

    a = a.copy()
    for shift in (2 * np.pi, -2 * np.pi):
        moved = a + shift
        a = np.where(outside(moved) < outside(a), moved, a)
    return a


def _vee(e: np.ndarray) -> np.ndarray:
    return np.stack([e[:, 2, 1] - e[:, 1, 2], e[:, 0, 2] - e[:, 2, 0], e[:, 1, 0] - e[:, 0, 1]], axis=1)


def _log(e: np.ndarray) -> np.ndarray:
    """(N, 3) rotation vectors of rotations e (N, 3, 3) (angle · axis; near a half turn,
    where the axis is ill-conditioned, the sine's direction scaled by at most 10)."""
    v = 0.5 * _vee(e)
    s = np.linalg.norm(v, axis=1)
    angle = np.arctan2(s, 0.5 * (np.trace(e, axis1=1, axis2=2) - 1.0))
    scale = np.where(s > 1e-300, angle / np.maximum(s, 1e-300), 1.0)
    return v * np.minimum(scale, 10.0)[:, None]


__all__ = ["beyond", "distance", "inside", "rounding", "tolerance", "turns_about"]
