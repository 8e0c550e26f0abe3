"""H-Anim figures in X3D XML (``.x3d``) -> a .vh module: one skeleton and its motions.

What is read (docs/cli.md#vhc-import has the user's version):

* the first ``HAnimHumanoid``: its joint tree (``skeleton`` field, nested
  ``HAnimJoint`` children, DEF/USE resolved) becomes the skeleton. Each joint's rest
  world transform is the product of the humanoid's own ``translation``/``rotation``/
  uniform ``scale`` and every HAnimJoint's ``translation·center·rotation·−center``
  above it; the joint sits at its centre, ``at`` the centre difference in its
  parent's frame, and its frame is turned by its rest ``rotation`` times its
  ``limitOrientation`` (``orient`` when that is not the identity);
* DOFs (the rule, docs/cli.md): an H-Anim joint turns freely, so a joint without
  ``llimit``/``ulimit`` gets ``dof rz, rx, ry`` (Z-X-Y, the order of HAnimMotion and BVH
  channels: R = Rz·Rx·Ry, which any rotation can be written as, so every keyed
  orientation is reproduced exactly); with limits, the axes whose range is not (0, 0)
  get a DOF each, with those limits, in the first order (Z-X-Y first) in which every
  keyed rotation is inside them, decided in rotation space to the file's written digits
  (``hanim_limits.py``: right at gimbal lock too), else the limits are dropped. A joint
  whose ``translation`` a motion sets also gets ``tx, ty, tz`` first;
* segments: ``mass`` (kg); sites: their position relative to the joint;
* names: in an X3D 3.x file (whose H-Anim is ISO/IEC 19774:2006, with H-Anim 1.1's
  names) a 2006 name becomes its HAnim 2.0 name (``vhdsl.hanim``) and keeps the
  file's with ``original "..."``; an X3D 4.0 file's names are kept (they are 2.0's, and
  2.0 allows others); a name that is no vhdsl name is sanitised and keeps its original
  too; vhc's own ``vhdsl_name`` metadata gives the .vh name back;
* motions: every ``TimeSensor`` with the ``OrientationInterpolator`` /
  ``PositionInterpolator`` nodes ROUTEd from its ``fraction_changed`` to HAnimJoint
  ``rotation``/``translation`` becomes a keyed motion (``interpolate slerp``: a browser
  slerps orientations and lerps positions between keys, as vhdsl's slerp motions do),
  its keys at key · cycleInterval, exact;
* what cannot be expressed (other nodes, other ROUTEs, scripts, geometry, skin, a
  non-uniform scale, a centreOfMass off the bone) is listed in one note (VH640).

The module text is built once with, for every line, the span of the X3D element it
came from; :func:`read` parses it and moves every AST node's span onto that element,
so diagnostics about an imported file point into the .x3d itself.
"""

from __future__ import annotations

import itertools
import math
import re
from dataclasses import dataclass, field

import numpy as np

from vhdsl import hanim
from vhdsl.diagnostics import Diagnostic, diagnostic
from vhdsl.hanim.rotations import about_axes, axis_angle_matrices, axis_turns, euler, quaternion
from vhdsl.importers import hanim_limits
from vhdsl.importers.hanim_scene import Element, X3DError
from vhdsl.source import SourceFile, Span

XML_SUFFIXES = (".x3d", ".x3dz", ".x3d.gz")
CLASSIC_SUFFIXES = (".x3dv", ".x3dvz", ".x3dv.gz")
VRML_SUFFIXES = (".wrl", ".wrz", ".wrl.gz")
CANONICAL = False  # to_text's layout is not `vhc fmt`'s: `vhc import` formats it
SUFFIXES = XML_SUFFIXES + CLASSIC_SUFFIXES + VRML_SUFFIXES  # the registry (vhdsl/importers/__init__.py) maps these here
_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
_BAD = re.compile(r"[^A-Za-z0-9_]")
_RESERVED = {"skeleton", "joint", "segment", "site", "motion", "use", "of", "root", "at", "end", "dof", "key", "mirror", "orient", "length", "direction", "mass", "com", "gyration", "about", "duration", "loop", "once", "interpolate", "rate", "channels", "frames", "table", "profile", "dh", "original"}
ZXY = ("rz", "rx", "ry")
AXIS = {"rx": 0, "ry": 1, "rz": 2}
LOCKED = 1e-5  # rad: a turn about a locked axis up to this is the file's rounding (6 decimals)
# (whether keys are inside a joint's limits is decided in rotation space, to the file's
# own written digits: hanim_limits.py)


class BadField(Exception):
    """A field value that is not the numbers it must be: (element, field, why)."""


def _floats(e: Element, name: str, default, count: int | None = None) -> np.ndarray:
    """Field ``name`` of ``e`` as floats (``default`` when absent); BadField when a value
    is not a finite number or there are not ``count`` of them."""
    text = e.attrs.get(name)
    if text is None or not text.strip():
        return np.asarray(default, dtype=float)
    try:
        v = np.array(text.replace(",", " ").split(), dtype=float)
    except ValueError:
        raise BadField(e, name, "is not a list of numbers") from None
    if not np.isfinite(v).all():
        raise BadField(e, name, "holds a value that is not a finite number")
    if count is not None and v.size != count:
        raise BadField(e, name, f"has {v.size} numbers, not {count}")
    return v


@dataclass
class Joint:
    """One imported joint: ``name`` (vhdsl), ``original`` (the file's, when it differs),
    ``parent`` index, ``at`` (3,) m in the parent's frame, ``orient`` (3, 3), ``dofs``
    [(dof, lo, hi)] (rad; None = unlimited), the file's ``element``, its ``L``
    (limitOrientation) and rest ``R`` (rotation) matrices."""

    name: str
    original: str | None
    parent: int
    at: np.ndarray
    orient: np.ndarray
    element: Element
    L: np.ndarray
    R: np.ndarray
    limits: tuple | None
    dofs: list = field(default_factory=list)
    segments: list = field(default_factory=list)
    sites: list = field(default_factory=list)
    translated: bool = False
    order: tuple = ()


