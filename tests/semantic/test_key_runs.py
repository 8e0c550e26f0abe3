"""Runs of simple keys (vhdsl/syntax/keys.py's KeyRun, checked vectorised by
vhdsl/semantic/motion.py) against the per-key path: the same KeyDecl nodes (spans
included) when built lazily, the same diagnostics in the same order, and the same
checked keys, on generated motions with random gaps, comments, signs, units, several
assignments per key and every kind of mistake a key can hold, and on every .vh file of
the repository."""

from __future__ import annotations

import pickle
import random
from pathlib import Path

import pytest

import vhdsl.syntax.parser as parser
from vhdsl.semantic.loader import analyze_text
from vhdsl.source import SourceFile
from vhdsl.syntax import ast
from vhdsl.syntax.keys import KeyRun

ROOT = Path(__file__).resolve().parents[2]

SKELETON = (
    "skeleton S(height = 1.8 m) {\n"
    "  joint pelvis root { at (0, 1, 0) m; dof tx [-1 m, 1 m], ty, rx [-90 deg, 90 deg], ry }\n"
    "  joint knee of pelvis { at (0, -0.4, 0) m; dof rx [-150 deg, 0 deg] }\n"
    "}\n"
)
GAPS = ["", " ", "  ", "\t", "\n    ", "\r\n", " // c\n", " /* c */ ", "/***/"]


def per_key(monkeypatch):
    """Parse with runs off: every simple key is read into its nodes one by one (the
    reader before runs), so the semantic stage sees only KeyDecl nodes."""
    monkeypatch.setitem(parser._SHORTCUTS, "KEY", ("key_decl", parser._read_key))


def generated_motion(rng: random.Random, keys: int, mistakes: float) -> str:
    """A keyed motion in many layouts; with probability ``mistakes`` a key holds one
    of the mistakes the check reports (or a form only the token parse reads)."""

    def gap(required=False):
        return rng.choice(GAPS) or (" " if required else "")

    lines, time = [], 0.0
    for _ in range(keys):
        time += rng.choice([0.01, 0.02, 0.005])
        when, unit = f"{time:.3f}", rng.choice([" s", "s", " s"])
        mistake = rng.random() < mistakes and rng.choice(
            ["late", "early", "repeat", "nounit", "metres", "unknown", "nodof", "twice", "limits", "kind", "bare", "huge", "infinite", "expr", "cycle", "ms", "height", "negative"]
        )
        if mistake == "late":
            when = "99"
        elif mistake == "early":
            when = "0.001"
        elif mistake == "repeat":
            when = f"{time - 0.005:.3f}"
        elif mistake == "nounit":
            unit = ""
        elif mistake == "metres":
            unit = " m"
        elif mistake == "huge":
            when, unit = "1e9", " s"
        elif mistake == "infinite":
            when = "1e999"
        elif mistake == "cycle":
            when, unit = f"{time / 20:.4f}", rng.choice([" cycle", "%"])
            if unit == "%":
                when = f"{time * 5:.3f}"
        elif mistake == "ms":
            when, unit = f"{time * 1000:.1f}", " ms"
        parts = []
        dofs = [("pelvis", "rx", "10", "deg"), ("knee", "rx", "-20", "deg"), ("pelvis", "tx", "5", "cm"), ("pelvis", "ry", "0.1", "rad"), ("pelvis", "ty", "0.01", "H")]
        for joint, axis, number, vunit in rng.sample(dofs, rng.randint(0, 3)):
            minus = ""
            if number.startswith("-"):
                number, minus = number[1:], "-" + gap()
            parts.append([joint, axis, minus, number, vunit])
        if mistake in ("unknown", "nodof", "twice", "limits", "kind", "bare", "height", "negative", "expr") and not parts:
            parts.append(["pelvis", "rx", "", "1", "deg"])
        if mistake == "unknown":
            parts[0][0] = "pelivs"
        elif mistake == "nodof":
            parts[0][1] = "rz"
        elif mistake == "twice":
            parts.append(list(parts[0]))
        elif mistake == "limits":
            parts[0][2:] = ["", "1e3", "deg" if parts[0][1][0] == "r" else "m"]
        elif mistake == "kind":
            parts[0][4] = "s"
        elif mistake == "bare":
            parts[0][4] = ""
        elif mistake == "height":
            parts[0][1:] = ["tx", "", "0.1", "H"]
        elif mistake == "negative":
            parts[0][2:] = ["-", "0", "deg" if parts[0][1][0] == "r" else "m"]
        elif mistake == "expr":
            parts[0][3] = "2 * 3"
        body = "".join(
            f"{j}{gap()}.{gap()}{a}{gap()}={gap()}{m}{n}{gap(True) if u and rng.random() < 0.5 else ''}{u}{gap()}" + (rng.choice([";", ","]) + gap() if i < len(parts) - 1 else "")
            for i, (j, a, m, n, u) in enumerate(parts)
        )
        lines.append(f"  key{gap(True)}{when}{unit}{gap()}{{{gap()}{body}}}{rng.choice(['', ' // k', ''])}\n")
    duration = rng.choice([f"  duration {time + 0.01:.3f} s\n", ""])
    return SKELETON + "motion m of S {\n" + duration + "  interpolate linear\n" + "".join(lines) + "}\n"


