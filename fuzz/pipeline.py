#!/usr/bin/env python3
"""A coverage-guided fuzz target for the whole vhc pipeline (atheris / libFuzzer).

One input is the bytes of a .vh file. It goes through what the commands do:
decoding (VH005 for non-UTF-8, after which the rest runs on the text as decoded, with
U+FFFD for the bad bytes), parsing (once), ``vhc fmt`` (whose result must keep the
meaning, :func:`vhdsl.format.check_equivalent`), the semantic check, every renderer
(the JSON and SARIF ones must be strict JSON: no NaN or Infinity), and — when the
file checks — the lint rules, the IR (forward kinematics at a few times) and one of
the three scene back ends (each model once). A finding is any exception that escapes,
a rule that crashes (VH902), an unformattable result, a non-strict JSON output, or a
diagnostic span outside its file. Every vhdsl module but the language server is
imported under atheris' instrumentation, so coverage of all of them steers libFuzzer.

Run it (see docs/cli.md, "Fuzzing"):

    python fuzz/pipeline.py fuzz/corpus -max_len=4096 -timeout=30 -runs=100000

``fuzz/corpus`` holds the seed corpus (cut from the examples and the stdlib, see
``fuzz/seeds.py``) and what earlier campaigns kept; libFuzzer adds new inputs there.
"""

from __future__ import annotations

import hashlib
import json
import os
import sys
import tempfile
import warnings
from pathlib import Path

import atheris

def _all_modules() -> list[str]:
    """Every vhdsl module the pipeline can reach: all of them are imported (so
    instrumented) here, because most are imported lazily inside functions, and a module
    first imported outside this block would give libFuzzer no coverage to steer by.
    The language server and `python -m vhdsl` (which runs the CLI) are left out."""
    import pkgutil

    import vhdsl

    return sorted(
        m.name for m in pkgutil.walk_packages(vhdsl.__path__, "vhdsl.") if not m.name.startswith("vhdsl.lsp") and not m.name.endswith("__main__")
    )


with atheris.instrument_imports(include=["vhdsl"]):
    import importlib

    import numpy as np

    for _module in _all_modules():
        importlib.import_module(_module)
    from vhdsl.backends.targets import SelectionError, emit_model
    from vhdsl.diagnostics import CompileError
    from vhdsl.diagnostics.render import RENDERERS
    from vhdsl.format import check_equivalent, format_source
    from vhdsl.ir.model import Model
    from vhdsl.rules.base import Context, all_rules
    from vhdsl.rules.config import Config
    from vhdsl.semantic.loader import Loader, _finish, decode_source
    from vhdsl.source import SourceFile
    from vhdsl.syntax.parser import parse_source

# The commands run with numpy's floating-point warnings off (vhdsl.cli.main does the
# same); a non-finite number that reaches an output is caught by the strict JSON check.
np.seterr(all="ignore")
warnings.simplefilter("ignore", RuntimeWarning)

_FOLDER = Path(tempfile.mkdtemp(prefix="vhfuzz-"))
_PATH = _FOLDER / "fuzz.vh"
_RULES = [r() for r in all_rules()]
# The stdlib modules, loaded once: each input's loader starts from them (as a module
# cache would), so an input that says `use humanoid` costs its own text only.
_STDLIB = Loader()
for _name in ("humanoid", "hanim_loa1"):
    _STDLIB.load_text(f"use {_name}\n", str(_FOLDER / f"seed_{_name}.vh"))
_STDLIB.loaded = {p: m for p, m in _STDLIB.loaded.items() if "seed_" not in p.name}
_CONFIG = Config()
#: An input that takes longer than this (wall clock, seconds) is recorded as slow.
SLOW = 1.0
#: The models already emitted (see run_pipeline), by the digest of their formatted text.
_EMITTED: set[bytes] = set()
_EMITTED_MAX = 500_000
_FINDINGS = Path(os.environ["VHFUZZ_FINDINGS"]) if os.environ.get("VHFUZZ_FINDINGS") else None


def _strict(text: str) -> None:
    def refuse(constant):
        raise AssertionError(f"non-strict JSON constant {constant}")

    json.loads(text, parse_constant=refuse)


