"""The structure at a fixed pose, from a case's raw data: the constant-pose cases of the
cross-check and the joint points, link ends and platform inertia at that pose, computed here
without elastokin's kinematics (the independent side of the comparison)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

#: Poses of the reference circle used by the cross-check: name -> angle ω t (rad) on the
#: circle x = c_x + r cos(ω t), y = c_y + r sin(ω t) (paper (17); "home" is t = 0).
CIRCLE_POSES = {"home": 0.0, "quarter": np.pi / 2, "half": np.pi, "three_quarter": 1.5 * np.pi}


def reference_config() -> Path:
    """The repository's reference case, ``config/reference.yaml``: in the working directory, or
    in the source checkout this package is installed from (an editable install)."""
    for root in (Path.cwd(), Path(__file__).resolve().parents[3]):
        path = root / "config" / "reference.yaml"
        if path.is_file():
            return path
    raise FileNotFoundError("config/reference.yaml: expected the reference case in the working "
                            "directory or the source checkout; pass config= explicitly")


def case_with_pose(position, orientation, radius: float, element: str,
                   elements_per_link: int, config=None):
    """The reference case frozen at the pose (position m, orientation (α, β, γ) rad), with the
    given link radius (m), element kind and mesh (a ``trajectory.kind = constant`` case)."""
    import elastokin

    config = reference_config() if config is None else config
    vec = lambda v: "[" + ",".join(repr(float(x)) for x in v) + "]"
    return elastokin.load_case(config, [
        "trajectory.kind=constant",
        f"trajectory.constant.position={vec(position)}",
        f"trajectory.constant.orientation={vec(orientation)}",
        f"discretization.element={element}",
        f"discretization.elements_per_link={int(elements_per_link)}",
        f"section.radius={float(radius)!r}",
    ])


def case_at_pose(angle: float, radius: float, element: str, elements_per_link: int,
                 config=None):
    """:func:`case_with_pose` at the pose ``angle`` = ω t (rad) of the configuration's circle."""
    import elastokin

    config = reference_config() if config is None else config
    circle = elastokin.load_case(config).trajectory.parameters
    c, rho = np.asarray(circle["center"], float), float(circle["radius"])
    position = c + rho * np.array([np.cos(angle), np.sin(angle), 0.0])
    return case_with_pose(position, circle["orientation"], radius, element, elements_per_link,
                          config)


def rotation_xyz(orientation) -> np.ndarray:
    """R = Rz(γ) Ry(β) Rx(α) for orientation (α, β, γ), rad (docs/model.md §1, fixed-axis X-Y-Z)."""
    a, b, g = (float(x) for x in orientation)
    ca, sa, cb, sb, cg, sg = np.cos(a), np.sin(a), np.cos(b), np.sin(b), np.cos(g), np.sin(g)
    Rx = np.array([[1, 0, 0], [0, ca, -sa], [0, sa, ca]])
    Ry = np.array([[cb, 0, sb], [0, 1, 0], [-sb, 0, cb]])
    Rz = np.array([[cg, -sg, 0], [sg, cg, 0], [0, 0, 1]])
    return Rz @ Ry @ Rx


@dataclass(frozen=True)
class PoseStructure:
    """The instantaneous structure at one pose, from the case's raw data (SI units).

    Attributes
    ----------
    position : (3,) p, the platform's reference point B.
    rotation : (3, 3) R.
    exits, joints : (n_l, 3) cylinder exits C_m and spherical joints S_m.
    E, G, rho, radius : link material and section.
    platform_mass : float, kg.
    platform_inertia : (3, 3) R I_B Rᵀ about B, fixed frame, kg m².
    gravity : (3,) m/s².
    """

    position: np.ndarray
    rotation: np.ndarray
    exits: np.ndarray
    joints: np.ndarray
    E: float
    G: float
    rho: float
    radius: float
    platform_mass: float
    platform_inertia: np.ndarray
    gravity: np.ndarray

    @property
    def area(self) -> float:
        return np.pi * self.radius**2

    @property
    def second_moment(self) -> float:
        return np.pi * self.radius**4 / 4.0

    @property
    def polar_moment(self) -> float:
        return np.pi * self.radius**4 / 2.0

    @property
    def n_links(self) -> int:
        return self.exits.shape[0]


def pose_structure(case) -> PoseStructure:
    """The structure of a ``trajectory.kind = constant`` case, from its raw data only."""
    if case.trajectory.kind != "constant":
        raise ValueError(f"pose_structure: expected a constant-pose case, got "
                         f"trajectory.kind = {case.trajectory.kind!r}")
    mech = case.mechanism
    p = np.asarray(case.trajectory.parameters["position"], float)
    R = rotation_xyz(case.trajectory.parameters["orientation"])
    A = np.array([limb.base_point for limb in mech.limbs], float)
    b = np.array([limb.platform_point for limb in mech.limbs], float)
    S = p + b @ R.T
    d = S - A
    e = d / np.linalg.norm(d, axis=1, keepdims=True)
    C = A + mech.cylinder_length * e
    mat = mech.link_material
    return PoseStructure(
        position=p, rotation=R, exits=C, joints=S, E=mat.youngs_modulus, G=mat.shear_modulus,
        rho=mat.density, radius=mech.section.radius, platform_mass=mech.platform.mass,
        platform_inertia=R @ np.asarray(mech.platform.inertia, float) @ R.T,
        gravity=np.asarray(mech.gravity, float))
