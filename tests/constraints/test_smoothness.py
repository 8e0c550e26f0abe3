"""The displacement is smooth (issue 11): no second-difference spike in any DOF beyond
the original motion's.

For every constrained motion of the examples and a hostile set of our own, sampled at
100 fps (dt = 0.01 s), for every DOF d:

    max |Δ² result_d|  ≤  max |Δ² original_d|  +  dt² · Σ_l max_k |Δ² c_{l,k,d}| / h_l²

The right-hand term is the displacement's own curvature bound: ω is a sum of uniform
cubic B-splines, whose second derivative between knots is bounded by the control
points' second differences over h², and a C² function's second difference at step dt
is at most dt² · max |ω''| (docs/ir.md, "Smoothness"). So the result may only have the
original's spikes (a slerp key's corner, a constraint's required corner the spline
follows) and the spline's bounded curvature, and nothing from ⊕'s decomposition, the
last per-sample step or the clipping into the limits. The displacement spline itself
is checked to be C² by its third differences (piecewise constant ω''' between knots).

Before this session's fit (Lee & Shin's weighted-average fit, knots at half the grid
spacing, every DOF fitted at every constrained frame), walk_retargeted's arm broke the
first bound by 1.75 rad (its l_shoulder.ry had |Δ²| 2.17 rad at the reach's first
frame, against 0.0 in the source).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import vhdsl

ROOT = Path(__file__).resolve().parents[2]
DT = 0.01

HOSTILE = """use humanoid
use "walk.vh"

// A reach that switches on and off within a fifth of the cycle, far from the source's
// hand, while the right foot is planted and then handed over to its toe.
motion hostile of Humanoid {
    from walk

    plant r_talocrural from 0.1 s to 0.4 s
    plant r_forefoot_tip from 0.4 s to 0.5 s
    reach l_hand_tip to skullbase + (0.15 H, 0.05 H, 0.1 H) from 60 % to 80 % moving chain l_shoulder to l_radiocarpal
}
"""


def _curvature_bounds(motion):
    """(Σ_l max |Δ²c|/h², Σ_l max |Δ³c|/h³) per DOF: bounds of |ω''| and |ω'''|."""
    d2 = np.zeros(len(motion.skeleton.dofs))
    d3 = np.zeros_like(d2)
    for level in motion.displacement.levels:
        c = level.control
        if level.periodic:
            c = np.concatenate([c, c[:3]])
        if len(c) >= 3:
            d2 += np.abs(np.diff(c, 2, axis=0)).max(axis=0) / level.h**2
        if len(c) >= 4:
            d3 += np.abs(np.diff(c, 3, axis=0)).max(axis=0) / level.h**3
    return d2, d3


def _constrained(model):
    return [model.motion(n) for n in model.motion_names if getattr(model.motion(n), "constraints", ())]


CASES = [
    ("gymnastics.vh", {"height": 1.5}),
    ("gymnastics.vh", {"height": 1.75}),
    ("gymnastics.vh", {"height": 1.9}),
    ("walk_retargeted.vh", None),
    ("walk_hanim.vh", None),
    ("hostile", None),
]


@pytest.fixture(scope="module")
def hostile_path(tmp_path_factory):
    folder = tmp_path_factory.mktemp("hostile")
    (folder / "walk.vh").write_text((ROOT / "examples" / "walk.vh").read_text(encoding="utf-8"), encoding="utf-8")
    (folder / "hostile.vh").write_text(HOSTILE, encoding="utf-8")
    return folder / "hostile.vh"


@pytest.mark.parametrize("name, params", CASES, ids=[f"{n}-{p}" for n, p in CASES])
def test_no_second_difference_spike_beyond_the_original(name, params, hostile_path):
    path = hostile_path if name == "hostile" else ROOT / "examples" / name
    model = vhdsl.load(path, params=params or {})
    motions = [m for m in _constrained(model) if m.displacement is not None]
    assert motions
    for motion in motions:
        sample = motion.sample(fps=100)
        result, original = sample.values, motion.base.values_at(sample.times)
        d2_result = np.abs(np.diff(result, 2, axis=0)).max(axis=0)
        d2_original = np.abs(np.diff(original, 2, axis=0)).max(axis=0)
        curvature, jerk = _curvature_bounds(motion)
        allowed = d2_original + DT * DT * curvature + 1e-9
        names = motion.skeleton.dof_names
        worst = int(np.argmax(d2_result - allowed))
        assert (d2_result <= allowed).all(), (
            f"{motion.name}: {names[worst]} |Δ²| {d2_result[worst]:.4g} > original {d2_original[worst]:.4g} + spline {DT * DT * curvature[worst]:.4g}"
        )
        # The displacement is C²: its third differences stay within dt³ max |ω'''|.
        omega = motion.displacement(np.round(sample.times, 12) % motion.duration if motion.loop else sample.times)
        d3 = np.abs(np.diff(omega, 3, axis=0)).max(axis=0)
        assert (d3 <= DT**3 * jerk + 1e-9).all(), names[int(np.argmax(d3 - DT**3 * jerk))]


def test_the_hostile_constraints_hold(hostile_path):
    model = vhdsl.load(hostile_path)
    motion = model.motion("hostile")
    sample = motion.sample(fps=100)
    sk = motion.skeleton
    for c in motion.constraints:
        inside = (sample.times >= c.start - 1e-9) & (sample.times <= c.end + 1e-9)
        fk = sk.forward(sample.values[inside])
        joint, offset = sk.point(c.target, c.target_kind)
        p = fk.positions[:, joint] + fk.rotations[:, joint] @ offset
        if c.kind == "plant":
            assert np.linalg.norm(p - p[0], axis=1).max() <= 1e-4, c.target
        else:
            anchor, a_off = sk.point(c.anchor, c.anchor_kind)
            goal = fk.positions[:, anchor] + fk.rotations[:, anchor] @ a_off + c.point
            assert np.linalg.norm(p - goal, axis=1).max() <= 1e-4, c.target
    limits = sk.dof_limits
    assert (sample.values >= limits[:, 0]).all() and (sample.values <= limits[:, 1]).all()
