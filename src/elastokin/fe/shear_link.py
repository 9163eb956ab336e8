"""A shear-deformable link as weighted reference terms (the link-level layout of
:mod:`elastokin.fe.timoshenko`).

The link's bending is M = Σ_j diag(t_j) M̂_j diag(t_j), K = Σ_j diag(s_j) K̂_j diag(s_j), with
M̂_j, K̂_j the terms assembled over the link's equal elements and t_j = t √a_j, s_j = s √b_j
the ``hermite3`` scale vectors times the root of the term's weight in the DOF's bending plane
(the weights are ≥ 0 and depend on the element length only). The axial and torsion fields are
the link's M̂, K̂ with weight 1 (:func:`elastokin.fe.assembly.link_model`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import elements
from .arrow import lower_band
from .stacks import power_stack, station_matrix

__all__ = ["ShearTables", "ShearTerms", "shear_tables", "shear_terms"]


def _read_only(a: np.ndarray) -> np.ndarray:
    a.flags.writeable = False
    return a


@dataclass(frozen=True, eq=False)
class ShearTerms:
    """The weighted bending terms of a shear-deformable link.

    ``kappa`` the shear coefficient; ``M_terms``, ``K_terms`` (J, N, N) the assembled reference
    terms of both bending planes; ``plane`` (N,) of each link DOF: 0 axial or torsion (weight
    0), 1 bending v, 2 bending w; ``recovery`` quantity → (n_stations, N) the shear part of the
    curvature (weighted by Phi/(1 + Phi)).
    """

    kappa: float
    M_terms: np.ndarray
    K_terms: np.ndarray
    plane: np.ndarray
    recovery: dict

    @property
    def n_terms(self) -> int:
        return self.M_terms.shape[0]

    def plane_matrices(self, j: int, plane: int) -> tuple[np.ndarray, np.ndarray]:
        """(M̂_j, K̂_j) restricted to one bending plane (1: v, 2: w)."""
        mask = (self.plane == plane)[:, None] & (self.plane == plane)[None, :]
        return np.where(mask, self.M_terms[j], 0.0), np.where(mask, self.K_terms[j], 0.0)


def _assemble(Ae: np.ndarray, n_elements: int, dpn: int) -> np.ndarray:
    N = dpn * (n_elements + 1)
    A = np.zeros(Ae.shape[:-2] + (N, N))
    for e in range(n_elements):
        idx = slice(e * dpn, (e + 2) * dpn)
        A[..., idx, idx] += Ae
    return A


def shear_terms(kappa: float, n_elements: int, xi: np.ndarray, spe: int,
                n_dof: int | None = None) -> ShearTerms:
    """The :class:`ShearTerms` of a ``hermite3`` link of ``n_elements`` elements with shear
    coefficient ``kappa``, stresses at the points ``xi`` (spe + 1) of each element, on a link
    vector of ``n_dof`` entries (by default the nodes' DOF; more: a joint node, untouched by
    the terms)."""
    from . import timoshenko

    lay = elements.layout("hermite3")
    dpn = lay.dofs_per_node
    terms = timoshenko.reference_terms()
    M_terms = sum(_assemble(terms[f][0], n_elements, dpn) for f in terms)
    K_terms = sum(_assemble(terms[f][1], n_elements, dpn) for f in terms)
    code = {"bending_v": 1, "bending_w": 2}
    plane = np.tile(np.array([code.get(f, 0) for f in lay.field]), n_elements + 1)
    rows = timoshenko.curvature_rows(xi)
    recovery = {q: station_matrix(R, n_elements, spe, dpn) for q, R in rows.items()}
    extra = 0 if n_dof is None else n_dof - dpn * (n_elements + 1)
    if extra:
        M_terms, K_terms = (np.pad(A, ((0, 0), (0, extra), (0, extra))) for A in (M_terms, K_terms))
        plane = np.pad(plane, (0, extra))
        recovery = {q: np.pad(R, ((0, 0), (0, extra))) for q, R in recovery.items()}
    recovery = {q: _read_only(R) for q, R in recovery.items()}
    return ShearTerms(float(kappa), _read_only(M_terms), _read_only(K_terms),
                      _read_only(plane.astype(np.int64)), recovery)


@dataclass(frozen=True, eq=False)
class ShearTables:
    """The solver's data of the weighted terms (:class:`ShearTerms`): ``M_band``, ``K_band``
    (J, N, w + 1) the terms in the kernel order, band storage; ``stack`` (R, n_cols) the power
    rows of each term and plane, flattened like the ``stack`` of
    :class:`elastokin.fe.assembly.SolverTables`, and of each row its ``term``, ``plane``
    (1: v, 2: w), ``power`` of L_e and ``is_mass``: its weight at an instant is L_e^power ×
    the term's mass or stiffness weight in that plane."""

    M_band: np.ndarray
    K_band: np.ndarray
    stack: np.ndarray
    term: np.ndarray
    plane: np.ndarray
    power: np.ndarray
    is_mass: np.ndarray


def shear_tables(sh: ShearTerms, monomials, free, tip, w: int, order: np.ndarray,
                 w_o: int) -> ShearTables:
    """Build the :class:`ShearTables` of a link's terms, with its scale ``monomials``
    (c_t, e_t, c_s, e_s) of :func:`elastokin.fe.assembly.length_monomials`, free and tip
    indices, band ``w`` of the free block, kernel ``order`` and its band ``w_o``."""
    c_t, e_t, c_s, e_s = monomials
    rows, meta = [], []
    for j in range(sh.n_terms):
        for plane in (1, 2):
            Mj, Kj = sh.plane_matrices(j, plane)
            for A, c, e, mass in ((Kj, c_s, e_s, 0.0), (Mj, c_t, e_t, 1.0)):
                powers, stack = power_stack(A, c, e, free, tip, w)
                rows.append(stack)
                meta += [(j, plane, p, mass) for p in powers]
    meta = np.array(meta, float).reshape(-1, 4)
    bands = [np.array([lower_band(A[np.ix_(order, order)], w_o) for A in terms])
             for terms in (sh.M_terms, sh.K_terms)]
    return ShearTables(M_band=bands[0], K_band=bands[1], stack=np.concatenate(rows),
                       term=meta[:, 0].astype(np.int64), plane=meta[:, 1].astype(np.int64),
                       power=meta[:, 2], is_mass=meta[:, 3])