def check(text: str):
    program, diagnostics, _ = analyze_text(text, "t.vh")
    keys = list(program.motions["m"].keys) if program is not None and "m" in program.motions else None
    return diagnostics, keys


@pytest.mark.parametrize("seed", range(8))
def test_runs_give_the_per_key_diagnostics_and_keys(seed, monkeypatch):
    rng = random.Random(seed)
    text = generated_motion(rng, 300, mistakes=[0.0, 0.05, 0.3][seed % 3])
    module, problems = parser.parse_source(SourceFile("t.vh", text))
    assert not problems, problems
    stored = ast.motion_items(module.items[1])
    assert any(type(item) is KeyRun for item in stored)  # the columns were read
    with_runs = check(text)
    per_key(monkeypatch)
    without = check(text)
    assert with_runs[0] == without[0]
    assert [(d.code, d.span) for d in with_runs[0]] == [(d.code, d.span) for d in without[0]]
    assert with_runs[1] == without[1]
    if seed % 3 == 0:
        assert with_runs[1] is not None and len(with_runs[1]) == 300  # a clean motion: every key checked
    else:
        assert with_runs[0]


@pytest.mark.parametrize("seed", range(4))
def test_lazily_built_keys_are_the_per_key_reader_s(seed, monkeypatch):
    """A run's KeyDecls, built from its offsets, equal those the reader built one by
    one, spans included; a run survives pickling (the parse cache) and builds the
    same keys after it."""
    text = generated_motion(random.Random(50 + seed), 200, mistakes=0.2)
    module, problems = parser.parse_source(SourceFile("t.vh", text))
    assert not problems
    motion = module.items[1]
    runs = [item for item in ast.motion_items(motion) if type(item) is KeyRun]
    assert runs and sum(len(r) for r in runs) > 100
    copy = pickle.loads(pickle.dumps(module))
    assert "items" not in motion.__dict__  # still stored as runs
    built = module.to_json()
    assert "items" in motion.__dict__
    assert copy.to_json() == built
    per_key(monkeypatch)
    plain, _ = parser.parse_source(SourceFile("t.vh", text))
    assert not any(type(item) is KeyRun for item in ast.motion_items(plain.items[1]))
    assert plain.to_json() == built and plain == module


def test_columns_hold_what_the_nodes_say():
    text = SKELETON + "motion m of S {\n  key 0.5 s { pelvis.rx = - 5 deg; knee.rx = 2 }\n  key 1 { pelvis.tx = 1e2 cm, }\n  key 1 s { knee.rx = 2 * 3 deg }\n  key 2 % {}\n}\n"
    module, _ = parser.parse_source(SourceFile("t.vh", text))
    items = ast.motion_items(module.items[1])
    assert [type(i).__name__ for i in items] == ["KeyRun", "KeyDecl", "KeyRun"]
    run = items[0]
    assert run.times.tolist() == [0.5, 1.0] and [run.names[j] for j in run.joints] == ["pelvis", "knee", "pelvis"]
    assert run.values.tolist() == [-5.0, 2.0, 100.0] and run.first.tolist() == [0, 2, 3]
    keys = run.keys()
    assert [k.span for k in keys] == [Span_of(run, 0), Span_of(run, 1)]
    assert [tuple(s) for s in run.spans.tolist()] == [(a.span.start, a.span.end) for k in keys for a in k.assignments]
    assert len(module.items[1].items) == 4


def Span_of(run, k):
    return (run.path, int(run.starts[k]), int(run.ends[k]))


