"""Pictures at scale: ten minutes of capture at 120 fps (72,000 frames, 7 channels) on
the stdlib Humanoid, through `vhc plot`, `vhc render` (a filmstrip) and the viewer's
curve JSON, beside `vhc check` of the same file as the reference in the same run.

    python benchmarks/pictures.py [--seconds 600] [--rate 120]

What bounds them: a plotted curve has at most 4000 samples however long the motion
(`vhdsl.pictures.curves.MAX_SAMPLES`), a filmstrip at most 64 panels, and a GIF at
most 1200 frames, so the cost beyond checking the file is flat in the motion's length.
Peak memory is the process's maximum resident set (ru_maxrss of the children).
"""

from __future__ import annotations

import argparse
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
CHANNELS = ["humanoid_root.ty cm", "r_hip.rx deg", "r_knee.rx deg", "l_hip.rx deg", "l_knee.rx deg", "r_shoulder.rx deg", "l_shoulder.rx deg"]


def write_motion(path: Path, seconds: float, rate: float) -> int:
    n = int(seconds * rate) + 1
    t = np.arange(n) / rate
    phase = 2 * np.pi * t / 1.1
    table = np.stack(
        [-2 + 2 * np.cos(2 * phase), -2 - 20 * np.cos(phase), 30 + 28 * np.sin(phase), -2 + 20 * np.cos(phase), 30 - 28 * np.sin(phase), 15 * np.cos(phase), -15 * np.cos(phase)],
        axis=1,
    )
    rows = "\n".join(" ".join(f"{v:8.3f}" for v in row) for row in table)
    path.write_text(f"use humanoid\nmotion capture of Humanoid {{\n  rate {rate:g} Hz\n  channels {', '.join(CHANNELS)}\n  frames {{|\n{rows}\n|}}\n}}\n")
    return n


def timed(args) -> tuple[float, float]:
    start = time.perf_counter()
    before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    result = subprocess.run([sys.executable, "-m", "vhdsl", *args], cwd=ROOT, capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    return time.perf_counter() - start, max(before, resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss) / 1024


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--seconds", type=float, default=600.0)
    parser.add_argument("--rate", type=float, default=120.0)
    options = parser.parse_args()
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "capture.vh"
        frames = write_motion(path, options.seconds, options.rate)
        print(f"{frames} frames, {path.stat().st_size / 1e6:.1f} MB")
        rows = [
            ("vhc check (reference)", ["check", str(path)]),
            ("vhc plot, 7 panels .png", ["plot", str(path), "-o", f"{folder}/p.png"]),
            ("vhc plot --positions .svg", ["plot", str(path), "--positions", "--joint", "r_knee", "-o", f"{folder}/p.svg"]),
            ("vhc render --frames 8", ["render", str(path), "--frames", "8", "-o", f"{folder}/r.png"]),
        ]
        for name, args in rows:
            seconds, peak = timed(args)
            print(f"{name:28s} {seconds:6.2f} s   peak RSS so far {peak:7.1f} MB")
        sys.path.insert(0, str(ROOT))
        import vhdsl
        from vhdsl.pictures import curves

        model = vhdsl.load(path)
        motion = model.motion("capture")
        start = time.perf_counter()
        panels = curves.dof_panels(motion, curves.animated_dofs(motion), model.sources)
        print(f"{'viewer curve data, 7 DOFs':28s} {time.perf_counter() - start:6.2f} s   {len(panels[0].times)} samples a curve")


if __name__ == "__main__":
    main()
