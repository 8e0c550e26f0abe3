"""Write the seed corpus of the fuzz target: the examples and the stdlib, whole and cut
into their top-level declarations (each small, so a mutation is cheap to run).

    python fuzz/seeds.py fuzz/corpus

Each seed is named by the hash of its bytes, as libFuzzer names what it adds, so
running this again adds nothing twice.
"""

from __future__ import annotations

import hashlib
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def declarations(text: str) -> list[str]:
    """The top-level declarations of a .vh text, each with the `use` lines before it:
    split where a line starts with `skeleton` or `motion` (column 0)."""
    lines = text.splitlines(keepends=True)
    uses = "".join(l for l in lines if l.startswith("use "))
    pieces, current = [], []
    for line in lines:
        if line.startswith(("skeleton ", "motion ")) and current:
            pieces.append("".join(current))
            current = []
        current.append(line)
    pieces.append("".join(current))
    return [uses + p if not p.startswith("use ") else p for p in pieces if p.strip()]


def seeds() -> list[bytes]:
    out = []
    for folder in ("examples", "stdlib"):
        for path in sorted((ROOT / folder).glob("*.vh")):
            text = path.read_text(encoding="utf-8")
            if len(text) <= 4096:
                out.append(text.encode())
            out.extend(p.encode() for p in declarations(text) if len(p) <= 4096)
    return out


def main(folder: str) -> None:
    target = Path(folder)
    target.mkdir(parents=True, exist_ok=True)
    for data in seeds():
        (target / hashlib.sha1(data).hexdigest()).write_bytes(data)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else str(ROOT / "fuzz" / "corpus"))
