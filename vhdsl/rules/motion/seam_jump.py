"""VH470 motion.seam-jump."""

from __future__ import annotations

import numpy as np

from vhdsl.diagnostics.model import Label, Severity
from vhdsl.rules._common import number
from vhdsl.rules.base import Rule
from vhdsl.rules.motion.composed import composed_motions, key_span, operations

_EPS = 1e-9  # s: "just before" the seam
_STEP = 1e-3  # s: the finite-difference step for the velocities on each side
VELOCITY_TIME = 0.02  # s: a velocity change counts as a jump when it moves a point by the tolerance in this long


class SeamJump(Rule):
    """A composed motion jumps where one clip ends and the next begins.

    ## What it does
    At every seam of a composed motion that has no crossfade — where `a then b` passes
    from a to b, and between the cycles of `a repeat N` — compares the pose just before
    the seam with the pose just after it (after the root is carried over), joint by
    joint, in the world: the largest jump in position, and the largest change of a
    joint's linear velocity. It reports the seam when a position jumps by more than the
    tolerance (default 1 cm), or a velocity changes by more than the tolerance per
    20 ms (0.5 m/s by default), naming the joint and pointing at the last key before
    the seam and the first key after it.

    ## Why
    A browser shows every such jump as a pop: the figure teleports between frames, or
    starts moving with a jolt. Clips are rarely written to match end to start exactly.

    ## Example
    ```vh
    motion walk_then_bow of Humanoid {
        from walk then bow     // the walk ends mid-stride, the bow starts standing
    }
    ```

    ## Fix
    Add a crossfade (`then bow crossfade 0.3 s`), or change the clips so that the first
    ends in the pose the second starts in.
    """

    code = "VH470"
    name = "motion.seam-jump"
    severity = Severity.WARNING
    summary = "a jump in position or velocity at a seam without a crossfade"
    tolerance = 0.01
    tolerance_unit = "m"

    def check(self, ctx):
        limit = ctx.tolerance(self)
        for _, motion in composed_motions(ctx):
            for node in operations(motion):
                if node.operation == "sequence" and node.options.get("crossfade", 0.0) == 0.0:
                    before_motion, after_motion = node.operands
                    where = f"where `{before_motion.name}` ends" if _written(before_motion) else "of this `then`"
                elif node.operation == "repeat" and node.options.get("count", 1) > 1:
                    before_motion = after_motion = node.operands[0]
                    where = f"between the cycles of `{before_motion.name}`" if _written(before_motion) else "between the cycles of this `repeat`"
                else:
                    continue
                seam = before_motion.duration
                finding = _jump(node, seam)
                if finding is None:
                    continue
                (joint, jump), (fast, velocity) = finding
                if jump > limit:
                    what = f"`{joint}` jumps by {number(jump * 100, 1)} cm"
                elif velocity > limit / VELOCITY_TIME:
                    what = f"the velocity of `{fast}` changes by {number(velocity, 2)} m/s at once"
                else:
                    continue
                yield self.diagnostic(
                    f"{what} at the seam {where}, in `{motion.name}`",
                    node.expression or node.span,
                    label="no crossfade here",
                    labels=[
                        Label(key_span(before_motion, before_motion.duration), "the pose before the seam"),
                        Label(key_span(after_motion, 0.0), "the pose after it"),
                    ],
                    help="add a crossfade (`then B crossfade 0.3 s`), or make the first clip end where the second begins",
                )


def _written(motion) -> bool:
    """A motion written with keys or frames (its name is the user's)."""
    from vhdsl.ir.compose import ComposedMotionIR

    return not isinstance(motion, ComposedMotionIR)


def _jump(node, seam: float):
    """((joint, its position jump m), (joint, its velocity change m/s)) for the largest
    of each at ``seam`` of a composed node, or None when the seam is at its very end."""
    if not 0.0 < seam < node.duration:
        return None
    times = np.array([seam - _EPS - _STEP, seam - _EPS, seam, seam + _STEP])
    skeleton = node.skeleton
    positions = skeleton.forward(node.values_at(times), rotations=False).positions  # (4, J, 3)
    jump = np.linalg.norm(positions[2] - positions[1], axis=-1)
    velocity = np.linalg.norm((positions[3] - positions[2]) / _STEP - (positions[1] - positions[0]) / _STEP, axis=-1)
    a, b = int(np.argmax(jump)), int(np.argmax(velocity))
    return (skeleton.joint_names[a], float(jump[a])), (skeleton.joint_names[b], float(velocity[b]))
