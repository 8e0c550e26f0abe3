"""Big inputs: every command on generated files, split by stage: CPU time and peak memory.

Run: ``python benchmarks/scale.py [--scale F] [--only NAME] [--against REV] [--timeout S]``.
Writes the inputs of issue 14's table into a temporary folder (``--keep DIR`` to keep
them) and runs each command on each in a fresh ``vhc`` process, printing a Markdown
table: input, size, command, the code measured (``this`` tree, or ``REV``), wall
seconds, CPU seconds (user + system: the wall time on a core of its own, which a shared
machine's wall time is not), peak resident memory (MB: the highest of the stages' peaks), the
same split by stage, exit status, and whether the target holds on the CPU time (under
10 s and 2 GB; the 100 MB frame table and the 50 MB structural file under 60 s and
3 GB; the seconds scaled with ``--scale``, the memory not). ``fmt`` runs as ``fmt
--check``, which formats and checks the result in full and exits 1 because the
generated files are not in the canonical layout.

**Stages.** The child process is the real ``vhc`` command (``vhdsl.cli.main``) with the
entry point of each stage wrapped as its module is imported: ``parse`` (the syntax
stage: lexer, LALR parser, AST; every command starts with it, and ``fmt`` parses its
result again), ``semantic`` (the loader: names, units, checks), ``ir`` (lowering and
constraint solving), ``lint`` (the rules and their runner), ``fmt`` (printer and AST
comparison), ``emit`` (the back end), ``diagnostics`` (rendering) and ``other`` (start-up,
imports, argument parsing, writing). Each stage's cell is its own CPU seconds (time spent
in a stage called from another one counts for the inner one) and the peak resident
memory while it ran (Linux's ``VmHWM``, reset at each change of stage through
``/proc/self/clear_refs``), so the later stages are measured apart from the parse.

``--against REV`` also runs every command on the vhdsl package of git revision REV
(``git archive``), in the same run, one row after the other: a change's before and
after on the same machine at the same load. ``--scale 0.1`` makes every input a tenth as
big (a quick look; the targets are for ``--scale 1``). As a reference, each input is
also read and split into words by plain Python (``reference`` rows): the least any
command must do. The load average is printed before and after.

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
import json
import os
import re
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

SK2 = "skeleton S {\n  joint pelvis root { at (0, 1, 0) m; dof rx [-90 deg, 90 deg], ty }\n  joint l_hip of pelvis { at (0.1, 0, 0) m; dof rx [-120 deg, 30 deg] }\n}\n"


def write_keys(f, scale: float) -> None:
    n = max(2, int(1_000_000 * scale))
    f.write(SK2)
    # 100 keys a second: a million keys last 10,000 s, within the range `check`
    # takes for a time (10⁵ s) and `compile`'s default 30 fps samples it 300,000 times.
    f.write(f"motion m of S {{\n  duration {n / 100:.2f} s\n  interpolate linear\n")
    f.writelines(f"  key {i / 100:.2f} s {{ pelvis.rx = {i % 80} deg }}\n" for i in range(n))
    f.write("}\n")


def write_frames(f, scale: float) -> None:
    joints = [f"l_j{i}" for i in range(36)]
    row = " ".join(f"{(i * 7) % 90 - 45}.{i % 10}25" for i in range(37)) + "\n"
    rows = max(2, int(100_000_000 * scale) // len(row))
    f.write("skeleton S {\n  joint root root { at (0, 1, 0) m; dof ty [-2 m, 2 m] }\n")
    for parent, j in zip(["root", *joints], joints):
        f.write(f"  joint {j} of {parent} {{ at (0, 0.01, 0) m; dof rx }}\n")
    f.write("}\nmotion m of S {\n  rate 120 Hz\n  channels root.ty cm, " + ", ".join(f"{j}.rx deg" for j in joints) + "\n  frames {|\n")
    f.writelines(row for _ in range(rows))
    f.write("  |}\n}\n")


def write_structural(f, scale: float) -> None:
    target = int(50_000_000 * scale)
    joint = (
        "  joint {n} of {p} {{\n    at (0.01, -0.2, 0.003) m\n    dof rx [-120 deg, 30 deg], ry [-45 deg, 45 deg]\n"
        "    segment {n}_seg {{ length 0.01 H; mass 0.0001 BM; com 0.45; site {n}_tip at end }}\n  }}\n"
    )
    written, k = 0, 0
    while written < target:
        parts = [f"skeleton S{k}(height = 1.75 m, body_mass = 70 kg) {{\n  joint r{k} root {{ at (0, 1, 0) m }}\n"]
        parent = f"r{k}"
        for i in range(200):  # chains of 20 under the root
            parts.append(joint.format(n=f"j{k}_{i}", p=parent))
            parent = f"j{k}_{i}" if i % 20 else f"r{k}"
        parts.append("}\n")
        text = "".join(parts)
        f.write(text)
        written += len(text)
        k += 1


def _skeleton_of(f, joints, line: str) -> None:
    """A skeleton ``S`` with a root and one joint line per name in ``joints``."""
    f.write("skeleton S {\n  joint root root { at (0, 1, 0) m; dof rx }\n")
    f.writelines(line.format(j) for j in joints)
    f.write("}\n")


def write_siblings(f, scale: float) -> None:
    _skeleton_of(f, (f"s{i}" for i in range(max(2, int(100_000 * scale)))), "  joint {} of root {{ at (0, 0.001, 0) m; dof rx }}\n")


def write_misspelt(f, scale: float) -> None:
    joints, wrong = max(2, int(100_000 * scale)), max(1, int(10_000 * scale))
    _skeleton_of(f, (f"limb_{i:06d}" for i in range(joints)), "  joint {} of root {{ at (0, 0.001, 0) m; dof rx }}\n")
    f.write("motion m of S {\n  duration 1 s\n  key 0 s {\n")
    f.write(";\n".join(f"    lmib_{i:06d}.rx = 0 deg" for i in range(wrong)))
    f.write("\n  }\n}\n")


def write_errors(f, scale: float) -> None:
    _skeleton_of(f, (f"e{i} of missing{i}" for i in range(max(1, int(100_000 * scale)))), "  joint {} {{ at (0, 0, 0) m }}\n")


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
    """The ``vhc`` arguments of one command on ``path`` (outputs go to ``out``)."""
    if command == "compile":
        return ["compile", str(path), "-o", str(out / f"{path.stem}.x3d")]
    if command == "fmt":
        return ["fmt", "--check", "-q", str(path)]
    return [command, str(path)]


# ------------------------------------------------------------------ the stages (child side)

#: (module, attribute path, stage): the entry points wrapped in the child, each when
#: its module is first imported (so the command imports what it would anyway).
STAGE_ENTRIES = [
    ("vhdsl.syntax.parser", "parse_source", "parse"),
    ("vhdsl.semantic.loader", "Loader.load", "semantic"),
    ("vhdsl.semantic.loader", "Loader.load_text", "semantic"),
    ("vhdsl.ir.model", "Model.skeleton", "ir"),
    ("vhdsl.ir.model", "Model.motion", "ir"),
    ("vhdsl.ir.model", "solve_diagnostics", "ir"),
    ("vhdsl.rules.runner", "lint_file", "lint"),
    ("vhdsl.format", "format_source", "fmt"),
    ("vhdsl.format", "check_equivalent", "fmt"),
    ("vhdsl.backends.targets", "emit_model", "emit"),
    ("vhdsl.cli", "print_diagnostics", "diagnostics"),
    *(("vhdsl.diagnostics.render", f"render_{f}", "diagnostics") for f in ("text", "concise", "json", "github", "sarif")),
]
STAGES = ["parse", "semantic", "ir", "lint", "fmt", "emit", "diagnostics", "other"]


def _high_water_kb() -> int:
    with open("/proc/self/status") as f:
        return int(re.search(r"VmHWM:\s+(\d+)", f.read()).group(1))


class StageClock:
    """Exclusive CPU seconds and peak RSS per stage: ``cpu`` and ``peak_mb`` map a stage
    to its figures; ``stack`` holds the stages entered (``other`` at the bottom)."""

    def __init__(self):
        self.cpu: dict[str, float] = {}
        self.peak_mb: dict[str, float] = {}
        self.stack = ["other"]
        self.last = time.process_time()

    def _close_interval(self) -> None:
        """Charge the time and memory since the last change to the stage on top."""
        now, stage = time.process_time(), self.stack[-1]
        self.cpu[stage] = self.cpu.get(stage, 0.0) + now - self.last
        self.peak_mb[stage] = max(self.peak_mb.get(stage, 0.0), _high_water_kb() / 1024)
        with open("/proc/self/clear_refs", "w") as f:  # the high-water mark restarts here
            f.write("5")
        self.last = time.process_time()

    def wrap(self, fn, stage: str):
        def timed(*args, **kwargs):
            if self.stack[-1] == stage:  # nested in itself: nothing changes
                return fn(*args, **kwargs)
            self._close_interval()
            self.stack.append(stage)
            try:
                return fn(*args, **kwargs)
            finally:
                self._close_interval()
                self.stack.pop()

        timed.__wrapped__ = fn
        return timed

    def patch(self, module) -> None:
        for name, attribute, stage in STAGE_ENTRIES:
            if name != module.__name__:
                continue
            owner, _, leaf = attribute.rpartition(".")
            holder = getattr(module, owner) if owner else module
            original = getattr(holder, leaf)
            setattr(holder, leaf, self.wrap(original, stage))
            renderers = getattr(module, "RENDERERS", None)
            if isinstance(renderers, dict):  # the table lint and the cli look renderers up in
                for key, fn in renderers.items():
                    if fn is original:
                        renderers[key] = getattr(holder, leaf)


class _PatchingFinder:
    """A meta-path finder that lets the normal import run, then wraps the module's
    stage entry points before anyone imports names from it."""

    def __init__(self, clock: StageClock):
        self.clock = clock
        self.wanted = {name for name, _, _ in STAGE_ENTRIES}

    def find_spec(self, name, path=None, target=None):
        if name not in self.wanted:
            return None
        self.wanted.discard(name)  # the real finders find it; this one only watches
        import importlib.util

        spec = importlib.util.find_spec(name)
        if spec is None or spec.loader is None:
            return None
        exec_module, clock = spec.loader.exec_module, self.clock

        class Loader:
            def create_module(self, spec):
                return None

            def exec_module(self, module):
                exec_module(module)
                clock.patch(module)

        spec.loader = Loader()
        return spec


def child(tree: str, report: str, argv: list[str]) -> None:
    """Run ``vhc argv`` with the vhdsl package of ``tree`` and write the stages to ``report``."""
    sys.path.insert(0, tree)
    clock = StageClock()
    sys.meta_path.insert(0, _PatchingFinder(clock))
    status: object = 0
    try:
        from vhdsl.cli import main

        status = main(argv)
    except SystemExit as stop:
        status = stop.code
    clock._close_interval()
    Path(report).write_text(json.dumps({"cpu": clock.cpu, "peak_mb": clock.peak_mb}))
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(status if isinstance(status, int) else 2)


# ------------------------------------------------------------------ measuring (parent side)


@dataclass
class Run:
    """One child process: ``wall`` and ``cpu`` seconds, ``peak`` MB, ``status`` (exit
    code or "timeout"), and ``stages`` (stage -> (CPU s, peak MB)) when it reported them."""

    wall: float
    cpu: float
    peak: float
    status: int | str
    stages: dict[str, tuple[float, float]] = field(default_factory=dict)


def measure(argv: list[str], timeout: float, report: Path | None = None) -> Run:
    """Run ``argv`` (stdout and stderr discarded) and measure it with ``wait4``."""
    started = time.perf_counter()
    # cold: the parse cache (VHC_NO_CACHE) would serve a file parsed by an earlier row
    process = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, cwd=ROOT, env={**os.environ, "VHC_NO_CACHE": "1"})
    deadline = started + timeout
    status: int | str
    while True:
        pid, code, usage = os.wait4(process.pid, os.WNOHANG)
        if pid:
            status = os.waitstatus_to_exitcode(code)
            break
        if time.perf_counter() > deadline:
            process.kill()
            _, _, usage = os.wait4(process.pid, 0)
            status = "timeout"
            break
        time.sleep(0.05)
    run = Run(time.perf_counter() - started, usage.ru_utime + usage.ru_stime, usage.ru_maxrss / 1024, status)
    if report is not None and report.exists():
        data = json.loads(report.read_text())
        run.stages = {s: (data["cpu"][s], data["peak_mb"][s]) for s in data["cpu"]}
        # resetting the high-water mark resets ru_maxrss too: the peak is the stages' peak
        run.peak = max(peak for _, peak in run.stages.values())
        report.unlink()
    return run


REFERENCE = "import sys; len(open(sys.argv[1], encoding='utf-8').read().split())"
HEADER = ["input", "size", "command", "code", "wall s", "CPU s", "peak MB", *STAGES, "exit", "target"]


def _cells(run: Run) -> list[str]:
    """A stage's cell: ``CPU s / peak MB``; empty when the stage did not run."""
    return [f"{run.stages[s][0]:.2f} / {run.stages[s][1]:.0f}" if s in run.stages else "" for s in STAGES]


