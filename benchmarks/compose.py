"""Composed motions: what the motion algebra costs over sampling the clips themselves.

Run: ``python benchmarks/compose.py`` (``--minutes M``, ``--fps F``, ``--repeat R``).

Ten minutes at 120 fps (72,000 frames) of the walk of examples/walk.vh, three ways, in
the same run:

* **walk**: the walk itself sampled at those 72,000 times (its spline, looping) — the
  reference for the repeat;
* **repeat**: `walk repeat N stride (0, 0, 1.1) m` over the same ten minutes — the
  walk sampled at the cycle times plus the root carried over, per frame;
* **operands**: the walk, the reach and the reach again sampled on their own — what
  the stack below has to sample anyway, its reference;
* **stack**: `mask(layer(walk repeat N stride .., reach relative rest), mirror reach on
  l_shoulder) then walk` — a layer (quaternion ⊕ on the joints the reach turns), a
  mask, a mirror and a sequence on top of the repeat.

Each is timed ``--repeat`` times, interleaved; best and median times and the cost per
frame are printed, with each composed motion's ratio to its reference. Everything is
vectorised over frames, so a composed motion should cost a small multiple of its
operands' own sampling, and memory stays proportional to the frames asked for.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import vhdsl  # noqa: E402
from vhdsl.ir import compose  # noqa: E402


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--minutes", type=float, default=10.0)
    parser.add_argument("--fps", type=float, default=120.0)
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()

    model = vhdsl.load(ROOT / "examples" / "composition.vh")
    walk, reach = model.motion("walk"), model.motion("reach")
    seconds = args.minutes * 60.0
    cycles = int(round(seconds / walk.duration))
    repeated = compose.repeat(walk, cycles, stride=(0.0, 0.0, 1.1))
    stacked = compose.sequence(
        compose.mask(compose.layer(repeated, reach, reference="rest"), [(compose.mirror(reach), "l_shoulder")]),
        walk,
    )
    times = repeated.times_at(args.fps)
    cases = {"walk": [walk], "repeat": [repeated], "operands": [walk, reach, reach], "stack": [stacked]}
    reference = {"repeat": "walk", "stack": "operands"}
    timings: dict[str, list[float]] = {name: [] for name in cases}
    for motions in cases.values():  # warm-up
        for motion in motions:
            motion.values_at(times[:1000])
    for _ in range(args.repeat):
        for name, motions in cases.items():
            start = time.perf_counter()
            for motion in motions:
                values = motion.values_at(times)
            timings[name].append(time.perf_counter() - start)
    print(f"{len(times):,} frames ({args.minutes:g} min at {args.fps:g} fps), {values.shape[1]} DOFs, best of {args.repeat}")
    for name, runs in timings.items():
        best = min(runs)
        ratio = f"  {best / min(timings[reference[name]]):5.1f}x {reference[name]}" if name in reference else ""
        print(f"  {name:<9} best {best * 1e3:8.1f} ms  median {statistics.median(runs) * 1e3:8.1f} ms  {best / len(times) * 1e9:7.0f} ns/frame{ratio}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
