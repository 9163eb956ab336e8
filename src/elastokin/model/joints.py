"""The stiffness of the robot's joints where a link meets the cylinder and the platform
(case key ``model.joint_stiffness``); the springs' matrices are :mod:`elastokin.fe.joints`."""

from __future__ import annotations

import math
from dataclasses import dataclass

__all__ = ["RIGID_JOINTS", "JointStiffness"]


@dataclass(frozen=True)
class JointStiffness:
    """Spring stiffnesses of the compliant joints; None is a rigid joint (the paper's model).

    Attributes
    ----------
    clamp_translation : float, (float, float) or None
        k_ct, N/m: the link's displacement at the cylinder exit against the cylinder's rod;
        one stiffness in every direction, or (axial, lateral): along the link (the actuator's
        own stiffness, in series) and across it (the rod guide).
    clamp_rotation : float or None
        k_cr, N·m/rad: the link's rotation (twist and both bending angles) there.
    spherical_translation : float or None
        k_st, N/m: the link's tip displacement against the platform point S_m.
    """

    clamp_translation: float | tuple[float, float] | None = None
    clamp_rotation: float | None = None
    spherical_translation: float | None = None

    def __post_init__(self):
        for name in ("clamp_translation", "clamp_rotation", "spherical_translation"):
            k = getattr(self, name)
            values = k if isinstance(k, tuple) else (k,)
            if k is not None and not all(math.isfinite(v) and v > 0 for v in values):
                raise ValueError(f"{name}: expected a finite stiffness > 0 or None (rigid), "
                                 f"got {k!r}")

    @property
    def clamp_axial_lateral(self) -> tuple[float, float] | None:
        """(axial, lateral) stiffness of the clamp's translational spring, N/m, or None."""
        k = self.clamp_translation
        return k if isinstance(k, tuple) or k is None else (k, k)

    @property
    def rigid(self) -> bool:
        """True when every joint is rigid: the paper's model."""
        return (self.clamp_translation, self.clamp_rotation,
                self.spherical_translation) == (None, None, None)

    @property
    def n_joint_dofs(self) -> int:
        """Entries the link vector gains (the joint node of a compliant spherical joint)."""
        return 0 if self.spherical_translation is None else 3


#: Every joint rigid: the paper's model.
RIGID_JOINTS = JointStiffness()
