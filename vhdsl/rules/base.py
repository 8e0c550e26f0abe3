"""The lint rule model: a :class:`Rule` per module, a registry, and the
:class:`Context` every rule reads.

A rule is a class with a stable ``code`` (``VHnnn``), a dotted ``name``
(``group.kebab-name``), a default ``severity``, a one-line ``summary`` and a
docstring in four sections (``What it does``, ``Why``, ``Example``, ``Fix``) that
becomes its entry in ``docs/rules.md``. A rule may declare one numeric ``tolerance``
(with ``tolerance_unit``), overridable in ``[tool.vhc.tolerances]``. Subclassing
registers the rule and adds its row to the code table
(:func:`vhdsl.diagnostics.codes.register`), so renderers can name it.

Rules never change the program; they yield diagnostics. Severity overrides, select /
ignore and inline suppressions are applied afterwards by the runner, so a rule always
reports with its own default severity.
"""

from __future__ import annotations

import inspect
import re
from dataclasses import dataclass, field
from typing import ClassVar, Iterable, Iterator

from vhdsl.diagnostics.codes import Code, register
from vhdsl.diagnostics.model import Diagnostic, Label, Severity
from vhdsl.semantic.model import Motion, Program, Skeleton
from vhdsl.source import SourceFile, Span

#: code -> rule class, in code order once :func:`all_rules` has loaded every module.
REGISTRY: dict[str, type["Rule"]] = {}

SECTIONS = ("What it does", "Why", "Example", "Fix")
GROUPS = {
    "0": "syntax",
    "1": "structure",
    "2": "anthropometry",
    "3": "kinematics",
    "4": "motion",
    "5": "style",
    "6": "import",
    "7": "formats",
    "9": "tool",
}


class Rule:
    """Base class of every lint rule (see the module docstring for the contract)."""

    code: ClassVar[str] = ""
    name: ClassVar[str] = ""
    severity: ClassVar[Severity] = Severity.WARNING
    summary: ClassVar[str] = ""
    tolerance: ClassVar[float | None] = None
    tolerance_unit: ClassVar[str] = ""

    def __init_subclass__(cls, **kwargs):
        super().__init_subclass__(**kwargs)
        if not cls.code:
            return
        if not re.fullmatch(r"VH\d{3}", cls.code):
            raise ValueError(f"{cls.__name__}: code `{cls.code}` is not VHnnn")
        group = GROUPS.get(cls.code[2])
        if not cls.name.startswith(f"{group}."):
            raise ValueError(f"{cls.__name__}: name `{cls.name}` must start with `{group}.` for {cls.code}")
        if cls.code in REGISTRY and REGISTRY[cls.code].__qualname__ != cls.__qualname__:
            raise ValueError(f"{cls.code} is registered twice ({REGISTRY[cls.code].__name__}, {cls.__name__})")
        REGISTRY[cls.code] = cls
        register(Code(cls.code, cls.name, cls.severity, cls.summary, inspect.cleandoc(cls.__doc__ or "")))

    # ------------------------------------------------------------------ docs
    @classmethod
    def doc_sections(cls) -> dict[str, str]:
        """The docstring split into its four sections (missing ones are "")."""
        return parse_sections(inspect.cleandoc(cls.__doc__ or ""))

    # ------------------------------------------------------------------ checking
    def check(self, ctx: "Context") -> Iterable[Diagnostic]:
        """Yield the rule's findings for the file in ``ctx``."""
        raise NotImplementedError

    def diagnostic(
        self,
        message: str,
        span: Span | None,
        *,
        label: str = "",
        labels: Iterable[Label] = (),
        help: str = "",
    ) -> Diagnostic:
        """A finding with this rule's code and default severity."""
        return Diagnostic(self.code, self.severity, message, span, label, tuple(labels), help)


