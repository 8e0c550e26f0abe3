"""The :class:`Model` that :func:`vhdsl.load` returns: a checked program whose
skeletons and motions are lowered to the IR on first use (and cached)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from vhdsl.ir.motion import MotionIR, lower_motion
from vhdsl.ir.skeleton import SkeletonIR, lower_skeleton

if TYPE_CHECKING:  # the semantic model is read, never imported at run time: importing
    # vhdsl.semantic would load the parser, which the IR must not depend on
    from vhdsl.semantic import model as sem


class Model:
    """Lowered view of a :class:`~vhdsl.semantic.model.Program`.

    ``skeleton_names`` / ``motion_names`` list what the file declares first, then what
    it uses from other modules, in source order; ``diagnostics`` holds the warnings
    the compile produced (a Model only exists when there were no errors);
    ``program`` is the checked semantic model it was built from.
    """

    def __init__(self, program: sem.Program, diagnostics=(), sources=None):
        self.program = program
        self.path = program.path
        self.diagnostics = list(diagnostics)
        self.sources = dict(sources or {})
        self.skeleton_names = _ordered(program.local_skeletons, program.skeletons)
        self.motion_names = _ordered(program.local_motions, program.motions)
        self._skeletons: dict[str, SkeletonIR] = {}
        self._motions: dict[str, MotionIR] = {}
        self._solved: dict[int, tuple[MotionIR, list]] = {}

    def skeleton(self, name: str | None = None) -> SkeletonIR:
        """The skeleton called ``name``; with None, the only or the first one."""
        if name is None:
            if not self.skeleton_names:
                raise KeyError(f"{self.path} declares and uses no skeleton")
            name = self.skeleton_names[0]
        if name not in self.program.skeletons:
            raise KeyError(f"no skeleton `{name}`; skeletons: {', '.join(self.skeleton_names) or 'none'}")
        if name not in self._skeletons:
            self._skeletons[name] = lower_skeleton(self.program.skeletons[name])
        return self._skeletons[name]

    def motion(self, name: str) -> MotionIR:
        """The motion called ``name``, bound to its lowered skeleton."""
        if name not in self.program.motions:
            raise KeyError(f"no motion `{name}`; motions: {', '.join(self.motion_names) or 'none'}")
        if name not in self._motions:
            self._motions[name] = self._lower(self.program.motions[name])
        return self._motions[name]

    def _lower(self, motion: sem.Motion) -> MotionIR:
        """Lower one motion; a derived or constrained one is solved here (once: the
        result and its diagnostics are kept, see :meth:`solve`)."""
        key = id(motion)
        if key in self._solved:
            return self._solved[key][0]
        skeleton = self.skeleton(motion.skeleton.name)
        if motion.source is None and not motion.constraints:
            return lower_motion(motion, skeleton)
        base = self._lower(motion.source) if motion.source is not None else lower_motion(motion, skeleton)
        if not motion.constraints:
            lowered, found = _renamed(base, motion), []
        else:
            from vhdsl.ir.displacement import solve

            lowered, found = solve(base, motion.constraints, motion.name, motion.span, motion.solve_rate)
        self._solved[key] = (lowered, found)
        return lowered

    def solve(self) -> list:
        """Lower every derived or constrained motion now and return the diagnostics
        their solving produced (VH435, VH436): a command checks these before it uses
        the model, so that a constraint that cannot be met is an error, not a silent
        partial result."""
        found: list = []
        for motion in self.program.motions.values():
            if motion.source is not None or motion.constraints:
                self._lower(motion)
                found.extend(self._solved[id(motion)][1])
        return found

    def __repr__(self) -> str:
        return f"<vhdsl.Model {self.path!r}: skeletons {self.skeleton_names}, motions {self.motion_names}>"


def _renamed(base: MotionIR, motion: sem.Motion) -> MotionIR:
    """A derived motion without constraints: its source under its own name."""
    import dataclasses

    return dataclasses.replace(base, name=motion.name, span=motion.span)


def _ordered(local: list[str], everything: dict) -> list[str]:
    return list(local) + [n for n in everything if n not in local]


def solved_model(program: sem.Program, diagnostics=(), sources=None) -> Model:
    """The program's Model, kept on the program so that solving its constrained
    motions (in :meth:`Model.solve`, which a check runs) is done once for every command
    that goes on to use them."""
    model = program.__dict__.get("_solved_model")
    if model is None:
        model = Model(program, diagnostics, sources)
        program.__dict__["_solved_model"] = model
    else:
        model.diagnostics = list(diagnostics) or model.diagnostics
        model.sources = dict(sources or {}) or model.sources
    return model


def solve_diagnostics(program: sem.Program, diagnostics) -> list:
    """``diagnostics`` plus what solving the program's constraints reports (nothing is
    solved when ``diagnostics`` already hold an error)."""
    from vhdsl.diagnostics import Severity

    diagnostics = list(diagnostics)
    if program is None or any(d.severity is Severity.ERROR for d in diagnostics):
        return diagnostics
    return diagnostics + solved_model(program).solve()


def lower_program(program: sem.Program, diagnostics=(), sources=None) -> Model:
    return Model(program, diagnostics, sources)
