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
  for every frame — more output than the MuJoCo loop keeps (issue 15's goal: ≥ 4x,
  wall median);
* **vhdsl** ``forward(q, layout="C")``: the same, as C-contiguous arrays (goal: at most
  1.2x the time of ``forward(q)``), beside ``np.ascontiguousarray`` of the default
  views, the way to get C order without the option;
* **vhdsl** ``forward(q, rotations=False)``: positions only, the MuJoCo loop's output.

Each runs ``--repeat`` times, interleaved, after a warm-up that also lets the machine
hand out the memory they need. Wall and CPU (process) time are both printed, best and
median, with the load average: on a shared machine the CPU times and the same-run
ratios are what to compare. The results are checked against each other before timing.
"""

from __future__ import annotations

import argparse
import os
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


def settle_memory(megabytes: int = 400) -> None:
    """Touch and free a block bigger than any variant needs. On this VM the first
    touch of memory pages the process has not used lately costs up to ~0.1 s of
    kernel time per 160 MB (the host backs them on demand), and which run pays it
    depends on what ran before: after this, every run starts from the same state."""
    block = np.ones(megabytes * 1024 * 1024 // 8)
    del block


def load_average() -> str:
    try:
        return " ".join(f"{x:.2f}" for x in os.getloadavg())
    except OSError:
        return "unknown"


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
    parser.add_argument("--repeat", type=int, default=10)
    parser.add_argument("--check", type=float, metavar="RATIO", help="exit 1 if vhdsl is not RATIO times faster")
    args = parser.parse_args(argv)

    import mujoco

    skeleton = vhdsl.load(ROOT / "stdlib" / "humanoid.vh").skeleton("Humanoid")
    model = mujoco.MjModel.from_xml_string(to_mjcf(skeleton))
    data = mujoco.MjData(model)
    bodies = np.array([model.body(name).id for name in skeleton.joint_names])
    q = random_poses(skeleton, args.frames)

    # Agreement first (and warm-up: the first touch of fresh memory is slow on VMs).
    ours = skeleton.forward(q)
    theirs = mujoco_loop(model, data, q, bodies)
    difference = float(np.abs(ours.positions - theirs).max())
    if difference > 1e-9:
        print(f"vhdsl and MuJoCo disagree by {difference:.3g} m", file=sys.stderr)
        return 2
    c_order = skeleton.forward(q, layout="C")
    if not (np.array_equal(c_order.rotations, ours.rotations) and c_order.rotations.flags.c_contiguous):
        print('layout="C" differs from the default layout', file=sys.stderr)
        return 2
    del ours, theirs, c_order

    # Each variant: (label, function); all run interleaved, --repeat times each.
    def ours(**options):
        def run():
            result = skeleton.forward(q, **options)
            return result.positions, result.rotations if options.get("rotations", True) else None
        return run

    def copied():
        result = skeleton.forward(q)
        return np.ascontiguousarray(result.positions), np.ascontiguousarray(result.rotations)

    variants = [
        ("MuJoCo per-frame loop", lambda: mujoco_loop(model, data, q, bodies)),
        ("vhdsl forward(q)", ours()),
        ('vhdsl forward(q, layout="C")', ours(layout="C")),
        ("forward(q) + np.ascontiguousarray", copied),
        ("vhdsl forward(q, rotations=False)", ours(rotations=False)),
    ]
    wall = {label: [] for label, _ in variants}
    cpu = {label: [] for label, _ in variants}
    for i in range(args.repeat):
        # Rotated each time, and each run after settle_memory(), so that no variant
        # always pays for memory its predecessor did not use (see settle_memory).
        for label, run in variants[i % len(variants) :] + variants[: i % len(variants)]:
            settle_memory()
            start, start_cpu = time.perf_counter(), time.process_time()
            out = run()
            wall[label].append(time.perf_counter() - start)
            cpu[label].append(time.process_time() - start_cpu)
            del out
    # The same ratio taken round by round (the two runs of a round are a second apart,
    # so they share the machine's load, which drifts over a run of several minutes).
    base = "vhdsl forward(q)"
    paired = statistics.median(c / b for c, b in zip(cpu['vhdsl forward(q, layout="C")'], cpu[base]))

    mujoco_label = variants[0][0]
    print("goals (issue 15): forward(q) >= 4x the MuJoCo loop (median); layout=\"C\" <= 1.2x forward(q)'s own time; anchor: the MuJoCo per-frame loop, same run")
    print(f"stdlib/humanoid.vh: {len(skeleton.joints)} joints, {len(skeleton.dofs)} DOFs; {args.frames:,} frames, float64; {args.repeat} runs each, interleaved")
    print(f"numpy {np.__version__}, mujoco {mujoco.__version__}, Python {platform.python_version()}, {platform.machine()}; load average {load_average()}")
    print(f"{'':36}{'wall best':>10}{'median':>9}{'CPU median':>11}   MuJoCo / this: wall best, wall median, CPU median")
    for label, _ in variants:
        w, c = wall[label], cpu[label]
        line = f"{label:36}{min(w) * 1e3:8.1f}ms{statistics.median(w) * 1e3:7.1f}ms{statistics.median(c) * 1e3:9.1f}ms"
        if label != mujoco_label:
            mw, mc = wall[mujoco_label], cpu[mujoco_label]
            line += f"   {min(mw) / min(w):6.2f}x {statistics.median(mw) / statistics.median(w):6.2f}x {statistics.median(mc) / statistics.median(c):6.2f}x"
        print(line)
    for label in ('vhdsl forward(q, layout="C")', "forward(q) + np.ascontiguousarray"):
        print(
            f"{label} / forward(q): wall median {statistics.median(wall[label]) / statistics.median(wall[base]):.2f}x, "
            f"CPU median {statistics.median(cpu[label]) / statistics.median(cpu[base]):.2f}x"
        )
    ratio = statistics.median(wall[mujoco_label]) / statistics.median(wall[base])
    cpu_ratio = statistics.median(cpu[mujoco_label]) / statistics.median(cpu[base])
    c_ratio = statistics.median(cpu['vhdsl forward(q, layout="C")']) / statistics.median(cpu[base])
    print(f"goal 1, >= 4x: {ratio:.2f}x wall median, {cpu_ratio:.2f}x CPU median ({'holds' if min(ratio, cpu_ratio) >= 4 else 'not met'} in this run)")
    print(f"goal 2, <= 1.2x: {c_ratio:.2f}x CPU median ({'holds' if c_ratio <= 1.2 else 'not met'} in this run); median of the per-round ratios {paired:.2f}x")
    print(f"max |position difference| {difference:.2e} m")
    if args.check is not None and ratio < args.check:
        print(f"vhdsl is {ratio:.2f}x faster (wall, median), less than the required {args.check:g}x", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
