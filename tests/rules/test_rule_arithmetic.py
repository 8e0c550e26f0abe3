"""The geometry rules compute their few numbers per joint in Python floats (VH301
offset-length, VH502 unused-site): they must find what the numpy formulation they
replaced finds, with the same messages, on skeletons made at random."""

from __future__ import annotations

import math
import random

import numpy as np

from vhdsl.rules.base import Context, all_rules, REGISTRY
from vhdsl.rules.config import Config
from vhdsl.rules.kinematics.offset_length import CONTINUES
from vhdsl.rules._common import number, percent
from vhdsl.rules.style.unused_site import SAME_POINT
from vhdsl.semantic import analyze_file


def test_python_norm_and_dot_are_numpys():
    rng = np.random.default_rng(3)
    vectors = rng.normal(size=(50_000, 3)) * rng.choice([1e-3, 1.0, 1e3], size=(50_000, 1))
    others = rng.normal(size=(50_000, 3))
    for v, w in zip(vectors, others):
        x, y, z = v.tolist()
        a, b, c = w.tolist()
        assert math.sqrt(x * x + y * y + z * z) == float(np.linalg.norm(v))
        assert x * a + y * b + z * c == float(v @ w)
        assert math.sqrt((x - a) * (x - a) + (y - b) * (y - b) + (z - c) * (z - c)) == float(np.linalg.norm(v - w))


def _offset_length_reference(rule, ctx):
    """VH301 as it was written with numpy (np.linalg.norm, ndarray @)."""
    tolerance = ctx.tolerance(rule)
    for skeleton in ctx.skeletons():
        joints = {j.name: j for j in skeleton.joints}
        for joint in skeleton.joints:
            if joint.mirror_of is not None or joint.placement not in ("vector", "dh") or joint.parent is None:
                continue
            distance = float(np.linalg.norm(joint.offset))
            if distance < 1e-9:
                continue
            direction = joint.offset / distance
            for segment in joints[joint.parent].segments:
                angle = math.acos(max(-1.0, min(1.0, float(direction @ segment.direction))))
                if angle > CONTINUES:
                    continue
                gap = distance / segment.length - 1.0
                if abs(gap) > tolerance + 1e-12:
                    yield (joint.name_span, f"{number(distance)} {number(segment.length)} {percent(abs(gap))} {gap > 0}")
                break


def _unused_site_reference(skeleton_children, ctx):
    """VH502's matches as they were written with numpy."""
    for skeleton in ctx.skeletons():
        children = skeleton_children(skeleton)
        for joint in skeleton.joints:
            if joint.mirror_of is not None:
                continue
            seen = []
            for site in (s for segment in joint.segments for s in segment.sites):
                same = next((c for c in children.get(joint.name, []) if np.linalg.norm(c.offset - site.offset) < SAME_POINT), None)
                if same is not None:
                    yield (site.span, "joint", same.name)
                    continue
                twin = next((s for s in seen if np.linalg.norm(s.offset - site.offset) < SAME_POINT), None)
                if twin is not None:
                    yield (site.span, "site", twin.name)
                    continue
                seen.append(site)


def _random_skeleton(rnd: random.Random, joints: int) -> str:
    lines = ["skeleton R {", "  joint root root { at (0, 1, 0) m; dof rx }"]
    names = ["root"]
    for i in range(joints):
        parent = rnd.choice(names)
        length = rnd.choice([0.1, 0.25, 0.3333, 0.4])
        # Offsets along the parent's segment (direction -y) near its length, near the
        # 5 % tolerance and the 10 deg angle; sites near joints and near each other.
        scale = length * rnd.choice([1.0, 1.049, 1.051, 0.95, 0.949, 1.2, 0.5])
        tilt = math.radians(rnd.choice([0.0, 3.0, 9.99, 10.01, 30.0]))
        x, y, z = scale * math.sin(tilt), -scale * math.cos(tilt), rnd.choice([0.0, 0.0005, -0.0009, 0.002])
        site = rnd.choice(["at end", f"at ({x:.4f}, {y + rnd.choice([0.0, 0.0004, 0.0011]):.4f}, {z:.4f}) m", "at (0, -0.1, 0) m"])
        lines.append(f"  joint j{i} of {parent} {{ at ({x:.6f}, {y:.6f}, {z:.6f}) m; dof rx")
        lines.append(f"    segment j{i}_seg {{ length {length} m; direction (0, -1, 0); mass 1 kg; com 0.45; site j{i}_a {site}; site j{i}_b at (0, -0.1, 0.0005) m }}")
        lines.append("  }")
        names.append(f"j{i}")
    lines.append("}")
    return "\n".join(lines) + "\n"


def test_offset_length_and_unused_site_find_what_numpy_found(tmp_path):
    from vhdsl.rules._common import children_of

    all_rules()
    offset_length, unused_site = REGISTRY["VH301"](), REGISTRY["VH502"]()
    rnd = random.Random(11)
    found = {"VH301": 0, "VH502": 0}
    for k in range(12):
        path = tmp_path / f"r{k}.vh"
        path.write_text(_random_skeleton(rnd, 60), encoding="utf-8")
        program, diagnostics, sources = analyze_file(str(path))
        assert program is not None, [d.message for d in diagnostics]
        ctx = Context(program, sources, Config(), str(path))
        mine = [(d.span, d.message) for d in offset_length.check(ctx)]
        reference = list(_offset_length_reference(offset_length, ctx))
        assert [s for s, _ in mine] == [s for s, _ in reference]
        for (_, message), (_, numbers) in zip(mine, reference):
            distance, length, gap, beyond = numbers.split()
            assert f" is {distance} m from " in message and f"{length} m long ({gap} {'beyond' if beyond == 'True' else 'short of'}" in message
        sites = [(d.span, d.message) for d in unused_site.check(ctx)]
        expected = list(_unused_site_reference(children_of, ctx))
        assert [s for s, _ in sites] == [s for s, _, _ in expected]
        for (_, message), (_, kind, name) in zip(sites, expected):
            assert (f"centre of joint `{name}`" if kind == "joint" else f"same point as site `{name}`") in message
        found["VH301"] += len(mine)
        found["VH502"] += len(sites)
    assert found["VH301"] > 20 and found["VH502"] > 20, found  # the cases near the limits were made
