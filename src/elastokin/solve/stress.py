"""Stress recovery in a solid circular link (paper (14)–(15)).

From the strains at a station — axial strain u′, curvatures v″ and w″, twist rate φ′ — the largest
normal and shear stresses over the cross-section of radius r, and the von Mises (fourth strength
theory) equivalent stress of that plane stress state, σ_eq = √(σ² + 3τ²) (paper (15) with the
principal stresses σ/2 ± √(σ²/4 + τ²) and 0).

Formulas
--------
``exact``
    σ_max = |E u′| + E r √(v″² + w″²) (the bending stress peaks where the resultant curvature
    points, not at two separate fibres), τ_max = G r |φ′|.
``paper``
    Paper (14) as printed: σ_max = |E r w″ + E r v″ + E u′| and τ_max = √2 G r |φ′|. The printed
    σ_c = E r ∂x/∂x is dimensionally inconsistent; we read it as the axial stress E u′.
"""

from __future__ import annotations

from typing import Literal

import numpy as np

from ..fe.system import BLOCK_INSTANTS

StressFormula = Literal["exact", "paper"]


def equivalent_stress(axial_strain, curvature_v, curvature_w, twist_rate, *, E: float, G: float,
                      r: float, formula: StressFormula = "exact") -> np.ndarray:
    """Von Mises equivalent stress, Pa, at stations with the given strains.

    Parameters
    ----------
    axial_strain, curvature_v, curvature_w, twist_rate : array_like
        u′ (-), v″ (1/m), w″ (1/m), φ′ (rad/m), broadcast together.
    E, G : float
        Young's and shear moduli, Pa.
    r : float
        Section radius, m.
    formula : {"exact", "paper"}
    """
    if formula == "exact":
        sigma = np.abs(E * axial_strain) + E * r * np.hypot(curvature_v, curvature_w)
        tau = G * r * np.abs(twist_rate)
    elif formula == "paper":
        sigma = np.abs(E * r * curvature_w + E * r * curvature_v + E * axial_strain)
        tau = np.sqrt(2.0) * G * r * np.abs(twist_rate)
    else:
        raise ValueError(f"formula: expected 'exact' or 'paper', got {formula!r}")
    return np.sqrt(sigma**2 + 3.0 * tau**2)


def stress_history(assembler, q: np.ndarray, k: np.ndarray, *, E: float, G: float, r: float,
                   formula: StressFormula = "exact", block: int = BLOCK_INSTANTS
                   ) -> tuple[np.ndarray, np.ndarray]:
    """The equivalent stress at the links' stations, Pa, (len(k), n_l, n_stations), and each
    link's least axial strain u′ over its stations (len(k), n_l), of the system vectors q
    (len(k), n_dof) at instants k of ``assembler`` (a
    :class:`~elastokin.fe.system.SystemAssembler`).

    The strains are recovered ``block`` instants at a time and reduced there, so that the four
    strain histories of a long path are never all in memory (fresh memory is slow to touch; a
    30,000-step path's strains are 10 MB each).
    """
    k = np.asarray(k)
    n_l = assembler.structure.element_length.shape[1]
    sigma = np.empty((len(k), n_l, assembler.link.station_fraction.size))
    least_axial = np.empty((len(k), n_l))
    for first in range(0, len(k), block):
        part = slice(first, first + block)
        strains = assembler.strains(q[part], k[part], block)
        sigma[part] = equivalent_stress(**strains, E=E, G=G, r=r, formula=formula)
        least_axial[part] = strains["axial_strain"].min(axis=-1)
    return sigma, least_axial
