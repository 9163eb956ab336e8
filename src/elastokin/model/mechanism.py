"""The immutable model of a parallel robot: limbs, platform, links.

Algorithms never mutate these objects; results live in their own structures.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .materials import Material, Section


@dataclass(frozen=True, eq=False)
class Limb:
    """One driving limb: a rigid oscillating rod hinged at ``base_point`` and a flexible link.

    Attributes
    ----------
    name : str
    base_joint : {"revolute", "universal"}
    base_point : ndarray (3,)
        A_m, the base joint centre in the fixed frame, m.
    platform_point : ndarray (3,)
        b_m, the spherical joint centre in the platform frame, relative to B, m.
    revolute_axis : ndarray (3,) or None
        Unit axis of a revolute base joint in the fixed frame.
    """

    name: str
    base_joint: str
    base_point: np.ndarray
    platform_point: np.ndarray
    revolute_axis: np.ndarray | None = None


@dataclass(frozen=True, eq=False)
class Platform:
    """A rigid platform. ``mass`` in kg, ``inertia`` (3, 3) about its centre B in its own frame."""

    material: Material
    mass: float
    inertia: np.ndarray


@dataclass(frozen=True, eq=False)
class Mechanism:
    """Limbs, link section and material, platform and gravity of a flexible parallel robot.

    Lengths in m; ``gravity`` in m/s^2 in the fixed frame.
    """

    limbs: tuple[Limb, ...]
    cylinder_length: float
    link_length: float
    min_length: float
    max_length: float
    max_condition_number: float
    wrench_length_scale: float
    plane_tolerance: float
    section: Section
    link_material: Material
    platform: Platform
    gravity: np.ndarray

    @property
    def base_points(self) -> np.ndarray:
        """A_m, shape (n_limbs, 3), m."""
        return np.array([limb.base_point for limb in self.limbs])

    @property
    def platform_points(self) -> np.ndarray:
        """b_m, shape (n_limbs, 3), m."""
        return np.array([limb.platform_point for limb in self.limbs])

    @property
    def limb_names(self) -> tuple[str, ...]:
        return tuple(limb.name for limb in self.limbs)

    @property
    def revolute_limbs(self) -> dict[int, np.ndarray]:
        """Index → unit revolute axis, for the R-P-S limbs."""
        return {k: limb.revolute_axis for k, limb in enumerate(self.limbs)
                if limb.base_joint == "revolute"}

    def __str__(self) -> str:
        rows = [f"{'limb':>4} {'joint':>9} {'A_m (fixed frame), m':>28} {'b_m (platform), m':>28}"]
        for limb in self.limbs:
            a = " ".join(f"{x:8.4f}" for x in limb.base_point)
            b = " ".join(f"{x:8.4f}" for x in limb.platform_point)
            rows.append(f"{limb.name:>4} {limb.base_joint:>9} {a:>28} {b:>28}")
        rows.append(f"links: {self.link_material.name}, r = {self.section.radius * 1e3:g} mm; "
                    f"platform: {self.platform.material.name}, m = {self.platform.mass:g} kg")
        return "\n".join(rows)
