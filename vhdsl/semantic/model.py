"""The checked model: what the semantic stage hands to the IR.

Everything here is resolved and normalised: names are unique and known, the joints
form one tree listed parents-first, every number is SI (metres, radians, seconds,
kilograms) and every vector is a numpy array. Later stages trust these invariants and
never re-check units. Each element keeps the span of the source it came from.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from vhdsl.source import Span

ROTATION_DOFS = ("rx", "ry", "rz")
TRANSLATION_DOFS = ("tx", "ty", "tz")
AXES = {"x": (1.0, 0.0, 0.0), "y": (0.0, 1.0, 0.0), "z": (0.0, 0.0, 1.0)}


#: How deep a joint tree may be (the root is depth 1): an invariant of the checked
#: model (deeper is VH117). The back ends write the tree as nested nodes and size
#: their stack for this depth.
MAX_JOINT_DEPTH = 1000


@dataclass
class Dof:
    """One DOF of a joint. ``name`` is rx..tz; ``kind`` "rotation" | "translation";
    ``axis`` a unit (3,) vector in the joint's frame (negated on mirrored copies);
    ``limits`` (lo, hi) in radians or metres, ±inf where none; ``limits_span`` the
    ``[lo, hi]`` written (None when unlimited)."""

    name: str
    kind: str
    axis: np.ndarray
    limits: tuple[float, float]
    span: Span
    limits_span: Span | None = None


@dataclass
class Site:
    """A named point on a segment: ``offset`` (3,) in the joint's frame, metres;
    ``original`` the name it had in an imported file (None when ``name`` is it)."""

    name: str
    segment: str
    offset: np.ndarray
    span: Span
    original: str | None = None


@dataclass
class Segment:
    """A rigid body moved by ``joint``. ``direction`` unit (3,) proximal->distal in the
    joint's frame; ``length`` m; ``mass`` kg or None; ``com`` fraction of the length
    from the proximal end or None; ``gyration`` fraction of the length or None, about
    ``gyration_about`` ("com" | "proximal" | "distal")."""

    name: str
    joint: str
    length: float
    direction: np.ndarray
    span: Span
    mass: float | None = None
    com: float | None = None
    gyration: float | None = None
    gyration_about: str = "com"
    sites: list[Site] = field(default_factory=list)
    spans: dict[str, Span] = field(default_factory=dict)  # property -> where it was written
    original: str | None = None  # the name in an imported file, when not ``name``

    @property
    def end(self) -> np.ndarray:
        """The distal end in the joint's frame (m)."""
        return self.length * self.direction


@dataclass
class Joint:
    """One joint. ``parent`` None for the root; ``offset`` (3,) rest translation from
    the parent joint in the parent's frame (m); ``rest_rotation`` (3, 3); ``dofs`` in the
    order they apply; ``placement`` how the offset was given ("root", "vector", "end",
    "dh"); ``mirror_of`` the joint this one mirrors (None if declared directly);
    ``original`` the name it had in an imported file (None when ``name`` is it)."""

    name: str
    parent: str | None
    offset: np.ndarray
    rest_rotation: np.ndarray
    dofs: list[Dof]
    segments: list[Segment]
    span: Span
    name_span: Span
    placement: str = "vector"
    mirror_of: str | None = None
    mirror_span: Span | None = None
    original: str | None = None

    def dof(self, name: str) -> Dof | None:
        return next((d for d in self.dofs if d.name == name), None)


@dataclass
class Skeleton:
    """A checked skeleton: ``joints`` parents first (the root is ``joints[0]``);
    ``params`` the parameter values used (SI) and ``param_kinds`` their dimensions
    (:class:`vhdsl.semantic.units.Dim`); ``table`` / ``profile`` as declared."""

    name: str
    joints: list[Joint]
    params: dict[str, float]
    span: Span
    name_span: Span
    param_kinds: dict = field(default_factory=dict)
    table: str | None = None
    profile: str | None = None
    table_span: Span | None = None
    profile_span: Span | None = None

    def joint(self, name: str) -> Joint | None:
        return self._by_name().get(name)

    def _by_name(self) -> dict[str, Joint]:
        cache = self.__dict__.get("_index")
        if cache is None or len(cache) != len(self.joints):
            cache = {j.name: j for j in self.joints}
            self.__dict__["_index"] = cache
        return cache

    @property
    def segments(self) -> list[Segment]:
        return [s for j in self.joints for s in j.segments]

    @property
    def sites(self) -> list[Site]:
        return [site for s in self.segments for site in s.sites]

    @property
    def dof_names(self) -> list[str]:
        return [f"{j.name}.{d.name}" for j in self.joints for d in j.dofs]


