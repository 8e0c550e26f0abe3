"""Motion declarations -> checked :class:`~vhdsl.semantic.model.Motion`.

Checks: the skeleton exists; each setting (duration, loop, interpolate, rate,
channels, frames) is given once; keys and frames are not mixed; key times are times
or cycle fractions, in increasing order and inside [0, duration]; each assignment
names a DOF of the skeleton, once per key, with a value of the DOF's kind inside its
limits; frame tables have one column per channel, and their values respect the limits.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from vhdsl.diagnostics import Label, diagnostic
from vhdsl.semantic import units
from vhdsl.semantic.model import Key, Motion, Skeleton
from vhdsl.diagnostics.suggest import did_you_mean, suggestion
from vhdsl.semantic.repeated import given_twice
from vhdsl.semantic.units import ANGLE, CYCLE, FREQUENCY, LENGTH, TIME, EvalError, Scope
from vhdsl.source import SourceFile, Span
from vhdsl.syntax import ast
from vhdsl.syntax.keys import AXIS_NAMES, UNIT_NAMES, KeyRun


#: The slowest frame rate accepted (Hz): with MAX_MAGNITUDE[TIME] it bounds a table's
#: duration.
MIN_RATE = 1e-3


#: The statements of a motion that are constraints (built by :mod:`.constraints`,
#: which is imported only when a motion has one: `vhc check` of most files never needs it).
CONSTRAINT_NODES = (ast.PlantDecl, ast.PinDecl, ast.ReachDecl, ast.FloorDecl)

def from_decl(decl: ast.MotionDecl) -> ast.FromDecl | None:
    """The motion's ``from`` statement, if it has one (a composed motion, built by
    :mod:`.compose`, imported only when a module has one)."""
    return next((item for item in ast.motion_items(decl) if isinstance(item, ast.FromDecl)), None)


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
                    help=suggestion(
                        ref.joint.value,
                        _suggester(skeleton),
                        f"the joints of `{skeleton.name}` are listed by `vhc info`; declare the joint or fix the name",
                    ),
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
        constraints = [item for item in ast.motion_items(self.decl) if isinstance(item, CONSTRAINT_NODES)]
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
        keys: list = []  # KeyDecl nodes and runs of simple keys (KeyRun), in order
        for item in ast.motion_items(decl):
            if isinstance(item, CONSTRAINT_NODES):
                continue
            if type(item) is KeyRun or isinstance(item, ast.KeyDecl):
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
                    labels=[Label(keys[0].key(0).span if type(keys[0]) is KeyRun else keys[0].span, "first key")],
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
        self._scope = scope
        return self._keys(motion, keys, scope, duration, settings.get(ast.DurationDecl)), scope

    # ------------------------------------------------------------------ keys
    # The keys come as KeyDecl nodes and as runs of simple keys (KeyRun: columns). A
    # run's keys are checked vectorised (unit factors, ranges, order, limits); a key
    # that any check fails, and every KeyDecl node, takes the per-key path below, in
    # key order, so the diagnostics are exactly those the per-key path gives for all
    # (tests/semantic/test_key_runs.py holds the two to it). A key's node is only built
    # for that path.
    def _keys(self, motion: Motion, segments: list, scope: Scope, duration, duration_decl) -> Motion | None:
        table = _KeyTable(segments)
        count = table.count
        t = np.zeros(count)
        cycle = np.zeros(count, dtype=bool)
        fast = np.zeros(count, dtype=bool)
        units_of = _UnitTable(scope)
        for offset, run in table.runs():
            u = run.time_units.astype(np.intp) + 1
            si = run.times * units_of.factor[u]
            t[offset : offset + len(run)] = si
            cycle[offset : offset + len(run)] = units_of.dim_code[u] == _CYCLE_CODE
            with np.errstate(invalid="ignore", over="ignore"):
                fast[offset : offset + len(run)] = units_of.time_ok[u] & np.isfinite(si) & (np.abs(si) <= units_of.bound[u])
        valid = fast.copy()
        for k in np.flatnonzero(~fast).tolist():
            key = table.decl(k)
            time = self._time(key)
            if time is not None:
                t[k], cycle[k], valid[k] = time[0], time[1], True
        kept = np.flatnonzero(valid)
        if duration is None:
            if cycle[kept].any():
                first = table.decl(int(kept[cycle[kept]][0]))
                self.report(
                    diagnostic(
                        "VH405",
                        f"motion `{motion.name}` gives keys as fractions of the cycle but has no duration",
                        first.time.span,
                        help="add `duration 3.333 s` (fractions of the cycle scale with it)",
                    )
                )
                return None
            duration = float(t[kept].max()) if len(kept) else 0.0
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
        seconds = np.where(cycle[kept], t[kept] * duration, t[kept])
        slow = ~fast[kept] | table.assignments_fail(motion.skeleton, units_of)[kept]
        slow |= (seconds < -1e-12) | (seconds > duration * (1 + 1e-12) + 1e-12)
        slow[1:] |= seconds[1:] <= seconds[:-1]
        built: dict[int, Key] = {}
        for j in np.flatnonzero(slow).tolist():
            decl = table.decl(int(kept[j]))
            when = float(seconds[j])
            if when < -1e-12 or when > duration * (1 + 1e-12) + 1e-12:
                self.report(
                    diagnostic(
                        "VH403",
                        f"this key at {when:g} s lies outside the motion's duration [0 s, {duration:g} s]",
                        decl.time.span,
                        labels=[Label(duration_decl.span, "duration set here")] if duration_decl else [],
                        help="keys must lie between 0 and the duration",
                    )
                )
            if j > 0 and when <= seconds[j - 1]:
                self.report(
                    diagnostic(
                        "VH402",
                        f"this key at {when:g} s is not after the key before it ({float(seconds[j - 1]):g} s)",
                        decl.time.span,
                        labels=[Label(table.decl(int(kept[j - 1])).time.span, "previous key")],
                        help="write keys in increasing time order",
                    )
                )
            built[j] = self._key(motion.skeleton, decl, when, scope)
        motion.keys = KeyList(table, kept, seconds, built)
        return motion

    def _time(self, key: ast.KeyDecl) -> tuple[float, bool] | None:
        """A key's time in SI and whether it was a fraction of the cycle, or None
        (reported) when it is not a time."""
        value = self._eval(units.evaluate, key.time, self._scope)
        if value is None:
            return None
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
            return None
        return value.si, value.dim == CYCLE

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


# ---------------------------------------------------------------------- key columns
_ANGLE_CODE, _LENGTH_CODE, _CYCLE_CODE, _OTHER_CODE = 0, 1, 2, 3


class _UnitTable:
    """Per unit id of a run's columns (index ``id + 1``; 0: no unit): the SI factor
    ``factor``, its kind ``dim_code`` (angle, length, cycle or other), ``bound`` (the
    kind's MAX_MAGNITUDE) and ``time_ok`` (a key time may take it). A unit that the
    per-key path would report (no unit, `H` without a `height`) has factor NaN, so no
    number in it passes a check."""

    def __init__(self, scope: Scope):
        size = len(UNIT_NAMES) + 1
        self.factor = np.full(size, np.nan)
        self.dim_code = np.full(size, _OTHER_CODE, dtype=np.int8)
        self.bound = np.zeros(size)
        self.time_ok = np.zeros(size, dtype=bool)
        for i, name in enumerate(UNIT_NAMES, start=1):
            if name in units.UNITS:
                factor, dim = units.UNITS[name]
            else:
                param, dim = units.RELATIVE_UNITS[name]
                value = scope.params.get(param)
                if value is None or value.dim != dim:
                    continue
                factor = value.si
            self.factor[i] = factor
            self.dim_code[i] = {ANGLE: _ANGLE_CODE, LENGTH: _LENGTH_CODE, CYCLE: _CYCLE_CODE}.get(dim, _OTHER_CODE)
            self.bound[i] = units.MAX_MAGNITUDE.get(dim, np.inf)
            self.time_ok[i] = dim in (TIME, CYCLE)


class _KeyTable:
    """A motion's keys in order over its segments (KeyDecl nodes and KeyRuns): key
    ``k`` of all is ``decl(k)``; ``runs()`` the runs with the index of their first key."""

    def __init__(self, segments: list):
        self.segments = segments
        sizes = [len(s) if type(s) is KeyRun else 1 for s in segments]
        self.offsets = np.concatenate([[0], np.cumsum(sizes, dtype=np.int64)])
        self.count = int(self.offsets[-1])

    def runs(self):
        for offset, segment in zip(self.offsets.tolist(), self.segments):
            if type(segment) is KeyRun:
                yield offset, segment

    def locate(self, k: int):
        index = int(np.searchsorted(self.offsets, k, side="right")) - 1
        return self.segments[index], k - int(self.offsets[index])

    def decl(self, k: int) -> ast.KeyDecl:
        segment, local = self.locate(k)
        return segment.key(local) if type(segment) is KeyRun else segment

    def assignments_fail(self, skeleton: Skeleton, units_of: _UnitTable) -> np.ndarray:
        """Per key: whether the per-key path must check its assignments (always, for a
        KeyDecl node; for a run's key: a DOF set twice, an unknown joint or DOF, a
        value of the wrong kind, out of range or outside the DOF's limits). Keeps each
        run's SI values and names for :class:`KeyList`."""
        fails = np.ones(self.count, dtype=bool)
        self.si: dict[int, np.ndarray] = {}
        self.pair_names: dict[int, tuple[np.ndarray, list[str]]] = {}
        for offset, run in self.runs():
            n = len(run)
            per_key = np.diff(run.first)
            key_of = np.repeat(np.arange(n), per_key)
            pair = run.joints.astype(np.int64) * len(AXIS_NAMES) + run.axes
            unique, inverse = np.unique(pair, return_inverse=True)
            want = np.full(len(unique), -1, dtype=np.int8)  # -1: no such DOF
            lo = np.full(len(unique), np.nan)
            hi = np.full(len(unique), np.nan)
            names = []
            for i, p in enumerate(unique.tolist()):
                joint_name, axis = run.names[p // len(AXIS_NAMES)], AXIS_NAMES[p % len(AXIS_NAMES)]
                names.append(f"{joint_name}.{axis}")
                joint = skeleton.joint(joint_name)
                dof = joint.dof(axis) if joint is not None else None
                if dof is not None:
                    want[i] = _ANGLE_CODE if dof.kind == "rotation" else _LENGTH_CODE
                    lo[i], hi[i] = dof.limits
            u = run.units.astype(np.intp) + 1
            si = run.values * units_of.factor[u]
            with np.errstate(invalid="ignore", over="ignore"):
                good = (units_of.dim_code[u] == want[inverse]) & np.isfinite(si) & (np.abs(si) <= units_of.bound[u])
                good &= (lo[inverse] - 1e-9 <= si) & (si <= hi[inverse] + 1e-9)
            bad = np.zeros(n, dtype=bool)
            bad[key_of[~good]] = True
            if len(pair):  # a DOF set twice in one key
                combined = key_of * (len(run.names) * len(AXIS_NAMES)) + pair
                order = np.argsort(combined, kind="stable")
                twice = combined[order][1:] == combined[order][:-1]
                bad[key_of[order][1:][twice]] = True
            fails[offset : offset + n] = bad
            self.si[offset] = si
            self.pair_names[offset] = (inverse, names)
        return fails


class KeyList(Sequence):
    """A keyed motion's checked keys (:class:`~vhdsl.semantic.model.Key`), in order,
    built on first use: the keys of a run that passed every check from its columns,
    the others as the per-key path built them. ``times`` (K,) holds every key's time
    in seconds. Equal to a list of the same keys."""

    def __init__(self, table: _KeyTable, kept: np.ndarray, seconds: np.ndarray, built: dict):
        self.table, self.kept, self.times, self.built = table, kept, seconds, built
        self._list: list[Key] | None = None

    def __len__(self) -> int:
        return len(self.kept)

    def _build(self, j: int) -> Key:
        found = self.built.get(j)
        if found is not None:
            return found
        table = self.table
        k = int(self.kept[j])
        index = int(np.searchsorted(table.offsets, k, side="right")) - 1
        offset = int(table.offsets[index])
        run, local = table.segments[index], k - offset
        path = run.path
        a0, a1 = int(run.first[local]), int(run.first[local + 1])
        si = table.si[offset][a0:a1].tolist()
        inverse, names = table.pair_names[offset]
        spans = run.spans[a0:a1].tolist()
        key_names = [names[i] for i in inverse[a0:a1].tolist()]
        time0, time1 = run.time_spans[local].tolist()
        return Key(
            float(self.times[j]),
            dict(zip(key_names, si)),
            Span(path, int(run.starts[local]), int(run.ends[local])),
            Span(path, time0, time1),
            {name: Span(path, start, end) for name, (start, end) in zip(key_names, spans)},
        )

    def span(self, j: int) -> Span:
        """Key ``j``'s span (without building the key)."""
        found = self.built.get(j)
        if found is not None:
            return found.span
        run, local = self.table.locate(int(self.kept[j]))
        return Span(run.path, int(run.starts[local]), int(run.ends[local]))

    def tracks(self) -> dict[str, tuple[np.ndarray, np.ndarray]]:
        """Per "joint.dof" that a key sets: (times (n,) s, values (n,) SI) of the keys
        that set it, in key order — what the keys' ``values`` say, as arrays."""
        table = self.table
        position = np.full(table.count, -1, dtype=np.int64)
        position[self.kept] = np.arange(len(self.kept))
        slow = np.zeros(len(self.kept), dtype=bool)
        slow[list(self.built)] = True
        index: dict[str, int] = {}
        keys, names, values = [], [], []
        for offset, run in table.runs():
            j = position[offset + np.repeat(np.arange(len(run)), np.diff(run.first))]
            take = j >= 0
            take[take] = ~slow[j[take]]
            inverse, pair_names = table.pair_names[offset]
            ids = np.array([index.setdefault(name, len(index)) for name in pair_names], dtype=np.int64)
            keys.append(j[take])
            names.append(ids[inverse[take]])
            values.append(table.si[offset][take])
        for j in sorted(self.built):
            key_values = self.built[j].values
            keys.append(np.full(len(key_values), j, dtype=np.int64))
            names.append(np.array([index.setdefault(name, len(index)) for name in key_values], dtype=np.int64))
            values.append(np.array(list(key_values.values()), dtype=float))
        if not index:
            return {}
        keys, names, values = np.concatenate(keys), np.concatenate(names), np.concatenate(values)
        order = np.lexsort((keys, names))
        keys, names, values = keys[order], names[order], values[order]
        bounds = np.searchsorted(names, np.arange(len(index) + 1))
        return {name: (self.times[keys[bounds[i] : bounds[i + 1]]], values[bounds[i] : bounds[i + 1]]) for name, i in index.items()}

    def _all(self) -> list[Key]:
        if self._list is None:
            self._list = [self._build(j) for j in range(len(self.kept))]
        return self._list

    def __getitem__(self, index):
        if self._list is not None or isinstance(index, slice):
            return self._all()[index]
        if index < 0:
            index += len(self.kept)
        if not 0 <= index < len(self.kept):
            raise IndexError("key index out of range")
        return self._build(index)

    def __iter__(self):
        return iter(self._all())

    def __eq__(self, other) -> bool:
        if isinstance(other, (KeyList, list)):
            return list(self) == list(other)
        return NotImplemented

    __hash__ = None

    def __repr__(self) -> str:
        return f"KeyList({self._all()!r})"

    def __reduce__(self):
        return list, (self._all(),)
