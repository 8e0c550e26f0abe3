"""H-Anim import throughput of the classic-encoding reader (vhdsl/importers/hanim_classic.py).

Run: ``python benchmarks/hanim_import.py [POINTS]``. Builds an X3D classic figure with a
skin of POINTS coordinates (default 1,000,000: about 25 MB, most of a real skinned
figure's bytes) beside a 20-joint chain, and prints, in the same run:

* the scene model read by the classic reader (the whole file, tokens and all);
* the same file's number list converted by ``numpy.array(text.split(), float)``, a
  reference: the least any reader must do with those numbers;
* the XML reader (expat) on the same figure in X3D XML.

The classic reader takes a number list in one regular-expression match, so it should
stay within a small factor of the reference and linear in POINTS.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from vhdsl.importers.hanim_classic import parse_classic  # noqa: E402
from vhdsl.importers.hanim_xml import parse_xml  # noqa: E402
from vhdsl.source import SourceFile  # noqa: E402


def figure(points: int) -> tuple[bytes, bytes, str]:
    rng = np.random.default_rng(0)
    numbers = " ".join(f"{v:.6f}" for v in rng.normal(size=3 * points))
    joints = "".join(f'HAnimJoint {{ name "j{k}" center 0 {1 - 0.04 * k:.2f} 0 children [ ' for k in range(20)) + "] } " * 20
    classic = f'#X3D V3.3 utf8\nHAnimHumanoid {{ name "bench" skeleton [ {joints} ]\n skinCoord Coordinate {{ point [ {numbers} ] }} }}\n'
    root = " containerField='skeleton'"
    xml_joints = "".join(f"<HAnimJoint name='j{k}' center='0 {1 - 0.04 * k:.2f} 0'{root if k == 0 else ''}>" for k in range(20)) + "</HAnimJoint>" * 20
    xml = f"<X3D version='3.3'><Scene><HAnimHumanoid name='bench'>{xml_joints}<Coordinate containerField='skinCoord' point='{numbers}'/></HAnimHumanoid></Scene></X3D>"
    return classic.encode(), xml.encode(), numbers


def best(f, repeat=3) -> float:
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        f()
        times.append(time.perf_counter() - start)
    return min(times)


def main() -> None:
    points = int(sys.argv[1]) if len(sys.argv) > 1 else 1_000_000
    classic, xml, numbers = figure(points)
    mb = len(classic) / 1e6
    source = SourceFile("bench.x3dv", classic.decode(), classic)
    xml_source = SourceFile("bench.x3d", xml.decode(), xml)
    t_classic = best(lambda: parse_classic(source, False))
    t_numbers = best(lambda: np.array(numbers.split(), dtype=float))
    t_xml = best(lambda: parse_xml(xml_source))
    print(f"{points:,} skin points, {mb:.1f} MB")
    print(f"classic reader (scene model)     {t_classic:7.3f} s  {mb / t_classic:7.1f} MB/s")
    print(f"reference: numpy of the numbers  {t_numbers:7.3f} s  {mb / t_numbers:7.1f} MB/s")
    print(f"XML reader (expat), same figure  {t_xml:7.3f} s  {len(xml) / 1e6 / t_xml:7.1f} MB/s")


if __name__ == "__main__":
    main()
