"""Editor features over an :class:`~vhdsl.lsp.analysis.Analysis`, in byte offsets.

:func:`reference_at` finds the name under the cursor (a joint, DOF, segment, site,
skeleton or module) and what it refers to; :func:`hover`, :func:`definition`,
:func:`completion` and :func:`document_symbols` answer from it and from the checked
skeletons. The protocol layer (:mod:`.server`) converts offsets to positions.

A motion's simple keys may be stored as runs of columns (:class:`KeyRun`, built into
KeyDecl nodes only when ``items`` is read): nothing here reads a motion's ``items``.
Lookups build the one key under the cursor (:func:`motion_parts`), and the outline and
the folds read a run's columns, so no request builds a node per key of the file.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field

from vhdsl.semantic.model import Joint, Segment, Skeleton
from vhdsl.source import Span
from vhdsl.syntax import ast
from vhdsl.syntax.keys import UNIT_NAMES, KeyRun

from vhdsl.lsp.analysis import Analysis


@dataclass
class Reference:
    """The name at the cursor. ``kind``: "joint", "dof", "segment", "site",
    "skeleton", "motion" or "module"; ``name`` as written; ``span`` where it is
    written; ``skeleton`` the skeleton it belongs to (by name); ``joint`` the joint of a
    DOF; ``declaration`` True where the name is declared rather than used."""

    kind: str
    name: str
    span: Span
    skeleton: str | None = None
    joint: str | None = None
    declaration: bool = False


def _inside(span: Span, offset: int) -> bool:
    return span.start <= offset <= span.end


def reference_at(module: ast.Module | None, offset: int) -> Reference | None:
    """The name at byte ``offset`` of ``module``, if the cursor is on one."""
    if module is None:
        return None
    for item in module.items:
        if not (item.span.start <= offset <= item.span.end):
            continue
        if isinstance(item, ast.UseDecl):
            if _inside(item.target.span, offset):
                return Reference("module", item.target.value, item.target.span)
        elif isinstance(item, ast.SkeletonDecl):
            return _in_skeleton(item, offset)
        elif isinstance(item, ast.MotionDecl):
            return _in_motion(item, offset)
    return None


def _in_skeleton(decl: ast.SkeletonDecl, offset: int) -> Reference | None:
    skeleton = decl.name.value
    if _inside(decl.name.span, offset):
        return Reference("skeleton", skeleton, decl.name.span, skeleton, declaration=True)
    for item in decl.items:
        if not (item.span.start <= offset <= item.span.end):
            continue
        if isinstance(item, ast.MirrorDecl) and _inside(item.joint.span, offset):
            return Reference("joint", item.joint.value, item.joint.span, skeleton)
        if isinstance(item, ast.JointDecl):
            joint = item.name.value
            if _inside(item.name.span, offset):
                return Reference("joint", joint, item.name.span, skeleton, declaration=True)
            if item.parent is not None and _inside(item.parent.span, offset):
                return Reference("joint", item.parent.value, item.parent.span, skeleton)
            for part in item.items:
                if isinstance(part, ast.DofDecl):
                    for dof in part.dofs:
                        axis = Span(dof.span.path, dof.span.start, dof.span.start + 2)
                        if _inside(axis, offset):
                            return Reference("dof", dof.axis, axis, skeleton, joint, declaration=True)
                elif isinstance(part, ast.AtDecl) and isinstance(part.target, ast.EndRef):
                    segment = part.target.segment
                    if segment is not None and _inside(segment.span, offset):
                        return Reference("segment", segment.value, segment.span, skeleton)
                elif isinstance(part, ast.SegmentDecl):
                    if _inside(part.name.span, offset):
                        return Reference("segment", part.name.value, part.name.span, skeleton, joint, declaration=True)
                    for site in part.items:
                        if isinstance(site, ast.SiteDecl) and _inside(site.name.span, offset):
                            return Reference("site", site.name.value, site.name.span, skeleton, joint, declaration=True)
    return None


def motion_parts(decl: ast.MotionDecl, offset: int) -> list:
    """The items of ``decl`` whose span holds byte ``offset``, as nodes: of a run of
    keys, only the key at ``offset``, built alone (so a lookup in a motion of a
    thousand keys builds one key, not a thousand)."""
    out = []
    for item in ast.motion_items(decl):
        if type(item) is KeyRun:
            span = item.span
            if span.start <= offset <= span.end:
                index = int(item.starts.searchsorted(offset, "right")) - 1
                if index >= 0 and offset <= int(item.ends[index]):
                    out.append(item.key(index))
        elif item.span.start <= offset <= item.span.end:
            out.append(item)
    return out


def _in_motion(decl: ast.MotionDecl, offset: int) -> Reference | None:
    skeleton = decl.skeleton.value
    if _inside(decl.skeleton.span, offset):
        return Reference("skeleton", skeleton, decl.skeleton.span, skeleton)
    if _inside(decl.name.span, offset):
        return Reference("motion", decl.name.value, decl.name.span, skeleton, declaration=True)
    refs: list[ast.DofRef] = []
    for item in motion_parts(decl, offset):  # a reference is inside the item it is in
        if isinstance(item, ast.KeyDecl):
            refs.extend(a.target for a in item.assignments)
        elif isinstance(item, ast.ChannelsDecl):
            refs.extend(c.target for c in item.channels)
    for ref in refs:
        if _inside(ref.joint.span, offset):
            return Reference("joint", ref.joint.value, ref.joint.span, skeleton)
        axis = Span(ref.span.path, ref.span.end - 2, ref.span.end)
        if _inside(axis, offset):
            return Reference("dof", ref.dof, axis, skeleton, ref.joint.value)
    return None


# ---------------------------------------------------------------------- hover


def _num(value: float) -> str:
    text = f"{value:.4g}"
    return "0" if text == "-0" else text


def _vector(values) -> str:
    return "(" + ", ".join(_num(v) for v in values) + ")"


def _limits(dof) -> str:
    lo, hi = dof.limits
    if math.isinf(lo) and math.isinf(hi):
        return "unlimited"
    if dof.kind == "rotation":
        show = lambda v: "−∞" if v == -math.inf else "∞" if v == math.inf else f"{_num(math.degrees(v))}°"
    else:
        show = lambda v: "−∞" if v == -math.inf else "∞" if v == math.inf else f"{_num(v)} m"
    return f"{show(lo)} … {show(hi)}"


def _dof_line(joint: Joint, dof) -> str:
    kind = "rotation about" if dof.kind == "rotation" else "translation along"
    return f"`{joint.name}.{dof.name}` — {kind} {dof.name[1]}, limits {_limits(dof)}"


def _segment_text(segment: Segment) -> str:
    parts = [f"length {_num(segment.length)} m along {_vector(segment.direction)}"]
    if segment.mass is not None:
        parts.append(f"mass {_num(segment.mass)} kg")
    if segment.com is not None:
        parts.append(f"com {_num(segment.com)} of the length")
    if segment.gyration is not None:
        parts.append(f"gyration {_num(segment.gyration)} about {segment.gyration_about}")
    return ", ".join(parts)


def _joint_text(skeleton: Skeleton, joint: Joint) -> str:
    head = f"**joint `{joint.name}`** " + (f"of `{joint.parent}`" if joint.parent else "(root)") + f" · skeleton `{skeleton.name}`"
    lines = [head, ""]
    if joint.mirror_of is not None:
        lines.append(f"mirror image of `{joint.mirror_of}` (declared by `mirror`)")
    if joint.parent is None:
        lines.append(f"rest position {_vector(joint.offset)} m")
    else:
        how = {"end": "at the end of the parent's segment", "dh": "Denavit–Hartenberg", "vector": "offset"}.get(joint.placement, joint.placement)
        lines.append(f"rest offset {_vector(joint.offset)} m from `{joint.parent}` ({how})")
    if joint.dofs:
        lines.append("")
        lines.extend(f"- {_dof_line(joint, dof)}" for dof in joint.dofs)
    else:
        lines.append("no DOFs (fixed)")
    for segment in joint.segments:
        lines.append("")
        lines.append(f"segment `{segment.name}`: {_segment_text(segment)}")
    return "\n".join(lines)


def _find_segment(skeleton: Skeleton, name: str) -> tuple[Joint, Segment] | None:
    for joint in skeleton.joints:
        for segment in joint.segments:
            if segment.name == name:
                return joint, segment
    return None


def _find_site(skeleton: Skeleton, name: str):
    for joint in skeleton.joints:
        for segment in joint.segments:
            for site in segment.sites:
                if site.name == name:
                    return joint, segment, site
    return None


def _param(skeleton: Skeleton, name: str, value: float) -> str:
    """``height = 1.75 m``: a parameter's value in SI, angles in degrees."""
    from vhdsl.semantic.units import ANGLE, LENGTH, MASS, TIME

    kind = skeleton.param_kinds.get(name)
    if kind == ANGLE:
        return f"{name} = {_num(math.degrees(value))} deg"
    unit = {LENGTH: " m", MASS: " kg", TIME: " s"}.get(kind, "")
    return f"{name} = {_num(value)}{unit}"


