"""The skeleton IR: a checked :class:`~vhdsl.semantic.model.Skeleton` lowered to
flat numpy arrays, the form every backend and every kinematic computation reads.

Semantics (the seed's Eq. 1). With T(o) a translation and Rot(a, q) / Trans(a·q) the
DOF transforms,

    world(j) = world(parent(j)) · [rest_rotations[j] | offsets[j]] · Π_k X_k(q_k)

where the product runs over joint j's DOFs in written order, each acting in the frame
left by the ones before it: X_k = Rot(dof_axis[k], q_k) for a rotation, Trans(dof_axis[k]
· q_k) for a translation. A joint placed with Denavit–Hartenberg parameters has
already been turned into the same (rest rotation, offset) pair by the semantic stage.
q = 0 for every DOF is the rest pose.

The names below are public API (code outside the project relies on them); arrays are
read-only so that the precomputed kinematics plan can trust them.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from vhdsl.ir.mass import MassProperties, centre_of_mass, segment_mass_properties
from vhdsl.source import Span

if TYPE_CHECKING:  # the semantic model is read, never imported at run time: importing
    # vhdsl.semantic would load the parser, which the IR must not depend on
    from numpy.typing import ArrayLike

    from vhdsl.ir.kinematics import ForwardResult, KinematicPlan
    from vhdsl.semantic import model as sem


def _frozen(array) -> np.ndarray:
    out = np.array(array, dtype=float)
    out.setflags(write=False)
    return out


@dataclass(frozen=True)
class DofIR:
    """One DOF: ``name`` "joint.dof"; ``joint`` index into the skeleton's joints;
    ``kind`` "rotation" | "translation"; ``axis`` (3,) unit, joint frame; ``limits``
    (lo, hi) rad or m, ±inf where none; ``span`` where it was declared."""

    name: str
    joint: int
    kind: str
    axis: np.ndarray
    limits: tuple[float, float]
    span: Span
    limits_span: Span | None = None


@dataclass(frozen=True)
class JointIR:
    """One joint: ``index`` in parents-first order; ``parent`` index or −1;
    ``offset`` (3,) m in the parent's frame; ``rest_rotation`` (3, 3); ``dofs`` indices
    into the skeleton's DOFs, in the order they apply; ``placement`` "root" | "vector" |
    "end" | "dh"; ``mirror_of`` the joint this one mirrors, if any; ``original`` the
    name it had in an imported file, when that was not a vhdsl name."""

    name: str
    index: int
    parent: int
    offset: np.ndarray
    rest_rotation: np.ndarray
    dofs: tuple[int, ...]
    placement: str
    span: Span
    mirror_of: str | None = None
    original: str | None = None


@dataclass(frozen=True)
class SegmentIR:
    """A rigid body moved by joint ``joint`` (index; ``joint_name`` its name).

    ``length`` m; ``direction`` (3,) unit, proximal -> distal in the joint's frame;
    ``end`` (3,) the distal end; ``mass`` kg (0 when not declared); ``com`` (3,) the
    centre of mass in the joint's frame (m); ``com_fraction`` of the length;
    ``inertia`` (3, 3) kg·m² about the COM in the joint's frame (what X3D's
    HAnimSegment.momentsOfInertia holds); ``mass_properties`` the details, including
    which defaults were ``assumed`` (see :mod:`vhdsl.ir.mass`)."""

    name: str
    joint: int
    joint_name: str
    length: float
    direction: np.ndarray
    mass: float
    com: np.ndarray
    com_fraction: float
    inertia: np.ndarray
    mass_properties: MassProperties
    span: Span
    spans: dict = field(default_factory=dict)
    original: str | None = None

    @property
    def end(self) -> np.ndarray:
        return self.length * self.direction


@dataclass(frozen=True)
class SiteIR:
    """A named point: ``offset`` (3,) m in the frame of joint ``joint`` (index), on
    segment ``segment``; ``original`` its name in an imported file, if not ``name``."""

    name: str
    segment: str
    joint: int
    offset: np.ndarray
    span: Span
    original: str | None = None


@dataclass(frozen=True, eq=False)
class SkeletonIR:
    """A skeleton ready for kinematics. J joints, D DOFs, S segments, P sites.

    Public arrays (read-only):

    * ``joint_names`` list[J]; ``parents`` (J,) int, −1 for the root, parents first
      (``parents[j] < j``); ``offsets`` (J, 3) m; ``rest_rotations`` (J, 3, 3);
    * ``dof_names`` list[D] "joint.dof"; ``dof_joint`` (D,) int; ``dof_axis`` (D, 3)
      unit, joint frame; ``dof_kind`` list[D] "rotation" | "translation";
      ``dof_limits`` (D, 2), ±inf where none; a joint's DOFs are contiguous and in
      written order;
    * ``segments`` / ``segment_names`` / ``segment_joint`` (S,) / ``segment_lengths``
      (S,) / ``segment_masses`` (S,) kg / ``segment_coms`` (S, 3) m joint frame /
      ``segment_inertias`` (S, 3, 3) kg·m² about the COM, joint frame;
    * ``sites`` / ``site_names`` / ``site_joint`` (P,) / ``site_offsets`` (P, 3).

    ``joints``, ``dofs``, ``segments``, ``sites`` hold the same data per element with
    each element's source ``span``; ``params`` the parameter values used (SI).
    """

    name: str
    joints: tuple[JointIR, ...]
    dofs: tuple[DofIR, ...]
    segments: tuple[SegmentIR, ...]
    sites: tuple[SiteIR, ...]
    params: dict[str, float]
    span: Span
    table: str | None = None
    profile: str | None = None

    # ------------------------------------------------------------------ arrays
    @cached_property
    def joint_names(self) -> list[str]:
        return [j.name for j in self.joints]

    @cached_property
    def parents(self) -> np.ndarray:
        out = np.array([j.parent for j in self.joints], dtype=np.int64)
        out.setflags(write=False)
        return out

    @cached_property
    def offsets(self) -> np.ndarray:
        return _frozen([j.offset for j in self.joints]).reshape(-1, 3)

    @cached_property
    def rest_rotations(self) -> np.ndarray:
        return _frozen([j.rest_rotation for j in self.joints]).reshape(-1, 3, 3)

    @cached_property
    def dof_names(self) -> list[str]:
        return [d.name for d in self.dofs]

    @cached_property
    def dof_joint(self) -> np.ndarray:
        out = np.array([d.joint for d in self.dofs], dtype=np.int64)
        out.setflags(write=False)
        return out

    @cached_property
    def dof_axis(self) -> np.ndarray:
        return _frozen([d.axis for d in self.dofs]).reshape(-1, 3)

    @cached_property
    def dof_kind(self) -> list[str]:
        return [d.kind for d in self.dofs]

    @cached_property
    def dof_limits(self) -> np.ndarray:
        return _frozen([d.limits for d in self.dofs]).reshape(-1, 2)

    @cached_property
    def segment_names(self) -> list[str]:
        return [s.name for s in self.segments]

    @cached_property
    def segment_joint(self) -> np.ndarray:
        out = np.array([s.joint for s in self.segments], dtype=np.int64)
        out.setflags(write=False)
        return out

    @cached_property
    def segment_lengths(self) -> np.ndarray:
        return _frozen([s.length for s in self.segments])

    @cached_property
    def segment_masses(self) -> np.ndarray:
        return _frozen([s.mass for s in self.segments])

    @cached_property
    def segment_coms(self) -> np.ndarray:
        return _frozen([s.com for s in self.segments]).reshape(-1, 3)

    @cached_property
    def segment_inertias(self) -> np.ndarray:
        return _frozen([s.inertia for s in self.segments]).reshape(-1, 3, 3)

    @cached_property
    def site_names(self) -> list[str]:
        return [s.name for s in self.sites]

    @cached_property
    def site_joint(self) -> np.ndarray:
        out = np.array([s.joint for s in self.sites], dtype=np.int64)
        out.setflags(write=False)
        return out

    @cached_property
    def site_offsets(self) -> np.ndarray:
        return _frozen([s.offset for s in self.sites]).reshape(-1, 3)

    @property
    def total_mass(self) -> float:
        return float(self.segment_masses.sum())

    # ------------------------------------------------------------------ lookups
    def joint_index(self, name: str) -> int:
        return self._joint_index[name]

    def dof_index(self, name: str) -> int:
        return self._dof_index[name]

    def point(self, name: str, kind: str) -> tuple[int, np.ndarray]:
        """(joint index, offset (3,) in that joint's frame) of a point named by a
        constraint: a site (``kind == "site"``) or a joint's origin."""
        if kind == "site":
            i = self.site_names.index(name)
            return int(self.site_joint[i]), np.array(self.site_offsets[i], dtype=float)
        return self.joint_index(name), np.zeros(3)

    @cached_property
    def _joint_index(self) -> dict[str, int]:
        return {n: i for i, n in enumerate(self.joint_names)}

    @cached_property
    def _dof_index(self) -> dict[str, int]:
        return {n: i for i, n in enumerate(self.dof_names)}

    # ------------------------------------------------------------------ kinematics
    @cached_property
    def _plan(self) -> KinematicPlan:
        from vhdsl.ir.kinematics import KinematicPlan

        return KinematicPlan(self)

    def forward(
        self,
        q: ArrayLike | None = None,
        qdot: ArrayLike | None = None,
        *,
        chunk: int | None = None,
        rotations: bool = True,
        layout: str = "frames-last",
    ) -> ForwardResult:
        """Forward kinematics for poses ``q`` (N, D) (or (D,) for one pose; None is
        the rest pose). With ``qdot`` (same shape) the velocities are computed in the
        same pass. ``rotations=False`` stores positions (and velocities) only — 9 fewer
        numbers per joint and frame — and computes rotations in a second pass if they
        are asked for. ``layout="frames-last"`` (the fastest) returns (N, …) views onto
        frames-last storage; ``layout="C"`` returns C-contiguous (N, J, 3) and
        (N, J, 3, 3) arrays, equal element for element. Returns a
        :class:`~vhdsl.ir.kinematics.ForwardResult`."""
        return self._plan.forward(q, qdot, chunk=chunk, rotations=rotations, layout=layout)

    def rest_pose(self) -> ForwardResult:
        """Forward kinematics of q = 0 (one frame). Computed once per skeleton (which is
        immutable) and shared, so its arrays are read-only: the back ends ask for it
        several times (height, framing, rest frames), each an FK pass over every joint."""
        return self._rest_pose

    @cached_property
    def _rest_pose(self) -> ForwardResult:
        from vhdsl.ir.rest import rest_pose

        # Without the plan when it can (vhdsl.ir.rest: the same doubles): a compile of a
        # skeleton with no motion then never builds one.
        rest = rest_pose(self) or self.forward(np.zeros(len(self.dofs)))
        rest._positions.setflags(write=False)
        rest._rotations.setflags(write=False)
        return rest

    # ------------------------------------------------------------------ mass
    def rest_com(self) -> np.ndarray:
        """Whole-body centre of mass in the rest pose, world frame (3,), m."""
        return self.rest_pose().com[0]

    @property
    def height(self) -> float:
        """The ``height`` parameter when declared, else the rest pose's vertical
        extent (y up) over joints, segment ends and sites."""
        if "height" in self.params:
            return float(self.params["height"])
        low, high = self.rest_vertical_extent()
        return high - low

    def rest_vertical_extent(self) -> tuple[float, float]:
        """(lowest, highest) y in the rest pose over joints, segment ends and sites."""
        rest = self.rest_pose()
        points = [rest.positions[0]]
        if self.segments:
            points.append(rest.segment_points(np.stack([s.end for s in self.segments]), self.segment_joint)[0])
        if self.sites:
            points.append(rest.site_positions[0])
        y = np.concatenate(points)[:, 1]
        return float(y.min()), float(y.max())

    def rest_com_height_fraction(self) -> float:
        """Rest-pose COM height above the lowest point, as a fraction of
        :attr:`height` (the seed says 5/9 ≈ 0.556). NaN when nothing has mass."""
        low, _ = self.rest_vertical_extent()
        return float((self.rest_com()[1] - low) / self.height)


def lower_skeleton(skeleton: sem.Skeleton) -> SkeletonIR:
    """Lower a checked skeleton. The semantic stage already normalised units, placement
    (vector, ``at end``, DH) and mirroring; this flattens it and adds mass properties."""
    index = {j.name: i for i, j in enumerate(skeleton.joints)}
    joints: list[JointIR] = []
    dofs: list[DofIR] = []
    segments: list[SegmentIR] = []
    sites: list[SiteIR] = []
    for i, joint in enumerate(skeleton.joints):
        parent = -1 if joint.parent is None else index[joint.parent]
        if parent >= i:
            raise ValueError(f"joint `{joint.name}` is listed before its parent `{joint.parent}`")
        first = len(dofs)
        for dof in joint.dofs:
            dofs.append(
                DofIR(
                    f"{joint.name}.{dof.name}",
                    i,
                    dof.kind,
                    _frozen(dof.axis),
                    (float(dof.limits[0]), float(dof.limits[1])),
                    dof.span,
                    dof.limits_span,
                )
            )
        joints.append(
            JointIR(
                joint.name,
                i,
                parent,
                _frozen(joint.offset),
                _frozen(joint.rest_rotation),
                tuple(range(first, len(dofs))),
                joint.placement,
                joint.span,
                joint.mirror_of,
                joint.original,
            )
        )
        for segment in joint.segments:
            props = segment_mass_properties(
                segment.length, segment.direction, segment.mass, segment.com, segment.gyration, segment.gyration_about
            )
            segments.append(
                SegmentIR(
                    segment.name,
                    i,
                    joint.name,
                    float(segment.length),
                    _frozen(segment.direction),
                    props.mass,
                    _frozen(props.com),
                    props.com_fraction,
                    _frozen(props.inertia),
                    props,
                    segment.span,
                    dict(segment.spans),
                    segment.original,
                )
            )
            for site in segment.sites:
                sites.append(SiteIR(site.name, segment.name, i, _frozen(site.offset), site.span, site.original))
    return SkeletonIR(
        skeleton.name,
        tuple(joints),
        tuple(dofs),
        tuple(segments),
        tuple(sites),
        dict(skeleton.params),
        skeleton.span,
        skeleton.table,
        skeleton.profile,
    )


__all__ = ["DofIR", "JointIR", "SegmentIR", "SiteIR", "SkeletonIR", "centre_of_mass", "lower_skeleton"]
