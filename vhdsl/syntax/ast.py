"""The AST: pydantic models, one per grammar rule that builds a node.

Class names follow the rules in ``grammar/vh.lark`` (``joint_decl`` -> :class:`JointDecl`).
Every node carries ``span``, the byte range of the source it was parsed from. The span
is beside the fields, not one of them for equality: two nodes are equal when their type
and fields are equal, wherever they came from (``vhc fmt`` relies on this).

The AST is syntax only: quantities keep the unit the user wrote, names are not yet
resolved. :mod:`vhdsl.semantic` turns it into a checked model in SI units.
"""

# No ``from __future__ import annotations`` here: pydantic evaluates every string
# annotation of every class when the class is made (a compile and an eval each), and
# that was a quarter of the classes' cost at import; written as objects, the
# annotations are evaluated once, by Python, as the module runs. Forward references
# (``"MotionExpr"``) stay strings and resolve on a class's first validation.

import sys
import threading
from typing import Any, Literal, Union

from pydantic import BaseModel, ConfigDict, Field

from vhdsl.source import Span


class Node(BaseModel):
    """Base of every AST node. ``span``: the source range; ignored by ``==``."""

    # defer_build: the parser builds nodes without validation (parser._make), so a
    # class's validator is only needed where a node is made by its constructor (the
    # importers, tests): pydantic builds it there, on first use, instead of for every
    # class at import — which was most of the cost of importing the AST (~0.1 s).
    model_config = ConfigDict(arbitrary_types_allowed=True, frozen=False, extra="forbid", defer_build=True)

    span: Span = Field(repr=False)

    # Attributes are set as on any Python object, not through pydantic's __setattr__
    # (and __delattr__, which shares its type slot): that is what lets a node's
    # constructor in .nodes set its fields with plain attribute stores, about a tenth
    # of the cost of a call to object.__setattr__ each (the AST of a big skeleton file
    # is millions of nodes, each set field by field). Without validate_assignment,
    # pydantic's __setattr__ only stored the value, added the name to the node's
    # fields set (which a parsed node shares with every node of its class, and which
    # holds every field already) and refused a name that is not a field; a name that
    # is not a field is now stored like any attribute, and ignored by ==, dumps and
    # the JSON form, which read the fields only (tests/syntax/test_fast_path.py).
    __setattr__ = object.__setattr__
    __delattr__ = object.__delattr__

    def _fields(self):
        return tuple(getattr(self, name) for name in type(self).model_fields if name != "span")

    def __eq__(self, other: object) -> bool:
        if type(self) is not type(other):
            return NotImplemented
        return all(_equal(a, b) for a, b in zip(self._fields(), other._fields()))

    __hash__ = None  # mutable, compared structurally

    def to_json(self, spans: bool = True) -> dict[str, Any]:
        """A JSON-ready dict: ``{"node": ClassName, "span": [start, end], ...fields}``."""
        out: dict[str, Any] = {"node": type(self).__name__}
        if spans:
            out["span"] = [self.span.start, self.span.end]
        for name in type(self).model_fields:
            if name != "span":
                out[name] = _jsonify(getattr(self, name), spans)
        return out


def _ndarray():
    """numpy's array type, or None while numpy is not imported: then no value can be
    one, and the AST (``vhc fmt``, the parse cache) need not import numpy."""
    np = sys.modules.get("numpy")
    return np.ndarray if np is not None else None


def _equal(a, b) -> bool:
    ndarray = _ndarray()
    if ndarray is not None and (isinstance(a, ndarray) or isinstance(b, ndarray)):
        import numpy as np

        return isinstance(a, ndarray) and isinstance(b, ndarray) and a.shape == b.shape and bool(np.array_equal(a, b))
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(_equal(x, y) for x, y in zip(a, b))
    return a == b


def _jsonify(value, spans: bool):
    if isinstance(value, Node):
        return value.to_json(spans)
    if isinstance(value, list):
        return [_jsonify(v, spans) for v in value]
    ndarray = _ndarray()
    if ndarray is not None and isinstance(value, ndarray):
        return value.tolist()
    return value


