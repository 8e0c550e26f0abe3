"""The table of diagnostic codes.

Every diagnostic vhc can emit has a row here: a stable code, a dotted name, its
default severity and a one-line summary. Codes are grouped by hundreds:

* ``VH0xx`` syntax — the text is not a .vh module;
* ``VH1xx`` structure — names, the joint tree, units, values, imports;
* ``VH2xx`` anthropometry, ``VH3xx`` kinematics (the lint rule set);
* ``VH4xx`` motion — keys, frames, durations, limits;
* ``VH5xx`` style;
* ``VH6xx`` import — a foreign file (BVH, ...) that cannot be read as it claims;
* ``VH7xx`` formats in and out — what a back end (or an importer) has to change or
  cannot carry;
* ``VH9xx`` the tool itself (I/O, internal errors).

A code is never reused for another meaning once released.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from vhdsl.diagnostics.model import Diagnostic, Label, Severity
from vhdsl.source import Span


@dataclass(frozen=True, slots=True)
class Code:
    """One row of the table: ``code`` (VHnnn), ``name`` (group.kebab-name),
    ``severity`` (default), ``summary`` (what it reports, one line), ``doc`` (the
    What it does / Why / Example / Fix text, when the row carries its own; see
    :func:`documentation`)."""

    code: str
    name: str
    severity: Severity
    summary: str
    doc: str = ""


E, W, N = Severity.ERROR, Severity.WARNING, Severity.NOTE

_TABLE = [
    # -- syntax
    Code("VH001", "syntax.unexpected-token", E, "a token that cannot stand here"),
    Code("VH002", "syntax.unexpected-character", E, "a character that starts no token"),
    Code("VH003", "syntax.unexpected-end", E, "the file ends inside a construct"),
    Code("VH004", "syntax.unterminated", E, "a comment, string or frame table is not closed"),
    Code("VH005", "syntax.encoding", E, "the file is not valid UTF-8"),
    Code("VH006", "syntax.frame-table", E, "a frame table holds something other than numbers"),
    Code("VH007", "syntax.too-deep", E, "an expression nested deeper than the documented limit"),
    # -- structure
    Code("VH101", "structure.unknown-name", E, "a name that is not declared"),
    Code("VH102", "structure.duplicate-name", E, "a name declared twice in one scope"),
    Code("VH103", "structure.no-root", E, "a skeleton without a root joint"),
    Code("VH104", "structure.multiple-roots", E, "a skeleton with more than one root joint"),
    Code("VH105", "structure.cycle", E, "joints whose parents form a cycle"),
    Code("VH106", "structure.duplicate-property", E, "a property given twice"),
    Code("VH107", "structure.duplicate-dof", E, "the same DOF declared twice on a joint"),
    Code("VH108", "structure.no-placement", E, "a joint whose rest offset cannot be found"),
    Code("VH109", "structure.mirror-name", E, "a mirrored name without an l_/r_ prefix"),
    Code("VH110", "structure.missing-unit", E, "a bare number where a unit is required"),
    Code("VH111", "structure.wrong-unit", E, "a quantity of the wrong kind (e.g. a length for an angle)"),
    Code("VH112", "structure.invalid-value", E, "a value outside what the property allows"),
    Code("VH113", "structure.import-not-found", E, "a `use` that names no module or file"),
    Code("VH114", "structure.import-cycle", E, "modules that use each other"),
    Code("VH115", "structure.unknown-dof", E, "a DOF the joint does not declare"),
    Code("VH116", "structure.import-too-deep", E, "modules used in a chain deeper than the documented limit"),
    Code("VH117", "structure.tree-too-deep", E, "a joint tree deeper than the documented limit"),
    Code("VH118", "structure.import-not-vh", E, "a `use` path that does not name a .vh file"),
    Code("VH119", "structure.import-outside-project", E, "a relative `use` that leaves the project's folder"),
    # -- motion
    Code("VH401", "motion.dof-set-twice", E, "one DOF set twice in one key"),
    Code("VH402", "motion.keys-out-of-order", E, "a key earlier than the key before it"),
    Code("VH403", "motion.key-outside-duration", E, "a key before 0 or after the duration"),
    Code("VH404", "motion.value-outside-limits", E, "a key value outside its DOF's limits"),
    Code("VH405", "motion.missing-duration", E, "a motion whose duration cannot be known"),
    Code("VH406", "motion.mixed-forms", E, "a motion with both keys and frames"),
    Code("VH407", "motion.frame-shape", E, "a frame row with the wrong number of values"),
    Code("VH408", "motion.incomplete-frames", E, "frames without a rate or without channels"),
    Code("VH409", "motion.empty", E, "a motion with no keys and no frames"),
    # -- motion algebra (issue 12: VH450–VH469; its lint rules VH470–VH479)
    Code("VH450", "motion.unknown-motion", E, "a motion expression names a motion that is not declared or used"),
    Code("VH451", "motion.composition-cycle", E, "motions made of each other"),
    Code("VH452", "motion.skeleton-mismatch", E, "motions of different skeletons composed together"),
    Code("VH453", "motion.composed-settings", E, "a composed motion that also has keys, frames or timing settings"),
    Code("VH454", "motion.crossfade", E, "a crossfade that is negative or longer than a clip it joins"),
    Code("VH455", "motion.repeat-count", E, "a repeat count that is not a whole number of at least 1"),
    Code("VH456", "motion.warp-range", E, "a trim or offset outside the motion it warps"),
    Code("VH457", "motion.factor", E, "a speed factor or weight out of range"),
    Code("VH458", "motion.root-carry", E, "a root that cannot be carried over"),
    Code("VH459", "motion.no-mirror-image", E, "a DOF with no mirror image"),
    Code("VH460", "motion.weight-keys", E, "blend weight keys out of order or summing to zero"),
    # -- constraints (issue11: VH430-VH449; VH430-VH432 were the derived motion's own
    # checks before `from` became the motion algebra's: VH450-VH453 now)
    Code("VH433", "constraint.time", E, "a constraint's time outside the motion, or an interval that ends before it starts",
         "## What it does\nReports a time of `at`/`from ... to ...` outside [0, duration], or `from B to A` with A < B.\n"
         "## Why\nThe constraint would hold at no frame of the motion.\n"
         "## Example\n```vh\nplant l_talocrural from 2 s to 1 s\n```\n"
         "## Fix\nGive times inside the motion, earlier first."),
    Code("VH434", "constraint.no-dofs", E, "a constraint that no allowed DOF can move",
         "## What it does\nReports a constraint whose `moving chain` does not lead to the target, whose chain's joints declare no DOF, or a chain whose first joint is not above its last.\n"
         "## Why\nThe solver could not move the target at all: the result would silently ignore the constraint.\n"
         "## Example\n```vh\nreach l_hand_tip to (0.3, 1.2, 0.3) m at 1 s moving chain r_shoulder to r_elbow\n```\n"
         "## Fix\nName a chain that ends at the target's joint (or above it) and has DOFs, or let the whole body move (`moving body`)."),
    Code("VH435", "constraint.unreachable", E, "a constraint the solver cannot meet within its tolerance",
         "## What it does\nReports a constraint that still misses its goal after the solver has used every allowed DOF within its limits; the message says by how much and at which time.\n"
         "## Why\nA partial result would look right and be wrong; vhc never writes one.\n"
         "## Example\n```vh\nreach l_hand_tip to (0, 3, 0) m at 1 s   // 3 m up: out of reach\n```\n"
         "## Fix\nMove the goal within reach, let more joints move, or widen limits that are too tight."),
    Code("VH436", "constraint.conflict", E, "constraints that cannot hold together",
         "## What it does\nReports two constraints that ask for different things of one target at one time, or that the solver cannot meet together although each could be met alone.\n"
         "## Why\nThe solver would trade one against the other and meet neither.\n"
         "## Example\n```vh\npin l_talocrural at (0.1, 0.08, 0) m from 0 s to 2 s\npin l_talocrural at (0.1, 0.08, 0.5) m from 1 s to 3 s\n```\n"
         "## Fix\nMake the intervals disjoint, or give the goals that can both hold."),
    Code("VH437", "constraint.no-image", E, "a constraint of a retargeted motion whose site or joint has no image on the target skeleton",
         "## What it does\nReports a `retarget(M)` of a constrained motion M where a site or joint that one of M's constraints names (its target, anchor or `moving chain`) has no corresponding name on the skeleton the motion is moved to.\n"
         "## Why\nThe constraints are solved again on the target skeleton; one that names nothing there would be dropped silently.\n"
         "## Example\n```vh\nmotion walk_robot of Robot { from retarget(walk_planted) }   // Robot has no `l_talocrural`\n```\n"
         "## Fix\nMap the name: `retarget(walk_planted, ankle_l = l_talocrural)` (TARGET = SOURCE)."),
    Code("VH438", "constraint.not-carried", W, "constraints inside a retargeted expression that retarget cannot carry over",
         "## What it does\nReports a `retarget(EXPR)` where a constrained motion sits inside EXPR under an operation that retarget cannot move its constraints through: `mirror`, `offset`, or an operation of several motions (`then`, `blend`, `layer`, `mask`). Constraints under `speed`, `reverse`, `trim` and `repeat` (and a derived motion's own) are carried over, their intervals moved with the time.\n"
         "## Why\nThe motion is moved onto another skeleton without them, so what they held (a planted foot) no longer holds there.\n"
         "## Example\n```vh\nmotion robot_walk of Robot { from retarget(mirror walk_planted) }\n```\n"
         "## Fix\nRetarget the constrained motion and compose the result (`mirror retarget(walk_planted)` in a motion of the target), or add the constraints to the retargeted motion."),
    # -- formats in and out
    # -- import of BVH (VH601-VH629)
    Code("VH601", "import.bvh-syntax", E, "a BVH hierarchy with something BVH does not allow at that point"),
    Code("VH602", "import.bvh-braces", E, "unbalanced braces in a BVH hierarchy"),
    Code("VH603", "import.bvh-unknown-channel", E, "a BVH channel name that is not one of the six"),
    Code("VH604", "import.bvh-channel-count", E, "a CHANNELS count that disagrees with the names listed"),
    Code("VH605", "import.bvh-missing-motion", E, "a BVH file without its MOTION section"),
    Code("VH606", "import.bvh-frame-count", E, "a BVH frame count that disagrees with the rows"),
    Code("VH607", "import.bvh-row-length", E, "a BVH frame row with the wrong number of values"),
    Code("VH608", "import.bvh-not-a-number", E, "a value in a BVH file that is not a number"),
    Code("VH609", "import.bvh-frame-time", E, "a zero, negative or missing BVH frame time"),
    Code("VH610", "import.bvh-stature", W, "an imported figure implausibly small or tall: likely the wrong unit"),
    Code("VH611", "import.bvh-duplicate-channel", E, "a BVH joint with the same channel twice"),
    Code("VH612", "import.bvh-empty", E, "a file that does not start a BVH hierarchy"),
    Code("VH613", "import.bvh-single-frame", W, "a BVH file of one frame, imported as two equal frames"),
    Code("VH614", "import.option", E, "an import option (`unit`, `lenient` of vhdsl.load) out of its choices"),
    # -- formats in and out (VH7xx): export to BVH (VH701-VH719)
    Code("VH701", "formats.bvh-lossy", N, "what the BVH output leaves out"),
    Code("VH702", "formats.bvh-inexact", W, "a joint whose DOFs BVH channels can only approximate"),
    Code("VH703", "formats.bvh-empty", E, "a skeleton with nothing to write as BVH"),
    Code("VH720", "formats.inertia-raised", W, "principal moments of inertia raised so that MuJoCo accepts them"),
    # -- import of H-Anim X3D (VH630-VH659)
    Code("VH630", "import.x3d-not-xml", E, "an .x3d file that is not well-formed XML"),
    Code("VH631", "import.x3d-use-without-def", E, "a USE that names no DEF in the X3D file"),
    Code("VH632", "import.x3d-no-humanoid", E, "an X3D file with no HAnimHumanoid to import"),
    Code("VH633", "import.x3d-no-root-joint", E, "an HAnimHumanoid without a root joint in its skeleton field"),
    Code("VH634", "import.classic-syntax", E, "a VRML97 / X3D classic file with something its syntax does not allow at that point"),
    Code("VH635", "import.classic-string", E, "a string in a VRML97 / X3D classic file that is not closed"),
    Code("VH636", "import.classic-version", E, "a VRML file of a version vhc does not read (VRML 1.0)"),
    Code("VH637", "import.hanim-field-value", E, "an H-Anim field whose value is not the numbers its type needs"),
    Code("VH638", "import.gzip", E, "a gzipped file that does not expand (or expands beyond 1 GiB)"),
    Code("VH639", "import.classic-nesting", E, "nodes nested deeper than an H-Anim figure ever is"),
    Code("VH640", "import.hanim-not-imported", Severity.NOTE, "what an imported H-Anim file holds that a .vh module does not"),
    Code("VH740", "formats.x3d33-unnamed", Severity.NOTE, "a joint or segment that X3D 3.3's H-Anim (ISO/IEC 19774:2006) has no name for"),
    # -- the tool
    Code("VH901", "io.error", E, "a file could not be read or written"),
    Code("VH902", "internal.error", E, "a bug in vhc"),
    Code("VH920", "tool.config-error", E, "a configuration file (vhc.toml, pyproject.toml [tool.vhc]) that cannot be used"),
    # -- pictures and the viewer (vhc plot, render, view)
    Code("VH940", "tool.missing-extra", E, "a command needs an optional package that is not installed"),
    Code("VH941", "tool.viewer-assets", E, "the viewer's browser files (X_ITE) are not installed"),
    Code("VH942", "tool.no-video-writer", E, "no writer for the animation format asked for"),
]

CODES: dict[str, Code] = {c.code: c for c in _TABLE}


def register(row: Code) -> None:
    """Add a code defined by a later stage (the lint rules in :mod:`vhdsl.rules`
    register theirs when their modules load). A code keeps one meaning: registering
    an existing code with another name is an error; the same row again is a no-op."""
    known = CODES.get(row.code)
    if known is not None and known.name != row.name:
        raise ValueError(f"{row.code} is already `{known.name}`, cannot register it as `{row.name}`")
    CODES[row.code] = row


def documentation(code: str) -> str:
    """The What it does / Why / Example / Fix text of ``code`` ("" when unknown): the
    row's own ``doc`` (lint rules), else :mod:`vhdsl.diagnostics.explanations`."""
    row = CODES.get(code)
    if row is not None and row.doc:
        return row.doc
    from vhdsl.diagnostics.explanations import EXPLANATIONS

    return EXPLANATIONS.get(code, "").strip()


