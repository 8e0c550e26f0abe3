"""VH471 motion.foot-sliding."""

from __future__ import annotations

import numpy as np

from vhdsl.diagnostics.model import Severity
from vhdsl.rules._common import number
from vhdsl.rules.base import Rule
from vhdsl.rules.motion.composed import composed_motions

RATE = 120.0  # Hz: how densely the motion is sampled
CONTACT = 0.02  # m: a site this close to the floor (its lowest height in the motion) touches it
MIN_CONTACT = 0.2  # s: shorter dips (a swinging toe skimming the floor) are no stance
MAX_FRAMES = 200_000  # a longer motion is sampled more coarsely, so memory stays bounded


class FootSliding(Rule):
    """A site that should rest on the floor slides over it in a composed motion.

    ## What it does
    Samples each composed motion at 120 Hz and takes the floor to be the lowest height
    any site of the skeleton reaches in it. A site that stays within 2 cm of the floor
    for at least 0.2 s is in stance (a swinging toe that skims the floor for a moment
    is not) and should stay where it touched down; the rule measures how far it moves
    over the floor (horizontally) from the first frame of each stance, and reports the
    site and the stance with the largest slide when it exceeds the tolerance (default
    5 cm).

    ## Why
    Composition moves roots: a repeat advances the walk by its `stride`, a sequence
    carries a clip over to where the last one ended, a blend mixes root positions. When
    the stride does not match the steps, or a blend mixes two different gaits, the feet
    skate — the artefact viewers notice first.

    ## Example
    ```vh
    // the walk's feet advance 1.1 m a cycle, but the root advances 2 m
    motion glide of Humanoid { from walk repeat 4 stride (0, 0, 2) m }
    ```

    ## Fix
    Match the stride to the clip's step length (`stride (0, 0, 1.1) m` for the example
    walk), blend clips of one gait and phase, or crossfade where the support foot
    changes.
    """

    code = "VH471"
    name = "motion.foot-sliding"
    severity = Severity.WARNING
    summary = "a site near the floor sliding while it should rest (stance)"
    tolerance = 0.05
    tolerance_unit = "m"

    def check(self, ctx):
        limit = ctx.tolerance(self)
        for checked, motion in composed_motions(ctx):
            skeleton = motion.skeleton
            if not skeleton.sites or motion.duration <= 0.0:
                continue
            rate = min(RATE, MAX_FRAMES / motion.duration)
            times = motion.times_at(rate)
            sites = skeleton.forward(motion.values_at(times), rotations=False).site_positions  # (N, P, 3)
            floor = float(sites[..., 1].min())
            contact = sites[..., 1] <= floor + CONTACT
            worst = (0.0, None, 0.0, 0.0)  # slide, site, start, end
            for p in range(sites.shape[1]):  # a loop over sites, not frames
                slide, start, end = _largest_slide(sites[:, p, :], contact[:, p], int(np.ceil(MIN_CONTACT * rate)))
                if slide > worst[0]:
                    worst = (slide, p, times[start], times[end])
            slide, site, start, end = worst
            if site is None or slide <= limit:
                continue
            yield self.diagnostic(
                f"`{skeleton.site_names[site]}` slides {number(slide * 100, 1)} cm over the floor between {number(start, 2)} s and "
                f"{number(end, 2)} s of `{motion.name}`, while it touches it",
                getattr(motion, "expression", None) or checked.span,
                label="made here",
                help="match the stride to the steps (`stride`), blend clips of one gait and phase, or crossfade where the support changes",
            )


def _largest_slide(points: np.ndarray, touching: np.ndarray, shortest: int = 1) -> tuple[float, int, int]:
    """(largest horizontal distance from a contact's first frame, that contact's first
    and last frame) over the runs of ``touching`` frames at least ``shortest`` long."""
    edges = np.diff(np.concatenate([[0], touching.astype(np.int8), [0]]))
    starts, ends = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)
    short = (ends - starts) < shortest
    for a, b in zip(starts[short].tolist(), ends[short].tolist()):  # a loop over contacts, not frames
        touching = touching.copy() if touching.base is not None else touching
        touching[a:b] = False
    if not touching.any():
        return 0.0, 0, 0
    edges = np.diff(np.concatenate([[0], touching.astype(np.int8), [0]]))
    starts, ends = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1) - 1
    run = np.cumsum(edges[:-1] == 1) - 1  # the run each frame belongs to (where touching)
    anchor = points[starts[np.clip(run, 0, None)]]
    distance = np.where(touching, np.hypot(points[:, 0] - anchor[:, 0], points[:, 2] - anchor[:, 2]), 0.0)
    best = int(np.argmax(distance))
    r = int(run[best])
    return float(distance[best]), int(starts[r]), int(ends[r])
