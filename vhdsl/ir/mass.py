"""Mass properties of segments and of the whole body.

A segment is modelled as a rigid body, axially symmetric about its direction
(proximal -> distal): its centre of mass lies on the axis at ``com × length`` from the
joint, and its inertia tensor about that COM has one transverse moment I_t (about any
axis perpendicular to the segment) and one axial moment I_a.

* **Transverse moment** from the radius of gyration ρ·l. The seed's Table 1 gives ρ
  about the *proximal* end (they are Winter's proximal radii), so the parallel-axis
  theorem moves it to the COM: I_t = m((ρ l)² − (C l)²). About the distal end the
  arm is (1 − C) l; about the COM, I_t = m(ρ l)² directly.
* **Axial moment**: the tables give none. I_a = AXIAL_RATIO · I_t, with
  AXIAL_RATIO = 0.2, the middle of the longitudinal/transverse moment ratios of the
  limb segments in de Leva (1996) (0.17 shank … 0.34 trunk); it matters only for twist
  about the bone, which FK never needs.
* **Missing data**: a segment without ``mass`` weighs 0 kg; without ``com`` its COM is
  at the middle (0.5); without ``gyration`` it is a uniform slender rod,
  ρ_com = 1/√12. Each default is listed in :attr:`MassProperties.assumed`.
* **Inconsistent data**: a proximal ρ smaller than C (the seed's Table 1 hand:
  ρ = 0.587, C = 0.6306) would give a negative transverse moment, and clamping it to 0
  a body no simulator or X3D checker accepts. The uniform slender rod's ρ_com = 1/√12
  is used instead and reported in ``assumed`` as "gyration<com" (lint VH205 flags the
  declaration), so every principal moment of a segment with mass is positive.

Everything is SI: kg, m, kg·m².
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

AXIAL_RATIO = 0.2
ROD_GYRATION = 1.0 / math.sqrt(12.0)


@dataclass(frozen=True)
class MassProperties:
    """``mass`` kg; ``com_fraction`` of the length from the joint; ``com`` (3,) in the
    joint's frame (m); ``transverse`` / ``axial`` moments about the COM (kg·m²);
    ``inertia`` (3, 3) the tensor about the COM in the joint's frame (symmetric,
    positive semi-definite); ``assumed`` the names of defaults used (see module doc)."""

    mass: float
    com_fraction: float
    com: np.ndarray
    transverse: float
    axial: float
    inertia: np.ndarray
    assumed: tuple[str, ...]


def segment_mass_properties(length: float, direction, mass: float | None, com: float | None, gyration: float | None, about: str = "com") -> MassProperties:
    """Mass properties of one segment from its declared anthropometric data."""
    assumed: list[str] = []
    direction = np.asarray(direction, dtype=float)
    if mass is None:
        mass, _ = 0.0, assumed.append("mass")
    if com is None:
        com, _ = 0.5, assumed.append("com")
    if gyration is None:
        squared = ROD_GYRATION**2
        assumed.append("gyration")
    elif about == "proximal":
        squared = gyration**2 - com**2
    elif about == "distal":
        squared = gyration**2 - (1.0 - com) ** 2
    else:
        squared = gyration**2
    if squared <= 0.0:
        squared = ROD_GYRATION**2
        assumed.append("gyration<com")
    transverse = mass * squared * length**2
    axial = AXIAL_RATIO * transverse
    outer = np.outer(direction, direction)
    inertia = transverse * (np.eye(3) - outer) + axial * outer
    return MassProperties(float(mass), float(com), com * length * direction, transverse, axial, inertia, tuple(assumed))


def centre_of_mass(points: np.ndarray, masses: np.ndarray) -> np.ndarray:
    """Mass-weighted mean of ``points`` (…, S, 3) with ``masses`` (S,); (…, 3).
    NaN when every mass is 0 (there is no centre of mass to speak of)."""
    masses = np.asarray(masses, dtype=float)
    total = masses.sum()
    if total <= 0.0:
        return np.full(points.shape[:-2] + (3,), np.nan)
    return np.einsum("...si,s->...i", points, masses) / total
