"""Skeleton declarations -> checked :class:`~vhdsl.semantic.model.Skeleton`.

Steps, in order: evaluate parameters (with caller overrides), build each joint's
DOFs, segments and placement in SI, resolve ``at end`` against the parent's segment,
check that the joints form one tree, expand ``mirror`` declarations, and list the
joints parents first (depth-first, siblings in declaration order).

Joints, segments and sites share one namespace per skeleton, because every one of
them becomes a DEF name in the emitted VRML/X3D.
"""

from __future__ import annotations

import math

import numpy as np

from vhdsl.diagnostics import Diagnostic, Label, diagnostic
from vhdsl.semantic import units
from vhdsl.semantic.model import AXES, MAX_JOINT_DEPTH, Dof, Joint, Segment, Site, Skeleton
from vhdsl.diagnostics.suggest import Suggester, did_you_mean, suggestion
from vhdsl.semantic.repeated import given_twice
from vhdsl.semantic.units import ANGLE, LENGTH, MASS, NONE, Scope, Value, quick_si
from vhdsl.source import Span
from vhdsl.syntax import ast

DOWN = np.array([0.0, -1.0, 0.0])
MIRROR = np.diag([-1.0, 1.0, 1.0])
IDENTITY = np.eye(3)
#: Each DOF axis letter's unit vector, copied for each DOF (the model's arrays are its own).
AXIS_ARRAYS = {letter: np.array(axis) for letter, axis in AXES.items()}


def rotation_matrix(axis, angle: float) -> np.ndarray:
    """Rodrigues: the rotation by ``angle`` (rad) about unit ``axis``."""
    x, y, z = axis
    c, s = math.cos(angle), math.sin(angle)
    t = 1.0 - c
    return np.array(
        [
            [t * x * x + c, t * x * y - s * z, t * x * z + s * y],
            [t * x * y + s * z, t * y * y + c, t * y * z - s * x],
            [t * x * z - s * y, t * y * z + s * x, t * z * z + c],
        ]
    )


def dh_transform(a: float, alpha: float, d: float, theta: float) -> tuple[np.ndarray, np.ndarray]:
    """The seed's Eq. 2, Rz(theta) Tz(d) Tx(a) Rx(alpha), as (rotation, offset)."""
    ct, st, ca, sa = math.cos(theta), math.sin(theta), math.cos(alpha), math.sin(alpha)
    rotation = np.array([[ct, -ca * st, sa * st], [st, ca * ct, -sa * ct], [0.0, sa, ca]])
    return rotation, np.array([a * ct, a * st, d])


def mirror_name(name: str) -> str | None:
    if name.startswith("l_"):
        return "r_" + name[2:]
    if name.startswith("r_"):
        return "l_" + name[2:]
    return None


