"""What both encodings draw, computed once from the IR: bone placements, the
viewpoint, source locations for comments, and the template bone itself.

**The template bone** (the seed paper, DIGEST.md §1): an ``IndexedFaceSet`` of 9
points — a 10 × 10 square cross-section at x = 5 (the corrected square ``5 5 5,
5 5 -5, 5 -5 -5, 5 -5 5``), tapering to a 1 × 1 square at x = 26.4, and an apex at the
origin — with the paper's 14 triangles. Its joint end is the apex (origin) and it
points along +x, 26.4 units long. Each segment draws it scaled uniformly by
length / 26.4 and turned so that +x runs along the segment's direction
(:func:`bone_rotation`). ``--bone box`` draws a thin box instead, ``--bone none``
nothing.

**Comments.** Every node that comes from a .vh element carries its source location,
``walk.vh:12`` (:class:`Locator`). Paths are written as the front end reported them
(relative to the directory vhc ran in, or ``<stdlib>/humanoid.vh``); an absolute
path is cut to its file name, so output never depends on where a checkout lives.
"""

from __future__ import annotations

import bisect
import math
import os
from dataclasses import dataclass

import numpy as np
from markupsafe import Markup

from vhdsl.backends import numbers
from vhdsl.backends.animation import animate, axis_angle

TEMPLATE_LENGTH = 26.4
TEMPLATE_POINTS = np.array(
    [
        [5, 5, 5],
        [5, 5, -5],
        [5, -5, -5],
        [5, -5, 5],
        [26.4, 0.5, 0.5],
        [26.4, 0.5, -0.5],
        [26.4, -0.5, -0.5],
        [26.4, -0.5, 0.5],
        [0, 0, 0],
    ],
    dtype=float,
)
TEMPLATE_FACES = [(4, 7, 5), (6, 5, 7), (1, 5, 2), (6, 2, 5), (0, 4, 1), (5, 1, 4), (7, 3, 6), (2, 6, 3), (4, 0, 7), (3, 7, 0), (8, 0, 1), (8, 1, 2), (8, 2, 3), (8, 3, 0)]
BOX_WIDTH = 0.12  # of the length, for --bone box
BONE_COLOR = (0.8, 0.72, 0.56)
SITE_COLOR = (0.85, 0.2, 0.15)
BONE_STYLES = ("seed", "box", "none")
FIELD_OF_VIEW = math.pi / 4.0


def bone_rotation(direction: np.ndarray) -> np.ndarray:
    """The rotation matrix taking +x onto unit ``direction`` (the shorter turn; a
    half turn about +y when ``direction`` is −x)."""
    d = np.asarray(direction, dtype=float)
    d = d / np.linalg.norm(d)
    x = np.array([1.0, 0.0, 0.0])
    axis = np.cross(x, d)
    s = np.linalg.norm(axis)
    c = float(np.dot(x, d))
    if s < 1e-12:
        if c > 0:
            return np.eye(3)
        return np.diag([-1.0, 1.0, -1.0])
    axis = axis / s
    angle = math.atan2(s, c)
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + math.sin(angle) * k + (1 - math.cos(angle)) * (k @ k)


def bone_scale(length: float, style: str) -> np.ndarray:
    """Scale of the bone shape for a segment ``length`` m long."""
    if style == "box":
        return np.array([length, BOX_WIDTH * length, BOX_WIDTH * length])
    s = length / TEMPLATE_LENGTH
    return np.array([s, s, s])


def display_path(path: str) -> str:
    """A source path as written into output (see the module docstring), with control
    characters and undecodable bytes escaped (:func:`vhdsl.source.printable_path`) so
    that it can stand in a comment or a string."""
    from vhdsl.source import printable_path

    if os.path.isabs(path):
        return printable_path(os.path.basename(path))
    return printable_path(path.replace(os.sep, "/"))


class Locator:
    """Turns spans into ``path:line`` text, reading each source once."""

    def __init__(self, sources=None):
        self._sources = dict(sources or {})
        self._lines: dict[str, list[int] | None] = {}
        self._shown: dict[str, str] = {}  # path -> display_path(path): one per node otherwise

    def _line_starts(self, path: str) -> list[int] | None:
        """Byte offsets of the line starts of ``path`` (LF, CRLF and a CR alone end a
        line, as :attr:`vhdsl.source.SourceFile.line_starts` says), found with numpy:
        a 20 MB capture has 72,000 lines, and a regex match object per line cost a
        tenth of its whole X3D output."""
        if path not in self._lines:
            data = None
            source = self._sources.get(path)
            if source is not None:
                data = getattr(source, "data", None) or source.text.encode("utf-8")
            else:
                try:
                    with open(path, "rb") as f:
                        data = f.read()
                except OSError:
                    data = None
            if data is None:
                self._lines[path] = None
            else:
                b = np.frombuffer(data, dtype=np.uint8)
                cr = np.flatnonzero(b == 13)
                lone = cr[(cr + 1 >= len(b)) | (b[np.minimum(cr + 1, len(b) - 1)] != 10)]
                ends = np.concatenate([np.flatnonzero(b == 10), lone])
                ends.sort()
                # a list: one bisect per node is a tenth of np.searchsorted's call
                self._lines[path] = [0, *(ends + 1).tolist()]
        return self._lines[path]

    def where(self, span) -> str:
        if span is None:
            return ""
        starts = self._line_starts(span.path)
        shown = self._shown.get(span.path)
        if shown is None:
            shown = self._shown[span.path] = display_path(span.path)
        if starts is None or not len(starts):
            return shown
        return f"{shown}:{bisect.bisect_right(starts, span.start)}"


