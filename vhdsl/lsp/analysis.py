"""One analysis of an open document: what `vhc check` and `vhc lint` report for it,
plus the parsed modules and checked skeletons the editor features read.

:func:`analyze_document` runs the same loader as `vhc check` on the editor's text
(which may be unsaved), then :func:`lint_findings` — the lint rules, the project's
configuration and the ``// vhc: allow`` suppressions, exactly as `vhc lint` applies
them. Nothing here knows about the protocol.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from vhdsl.diagnostics import Diagnostic
from vhdsl.semantic.model import Program, Skeleton
from vhdsl.source import SourceFile
from vhdsl.syntax import ast


@dataclass
class Analysis:
    """The result for one document.

    ``path``: the document's file path (the ``path`` of its spans); ``source`` its
    text; ``module`` its AST (None when it does not parse); ``diagnostics`` every
    finding of check and lint, in any file; ``sources`` display path -> SourceFile for
    every file loaded; ``files`` display path -> the file on disk (e.g.
    ``<stdlib>/humanoid.vh`` -> the installed stdlib file); ``skeletons`` every
    checked skeleton of the document and the modules it uses.
    """

    path: str
    source: SourceFile
    module: ast.Module | None
    diagnostics: list[Diagnostic] = field(default_factory=list)
    sources: dict[str, SourceFile] = field(default_factory=dict)
    files: dict[str, Path] = field(default_factory=dict)
    modules: dict[str, ast.Module] = field(default_factory=dict)
    skeletons: dict[str, Skeleton] = field(default_factory=dict)
    program: Program | None = None
    answers: dict = field(default_factory=dict)
    """Answers the server computed from this analysis (document symbols, folding), by
    request and position encoding: an analysis never changes, so neither do they."""

    def file_of(self, display: str) -> Path:
        return self.files.get(display, Path(display))


def analyze_document(text: str, path: str, lint: bool = True) -> Analysis:
    """Check (and lint) ``text`` as the file ``path``; never raises for bad input."""
    from vhdsl.semantic.loader import Loader

    loader = Loader()
    directory = Path(path).parent if path and not path.startswith("<") else None
    loaded = loader.load_text(text, path, directory)
    source = loader.sources[path]
    analysis = Analysis(path, source, loaded.module if loaded else None, sources=dict(loader.sources))
    for module in loader.loaded.values():
        analysis.files[module.source.path] = module.path
        if module.module is not None:
            analysis.modules[module.source.path] = module.module
        analysis.skeletons.update(module.skeletons)
    analysis.files[path] = Path(path)
    diagnostics = list(loader.diagnostics)
    if loaded is not None and not any(d.is_error for d in diagnostics):
        program = Program(path)
        for module in loader.loaded.values():
            program.skeletons.update(module.skeletons)
            program.motions.update(module.motions)
        program.local_skeletons = list(loaded.skeletons)
        program.local_motions = list(loaded.motions)
        analysis.program = program
    analysis.diagnostics = lint_findings(analysis.program, diagnostics, analysis.sources, path) if lint else diagnostics
    return analysis


def lint_findings(program: Program | None, diagnostics: list[Diagnostic], sources: dict, path: str) -> list[Diagnostic]:
    """The check's ``diagnostics`` with the lint rules' findings added, under the
    configuration found from the document's folder (as `vhc lint` runs them; the
    one place the server plugs lint in). Without vhdsl.rules, the check's alone."""
    try:
        from vhdsl.rules.base import Context, all_rules
        from vhdsl.rules.config import ConfigError, find_config, load_config
        from vhdsl.rules.runner import apply_config
    except ImportError:
        return diagnostics
    out = list(diagnostics)
    try:
        start = Path(path).parent if not path.startswith("<") else None
        config = load_config(find_config(start), search=False)
    except ConfigError as error:
        # Reported, not replaced by the defaults in silence: `vhc lint` stops (exit 2)
        # on this file, so the editor shows why its findings are missing.
        from vhdsl.diagnostics import diagnostic

        out.append(diagnostic("VH920", str(error), None, help="fix the configuration file; until then the lint rules do not run"))
        return out
    if program is not None:
        ctx = Context(program, sources, config, path)
        for rule in (r() for r in all_rules() if config.enabled(r.code)):
            try:
                out.extend(rule.check(ctx))
            except Exception as error:  # noqa: BLE001 - reported as `vhc lint` reports it
                from vhdsl.diagnostics import diagnostic

                out.append(
                    diagnostic(
                        "VH902",
                        f"rule {rule.code} ({rule.name}) failed on this file: {type(error).__name__}: {error}",
                        None,
                        help="this is a bug in vhc, not in your file; please report it with the input",
                    )
                )
    return apply_config(out, sources, config)