@dataclass
class Plan:
    """What is imported: the skeleton's name and element, its joints, motions, the notes
    (VH640) and the ``syntax`` of the file ("X3D XML", "X3D classic", "VRML97")."""

    skeleton: str
    skeleton_element: Element
    joints: list
    motions: list
    notes: list
    syntax: str = "X3D XML"


def _rotation(e: Element, name: str) -> np.ndarray:
    """An SFRotation field (x y z angle) as a 3 × 3 matrix (identity for a zero axis)."""
    v = _floats(e, name, [0, 0, 1, 0], 4)
    return axis_angle_matrices(v[None, :4])[0]


class _Reader:
    """Walks the element tree: DEF/USE, the humanoid, its joints, ROUTEs, motions."""

    def __init__(self, source: SourceFile, root: Element):
        self.source = source
        self.path = source.path
        self.defs: dict[str, Element] = {}
        self.all: list[Element] = []
        self._index(root)
        self.root = root
        x3d = next((c for c in root.children if c.tag == "X3D"), None)
        # X3D 3.x's H-Anim is 19774:2006 (H-Anim 1.1 names): those are mapped to 2.0;
        # an X3D 4.0 file's names are HAnim 2.0's already (2.0 allows others too).
        self.old_names = x3d is None or not (x3d.attrs.get("version") or "").startswith("4")
        self.notes: list[str] = []
        self.skipped: dict[str, list[str]] = {}  # what was not imported -> whose
        self.used_names: set[str] = set()
        self.hanim_motions: list[Element] = []
        self.names_by_def = False  # set by plan() from the humanoid's info (kept_name)

    def skip(self, what: str, whose: str):
        """Remember that ``what`` of ``whose`` is not imported (one note line per what)."""
        self.skipped.setdefault(what, []).append(whose)

    def summary(self) -> list[str]:
        out = list(self.notes)
        for what, whose in self.skipped.items():
            distinct = list(dict.fromkeys(whose))
            shown = ", ".join(distinct[:4]) + (f" and {len(distinct) - 4} more" if len(distinct) > 4 else "")
            out.append(f"{what} ({len(whose)}: {shown})")
        return out

    def _index(self, e: Element):
        for c in e.children:
            self.all.append(c)
            if "DEF" in c.attrs:
                self.defs.setdefault(c.attrs["DEF"], c)
            self._index(c)

    def resolve(self, e: Element) -> Element:
        use = e.attrs.get("USE")
        if use is None:
            return e
        if use == "#tree":  # the root of a Joint tree without a Humanoid (humanoid())
            return self.joint_tree
        target = self.defs.get(use)
        if target is None:
            raise X3DError(diagnostic("VH631", f"USE `{use}` names no DEF in this file", e.span(self.path), help="DEF the node before it is USEd"))
        return target

    def kept_name(self, element: Element | None) -> str | None:
        """The .vh name vhc kept for ``element``: its ``vhdsl_name`` metadata (X3D), or
        in a humanoid whose ``info`` says ``vhdsl_names=hanim_DEF`` (vhc's VRML97
        H-Anim 1.1 output, which has no metadata) its DEF name after ``hanim_``."""
        if element is None:
            return None
        if self.names_by_def and (element.attrs.get("DEF") or "").startswith("hanim_"):
            return element.attrs["DEF"][len("hanim_") :] or None
        for child in element.children:
            if child.tag == "MetadataString" and child.attrs.get("name") == "vhdsl_name":
                value = child.attrs.get("value", "").strip().strip('"')
                return value or None
        return None

    def fail(self, code, message, e: Element, **kw):
        raise X3DError(diagnostic(code, message, e.span(self.path), **kw))

    def vh_name(self, kind: str, name: str | None, fallback: str, element: Element | None = None) -> tuple[str, str | None]:
        """(the vhdsl name, the original to keep or None). A ``vhdsl_name`` metadata
        string (what vhc writes when the X3D name differs) gives the name back."""
        original = name or fallback
        kept = self.kept_name(element)
        mapped = hanim.name_2_0(kind, original) if kind in hanim.KINDS and self.old_names else None
        wanted = kept or mapped or original
        if kept and kind in hanim.KINDS and hanim.name_2006(kind, kept) == original:
            original = kept  # vhc's own 3.3 name for it: nothing to keep
        if not _NAME.match(wanted) or wanted in _RESERVED:
            wanted = _BAD.sub("_", wanted)
            if not wanted or wanted[0].isdigit() or wanted in _RESERVED:
                wanted = f"{kind}_{wanted}"
        base, n = wanted, 2
        while wanted in self.used_names:
            wanted, n = f"{base}_{n}", n + 1
        self.used_names.add(wanted)
        return wanted, (original if original != wanted else None)

    # ------------------------------------------------------------------ the humanoid
    def humanoid(self) -> Element:
        for e in self.all:
            if e.tag == "HAnimHumanoid" and "USE" not in e.attrs:
                return e
        # H-Anim 1.0 figures (and some 1.1 ones) have a Joint tree and no Humanoid: the
        # first joint no other joint holds is the root of a humanoid made for it.
        inner = {id(c) for e in self.all if e.tag == "HAnimJoint" for c in e.children}
        root = next((e for e in self.all if e.tag == "HAnimJoint" and "USE" not in e.attrs and id(e) not in inner), None)
        if root is not None:
            self.notes.append(f"no Humanoid node: the Joint tree of `{root.attrs.get('name') or root.attrs.get('DEF') or 'its first joint'}` is the figure")
            self.joint_tree = root
            return Element("HAnimHumanoid", {"name": "Humanoid"}, root.start, [Element(root.tag, {**root.attrs, "containerField": "skeleton", "USE": "#tree"}, root.start, [], root.length)], root.length)
        self.fail("VH632", "this X3D file has no HAnimHumanoid", self.root.children[0] if self.root.children else self.root, help="vhc imports H-Anim figures: an HAnimHumanoid with HAnimJoint nodes (VRML97: instances of the H-Anim 1.1 Humanoid and Joint PROTOs); vhc's own .wrl is one when compiled with --vrml-hanim")

    def plan(self) -> Plan:
        h = self.humanoid()
        self.names_by_def = '"vhdsl_names=hanim_DEF"' in (h.attrs.get("info") or "")
        scale = _floats(h, "scale", [1, 1, 1], 3)
        if np.ptp(scale) > 1e-12 * max(1.0, abs(scale).max()):
            self.notes.append(f"the humanoid's scale {h.attrs.get('scale')} is not uniform: its x value is used")
        self.s = float(scale[0])
        self.RH = _rotation(h, "rotation")
        self.tH = _floats(h, "translation", [0, 0, 0], 3)
        cH = _floats(h, "center", [0, 0, 0], 3)
        self.tH = self.tH + cH - self.s * (self.RH @ cH)  # T(t)·T(c)·R·S·T(−c) as one affine map
        roots = [self.resolve(c) for c in h.children if c.tag == "HAnimJoint" and c.attrs.get("containerField") == "skeleton"]
        if not roots:
            self.fail("VH633", "the HAnimHumanoid has no root joint in its `skeleton` field", h, help="put the root HAnimJoint in the humanoid with containerField='skeleton'")
        if len(roots) > 1:
            self.notes.append(f"{len(roots)} root joints: only the first ({roots[0].attrs.get('name') or roots[0].attrs.get('DEF')}) and its subtree are imported")
        for c in h.children:
            where = c.attrs.get("containerField", "children")
            if c.tag == "HAnimMotion":
                self.hanim_motions.append(self.resolve(c))
            elif where not in ("skeleton", "joints", "segments", "sites") and not c.tag.startswith("Metadata"):
                self.skip(f"the humanoid's `{where}` field", c.tag)
        self._outside(self.root, h)
        name, _ = self.vh_name("skeleton", h.attrs.get("name"), h.attrs.get("DEF") or "Humanoid")
        name = name[0].upper() + name[1:]
        joints: list[Joint] = []
        # world affine map of the parent (A x + b) and its frame F (vhdsl joint frame)
        self._walk(roots[0], -1, self.s * self.RH, self.tH, np.eye(3), self.RH, joints)
        return Plan(name, h, joints, [], self.notes)

    _STRUCTURE = {"X3D", "head", "meta", "component", "unit", "Scene", "ROUTE", "TimeSensor", "OrientationInterpolator", "PositionInterpolator"}

    def _outside(self, e: Element, humanoid: Element):
        """Note the scene's nodes outside the humanoid (geometry, viewpoints, sensors...)."""
        for c in e.children:
            if c is humanoid or c is getattr(self, "joint_tree", None):
                continue
            if c.tag not in self._STRUCTURE and not c.tag.startswith("Metadata"):
                self.skip("nodes outside the HAnimHumanoid", c.tag)
            else:
                self._outside(c, humanoid)

    def _walk(self, e: Element, parent: int, A: np.ndarray, b: np.ndarray, Fp: np.ndarray, Rfp: np.ndarray, joints: list):
        a = e.attrs
        c = _floats(e, "center", [0, 0, 0], 3)
        t = _floats(e, "translation", [0, 0, 0], 3)
        R = _rotation(e, "rotation")
        L = _rotation(e, "limitOrientation")
        if not np.allclose(_floats(e, "scale", [1, 1, 1], 3), 1.0):
            self.skip("joint scale", str(a.get("name")))
        # this joint's local map x -> t + c + R (x − c); world: A (that) + b
        Aj = A @ R
        bj = A @ (t + c - R @ c) + b
        p = Aj @ c + bj
        Rf = Rfp @ R
        F = Rf @ L
        p_parent = joints[parent].world if parent >= 0 else np.zeros(3)
        at = Fp.T @ (p - p_parent)
        orient = Fp.T @ F
        name, original = self.vh_name("joint", a.get("name"), a.get("DEF") or f"joint{len(joints)}", e)
        lo, hi = _floats(e, "llimit", []), _floats(e, "ulimit", [])
        limits = (lo, hi) if len(lo) == 3 and len(hi) == 3 else None
        if (len(lo) or len(hi)) and limits is None:
            self.notes.append(f"joint {name}: llimit/ulimit need three values each; its limits are not imported")
        j = Joint(name, original, parent, at, orient, e, L, R, limits)
        j.world, j.A, j.b, j.F, j.Rf = p, Aj, bj, F, Rf
        joints.append(j)
        index = len(joints) - 1
        for child in e.children:
            if child.tag == "HAnimJoint":
                self._walk(self.resolve(child), index, Aj, bj, F, Rf, joints)
            elif child.tag == "HAnimSegment":
                self._segment(self.resolve(child), j)
            elif child.tag == "HAnimSite":
                j.sites.append(self._site(self.resolve(child), j))
            elif child.tag not in ("MetadataString", "MetadataSet", "MetadataFloat", "MetadataInteger", "MetadataDouble", "MetadataBoolean"):
                self.skip(f"{child.tag} children of joints", name)

    def _segment(self, e: Element, j: Joint):
        a = e.attrs
        name, original = self.vh_name("segment", a.get("name"), a.get("DEF") or f"{j.name}_segment", e)
        seg = {"name": name, "original": original, "element": e, "sites": [], "mass": None, "com": None}
        mass = _floats(e, "mass", [0], 1)
        if mass.size and mass[0] > 0:
            seg["mass"] = float(mass[0])
            if a.get("centerOfMass"):
                seg["com"] = j.F.T @ (j.A @ _floats(e, "centerOfMass", [0, 0, 0], 3) + j.b - j.world)
            if a.get("momentsOfInertia"):
                self.skip("momentsOfInertia (a vhdsl segment has one radius of gyration)", name)
        for child in e.children:
            if child.tag == "HAnimSite":
                seg["sites"].append(self._site(self.resolve(child), j))
            elif child.tag.startswith("Metadata"):
                continue
            else:
                seg.setdefault("geometry", 0)
                seg["geometry"] += 1
        if seg.get("geometry"):
            self.skip("geometry under segments", name)
        j.segments.append(seg)

    def _site(self, e: Element, j: Joint) -> dict:
        a = e.attrs
        name, original = self.vh_name("site", a.get("name"), a.get("DEF") or f"{j.name}_site", e)
        world = j.A @ _floats(e, "translation", [0, 0, 0], 3) + j.b
        return {"name": name, "original": original, "element": e, "at": j.F.T @ (world - j.world)}

    # ------------------------------------------------------------------ DOFs and motions
    def motions(self, plan: Plan) -> None:
        """TimeSensor -> interpolators -> joint fields, from the ROUTEs (see the module
        docstring); sets each joint's DOFs and ``plan.motions``."""
        by_element = {id(j.element): i for i, j in enumerate(plan.joints)}
        routes = [e for e in self.all if e.tag == "ROUTE"]
        used: set[int] = set()
        out_of = {}  # fromNode DEF -> [(route index, route)]
        for k, r in enumerate(routes):
            out_of.setdefault(r.attrs.get("fromNode"), []).append((k, r))
        raw = []
        motion_names: set[str] = set()
        for timer in [e for e in self.all if e.tag == "TimeSensor" and "USE" not in e.attrs]:
            tdef = timer.attrs.get("DEF")
            tracks = []  # (joint index, "rotation" | "translation", times fractions, values, rounding (rad))
            for k, r in out_of.get(tdef, []):
                if r.attrs.get("fromField") != "fraction_changed":
                    continue
                interp = self.defs.get(r.attrs.get("toNode"))
                if interp is None or interp.tag not in ("OrientationInterpolator", "PositionInterpolator"):
                    continue
                used.add(k)
                for k2, r2 in out_of.get(r.attrs.get("toNode"), []):
                    target = self.defs.get(r2.attrs.get("toNode"))
                    field_ = (r2.attrs.get("toField") or "").removeprefix("set_").removesuffix("_changed")
                    if target is None or id(target) not in by_element or field_ not in ("rotation", "translation"):
                        continue
                    kind = "rotation" if interp.tag == "OrientationInterpolator" else "translation"
                    if kind != field_:
                        continue
                    used.add(k2)
                    key = _floats(interp, "key", [])
                    values = _floats(interp, "keyValue", [])
                    width = 4 if kind == "rotation" else 3
                    if len(key) == 0 or values.size != width * len(key):
                        self.notes.append(f"{interp.attrs.get('DEF')}: {len(key)} keys but {values.size / width:g} key values; not imported")
                        continue
                    values = values.reshape(-1, width)
                    if np.any(np.diff(key) < 0):
                        self.notes.append(f"{interp.attrs.get('DEF')}: its keys do not increase; not imported")
                        continue
                    # how far a key read may be from the written one (geodesic rad)
                    off = hanim_limits.tolerance(hanim_limits.rounding(interp.attrs.get("keyValue")), 0.0) if kind == "rotation" else 0.0
                    tracks.append((by_element[id(target)], kind, key, values, off))
            if not tracks:
                continue
            stem = re.sub(r"(?i)[-_]?timer$", "", tdef or "") or tdef
            name, _ = self.vh_name("motion", stem, f"motion{len(raw)}")
            cycle = float(_floats(timer, "cycleInterval", [1.0], 1)[0])
            if cycle <= 0:
                raise BadField(timer, "cycleInterval", "is not positive (a TimeSensor's cycle must last)")
            loop = (timer.attrs.get("loop") or "false").strip().lower() == "true"
            raw.append({"name": name, "original": tdef, "element": timer, "duration": cycle, "loop": loop, "tracks": tracks})
            for j, kind, *_ in tracks:
                if kind == "translation":
                    plan.joints[j].translated = True
        left = len(routes) - len(used)
        if left:
            self.notes.append(f"{left} ROUTE(s) that do not run a TimeSensor into an interpolator into an HAnimJoint are not imported (sensors, scripts, viewpoints, ...)")
        dense = [d for d in (self._hanim_motion(plan, e, len(raw) + k) for k, e in enumerate(self.hanim_motions)) if d is not None]
        turns: dict[int, list] = {}
        for m in raw:
            for j, kind, _, values, off in m["tracks"]:
                if kind == "rotation":
                    joint = plan.joints[j]
                    turns.setdefault(j, []).append((joint.L.T @ joint.R.T @ axis_angle_matrices(values) @ joint.L, off))
        for m in dense:
            for j, track in m["joints"].items():
                if track["rotation"] is not None:
                    joint = plan.joints[j]
                    turns.setdefault(j, []).append((joint.L.T @ joint.R.T @ track["rotation"] @ joint.L, track["off"]))
                if track["position"] is not None:
                    plan.joints[j].translated = True
        for i, j in enumerate(plan.joints):
            keyed = turns.get(i, [])
            j.order = self._order(
                j,
                np.concatenate([D for D, _ in keyed]) if keyed else np.zeros((0, 3, 3)),
                np.concatenate([np.full(len(D), off) for D, off in keyed]) if keyed else np.zeros(0),
            )
            j.dofs = self._dofs(j)
        plan.motions = [self._motion(plan, m) for m in raw] + [self._dense(plan, m) for m in dense]

    def _hanim_motion(self, plan: Plan, e: Element, index: int) -> dict | None:
        """An HAnimMotion's frames per joint: {joint index: {"rotation": (N, 3, 3) |
        None, "position": (N, 3) | None, "channels": [...], "columns": slice}}, or None
        (with a note) when its fields do not describe a table."""
        a = e.attrs
        label = a.get("name") or a.get("DEF") or f"HAnimMotion {index}"
        by_name = {}
        for i, j in enumerate(plan.joints):
            for key in (j.element.attrs.get("name"), j.element.attrs.get("DEF"), j.name):
                if key:
                    by_name.setdefault(key, i)
        joints = (a.get("joints") or "").replace('"', " ").split()
        words = (a.get("channels") or "").replace('"', " ").split()
        layout, k, column = [], 0, 0
        while k < len(words):
            if not words[k].isdigit():
                self.notes.append(f"HAnimMotion {label}: its channels do not read as `COUNT NAME ...` per joint; not imported")
                return None
            n = int(words[k])
            names = words[k + 1 : k + 1 + n]
            if len(names) != n or any(c not in CHANNELS for c in names):
                self.notes.append(f"HAnimMotion {label}: channel list `{' '.join(words[k:k + 1 + n])}` is not a count followed by that many of {', '.join(CHANNELS)}; not imported")
                return None
            layout.append((names, column))
            column += n
            k += 1 + n
        if len(layout) != len(joints) or not joints:
            self.notes.append(f"HAnimMotion {label}: {len(joints)} joints but {len(layout)} channel groups; not imported")
            return None
        text = a.get("values") or ""
        tokens = text.replace(",", " ").split()
        values = _floats(e, "values", [])
        if column == 0 or values.size == 0 or values.size % column:
            self.notes.append(f"HAnimMotion {label}: {values.size} values are not whole frames of {column} channels; not imported")
            return None
        frames = values.reshape(-1, column)
        duration = float(_floats(e, "frameDuration", [0.1], 1)[0])
        if duration <= 0:
            raise BadField(e, "frameDuration", "is not positive (the time from one frame to the next)")
        for field_, default in (("frameIncrement", "1"), ("startFrame", "0"), ("endFrame", None)):
            if a.get(field_) not in (None, default) and not (field_ == "endFrame" and a.get(field_).strip() in ("-1", "0", str(len(frames) - 1))):
                self.notes.append(f"HAnimMotion {label}: its {field_} ({a.get(field_)}) is not honoured; every frame is imported")
        out = {}
        rounding = hanim_limits.rounding(text)
        for name, (channels, start) in zip(joints, layout):
            if name not in by_name:
                self.notes.append(f"HAnimMotion {label}: joint `{name}` is not in the skeleton; its channels are not imported")
                continue
            j = by_name[name]
            rotation = position = None
            turns = [(c, start + m) for m, c in enumerate(channels) if c.endswith("rotation")]
            moves = [(c, start + m) for m, c in enumerate(channels) if c.endswith("position")]
            if turns:
                rotation = np.broadcast_to(np.eye(3), (len(frames), 3, 3)).copy()
                for c, col in turns:  # composed in the listed order: R = R1 · R2 · R3
                    rotation = rotation @ axis_turns(CHANNELS[c], np.radians(frames[:, col]))
            if moves:
                position = np.zeros((len(frames), 3))
                given = _floats(plan.joints[j].element, "translation", [0, 0, 0], 3)
                position[:] = given
                for c, col in moves:
                    position[:, CHANNELS[c]] = frames[:, col]
            # Euler channels in degrees, each rounded by the file's digits
            off = hanim_limits.tolerance(np.radians(rounding), 0.0, euler_keys=len(turns)) if turns else 0.0
            out[j] = {"rotation": rotation, "position": position, "channels": channels, "turns": turns, "tokens": (tokens, column), "off": off}
        if not out:
            return None
        name, _ = self.vh_name("motion", label, f"motion{index}")
        loop = (a.get("loop") or "false").strip().lower() == "true"
        return {"name": name, "element": e, "frame_duration": duration, "frames": len(frames), "loop": loop, "joints": out}

    def _dense(self, plan: Plan, m: dict) -> dict:
        """The dense motion's columns: [(joint, dof, unit, texts (N,))], each joint's
        channels either the file's own numbers (a free joint at rest rotation identity
        whose channels are its DOFs in order) or the DOF values that give the same
        composed rotation / position exactly (shortest round-trip text)."""
        columns = []
        for j, track in m["joints"].items():
            joint = plan.joints[j]
            tokens, width = track["tokens"]
            if track["position"] is not None:
                parent = plan.joints[joint.parent] if joint.parent >= 0 else None
                A = (parent.F.T @ parent.A) if parent is not None else self.s * self.RH
                rest = _floats(joint.element, "translation", [0, 0, 0], 3)
                q = (joint.orient.T @ A @ (track["position"] - rest).T).T
                for k, d in enumerate(("tx", "ty", "tz")):
                    columns.append((joint.name, d, "m", _texts(q[:, k])))
            if track["rotation"] is None or not joint.order:
                continue
            own = [("r" + c[0].lower()) for c, _ in track["turns"]]
            plain = np.allclose(joint.L, np.eye(3), atol=0) and np.allclose(joint.R, np.eye(3), atol=0)
            if joint.limits is None and plain and tuple(own) == tuple(joint.order):
                for (c, col), d in zip(track["turns"], own):
                    columns.append((joint.name, d, "deg", tokens[col::width]))
                continue
            D = joint.L.T @ joint.R.T @ track["rotation"] @ joint.L
            angles = self._limited(joint, D)
            for k, d in enumerate(joint.order):
                columns.append((joint.name, d, "rad", _texts(angles[:, k])))
        return {**m, "columns": columns}

    def _order(self, j: Joint, turns: np.ndarray, off: np.ndarray) -> tuple[str, ...]:
        """The rotation DOFs of ``j``, in order: rz, rx, ry for a free joint; for a
        limited one its unlocked axes, in the first order (Z-X-Y first) in which every
        keyed rotation ``turns`` (N, 3, 3) is a rotation about those axes alone (to the
        file's rounding) inside the limits: some angles inside the limits make a
        rotation within the key's rounding ``off`` (N,) (plus the limits' rounding) of
        it, decided in rotation space (hanim_limits.py), so a key at gimbal lock whose
        decomposition splits its angles outside the limits is inside when another split
        is. When no order keeps the motion inside the file's own limits, the rotation is
        kept and the limits dropped."""
        if j.limits is None:
            return ZXY
        lo, hi = j.limits
        free = [d for d in ZXY if not (lo[AXIS[d]] == 0 and hi[AXIS[d]] == 0)]
        if not free or not len(turns):
            return tuple(free)
        bounds = [(float(min(lo[AXIS[d]], hi[AXIS[d]])), float(max(lo[AXIS[d]], hi[AXIS[d]]))) for d in ZXY]
        e = j.element.attrs
        off = off + hanim_limits.tolerance(0.0, hanim_limits.rounding(f"{e.get('llimit') or ''} {e.get('ulimit') or ''}"))
        representable, worst = None, None
        for perm in itertools.permutations(free):
            angles, residual = self._angles(turns, perm)
            if residual.max() > LOCKED:
                continue
            representable = representable or perm
            limits = np.array([bounds[ZXY.index(d)] for d in perm])
            beyond = hanim_limits.beyond(turns, tuple(AXIS[d] for d in perm), limits[:, 0], limits[:, 1], off)
            if beyond <= 0:  # every key: some in-limit angles make it, to the rounding
                return tuple(perm)
            worst = beyond if worst is None else min(worst, beyond)
        if representable is None:
            self.notes.append(f"joint {j.name}: the motions turn it about an axis its limits lock (llimit = ulimit = 0); that part of its rotation is dropped")
            return tuple(free)
        self.notes.append(f"joint {j.name}: its motions go outside its own llimit/ulimit in every axis order (by {math.degrees(worst):.3g} deg or more beyond the file's rounding); its limits are dropped")
        j.limits = None
        return tuple(representable)

    def _limited(self, joint: Joint, D: np.ndarray) -> np.ndarray:
        """(N, len(order)) angles about ``joint``'s rotation DOFs for its DOF rotations
        ``D`` (N, 3, 3): for a limited joint the in-limit angles whose rotation is nearest
        (a key inside already keeps its exact angles), else the decomposition."""
        names = list(joint.order)
        if joint.limits is None:
            return self._angles(D, names)[0]
        bounds = np.array([(lo, hi) for d, lo, hi in joint.dofs if d.startswith("r")])
        return hanim_limits.inside(D, tuple(AXIS[d] for d in names), bounds[:, 0], bounds[:, 1])[0]

    @staticmethod
    def _angles(turns: np.ndarray, order) -> tuple[np.ndarray, np.ndarray]:
        """(angles (N, len(order)), residual (N,)) of rotations about ``order``'s axes."""
        axes = tuple(AXIS[d] for d in order)
        if len(axes) == 3:
            return euler(turns, axes), np.zeros(len(turns))
        return about_axes(turns, axes)

    def _dofs(self, j: Joint) -> list:
        """[(dof, lo, hi)] by the rule in the module docstring (limits in rad, None = free)."""
        dofs = [(d, None, None) for d in ("tx", "ty", "tz")] if j.translated else []
        if j.limits is None:
            return dofs + [(d, None, None) for d in j.order]  # free, or limits dropped
        lo, hi = j.limits
        return dofs + [(d, float(min(lo[AXIS[d]], hi[AXIS[d]])), float(max(lo[AXIS[d]], hi[AXIS[d]]))) for d in j.order]

    def _motion(self, plan: Plan, m: dict) -> dict:
        """{name, duration, loop, keys: {time: [(joint, dof, value)]}} with the DOF
        values that reproduce each key's orientation / position exactly."""
        keys: dict[float, list] = {}
        jumps = []
        for j, kind, key, values, _ in m["tracks"]:
            joint = plan.joints[j]
            key, values, jumped = _hold_ends(key, values, kind, m["loop"])
            if jumped:
                jumps.append(joint.name)
            times = key * m["duration"]
            if kind == "rotation":
                # the DOF rotation (rest frame to keyed frame), in the joint's own axes
                D = joint.L.T @ joint.R.T @ axis_angle_matrices(values) @ joint.L
                names = list(joint.order)
                angles = self._limited(joint, D) if names else np.zeros((len(D), 0))
                for t, row in zip(times, angles):
                    keys.setdefault(float(t), []).extend((joint.name, d, float(row[k])) for k, d in enumerate(names))
            else:
                parent = plan.joints[joint.parent] if joint.parent >= 0 else None
                A = (parent.F.T @ parent.A) if parent is not None else self.s * self.RH
                rest = _floats(joint.element, "translation", [0, 0, 0], 3)
                q = (joint.orient.T @ A @ (values - rest).T).T
                for t, row in zip(times, q):
                    keys.setdefault(float(t), []).extend((joint.name, d, float(v)) for d, v in zip(("tx", "ty", "tz"), row))
        if jumps:
            self.notes.append(
                f"motion {m['name']}: {len(jumps)} track(s) ({', '.join(jumps[:4])}) end the cycle away from where they start, a jump at the loop's wrap;"
                f" vhdsl loops continuously, so they turn back over the last {WRAP:g} of the cycle"
            )
        return {**m, "keys": dict(sorted(keys.items()))}


