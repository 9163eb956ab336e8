"""Geometric (stress) stiffness of the beam elements: the stiffening of a link by its axial force.

Formulation
-----------
A beam element under a constant axial force ``P`` (tension positive) stores, beyond the strain
energy of :mod:`elastokin.fe.elements`, the work of ``P`` on the shortening of its axis by the
bending displacements (second-order theory, Przemieniecki 1968, §15; Bathe 2014, §6.3)::

    U_G = 1/2 int_0^L P (v'^2 + w'^2) dx   =   1/2 q^T K_G q

    K_G = P int_0^L ( N_v'^T N_v' + N_w'^T N_w' ) dx

The axial and torsion fields get no geometric stiffness (the torsional term P Ip/A phi'^2 of
the Wagner effect is dropped: Ip/A = r^2/2 is tiny against the lengths here). A tension
(``P > 0``) stiffens the bending of the element, a compression softens it; the first natural
frequency of a column falls to zero at its Euler load.

DOF order and scaling
---------------------
The DOF order is that of :func:`elastokin.fe.elements.layout` (``hermite5``: u, v, w, phi,
theta_y, theta_z, phi_x, kappa_y, kappa_z per node; ``hermite3``: u, v, w, phi, theta_y,
theta_z). With the physical shape functions ``N_i(x) = L**d(i) Nr_i(xi)``, ``d/dx = (1/L)
d/dxi`` and ``dx = L dxi``::

    K_G = P diag(g) Gr diag(g),   g_i = L**(d(i) - 1/2),   Gr_ij = int_0^1 Nr_i' Nr_j' dxi

within a bending field, zero elsewhere: every entry of K_G is the reference entry times
``P L**(d_i + d_j - 1)``, powers -1 ... 3 for ``hermite5`` and -1 ... 1 for ``hermite3``.
The products of two first derivatives of quintics have degree 8: six Gauss-Legendre points
integrate ``Gr`` exactly.

For ``hermite3`` the bending-v block is the textbook matrix (Przemieniecki eq. 15.43)::

    K_G = P/L  [  6/5     L/10    -6/5     L/10   ]
               [  L/10    2L²/15  -L/10   -L²/30  ]
               [ -6/5    -L/10     6/5    -L/10   ]
               [  L/10   -L²/30   -L/10    2L²/15 ]

References
----------
J. S. Przemieniecki, *Theory of Matrix Structural Analysis*, McGraw-Hill, 1968, ch. 15.
K.-J. Bathe, *Finite Element Procedures*, 2nd ed., 2014, §6.3.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from .elements import ElementKind, field_rows, layout

__all__ = ["BENDING_FIELDS", "geometric_exponents", "geometric_matrix",
           "reference_geometric_matrix"]

#: The fields that the axial force stiffens.
BENDING_FIELDS: tuple[str, ...] = ("bending_v", "bending_w")


def _read_only(a: np.ndarray) -> np.ndarray:
    a.flags.writeable = False
    return a


@lru_cache
def reference_geometric_matrix(kind: ElementKind) -> np.ndarray:
    """Dimensionless geometric stiffness of the reference element ``xi in [0, 1]``.

    Parameters
    ----------
    kind : {"hermite5", "hermite3"}

    Returns
    -------
    Gr : ndarray, shape (2n, 2n)
        ``Gr_ij = int_0^1 Nr_i' Nr_j' dxi`` within the bending fields ``v`` and ``w``, zero
        elsewhere; symmetric, read-only. Integrated exactly by 6-point Gauss-Legendre.
    """
    x, wts = np.polynomial.legendre.leggauss(6)
    xi, wts = 0.5 * (x + 1.0), 0.5 * wts
    slopes = field_rows(kind, xi, 1)
    Gr = sum(slopes[f].T @ (wts[:, None] * slopes[f]) for f in BENDING_FIELDS)
    return _read_only(0.5 * (Gr + Gr.T))


@lru_cache
def geometric_exponents(kind: ElementKind) -> np.ndarray:
    """The exponents ``d(i) - 1/2`` of the geometric scale ``g_i = L**(d(i) - 1/2)`` of each
    element DOF, shape (2n,), read-only."""
    return _read_only(layout(kind).element_derivative_order - 0.5)


def geometric_matrix(kind: ElementKind, axial_force: float | np.ndarray,
                     L: float | np.ndarray) -> np.ndarray:
    """Consistent geometric stiffness matrix of a uniform element under an axial force.

    Parameters
    ----------
    kind : {"hermite5", "hermite3"}
    axial_force : float or ndarray, shape (...)
        Axial force ``P`` of the element, N, tension positive.
    L : float or ndarray, shape (...)
        Element length(s), m.

    Returns
    -------
    K_G : ndarray, shape (..., 2n, 2n)
        ``P diag(g) Gr diag(g)`` in the DOF order of :func:`elastokin.fe.elements.layout`
        (N/m, N, N m ... by DOF, like the elastic stiffness).
    """
    P = np.asarray(axial_force, dtype=float)
    L = np.asarray(L, dtype=float)
    if not np.all(np.isfinite(L) & (L > 0.0)):
        raise ValueError(f"element lengths must be finite and > 0, got {L!r}")
    g = L[..., None] ** geometric_exponents(kind)
    return P[..., None, None] * g[..., :, None] * reference_geometric_matrix(kind) * g[..., None, :]
