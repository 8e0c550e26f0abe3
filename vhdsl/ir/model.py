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
        self._by_id: dict[int, MotionIR] = {}
        self._found: dict[int, list] = {}  # what solving each constrained motion reported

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
        """Lower one checked motion, once (cached by identity: operands of compositions
        are shared, and a used module's motion may share a name with a local one). A
        composed motion is lowered by the motion algebra; a constrained one (keyed,
        dense or composed) is then solved, and what the solver reports is kept for
        :meth:`solve`."""
        cached = self._by_id.get(id(motion))
        if cached is not None:
            return cached
        if motion.composition is not None:
            from vhdsl.ir.compose import lower_composition

            cached = lower_composition(motion, self._lower, self.skeleton, lambda moved, constraints, span: self._carried(motion, moved, constraints, span))
        else:
            cached = lower_motion(motion, self.skeleton(motion.skeleton.name))
        if motion.constraints:
            from vhdsl.ir.displacement import solve

            cached, found = solve(cached, motion.constraints, motion.name, motion.span, motion.solve_rate)
            self._found.setdefault(id(motion), []).extend(found)
        self._by_id[id(motion)] = cached
        return cached

    def _carried(self, motion, moved, constraints, span):
        """Solve the constraints a retarget carries over onto its target skeleton; what
        the solver reports is kept with ``motion``'s (see :meth:`solve`)."""
        from vhdsl.ir.displacement import solve

        solved, found = solve(moved, constraints, moved.name, span, None)
        self._found.setdefault(id(motion), []).extend(found)
        return solved

    def solve(self) -> list:
        """Lower every constrained motion now and return the diagnostics their solving
        produced (VH435, VH436): a command checks these before it uses the model, so
        that a constraint that cannot be met is an error, not a silent partial result."""
        found: list = []
        for motion in self.program.motions.values():
            if motion.constraints or _retargets_constraints(motion.composition):
                self._lower(motion)
                found.extend(self._found.get(id(motion), []))
        return found

    def __repr__(self) -> str:
        return f"<vhdsl.Model {self.path!r}: skeletons {self.skeleton_names}, motions {self.motion_names}>"


def needs_solving(program: sem.Program) -> bool:
    """Whether a motion of the program has constraints to solve (its own, or carried
    over by a retarget)."""
    return any(m.constraints or _retargets_constraints(m.composition) for m in program.motions.values())


def _retargets_constraints(node) -> bool:
    """Whether a composition moves a constrained motion onto another skeleton (the
    constraints are then solved again there)."""
    if node is None:
        return False
    if node.operation == "retarget" and node.options.get("constraints"):
        return True
    return any(_retargets_constraints(o) for o in node.operands)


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