# ----------------------------------------------------------------------------- names


class Ident(Node):
    """A name as written: ``value`` is the identifier text."""

    value: str


# ----------------------------------------------------------------------------- expressions


class Quantity(Node):
    """A number with an optional unit as written (``0.211 H``, ``80 deg``, ``3``)."""

    value: float
    unit: str | None = None


class NameRef(Node):
    """A reference to a skeleton parameter (``height``)."""

    name: str


class BinOp(Node):
    """``left op right`` with ``op`` one of ``+ - * /``."""

    op: Literal["+", "-", "*", "/"]
    left: "Expr"
    right: "Expr"


class Neg(Node):
    """Unary minus."""

    operand: "Expr"


Expr = Union[Quantity, NameRef, BinOp, Neg]


class Vector(Node):
    """``(x, y, z)``, optionally followed by a unit that applies to bare components."""

    components: list[Expr]
    unit: str | None = None


class EndRef(Node):
    """``end`` or ``end of SEGMENT``: the distal end of a (parent's) segment."""

    segment: Ident | None = None


# ----------------------------------------------------------------------------- module


class UseDecl(Node):
    """``use name.sub`` (``kind`` "module") or ``use "./file.vh"`` (``kind`` "path");
    ``target`` holds the module name or the unquoted path, with its span."""

    target: Ident
    kind: Literal["module", "path"]

    @property
    def module(self) -> str | None:
        return self.target.value if self.kind == "module" else None

    @property
    def path(self) -> str | None:
        return self.target.value if self.kind == "path" else None


class Param(Node):
    """A skeleton parameter with its default: ``height = 1.75 m``."""

    name: Ident
    default: Expr


class TableDecl(Node):
    """``table NAME``: the anthropometric table the skeleton is checked against."""

    name: Ident


class ProfileDecl(Node):
    """``profile NAME``: the articulation profile the skeleton claims to follow."""

    name: Ident


class AtDecl(Node):
    """``at (x, y, z)`` or ``at end [of SEGMENT]``: the joint's rest offset."""

    target: Union[Vector, EndRef]


class DhParam(Node):
    """One Denavit–Hartenberg parameter: ``name`` in {a, alpha, d, theta}."""

    name: Literal["a", "alpha", "d", "theta"]
    value: Expr


class DhDecl(Node):
    """``dh a ..., alpha ..., d ..., theta ...`` (omitted parameters are 0)."""

    params: list[DhParam]


class OrientDecl(Node):
    """``orient (axis) angle``: the joint's rest orientation as axis–angle."""

    axis: Vector
    angle: Expr


class Limits(Node):
    """``[lo, hi]``."""

    lo: Expr
    hi: Expr


class DofSpec(Node):
    """One DOF: ``axis`` in rx ry rz tx ty tz, with optional limits."""

    axis: Literal["rx", "ry", "rz", "tx", "ty", "tz"]
    limits: Limits | None = None


class DofDecl(Node):
    """``dof rx [..], ry, ...``: DOFs in the order they apply."""

    dofs: list[DofSpec]


class LengthDecl(Node):
    value: Expr


class DirectionDecl(Node):
    value: Vector


class MassDecl(Node):
    value: Expr


class ComDecl(Node):
    value: Expr


class GyrationDecl(Node):
    """Radius of gyration (fraction of length) ``about`` com, proximal or distal."""

    value: Expr
    about: Literal["com", "proximal", "distal"] = "com"


class OriginalDecl(Node):
    """``original "mixamorig:Hips"``: the name an imported joint, segment or site had
    in its own file, kept because it is not a vhdsl name (or not a unique one).
    ``name`` is the unquoted text, exactly as the foreign file spelled it."""

    name: str


class SiteDecl(Node):
    """``site NAME at (x, y, z)`` or ``site NAME at end``, optionally followed by
    ``original "..."``."""

    name: Ident
    target: Union[Vector, EndRef]
    original: OriginalDecl | None = None