def _declared(analysis: Analysis, span: Span) -> str:
    """"declared at `file:line`" for a span of any loaded file."""
    source = analysis.sources.get(span.path)
    if source is None:
        return ""
    line, _ = source.location(span.start)
    return f"\n\ndeclared at `{span.path}:{line}`"


def module_file(analysis: Analysis, name: str) -> str | None:
    """The display path of the file a ``use`` of ``name`` (a module name or a quoted
    path) loaded, if it loaded."""
    target = next((p for p in analysis.files if p.endswith(f"/{name.replace('.', '/')}.vh")), None)
    if target is None and name.endswith(".vh"):
        base = name.replace("\\", "/").rsplit("/", 1)[-1]
        target = next((p for p in analysis.files if analysis.file_of(p).name == base), None)
    return target


def _module_text(analysis: Analysis, name: str) -> str:
    """A used module: its file and the skeletons it declares."""
    target = module_file(analysis, name)
    text = f"**module** `{name}`"
    if target is None:
        return text + "\n\nnot loaded (see the diagnostics)"
    text += f"\n\n`{analysis.file_of(target)}`"
    module = analysis.modules.get(target)
    names = [item.name.value for item in module.items if isinstance(item, ast.SkeletonDecl)] if module else []
    if names:
        lines = []
        for name_ in names:
            skeleton = analysis.skeletons.get(name_)
            dofs = f" — {len(skeleton.joints)} joints, {sum(len(j.dofs) for j in skeleton.joints)} DOFs" if skeleton else ""
            lines.append(f"- skeleton `{name_}`{dofs}")
        text += "\n\n" + "\n".join(lines)
    else:
        text += "\n\nno skeletons"
    return text


