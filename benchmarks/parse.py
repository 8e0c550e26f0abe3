"""Parser throughput: structural text, the dense frame form, and `vhc --version`.

Run: ``python benchmarks/parse.py``. Prints MB/s (by wall and by CPU time: the
machine may be shared) for

* structural .vh text (skeletons and keyed motions, formatted as `vhc fmt` would,
  with comments) parsed to the AST, beside plain lark LALR (its own contextual lexer,
  building a parse tree) on the same text and grammar: a reference in the same run;
* skeletons only, in the shape of ``benchmarks/scale.py``'s structural input (issue 14's
  50 MB file: joints with limits, segments, sites), beside plain lark on that text too;
* a motion of 20,000 key blocks (the shape of big files);
* the dense form (a 120 Hz frame table, 37 channels) parsed to the AST;
* the same dense table parsed by plain lark LALR as ordinary tokens (a reference in
  the same run: what the table would cost without the one-token design);

and the wall time of ``vhc --version`` (best of 10 fresh processes). It ends with one
table: each measure, its goal (issue 15: structural text at 1.5 MB/s or more, i.e. about
1.65x plain lark on an idle machine; issue 14: a million keys, 38 MB, parsed well under
5 s, i.e. 7.6 MB/s), its anchor in the same run and the figure, with the load average.
"""

from __future__ import annotations

import math
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from vhdsl.source import SourceFile  # noqa: E402
from vhdsl.syntax.parser import lark_parser, parse_source  # noqa: E402

JOINT = """\
  // {name}: a three-DOF joint with a segment and a site
  joint {name} of {parent} {{
    at (0.0123, -0.2456, 0.0031) m
    orient (0, 0, 1) 2.5 deg
    dof rx [-120 deg, 30 deg], ry [-45 deg, 45 deg], rz [-30 deg, 45 deg]
    segment {name}_seg {{
      length 0.211 H
      mass 0.1 BM
      com 0.455
      gyration 0.540 about proximal
      site {name}_tip at end
    }}
  }}
"""

KEY = """\
  key {t:.3f} s {{ j{a}.rx = {x:.2f} deg; j{a}.ry = {y:.2f} deg; j{b}.rz = {z:.2f} deg }}
"""


def structural_text(joints: int = 400, keys: int = 2000) -> str:
    parts = ["/* A synthetic skeleton and motion in canonical layout. */\n",
             "skeleton Big(height = 1.75 m, body_mass = 70 kg) {\n",
             "  joint j0 root {\n    at (0, 0.9, 0) m\n    dof tx, ty, tz, rx, ry, rz\n  }\n"]
    for i in range(1, joints):
        parts.append(JOINT.format(name=f"j{i}", parent=f"j{(i - 1) // 2}"))
    parts.append("}\n\nmotion wave of Big {\n  duration 100 s\n  loop\n  interpolate bspline\n")
    for k in range(keys):
        t = 100.0 * k / keys
        parts.append(KEY.format(t=t, a=1 + k % (joints - 1), b=1 + (k * 7) % (joints - 1),
                                x=10 * math.sin(k), y=10 * math.cos(k), z=5 * math.sin(0.3 * k)))
    parts.append("}\n")
    return "".join(parts)


def skeleton_text(size: int = 300_000) -> str:
    """About ``size`` bytes of skeletons written as benchmarks/scale.py writes its
    structural input (chains of joints, each with limits and a segment with a site)."""
    import io

    sys.path.insert(0, str(ROOT / "benchmarks"))
    from scale import write_structural

    out = io.StringIO()
    write_structural(out, size / 50_000_000)
    return out.getvalue()


KEY_BLOCKS = 20_000


def keyed_text(keys: int = KEY_BLOCKS) -> str:
    """A skeleton and one motion of ``keys`` key blocks in canonical layout (the bulk
    of big files: issue 14's 1M-key input is this shape)."""
    joints = ["pelvis"] + [f"j{i}" for i in range(1, 20)]
    parts = ["skeleton Big {\n  joint pelvis root {\n    at (0, 0.9, 0) m\n    dof tx, ty, tz, rx, ry, rz\n  }\n"]
    for i in range(1, 20):
        parts.append(f"  joint j{i} of {joints[(i - 1) // 2]} {{\n    at (0, -0.1, 0) m\n    dof rx, ry, rz\n  }}\n")
    parts.append("}\n\nmotion take of Big {\n  duration 1000 s\n")
    for k in range(keys):
        a, b = joints[1 + k % 19], joints[1 + (k * 7) % 19]
        parts.append(f"  key {k * 0.05:.2f} s {{ {a}.rx = {10 * math.sin(k):.2f} deg; {a}.rz = {-5 * math.cos(k):.2f} deg; {b}.ry = {k % 30} deg }}\n")
    parts.append("}\n")
    return "".join(parts)


def dense_text(frames: int = 50_000, channels: int = 37) -> tuple[str, str]:
    import numpy as np

    rng = np.random.default_rng(1)
    table = rng.normal(0, 30, size=(frames, channels))
    rows = "\n".join(" ".join(f"{v:.4f}" for v in row) for row in table)
    names = ", ".join(f"j{c % 10}.r{'xyz'[c % 3]} deg" for c in range(channels))
    head = f"motion mocap of Big {{\n  rate 120 Hz\n  channels {names}\n  frames {{|\n"
    return head + rows + "\n  |}\n}\n", rows


