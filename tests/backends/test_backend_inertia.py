"""What X3D gets for mass properties: every principal moment positive, no entry below
the field's range [0, ∞) — for every stdlib and example file, and for a hostile
segment whose radius of gyration is smaller than its COM distance."""

from __future__ import annotations

import re

import numpy as np
import pytest

from tests.conftest import ROOT, example_files
from vhdsl.backends import numbers

HOSTILE = """
skeleton Arm(height = 1.75 m, body_mass = 70 kg) {
    joint shoulder root {
        orient (0, 1, 0) 0.7 rad
        dof rx
        segment upperarm {
            length 0.2 H
            direction (0.6, -0.8, 0)
            mass 0.028 BM
            com 0.5506
            gyration 0.542 about proximal
        }
    }
}
"""


def moments(text: str) -> list[np.ndarray]:
    return [np.array([float(v) for v in m.split()]).reshape(3, 3) for m in re.findall(r"momentsOfInertia='([^']*)'", text)]


def test_every_file_writes_valid_moments(tmp_path):
    import vhdsl
    from vhdsl.backends.targets import emit_model

    seen = 0
    for path in example_files():
        model = vhdsl.load(path)
        if not model.skeleton_names:
            continue
        for tensor in moments(emit_model(model, "x3d")):
            seen += 1
            assert (tensor >= 0).all(), (path.name, tensor)
            assert (np.linalg.eigvalsh(tensor) > 0).all(), (path.name, tensor)
    assert seen > 20


def test_inconsistent_gyration_still_gives_a_positive_tensor(tmp_path):
    import vhdsl
    from vhdsl.backends.targets import emit_model

    (tmp_path / "arm.vh").write_text(HOSTILE)
    model = vhdsl.load(tmp_path / "arm.vh")
    (segment,) = model.skeleton().segments
    assert "gyration<com" in segment.mass_properties.assumed
    (tensor,) = moments(emit_model(model, "x3d"))
    assert (np.linalg.eigvalsh(tensor) > 0).all()
    # a tilted segment has real products of inertia: they are kept, not rounded away
    assert abs(tensor[0, 1]) > 1e-4


def test_only_noise_in_the_products_is_dropped():
    tensor = np.diag([0.08, 0.016, 0.08])
    tensor[1, 2] = tensor[2, 1] = -2e-7  # what a frame turned by -1.571 rad leaves behind
    tensor[0, 1] = tensor[1, 0] = 0.003  # a real product of inertia
    written = np.array([float(v) for v in numbers.inertia(tensor).split()]).reshape(3, 3)
    assert written[1, 2] == 0 and written[2, 1] == 0
    assert written[0, 1] == pytest.approx(0.003)
    assert written[0, 0] == pytest.approx(0.08)
