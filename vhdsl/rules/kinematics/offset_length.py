"""VH301 kinematics.offset-length."""

from __future__ import annotations

import math

import numpy as np

from vhdsl.diagnostics.model import Label, Severity
from vhdsl.rules._common import number, percent
from vhdsl.rules.base import Rule

#: A child whose offset points within this angle of a parent segment continues it.
CONTINUES = math.radians(10.0)


class OffsetLength(Rule):
    """A child joint continues its parent's segment but not at the segment's end.

    ## What it does
    For every joint placed with a vector (`at (x, y, z)`) or Denavit–Hartenberg
    parameters, looks for a segment of its parent that points the same way as the
    offset (within 10 deg): such a child continues that segment, and its distance from
    the parent joint should equal the segment's length. A relative difference above
    the tolerance (default 5%) is reported. Children branching off a segment (hips
    off the pelvis, shoulders off the chest) point elsewhere and are not checked;
    `at end` places a child exactly and needs no check.

    ## Why
    The knee placed 40 cm below the hip while the thigh segment is 45 cm long draws
    a bone that overshoots (or falls short of) the joint it should end at, and the
    segment's mass and COM sit in the wrong place.

    ## Example
    ```vh
    joint l_hip of pelvis { at (0.1, 0, 0) m  segment l_thigh { length 0.45 m } }
    joint l_knee of l_hip { at (0, -0.40, 0) m }
    ```

    ## Fix
    Write `at end`, or make the offset and the length agree.
    """

    code = "VH301"
    name = "kinematics.offset-length"
    severity = Severity.WARNING
    summary = "a child joint's offset that does not match the length of the parent segment it continues"
    tolerance = 0.05
    tolerance_unit = "fraction of the segment length"

    def check(self, ctx):
        tolerance = ctx.tolerance(self)
        shown_tolerance = percent(tolerance)
        for skeleton in ctx.skeletons():
            joints = {j.name: j for j in skeleton.joints}
            # In Python floats, left to right: the same numbers as np.linalg.norm and
            # ndarray.dot of three floats give (OpenBLAS sums a 3-vector in order, no
            # FMA; checked on 800,000 random vectors), at a tenth of the cost a joint —
            # 24,000 joints of a structural file took 0.8 s through numpy.
            directions: dict[str, list[tuple[float, float, float, object]]] = {}
            for joint in skeleton.joints:
                if joint.mirror_of is not None or joint.placement not in ("vector", "dh") or joint.parent is None:
                    continue
                parent = joints[joint.parent]
                if not parent.segments:
                    continue
                x, y, z = joint.offset.tolist()
                distance = math.sqrt(x * x + y * y + z * z)
                if distance < 1e-9:
                    continue
                dx, dy, dz = x / distance, y / distance, z / distance
                if parent.name not in directions:
                    directions[parent.name] = [(*s.direction.tolist(), s) for s in parent.segments]
                for sx, sy, sz, segment in directions[parent.name]:
                    angle = math.acos(max(-1.0, min(1.0, dx * sx + dy * sy + dz * sz)))
                    if angle > CONTINUES:
                        continue
                    gap = distance / segment.length - 1.0
                    if abs(gap) > tolerance + 1e-12:
                        yield self.diagnostic(
                            f"`{joint.name}` is {number(distance)} m from `{joint.parent}` along its segment "
                            f"`{segment.name}`, which is {number(segment.length)} m long ({percent(abs(gap))} "
                            f"{'beyond' if gap > 0 else 'short of'} its end; tolerance {shown_tolerance})",
                            joint.name_span,
                            labels=[Label(segment.spans.get("length", segment.span), "the segment's length")],
                            help="write `at end`, or make the offset and the length agree",
                        )
                    break
