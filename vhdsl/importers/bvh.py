"""BVH (Biovision Hierarchy) -> a .vh module: one skeleton and one dense motion.

The reader is strict: every way a file can break what BVH says about itself is a
diagnostic at the .bvh file's own line and column (VH601-VH613), and nothing is
dropped, padded or guessed silently.

How a BVH file maps to vhdsl (docs/cli.md#vhc-import has the user's version):

* each ``ROOT``/``JOINT`` becomes a joint placed ``at`` its ``OFFSET`` (the numbers as
  written, in the chosen length unit) whose DOFs are its ``CHANNELS`` **in the file's
  order**: ``Zrotation Xrotation Yrotation`` is ``dof rz, rx, ry``. BVH's rotation
  channels compose as R = R1·R2·R3 about the joint's own (moving) axes, which is what
  vhdsl's written order means, so no Euler angle is ever re-decomposed;
* BVH readers apply a joint's position channels before its rotations and let them
  *replace* the OFFSET (Blender, bvhio and the CMU files agree: walk01.bvh's root has
  ``OFFSET 0 103.511 0`` and ``Yposition`` ≈ 103.511). vhdsl's translation DOFs add to
  the rest offset, so a position column is written as channel − offset on that axis
  (unchanged text where the offset is 0), and translations are listed before rotations
  when a file puts them after;
* an ``End Site`` becomes a segment of its joint, from the joint to the end site, with
  a site at its end (``<joint>_end`` / ``<joint>_tip``); a leaf joint without one has
  neither;
* a name that is not a vhdsl name (``mixamorig:Hips``, spaces, dots, a leading digit, a
  duplicate) is sanitised and keeps the original with ``original "..."``;
* the frame table holds the file's numbers as written (degrees, and the chosen length
  unit for positions), and ``rate 1 / FRAME_TIME s`` keeps the frame time exact.

Two products from one read: :func:`read` builds the AST with spans into the .bvh (for
`vhc check|compile|fk|info|lint x.bvh`), :func:`to_text` writes the same module as the
canonical .vh text `vhc fmt` would print (for `vhc import`); a test holds the two to
the same AST.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field

import numpy as np

from vhdsl.diagnostics import Diagnostic, Label, diagnostic
from vhdsl.source import SourceFile, Span
from vhdsl.syntax import ast
from vhdsl.syntax.frames import values_per_line

SUFFIXES = (".bvh",)

#: BVH channel name (lower case) -> vhdsl DOF.
CHANNEL_DOFS = {
    "xposition": "tx",
    "yposition": "ty",
    "zposition": "tz",
    "xrotation": "rx",
    "yrotation": "ry",
    "zrotation": "rz",
}
#: vhdsl DOF -> the BVH channel name exporters write.
DOF_CHANNELS = {dof: name.capitalize() for name, dof in CHANNEL_DOFS.items()}

UNITS = {"cm": 0.01, "mm": 0.001, "m": 1.0, "in": 0.0254}
STATURE_RANGE = (0.5, 3.0)  # metres: outside it, the unit is probably wrong
_NUMBER = re.compile(r"[+-]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?")
_NAME_CHAR = re.compile(r"[^A-Za-z0-9_]")
_TOKEN = re.compile(r"[{}]|[^\s{}]+")


class BvhError(Exception):
    """Abandons the read at the first structural problem (one diagnostic)."""

    def __init__(self, diagnostic: Diagnostic):
        self.diagnostic = diagnostic


@dataclass
class Token:
    text: str
    start: int  # character offsets into the text
    end: int


@dataclass
class BvhJoint:
    """One ROOT/JOINT as read: ``name`` as written; ``offset_text`` the three numbers as
    written; ``channels`` [(dof, span)] in file order; ``end_site`` the End Site's
    (numbers as written, values, span) or None; spans into the .bvh."""

    name: str
    parent: int
    span: Span
    name_span: Span
    offset_text: list[str]
    offset_spans: list[Span]
    offset: np.ndarray
    channels: list[tuple[str, Span]] = field(default_factory=list)
    end_site: tuple[list[str], np.ndarray, Span, list[Span]] | None = None
    vh_name: str = ""


@dataclass
class BvhFile:
    """A whole file: ``joints`` in file order (parents first); ``values`` (rows,
    channels) as written; ``tokens`` the frame table's number texts (flat), kept only
    for :func:`to_text`; the header's frame count and frame time with their spans."""

    joints: list[BvhJoint]
    hierarchy_span: Span
    motion_span: Span | None = None
    frame_count: int = 0
    frame_count_span: Span | None = None
    frame_time: float = 0.0
    frame_time_text: str = ""
    frame_time_span: Span | None = None
    values: np.ndarray | None = None
    body: bytes = b""
    body_span: Span | None = None
    single_frame: bool = False