# What each unit means, for hover: the SI factor comes from the units table.
_UNIT_NAMES = {
    "m": "metre", "cm": "centimetre", "mm": "millimetre", "in": "inch", "deg": "degree",
    "rad": "radian", "s": "second", "ms": "millisecond", "kg": "kilogram", "Hz": "hertz",
    "%": "per cent of the motion's cycle", "cycle": "motion cycle",
}


def unit_at(module: ast.Module | None, offset: int) -> tuple[str, Span] | None:
    """The unit written at ``offset`` (the unit word of a quantity or vector)."""
    if module is None:
        return None
    stack: list = [item for item in module.items if item.span.start <= offset <= item.span.end]
    while stack:
        node = stack.pop()
        unit = getattr(node, "unit", None)
        if isinstance(node, (ast.Quantity, ast.Vector, ast.Channel)) and isinstance(unit, str) and unit:
            data_end = node.span.end
            span = Span(node.span.path, data_end - len(unit.encode("utf-8")), data_end)
            if _inside(span, offset):
                return unit, span
        values = ast.node_dict(node).values() if type(node) is not ast.MotionDecl else (node.name, node.skeleton, motion_parts(node, offset))
        for value in values:
            children = value if isinstance(value, list) else (value,)
            for child in children:
                if isinstance(child, ast.Node) and child.span.start <= offset <= child.span.end:
                    stack.append(child)
    return None