def test_every_repository_file_checks_the_same_with_and_without_runs(monkeypatch):
    paths = sorted((ROOT / "examples").glob("*.vh")) + sorted((ROOT / "tests").rglob("*.vh"))
    texts = {}
    for path in paths:
        try:
            texts[path] = path.read_text(encoding="utf-8")
        except UnicodeDecodeError:
            continue
    with_runs = {path: analyze_text(text, str(path)) for path, text in texts.items()}
    per_key(monkeypatch)
    compared = 0
    for path, text in texts.items():
        program, diagnostics, _ = analyze_text(text, str(path))
        expected_program, expected, _ = with_runs[path]
        assert diagnostics == expected, path
        if program is not None:
            for name, motion in program.motions.items():
                if motion.keys is not None:
                    assert list(expected_program.motions[name].keys) == list(motion.keys), (path, name)
                    compared += 1
    assert compared > 5


def lowered_and_linted(text: str, path: str, plain: bool = False):
    """The lowered motion (key times, tracks with their spans, samples) and the lint
    findings of ``text``; ``plain``: the checked keys handed to the IR as a plain list
    (the IR's per-key path, as before keys had columns)."""
    import numpy as np

    from vhdsl.ir.model import lower_program
    from vhdsl.rules.config import Config
    from vhdsl.rules.runner import lint_file

    program, diagnostics, _ = analyze_text(text, path)
    assert program is not None, diagnostics
    if plain:
        program.motions["m"].keys = list(program.motions["m"].keys)
    motion = lower_program(program).motion("m")
    tracks = [(t.dofs.tolist(), t.times.tolist(), t.values.tolist(), tuple(t.spans)) for t in motion.tracks]
    slerp = [(j.times.tolist(), j.angles.tolist(), tuple(j.spans)) for j in motion.slerp_joints]
    samples = motion.sample(np.linspace(-0.5, motion.duration + 0.5, 97)).values.tolist()
    found, _ = lint_file(path, Config(), text=text)
    findings = [(d.code, d.message, d.span and (d.span.start, d.span.end), [(label.span.start, label.span.end) for label in d.labels]) for d in found]
    return type(motion.keys).__name__, motion.key_times().tolist(), [(k.time, k.values, k.span[1:], {n: s[1:] for n, s in k.spans.items()}) for k in motion.keys], tracks, slerp, samples, findings


@pytest.mark.parametrize("interpolation", ["linear", "step", "slerp", "bspline"])
@pytest.mark.parametrize("loop", [False, True])
def test_runs_lower_and_lint_as_the_per_key_path(interpolation, loop, monkeypatch):
    """The IR's tracks, key times, spans and samples, and every lint finding (VH421's
    fast turns included), from a run's columns and from the per-key path."""
    rng = random.Random(f"{interpolation}-{loop}")  # a str seed is reproducible; hash() of one is not
    text = generated_motion(rng, 60, mistakes=0.0).replace("  interpolate linear\n", f"  interpolate {interpolation}\n" + ("  loop\n" if loop else ""))
    text = text.replace("pelvis.rx = 10 deg", "pelvis.rx = 89 deg", 3)  # fast turns for VH421
    with_runs = lowered_and_linted(text, "runs.vh")
    per_key(monkeypatch)
    without = lowered_and_linted(text, "keys.vh", plain=True)
    assert with_runs[-1]  # the rules found something to say
    assert (with_runs[0], without[0]) == ("KeyIRs", "tuple")  # columns, and nodes
    for got, expected in zip(with_runs[1:], without[1:]):
        assert str(got).replace("runs.vh", "t") == str(expected).replace("keys.vh", "t")


@pytest.mark.parametrize("loop", [False, True])
def test_angular_speed_samples_the_same_from_columns(loop):
    """VH421's key samples from a KeyList's arrays equal those from its keys one by one."""
    from types import SimpleNamespace

    from vhdsl.rules.motion.angular_speed import _key_samples

    text = generated_motion(random.Random(7), 80, mistakes=0.0)
    program, diagnostics, _ = analyze_text(text.replace("  interpolate linear\n", "  interpolate linear\n" + ("  loop\n" if loop else "")), "t.vh")
    motion = program.motions["m"]
    column = {name: i for i, name in enumerate(motion.skeleton.dof_names)}
    plain = SimpleNamespace(keys=list(motion.keys), loop=motion.loop, duration=motion.duration)
    got, expected = _key_samples(motion, column), _key_samples(plain, column)
    assert got[0].tolist() == expected[0].tolist() and got[1].tolist() == expected[1].tolist()
    assert len(got[2]) == len(expected[2]) and [got[2][i] for i in range(len(got[2]))] == list(expected[2])
    assert [list(g) for g in got[2][3:]] == expected[2][3:]
