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

from vhdsl.bulk import paused_gc
from vhdsl.diagnostics import Diagnostic, Label, diagnostic
from vhdsl.diagnostics.codes import cannot_read
from vhdsl.semantic.model import Motion, Program, Skeleton
from vhdsl.semantic.motion import build_motion, from_decl
from vhdsl.diagnostics.suggest import did_you_mean
from vhdsl.importers import ImportOptions, import_source, is_foreign
from vhdsl.semantic.skeleton import build_skeleton
from vhdsl.source import SourceFile, Span
from vhdsl.syntax import ast
from vhdsl.syntax.grammar import data_dir
from vhdsl.syntax import cache


#: A folder holding one of these is a project's root: a relative `use` stays inside it.
PROJECT_MARKERS = ("pyproject.toml", "vhc.toml", ".git")

#: How long a chain of `use` may be (a uses b uses c ...). Loading recurses once per
#: link, so the bound keeps it far from Python's recursion limit; deeper is VH116.
MAX_USE_DEPTH = 100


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


def decode_source(data: bytes, display: str) -> tuple[SourceFile, Diagnostic | None]:
    """A file's bytes as a SourceFile, and VH005 at the first invalid byte when they
    are not UTF-8 (the SourceFile then holds the text with U+FFFD in its place, for
    printing the line)."""
    try:
        return SourceFile(display, data.decode("utf-8"), data), None
    except UnicodeDecodeError as error:
        source = SourceFile(display, data.decode("utf-8", errors="replace"), data)
        problem = diagnostic(
            "VH005",
            "this file is not valid UTF-8",
            Span(display, error.start, error.end),
            label="invalid byte",
            help="save the file as UTF-8",
        )
        return source, problem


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

    def __init__(self, params: dict[str, float] | None = None, import_options: ImportOptions | None = None, probes=None):
        self.params = params or {}
        #: A :class:`vhdsl.semantic.results.Probes` that records every question asked of
        #: the file system (for the check results cache), or None.
        self.probes = probes
        self.import_options = import_options or ImportOptions()
        self.diagnostics: list[Diagnostic] = []
        self.sources: dict[str, SourceFile] = {}
        self.loaded: dict[Path, LoadedModule] = {}
        self.loading: list[Path] = []
        self._roots: dict[Path, bool] = {}
        self.main_folder: Path | None = None
        self.used_params: set[str] = set()

    def report(self, d: Diagnostic) -> None:
        self.diagnostics.append(d)

    def read(self, path: Path, display: str, use_span: Span | None) -> SourceFile | None:
        try:
            data = path.read_bytes()
        except OSError as error:
            if self.probes is not None:
                self.probes.read(path, None)
            self.report(cannot_read(display, error, use_span))
            return None
        if self.probes is not None:
            self.probes.read(path, data)
        if is_foreign(path):  # its importer's bytes: a gzipped figure expanded
            from vhdsl.importers import decode

            source, problem = decode(data, display)
            if source is not None:
                self.sources[display] = source
            if problem is not None:
                self.report(problem)
                return None
            return source
        source, problem = decode_source(data, display)
        self.sources[display] = source
        if problem is not None:
            self.report(problem)
            return None
        return source

    def load_text(self, text: str, display: str, directory: Path | None = None) -> LoadedModule | None:
        """Load a module given as text (the main file of `vhdsl.parse`-style calls)."""
        source = SourceFile(display, text)
        self.sources[display] = source
        path = (directory or Path.cwd()) / (Path(display).name or "<input>")
        if self.main_folder is None:
            self.main_folder = path.resolve().parent
        return self._load_source(path.resolve(), source)

    def load(self, path: Path, display: str | None = None, use_span: Span | None = None) -> LoadedModule | None:
        resolved = self._resolve(path)
        if self.main_folder is None:
            self.main_folder = resolved.parent
        if resolved in self.loaded:
            return self.loaded[resolved]
        source = self.read(path, display or str(path), use_span)
        if source is None:
            return None
        # A file from disk may come from the parse cache (text given in memory never does).
        # The collector stays paused from the parse to the end of the check (vhdsl.bulk):
        # between two pauses the first allocation would scan the whole new AST.
        with paused_gc():
            return self._load_source(resolved, source, None if is_foreign(source.path) else cache.parse(source))

    @paused_gc()  # a big file's AST and model, built without full collections (vhdsl.bulk)
    def _load_source(self, resolved: Path, source: SourceFile, parsed=None) -> LoadedModule:
        """Check one module; ``parsed`` is ``parse_source(source)``'s result when the
        caller has it already (``vhc fmt``-then-check callers parse once)."""
        self.loading.append(resolved)
        if parsed is not None:
            module, errors = parsed
        elif is_foreign(source.path):
            # A foreign file (BVH, ...) is read by its importer into the same AST, with
            # spans into the file itself, so every later diagnostic points into it.
            module, errors, _ = import_source(source, self.import_options)
        else:
            from vhdsl.syntax.parser import parse_source  # imports lark: only when needed

            module, errors = parse_source(source)
        self.diagnostics.extend(errors)
        loaded = LoadedModule(resolved, source, module, ok=module is not None)
        if module is not None:
            visible: dict[str, tuple[Skeleton, Span | None]] = {}
            visible_motions: dict[str, Motion] = {}  # the used modules' motions, for `from`
            for item in module.items:
                if isinstance(item, ast.UseDecl):
                    used = self.use(item, resolved, source)
                    if used is None:
                        loaded.ok = False
                        continue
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
                    for name, motion in used.motions.items():
                        visible_motions.setdefault(name, motion)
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
            composed: list[ast.MotionDecl] = []  # `from ...`: checked after the motions they use
            for item in module.items:
                if isinstance(item, ast.MotionDecl):
                    name = item.name.value
                    if name in loaded.motions:
                        self.report(
                            diagnostic(
                                "VH102",
                                f"motion `{name}` is declared twice",
                                item.name.span,
                                labels=[Label(loaded.motions[name].name_span, "first declared here")],
                                help="rename one of them: motions of one module need distinct names",
                            )
                        )
                        continue
                    if item.skeleton.value in visible_failed(module, loaded, visible):
                        continue
                    if from_decl(item) is not None:
                        if any(c.name.value == name for c in composed):
                            first = next(c for c in composed if c.name.value == name)
                            self.report(
                                diagnostic(
                                    "VH102",
                                    f"motion `{name}` is declared twice",
                                    item.name.span,
                                    labels=[Label(first.name.span, "first declared here")],
                                )
                            )
                        else:
                            composed.append(item)
                        continue
                    motion = build_motion(item, scope, source, self.report)
                    if motion is not None:
                        loaded.motions[name] = motion
            if composed:
                from vhdsl.semantic.compose import build_composed  # only a module with `from` motions needs it

                order = [i.name.value for i in module.items if isinstance(i, ast.MotionDecl)]
                seen = {**visible_motions, **loaded.motions}
                fresh = build_composed([c for c in composed if c.name.value not in loaded.motions], scope, seen, source, self.report)
                for name in [c.name.value for c in composed if c.name.value in loaded.motions]:
                    clash = next(c for c in composed if c.name.value == name)
                    self.report(
                        diagnostic(
                            "VH102",
                            f"motion `{name}` is declared twice",
                            clash.name.span,
                            labels=[Label(loaded.motions[name].name_span, "first declared here")],
                        )
                    )
                merged = {**loaded.motions, **fresh}
                loaded.motions = {n: merged[n] for n in dict.fromkeys(order) if n in merged}
        self.loading.pop()
        self.loaded[resolved] = loaded
        return loaded

    def project_root(self, file: Path) -> Path:
        """The folder of the nearest pyproject.toml, vhc.toml or .git above ``file``;
        without one, the folder of the file the command was given."""
        for folder in [file.parent, *file.parent.parents]:
            if folder not in self._roots:
                self._roots[folder] = any(self._exists(folder / marker) for marker in PROJECT_MARKERS)
            if self._roots[folder]:
                return folder
        return self.main_folder or file.parent

    # The file system's answers, recorded when there are probes (the results cache).
    def _resolve(self, path: Path) -> Path:
        resolved = path.resolve()
        if self.probes is not None:
            self.probes.resolve(path, resolved)
        return resolved

    def _is_file(self, path: Path) -> bool:
        answer = _is_file(path)
        if self.probes is not None:
            self.probes.is_file(path, answer)
        return answer

    def _exists(self, path: Path) -> bool:
        answer = path.exists()
        if self.probes is not None:
            self.probes.exists(path, answer)
        return answer

    def use(self, decl: ast.UseDecl, importer: Path, source: SourceFile) -> LoadedModule | None:
        if decl.path is not None and not decl.path.endswith(".vh"):
            # Refused before reading: a `use` of any other file would echo its text
            # into a diagnostic (`use "../../etc/passwd"`).
            self.report(
                diagnostic(
                    "VH118",
                    "a `use` path must name a .vh file",
                    decl.target.span,
                    help='name the module\'s file with its .vh extension, e.g. `use "./limbs.vh"`',
                )
            )
            return None
        if decl.path is not None:
            target = self._resolve(importer.parent / decl.path)
            if not Path(decl.path).is_absolute():
                root = self._resolve(self.project_root(importer))
                allowed = [root] + [self._resolve(p) for p in module_search_path()]
                if not any(_inside(target, folder) for folder in allowed):
                    self.report(
                        diagnostic(
                            "VH119",
                            f"this `use` leaves the project (`{root}`)",
                            decl.target.span,
                            help="a relative `use` stays inside the folder of the nearest pyproject.toml, vhc.toml or .git; "
                            "add the other folder to VHPATH and `use` it by name, or give an absolute path",
                        )
                    )
                    return None
            display = os.path.relpath(target) if not Path(decl.path).is_absolute() else decl.path
            if not self._is_file(target):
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
                if self._is_file(candidate):
                    target = self._resolve(candidate)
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
        if len(self.loading) >= MAX_USE_DEPTH and target not in self.loaded:
            self.report(
                diagnostic(
                    "VH116",
                    f"this `use` makes a chain of more than {MAX_USE_DEPTH} modules, each using the next",
                    decl.span,
                    help=f"a chain of `use` may be at most {MAX_USE_DEPTH} modules long; let one module use several instead",
                )
            )
            return None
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


def _is_file(path: Path) -> bool:
    """Whether ``path`` is a regular file; False where the system cannot even look
    (a name longer than the system allows, a component that is not a folder): a `use`
    the input wrote is then a file that does not exist, not an OSError."""
    try:
        return path.is_file()
    except (OSError, ValueError):
        return False


def _inside(path: Path, folder: Path) -> bool:
    try:
        path.relative_to(folder.resolve())
        return True
    except ValueError:
        return False


def analyze_file(path: str | Path, params: dict[str, float] | None = None, import_options: ImportOptions | None = None, probes=None):
    """Load and check ``path`` (a .vh module, or a file an importer reads: .bvh).
    Returns (Program or None, diagnostics, sources). ``probes`` (a
    :class:`vhdsl.semantic.results.Probes`) records what was asked of the file system."""
    loader = Loader(params, import_options, probes)
    loaded = loader.load(Path(path), str(path))
    return _finish(loader, loaded, str(path))


def analyze_text(text: str, path: str = "<input>", params: dict[str, float] | None = None, import_options: ImportOptions | None = None):
    """Check ``text`` as the .vh module ``path`` (its ``use "./x"`` resolve from that
    folder); ``import_options`` apply to any foreign file it uses."""
    loader = Loader(params, import_options)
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