# ----------------------------------------------------------------------------- reading


class _Reader:
    def __init__(self, source: SourceFile, options):
        self.source = source
        self.options = options
        self.text = source.text
        self.diagnostics: list[Diagnostic] = []
        self.opened: list[Span] = []  # the `{` of every block still open

    def span(self, start: int, end: int) -> Span:
        return self.source.span(start, end)

    def fail(self, code: str, message: str, start: int, end: int, **kw):
        raise BvhError(diagnostic(code, message, self.span(start, end), **kw))

    # -- hierarchy
    def read(self) -> BvhFile:
        text = self.text
        tokens = self.header_tokens()
        if not tokens or tokens[0].text.upper() != "HIERARCHY":
            where = tokens[0] if tokens else Token("", 0, 0)
            self.fail("VH612", "a BVH file starts with `HIERARCHY`", where.start, where.end, label="expected HIERARCHY here", help="check that this is a BVH file")
        self.pos = 1
        self.tokens = tokens
        joints: list[BvhJoint] = []
        if self.pos >= len(tokens) or tokens[self.pos].text.upper() != "ROOT":
            where = tokens[self.pos] if self.pos < len(tokens) else Token("", len(text), len(text))
            self.fail("VH612", "the hierarchy must begin with `ROOT` and its name", where.start, where.end, label="expected ROOT", help="a BVH hierarchy is `ROOT name { OFFSET x y z CHANNELS n ... }`")
        self.joint(joints, -1)
        # After the root's block: MOTION (a second ROOT is not supported).
        if self.pos < len(tokens):
            extra = tokens[self.pos]
            if extra.text.upper() == "ROOT":
                self.fail("VH601", "this file has a second `ROOT`; vhc reads one skeleton per BVH file", extra.start, extra.end, label="second root", help="split the file into one BVH file per figure")
            if extra.text == "}":
                self.fail("VH602", "this `}` closes nothing", extra.start, extra.end, label="one `}` too many", help="remove it, or find the `{` that is missing before it")
            if extra.text.upper() != "MOTION":
                self.fail("VH601", f"expected `MOTION` after the hierarchy, found `{extra.text[:30]}`", extra.start, extra.end, label="expected MOTION", help="the hierarchy ends with the root's `}` and is followed by `MOTION`")
        bvh = BvhFile(joints, self.span(tokens[0].start, tokens[0].end))
        self.motion(bvh)
        return bvh

    def header_tokens(self) -> list[Token]:
        """Tokens up to and including the first `MOTION` word (the hierarchy is small)."""
        text = self.text
        match = re.search(r"(?m)^[ \t]*MOTION\b", text)
        self.motion_at = match.start() + (len(match.group()) - 6) if match else None
        end = self.motion_at + 6 if match else len(text)
        return [Token(m.group(), m.start(), m.end()) for m in _TOKEN.finditer(text, 0, end)]

    def next(self, what: str) -> Token:
        if self.pos >= len(self.tokens):
            end = len(self.text.rstrip())
            self.fail(
                "VH602",
                f"the file ends before this block is closed (expected {what})",
                end,
                end,
                label="the file ends here",
                labels=self.open_labels(),
                help="close every `{` with `}`; a file cut short also lacks its MOTION section",
            )
        token = self.tokens[self.pos]
        self.pos += 1
        return token

    def open_labels(self):
        return [Label(span, "opened here") for span in self.opened[-1:]]

    def expect(self, word: str) -> Token:
        token = self.next(f"`{word}`")
        if token.text.upper() != word.upper() if word.isalpha() else token.text != word:
            if token.text.upper() == "MOTION" and word == "}":
                self.fail("VH602", "`MOTION` comes before this joint's block is closed", token.start, token.end, label="expected `}` first", help="add the missing `}`", labels=self.open_labels())
            self.fail("VH601", f"expected `{word}`, found `{token.text[:30]}`", token.start, token.end, label=f"expected {word}", help=_HINTS.get(word, "see the BVH layout: ROOT/JOINT name { OFFSET x y z CHANNELS n ... }"))
        return token

    def number(self, what: str) -> tuple[str, float, Span]:
        token = self.next(what)
        if not _NUMBER.fullmatch(token.text):
            code = "VH601" if token.text in "{}" or token.text.isalpha() and token.text.upper() in _KEYWORDS else "VH608"
            self.fail(code, f"{what} must be a number, not `{token.text[:30]}`", token.start, token.end, label="not a number", help="OFFSET takes three decimal numbers: `OFFSET 0 12.5 -3`")
        return token.text, float(token.text), self.span(token.start, token.end)

    def name_after(self, keyword: Token) -> tuple[str, Span]:
        """A ROOT/JOINT name is the rest of its line (names may hold spaces), without
        a `{` that ends the line."""
        text = self.text
        line_end = text.find("\n", keyword.end)
        line_end = len(text) if line_end < 0 else line_end
        start = keyword.end
        while start < line_end and text[start] in " \t":
            start += 1
        end = line_end
        while end > start and text[end - 1] in " \t\r":
            end -= 1
        if end > start and text[end - 1] == "{":
            end -= 1
            while end > start and text[end - 1] in " \t":
                end -= 1
        if end <= start:
            self.fail("VH601", f"`{keyword.text}` needs a name", keyword.start, keyword.end, label="no name", help=f"write `{keyword.text} Hips`")
        # Skip the tokens of the name (a trailing `{` stays for expect("{")).
        while self.pos < len(self.tokens) and self.tokens[self.pos].start < end:
            self.pos += 1
        return text[start:end], self.span(start, end)

    def joint(self, joints: list[BvhJoint], parent: int) -> None:
        keyword = self.tokens[self.pos]
        self.pos += 1
        name, name_span = self.name_after(keyword)
        brace = self.expect("{")
        self.opened.append(self.span(brace.start, brace.end))
        self.expect("OFFSET")
        offset = [self.number("an OFFSET value") for _ in range(3)]
        joint = BvhJoint(
            name, parent, Span(self.source.path, 0, 0), name_span, [o[0] for o in offset], [o[2] for o in offset], np.array([o[1] for o in offset])
        )
        index = len(joints)
        joints.append(joint)
        token = self.tokens[self.pos] if self.pos < len(self.tokens) else None
        if token is not None and token.text.upper() == "CHANNELS":
            self.channels(joint)
        while True:
            token = self.next("`JOINT`, `End Site` or `}`")
            word = token.text.upper()
            if word == "JOINT":
                self.pos -= 1
                self.joint(joints, index)
            elif word == "END":
                site = self.expect("Site")
                brace = self.expect("{")
                self.expect("OFFSET")
                numbers = [self.number("an End Site OFFSET value") for _ in range(3)]
                close = self.expect("}")
                if joint.end_site is not None:
                    self.fail("VH601", f"joint `{name}` has a second End Site", token.start, site.end, label="second End Site", help="a joint has at most one End Site")
                joint.end_site = ([n[0] for n in numbers], np.array([n[1] for n in numbers]), self.span(token.start, close.end), [n[2] for n in numbers])
                del brace
            elif token.text == "}":
                joint.span = self.span(keyword.start, token.end)
                self.opened.pop()
                return
            elif word == "CHANNELS":
                self.fail("VH601", "CHANNELS must come right after the joint's OFFSET", token.start, token.end, label="out of place", help="write `OFFSET x y z` then `CHANNELS n ...` at the start of the joint")
            elif word == "MOTION":
                self.fail("VH602", "`MOTION` comes before this block is closed", token.start, token.end, label="expected `}` first", labels=self.open_labels(), help="close every `{` of the hierarchy with `}` before MOTION")
            else:
                self.fail("VH601", f"expected `JOINT`, `End Site` or `}}`, found `{token.text[:30]}`", token.start, token.end, label="unexpected", help="a joint's block holds its OFFSET, CHANNELS, child JOINTs and an optional End Site")

    def channels(self, joint: BvhJoint) -> None:
        keyword = self.next("`CHANNELS`")
        count_token = self.next("the number of channels")
        if not re.fullmatch(r"\d+", count_token.text):
            self.fail("VH604", f"CHANNELS must be followed by how many channels there are, not `{count_token.text[:30]}`", count_token.start, count_token.end, label="expected a count", help="write e.g. `CHANNELS 3 Zrotation Xrotation Yrotation`")
        count = int(count_token.text)
        names: list[Token] = []
        while self.pos < len(self.tokens) and self.tokens[self.pos].text.lower() in CHANNEL_DOFS:
            names.append(self.tokens[self.pos])
            self.pos += 1
        if self.pos < len(self.tokens) and len(names) < count:
            odd = self.tokens[self.pos]
            if odd.text not in "{}" and odd.text.upper() not in _KEYWORDS:
                self.fail(
                    "VH603",
                    f"`{odd.text[:30]}` is not a BVH channel",
                    odd.start,
                    odd.end,
                    label="unknown channel",
                    help="channels are Xposition, Yposition, Zposition, Xrotation, Yrotation and Zrotation",
                )
        if len(names) != count:
            last = names[-1] if names else count_token
            self.fail(
                "VH604",
                f"CHANNELS says {count} but lists {len(names)}",
                count_token.start,
                count_token.end,
                label=f"{count} channels announced",
                labels=[Label(self.span(keyword.start, last.end), f"{len(names)} listed")],
                help="make the count equal to the channel names that follow it",
            )
        seen: dict[str, Token] = {}
        for token in names:
            dof = CHANNEL_DOFS[token.text.lower()]
            if dof in seen:
                self.fail(
                    "VH611",
                    f"joint `{joint.name}` lists `{token.text}` twice",
                    token.start,
                    token.end,
                    label="again here",
                    labels=[Label(self.span(seen[dof].start, seen[dof].end), "first here")],
                    help="a joint has each channel at most once",
                )
            seen[dof] = token
            joint.channels.append((dof, self.span(token.start, token.end)))

    # -- motion
    def motion(self, bvh: BvhFile) -> None:
        text = self.text
        if self.motion_at is None:
            end = len(text.rstrip())
            self.fail("VH605", "this BVH file has no `MOTION` section", end, end, label="the file ends here", help="a BVH file is the hierarchy followed by `MOTION`, `Frames: N`, `Frame Time: T` and N rows")
        bvh.motion_span = self.span(self.motion_at, self.motion_at + 6)
        after = self.motion_at + 6
        frames = re.compile(r"\s*Frames[ \t]*:[ \t]*([^\n]*?)[ \t\r]*(?:\n|$)", re.I).match(text, after)
        if frames is None:
            self.fail("VH605", "`MOTION` must be followed by `Frames: N`", self.motion_at, after, label="no frame count after this", help="write `Frames: 120` on the line after MOTION")
        count_text = frames.group(1)
        count_start = frames.start(1)
        if not re.fullmatch(r"\d+", count_text):
            self.fail("VH608", f"the frame count must be a whole number, not `{count_text[:30]}`", count_start, count_start + len(count_text), label="not a count", help="write `Frames: 120`")
        bvh.frame_count = int(count_text)
        bvh.frame_count_span = self.span(count_start, count_start + len(count_text))
        time = re.compile(r"\s*Frame[ \t]+Time[ \t]*:[ \t]*([^\n]*?)[ \t\r]*(?:\n|$)", re.I).match(text, frames.end())
        if time is None:
            self.fail("VH609", "`Frames:` must be followed by `Frame Time: T`", count_start, count_start + len(count_text), label="no frame time after this", help="write `Frame Time: 0.0083333` (seconds per frame) on the next line")
        time_text, time_start = time.group(1), time.start(1)
        time_span = (time_start, time_start + len(time_text))
        if not _NUMBER.fullmatch(time_text):
            self.fail("VH608", f"the frame time must be a number of seconds, not `{time_text[:30]}`", *time_span, label="not a number", help="write `Frame Time: 0.0083333`")
        frame_time = float(time_text)
        if frame_time <= 0:
            self.fail("VH609", f"the frame time must be positive, not {time_text}", *time_span, label="not a positive time", help="write the seconds between two frames, e.g. 0.0083333 for 120 fps")
        bvh.frame_time, bvh.frame_time_text, bvh.frame_time_span = frame_time, time_text.lstrip("+"), self.span(*time_span)
        body_char = time.end()
        body_byte = self.source.char_to_byte(body_char)
        bvh.body = self.source.data[body_byte:]
        bvh.body_span = Span(self.source.path, body_byte, len(self.source.data))
        self.rows(bvh, body_byte)

    def rows(self, bvh: BvhFile, offset: int) -> None:
        body = bvh.body
        columns = sum(len(j.channels) for j in bvh.joints)
        flat, problem = _numbers(body)
        if problem is not None:
            start, end, word = problem
            self.fail_bytes("VH608", f"frame values must be numbers, not `{word[:30]}`", offset + start, offset + end, label="not a number", help="every row holds one decimal number per channel")
        counts, line_starts = values_per_line(body)
        rows = len(counts)
        bad = np.flatnonzero(counts != columns)
        if bad.size:
            row = int(bad[0])
            start = offset + int(line_starts[row])
            line_end = body.find(b"\n", int(line_starts[row]))
            end = offset + (len(body) if line_end < 0 else line_end)
            while end > start and self.source.data[end - 1] in b" \t\r":
                end -= 1
            first = offset + len(body) - len(body.lstrip())
            self.fail_bytes(
                "VH607",
                f"frame {row} has {int(counts[row])} values, but the hierarchy declares {columns} channels",
                start + _leading_space(self.source.data, start, end),
                end,
                label=f"expected {columns} values",
                help="every row holds one value per channel, in the order the hierarchy lists them",
                labels=[Label(Span(self.source.path, first, first), "frame 0 starts here")] if row else [],
            )
        if rows != bvh.frame_count:
            message = f"the header says {bvh.frame_count} frames, but {rows} rows follow"
            if self.options.lenient:
                self.diagnostics.append(
                    diagnostic(
                        "VH606",
                        message + f"; reading all {rows} (--lenient)",
                        bvh.frame_count_span,
                        label=f"{rows} rows follow",
                        severity=_warning(),
                        help=f"correct the header to `Frames: {rows}`",
                    )
                )
            else:
                self.diagnostics.append(
                    diagnostic(
                        "VH606",
                        message,
                        bvh.frame_count_span,
                        label=f"{rows} rows follow",
                        help=f"correct the header to `Frames: {rows}`, or import with --lenient to read the {rows} rows with a warning",
                    )
                )
                raise BvhError(self.diagnostics.pop())
        bvh.values = flat.reshape(rows, columns) if columns else np.zeros((rows, 0))

    def fail_bytes(self, code, message, start, end, **kw):
        raise BvhError(diagnostic(code, message, Span(self.source.path, start, end), **kw))


