"""VH422 motion.limits-between-keys."""

from __future__ import annotations

import math

import numpy as np

from vhdsl.diagnostics.model import Label, Severity
from vhdsl.rules.base import Rule

SUBDIVISIONS = 32  # samples per key interval: a cubic's overshoot peaks inside it
FINE_RATE = 240.0  # Hz, at least, for frame tables and solved motions
SLACK = 1e-9  # rad or m


class LimitsBetweenKeys(Rule):
    """A DOF leaves its limits between keys (or frames), where no key says so.

    ## What it does
    Samples every motion of the file — keyed, dense and derived — 32 times in every
    interval between its key (or frame) times and at least 240 times a second, and
    reports each DOF whose interpolated value leaves its `[lo, hi]`: how far, at what
    time, and at the keys around it that cause it. A constrained motion is inside its
    limits at every time by construction (the solver clips to them), so it is not
    sampled.

    ## Why
    The semantic check (VH404) sees the values written in the keys only. An
    interpolating B-spline overshoots between keys (keys up to 134 deg can sample to
    153 deg on a knee), and `slerp` turns a joint along the shortest arc, which can take
    one of its angles past a limit that every key respects.

    ## Example
    ```vh
    interpolate bspline
    key 0 s   { l_knee.rx = 0 deg }
    key 0.3 s { l_knee.rx = 134 deg }
    key 0.6 s { l_knee.rx = 0 deg }
    ```

    ## Fix
    Add a key where the curve overshoots, use `linear` interpolation for that DOF's
    motion, or derive a constrained motion (`from NAME`): the solver keeps every DOF
    inside its limits at every frame.
    """

    code = "VH422"
    name = "motion.limits-between-keys"
    severity = Severity.WARNING
    summary = "a DOF that leaves its limits between keys or frames"

    def check(self, ctx):
        from vhdsl.ir.model import solved_model

        model = solved_model(ctx.program)
        for motion in ctx.motions():
            if motion.duration <= 0:
                continue
            lowered = model.motion(motion.name)
            if hasattr(lowered, "displacement"):
                # Solved for its constraints: its values are clipped to the limits at any
                # time (DisplacedMotionIR.values_at) and the solver's finishing steps stay
                # on them (ir/ik.py's active set), so nothing can be found — while each
                # sample costs an IK solve (most of `vhc lint` of a constrained file).
                continue
            key_times = lowered.key_times()
            edges = np.unique(np.concatenate([[0.0], key_times, [lowered.duration]]))
            edges = edges[(edges >= 0) & (edges <= lowered.duration)]
            # Step and linear interpolation (no slerp, no displacement) stay between the
            # values at their own key times, so those times are exact; a curve (bspline,
            # slerp) is sampled inside every interval and on a fine grid as well.
            curved = lowered.interpolation not in ("step", "linear") or bool(lowered.slerp_joints)
            limits = lowered.skeleton.dof_limits
            worst = np.full(limits.shape[0], -np.inf)
            worst_t = np.zeros(limits.shape[0])
            worst_v = np.zeros(limits.shape[0])
            for times in _sample_times(edges, lowered, curved):
                values = lowered.values_at(times)
                excess = np.maximum(values - limits[None, :, 1], limits[None, :, 0] - values)
                i = np.argmax(excess, axis=0)
                columns = np.arange(excess.shape[1])
                here = excess[i, columns]
                better = here > worst  # strictly: the earliest time of the largest excess
                worst[better] = here[better]
                worst_t[better] = times[i[better]]
                worst_v[better] = values[i[better], columns[better]]
            for d in np.flatnonzero(worst > SLACK):
                yield self._report(lowered, d, worst_t[d], worst_v[d], worst[d], motion)

    def _report(self, lowered, d: int, t: float, value: float, excess: float, motion):
        skeleton = lowered.skeleton
        dof = skeleton.dofs[d]
        rotation = dof.kind == "rotation"
        show = (lambda v: f"{math.degrees(v):.4g} deg") if rotation else (lambda v: f"{v * 100:.4g} cm")
        lo, hi = dof.limits
        before, after = _bracket(lowered, d, t)
        labels = [Label(after, "to this key")] if after is not None and after is not before else []
        if before is None and getattr(lowered, "operation", None) is not None:
            # A composed motion: the key of the written motion the sample comes from,
            # and the expression that took it there.
            from vhdsl.rules.motion.composed import key_span

            before = key_span(lowered, t)
            if lowered.expression is not None:
                labels.append(Label(lowered.expression, f"in `{motion.name}`, made here"))
        span = before or after or motion.name_span
        if dof.limits_span is not None:
            labels.append(Label(dof.limits_span, "limits declared here"))
        return self.diagnostic(
            f"`{dof.name}` reaches {show(value)} at {t:.4g} s, {show(excess)} outside its limits [{show(lo)}, {show(hi)}], between keys that respect them",
            span,
            label="the interpolation from this key leaves the limits",
            labels=labels,
            help="add a key where it overshoots, interpolate linearly, or derive a constrained motion (`from`), which stays inside the limits",
        )


#: Key intervals sampled per pass: memory stays bounded (a million keys of a cubic
#: would be 32 million samples at once).
INTERVALS_PER_PASS = 8192


def _sample_times(edges: np.ndarray, lowered, curved: bool):
    """The sample times, ascending, in passes of at most INTERVALS_PER_PASS intervals
    (neighbouring passes share their edge)."""
    if not curved:
        for start in range(0, len(edges), INTERVALS_PER_PASS * SUBDIVISIONS):
            yield edges[start : start + INTERVALS_PER_PASS * SUBDIVISIONS]
        return
    fractions = np.arange(1, SUBDIVISIONS) / SUBDIVISIONS
    for start in range(0, max(1, len(edges) - 1), INTERVALS_PER_PASS):
        part = edges[start : start + INTERVALS_PER_PASS + 1]
        inside = (part[:-1, None] + np.diff(part)[:, None] * fractions[None, :]).ravel()
        # the fine grid's points k/FINE_RATE within this pass (as times_at makes them)
        first = int(np.ceil(part[0] * FINE_RATE - 1e-9))
        last = min(int(np.floor(part[-1] * FINE_RATE + 1e-9)), int(np.floor(lowered.duration * FINE_RATE + 1e-9)))
        grid = np.arange(max(first, 0), last + 1) / FINE_RATE if last >= first else np.zeros(0)
        yield np.unique(np.concatenate([part, inside, grid]))


def _bracket(lowered, d: int, t: float):
    """The spans of the keys just before and after ``t`` that set DOF ``d``."""
    for track in list(lowered.tracks) + list(lowered.slerp_joints):
        if d in np.asarray(track.dofs).tolist() and len(track.spans):
            times = np.asarray(track.times)
            i = int(np.clip(np.searchsorted(times, t, side="right") - 1, 0, len(times) - 1))
            j = min(i + 1, len(times) - 1) if times[i] < t or i == len(times) - 1 else i
            if lowered.loop and times[i] < t and i == len(times) - 1:
                j = 0
            return track.spans[i], track.spans[j]
    return None, None
