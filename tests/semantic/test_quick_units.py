"""The skeleton builder's quick reading of numbers (units.quick_si, units.quick_vector)
gives what the general evaluation gives, and leaves every problem to it.

Random skeletons with random numbers, units, signs, ranges and mistakes are built twice:
as the builder does, and with the quick paths turned off (every number the general
way); the diagnostics and the model must be the same, to the bit.
"""

from __future__ import annotations

import math
import random
import struct

import numpy as np
import pytest

from vhdsl.semantic import skeleton as skeleton_module
from vhdsl.semantic import units
from vhdsl.semantic.skeleton import build_skeleton
from vhdsl.semantic.units import ANGLE, LENGTH, MASS, NONE, EvalError, Scope, Value
from vhdsl.source import SourceFile
from vhdsl.syntax import ast
from vhdsl.syntax.parser import parse_source

UNITS = ["", " m", " cm", " mm", " in", " deg", " rad", " kg", " s", " ms", " Hz", " %", " H", " BM"]
NUMBERS = ["0", "1", "0.25", "2.5e-3", "1e5", "100000.5", "1e6", "1e9", "2e9", "1e308", "1e-320", "0.0", "45", "7"]


def _number(rng: random.Random) -> str:
    text = rng.choice(NUMBERS) + rng.choice(UNITS)
    if rng.random() < 0.3:
        text = "-" + text
    if rng.random() < 0.05:
        text = "--" + text
    if rng.random() < 0.05:
        text = f"{text} * 2"
    return text


def _vector(rng: random.Random) -> str:
    parts = [rng.choice(NUMBERS) + (rng.choice(UNITS) if rng.random() < 0.2 else "") for _ in range(3)]
    parts = [("-" + p if rng.random() < 0.3 else p) for p in parts]
    return "(" + ", ".join(parts) + ")" + (rng.choice(UNITS) if rng.random() < 0.8 else "")


def random_skeleton(rng: random.Random, joints: int) -> str:
    params = rng.choice(["", "(height = 1.75 m)", "(height = 1.75 m, body_mass = 70 kg)", "(height = 70 kg)", "(body_mass = 1.8 m)"])
    lines = [f"skeleton S{params} {{", "  joint root root { at (0, 1, 0) m }"]
    for i in range(joints):
        parent = "root" if i == 0 or rng.random() < 0.3 else f"j{rng.randrange(i)}"
        body = [f"at {_vector(rng)}" if rng.random() < 0.8 else "at end"]
        dofs = [f"{axis} [{_number(rng)}, {_number(rng)}]" if rng.random() < 0.7 else axis for axis in rng.sample(["rx", "ry", "rz", "tx", "ty", "tz"], rng.randrange(1, 4))]
        body.append("dof " + ", ".join(dofs))
        if rng.random() < 0.2:
            body.append(f"orient {_vector(rng)} {_number(rng)}")
        props = [f"length {_number(rng)}", f"mass {_number(rng)}", f"com {_number(rng)}", f"gyration {_number(rng)} about proximal", f"direction {_vector(rng)}"]
        props = rng.sample(props, rng.randrange(0, len(props) + 1))
        props += [f"site j{i}_tip at end", f"site j{i}_mid at {_vector(rng)}"][: rng.randrange(3)]
        body.append(f"segment j{i}_seg {{ " + "; ".join(props) + " }")
        lines.append(f"  joint j{i} of {parent} {{ " + "; ".join(body) + " }")
    lines.append("}")
    return "\n".join(lines) + "\n"


def _bits(x) -> object:
    """A number by its bits (so -0.0 and 0.0, and int and float, differ)."""
    if isinstance(x, float):
        return ("f", struct.pack("<d", x))
    if isinstance(x, np.ndarray):
        return ("a", x.dtype.str, x.shape, x.tobytes())
    return ("o", x)


def _model(skeleton) -> object:
    if skeleton is None:
        return None
    out = []
    for j in skeleton.joints:
        out.append((j.name, j.parent, _bits(j.offset), _bits(j.rest_rotation), j.placement))
        out += [(d.name, d.kind, _bits(d.axis), tuple(map(_bits, d.limits)), d.span, d.limits_span) for d in j.dofs]
        for s in j.segments:
            out.append((s.name, _bits(s.length), _bits(s.direction), _bits(s.mass), _bits(s.com), _bits(s.gyration), s.gyration_about, s.spans, s.original))
            out += [(site.name, _bits(site.offset), site.span, site.original) for site in s.sites]
    return out


def _build(text: str):
    module, errors = parse_source(SourceFile("t.vh", text))
    assert module is not None, errors
    diagnostics: list = []
    skeletons = [build_skeleton(item, None, diagnostics.append) for item in module.items if isinstance(item, ast.SkeletonDecl)]
    return [(d.code, d.message, d.span, d.help, [(label.span, label.message) for label in d.labels]) for d in diagnostics], [_model(s) for s in skeletons]


@pytest.mark.parametrize("seed", range(60))
def test_quick_paths_change_nothing(seed, monkeypatch):
    rng = random.Random(seed)
    text = random_skeleton(rng, rng.randrange(1, 25))
    fast = _build(text)
    monkeypatch.setattr(skeleton_module, "quick_si", lambda node, dim, table: None)
    monkeypatch.setattr(units, "quick_vector", lambda vector, dim, table: None)
    slow = _build(text)
    assert fast == slow, text


def _expr(text: str):
    module, errors = parse_source(SourceFile("t.vh", f"skeleton S {{ joint r root {{ at ({text}, 0, 0) m }} }}\n"))
    assert module is not None, errors
    return module.items[0].items[0].items[0].target.components[0]


@pytest.mark.parametrize("text", [f"{sign}{n}{u}" for sign in ("", "-") for n in NUMBERS for u in UNITS])
@pytest.mark.parametrize("dim", [NONE, LENGTH, ANGLE, MASS])
def test_quick_si_agrees_with_expect(text, dim):
    scope = Scope({"height": Value(1.75, LENGTH), "body_mass": Value(70.0, MASS)})
    node = _expr(text)
    quick = units.quick_si(node, dim, units.quick_units(scope))
    try:
        expected = units.expect(node, scope, dim, "it")
    except EvalError:
        expected = None
    if quick is not None:
        assert _bits(quick) == _bits(expected)
    else:
        # the quick path leaves out only what the general way rejects or computes otherwise
        assert expected is None or type(node) is not ast.Quantity and type(node) is not ast.Neg


def test_the_common_forms_are_read_quickly():
    """Numbers as the examples write them take the quick path (else it would be no faster)."""
    scope = Scope({"height": Value(1.75, LENGTH)})
    table = units.quick_units(scope)
    assert units.quick_si(_expr("-120 deg"), ANGLE, table) == -120 * math.pi / 180
    assert units.quick_si(_expr("0.25 H"), LENGTH, table) == 0.25 * 1.75
    assert units.quick_si(_expr("0.45"), NONE, table) == 0.45
    module, _ = parse_source(SourceFile("t.vh", "skeleton S { joint r root { at (0.01, -0.2, 3 cm) m } }\n"))
    vector = module.items[0].items[0].items[0].target
    assert units.quick_vector(vector, LENGTH, table) == (0.01, -0.2, 0.03)
    # no BM without body_mass: the general way reports it
    assert units.quick_si(_expr("2 BM"), MASS, table) is None
