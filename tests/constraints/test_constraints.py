"""Constraints and the hierarchical displacement map (issue 11; the IK solver's own
tests are tests/ir/test_ik.py).

The numbers asked by the issue: gymnastics at 1.5 m and 1.9 m keeps each planted ankle
within 1 mm over its interval at 100 fps and never leaves a DOF's limits; every example
constraint holds within 1e-4 m at every sampled frame; the displacement adds no
second-difference spike beyond the original motion's.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import vhdsl
from tests.helpers import world_point
from vhdsl.semantic import analyze_text

ROOT = Path(__file__).resolve().parents[2]
GYMNASTICS = ROOT / "examples" / "gymnastics.vh"
HAND_SOLVED = Path(__file__).parent / "gymnastics_hand_solved.vh"


_positions = world_point


@pytest.fixture(scope="module", params=[1.5, 1.9])
def gymnastics(request):
    model = vhdsl.load(GYMNASTICS, params={"height": request.param})
    return model, model.motion("gymnastics")


def test_planted_ankles_stay_within_a_millimetre(gymnastics):
    model, motion = gymnastics
    sample = motion.sample(fps=100)
    planted = [c for c in motion.constraints if c.kind == "plant"]
    assert {c.target for c in planted} == {"l_talocrural", "r_talocrural"}
    for c in planted:
        inside = (sample.times >= c.start) & (sample.times <= c.end)
        p = _positions(model.skeleton(), sample.values[inside], c.target, c.target_kind)
        spread = np.linalg.norm(p - p[0], axis=1).max()
        assert spread <= 1e-3, f"{c.target} moves {spread * 1000:.3f} mm"
        assert spread <= 1e-4  # and the constraint itself holds within 1e-4 m


def test_no_dof_leaves_its_limits(gymnastics):
    model, motion = gymnastics
    q = motion.sample(fps=100).values
    limits = model.skeleton().dof_limits
    assert (q >= limits[:, 0]).all() and (q <= limits[:, 1]).all()
    # The source leaves them (slerp takes a shoulder past 90 deg between keys): the
    # solver brought it back, it did not just start inside.
    base = motion.base.sample(fps=100).values
    assert ((base < limits[:, 0] - 1e-3) | (base > limits[:, 1] + 1e-3)).any()


def test_the_squat_lowers_the_pelvis_with_the_height(gymnastics):
    model, motion = gymnastics
    height = model.skeleton().height
    root_ty = motion.sample(times=[9.0]).values[0, model.skeleton().dof_index("humanoid_root.ty")]
    # 39 cm for the 1.75 m figure (the hand-solved offset), scaled with the height.
    assert root_ty == pytest.approx(-0.39 * height / 1.75, abs=0.01)


def test_no_second_difference_spike_beyond_the_hand_solved_original():
    model = vhdsl.load(GYMNASTICS)
    motion = model.motion("gymnastics")
    sample = motion.sample(fps=100)
    original = vhdsl.load(HAND_SOLVED).motion("gymnastics").sample(fps=100).values
    d2_new = np.abs(np.diff(sample.values, 2, axis=0))
    d2_old = np.abs(np.diff(original, 2, axis=0)).max(axis=0)
    rotation = np.array([k == "rotation" for k in model.skeleton().dof_kind])
    worst = d2_new.max(axis=0)
    assert (worst[rotation] <= d2_old[rotation] * 1.05 + 1e-7).all(), np.flatnonzero(worst > d2_old * 1.05 + 1e-7)
    # The pelvis follows the legs: its largest second differences are where the slerped
    # legs themselves turn a corner (at a key), not anywhere the displacement put one.
    keys = motion.base.key_times()
    for d in np.flatnonzero(~rotation):
        if worst[d] < 1e-6:
            continue
        at = sample.times[1 + int(np.argmax(d2_new[:, d]))]
        assert np.abs(keys - at).min() <= 0.011, (model.skeleton().dof_names[d], at)


def test_every_example_constraint_holds_at_every_sampled_frame():
    checked = 0
    for path in sorted((ROOT / "examples").glob("*.vh")):
        model = vhdsl.load(path)
        for name in model.motion_names:
            motion = model.motion(name)
            for c in getattr(motion, "constraints", ()):
                sample = motion.sample(fps=100)
                inside = (sample.times >= c.start - 1e-9) & (sample.times <= c.end + 1e-9)
                p = _positions(model.skeleton(motion.skeleton_name), sample.values[inside], c.target, c.target_kind)
                if c.kind == "plant":
                    # It stays where the edited motion has it at its start; that is
                    # where the source has it, unless another constraint acts then
                    # (a hand-off: the toe planted as the ankle's plant ends).
                    skeleton = model.skeleton(motion.skeleton_name)
                    goal = _positions(skeleton, motion.values_at(np.array([c.start])), c.target, c.target_kind)
                    error = np.linalg.norm(p - goal, axis=1)
                    handoff = any(o is not c and o.start - 1e-9 <= c.start <= o.end + 1e-9 for o in motion.constraints)
                    if not handoff:
                        source = _positions(skeleton, motion.base.values_at(np.array([c.start])), c.target, c.target_kind)
                        assert np.linalg.norm(goal - source) <= 1e-4, (path.name, c.target)
                elif c.kind == "floor":
                    error = np.maximum(-p[:, 1], 0.0)
                elif c.anchor is not None:
                    anchor = _positions(model.skeleton(motion.skeleton_name), sample.values[inside], c.anchor, c.anchor_kind)
                    error = np.linalg.norm(p - (anchor + c.point), axis=1)
                else:
                    error = np.linalg.norm(p - c.point, axis=1)
                assert error.max() <= 1e-4, f"{path.name}: {c.kind} {c.target} misses by {error.max()}"
                checked += 1
    assert checked >= 5  # gymnastics' two plants, walk_retargeted's two floors and reach


# ---------------------------------------------------------------------------- the language


def _check(text):
    program, diagnostics, _ = analyze_text(text, "case.vh")
    return program, diagnostics


def _solve(text):
    program, diagnostics = _check(text)
    assert program is not None, [d.message for d in diagnostics]
    from vhdsl.ir.model import solve_diagnostics

    return program, solve_diagnostics(program, diagnostics)


BASE = """use humanoid
motion lift of Humanoid {
    duration 1 s
    key 0 s { l_shoulder.rx = 0 deg }
    key 1 s { l_shoulder.rx = -90 deg }
}
"""


def test_a_derived_motion_without_constraints_is_its_source():
    program, diagnostics = _solve(BASE + "motion copy of Humanoid { from lift }\n")
    assert diagnostics == []
    from vhdsl.ir.model import solved_model

    model = solved_model(program)
    t = np.linspace(0, 1, 11)
    assert np.array_equal(model.motion("copy").values_at(t), model.motion("lift").values_at(t))


def test_a_reach_holds_and_the_rest_of_the_motion_is_kept():
    text = BASE + "motion reach of Humanoid {\n    from lift\n    reach l_hand_tip to (0.25, 1.3, 0.35) m at 0.5 s moving chain l_shoulder to l_radiocarpal\n}\n"
    program, diagnostics = _solve(text)
    assert [d.code for d in diagnostics] == []
    from vhdsl.ir.model import solved_model

    model = solved_model(program)
    motion = model.motion("reach")
    p = _positions(model.skeleton(), motion.values_at(np.array([0.5])), "l_hand_tip", "site")
    assert np.linalg.norm(p[0] - [0.25, 1.3, 0.35]) < 1e-6
    # Only the arm's DOFs move, and far from 0.5 s the motion is nearly its source.
    changed = np.abs(motion.values_at(np.linspace(0, 1, 21)) - model.motion("lift").values_at(np.linspace(0, 1, 21))).max(axis=0)
    arm = set(model.skeleton().joints[model.skeleton().joint_index("l_shoulder")].dofs) | set(model.skeleton().joints[model.skeleton().joint_index("l_elbow")].dofs) | set(model.skeleton().joints[model.skeleton().joint_index("l_radiocarpal")].dofs)
    assert all(changed[d] < 1e-12 for d in range(len(changed)) if d not in arm)


@pytest.mark.parametrize(
    "body, code",
    [
        ("from lift\n    reach l_hand_tip to (0, 3, 0) m at 0.5 s moving body except root translation", "VH435"),
        ("from lift\n    pin l_hand_tip at (0.3, 1.0, 0.3) m from 0.2 s to 0.6 s\n    pin l_hand_tip at (0.3, 1.0, -0.1) m from 0.4 s to 0.8 s moving chain l_shoulder to l_radiocarpal", "VH436"),
        ("from lift\n    reach l_hand_tip to (0, 1, 0) m at 0.5 s moving chain r_shoulder to r_elbow", "VH434"),
        ("from lift\n    duration 2 s", "VH453"),
        ("from lift\n    plant l_talocrural from 0.8 s to 0.2 s", "VH433"),
        ("from lift\n    plant l_talocrural from 0 s to 2 s", "VH433"),
        ("from lift\n    plant l_talocrural from 0 to 1 s", "VH110"),
        ("from lift\n    plant l_toe from 0 s to 1 s", "VH101"),
        ("from lifts", "VH450"),
        ("from lift\n    floor l_heel weight 0", "VH112"),
    ],
)
def test_bad_constraints_are_diagnosed_with_spans(body, code):
    text = BASE + "motion edited of Humanoid {\n    " + body + "\n}\n"
    program, diagnostics = _check(text)
    if program is not None and not diagnostics:
        _, diagnostics = _solve(text)
    codes = [d.code for d in diagnostics]
    assert code in codes, codes
    found = next(d for d in diagnostics if d.code == code)
    assert found.span is not None and found.span.path == "case.vh"


def test_motions_that_derive_from_each_other_are_a_cycle():
    _, diagnostics = _check("use humanoid\nmotion a of Humanoid { from b }\nmotion b of Humanoid { from a }\n")
    assert "VH451" in [d.code for d in diagnostics]


def test_a_failed_solve_is_an_error_of_check_and_load(tmp_path):
    path = tmp_path / "far.vh"
    path.write_text(BASE + "motion far of Humanoid {\n    from lift\n    reach l_hand_tip to (0, 3, 0) m at 0.5 s moving body except root translation\n}\n")
    with pytest.raises(vhdsl.CompileError):
        vhdsl.load(path)
    from vhdsl.cli import analyze_path

    _, diagnostics, _ = analyze_path(str(path), None)
    assert any(d.code == "VH435" and "away" in d.message for d in diagnostics)


# ---------------------------------------------------------------------------- VH422


def test_lint_finds_a_bspline_overshoot_between_keys(tmp_path):
    from vhdsl.rules.config import Config
    from vhdsl.rules.runner import lint_file

    path = tmp_path / "kick.vh"
    path.write_text(
        "use humanoid\nmotion kick of Humanoid {\n    duration 0.9 s\n    interpolate bspline\n"
        "    key 0 s { l_knee.rx = 0 deg }\n    key 0.3 s { l_knee.rx = 134 deg }\n"
        "    key 0.4 s { l_knee.rx = 134 deg }\n    key 0.9 s { l_knee.rx = 0 deg }\n}\n"
    )
    diagnostics, _ = lint_file(str(path), Config())
    found = [d for d in diagnostics if d.code == "VH422"]
    assert len(found) == 1 and "l_knee.rx" in found[0].message
    text = path.read_bytes()
    assert text[found[0].span.start : found[0].span.end].startswith(b"key 0.3 s")
    # a composed motion made of it overshoots too: reported at the key it comes from
    path.write_text(path.read_text() + "motion slow of Humanoid {\n    from kick speed 50 %\n}\n")
    diagnostics, _ = lint_file(str(path), Config())
    found = [d for d in diagnostics if d.code == "VH422" and "`slow`" in " ".join(label.message for label in d.labels)]
    assert len(found) == 1, [d.message for d in diagnostics]
    assert path.read_bytes()[found[0].span.start : found[0].span.end].startswith(b"key 0.")
    # the hand-solved gymnastics: slerp takes both shoulders past 90 deg
    diagnostics, _ = lint_file(str(HAND_SOLVED), Config())
    assert {d.message.split("`")[1] for d in diagnostics if d.code == "VH422"} == {"l_shoulder.ry", "r_shoulder.ry"}
    diagnostics, _ = lint_file(str(GYMNASTICS), Config())
    assert not [d for d in diagnostics if d.code == "VH422"]


def test_a_solved_motion_is_inside_its_limits_at_any_time():
    """Why VH422 does not sample a constrained motion: between the solver's grid frames
    too, at times of no grid, its values are inside the limits (clipped, and the
    finishing IK steps stay on them)."""
    model = vhdsl.load(ROOT / "examples" / "walk_retargeted.vh")
    motion = model.motion("walk_retargeted")
    assert hasattr(motion, "displacement")
    times = np.sort(np.random.default_rng(7).uniform(0.0, motion.duration, 1500))
    values = motion.values_at(times)
    limits = motion.skeleton.dof_limits
    assert (values >= limits[:, 0]).all() and (values <= limits[:, 1]).all()


def test_the_retargeted_walk_keeps_its_toes_out_of_the_floor_at_1_5_m():
    model = vhdsl.load(ROOT / "examples" / "walk_retargeted.vh", params={"height": 1.5})
    skeleton = model.skeleton()
    toes = [skeleton.site_names.index(n) for n in ("l_forefoot_tip", "r_forefoot_tip")]
    source = skeleton.forward(model.motion("walk").sample(fps=100).values).site_positions[:, toes, 1]
    edited = model.motion("walk_retargeted").sample(fps=100).values
    assert source.min() < -0.01  # the keys, written for 1.75 m, put the toes 1.6 cm into the floor
    assert skeleton.forward(edited).site_positions[:, toes, 1].min() >= -1e-9
    limits = skeleton.dof_limits
    assert (edited >= limits[:, 0]).all() and (edited <= limits[:, 1]).all()
    # a loop stays a loop: the displacement is periodic
    assert np.allclose(model.motion("walk_retargeted").values_at(np.array([0.0])), model.motion("walk_retargeted").values_at(np.array([1.1])), atol=1e-12)
