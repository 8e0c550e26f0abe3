"""vhdsl: a declarative language and compiler for virtual humans.

The public API is imported lazily (PEP 562) so that ``import vhdsl`` — and therefore
``vhc --version`` — stays cheap:

* :func:`parse` — text -> AST (:class:`vhdsl.syntax.ast.Module`);
* :func:`check` — path -> checked :class:`vhdsl.semantic.model.Program`;
* :func:`load` — path -> :class:`vhdsl.ir.Model` (skeletons and motions lowered to
  the FK IR: forward kinematics, sampling, mass properties);
* :class:`CompileError` — raised by both, carrying the diagnostics.
"""

from vhdsl._version import __version__

__all__ = ["CompileError", "__version__", "check", "load", "parse"]


def parse(text: str, path: str = "<input>"):
    """Parse ``text`` (the contents of ``path``) to an AST Module.

    Raises :class:`CompileError` with the syntax diagnostic if the text is not a .vh module.
    """
    from vhdsl.diagnostics import CompileError
    from vhdsl.source import SourceFile
    from vhdsl.syntax.parser import parse_source

    source = SourceFile(path, text)
    module, diagnostics = parse_source(source)
    if module is None:
        raise CompileError(diagnostics, {path: source})
    return module


def check(path, params: dict[str, float] | None = None):
    """Load, resolve and check the file at ``path`` (and the modules it uses).

    ``params`` overrides skeleton parameters, in SI (``{"height": 1.8}``). Returns the
    checked Program; raises :class:`CompileError` when there are errors.
    """
    from vhdsl.diagnostics import CompileError
    from vhdsl.semantic import analyze_file

    program, diagnostics, sources = analyze_file(path, params)
    if program is None:
        raise CompileError(diagnostics, sources)
    return program


def load(path, params: dict[str, float] | None = None):
    """Compile the file at ``path`` and return its :class:`vhdsl.ir.Model`.

    ``params`` overrides skeleton parameters, in SI (``{"height": 1.8}``). Raises
    :class:`CompileError` carrying the diagnostics when the file has errors; the
    model's ``diagnostics`` keeps any warnings.
    """
    from vhdsl.diagnostics import CompileError
    from vhdsl.ir.model import Model
    from vhdsl.semantic import analyze_file

    program, diagnostics, sources = analyze_file(path, params)
    if program is None:
        raise CompileError(diagnostics, sources)
    model = Model(program, diagnostics, sources)
    found = model.solve()  # constraints that cannot be met are errors too
    if any(d.severity.name == "ERROR" for d in found):
        raise CompileError(list(diagnostics) + found, sources)
    model.diagnostics.extend(found)
    return model


def __getattr__(name: str):
    if name == "CompileError":
        from vhdsl.diagnostics import CompileError

        return CompileError
    raise AttributeError(f"module 'vhdsl' has no attribute {name!r}")
