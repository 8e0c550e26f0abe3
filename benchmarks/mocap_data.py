"""Generated motion capture for the benchmarks and the memory test: the stdlib
Humanoid's 37 DOFs, every one moving, as a dense .vh motion or as BVH.

Each channel is a sum of three sines (periods 0.7–3 s, random phases) plus, with
``noise``, white noise of that many degrees (centimetres for the root): like a real
capture, no two consecutive frames are equal, so nothing downstream can fold runs of
equal keys. Values stay inside the DOF's limits (the middle 80 % of its range).
Deterministic: the generator is seeded.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent


def humanoid_channels():
    """[(dof name, unit, lo, hi)] of the stdlib Humanoid, in its DOF order (deg / cm)."""
    import sys

    sys.path.insert(0, str(ROOT))
    import vhdsl

    model = vhdsl.load(ROOT / "stdlib" / "humanoid.vh")
    skeleton = model.skeleton("Humanoid")
    out = []
    for dof in skeleton.dofs:
        lo, hi = dof.limits
        if dof.kind == "rotation":
            lo, hi = (np.degrees(lo), np.degrees(hi)) if np.isfinite(lo) else (-40.0, 40.0)
            out.append((dof.name, "deg", lo, hi))
        else:
            out.append((dof.name, "cm", -30.0, 30.0))
    return out


def capture(frames: int, rate: float = 120.0, noise: float = 0.05, seed: int = 9) -> np.ndarray:
    """(frames, 37) values in the channels' units."""
    channels = humanoid_channels()
    rng = np.random.default_rng(seed)
    t = np.arange(frames) / rate
    out = np.empty((frames, len(channels)))
    for c, (_, _, lo, hi) in enumerate(channels):
        mid, half = (lo + hi) / 2.0, 0.4 * (hi - lo) / 2.0
        wave = np.zeros(frames)
        for _ in range(3):
            period = rng.uniform(0.7, 3.0)
            wave += np.sin(2 * np.pi * t / period + rng.uniform(0, 2 * np.pi)) / 3.0
        out[:, c] = mid + half * wave + rng.normal(0.0, noise, frames)
    return out


def vh_text(frames: int, rate: float = 120.0, noise: float = 0.05) -> str:
    """A .vh module: `use humanoid` and one dense motion of ``frames`` rows."""
    channels = humanoid_channels()
    values = capture(frames, rate, noise)
    rows = "\n".join(" ".join(f"{v:.4f}" for v in row) for row in values)
    listed = ",\n             ".join(f"{n} {u}" for n, u, _, _ in channels)
    return f"use humanoid\n\nmotion capture of Humanoid {{\n    rate {rate:g} Hz\n    channels {listed}\n    frames {{|\n{rows}\n    |}}\n}}\n"


def write_vh(path: Path, frames: int, rate: float = 120.0, noise: float = 0.05) -> Path:
    path.write_text(vh_text(frames, rate, noise), encoding="utf-8")
    return path


__all__ = ["capture", "humanoid_channels", "vh_text", "write_vh"]