def _unit_text(unit: str, skeleton: Skeleton | None) -> str:
    from vhdsl.semantic.units import KIND_NAMES, RELATIVE_UNITS, UNITS

    if unit in RELATIVE_UNITS:
        param, dim = RELATIVE_UNITS[unit]
        what = "body height" if unit == "H" else "body mass"
        text = f"**unit** `{unit}` — a fraction of the {what}: {KIND_NAMES[dim]}, the skeleton's `{param}` parameter times the number"
        if skeleton is not None and param in skeleton.params:
            text += f"\n\n1 {unit} = {_param(skeleton, param, skeleton.params[param]).split(' = ', 1)[1]} in `{skeleton.name}`"
        return text
    factor, dim = UNITS[unit]
    base = {"a length": "m", "an angle": "rad", "a time": "s", "a mass": "kg", "a frequency": "Hz", "a fraction of the cycle": "cycle"}[KIND_NAMES[dim]]
    text = f"**unit** `{unit}` — {_UNIT_NAMES.get(unit, unit)}, {KIND_NAMES[dim]}"
    if unit != base:
        text += f"\n\n1 {unit} = {factor:.10g} {base}"
    return text


def hover(analysis: Analysis, offset: int) -> tuple[str, Span] | None:
    """Markdown about the name or unit at ``offset`` and the span it covers."""
    ref = reference_at(analysis.module, offset)
    if ref is None:
        found = unit_at(analysis.module, offset)
        if found is None:
            return None
        unit, span = found
        return _unit_text(unit, _skeleton_around(analysis, offset)), span
    skeleton = analysis.skeletons.get(ref.skeleton) if ref.skeleton else None
    text = None
    if ref.kind == "module":
        text = _module_text(analysis, ref.name)
    elif skeleton is None:
        return None
    elif ref.kind == "skeleton":
        params = ", ".join(_param(skeleton, name, value) for name, value in skeleton.params.items())
        dofs = sum(len(j.dofs) for j in skeleton.joints)
        text = f"**skeleton** `{skeleton.name}" + (f"({params})" if params else "") + "`"
        text += f"\n\n{len(skeleton.joints)} joints, {dofs} DOFs, root `{skeleton.joints[0].name}`"
        if skeleton.table:
            text += f"\n\ntable `{skeleton.table}`"
        if skeleton.profile:
            text += f"\n\nprofile `{skeleton.profile}`"
        text += _declared(analysis, skeleton.name_span)
    elif ref.kind == "joint":
        joint = skeleton.joint(ref.name)
        text = _joint_text(skeleton, joint) + _declared(analysis, joint.mirror_span or joint.name_span) if joint else None
    elif ref.kind == "dof":
        joint = skeleton.joint(ref.joint)
        dof = joint.dof(ref.name) if joint else None
        if dof is not None:
            text = f"**DOF** {_dof_line(joint, dof)}\n\njoint `{joint.name}` of `{joint.parent or '-'}` · skeleton `{skeleton.name}`"
            text += _declared(analysis, dof.span)
    elif ref.kind == "segment":
        found = _find_segment(skeleton, ref.name)
        if found:
            joint, segment = found
            text = f"**segment `{segment.name}`** of joint `{joint.name}`\n\n{_segment_text(segment)}"
            if segment.sites:
                text += "\n\nsites: " + ", ".join(f"`{s.name}`" for s in segment.sites)
            text += _declared(analysis, segment.span)
    elif ref.kind == "site":
        found = _find_site(skeleton, ref.name)
        if found:
            joint, segment, site = found
            text = f"**site `{site.name}`** on segment `{segment.name}`\n\nat {_vector(site.offset)} m in the frame of joint `{joint.name}`"
    if text is None:
        return None
    return text, ref.span


def _skeleton_around(analysis: Analysis, offset: int) -> Skeleton | None:
    """The skeleton whose declaration, or whose motion, holds ``offset``."""
    for item in analysis.module.items if analysis.module else ():
        if item.span.start <= offset <= item.span.end:
            if isinstance(item, ast.SkeletonDecl):
                return analysis.skeletons.get(item.name.value)
            if isinstance(item, ast.MotionDecl):
                return analysis.skeletons.get(item.skeleton.value)
    return None


# ---------------------------------------------------------------------- definition


