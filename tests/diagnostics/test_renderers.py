"""Every renderer on the same diagnostics (tests/diagnostics/shared.py)."""

from __future__ import annotations

import json
from pathlib import Path

import jsonschema

from tests.diagnostics.shared import DIAGNOSTICS, SOURCES
from vhdsl.diagnostics.render import RENDERERS

SCHEMA = Path(__file__).parent / "sarif" / "sarif-schema-2.1.0.json"


def render(fmt: str) -> str:
    return RENDERERS[fmt](DIAGNOSTICS, SOURCES)


def test_every_format_is_registered():
    assert set(RENDERERS) == {"text", "concise", "json", "github", "sarif"}


def test_text():
    assert render("text") == (
        "warning[VH203]: `l_knee.rx` allows 170 deg of knee flexion, beyond the physiological maximum of 135 deg (AAOS)\n"
        " --> examples/walker.vh:3:16\n"
        "  |\n"
        "3 |         dof rx [-5 deg, 170 deg]   // genou: flexion\n"
        "  |                ^^^^^^^^^^^^^^^^^ maximum knee flexion is 135 deg\n"
        "  = help: narrow the limit, or add `// vhc: allow VH203`\n"
        "\n"
        "error[VH101]: unknown parent joint `l_hip`\n"
        " --> examples/walker.vh:2:21\n"
        "  |\n"
        "2 |     joint l_knee of l_hip {\n"
        "  |                     ^^^^^\n"
        "  |           ------ in this joint\n"
        "  = help: did you mean `r_hip`?\n"
        "\n"
        "error[VH901]: cannot read `missing.vh`: it does not exist\n"
    )


def test_concise():
    assert render("concise") == (
        "examples/walker.vh:3:16: warning[VH203] `l_knee.rx` allows 170 deg of knee flexion, beyond the physiological maximum of 135 deg (AAOS)\n"
        "examples/walker.vh:2:21: error[VH101] unknown parent joint `l_hip`\n"
        "vhc: error[VH901] cannot read `missing.vh`: it does not exist\n"
    )


def test_json():
    data = json.loads(render("json"))
    assert [d["code"] for d in data] == ["VH203", "VH101", "VH901"]
    assert data[0]["name"] == "anthropometry.range-of-motion"
    assert (data[0]["line"], data[0]["column"], data[0]["end_line"], data[0]["end_column"]) == (3, 16, 3, 33)
    assert data[1]["labels"][0]["message"] == "in this joint"
    assert "path" not in data[2]


def test_github():
    assert render("github") == (
        "::warning file=examples/walker.vh,line=3,col=16,endLine=3,endColumn=33,"
        "title=VH203 (anthropometry.range-of-motion)::`l_knee.rx` allows 170 deg of knee flexion, beyond the "
        "physiological maximum of 135 deg (AAOS)%0Ahelp: narrow the limit, or add `// vhc: allow VH203`\n"
        "::error file=examples/walker.vh,line=2,col=21,endLine=2,endColumn=26,"
        "title=VH101 (structure.unknown-name)::unknown parent joint `l_hip`%0Ahelp: did you mean `r_hip`?\n"
        "::error title=VH901 (io.error)::cannot read `missing.vh`: it does not exist\n"
    )


def test_github_escapes_properties_and_data():
    from vhdsl.diagnostics.render_github import escape_data, escape_property

    assert escape_property("a,b:c%\n") == "a%2Cb%3Ac%25%0A"
    assert escape_data("50% done\r\nnext: a,b") == "50%25 done%0D%0Anext: a,b"


def test_sarif_validates_against_the_2_1_0_schema():
    log = json.loads(render("sarif"))
    schema = json.loads(SCHEMA.read_text(encoding="utf-8"))
    jsonschema.validators.validator_for(schema)(schema).validate(log)


def test_sarif_content():
    log = json.loads(render("sarif"))
    assert log["version"] == "2.1.0"
    run = log["runs"][0]
    assert run["tool"]["driver"]["name"] == "vhc"
    assert run["columnKind"] == "unicodeCodePoints"
    rules = run["tool"]["driver"]["rules"]
    assert [r["id"] for r in rules] == ["VH101", "VH203", "VH901"]
    assert rules[1]["name"] == "anthropometry.range-of-motion"
    assert rules[1]["defaultConfiguration"] == {"level": "warning"}
    assert "## Why" in rules[1]["help"]["markdown"]
    first = run["results"][0]
    assert first["ruleId"] == "VH203" and rules[first["ruleIndex"]]["id"] == "VH203"
    assert first["level"] == "warning"
    location = first["locations"][0]["physicalLocation"]
    assert location["artifactLocation"] == {"uri": "examples/walker.vh", "uriBaseId": "%SRCROOT%"}
    assert location["region"] == {"startLine": 3, "startColumn": 16, "endLine": 3, "endColumn": 33}
    assert run["results"][1]["relatedLocations"][0]["message"]["text"] == "in this joint"
    assert len(run["results"]) == 2  # the span-less VH901 is a tool notification, not a result
    for rule in rules:
        assert rule["helpUri"].endswith(f"/rules.md#{rule['id'].lower()}") and rule["helpUri"].startswith("https://")
    assert run["tool"]["driver"]["informationUri"].startswith("https://")


def test_sarif_tool_errors_are_notifications_of_a_failed_invocation():
    """GitHub code scanning rejects results without a location (GH1015/GH1017/GH2012):
    a file that could not be read is reported as the invocation's notification."""
    run = json.loads(render("sarif"))["runs"][0]
    assert all(r.get("locations") for r in run["results"])
    (invocation,) = run["invocations"]
    assert invocation["executionSuccessful"] is False
    (note,) = invocation["toolExecutionNotifications"]
    assert note["level"] == "error" and note["message"]["text"].startswith("cannot read `missing.vh`")
    assert run["tool"]["driver"]["rules"][note["associatedRule"]["index"]]["id"] == "VH901"
    clean = json.loads(RENDERERS["sarif"](DIAGNOSTICS[:2], SOURCES))["runs"][0]
    assert clean["invocations"] == [{"executionSuccessful": True, "toolExecutionNotifications": []}]


def test_sarif_with_no_diagnostics_is_a_valid_empty_run():
    log = json.loads(RENDERERS["sarif"]([], {}))
    schema = json.loads(SCHEMA.read_text(encoding="utf-8"))
    jsonschema.validators.validator_for(schema)(schema).validate(log)
    assert log["runs"][0]["results"] == []
