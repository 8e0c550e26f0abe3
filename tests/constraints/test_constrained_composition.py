"""Composition both ways (issues 11 and 12): a constrained motion used inside motion
expressions keeps what its constraints made of it, and a composed motion can be
constrained; across modules (`use`).

Each test holds an operation to its meaning: a sequence equals its first clip away
from the crossfade; a blend (1, 0) is its first motion; a mirror of a reach reaches the
mirrored point; the constraints of a composed motion hold at every sampled frame.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import vhdsl

CLIPS = """use humanoid

motion lift of Humanoid {
    duration 1 s
    key 0 s { l_shoulder.rx = 0 deg }
    key 1 s { l_shoulder.rx = -90 deg }
}

// a constrained motion: the lift, edited so that the hand reaches a point at 0.5 s
motion lift_reached of Humanoid {
    from lift

    reach l_hand_tip to (0.25, 1.3, 0.35) m at 0.5 s moving chain l_shoulder to l_radiocarpal
}
"""

MAIN = """use humanoid
use "clips.vh"

// constrained motions inside motion expressions (from a used module)
motion seq of Humanoid {
    from lift_reached then lift crossfade 0.2 s
}

motion mirrored of Humanoid {
    from mirror lift_reached
}

motion blended of Humanoid {
    from blend(lift_reached 1, lift 0)
}

// a composed motion, constrained: both feet stay, the hand reaches in the second cycle
motion twice of Humanoid {
    from lift repeat 2 carry none

    plant l_talocrural from 0 s to 2 s
    plant r_talocrural from 0 s to 2 s moving root translation
    reach l_hand_tip to (0.25, 1.3, 0.35) m at 1.5 s moving chain l_shoulder to l_radiocarpal
}

// and that one composed again: mirrored and slowed down
motion twice_mirrored of Humanoid {
    from mirror twice speed 50 %
}
"""

GOAL = np.array([0.25, 1.3, 0.35])


@pytest.fixture(scope="module")
def model(tmp_path_factory):
    folder = tmp_path_factory.mktemp("composition")
    (folder / "clips.vh").write_text(CLIPS, encoding="utf-8")
    (folder / "main.vh").write_text(MAIN, encoding="utf-8")
    return vhdsl.load(folder / "main.vh")


def _site(model, q, name):
    skeleton = model.skeleton()
    i = skeleton.site_names.index(name)
    fk = skeleton.forward(np.atleast_2d(q))
    joint = int(skeleton.site_joint[i])
    return fk.positions[:, joint] + fk.rotations[:, joint] @ skeleton.site_offsets[i]


def _joint(model, q, name):
    return model.skeleton().forward(np.atleast_2d(q)).positions[:, model.skeleton().joint_index(name)]


def test_a_sequence_of_a_constrained_motion_equals_it_away_from_the_crossfade(model):
    constrained = model.motion("lift_reached")
    seq = model.motion("seq")
    assert seq.duration == pytest.approx(1.8)
    t = np.linspace(0.0, 0.79, 80)  # the crossfade is the last 0.2 s of the first clip
    assert np.abs(seq.values_at(t) - constrained.values_at(t)).max() <= 1e-12
    # ... so its constraint still holds inside the sequence
    assert np.linalg.norm(_site(model, seq.values_at(np.array([0.5])), "l_hand_tip")[0] - GOAL) <= 1e-9
    # and the constraint did change the source (it is not the plain lift)
    plain = model.motion("lift").values_at(np.array([0.5]))
    assert np.linalg.norm(_site(model, plain, "l_hand_tip")[0] - GOAL) > 0.05


def test_a_blend_1_0_of_a_constrained_motion_is_it(model):
    t = np.linspace(0.0, 1.0, 101)
    assert np.abs(model.motion("blended").values_at(t) - model.motion("lift_reached").values_at(t)).max() <= 1e-12


def test_the_mirror_of_a_constrained_reach_reaches_the_mirrored_point(model):
    q = model.motion("mirrored").values_at(np.array([0.5]))
    assert np.linalg.norm(_site(model, q, "r_hand_tip")[0] - GOAL * [-1, 1, 1]) <= 1e-9


def test_the_constraints_of_a_composed_motion_hold_at_every_frame(model):
    twice = model.motion("twice")
    assert twice.duration == pytest.approx(2.0)
    times = np.linspace(0.0, 2.0, 201)  # 100 fps
    q = twice.values_at(times)
    limits = model.skeleton().dof_limits
    assert (q >= limits[:, 0]).all() and (q <= limits[:, 1]).all()
    for ankle in ("l_talocrural", "r_talocrural"):
        p = _joint(model, q, ankle)
        start = _joint(model, twice.base.values_at(np.array([0.0])), ankle)[0]
        assert np.linalg.norm(p - start, axis=1).max() <= 1e-4
    assert np.linalg.norm(_site(model, twice.values_at(np.array([1.5])), "l_hand_tip")[0] - GOAL) <= 1e-4
    # the first cycle is not edited by the reach in the second one as much as the second is
    first = np.linalg.norm(_site(model, q[50], "l_hand_tip")[0] - GOAL)
    assert first > 0.01


def test_a_constrained_composition_composes_again(model):
    mirrored = model.motion("twice_mirrored")
    assert mirrored.duration == pytest.approx(4.0)
    q = mirrored.values_at(np.array([3.0]))  # 1.5 s of `twice`, played at half speed
    assert np.linalg.norm(_site(model, q, "r_hand_tip")[0] - GOAL * [-1, 1, 1]) <= 1e-4
    # its ankles stay where the mirrored figure's ankles start
    times = np.linspace(0.0, 4.0, 401)
    p = _joint(model, mirrored.values_at(times), "r_talocrural")
    assert np.linalg.norm(p - p[0], axis=1).max() <= 1e-4


def test_every_command_takes_them(model, tmp_path):
    from vhdsl.cli import main

    source = Path(model.path)
    out = tmp_path / "main.x3d"
    assert main(["compile", str(source), "--all-motions", "-o", str(out)]) == 0
    text = out.read_text(encoding="utf-8")
    for name in ("seq", "mirrored", "twice", "twice_mirrored"):
        assert name in text
    assert main(["lint", str(source)]) == 0