def definition(analysis: Analysis, offset: int) -> list[Span]:
    """Where the name at ``offset`` is declared (spans may be in other files)."""
    ref = reference_at(analysis.module, offset)
    if ref is None:
        return []
    if ref.kind == "module":
        target = module_file(analysis, ref.name)
        return [Span(target, 0, 0)] if target else []
    skeleton = analysis.skeletons.get(ref.skeleton) if ref.skeleton else None
    if skeleton is None:
        return []
    if ref.kind == "skeleton":
        return [skeleton.name_span]
    if ref.kind == "motion":
        return [ref.span]
    if ref.kind in ("joint", "dof"):
        joint = skeleton.joint(ref.name if ref.kind == "joint" else ref.joint)
        if joint is None:
            return []
        if ref.kind == "dof":
            dof = joint.dof(ref.name)
            return [dof.span] if dof else []
        spans = [joint.name_span]
        if joint.mirror_span is not None:
            spans.append(joint.mirror_span)
        return spans
    if ref.kind == "segment":
        found = _find_segment(skeleton, ref.name)
        return [_name_span(analysis, found[1].span, ast.SegmentDecl) or found[1].span] if found else []
    if ref.kind == "site":
        found = _find_site(skeleton, ref.name)
        return [_name_span(analysis, found[2].span, ast.SiteDecl) or found[2].span] if found else []
    return []


def _name_span(analysis: Analysis, span: Span, cls) -> Span | None:
    """The name of the declaration of type ``cls`` whose span is ``span``."""
    module = analysis.modules.get(span.path)
    if module is None:
        return None
    stack = list(module.items)
    while stack:
        node = stack.pop()
        if isinstance(node, cls) and node.span.start == span.start:
            return node.name.span
        if not isinstance(node, ast.MotionDecl):  # segments and sites are never in motions
            stack.extend(getattr(node, "items", []))
    return None


# ---------------------------------------------------------------------- completion


@dataclass
class Completion:
    """One completion: ``label`` to insert, ``kind`` "joint" or "dof", ``detail``."""

    label: str
    kind: str
    detail: str = ""
    sort: str = field(default="")


_MOTION = re.compile(rb"\bmotion\s+[A-Za-z_]\w*\s+of\s+([A-Za-z_]\w*)\s*\{")
_OPEN_KEY = re.compile(rb"\bkey\b[^{}]*\{[^{}]*$")
_OPEN_CHANNELS = re.compile(rb"\bchannels\b([^{};]*)$")
_OTHER_STATEMENT = re.compile(rb"\b(?:duration|loop|once|interpolate|key|rate|frames)\b")
_PREFIX = re.compile(r"(?:([A-Za-z_]\w*)\s*\.\s*)?([A-Za-z_]\w*)?$")


def completion_context(text: str, offset: int, found=None) -> tuple[str, str | None, str] | None:
    """(skeleton name, joint or None, typed prefix) when byte ``offset`` of ``text`` is
    where a DOF reference goes — inside a key body or a channels list of a motion —
    else None. Reads the text, not the AST: while typing, the file rarely parses."""
    from vhdsl.syntax.lexer import scan_trivia

    found = found if found is not None else scan_trivia(text.encode("utf-8"))  # ``found``: the text's trivia, if known
    code = found.code(offset)
    # Every search below reads only what it can match (the last motion header, the
    # text after the last brace or separator): a keystroke at the end of a big file
    # costs what one near its start does.
    motion, at = None, code.rfind(b"motion")
    while at >= 0 and motion is None:
        motion = _MOTION.match(code, at)
        at = code.rfind(b"motion", 0, at)
    if motion is None:
        return None
    body = code[motion.end() :]
    opened = body.count(b"{") - body.count(b"{|")
    closed = body.count(b"}") - body.count(b"|}")
    if closed > opened:
        return None  # the motion ends before the cursor
    statement = body[max(body.rfind(b"{"), body.rfind(b"}"), body.rfind(b";")) + 1 :]
    channels = _OPEN_CHANNELS.search(statement)  # `channels` and no `{`, `}`, `;` after it
    in_channels = channels is not None and not _OTHER_STATEMENT.search(channels.group(1))
    if not (_OPEN_KEY.search(body, body.rfind(b"}") + 1) or in_channels):  # a key's `{`, no `}` after
        return None
    piece = body[max(body.rfind(b"{"), body.rfind(b";"), body.rfind(b",")) + 1 :].decode("utf-8", errors="replace")
    if "=" in piece:
        return None  # typing a value, not a name
    found = _PREFIX.search(piece)
    return motion.group(1).decode(), found.group(1), found.group(2) or ""