@dataclass
class Key:
    """A key: ``time`` in seconds; ``values`` maps "joint.dof" to an SI value;
    ``spans`` maps the same names to the assignment's span."""

    time: float
    values: dict[str, float]
    span: Span
    time_span: Span
    spans: dict[str, Span] = field(default_factory=dict)


@dataclass
class Composition:
    """A checked motion expression (``from EXPR``), every number SI.

    ``operation`` is "motion" (a reference: ``motion`` is the checked operand) or one
    of "sequence", "repeat", "blend", "layer", "mask", "speed", "reverse", "trim",
    "offset", "mirror"; ``operands`` the sub-expressions in order; ``options`` the
    operation's parameters: crossfade (s) and carry; count, stride ((3,) m) and carry;
    weights (per operand a number, or (times (K,), weights (K,)) keys); weight and
    relative ("first" | "rest"); joints (the mask's subtree roots, one per operand after
    the base); factor; start and end (s); shift (s). ``duration`` (s) and ``loop`` are
    what the composed motion will have."""

    operation: str
    span: Span
    operands: list["Composition"] = field(default_factory=list)
    motion: "Motion | None" = None
    options: dict = field(default_factory=dict)
    duration: float = 0.0
    loop: bool = False


@dataclass
class Constraint:
    """One checked constraint of a motion (SI units, times in seconds).

    ``kind`` "plant" | "pin" | "reach" | "floor"; ``target`` the site or joint it
    holds, ``target_kind`` "site" | "joint"; it holds over [``start``, ``end``] (equal
    for `at`). The goal point is ``point`` (3,) in the world, or ``anchor`` (a site or
    joint, ``anchor_kind``) plus the world offset ``point``; a plant's point is None
    (where the target is at ``start``). ``orientation`` (3, 3) the target frame's
    world rotation, or None. ``weight`` > 0. The DOFs that may move: ``moving`` "body"
    (every DOF above the target, the root's translation only if ``root_translation``)
    or "chains" (the joints of each (upper, lower) pair in ``chains``, plus the root's
    translation if ``root_translation``). ``span`` the statement, ``target_span`` the
    name."""

    kind: str
    target: str
    target_kind: str
    start: float
    end: float
    span: Span
    target_span: Span
    point: np.ndarray | None = None
    anchor: str | None = None
    anchor_kind: str | None = None
    orientation: np.ndarray | None = None
    weight: float = 1.0
    moving: str = "body"
    root_translation: bool = True
    chains: list = field(default_factory=list)
    moving_span: Span | None = None


@dataclass
class Motion:
    """A checked motion bound to ``skeleton``.

    Exactly one of the three forms is set: ``keys`` (sorted by time, inside
    [0, duration]), ``frames`` ((N, C) SI values, one column per ``channels`` entry,
    sampled at ``rate`` Hz), or ``composition`` (made of other motions, ``from``).
    ``duration`` is in seconds; ``loop`` True repeats the cycle; ``interpolation`` is
    "step" | "linear" | "slerp" | "bspline" ("composed" for a composition).

    Any motion may carry ``constraints`` (a keyed, dense or composed one: the form it
    has is the source the constraints edit), which the IR solves
    (:mod:`vhdsl.ir.displacement`) at ``solve_rate`` Hz (None: the default)."""

    name: str
    skeleton: Skeleton
    duration: float
    loop: bool
    interpolation: str
    span: Span
    name_span: Span
    keys: list[Key] | None = None
    rate: float | None = None
    channels: list[str] | None = None
    frames: np.ndarray | None = None
    frames_span: Span | None = None
    composition: Composition | None = None
    constraints: list[Constraint] = field(default_factory=list)
    solve_rate: float | None = None


@dataclass
class Program:
    """Everything one compile produced: skeletons and motions by name, in source order,
    for the main file and the modules it uses (``origin`` maps a name to its path)."""

    path: str
    skeletons: dict[str, Skeleton] = field(default_factory=dict)
    motions: dict[str, Motion] = field(default_factory=dict)
    local_skeletons: list[str] = field(default_factory=list)
    local_motions: list[str] = field(default_factory=list)
