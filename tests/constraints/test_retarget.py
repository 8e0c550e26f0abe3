"""Retargeting through a joint map: `retarget(M, TARGET = SOURCE, ...)` moves a motion
onto another skeleton (here the H-Anim LOA-1 figure: other proportions, other DOF
orders, another toe joint) and solves its constraints again there."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import vhdsl
from vhdsl.ir import rotations as rot
from vhdsl.semantic import analyze_text

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "examples" / "walk_hanim.vh"


@pytest.fixture(scope="module")
def model():
    return vhdsl.load(EXAMPLE)


def _inner(motion):
    """The constrained motion under a top-level composed wrapper."""
    while not hasattr(motion, "constraints") and getattr(motion, "operands", ()):
        motion = motion.operands[0]
    return motion


def test_the_planted_feet_stay_planted_on_the_other_skeleton(model):
    moved = _inner(model.motion("stroll_loa1"))
    assert moved.skeleton.name == "HAnimLOA1"
    plants = [c for c in moved.constraints if c.kind == "plant"]
    assert len(plants) == 5
    times = np.arange(0.0, moved.duration + 1e-9, 0.01)  # 100 fps
    q = model.motion("stroll_loa1").values_at(times)
    fk = moved.skeleton.forward(q)
    unsolved = moved.base.values_at(times)
    fk0 = moved.skeleton.forward(unsolved)
    drift = 0.0
    for c in plants:
        inside = (times >= c.start - 1e-9) & (times <= c.end + 1e-9)
        if c.target_kind == "joint":
            p = fk.positions[inside, moved.skeleton.joint_index(c.target)]
            p0 = fk0.positions[inside, moved.skeleton.joint_index(c.target)]
        else:
            i = moved.skeleton.site_names.index(c.target)
            j = int(moved.skeleton.site_joint[i])
            p = fk.positions[inside, j] + fk.rotations[inside, j] @ moved.skeleton.site_offsets[i]
            p0 = fk0.positions[inside, j] + fk0.rotations[inside, j] @ moved.skeleton.site_offsets[i]
        assert np.linalg.norm(p - p[0], axis=1).max() <= 1e-4, c.target
        drift = max(drift, np.linalg.norm(p0 - p0[0], axis=1).max())
    assert drift > 1e-3  # the retargeted motion alone slides: the plants were solved again


def test_rotations_are_carried_over_as_rotations(tmp_path):
    text = """use humanoid
use hanim_loa1
use "walk.vh"

