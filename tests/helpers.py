"""Small helpers shared by the tests: check a text, locate a diagnostic, the world
position of a constrained point."""

from __future__ import annotations

from vhdsl.semantic import analyze_text


def check_text(text: str, path: str = "case.vh", params=None):
    """(program, diagnostics, sources) for ``text`` checked as file ``path``."""
    return analyze_text(text, path, params)


def positions(text: str, path: str = "case.vh"):
    """[(code, line, column)] of every diagnostic for ``text``."""
    _, diagnostics, sources = check_text(text, path)
    out = []
    for d in diagnostics:
        if d.span is None:
            out.append((d.code, None, None))
        else:
            line, column = sources[d.span.path].location(d.span.start)
            out.append((d.code, line, column))
    return out


def world_point(skeleton, q, name: str, kind: str):
    """World positions (N, 3) of the site or joint ``name`` at the poses ``q`` (N, D)
    of a lowered skeleton, by its forward kinematics."""
    fk = skeleton.forward(q)
    joint, offset = skeleton.point(name, kind)
    return fk.positions[:, joint] + fk.rotations[:, joint] @ offset
