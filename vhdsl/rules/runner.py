"""Run the full check and then the lint rules over files and folders.

:func:`lint_paths` expands the paths (a folder means every ``*.vh`` below it, sorted;
folders whose names start with ``.`` and ``node_modules`` / ``__pycache__`` are
skipped), lints each file — in worker processes with ``jobs > 1`` — and returns the
diagnostics in a stable order: files in the order found, then each file's findings by
position and code. Output never depends on ``jobs`` or on scheduling.

Per file: the semantic check runs first (as :func:`vhdsl.cli.analyze_path` does, with
the stdlib and other leaf modules checked once per process, :mod:`.module_cache`), so every
VH0xx/VH1xx/VH40x finding is reported; when it found no errors, every enabled rule
runs on the checked program. Then severity overrides, select/ignore and inline
suppressions are applied.
"""

from __future__ import annotations

import os
import sys
import time
from dataclasses import dataclass, field, replace
from pathlib import Path

from vhdsl.diagnostics.model import Diagnostic
from vhdsl.rules.config import UNSILENCEABLE, Config

SKIPPED_FOLDERS = {"node_modules", "__pycache__"}


@dataclass
class LintResult:
    """``files`` linted (in order); ``diagnostics`` (stable order); ``sources`` for
    the renderers (only files that diagnostics point into)."""

    files: list[str] = field(default_factory=list)
    diagnostics: list[Diagnostic] = field(default_factory=list)
    sources: dict = field(default_factory=dict)


def collect_files(paths: list[str]) -> tuple[list[str], list[Diagnostic]]:
    """The .vh files named by ``paths`` (files as given, folders recursively), each
    once, and VH901 for paths that do not exist."""
    from vhdsl.diagnostics import diagnostic

    files: list[str] = []
    seen: set[Path] = set()
    problems: list[Diagnostic] = []

    def add(path: Path, shown: str) -> None:
        resolved = path.resolve()
        if resolved not in seen:
            seen.add(resolved)
            files.append(shown)

    for raw in paths:
        path = Path(raw)
        if path.is_dir():
            found = []
            for folder, subfolders, names in os.walk(path):
                subfolders[:] = sorted(d for d in subfolders if not d.startswith(".") and d not in SKIPPED_FOLDERS)
                found.extend(Path(folder) / n for n in names if n.endswith(".vh"))
            for file in sorted(found, key=lambda p: p.relative_to(path).parts):
                add(file, str(file))
        elif path.is_file():
            add(path, raw)
        else:
            problems.append(diagnostic("VH901", f"cannot read `{raw}`: it does not exist", None))
    return files, problems


def lint_file(path: str, config: Config, rules=None) -> tuple[list[Diagnostic], dict]:
    """Check and lint one file: (diagnostics in stable order, the sources they need)."""
    from vhdsl.diagnostics import diagnostic
    from vhdsl.rules.base import Context, all_rules
    from vhdsl.rules.module_cache import analyze

    rules = rules if rules is not None else [r() for r in all_rules() if config.enabled(r.code)]
    program, diagnostics, sources = analyze(path)
    diagnostics = list(diagnostics)
    if program is not None and any(m.source is not None or m.constraints for m in program.motions.values()):
        from vhdsl.ir.model import solve_diagnostics

        diagnostics = solve_diagnostics(program, diagnostics)
    if program is not None:
        ctx = Context(program, sources, config, path)
        for rule in rules:
            try:
                diagnostics.extend(rule.check(ctx))
            except Exception as error:  # noqa: BLE001 - a crashing rule is a vhc bug, reported as one
                diagnostics.append(
                    diagnostic(
                        "VH902",
                        f"rule {rule.code} ({rule.name}) failed on this file: {type(error).__name__}: {error}",
                        None,
                        help="this is a bug in vhc, not in your file; please report it with the input",
                    )
                )
    diagnostics = apply_config(diagnostics, sources, config)
    diagnostics.sort(key=lambda d: _order(d, path))
    needed = {d.span.path for d in diagnostics if d.span} | {l.span.path for d in diagnostics for l in d.labels}
    return diagnostics, {p: s for p, s in sources.items() if p in needed}


