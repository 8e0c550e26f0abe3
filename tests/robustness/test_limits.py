"""No internal error by design: the documented limits (expression depth VH007, `use`
chains VH116, joint-tree depth VH117), finite ranges checked in `check` (VH112),
command-line values validated, strict JSON on stdout, no numpy warning on stderr.
Every input is generated here."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from vhdsl.semantic.model import MAX_JOINT_DEPTH
from vhdsl.semantic.loader import MAX_USE_DEPTH
from vhdsl.syntax.parser import MAX_EXPRESSION_DEPTH

ROOT = Path(__file__).resolve().parents[2]


def vhc(*args, stdin=None, cwd=None):
    run = subprocess.run([sys.executable, "-m", "vhdsl", *map(str, args)], capture_output=True, text=True, input=stdin, cwd=cwd)
    assert "Traceback" not in run.stderr and "VH902" not in run.stderr, run.stderr[-2000:]
    assert "Warning" not in run.stderr, run.stderr[-2000:]  # numpy warnings never leak
    return run


def strict_json(text: str):
    def refuse(constant):
        raise AssertionError(f"non-strict JSON: {constant}")

    return json.loads(text, parse_constant=refuse)


def at(expr: str) -> str:
    return f"skeleton S {{ joint a root {{ at ({expr}, 1, 0) m; dof rx }} }}\n"


DEEP = {
    "sum": " + ".join(["1 mm"] * 1000),
    "signs": "-" * 1000 + "1 mm",
    "products": " * ".join(["1"] * 999) + " * 1 mm",
}


@pytest.mark.parametrize("kind", sorted(DEEP))
def test_deep_expressions_are_vh007_in_every_command(kind, tmp_path):
    path = tmp_path / "deep.vh"
    path.write_text(at(DEEP[kind]))
    for args in (["check", "--format", "json"], ["lint", "--format", "sarif"], ["lint", "--format", "json"]):
        run = vhc(*args, path)
        assert run.returncode == 1
        found = strict_json(run.stdout)
        text = json.dumps(found)
        assert "VH007" in text
    for args in (["compile", path, "-o", tmp_path / "x.wrl"], ["fk", path, "--times", "0"], ["info", path], ["fmt", "--check", path], ["parse", path]):
        run = vhc(*args)
        assert run.returncode == 1 and "VH007" in run.stderr
    assert not (tmp_path / "x.wrl").exists()


def test_expressions_at_the_limit_work(tmp_path):
    path = tmp_path / "ok.vh"
    path.write_text(at(" + ".join(["1 mm"] * MAX_EXPRESSION_DEPTH)))
    assert vhc("check", path).returncode == 0
    assert vhc("fmt", "--check", path).returncode in (0, 1)
    strict_json(vhc("parse", path).stdout)
    assert vhc("compile", path, "-o", tmp_path / "ok.x3d").returncode == 0


def test_use_chain_limit(tmp_path):
    n = MAX_USE_DEPTH + 20
    for i in range(n):
        body = f'use "./m{i + 1}.vh"\n' if i + 1 < n else "skeleton S { joint a root { at (0, 1, 0) m } }\n"
        (tmp_path / f"m{i}.vh").write_text(body)
    run = vhc("check", "--format", "json", tmp_path / "m0.vh")
    assert run.returncode == 1
    found = strict_json(run.stdout)
    assert [d["code"] for d in found] == ["VH116"]
    assert found[0]["line"] == 1 and found[0]["path"].endswith(f"m{MAX_USE_DEPTH - 1}.vh")
    # a shorter chain loads
    (tmp_path / "m50.vh").write_text("skeleton S { joint a root { at (0, 1, 0) m } }\n")
    assert vhc("check", tmp_path / "m0.vh").returncode == 0


def chain(n: int, mirror: bool = False) -> str:
    lines = ["skeleton S {", "  joint l_j0 root { at (0, 1, 0) m; dof rx }", "  joint l_j1 of l_j0 { at (0.1, 0, 0) m; dof rx }"]
    lines += [f"  joint l_j{i} of l_j{i - 1} {{ at (0, 0.001, 0) m; dof rx }}" for i in range(2, n)]
    if mirror:
        lines.append("  mirror l_j1")
    return "\n".join(lines + ["}"]) + "\n"


def test_long_chains_compile_to_every_target(tmp_path):
    path = tmp_path / "chain.vh"
    path.write_text(chain(300, mirror=True))
    for ext in ("wrl", "x3d", "x3dv"):
        run = vhc("compile", path, "-o", tmp_path / f"c.{ext}")
        assert run.returncode == 0
    import xml.dom.minidom

    xml.dom.minidom.parse(str(tmp_path / "c.x3d"))


def test_back_ends_do_not_recurse_per_level():
    """The deepest tree the check accepts is written by every back end with Python's
    recursion limit far below its depth: the tree walks are iterative."""
    import sys

    from vhdsl.backends.targets import TARGETS, emit_model
    from vhdsl.ir.model import Model
    from vhdsl.semantic.loader import analyze_text

    text = chain(MAX_JOINT_DEPTH) + "motion m of S { duration 1 s; key 0 s { l_j500.rx = 0 deg } key 1 s { l_j500.rx = 9 deg } }\n"
    program, diagnostics, sources = analyze_text(text, "deep.vh")
    assert program is not None, diagnostics
    model = Model(program, diagnostics, sources)
    for target in TARGETS:  # lowered and sampled first: the IR is not what is tested here
        emit_model(model, target, fps=10)
    limit = sys.getrecursionlimit()
    sys.setrecursionlimit(MAX_JOINT_DEPTH // 4)
    try:
        for target in TARGETS:
            out = emit_model(model, target, fps=10)
            assert len(out) > 100 * MAX_JOINT_DEPTH
    finally:
        sys.setrecursionlimit(limit)


def test_joint_tree_depth_limit(tmp_path):
    path = tmp_path / "deep.vh"
    path.write_text(chain(MAX_JOINT_DEPTH + 5))
    run = vhc("check", "--format", "json", path)
    found = strict_json(run.stdout)
    assert run.returncode == 1 and [d["code"] for d in found] == ["VH117"]
    assert found[0]["message"].startswith(f"joint `l_j{MAX_JOINT_DEPTH}`")


RANGE_CASES = {
    "height": "skeleton S(height = 1e308 m) { joint a root { at (0, 0.5 H, 0) m; segment s { length 0.3 H } } }\n",
    "direction": "skeleton S { joint a root { at (0, 1, 0) m; segment s { length 1 m; direction (1e300, 1e300, 0) } } }\n",
    "length": "skeleton S { joint a root { at (0, 1, 0) m; segment s { length 1e200 m } } }\n",
    "mass": "skeleton S { joint a root { at (0, 1, 0) m; segment s { length 1 m; mass 1e300 kg } } }\n",
    "tiny rate": "skeleton S { joint a root { at (0, 1, 0) m; dof rx } }\nmotion m of S { rate 1e-300 Hz; channels a.rx deg; frames {| 1\n2 |} }\n",
    "long key": "skeleton S { joint a root { at (0, 1, 0) m; dof rx } }\nmotion m of S { duration 1e300 s; key 0 s { a.rx = 0 deg } key 1e299 s { a.rx = 1 deg } }\n",
}


@pytest.mark.parametrize("case", sorted(RANGE_CASES))
def test_what_check_passes_every_command_handles(case, tmp_path):
    """Out-of-range quantities are VH112 in `check`, so no later command meets them."""
    path = tmp_path / "r.vh"
    path.write_text(RANGE_CASES[case])
    run = vhc("check", "--format", "json", path)
    found = strict_json(run.stdout)
    assert run.returncode == 1 and "VH112" in {d["code"] for d in found}, found
    for args in (["compile", path, "-o", tmp_path / "r.x3d"], ["fk", path, "--times", "0"], ["info", path], ["lint", path]):
        assert vhc(*args).returncode == 1


def test_param_out_of_range(tmp_path):
    run = vhc("check", "--format", "json", "--param", "height=1e308m", ROOT / "examples" / "walk.vh")
    found = strict_json(run.stdout)
    assert run.returncode == 1 and [d["code"] for d in found] == ["VH112"]
    assert found[0].get("help")
    run = vhc("compile", "--param", "height=1e400m", ROOT / "examples" / "walk.vh", "-o", tmp_path / "w.wrl")
    assert run.returncode == 2 and "not a finite number" in run.stderr


@pytest.mark.parametrize(
    "args,needle",
    [
        (["compile", "{walk}", "-o", "{tmp}/w.wrl", "--fps", "1e7"], "--fps"),
        (["compile", "{walk}", "-o", "{tmp}/w.wrl", "--fps", "nan"], "--fps"),
        (["fk", "{walk}", "--times", "1e400"], "--times"),
        (["fk", "{walk}", "--times", "0,nan"], "--times"),
        (["fk", "{walk}", "--fps", "1e7"], "--fps"),
    ],
)
def test_command_line_values_validated(args, needle, tmp_path):
    walk = ROOT / "examples" / "walk.vh"
    run = vhc(*[a.format(walk=walk, tmp=tmp_path) for a in args])
    assert run.returncode == 2 and needle in run.stderr and run.stdout == ""
    assert not (tmp_path / "w.wrl").exists()


def test_parse_json_is_strict(tmp_path):
    path = tmp_path / "big.vh"
    path.write_text(at("1e400"))
    run = vhc("parse", path)
    assert run.returncode == 0
    assert '"inf"' in run.stdout
    strict_json(run.stdout)


def test_internal_error_still_gives_json(tmp_path):
    """If a handler fails, --format json and sarif still print one valid document."""
    code = (
        "import sys, vhdsl.commands.check as c\n"
        "c.run = lambda args: 1 / 0\n"
        "from vhdsl.cli import build_parser, main\n"
        "sys.exit(main(sys.argv[1:]))\n"
    )
    path = tmp_path / "a.vh"
    path.write_text("skeleton S { joint a root { at (0, 1, 0) m } }\n")
    run = subprocess.run([sys.executable, "-c", code, "check", "--format", "json", str(path)], capture_output=True, text=True)
    assert run.returncode == 2
    (d,) = strict_json(run.stdout)
    assert d["code"] == "VH902" and d["help"]


def test_hand_written_joint_under_a_mirrored_one(tmp_path):
    path = tmp_path / "m.vh"
    path.write_text(
        "skeleton S { joint pelvis root { at (0, 1, 0) m }\n"
        "  joint l_arm of pelvis { at (0.2, 0, 0) m; dof rx }\n"
        "  mirror l_arm\n"
        "  joint r_hand of r_arm { at (0, -0.3, 0) m } }\n"
    )
    found = strict_json(vhc("check", "--format", "json", path).stdout)
    assert [d["code"] for d in found] == ["VH101"]
    assert (found[0]["line"], found[0]["column"]) == (4, 19) and "mirror" in found[0]["message"]
