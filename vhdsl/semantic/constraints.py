"""Constraint statements -> checked :class:`~vhdsl.semantic.model.Constraint`.

Checks: the target (and a relative point's anchor) is a site or a joint of the
motion's skeleton; times are seconds or cycle fractions, inside [0, duration], and an
interval does not end before it starts; points are lengths; an orientation's axis is
not zero and its angle is an angle; `weight` is a plain number > 0; `moving chain A to
B` names two joints with A an ancestor of (or equal to) B, the target is moved by the
chain, and some allowed DOF moves it; `weight` and `moving body` are given once. Everything is SI here; the
IR (:mod:`vhdsl.ir.displacement`) trusts it.
"""

from __future__ import annotations

import numpy as np

from vhdsl.diagnostics import Label, diagnostic
from vhdsl.diagnostics.suggest import did_you_mean
from vhdsl.semantic.repeated import given_twice
from vhdsl.semantic import units
from vhdsl.semantic.model import Constraint, Motion, Skeleton
from vhdsl.semantic.skeleton import rotation_matrix
from vhdsl.semantic.units import ANGLE, CYCLE, LENGTH, NONE, TIME, Scope
from vhdsl.semantic.motion import CONSTRAINT_NODES  # noqa: F401 - named here too, where they are built
from vhdsl.syntax import ast


