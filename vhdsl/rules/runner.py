"""Run the full check and then the lint rules over files and folders.

:func:`lint_paths` expands the paths (a folder means every ``*.vh`` below it, and every
file an importer reads, such as ``*.bvh``, sorted;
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

import gc
import itertools
import os
import sys
import time
from dataclasses import dataclass, field, replace
from pathlib import Path

from vhdsl.bulk import paused_gc
from vhdsl.importers import is_foreign
from vhdsl.diagnostics.model import Diagnostic
from vhdsl.rules.config import UNSILENCEABLE, Config, ConfigFinder

from vhdsl.discovery import STDIN, collect_files  # noqa: F401 - re-exported for the commands


@dataclass
class LintResult:
    """``files`` linted (in order); ``diagnostics`` (stable order); ``sources`` for
    the renderers (only files that diagnostics point into)."""

    files: list[str] = field(default_factory=list)
    diagnostics: list[Diagnostic] = field(default_factory=list)
    sources: dict = field(default_factory=dict)


@paused_gc()  # one file's AST, model and findings, built without full collections (vhdsl.bulk)
def lint_file(path: str, config: Config, rules=None, text: str | None = None) -> tuple[list[Diagnostic], dict]:
    """Check and lint one file: (diagnostics in stable order, the sources they need).
    With ``text``, that text (standard input) is linted as the file ``path``."""
    from vhdsl.diagnostics import diagnostic
    from vhdsl.rules.base import Context, all_rules
    from vhdsl.rules.module_cache import analyze, share_lowered

    rules = rules if rules is not None else [r() for r in all_rules() if config.enabled(r.code)]
    program, diagnostics, sources = analyze(path, text, config.import_options())
    diagnostics = list(diagnostics)
    if program is not None:
        share_lowered(program)
        from vhdsl.ir.model import needs_solving, solve_diagnostics

        if needs_solving(program):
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
    used: set = set()
    diagnostics = apply_config(diagnostics, sources, config, used)
    if path in sources:
        findings = suppression_findings(sources[path], used, config, rules_ran=program is not None)
        # An allow cannot hide what is wrong with allows (`allow style` would hide itself).
        diagnostics.extend(apply_config(findings, {}, config))
    diagnostics.sort(key=lambda d: _order(d, path))
    needed = {d.span.path for d in diagnostics if d.span} | {l.span.path for d in diagnostics for l in d.labels}
    return diagnostics, {p: s for p, s in sources.items() if p in needed}


def apply_config(diagnostics: list[Diagnostic], sources: dict, config: Config, used: set | None = None) -> list[Diagnostic]:
    """Severity overrides, select/ignore and inline suppressions; the suppressions that
    hid a finding are added to ``used`` when it is given."""
    from vhdsl.diagnostics.codes import CODES
    from vhdsl.rules.suppress import suppressions

    cache: dict[str, list] = {}
    enabled: dict[str, bool] = {}  # per code: a structural file has 23,000 findings of one
    severities: dict[tuple, object] = {}
    out = []
    for d in diagnostics:
        if d.code not in enabled:
            enabled[d.code] = config.enabled(d.code)
        if not enabled[d.code]:
            continue
        if d.span is not None and not d.code.startswith(UNSILENCEABLE) and d.span.path in sources:
            source = sources[d.span.path]
            if d.span.path not in cache:
                cache[d.span.path] = suppressions(source)
            if cache[d.span.path]:
                line = source.location(d.span.start)[0]
                name = CODES[d.code].name if d.code in CODES else d.code
                hits = [s for s in cache[d.span.path] if s.covers(d.code, name, line)]
                if hits:
                    if used is not None:
                        used.update(hits)
                    continue
        key = (d.code, d.severity)
        if key not in severities:
            severities[key] = config.severity_of(d.code, d.severity)
        severity = severities[key]
        out.append(d if severity is d.severity else replace(d, severity=severity))
    return out


def suppression_findings(source, used: set, config: Config, rules_ran: bool) -> list[Diagnostic]:
    """VH504 for each selector of an allow in ``source`` that matches no code; VH503
    for each allow that hid nothing (only when the lint rules ran on the file and the
    allow names a code that is enabled: an allow for a rule switched off is not unused)."""
    from vhdsl.diagnostics import diagnostic
    from vhdsl.diagnostics.codes import CODES
    from vhdsl.diagnostics.suggest import did_you_mean
    from vhdsl.rules.suppress import suppressions

    out: list[Diagnostic] = []
    known = [*CODES, *(row.name for row in CODES.values())]
    for s in suppressions(source):
        for selector in s.unknown:
            hint = did_you_mean(selector, known)
            out.append(
                diagnostic(
                    "VH504",
                    f"`{selector}` in this allow matches no code",
                    s.span,
                    label="unknown code",
                    help=hint or "write a code (VH203), a prefix (VH2), a dotted name or a group (anthropometry); `vhc rule CODE` documents a code",
                )
            )
        if not rules_ran or s in used or len(s.unknown) == len(s.selectors):
            continue
        enabled = any(s.matching(row.code, row.name) and config.enabled(row.code) for row in CODES.values())
        if enabled:
            shown = ", ".join(x for x in s.selectors if x not in s.unknown)
            out.append(
                diagnostic(
                    "VH503",
                    f"this allow ({shown}) suppresses nothing",
                    s.span,
                    label="unused",
                    help="remove the comment: nothing on the lines it covers is reported any more",
                )
            )
    return out


def _order(d: Diagnostic, path: str):
    if d.span is None:
        return (0, "", 0, d.code, d.message)
    return (1 if d.span.path == path else 2, d.span.path, d.span.start, d.code, d.message)


def _lint_one(job):
    """One file in a worker. Only the sources that the diagnostics point into travel
    back: a clean file sends none, where sending every source it read (the file and
    each module it uses, text and bytes) made the pickling cost more than the linting
    it saved."""
    path, config = job
    diagnostics, sources = lint_file(path, config)
    needed = {d.span.path for d in diagnostics if d.span is not None}
    needed.update(label.span.path for d in diagnostics for label in d.labels)
    return diagnostics, {p: s for p, s in sources.items() if p in needed}


#: From how many files `jobs=None` (`vhc lint` without -j) lints in parallel: below
#: it, starting the workers costs more than they save.
PARALLEL_FROM = 24


def lint_paths(paths: list[str], config: Config | ConfigFinder, jobs: int | None = 1, progress=None, stdin: tuple[str, str] | None = None) -> LintResult:
    """Lint every file under ``paths``; ``jobs`` worker processes (1: in this process;
    None: one per CPU from :data:`PARALLEL_FROM` files on, else 1);
    ``progress(done, total)`` is called after each file when given. ``-`` in ``paths``
    is ``stdin``: (the name to show and configure it by, its text). ``config`` is one
    Config for every file, or a ConfigFinder that gives each file its nearest one."""
    finder = config if isinstance(config, ConfigFinder) else ConfigFinder.fixed(config)
    files, problems = finder.collect(paths)
    result = LintResult(files, list(problems))
    if STDIN in files:
        shown, text = stdin if stdin is not None else ("<stdin>", "")
        result.files = [shown if f == STDIN else f for f in files]
        files = [f for f in files if f != STDIN]
        _collect(result, [lint_file(shown, finder.for_path(shown), text=text)], 1, None)
    if not files:
        return result
    if jobs is None:
        jobs = (os.cpu_count() or 1) if len(files) >= PARALLEL_FROM else 1
    jobs = max(1, min(jobs, len(files)))
    jobs_list = [(f, finder.for_path(f)) for f in files]
    if jobs == 1:
        outcomes = (lint_file(f, c) for f, c in jobs_list)
        return _collect(result, outcomes, len(files), progress)
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    context, first, initializer = None, [], _warm
    if sys.platform.startswith("linux") and "fork" in multiprocessing.get_all_start_methods():
        # Where fork exists, this process lints the first file itself before the
        # workers start: that imports what a lint needs (numpy, the IR and its sine
        # table, each rule's own imports; lark only if the file was not in the parse
        # cache) and checks the modules files share (the stdlib's humanoid, kept by
        # .module_cache) once, here, and every worker inherits it all instead of doing
        # it again. The first file's findings are its own (the same a worker would
        # give), first in the order.
        first = [lint_file(*jobs_list[0])]
        initializer = None
        jobs_list = jobs_list[1:]
        # What is alive now stays alive in every worker: frozen, the workers' own
        # collections never walk it (nor write to its pages, which fork shares).
        gc.freeze()
        context = multiprocessing.get_context("fork")
    # Chunks of several files keep the pickling round trips few; map keeps the order.
    # At most 8 (about 80 ms of linting) and at least 16 chunks a worker: the last
    # chunk is what one worker still lints while the others have finished.
    chunk = max(1, min(8, len(jobs_list) // (jobs * 16)))
    try:
        with ProcessPoolExecutor(max_workers=jobs, initializer=initializer, mp_context=context) as pool:
            outcomes = itertools.chain(first, pool.map(_lint_one, jobs_list, chunksize=chunk))
            return _collect(result, outcomes, len(files), progress)
    finally:
        if context is not None:
            gc.unfreeze()


def _warm() -> None:
    """Import the heavy stages once per worker, before the first file arrives (where
    workers are spawned, not forked)."""
    from vhdsl.rules.base import all_rules
    from vhdsl.syntax.parser import lark_parser
    import vhdsl.semantic.loader  # noqa: F401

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
