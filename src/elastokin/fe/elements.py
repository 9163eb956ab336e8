"""Beam finite elements: 3D Euler-Bernoulli space-frame elements of two kinds.

Formulation
-----------
A straight, uniform beam of length ``L`` lies along its local axis ``x``; the local ``y`` and
``z`` axes are principal axes of the cross-section. The displacement of the axis is
``(u, v, w)`` (along ``x, y, z``) and ``phi`` is the twist of the section about ``x``. With
``'`` = d/dx, the energies are (Euler-Bernoulli, no shear deformation, mass on the axis, no
rotary inertia of bending)::

    T = 1/2 int_0^L [ rho A (u_t^2 + v_t^2 + w_t^2) + rho Ip phi_t^2 ] dx
    U = 1/2 int_0^L [ E A u'^2 + E Iz v''^2 + E Iy w''^2 + G J phi'^2 ] dx

and the consistent mass and stiffness matrices follow from the interpolation below.

Nodes and DOF
-------------
::

              y (v)
              ^
              |
      node a  o=================================o  node b  ---> x (u)
            (x = 0)                           (x = L)
             /
            z (w)                 xi = x / L in [0, 1]

Element kinds (DOF per node, in this order; the element vector is node ``a`` then node ``b``):

``"hermite5"`` (18 DOF), 9 per node::

    u, v, w, phi, theta_y, theta_z, phi_x, kappa_y, kappa_z
    theta_y = -w',  theta_z = v',  phi_x = phi',  kappa_y = -w'',  kappa_z = v''

``u`` is linear, ``phi`` cubic Hermite and ``v``, ``w`` quintic Hermite, so curvature (the
bending moment) and twist rate are continuous between elements. ``(phi, theta_y, theta_z)`` is
the small-rotation vector of the section and ``(phi_x, kappa_y, kappa_z)`` its derivative along
``x`` (the curvature vector); both transform as vectors under a change of frame.

``"hermite3"`` (12 DOF), the classic space-frame element, 6 per node::

    u, v, w, phi, theta_y, theta_z          (u, phi linear; v, w cubic Hermite)

Scaling to the element length
-----------------------------
The matrices are integrated exactly by Gauss-Legendre quadrature once, on the reference
element ``xi in [0, 1]``, and scaled to each element. Every DOF ``i`` belongs to a field
``f(i)`` (``"axial"``, ``"bending_v"``, ``"bending_w"``, ``"torsion"``) and has a derivative
order ``d(i)`` (0 for ``u, v, w, phi``; 1 for ``theta_y, theta_z, phi_x``; 2 for
``kappa_y, kappa_z``). The physical shape function is ``N_i(x) = L**d(i) * Nr_i(xi)``, so::

    M = diag(t) @ Mr @ diag(t),   t_i = sqrt(m_f L) * L**d(i)
    K = diag(s) @ Kr @ diag(s),   s_i = sqrt(k_f) * L**(d(i) - p_f / 2)

with ``m_f = rho A`` (axial, bending) or ``rho Ip`` (torsion); ``k_f = E A``, ``E Iz``
(bending_v), ``E Iy`` (bending_w) or ``G J``; ``p_f = 2 q_f - 1`` where ``q_f`` is the
derivative order of the field's strain (1 for ``u'`` and ``phi'``, 2 for ``v''`` and ``w''``).
The dimensionless reference matrices are ``Mr_ij = int_0^1 Nr_i Nr_j dxi`` and
``Kr_ij = int_0^1 Nr_i^(q_f) Nr_j^(q_f) dxi`` within a field, zero across fields.
:func:`reference_matrices` returns ``(Mr, Kr)`` and :func:`scale_factors` returns ``(t, s)``.

Recovery of fields and strains
------------------------------
:func:`shape_functions` and :func:`strain_recovery` return reference rows ``R`` evaluated at
points ``xi``; a physical quantity of derivative order ``k`` along ``x`` is::

    value(xi) = sum_i R[xi, i] * L**(d(i) - k) * q_i      (see :func:`recovery_scale`)

References
----------
J. S. Przemieniecki, *Theory of Matrix Structural Analysis*, McGraw-Hill, 1968, ch. 5 and 11
(the 12-DOF space-frame element). The quintic Hermite element is the C2 extension of the same
construction.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import Literal

import numpy as np
from numpy.polynomial import polynomial as npoly

from ..errors import ConfigError

__all__ = [
    "ELEMENT_KINDS",
    "FIELDS",
    "FIELD_COMPONENT",
    "STRAIN_MEASURES",
    "BeamProperties",
    "ElementKind",
    "ElementLayout",
    "as_points",
    "element_matrices",
    "field_rows",
    "layout",
    "reference_matrices",
    "scale_factors",
]

ElementKind = Literal["hermite5", "hermite3"]

#: The element kinds, by name.
ELEMENT_KINDS: tuple[str, ...] = ("hermite5", "hermite3")

#: The four decoupled fields of a straight beam.
FIELDS: tuple[str, ...] = ("axial", "bending_v", "bending_w", "torsion")

#: Displacement component interpolated by each field.
FIELD_COMPONENT: dict[str, str] = {
    "axial": "u",
    "bending_v": "v",
    "bending_w": "w",
    "torsion": "phi",
}

#: Strain measures: name -> (field, derivative order of the strain along x).
STRAIN_MEASURES: dict[str, tuple[str, int]] = {
    "axial_strain": ("axial", 1),  # u'
    "curvature_v": ("bending_v", 2),  # v''
    "curvature_w": ("bending_w", 2),  # w'' (the true second derivative, not kappa_y = -w'')
    "twist_rate": ("torsion", 1),  # phi'
}

#: Node DOF definitions: name -> (field, derivative order d, sign), DOF = sign * d^d(field)/dx^d.
_DOF_DEFINITIONS: dict[str, tuple[str, int, int]] = {
    "u": ("axial", 0, +1),
    "v": ("bending_v", 0, +1),
    "w": ("bending_w", 0, +1),
    "phi": ("torsion", 0, +1),
    "theta_y": ("bending_w", 1, -1),  # theta_y = -w'
    "theta_z": ("bending_v", 1, +1),  # theta_z = +v'
    "phi_x": ("torsion", 1, +1),  # phi_x = phi'
    "kappa_y": ("bending_w", 2, -1),  # kappa_y = -w''
    "kappa_z": ("bending_v", 2, +1),  # kappa_z = +v''
}

_NODE_DOFS: dict[str, tuple[str, ...]] = {
    "hermite5": ("u", "v", "w", "phi", "theta_y", "theta_z", "phi_x", "kappa_y", "kappa_z"),
    "hermite3": ("u", "v", "w", "phi", "theta_y", "theta_z"),
}

#: Number of nodal derivatives (0 .. n-1) carried by each field, per kind: 1 = linear Lagrange,
#: 2 = cubic Hermite, 3 = quintic Hermite.
_FIELD_ORDER: dict[str, dict[str, int]] = {
    "hermite5": {"axial": 1, "bending_v": 3, "bending_w": 3, "torsion": 2},
    "hermite3": {"axial": 1, "bending_v": 2, "bending_w": 2, "torsion": 1},
}

#: Derivative order of the strain of each field (u', v'', w'', phi').
_STRAIN_ORDER: dict[str, int] = {"axial": 1, "bending_v": 2, "bending_w": 2, "torsion": 1}

#: Gauss-Legendre points on the reference element: products of two quintics have degree 10,
#: exactly integrated by 6 points (exact to degree 11); cubics (degree 6) by 4 points.
_GAUSS_POINTS: dict[str, int] = {"hermite5": 6, "hermite3": 4}

# Reference Hermite bases on xi in [0, 1], coefficients in ascending powers of xi, rows ordered
# (node a: d = 0, 1, ...), (node b: d = 0, 1, ...). The physical functions are L**d times these.
# fmt: off
_LINEAR = np.array([
    [1.0, -1.0],                              # N1 = 1 - xi
    [0.0,  1.0],                              # N2 = xi
])
_CUBIC = np.array([
    [1.0, 0.0, -3.0,  2.0],                   # h1 = 1 - 3 xi^2 + 2 xi^3
    [0.0, 1.0, -2.0,  1.0],                   # h2 = xi - 2 xi^2 + xi^3            (* L)
    [0.0, 0.0,  3.0, -2.0],                   # h3 = 3 xi^2 - 2 xi^3
    [0.0, 0.0, -1.0,  1.0],                   # h4 = -xi^2 + xi^3                  (* L)
])
_QUINTIC = np.array([
    [1.0, 0.0, 0.0, -10.0,  15.0, -6.0],      # H1 = 1 - 10 xi^3 + 15 xi^4 - 6 xi^5
    [0.0, 1.0, 0.0,  -6.0,   8.0, -3.0],      # H2 = xi - 6 xi^3 + 8 xi^4 - 3 xi^5       (* L)
    [0.0, 0.0, 0.5,  -1.5,   1.5, -0.5],      # H3 = (xi^2 - 3 xi^3 + 3 xi^4 - xi^5)/2   (* L^2)
    [0.0, 0.0, 0.0,  10.0, -15.0,  6.0],      # H4 = 10 xi^3 - 15 xi^4 + 6 xi^5
    [0.0, 0.0, 0.0,  -4.0,   7.0, -3.0],      # H5 = -4 xi^3 + 7 xi^4 - 3 xi^5           (* L)
    [0.0, 0.0, 0.0,   0.5,  -1.0,  0.5],      # H6 = (xi^3 - 2 xi^4 + xi^5)/2            (* L^2)
])
# fmt: on
_HERMITE_BASIS: dict[int, np.ndarray] = {1: _LINEAR, 2: _CUBIC, 3: _QUINTIC}


def _check_kind(kind: str) -> str:
    if kind not in ELEMENT_KINDS:
        raise ConfigError(f"element kind {kind!r} is not one of {', '.join(ELEMENT_KINDS)}")
    return kind


def _read_only(a: np.ndarray) -> np.ndarray:
    a.flags.writeable = False
    return a


@dataclass(frozen=True)
class BeamProperties:
    """Properties of one uniform beam (book notation).

    Attributes
    ----------
    E : float
        Young's modulus, Pa.
    G : float
        Shear modulus, Pa.
    rho : float
        Density, kg/m^3.
    A : float
        Cross-section area, m^2.
    Iy : float
        Second moment of area about the local ``y`` axis, m^4 (governs bending in ``w``).
    Iz : float
        Second moment of area about the local ``z`` axis, m^4 (governs bending in ``v``).
    J : float
        Torsion constant, m^4 (torsional stiffness ``G J``).
    Ip : float
        Polar moment of area, m^4 (rotary inertia of torsion ``rho Ip`` per unit length).

    Raises
    ------
    ConfigError
        If a property is not a finite positive number.
    """

    E: float
    G: float
    rho: float
    A: float
    Iy: float
    Iz: float
    J: float
    Ip: float

    def __post_init__(self) -> None:
        for name in ("E", "G", "rho", "A", "Iy", "Iz", "J", "Ip"):
            value = getattr(self, name)
            if not (np.isfinite(value) and value > 0.0):
                raise ConfigError(f"beam property {name} = {value!r} must be finite and > 0")

    @classmethod
    def solid_circle(cls, E: float, G: float, rho: float, radius: float) -> BeamProperties:
        """Properties of a solid circular section.

        Parameters
        ----------
        E, G : float
            Young's and shear moduli, Pa.
        rho : float
            Density, kg/m^3.
        radius : float
            Radius of the section, m.

        Returns
        -------
        BeamProperties
            With ``A = pi r^2``, ``Iy = Iz = pi r^4 / 4`` and ``J = Ip = pi r^4 / 2``.
        """
        A = np.pi * radius**2
        Iyz = np.pi * radius**4 / 4.0
        return cls(E=E, G=G, rho=rho, A=A, Iy=Iyz, Iz=Iyz, J=2.0 * Iyz, Ip=2.0 * Iyz)

    def mass_per_length(self, field: str) -> float:
        """Inertia per unit length of a field: ``rho A`` (kg/m) or ``rho Ip`` (kg m) for torsion."""
        return self.rho * self.Ip if field == "torsion" else self.rho * self.A

    def rigidity(self, field: str) -> float:
        """Rigidity of a field: ``E A`` (N), ``E Iz``, ``E Iy`` or ``G J`` (N m^2)."""
        return {
            "axial": self.E * self.A,
            "bending_v": self.E * self.Iz,
            "bending_w": self.E * self.Iy,
            "torsion": self.G * self.J,
        }[field]


@dataclass(frozen=True)
class ElementLayout:
    """The DOF layout of an element kind.

    Attributes
    ----------
    kind : str
        ``"hermite5"`` or ``"hermite3"``.
    dofs_per_node : int
        9 or 6.
    dof_names : tuple of str
        Names of the DOF of one node, in order.
    field : tuple of str
        Field of each node DOF: ``"axial"``, ``"bending_v"``, ``"bending_w"`` or ``"torsion"``.
    derivative_order : tuple of int
        Order ``d`` of the derivative along ``x`` that each node DOF represents (0, 1 or 2).
    sign : tuple of int
        ``+1`` or ``-1``: the DOF is ``sign * d^d(field)/dx^d`` (``-1`` for ``theta_y = -w'``
        and ``kappa_y = -w''``).

    Notes
    -----
    The element DOF vector is node ``a`` then node ``b``: element DOF ``i`` is node DOF
    ``i % dofs_per_node`` of node ``i // dofs_per_node``.
    """

    kind: str
    dofs_per_node: int
    dof_names: tuple[str, ...]
    field: tuple[str, ...]
    derivative_order: tuple[int, ...]
    sign: tuple[int, ...]

    n_nodes = 2

    @property
    def n_dofs(self) -> int:
        """Number of element DOF, ``2 * dofs_per_node``."""
        return self.n_nodes * self.dofs_per_node

    def index(self, name: str) -> int:
        """Position of the node DOF ``name`` within a node."""
        return self.dof_names.index(name)

    def _indices(self, names: tuple[str, ...]) -> np.ndarray:
        return _read_only(np.array([self.index(n) for n in names if n in self.dof_names], int))

    @property
    def displacement_dofs(self) -> np.ndarray:
        """Node indices of the displacement ``(u, v, w)``, m."""
        return self._indices(("u", "v", "w"))

    @property
    def angle_dofs(self) -> np.ndarray:
        """Node indices of the rotation vector ``(phi, theta_y, theta_z)``, rad."""
        return self._indices(("phi", "theta_y", "theta_z"))

    @property
    def curvature_dofs(self) -> np.ndarray:
        """Node indices of the curvature ``(phi_x, kappa_y, kappa_z)``, rad/m (empty: hermite3)."""
        return self._indices(("phi_x", "kappa_y", "kappa_z"))

    @property
    def element_field(self) -> tuple[str, ...]:
        """Field of each of the ``n_dofs`` element DOF."""
        return self.field * self.n_nodes

    @property
    def element_derivative_order(self) -> np.ndarray:
        """Derivative order ``d(i)`` of each of the ``n_dofs`` element DOF."""
        return _read_only(np.array(self.derivative_order * self.n_nodes, int))


@lru_cache
def layout(kind: ElementKind) -> ElementLayout:
    """The DOF layout of an element kind.

    Parameters
    ----------
    kind : {"hermite5", "hermite3"}

    Returns
    -------
    ElementLayout
    """
    names = _NODE_DOFS[_check_kind(kind)]
    defs = [_DOF_DEFINITIONS[n] for n in names]
    return ElementLayout(
        kind=kind,
        dofs_per_node=len(names),
        dof_names=names,
        field=tuple(f for f, _, _ in defs),
        derivative_order=tuple(d for _, d, _ in defs),
        sign=tuple(s for _, _, s in defs),
    )


@lru_cache
def _reference_polynomials(kind: ElementKind) -> np.ndarray:
    """Coefficients (ascending powers of xi) of the reference shape functions, shape (2n, 6).

    Row ``i`` is ``Nr_i`` in the field of element DOF ``i`` (it is zero in the other fields).
    """
    lay = layout(kind)
    coeffs = np.zeros((lay.n_dofs, 6))
    for node in range(lay.n_nodes):
        for k, (field, d, sign) in enumerate(zip(lay.field, lay.derivative_order, lay.sign)):
            n_deriv = _FIELD_ORDER[kind][field]
            basis = _HERMITE_BASIS[n_deriv][node * n_deriv + d]
            coeffs[node * lay.dofs_per_node + k, : basis.size] = sign * basis
    return _read_only(coeffs)


def field_rows(kind: ElementKind, xi: np.ndarray, derivative: int) -> dict[str, np.ndarray]:
    """d^k Nr / dxi^k at ``xi`` for each field, shape (len(xi), 2n), zero outside the field
    (the rows that :mod:`elastokin.fe.recovery` interpolates with)."""
    lay = layout(kind)
    coeffs = _reference_polynomials(kind)
    values = npoly.polyval(xi, npoly.polyder(coeffs.T, derivative, axis=0)).T
    fields = np.array(lay.element_field)
    return {f: np.where(fields == f, values, 0.0) for f in FIELDS}


def as_points(xi) -> np.ndarray:
    """Points ``xi`` on the reference element as a 1-D float array."""
    xi = np.atleast_1d(np.asarray(xi, dtype=float))
    if xi.ndim != 1:
        raise ValueError(f"xi must be a scalar or a 1-D array, got shape {xi.shape}")
    return xi


@lru_cache
def reference_matrices(kind: ElementKind) -> tuple[np.ndarray, np.ndarray]:
    """Dimensionless mass and stiffness matrices of the reference element ``xi in [0, 1]``.

    Parameters
    ----------
    kind : {"hermite5", "hermite3"}

    Returns
    -------
    Mr, Kr : ndarray, shape (2n, 2n)
        ``Mr_ij = int_0^1 Nr_i Nr_j dxi`` and ``Kr_ij = int_0^1 Nr_i^(q) Nr_j^(q) dxi`` within
        a field (``q`` the order of its strain), zero across fields; symmetric, read-only.
        Integrated exactly by Gauss-Legendre quadrature.
    """
    _check_kind(kind)
    x, wts = np.polynomial.legendre.leggauss(_GAUSS_POINTS[kind])
    xi, wts = 0.5 * (x + 1.0), 0.5 * wts
    values = field_rows(kind, xi, 0)
    Mr = sum(values[f].T @ (wts[:, None] * values[f]) for f in FIELDS)
    Kr = np.zeros_like(Mr)
    for f in FIELDS:
        B = field_rows(kind, xi, _STRAIN_ORDER[f])[f]
        Kr += B.T @ (wts[:, None] * B)
    return _read_only(0.5 * (Mr + Mr.T)), _read_only(0.5 * (Kr + Kr.T))


def scale_factors(
    kind: ElementKind, props: BeamProperties, L: float | np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Diagonal scalings that turn the reference matrices into physical ones.

    Parameters
    ----------
    kind : {"hermite5", "hermite3"}
    props : BeamProperties
    L : float or ndarray, shape (...)
        Element length(s), m.

    Returns
    -------
    t, s : ndarray, shape (..., 2n)
        ``t_i = sqrt(m_f L) L**d(i)`` and ``s_i = sqrt(k_f) L**(d(i) - p_f/2)`` (``p_f`` = 1
        for axial and torsion, 3 for bending), so that ``M = diag(t) Mr diag(t)`` and
        ``K = diag(s) Kr diag(s)``. ``t_i t_j`` carries the SI unit of ``M_ij`` (kg, kg m,
        ...) and ``s_i s_j`` that of ``K_ij`` (N/m, N, N m, ...).

    Raises
    ------
    ValueError
        If a length is not finite and positive.
    """
    lay = layout(kind)
    L = np.asarray(L, dtype=float)
    if not np.all(np.isfinite(L) & (L > 0.0)):
        raise ValueError(f"element lengths must be finite and > 0, got {L!r}")
    fields = lay.element_field
    d = lay.element_derivative_order
    m = np.array([props.mass_per_length(f) for f in fields])
    k = np.array([props.rigidity(f) for f in fields])
    p = np.array([2 * _STRAIN_ORDER[f] - 1 for f in fields])
    Lc = L[..., None]
    t = np.sqrt(m * Lc) * Lc**d
    s = np.sqrt(k) * Lc ** (d - 0.5 * p)
    return t, s


def element_matrices(
    kind: ElementKind, props: BeamProperties, L: float | np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Consistent mass and stiffness matrices of a uniform element, in its local frame.

    Parameters
    ----------
    kind : {"hermite5", "hermite3"}
    props : BeamProperties
    L : float or ndarray, shape (...)
        Element length(s), m.

    Returns
    -------
    M, K : ndarray, shape (..., 2n, 2n)
        Mass (kg, kg m, kg m^2 ... by DOF) and stiffness (N/m, N, N m ... by DOF) matrices in
        the DOF order of :func:`layout`, computed as ``diag(t) Mr diag(t)`` and
        ``diag(s) Kr diag(s)``.
    """
    Mr, Kr = reference_matrices(kind)
    t, s = scale_factors(kind, props, L)
    M = t[..., :, None] * Mr * t[..., None, :]
    K = s[..., :, None] * Kr * s[..., None, :]
    return M, K