def rate(fn, size: int, repeat: int = 5) -> tuple[float, float]:
    """(MB/s by wall time, MB/s by CPU time), median of ``repeat`` runs."""
    walls, cpus = [], []
    for _ in range(repeat):
        start, start_cpu = time.perf_counter(), time.process_time()
        fn()
        walls.append(time.perf_counter() - start)
        cpus.append(time.process_time() - start_cpu)
    return size / statistics.median(walls) / 1e6, size / statistics.median(cpus) / 1e6


def show(label: str, rates: tuple[float, float], note: str) -> None:
    print(f"{label:34}{rates[0]:7.2f} MB/s wall {rates[1]:7.2f} MB/s CPU   {note}")


def main() -> None:
    from lark import Lark

    from vhdsl.syntax.grammar import grammar_text

    load = ' '.join(f'{x:.2f}' for x in os.getloadavg())
    print(f"load average {load}; medians of 5 runs")
    table = []
    lark_parser()  # build (or load) the tables outside the timings
    structural = structural_text()
    size = len(structural.encode())
    module, problems = parse_source(SourceFile("structural.vh", structural))
    assert module is not None and not problems, problems
    ours = rate(lambda: parse_source(SourceFile("s.vh", structural)), size)
    show("structural text -> AST", ours, f"({size / 1e6:.2f} MB)")
    # Reference: plain lark LALR (its contextual lexer, a parse tree, no AST) on the
    # same text and grammar.
    plain = Lark(grammar_text(), parser="lalr")
    reference = rate(lambda: plain.parse(structural), size)
    show("  plain lark LALR, same text", reference, f"(reference; ours / lark: {ours[0] / reference[0]:.2f}x wall, {ours[1] / reference[1]:.2f}x CPU)")
    table.append(("structural text -> AST", "≥ 1.5 MB/s (≈ 1.65× plain lark)", f"plain lark LALR {reference[1]:.2f} MB/s", ours[1], ours[1] / reference[1], ours[1] >= 1.5))

    skeletons = skeleton_text()
    size = len(skeletons.encode())
    module, problems = parse_source(SourceFile("skeletons.vh", skeletons))
    assert module is not None and not problems, problems
    read = rate(lambda: parse_source(SourceFile("j.vh", skeletons)), size)
    show("skeletons only -> AST", read, f"({size / 1e6:.2f} MB: scale.py's structural shape)")
    plain_skeletons = rate(lambda: plain.parse(skeletons), size, 3)
    show("  plain lark LALR, same text", plain_skeletons, f"(reference; ours / lark: {read[1] / plain_skeletons[1]:.2f}x CPU)")
    table.append(("skeletons only -> AST", "none of its own (issue 14: 50 MB checked < 60 s)", f"plain lark LALR {plain_skeletons[1]:.2f} MB/s", read[1], read[1] / plain_skeletons[1], None))

    keys = keyed_text()
    size = len(keys.encode())
    module, problems = parse_source(SourceFile("keys.vh", keys))
    assert module is not None and not problems, problems
    keyed = rate(lambda: parse_source(SourceFile("k.vh", keys)), size)
    show("key blocks -> AST", keyed, f"({size / 1e6:.2f} MB: a motion of {KEY_BLOCKS:,} keys)")
    table.append(("key blocks -> AST", "≥ 7.6 MB/s (1M keys, 38 MB, < 5 s)", f"plain lark LALR {reference[1]:.2f} MB/s (structural)", keyed[1], keyed[1] / reference[1], keyed[1] >= 7.6))

    dense, rows = dense_text()
    size = len(dense.encode())
    module, problems = parse_source(SourceFile("dense.vh", dense))
    assert module is not None and not problems, problems
    show("dense frames -> AST", rate(lambda: parse_source(SourceFile("d.vh", dense)), size, 3), f"({size / 1e6:.2f} MB)")

    # Reference: the same numbers as ordinary tokens through plain lark LALR.
    rows_parser = Lark(r"""
        start: row+
        row: NUMBER+ _NL
        _NL: /\n/
        NUMBER: /-?\d+(\.\d+)?/
        %ignore " "
    """, parser="lalr")
    sample = "\n".join(rows.split("\n")[:5000]) + "\n"
    show("  plain lark rows", rate(lambda: rows_parser.parse(sample), len(sample), 1), "(reference)")

    env = dict(os.environ, PYTHONPATH=str(ROOT))
    best = math.inf
    for _ in range(10):
        start = time.perf_counter()
        subprocess.run([sys.executable, "-m", "vhdsl", "--version"], check=True, env=env, capture_output=True)
        best = min(best, time.perf_counter() - start)
    print(f"vhc --version   : {best * 1000:7.1f} ms (best of 10, wall)")

    print(f"\n| measure (CPU time, load {load}) | goal | anchor, same run | figure MB/s | ratio to anchor | holds |")
    print("|---|---|---|---:|---:|---|")
    for name, goal, anchor, figure, ratio, holds in table:
        print(f"| {name} | {goal} | {anchor} | {figure:.2f} | {ratio:.2f}× | {'—' if holds is None else 'yes' if holds else 'no'} |")


if __name__ == "__main__":
    main()