SegmentItem = Union[LengthDecl, DirectionDecl, MassDecl, ComDecl, GyrationDecl, SiteDecl, OriginalDecl]


class SegmentDecl(Node):
    """A rigid segment moved by the joint it is declared in."""

    name: Ident
    items: list[SegmentItem]


JointItem = Union[AtDecl, DhDecl, OrientDecl, DofDecl, SegmentDecl, OriginalDecl]


class JointDecl(Node):
    """``joint NAME root {..}`` (``parent`` None) or ``joint NAME of PARENT {..}``."""

    name: Ident
    parent: Ident | None
    items: list[JointItem]


class MirrorDecl(Node):
    """``mirror JOINT``: the reflected copy of the subtree rooted at ``joint``."""

    joint: Ident


SkeletonItem = Union[JointDecl, MirrorDecl, TableDecl, ProfileDecl]


class SkeletonDecl(Node):
    name: Ident
    params: list[Param]
    items: list[SkeletonItem]


# ----------------------------------------------------------------------------- motions


class DofRef(Node):
    """``joint.dof``."""

    joint: Ident
    dof: str


class Assignment(Node):
    target: DofRef
    value: Expr


class KeyDecl(Node):
    """``key TIME { joint.dof = value; ... }``."""

    time: Expr
    assignments: list[Assignment]


class DurationDecl(Node):
    value: Expr


class LoopDecl(Node):
    mode: Literal["loop", "once"]


class InterpolateDecl(Node):
    kind: Literal["step", "linear", "slerp", "bspline"]


class RateDecl(Node):
    value: Expr


class Channel(Node):
    """A column of the frame table: the DOF and the unit its numbers are in."""

    target: DofRef
    unit: str


class ChannelsDecl(Node):
    channels: list[Channel]


class FramesDecl(Node):
    """The dense table ``{| ... |}``: ``values`` is (rows, columns) float64, read by
    numpy; ``row_spans`` is not kept (row positions are recomputed on error)."""

    values: Any  # np.ndarray, shape (rows, columns)


# ----------------------------------------------------------------------------- motion algebra


class MotionRef(Node):
    """A motion by name (of this module or a used one)."""

    name: Ident


class Crossfade(Node):
    """``crossfade TIME`` of a sequence."""

    value: Expr


class Carry(Node):
    """``carry all|position|none``: what of the root a sequence or repeat carries over."""

    mode: Literal["all", "position", "none"]


class Stride(Node):
    """``stride (x, y, z) m``: a repeat's extra root advance per cycle."""

    value: Vector


class LayerWeight(Node):
    """``weight W`` of a layer."""

    value: Expr


class Relative(Node):
    """``relative first|rest``: what a layer's additive motion is the difference from."""

    to: Literal["first", "rest"]


class SequenceExpr(Node):
    """``first then second [crossfade T] [carry MODE]``."""

    first: "MotionExpr"
    second: "MotionExpr"
    crossfade: Crossfade | None = None
    carry: Carry | None = None


class MirrorExpr(Node):
    """``mirror M``: left and right swapped."""

    motion: "MotionExpr"


class ReverseExpr(Node):
    """``reverse M``: played backwards."""

    motion: "MotionExpr"


class SpeedExpr(Node):
    """``M speed F``: played F times as fast."""

    motion: "MotionExpr"
    factor: Expr


class TrimExpr(Node):
    """``M trim T0 to T1``: the part between two times (s or fractions of M)."""

    motion: "MotionExpr"
    start: Expr
    end: Expr


class OffsetExpr(Node):
    """``M offset T``: shifted T later (a phase shift for a loop)."""

    motion: "MotionExpr"
    shift: Expr


class RepeatExpr(Node):
    """``M repeat N [stride V] [carry MODE]``: N cycles, the root advancing."""

    motion: "MotionExpr"
    count: Expr
    stride: Stride | None = None
    carry: Carry | None = None


class WeightKey(Node):
    """``TIME = WEIGHT`` in a blend's keyed weight."""

    time: Expr
    weight: Expr