def _leading_space(data: bytes, start: int, end: int) -> int:
    n = 0
    while start + n < end and data[start + n] in b" \t":
        n += 1
    return n


def _warning():
    from vhdsl.diagnostics import Severity

    return Severity.WARNING


_HINTS = {
    "{": "a joint's name is followed by `{` (on the same or the next line)",
    "}": "close the block with `}`",
    "OFFSET": "every joint and End Site starts with `OFFSET x y z`",
    "Site": "write `End Site`",
}
_KEYWORDS = {"ROOT", "JOINT", "END", "SITE", "OFFSET", "CHANNELS", "MOTION", "HIERARCHY"}


def _numbers(body: bytes) -> tuple[np.ndarray, tuple[int, int, str] | None]:
    """Every number of the frame rows, in one numpy call; on failure, the first token
    that is not a plain finite decimal (start, end, text), found by a scan."""
    try:
        flat = np.array(body.split(), dtype=np.float64)
    except ValueError:
        flat = None
    if flat is not None and b"_" not in body and np.isfinite(flat).all():
        return flat, None
    for match in re.finditer(rb"\S+", body):
        word = match.group()
        if not _NUMBER.fullmatch(word.decode("ascii", errors="replace")):
            return np.empty(0), (match.start(), match.end(), word.decode("utf-8", errors="replace"))
    return np.empty(0), (0, 0, "?")