WRAP = 1e-6  # of the cycle: where a loop that jumps at its wrap turns back instead
#: HAnimMotion channel names -> the axis (0, 1, 2) they turn about or move along
CHANNELS = {"Xrotation": 0, "Yrotation": 1, "Zrotation": 2, "Xposition": 0, "Yposition": 1, "Zposition": 2}


def _texts(values: np.ndarray) -> list:
    """Each value as its shortest round-trip text (``repr``): reads back as the same double."""
    return list(map(repr, (np.asarray(values, dtype=float) + 0.0).tolist()))  # + 0.0: no -0.0


def _hold_ends(key: np.ndarray, values: np.ndarray, kind: str, loop: bool):
    """The keys (fractions) and values vhdsl needs for what a browser does outside and
    at the ends of an interpolator's keys: it holds the first value before the first
    key and the last after the last; a vhdsl loop instead heads back to its first key
    (a key at the duration is its key at 0). Returns (key, values, jumped)."""
    key = np.clip(np.asarray(key, dtype=float), 0.0, 1.0)
    keep = np.r_[True, np.diff(key) > 0]  # a repeated key (a step): the first one stays
    key, values = key[keep], values[keep]
    if key[0] > 0:
        key, values = np.r_[0.0, key], np.vstack([values[:1], values])
    jumped = False
    if loop:
        same = _same(values[0], values[-1], kind)
        if key[-1] >= 1.0 and not same:
            key = key.copy()
            key[-1] = 1.0 - WRAP
            jumped = True
        elif key[-1] < 1.0 and not same:
            key, values = np.r_[key, 1.0 - WRAP], np.vstack([values, values[-1:]])
            jumped = True
    return key, values, jumped


