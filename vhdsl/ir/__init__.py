"""The FK IR: skeletons and motions lowered to numpy, in SI units and radians.

Every backend and every check reads this, never the AST. Modules, in data-flow order:

* :mod:`.skeleton` — :class:`SkeletonIR` and :func:`lower_skeleton`;
* :mod:`.mass` — segment mass, COM and inertia from the anthropometric data;
* :mod:`.rotations` — vectorised axis-angle / matrix / quaternion helpers, slerp, and
  the decomposition of an orientation back into a joint's DOF angles;
* :mod:`.kinematics` — forward kinematics and velocities over many frames
  (:class:`ForwardResult`);
* :mod:`.sampling` — step / linear / interpolating cubic spline tracks;
* :mod:`.motion` — :class:`MotionIR` and :func:`lower_motion`;
* :mod:`.model` — the :class:`Model` returned by :func:`vhdsl.load`.

The IR written as MuJoCo MJCF is a back end (:mod:`vhdsl.backends.mjcf`).

The semantics are in docs/ir.md; the API in docs/api.md.
"""

from vhdsl.ir.kinematics import ForwardResult
from vhdsl.ir.model import Model, lower_program
from vhdsl.ir.motion import MotionIR, MotionSample, lower_motion
from vhdsl.ir.skeleton import DofIR, JointIR, SegmentIR, SiteIR, SkeletonIR, lower_skeleton

__all__ = [
    "DofIR",
    "ForwardResult",
    "JointIR",
    "Model",
    "MotionIR",
    "MotionSample",
    "SegmentIR",
    "SiteIR",
    "SkeletonIR",
    "lower_motion",
    "lower_program",
    "lower_skeleton",
]
