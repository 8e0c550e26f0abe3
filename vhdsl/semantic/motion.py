"""Motion declarations -> checked :class:`~vhdsl.semantic.model.Motion`.

Checks: the skeleton exists; each setting (duration, loop, interpolate, rate,
channels, frames) is given once; keys and frames are not mixed; key times are times
or cycle fractions, in increasing order and inside [0, duration]; each assignment
names a DOF of the skeleton, once per key, with a value of the DOF's kind inside its
limits; frame tables have one column per channel, and their values respect the limits.
"""

from __future__ import annotations

import math

import numpy as np

from vhdsl.diagnostics import Label, diagnostic
from vhdsl.semantic import units
from vhdsl.semantic.model import Key, Motion, Skeleton
from vhdsl.diagnostics.suggest import did_you_mean
from vhdsl.semantic.repeated import given_twice
from vhdsl.semantic.units import ANGLE, CYCLE, FREQUENCY, LENGTH, TIME, EvalError, Scope
from vhdsl.source import SourceFile, Span
from vhdsl.syntax import ast


#: The slowest frame rate accepted (Hz): with MAX_MAGNITUDE[TIME] it bounds a table's
#: duration.
MIN_RATE = 1e-3


#: The statements of a motion that are constraints (built by :mod:`.constraints`,
#: which is imported only when a motion has one: `vhc check` of most files never needs it).
CONSTRAINT_NODES = (ast.PlantDecl, ast.PinDecl, ast.ReachDecl, ast.FloorDecl)

def from_decl(decl: ast.MotionDecl) -> ast.FromDecl | None:
    """The motion's ``from`` statement, if it has one (a composed motion, built by
    :mod:`.compose`, imported only when a module has one)."""
    return next((item for item in decl.items if isinstance(item, ast.FromDecl)), None)


def _fmt(value: float, kind: str) -> str:
    if kind == "rotation":
        return f"{math.degrees(value):g} deg"
    return f"{value:g} m"


def _limits_text(lo: float, hi: float, kind: str) -> str:
    return f"[{_fmt(lo, kind)}, {_fmt(hi, kind)}]"


