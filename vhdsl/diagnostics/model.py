"""The one diagnostic model every stage reports through.

A :class:`Diagnostic` is data only: a stable code, a severity, a message, the primary
span it points at, optional secondary labels (other spans with a short note), and an
optional help line. Renderers in this package turn a list of them into text, JSON and
(later) other formats; they never change them.

The help line may be given as a function that computes it (see :attr:`Diagnostic.help`):
a file with 100,000 unknown names prints 200 diagnostics, so a did-you-mean that costs
a search of the joints is paid for the 200 that are shown, not for all of them.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field
from enum import Enum
from typing import TYPE_CHECKING

from vhdsl.source import Span

if TYPE_CHECKING:
    from vhdsl.source import SourceFile


class Severity(str, Enum):
    """How bad a finding is. ``error`` fails a compile; ``warning`` fails only ``--strict``."""

    ERROR = "error"
    WARNING = "warning"
    NOTE = "note"


@dataclass(frozen=True, slots=True)
class Label:
    """A secondary span with a short message, e.g. the first definition of a duplicate."""

    span: Span
    message: str


@dataclass(frozen=True, slots=True)
class Diagnostic:
    """One finding about the input.

    Fields: ``code`` (``VHnnn``, see :mod:`vhdsl.diagnostics.codes`), ``severity``,
    ``message`` (one sentence, no trailing period), ``span`` (the primary location;
    ``None`` only for problems without a file, such as a missing input path),
    ``label`` (text under the primary caret), ``labels`` (secondary spans), ``help``.

    ``help`` is always read as a string. It may be *given* as a function of no
    arguments returning the string (a :class:`vhdsl.diagnostics.suggest.Suggestion`,
    say): it is then called on the first read, once, and its result kept in place of
    it. Equality, hashing, ``repr``, :func:`dataclasses.replace` and pickling all read
    the string, so a diagnostic with a deferred help line behaves as the same
    diagnostic given the string. The function must give the same answer whenever it
    is called: what it looks at is fixed when the diagnostic is made.
    """

    code: str
    severity: Severity
    message: str
    span: Span | None
    label: str = ""
    labels: tuple[Label, ...] = ()
    help: str | Callable[[], str] = ""  # read as a str always: see the docstring and _read_help

    @property
    def is_error(self) -> bool:
        return self.severity is Severity.ERROR

    def __reduce__(self):
        # By the string: a deferred help line (often a closure over a joint index)
        # neither pickles nor should travel to the results cache or a lint worker's parent.
        return (Diagnostic, (self.code, self.severity, self.message, self.span, self.label, self.labels, self.help))


#: Where the ``help`` field is kept: the slot the dataclass made for it. The class's
#: ``help`` attribute is replaced by a property over this slot, so the generated
#: ``__init__`` (which sets each field through ``object.__setattr__``) stores what it is
#: given, and each read resolves a function there into its string once.
_HELP_SLOT = Diagnostic.__dict__["help"]


def _read_help(self: Diagnostic) -> str:
    value = _HELP_SLOT.__get__(self, Diagnostic)
    if not callable(value):  # a str: as given
        return value
    text: str = value()
    _HELP_SLOT.__set__(self, text)  # the frozen check is __setattr__'s: this is the slot
    return text


Diagnostic.help = property(_read_help, _HELP_SLOT.__set__, doc="The help line (\"\" for none), computed on first read when given as a function.")  # type: ignore[assignment]


@dataclass(slots=True)
class DiagnosticBag:
    """Collects diagnostics in report order; stages append, the driver renders."""

    items: list[Diagnostic] = field(default_factory=list)

    def add(self, diagnostic: Diagnostic) -> None:
        self.items.append(diagnostic)

    def extend(self, diagnostics) -> None:
        self.items.extend(diagnostics)

    @property
    def has_errors(self) -> bool:
        return any(d.is_error for d in self.items)

    def __iter__(self):
        return iter(self.items)

    def __len__(self) -> int:
        return len(self.items)


class CompileError(Exception):
    """Raised by the Python API when the input has errors.

    ``diagnostics`` holds every finding (errors and warnings); ``sources`` maps each
    path to its :class:`~vhdsl.source.SourceFile` so the caller can render them.
    """

    diagnostics: list[Diagnostic]
    sources: dict[str, SourceFile]

    def __init__(self, diagnostics: Iterable[Diagnostic], sources: Mapping[str, SourceFile] | None = None) -> None:
        self.diagnostics = list(diagnostics)
        self.sources = dict(sources or {})
        first = next((d for d in self.diagnostics if d.is_error), None)
        super().__init__(f"{first.code}: {first.message}" if first else "compile failed")


class SourceNotFoundError(CompileError, FileNotFoundError):
    """The file given to the Python API does not exist (or is a folder).

    Both a :class:`CompileError` (``diagnostics`` holds the VH901 that ``vhc`` prints)
    and a :class:`FileNotFoundError` (``errno`` ENOENT, ``filename`` the path), so
    ``except FileNotFoundError`` works as it does for ``open()``.
    """

    def __init__(self, path: str, diagnostics: Iterable[Diagnostic], sources: Mapping[str, SourceFile] | None = None) -> None:
        import errno

        CompileError.__init__(self, diagnostics, sources)
        self.errno = errno.ENOENT
        self.strerror = str(self.args[0]) if self.args else "no such file"
        self.filename = path

    def __str__(self) -> str:
        return self.strerror