def declarations_only(text: str) -> str:
    """The `use` lines and the complete `skeleton { ... }` blocks of ``text``: what
    completion needs, taken from a document that does not parse as a whole."""
    from vhdsl.syntax.lexer import scan_trivia

    code = scan_trivia(text.encode("utf-8")).code()
    parts = [m.group(0) for m in re.finditer(rb'(?m)^\s*use\s+(?:"[^"\n]*"|[A-Za-z_][\w.]*)', code)]
    for match in re.finditer(rb"\bskeleton\b", code):
        depth, end = 0, None
        for i in range(match.end(), len(code)):
            if code[i] == 0x7B:
                depth += 1
            elif code[i] == 0x7D:
                depth -= 1
                if depth == 0:
                    end = i + 1
                    break
        if end is not None:
            parts.append(code[match.start() : end])
    return b"\n".join(parts).decode("utf-8", errors="replace") + "\n"


def completion(analysis: Analysis | None, text: str, offset: int, found=None) -> list[Completion]:
    """Joint names, or after ``joint.`` that joint's DOF names, for the motion's
    skeleton; ``analysis`` supplies the skeletons (the latest one that had them);
    ``found`` the text's trivia when the caller has it."""
    where = completion_context(text, offset, found)
    if where is None or analysis is None:
        return []
    skeleton_name, joint_name, prefix = where
    skeleton = analysis.skeletons.get(skeleton_name)
    if skeleton is None:
        return []
    if joint_name is not None:
        joint = skeleton.joint(joint_name)
        if joint is None:
            return []
        return [
            Completion(d.name, "dof", f"{d.kind}, {_limits(d)}", f"{i:03d}")
            for i, d in enumerate(joint.dofs)
            if d.name.startswith(prefix)
        ]
    return [
        Completion(j.name, "joint", f"joint of `{j.parent}`" if j.parent else "root joint", f"{i:03d}")
        for i, j in enumerate(skeleton.joints)
        if j.dofs and j.name.startswith(prefix)
    ]


# ---------------------------------------------------------------------- symbols


@dataclass
class Symbol:
    """One outline entry: ``kind`` "skeleton", "joint", "segment", "site", "mirror",
    "motion", "key" or "frames"; ``span`` the whole declaration, ``name_span`` the
    part to select; ``children`` nested entries."""

    name: str
    kind: str
    span: Span
    name_span: Span
    detail: str = ""
    children: list["Symbol"] = field(default_factory=list)


def document_symbols(module: ast.Module | None, text_of) -> list[Symbol]:
    """The outline of ``module``: skeletons > joints > segments > sites, and
    motions > keys. ``text_of(node)`` prints an expression (for key times)."""
    if module is None:
        return []
    out: list[Symbol] = []
    for item in module.items:
        if isinstance(item, ast.SkeletonDecl):
            skeleton = Symbol(item.name.value, "skeleton", item.span, item.name.span)
            for part in item.items:
                if isinstance(part, ast.JointDecl):
                    skeleton.children.append(_joint_symbol(part))
                elif isinstance(part, ast.MirrorDecl):
                    skeleton.children.append(Symbol(f"mirror {part.joint.value}", "mirror", part.span, part.joint.span))
            out.append(skeleton)
        elif isinstance(item, ast.MotionDecl):
            motion = Symbol(item.name.value, "motion", item.span, item.name.span, f"of {item.skeleton.value}")
            for part in ast.motion_items(item):
                if type(part) is KeyRun:
                    motion.children.extend(_run_symbols(part))
                elif isinstance(part, ast.KeyDecl):
                    time = Span(part.span.path, part.time.span.start, part.time.span.end)
                    count = len(part.assignments)
                    motion.children.append(
                        Symbol(f"key {text_of(part.time)}", "key", part.span, time, f"{count} value{'s' if count != 1 else ''}")
                    )
                elif isinstance(part, ast.FramesDecl):
                    rows, columns = part.values.shape if part.values.size else (0, 0)
                    motion.children.append(Symbol("frames", "frames", part.span, part.span, f"{rows} × {columns}"))
            out.append(motion)
    return out


_NUMBER = re.compile(r"(\d+(\.\d*)?|\.\d+)([eE][+-]?\d+)?")  # the grammar's NUMBER