def _check_diagnostics(diagnostics, sources) -> None:
    for d in diagnostics:
        if d.code == "VH902":
            raise AssertionError(f"internal error: {d.message}")
        for span in [d.span] + [l.span for l in d.labels]:
            if span is not None and span.path in sources:
                size = len(sources[span.path].data)
                if not 0 <= span.start <= span.end <= size:
                    raise AssertionError(f"span {span} outside its file of {size} bytes")
    for name, render in RENDERERS.items():
        text = render(list(diagnostics), sources)
        if name in ("json", "sarif"):
            _strict(text)


def test_one(data: bytes) -> None:
    """One input; a finding raises (libFuzzer saves the input), or — in a campaign run
    with ``VHFUZZ_FINDINGS=FOLDER`` — is written there with its traceback and the
    campaign goes on."""
    if not _FINDINGS:
        return run_pipeline(data)
    import time

    started = time.perf_counter()
    try:
        run_pipeline(data)
    except Exception:  # noqa: BLE001 - every escape is a finding
        import traceback

        name = hashlib.sha1(data).hexdigest()
        _FINDINGS.mkdir(parents=True, exist_ok=True)
        (_FINDINGS / name).write_bytes(data)
        (_FINDINGS / f"{name}.txt").write_text(traceback.format_exc(limit=8))
    elapsed = time.perf_counter() - started
    if elapsed > SLOW:
        # Kept to be timed again on a quiet machine: the campaign shares its CPU.
        name = hashlib.sha1(data).hexdigest()
        _FINDINGS.mkdir(parents=True, exist_ok=True)
        (_FINDINGS / f"slow-{name}").write_bytes(data)
        (_FINDINGS / f"slow-{name}.txt").write_text(f"{elapsed:.3f} s\n")


def run_pipeline(data: bytes) -> None:
    """Everything the commands do with one file's bytes (see the module docstring)."""
    source, problem = decode_source(data, str(_PATH))
    if problem is not None:
        # What `vhc check` prints for a non-UTF-8 file (VH005, the line shown with
        # U+FFFD); then the rest of the pipeline runs on the text as decoded, so that a
        # mutation that breaks one byte still tests everything after decoding.
        _check_diagnostics([problem], {source.path: source})
        data = source.text.encode("utf-8")
        source = SourceFile(str(_PATH), source.text, data)
    parsed = parse_source(source)  # once, for fmt, its meaning check and the loader
    formatted, problems = format_source(source, parsed)
    if formatted is not None:
        why = check_equivalent(source, formatted, before=parsed[0])
        if why is not None:
            raise AssertionError(f"vhc fmt changed the meaning: {why}")
    loader = Loader()
    loader.loaded.update(_STDLIB.loaded)
    loader.sources.update(_STDLIB.sources)
    loaded = loader._load_source(_PATH, source, parsed)
    loader.sources[str(_PATH)] = source
    program, diagnostics, sources = _finish(loader, loaded, str(_PATH))
    _check_diagnostics(diagnostics, sources)
    if program is None:
        return
    ctx = Context(program, sources, _CONFIG, str(_PATH))
    findings = []
    for rule in _RULES:
        findings.extend(rule.check(ctx))
    _check_diagnostics(findings, sources)
    model = Model(program, diagnostics, sources)
    for name in model.motion_names[:2]:
        motion = model.motion(name)
        motion.sample(np.array([0.0, motion.duration / 3, motion.duration]))
    # One back end per model, picked by its formatted text: all three are reached
    # across the corpus, and a model is emitted once. The formatted text is the AST
    # (what the IR is built from) and its comments; two inputs with the same one differ
    # only in layout, which reaches an emitted file only as the line numbers in its
    # comments — so most mutants (a space, a comment) cost no second emit.
    key = hashlib.sha1((formatted or source.text).encode("utf-8")).digest()
    if key in _EMITTED:
        return
    if len(_EMITTED) >= _EMITTED_MAX:
        _EMITTED.clear()
    _EMITTED.add(key)
    target = ("vrml97", "x3d", "x3dv")[key[0] % 3]
    try:
        emit_model(model, target, fps=10)
    except (SelectionError, CompileError):
        pass


def main() -> None:
    atheris.Setup(sys.argv, test_one)
    atheris.Fuzz()


if __name__ == "__main__":
    main()