# ----------------------------------------------------------------------------- names


def sanitise(name: str) -> str:
    """A vhdsl name for ``name``: every other character becomes `_`, and a name that
    starts with a digit gets a leading `_`."""
    out = _NAME_CHAR.sub("_", name) or "_"
    return "_" + out if out[0].isdigit() else out


class _Names:
    """Allocates unique vhdsl names in one namespace (a skeleton's joints, segments
    and sites share one)."""

    def __init__(self):
        self.taken: set[str] = set()

    def take(self, wanted: str) -> str:
        name, n = wanted, 2
        while name in self.taken:
            name, n = f"{wanted}_{n}", n + 1
        self.taken.add(name)
        return name


def _skeleton_name(path: str) -> tuple[str, str]:
    """(skeleton name, motion name) from the file's stem: `walk01.bvh` -> Walk01, walk01."""
    stem = re.sub(r"\.bvh$", "", path.replace("\\", "/").rsplit("/", 1)[-1], flags=re.I) or "figure"
    base = sanitise(stem)
    if base.startswith("_"):
        base = "bvh" + base
    return base[0].upper() + base[1:], base[0].lower() + base[1:]


# ----------------------------------------------------------------------------- the module


@dataclass
class _Plan:
    """What both products write: names, DOF order, columns and their texts."""

    bvh: BvhFile
    unit: str
    skeleton: str
    motion: str
    names: list[str]
    originals: list[str | None]
    dof_order: list[list[int]]  # per joint: indices into its channels, translations first
    end_names: dict[int, tuple[str, str]]  # joint -> (segment, site)
    columns: list[tuple[int, str, Span]]  # (joint, dof, span) per frame column
    adjusted: dict[int, float]  # column -> offset subtracted from it
    values: np.ndarray | None  # (rows, columns) as written, offsets subtracted
    stature: float  # metres, rest pose


