"""Stress recovery in a link against strength-of-materials closed forms (e.g. Gere & Goodno,
*Mechanics of Materials*: σ = N/A, σ = M r / I, τ = T r / J, von Mises √(σ² + 3τ²))."""

import numpy as np
import pytest

from elastokin.fe.assembly import link_model
from elastokin.fe.elements import BeamProperties, layout, scale_factors
from elastokin.solve.stress import equivalent_stress

E, G, rho, r, L = 206e9, 70e9, 7850.0, 0.02, 0.3
PROPS = BeamProperties.solid_circle(E, G, rho, r)
A, I, J = np.pi * r**2, np.pi * r**4 / 4, np.pi * r**4 / 2


def cantilever_strains(kind, n_elements, tip_load):
    """Strains at the stations of a link clamped at node 0 with a tip load (local frame):
    ``tip_load`` maps DOF names at the tip to forces/moments."""
    link = link_model(kind, n_elements, PROPS, stations_per_element=2)
    lay = layout(kind)
    dpn, Le = lay.dofs_per_node, L / n_elements
    _, s = scale_factors(kind, PROPS, Le)
    s = link.tiled(s[:dpn])
    K = s[:, None] * link.K_hat * s[None, :]
    clamped = np.concatenate([lay.displacement_dofs, lay.angle_dofs])
    free = np.setdiff1d(np.arange(link.n_dof), clamped)
    F = np.zeros(link.n_dof)
    for name, value in tip_load.items():
        F[n_elements * dpn + lay.index(name)] = value
    zeta = np.zeros(link.n_dof)
    zeta[free] = np.linalg.solve(K[np.ix_(free, free)], F[free])
    d = link.tiled(np.asarray(lay.derivative_order, float))
    orders = {"axial_strain": 1, "curvature_v": 2, "curvature_w": 2, "twist_rate": 1}
    return link.station_fraction, {q: link.recovery[q] @ (zeta * Le ** (d - o))
                                   for q, o in orders.items()}


@pytest.mark.parametrize("kind", ["hermite5", "hermite3"])
def test_bending_axial_and_torsion_stresses(kind):
    P, N, T = 500.0, 2e4, 80.0
    x, eps = cantilever_strains(kind, 4, {"v": P, "u": N, "phi": T})
    sigma = equivalent_stress(**eps, E=E, G=G, r=r)
    # bending moment P (L − x) at the outer fibre, plus the axial stress, plus the shear of the
    # torque: exact for a tip-loaded cantilever (cubic deflection), at every station
    bending = P * L * (1 - x) * r / I
    expected = np.sqrt((N / A + bending) ** 2 + 3 * (T * r / J) ** 2)
    np.testing.assert_allclose(sigma, expected, rtol=1e-9)
    np.testing.assert_allclose(eps["curvature_v"], P * L * (1 - x) / (E * I), rtol=1e-9,
                               atol=1e-12)


@pytest.mark.parametrize("kind", ["hermite5", "hermite3"])
def test_bending_in_both_planes_adds_as_a_resultant(kind):
    # a tip load along z bends w; combined with a load along y the largest fibre stress is
    # M_resultant r / I, not the sum of the two plane stresses (the "exact" formula), while the
    # paper's formula adds the two curvatures with their signs
    Py, Pz = 300.0, 400.0
    _, eps = cantilever_strains(kind, 4, {"v": Py, "w": Pz})
    clamp = {q: v[0] for q, v in eps.items()}
    M = np.hypot(Py, Pz) * L
    assert equivalent_stress(**clamp, E=E, G=G, r=r) == pytest.approx(M * r / I, rel=1e-9)
    paper = equivalent_stress(**clamp, E=E, G=G, r=r, formula="paper")
    # v″ = +Py L/EI, w″ = +Pz L/EI at the clamp, so the paper's sum is (Py + Pz) L r / I
    assert paper == pytest.approx((Py + Pz) * L * r / I, rel=1e-9)


def test_paper_formula_scales_the_shear_by_root_two():
    tau_exact = equivalent_stress(0.0, 0.0, 0.0, 1e-3, E=E, G=G, r=r)
    tau_paper = equivalent_stress(0.0, 0.0, 0.0, 1e-3, E=E, G=G, r=r, formula="paper")
    assert tau_exact == pytest.approx(np.sqrt(3) * G * r * 1e-3)
    assert tau_paper == pytest.approx(np.sqrt(2) * tau_exact)
    with pytest.raises(ValueError, match="formula"):
        equivalent_stress(0.0, 0.0, 0.0, 0.0, E=E, G=G, r=r, formula="tresca")
