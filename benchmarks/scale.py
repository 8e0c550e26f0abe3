"""Big inputs: every command on generated files, wall time and peak memory.

Run: ``python benchmarks/scale.py [--scale F] [--only NAME] [--timeout S]``. Writes the
inputs of issue 14's table into a temporary folder (``--keep DIR`` to keep them) and
runs each command on each in a fresh ``vhc`` process, printing a Markdown table:
input, size, command, wall seconds, CPU seconds (user + system: the wall time on a core
of its own, which a shared machine's wall time is not), peak resident memory (MB, the
child's ``ru_maxrss``), exit status, and whether the target holds on the CPU time
(under 10 s and 2 GB; the 100 MB frame table and the 50 MB structural file under 60 s
and 3 GB; the seconds scaled with ``--scale``, the memory not). ``fmt`` runs as ``fmt --check``, which formats and checks the result in full
and exits 1 because the generated files are not in the canonical layout.

``--scale 0.1`` makes every input a tenth as big (a quick look; the targets are for
``--scale 1``). As a reference in the same run, each input is also read and split into
words by plain Python (``reference`` rows): the least any command must do; and parsed
alone (``parse only`` rows): the syntax stage every command starts with, so that what a
command takes beyond it is visibly the later stages' (semantic check, IR, rules,
formatter, back end).

The inputs:

* ``keys``: one motion with 1,000,000 keys, 100 a second (about 41 MB), on a two-joint skeleton;
* ``frames``: a 100 MB frame table (37 channels at 120 Hz);
* ``structural``: a 50 MB file of skeletons with joints, segments and sites;
* ``siblings``: 100,000 sibling joints under one root;
* ``misspelt``: 10,000 misspelt joint names in a motion on a 100,000-joint skeleton;
* ``errors``: 100,000 errors (unknown parents) in one file.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

SK2 = "skeleton S {\n  joint pelvis root { at (0, 1, 0) m; dof rx [-90 deg, 90 deg], ty }\n  joint l_hip of pelvis { at (0.1, 0, 0) m; dof rx [-120 deg, 30 deg] }\n}\n"


def write_keys(path: Path, scale: float) -> None:
    n = max(2, int(1_000_000 * scale))
    with open(path, "w") as f:
        f.write(SK2)
        # 100 keys a second: a million keys last 10,000 s, within the range `check`
        # takes for a time (10⁵ s) and `compile`'s default 30 fps samples it 300,000 times.
        f.write(f"motion m of S {{\n  duration {n / 100:.2f} s\n  interpolate linear\n")
        for i in range(n):
            f.write(f"  key {i / 100:.2f} s {{ pelvis.rx = {i % 80} deg }}\n")
        f.write("}\n")


def write_frames(path: Path, scale: float) -> None:
    joints = [f"l_j{i}" for i in range(36)]
    target = int(100_000_000 * scale)
    row = " ".join(f"{(i * 7) % 90 - 45}.{i % 10}25" for i in range(37)) + "\n"
    rows = max(2, target // len(row))
    with open(path, "w") as f:
        f.write("skeleton S {\n  joint root root { at (0, 1, 0) m; dof ty [-2 m, 2 m] }\n")
        parent = "root"
        for j in joints:
            f.write(f"  joint {j} of {parent} {{ at (0, 0.01, 0) m; dof rx }}\n")
            parent = j
        f.write("}\nmotion m of S {\n  rate 120 Hz\n  channels root.ty cm, " + ", ".join(f"{j}.rx deg" for j in joints) + "\n  frames {|\n")
        for _ in range(rows):
            f.write(row)
        f.write("  |}\n}\n")


def write_structural(path: Path, scale: float) -> None:
    target = int(50_000_000 * scale)
    joint = (
        "  joint {n} of {p} {{\n    at (0.01, -0.2, 0.003) m\n    dof rx [-120 deg, 30 deg], ry [-45 deg, 45 deg]\n"
        "    segment {n}_seg {{ length 0.01 H; mass 0.0001 BM; com 0.45; site {n}_tip at end }}\n  }}\n"
    )
    with open(path, "w") as f:
        written, k = 0, 0
        while written < target:
            head = f"skeleton S{k}(height = 1.75 m, body_mass = 70 kg) {{\n  joint r{k} root {{ at (0, 1, 0) m }}\n"
            f.write(head)
            written += len(head)
            parent = f"r{k}"
            for i in range(200):
                text = joint.format(n=f"j{k}_{i}", p=parent)
                parent = f"j{k}_{i}" if i % 20 else f"r{k}"
                f.write(text)
                written += len(text)
            f.write("}\n")
            k += 1


def write_siblings(path: Path, scale: float) -> None:
    n = max(2, int(100_000 * scale))
    with open(path, "w") as f:
        f.write("skeleton S {\n  joint root root { at (0, 1, 0) m }\n")
        for i in range(n):
            f.write(f"  joint s{i} of root {{ at (0, 0.001, 0) m; dof rx }}\n")
        f.write("}\n")


def write_misspelt(path: Path, scale: float) -> None:
    joints, wrong = max(2, int(100_000 * scale)), max(1, int(10_000 * scale))
    with open(path, "w") as f:
        f.write("skeleton S {\n  joint root root { at (0, 1, 0) m; dof rx }\n")
        for i in range(joints):
            f.write(f"  joint limb_{i:06d} of root {{ at (0, 0.001, 0) m; dof rx }}\n")
        f.write("}\nmotion m of S {\n  duration 1 s\n  key 0 s {\n")
        f.write(";\n".join(f"    lmib_{i:06d}.rx = 0 deg" for i in range(wrong)))
        f.write("\n  }\n}\n")


def write_errors(path: Path, scale: float) -> None:
    n = max(1, int(100_000 * scale))
    with open(path, "w") as f:
        f.write("skeleton S {\n  joint root root { at (0, 1, 0) m }\n")
        for i in range(n):
            f.write(f"  joint e{i} of missing{i} {{ at (0, 0, 0) m }}\n")
        f.write("}\n")


INPUTS = {
    "keys": (write_keys, ["check", "compile", "lint", "fmt"]),
    "frames": (write_frames, ["check", "compile"]),
    "structural": (write_structural, ["check", "lint", "fmt"]),
    "siblings": (write_siblings, ["check", "compile", "fmt"]),
    "misspelt": (write_misspelt, ["check"]),
    "errors": (write_errors, ["check"]),
}
BIG = {"frames", "structural"}  # the 60 s / 3 GB rows


def command_line(command: str, path: Path, out: Path) -> list[str]:
    vhc = [sys.executable, "-m", "vhdsl"]
    if command == "compile":
        return vhc + ["compile", str(path), "-o", str(out / f"{path.stem}.x3d")]
    if command == "fmt":
        return vhc + ["fmt", "--check", "-q", str(path)]
    return vhc + [command, str(path)]


def measure(argv: list[str], timeout: float) -> tuple[float, float, float, int | str]:
    """(wall s, CPU s, peak RSS MB, exit status or "timeout") of one child process.
    CPU s (user + system) is what the wall time would be on a core of its own: on a
    shared machine the wall time also counts the waiting for one."""
    started = time.perf_counter()
    process = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, cwd=ROOT)
    deadline = started + timeout
    while True:
        pid, status, usage = os.wait4(process.pid, os.WNOHANG)
        if pid:
            return time.perf_counter() - started, usage.ru_utime + usage.ru_stime, usage.ru_maxrss / 1024, os.waitstatus_to_exitcode(status)
        if time.perf_counter() > deadline:
            process.kill()
            _, _, usage = os.wait4(process.pid, 0)
            return time.perf_counter() - started, usage.ru_utime + usage.ru_stime, usage.ru_maxrss / 1024, "timeout"
        time.sleep(0.05)


REFERENCE = "import sys; len(open(sys.argv[1], encoding='utf-8').read().split())"
#: The syntax stage alone (lexer, LALR parser, AST): what every command pays first, so
#: the rest of a command's time is the semantic stage, IR, rules, formatter or back end.
PARSE_ONLY = (
    "import sys; from vhdsl.source import SourceFile; from vhdsl.syntax.parser import parse_source; "
    "data = open(sys.argv[1], 'rb').read(); parse_source(SourceFile(sys.argv[1], data.decode('utf-8'), data))"
)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scale", type=float, default=1.0)
    parser.add_argument("--only", action="append", choices=sorted(INPUTS))
    parser.add_argument("--timeout", type=float, default=600.0, help="seconds before a command is stopped (default 600)")
    parser.add_argument("--keep", metavar="DIR", help="write the inputs here and keep them")
    args = parser.parse_args()
    folder = Path(args.keep) if args.keep else Path(tempfile.mkdtemp(prefix="vhscale-"))
    folder.mkdir(parents=True, exist_ok=True)
    print(f"scale {args.scale:g}, inputs in {folder}\n")
    print("| input | size | command | wall s | CPU s | peak MB | exit | target |")
    print("|---|---|---|---|---|---|---|---|")
    for name in args.only or list(INPUTS):
        write, commands = INPUTS[name]
        path = folder / f"{name}.vh"
        write(path, args.scale)
        size = f"{path.stat().st_size / 1e6:.1f} MB"
        limit_s, limit_mb = (60, 3072) if name in BIG else (10, 2048)
        wall, cpu, peak, status = measure([sys.executable, "-c", REFERENCE, str(path)], args.timeout)
        print(f"| {name} | {size} | reference (read + split) | {wall:.1f} | {cpu:.1f} | {peak:.0f} | {status} | |", flush=True)
        wall, cpu, peak, status = measure([sys.executable, "-c", PARSE_ONLY, str(path)], args.timeout)
        print(f"| {name} | {size} | parse only (syntax stage) | {wall:.1f} | {cpu:.1f} | {peak:.0f} | {status} | |", flush=True)
        for command in commands:
            wall, cpu, peak, status = measure(command_line(command, path, folder), args.timeout)
            # the target is judged on the CPU time (the wall time on a core of its own),
            # scaled with the input: at --scale 0.1 a 10 s target is 1 s
            seconds = limit_s * min(1.0, args.scale)
            held = "yes" if status != "timeout" and cpu < seconds and peak < limit_mb else "no"
            print(f"| {name} | {size} | {command} | {wall:.1f} | {cpu:.1f} | {peak:.0f} | {status} | {held} (< {seconds:g} s, < {limit_mb / 1024:g} GB) |", flush=True)
        if not args.keep:
            path.unlink()


if __name__ == "__main__":
    main()
