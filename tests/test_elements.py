"""Tests of the beam elements (:mod:`elastokin.fe.elements`).

Each physics test states its source of truth. The beam mimics a link of the robot: a solid steel
rod, E = 206 GPa, G = 70 GPa, rho = 7850 kg/m^3, radius 20 mm, length 0.3 m.
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg as sla
from numpy.polynomial import polynomial as npoly
from scipy.optimize import brentq

from elastokin.errors import ConfigError
from elastokin.fe.elements import (
    BeamProperties,
    element_matrices,
    layout,
    reference_matrices,
    scale_factors,
)
from elastokin.fe.recovery import recovery_scale, shape_functions, strain_recovery

KINDS = ("hermite3", "hermite5")
E, G, RHO, RADIUS, LENGTH = 206e9, 70e9, 7850.0, 0.02, 0.3
STEEL_ROD = BeamProperties.solid_circle(E, G, RHO, RADIUS)
# Unequal bending stiffnesses (Iy = 2 Iz, J != Ip) so that a mix-up of the planes or of the
# torsion constants shows.
ODD_SECTION = BeamProperties(
    E=E, G=G, rho=RHO, A=STEEL_ROD.A, Iy=2.0 * STEEL_ROD.Iz, Iz=STEEL_ROD.Iz,
    J=0.8 * STEEL_ROD.Ip, Ip=STEEL_ROD.Ip,
)  # fmt: skip

# The DOF definitions of the brief, written out independently of the module:
# name -> (field, derivative order d, sign) with DOF = sign * d^d(field)/dx^d.
DOF_DEFINITIONS = {
    "u": ("axial", 0, 1),
    "v": ("bending_v", 0, 1),
    "w": ("bending_w", 0, 1),
    "phi": ("torsion", 0, 1),
    "theta_y": ("bending_w", 1, -1),
    "theta_z": ("bending_v", 1, 1),
    "phi_x": ("torsion", 1, 1),
    "kappa_y": ("bending_w", 2, -1),
    "kappa_z": ("bending_v", 2, 1),
}
NODE_DOFS = {
    "hermite5": ("u", "v", "w", "phi", "theta_y", "theta_z", "phi_x", "kappa_y", "kappa_z"),
    "hermite3": ("u", "v", "w", "phi", "theta_y", "theta_z"),
}
# Polynomial degree of each field (linear, cubic or quintic).
FIELD_DEGREE = {
    "hermite5": {"axial": 1, "bending_v": 5, "bending_w": 5, "torsion": 3},
    "hermite3": {"axial": 1, "bending_v": 3, "bending_w": 3, "torsion": 1},
}
FIELD_OF_COMPONENT = {"u": "axial", "v": "bending_v", "w": "bending_w", "phi": "torsion"}


# --------------------------------------------------------------------------------------------
# Test-local assembler of a straight uniform beam of equal elements (node-major global DOF).
# --------------------------------------------------------------------------------------------
def assemble(kind, props, length, n_el):
    """Global (M, K) of ``n_el`` equal elements along x (all local frames = global frame)."""
    nd = layout(kind).dofs_per_node
    n = (n_el + 1) * nd
    M, K = np.zeros((n, n)), np.zeros((n, n))
    Me, Ke = element_matrices(kind, props, length / n_el)
    for e in range(n_el):
        sl = slice(e * nd, (e + 2) * nd)
        M[sl, sl] += Me
        K[sl, sl] += Ke
    return M, K


def kept_dofs(kind, n_nodes, fixed, field=None):
    """Global DOF that remain after removing ``fixed`` = {node: names}; optionally of one field."""
    lay = layout(kind)
    keep = []
    for node in range(n_nodes):
        for k, name in enumerate(lay.dof_names):
            if name in fixed.get(node, ()) or (field is not None and lay.field[k] != field):
                continue
            keep.append(node * lay.dofs_per_node + k)
    return np.array(keep)


CLAMP = ("u", "v", "w", "phi", "theta_y", "theta_z")  # curvature DOF of hermite5 stay free
PIN = ("u", "v", "w", "phi")


def frequencies(M, K):
    """Natural frequencies (Hz), ascending.

    The eigenvalues are taken as 1/omega^2, the largest of the pencil (M, K), after a symmetric
    diagonal equilibration by diag(M). Measured: the smallest eigenvalue of (K, M) only has an
    absolute accuracy ~ eps * omega_max^2, i.e. ~1e-11 relative on the first hermite5 frequency,
    which would hide the 8th-order convergence; this way the first frequency is accurate to
    ~1e-13.
    """
    D = 1.0 / np.sqrt(np.diag(M))
    mu = sla.eigh(D[:, None] * M * D, D[:, None] * K * D, eigvals_only=True)
    return np.sort(1.0 / np.sqrt(mu)) / (2.0 * np.pi)


def field_frequencies(kind, props, length, n_el, fixed, field):
    """Frequencies of one field (the fields of a straight beam are uncoupled)."""
    M, K = assemble(kind, props, length, n_el)
    keep = kept_dofs(kind, n_el + 1, fixed, field)
    return frequencies(M[np.ix_(keep, keep)], K[np.ix_(keep, keep)])


def beam_roots(equation, brackets):
    """Roots beta*L of a characteristic equation, to full double precision."""
    return np.array([brentq(equation, a, b, xtol=1e-15, rtol=1e-15) for a, b in brackets])


# Clamped-free Euler-Bernoulli beam: cos(bL) cosh(bL) + 1 = 0, written cos + 1/cosh for
# conditioning. Truth: e.g. Blevins, Formulas for Natural Frequency and Mode Shape, table 8-1.
CF_BETA_L = (1.87510407, 4.69409113, 7.85475744, 10.99554073)
CF_ROOTS = beam_roots(lambda b: np.cos(b) + 1.0 / np.cosh(b), [(1, 3), (4, 6), (7, 9), (10, 12)])
# Clamped-pinned: tan(bL) = tanh(bL), written sin cosh - cos sinh (scaled by 1/cosh). Blevins 8-1.
CP_BETA_L = (3.92660231, 7.06858275)
CP_ROOTS = beam_roots(lambda b: np.sin(b) - np.cos(b) * np.tanh(b), [(3, 5), (6.5, 7.5)])


def bending_frequency(beta_l, EI, props, length):
    """f = (beta L)^2 / (2 pi L^2) sqrt(EI / (rho A)), Hz (Euler-Bernoulli)."""
    return np.asarray(beta_l) ** 2 / (2.0 * np.pi * length**2) * np.sqrt(EI / (props.rho * props.A))


def test_reference_roots_match_the_tabulated_values():
    # Truth: the tabulated beta*L of Blevins (table 8-1), to their 9 significant digits.
    np.testing.assert_allclose(CF_ROOTS, CF_BETA_L, rtol=0, atol=6e-9)
    np.testing.assert_allclose(CP_ROOTS, CP_BETA_L, rtol=0, atol=6e-9)


# --------------------------------------------------------------------------------------------
# Layout and API
# --------------------------------------------------------------------------------------------
@pytest.mark.parametrize("kind", KINDS)
def test_layout_matches_the_dof_definitions(kind):
    lay = layout(kind)
    names = NODE_DOFS[kind]
    assert lay.kind == kind
    assert lay.dof_names == names
    assert lay.dofs_per_node == len(names) and lay.n_dofs == 2 * len(names)
    assert lay.field == tuple(DOF_DEFINITIONS[n][0] for n in names)
    assert lay.derivative_order == tuple(DOF_DEFINITIONS[n][1] for n in names)
    assert lay.sign == tuple(DOF_DEFINITIONS[n][2] for n in names)
    assert [names[i] for i in lay.displacement_dofs] == ["u", "v", "w"]
    assert [names[i] for i in lay.angle_dofs] == ["phi", "theta_y", "theta_z"]
    expected_curv = ["phi_x", "kappa_y", "kappa_z"] if kind == "hermite5" else []
    assert [names[i] for i in lay.curvature_dofs] == expected_curv
    assert lay.element_field == lay.field * 2
    np.testing.assert_array_equal(lay.element_derivative_order, lay.derivative_order * 2)


def test_unknown_kind_is_a_config_error():
    with pytest.raises(ConfigError, match="hermite7"):
        layout("hermite7")
    with pytest.raises(ValueError):
        reference_matrices("hermite7")


def test_solid_circle_and_validation():
    p = BeamProperties.solid_circle(E, G, RHO, 0.01)
    assert p.A == pytest.approx(np.pi * 1e-4, rel=1e-15)
    assert p.Iy == p.Iz == pytest.approx(np.pi * 1e-8 / 4, rel=1e-15)
    assert p.J == p.Ip == pytest.approx(np.pi * 1e-8 / 2, rel=1e-15)
    with pytest.raises(ConfigError, match="Iz"):
        BeamProperties(E=E, G=G, rho=RHO, A=1.0, Iy=1.0, Iz=-1.0, J=1.0, Ip=1.0)
    with pytest.raises(ValueError):
        scale_factors("hermite3", p, [0.1, 0.0])


@pytest.mark.parametrize("kind", KINDS)
def test_reference_matrices_are_cached_and_read_only(kind):
    Mr, Kr = reference_matrices(kind)
    assert reference_matrices(kind)[0] is Mr
    n = layout(kind).n_dofs
    assert Mr.shape == Kr.shape == (n, n)
    with pytest.raises(ValueError):
        Mr[0, 0] = 1.0
    with pytest.raises(ValueError):
        Kr[0, 0] = 1.0


@pytest.mark.parametrize("kind", KINDS)
def test_shape_functions_are_the_nodal_basis(kind):
    # Truth: Hermite interpolation. For k below the number of nodal derivatives of a field,
    # d^k Nr_i/dxi^k at node j is sign_i if DOF i is (j, k) of that field, and 0 otherwise.
    lay = layout(kind)
    names = lay.dof_names * 2
    for component, field in FIELD_OF_COMPONENT.items():
        for k in range((FIELD_DEGREE[kind][field] + 1) // 2):
            rows = shape_functions(kind, [0.0, 1.0], derivative=k)[component]
            expected = np.zeros_like(rows)
            for i, name in enumerate(names):
                f, d, sign = DOF_DEFINITIONS[name]
                if f == field and d == k:
                    expected[i // lay.dofs_per_node, i] = sign
            np.testing.assert_allclose(rows, expected, atol=1e-13)


@pytest.mark.parametrize("kind", KINDS)
def test_scale_factors_and_matrices_are_vectorised(kind):
    L = np.array([[0.1, 0.2], [0.3, 0.45], [0.05, 1.3]])
    t, s = scale_factors(kind, STEEL_ROD, L)
    M, K = element_matrices(kind, STEEL_ROD, L)
    n = layout(kind).n_dofs
    assert t.shape == s.shape == (3, 2, n)
    assert M.shape == K.shape == (3, 2, n, n)
    for idx in np.ndindex(L.shape):
        t1, s1 = scale_factors(kind, STEEL_ROD, L[idx])
        M1, K1 = element_matrices(kind, STEEL_ROD, L[idx])
        np.testing.assert_array_equal(t[idx], t1)
        np.testing.assert_array_equal(s[idx], s1)
        np.testing.assert_array_equal(M[idx], M1)
        np.testing.assert_array_equal(K[idx], K1)


# --------------------------------------------------------------------------------------------
# 1, 2: natural frequencies
# --------------------------------------------------------------------------------------------
# Bounds on the relative discretisation error of bending modes 1..4, clamped-free. Measured
# (consistent mass, this beam): hermite3 with 8 elements 2.08e-6, 8.00e-5, 6.08e-4, 2.24e-3;
# hermite5 with 4 elements 4.67e-11, 8.07e-8, 5.34e-6, 3.10e-5. The bounds are ~2x these: a wrong
# matrix coefficient gives errors of 1e-3..1e-1. Rayleigh-Ritz (conforming elements, consistent
# mass) bounds the frequencies from above, so the error must also be positive.
CF_MESH = {"hermite3": 8, "hermite5": 4}
CF_BOUND = {"hermite3": (5e-6, 2e-4, 1.5e-3, 5e-3), "hermite5": (1e-10, 2e-7, 1.2e-5, 7e-5)}


@pytest.mark.parametrize("kind", KINDS)
def test_fields_are_uncoupled_and_the_spectrum_is_their_union(kind):
    n_el = CF_MESH[kind]
    M, K = assemble(kind, STEEL_ROD, LENGTH, n_el)
    lay = layout(kind)
    fields = np.array(lay.field * (n_el + 1))
    cross = fields[:, None] != fields[None, :]
    assert np.all(M[cross] == 0.0) and np.all(K[cross] == 0.0)
    fixed = {0: CLAMP}
    keep = kept_dofs(kind, n_el + 1, fixed)
    full = frequencies(M[np.ix_(keep, keep)], K[np.ix_(keep, keep)])
    union = np.sort(np.concatenate([
        field_frequencies(kind, STEEL_ROD, LENGTH, n_el, fixed, f)
        for f in ("axial", "bending_v", "bending_w", "torsion")
    ]))  # fmt: skip
    np.testing.assert_allclose(full[:20], union[:20], rtol=1e-9)


@pytest.mark.parametrize("kind", KINDS)
def test_clamped_free_bending_frequencies(kind):
    # Truth: Euler-Bernoulli clamped-free beam, f = (bL)^2/(2 pi L^2) sqrt(EI/(rho A)) with bL
    # the roots of cos bL cosh bL = -1 (Blevins, table 8-1). For the circle, the v and w planes
    # give equal pairs; they are separated by solving each (uncoupled) field on its own.
    fixed = {0: CLAMP}
    exact = bending_frequency(CF_ROOTS, E * STEEL_ROD.Iz, STEEL_ROD, LENGTH)
    fv = field_frequencies(kind, STEEL_ROD, LENGTH, CF_MESH[kind], fixed, "bending_v")[:4]
    fw = field_frequencies(kind, STEEL_ROD, LENGTH, CF_MESH[kind], fixed, "bending_w")[:4]
    np.testing.assert_allclose(fv, fw, rtol=1e-12)  # Iy = Iz: the planes pair up
    err = fv / exact - 1.0
    assert np.all(err > 0.0), err
    assert np.all(err < CF_BOUND[kind]), err


@pytest.mark.parametrize("kind", KINDS)
def test_bending_planes_use_their_own_second_moment(kind):
    # Truth: as above, the v plane with E Iz, the w plane with E Iy (here Iy = 2 Iz).
    fixed, n_el = {0: CLAMP}, CF_MESH[kind]
    fv = field_frequencies(kind, ODD_SECTION, LENGTH, n_el, fixed, "bending_v")[0]
    fw = field_frequencies(kind, ODD_SECTION, LENGTH, n_el, fixed, "bending_w")[0]
    ex_v = bending_frequency(CF_ROOTS[0], E * ODD_SECTION.Iz, ODD_SECTION, LENGTH)
    ex_w = bending_frequency(CF_ROOTS[0], E * ODD_SECTION.Iy, ODD_SECTION, LENGTH)
    assert fv == pytest.approx(ex_v, rel=CF_BOUND[kind][0])
    assert fw == pytest.approx(ex_w, rel=CF_BOUND[kind][0])


def linear_bar_frequency(c, length, n_el, mode=1):
    """Exact first frequencies of n linear consistent-mass elements, fixed-free, Hz.

    Truth: with K rows (EA/h)(-1, 2, -1) and M rows (rho A h/6)(1, 4, 1), the modes sin(j theta),
    theta = (2k-1) pi/(2n), give omega^2 = (6 c^2/h^2)(1 - cos theta)/(2 + cos theta) (the
    dispersion relation of the linear element, e.g. Hughes, The Finite Element Method, sec. 9.2).
    """
    h = length / n_el
    theta = (2 * mode - 1) * np.pi / (2 * n_el)
    return np.sqrt(6.0 * c**2 / h**2 * (1 - np.cos(theta)) / (2 + np.cos(theta))) / (2 * np.pi)


@pytest.mark.parametrize("kind", KINDS)
def test_clamped_free_axial_and_torsion_frequencies(kind):
    # Truth: the fixed-free bar, f1 = c/(4L) with c = sqrt(E/rho) (axial) and
    # c = sqrt(G J/(rho Ip)) = sqrt(G/rho) for the circle (torsion); and, for the linear
    # interpolations (u of both kinds, phi of hermite3), the exact discrete value above.
    n_el, fixed = CF_MESH[kind], {0: CLAMP}
    for field, c in (("axial", np.sqrt(E / RHO)), ("torsion", np.sqrt(G / RHO))):
        f1 = field_frequencies(kind, STEEL_ROD, LENGTH, n_el, fixed, field)[0]
        err = f1 / (c / (4 * LENGTH)) - 1.0
        if field == "axial" or kind == "hermite3":
            assert f1 == pytest.approx(linear_bar_frequency(c, LENGTH, n_el), rel=1e-12)
            # leading dispersion error theta^2/24 (theta = pi/(2n)): 1.6e-3 (n=8), 6.4e-3 (n=4)
            assert 0.0 < err < 1.05 * (np.pi / (2 * n_el)) ** 2 / 24
        else:
            # cubic Hermite torsion (hermite5), 4 elements: measured 4.4e-8 (h^6 convergence)
            assert 0.0 < err < 1e-7


@pytest.mark.parametrize("kind", KINDS)
def test_clamped_pinned_bending_frequencies(kind):
    # Truth: Euler-Bernoulli clamped-pinned beam, bL the roots of tan bL = tanh bL (Blevins,
    # table 8-1). At the pin v = w = 0 (and u = phi = 0); the slopes are free and, for hermite5,
    # so is the curvature: the zero moment is the natural boundary condition.
    # Measured relative errors: hermite3 (8 el.) 4.01e-5, 4.15e-4; hermite5 (4 el.) 1.88e-8,
    # 2.23e-6 (imposing kappa = 0 at the pin instead: 1.94e-8, 2.49e-6). Bounds ~2x.
    bound = {"hermite3": (8e-5, 8e-4), "hermite5": (4e-8, 5e-6)}[kind]
    n_el = CF_MESH[kind]
    fixed = {0: CLAMP, n_el: PIN}
    exact = bending_frequency(CP_ROOTS, E * STEEL_ROD.Iz, STEEL_ROD, LENGTH)
    for field in ("bending_v", "bending_w"):
        f = field_frequencies(kind, STEEL_ROD, LENGTH, n_el, fixed, field)[:2]
        err = f / exact - 1.0
        assert np.all(err > 0.0) and np.all(err < bound), err


# --------------------------------------------------------------------------------------------
# 4: order of convergence
# --------------------------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("kind", "meshes", "low", "high"),
    [
        # h^4: eigenvalue error O(h^(2(k+1-m))) with degree k = 3, strain order m = 2
        # (Strang & Fix, An Analysis of the Finite Element Method, sec. 6.3). Measured: 3.95
        # (pairwise 3.89, 3.97, 3.99).
        ("hermite3", (2, 4, 8, 16), 3.5, 4.5),
        # h^8 with k = 5. Meshes of 2..5 elements keep the error (1.2e-8 .. 7.8e-12) well above
        # the round-off of the first frequency (~1e-13). Measured: 8.02 (pairwise 8.01, 8.03,
        # 7.99); with 1..4 elements 7.50, the single element being pre-asymptotic (7.0).
        ("hermite5", (2, 3, 4, 5), 7.0, 9.0),
    ],
)
def test_order_of_convergence_of_the_first_frequency(kind, meshes, low, high):
    exact = bending_frequency(CF_ROOTS[0], E * STEEL_ROD.Iz, STEEL_ROD, LENGTH)
    errors = [
        field_frequencies(kind, STEEL_ROD, LENGTH, n, {0: CLAMP}, "bending_v")[0] / exact - 1.0
        for n in meshes
    ]
    assert np.all(np.array(errors) > 0.0), errors
    order = np.polyfit(np.log(LENGTH / np.array(meshes)), np.log(errors), 1)[0]
    assert low < order < high, (order, errors)


# --------------------------------------------------------------------------------------------
# 3: statics of the cantilever
# --------------------------------------------------------------------------------------------
@pytest.mark.parametrize("kind", KINDS)
def test_cantilever_tip_loads_are_exact(kind):
    # Truth: Euler-Bernoulli cantilever under a tip force P: v(x) = P x^2 (3L - x)/(6 EI), so
    # v(L) = P L^3/(3 EI), v'(L) = P L^2/(2 EI), v''(x) = P (L - x)/EI; bar u(x) = P x/(EA);
    # shaft phi(x) = T x/(G J). These are cubic or linear: in both element spaces, so the FE
    # solution is exact at all nodes (and in between).
    lay, p, n_el = layout(kind), ODD_SECTION, 3
    nd, nn = lay.dofs_per_node, n_el + 1
    _, K = assemble(kind, p, LENGTH, n_el)
    keep = kept_dofs(kind, nn, {0: CLAMP})
    Px, Py, Pz, T = 1.0e4, 300.0, -200.0, 50.0
    F = np.zeros(nn * nd)
    tip = (nn - 1) * nd
    for name, value in (("u", Px), ("v", Py), ("w", Pz), ("phi", T)):
        F[tip + lay.index(name)] = value
    q = np.zeros_like(F)
    q[keep] = np.linalg.solve(K[np.ix_(keep, keep)], F[keep])
    q = q.reshape(nn, nd)

    x = np.linspace(0.0, LENGTH, nn)
    EA, EIz, EIy, GJ = p.E * p.A, p.E * p.Iz, p.E * p.Iy, p.G * p.J
    L = LENGTH
    expected = {
        "u": Px * x / EA,
        "v": Py * x**2 * (3 * L - x) / (6 * EIz),
        "theta_z": Py * x * (2 * L - x) / (2 * EIz),  # v'
        "kappa_z": Py * (L - x) / EIz,  # v''
        "w": Pz * x**2 * (3 * L - x) / (6 * EIy),
        "theta_y": -Pz * x * (2 * L - x) / (2 * EIy),  # -w'
        "kappa_y": -Pz * (L - x) / EIy,  # -w''
        "phi": T * x / GJ,
        "phi_x": T / GJ * np.ones_like(x),
    }
    for name, value in expected.items():
        if name in lay.dof_names:
            got = q[:, lay.index(name)]
            np.testing.assert_allclose(got, value, rtol=1e-10, atol=1e-12 * np.abs(value).max())

    # the sign convention, spelled out: +Pz at the tip gives w > 0 and theta_y = -w' < 0
    q_z = np.zeros(nn * nd)
    Fz = np.zeros(nn * nd)
    Fz[tip + lay.index("w")] = 1.0e3
    q_z[keep] = np.linalg.solve(K[np.ix_(keep, keep)], Fz[keep])
    w_tip, theta_y_tip = q_z[tip + lay.index("w")], q_z[tip + lay.index("theta_y")]
    assert w_tip > 0.0 and theta_y_tip < 0.0
    assert w_tip == pytest.approx(1.0e3 * L**3 / (3 * EIy), rel=1e-10)
    assert theta_y_tip == pytest.approx(-1.0e3 * L**2 / (2 * EIy), rel=1e-10)


# --------------------------------------------------------------------------------------------
# 5: element properties
# --------------------------------------------------------------------------------------------
def rigid_body_vectors(kind, L):
    """Element vectors of the six rigid motions (analytic), columns: Tx, Ty, Tz, Rx, Ry, Rz.

    A small rotation a about y moves the axis point x by a e_y x (x e_x) = -a x e_z: w = -a x,
    theta_y = -w' = a. About z: v = a x, theta_z = v' = a. About x: phi = a. Curvatures are 0.
    """
    lay = layout(kind)
    R = np.zeros((lay.n_dofs, 6))
    for node, x in enumerate((0.0, L)):
        o = node * lay.dofs_per_node
        R[o + lay.index("u"), 0] = 1.0
        R[o + lay.index("v"), 1] = 1.0
        R[o + lay.index("w"), 2] = 1.0
        R[o + lay.index("phi"), 3] = 1.0
        R[o + lay.index("w"), 4] = -x
        R[o + lay.index("theta_y"), 4] = 1.0
        R[o + lay.index("v"), 5] = x
        R[o + lay.index("theta_z"), 5] = 1.0
    return R


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("L", [LENGTH, 0.07])
def test_element_symmetry_null_space_and_mass(kind, L):
    p = ODD_SECTION
    M, K = element_matrices(kind, p, L)
    n = layout(kind).n_dofs
    np.testing.assert_allclose(M, M.T, rtol=1e-15, atol=0)
    np.testing.assert_allclose(K, K.T, rtol=1e-15, atol=0)

    # Truth: a free element stores no strain energy in a rigid motion, and only then.
    R = rigid_body_vectors(kind, L)
    assert np.all(np.abs(K @ R) <= 1e-12 * (np.abs(K) @ np.abs(R)) + 1e-300)
    D = 1.0 / np.sqrt(np.diag(K))  # dimensionless equilibration for the rank
    Ks = D[:, None] * K * D
    assert np.linalg.matrix_rank(Ks, tol=1e-10 * np.abs(Ks).max()) == n - 6
    assert np.linalg.matrix_rank(reference_matrices(kind)[1], tol=1e-10) == n - 6
    _, _, Vt = np.linalg.svd(Ks)
    null = Vt[-6:].T
    assert np.max(sla.subspace_angles(null, R / D[:, None])) < 1e-8

    # Truth: constant curvature v'' = 1 (v = x^2/2) is not rigid: 2 U = int EIz dx = EIz L;
    # likewise w = x^2/2 with EIy. Both fields lie in either element space.
    lay = layout(kind)
    for v_or_w, slope, curv, sign, EI in (
        ("v", "theta_z", "kappa_z", 1.0, p.E * p.Iz), ("w", "theta_y", "kappa_y", -1.0, p.E * p.Iy),
    ):  # fmt: skip
        q = np.zeros(n)
        b = lay.dofs_per_node
        q[b + lay.index(v_or_w)] = L**2 / 2
        q[b + lay.index(slope)] = sign * L
        if curv in lay.dof_names:
            q[lay.index(curv)] = q[b + lay.index(curv)] = sign * 1.0
        assert q @ K @ q == pytest.approx(EI * L, rel=1e-12)  # > 0: K q != 0

    # Truth: mass positive definite; rigid translations carry the element mass rho A L, the
    # rotation about x the polar inertia rho Ip L, the rotation about z (no rotary inertia of
    # bending) int rho A x^2 dx = rho A L^3/3.
    np.linalg.cholesky(M)
    Dm = 1.0 / np.sqrt(np.diag(M))
    assert np.linalg.eigvalsh(Dm[:, None] * M * Dm).min() > 1e-8
    rigid_mass = np.einsum("ik,ij,jk->k", R, M, R)
    mass, polar = p.rho * p.A * L, p.rho * p.Ip * L
    np.testing.assert_allclose(rigid_mass[:4], [mass, mass, mass, polar], rtol=1e-13)
    np.testing.assert_allclose(rigid_mass[4:], [mass * L**2 / 3] * 2, rtol=1e-13)


# fmt: off
def hermite3_closed_form(p, L):
    """The 12-DOF space-frame element in closed form (Przemieniecki 1968, eqs. 5.116 and 11.42,
    rotary inertia of bending dropped). DOF per node: u, v, w, phi, theta_y, theta_z."""
    EA, GJ, EIy, EIz = p.E * p.A, p.G * p.J, p.E * p.Iy, p.E * p.Iz
    a, t = EA / L, GJ / L
    by1, by2, by3, by4 = 12 * EIy / L**3, 6 * EIy / L**2, 4 * EIy / L, 2 * EIy / L
    bz1, bz2, bz3, bz4 = 12 * EIz / L**3, 6 * EIz / L**2, 4 * EIz / L, 2 * EIz / L
    K = np.array([
        # u_a   v_a   w_a   phi_a  thy_a  thz_a   u_b   v_b   w_b   phi_b  thy_b  thz_b
        [ a,    0,    0,    0,     0,     0,     -a,    0,    0,    0,     0,     0  ],
        [ 0,    bz1,  0,    0,     0,     bz2,    0,   -bz1,  0,    0,     0,     bz2],
        [ 0,    0,    by1,  0,    -by2,   0,      0,    0,   -by1,  0,    -by2,   0  ],
        [ 0,    0,    0,    t,     0,     0,      0,    0,    0,   -t,     0,     0  ],
        [ 0,    0,   -by2,  0,     by3,   0,      0,    0,    by2,  0,     by4,   0  ],
        [ 0,    bz2,  0,    0,     0,     bz3,    0,   -bz2,  0,    0,     0,     bz4],
        [-a,    0,    0,    0,     0,     0,      a,    0,    0,    0,     0,     0  ],
        [ 0,   -bz1,  0,    0,     0,    -bz2,    0,    bz1,  0,    0,     0,    -bz2],
        [ 0,    0,   -by1,  0,     by2,   0,      0,    0,    by1,  0,     by2,   0  ],
        [ 0,    0,    0,   -t,     0,     0,      0,    0,    0,    t,     0,     0  ],
        [ 0,    0,   -by2,  0,     by4,   0,      0,    0,    by2,  0,     by3,   0  ],
        [ 0,    bz2,  0,    0,     0,     bz4,    0,   -bz2,  0,    0,     0,     bz3],
    ])
    # consistent mass: axial and torsion linear, bending cubic; indices into the 12 DOF
    m_bar = np.array([[2, 1],
                      [1, 2]]) / 6
    m_beam = np.array([[156,    22 * L,   54,    -13 * L  ],
                       [22 * L,  4 * L**2, 13 * L,  -3 * L**2],
                       [54,     13 * L,   156,   -22 * L  ],
                       [-13 * L, -3 * L**2, -22 * L, 4 * L**2]]) / 420
    flip = np.diag([1, -1, 1, -1])  # theta_y = -w': the slope terms of the w plane change sign
    M = np.zeros((12, 12))
    for idx, block in (
        ([0, 6],        p.rho * p.A * L * m_bar),               # u_a, u_b
        ([3, 9],        p.rho * p.Ip * L * m_bar),              # phi_a, phi_b
        ([1, 5, 7, 11], p.rho * p.A * L * m_beam),              # v_a, thz_a, v_b, thz_b
        ([2, 4, 8, 10], p.rho * p.A * L * flip @ m_beam @ flip),  # w_a, thy_a, w_b, thy_b
    ):
        M[np.ix_(idx, idx)] = block
    return M, K
# fmt: on


@pytest.mark.parametrize("L", [LENGTH, 0.07])
def test_hermite3_matches_the_closed_form(L):
    # Truth: the textbook space-frame matrices (Przemieniecki), with theta_y = -w'.
    M, K = element_matrices("hermite3", ODD_SECTION, L)
    M0, K0 = hermite3_closed_form(ODD_SECTION, L)
    scale_k = np.sqrt(np.outer(np.diag(K0), np.diag(K0)))
    scale_m = np.sqrt(np.outer(np.diag(M0), np.diag(M0)))
    assert np.all(np.abs(K - K0) <= 1e-13 * scale_k)
    assert np.all(np.abs(M - M0) <= 1e-13 * scale_m)


# --------------------------------------------------------------------------------------------
# 6: the scaling equals a direct integration at the physical length
# --------------------------------------------------------------------------------------------
def physical_shape_functions(kind, L):
    """Monomial coefficients (in x, not xi) of the physical shape functions, one row per DOF.

    Built independently of the module: for each field, the polynomial of its degree whose
    nodal functionals (values and derivatives at x = 0 and x = L) are the identity.
    """
    names = NODE_DOFS[kind] * 2
    coeffs = np.zeros((len(names), 6))
    for field, degree in FIELD_DEGREE[kind].items():
        dofs = [i for i, n in enumerate(names) if DOF_DEFINITIONS[n][0] == field]
        C = np.zeros((len(dofs), degree + 1))
        for r, i in enumerate(dofs):
            _, d, sign = DOF_DEFINITIONS[names[i]]
            x = 0.0 if i < len(names) // 2 else L
            for k in range(degree + 1):
                C[r, k] = sign * npoly.polyval(x, npoly.polyder(np.eye(degree + 1)[k], d))
        coeffs[dofs, : degree + 1] = np.linalg.inv(C).T
    return coeffs


def direct_matrices(kind, p, L):
    """M and K by 8-point Gauss-Legendre quadrature on [0, L] with physical shape functions."""
    names = NODE_DOFS[kind] * 2
    coeffs = physical_shape_functions(kind, L)
    xg, wg = np.polynomial.legendre.leggauss(8)
    x, w = 0.5 * L * (xg + 1), 0.5 * L * wg
    fields = np.array([DOF_DEFINITIONS[n][0] for n in names])
    M, K = np.zeros((len(names),) * 2), np.zeros((len(names),) * 2)
    inertia = {"axial": p.rho * p.A, "bending_v": p.rho * p.A, "bending_w": p.rho * p.A,
               "torsion": p.rho * p.Ip}  # fmt: skip
    rigidity = {"axial": (p.E * p.A, 1), "bending_v": (p.E * p.Iz, 2),
                "bending_w": (p.E * p.Iy, 2), "torsion": (p.G * p.J, 1)}  # fmt: skip
    for field, m in inertia.items():
        sel = fields == field
        N = np.where(sel[:, None], npoly.polyval(x, coeffs.T), 0.0)
        k, order = rigidity[field]
        B = np.where(sel[:, None], npoly.polyval(x, npoly.polyder(coeffs.T, order)), 0.0)
        M += m * (N * w) @ N.T
        K += k * (B * w) @ B.T
    return M, K


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("L", [0.3, 0.045, 1.7])
def test_scaled_matrices_equal_direct_integration(kind, L):
    M, K = element_matrices(kind, STEEL_ROD, L)
    M0, K0 = direct_matrices(kind, STEEL_ROD, L)
    # entry-wise, against the Cauchy-Schwarz scale sqrt(A_ii A_jj) of each entry
    assert np.all(np.abs(M - M0) <= 1e-12 * np.sqrt(np.outer(np.diag(M0), np.diag(M0))))
    assert np.all(np.abs(K - K0) <= 1e-12 * np.sqrt(np.outer(np.diag(K0), np.diag(K0))))


# --------------------------------------------------------------------------------------------
# 7: recovery of fields and strains
# --------------------------------------------------------------------------------------------
@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("L", [0.3, 0.05])
def test_strain_recovery_of_polynomial_fields(kind, L):
    # Truth: a field in the element space is interpolated exactly, so its recovered values and
    # derivatives equal the analytic ones at every point.
    rng = np.random.default_rng(7)
    lay = layout(kind)
    polys = {}  # field -> monomial coefficients in x, each term of size ~1e-3 over the element
    for field, degree in FIELD_DEGREE[kind].items():
        polys[field] = rng.uniform(-1, 1, degree + 1) * 1e-3 / L ** np.arange(degree + 1)
    q = np.zeros(lay.n_dofs)
    for i, name in enumerate(lay.dof_names * 2):
        field, d, sign = DOF_DEFINITIONS[name]
        x = 0.0 if i < lay.dofs_per_node else L
        q[i] = sign * npoly.polyval(x, npoly.polyder(polys[field], d))

    xi = np.linspace(0.0, 1.0, 11)
    x = xi * L
    B = strain_recovery(kind, xi)
    for quantity, field, order in (
        ("axial_strain", "axial", 1), ("curvature_v", "bending_v", 2),
        ("curvature_w", "bending_w", 2), ("twist_rate", "torsion", 1),
    ):  # fmt: skip
        assert B[quantity].shape == (xi.size, lay.n_dofs)
        got = B[quantity] @ (recovery_scale(kind, quantity, L) * q)
        exact = npoly.polyval(x, npoly.polyder(polys[field], order))
        np.testing.assert_allclose(got, exact, rtol=1e-11, atol=1e-11 * np.abs(exact).max())
    for k in range(3):
        rows = shape_functions(kind, xi, derivative=k)
        for component, field in FIELD_OF_COMPONENT.items():
            got = rows[component] @ (recovery_scale(kind, k, L) * q)
            exact = npoly.polyval(x, npoly.polyder(polys[field], k))
            np.testing.assert_allclose(got, exact, rtol=1e-11, atol=1e-14 / L**k)
