"""Modules and imports: read a file, parse it, follow its `use` declarations, and
check every skeleton and motion against what the module can see.

A module sees its own skeletons and those of the modules it uses directly. Module
names (``use humanoid``, ``use body.arms``) are looked up in the folders of the
``VHPATH`` environment variable, then in the stdlib; quoted paths (``use "./x.vh"``)
are relative to the file that uses them. A module is loaded once per compile; a module
that is still being loaded when it is used again is an import cycle (VH114).
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path

from vhdsl.diagnostics import Diagnostic, Label, diagnostic
from vhdsl.semantic.model import Motion, Program, Skeleton
from vhdsl.semantic.motion import build_motion, derived_from
from vhdsl.diagnostics.suggest import did_you_mean
from vhdsl.semantic.skeleton import build_skeleton
from vhdsl.source import SourceFile, Span
from vhdsl.syntax import ast
from vhdsl.syntax.grammar import data_dir
from vhdsl.syntax.parser import parse_source


def module_search_path() -> list[Path]:
    """Folders searched for `use NAME`, in order: $VHPATH entries, then the stdlib."""
    extra = [Path(p) for p in os.environ.get("VHPATH", "").split(os.pathsep) if p]
    return extra + [data_dir("stdlib")]


def stdlib_modules() -> list[str]:
    """Names of every module `use` can find, for "did you mean" and docs."""
    names = set()
    for folder in module_search_path():
        if folder.is_dir():
            for path in folder.rglob("*.vh"):
                names.add(".".join(path.relative_to(folder).with_suffix("").parts))
    return sorted(names)


@dataclass
class LoadedModule:
    """One loaded file: its source, AST and the checked skeletons/motions it declares."""

    path: Path
    source: SourceFile
    module: ast.Module | None
    skeletons: dict[str, Skeleton] = field(default_factory=dict)
    motions: dict[str, Motion] = field(default_factory=dict)
    ok: bool = True


class Loader:
    """Loads a module graph. ``diagnostics`` and ``sources`` collect across files."""

    def __init__(self, params: dict[str, float] | None = None):
        self.params = params or {}
        self.diagnostics: list[Diagnostic] = []
        self.sources: dict[str, SourceFile] = {}
        self.loaded: dict[Path, LoadedModule] = {}
        self.loading: list[Path] = []
        self.used_params: set[str] = set()

    def report(self, d: Diagnostic) -> None:
        self.diagnostics.append(d)

    def read(self, path: Path, display: str, use_span: Span | None) -> SourceFile | None:
        try:
            data = path.read_bytes()
        except OSError as error:
            reason = error.strerror or str(error)
            self.report(diagnostic("VH901", f"cannot read `{display}`: {reason}", use_span))
            return None
        try:
            text = data.decode("utf-8")
        except UnicodeDecodeError as error:
            source = SourceFile(display, data.decode("utf-8", errors="replace"), data)
            self.sources[display] = source
            self.report(
                diagnostic(
                    "VH005",
                    "this file is not valid UTF-8",
                    Span(display, error.start, error.end),
                    label="invalid byte",
                    help="save the file as UTF-8",
                )
            )
            return None
        source = SourceFile(display, text, data)
        self.sources[display] = source
        return source

    def load_text(self, text: str, display: str, directory: Path | None = None) -> LoadedModule | None:
        """Load a module given as text (the main file of `vhdsl.parse`-style calls)."""
        source = SourceFile(display, text)
        self.sources[display] = source
        path = (directory or Path.cwd()) / (Path(display).name or "<input>")
        return self._load_source(path.resolve(), source)

    def load(self, path: Path, display: str | None = None, use_span: Span | None = None) -> LoadedModule | None:
        resolved = path.resolve()
        if resolved in self.loaded:
            return self.loaded[resolved]
        source = self.read(path, display or str(path), use_span)
        if source is None:
            return None
        return self._load_source(resolved, source)

    def _load_source(self, resolved: Path, source: SourceFile) -> LoadedModule:
        self.loading.append(resolved)
        module, errors = parse_source(source)
        self.diagnostics.extend(errors)
        loaded = LoadedModule(resolved, source, module, ok=module is not None)
        if module is not None:
            visible: dict[str, tuple[Skeleton, Span | None]] = {}
            used_motions: dict = {}
            for item in module.items:
                if isinstance(item, ast.UseDecl):
                    used = self.use(item, resolved, source)
                    if used is None:
                        loaded.ok = False
                        continue
                    for name, motion in used.motions.items():
                        used_motions.setdefault(name, motion)
                    for name, skeleton in used.skeletons.items():
                        if name in visible and visible[name][0] is not skeleton:
                            self.report(
                                diagnostic(
                                    "VH102",
                                    f"skeleton `{name}` comes from two used modules",
                                    item.target.span,
                                    labels=[Label(visible[name][1], "first brought in here")],
                                    help="a module may use only one skeleton of each name; rename one of them",
                                )
                            )
                            continue
                        visible.setdefault(name, (skeleton, item.target.span))
            for item in module.items:
                if isinstance(item, ast.SkeletonDecl):
                    name = item.name.value
                    if name in loaded.skeletons or name in visible:
                        first = loaded.skeletons[name].name_span if name in loaded.skeletons else visible[name][1]
                        self.report(
                            diagnostic(
                                "VH102",
                                f"skeleton `{name}` is declared twice",
                                item.name.span,
                                labels=[Label(first, "first declared (or imported) here")] if first else [],
                                help="rename one of them",
                            )
                        )
                        continue
                    overrides = {k: v for k, v in self.params.items() if any(p.name.value == k for p in item.params)}
                    self.used_params.update(overrides)
                    skeleton = build_skeleton(item, overrides, self.report)
                    if skeleton is not None:
                        loaded.skeletons[name] = skeleton
                    else:
                        loaded.ok = False
            scope = {name: s for name, (s, _) in visible.items()} | loaded.skeletons
            for item in self._motion_order(module, loaded):
                if isinstance(item, ast.MotionDecl):
                    name = item.name.value
                    if name in loaded.motions:
                        self.report(
                            diagnostic(
                                "VH102",
                                f"motion `{name}` is declared twice",
                                item.name.span,
                                labels=[Label(loaded.motions[name].name_span, "first declared here")],
                            )
                        )
                        continue
                    if item.skeleton.value in visible_failed(module, loaded, visible):
                        continue
                    motion = build_motion(item, scope, source, self.report, used_motions | loaded.motions)
                    if motion is not None:
                        loaded.motions[name] = motion
            # Keep the motions in source order (derived ones were built after their sources).
            order = [i.name.value for i in module.items if isinstance(i, ast.MotionDecl)]
            loaded.motions = {n: loaded.motions[n] for n in order if n in loaded.motions}
        self.loading.pop()
        self.loaded[resolved] = loaded
        return loaded

    def _motion_order(self, module: ast.Module, loaded: LoadedModule) -> list[ast.MotionDecl]:
        """This module's motions in an order where each derived motion comes after the
        local motion it derives from; a cycle of `from` is VH432 (and its motions are
        left out)."""
        decls = [i for i in module.items if isinstance(i, ast.MotionDecl)]
        local = {d.name.value: d for d in decls}
        done: list[ast.MotionDecl] = []
        placed: set[str] = set()
        pending = list(decls)
        while pending:
            progress = False
            for decl in list(pending):
                parent = derived_from(decl)
                if parent is None or parent not in local or parent in placed:
                    done.append(decl)
                    placed.add(decl.name.value)
                    pending.remove(decl)
                    progress = True
            if not progress:
                for decl in pending:
                    cycle = [decl.name.value]
                    parent = derived_from(decl)
                    while parent in local and parent not in cycle:
                        cycle.append(parent)
                        parent = derived_from(local[parent])
                    self.report(
                        diagnostic(
                            "VH432",
                            "motions derive from each other: " + " → ".join(cycle + [cycle[0]]),
                            decl.name.span,
                            help="derive one of them from a keyed or dense motion",
                        )
                    )
                break
        return done

    def use(self, decl: ast.UseDecl, importer: Path, source: SourceFile) -> LoadedModule | None:
        if decl.path is not None:
            target = (importer.parent / decl.path).resolve()
            display = os.path.relpath(target) if not Path(decl.path).is_absolute() else decl.path
            if not target.is_file():
                self.report(
                    diagnostic(
                        "VH113",
                        f"`use` names a file that does not exist: {decl.path}",
                        decl.target.span,
                        help="paths in `use \"...\"` are relative to the file that uses them",
                    )
                )
                return None
        else:
            target = None
            for folder in module_search_path():
                candidate = folder.joinpath(*decl.module.split(".")).with_suffix(".vh")
                if candidate.is_file():
                    target = candidate.resolve()
                    break
            if target is None:
                self.report(
                    diagnostic(
                        "VH113",
                        f"no module named `{decl.module}`",
                        decl.target.span,
                        help=did_you_mean(decl.module, stdlib_modules())
                        or "modules are looked up in $VHPATH and the stdlib: " + ", ".join(stdlib_modules()),
                    )
                )
                return None
            display = f"<stdlib>/{decl.module.replace('.', '/')}.vh" if _inside(target, data_dir("stdlib")) else str(target)
        if target in self.loading:
            chain = self.loading[self.loading.index(target) :] + [target]
            self.report(
                diagnostic(
                    "VH114",
                    "import cycle: " + " → ".join(p.name for p in chain),
                    decl.span,
                    help="modules cannot use each other; move the shared declarations into a third module",
                )
            )
            return None
        loaded = self.load(target, display, decl.span)
        if loaded is None:
            return None
        return loaded


def visible_failed(module: ast.Module, loaded: LoadedModule, visible) -> set[str]:
    """Skeletons declared in this module that failed to build: motions on them are
    skipped silently, since their skeleton's errors are already reported."""
    declared = {i.name.value for i in module.items if isinstance(i, ast.SkeletonDecl)}
    return declared - set(loaded.skeletons) - set(visible)


