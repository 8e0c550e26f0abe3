"""Interpolation of key tracks, vectorised over sample times.

A *track* is K keys at increasing ``times`` (K,) with ``values`` (K, m) for m DOFs
that share those times. Every function here evaluates one track at many times at
once (``np.searchsorted``, no loop over samples or keys).

Kinds:

* ``step`` — the value of the latest key at or before t.
* ``linear`` — piecewise linear between keys.
* ``bspline`` — **interpolating** C² cubic spline: the curve passes through every key
  (value at the key time = key value, exactly) and has continuous first and second
  derivatives. End conditions: *not-a-knot* for ``once`` motions (with 4+ keys; 3 keys
  give the parabola through them, 2 a line, 1 a constant), *periodic* for ``loop``
  motions (value, slope and curvature match across the wrap). A cubic B-spline basis
  spans the same space; we solve for the interpolating member rather than using keys
  as control points, because a key written in a .vh file is a pose the figure must
  reach. Between keys the curve may overshoot the key values (it is not clamped).
* ``slerp`` is per joint and lives in :mod:`vhdsl.ir.motion`; it uses :func:`locate`.

Time outside the keys: a ``once`` track holds its first value before its first key and
its last value after its last key; a ``loop`` track is periodic with the motion's
duration P — after its last key it heads for its first key at t_0 + P (see
:func:`periodic_keys`).
"""

from __future__ import annotations

import numpy as np

DENSE_LIMIT = 64  # systems up to this size are solved densely; larger by cyclic reduction


# ---------------------------------------------------------------------- time mapping


def motion_time(t: np.ndarray, duration: float, loop: bool) -> np.ndarray:
    """Map sample times to the cycle: ``loop`` → t mod duration in [0, duration);
    ``once`` → t clamped to [0, duration]."""
    t = np.asarray(t, dtype=float)
    if duration <= 0.0:
        return np.zeros_like(t)
    if loop:
        out = np.mod(t, duration)
        # t mod P can round to P itself for t just below a multiple of P.
        return np.where(out >= duration, 0.0, out)
    return np.clip(t, 0.0, duration)


def isclose(x: np.ndarray, y, rtol: float, atol: float) -> np.ndarray:
    """``np.isclose(x, y, rtol=rtol, atol=atol)`` for float arrays: the same booleans
    without its argument handling, which costs about 20 µs a call on an idle machine
    (lowering a looping motion calls this twice per DOF: it was most of lowering
    walk.vh's motion, which `vhc lint` does for every motion file). With every ``y``
    finite numpy's formula ``|x - y| <= atol + rtol |y| & isfinite(y) | x == y``
    reduces to its first test (``x == y`` makes it true anyway) and no operation in it
    can be invalid; otherwise numpy decides."""
    if np.isfinite(y).all():
        return np.abs(x - y) <= atol + rtol * np.abs(y)
    return np.isclose(x, y, rtol=rtol, atol=atol)


def fold_times(times, period: float) -> np.ndarray:
    """Key times mod ``period``, with the period itself (to rounding) folded onto 0."""
    folded = np.mod(np.asarray(times, dtype=float), period)
    return np.where(isclose(folded, period, rtol=1e-12, atol=1e-12), 0.0, folded)


def periodic_keys(times: np.ndarray, values: np.ndarray, period: float) -> tuple[np.ndarray, np.ndarray]:
    """Keys of a looping track folded into [0, period): a key at the period itself is
    the key at 0 of the next cycle. When both exist the one at 0 wins (the value at
    the duration equals the value at 0 by definition of a loop)."""
    folded = fold_times(times, period)
    order = np.argsort(folded, kind="stable")
    folded, values = folded[order], np.asarray(values)[order]
    keep = np.ones(len(folded), dtype=bool)
    keep[1:] = ~isclose(folded[1:], folded[:-1], rtol=0.0, atol=1e-12)
    return folded[keep], values[keep]


def _extended(times: np.ndarray, values: np.ndarray, period: float):
    """Keys with one wrapped copy on each side, so a periodic track evaluates with the
    same bracketing code as a clamped one on [0, period)."""
    t = np.concatenate([[times[-1] - period], times, [times[0] + period]])
    v = np.concatenate([values[-1:], values, values[:1]])
    return t, v