def _plan(bvh: BvhFile, unit: str, path: str) -> _Plan:
    names = _Names()
    vh_names, originals = [], []
    for joint in bvh.joints:
        vh = names.take(sanitise(joint.name))
        vh_names.append(vh)
        originals.append(None if vh == joint.name else joint.name)
    end_names = {}
    for i, joint in enumerate(bvh.joints):
        if joint.end_site is not None:
            end_names[i] = (names.take(vh_names[i] + "_end"), names.take(vh_names[i] + "_tip"))
    dof_order, columns, adjusted = [], [], {}
    for i, joint in enumerate(bvh.joints):
        kinds = [d for d, _ in joint.channels]
        order = [k for k, d in enumerate(kinds) if d[0] == "t"] + [k for k, d in enumerate(kinds) if d[0] == "r"]
        dof_order.append(order)
        for dof, span in joint.channels:
            axis = "xyz".index(dof[1])
            if dof[0] == "t" and joint.offset[axis] != 0.0:
                adjusted[len(columns)] = float(joint.offset[axis])
            columns.append((i, dof, span))
    values = bvh.values
    if values is not None and adjusted:
        values = values.copy()
        for column, offset in adjusted.items():
            values[:, column] -= offset
    # The rest pose's extent: joints at the running sum of offsets, and the end sites.
    points = np.zeros((len(bvh.joints), 3))
    ends = []
    for i, joint in enumerate(bvh.joints):
        points[i] = joint.offset + (points[joint.parent] if joint.parent >= 0 else 0.0)
        if joint.end_site is not None:
            ends.append(points[i] + joint.end_site[1])
    every = np.vstack([points] + ([np.array(ends)] if ends else []))
    stature = float(np.ptp(every, axis=0).max()) * UNITS[unit]
    skeleton, motion = _skeleton_name(path)
    return _Plan(bvh, unit, skeleton, motion, vh_names, originals, dof_order, end_names, columns, adjusted, values, stature)


