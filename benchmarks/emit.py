"""Emit speed: a motion with 100,000 keys written as VRML97, X3D, glTF and MJCF.

    python benchmarks/emit.py [--keys 100000] [--repeat 3]

The motion is a linear frame table on the stdlib Humanoid (100 Hz, so 100,000 rows are
1000 s; every row is a key of 11 DOFs on 9 joints: the root's translation, hips, knees,
shoulders and elbows). Every joint is a 1-DOF hinge or a translation, so all keys are
exact and are written as they are: 9 interpolators × 100,000 keys. What is timed is
the backend alone — from the loaded model (:func:`vhdsl.load`, reported separately) to
the finished text: choosing and checking the keys against the IR, forward kinematics,
axis-angle conversion, number formatting and template rendering. Target: >= 20 MB/s
for the text targets. glTF (.gltf, .glb) and MJCF are timed beside them in the same
run, in seconds and output size (glTF writes the same keys as float32 in a buffer;
MJCF one keyframe per 1/30 s).
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

CHANNELS = [
    ("humanoid_root.tx", "cm", 5.0, 0.0),
    ("humanoid_root.ty", "cm", 3.0, 0.5),
    ("humanoid_root.tz", "cm", 4.0, 1.0),
    ("r_hip.rx", "deg", 20.0, 0.0),
    ("l_hip.rx", "deg", 20.0, np.pi),
    ("r_knee.rx", "deg", 30.0, 0.3),
    ("l_knee.rx", "deg", 30.0, np.pi + 0.3),
    ("r_shoulder.rx", "deg", 15.0, np.pi),
    ("l_shoulder.rx", "deg", 15.0, 0.0),
    ("r_elbow.rx", "deg", 15.0, 0.2),
    ("l_elbow.rx", "deg", 15.0, np.pi + 0.2),
]


def motion_source(keys: int, rate: float = 100.0) -> str:
    """A .vh module with one linear frame table of ``keys`` rows."""
    t = np.arange(keys) / rate
    columns = []
    for name, unit, amplitude, phase in CHANNELS:
        wave = amplitude * np.sin(2 * np.pi * t / 1.1 + phase)
        if name.endswith("knee.rx"):
            wave = np.abs(wave) + 2.0  # knees only flex
        if name.endswith("elbow.rx"):
            wave = -np.abs(wave) - 5.0  # elbows only flex (negative)
        columns.append(wave)
    table = np.stack(columns, axis=1)
    rows = "\n".join(" ".join(f"{v:.3f}" for v in row) for row in table)
    channels = ",\n             ".join(f"{n} {u}" for n, u, _, _ in CHANNELS)
    return f"use humanoid\n\nmotion bench of Humanoid {{\n    once\n    rate {rate:g} Hz\n    channels {channels}\n    frames {{|\n{rows}\n|}}\n}}\n"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--keys", type=int, default=100_000)
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()

    import vhdsl
    from vhdsl.backends.targets import emit_model

    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "bench.vh"
        path.write_text(motion_source(args.keys))
        start = time.perf_counter()
        model = vhdsl.load(path)
        load = time.perf_counter() - start
        print(f"load (parse, check, lower): {load:.2f} s for {args.keys} keys ({path.stat().st_size / 1e6:.1f} MB of .vh)")
        worst = float("inf")
        for target, extra in (("vrml97", {}), ("x3d", {}), ("x3d", {"x3d_version": "3.3"}), ("gltf", {}), ("glb", {}), ("mjcf", {})):
            best = float("inf")
            for _ in range(args.repeat):
                model = vhdsl.load(path)  # fresh caches: nothing carried over between runs
                start = time.perf_counter()
                text = emit_model(model, target, **extra)
                best = min(best, time.perf_counter() - start)
            size = len(text if isinstance(text, bytes) else text.encode("utf-8"))
            rate = size / best / 1e6
            if target in ("vrml97", "x3d"):
                worst = min(worst, rate)
            label = target + (" 3.3" if extra else "")
            print(f"{label:10s} {size / 1e6:7.1f} MB in {best:.2f} s = {rate:6.1f} MB/s")
        print(f"slowest target: {worst:.1f} MB/s (target >= 20 MB/s)")
    return 0 if worst >= 20.0 else 1


if __name__ == "__main__":
    sys.exit(main())
