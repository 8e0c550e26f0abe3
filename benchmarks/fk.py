"""Forward kinematics throughput: vhdsl against a MuJoCo per-frame loop, same run.

Run: ``python benchmarks/fk.py`` (``--frames N``, ``--repeat R``, ``--check RATIO``
exits 1 when vhdsl is less than RATIO times faster). To measure against a current
numpy, clear the OpenBLAS overrides for that command only (see
/work/.library/env/README.md; they matter little for this elementwise work):

    env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE python benchmarks/fk.py

Both sides compute world positions and orientations of the 17 joints of
stdlib/humanoid.vh for 100,000 random float64 poses:

* **MuJoCo**: the same IR written as MJCF (vhdsl.backends.mjcf), then per frame
  ``data.qpos[:] = q[i]; mj_kinematics(model, data); xpos[i] = data.xpos`` — it
  computes xmat too but keeps the positions only;
* **vhdsl** ``forward(q)``: positions (N, J, 3) *and* rotations (N, J, 3, 3) stored
  for every frame — more output than the MuJoCo loop keeps (the ratio the brief asks
  for, ≥ 2.5x);
* **vhdsl** ``forward(q, rotations=False)``: positions only, the MuJoCo loop's output.

Each runs ``--repeat`` times, interleaved, after a warm-up that also lets the machine
hand out the memory they need; best times are compared (medians printed too). The
results are checked against each other before timing.
"""

from __future__ import annotations

import argparse
import platform
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402

import vhdsl  # noqa: E402
from vhdsl.backends.mjcf import to_mjcf  # noqa: E402


def random_poses(skeleton, frames: int, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    q = rng.uniform(-np.pi, np.pi, (frames, len(skeleton.dofs)))
    translations = [i for i, kind in enumerate(skeleton.dof_kind) if kind == "translation"]
    q[:, translations] = rng.uniform(-1.0, 1.0, (frames, len(translations)))
    return q


def mujoco_loop(model, data, q: np.ndarray, bodies: np.ndarray) -> np.ndarray:
    import mujoco

    out = np.empty((len(q), model.nbody, 3))
    qpos, kinematics = data.qpos, mujoco.mj_kinematics
    for i in range(len(q)):
        qpos[:] = q[i]
        kinematics(model, data)
        out[i] = data.xpos
    return out[:, bodies]


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=100_000)
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--check", type=float, metavar="RATIO", help="exit 1 if vhdsl is not RATIO times faster")
    args = parser.parse_args(argv)

    import mujoco

    skeleton = vhdsl.load(ROOT / "stdlib" / "humanoid.vh").skeleton("Humanoid")
    model = mujoco.MjModel.from_xml_string(to_mjcf(skeleton))
    data = mujoco.MjData(model)
    bodies = np.array([model.body(name).id for name in skeleton.joint_names])
    q = random_poses(skeleton, args.frames)

    # Agreement first (and warm-up: the first touch of fresh memory is slow on VMs).
    ours = skeleton.forward(q).positions
    theirs = mujoco_loop(model, data, q, bodies)
    difference = float(np.abs(ours - theirs).max())
    if difference > 1e-9:
        print(f"vhdsl and MuJoCo disagree by {difference:.3g} m", file=sys.stderr)
        return 2
    del ours, theirs

    full_times, lean_times, mujoco_times = [], [], []
    for _ in range(args.repeat):
        start = time.perf_counter()
        result = skeleton.forward(q)
        _ = result.positions, result.rotations
        full_times.append(time.perf_counter() - start)
        del result
        start = time.perf_counter()
        positions = mujoco_loop(model, data, q, bodies)
        mujoco_times.append(time.perf_counter() - start)
        del positions
        start = time.perf_counter()
        positions = skeleton.forward(q, rotations=False).positions
        lean_times.append(time.perf_counter() - start)
        del positions

    best_m = min(mujoco_times)
    ratio = best_m / min(full_times)
    print(f"stdlib/humanoid.vh: {len(skeleton.joints)} joints, {len(skeleton.dofs)} DOFs; {args.frames:,} frames, float64")
    print(f"numpy {np.__version__}, mujoco {mujoco.__version__}, Python {platform.python_version()}, {platform.machine()}")
    print(f"{'':34}{'best':>10}{'median':>10}{'MuJoCo / this (best, median)':>32}")
    for label, times in (
        ("MuJoCo per-frame loop", mujoco_times),
        ("vhdsl forward(q)", full_times),
        ("vhdsl forward(q, rotations=False)", lean_times),
    ):
        best, median = min(times), statistics.median(times)
        speedup = f"{best_m / best:10.2f}x {statistics.median(mujoco_times) / median:9.2f}x" if times is not mujoco_times else ""
        print(f"{label:34}{best * 1e3:8.1f}ms{median * 1e3:8.1f}ms  {speedup}")
    print(f"max |position difference| {difference:.2e} m")
    if args.check is not None and ratio < args.check:
        print(f"vhdsl is {ratio:.2f}x faster, less than the required {args.check:g}x", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
