"""Units and dimensions: every quantity is normalised here, once, to SI and radians.

A :class:`Dim` is a vector of exponents over five base kinds: length, angle, time,
mass and cycle (a fraction of a motion's cycle). Angles are a kind of their own, not
dimensionless, so that a length where an angle is needed is an error — degree/radian
and length/angle mix-ups are the most reported bug in this field's tools.

:func:`evaluate` folds an AST expression to a :class:`Value` (SI magnitude + Dim),
reporting VH1xx diagnostics; later stages only ever see SI floats.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from typing import Callable, NamedTuple

from vhdsl.diagnostics import Diagnostic, diagnostic
from vhdsl.syntax import ast


class Dim(NamedTuple):
    """Exponents of (length, angle, time, mass, cycle)."""

    length: int = 0
    angle: int = 0
    time: int = 0
    mass: int = 0
    cycle: int = 0

    def __mul__(self, other: "Dim") -> "Dim":  # type: ignore[override]
        return Dim(*(a + b for a, b in zip(self, other)))

    def __truediv__(self, other: "Dim") -> "Dim":
        return Dim(*(a - b for a, b in zip(self, other)))


NONE = Dim()
LENGTH = Dim(length=1)
ANGLE = Dim(angle=1)
TIME = Dim(time=1)
MASS = Dim(mass=1)
CYCLE = Dim(cycle=1)
FREQUENCY = Dim(time=-1)

KIND_NAMES = {
    NONE: "a plain number",
    LENGTH: "a length",
    ANGLE: "an angle",
    TIME: "a time",
    MASS: "a mass",
    CYCLE: "a fraction of the cycle",
    FREQUENCY: "a frequency",
}

EXAMPLE_UNIT = {LENGTH: "m", ANGLE: "deg", TIME: "s", MASS: "kg", FREQUENCY: "Hz", CYCLE: "%"}


def kind_name(dim: Dim) -> str:
    if dim in KIND_NAMES:
        return KIND_NAMES[dim]
    parts = [f"{n}^{e}" for n, e in zip(("length", "angle", "time", "mass", "cycle"), dim) if e]
    return "a quantity of " + " ".join(parts)


# Fixed units: name -> (factor to SI, dim). H and BM scale with skeleton parameters
# and are resolved by the caller (see ``Scope``).
UNITS: dict[str, tuple[float, Dim]] = {
    "m": (1.0, LENGTH),
    "cm": (0.01, LENGTH),
    "mm": (0.001, LENGTH),
    "in": (0.0254, LENGTH),  # the inch: BVH files from US tools come in inches
    "deg": (math.pi / 180.0, ANGLE),
    "rad": (1.0, ANGLE),
    "s": (1.0, TIME),
    "ms": (0.001, TIME),
    "kg": (1.0, MASS),
    "Hz": (1.0, FREQUENCY),
    "%": (0.01, CYCLE),
    "cycle": (1.0, CYCLE),
}

# Units relative to a skeleton parameter: unit -> (parameter, dim).
RELATIVE_UNITS = {"H": ("height", LENGTH), "BM": ("body_mass", MASS)}


class Value(NamedTuple):
    """An evaluated quantity: ``si`` magnitude in SI units (radians for angles)."""

    si: float
    dim: Dim


_QUANTITY = re.compile(r"\s*([-+]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][-+]?\d+)?)\s*([A-Za-z%]*)\s*")


def parse_quantity(text: str) -> Value:
    """``"1.8 m"``, ``"180cm"``, ``"70 kg"``, ``"3"`` -> a Value in SI.

    The form of ``--param`` and of string values in the Python API's ``params``. Raises
    ValueError saying what is wrong: not a number, an unknown unit, or a relative unit
    (``H``, ``BM``) that would need the very parameter being set.
    """
    match = _QUANTITY.fullmatch(text)
    if not match:
        raise ValueError(f"`{text}` is not a number with a unit, e.g. 1.8m or 70kg")
    number, unit = float(match.group(1)), match.group(2)
    if not math.isfinite(number):
        raise ValueError(f"`{text}` is not a finite number")
    if unit in RELATIVE_UNITS:
        raise ValueError(f"`{unit}` is relative to a parameter; give an absolute unit")
    if unit and unit not in UNITS:
        raise ValueError(f"unknown unit `{unit}` (known: {', '.join(UNITS)})")
    factor, dim = UNITS[unit] if unit else (1.0, NONE)
    return Value(number * factor, dim)


@dataclass
class Scope:
    """What an expression may refer to: ``params`` maps a parameter name to its Value."""

    params: dict[str, Value]


def _bad(code: str, message: str, node: ast.Node, help: str = "", label: str = "") -> Diagnostic:
    return diagnostic(code, message, node.span, help=help, label=label)


class EvalError(Exception):
    def __init__(self, diagnostic: Diagnostic):
        self.diagnostic = diagnostic


def unit_value(unit: str, node: ast.Node, scope: Scope) -> Value:
    """SI factor and dim of ``unit`` (H and BM read the skeleton's parameters)."""
    if unit in UNITS:
        factor, dim = UNITS[unit]
        return Value(factor, dim)
    param, dim = RELATIVE_UNITS[unit]
    value = scope.params.get(param)
    if value is None:
        raise EvalError(
            _bad(
                "VH101",
                f"the unit `{unit}` needs a skeleton parameter `{param}`",
                node,
                help=f"declare it, e.g. `skeleton Body({param} = {'1.75 m' if param == 'height' else '70 kg'})`",
                label=f"`{unit}` is a fraction of `{param}`",
            )
        )
    if value.dim != dim:
        raise EvalError(_bad("VH111", f"the parameter `{param}` must be {kind_name(dim)}, not {kind_name(value.dim)}", node, help=f"declare `{param}` as {kind_name(dim)} in the skeleton's parameters"))
    return Value(value.si, dim)


def _eval(node, scope: Scope) -> Value:
    if isinstance(node, ast.Quantity):
        if node.unit is None:
            return Value(node.value, NONE)
        unit = unit_value(node.unit, node, scope)
        return Value(node.value * unit.si, unit.dim)
    if isinstance(node, ast.NameRef):
        value = scope.params.get(node.name)
        if value is None:
            from vhdsl.diagnostics.suggest import did_you_mean

            raise EvalError(
                _bad(
                    "VH101",
                    f"unknown parameter `{node.name}`",
                    node,
                    help=did_you_mean(node.name, scope.params) or "parameters are declared in `skeleton Name(height = 1.75 m)`",
                )
            )
        return value
    if isinstance(node, ast.Neg):
        inner = _eval(node.operand, scope)
        return Value(-inner.si, inner.dim)
    if isinstance(node, ast.BinOp):
        left = _eval(node.left, scope)
        right = _eval(node.right, scope)
        if node.op in "+-":
            if left.dim != right.dim:
                raise EvalError(
                    _bad(
                        "VH111",
                        f"cannot {'add' if node.op == '+' else 'subtract'} {kind_name(right.dim)} "
                        f"{'to' if node.op == '+' else 'from'} {kind_name(left.dim)}",
                        node,
                        help="both sides of + and - must be the same kind of quantity; check the units",
                    )
                )
            return Value(left.si + right.si if node.op == "+" else left.si - right.si, left.dim)
        if node.op == "*":
            return Value(left.si * right.si, left.dim * right.dim)
        if right.si == 0.0:
            raise EvalError(_bad("VH112", "division by zero", node.right, help="the divisor evaluates to 0; check the expression"))
        return Value(left.si / right.si, left.dim / right.dim)
    raise TypeError(f"not an expression: {type(node).__name__}")


#: The largest magnitude of each kind of quantity `check` accepts, in SI (docs/language.md,
#: "Ranges"). Later stages square, sum and sample these numbers (inertias, FK, frames at
#: a rate); within these bounds none of that overflows, so what `check` passes every
#: command can handle. A bare number (a vector component, a fraction) has its own bound.
MAX_MAGNITUDE = {
    LENGTH: 1e5,  # 100 km
    MASS: 1e6,  # 1,000 t
    TIME: 1e5,  # about 28 hours
    ANGLE: 1e6,  # rad
    FREQUENCY: 1e5,  # Hz
    CYCLE: 1e3,  # cycles
    NONE: 1e9,
}


def out_of_range(value: Value) -> str:
    """"" when ``value`` is within :data:`MAX_MAGNITUDE`, else why not (for a message)."""
    bound = MAX_MAGNITUDE.get(value.dim)
    if bound is None or abs(value.si) <= bound:
        return ""
    unit = EXAMPLE_UNIT.get(value.dim, "")
    return f"{kind_name(value.dim)} of magnitude at most {bound:g}{' ' + unit if unit else ''}"


#: unit -> (SI factor, dim, largest magnitude or None), for :func:`evaluate`'s fast path.
_FIXED = {unit: (factor, dim, MAX_MAGNITUDE.get(dim)) for unit, (factor, dim) in UNITS.items()}
_PLAIN_BOUND = MAX_MAGNITUDE[NONE]


def evaluate(node, scope: Scope) -> Value:
    """Fold ``node`` to a Value; raises EvalError with a diagnostic on failure: VH112
    for a value that is not finite or beyond :data:`MAX_MAGNITUDE`."""
    if type(node) is ast.Quantity:
        # Most expressions are one number with a fixed unit or none: the same value as
        # the general path below, without its calls (a 50 MB file has millions). Any
        # problem goes the general way, which reports it.
        unit = node.unit
        if unit is None:
            si = node.value
            if math.isfinite(si) and abs(si) <= _PLAIN_BOUND:
                return Value(si, NONE)
        elif unit in _FIXED:
            factor, dim, bound = _FIXED[unit]
            si = node.value * factor
            if math.isfinite(si) and (bound is None or abs(si) <= bound):
                return Value(si, dim)
        elif unit in RELATIVE_UNITS:  # H, BM: a fraction of a parameter of that kind
            param, dim = RELATIVE_UNITS[unit]
            base = scope.params.get(param)
            if base is not None and base.dim == dim:
                si, bound = node.value * base.si, MAX_MAGNITUDE.get(dim)
                if math.isfinite(si) and (bound is None or abs(si) <= bound):
                    return Value(si, dim)
    value = _eval(node, scope)
    if not math.isfinite(value.si):
        raise EvalError(_bad("VH112", "this value is not a finite number", node, help="the number is too large (or the expression overflows); give a finite value"))
    bound = out_of_range(value)
    if bound:
        raise EvalError(_bad("VH112", f"this value is out of range: vhc takes {bound}", node, help="give a value of a realistic size (the limits are in docs/language.md)"))
    return value


def quick_units(scope: Scope) -> dict[str, tuple[float, Dim, float]]:
    """For :func:`quick_si`: each unit an expression may carry in ``scope`` -> (SI
    factor, dim, largest magnitude); H and BM only when their
    parameter is declared with the right kind (else the general path reports it).
    Every bound is finite, so ``-bound <= x <= bound`` also says that ``x`` is finite."""
    table: dict[str, tuple[float, Dim, float]] = {}
    for unit, (factor, dim, bound) in _FIXED.items():
        if bound is not None:
            table[unit] = (factor, dim, bound)
    for unit, (param, dim) in RELATIVE_UNITS.items():
        base = scope.params.get(param)
        bound = MAX_MAGNITUDE.get(dim)
        if base is not None and base.dim == dim and bound is not None:
            table[unit] = (base.si, dim, bound)
    return table


def quick_si(node, dim: Dim, table) -> float | None:
    """``expect(node, scope, dim, ...)`` for the common case, with no call and no
    message built: ``node`` one number, or its negation (``-120 deg``), plain or with
    a unit (``table`` from :func:`quick_units`) of kind ``dim``, finite and within
    range. None otherwise, and the caller then goes the general way, which gives the
    value or reports why not. The same number as :func:`evaluate`, computed in the
    same order (the unit's factor first, then the sign)."""
    negated = type(node) is ast.Neg
    if negated:
        node = node.operand
    if type(node) is not ast.Quantity:
        return None
    unit = node.unit
    if unit is None:  # a plain number: its value as written, as evaluate gives it
        if dim != NONE:
            return None
        si, bound = node.value, _PLAIN_BOUND
    else:
        entry = table.get(unit)
        if entry is None or (entry[1] is not dim and entry[1] != dim):
            return None
        si, bound = node.value * entry[0], entry[2]
    if negated:
        si = -si
    # finite and within range (a NaN fails both comparisons)
    return si if -bound <= si <= bound else None


def quick_vector(vector: ast.Vector, dim: Dim, table) -> tuple[float, float, float] | None:
    """``expect_vector(vector, scope, dim, ...)`` for the common case (three numbers
    or negated numbers, each plain under a trailing unit of kind ``dim`` or of that
    kind itself, every one finite and within range): the same three floats; None
    otherwise, for the general way to give or report."""
    components = vector.components
    if len(components) != 3:
        return None
    factor = None
    if vector.unit is not None:
        entry = table.get(vector.unit)
        if entry is None or (entry[1] is not dim and entry[1] != dim):
            return None
        factor = entry[0]
    out = []
    for component in components:
        negated = type(component) is ast.Neg
        if negated:
            component = component.operand
        if type(component) is not ast.Quantity:
            return None
        unit = component.unit
        if unit is None:
            # A plain component is evaluated (and range-checked) as a plain number,
            # then takes the trailing unit, as expect_vector scales it.
            si = -component.value if negated else component.value
            if not -_PLAIN_BOUND <= si <= _PLAIN_BOUND:  # finite and within range
                return None
            if factor is not None:
                si = si * factor
            elif dim != NONE:
                return None
        else:
            entry = table.get(unit)
            if entry is None or (entry[1] is not dim and entry[1] != dim):
                return None
            si = component.value * entry[0]
            if negated:
                si = -si
            bound = entry[2]
            if not -bound <= si <= bound:  # finite and within range
                return None
        out.append(si)
    return out[0], out[1], out[2]


def expect(node, scope: Scope, dim: Dim, what: str) -> float:
    """Evaluate ``node`` and require ``dim``; returns the SI magnitude.

    ``what`` names the property in messages ("a DOF limit of rx"). A bare number where
    a unit is needed is VH110 (with the number rewritten with a unit as the hint); any
    other mismatch is VH111.
    """
    value = evaluate(node, scope)
    if value.dim == dim:
        return value.si
    if value.dim == NONE and dim != NONE:
        unit = EXAMPLE_UNIT.get(dim, "")
        shown = _shown_number(node)
        raise EvalError(
            _bad(
                "VH110",
                f"{what} must be {kind_name(dim)}, but this number has no unit",
                node,
                label="no unit",
                help=f"write the unit, e.g. `{shown} {unit}`" if shown else f"write the unit, e.g. `{unit}`",
            )
        )
    hint = ""
    if dim == ANGLE and value.dim == LENGTH:
        hint = "angles take deg or rad; m, cm, mm, in and H are lengths"
    elif dim == LENGTH and value.dim == ANGLE:
        hint = "lengths take m, cm, mm, in or H (fraction of body height); deg and rad are angles"
    elif dim == NONE:
        hint = "this property is a plain fraction: remove the unit"
    elif dim in EXAMPLE_UNIT:
        hint = f"give {kind_name(dim)}, e.g. in {EXAMPLE_UNIT[dim]}"
    raise EvalError(
        _bad("VH111", f"{what} must be {kind_name(dim)}, not {kind_name(value.dim)}", node, help=hint, label=f"{kind_name(value.dim)}")
    )


def _shown_number(node) -> str:
    if isinstance(node, ast.Quantity):
        return f"{node.value:g}"
    if isinstance(node, ast.Neg) and isinstance(node.operand, ast.Quantity):
        return f"-{node.operand.value:g}"
    return ""


def expect_vector(vector: ast.Vector, scope: Scope, dim: Dim, what: str) -> tuple[float, float, float]:
    """Evaluate a vector: a trailing unit applies to components written without one."""
    unit = unit_value(vector.unit, vector, scope) if vector.unit else None
    if unit is not None and unit.dim != dim:
        raise EvalError(
            _bad(
                "VH111",
                f"{what} must be {kind_name(dim)}, but `{vector.unit}` is {kind_name(unit.dim)}'s unit",
                vector,
                help="this vector is a plain direction: remove the unit" if dim == NONE else f"write the vector in {EXAMPLE_UNIT.get(dim, 'a matching unit')}",
            )
        )
    out = []
    for component in vector.components:
        value = evaluate(component, scope)
        if unit is not None and value.dim == NONE:
            value = Value(value.si * unit.si, unit.dim)
        if value.dim != dim:
            # Re-run through expect for the precise message on this component.
            expect(component, scope, dim, what)
        out.append(value.si)
    return out[0], out[1], out[2]


Reporter = Callable[[Diagnostic], None]


def or_report(report: Reporter, fn, *args, default=None):
    """``fn(*args)``; if it raises :class:`EvalError`, hand the error's diagnostic to
    ``report`` and return ``default``. The builders check on past a bad expression so
    that one run reports every bad expression, not only the first."""
    try:
        return fn(*args)
    except EvalError as error:
        report(error.diagnostic)
        return default