def _stature_check(plan: _Plan, source: SourceFile) -> Diagnostic | None:
    lo, hi = STATURE_RANGE
    if lo <= plan.stature <= hi:
        return None
    extent = plan.stature / UNITS[plan.unit]
    fits = [u for u in ("cm", "m", "mm", "in") if lo <= extent * UNITS[u] <= hi]
    best = min(fits, key=lambda u: abs(math.log(extent * UNITS[u] / 1.7))) if fits else None
    if best is not None:
        hint = f"BVH files carry no unit; with --unit {best} it would be {extent * UNITS[best]:.3g} m"
    else:
        hint = "no unit makes it between 0.5 m and 3 m; if it is not a human figure, this warning does not apply"
    root = plan.bvh.joints[0]
    return diagnostic(
        "VH610",
        f"read in {plan.unit}, this figure's rest pose is {plan.stature:.3g} m tall",
        root.name_span,
        label=f"{extent:g} {plan.unit} from end to end",
        help=hint,
    )


def parse_bvh(source: SourceFile, options) -> tuple[_Plan | None, list[Diagnostic]]:
    """Read the file and plan the module; the diagnostics say what went wrong."""
    reader = _Reader(source, options)
    try:
        bvh = reader.read()
    except BvhError as error:
        return None, reader.diagnostics + [error.diagnostic]
    plan = _plan(bvh, options.unit, source.path)
    diagnostics = list(reader.diagnostics)
    stature = _stature_check(plan, source)
    if stature is not None:
        diagnostics.append(stature)
    if plan.values is not None and plan.values.shape[0] == 1:
        diagnostics.append(
            diagnostic(
                "VH613",
                "this BVH file holds a single frame; it is imported as two equal frames, one frame time apart",
                bvh.frame_count_span,
                label="one frame",
                help="a vhdsl motion lasts some time; the pose is kept as written",
            )
        )
        plan.values = np.vstack([plan.values, plan.values])
        bvh.single_frame = True
    return plan, diagnostics


def read(source: SourceFile, options) -> tuple[ast.Module | None, list[Diagnostic]]:
    """The AST of the imported module, with every span in the .bvh file."""
    plan, diagnostics = parse_bvh(source, options)
    if plan is None:
        return None, diagnostics
    return _Builder(plan, source).module(), diagnostics


