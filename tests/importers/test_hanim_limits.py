"""H-Anim import: whether a motion is inside a joint's limits, at and away from gimbal lock
(vhdsl/importers/hanim_limits.py, used by hanim.py's DOF rule).

The decision is made in rotation space: a key is inside when some angles inside the
limit box compose to a rotation within the file's rounding of it. So:

* vhc's own output of a motion that sits exactly at gimbal lock (the stdlib shoulder's
  rx-rz-ry with rz = 90°) with an outer angle at its limit, on both mirrored sides,
  X3D and VRML97 H-Anim 1.1, imports back with its limits, its keys inside them and
  its orientations kept;
* the same file with a limit tightened in the file so that the motion really leaves it
  by 0.5° or 0.01° (far above the 6-decimal rounding, ~2e-6 rad) drops the limits with
  the note, at lock (the outer angles' split, or the middle angle) and away from it;
* the tolerance comes from the digits written.
"""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

from tests.importers.test_hanim_import import assert_same_limits, source_of

# rx-rz-ry shoulders (stdlib/humanoid.vh): rz = 90 deg is gimbal lock. The 1 s key sits
# there with rx and ry both at a limit (60 and -70 deg: a corner of the box); the 2 s key
# has ry at its limit away from lock.
LOCK = """use humanoid

motion lock of Humanoid {
    duration 4 s
    once
    interpolate slerp

    key 0 s { l_shoulder.rx = 0 deg;   l_shoulder.rz = 0 deg;  l_shoulder.ry = 0 deg;   r_shoulder.rx = 0 deg;   r_shoulder.rz = 0 deg;  r_shoulder.ry = 0 deg }
    key 1 s { l_shoulder.rx = 60 deg;  l_shoulder.rz = 90 deg; l_shoulder.ry = -70 deg; r_shoulder.rx = 60 deg;  r_shoulder.rz = 90 deg; r_shoulder.ry = -70 deg }
    key 2 s { l_shoulder.rx = 0 deg;   l_shoulder.rz = 45 deg; l_shoulder.ry = -70 deg; r_shoulder.rx = 0 deg;   r_shoulder.rz = 45 deg; r_shoulder.ry = -70 deg }
    key 3 s { l_shoulder.rx = -30 deg; l_shoulder.rz = 80 deg; l_shoulder.ry = 0 deg;   r_shoulder.rx = -30 deg; r_shoulder.rz = 80 deg; r_shoulder.ry = 0 deg }
    key 4 s { l_shoulder.rx = 0 deg;   l_shoulder.rz = 0 deg;  l_shoulder.ry = 0 deg;   r_shoulder.rx = 0 deg;   r_shoulder.rz = 0 deg;  r_shoulder.ry = 0 deg }
}
"""
SHOULDERS = ("l_shoulder", "r_shoulder")


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    """{suffix: (the original .vh, the file vhc wrote)} for X3D XML and VRML97 H-Anim 1.1."""
    from vhdsl.cli import main

    folder = tmp_path_factory.mktemp("lock")
    source = folder / "lock.vh"
    source.write_text(LOCK, encoding="utf-8")
    out = {}
    for suffix, extra in ((".x3d", []), (".wrl", ["--vrml-hanim"])):
        target = folder / f"lock{suffix}"
        assert main(["compile", str(source), "-o", str(target), *extra]) == 0
        out[suffix] = (source, target)
    return out


def imported(path, text=None):
    """(module text, the loaded motion) of ``path`` (or of ``text`` written beside it)."""
    import vhdsl
    from vhdsl.importers import hanim

    if text is not None:
        path = path.with_name(path.stem + "-edited" + path.suffix)
        path.write_text(text, encoding="utf-8")
    module, diagnostics = hanim.to_text(source_of(path))
    assert module is not None and not [d for d in diagnostics if d.is_error], diagnostics
    vh = path.with_suffix(".vh")
    vh.write_text(module, encoding="utf-8")
    return module, vhdsl.load(vh).motion("lock")


def dropped(module: str) -> set:
    return set(re.findall(r"joint (\w+): its motions go outside its own llimit/ulimit", module))


