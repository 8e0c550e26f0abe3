"""The editor features on motions whose keys the parser stored as runs of columns
(vhdsl/syntax/keys.py's KeyRun): the outline, the folds, the name and the unit under
the cursor are those of the same text parsed one key at a time (every KeyDecl a node),
and no request builds the keys of a whole motion. The outline and the folds are sent
in wire form made once (vhdsl/lsp/wire.py): the JSON lsprotocol's converter makes of
the LSP types, field for field."""

from __future__ import annotations

import json
import random

import pytest

import vhdsl.syntax.parser as parser
from vhdsl.lsp import features, server
from vhdsl.lsp.analysis import Analysis
from vhdsl.source import SourceFile
from vhdsl.syntax import ast
from vhdsl.syntax.keys import KeyRun

SKELETON = (
    "skeleton S(height = 1.8 m) {\n"
    "  joint pelvis root { at (0, 1, 0) m; dof tx [-1 m, 1 m], ty, rx [-90 deg, 90 deg] }\n"
    "  joint knee of pelvis { at (0, -0.4, 0) m; dof rx [-150 deg, 0 deg] }\n"
    "}\n"
)
GAPS = [" ", "  ", "\n    ", "\r\n  ", " // c\n  ", " /* c */ ", "\t"]


def generated(rng: random.Random, keys: int, comment: str = "c") -> str:
    """A motion of simple keys in many layouts (gaps, comments, units, signs, one to
    three values, one line or several), with a few keys only the token parse reads
    (an expression) among them, so runs are broken up; ``comment`` is the text of the
    comments among the keys (not ASCII: the offsets are bytes, not characters)."""
    lines, time = ["motion m of S {", "  duration 100 s"], 0.0
    for k in range(keys):
        time += rng.choice([0.25, 0.5, 1.0])
        gap = lambda: rng.choice(GAPS)  # noqa: E731
        when = rng.choice([f"{time:g}{gap()}s", f"{time:g}s", f"{time:g}", f"{time * 10:g}e-1 s", f"{time:.2f} s"])
        values = []
        for target in rng.sample(["pelvis.rx", "knee.rx", "pelvis.tx", "pelvis.ty"], rng.randint(1, 3)):
            unit = rng.choice(["deg", "rad", ""]) if target.endswith("rx") else rng.choice(["m", "cm", ""])
            sign = rng.choice(["", "-", "- "])
            number = "2 * 3" if rng.random() < 0.03 else f"{rng.uniform(0, 1):.3f}"
            values.append(f"{target}{gap()}={gap()}{sign}{number}{' ' + unit if unit else ''}")
        body = rng.choice(["; ", ";" + gap(), ", "]).join(values)
        lines.append(f"  // key {k} {comment}" if rng.random() < 0.2 else "")
        lines.append(f"  key {when} {{{gap()}{body}{gap()}}}")
    lines.append("}")
    return SKELETON + "\n".join(lines) + "\n"


def both(text: str, monkeypatch):
    """``text`` parsed with runs, and parsed one key at a time (runs off)."""
    with_runs, problems = parser.parse_source(SourceFile("t.vh", text))
    assert not problems, problems
    with monkeypatch.context() as patch:
        patch.setitem(parser._SHORTCUTS, "KEY", ("key_decl", parser._read_key))
        per_key, _ = parser.parse_source(SourceFile("t.vh", text))
    return with_runs, per_key


def motions(module):
    return [item for item in module.items if isinstance(item, ast.MotionDecl)]


def built(module) -> bool:
    return any("items" in motion.__dict__ for motion in motions(module))


@pytest.mark.parametrize("seed", range(6))
def test_outline_folds_and_lookups_over_runs_are_the_per_key_parse_s(seed, monkeypatch):
    from vhdsl.format.printer import expression_printer

    text = generated(random.Random(seed), 150, "c" if seed % 2 else "ü 😀 — c")
    with_runs, per_key = both(text, monkeypatch)
    assert any(type(i) is KeyRun for m in motions(with_runs) for i in ast.motion_items(m))
    assert not any(type(i) is KeyRun for m in motions(per_key) for i in ast.motion_items(m))
    source = SourceFile("t.vh", text)
    outline = features.document_symbols(with_runs, expression_printer(source))
    assert outline == features.document_symbols(per_key, expression_printer(source))
    assert sum(len(s.children) for s in outline if s.kind == "motion") == 150
    folds = features.folding_ranges(with_runs, source)
    assert sorted(vars(f).items() for f in folds) == sorted(vars(f).items() for f in features.folding_ranges(per_key, source))
    rng = random.Random(seed)
    start = text.index("motion m")
    start = len(text[:start].encode("utf-8"))
    for offset in sorted(rng.sample(range(start, len(text.encode("utf-8"))), 600)):
        assert features.reference_at(with_runs, offset) == features.reference_at(per_key, offset), offset
        assert features.unit_at(with_runs, offset) == features.unit_at(per_key, offset), offset
    assert not built(with_runs), "a request built every key of a motion"


