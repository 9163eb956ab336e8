"""OpenSeesPy cross-checks of the model options beyond the paper.

Geometric stiffness: a single column, clamped at x = 0 and pinned at x = L (the boundary
conditions of an exposed link between the cylinder exit and the spherical joint), under an
axial end load P. OpenSees applies P in a static analysis with the ``PDelta`` coordinate
transformation, holds it (``loadConst``) and solves ``eigen`` on the tangent stiffness of that
prestressed state: a linear-prestress (buckling-type) analysis, independent of elastokin's
element, quadrature and assembly. OpenSees' ``PDelta`` adds the chord-rotation (P-Δ) geometric
stiffness P/L on the transverse displacements of each element, not the consistent P-δ matrix
of :mod:`elastokin.fe.geometric`, so the two agree in the limit of fine OpenSees meshes; the
difference decreases as 1/n² (measured by :func:`column_frequencies` at two meshes).

Shear-deformable links: the robot of
:class:`~elastokin.validation.opensees_model.OpenSeesRobot` with every ``elasticBeamColumn``
replaced by OpenSees' ``ElasticTimoshenkoBeam`` (shear areas A_vy = A_vz = κA, ``-cMass``: its
consistent mass with the shear terms and the rotary inertia ρI of bending and ρJ of torsion),
:func:`timoshenko_robot_frequencies`.
"""

from __future__ import annotations

import numpy as np

from .opensees_model import import_opensees
from .opensees_static import static_step

__all__ = ["column_frequencies", "prestressed_robot_frequencies",
           "timoshenko_robot_frequencies"]


def column_frequencies(E: float, G: float, rho: float, radius: float, length: float,
                       axial_force: float, n_elements: int, n_modes: int = 2,
                       transformation: str = "PDelta", ops=None) -> np.ndarray:
    """Lowest natural frequencies, Hz, of a clamped-pinned solid circular column under an
    axial end load, by OpenSees.

    Parameters
    ----------
    E, G : float
        Young's and shear moduli, Pa.
    rho : float
        Density, kg/m^3.
    radius : float
        Radius of the solid circular section, m.
    length : float
        Column length, m.
    axial_force : float
        The end load P, N, tension positive (applied along +x at the pinned end).
    n_elements : int
        ``elasticBeamColumn`` elements along the column.
    n_modes : int
        Number of frequencies (the two lowest are the first bending mode in y and z).
    transformation : {"PDelta", "Linear"}
        ``Linear``: no geometric stiffness.

    Returns
    -------
    ndarray, shape (n_modes,)
    """
    ops = import_opensees() if ops is None else ops
    A, I = np.pi * radius**2, np.pi * radius**4 / 4.0
    ops.wipe()
    ops.model("basic", "-ndm", 3, "-ndf", 6)
    for j in range(n_elements + 1):
        ops.node(j + 1, length * j / n_elements, 0.0, 0.0)
    ops.fix(1, 1, 1, 1, 1, 1, 1)                      # clamped
    ops.fix(n_elements + 1, 0, 1, 1, 0, 0, 0)          # pinned: no transverse displacement
    ops.geomTransf(transformation, 1, 0.0, 0.0, 1.0)
    for j in range(n_elements):
        ops.element("elasticBeamColumn", j + 1, j + 1, j + 2, A, E, G, 2 * I, I, I, 1,
                    "-mass", rho * A, "-cMass")
    ops.timeSeries("Linear", 1)
    ops.pattern("Plain", 1, 1)
    ops.load(n_elements + 1, axial_force, 0.0, 0.0, 0.0, 0.0, 0.0)
    ops.constraints("Plain")
    ops.numberer("RCM")
    static_step(ops, "the column", algorithm="Newton", tolerance=1e-14, iterations=20)
    ops.loadConst("-time", 0.0)
    ops.wipeAnalysis()
    ops.constraints("Plain")
    ops.numberer("RCM")
    ops.system("FullGeneral")
    eigenvalues = np.array(ops.eigen("-fullGenLapack", n_modes))
    ops.wipe()
    return np.sqrt(eigenvalues) / (2 * np.pi)


class _Transformation:
    """``ops`` with every ``geomTransf`` made of the given kind (for :class:`OpenSeesRobot`)."""

    def __init__(self, ops, kind: str):
        self._ops, self._kind = ops, kind

    def geomTransf(self, _kind, *args):
        return self._ops.geomTransf(self._kind, *args)

    def __getattr__(self, name):
        return getattr(self._ops, name)


def prestressed_robot_frequencies(structure, n_elements: int, n_modes: int) -> np.ndarray:
    """Lowest natural frequencies, Hz, of the robot at a fixed pose prestressed by gravity.

    The OpenSees model of :class:`~elastokin.validation.opensees_model.OpenSeesRobot` with
    ``PDelta`` transformations: the gravity loads in one linear static step (their element
    axial forces are those of the elastic static state, as in
    :func:`elastokin.solve.prestress.static_axial_forces`), held, then the tangent stiffness
    of that state and the mass, reduced by the constraints and solved like
    :meth:`~elastokin.validation.opensees_model.OpenSeesRobot.frequencies`.
    """
    import scipy.linalg

    from .opensees_model import OpenSeesRobot

    robot = OpenSeesRobot(structure, n_elements)
    robot.ops = _Transformation(robot.ops, "PDelta")
    ops = robot.ops
    robot.static_gravity()       # the prestress: the linear static state under gravity
    ops.loadConst("-time", 0.0)
    ops.wipeAnalysis()
    ops.constraints("Lagrange")
    ops.numberer("RCM")
    Kr, Mr = robot.system_matrices(rebuild=False).reduced()
    n = Kr.shape[0]
    mu = scipy.linalg.eigh(Mr, Kr, eigvals_only=True, subset_by_index=[n - n_modes, n - 1])
    return np.sort(1.0 / np.sqrt(mu)) / (2 * np.pi)


class _Timoshenko:
    """``ops`` with every ``elasticBeamColumn`` (A, E, G, J, Iy, Iz, transformation, options)
    made an ``ElasticTimoshenkoBeam`` (E, G, A, J, Iy, Iz, κA, κA, transformation, options)."""

    def __init__(self, ops, kappa: float):
        self._ops, self._kappa = ops, kappa

    def element(self, kind, tag, i, j, *args):
        if kind != "elasticBeamColumn":
            return self._ops.element(kind, tag, i, j, *args)
        A, E, G, J, Iy, Iz, transformation, *options = args
        shear_area = self._kappa * A
        return self._ops.element("ElasticTimoshenkoBeam", tag, i, j, E, G, A, J, Iy, Iz,
                                 shear_area, shear_area, transformation, *options)

    def __getattr__(self, name):
        return getattr(self._ops, name)


def timoshenko_robot_frequencies(structure, n_elements: int, n_modes: int,
                                 kappa: float) -> np.ndarray:
    """Lowest natural frequencies, Hz, of the robot at a fixed pose with Timoshenko links.

    Parameters
    ----------
    structure : elastokin.validation.opensees_model.PoseStructure
        The instantaneous structure at the pose.
    n_elements : int
        ``ElasticTimoshenkoBeam`` elements per link.
    n_modes : int
    kappa : float
        Shear coefficient κ (dimensionless): shear areas κA.

    Returns
    -------
    ndarray, shape (n_modes,)
    """
    from .opensees_model import OpenSeesRobot

    robot = OpenSeesRobot(structure, n_elements)
    robot.ops = _Timoshenko(robot.ops, kappa)
    return robot.frequencies(n_modes)
