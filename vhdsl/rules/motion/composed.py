"""What the composition rules (VH470–VH472) share: the lowered composed motions of
the linted file, and a walk over their operations."""

from __future__ import annotations

from typing import Iterator


def composed_motions(ctx):
    """(checked motion, its lowered motion) for every composed motion the file declares,
    lowered once per file: a ComposedMotionIR, or a DisplacedMotionIR when constraints
    edit the composition."""
    motions = [m for m in ctx.motions() if m.composition is not None]
    if not motions:
        return []
    from vhdsl.ir.model import solved_model

    model = solved_model(ctx.program)  # constrained ones are solved once, for every rule
    return [(m, model.motion(m.name)) for m in motions]


def operations(motion) -> Iterator:
    """Every composed node of a ComposedMotionIR, outermost first (through constrained
    motions too: a DisplacedMotionIR's composed source is walked)."""
    from vhdsl.ir.compose import ComposedMotionIR
    from vhdsl.ir.displacement import DisplacedMotionIR

    if isinstance(motion, DisplacedMotionIR):
        yield from operations(motion.base)
    elif isinstance(motion, ComposedMotionIR):
        yield motion
        for operand in motion.operands:
            yield from operations(operand)


def key_span(motion, time: float):
    """The span of the written key (or frame table) a motion's pose at ``time`` comes
    from (the last one, for a composed motion)."""
    from vhdsl.ir.compose import ComposedMotionIR, _leaf_spans

    if isinstance(motion, ComposedMotionIR):
        return motion.sources_at([time])[0][-1]
    import numpy as np

    return _leaf_spans(motion, np.array([time]))[0]
