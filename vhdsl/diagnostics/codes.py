"""The table of diagnostic codes.

Every diagnostic vhc can emit has a row here: a stable code, a dotted name, its
default severity and a one-line summary. Codes are grouped by hundreds:

* ``VH0xx`` syntax — the text is not a .vh module;
* ``VH1xx`` structure — names, the joint tree, units, values, imports;
* ``VH2xx`` anthropometry, ``VH3xx`` kinematics (the lint rule set);
* ``VH4xx`` motion — keys, frames, durations, limits;
* ``VH5xx`` style;
* ``VH7xx`` formats in and out — what a back end (or an importer) has to change or
  cannot carry;
* ``VH9xx`` the tool itself (I/O, internal errors).

A code is never reused for another meaning once released.
"""

from __future__ import annotations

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


E, W = Severity.ERROR, Severity.WARNING

_TABLE = [
    # -- syntax
    Code("VH001", "syntax.unexpected-token", E, "a token that cannot stand here"),
    Code("VH002", "syntax.unexpected-character", E, "a character that starts no token"),
    Code("VH003", "syntax.unexpected-end", E, "the file ends inside a construct"),
    Code("VH004", "syntax.unterminated", E, "a comment, string or frame table is not closed"),
    Code("VH005", "syntax.encoding", E, "the file is not valid UTF-8"),
    Code("VH006", "syntax.frame-table", E, "a frame table holds something other than numbers"),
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
    # -- formats in and out
    Code("VH720", "formats.inertia-raised", W, "principal moments of inertia raised so that MuJoCo accepts them"),
    Code("VH740", "formats.x3d33-unnamed", Severity.NOTE, "a joint or segment that X3D 3.3's H-Anim (ISO/IEC 19774:2006) has no name for"),
    # -- the tool
    Code("VH901", "io.error", E, "a file could not be read or written"),
    Code("VH902", "internal.error", E, "a bug in vhc"),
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
    help: str = "",
    severity: Severity | None = None,
) -> Diagnostic:
    """Build a diagnostic with the code's default severity (unless overridden)."""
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
