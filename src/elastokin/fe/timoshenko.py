"""Shear-deformable (Timoshenko) 12-DOF space-frame element: bending with shear strain and
rotary inertia.

Formulation
-----------
Timoshenko beam theory in each bending plane: the section rotates by θ independently of the
slope of the axis, the shear strain is γ = v′ − θ_z (plane x-y; γ = w′ + θ_y in x-z, where
θ_y = −w′ without shear), and the energies are, in the x-y plane::

    T = 1/2 int_0^L [ rho A v_t^2 + rho Iz theta_z,t^2 ] dx
    U = 1/2 int_0^L [ E Iz theta_z'^2 + kappa G A (v' - theta_z)^2 ] dx

and likewise in x-z with Iy. The axial and torsion fields are those of the ``hermite3``
element of :mod:`elastokin.fe.elements` (u and φ linear). The interpolation is the
interdependent one (IIE; Przemieniecki 1968, §5.6 and §11.5; Reddy 1997): v cubic, θ quadratic,
the static solution of the unloaded beam, so the stiffness is exact. With the ratio of the
bending to the shear flexibility of the element::

    Phi = 12 E I / (kappa G A L^2)

the bending-v block in the DOF order (v_a, θ_z,a, v_b, θ_z,b) is (Przemieniecki eq. 5.116)::

    K = E Iz / ((1 + Phi) L^3) [  12     6L          -12    6L         ]
                               [  6L     (4 + Phi)L²  -6L    (2 - Phi)L² ]
                               [ -12    -6L           12    -6L         ]
                               [  6L     (2 - Phi)L²  -6L    (4 + Phi)L² ]

and the consistent mass is M = M_t + M_r (Przemieniecki eqs. 11.41-11.42), translational and
rotary, both ∝ 1/(1 + Phi)² with numerators quadratic in Phi (:data:`_MT`, :data:`_MR`). As
Phi → 0 and the rotary inertia ρI → 0 the element is ``hermite3``. For θ_y = −w′ the slope
rows and columns of the x-z block change sign.

Layout as weighted reference terms
----------------------------------
Phi is not polynomial in L, so the element is not a single scaling of one reference matrix
(:func:`elastokin.fe.elements.scale_factors`). It is a finite sum of them: with the
``hermite3`` scale vectors t, s of the element::

    M = Σ_j a_j(L) diag(t) Mr_j diag(t),      K = Σ_j b_j(L) diag(s) Kr_j diag(s)

over the terms of :data:`TERMS` (per bending plane), with the weights

    K:   1/(1 + Phi)  (the Euler-Bernoulli block),   Phi/(1 + Phi)  (θ_b − θ_a)²
    M_t: Phi^i / (1 + Phi)²                           i = 0, 1, 2
    M_r: (I / (A L²)) Phi^i / (1 + Phi)²              i = 0, 1, 2

(:func:`term_weights`), all ≥ 0 and functions of L alone; the axial and torsion fields keep
weight 1. A link's elements share one length at an instant, so the weights are per link and
instant and the kernels apply each term as a diagonal scaling by √weight.

Curvature (the bending moment over EI) is θ′, linear along the element::

    theta_z' = v''_EB / (1 + Phi) + Phi/(1 + Phi) (theta_z,b - theta_z,a) / L

with v″_EB the second derivative of the ``hermite3`` cubic through the same DOF.

References
----------
J. S. Przemieniecki, *Theory of Matrix Structural Analysis*, McGraw-Hill, 1968, §5.6, §11.5.
J. N. Reddy, On locking-free shear deformable beam finite elements, *Comput. Methods Appl.
Mech. Engrg.* 149 (1997) 113-132.
G. R. Cowper, The shear coefficient in Timoshenko's beam theory, *J. Appl. Mech.* 33 (1966)
335-340: κ = 6(1 + ν)/(7 + 6ν) for a solid circle.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from .elements import BeamProperties, element_matrices, layout, reference_matrices

__all__ = ["BENDING_PLANES", "TERMS", "cowper_coefficient", "curvature_rows",
           "reference_terms", "shear_parameter", "term_weights", "timoshenko_matrices"]

#: The bending planes: field, its displacement DOF, its rotation DOF, the rotation's sign
#: against the slope (θ_z = +v′, θ_y = −w′), the second moment that bends it.
BENDING_PLANES: tuple[tuple[str, str, str, int, str], ...] = (
    ("bending_v", "v", "theta_z", +1, "Iz"),
    ("bending_w", "w", "theta_y", -1, "Iy"),
)

# Plane blocks in the order (v_a, θ_a, v_b, θ_b), θ = +slope; numerators of the powers
# Phi^0, Phi^1, Phi^2 (Przemieniecki eqs. 5.116, 11.41, 11.42).
# fmt: off
_K_EB = np.array([[ 12.0,  6.0, -12.0,  6.0],
                  [  6.0,  4.0,  -6.0,  2.0],
                  [-12.0, -6.0,  12.0, -6.0],
                  [  6.0,  2.0,  -6.0,  4.0]])
_K_THETA = np.array([[0.0,  0.0, 0.0,  0.0],
                     [0.0,  1.0, 0.0, -1.0],
                     [0.0,  0.0, 0.0,  0.0],
                     [0.0, -1.0, 0.0,  1.0]])


def _sym(vv, vt, vV, vT, tt, tV, tT):
    """A symmetric plane block from its entries (v_a v_a, v_a θ_a, v_a v_b, v_a θ_b,
    θ_a θ_a, θ_a v_b, θ_a θ_b); node b mirrors node a."""
    return np.array([[vv,  vt,  vV,  vT],
                     [vt,  tt,  tV,  tT],
                     [vV,  tV,  vv, -vt],
                     [vT,  tT, -vt,  tt]])


#: Translational mass ρAL/(210 (1 + Phi)²) Σ_i Phi^i _MT[i].
_MT = np.array([_sym(78.0, 44 / 4, 27.0, -26 / 4, 8 / 4, 26 / 4, -6 / 4),
                _sym(147.0, 77 / 4, 63.0, -63 / 4, 14 / 4, 63 / 4, -14 / 4),
                _sym(70.0, 35 / 4, 35.0, -35 / 4, 7 / 4, 35 / 4, -7 / 4)]) / 210.0
#: Rotary mass ρI/(30 L (1 + Phi)²) Σ_i Phi^i _MR[i].
_MR = np.array([_sym(36.0, 3.0, -36.0, 3.0, 4.0, -3.0, -1.0),
                _sym(0.0, -15.0, 0.0, -15.0, 5.0, 15.0, -5.0),
                _sym(0.0, 0.0, 0.0, 0.0, 10.0, 0.0, 5.0)]) / 30.0
# fmt: on

#: The weighted terms of a bending plane: (name, mass numerator or None, stiffness numerator
#: or None); a mass term and a stiffness term share a row to share one product.
TERMS: tuple[tuple[str, np.ndarray | None, np.ndarray | None], ...] = (
    ("t0 | euler-bernoulli", _MT[0], _K_EB),
    ("t1 | shear", _MT[1], _K_THETA),
    ("t2", _MT[2], None),
    ("r0", _MR[0], None),
    ("r1", _MR[1], None),
    ("r2", _MR[2], None),
)


def cowper_coefficient(poisson_ratio: float) -> float:
    """Cowper's shear coefficient of a solid circular section, κ = 6(1 + ν)/(7 + 6ν)
    (dimensionless; 0.886 for ν = 0.28)."""
    nu = float(poisson_ratio)
    return 6.0 * (1.0 + nu) / (7.0 + 6.0 * nu)


def shear_parameter(props: BeamProperties, kappa: float, L) -> dict[str, np.ndarray]:
    """Phi = 12 E I / (κ G A L²) of each bending field (dimensionless) at element length(s) L, m.

    Returns
    -------
    dict
        ``{"bending_v": Phi with Iz, "bending_w": Phi with Iy}``, each of the shape of L.
    """
    L = np.asarray(L, dtype=float)
    return {field: 12.0 * props.E * getattr(props, inertia) / (kappa * props.G * props.A * L**2)
            for field, _, _, _, inertia in BENDING_PLANES}


def term_weights(props: BeamProperties, kappa: float, L) -> dict[str, np.ndarray]:
    """The weights of the :data:`TERMS` of each bending field at element length(s) L, m.

    Returns
    -------
    dict
        field → (mass weights, stiffness weights), each of shape (len(TERMS), *L.shape),
        dimensionless (a zero weight where the term has no such part).
    """
    L = np.asarray(L, dtype=float)
    out = {}
    for field, phi in shear_parameter(props, kappa, L).items():
        inertia = getattr(props, {f: i for f, *_, i in BENDING_PLANES}[field])
        rotary = inertia / (props.A * L**2)
        q = 1.0 / (1.0 + phi) ** 2
        mass = np.stack([q, phi * q, phi**2 * q, rotary * q, rotary * phi * q,
                         rotary * phi**2 * q])
        zero = np.zeros_like(phi)
        stiffness = np.stack([1.0 / (1.0 + phi), phi / (1.0 + phi), zero, zero, zero, zero])
        out[field] = (mass, stiffness)
    return out


def _place(block: np.ndarray, field: str) -> np.ndarray:
    """A plane block (v_a, θ_a, v_b, θ_b) placed in the 12-DOF ``hermite3`` element, with the
    sign of θ_y = −w′ for the x-z plane."""
    lay = layout("hermite3")
    _, disp, rot, sign, _ = next(p for p in BENDING_PLANES if p[0] == field)
    dpn = lay.dofs_per_node
    idx = [lay.index(disp), lay.index(rot), dpn + lay.index(disp), dpn + lay.index(rot)]
    signs = np.array([1.0, sign, 1.0, sign])
    out = np.zeros((lay.n_dofs, lay.n_dofs))
    out[np.ix_(idx, idx)] = signs[:, None] * block * signs[None, :]
    return out


@lru_cache
def reference_terms() -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """The reference term matrices of each bending field, placed in the 12-DOF element.

    Returns
    -------
    dict
        field → (Mr (len(TERMS), 12, 12), Kr (len(TERMS), 12, 12)), dimensionless, read-only;
        the physical term is weight × diag(t) Mr_j diag(t) (resp. s, Kr_j) with the
        ``hermite3`` scale vectors of :func:`elastokin.fe.elements.scale_factors`.
    """
    out = {}
    for field, *_ in BENDING_PLANES:
        Mr = np.array([_place(m, field) if m is not None else np.zeros((12, 12))
                       for _, m, _ in TERMS])
        Kr = np.array([_place(k, field) if k is not None else np.zeros((12, 12))
                       for _, _, k in TERMS])
        Mr.flags.writeable = Kr.flags.writeable = False
        out[field] = (Mr, Kr)
    return out


def base_matrices() -> tuple[np.ndarray, np.ndarray]:
    """The ``hermite3`` reference matrices (Mr, Kr) of the axial and torsion fields only (the
    part of the element with weight 1), 12 × 12."""
    lay = layout("hermite3")
    keep = np.array([f in ("axial", "torsion") for f in lay.element_field])
    Mr, Kr = reference_matrices("hermite3")
    mask = keep[:, None] & keep[None, :]
    return np.where(mask, Mr, 0.0), np.where(mask, Kr, 0.0)


def timoshenko_matrices(props: BeamProperties, kappa: float, L: float
                        ) -> tuple[np.ndarray, np.ndarray]:
    """Consistent mass and stiffness matrices of one shear-deformable element, local frame.

    Parameters
    ----------
    props : BeamProperties
    kappa : float
        Shear coefficient κ (dimensionless).
    L : float
        Element length, m.

    Returns
    -------
    M, K : ndarray, shape (12, 12)
        In the ``hermite3`` DOF order (u, v, w, φ, θ_y, θ_z per node), kg ... and N/m ... by DOF.
    """
    Me, Ke = element_matrices("hermite3", props, L)
    lay = layout("hermite3")
    keep = np.array([f in ("axial", "torsion") for f in lay.element_field])
    mask = keep[:, None] & keep[None, :]
    M, K = np.where(mask, Me, 0.0), np.where(mask, Ke, 0.0)
    from .elements import scale_factors

    t, s = scale_factors("hermite3", props, L)
    weights = term_weights(props, kappa, L)
    for field, (Mr, Kr) in reference_terms().items():
        a, b = weights[field]
        M = M + np.einsum("j,jik->ik", a, t[:, None] * Mr * t[None, :])
        K = K + np.einsum("j,jik->ik", b, s[:, None] * Kr * s[None, :])
    return M, K


def curvature_rows(xi) -> dict[str, np.ndarray]:
    """The shear part of the curvature at points ``xi`` of the reference element.

    Returns
    -------
    dict
        ``{"curvature_v": R, "curvature_w": R}``, each (len(xi), 12): (θ_b − θ_a) of the plane
        in terms of the element DOF (for w the true second-derivative sign, −(θ_y,b − θ_y,a)),
        to be scaled like a second derivative, L**(d(i) − 2) = 1/L, and weighted by
        Phi/(1 + Phi); the Euler-Bernoulli rows weighted by 1/(1 + Phi) complete it.
    """
    xi = np.atleast_1d(np.asarray(xi, dtype=float))
    lay = layout("hermite3")
    out = {}
    for (field, _, rot, sign, _), name in zip(BENDING_PLANES, ("curvature_v", "curvature_w")):
        R = np.zeros((xi.size, lay.n_dofs))
        R[:, lay.index(rot)] = -sign
        R[:, lay.dofs_per_node + lay.index(rot)] = sign
        out[name] = R
    return out