def apply_config(diagnostics: list[Diagnostic], sources: dict, config: Config) -> list[Diagnostic]:
    """Severity overrides, select/ignore and inline suppressions."""
    from vhdsl.diagnostics.codes import CODES
    from vhdsl.rules.suppress import suppressions

    cache: dict[str, list] = {}
    out = []
    for d in diagnostics:
        if not config.enabled(d.code):
            continue
        if d.span is not None and not d.code.startswith(UNSILENCEABLE) and d.span.path in sources:
            source = sources[d.span.path]
            if d.span.path not in cache:
                cache[d.span.path] = suppressions(source)
            if cache[d.span.path]:
                line = source.location(d.span.start)[0]
                name = CODES[d.code].name if d.code in CODES else d.code
                if any(s.covers(d.code, name, line) for s in cache[d.span.path]):
                    continue
        severity = config.severity_of(d.code, d.severity)
        out.append(d if severity is d.severity else replace(d, severity=severity))
    return out


def _order(d: Diagnostic, path: str):
    if d.span is None:
        return (0, "", 0, d.code, d.message)
    return (1 if d.span.path == path else 2, d.span.path, d.span.start, d.code, d.message)


def _lint_one(job):
    path, config = job
    return lint_file(path, config)


def lint_paths(paths: list[str], config: Config, jobs: int = 1, progress=None) -> LintResult:
    """Lint every file under ``paths``; ``jobs`` worker processes (1: in this process);
    ``progress(done, total)`` is called after each file when given."""
    files, problems = collect_files(paths)
    result = LintResult(files, list(problems))
    if not files:
        return result
    jobs = max(1, min(jobs, len(files)))
    if jobs == 1:
        outcomes = (lint_file(f, config) for f in files)
        return _collect(result, outcomes, len(files), progress)
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    # Where fork exists, import everything (numpy, pydantic, lark and its tables)
    # once here, so that the workers start warm instead of importing it each.
    context = None
    if sys.platform.startswith("linux") and "fork" in multiprocessing.get_all_start_methods():
        _warm()
        context = multiprocessing.get_context("fork")
    # Chunks of several files keep the pickling round trips few; map keeps the order.
    chunk = max(1, min(16, len(files) // (jobs * 4)))
    with ProcessPoolExecutor(max_workers=jobs, initializer=_warm, mp_context=context) as pool:
        outcomes = pool.map(_lint_one, [(f, config) for f in files], chunksize=chunk)
        return _collect(result, outcomes, len(files), progress)


def _warm() -> None:
    """Import the heavy stages once per worker, before the first file arrives."""
    from vhdsl.rules.base import all_rules
    from vhdsl.syntax.parser import lark_parser
    import vhdsl.semantic  # noqa: F401

    all_rules()
    lark_parser()


def _collect(result: LintResult, outcomes, total: int, progress) -> LintResult:
    seen = set()
    for done, (diagnostics, sources) in enumerate(outcomes, 1):
        for d in diagnostics:
            # A module used by several linted files reports its problems once.
            key = (d.code, d.message, d.span)
            if key not in seen:
                seen.add(key)
                result.diagnostics.append(d)
        result.sources.update(sources)
        if progress is not None:
            progress(done, total)
    return result


class ProgressBar:
    """``[#####     ] 120/500 files`` on a terminal's stderr, redrawn in place, only
    for runs longer than ``delay`` seconds and never under CI (``CI`` or
    ``GITHUB_ACTIONS`` set) or when stderr is not a terminal."""

    def __init__(self, stream=None, delay: float = 0.5):
        self.stream = stream or sys.stderr
        self.start = time.monotonic()
        self.delay = delay
        self.drawn = False

    @staticmethod
    def wanted(stream=None) -> bool:
        stream = stream or sys.stderr
        if os.environ.get("CI") or os.environ.get("GITHUB_ACTIONS"):
            return False
        return bool(getattr(stream, "isatty", lambda: False)())

    def __call__(self, done: int, total: int) -> None:
        if time.monotonic() - self.start < self.delay and not self.drawn:
            return
        width = 30
        filled = width * done // total
        self.stream.write(f"\r[{'#' * filled}{' ' * (width - filled)}] {done}/{total} files")
        self.stream.flush()
        self.drawn = True

    def close(self) -> None:
        if self.drawn:
            self.stream.write("\r" + " " * 60 + "\r")
            self.stream.flush()
