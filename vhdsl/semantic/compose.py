"""Motions made of other motions (``from EXPR``) -> checked
:class:`~vhdsl.semantic.model.Composition`.

Checks: every motion named exists (in this module or a used one) and drives the
skeleton the composed motion is declared ``of``; no motion is made of itself; a
composed motion has no keys, frames or timing settings of its own (they follow from
the expression); every time, count, factor and weight has the right kind and range
(a crossfade fits both clips, a trim lies inside its motion, a speed is positive,
blend weights are not negative and never all zero); the root can be carried over
where a sequence or repeat carries it; every DOF has a mirror image where a motion
is mirrored. Durations and looping follow the rules of docs/language.md (and of
``vhdsl/ir/compose.py``, which evaluates the same expression).
"""

from __future__ import annotations

import math

import numpy as np

from vhdsl.diagnostics import Label, diagnostic
from vhdsl.diagnostics.suggest import did_you_mean
from vhdsl.semantic.repeated import given_twice
from vhdsl.semantic import units
from vhdsl.semantic.model import Composition, Motion, Skeleton
from vhdsl.semantic.constraints import build_constraints
from vhdsl.semantic.motion import CONSTRAINT_NODES, from_decl
from vhdsl.semantic.units import CYCLE, FREQUENCY, LENGTH, NONE, TIME, Scope
from vhdsl.source import SourceFile
from vhdsl.syntax import ast

UP = np.array([0.0, 1.0, 0.0])


def references(node) -> list[ast.MotionRef]:
    """Every motion name in an expression, in source order."""
    if isinstance(node, ast.MotionRef):
        return [node]
    out: list[ast.MotionRef] = []
    for name in type(node).model_fields:
        value = getattr(node, name)
        for child in value if isinstance(value, list) else [value]:
            if isinstance(child, ast.Node) and not isinstance(child, (ast.Quantity, ast.NameRef, ast.BinOp, ast.Neg, ast.Vector, ast.Ident)):
                out.extend(references(child))
    return out


def build_composed(decls: list[ast.MotionDecl], skeletons: dict[str, Skeleton], motions: dict[str, Motion], source: SourceFile, report) -> dict[str, Motion]:
    """Check the composed motions of one module, each after the motions it is made of
    (``motions``: the ones already checked that this module can see). Returns the new
    motions by name."""
    pending = {d.name.value: d for d in decls}
    built: dict[str, Motion] = {}
    state: dict[str, str] = {}  # name -> "busy" | "done"

    def visit(name: str, via: ast.MotionRef | None) -> None:
        if state.get(name) == "done":
            return
        if state.get(name) == "busy":
            report(
                diagnostic(
                    "VH451",
                    f"motion `{name}` is made of itself",
                    via.span if via else pending[name].name.span,
                    label="used here",
                    labels=[Label(pending[name].name.span, f"`{name}` declared here")],
                    help="a composed motion can use only motions that do not use it in turn",
                )
            )
            return
        state[name] = "busy"
        decl = pending[name]
        for ref in references(from_decl(decl).source):
            if ref.name.value in pending:
                visit(ref.name.value, ref)
        if state.get(name) == "busy":
            visible = {**motions, **built}
            motion = CompositionBuilder(decl, skeletons, visible, source, report, set(pending)).build()
            if motion is not None:
                built[name] = motion
        state[name] = "done"

    for name in pending:
        visit(name, None)
    return built


