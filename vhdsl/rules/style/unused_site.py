"""VH502 style.unused-site."""

from __future__ import annotations

import math

from vhdsl.diagnostics.model import Label, Severity
from vhdsl.rules._common import children_of
from vhdsl.rules.base import Rule

#: Points closer than this are the same point.
SAME_POINT = 1e-3


class UnusedSite(Rule):
    """A site that marks a point another site or a joint already names.

    ## What it does
    Reports a site within 1 mm of a child joint's centre, or of another site of the
    same joint. Joints and sites are the named points of a skeleton; a site at such a
    point adds a second name for it and nothing else.

    ## Why
    An end effector belongs where no joint is (a fingertip, the top of the head).
    A site at a joint centre is usually a site meant for the end of the *next*
    segment, or a copy left behind when a joint was added; tools that look it up get
    the joint's position, not the point intended.

    ## Example
    ```vh
    joint l_hip of pelvis {
        at (0.1, 0, 0) m
        segment l_thigh { length 0.45 m  site l_knee_mark at end }
    }
    joint l_knee of l_hip { at end }          // the same point as l_knee_mark
    ```

    ## Fix
    Remove the site and use the joint, or move the site where it belongs (e.g. the end
    of the child's segment).
    """

    code = "VH502"
    name = "style.unused-site"
    severity = Severity.WARNING
    summary = "a site at a point a joint or another site already names"

    def check(self, ctx):
        for skeleton in ctx.skeletons():
            children = children_of(skeleton)
            for joint in skeleton.joints:
                if joint.mirror_of is not None:
                    continue
                sites = [s for segment in joint.segments for s in segment.sites]
                if not sites:
                    continue
                # Points as Python floats, distances left to right: the numbers
                # np.linalg.norm of the difference gives (see VH301), without a numpy
                # call per pair (24,000 sites of a structural file took 0.26 s).
                points = [(c, *c.offset.tolist()) for c in children.get(joint.name, [])]
                seen: list = []
                for site in sites:
                    x, y, z = site.offset.tolist()
                    same = next((c for c, cx, cy, cz in points if _distance(cx - x, cy - y, cz - z) < SAME_POINT), None)
                    if same is not None:
                        yield self.diagnostic(
                            f"site `{site.name}` is at the centre of joint `{same.name}`",
                            site.span,
                            labels=[Label(same.name_span, "this joint is already there")],
                            help="use the joint, or move the site where no joint is",
                        )
                        continue
                    twin = next((s for s, sx, sy, sz in seen if _distance(sx - x, sy - y, sz - z) < SAME_POINT), None)
                    if twin is not None:
                        yield self.diagnostic(
                            f"site `{site.name}` is at the same point as site `{twin.name}`",
                            site.span,
                            labels=[Label(twin.span, "the first site")],
                            help="keep one of the two sites",
                        )
                        continue
                    seen.append((site, x, y, z))


def _distance(x: float, y: float, z: float) -> float:
    return math.sqrt(x * x + y * y + z * z)
