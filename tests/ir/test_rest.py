"""The rest pose without a kinematics plan (vhdsl.ir.rest): the plan's own doubles,
signed zeros included, on every fixture, the examples and random skeletons."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from tests.ir.support import EXAMPLES, FIXTURES, HUMANOID, compile_file, fixture_skeleton, rodrigues
from vhdsl.ir.kinematics import KinematicPlan
from vhdsl.ir.rest import rest_frames
from vhdsl.ir.skeleton import DofIR, JointIR, SkeletonIR


def _same_doubles(a: np.ndarray, b: np.ndarray) -> bool:
    return a.shape == b.shape and np.array_equal(a, b) and np.array_equal(np.signbit(a), np.signbit(b))


def _assert_plan_equal(skeleton) -> None:
    frames = rest_frames(skeleton)
    assert frames is not None
    positions, columns = frames
    plan = KinematicPlan(skeleton).forward(np.zeros(len(skeleton.dofs)))
    assert _same_doubles(positions, np.ascontiguousarray(plan.positions[0]))
    assert _same_doubles(columns, np.ascontiguousarray(plan.rotations[0].transpose(0, 2, 1)))  # (joint, column, row)
    rest = skeleton.rest_pose()
    assert _same_doubles(rest.positions, plan.positions) and _same_doubles(rest.rotations, plan.rotations)


def _skeletons_of(path):
    model = compile_file(path)
    return [model.skeleton(name) for name in model.skeleton_names]


@pytest.mark.parametrize("path", [*sorted(FIXTURES.glob("*.vh")), *EXAMPLES, HUMANOID], ids=lambda p: p.name)
def test_rest_pose_is_the_plans_on_every_fixture(path):
    for skeleton in _skeletons_of(path):
        _assert_plan_equal(skeleton)


def _random_rotation(rng) -> np.ndarray:
    choice = rng.integers(4)
    if choice == 0:
        return np.eye(3)
    if choice == 1:  # a signed permutation: entries 0, ±1 (and -0.0 after a negation)
        m = np.eye(3)[rng.permutation(3)] * rng.choice([-1.0, 1.0], size=(3, 1))
        return -(-m) if rng.integers(2) else m * -1.0 * -1.0
    if choice == 2:  # about a coordinate axis: exact zeros among the entries
        axis = np.eye(3)[rng.integers(3)]
        return rodrigues(axis, float(rng.uniform(-np.pi, np.pi)))
    axis = rng.normal(size=3)
    return rodrigues(axis / np.linalg.norm(axis), float(rng.uniform(-np.pi, np.pi)))


def _random_skeleton(rng, n_joints: int, template) -> SkeletonIR:
    joints, dofs = [], []
    for j in range(n_joints):
        parent = -1 if j == 0 else int(rng.integers(j))
        offset = rng.normal(size=3) * (rng.random(3) < 0.6)  # some components exactly 0
        if rng.random() < 0.2:
            offset = -offset  # -0.0 components
        indices = []
        for _ in range(int(rng.integers(0, 5))):
            kind = "rotation" if rng.random() < 0.6 else "translation"
            axis = np.eye(3)[rng.integers(3)] * rng.choice([-1.0, 1.0])
            indices.append(len(dofs))
            dofs.append(DofIR(f"j{j}.d{len(indices)}", j, kind, axis, (-np.inf, np.inf), template.span))
        joints.append(JointIR(f"j{j}", j, parent, offset, _random_rotation(rng), tuple(indices), "vector", template.span))
    return SkeletonIR("random", tuple(joints), tuple(dofs), (), (), {}, template.span)


def test_rest_pose_is_the_plans_on_random_skeletons(rng):
    template = fixture_skeleton("tiny")
    for n in (1, 2, 3, 8, 40, 300):
        for _ in range(6):
            _assert_plan_equal(_random_skeleton(rng, n, template))


def test_an_oblique_axis_leaves_the_rest_pose_to_the_plan(rng):
    tiny = fixture_skeleton("tiny")
    dofs = list(tiny.dofs)
    d = tiny.dof_index("l_hip.rz")
    dofs[d] = dataclasses.replace(dofs[d], axis=np.array([1.0, 2.0, -2.0]) / 3.0)
    skewed = SkeletonIR(tiny.name, tiny.joints, tuple(dofs), tiny.segments, tiny.sites, tiny.params, tiny.span)
    assert rest_frames(skewed) is None
    plan = KinematicPlan(skewed).forward(np.zeros(len(dofs)))
    assert _same_doubles(skewed.rest_pose().positions, plan.positions)
    assert _same_doubles(skewed.rest_pose().rotations, plan.rotations)