class SkeletonBuilder:
    """Builds one skeleton; ``report`` receives every diagnostic."""

    def __init__(self, decl: ast.SkeletonDecl, overrides: dict[str, float] | None, report):
        self.decl = decl
        self.overrides = overrides or {}
        self.report = report
        self.scope = Scope({})
        self.names: dict[str, ast.Node] = {}  # joint/segment/site name -> its Ident
        #: units.quick_units of the scope, once the parameters are known (see _expect).
        self.quick: dict = {}

    # ------------------------------------------------------------------ helpers
    def _eval(self, fn, *args, default=None):
        return units.or_report(self.report, fn, *args, default=default)

    # A joint has about ten numbers: most are one number with a unit of the right kind,
    # which units.quick_si reads at once. Anything else, and every problem, goes the
    # general way (units.expect), with the property's name for its message: the
    # template ``what`` is formatted with ``names`` only then.
    def _expect(self, node, dim, what: str, *names, default=None):
        """``node``'s SI value of kind ``dim``; ``default`` after reporting why not."""
        si = quick_si(node, dim, self.quick)
        if si is not None:
            return si
        return self._general(node, dim, what, *names, default=default)

    def _general(self, node, dim, what: str, *names, default=None):
        """:meth:`_expect` the general way (when units.quick_si returned None)."""
        return self._eval(units.expect, node, self.scope, dim, what.format(*names), default=default)

    def _expect_vector(self, vector: ast.Vector, dim, what: str, *names):
        """``vector``'s three SI components of kind ``dim``; None after reporting why not."""
        value = units.quick_vector(vector, dim, self.quick)
        if value is not None:
            return value
        return self._eval(units.expect_vector, vector, self.scope, dim, what.format(*names))

    def _declare(self, ident: ast.Ident, kind: str) -> bool:
        first = self.names.get(ident.value)
        if first is not None:
            self.report(
                diagnostic(
                    "VH102",
                    f"`{ident.value}` is declared twice in skeleton `{self.decl.name.value}`",
                    ident.span,
                    label=f"second {kind} named `{ident.value}`",
                    labels=[Label(first.span, "first declared here")],
                    help="joints, segments and sites of one skeleton need distinct names (they become DEF names)",
                )
            )
            return False
        self.names[ident.value] = ident
        return True

    # ------------------------------------------------------------------ parameters
    def parameters(self) -> dict[str, float]:
        values: dict[str, float] = {}
        for param in self.decl.params:
            name = param.name.value
            if name in self.scope.params:
                self.report(
                    diagnostic("VH102", f"parameter `{name}` is declared twice", param.name.span, label="again here", help="remove one of them, or rename it")
                )
                continue
            value = self._eval(units.evaluate, param.default, self.scope)
            expected = {"height": LENGTH, "body_mass": MASS}.get(name)
            if value is None:
                # Reported already; a nominal value keeps what depends on it from
                # failing in turn (`0.5 H` with a height that was out of range).
                value = Value(1.75 if name == "height" else 70.0, expected) if expected else Value(0.0, NONE)
            where = param.default.span
            if name in self.overrides:
                value, where = self._override(name, value), None
                bound = units.out_of_range(value)
                if bound or not math.isfinite(value.si):
                    self.report(
                        diagnostic(
                            "VH112",
                            f"--param {name}: the value is out of range: vhc takes {bound or 'a finite number'}",
                            None,
                            help="give a value of a realistic size (the limits are in docs/language.md)",
                        )
                    )
                    value = Value(1.75 if name == "height" else 70.0 if name == "body_mass" else 0.0, value.dim)
            expected = {"height": LENGTH, "body_mass": MASS}.get(name)
            if expected is not None and value.dim != expected:
                unit = "m, e.g. 1.75 m" if expected == LENGTH else "kg, e.g. 70 kg"
                self.report(
                    diagnostic(
                        "VH111",
                        f"`{name}` must be {units.kind_name(expected)}, not {units.kind_name(value.dim)}",
                        where,
                        help=f"give `{name}` in {unit}",
                    )
                )
            elif expected is not None and value.si <= 0:
                prefix = f"parameter `{name}`: " if where is None else ""
                self.report(diagnostic("VH112", f"{prefix}`{name}` must be positive", where, help="a body height or mass is a positive quantity"))
                # A nominal value keeps every length from failing in turn.
                value = Value(1.75 if name == "height" else 70.0, expected)
            self.scope.params[name] = value
            values[name] = value.si
        self.quick = units.quick_units(self.scope)
        return values

    def _override(self, name: str, default: Value) -> Value:
        """The caller's value for parameter ``name``: a float is SI in the default's
        kind (the Python API); a Value (the CLI's ``--param``) must match the kind."""
        given = self.overrides[name]
        if not isinstance(given, Value):
            return Value(float(given), default.dim)
        if given.dim != default.dim and not (given.dim == NONE and default.dim == NONE):
            self.report(
                diagnostic(
                    "VH111",
                    f"parameter `{name}` is {units.kind_name(default.dim)}, but the value given for it is {units.kind_name(given.dim)}",
                    None,
                    help=f"give it in {units.EXAMPLE_UNIT.get(default.dim, 'the same unit kind')}, e.g. --param {name}=1.8m or params={{\"{name}\": \"1.8 m\"}}"
                    if default.dim == LENGTH
                    else "give the value with a unit of the parameter's kind",
                )
            )
            return default
        return given

    # ------------------------------------------------------------------ joints
    def dofs(self, decls: list[ast.DofDecl], joint_name: str) -> list[Dof]:
        out: list[Dof] = []
        seen: dict[str, ast.DofSpec] = {}
        for decl in decls:
            for spec in decl.dofs:
                if spec.axis in seen:
                    self.report(
                        diagnostic(
                            "VH107",
                            f"joint `{joint_name}` declares `{spec.axis}` twice",
                            spec.span,
                            labels=[Label(seen[spec.axis].span, "first declared here")],
                            help="a joint has at most one DOF per axis and kind; remove one",
                        )
                    )
                    continue
                seen[spec.axis] = spec
                if spec.axis[0] == "r":
                    kind, dim = "rotation", ANGLE
                else:
                    kind, dim = "translation", LENGTH
                lo, hi = -math.inf, math.inf
                limits = spec.limits
                if limits is not None:
                    # _expect spelt out: the general way only when quick_si cannot say
                    lo = quick_si(limits.lo, dim, self.quick)
                    if lo is None:
                        lo = self._general(limits.lo, dim, "a limit of {}.{}", joint_name, spec.axis, default=-math.inf)
                    hi = quick_si(limits.hi, dim, self.quick)
                    if hi is None:
                        hi = self._general(limits.hi, dim, "a limit of {}.{}", joint_name, spec.axis, default=math.inf)
                    if lo > hi:
                        self.report(
                            diagnostic(
                                "VH112",
                                f"the lower limit of {joint_name}.{spec.axis} is above its upper limit",
                                spec.limits.span,
                                label="lower > upper",
                                help="write limits as [lower, upper]",
                            )
                        )
                        lo, hi = hi, lo
                out.append(
                    Dof(
                        spec.axis,
                        kind,
                        AXIS_ARRAYS[spec.axis[1]].copy(),
                        (lo, hi),
                        spec.span,
                        limits.span if limits is not None else None,
                    )
                )
        return out

    def _positive(self, node, dim, what: str, name: str) -> float | None:
        """``node``'s value in SI when it is of kind ``dim`` and positive; else None,
        after reporting why (``what.format(name)`` names the quantity in both messages)."""
        value = quick_si(node, dim, self.quick)
        if value is not None and value > 0:
            return value
        if value is None:
            value = self._general(node, dim, what, name)
        if value is not None and value <= 0:
            self.report(diagnostic("VH112", f"{what.format(name)} must be positive", node.span, help="lengths and masses of a body are positive quantities"))
            return None
        return value

    def unit_vector(self, vector: ast.Vector, what: str, name: str) -> np.ndarray | None:
        """``vector`` scaled to length 1; None after reporting why not
        (``what.format(name)`` names it in messages)."""
        v = self._expect_vector(vector, NONE, what, name)
        if v is None:
            return None
        v = np.array(v)
        norm = float(np.linalg.norm(v))
        if norm < 1e-12:
            self.report(diagnostic("VH112", f"{what.format(name)} must not be the zero vector", vector.span, help="give a direction, e.g. `(0, -1, 0)`"))
            return None
        return v / norm

    def segment(self, decl: ast.SegmentDecl, joint_name: str) -> Segment | None:
        if not self._declare(decl.name, "segment"):
            return None
        name = decl.name.value
        seen: dict[type, ast.Node] = {}
        spans: dict[str, Span] = {}
        sites: list[ast.SiteDecl] = []
        # The properties, gathered first: the Segment is made once they are known.
        length, direction, mass, com, gyration, about, original = 0.0, None, None, None, None, "com", None
        for item in decl.items:
            # Every AST class derives from Node directly: the type is the kind of item.
            kind = type(item)
            if kind is ast.SiteDecl:
                sites.append(item)
                continue
            first = seen.get(kind)
            if first is not None:
                self._duplicate_property(item, first)
                continue
            seen[kind] = item
            spans[_PROPERTY_NAMES.get(kind) or _property_name(kind)] = item.span
            if kind is ast.LengthDecl:
                value = self._positive(item.value, LENGTH, "the length of `{}`", name)
                if value is not None:
                    length = value
            elif kind is ast.MassDecl:
                mass = self._positive(item.value, MASS, "the mass of `{}`", name)
            elif kind is ast.OriginalDecl:
                original = item.name
            elif kind is ast.DirectionDecl:
                direction = self.unit_vector(item.value, "the direction of `{}`", name)
            elif kind is ast.ComDecl:
                value = self._expect(item.value, NONE, "the centre of mass of `{}`", name)
                if value is not None:
                    if not 0.0 <= value <= 1.0:
                        self.report(
                            diagnostic(
                                "VH112",
                                f"the centre of mass of `{name}` must be a fraction of its length between 0 and 1",
                                item.value.span,
                                help="`com 0.455` puts it 45.5% of the way from the proximal end",
                            )
                        )
                    else:
                        com = value
            elif kind is ast.GyrationDecl:
                value = self._expect(item.value, NONE, "the radius of gyration of `{}`", name)
                if value is not None:
                    if value <= 0:
                        self.report(diagnostic("VH112", "a radius of gyration must be positive", item.value.span, help="give it as a positive fraction of the length, e.g. `gyration 0.54 about proximal`"))
                    else:
                        gyration, about = value, item.about
        segment = Segment(
            name, joint_name, length, DOWN.copy() if direction is None else direction, decl.span, mass, com, gyration, about, [], spans, original
        )
        missing_length = ast.LengthDecl not in seen
        if missing_length:
            self.report(
                diagnostic(
                    "VH112",
                    f"segment `{name}` has no length",
                    decl.name.span,
                    help="add e.g. `length 0.211 H`",
                )
            )
        for site in sites:
            if not self._declare(site.name, "site"):
                continue
            if type(site.target) is ast.EndRef:
                if site.target.segment is not None and site.target.segment.value != name:
                    self.report(
                        diagnostic(
                            "VH101",
                            f"site `{site.name.value}` belongs to `{name}`; `end` here cannot name another segment",
                            site.target.segment.span,
                            help="write `at end`",
                        )
                    )
                offset = segment.end if not missing_length else np.zeros(3)  # float arrays of their own
            else:
                offset = self._expect_vector(site.target, LENGTH, "the position of site `{}`", site.name.value)
                offset = np.asarray(offset, dtype=float) if offset is not None else np.zeros(3)
            segment.sites.append(Site(site.name.value, name, offset, site.span, site.original.name if site.original is not None else None))
        return segment

    def _duplicate_property(self, item: ast.Node, first: ast.Node) -> None:
        keyword = item.name if isinstance(item, ast.DhParam) else type(item).__name__.removesuffix("Decl").lower()
        self.report(given_twice(keyword, item.span, first.span))

    def joint(self, decl: ast.JointDecl) -> tuple[Joint, ast.Node | None]:
        """A joint with everything but an `at end` offset resolved; returns the
        pending placement node (AtDecl with EndRef, or None for the default)."""
        name = decl.name.value
        placement: ast.Node | None = None
        orient: ast.OrientDecl | None = None
        dof_decls: list[ast.DofDecl] = []
        segments: list[Segment] = []
        original: ast.OriginalDecl | None = None
        for item in decl.items:
            kind = type(item)  # every AST class derives from Node directly
            if kind is ast.DofDecl:
                dof_decls.append(item)
            elif kind is ast.AtDecl or kind is ast.DhDecl:
                if placement is not None:
                    self._duplicate_property(item, placement)
                    continue
                placement = item
            elif kind is ast.SegmentDecl:
                segment = self.segment(item, name)
                if segment is not None:
                    segments.append(segment)
            elif kind is ast.OrientDecl:
                if orient is not None:
                    self._duplicate_property(item, orient)
                    continue
                orient = item
            elif kind is ast.OriginalDecl:
                if original is not None:
                    self._duplicate_property(item, original)
                    continue
                original = item
        dofs = self.dofs(dof_decls, name)
        offset = rotation = None  # zeros and the identity unless given
        kind = "root" if decl.parent is None else "end"
        pending = None
        if type(placement) is ast.AtDecl and type(placement.target) is ast.Vector:
            value = self._expect_vector(placement.target, LENGTH, "the offset of `{}`", name)
            if value is not None:
                offset = np.array(value)
            kind = "vector"
        elif isinstance(placement, ast.DhDecl):
            params = {"a": 0.0, "alpha": 0.0, "d": 0.0, "theta": 0.0}
            seen: dict[str, ast.DhParam] = {}
            for p in placement.params:
                if p.name in seen:
                    self._duplicate_property(p, seen[p.name])
                    continue
                seen[p.name] = p
                dim = ANGLE if p.name in ("alpha", "theta") else LENGTH
                params[p.name] = self._expect(p.value, dim, "the DH parameter `{}`", p.name, default=0.0)
            rotation, offset = dh_transform(params["a"], params["alpha"], params["d"], params["theta"])
            kind = "dh"
            if orient is not None:
                self.report(
                    diagnostic(
                        "VH106",
                        "a joint placed with `dh` takes its rest orientation from the DH parameters",
                        orient.span,
                        labels=[Label(placement.span, "placed here")],
                        help="remove `orient`, or place the joint with `at` instead",
                    )
                )
                orient = None
        elif decl.parent is not None:
            pending = placement  # `at end [of S]`, or None: the default
        elif isinstance(placement, ast.AtDecl):
            self.report(
                diagnostic(
                    "VH108",
                    "the root joint has no parent segment to be at the end of",
                    placement.span,
                    help="place the root with a vector, e.g. `at (0, 0.9, 0) m`",
                )
            )
        if orient is not None:
            axis = self.unit_vector(orient.axis, "the orientation axis of `{}`", name)
            angle = self._expect(orient.angle, ANGLE, "the orientation angle of `{}`", name)
            if axis is not None and angle is not None:
                rotation = rotation_matrix(axis, angle)
        joint = Joint(
            name,
            decl.parent.value if decl.parent is not None else None,
            np.zeros(3) if offset is None else offset,
            IDENTITY.copy() if rotation is None else rotation,
            dofs,
            segments,
            decl.span,
            decl.name.span,
            placement=kind,
            original=original.name if original is not None else None,
        )
        return joint, pending

    def resolve_end(self, joint: Joint, decl: ast.JointDecl, pending, joints: dict[str, Joint]) -> None:
        parent = joints.get(joint.parent or "")
        if parent is None:
            return  # unknown parent, reported by the tree check
        where = pending.span if pending is not None else decl.name.span
        if joint.mirror_span is not None:
            where = joint.mirror_span
        wanted = pending.target.segment if pending is not None else None
        if wanted is not None:
            # A mirrored joint names the mirrored copy of the segment.
            wanted_name = wanted.value if joint.mirror_of is None else (mirror_name(wanted.value) or wanted.value)
            segment = next((s for s in parent.segments if s.name == wanted_name), None)
            if segment is None:
                self.report(
                    diagnostic(
                        "VH101",
                        f"`{parent.name}` has no segment `{wanted.value}`",
                        wanted.span,
                        help=did_you_mean(wanted.value, [s.name for s in parent.segments])
                        or f"`at end of S` names a segment of the parent joint `{parent.name}`",
                    )
                )
                return
        elif len(parent.segments) == 1:
            segment = parent.segments[0]
        else:
            many = len(parent.segments) > 1
            self.report(
                diagnostic(
                    "VH108",
                    f"`{joint.name}` has no rest offset: its parent `{parent.name}` "
                    + ("has several segments" if many else "has no segment to be at the end of"),
                    where,
                    help=(
                        f"write `at end of {parent.segments[0].name}`"
                        if many
                        else "give the offset, e.g. `at (0, -0.4, 0) m`, or add a segment to the parent"
                    ),
                )
            )
            return
        joint.offset = segment.end.copy()
        joint.placement = "end"

    # ------------------------------------------------------------------ tree
    def tree(self, joints: dict[str, Joint], decls: dict[str, ast.JointDecl]) -> list[Joint] | None:
        roots = [j for j in joints.values() if j.parent is None]
        ok = True
        suggester = None
        for joint in joints.values():
            if joint.parent is not None and joint.parent not in joints:
                suggester = suggester or Suggester(joints)
                self.report(
                    diagnostic(
                        "VH101",
                        f"unknown parent joint `{joint.parent}`",
                        self._parent_span(joint, decls),
                        help=suggestion(joint.parent, suggester, "the parent must be a joint of the same skeleton"),
                    )
                )
                ok = False
        if not roots:
            if joints:
                self.report(
                    diagnostic(
                        "VH103",
                        f"skeleton `{self.decl.name.value}` has no root joint",
                        self.decl.name.span,
                        help="mark one joint as the root: `joint pelvis root { ... }`",
                    )
                )
            else:
                self.report(
                    diagnostic(
                        "VH103",
                        f"skeleton `{self.decl.name.value}` has no joints",
                        self.decl.name.span,
                        help="declare a root joint: `joint pelvis root { dof tx, ty, tz, rx, ry, rz }`",
                    )
                )
            ok = False
        elif len(roots) > 1:
            self.report(
                diagnostic(
                    "VH104",
                    f"skeleton `{self.decl.name.value}` has {len(roots)} root joints",
                    decls[roots[1].name].name.span,
                    label="second root",
                    labels=[Label(decls[roots[0].name].name.span, "first root")],
                    help=f"a skeleton is one tree: give `{roots[1].name}` a parent with `of`",
                )
            )
            ok = False
        children: dict[str, list[str]] = {}
        for joint in joints.values():
            if joint.parent in joints:
                children.setdefault(joint.parent, []).append(joint.name)
        ordered: list[Joint] = []
        if roots:
            stack = [roots[0].name]
            while stack:
                name = stack.pop()
                ordered.append(joints[name])
                stack.extend(reversed(children.get(name, [])))
        reached = {j.name for j in ordered} | {r.name for r in roots[1:]}
        unreached = [j for j in joints.values() if j.name not in reached and j.parent in joints]
        # Joints with known parents that the root cannot reach: their parents form a
        # cycle (or lead to one). Report one cycle, naming its members.
        cycle = _find_cycle(joints, [j.name for j in unreached]) if unreached else []
        if cycle:
            self.report(
                diagnostic(
                    "VH105",
                    "these joints' parents form a cycle: " + " → ".join(cycle + [cycle[0]]),
                    self._parent_span(joints[cycle[0]], decls),
                    labels=[Label(self._parent_span(joints[n], decls), f"`{n}` is a child of `{joints[n].parent}`") for n in cycle[1:]],
                    help="every joint must lead to the root through its parents",
                )
            )
            ok = False
        return ordered if ok else None

    @staticmethod
    def _parent_span(joint: Joint, decls: dict[str, ast.JointDecl]) -> Span:
        """Where ``joint``'s parent is named: its `of PARENT`, or the `mirror` that made it."""
        decl = decls.get(joint.name)
        if decl is not None and decl.parent is not None:
            return decl.parent.span
        return joint.mirror_span or joint.name_span

    def _suggester(self, joints: dict[str, Joint]) -> Suggester:
        """One did-you-mean index of the joints so far, rebuilt only when a joint was
        added since (many `mirror`s of unknown joints ask about the same pool)."""
        cached = self.__dict__.get("_joint_suggester")
        if cached is None or cached[0] is not joints or cached[1] != len(joints):
            cached = (joints, len(joints), Suggester(joints))
            self.__dict__["_joint_suggester"] = cached
        return cached[2]

    # ------------------------------------------------------------------ mirroring
    def mirror(self, decl: ast.MirrorDecl, joints: dict[str, Joint]) -> None:
        root = joints.get(decl.joint.value)
        if root is None:
            self.report(
                diagnostic(
                    "VH101",
                    f"cannot mirror unknown joint `{decl.joint.value}`",
                    decl.joint.span,
                    help=suggestion(
                        decl.joint.value,
                        self._suggester(joints),
                        "`mirror` copies a joint declared above it in this skeleton, with its subtree; name one with an l_ or r_ prefix",
                    ),
                )
            )
            return
        if root.parent is None:
            self.report(
                diagnostic(
                    "VH109",
                    f"cannot mirror the root joint `{root.name}`",
                    decl.joint.span,
                    help="mirror a limb, e.g. `mirror l_hip`; a skeleton has one root",
                )
            )
            return
        children: dict[str, list[Joint]] = {}
        for joint in joints.values():
            if joint.parent:
                children.setdefault(joint.parent, []).append(joint)
        subtree: list[Joint] = []
        stack, visited = [root], set()
        while stack:
            joint = stack.pop()
            if joint.name in visited:  # a cycle, reported by the tree check
                continue
            visited.add(joint.name)
            subtree.append(joint)
            stack.extend(reversed(children.get(joint.name, [])))
        renames: dict[str, str] = {}
        names = [j.name for j in subtree] + [s.name for j in subtree for s in j.segments] + [
            site.name for j in subtree for s in j.segments for site in s.sites
        ]
        for name in names:
            mirrored = mirror_name(name)
            if mirrored is None:
                self.report(
                    diagnostic(
                        "VH109",
                        f"`{name}` cannot be mirrored: its name has no `l_` or `r_` prefix",
                        decl.joint.span,
                        help="mirroring renames l_ to r_ and back; rename it, e.g. `l_" + name + "`",
                    )
                )
                return
            if mirrored in self.names:
                self.report(
                    diagnostic(
                        "VH102",
                        f"mirroring `{decl.joint.value}` would declare `{mirrored}` a second time",
                        decl.span,
                        labels=[Label(self.names[mirrored].span, "already declared here")],
                        help=f"remove the hand-written `{mirrored}` or the `mirror`",
                    )
                )
                return
            renames[name] = mirrored
        parent = root.parent
        if parent is not None and mirror_name(parent) in joints:
            parent = mirror_name(parent)
        for joint in subtree:
            copy = Joint(
                renames[joint.name],
                parent if joint is root else renames[joint.parent],
                MIRROR @ joint.offset,
                MIRROR @ joint.rest_rotation @ MIRROR,
                [
                    Dof(
                        d.name,
                        d.kind,
                        # A reflection maps Rot(a, q) to Rot(-S a, q) and Trans(a q) to
                        # Trans(S a q): the same value gives the mirror-image pose.
                        (-(MIRROR @ d.axis) if d.kind == "rotation" else MIRROR @ d.axis) + 0.0,
                        d.limits,
                        d.span,
                        d.limits_span,
                    )
                    for d in joint.dofs
                ],
                [
                    Segment(
                        renames[s.name],
                        renames[joint.name],
                        s.length,
                        MIRROR @ s.direction,
                        s.span,
                        s.mass,
                        s.com,
                        s.gyration,
                        s.gyration_about,
                        [Site(renames[site.name], renames[s.name], MIRROR @ site.offset, site.span) for site in s.sites],
                        dict(s.spans),
                    )
                    for s in joint.segments
                ],
                joint.span,
                joint.name_span,
                placement=joint.placement,
                mirror_of=joint.name,
                mirror_span=decl.span,
            )
            joints[copy.name] = copy
            if joint.name in self.pending:
                self.pending[copy.name] = self.pending[joint.name]
        for old, new in renames.items():
            self.names[new] = decl.joint

    # ------------------------------------------------------------------ driver
    def build(self) -> Skeleton | None:
        params = self.parameters()
        joints: dict[str, Joint] = {}
        decls: dict[str, ast.JointDecl] = {}
        # Joints whose offset is the end of their parent's segment, resolved once the
        # tree is known: name -> (declaration, `at end` node or None for the default).
        self.pending: dict[str, tuple[ast.JointDecl, ast.Node | None]] = {}
        table = profile = None
        table_span = profile_span = None
        mirrors: list[ast.MirrorDecl] = []
        for item in self.decl.items:
            if isinstance(item, ast.JointDecl):
                if not self._declare(item.name, "joint"):
                    continue
                joint, placement = self.joint(item)
                joints[joint.name] = joint
                decls[joint.name] = item
                if joint.parent is not None and joint.placement == "end":
                    self.pending[joint.name] = (item, placement)
            elif isinstance(item, ast.MirrorDecl):
                mirrors.append(item)
            elif isinstance(item, ast.TableDecl):
                if table is not None:
                    self._duplicate_property(item, self._table_decl)
                    continue
                table, table_span, self._table_decl = item.name.value, item.name.span, item
            elif isinstance(item, ast.ProfileDecl):
                if profile is not None:
                    self._duplicate_property(item, self._profile_decl)
                    continue
                profile, profile_span, self._profile_decl = item.name.value, item.name.span, item
        # A hand-written joint may not hang below a mirrored copy (docs/language.md,
        # "Mirroring"): the copy is made from the limb as declared, so a joint under it
        # would have no counterpart on the declared side and `mirror` would no longer
        # describe the limb. Mirroring runs first so the copies are in the tree check.
        for mirror in mirrors:
            self.mirror(mirror, joints)
        under_mirror = False
        for joint in joints.values():
            parent = joints.get(joint.parent) if joint.parent else None
            if joint.mirror_of is None and parent is not None and parent.mirror_of is not None:
                self.report(
                    diagnostic(
                        "VH101",
                        f"`{joint.name}` names `{parent.name}` as its parent, but `{parent.name}` is made by `mirror`",
                        self._parent_span(joint, decls),
                        labels=[Label(parent.mirror_span, "mirrored here")] if parent.mirror_span else [],
                        help=f"declare the joint under `{parent.mirror_of}` instead, and `mirror` copies it too",
                    )
                )
                under_mirror = True
        if under_mirror:
            return None
        ordered = self.tree(joints, decls)
        if ordered is None:
            return None
        depth: dict[str, int] = {}
        for joint in ordered:  # parents first
            depth[joint.name] = depth[joint.parent] + 1 if joint.parent else 1
            if depth[joint.name] > MAX_JOINT_DEPTH:
                self.report(
                    diagnostic(
                        "VH117",
                        f"joint `{joint.name}` is {depth[joint.name]} joints below the root, more than {MAX_JOINT_DEPTH}",
                        joint.name_span,
                        help=f"a joint tree may be at most {MAX_JOINT_DEPTH} joints deep; the back ends write it as nested nodes",
                    )
                )
                return None
        for name, (decl, placement) in self.pending.items():
            self.resolve_end(joints[name], decl, placement, joints)
        return Skeleton(
            self.decl.name.value,
            ordered,
            params,
            self.decl.span,
            self.decl.name.span,
            {name: value.dim for name, value in self.scope.params.items()},
            table,
            profile,
            table_span,
            profile_span,
        )


_PROPERTY_NAMES: dict[type, str] = {}


def _property_name(kind: type) -> str:
    """A segment property's keyword from its AST class (LengthDecl -> "length")."""
    name = _PROPERTY_NAMES.get(kind)
    if name is None:
        name = _PROPERTY_NAMES[kind] = kind.__name__.removesuffix("Decl").lower()
    return name


def _find_cycle(joints: dict[str, Joint], candidates: list[str]) -> list[str]:
    """A cycle among the parents of ``candidates``, as a list of joint names ([] if the
    chains end at an unknown parent instead, which is reported on its own)."""
    for start in candidates:
        seen: list[str] = []
        name = start
        while name in joints and name not in seen:
            seen.append(name)
            name = joints[name].parent
        if name in seen:
            return seen[seen.index(name) :]
    return []


def build_skeleton(decl: ast.SkeletonDecl, overrides: dict[str, float] | None, report) -> Skeleton | None:
    """Check one skeleton declaration; None when its joints do not form a tree."""
    return SkeletonBuilder(decl, overrides, report).build()