def diagnostic(
    code: str,
    message: str,
    span: Span | None,
    *,
    label: str = "",
    labels: tuple[Label, ...] | list[Label] = (),
    help: str | Callable[[], str] = "",
    severity: Severity | None = None,
) -> Diagnostic:
    """Build a diagnostic with the code's default severity (unless overridden). ``help``
    may be a function giving the help line when it is first read (see
    :class:`~vhdsl.diagnostics.model.Diagnostic`)."""
    row = CODES[code]
    return Diagnostic(code, severity or row.severity, message, span, label, tuple(labels), help)


def cannot_read(path: str, error: OSError | None = None, span: Span | None = None) -> Diagnostic:
    """VH901 for a file that cannot be read, in the one wording every command uses:
    ``cannot read `PATH`: it does not exist`` (or the system's reason) and a help line."""
    import errno as errnos

    if error is None or isinstance(error, FileNotFoundError) or error.errno == errnos.ENOENT:
        why, help = "it does not exist", "check the path; a relative path is read from the current folder"
    elif isinstance(error, IsADirectoryError):
        why, help = "it is a folder", "give a .vh file, or a folder to `vhc lint`"
    elif isinstance(error, PermissionError):
        why, help = "permission denied", "make the file readable by the user running vhc"
    else:
        why, help = (error.strerror or str(error)).lower(), "check that the path names a readable .vh file"
    return diagnostic("VH901", f"cannot read `{path}`: {why}", span, help=help)
