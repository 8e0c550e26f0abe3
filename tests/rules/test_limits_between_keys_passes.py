"""VH422 samples a motion in passes of key intervals (bounded memory for a million
keys): the findings do not depend on how many intervals one pass takes, and a
linear motion is checked at its key times only (exact: it cannot leave its limits
between them)."""

from __future__ import annotations

import random

import pytest

import vhdsl.rules.motion.limits_between_keys as rule
from vhdsl.rules.base import Context
from vhdsl.rules.config import Config
from vhdsl.semantic.loader import analyze_text


def motions(seed: int, kinds=("bspline", "slerp", "linear", "step")):
    rng = random.Random(seed)
    for _ in range(40):
        kind = rng.choice(kinds)
        times = sorted(rng.sample(range(0, 400), rng.randrange(2, 14)))
        keys = "".join(
            f"  key {t / 100} s {{ a.rx = {rng.uniform(-79.9, 79.9):.2f} deg; a.ry = {rng.uniform(-44.9, 44.9):.1f} deg; b.rx = {rng.uniform(-29.9, 129.9):.1f} deg }}\n"
            for t in times
        )
        yield (
            "skeleton S { joint a root { at (0, 1, 0) m; dof rx [-80 deg, 80 deg], ry [-45 deg, 45 deg], rz [-10 deg, 10 deg] }\n"
            "  joint b of a { at (0.1, 0, 0) m; dof rx [-30 deg, 130 deg] } }\n"
            f"motion m of S {{\n  duration {times[-1] / 100 + rng.choice([0, 0.5])} s\n  interpolate {kind}\n  {rng.choice(['loop', 'once'])}\n{keys}}}\n"
        )


def findings(text: str):
    program, _, sources = analyze_text(text, "r.vh")
    assert program is not None
    return [(d.message, d.span) for d in rule.LimitsBetweenKeys().check(Context(program, sources, Config(), "r.vh"))]


def test_findings_do_not_depend_on_the_pass_size(monkeypatch):
    texts = list(motions(3))
    whole = [findings(t) for t in texts]
    assert sum(map(len, whole)) > 10  # the curves do overshoot
    monkeypatch.setattr(rule, "INTERVALS_PER_PASS", 1)
    assert [findings(t) for t in texts] == whole


@pytest.mark.parametrize("kind", ["linear", "step"])
def test_linear_and_step_motions_never_leave_their_limits_between_keys(kind):
    assert all(findings(t) == [] for t in motions(4, kinds=(kind,)))


def test_a_long_cubic_motion_is_checked_in_bounded_memory():
    import resource

    keys = "".join(f"  key {i / 10} s {{ a.rx = {(-1) ** i * 79} deg }}\n" for i in range(40_000))
    text = "skeleton S { joint a root { at (0, 1, 0) m; dof rx [-80 deg, 80 deg] } }\nmotion m of S {\n  duration 4000 s\n  interpolate bspline\n" + keys + "}\n"
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    found = findings(text)
    grown_mb = (resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before) / 1024
    assert len(found) == 1 and "a.rx" in found[0][0]
    assert grown_mb < 400  # a loose bound: the file's AST and IR included