class BlendItem(Node):
    """One operand of a blend: the motion and its constant ``weight`` or weight
    ``keys`` (neither: weight 1)."""

    motion: "MotionExpr"
    weight: Expr | None = None
    keys: list[WeightKey] | None = None


class BlendExpr(Node):
    """``blend(M1 W1, M2 W2, ...)``."""

    items: list[BlendItem]


class LayerExpr(Node):
    """``layer(BASE, ADDITIVE [weight W] [relative first|rest])``."""

    base: "MotionExpr"
    additive: "MotionExpr"
    weight: LayerWeight | None = None
    relative: Relative | None = None


class MaskPart(Node):
    """``M on JOINT``: the subtree from JOINT down takes M."""

    motion: "MotionExpr"
    joint: Ident


class MaskExpr(Node):
    """``mask(BASE, M on JOINT, ...)``."""

    base: "MotionExpr"
    parts: list[MaskPart]


class RetargetPair(Node):
    """``TARGET = SOURCE`` in a retarget: the target skeleton's joint (or site)
    ``target`` takes the motion of the source's ``source``."""

    target: Ident
    source: Ident


class RetargetExpr(Node):
    """``retarget(M, TARGET = SOURCE, ...)``: M moved onto another skeleton."""

    motion: "MotionExpr"
    pairs: list[RetargetPair]


MotionExpr = Union[MotionRef, SequenceExpr, MirrorExpr, ReverseExpr, SpeedExpr, TrimExpr, OffsetExpr, RepeatExpr, BlendExpr, LayerExpr, MaskExpr, RetargetExpr]


class FromDecl(Node):
    """``from EXPR``: the motion is made of other motions (and edited by the
    constraints beside it, if any)."""

    source: MotionExpr


# ----------------------------------------------------------------------------- constraints


class AtTime(Node):
    """``at TIME``: a constraint that holds at one instant."""

    time: Expr


class Interval(Node):
    """``from TIME to TIME``: a constraint that holds over a closed interval."""

    start: Expr
    end: Expr


class RelativePoint(Node):
    """``NAME [+ (x, y, z) m]``: a site's or joint's world position plus a world offset."""

    anchor: Ident
    offset: Vector | None = None


Point = Union[Vector, RelativePoint]


class Orientation(Node):
    """``orient (axis) angle``: the constrained frame's world orientation."""

    axis: Vector
    angle: Expr


class WeightOption(Node):
    """``weight W``: a plain number > 0, 1 when not given."""

    value: Expr


class MovingOption(Node):
    """``moving body [except root translation]`` (``kind`` "body"), ``moving chain
    FROM to TO`` (``kind`` "chain", ``start`` the upper joint, ``end`` the lower) or
    ``moving root translation`` (``kind`` "root")."""

    kind: Literal["body", "chain", "root"]
    root_translation: bool = True
    start: Ident | None = None
    end: Ident | None = None


ConstraintOption = Union[WeightOption, MovingOption]


class PlantDecl(Node):
    """``plant TARGET from T to T``: the target keeps its position at the start."""

    target: Ident
    interval: Interval
    options: list[ConstraintOption]


class PinDecl(Node):
    """``pin TARGET at POINT from T to T``: the target is held at ``point``."""

    target: Ident
    point: Point
    interval: Interval
    options: list[ConstraintOption]


class ReachDecl(Node):
    """``reach TARGET to POINT (at T | from T to T) [orient AXIS ANGLE]``."""

    target: Ident
    point: Point
    when: Union[AtTime, Interval]
    orientation: Orientation | None
    options: list[ConstraintOption]


class FloorDecl(Node):
    """``floor A, B, ... [from T to T]``: every target keeps y >= 0 (``interval``
    None: over the whole motion)."""

    targets: list[Ident]
    interval: Interval | None
    options: list[ConstraintOption]


ConstraintDecl = Union[PlantDecl, PinDecl, ReachDecl, FloorDecl]

MotionItem = Union[DurationDecl, LoopDecl, InterpolateDecl, KeyDecl, RateDecl, ChannelsDecl, FramesDecl, FromDecl, PlantDecl, PinDecl, ReachDecl, FloorDecl]