motion walk_loa1 of HAnimLOA1 {
    from retarget(walk, l_metatarsophalangeal_2 = l_midtarsal, r_metatarsophalangeal_2 = r_midtarsal)
}
"""
    (tmp_path / "walk.vh").write_text((ROOT / "examples" / "walk.vh").read_text(encoding="utf-8"), encoding="utf-8")
    (tmp_path / "main.vh").write_text(text, encoding="utf-8")
    model = vhdsl.load(tmp_path / "main.vh")
    moved, walk = model.motion("walk_loa1"), model.motion("walk")
    target, source = moved.skeleton, walk.skeleton
    t = np.linspace(0.0, walk.duration, 45)
    qt, qs = moved.values_at(t), walk.values_at(t)
    for name in ("l_shoulder", "r_hip", "l_knee", "vl5", "skullbase"):
        ts = [d for d in target.joints[target.joint_index(name)].dofs if target.dof_kind[d] == "rotation"]
        ss = [d for d in source.joints[source.joint_index(name)].dofs if source.dof_kind[d] == "rotation"]
        rt = rot.dof_rotation(np.array(target.dof_axis[ts]), qt[:, ts])
        rs = rot.dof_rotation(np.array(source.dof_axis[ss]), qs[:, ss])
        assert np.abs(rt - rs).max() <= 1e-9, name
    # ... although the LOA-1 ball joints order their DOFs otherwise (rx, ry, rz against the
    # Humanoid's rx, rz, ry): decomposed, not copied angle by angle
    order = lambda sk: [sk.dof_names[d].split(".")[1] for d in sk.joints[sk.joint_index("l_shoulder")].dofs]  # noqa: E731
    assert order(target) != order(source)
    # the root's translation is scaled by the pelvis heights
    ty_t, ty_s = qt[:, target.dof_index("humanoid_root.ty")], qs[:, source.dof_index("humanoid_root.ty")]
    scale = moved.options["scale"]
    assert scale != pytest.approx(1.0, abs=1e-3)
    assert np.abs(ty_t - scale * ty_s).max() <= 1e-12
    # a joint the source lacks (LOA-1's sacroiliac) stays at rest
    assert np.abs(qt[:, target.joints[target.joint_index("sacroiliac")].dofs]).max() == 0.0


ROBOT = """use humanoid
skeleton Robot {
    joint base root {
        at (0, 0.9, 0) m
        dof tx, ty, tz, ry
        segment trunk { length 0.5 m; direction (0, 1, 0) }
    }
    joint hip_l of base {
        at (0.1, 0, 0) m
        dof rx [-90 deg, 90 deg]
        segment thigh_l { length 0.42 m; direction (0, -1, 0) }
    }
    joint knee_l of hip_l {
        at (0, -0.42, 0) m
        dof rx [0 deg, 140 deg]
        segment shank_l {
            length 0.42 m
            direction (0, -1, 0)
            site foot_l at end
        }
    }
}
motion swing of Humanoid {
    duration 1 s
    key 0 s { l_hip.rx = -20 deg; l_knee.rx = 10 deg }
    key 1 s { l_hip.rx = 20 deg; l_knee.rx = 40 deg }
}
motion swing_planted of Humanoid {
    from swing

    plant l_talocrural from 0 s to 1 s
}
"""


def _codes(text):
    program, diagnostics, _ = analyze_text(text, "case.vh")
    return [d.code for d in diagnostics], diagnostics


def test_a_constraint_without_an_image_is_an_error_with_its_span():
    codes, diagnostics = _codes(ROBOT + "motion robot of Robot { from retarget(swing_planted, hip_l = l_hip, knee_l = l_knee) }\n")
    assert "VH437" in codes
    found = next(d for d in diagnostics if d.code == "VH437")
    assert "l_talocrural" in found.message and found.span is not None and found.labels


def test_a_mapped_robot_keeps_the_plant(tmp_path):
    text = ROBOT + "motion robot of Robot {\n    from retarget(swing_planted, hip_l = l_hip, knee_l = l_knee, foot_l = l_talocrural)\n}\n"
    codes, diagnostics = _codes(text)
    assert codes == [], [d.message for d in diagnostics]
    path = tmp_path / "robot.vh"
    path.write_text(text, encoding="utf-8")
    model = vhdsl.load(path)
    robot = model.motion("robot")
    sk = robot.skeleton
    t = np.linspace(0.0, 1.0, 101)
    fk = sk.forward(robot.values_at(t))
    i = sk.site_names.index("foot_l")
    p = fk.positions[:, int(sk.site_joint[i])] + fk.rotations[:, int(sk.site_joint[i])] @ sk.site_offsets[i]
    assert np.linalg.norm(p - p[0], axis=1).max() <= 1e-4
    q = robot.values_at(t)
    assert (q >= sk.dof_limits[:, 0]).all() and (q <= sk.dof_limits[:, 1]).all()


def test_a_pair_naming_nothing_is_an_error():
    codes, _ = _codes(ROBOT + "motion robot of Robot { from retarget(swing, hip_l = l_hipp) }\n")
    assert "VH101" in codes


DEEPER = """use humanoid
use hanim_loa1
use "walk.vh"

motion walk_planted of Humanoid {
    from walk

    plant l_talocrural from 60 % to 90 %
}

motion twice_slow of HAnimLOA1 {
    from retarget(walk_planted repeat 2 speed 50 %, l_metatarsophalangeal_2 = l_midtarsal)
}

motion mirrored of HAnimLOA1 {
    from retarget(mirror walk_planted, l_metatarsophalangeal_2 = l_midtarsal)
}
"""


def test_constraints_inside_a_deeper_expression_are_carried_over(tmp_path):
    (tmp_path / "walk.vh").write_text((ROOT / "examples" / "walk.vh").read_text(encoding="utf-8"), encoding="utf-8")
    (tmp_path / "main.vh").write_text(DEEPER, encoding="utf-8")
    program, diagnostics, _ = analyze_text(DEEPER, str(tmp_path / "main.vh"))
    # Through speed and repeat: carried. Through mirror: said, as a warning.
    found = [d for d in diagnostics if d.code == "VH438"]
    assert len(found) == 1 and "mirror" in found[0].message and found[0].labels
    model = vhdsl.load(tmp_path / "main.vh")
    walk = model.motion("walk_planted")
    solved = _inner(model.motion("twice_slow"))
    plants = [c for c in solved.constraints if c.kind == "plant"]
    d = walk.duration
    # 60-90 % of each of the two cycles, played at half speed: twice the times.
    expected = sorted((2 * (k * d + 0.6 * d), 2 * (k * d + 0.9 * d)) for k in range(2))
    assert np.allclose(sorted((c.start, c.end) for c in plants), expected)
    assert all(c.target == "l_talocrural" for c in plants)
    motion = model.motion("twice_slow")
    sk = motion.skeleton
    times = np.arange(0.0, motion.duration + 1e-9, 0.01)
    fk = sk.forward(motion.values_at(times))
    unsolved = sk.forward(solved.base.values_at(times))
    j = sk.joint_index("l_talocrural")
    drift = 0.0
    for c in plants:
        inside = (times >= c.start - 1e-9) & (times <= c.end + 1e-9)
        p = fk.positions[inside, j]
        assert np.linalg.norm(p - p[0], axis=1).max() <= 1e-4
        p0 = unsolved.positions[inside, j]
        drift = max(drift, np.linalg.norm(p0 - p0[0], axis=1).max())
    assert drift > 1e-3  # unsolved on LOA-1 the ankle slides: the plants were solved again