class CompositionBuilder:
    """Checks one composed motion declaration (see the module docstring)."""

    def __init__(self, decl: ast.MotionDecl, skeletons: dict[str, Skeleton], motions: dict[str, Motion], source: SourceFile, report, composed=frozenset()):
        self.decl = decl
        self.composed = composed  # this module's composed motions: a missing one failed (reported)
        self.skeletons = skeletons
        self.motions = motions
        self.source = source
        self.report = report
        self.failed = False

    def error(self, code: str, message: str, span, **kw) -> None:
        self.failed = True
        self.report(diagnostic(code, message, span, **kw))

    def _eval(self, fn, *args):
        value = units.or_report(self._report_eval, fn, *args, default=None)
        return value

    def _report_eval(self, d) -> None:
        self.failed = True
        self.report(d)

    def build(self) -> Motion | None:
        decl = self.decl
        skeleton = self.skeletons.get(decl.skeleton.value)
        if skeleton is None:
            self.error(
                "VH101",
                f"unknown skeleton `{decl.skeleton.value}`",
                decl.skeleton.span,
                help=did_you_mean(decl.skeleton.value, self.skeletons) or "declare it, or `use` the module that does (e.g. `use humanoid`)",
            )
            return None
        self.skeleton = skeleton
        self.scope = Scope({name: units.Value(value, skeleton.param_kinds[name]) for name, value in skeleton.params.items()})
        froms = [item for item in decl.items if isinstance(item, ast.FromDecl)]
        for extra in froms[1:]:
            self.failed = True
            self.report(given_twice("from", extra.span, froms[0].span))
        constraints = [item for item in decl.items if isinstance(item, CONSTRAINT_NODES)]
        for item in decl.items:
            if isinstance(item, ast.RateDecl) and constraints:
                continue  # the rate the constraints are solved at
            if isinstance(item, (ast.KeyDecl, ast.DurationDecl, ast.LoopDecl, ast.InterpolateDecl, ast.RateDecl, ast.ChannelsDecl, ast.FramesDecl)):
                self.error(
                    "VH453",
                    "a motion made with `from` has no keys, frames or timing settings of its own",
                    item.span,
                    labels=[Label(froms[0].span, "made of other motions here")],
                    help="its duration, looping and interpolation follow from the expression; change those with `speed`, `trim`, `repeat` ..., or move the keys into a motion of their own",
                )
        composition = self.expression(froms[0].source)
        if composition is None or self.failed:
            return None
        motion = Motion(decl.name.value, skeleton, composition.duration, composition.loop, "composed", decl.span, decl.name.span)
        motion.composition = composition
        if constraints:
            # The composed motion is the source the constraints edit (a derived motion).
            motion.constraints = build_constraints(motion, constraints, self.scope, self.report)
            rate = next((item for item in decl.items if isinstance(item, ast.RateDecl)), None)
            if rate is not None:
                motion.solve_rate = self._eval(units.expect, rate.value, self.scope, FREQUENCY, "the solving rate")
                if motion.solve_rate is not None and not motion.solve_rate > 0:
                    self.error("VH112", "the rate must be positive", rate.value.span, help="constraints are solved at a positive rate, e.g. `rate 120 Hz`")
                if self.failed:
                    return None
        return motion

    # ------------------------------------------------------------------ expressions
    def expression(self, node) -> Composition | None:
        method = getattr(self, "_" + type(node).__name__)
        return method(node)

    def _MotionRef(self, node: ast.MotionRef) -> Composition | None:
        name = node.name.value
        motion = self.motions.get(name)
        if motion is None:
            if name in self.composed:
                self.failed = True
                return None  # its own errors (or the cycle) are reported already
            self.error(
                "VH450",
                f"no motion named `{name}`",
                node.span,
                help=did_you_mean(name, self.motions) or "declare it in this module, or `use` the module that does",
            )
            return None
        if motion.skeleton.name != self.skeleton.name:
            self.error(
                "VH452",
                f"motion `{name}` drives skeleton `{motion.skeleton.name}`, not `{self.skeleton.name}`",
                node.span,
                labels=[Label(self.decl.skeleton.span, f"`{self.decl.name.value}` is a motion of `{self.skeleton.name}`")],
                help="compose motions of one skeleton (retarget the other one first)",
            )
            return None
        return Composition("motion", node.span, motion=motion, duration=motion.duration, loop=motion.loop)

    def _operands(self, *nodes):
        out = [self.expression(n) for n in nodes]
        return None if any(o is None for o in out) else out

    def _time(self, node, what: str, of: float | None = None) -> float | None:
        """A time in s/ms, or (when ``of`` is given) a fraction of that many seconds."""
        value = self._eval(units.evaluate, node, self.scope)
        if value is None:
            return None
        if value.dim == TIME:
            return value.si
        if value.dim == CYCLE and of is not None:
            return value.si * of
        allowed = "a time (s, ms) or a fraction of the motion (%, cycle)" if of is not None else "a time (s, ms)"
        if value.dim == NONE:
            self.error("VH110", f"{what} must be {allowed}, but this number has no unit", node.span, label="no unit", help=f"write the unit, e.g. `{units._shown_number(node) or '0.5'} s`")
        else:
            self.error("VH111", f"{what} must be {allowed}, not {units.kind_name(value.dim)}", node.span)
        return None

    def _fraction(self, node, what: str) -> float | None:
        """A plain number or a percentage."""
        value = self._eval(units.evaluate, node, self.scope)
        if value is None:
            return None
        if value.dim in (NONE, CYCLE):
            return value.si
        self.error("VH111", f"{what} must be a plain number or a percentage, not {units.kind_name(value.dim)}", node.span, help="e.g. `0.8` or `80 %`")
        return None

    def _carry(self, carry: ast.Carry | None, where) -> str:
        mode = carry.mode if carry is not None else "all"
        problem = root_problem(self.skeleton, mode)
        if problem:
            self.error(
                "VH458",
                f"the root `{self.skeleton.joints[0].name}` cannot be carried over ({'position and heading' if mode == 'all' else 'position'}): {problem}",
                carry.span if carry is not None else where,
                labels=[Label(self.skeleton.joints[0].name_span, "the root")] if self.skeleton.joints[0].name_span.path == self.decl.span.path else [],
                help="write `carry position` or `carry none`, or give the root translation DOFs before its rotations",
            )
        return mode

    def _SequenceExpr(self, node: ast.SequenceExpr) -> Composition | None:
        operands = self._operands(node.first, node.second)
        crossfade = 0.0
        if node.crossfade is not None:
            crossfade = self._time(node.crossfade.value, "a crossfade")
        carry = self._carry(node.carry, node.span)
        if operands is None or crossfade is None:
            return None
        a, b = operands
        if not 0.0 <= crossfade <= min(a.duration, b.duration) + 1e-12:
            self.error(
                "VH454",
                f"a crossfade of {crossfade:g} s does not fit clips of {a.duration:g} s and {b.duration:g} s",
                node.crossfade.span,
                help=f"a crossfade lasts between 0 s and the shorter clip ({min(a.duration, b.duration):g} s)",
            )
            return None
        crossfade = min(crossfade, a.duration, b.duration)
        return Composition("sequence", node.span, [a, b], options={"crossfade": crossfade, "carry": carry}, duration=a.duration + b.duration - crossfade)

    def _RepeatExpr(self, node: ast.RepeatExpr) -> Composition | None:
        operands = self._operands(node.motion)
        count = self._fraction(node.count, "a repeat count")
        stride = None
        if node.stride is not None:
            stride = units.or_report(self._report_eval, units.expect_vector, node.stride.value, self.scope, LENGTH, "a stride")
        carry = self._carry(node.carry, node.span)
        if stride is not None and carry == "none" and root_problem(self.skeleton, "position"):
            self._carry(ast.Carry(span=node.stride.span, mode="position"), node.span)  # a stride moves the root
        if operands is None or count is None or (node.stride is not None and stride is None):
            return None
        if count < 1 or count != math.floor(count) or count > 1e6:
            self.error("VH455", f"a repeat count must be a whole number of at least 1, not {count:g}", node.count.span, help="e.g. `repeat 4`")
            return None
        if stride is not None and abs(stride[1]) > 1e-12:
            self.error("VH458", "a stride moves the root over the floor: its y component must be 0", node.stride.span, help="e.g. `stride (0, 0, 1.3) m` (forward)")
            return None
        (a,) = operands
        if a.duration <= 0.0:
            self.error("VH455", "a motion that lasts 0 s cannot be repeated", node.motion.span, help="repeat a motion with a duration")
            return None
        options = {"count": int(count), "stride": None if stride is None else np.array(stride, dtype=float), "carry": carry}
        return Composition("repeat", node.span, [a], options=options, duration=int(count) * a.duration)

    def _BlendExpr(self, node: ast.BlendExpr) -> Composition | None:
        operands = self._operands(*[item.motion for item in node.items])
        if operands is None:
            return None
        duration = max(o.duration for o in operands)
        weights = []
        for item in node.items:
            if item.keys is not None:
                weights.append(self._weight_keys(item.keys, duration))
            elif item.weight is not None:
                w = self._fraction(item.weight, "a blend weight")
                if w is not None and w < 0.0:
                    self.error("VH457", f"a blend weight cannot be negative ({w:g})", item.weight.span, help="weights are shares of the mix: 0 or more")
                    w = None
                weights.append(w)
            else:
                weights.append(1.0)
        if any(w is None for w in weights):
            return None
        times = np.unique(np.concatenate([w[0] for w in weights if isinstance(w, tuple)] + [np.array([0.0])]))
        total = sum(np.interp(times, *w) if isinstance(w, tuple) else np.full(len(times), w) for w in weights)
        if np.any(total <= 0.0):
            at = float(times[np.argmax(total <= 0.0)])
            self.error("VH460", f"the blend weights are all 0 at {at:g} s", node.span, help="give some motion a weight above 0 at every time")
            return None
        keyed = [float(w[0][-1]) for w in weights if isinstance(w, tuple)]
        loop = all(o.loop for o in operands) and len({o.duration for o in operands}) == 1 and not keyed
        return Composition("blend", node.span, operands, options={"weights": weights}, duration=max([duration] + keyed), loop=loop)

    def _weight_keys(self, keys: list[ast.WeightKey], duration: float):
        times, values = [], []
        for key in keys:
            t = self._time(key.time, "a weight key's time", duration)
            w = self._fraction(key.weight, "a blend weight")
            if t is None or w is None:
                return None
            if w < 0.0:
                self.error("VH457", f"a blend weight cannot be negative ({w:g})", key.weight.span, help="weights are shares of the mix: 0 or more")
                return None
            if times and t <= times[-1]:
                self.error("VH460", f"this weight key at {t:g} s is not after the one before it ({times[-1]:g} s)", key.time.span, help="write weight keys in increasing time order")
                return None
            times.append(t)
            values.append(w)
        return np.array(times), np.array(values)

    def _LayerExpr(self, node: ast.LayerExpr) -> Composition | None:
        operands = self._operands(node.base, node.additive)
        weight = 1.0 if node.weight is None else self._fraction(node.weight.value, "a layer weight")
        if operands is None or weight is None:
            return None
        relative = node.relative.to if node.relative is not None else "first"
        base = operands[0]
        return Composition("layer", node.span, operands, options={"weight": weight, "relative": relative}, duration=base.duration, loop=base.loop)

    def _MaskExpr(self, node: ast.MaskExpr) -> Composition | None:
        operands = self._operands(node.base, *[p.motion for p in node.parts])
        joints = []
        for part in node.parts:
            if self.skeleton.joint(part.joint.value) is None:
                self.error(
                    "VH101",
                    f"skeleton `{self.skeleton.name}` has no joint `{part.joint.value}`",
                    part.joint.span,
                    help=did_you_mean(part.joint.value, [j.name for j in self.skeleton.joints]) or "name the joint whose subtree takes this motion",
                )
            joints.append(part.joint.value)
        if operands is None or self.failed:
            return None
        loop = all(o.loop for o in operands) and len({o.duration for o in operands}) == 1
        return Composition("mask", node.span, operands, options={"joints": joints}, duration=max(o.duration for o in operands), loop=loop)

    def _RetargetExpr(self, node: ast.RetargetExpr) -> Composition | None:
        """``retarget(M, T = S, ...)``: M's skeleton is the source; joints and sites of
        one name correspond, each pair maps target T to source S. The constraints held
        inside M are carried over by the map (and solved again), through the operations
        :meth:`_carried` can move them through."""
        target = self.skeleton
        refs = references(node.motion)
        first = self.motions.get(refs[0].name.value) if refs else None
        if first is None:
            return self._operands(node.motion) and None  # reports the unknown name
        source = first.skeleton
        self.skeleton = source  # the operand is a motion of the source skeleton
        try:
            operands = self._operands(node.motion)
        finally:
            self.skeleton = target
        if operands is None:
            return None

        def names(skeleton):
            return {j.name for j in skeleton.joints} | {site.name for site in skeleton.sites}

        source_names, target_names = names(source), names(target)
        pairs: dict[str, str] = {n: n for n in target_names & source_names}
        for pair in node.pairs:
            for ident, skeleton, known in ((pair.target, target, target_names), (pair.source, source, source_names)):
                if ident.value not in known:
                    self.error(
                        "VH101",
                        f"skeleton `{skeleton.name}` has no joint or site `{ident.value}`",
                        ident.span,
                        help=did_you_mean(ident.value, sorted(known)) or f"a retarget pair is TARGET = SOURCE: a joint of `{target.name}` = a joint of `{source.name}`",
                    )
            pairs[pair.target.value] = pair.source.value
        if self.failed:
            return None
        joint_names = {j.name for j in target.joints}
        joints = {t: s for t, s in pairs.items() if t in joint_names and source.joint(s) is not None}
        sites = {t: s for t, s in pairs.items() if t not in joint_names}
        (a,) = operands
        carried, dropped = self._carried(a)
        for part in dropped:
            self.report(
                diagnostic(
                    "VH438",
                    f"the constraints inside this `{part.operation}` are not carried over to `{target.name}`",
                    node.span,
                    labels=[Label(part.span, f"constraints inside `{part.operation}`")],
                    help="retarget the constrained motion itself and compose the result, e.g. `mirror retarget(M)`, or constrain the retargeted motion again",
                )
            )
        constraints = []
        if carried:
            constraints = self._mapped_constraints(carried, pairs, node)
            if constraints is None:
                return None
        options = {"source": source.name, "joints": joints, "sites": sites, "constraints": constraints}
        return Composition("retarget", node.span, [a], options=options, duration=a.duration, loop=a.loop)

    def _carried(self, a: Composition) -> tuple[list, list[Composition]]:
        """The constraints held inside expression ``a``, in ``a``'s own timeline:
        (constraints, the sub-expressions whose constraints could not be carried).
        A named motion gives its own constraints (and those of what it is made of);
        `speed`, `reverse`, `trim` and `repeat` move their operand's intervals with
        the time (a `repeat` with a stride only carries what the stride does not
        move: plants, floors and reaches relative to a joint); `mirror`, `offset`
        and the operations of several operands (sequence, blend, layer, mask) carry
        none, and retarget says so (VH438)."""
        import dataclasses

        def shifted(c, start, end):
            return dataclasses.replace(c, start=float(start), end=float(end))

        if a.operation == "motion":
            motion = a.motion
            own = list(motion.constraints or [])
            inner, dropped = ([], [])
            if getattr(motion, "composition", None) is not None:
                inner, dropped = self._carried(motion.composition)
            return inner + own, dropped
        if a.operation not in ("speed", "reverse", "trim", "repeat"):
            held, _ = self._carried_any(a)
            return [], [a] if held else []
        (operand,) = a.operands
        inner, dropped = self._carried(operand)
        d = operand.duration
        out = []
        if a.operation == "speed":
            f = a.options["factor"]
            out = [shifted(c, c.start / f, c.end / f) for c in inner]
        elif a.operation == "reverse":
            out = [shifted(c, d - c.end, d - c.start) for c in inner]
        elif a.operation == "trim":
            lo, hi = a.options["start"], a.options["end"]
            copies = range(int(np.floor(lo / d)) if operand.loop and d > 0 else 0, (int(np.ceil(hi / d)) + 1) if operand.loop and d > 0 else 1)
            for k in copies:
                for c in inner:
                    s, e = max(c.start + k * d, lo), min(c.end + k * d, hi)
                    if s <= e:
                        out.append(shifted(c, s - lo, e - lo))
        else:  # repeat
            moved_by_stride = a.options.get("stride") is not None
            for c in inner:
                if moved_by_stride and c.kind in ("reach", "pin") and c.anchor is None:
                    dropped.append(a)
                    continue
                out.extend(shifted(c, c.start + k * d, c.end + k * d) for k in range(a.options["count"]))
        return out, dropped

    def _carried_any(self, a: Composition) -> tuple[bool, None]:
        """Whether any motion inside ``a`` holds constraints."""
        if a.operation == "motion":
            m = a.motion
            return bool(m.constraints) or (getattr(m, "composition", None) is not None and self._carried_any(m.composition)[0]), None
        return any(self._carried_any(o)[0] for o in a.operands), None

    def _mapped_constraints(self, constraints, pairs: dict[str, str], node):
        """The source motion's constraints with every name replaced by its image on the
        target skeleton (VH437 where a name has none)."""
        import dataclasses

        image = {s: t for t, s in sorted(pairs.items(), reverse=True)}  # source -> target
        out = []
        for c in constraints:
            missing = [n for n in [c.target, c.anchor, *[x for chain in c.chains for x in chain]] if n is not None and n not in image]
            if missing:
                self.error(
                    "VH437",
                    f"`{missing[0]}`, which a constraint of the retargeted motion holds, has no image on skeleton `{self.skeleton.name}`",
                    node.span,
                    labels=[Label(c.span, "this constraint")],
                    help=f"map it: `retarget(..., TARGET_NAME = {missing[0]})`",
                )
                continue
            kind_of = lambda n: "joint" if self.skeleton.joint(n) is not None else "site"  # noqa: E731
            out.append(
                dataclasses.replace(
                    c,
                    target=image[c.target],
                    target_kind=kind_of(image[c.target]),
                    anchor=image[c.anchor] if c.anchor is not None else None,
                    anchor_kind=kind_of(image[c.anchor]) if c.anchor is not None else None,
                    chains=[(image[u], image[l]) for u, l in c.chains],
                )
            )
        return None if self.failed else out

    def _SpeedExpr(self, node: ast.SpeedExpr) -> Composition | None:
        operands = self._operands(node.motion)
        factor = self._fraction(node.factor, "a speed factor")
        if operands is None or factor is None:
            return None
        if not factor > 0.0:
            self.error("VH457", f"a speed factor must be above 0, not {factor:g}", node.factor.span, help="`speed 50 %` plays at half speed; `reverse` plays backwards")
            return None
        (a,) = operands
        return Composition("speed", node.span, [a], options={"factor": factor}, duration=a.duration / factor, loop=a.loop)

    def _ReverseExpr(self, node: ast.ReverseExpr) -> Composition | None:
        operands = self._operands(node.motion)
        if operands is None:
            return None
        (a,) = operands
        return Composition("reverse", node.span, [a], duration=a.duration, loop=a.loop)

    def _MirrorExpr(self, node: ast.MirrorExpr) -> Composition | None:
        operands = self._operands(node.motion)
        problem = mirror_problem(self.skeleton)
        if problem is not None:
            self.error("VH459", f"`{self.skeleton.name}` cannot be mirrored: {problem}", node.span, help="mirror a skeleton built with `mirror` pairs and midline axes along x, y or z")
            return None
        if operands is None:
            return None
        (a,) = operands
        return Composition("mirror", node.span, [a], duration=a.duration, loop=a.loop)

    def _TrimExpr(self, node: ast.TrimExpr) -> Composition | None:
        operands = self._operands(node.motion)
        if operands is None:
            return None
        (a,) = operands
        start = self._time(node.start, "a trim start", a.duration)
        end = self._time(node.end, "a trim end", a.duration)
        if start is None or end is None:
            return None
        if not (0.0 <= start < end) or (not a.loop and end > a.duration * (1 + 1e-12) + 1e-12):
            limit = "" if a.loop else f" and at most {a.duration:g} s"
            self.error(
                "VH456",
                f"cannot trim {start:g} s to {end:g} s out of a {a.duration:g} s motion",
                node.span,
                help=f"the start must be at least 0 s and before the end{limit}" + ("" if a.loop else " (only a loop can be trimmed across its cycles)"),
            )
            return None
        if not a.loop:
            end = min(end, a.duration)
        return Composition("trim", node.span, [a], options={"start": start, "end": end}, duration=end - start)

    def _OffsetExpr(self, node: ast.OffsetExpr) -> Composition | None:
        operands = self._operands(node.motion)
        if operands is None:
            return None
        (a,) = operands
        shift = self._time(node.shift, "an offset", a.duration)
        if shift is None:
            return None
        if shift < 0.0 and not a.loop:
            self.error("VH456", f"a motion that does not loop can only be offset later, not by {shift:g} s", node.shift.span, help="trim it to start later instead")
            return None
        return Composition("offset", node.span, [a], options={"shift": shift}, duration=a.duration if a.loop else a.duration + shift, loop=a.loop)