def row(name: str, size: str, command: str, code: str, run: Run, target: str = "") -> str:
    cells = [name, size, command, code, f"{run.wall:.1f}", f"{run.cpu:.1f}", f"{run.peak:.0f}", *_cells(run), str(run.status), target]
    return "| " + " | ".join(cells) + " |"


def export(rev: str, folder: Path) -> Path:
    """The vhdsl package of git revision ``rev`` with the grammar and stdlib it reads from
    the checkout, unpacked under ``folder``."""
    tree = folder / f"tree-{re.sub(r'[^A-Za-z0-9_.-]', '_', rev)}"
    tree.mkdir(parents=True, exist_ok=True)
    archive = subprocess.run(["git", "archive", rev, "vhdsl", "grammar", "stdlib"], cwd=ROOT, check=True, capture_output=True).stdout
    subprocess.run(["tar", "-x", "-C", str(tree)], input=archive, check=True)
    return tree


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scale", type=float, default=1.0)
    parser.add_argument("--only", action="append", choices=sorted(INPUTS))
    parser.add_argument("--command", action="append", help="run only these commands (check, compile, lint, fmt)")
    parser.add_argument("--against", metavar="REV", help="also run every command on the vhdsl of git revision REV, in the same run")
    parser.add_argument("--timeout", type=float, default=600.0, help="seconds before a command is stopped (default 600)")
    parser.add_argument("--keep", metavar="DIR", help="write the inputs here and keep them")
    parser.add_argument("--child", nargs=2, metavar=("TREE", "REPORT"), help=argparse.SUPPRESS)
    args, rest = parser.parse_known_args()
    if args.child:
        child(args.child[0], args.child[1], rest[1:] if rest[:1] == ["--"] else rest)
    folder = Path(args.keep) if args.keep else Path(tempfile.mkdtemp(prefix="vhscale-"))
    folder.mkdir(parents=True, exist_ok=True)
    trees = [("this", ROOT)] + ([(args.against, export(args.against, folder))] if args.against else [])
    report = folder / "stages.json"
    print(f"scale {args.scale:g}, inputs in {folder}, load average {Path('/proc/loadavg').read_text().split(' ', 3)[:3]}\n")
    print("| " + " | ".join(HEADER) + " |")
    print("|" + "---|" * len(HEADER))
    for name in args.only or list(INPUTS):
        write, commands = INPUTS[name]
        path = folder / f"{name}.vh"
        with open(path, "w") as f:
            write(f, args.scale)
        size = f"{path.stat().st_size / 1e6:.1f} MB"
        limit_s, limit_mb = (60, 3072) if name in BIG else (10, 2048)
        seconds = limit_s * min(1.0, args.scale)  # at --scale 0.1 a 10 s target is 1 s
        print(row(name, size, "reference (read + split)", "", measure([sys.executable, "-c", REFERENCE, str(path)], args.timeout)), flush=True)
        for command in commands:
            if args.command and command not in args.command:
                continue
            for code, tree in trees:
                argv = [sys.executable, str(Path(__file__).resolve()), "--child", str(tree), str(report), "--", *command_line(command, path, folder)]
                run = measure(argv, args.timeout, report)
                held = "yes" if run.status != "timeout" and run.cpu < seconds and run.peak < limit_mb else "no"
                print(row(name, size, command, code, run, f"{held} (< {seconds:g} s, < {limit_mb / 1024:g} GB)"), flush=True)
        if not args.keep:
            path.unlink()
    print(f"\nload average at the end {Path('/proc/loadavg').read_text().split(' ', 3)[:3]}")


if __name__ == "__main__":
    main()
