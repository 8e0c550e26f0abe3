"""`vhc lsp` on a generated 5,000-line file, timed by a real client over stdio.

Run: ``python benchmarks/lsp.py [LINES] [ROUNDS]`` (default 5,000 lines, 5 rounds).
Starts ``python -m vhdsl lsp`` with the test suite's client (tests/lsp/client.py),
opens the generated file (:func:`generate`: a 60-joint skeleton and long keyframed
motions on it and on the stdlib Humanoid, with comments), and prints, as a Markdown
table with the issue's targets, the median and worst wall time of

* open → its diagnostics published; change (one key value edited) → the diagnostics
  of that version published;
* hover, completion, definition and document symbols, each both on an idle server and
  sent right after a change (while the new analysis runs);
* folding ranges and formatting.

As the reference in the same run, the analysis itself (check + lint of the same text,
in this process: what the worker does) is timed too — the floor under the
change → diagnostics time, which is analysis time plus the debounce.
"""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def generate(lines: int = 5000) -> str:
    """A valid .vh file of about ``lines`` lines: a 60-joint chain skeleton (with
    segments, sites and comments) and motions of up to 400 keys of four values each
    on the stdlib Humanoid, each followed by a short motion on the chain."""
    out = ["// generated: a rig and long keyframed motions, for the language server's benchmark", "", "use humanoid", ""]
    out.append("skeleton Rig(height = 1.8 m) {")
    out.append(
        "    joint j0 root {\n        at (0, 1, 0) m\n        dof rx [-90 deg, 90 deg], ty\n"
        "        segment s0 {\n            length 0.05 H\n            mass 1 kg\n        }\n    }"
    )
    for i in range(1, 60):
        out.append(
            f"\n    // joint {i}: a link of the chain\n    joint j{i} of j{i - 1} {{\n        at end of s{i - 1}\n"
            f"        dof rx [-90 deg, 90 deg], rz [-45 deg, 45 deg]\n        segment s{i} {{\n"
            f"            length 0.01 H\n            mass 0.5 kg\n            site m{i} at end\n        }}\n    }}"
        )
    out.append("}")
    text = "\n".join(out) + "\n"
    count = text.count("\n")
    body, m = [], 0
    while count < lines - 3:
        m += 1
        body.append(f"\nmotion take{m} of Humanoid {{\n    duration 100 s\n    interpolate linear\n")
        count += 4
        k = 0
        while count < lines - 3 and k < 400:
            body.append(
                f"    // key {k}\n    key {k * 0.25} s {{\n        l_knee.rx = {k % 90} deg; r_knee.rx = {(k * 7) % 90} deg;\n"
                f"        l_hip.rx = {-(k % 60)} deg; vl5.rx = {k % 10} deg\n    }}\n"
            )
            count += 5
            k += 1
        body.append("}\n")
        body.append(f"motion rig{m} of Rig {{\n    duration 10 s\n    key 0 s {{ j1.rx = 10 deg; j2.rz = 5 deg }}\n    key 1 s {{ j1.rx = 20 deg }}\n}}\n")
        count += 6
    return text + "".join(body)


def position(text: str, needle: str, shift: int = 0, nth: int = 0) -> dict:
    index = -1
    for _ in range(nth + 1):
        index = text.index(needle, index + 1)
    index += shift
    return {"line": text.count("\n", 0, index), "character": index - (text.rfind("\n", 0, index) + 1)}


def main() -> None:
    sys.path.insert(0, str(ROOT))
    from tests.lsp.client import LspClient
    from vhdsl.lsp.analysis import analyze_document

    lines = int(sys.argv[1]) if len(sys.argv) > 1 else 5000
    rounds = int(sys.argv[2]) if len(sys.argv) > 2 else 5
    text = generate(lines)
    folder = Path(__import__("tempfile").mkdtemp(prefix="vhc-lsp-bench-"))
    path = folder / "big.vh"
    path.write_text(text, encoding="utf-8")
    doc = path.resolve().as_uri()
    times: dict[str, list[float]] = {}

    def timed(name: str, call):
        start = time.perf_counter()
        result = call()
        times.setdefault(name, []).append(time.perf_counter() - start)
        return result

    analyze_document("use humanoid\n", str(folder / "warm.vh"))
    for _ in range(rounds):
        timed("reference: the analysis alone (check + lint, in process)", lambda: analyze_document(text, str(path)))

    hover_at = position(text, "l_knee.rx", 2, nth=200)
    definition_at = position(text, "vl5.rx", 1, nth=300)
    completion_text = text.replace("vl5.rx = 3 deg\n", "vl5.rx = 3 deg; \n", 1)
    complete_at = position(completion_text, "vl5.rx = 3 deg; ", len("vl5.rx = 3 deg; "))
    requests = {
        "hover": lambda: client.request("textDocument/hover", {"textDocument": {"uri": doc}, "position": hover_at}),
        "definition": lambda: client.request("textDocument/definition", {"textDocument": {"uri": doc}, "position": definition_at}),
        "completion": lambda: client.request("textDocument/completion", {"textDocument": {"uri": doc}, "position": complete_at}),
        "document symbols": lambda: client.request("textDocument/documentSymbol", {"textDocument": {"uri": doc}}),
    }
    client = LspClient()
    try:
        client.initialize(root=folder)
        version = 1
        for round_ in range(rounds):
            version += 1
            if round_:
                client.close(doc)
                time.sleep(0.2)
            start = time.perf_counter()
            client.open(doc, completion_text, version=version)
            client.diagnostics(doc, version=version, timeout=120)
            times.setdefault("open → diagnostics", []).append(time.perf_counter() - start)
            for name, call in requests.items():
                timed(f"{name} (idle)", call)
            timed("folding ranges", lambda: client.request("textDocument/foldingRange", {"textDocument": {"uri": doc}}))
            timed("formatting", lambda: client.request("textDocument/formatting", {"textDocument": {"uri": doc}, "options": {"tabSize": 4, "insertSpaces": True}}))
            for name, call in requests.items():
                version += 1
                edited = completion_text.replace("vl5.rx = 7 deg", f"vl5.rx = {round_ % 9} deg", 1)
                start = time.perf_counter()
                client.change(doc, edited, version)
                timed(f"{name} (right after a change)", call)
                client.diagnostics(doc, version=version, timeout=120)
                times.setdefault("change → diagnostics", []).append(time.perf_counter() - start)
        client.shutdown()
    finally:
        client.kill()

    targets = {
        "open → diagnostics": 0.5,
        "change → diagnostics": 0.3,
        "formatting": 1.0,
        "folding ranges": 0.05,
    }
    print(f"`vhc lsp`, {text.count(chr(10))} lines ({len(text.encode()) / 1e3:.0f} kB), {rounds} rounds\n")
    print("| measure | median ms | worst ms | target ms | holds |")
    print("|---|---:|---:|---:|---|")
    for name, values in times.items():
        target = targets.get(name, 0.05 if "(" in name and "reference" not in name else None)
        median, worst = statistics.median(values) * 1e3, max(values) * 1e3
        holds = "" if target is None else ("yes" if worst <= target * 1e3 else "median" if median <= target * 1e3 else "no")
        print(f"| {name} | {median:.0f} | {worst:.0f} | {'' if target is None else f'{target * 1e3:.0f}'} | {holds} |")


if __name__ == "__main__":
    main()
