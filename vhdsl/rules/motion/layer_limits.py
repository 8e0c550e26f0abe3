"""VH472 motion.layer-limits."""

from __future__ import annotations

import math

import numpy as np

from vhdsl.diagnostics.model import Label, Severity
from vhdsl.rules._common import number
from vhdsl.rules.base import Rule
from vhdsl.rules.motion.composed import composed_motions, operations

RATE = 60.0  # Hz, besides the layer's own key times
MAX_FRAMES = 200_000


class LayerLimits(Rule):
    """A layer pushes a DOF outside its limits.

    ## What it does
    Samples every `layer(BASE, ADD ...)` of a composed motion at its key times and at
    60 Hz and finds the DOFs that the layer takes outside their `[lo, hi]` limits at
    times when the base alone is inside them. For each such DOF it reports the worst
    moment: when, the value reached, and by how much it passes the limit. Small
    overshoots are ignored: up to the tolerance (default 0.5 deg) for a rotation, and
    as many millimetres for a translation.

    ## Why
    Each clip respects the skeleton's limits on its own (the check enforces that), but
    an additive layer adds its difference on top of whatever the base does: a nod on a
    bow, a breathing layer on a crouch. The sum can bend a knee backwards.

    ## Example
    ```vh
    // the squat flexes the knee to 120 deg; the layer adds 30 deg more: 150 > 135 deg
    motion deep of Humanoid { from layer(squat, bounce relative rest) }
    ```

    ## Fix
    Lower the layer's `weight`, make it relative to a pose nearer the base's
    (`relative first`), or reduce the base's range where the layer adds to it.
    """

    code = "VH472"
    name = "motion.layer-limits"
    severity = Severity.WARNING
    summary = "a layer that pushes a DOF outside its limits (where, and by how much)"
    tolerance = 0.5
    tolerance_unit = "deg"

    def check(self, ctx):
        angle_tol = math.radians(ctx.tolerance(self))
        length_tol = ctx.tolerance(self) * 1e-3
        for _, motion in composed_motions(ctx):
            for node in operations(motion):
                if node.operation != "layer":
                    continue
                yield from self._check_layer(motion, node, angle_tol, length_tol)

    def _check_layer(self, motion, node, angle_tol: float, length_tol: float):
        skeleton = node.skeleton
        base = node.operands[0]
        rate = min(RATE, MAX_FRAMES / max(node.duration, 1e-9))
        times = np.unique(np.concatenate([node.times_at(rate), node.key_times()]))
        values = node.values_at(times)
        base_values = base.values_at(times)
        limits = skeleton.dof_limits
        lo, hi = limits[:, 0], limits[:, 1]
        tol = np.array([angle_tol if d.kind == "rotation" else length_tol for d in skeleton.dofs])
        below, above = lo - values, values - hi
        over = np.maximum(below, above)  # how far outside (> 0) per sample and DOF
        inside_base = (base_values >= lo - 1e-12) & (base_values <= hi + 1e-12)
        pushed = (over > tol) & inside_base
        for d in np.flatnonzero(pushed.any(axis=0)).tolist():
            i = int(np.argmax(np.where(pushed[:, d], over[:, d], -np.inf)))
            dof = skeleton.dofs[d]
            rotation = dof.kind == "rotation"
            unit = "deg" if rotation else "m"
            scale = math.degrees(1.0) if rotation else 1.0
            limit = hi[d] if above[i, d] > below[i, d] else lo[d]
            side = "upper" if limit == hi[d] else "lower"
            yield self.diagnostic(
                f"the layer takes `{dof.name}` to {number(values[i, d] * scale, 2)} {unit} at {number(times[i], 2)} s of "
                f"`{motion.name}`, {number(over[i, d] * scale, 2)} {unit} beyond its {side} limit of {number(limit * scale, 2)} {unit}",
                node.expression or node.span,
                label="this layer",
                labels=[Label(dof.limits_span, "limits declared here")] if dof.limits_span is not None else [],
                help="lower the layer's `weight`, make it `relative first` to a nearer pose, or reduce the base's range there",
            )