# ---------------------------------------------------------------------- structure checks


def root_problem(skeleton: Skeleton, carry: str) -> str | None:
    """Why the root cannot be carried over in mode ``carry`` ("all", "position",
    "none"), or None: its translation DOFs must come before its rotation DOFs and move
    it along world x and z; for "all" its rotation DOFs must be three orthogonal axes
    or one vertical axis. (The IR's ``compose.root_problem`` is the same rule.)"""
    if carry == "none":
        return None
    root = skeleton.joints[0]
    kinds = [d.kind for d in root.dofs]
    if "rotation" in kinds and "translation" in kinds[kinds.index("rotation") :]:
        return "its translation DOFs do not all come before its rotation DOFs"
    t_axes = np.array([root.rest_rotation @ d.axis for d in root.dofs if d.kind == "translation"]).reshape(-1, 3)
    for direction, name in ((np.array([1.0, 0.0, 0.0]), "x"), (np.array([0.0, 0.0, 1.0]), "z")):
        if len(t_axes) == 0 or np.linalg.norm(direction - t_axes.T @ np.linalg.lstsq(t_axes.T, direction, rcond=None)[0]) > 1e-9:
            return f"its translation DOFs cannot move it along world {name}"
    if carry == "all":
        axes = np.array([d.axis for d in root.dofs if d.kind == "rotation"]).reshape(-1, 3)
        if len(axes) == 3 and np.allclose(axes @ axes.T, np.eye(3), atol=1e-12):
            return None
        if len(axes) == 1 and abs(abs(float((root.rest_rotation @ axes[0]) @ UP)) - 1.0) < 1e-9:
            return None
        return "its rotation DOFs cannot turn it about the vertical (three orthogonal axes, or one vertical axis, can)"
    return None


def mirror_problem(skeleton: Skeleton) -> str | None:
    """Why a motion of ``skeleton`` has no mirror image, or None: every joint is in a
    ``mirror`` pair or on the midline, where each DOF's world rest axis must lie along
    or across the mirror plane x = 0."""
    paired = {j.name for j in skeleton.joints if j.mirror_of} | {j.mirror_of for j in skeleton.joints if j.mirror_of}
    world: dict[str, np.ndarray] = {}
    reflect = np.array([-1.0, 1.0, 1.0])
    for joint in skeleton.joints:
        world[joint.name] = (world[joint.parent] if joint.parent else np.eye(3)) @ joint.rest_rotation
        if joint.name in paired:
            continue
        for dof in joint.dofs:
            w = world[joint.name] @ dof.axis
            s = float((reflect * w) @ w)
            if abs(abs(s) - 1.0) > 1e-9:
                return f"`{joint.name}.{dof.name}` turns about an axis that is neither along nor across the mirror plane"
    return None