def assert_keys_inside(module: str, sk):
    """Every shoulder value the imported keys hold is inside its DOF's limits (the text
    of both is rounded the same way, so a key at its limit compares equal)."""
    count = 0
    for joint, dof, value in re.findall(r"\b(l_shoulder|r_shoulder)\.(r[xyz]) = (-?[0-9.]+) rad", module):
        lo, hi = sk.dof_limits[sk.dof_names.index(f"{joint}.{dof}")]
        assert lo <= float(value) <= hi, (joint, dof, value, lo, hi)
        count += 1
    assert count == 2 * 3 * 5  # both shoulders, three DOFs, five keys


def world_rotations(motion, times, joint):
    sk = motion.skeleton
    return sk.forward(motion.sample(times=times).values).rotations[:, sk.joint_index(joint)]


@pytest.mark.parametrize("suffix", [".x3d", ".wrl"])
def test_own_output_at_exact_gimbal_lock_keeps_its_limits_on_both_sides(written, suffix):
    import vhdsl

    source, target = written[suffix]
    module, motion = imported(target)
    assert dropped(module) == set(), module[:2000]
    original = vhdsl.load(source).motion("lock")
    assert_same_limits(original.skeleton, motion.skeleton, target)
    sk = motion.skeleton
    for joint in SHOULDERS:
        dofs = sk.joints[sk.joint_index(joint)].dofs
        assert [sk.dof_names[d].split(".")[1] for d in dofs] == ["rx", "rz", "ry"], (joint, "the order the motion fits in")
    # every imported key inside its limits, and the orientations kept to the file's rounding
    assert_keys_inside(module, sk)
    times = np.array([0.0, 1.0, 2.0, 3.0])
    for joint in SHOULDERS:
        a, b = world_rotations(original, times, joint), world_rotations(motion, times, joint)
        turn = np.arccos(np.clip((np.trace(np.swapaxes(a, 1, 2) @ b, axis1=1, axis2=2) - 1) / 2, -1, 1))
        assert turn.max() < 1e-5, (joint, turn)  # 6-decimal axis-angle keys, arccos of ~1


def tightened(text: str, joint: str, field: str, axis: int, value: float) -> str:
    """``text`` (X3D XML or VRML97) with ``joint``'s ``field`` (llimit/ulimit) number
    ``axis`` (0 x, 1 y, 2 z) set to ``value`` rad."""
    if "<HAnimJoint" in text:
        pattern = re.compile(r"(DEF='hanim_%s'[^>]*? %s=')([^']*)(')" % (joint, field))
    else:
        pattern = re.compile(r"(DEF hanim_%s Joint \{.*?\n\s*%s \[ )([^\]]*?)( \])" % (joint, field), re.S)
    found = pattern.search(text)
    assert found, (joint, field)
    numbers = found.group(2).split()
    numbers[axis] = repr(value)
    return text[: found.start(2)] + " ".join(numbers) + text[found.end(2) :]


# (what is tightened, for the left and the right shoulder: (field, axis, value(δ)));
# the right shoulder's rz and ry turn about -z and -y, so its file limits are negated
CASES = {
    # at lock only rx − ry (left) / rx + ry (right, in the file's axes) is fixed, modulo
    # a turn: 130 deg at the 1 s key (rx 60, ry at its -70 limit). With rx in
    # [-90, 60 − δ] deg no split inside the limits makes it (the shoulder's own rx range
    # is so wide that a split a whole turn away always fits: it is narrowed to -90 here)
    "at lock, the outer angles' split": (
        (("llimit", 0, lambda d: math.radians(-90)), ("ulimit", 0, lambda d: math.radians(60) - d)),
        (("llimit", 0, lambda d: math.radians(-90)), ("ulimit", 0, lambda d: math.radians(60) - d)),
    ),
    # the middle angle itself is a quarter turn, δ beyond its new limit
    "at lock, the middle angle": ((("ulimit", 2, lambda d: math.pi / 2 - d),), (("llimit", 2, lambda d: -(math.pi / 2 - d)),)),
    # the 1 s and 2 s keys have ry at -70 deg (the right one +70 deg about -y)
    "away from lock": ((("llimit", 1, lambda d: math.radians(-70) + d),), (("ulimit", 1, lambda d: math.radians(70) - d),)),
}


