"""Every ```vh example of docs/language.md is a complete file that does what the text
around it says: it checks clean — or, after a ``<!-- vhc: error -->`` marker, fails
with the code of the ```text block that follows it — and its motions lower to the IR
and sample (composed motions included)."""

from __future__ import annotations

import re

import numpy as np
import pytest

from tests.conftest import ROOT
from vhdsl.ir.model import Model
from vhdsl.semantic import analyze_text

LANGUAGE = ROOT / "docs" / "language.md"
BLOCK = re.compile(r"(<!-- vhc: error -->\n)?```vh\n(.*?)```(?:\n```text\n(.*?)```)?", re.S)


def _examples():
    text = LANGUAGE.read_text(encoding="utf-8")
    out = []
    for match in BLOCK.finditer(text):
        line = text.count("\n", 0, match.start(2)) + 1
        out.append(pytest.param(bool(match.group(1)), match.group(2), match.group(3) or "", id=f"language.md:{line}"))
    return out


EXAMPLES = _examples()


def test_the_examples_are_found():
    assert len(EXAMPLES) >= 20


@pytest.mark.parametrize("fails, code, expected", EXAMPLES)
def test_a_documented_example_does_what_it_says(fails, code, expected):
    # Read as a file of docs/, so `use "../examples/walk.vh"` finds the walk.
    program, diagnostics, sources = analyze_text(code, str(LANGUAGE))
    errors = [d for d in diagnostics if d.is_error]
    if fails:
        shown = re.findall(r"error\[(VH\d+)\]", expected)
        assert shown and [d.code for d in errors][:1] == shown[:1], [d.message for d in errors]
        return
    assert program is not None and not errors, [d.message for d in errors]
    model = Model(program, diagnostics, sources)
    for name in program.local_motions:
        motion = model.motion(name)
        sample = motion.sample(fps=60)
        assert sample.values.shape[1] == len(motion.skeleton.dofs) and np.isfinite(sample.values).all()