def _inside(path: Path, folder: Path) -> bool:
    try:
        path.relative_to(folder.resolve())
        return True
    except ValueError:
        return False


def analyze_file(path: str | Path, params: dict[str, float] | None = None):
    """Load and check ``path``. Returns (Program or None, diagnostics, sources)."""
    loader = Loader(params)
    loaded = loader.load(Path(path), str(path))
    return _finish(loader, loaded, str(path))


def analyze_text(text: str, path: str = "<input>", params: dict[str, float] | None = None):
    loader = Loader(params)
    loaded = loader.load_text(text, path, Path(path).parent if path and not path.startswith("<") else None)
    return _finish(loader, loaded, path)


def _finish(loader: Loader, loaded: LoadedModule | None, path: str):
    unknown = sorted(set(loader.params) - loader.used_params)
    for name in unknown:
        loader.report(
            diagnostic(
                "VH101",
                f"no skeleton has a parameter `{name}`",
                None,
                help="parameters are declared in `skeleton Name(height = 1.75 m)`",
            )
        )
    if loaded is None or any(d.is_error for d in loader.diagnostics):
        return None, loader.diagnostics, loader.sources
    program = Program(path)
    # The main module's own declarations win over same-named ones deeper in the graph.
    for module in [m for m in loader.loaded.values() if m is not loaded] + [loaded]:
        program.skeletons.update(module.skeletons)
        program.motions.update(module.motions)
    program.local_skeletons = list(loaded.skeletons)
    program.local_motions = list(loaded.motions)
    return program, loader.diagnostics, loader.sources