class _Builder:
    """Builds exactly the nodes the .vh parser would build from :func:`to_text`'s text
    (a test holds them equal), with spans into the .bvh."""

    def __init__(self, plan: _Plan, source: SourceFile):
        self.plan, self.source = plan, source

    def ident(self, name: str, span: Span) -> ast.Ident:
        return ast.Ident(span=span, value=name)

    def number(self, text: str, span: Span, unit: str | None = None):
        """A number as the parser builds it: a leading `-` is a Neg, a `+` vanishes."""
        sign = text[0] if text[0] in "+-" else ""
        quantity = ast.Quantity(span=Span(span.path, span.start + len(sign), span.end), value=float(text.lstrip("+-")), unit=unit)
        return ast.Neg(span=span, operand=quantity) if sign == "-" else quantity

    def vector(self, texts: list[str], spans: list[Span], unit: str | None) -> ast.Vector:
        span = spans[0].to(spans[-1])
        return ast.Vector(span=span, components=[self.number(t, s) for t, s in zip(texts, spans)], unit=unit)

    def module(self) -> ast.Module:
        plan, bvh = self.plan, self.plan.bvh
        path = self.source.path
        whole = Span(path, 0, len(self.source.data))
        items: list = [self.skeleton()]
        if plan.values is not None and plan.values.shape[0] > 0:
            items.append(self.motion())
        return ast.Module(span=whole, path=path, items=items)

    def skeleton(self) -> ast.SkeletonDecl:
        plan, bvh = self.plan, self.plan.bvh
        joints = []
        for i, joint in enumerate(bvh.joints):
            items: list = []
            if plan.originals[i] is not None:
                items.append(ast.OriginalDecl(span=joint.name_span, name=plan.originals[i]))
            at = self.vector(joint.offset_text, joint.offset_spans, plan.unit)
            items.append(ast.AtDecl(span=at.span, target=at))
            if joint.channels:
                dofs = [ast.DofSpec(span=joint.channels[k][1], axis=joint.channels[k][0], limits=None) for k in plan.dof_order[i]]
                items.append(ast.DofDecl(span=dofs[0].span.to(dofs[-1].span), dofs=dofs))
            if joint.end_site is not None:
                items.append(self.end_segment(i, joint))
            parent = self.ident(plan.names[joint.parent], bvh.joints[joint.parent].name_span) if joint.parent >= 0 else None
            joints.append(ast.JointDecl(span=joint.span, name=self.ident(plan.names[i], joint.name_span), parent=parent, items=items))
        root = bvh.joints[0]
        return ast.SkeletonDecl(span=bvh.hierarchy_span.to(root.span), name=self.ident(plan.skeleton, bvh.hierarchy_span), params=[], items=joints)

    def end_segment(self, i: int, joint: BvhJoint) -> ast.SegmentDecl:
        plan = self.plan
        texts, values, span, spans = joint.end_site
        segment, site = plan.end_names[i]
        length_text, direction = _end_segment_numbers(texts, values)
        items = [
            ast.LengthDecl(span=span, value=ast.Quantity(span=span, value=float(length_text), unit=plan.unit)),
            ast.DirectionDecl(span=span, value=self.vector(direction, spans, None) if direction is texts else self.vector(direction, [span] * 3, None)),
            ast.SiteDecl(span=span, name=self.ident(site, span), target=self.vector(texts, spans, plan.unit), original=None),
        ]
        return ast.SegmentDecl(span=span, name=self.ident(segment, span), items=items)

    def motion(self) -> ast.MotionDecl:
        plan, bvh = self.plan, self.plan.bvh
        path = self.source.path
        time_span = bvh.frame_time_span
        one = ast.Quantity(span=time_span, value=1.0, unit=None)
        rate = ast.BinOp(span=time_span, op="/", left=one, right=ast.Quantity(span=time_span, value=float(bvh.frame_time_text), unit="s"))
        channels = []
        for joint, dof, span in plan.columns:
            ref = ast.DofRef(span=span, joint=self.ident(plan.names[joint], span), dof=dof)
            channels.append(ast.Channel(span=span, target=ref, unit=plan.unit if dof[0] == "t" else "deg"))
        items = [ast.RateDecl(span=time_span, value=rate)]
        if channels:
            items.append(ast.ChannelsDecl(span=channels[0].span.to(channels[-1].span), channels=channels))
        items.append(ast.FramesDecl(span=bvh.body_span, values=plan.values))
        span = bvh.motion_span.to(bvh.body_span)
        return ast.MotionDecl(span=span, name=self.ident(plan.motion, bvh.motion_span), skeleton=self.ident(plan.skeleton, bvh.hierarchy_span), items=items)