@pytest.mark.parametrize("delta_deg", [0.0, 0.01, 0.5])
@pytest.mark.parametrize("case", sorted(CASES))
@pytest.mark.parametrize("suffix", [".x3d", ".wrl"])
def test_a_motion_really_outside_its_limits_drops_them(written, suffix, case, delta_deg):
    """δ = 0: the tightened limit is where the motion goes (a key exactly at it, the
    file's rounding either side): kept. δ = 0.01° (1.7e-4 rad, ~80 × the rounding) or
    0.5° beyond: dropped, for that shoulder alone, and the motion kept as written."""
    _, target = written[suffix]
    original = target.read_text(encoding="utf-8")
    delta = math.radians(delta_deg)
    for side, joint in enumerate(SHOULDERS):
        text = original
        for field, axis, value in CASES[case][side]:
            text = tightened(text, joint, field, axis, value(delta))
        module, motion = imported(target, text)
        sk = motion.skeleton
        limits = np.array([sk.dof_limits[d] for d in sk.joints[sk.joint_index(joint)].dofs])
        if delta_deg == 0:
            assert dropped(module) == set(), (case, joint, module[:1500])
            assert np.isfinite(limits).all()
            assert_keys_inside(module, sk)
        else:
            assert dropped(module) == {joint}, (case, joint, module[:1500])
            assert not np.isfinite(limits).any()


def test_the_tolerance_is_the_written_digits():
    from vhdsl.importers import hanim_limits

    assert hanim_limits.rounding("0 -1 0 1.22173, 0.006181 -0.999942 0.008829 1.221654") == pytest.approx(5e-7)
    assert hanim_limits.rounding("0 0 1 0") == 0.0
    assert hanim_limits.rounding("1.5e-07 0.25") == pytest.approx(5e-9)
    assert hanim_limits.rounding("3.141592653589793") == pytest.approx(5e-16)
    # a 6-decimal SFRotation: the angle by 5e-7 and the axis by √3·5e-7 (twice that in the turn)
    assert hanim_limits.tolerance(5e-7, 0.0) == pytest.approx((1 + 2 * math.sqrt(3)) * 5e-7, rel=1e-6)


@pytest.mark.parametrize("sign", [1, -1])
def test_inside_at_exact_lock_finds_the_split_inside_the_limits(sign):
    """Rx(a)·Rz(±π/2)·Ry(c) depends on a ∓ c alone; the decomposition puts the whole turn
    in a (70° > its 60° limit), yet a = 0, c = ∓70° is inside. 0.5° more is not."""
    from vhdsl.hanim.rotations import euler
    from vhdsl.importers import hanim_limits

    axes = (0, 2, 1)
    lo, hi = np.radians([-90, -180, -70]), np.radians([60, 180, 90])
    if sign < 0:
        lo, hi = np.radians([-90, -180, -90]), np.radians([60, 180, 70])
    # a ∓ c = 70° (inside); 130.5° (the box reaches 130°, and 130.5 − 360 = −229.5 is
    # below its −180°: no split a whole turn away either)
    wanted = np.radians([[0.0, sign * 90.0, -sign * 70.0], [60.5, sign * 90.0, -sign * 70.0]])
    turns = hanim_limits.turns_about(axes, wanted)
    assert not ((euler(turns[:1], axes) <= hi) & (euler(turns[:1], axes) >= lo)).all()  # the decomposition: a = 70°
    angles, far, free = hanim_limits.inside(turns, axes, lo, hi)
    assert (angles >= lo).all() and (angles <= hi).all()
    assert far[0] < 1e-12 and free.max() < 1e-12
    assert np.abs(hanim_limits.turns_about(axes, angles[:1]) - turns[:1]).max() < 1e-12
    assert math.radians(0.4) < far[1] <= math.radians(0.5) + 1e-12  # the nearest in-limit rotation
    assert hanim_limits.beyond(turns[:1], axes, lo, hi, 2.3e-6) <= 0 < hanim_limits.beyond(turns, axes, lo, hi, 2.3e-6)