@dataclass(frozen=True)
class View:
    """A Viewpoint: ``description``, ``position`` (3,), ``orientation`` (3, 3) (its
    columns are the camera's right, up and backward axes; a VRML camera looks down its
    −Z)."""

    description: str
    position: np.ndarray
    orientation: np.ndarray


def _look_at(position: np.ndarray, target: np.ndarray) -> np.ndarray:
    back = position - target
    back = back / np.linalg.norm(back)
    right = np.cross([0.0, 1.0, 0.0], back)
    if np.linalg.norm(right) < 1e-9:
        right = np.array([1.0, 0.0, 0.0])
    right = right / np.linalg.norm(right)
    up = np.cross(back, right)
    return np.stack([right, up, back], axis=1)


# Where the cameras stand, as directions from the figure's middle: the first is the
# one a browser binds on load, a three-quarter view from the figure's front left and a
# little above, which shows motion in all three planes; then straight front and side.
VIEW_DIRECTIONS = (("three-quarter", (0.55, 0.2, 0.81)), ("front", (0.0, 0.0, 1.0)), ("side", (1.0, 0.0, 0.0)))


def frame_views(points: np.ndarray) -> list[View]:
    """Views that frame every point of ``points`` (N, 3) with a 15 % margin."""
    p = np.asarray(points, dtype=float).reshape(-1, 3)
    lo, hi = p.min(axis=0), p.max(axis=0)
    center = 0.5 * (lo + hi)
    radius = max(0.5 * float(np.linalg.norm(hi - lo)), 1e-3)
    distance = radius * 1.15 / math.sin(FIELD_OF_VIEW / 2.0)
    views = []
    for name, direction in VIEW_DIRECTIONS:
        d = np.asarray(direction, dtype=float)
        d = d / np.linalg.norm(d)
        position = center + distance * d
        views.append(View(name, position, _look_at(position, center)))
    return views


def figure_points(skeleton, motion_positions=None) -> np.ndarray:
    """Points the view must show: rest-pose joints, segment ends and sites, and
    ``motion_positions`` (N, J, 3) when given."""
    rest = skeleton.rest_pose()
    points = [rest.positions[0]]
    if skeleton.segments:
        ends = np.stack([s.end for s in skeleton.segments])
        points.append(rest.segment_points(ends, skeleton.segment_joint)[0])
    if skeleton.sites:
        points.append(rest.site_positions[0])
    if motion_positions is not None and len(motion_positions):
        points.append(np.asarray(motion_positions).reshape(-1, 3))
    return np.concatenate(points)


def vrml_string(text: str) -> str:
    """A VRML/X3D string literal body: backslash and double quote escaped."""
    return text.replace("\\", "\\\\").replace('"', '\\"')


def mfstring(items) -> str:
    """An MFString value: each item quoted, separated by spaces."""
    return " ".join(f'"{vrml_string(s)}"' for s in items)


__all__ = [
    "BONE_STYLES",
    "Locator",
    "TEMPLATE_FACES",
    "TEMPLATE_POINTS",
    "View",
    "bone_rotation",
    "frame_views",
    "bone_scale",
    "display_path",
    "figure_points",
    "mfstring",
    "vrml_string",
]


# ---------------------------------------------------------------------------- shared emit


@dataclass(frozen=True)
class Options:
    """What a compile may choose: ``bone`` style (:data:`BONE_STYLES`), ``fps`` for
    sampled joints (None: :data:`~vhdsl.backends.animation.DEFAULT_FPS`),
    ``animation`` how X3D writes motions (:data:`ANIMATIONS`: TimeSensor +
    interpolators, or HAnimMotion nodes)."""

    bone: str = "seed"
    fps: float | None = None
    animation: str = "interpolators"


ANIMATIONS = ("interpolators", "hanim-motion")