class ConstraintBuilder:
    """Builds the constraints of one motion whose duration is known."""

    def __init__(self, motion: Motion, scope: Scope, report):
        self.motion = motion
        self.skeleton: Skeleton = motion.skeleton
        self.scope = scope
        self.report = report

    def _eval(self, fn, *args):
        return units.or_report(self.report, fn, *args, default=None)

    # ------------------------------------------------------------------ names
    def target(self, ident: ast.Ident) -> str | None:
        """"site" or "joint" for a name of the skeleton, None (reported) otherwise."""
        name = ident.value
        if any(site.name == name for site in self.skeleton.sites):
            return "site"
        if self.skeleton.joint(name) is not None:
            return "joint"
        choices = [s.name for s in self.skeleton.sites] + [j.name for j in self.skeleton.joints]
        self.report(
            diagnostic(
                "VH101",
                f"skeleton `{self.skeleton.name}` has no site or joint `{name}`",
                ident.span,
                help=did_you_mean(name, choices) or "a constraint holds a site (`site NAME at ...`) or a joint's origin",
            )
        )
        return None

    def joint_of(self, name: str, kind: str) -> str:
        if kind == "joint":
            return name
        site = next(s for s in self.skeleton.sites if s.name == name)
        return next(seg.joint for seg in self.skeleton.segments if site in seg.sites)

    # ------------------------------------------------------------------ times
    def time(self, node) -> float | None:
        value = self._eval(units.evaluate, node, self.scope)
        if value is None:
            return None
        if value.dim not in (TIME, CYCLE):
            if value.dim == NONE:
                self.report(
                    diagnostic(
                        "VH110",
                        "a constraint's time needs a unit: seconds or a fraction of the cycle",
                        node.span,
                        label="no unit",
                        help="write e.g. `1.5 s`, `40 %` or `0.4 cycle`",
                    )
                )
            else:
                self.report(diagnostic("VH111", f"a constraint's time must be a time or a fraction of the cycle, not {units.kind_name(value.dim)}", node.span))
            return None
        seconds = value.si * self.motion.duration if value.dim == CYCLE else value.si
        duration = self.motion.duration
        if seconds < -1e-12 or seconds > duration * (1 + 1e-12) + 1e-12:
            self.report(
                diagnostic(
                    "VH433",
                    f"this time, {seconds:g} s, lies outside the motion's duration [0 s, {duration:g} s]",
                    node.span,
                    help="a constraint holds inside the motion",
                )
            )
            return None
        return min(max(seconds, 0.0), duration)

    def interval(self, node: ast.Interval) -> tuple[float, float] | None:
        start, end = self.time(node.start), self.time(node.end)
        if start is None or end is None:
            return None
        if end < start:
            self.report(
                diagnostic(
                    "VH433",
                    f"this interval ends ({end:g} s) before it starts ({start:g} s)",
                    node.span,
                    help="write `from EARLIER to LATER`",
                )
            )
            return None
        return start, end

    # ------------------------------------------------------------------ one statement
    def build(self, decl) -> list[Constraint]:
        options = self.options(decl.options)
        if options is None:
            return []
        if isinstance(decl, ast.FloorDecl):
            if decl.interval is not None:
                when = self.interval(decl.interval)
            else:
                when = (0.0, self.motion.duration)
            out = []
            for ident in decl.targets:
                kind = self.target(ident)
                if kind is None or when is None:
                    continue
                c = Constraint("floor", ident.value, kind, when[0], when[1], decl.span, ident.span, **options)
                if self.movable(c):
                    out.append(c)
            return out
        kind = self.target(decl.target)
        if isinstance(decl, ast.PlantDecl):
            when = self.interval(decl.interval)
        elif isinstance(decl, ast.PinDecl):
            when = self.interval(decl.interval)
        else:
            when = self.interval(decl.when) if isinstance(decl.when, ast.Interval) else self.time(decl.when.time)
            if isinstance(when, float):
                when = (when, when)
        point = anchor = anchor_kind = orientation = None
        ok = kind is not None and when is not None
        if isinstance(decl, (ast.PinDecl, ast.ReachDecl)):
            if isinstance(decl.point, ast.Vector):
                value = self._eval(units.expect_vector, decl.point, self.scope, LENGTH, "the point")
                ok = ok and value is not None
                point = np.array(value, dtype=float) if value is not None else None
            else:
                anchor = decl.point.anchor.value
                anchor_kind = self.target(decl.point.anchor)
                ok = ok and anchor_kind is not None
                point = np.zeros(3)
                if decl.point.offset is not None:
                    value = self._eval(units.expect_vector, decl.point.offset, self.scope, LENGTH, "the offset")
                    ok = ok and value is not None
                    if value is not None:
                        point = np.array(value, dtype=float)
                if anchor is not None and anchor == decl.target.value:
                    self.report(
                        diagnostic(
                            "VH436",
                            f"`{anchor}` is asked to reach a point relative to itself",
                            decl.point.span,
                            help="give the point relative to another site or joint, or as a world point",
                        )
                    )
                    ok = False
        if isinstance(decl, ast.ReachDecl) and decl.orientation is not None:
            orientation = self.orientation(decl.orientation)
            ok = ok and orientation is not None
        if not ok:
            return []
        c = Constraint(
            decl.__class__.__name__.removesuffix("Decl").lower(),
            decl.target.value,
            kind,
            when[0],
            when[1],
            decl.span,
            decl.target.span,
            point=point,
            anchor=anchor,
            anchor_kind=anchor_kind,
            orientation=orientation,
            **options,
        )
        return [c] if self.movable(c) else []

    def orientation(self, node: ast.Orientation) -> np.ndarray | None:
        axis = self._eval(units.expect_vector, node.axis, self.scope, NONE, "the orientation's axis")
        angle = self._eval(units.expect, node.angle, self.scope, ANGLE, "the orientation's angle")
        if axis is None or angle is None:
            return None
        axis = np.array(axis, dtype=float)
        norm = np.linalg.norm(axis)
        if norm < 1e-12:
            self.report(diagnostic("VH112", "the orientation's axis must not be the zero vector", node.axis.span, help="give an axis, e.g. `(0, 1, 0)`"))
            return None
        return rotation_matrix(axis / norm, float(angle))

    def options(self, options) -> dict | None:
        """`weight` (once) and the `moving` options (they add up; `moving body` stands
        alone)."""
        out: dict = {}
        weight_node = None
        body = None
        chains: list[tuple[str, str]] = []
        root = False
        ok = True
        for option in options:
            if isinstance(option, ast.WeightOption):
                if weight_node is not None:
                    self.report(given_twice("weight", option.span, weight_node.span))
                    ok = False
                    continue
                weight_node = option
                weight = self._eval(units.expect, option.value, self.scope, NONE, "the weight")
                if weight is None:
                    ok = False
                elif not weight > 0:
                    self.report(diagnostic("VH112", "a constraint's weight must be positive", option.value.span, help="weights are plain numbers > 0; 1 is the default"))
                    ok = False
                else:
                    out["weight"] = float(weight)
                continue
            out["moving_span"] = option.span if "moving_span" not in out else out["moving_span"].to(option.span)
            if option.kind == "body":
                if body is not None:
                    self.report(given_twice("moving body", option.span, body.span))
                    ok = False
                body = option
                out["root_translation"] = option.root_translation
            elif option.kind == "root":
                root = True
            else:
                chain = self.chain(option)
                if chain is None:
                    ok = False
                else:
                    chains.append(chain)
        if body is not None and (chains or root):
            self.report(
                diagnostic(
                    "VH106",
                    "`moving body` already lets every DOF above the target move",
                    body.span,
                    help="use either `moving body` or chains (`moving chain A to B`, `moving root translation`)",
                )
            )
            ok = False
        if chains or root:
            out["moving"] = "chains"
            out["chains"] = chains
            out["root_translation"] = root
        return out if ok else None

    def chain(self, option: ast.MovingOption) -> tuple[str, str] | None:
        names = [j.name for j in self.skeleton.joints]
        for ident in (option.start, option.end):
            if self.skeleton.joint(ident.value) is None:
                self.report(
                    diagnostic(
                        "VH101",
                        f"skeleton `{self.skeleton.name}` has no joint `{ident.value}`",
                        ident.span,
                        help=did_you_mean(ident.value, names) or "a chain runs between two joints",
                    )
                )
                return None
        if option.start.value not in self.ancestors(option.end.value):
            self.report(
                diagnostic(
                    "VH434",
                    f"`{option.start.value}` is not above `{option.end.value}` in the joint tree, so they bound no chain",
                    option.span,
                    help="write `moving chain UPPER to LOWER`, e.g. `moving chain l_hip to l_talocrural`",
                )
            )
            return None
        return option.start.value, option.end.value

    def ancestors(self, joint: str) -> list[str]:
        """``joint`` and the joints above it, up to the root."""
        out = []
        current = self.skeleton.joint(joint)
        while current is not None:
            out.append(current.name)
            current = self.skeleton.joint(current.parent) if current.parent else None
        return out

    def movable(self, c: Constraint) -> bool:
        """Whether some allowed DOF moves the target (reported as VH434 when none)."""
        above = self.ancestors(self.joint_of(c.target, c.target_kind))
        root = self.skeleton.joints[0].name
        joints: set[str] = set()
        if c.moving == "chains":
            for upper, lower in c.chains:
                path = self.ancestors(lower)
                path = path[: path.index(upper) + 1]
                if lower not in above and not (c.anchor and lower in self.ancestors(self.joint_of(c.anchor, c.anchor_kind))):
                    self.report(
                        diagnostic(
                            "VH434",
                            f"the chain `{upper}` to `{lower}` does not move `{c.target}`",
                            c.moving_span,
                            labels=[Label(c.target_span, "the constrained target")],
                            help=f"a chain moves what hangs below its lower joint; `{c.target}` hangs below {', '.join(f'`{a}`' for a in above[:3])}",
                        )
                    )
                    return False
                joints.update(path)
        else:
            joints.update(above)
        count = 0
        for name in joints:
            for dof in self.skeleton.joint(name).dofs:
                if name == root and dof.kind == "translation" and not (c.root_translation and c.moving == "body"):
                    continue
                count += 1
        if c.root_translation:
            count += sum(1 for d in self.skeleton.joints[0].dofs if d.kind == "translation")
        if count == 0:
            self.report(
                diagnostic(
                    "VH434",
                    f"no DOF may move `{c.target}`: the joints that would move it declare none",
                    c.moving_span or c.target_span,
                    labels=[Label(c.span, "this constraint")] if c.moving_span else [],
                    help="give the chain DOFs, or let more of the body move (`moving body`)",
                )
            )
            return False
        return True


def build_constraints(motion: Motion, decls, scope: Scope, report) -> list[Constraint]:
    """The checked constraints of ``motion`` (whose duration is known)."""
    builder = ConstraintBuilder(motion, scope, report)
    out: list[Constraint] = []
    for decl in decls:
        out.extend(builder.build(decl))
    return out