def test_the_benchmark_file_s_outline_and_folds(monkeypatch):
    from benchmarks.lsp import generate
    from vhdsl.format.printer import expression_printer

    text = generate(1200)
    with_runs, per_key = both(text, monkeypatch)
    source = SourceFile("big.vh", text)
    assert features.document_symbols(with_runs, expression_printer(source)) == features.document_symbols(per_key, expression_printer(source))
    assert sorted(vars(f).items() for f in features.folding_ranges(with_runs, source)) == sorted(
        vars(f).items() for f in features.folding_ranges(per_key, source)
    )
    assert not built(with_runs)


def lsp_types_json(symbols, source, encoding):
    """The outline as the LSP types the server used to build, through lsprotocol's
    converter (what pygls sends for them)."""
    from lsprotocol import types
    from pygls.protocol import default_converter

    def convert(symbol):
        return types.DocumentSymbol(
            name=symbol.name,
            kind=server._SYMBOL_KIND[symbol.kind],
            range=server.range_of(source, symbol.span, encoding),
            selection_range=server.range_of(source, symbol.name_span, encoding),
            detail=symbol.detail or None,
            children=[convert(child) for child in symbol.children] or None,
        )

    return json.loads(json.dumps(default_converter().unstructure([convert(s) for s in symbols])))


@pytest.mark.parametrize("encoding", ["utf-16", "utf-8", "utf-32"])
def test_the_wire_outline_is_what_lsprotocol_makes_of_the_types(encoding, monkeypatch):
    from lsprotocol import types
    from pygls.protocol import default_converter

    from vhdsl.format.printer import expression_printer

    # Not ASCII (a comment and a site's name after it on the same line), so the
    # columns are counted in each encoding's units.
    text = generated(random.Random(9), 40).replace("joint knee", "joint knee /* ü😀 */", 1)
    module, _ = parser.parse_source(SourceFile("t.vh", text))
    source = SourceFile("t.vh", text)
    analysis = Analysis("t.vh", source, module)
    prepared = server.symbols_answer(analysis, encoding)
    expected = lsp_types_json(features.document_symbols(module, expression_printer(source)), source, encoding)
    assert json.loads(prepared.text) == prepared.value == expected
    assert server.symbols_answer(analysis, encoding) is prepared
    folds = server.folding_answer(analysis)
    kinds = {"region": types.FoldingRangeKind.Region, "comment": types.FoldingRangeKind.Comment}
    typed = [types.FoldingRange(start_line=f.start, end_line=f.end, kind=kinds[f.kind]) for f in features.folding_ranges(module, source)]
    assert json.loads(folds.text) == json.loads(json.dumps(default_converter().unstructure(typed)))
    assert len(folds.value) > 40


def test_the_protocol_sends_a_prepared_result_as_its_text():
    """The response the protocol writes for a Prepared result: pygls's framing, and a
    body that is the JSON-RPC response with that result."""
    from lsprotocol import types

    from vhdsl.lsp.wire import Prepared, Protocol

    class Writer:
        def __init__(self):
            self.data = b""

        def write(self, data):
            self.data += data

    protocol = Protocol(server.server, __import__("pygls.protocol", fromlist=["default_converter"]).default_converter())
    protocol.set_writer(Writer())
    value = [{"name": "é", "kind": 5, "children": [{"name": "a\"b", "kind": 12}]}]
    protocol._send_data(types.DocumentSymbolResponse(id=7, result=Prepared.of(value)))
    header, _, body = protocol.writer.data.partition(b"\r\n\r\n")
    assert int(header.split(b"\r\n")[0].split(b":")[1]) == len(body)
    assert json.loads(body) == {"id": 7, "jsonrpc": "2.0", "result": value}
    # Anything else goes through pygls's own serialisation, unchanged.
    protocol.set_writer(Writer())
    protocol._send_data(types.DocumentSymbolResponse(id=8, result=[types.FoldingRange(start_line=1, end_line=2)]))
    assert json.loads(protocol.writer.data.partition(b"\r\n\r\n")[2]) == {"id": 8, "jsonrpc": "2.0", "result": [{"startLine": 1, "endLine": 2}]}