def _same(a: np.ndarray, b: np.ndarray, kind: str) -> bool:
    if kind == "rotation":
        return bool(np.abs(axis_angle_matrices(a[None]) - axis_angle_matrices(b[None])).max() < 1e-9)
    return bool(np.abs(a - b).max() < 1e-12)


# ---------------------------------------------------------------------- the module text


def _num(v: float) -> str:
    """A number as short as round-trips to 1e-12 (no exponent: .vh has none for -0)."""
    if abs(v) < 5e-13:
        return "0"
    text = f"{v:.12f}".rstrip("0").rstrip(".")
    return text if text not in ("-0", "") else "0"


def _vec(v) -> str:
    return "(" + ", ".join(_num(float(x)) for x in v) + ")"


def _has_original() -> bool:
    """Whether the language has `original "..."` (issue9's original names); until it
    does, the file's names are kept as comments on the same lines."""
    from vhdsl.syntax.grammar import grammar_text

    return "original_decl" in grammar_text()


def _quote(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def _orient(m: np.ndarray) -> str | None:
    """`orient (axis) angle rad` text for a rotation matrix, or None for the identity."""
    q = quaternion(m)
    s = float(np.linalg.norm(q[1:]))
    if s < 1e-13:
        return None
    return f"orient {_vec(q[1:] / s)} {_num(2.0 * math.atan2(s, q[0]))} rad"


class _Text:
    """Lines of .vh text, each remembering the span of the X3D element it comes from."""

    def __init__(self):
        self.lines: list[tuple[str, Span | None]] = []

    def add(self, text: str, span: Span | None):
        self.lines.append((text, span))

    def text(self) -> str:
        return "\n".join(t for t, _ in self.lines) + "\n"


def render(plan: Plan, path: str) -> _Text:
    out = _Text()
    keep = _has_original()
    hs = plan.skeleton_element.span(path)
    out.add(f"// Imported by vhc from {path.replace(chr(92), '/').split('/')[-1]} (H-Anim, {plan.syntax}); see docs/cli.md#vhc-import.", hs)
    for note in plan.notes:
        out.add(f"// not imported: {note}", hs)
    out.add("", hs)
    out.add(f"skeleton {plan.skeleton} {{", hs)
    for i, j in enumerate(plan.joints):
        js = j.element.span(path)
        where = "root" if j.parent < 0 else f"of {plan.joints[j.parent].name}"
        out.add(f"    joint {j.name} {where} {{", js)
        if j.original is not None:
            out.add(f"        {'' if keep else '// '}original {_quote(j.original)}", js)
        out.add(f"        at {_vec(j.at)} m", js)
        orient = _orient(j.orient)
        if orient:
            out.add(f"        {orient}", js)
        if j.dofs:
            parts = [d if lo is None else f"{d} [{_num(lo)} {'m' if d[0] == 't' else 'rad'}, {_num(hi)} {'m' if d[0] == 't' else 'rad'}]" for d, lo, hi in j.dofs]
            out.add(f"        dof {', '.join(parts)}", js)
        segments = list(j.segments)
        if j.sites and not segments:
            segments = [{"name": f"{j.name}_sites", "original": None, "element": j.element, "sites": [], "mass": None, "com": None}]
            plan.notes.append(f"joint {j.name}: its sites sit on a segment `{j.name}_sites` vhc adds")
        if j.sites:
            segments[0] = {**segments[0], "sites": list(j.sites) + segments[0]["sites"]}
        children = [c for c in plan.joints if c.parent == i]
        for n, seg in enumerate(segments):
            ss = seg["element"].span(path)
            target = children[0].at if children and n == 0 else None
            if target is None or np.linalg.norm(target) < 1e-9:
                target = seg["sites"][0]["at"] if seg["sites"] else seg["com"]
            length = float(np.linalg.norm(target)) if target is not None else 0.0
            out.add(f"        segment {seg['name']} {{", ss)
            if seg["original"] is not None:
                out.add(f"            {'' if keep else '// '}original {_quote(seg['original'])}", ss)
            if length > 1e-9:
                direction = target / length
                out.add(f"            length {_num(length)} m", ss)
                out.add(f"            direction {_vec(direction)}", ss)
            else:
                out.add("            length 0.01 m  // no child joint, site or centre of mass gives it one", ss)
                direction = np.array([0.0, -1.0, 0.0])
                length = 0.01
            if seg["mass"]:
                out.add(f"            mass {_num(seg['mass'])} kg", ss)
                if seg["com"] is not None:
                    fraction = float(np.dot(seg["com"], direction)) / length
                    if 0.0 <= fraction <= 1.0 and np.linalg.norm(seg["com"] - fraction * length * direction) < 1e-6:
                        out.add(f"            com {_num(fraction)}", ss)
            for site in seg["sites"]:
                tail = "" if site["original"] is None else (f" original {_quote(site['original'])}" if keep else f"  // original {_quote(site['original'])}")
                out.add(f"            site {site['name']} at {_vec(site['at'])} m{tail}", site["element"].span(path))
            out.add("        }", ss)
        out.add("    }", js)
    out.add("}", hs)
    for m in plan.motions:
        if "columns" in m:
            _render_dense(out, m, plan, path)
            continue
        ms = _motion_head(out, m, plan, path, f"duration {_num(m['duration'])} s")
        for t, assignments in m["keys"].items():
            body = "; ".join(f"{j}.{d} = {_num(v)} {'m' if d[0] == 't' else 'rad'}" for j, d, v in assignments)
            out.add(f"    key {_num(t)} s {{ {body} }}", ms)
        out.add("}", ms)
    return out


def _motion_head(out: _Text, m: dict, plan: Plan, path: str, timing: str):
    """The opening lines of an imported motion (a blank line, its header, ``timing`` —
    its duration or rate —, loop or once, slerp), at the span of its element; returns
    that span for the lines that follow."""
    ms = m["element"].span(path)
    out.add("", ms)
    out.add(f"motion {m['name']} of {plan.skeleton} {{", ms)
    out.add(f"    {timing}", ms)
    out.add("    loop" if m["loop"] else "    once", ms)
    out.add("    interpolate slerp", ms)
    return ms


def _render_dense(out: _Text, m: dict, plan: Plan, path: str) -> None:
    """An HAnimMotion as a dense motion: rate 1 / frameDuration, the browser's slerp
    between frames, one column per channel."""
    ms = _motion_head(out, m, plan, path, f"rate 1 / {repr(m['frame_duration'])} s")
    out.add("    channels " + ", ".join(f"{j}.{d} {unit}" for j, d, unit, _ in m["columns"]), ms)
    out.add("    frames {|", ms)
    for row in zip(*(texts for _, _, _, texts in m["columns"])):
        out.add("        " + " ".join(row), ms)
    out.add("    |}", ms)
    out.add("}", ms)


# ---------------------------------------------------------------------- entry points


def parse_scene(source: SourceFile) -> tuple[Element, str]:
    """(the scene model of ``source``, the name of its syntax). The syntax is told by the
    file's first bytes (``<`` XML; ``#VRML``/``#X3D`` classic), else by its suffix."""
    from vhdsl.importers.hanim_classic import parse_classic
    from vhdsl.importers.hanim_xml import parse_xml

    head = source.data.lstrip(b"\xef\xbb\xbf \t\r\n")[:6]
    name = source.path.lower()
    if head.startswith(b"<") or (not head.startswith(b"#") and name.endswith(XML_SUFFIXES)):
        return parse_xml(source), "X3D XML"
    return parse_classic(source, suffix_vrml=name.endswith(VRML_SUFFIXES))


def plan_of(source: SourceFile) -> tuple[Plan | None, list[Diagnostic]]:
    """The import plan of an H-Anim file, or None and the diagnostic that stops it."""
    try:
        root, syntax = parse_scene(source)
        reader = _Reader(source, root)
        reader.notes.extend(getattr(root, "notes", []))
        plan = reader.plan()
        plan.syntax = syntax
        reader.motions(plan)
        plan.notes = reader.summary()
    except BadField as error:
        e, name, why = error.args
        return None, [diagnostic("VH637", f"the `{name}` field of this {e.tag} {why}", e.span(source.path), help=f"write `{name}` as the X3D field type says (numbers, e.g. `0 0.82 0` for a position)")]
    except X3DError as error:
        return None, [error.diagnostic]
    return plan, []


def _note(plan: Plan, source: SourceFile) -> list[Diagnostic]:
    if not plan.notes:
        return []
    shown = "; ".join(plan.notes[:8]) + (f"; and {len(plan.notes) - 8} more (see the comments at the top of `vhc import`'s output)" if len(plan.notes) > 8 else "")
    return [diagnostic("VH640", f"not imported from this H-Anim file: {shown}", plan.skeleton_element.span(source.path), help="vhdsl describes the skeleton and its motions; the rest of the scene stays in the X3D file")]


def to_text(source: SourceFile, options=None) -> tuple[str | None, list[Diagnostic]]:
    """The imported module as .vh text (for `vhc import`, which lays it out with the
    formatter: :data:`CANONICAL` is False)."""
    plan, problems = plan_of(source)
    if plan is None:
        return None, problems
    return render(plan, source.path).text(), _note(plan, source)


def read(source: SourceFile, options=None):
    """``(ast.Module | None, diagnostics)``: the module the text of :func:`to_text`
    parses to, every node's span moved onto the X3D element it comes from."""
    from vhdsl.syntax.parser import parse_source

    plan, problems = plan_of(source)
    if plan is None:
        return None, problems
    lines = render(plan, source.path)
    text = lines.text()
    generated = SourceFile(source.path, text, text.encode("utf-8"))
    tree, diagnostics = parse_source(generated)
    if tree is None or diagnostics:
        raise RuntimeError(f"the H-Anim importer wrote .vh text that does not parse: {[d.message for d in diagnostics]}")
    starts = np.cumsum([0] + [len(t.encode("utf-8")) + 1 for t, _ in lines.lines])
    whole = Span(source.path, 0, len(source.data))

    def origin(span: Span) -> Span:
        line = int(np.searchsorted(starts, span.start, side="right")) - 1
        found = lines.lines[line][1] if 0 <= line < len(lines.lines) else None
        return found or whole

    def move(node):
        from vhdsl.syntax import ast

        if isinstance(node, ast.Node):
            node.span = origin(node.span)
            for name in type(node).model_fields:
                if name != "span":
                    move(getattr(node, name))
        elif isinstance(node, (list, tuple)):
            for item in node:
                move(item)

    move(tree)
    tree.span = whole
    return tree, _note(plan, source)