class MotionBuilder:
    def __init__(self, decl: ast.MotionDecl, skeletons: dict[str, Skeleton], source: SourceFile, report):
        self.decl = decl
        self.skeletons = skeletons
        self.source = source
        self.report = report

    def _eval(self, fn, *args, default=None):
        return units.or_report(self.report, fn, *args, default=default)

    def _dof(self, skeleton: Skeleton, ref: ast.DofRef):
        joint = skeleton.joint(ref.joint.value)
        if joint is None:
            self.report(
                diagnostic(
                    "VH101",
                    f"skeleton `{skeleton.name}` has no joint `{ref.joint.value}`",
                    ref.joint.span,
                    help=did_you_mean(ref.joint.value, _suggester(skeleton))
                    or f"the joints of `{skeleton.name}` are listed by `vhc info`; declare the joint or fix the name",
                )
            )
            return None
        dof = joint.dof(ref.dof)
        if dof is None:
            declared = ", ".join(d.name for d in joint.dofs) or "none"
            self.report(
                diagnostic(
                    "VH115",
                    f"joint `{joint.name}` has no DOF `{ref.dof}`",
                    ref.span,
                    labels=[Label(joint.name_span, f"`{joint.name}` declared here")] if joint.name_span.path == ref.span.path else [],
                    help=f"its DOFs are: {declared}",
                )
            )
            return None
        return dof

    def build(self) -> Motion | None:
        constraints = [item for item in self.decl.items if isinstance(item, CONSTRAINT_NODES)]
        motion, scope = self._build()
        if motion is not None and constraints:
            from vhdsl.semantic.constraints import build_constraints  # only a constrained motion needs it

            motion.constraints = build_constraints(motion, constraints, scope, self.report)
        return motion

    def _build(self) -> tuple[Motion | None, Scope | None]:
        decl = self.decl
        skeleton = self.skeletons.get(decl.skeleton.value)
        if skeleton is None:
            self.report(
                diagnostic(
                    "VH101",
                    f"unknown skeleton `{decl.skeleton.value}`",
                    decl.skeleton.span,
                    help=did_you_mean(decl.skeleton.value, self.skeletons)
                    or "declare it, or `use` the module that does (e.g. `use humanoid`)",
                )
            )
            return None, None
        # Motion values may use the bound skeleton's parameters (`-0.02 H`, `0.1 * height`).
        scope = Scope({name: units.Value(value, skeleton.param_kinds[name]) for name, value in skeleton.params.items()})
        settings: dict[type, ast.Node] = {}
        keys: list[ast.KeyDecl] = []
        for item in decl.items:
            if isinstance(item, CONSTRAINT_NODES):
                continue
            if isinstance(item, ast.KeyDecl):
                keys.append(item)
            elif type(item) in settings:
                keyword = type(item).__name__.removesuffix("Decl").lower()
                self.report(given_twice(keyword, item.span, settings[type(item)].span))
            else:
                settings[type(item)] = item
        duration = None
        if ast.DurationDecl in settings:
            node = settings[ast.DurationDecl].value
            duration = self._eval(units.expect, node, scope, TIME, "the duration")
            if duration is not None and duration <= 0:
                self.report(diagnostic("VH112", "the duration must be positive", node.span, help="a motion lasts some time, e.g. `duration 1.2 s`"))
                duration = None
        loop = ast.LoopDecl in settings and settings[ast.LoopDecl].mode == "loop"
        interpolation = settings[ast.InterpolateDecl].kind if ast.InterpolateDecl in settings else "linear"
        frames = settings.get(ast.FramesDecl)
        motion = Motion(decl.name.value, skeleton, duration or 0.0, loop, interpolation, decl.span, decl.name.span)
        dense = [settings[t] for t in (ast.RateDecl, ast.ChannelsDecl, ast.FramesDecl) if t in settings]
        if keys and dense:
            self.report(
                diagnostic(
                    "VH406",
                    "a motion is either keys or a frame table, not both",
                    dense[0].span,
                    labels=[Label(keys[0].span, "first key")],
                    help="split it into two motions",
                )
            )
            return None, scope
        if dense:
            return self._frames(motion, settings, scope, duration), scope
        if not keys:
            self.report(
                diagnostic(
                    "VH409",
                    f"motion `{decl.name.value}` has no keys and no frames",
                    decl.name.span,
                    help="add keys, e.g. `key 0 s { joint.rx = 0 deg }`, or make it of another motion: `from walk`",
                )
            )
            return None, scope
        return self._keys(motion, keys, scope, duration, settings.get(ast.DurationDecl)), scope

    # ------------------------------------------------------------------ keys
    def _keys(self, motion: Motion, decls: list[ast.KeyDecl], scope: Scope, duration, duration_decl) -> Motion | None:
        times: list[tuple[float, bool, ast.KeyDecl]] = []
        for key in decls:
            value = self._eval(units.evaluate, key.time, scope)
            if value is None:
                continue
            if value.dim not in (TIME, CYCLE):
                if value.dim == units.NONE:
                    self.report(
                        diagnostic(
                            "VH110",
                            "a key time needs a unit: seconds or a fraction of the cycle",
                            key.time.span,
                            label="no unit",
                            help=f"write e.g. `{units._shown_number(key.time) or '0.5'} s`, `45 %` or `0.45 cycle`",
                        )
                    )
                else:
                    self.report(
                        diagnostic(
                            "VH111",
                            f"a key time must be a time or a fraction of the cycle, not {units.kind_name(value.dim)}",
                            key.time.span,
                            help="give the time in s or ms, or as a fraction of the cycle in % or cycle, e.g. `key 0.5 s` or `key 50 %`",
                        )
                    )
                continue
            times.append((value.si, value.dim == CYCLE, key))
        if duration is None:
            if any(is_cycle for _, is_cycle, _ in times):
                first = next(k for _, c, k in times if c)
                self.report(
                    diagnostic(
                        "VH405",
                        f"motion `{motion.name}` gives keys as fractions of the cycle but has no duration",
                        first.time.span,
                        help="add `duration 3.333 s` (fractions of the cycle scale with it)",
                    )
                )
                return None
            duration = max((t for t, _, _ in times), default=0.0)
            if duration <= 0:
                self.report(
                    diagnostic(
                        "VH405",
                        f"motion `{motion.name}` has no duration",
                        motion.name_span,
                        help="add `duration 1 s`, or keys at later times",
                    )
                )
                return None
        motion.duration = duration
        keys: list[Key] = []
        previous: tuple[float, ast.KeyDecl] | None = None
        for t, is_cycle, decl in times:
            seconds = t * duration if is_cycle else t
            if seconds < -1e-12 or seconds > duration * (1 + 1e-12) + 1e-12:
                self.report(
                    diagnostic(
                        "VH403",
                        f"this key at {seconds:g} s lies outside the motion's duration [0 s, {duration:g} s]",
                        decl.time.span,
                        labels=[Label(duration_decl.span, "duration set here")] if duration_decl else [],
                        help="keys must lie between 0 and the duration",
                    )
                )
            if previous is not None and seconds <= previous[0]:
                self.report(
                    diagnostic(
                        "VH402",
                        f"this key at {seconds:g} s is not after the key before it ({previous[0]:g} s)",
                        decl.time.span,
                        labels=[Label(previous[1].time.span, "previous key")],
                        help="write keys in increasing time order",
                    )
                )
            previous = (seconds, decl)
            keys.append(self._key(motion.skeleton, decl, seconds, scope))
        motion.keys = keys
        return motion

    def _key(self, skeleton: Skeleton, decl: ast.KeyDecl, seconds: float, scope: Scope) -> Key:
        key = Key(seconds, {}, decl.span, decl.time.span)
        for assignment in decl.assignments:
            target = assignment.target
            name = f"{target.joint.value}.{target.dof}"
            if name in key.spans:
                self.report(
                    diagnostic(
                        "VH401",
                        f"`{name}` is set twice in this key",
                        assignment.span,
                        labels=[Label(key.spans[name], "first set here")],
                        help="keep one value per DOF in a key",
                    )
                )
                continue
            dof = self._dof(skeleton, target)
            if dof is None:
                continue
            dim = ANGLE if dof.kind == "rotation" else LENGTH
            value = self._eval(units.expect, assignment.value, scope, dim, f"`{name}`")
            if value is None:
                continue
            lo, hi = dof.limits
            if not (lo - 1e-9 <= value <= hi + 1e-9):
                limits_label = (
                    [Label(dof.limits_span, "limits declared here")] if dof.limits_span is not None else []
                )
                self.report(
                    diagnostic(
                        "VH404",
                        f"`{name}` = {_fmt(value, dof.kind)} is outside its limits {_limits_text(lo, hi, dof.kind)}",
                        assignment.value.span,
                        label="outside the limits",
                        labels=limits_label,
                        help="bring the value within the limits, or widen the limits if the pose is real",
                    )
                )
            key.values[name] = value
            key.spans[name] = assignment.span
        return key

    # ------------------------------------------------------------------ frames
    def _frames(self, motion: Motion, settings, scope: Scope, duration) -> Motion | None:
        missing = [word for word, t in (("rate", ast.RateDecl), ("channels", ast.ChannelsDecl), ("frames", ast.FramesDecl)) if t not in settings]
        if missing:
            self.report(
                diagnostic(
                    "VH408",
                    f"a frame-table motion needs `rate`, `channels` and `frames`; `{motion.name}` lacks " + " and ".join(f"`{m}`" for m in missing),
                    motion.name_span,
                    help="e.g. `rate 120 Hz; channels humanoid_root.ty m, l_knee.rx deg; frames {| 0.9 10 |}`",
                )
            )
            return None
        rate_node = settings[ast.RateDecl].value
        rate = self._eval(units.expect, rate_node, scope, FREQUENCY, "the frame rate")
        if rate is None:
            return None
        if rate <= 0:
            self.report(diagnostic("VH112", "the frame rate must be positive", rate_node.span, help="frames are sampled at a positive rate, e.g. `rate 120 Hz`"))
            return None
        if rate < MIN_RATE:
            self.report(
                diagnostic(
                    "VH112",
                    f"the frame rate must be at least {MIN_RATE:g} Hz",
                    rate_node.span,
                    help="a slower rate makes the motion last longer than vhc can sample; e.g. `rate 120 Hz`",
                )
            )
            return None
        frames_decl: ast.FramesDecl = settings[ast.FramesDecl]
        values = frames_decl.values
        channels_decl: ast.ChannelsDecl = settings[ast.ChannelsDecl]
        names: list[str] = []
        scale = np.ones(len(channels_decl.channels))
        dofs = []
        ok = True
        seen: dict[str, ast.Channel] = {}
        for i, channel in enumerate(channels_decl.channels):
            name = f"{channel.target.joint.value}.{channel.target.dof}"
            if name in seen:
                self.report(
                    diagnostic(
                        "VH401",
                        f"channel `{name}` is named twice",
                        channel.span,
                        labels=[Label(seen[name].span, "first named here")],
                    )
                )
                ok = False
                continue
            seen[name] = channel
            dof = self._dof(motion.skeleton, channel.target)
            names.append(name)
            dofs.append(dof)
            if dof is None:
                ok = False
                continue
            dim = ANGLE if dof.kind == "rotation" else LENGTH
            try:
                unit = units.unit_value(channel.unit, channel, scope)
            except EvalError as error:
                self.report(error.diagnostic)
                ok = False
                continue
            if unit.dim != dim:
                self.report(
                    diagnostic(
                        "VH111",
                        f"channel `{name}` is {'an angle' if dim == ANGLE else 'a length'}; `{channel.unit}` is {units.kind_name(unit.dim)}'s unit",
                        channel.span,
                        help="angles take deg or rad; lengths m, cm or mm",
                    )
                )
                ok = False
                continue
            scale[i] = unit.si
        if not ok:
            return None
        rows = values.shape[0]
        if rows == 0:
            self.report(
                diagnostic(
                    "VH409",
                    f"motion `{motion.name}` has an empty frame table",
                    frames_decl.span,
                    help="write at least one row of values, one per channel, or remove the `frames` table",
                )
            )
            return None
        if values.shape[1] != len(names):
            self.report(
                diagnostic(
                    "VH407",
                    f"the frame table has {values.shape[1]} columns but {len(names)} channels are named",
                    frames_decl.span,
                    labels=[Label(channels_decl.span, "channels named here")],
                    help="give one value per channel in every row",
                )
            )
            return None
        if rows == 1:
            # Like keys all at 0 s: one frame spans no time, so there is nothing to play.
            self.report(
                diagnostic(
                    "VH405",
                    f"motion `{motion.name}` has a single frame, so its duration is 0 s",
                    frames_decl.span,
                    help="a frame table needs at least two rows; a pose is a motion with two equal frames",
                )
            )
            return None
        si = values * scale  # one vectorised pass: table units -> SI
        lo = np.array([d.limits[0] for d in dofs])
        hi = np.array([d.limits[1] for d in dofs])
        outside = (si < lo - 1e-9) | (si > hi + 1e-9)
        if outside.any():
            row, column = np.argwhere(outside)[0]
            dof = dofs[column]
            self.report(
                diagnostic(
                    "VH404",
                    f"frame {row} sets `{names[column]}` = {_fmt(si[row, column], dof.kind)}, outside its limits "
                    + _limits_text(*dof.limits, dof.kind),
                    self._row_span(frames_decl, int(row)),
                    label=f"column {column + 1} is outside the limits",
                    labels=[Label(dof.limits_span, "limits declared here")] if dof.limits_span is not None else [],
                    help="bring the values within the limits, or widen the limits if the pose is real",
                )
            )
        motion.rate = rate
        motion.channels = names
        motion.frames = si
        motion.frames_span = frames_decl.span
        motion.duration = (rows - 1) / rate if rows > 1 else 0.0
        if duration is not None and abs(duration - motion.duration) > 0.5 / rate:
            self.report(
                diagnostic(
                    "VH112",
                    f"the duration {duration:g} s disagrees with the frame table ({rows} frames at {rate:g} Hz = {motion.duration:g} s)",
                    settings[ast.DurationDecl].span,
                    help="remove `duration`: a frame table's duration follows from its rows and rate",
                )
            )
        return motion

    def _row_span(self, decl: ast.FramesDecl, row: int) -> Span:
        """The span of data row ``row`` (0-based) of the table (error path only)."""
        text = self.source.data[decl.span.start : decl.span.end].decode("utf-8")
        open_at = text.index("{|") + 2
        offset = open_at
        count = -1
        for line in text[open_at:].split("\n"):
            if line.strip() and not line.strip().startswith("|}"):
                count += 1
                if count == row:
                    lead = len(line) - len(line.lstrip())
                    start = decl.span.start + len(text[: offset + lead].encode("utf-8"))
                    return Span(decl.span.path, start, start + len(line.strip().removesuffix("|}").rstrip().encode("utf-8")))
            offset += len(line) + 1
        return decl.span


def build_motion(decl: ast.MotionDecl, skeletons: dict[str, Skeleton], source: SourceFile, report) -> Motion | None:
    return MotionBuilder(decl, skeletons, source, report).build()


def _suggester(skeleton):
    """One did-you-mean index of a skeleton's joint names, built on first use (many
    misspelt names in a motion are looked up against the same index)."""
    from vhdsl.diagnostics.suggest import Suggester

    found = _SUGGESTERS.get(id(skeleton))
    if found is None or found[0] is not skeleton:
        found = (skeleton, Suggester(j.name for j in skeleton.joints))
        _SUGGESTERS.clear()  # keep one: a compile looks at one skeleton at a time
        _SUGGESTERS[id(skeleton)] = found
    return found[1]


_SUGGESTERS: dict = {}