def bone_shape(style: str) -> tuple[np.ndarray, list[tuple[int, ...]]] | None:
    """(points (P, 3), faces) of the bone shape in its own units (scaled per segment by
    :func:`bone_scale`), or None for ``--bone none``. Faces are counter-clockwise seen
    from outside; the seed's are triangles, the box's quadrilaterals."""
    if style == "none":
        return None
    if style == "box":
        points = np.array([[x, y, z] for x in (0.0, 1.0) for y in (0.5, -0.5) for z in (0.5, -0.5)])
        return points, [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    return TEMPLATE_POINTS, TEMPLATE_FACES


def bone_geometry(style: str, fmt) -> dict | None:
    """Template data for the shared bone shape, or None for ``--bone none``."""
    shape = bone_shape(style)
    if shape is None:
        return None
    points, faces = shape
    if style == "box":
        what = "a box from the joint to the segment's end"
    else:
        what = "the seed paper's template bone, 26.4 units along +x from its apex"
    from vhdsl.backends import names

    return {
        "def": names.BONE,
        "what": what,
        "points": fmt.fixed(points, 6, group=3, group_sep=", "),
        "faces": ", ".join(" ".join(str(i) for i in f) + " -1" for f in faces),
        "faces_xml": " ".join(" ".join(str(i) for i in f) + " -1" for f in faces),
        "color": fmt.fixed(np.array(BONE_COLOR), 3),
    }


def skeleton_summary(skeleton) -> str:
    return f"{len(skeleton.joints)} joints, {len(skeleton.dofs)} DOFs, {len(skeleton.segments)} segment(s), {len(skeleton.sites)} site(s)"


def motion_summary(keys) -> str:
    exact = sum(1 for j in keys.joints if j.exact)
    sampled = len(keys.joints) - exact
    loop = "loops" if keys.loop else "plays once"
    parts = [f"{keys.interpolation}, {keys.duration:g} s, {loop}"]
    if exact:
        parts.append(f"{exact} joint(s) keyed exactly")
    if sampled:
        parts.append(f"{sampled} joint(s) sampled at {keys.fps:g} fps")
    return "; ".join(parts)


def key_note(j) -> str:
    if j.exact:
        return f"{len(j.times)} keys, exact (the motion's own {j.candidates} key times; the browser's interpolation equals vhc's)"
    return f"{len(j.times)} keys, sampled (vhc's pose at every key; interpolated between them)"


class Format:
    """Numbers in this world's precision (see :mod:`.numbers`). Results are Markup:
    numeric text needs no XML escaping, and scanning megabytes to find that out would
    only cost time."""

    def __init__(self, height: float):
        self.length = numbers.length_decimals(height)

    @staticmethod
    def fixed(values, decimals, **kw) -> str:
        return Markup(numbers.fixed(values, decimals, **kw))

    def vec(self, v) -> str:
        return Markup(numbers.fixed(v, self.length))

    def rotation(self, matrix) -> str:
        return Markup(numbers.fixed(axis_angle(np.asarray(matrix)[None])[0], numbers.ANGLE_DECIMALS))

    @staticmethod
    def exact_vec(v) -> str:
        """A static rest-pose vector (a centre, offset, site): shortest round-trip text."""
        return Markup(numbers.shortest(v))

    @staticmethod
    def exact_rotation(matrix) -> str:
        """A static rest rotation or limit orientation: its axis–angle, shortest round-trip text."""
        return Markup(numbers.shortest(axis_angle(np.asarray(matrix)[None])[0]))

    def rotations(self, matrices, **kw) -> str:
        return Markup(numbers.fixed(axis_angle(matrices), numbers.ANGLE_DECIMALS, group=4, **kw))

    def vecs(self, values, **kw) -> str:
        return Markup(numbers.fixed(values, self.length, group=3, **kw))



START_SENSOR_SIZE = 1.0e6  # m: a ProximitySensor the viewer is inside of at load

# Long arrays: four tuples a line, indented under the field name.
LINE = dict(group_sep=", ", line_groups=4, line_sep=",\n    ")


def key_text(fractions) -> str:
    """Interpolator keys (cycle fractions), eight a line."""
    return Markup(numbers.fixed(fractions, numbers.KEY_DECIMALS, sep=", ", group=8, group_sep=",\n    "))




def motion_contexts(keys_list, fmt: Format, where: Locator, *, fields=None, target=lambda name: name, enabled_first: bool = True) -> list[dict]:
    """Template data for each motion's TimeSensor, interpolators and ROUTEs.

    ``fields(joint, rotations, translations)`` re-expresses local keys as the target
    node's field values (X3D's H-Anim convention); ``target(joint name)`` is the DEF
    name the ROUTEs write to. Only the first motion's TimeSensor is enabled when
    ``enabled_first`` (several motions would otherwise fight over the same joints).
    """
    from vhdsl.backends import names

    out = []
    for n, k in enumerate(keys_list):
        interpolators = []
        key_texts: dict[int, tuple[np.ndarray, str]] = {}
        for jk in k.joints:
            rotations, translations = jk.turns, jk.translations  # matrices or quaternions: axis-angle either way
            if fields is not None:
                rotations, translations = fields(jk.joint, rotations, translations)
            # Joints keyed at the same times (every joint of a frame table) share one text.
            cached = key_texts.get(id(jk.times))
            if cached is None or not np.array_equal(cached[0], jk.times):
                frac = jk.times / k.duration if k.duration > 0 else jk.times * 0.0
                cached = key_texts[id(jk.times)] = (jk.times, key_text(frac))
            text = cached[1]
            note = key_note(jk)
            if rotations is not None:
                interpolators.append(
                    {
                        "joint": jk.name,
                        "note": note,
                        "def": names.rotation_interpolator(jk.name, k.name),
                        "node": "OrientationInterpolator",
                        "key_text": text,
                        "value_text": fmt.rotations(rotations, **LINE),
                        "target": target(jk.name),
                        "field": "set_rotation",
                    }
                )
            if translations is not None:
                interpolators.append(
                    {
                        "joint": jk.name,
                        "note": note,
                        "def": names.position_interpolator(jk.name, k.name),
                        "node": "PositionInterpolator",
                        "key_text": text,
                        "value_text": fmt.vecs(translations, **LINE),
                        "target": target(jk.name),
                        "field": "set_translation",
                    }
                )
        out.append(
            {
                "name": k.name,
                "where": where.where(k.span),
                "summary": motion_summary(k),
                "timer": names.timer(k.name),
                "cycle": numbers.fixed([k.duration], 9),
                "loop": k.loop,
                "enabled": n == 0 or not enabled_first,
                "starter": None if k.loop else names.starter(k.name),
                "starter_size": numbers.fixed([START_SENSOR_SIZE] * 3, 0),
                "interpolators": interpolators if k.duration > 0 else [],
            }
        )
    return out


# ---------------------------------------------------------------------------- shared build


# Poses per second at which motions are sampled to frame the views: enough to catch
# the figure's reach, few enough to stay cheap for long motions.
FRAMING_FPS = 10.0


@dataclass(frozen=True)
class World:
    """What both back ends compute the same way before each walks the joint tree.

    ``fmt`` and ``where`` format numbers and spans; ``keys`` holds one set of
    interpolator keys per motion, in the given order; ``views`` frame the rest pose
    and every pose of every motion (sampled at :data:`FRAMING_FPS`); ``bone`` is the
    bone shape's template data (None for ``--bone none``). ``segments_of`` maps a joint
    index to its segments, ``sites_of`` a segment name to its sites, ``children`` a
    parent index to its child joints' indices (``-1``: the root); every list keeps the
    IR's order, so the output keeps the declaration order.
    """

    fmt: Format
    where: Locator
    keys: list
    views: list[View]
    bone: dict | None
    segments_of: dict[int, list]
    sites_of: dict[str, list]
    children: dict[int, list[int]]


def build_world(skeleton, motion_irs, *, sources=None, options: Options = Options()) -> World:
    """The :class:`World` of ``skeleton`` and its motions."""
    fmt = Format(skeleton.height)
    # HAnimMotion output samples frames itself (hanim_motion.py): no interpolator keys.
    keys = [animate(m, options.fps) for m in motion_irs] if options.animation == "interpolators" else []
    moving = [skeleton.forward(m.sample(fps=FRAMING_FPS).values).positions for m in motion_irs if m.duration > 0]
    views = frame_views(figure_points(skeleton, np.concatenate([p.reshape(-1, 3) for p in moving]) if moving else None))
    segments_of: dict[int, list] = {}
    for s in skeleton.segments:
        segments_of.setdefault(s.joint, []).append(s)
    sites_of: dict[str, list] = {}
    for site in skeleton.sites:
        sites_of.setdefault(site.segment, []).append(site)
    children: dict[int, list[int]] = {}
    for j in skeleton.joints:
        children.setdefault(j.parent, []).append(j.index)
    return World(fmt, Locator(sources), keys, views, bone_geometry(options.bone, fmt), segments_of, sites_of, children)


def world_context(world: World, skeleton, *, title: str, source: str) -> dict:
    """The template data both encodings share: title, source, WorldInfo, viewpoints,
    bone shape and the skeleton's summary comment (in this key order)."""
    fmt = world.fmt
    return {
        "title": title,
        "source": source,
        "info": mfstring([f"source: {source}", "generator: vhc (vhdsl)"]),
        "views": [
            {"description": v.description, "position": fmt.vec(v.position), "orientation": fmt.rotation(v.orientation), "fov": numbers.fixed([FIELD_OF_VIEW], 6)}
            for v in world.views
        ],
        "bone": world.bone,
        "skeleton": {"name": skeleton.name, "where": world.where.where(skeleton.span), "summary": skeleton_summary(skeleton)},
    }
