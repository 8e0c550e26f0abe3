"""Reuse modules that every linted file `use`s, instead of re-reading them per file.

A CI run lints hundreds of motion files that all ``use humanoid``; the semantic stage
checks each file with a fresh :class:`~vhdsl.semantic.loader.Loader`, which would parse
and check the stdlib module again for every one of them (a third of the time per
file). :class:`CachingLoader` keeps, per process, every *leaf* module — one that
loads no other module — keyed by its resolved path, modification time, size and the
name it was shown under, and hands the same checked module (and its diagnostics and
source) to later files. The main file of each run is never cached, so edits to it
are always seen; a module that uses others is not cached, so import cycles and
"comes from two modules" checks run as before. The result is the same as
:func:`vhdsl.semantic.analyze_file` (tests/rules/test_module_cache.py).

The same goes for the FK IR of a cached module's skeletons: every file that `use`s
humanoid gets the very same checked ``Skeleton``, so :func:`share_lowered` hands each
program's :class:`~vhdsl.ir.model.Model` one :class:`~vhdsl.ir.skeleton.SkeletonIR`
(read-only arrays, its kinematics plan and rest pose built once) per such skeleton and
process, where lowering it and making its plan again cost about 2 ms a file.
"""

from __future__ import annotations

from pathlib import Path

from vhdsl.semantic import loader as semantic_loader

_CACHE: dict = {}

#: id(skeleton) -> [skeleton, its SkeletonIR or None until first lowered], for every
#: skeleton of a cached module (the skeleton is kept, so its id stays its own).
_SHARED: dict[int, list] = {}


class CachingLoader(semantic_loader.Loader):
    """A Loader that takes leaf modules from, and adds them to, the process cache."""

    def load(self, path: Path, display: str | None = None, use_span=None):
        resolved = path.resolve()
        if resolved in self.loaded or not self.loading or self.params:
            return super().load(path, display, use_span)
        try:
            stat = resolved.stat()
        except OSError:
            return super().load(path, display, use_span)
        key = (resolved, stat.st_mtime_ns, stat.st_size, display, self.import_options)  # a .bvh reads differently per unit
        hit = _CACHE.get(key)
        if hit is not None:
            loaded, diagnostics, sources = hit
            self.loaded[resolved] = loaded
            self.diagnostics.extend(diagnostics)
            self.sources.update(sources)
            return loaded
        diagnostics_before, sources_before, loaded_before = len(self.diagnostics), set(self.sources), set(self.loaded)
        loaded = super().load(path, display, use_span)
        if loaded is not None and set(self.loaded) - loaded_before == {resolved}:
            new_sources = {k: v for k, v in self.sources.items() if k not in sources_before}
            _CACHE[key] = (loaded, list(self.diagnostics[diagnostics_before:]), new_sources)
            for skeleton in loaded.skeletons.values():
                _SHARED.setdefault(id(skeleton), [skeleton, None])
        return loaded


def share_lowered(program) -> None:
    """Give ``program``'s Model (:func:`vhdsl.ir.model.solved_model`, which the rules
    lower with) the process's lowered IR of each skeleton that comes from a cached
    module, lowering it here the first time. Lowering depends on the skeleton alone
    and the IR is immutable, so sharing it changes no result."""
    from vhdsl.ir.model import solved_model

    shared = [(name, _SHARED.get(id(s))) for name, s in program.skeletons.items()]
    shared = [(name, entry) for name, entry in shared if entry is not None and entry[0] is program.skeletons[name]]
    if not shared:
        return
    model = solved_model(program)
    for name, entry in shared:
        if entry[1] is None:
            entry[1] = model.skeleton(name)
        else:
            # The Model's own per-name store (it lowers each name once, on first use).
            model._skeletons.setdefault(name, entry[1])


def analyze(path: str, text: str | None = None, import_options=None):
    """:func:`vhdsl.semantic.analyze_file` with cached leaf modules: (Program | None,
    diagnostics, sources). With ``text`` (standard input), that text is checked as the
    file ``path``: its ``use`` of a relative file resolves from ``path``'s folder.
    ``import_options`` say how a .bvh is read (:class:`vhdsl.importers.ImportOptions`)."""
    if text is not None:
        loader = CachingLoader({}, import_options)
        directory = Path(path).parent if not path.startswith("<") else None
        loaded = loader.load_text(text, path, directory)
        return semantic_loader._finish(loader, loaded, path)
    if not Path(path).is_file():
        # The plain loader reports the unreadable file (VH901); rules never reach up
        # into the command line for it.
        return semantic_loader.analyze_file(path, None, import_options)
    loader = CachingLoader({}, import_options)
    loaded = loader.load(Path(path), str(path))
    return semantic_loader._finish(loader, loaded, str(path))