class MotionDecl(Node):
    """``motion NAME of SKELETON { items }``.

    A motion the parser read may hold its simple keys compactly: its items are then
    kept with each run of consecutive simple keys as one
    :class:`~vhdsl.syntax.keys.KeyRun` (numpy columns, no node per key), and ``items``
    is built from them when it is first read — the KeyDecl nodes exactly as the token
    parse builds them, spans included. The stages that read many keys (the semantic
    check, the formatter) take the runs through :func:`motion_items` instead and never
    build those nodes. Once ``items`` is built, or assigned, it is the only truth."""

    name: Ident
    skeleton: Ident
    items: list[MotionItem]

    @classmethod
    def with_key_runs(cls, span: Span, name: Ident, skeleton: Ident, items: list) -> "MotionDecl":
        """A trusted node (no validation, as the parser's) whose ``items`` (nodes and
        KeyRuns, in order) are expanded on first use."""
        node = object.__new__(cls)
        _set(node, "__dict__", {"span": span, "name": name, "skeleton": skeleton})
        _set(node, "__pydantic_fields_set__", {"span", "name", "skeleton", "items"})
        _set(node, "__pydantic_extra__", None)
        _set(node, "__pydantic_private__", {_RUNS: items})
        return node

    def __getattr__(self, name: str):
        if name == "items":
            return _expand_items(self)
        return super().__getattr__(name)

    def __repr_args__(self):
        _ = self.items  # the fields as they are read
        return super().__repr_args__()

    def model_dump(self, **options):
        _ = self.items
        return super().model_dump(**options)

    def model_dump_json(self, **options):
        _ = self.items
        return super().model_dump_json(**options)


_RUNS = "key_runs"
_set = object.__setattr__


def motion_items(decl: MotionDecl) -> list:
    """``decl``'s items with each run of simple keys still a
    :class:`~vhdsl.syntax.keys.KeyRun` where the parser stored it so (the items
    themselves otherwise): for the stages that read the keys' columns. Do not change
    the list."""
    found = decl.__dict__.get("items")
    if found is not None:
        return found
    runs = (object.__getattribute__(decl, "__pydantic_private__") or {}).get(_RUNS)
    # None: another thread built ``items`` between the two reads (it sets them first).
    return runs if runs is not None else decl.__dict__["items"]


def node_dict(node: Node) -> dict:
    """``node.__dict__`` (its fields by name), for walkers that read it directly: a
    MotionDecl's stored key runs are built into its ``items`` first."""
    values = node.__dict__
    if type(node) is MotionDecl and "items" not in values:
        _expand_items(node)
    return values


_EXPANDING = threading.Lock()
"""Held while a MotionDecl's items are built: the language server reads one AST from
several threads (the analysis, the outline, a hover), and two threads building the
same motion's items at once would each delete its runs (a KeyError in the second)."""


def _expand_items(decl: MotionDecl) -> list:
    """Build ``decl.items`` from its stored runs (once, in whichever thread reads them
    first; the others wait and read the same list): each run's KeyDecls in place."""
    with _EXPANDING:
        found = decl.__dict__.get("items")
        if found is not None:
            return found  # built by another thread while this one waited
        private = object.__getattribute__(decl, "__pydantic_private__")
        if not private or _RUNS not in private:
            raise AttributeError(f"{type(decl).__name__!r} object has no attribute 'items'")
        from vhdsl.syntax.keys import KeyRun

        items: list = []
        for item in private[_RUNS]:
            if type(item) is KeyRun:
                items += item.keys()
            else:
                items.append(item)
        decl.__dict__["items"] = items  # before the runs go: see motion_items
        del private[_RUNS]
    return items


class Module(Node):
    """A whole file: ``path`` as given, and its top-level declarations in order."""

    path: str
    items: list[Union[UseDecl, SkeletonDecl, MotionDecl]]

# No model_rebuild() here: with defer_build, each class resolves its forward references
# (MotionExpr, Expr, ...) when it is first validated, from this module's namespace.