def _end_segment_numbers(texts: list[str], values: np.ndarray) -> tuple[str, list[str]]:
    """(length text, direction texts) of the segment that carries an End Site: from the
    joint to the site; a site at the joint itself gets a token segment along +y."""
    length = float(np.linalg.norm(values))
    if length == 0.0:
        return "1e-06", ["0", "1", "0"]
    return repr(length), texts


# ----------------------------------------------------------------------------- text


def _quote(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def _num(text: str) -> str:
    return text[1:] if text.startswith("+") else text


def to_text(source: SourceFile, options) -> tuple[str | None, list[Diagnostic]]:
    """The imported module as canonical .vh text (what `vhc fmt` prints)."""
    plan, diagnostics = parse_bvh(source, options)
    if plan is None:
        return None, diagnostics
    return render(plan, source.path), diagnostics


def render(plan: _Plan, path: str) -> str:
    bvh, unit = plan.bvh, plan.unit
    name = path.replace("\\", "/").rsplit("/", 1)[-1]
    out = [f"// Imported from {name} by `vhc import` (lengths in {unit}).", "", f"skeleton {plan.skeleton} {{"]
    for i, joint in enumerate(bvh.joints):
        if i:
            out.append("")
        parent = "root" if joint.parent < 0 else f"of {plan.names[joint.parent]}"
        out.append(f"    joint {plan.names[i]} {parent} {{")
        if plan.originals[i] is not None:
            out.append(f"        original {_quote(plan.originals[i])}")
        out.append(f"        at ({', '.join(_num(t) for t in joint.offset_text)}) {unit}")
        if joint.channels:
            out.append("        dof " + ", ".join(joint.channels[k][0] for k in plan.dof_order[i]))
        if joint.end_site is not None:
            texts, values, _, _ = joint.end_site
            segment, site = plan.end_names[i]
            length, direction = _end_segment_numbers(texts, values)
            out += [
                f"        segment {segment} {{",
                f"            length {length} {unit}",
                f"            direction ({', '.join(_num(t) for t in direction)})",
                f"            site {site} at ({', '.join(_num(t) for t in texts)}) {unit}",
                "        }",
            ]
        out.append("    }")
    out.append("}")
    if plan.values is not None and plan.values.shape[0] > 0:
        out += ["", f"motion {plan.motion} of {plan.skeleton} {{", f"    rate 1 / {_num(bvh.frame_time_text)} s"]
        lines = []
        for joint_index in range(len(bvh.joints)):
            cells = [f"{plan.names[j]}.{dof} {unit if dof[0] == 't' else 'deg'}" for j, dof, _ in plan.columns if j == joint_index]
            if cells:
                lines.append(", ".join(cells))
        if lines:
            out.append("    channels " + (",\n" + " " * 13).join(lines))
        out.append("    frames {|")
        out += _table_rows(plan)
        out.append("    |}")
        out.append("}")
    return "\n".join(out) + "\n"


def _table_rows(plan: _Plan) -> list[str]:
    """The rows in the printer's layout: every cell right-aligned to the widest, three
    spaces apart, the numbers as the file wrote them (a `+` dropped; columns that had
    an offset taken off written as the shortest text that reads back exactly)."""
    rows, columns = plan.values.shape
    if columns == 0:
        return []
    tokens = plan.bvh.body.split()
    if plan.bvh.single_frame:
        tokens = tokens + tokens
    cells = [t.decode("ascii") for t in tokens]
    if any(c.startswith("+") for c in cells):
        cells = [_num(c) for c in cells]
    for column in plan.adjusted:
        cells[column::columns] = [_short(v) for v in plan.values[:, column].tolist()]
    width = max(map(len, cells))
    gap = "   "
    pad = " " * 8
    justified = [c.rjust(width) for c in cells]
    return [pad + gap.join(justified[r * columns : (r + 1) * columns]) for r in range(rows)]


def _short(value: float) -> str:
    """The shortest text that reads back as ``value`` (repr), without `+` in the exponent."""
    text = repr(value + 0.0)
    return text.replace("e+", "e")


__all__ = ["CHANNEL_DOFS", "DOF_CHANNELS", "SUFFIXES", "UNITS", "parse_bvh", "read", "render", "sanitise", "to_text", "values_per_line"]