def parse_sections(doc: str) -> dict[str, str]:
    """Split a docstring written as ``## What it does`` / ``## Why`` / ``## Example`` /
    ``## Fix`` sections; text before the first heading is returned as ``summary``."""
    out = {"summary": ""}
    current = "summary"
    lines: list[str] = []
    for line in doc.splitlines():
        heading = re.fullmatch(r"##\s+(.+?)\s*", line)
        if heading and heading.group(1) in SECTIONS:
            out[current] = "\n".join(lines).strip()
            current, lines = heading.group(1), []
        else:
            lines.append(line)
    out[current] = "\n".join(lines).strip()
    for section in SECTIONS:
        out.setdefault(section, "")
    return out


@dataclass
class Context:
    """What a rule sees for one linted file.

    ``program`` the checked Program; ``sources`` path -> SourceFile; ``config`` the
    :class:`~vhdsl.rules.config.Config`; ``path`` the file being linted. Rules look at
    the skeletons and motions the file itself declares (:meth:`skeletons`,
    :meth:`motions`): a module it uses is linted when that module is.
    """

    program: Program
    sources: dict[str, SourceFile]
    config: object
    path: str
    _models: dict = field(default_factory=dict, repr=False)
    _kinds: dict = field(default_factory=dict, repr=False)

    def skeletons(self) -> Iterator[Skeleton]:
        for name in self.program.local_skeletons:
            yield self.program.skeletons[name]

    def motions(self) -> Iterator[Motion]:
        for name in self.program.local_motions:
            yield self.program.motions[name]

    def tolerance(self, rule: Rule) -> float:
        """The rule's tolerance: the configuration's, else the rule's default."""
        return self.config.tolerance(rule)

    def table_name(self, skeleton: Skeleton) -> str | None:
        """The table a skeleton is checked against: ``--table`` when given, else its
        own ``table``, else the configuration's ``table``, else None (the table rules
        then skip it)."""
        return self.config.table_override or skeleton.table or self.config.table

    def table(self, skeleton: Skeleton):
        """The :class:`~vhdsl.anthropometry.Table` for ``skeleton``, or None (also when
        the name is unknown: the anthropometry.unknown-table rule reports that)."""
        from vhdsl.anthropometry import TABLES, load_table

        name = self.table_name(skeleton)
        return load_table(name) if name in TABLES else None

    def segment_kind(self, name: str) -> str | None:
        key = ("segment", name)
        if key not in self._kinds:  # asked by several rules, for every segment
            from vhdsl.anthropometry import segment_kind

            self._kinds[key] = segment_kind(name, self.config.segment_kinds)
        return self._kinds[key]

    def joint_kind(self, name: str) -> str | None:
        key = ("joint", name)
        if key not in self._kinds:
            from vhdsl.anthropometry import joint_kind

            self._kinds[key] = joint_kind(name, self.config.joint_kinds)
        return self._kinds[key]

    def model(self, skeleton: Skeleton):
        """The kinematic model of ``skeleton`` (from the FK IR), built once per file.
        A skeleton of the program is lowered by the program's own Model
        (:func:`vhdsl.ir.model.solved_model`, which the motion rules lower the motions
        with), so each skeleton is lowered, and its FK plan made, once per lint."""
        key = id(skeleton)
        if key not in self._models:
            from vhdsl.rules.kinematic_model import IRModel, kinematic_model

            if self.program.skeletons.get(skeleton.name) is skeleton:
                from vhdsl.ir.model import solved_model

                self._models[key] = IRModel(solved_model(self.program).skeleton(skeleton.name))
            else:
                self._models[key] = kinematic_model(skeleton)
        return self._models[key]


def all_rules() -> list[type[Rule]]:
    """Every rule, in code order (imports the rule modules on first use)."""
    from vhdsl.rules import RULE_MODULES

    import importlib

    for module in RULE_MODULES:
        importlib.import_module(f"vhdsl.rules.{module}")
    return [REGISTRY[code] for code in sorted(REGISTRY)]