def _run_symbols(run: KeyRun) -> list[Symbol]:
    """The outline entries of a run's keys, from its columns: what the KeyDecl nodes
    give (the key time as the formatter prints it: the number as written and its unit;
    a run's times are never expressions)."""
    text, base, path, number = run.text, run.base, run.path, _NUMBER.match
    out = []
    first = run.first.tolist()
    for k, (start, end, (t0, t1), unit) in enumerate(zip(run.starts.tolist(), run.ends.tolist(), run.time_spans.tolist(), run.time_units.tolist())):
        written = number(text, t0 - base).group()
        count = first[k + 1] - first[k]
        name = f"key {written} {UNIT_NAMES[unit]}" if unit >= 0 else f"key {written}"
        out.append(Symbol(name, "key", Span(path, start, end), Span(path, t0, t1), f"{count} value{'s' if count != 1 else ''}"))
    return out


def _joint_symbol(decl: ast.JointDecl) -> Symbol:
    dofs = [d.axis for part in decl.items if isinstance(part, ast.DofDecl) for d in part.dofs]
    parent = f"of {decl.parent.value}" if decl.parent else "root"
    joint = Symbol(decl.name.value, "joint", decl.span, decl.name.span, f"{parent}; dof {' '.join(dofs)}" if dofs else parent)
    for part in decl.items:
        if isinstance(part, ast.SegmentDecl):
            segment = Symbol(part.name.value, "segment", part.span, part.name.span)
            for site in part.items:
                if isinstance(site, ast.SiteDecl):
                    segment.children.append(Symbol(site.name.value, "site", site.span, site.name.span))
            joint.children.append(segment)
    return joint


# ---------------------------------------------------------------------- folding


@dataclass
class Fold:
    """A foldable range: 0-based ``start`` and ``end`` lines, ``kind`` "region" or
    "comment"."""

    start: int
    end: int
    kind: str = "region"


_FOLDED = (ast.SkeletonDecl, ast.JointDecl, ast.SegmentDecl, ast.MotionDecl, ast.KeyDecl, ast.FramesDecl)


def folding_ranges(module: ast.Module | None, source) -> list[Fold]:
    """Blocks that span lines (skeletons, joints, segments, motions, keys, frame
    tables), block comments over several lines and runs of ``//`` lines. One walk of
    the declarations and one of the comments: linear in the file."""
    from vhdsl.syntax.lexer import trivia

    out: list[Fold] = []
    line = source.line_index
    stack = list(module.items) if module is not None else []
    while stack:
        node = stack.pop()
        if type(node) is KeyRun:  # its keys' folds from its columns
            for start, end in zip(node.starts.tolist(), node.ends.tolist()):
                first, last = line(start), line(max(start, end - 1))
                if last > first:
                    out.append(Fold(first, last))
        elif isinstance(node, _FOLDED):
            first, last = line(node.span.start), line(max(node.span.start, node.span.end - 1))
            if last > first:
                out.append(Fold(first, last))
            children = ast.motion_items(node) if type(node) is ast.MotionDecl else getattr(node, "items", ())
            stack.extend(child for child in children if type(child) is KeyRun or isinstance(child, _FOLDED))
    run: list[int] = []  # the lines of a run of `//` comments, each on its own line
    for comment in trivia(source).comments:
        first, last = line(comment.start), line(max(comment.start, comment.end - 1))
        if not comment.is_line:
            if last > first:
                out.append(Fold(first, last, "comment"))
            continue
        own_line = not source.data[source.line_starts[first] : comment.start].strip()
        if own_line and run and run[-1] == first - 1:
            run.append(first)
            continue
        if len(run) > 1:
            out.append(Fold(run[0], run[-1], "comment"))
        run = [first] if own_line else []
    if len(run) > 1:
        out.append(Fold(run[0], run[-1], "comment"))
    return sorted(out, key=lambda f: (f.start, -f.end))


# ---------------------------------------------------------------------- code actions

_SUGGESTION = re.compile(r"did you mean ((?:`[^`]+`(?:, | or )?)+)\?")


def suggestions(message: str) -> list[str]:
    """The names a diagnostic's "did you mean" help offers, best first."""
    found = _SUGGESTION.search(message)
    return re.findall(r"`([^`]+)`", found.group(1)) if found else []
