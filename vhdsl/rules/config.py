"""Lint configuration: ``[tool.vhc]`` in ``pyproject.toml``, or a ``vhc.toml``.

Each linted file gets the configuration nearest to it, as ruff does: walking up from
the file's folder, in each folder a ``vhc.toml`` wins over a ``pyproject.toml``, and a
``pyproject.toml`` counts only when it has a ``[tool.vhc]`` table (a ``pyproject.toml``
that is not valid TOML is an error, not skipped). With none found, the defaults.
``vhc lint --config FILE`` names one file for every path. :class:`ConfigFinder` does
the search, once per folder. In ``vhc.toml`` the keys sit at the top level; in
``pyproject.toml`` under ``[tool.vhc]``::

    [tool.vhc]
    table = "winter"                 # for skeletons that declare no `table`
    target = "hanim"                 # check joint names against H-Anim everywhere
    select = ["VH2", "VH404"]        # codes, code prefixes, names or groups
    ignore = ["style"]
    strict = false                   # true: warnings fail too
    exclude = [".*", "build", "dist"]  # globs not walked into (replaces the defaults)
    extend-exclude = ["generated/**"]  # globs added to them
    extend-include = ["figures/*.x3d"] # H-Anim files a folder walk reads too (it reads
                                     # .vh and .bvh; .x3d/.x3dv/.wrl are usually vhc's output)
    respect-gitignore = true         # skip what .gitignore ignores (default)
    import-unit = "cm"               # length unit of the .bvh files linted or used: cm, mm, m, in
    import-lenient = false           # true: a .bvh frame count off by some rows is a warning

    [tool.vhc.per-file-ignores]      # glob (relative to this file's folder) -> selectors
    "motions/falls/*.vh" = ["VH404", "motion"]

    [tool.vhc.tolerances]            # each rule's one threshold, by code or name
    "anthropometry.segment-length" = 0.15
    VH421 = 3000

    [tool.vhc.severity]              # "error" | "warning" | "note"
    VH205 = "error"

    [tool.vhc.segment-kinds]         # segment name (with or without l_/r_) -> kind
    femur = "thigh"

    [tool.vhc.joint-kinds]           # joint name -> range-of-motion kind
    l_ankle_joint = "ankle"

Unknown keys, rules, tables, kinds and severities are errors (exit 2): a typo in the
configuration of a CI gate must not switch a check off silently.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass, field
from pathlib import Path

from vhdsl.diagnostics.model import Severity

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

#: Codes that can be neither ignored, suppressed nor downgraded: a file that does not
#: parse, or could not be read, was not checked at all.
UNSILENCEABLE = ("VH0", "VH9")

KEYS = {
    "table", "target", "select", "ignore", "strict", "tolerances", "severity", "segment-kinds", "joint-kinds",
    "exclude", "extend-exclude", "extend-include", "per-file-ignores", "respect-gitignore", "import-unit", "import-lenient",
}
#: What a folder walk skips unless ``exclude`` says otherwise (ruff's defaults, for .vh).
DEFAULT_EXCLUDE = [".*", "node_modules", "__pycache__", "build", "dist"]


class ConfigError(Exception):
    """A configuration file that cannot be used (reported with exit status 2)."""


@dataclass
class Config:
    """Resolved lint settings. ``select`` None means every rule; selectors match a
    code exactly, a code prefix (``VH2``), a dotted name or a group (``style``)."""

    table: str | None = None
    target: str | None = None
    select: list[str] | None = None
    ignore: list[str] = field(default_factory=list)
    strict: bool = False
    tolerances: dict[str, float] = field(default_factory=dict)
    severity: dict[str, Severity] = field(default_factory=dict)
    segment_kinds: dict[str, str] = field(default_factory=dict)
    joint_kinds: dict[str, str] = field(default_factory=dict)
    path: str | None = None
    #: ``vhc lint --table NAME``: compare every skeleton with NAME, whatever it declares.
    table_override: str | None = None
    exclude: list[str] = field(default_factory=lambda: list(DEFAULT_EXCLUDE))
    extend_exclude: list[str] = field(default_factory=list)
    extend_include: list[str] = field(default_factory=list)
    per_file_ignores: dict[str, list[str]] = field(default_factory=dict)
    respect_gitignore: bool = True
    #: How files read by an importer (.bvh) are read; ``vhc lint --unit/--lenient`` win.
    import_unit: str = "cm"
    import_lenient: bool = False

    def import_options(self):
        """These settings as :class:`vhdsl.importers.ImportOptions`."""
        from vhdsl.importers import ImportOptions

        return ImportOptions(unit=self.import_unit, lenient=self.import_lenient)

    @property
    def root(self) -> Path | None:
        """The folder of the configuration file; exclude and per-file globs are relative to it."""
        return Path(self.path).resolve().parent if self.path and Path(self.path).exists() else None

    def excludes(self, path: Path) -> bool:
        """Whether a folder walk skips ``path`` (exclude and extend-exclude globs, matched
        against the path relative to :attr:`root` — or the current folder — and its name)."""
        from vhdsl.discovery import glob_regex

        relative = _relative(path, self.root)
        for pattern in self.exclude + self.extend_exclude:
            regex = glob_regex(pattern.strip("/"), "/" in pattern.strip("/"))
            if regex.fullmatch(relative):
                return True
        return False

    def includes(self, path: Path) -> bool:
        """Whether a folder walk reads the foreign file ``path`` that it would not pick up
        by itself (an ``.x3d``, ``.wrl``, ...): an ``extend-include`` glob matches it."""
        from vhdsl.discovery import glob_regex

        relative = _relative(path, self.root)
        return any(glob_regex(p.strip("/"), "/" in p.strip("/")).fullmatch(relative) for p in self.extend_include)

    def for_file(self, path: str) -> "Config":
        """This configuration with the ``per-file-ignores`` that match ``path`` added to ``ignore``."""
        if not self.per_file_ignores:
            return self
        from dataclasses import replace

        from vhdsl.discovery import glob_regex

        relative = _relative(Path(path), self.root)
        extra = [
            selector
            for pattern, selectors in self.per_file_ignores.items()
            if glob_regex(pattern.strip("/"), "/" in pattern.strip("/")).fullmatch(relative)
            for selector in selectors
        ]
        return replace(self, ignore=self.ignore + extra) if extra else self

    # ------------------------------------------------------------------ queries
    def tolerance(self, rule) -> float:
        for key in (rule.code, rule.name):
            if key in self.tolerances:
                return float(self.tolerances[key])
        return float(rule.tolerance)

    def enabled(self, code: str) -> bool:
        """Whether diagnostics with ``code`` are reported."""
        if code.startswith(UNSILENCEABLE):
            return True
        name = _name(code)
        if self.select is not None and not any(matches(s, code, name) for s in self.select):
            return False
        return not any(matches(s, code, name) for s in self.ignore)

    def severity_of(self, code: str, default: Severity) -> Severity:
        if code.startswith(UNSILENCEABLE):
            return default
        name = _name(code)
        for key in (code, name):
            if key in self.severity:
                return self.severity[key]
        return default


def _relative(path: Path, root: Path | None) -> str:
    absolute = path.resolve()
    try:
        return absolute.relative_to(root or Path.cwd().resolve()).as_posix()
    except ValueError:
        return absolute.as_posix().lstrip("/")


def _name(code: str) -> str:
    from vhdsl.diagnostics.codes import CODES

    row = CODES.get(code)
    return row.name if row else code


def matches(selector: str, code: str, name: str) -> bool:
    """``VH203``, ``VH2``, ``anthropometry.range-of-motion``, ``anthropometry``."""
    if selector.upper().startswith("VH"):
        return code.startswith(selector.upper())
    return name == selector or name.startswith(selector + ".")


def find_config(start: Path | None = None) -> Path | None:
    """The nearest vhc.toml, or pyproject.toml with [tool.vhc], from ``start`` up.
    A pyproject.toml that cannot be read as TOML is a ConfigError: it may hold the
    [tool.vhc] table meant for this run."""
    folder = (start or Path.cwd()).resolve()
    for candidate in [folder, *folder.parents]:
        found = _config_in(candidate)
        if found is not None:
            return found
    return None


def _config_in(folder: Path) -> Path | None:
    vhc = folder / "vhc.toml"
    if vhc.is_file():
        return vhc
    pyproject = folder / "pyproject.toml"
    if pyproject.is_file():
        try:
            data = tomllib.loads(pyproject.read_text(encoding="utf-8"))
        except OSError as error:
            raise ConfigError(f"cannot read `{pyproject}`: {error.strerror or error}") from None
        except tomllib.TOMLDecodeError as error:
            raise ConfigError(f"`{pyproject}` is not valid TOML: {error}") from None
        if "vhc" in data.get("tool", {}):
            return pyproject
    return None


class ConfigFinder:
    """The configuration of each file: ``explicit`` (``--config``) for all, else the
    nearest one above the file (:func:`find_config`), each file read once; then
    ``adjust`` (the command line's --select, --ignore, ...) applied to it."""

    def __init__(self, explicit: Path | None = None, adjust=None):
        self.adjust = adjust or (lambda config: config)
        self._by_file: dict[Path | None, Config] = {}
        self._by_folder: dict[Path, Config] = {}
        self.explicit = self._load(explicit) if explicit is not None else None

    @classmethod
    def fixed(cls, config: Config) -> "ConfigFinder":
        """A finder that gives ``config`` to every file (tests, the language server)."""
        finder = cls()
        finder.explicit = config
        return finder

    def _load(self, path: Path | None) -> Config:
        key = Path(path).resolve() if path is not None else None
        if key not in self._by_file:
            self._by_file[key] = self.adjust(load_config(path, search=False))
        return self._by_file[key]

    def for_folder(self, folder: Path) -> Config:
        if self.explicit is not None:
            return self.explicit
        key = folder.resolve()
        if key not in self._by_folder:
            self._by_folder[key] = self._load(find_config(key))
        return self._by_folder[key]

    def for_path(self, path: str | Path) -> Config:
        """The configuration of the file ``path`` (``<stdin>``: of the current folder),
        with its per-file ignores."""
        path = Path(path)
        folder = path.parent if str(path) and not str(path).startswith("<") else Path.cwd()
        return self.for_folder(folder).for_file(str(path))

    def skip(self, path: Path, is_dir: bool) -> bool:
        """For :func:`vhdsl.discovery.walk`: the exclude globs of the path's configuration."""
        return self.for_folder(path.parent).excludes(path)

    def include(self, path: Path) -> bool:
        """For :func:`vhdsl.discovery.walk`: the extend-include globs of the path's configuration."""
        return self.for_folder(path.parent).includes(path)

    def collect(self, paths: list[str]):
        """:func:`vhdsl.discovery.collect_files` of ``paths`` with each folder's filters
        (its exclude and extend-include globs, respect-gitignore): (files, problems).
        The one place that spells them, for every command that walks folders."""
        from vhdsl.discovery import collect_files

        return collect_files(paths, skip=self.skip, gitignore=self.respect_gitignore, include=self.include)

    def respect_gitignore(self, folder: Path) -> bool:
        return self.for_folder(folder).respect_gitignore


def load_config(path: Path | None = None, *, search: bool = True) -> Config:
    """Read ``path`` (or the file :func:`find_config` finds); defaults when none."""
    if path is None and search:
        path = find_config()
    if path is None:
        return Config()
    try:
        data = tomllib.loads(Path(path).read_text(encoding="utf-8"))
    except OSError as error:
        raise ConfigError(f"cannot read `{path}`: {error.strerror or error}") from None
    except tomllib.TOMLDecodeError as error:
        raise ConfigError(f"`{path}` is not valid TOML: {error}") from None
    if Path(path).name == "pyproject.toml":
        data = data.get("tool", {}).get("vhc", {})
    return parse_config(data, str(path))


def parse_config(data: dict, where: str = "configuration") -> Config:
    """Validate a ``[tool.vhc]`` table (see the module docstring) into a Config."""
    from vhdsl.anthropometry import TABLES, load_table, rom_table
    from vhdsl.rules.base import REGISTRY, all_rules

    all_rules()
    unknown = sorted(set(data) - KEYS)
    if unknown:
        raise ConfigError(f"{where}: unknown key `{unknown[0]}` (known: {', '.join(sorted(KEYS))})")
    config = Config(path=where)
    if "table" in data:
        if data["table"] not in TABLES:
            raise ConfigError(f"{where}: unknown table `{data['table']}` (known: {', '.join(TABLES)})")
        config.table = data["table"]
    if "target" in data:
        if data["target"] not in ("hanim",):
            raise ConfigError(f"{where}: `target` must be \"hanim\", not `{data['target']}`")
        config.target = data["target"]
    for key in ("select", "ignore"):
        if key in data:
            value = data[key]
            if not isinstance(value, list) or not all(isinstance(s, str) for s in value):
                raise ConfigError(f"{where}: `{key}` must be a list of codes or names")
            for selector in value:
                check_selector(selector, f"{where}: `{key}`")
            setattr(config, key, list(value))
    if "import-unit" in data:
        from vhdsl.importers import LENGTH_UNITS

        if data["import-unit"] not in LENGTH_UNITS:
            raise ConfigError(f"{where}: `import-unit` must be one of {', '.join(LENGTH_UNITS)}, not `{data['import-unit']}`")
        config.import_unit = data["import-unit"]
    for key, attr in (("strict", "strict"), ("respect-gitignore", "respect_gitignore"), ("import-lenient", "import_lenient")):
        if key in data:
            if not isinstance(data[key], bool):
                raise ConfigError(f"{where}: `{key}` must be true or false")
            setattr(config, attr, data[key])
    for key, attr in (("exclude", "exclude"), ("extend-exclude", "extend_exclude"), ("extend-include", "extend_include")):
        if key in data:
            value = data[key]
            if not isinstance(value, list) or not all(isinstance(p, str) and p for p in value):
                raise ConfigError(f"{where}: `{key}` must be a list of glob patterns")
            setattr(config, attr, list(value))
    for pattern, selectors in _table(data, "per-file-ignores", where).items():
        if not isinstance(selectors, list) or not all(isinstance(x, str) for x in selectors):
            raise ConfigError(f"{where}: `per-file-ignores` of `{pattern}` must be a list of codes or names")
        for selector in selectors:
            check_selector(selector, f"{where}: `per-file-ignores`")
        config.per_file_ignores[pattern] = list(selectors)
    by_key = {r.code: r for r in REGISTRY.values()} | {r.name: r for r in REGISTRY.values()}
    for key, value in _table(data, "tolerances", where).items():
        rule = by_key.get(key)
        if rule is None:
            raise ConfigError(f"{where}: `tolerances` names no rule `{key}`")
        if rule.tolerance is None:
            raise ConfigError(f"{where}: {rule.code} ({rule.name}) has no tolerance")
        if isinstance(value, bool) or not isinstance(value, (int, float)) or value < 0:
            raise ConfigError(f"{where}: the tolerance of {key} must be a non-negative number ({rule.tolerance_unit})")
        config.tolerances[key] = float(value)
    for key, value in _table(data, "severity", where).items():
        check_selector(key, f"{where}: `severity`", exact=True)
        try:
            config.severity[key] = Severity(value)
        except ValueError:
            raise ConfigError(f"{where}: severity of {key} must be \"error\", \"warning\" or \"note\", not `{value}`") from None
    kinds = set().union(*(load_table(t).segments for t in TABLES))
    for key, value in _table(data, "segment-kinds", where).items():
        if value not in kinds and value != "":
            raise ConfigError(f"{where}: unknown segment kind `{value}` (known: {', '.join(sorted(kinds))})")
        config.segment_kinds[key] = value
    joints = set(rom_table()["joints"])
    for key, value in _table(data, "joint-kinds", where).items():
        if value not in joints and value != "":
            raise ConfigError(f"{where}: unknown joint kind `{value}` (known: {', '.join(sorted(joints))})")
        config.joint_kinds[key] = value
    return config


def _table(data: dict, key: str, where: str) -> dict:
    value = data.get(key, {})
    if not isinstance(value, dict):
        raise ConfigError(f"{where}: `{key}` must be a table")
    return value


def check_selector(selector: str, where: str, exact: bool = False) -> None:
    """Raise ConfigError unless ``selector`` matches at least one known code."""
    from vhdsl.diagnostics.codes import CODES
    from vhdsl.rules.base import all_rules

    all_rules()

    if exact:
        ok = selector in CODES or any(row.name == selector for row in CODES.values())
    else:
        ok = any(matches(selector, row.code, row.name) for row in CODES.values())
    if not ok:
        raise ConfigError(f"{where}: `{selector}` matches no rule")