def locate(times: np.ndarray, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(i, u): for each t the interval [times[i], times[i+1]] holding it (clamped to
    the first/last interval) and the fraction u in [0, 1] along it. Needs K ≥ 2."""
    i = np.clip(np.searchsorted(times, t, side="right") - 1, 0, len(times) - 2)
    h = times[i + 1] - times[i]
    u = np.clip((t - times[i]) / h, 0.0, 1.0)
    return i, u


# ---------------------------------------------------------------------- kinds


def sample_step(times, values, t, loop: bool, period: float) -> np.ndarray:
    """(N, m): the latest key at or before each t (periodic: before the first key of
    the cycle comes the last key of the previous one)."""
    values = np.asarray(values, dtype=float)
    i = np.searchsorted(times, t, side="right") - 1
    if not loop:
        i = np.maximum(i, 0)
    return values[i]  # i = −1 is the last key: exactly the periodic wrap


def sample_linear(times, values, t, loop: bool, period: float) -> np.ndarray:
    """(N, m): piecewise-linear interpolation of the keys."""
    values = np.asarray(values, dtype=float)
    if len(times) == 1:
        return np.broadcast_to(values[0], (len(t), values.shape[1])).copy()
    if loop:
        times, values = _extended(times, values, period)
    i, u = locate(times, t)
    u = u[:, None]
    return values[i] * (1.0 - u) + values[i + 1] * u


def sample_spline(times, values, second, t, loop: bool, period: float) -> np.ndarray:
    """(N, m): the cubic spline with key ``values`` and second derivatives ``second``
    (both (K, m), from :func:`spline_second_derivatives`) at times ``t``."""
    values = np.asarray(values, dtype=float)
    if len(times) == 1:
        return np.broadcast_to(values[0], (len(t), values.shape[1])).copy()
    if loop:
        times, values = _extended(times, values, period)
        second = np.concatenate([second[-1:], second, second[:1]])
    elif len(t):
        t = np.clip(t, times[0], times[-1])
    i, _ = locate(times, t)
    h = (times[i + 1] - times[i])[:, None]
    b = ((t - times[i]) / (times[i + 1] - times[i]))[:, None]
    a = 1.0 - b
    return a * values[i] + b * values[i + 1] + ((a**3 - a) * second[i] + (b**3 - b) * second[i + 1]) * (h * h / 6.0)


# ---------------------------------------------------------------------- spline system


def spline_second_derivatives(times, values, loop: bool, period: float) -> np.ndarray:
    """Second derivatives M (K, m) at the keys of the interpolating cubic spline.

    Continuity of the first derivative at key i gives
    h_{i−1} M_{i−1} + 2(h_{i−1} + h_i) M_i + h_i M_{i+1} = 6(δ_i − δ_{i−1}), with
    h_i = t_{i+1} − t_i and δ_i = (y_{i+1} − y_i)/h_i. Periodic: indices wrap and the
    last interval is t_0 + period − t_{K−1}. Not-a-knot: the third derivative is
    continuous at t_1 and t_{K−2}; M_0 and M_{K−1} are eliminated so that the rest is
    tridiagonal (and diagonally dominant).
    """
    t = np.asarray(times, dtype=float)
    y = np.asarray(values, dtype=float)
    k = len(t)
    if k <= 1 or (k == 2 and not loop):
        return np.zeros_like(y)
    if loop:
        h = np.diff(np.concatenate([t, [t[0] + period]]))
        delta = (np.roll(y, -1, axis=0) - y) / h[:, None]
        rhs = 6.0 * (delta - np.roll(delta, 1, axis=0))
        h_prev = np.roll(h, 1)
        if k == 2:
            # Both neighbours of each key are the other key.
            matrix = np.array([[2 * (h[0] + h[1]), h[0] + h[1]], [h[0] + h[1], 2 * (h[0] + h[1])]])
            return np.linalg.solve(matrix, rhs)
        return solve_cyclic_tridiagonal(h_prev, 2.0 * (h_prev + h), h, rhs)
    h = np.diff(t)
    delta = np.diff(y, axis=0) / h[:, None]
    if k == 3:
        # Not-a-knot with 3 keys is the parabola through them: M is 2·f[t0, t1, t2].
        curvature = 2.0 * (delta[1] - delta[0]) / (t[2] - t[0])
        return np.broadcast_to(curvature, y.shape).copy()
    rhs = 6.0 * (delta[1:] - delta[:-1])  # rows for M_1 .. M_{K−2}
    lower = h[:-1].copy()  # coefficient of M_{i−1} in row i
    diag = 2.0 * (h[:-1] + h[1:])
    upper = h[1:].copy()  # coefficient of M_{i+1} in row i
    h0, h1 = h[0], h[1]
    diag[0] += h0 * (h0 + h1) / h1
    upper[0] -= h0 * h0 / h1
    ha, hb = h[-2], h[-1]  # h_{K−3}, h_{K−2}
    diag[-1] += hb * (hb + ha) / ha
    lower[-1] -= hb * hb / ha
    inner = solve_tridiagonal(lower, diag, upper, rhs)
    m0 = ((h0 + h1) * inner[0] - h0 * inner[1]) / h1
    mk = ((ha + hb) * inner[-1] - hb * inner[-2]) / ha
    return np.concatenate([m0[None], inner, mk[None]])


def _dense(lower, diag, upper) -> np.ndarray:
    n = len(diag)
    matrix = np.diag(diag)
    if n > 1:
        matrix[np.arange(1, n), np.arange(n - 1)] = lower[1:]
        matrix[np.arange(n - 1), np.arange(1, n)] = upper[:-1]
    return matrix


def solve_tridiagonal(lower, diag, upper, rhs) -> np.ndarray:
    """Solve a tridiagonal system with several right-hand sides.

    Row i reads lower[i]·x[i−1] + diag[i]·x[i] + upper[i]·x[i+1] = rhs[i] (lower[0] and
    upper[n−1] are ignored); ``rhs`` is (n, m). Small systems go to numpy's dense
    solver; large ones (a 100,000-frame table) to cyclic reduction, which halves the
    system log₂ n times with whole-array operations instead of a Python loop per row.
    Stable for diagonally dominant matrices, which every spline system here is.
    """
    lower = np.asarray(lower, dtype=float).copy()
    diag = np.asarray(diag, dtype=float)
    upper = np.asarray(upper, dtype=float).copy()
    rhs = np.asarray(rhs, dtype=float)
    n = len(diag)
    lower[0] = 0.0
    upper[-1] = 0.0
    if n <= DENSE_LIMIT:
        return np.linalg.solve(_dense(lower, diag, upper), rhs)
    # Pad with an identity row on each side so every kept row has two neighbours.
    a = np.concatenate([[0.0], lower, [0.0]])
    b = np.concatenate([[1.0], diag, [1.0]])
    c = np.concatenate([[0.0], upper, [0.0]])
    d = np.concatenate([np.zeros((1,) + rhs.shape[1:]), rhs, np.zeros((1,) + rhs.shape[1:])])
    # Rows 1, 3, 5, ... of the padded system (original rows 0, 2, 4, ...) are kept.
    keep = np.arange(1, n + 1, 2)
    alpha = -a[keep] / b[keep - 1]
    gamma = -c[keep] / b[keep + 1]
    a2 = alpha * a[keep - 1]
    c2 = gamma * c[keep + 1]
    b2 = b[keep] + alpha * c[keep - 1] + gamma * a[keep + 1]
    d2 = d[keep] + alpha[:, None] * d[keep - 1] + gamma[:, None] * d[keep + 1]
    x_keep = solve_tridiagonal(a2, b2, c2, d2)
    x = np.zeros((n + 2,) + rhs.shape[1:])
    x[keep] = x_keep
    odd = np.arange(2, n + 1, 2)  # the eliminated rows, recovered from their neighbours
    x[odd] = (d[odd] - a[odd, None] * x[odd - 1] - c[odd, None] * x[odd + 1]) / b[odd, None]
    return x[1:-1]


def solve_cyclic_tridiagonal(lower, diag, upper, rhs) -> np.ndarray:
    """As :func:`solve_tridiagonal`, with the corners of a periodic system: row 0 also
    has lower[0]·x[n−1] and row n−1 has upper[n−1]·x[0]. Sherman–Morrison: two
    tridiagonal solves (n ≥ 3)."""
    lower = np.asarray(lower, dtype=float)
    diag = np.asarray(diag, dtype=float).copy()
    upper = np.asarray(upper, dtype=float)
    rhs = np.asarray(rhs, dtype=float)
    n = len(diag)
    if n <= DENSE_LIMIT:
        matrix = _dense(lower, diag, upper)
        matrix[0, n - 1] += lower[0]
        matrix[n - 1, 0] += upper[n - 1]
        return np.linalg.solve(matrix, rhs)
    beta, alpha = lower[0], upper[n - 1]  # A[0, n−1], A[n−1, 0]
    gamma = -diag[0]
    diag[0] -= gamma
    diag[-1] -= alpha * beta / gamma
    u = np.zeros(n)
    u[0], u[-1] = gamma, alpha
    both = solve_tridiagonal(lower, diag, upper, np.column_stack([rhs.reshape(n, -1), u]))
    y, z = both[:, :-1], both[:, -1]
    vy = y[0] + (beta / gamma) * y[-1]
    vz = z[0] + (beta / gamma) * z[-1]
    return (y - np.outer(z, vy / (1.0 + vz))).reshape(rhs.shape)
