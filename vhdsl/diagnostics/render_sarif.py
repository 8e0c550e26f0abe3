"""SARIF 2.1.0 (OASIS Static Analysis Results Interchange Format) output.

One run of the tool ``vhc``; ``rules`` describes every code that occurs (id, dotted
name, summary, the What it does / Why / Example / Fix documentation, default level);
each result points at its region with 1-based lines and columns counted in Unicode
code points (``columnKind``), the end column exclusive as SARIF defines it, and
carries secondary labels as ``relatedLocations``. Relative paths become relative URIs
against ``%SRCROOT%`` (what GitHub code scanning resolves against the repository);
absolute paths become ``file://`` URIs. The output validates against the SARIF 2.1.0
JSON schema (tests/diagnostics/sarif/).

A diagnostic without a position — a file that could not be read, an internal error,
a parameter no skeleton declares — is not a result (GitHub code scanning rejects
results without a location): it becomes a ``toolExecutionNotification`` of the run's
one invocation, whose ``executionSuccessful`` is false when any of them is an error.
The driver's ``informationUri`` and each rule's ``helpUri`` point into the docs.
"""

from __future__ import annotations

import json
from pathlib import PurePosixPath, Path
from urllib.parse import quote

from vhdsl.diagnostics.model import Diagnostic, Severity
from vhdsl.source import SourceFile, Span

SCHEMA = "https://json.schemastore.org/sarif-2.1.0.json"
LEVELS = {Severity.ERROR: "error", Severity.WARNING: "warning", Severity.NOTE: "note"}


def artifact_location(path: str) -> dict:
    if Path(path).is_absolute():
        return {"uri": Path(path).as_uri()}
    posix = PurePosixPath(*Path(path).parts).as_posix()
    # surrogateescape: a name with bytes that are not UTF-8 keeps them, percent-encoded.
    return {"uri": quote(posix.encode("utf-8", "surrogateescape"), safe="/"), "uriBaseId": "%SRCROOT%"}


def physical_location(span: Span, sources: dict[str, SourceFile]) -> dict:
    location: dict = {"artifactLocation": artifact_location(span.path)}
    source = sources.get(span.path)
    if source is not None:
        line, col = source.location(span.start)
        end_line, end_col = source.location(span.end)
        location["region"] = {"startLine": line, "startColumn": col, "endLine": end_line, "endColumn": end_col}
    return location


def help_uri(code: str) -> str:
    """The absolute URL of ``code``'s entry in docs/rules.md."""
    from vhdsl._version import DOCS_URL

    return f"{DOCS_URL}/rules.md#{code.lower()}"


def rule_descriptor(code: str) -> dict:
    from vhdsl.diagnostics.codes import CODES, documentation

    row = CODES.get(code)
    descriptor: dict = {"id": code, "helpUri": help_uri(code)}
    if row is None:
        return descriptor
    descriptor["name"] = row.name
    descriptor["shortDescription"] = {"text": row.summary}
    doc = documentation(code)
    if doc:
        descriptor["fullDescription"] = {"text": doc.split("\n## ", 1)[0].strip() or row.summary}
        descriptor["help"] = {"text": doc, "markdown": doc}
    descriptor["defaultConfiguration"] = {"level": LEVELS[row.severity]}
    return descriptor


def render(diagnostics: list[Diagnostic], sources: dict[str, SourceFile]) -> str:
    from vhdsl._version import DOCS_URL, __version__

    codes = sorted({d.code for d in diagnostics})
    index = {code: i for i, code in enumerate(codes)}
    results = []
    notifications = []
    for d in diagnostics:
        text = d.message + (f"\nhelp: {d.help}" if d.help else "")
        if d.span is None:
            notifications.append(
                {
                    "level": LEVELS[d.severity],
                    "message": {"text": text},
                    "associatedRule": {"id": d.code, "index": index[d.code]},
                }
            )
            continue
        result: dict = {
            "ruleId": d.code,
            "ruleIndex": index[d.code],
            "level": LEVELS[d.severity],
            "message": {"text": text},
        }
        result["locations"] = [{"physicalLocation": physical_location(d.span, sources)}]
        if d.label:
            result["locations"][0]["message"] = {"text": d.label}
        related = []
        for i, label in enumerate(d.labels, 1):
            related.append({"id": i, "physicalLocation": physical_location(label.span, sources), "message": {"text": label.message}})
        if related:
            result["relatedLocations"] = related
        results.append(result)
    log = {
        "$schema": SCHEMA,
        "version": "2.1.0",
        "runs": [
            {
                "tool": {
                    "driver": {
                        "name": "vhc",
                        "version": __version__,
                        "informationUri": f"{DOCS_URL}/index.md",
                        "rules": [rule_descriptor(code) for code in codes],
                    }
                },
                "invocations": [
                    {
                        "executionSuccessful": not any(n["level"] == "error" for n in notifications),
                        "toolExecutionNotifications": notifications,
                    }
                ],
                "columnKind": "unicodeCodePoints",
                "results": results,
            }
        ],
    }
    return json.dumps(log, indent=2, ensure_ascii=False, allow_nan=False) + "\n"
