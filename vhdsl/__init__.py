"""vhdsl: a declarative language and compiler for virtual humans.

The public API is imported lazily (PEP 562) so that ``import vhdsl`` — and therefore
``vhc --version`` — stays cheap:

* :func:`parse` — text -> AST (:class:`vhdsl.syntax.ast.Module`);
* :func:`check` — path -> checked :class:`vhdsl.semantic.model.Program`;
* :func:`load` — path -> :class:`vhdsl.ir.Model` (skeletons and motions lowered to
  the FK IR: forward kinematics, sampling, mass properties);
* :class:`CompileError` — raised by both, carrying the diagnostics;
  :class:`SourceNotFoundError`, its subclass for a missing file, is also a
  :class:`FileNotFoundError`.

The package is typed (PEP 561: ``py.typed``); the names below are visible to type
checkers through the ``TYPE_CHECKING`` imports even though they load on first use.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from typing import TYPE_CHECKING, Literal, Union

from vhdsl._version import __version__

if TYPE_CHECKING:
    from vhdsl.diagnostics.model import CompileError, SourceNotFoundError
    from vhdsl.ir.model import Model
    from vhdsl.semantic.model import Program
    from vhdsl.syntax.ast import Module

__all__ = ["CompileError", "LengthUnit", "ParamValue", "SourceNotFoundError", "__version__", "check", "load", "parse"]

#: A parameter override: a number in SI (``1.8`` for a height in metres), or a
#: quantity with its unit as text (``"1.8 m"``, ``"180cm"``, ``"70 kg"``).
ParamValue = Union[float, int, str]

#: The length unit a unitless foreign file (BVH) is read in: ``vhc import --unit``.
LengthUnit = Literal["cm", "mm", "m", "in"]

_LAZY = {"CompileError", "SourceNotFoundError"}


def parse(text: str, path: str = "<input>") -> Module:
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


def check(
    path: str | os.PathLike[str],
    params: Mapping[str, ParamValue] | None = None,
    *,
    unit: LengthUnit = "cm",
    lenient: bool = False,
) -> Program:
    """Load, resolve and check the file at ``path`` (and the modules it uses).

    ``params`` overrides skeleton parameters: numbers in SI (``{"height": 1.8}``) or
    quantities as text (``{"height": "180 cm"}``). ``unit`` and ``lenient`` are how a
    foreign file is imported, as ``vhc import --unit/--lenient`` does: the length unit
    of a BVH file (``"cm"``, ``"mm"``, ``"m"`` or ``"in"``), and whether a frame count
    that disagrees with the rows is a warning instead of an error; a .vh file ignores
    them. Returns the checked Program; raises :class:`CompileError` when there are
    errors (an option out of its choices included, VH614), :class:`SourceNotFoundError`
    (also a FileNotFoundError) when ``path`` does not exist.
    """
    program, diagnostics, sources = _analyze(path, params, unit, lenient)
    return program


def load(
    path: str | os.PathLike[str],
    params: Mapping[str, ParamValue] | None = None,
    *,
    unit: LengthUnit = "cm",
    lenient: bool = False,
) -> Model:
    """Compile the file at ``path`` and return its :class:`vhdsl.ir.Model`.

    ``params``, ``unit`` and ``lenient`` as for :func:`check`:
    ``vhdsl.load("capture.bvh", unit="m")`` is the model of the .vh that
    ``vhc import capture.bvh --unit m`` writes. Raises :class:`CompileError` carrying
    the diagnostics when the file has errors (:class:`SourceNotFoundError` when it does
    not exist); the model's ``diagnostics`` keeps any warnings.
    """
    from vhdsl.diagnostics.model import CompileError
    from vhdsl.ir.model import Model

    program, diagnostics, sources = _analyze(path, params, unit, lenient)
    model = Model(program, diagnostics, sources)
    found = model.solve()  # constraints that cannot be met are errors too
    if any(d.severity.name == "ERROR" for d in found):
        raise CompileError(list(diagnostics) + found, sources)
    model.diagnostics.extend(found)
    return model


def _analyze(path, params, unit="cm", lenient=False):
    """(Program, diagnostics, sources), or the right exception."""
    from vhdsl.diagnostics.codes import cannot_read
    from vhdsl.diagnostics.model import CompileError, SourceNotFoundError
    from vhdsl.semantic import analyze_file
    from vhdsl.source import unreadable

    options = _import_options(unit, lenient)
    shown = os.fspath(path)
    error = unreadable(shown)
    if error is not None:
        problem = cannot_read(shown, error)
        if not isinstance(error, FileNotFoundError):
            raise CompileError([problem])
        raise SourceNotFoundError(shown, [problem])
    program, diagnostics, sources = analyze_file(shown, _overrides(params), options)
    if program is None:
        raise CompileError(diagnostics, sources)
    return program, diagnostics, sources


def _import_options(unit, lenient):
    """The importers' options, or a CompileError (VH614) naming the one out of its
    choices: the API checks at run time what the type hints say."""
    from vhdsl.diagnostics import CompileError, diagnostic
    from vhdsl.importers import LENGTH_UNITS, ImportOptions

    choices = ", ".join(f'"{u}"' for u in LENGTH_UNITS)
    if not isinstance(unit, str) or unit not in LENGTH_UNITS:
        problem, hint = f"unit {unit!r} is not a length unit a BVH file can be read in", f"give one of {choices}, e.g. unit=\"cm\" (the default)"
    elif not isinstance(lenient, bool):
        problem, hint = f"lenient must be True or False, not {lenient!r}", "lenient=True reads a BVH file whose frame count disagrees with its rows, with a warning"
    else:
        return ImportOptions(unit=unit, lenient=lenient)
    raise CompileError([diagnostic("VH614", problem, None, help=hint)])


def _overrides(params: Mapping[str, ParamValue] | None) -> dict | None:
    """Numbers stay SI floats; text is parsed as a quantity (its unit kind then checked
    against the parameter's by the skeleton). Anything else is a CompileError naming
    the parameter."""
    if params is None:
        return None
    from vhdsl.diagnostics import CompileError, diagnostic
    from vhdsl.semantic.units import parse_quantity

    out: dict = {}
    for name, value in params.items():
        problem = None
        if isinstance(value, str):
            try:
                out[name] = parse_quantity(value)
            except ValueError as error:
                problem = str(error)
        elif isinstance(value, (int, float)) and not isinstance(value, bool):
            out[name] = float(value)
        else:
            problem = f"{type(value).__name__} is neither a number (SI) nor a quantity as text such as \"1.8 m\""
        if problem is not None:
            raise CompileError(
                [
                    diagnostic(
                        "VH112",
                        f"parameter `{name}`: {problem}",
                        None,
                        help=f'give a number in SI units or a quantity with its unit, e.g. params={{"{name}": "1.8 m"}}',
                    )
                ]
            )
    return out


def __getattr__(name: str):
    if name == "CompileError":
        from vhdsl.diagnostics.model import CompileError

        return CompileError
    if name == "SourceNotFoundError":
        from vhdsl.diagnostics.model import SourceNotFoundError

        return SourceNotFoundError
    raise AttributeError(f"module 'vhdsl' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | _LAZY)
