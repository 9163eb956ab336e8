"""Geometric (stress) stiffness of the links: ``model.geometric_stiffness``.

Truths, and why each tolerance is that size:

* the element: the textbook consistent geometric matrix of the cubic beam (Przemieniecki,
  *Theory of Matrix Structural Analysis*, 1968, eq. 15.43), to round-off; and, for both
  elements, the energy ½ P ∫ v′² dx of a field the element reproduces exactly (v = x³), to
  round-off;
* the Euler load of a clamped-pinned column, P_cr = (4.4934 / L)² EI = 20.19 EI/L²
  (= 2.046 π² EI/L², the root of tan kL = kL; Timoshenko & Gere, *Theory of Elastic
  Stability*, 1961, §2.5), where the first frequency falls to zero. The tolerances are the
  discretisation errors of the meshes used, measured and halved in the mesh (hermite5, 4
  elements: 1.2e-7; hermite3, 16 elements: 8.6e-6, falling as h⁴);
* the first frequency of the column under compression and tension: the root of the
  beam-column characteristic equation a tan(bL) = b tanh(aL) (EI w'''' − P w'' − ρA ω² w = 0
  with w = w′ = 0 at x = 0 and w = w″ = 0 at x = L; e.g. Bokaian, J. Sound Vib. 126 (1988)
  49–65). Compared as (ω²_FE − ω²) / ω²(P = 0): the mesh's error of the unloaded column
  (4e-8 for hermite5 × 4) grows to 1.3e-6 at P = 2 P_cr in tension;
* OpenSees' ``PDelta`` transformation (a linear-prestress analysis, independent code), on the
  column and on the robot at a fixed pose: OpenSees' P-Δ geometric stiffness is exact only as
  its mesh is refined (error ∝ 1/n², measured), so OpenSees is run at two meshes and
  Richardson-extrapolated; the tolerances are the residual of that extrapolation (measured
  ≤ 2e-3 of the prestress effect) with a factor 2.5 of margin.
"""

import copy

import numpy as np
import pytest
import scipy.linalg
import scipy.optimize

import elastokin
from elastokin.fe.arrow import lower_band
from elastokin.fe.assembly import link_model
from elastokin.fe.elements import BeamProperties, element_matrices, layout
from elastokin.fe.geometric import geometric_matrix
from elastokin.model.joints import JointStiffness
from elastokin.solve import case as solver
from elastokin.solve.modal import natural_frequencies
from elastokin.solve.newmark import Rayleigh
from elastokin.solve.prestress import static_axial_forces

REFERENCE = "config/reference.yaml"
PROPS = BeamProperties.solid_circle(E=206e9, G=70e9, rho=7850.0, radius=0.02)
EI, RHO_A = PROPS.E * PROPS.Iz, PROPS.rho * PROPS.A
LENGTH = 0.5
#: The clamped-pinned Euler load, (kL)² EI/L² with kL the first root of tan kL = kL.
P_CR = 4.493409457909064**2 * EI / LENGTH**2


# --- the element -------------------------------------------------------------------------

def test_hermite3_geometric_matrix_is_the_textbook_one():
    # Przemieniecki eq. 15.43: P/L [6/5, L/10, -6/5, L/10; ., 2L²/15, -L/10, -L²/30; ...]
    P, L = -1234.5, 0.37
    KG = geometric_matrix("hermite3", P, L)
    v = [1, 5, 7, 11]                       # v_a, theta_z,a, v_b, theta_z,b
    textbook = P / L * np.array([[6 / 5, L / 10, -6 / 5, L / 10],
                                 [L / 10, 2 * L**2 / 15, -L / 10, -L**2 / 30],
                                 [-6 / 5, -L / 10, 6 / 5, -L / 10],
                                 [L / 10, -L**2 / 30, -L / 10, 2 * L**2 / 15]])
    assert np.allclose(KG[np.ix_(v, v)], textbook, rtol=1e-14, atol=0)
    w = [2, 4, 8, 10]                       # theta_y = -w': the slope columns change sign
    sign = np.diag([1, -1, 1, -1])
    assert np.allclose(KG[np.ix_(w, w)], sign @ textbook @ sign, rtol=1e-14, atol=0)
    axial_torsion = [0, 3, 6, 9]
    assert not KG[axial_torsion].any()


@pytest.mark.parametrize("kind", ["hermite5", "hermite3"])
def test_geometric_energy_of_a_field_the_element_reproduces(kind):
    # v = w = x³ on [0, L]: ½ qᵀ K_G q = ½ P ∫ (v′² + w′²) dx = P · 9 L⁵ / 5 exactly
    P, L = 321.0, 0.8
    lay = layout(kind)
    q = np.zeros(lay.n_dofs)
    values = {"v": lambda x: x**3, "theta_z": lambda x: 3 * x**2, "kappa_z": lambda x: 6 * x,
              "w": lambda x: x**3, "theta_y": lambda x: -3 * x**2, "kappa_y": lambda x: -6 * x}
    for node, x in enumerate((0.0, L)):
        for name, f in values.items():
            if name in lay.dof_names:
                q[node * lay.dofs_per_node + lay.index(name)] = f(x)
    energy = 0.5 * q @ geometric_matrix(kind, P, L) @ q
    assert energy == pytest.approx(P * 9 * L**5 / 5, rel=1e-13)


@pytest.mark.parametrize("kind, n", [("hermite3", 1), ("hermite3", 16), ("hermite5", 3),
                                     ("hermite5", 64)])
@pytest.mark.parametrize("joints", [JointStiffness(), JointStiffness(
    clamp_translation=1e7, clamp_rotation=1e5, spherical_translation=1e8)])
def test_geometric_tables_weighted_give_the_assembled_element_matrices(kind, n, joints):
    # The tables hold K_G = Σ_e P_e Σ_p L_e^p G_{e,p} as rows weighted by P_e L_e^p; the same
    # matrix assembled from the element formula (geometric_matrix, Eq. of elastokin.fe.geometric)
    # at unequal lengths and forces, in the layout the rows use, must agree to round-off.
    link = link_model(kind, n, PROPS, joints=joints)
    tables, dpn, N = link.geometric, link.dofs_per_node, link.n_dof
    rng = np.random.default_rng(n)
    L, P = rng.uniform(0.05, 0.3, n), rng.uniform(-5e4, 5e4, n)
    K = np.zeros((N, N))
    for e in range(n):
        i = slice(e * dpn, (e + 2) * dpn)
        K[i, i] += geometric_matrix(kind, P[e], L[e])
    f, c, w = link.free, link.tip, link.tables.w
    expected = np.concatenate([lower_band(K[np.ix_(f, f)], w).ravel(), K[np.ix_(f, c)].ravel(),
                               K[np.ix_(c, c)].ravel()])
    weights = (P[:, None] * L[:, None] ** tables.powers[None, :]).ravel()
    assert tables.stack.shape == (n * tables.powers.size, expected.size)
    np.testing.assert_allclose(weights @ tables.stack, expected, rtol=0,
                               atol=1e-12 * np.abs(expected).max())


# --- the Euler column ----------------------------------------------------------------------

def _column(kind, n, P):
    """(K_e + K_G, M) of a clamped-pinned column on its free DOF, with elastokin's own
    elements and link model (clamped at node 0, tip displacement and curvature held)."""
    link = link_model(kind, n, PROPS)
    dpn, N = link.dofs_per_node, link.n_dof
    K, M = np.zeros((N, N)), np.zeros((N, N))
    Me, Ke = element_matrices(kind, PROPS, LENGTH / n)
    Ke = Ke + geometric_matrix(kind, P, LENGTH / n)
    for e in range(n):
        i = slice(e * dpn, (e + 2) * dpn)
        K[i, i] += Ke
        M[i, i] += Me
    f = link.free
    return K[np.ix_(f, f)], M[np.ix_(f, f)]


def _omega2(kind, n, P):
    K, M = _column(kind, n, P)
    return scipy.linalg.eigh(K, M, eigvals_only=True, subset_by_index=[0, 0])[0]


def _beam_column_omega(P):
    """First circular frequency of the clamped-pinned beam-column: a tan(bL) = b tanh(aL),
    a² = τ + √(τ² + μ), b² = −τ + √(τ² + μ), τ = P/2EI, μ = ρA ω²/EI (written without poles)."""
    tau = P / (2 * EI)

    def h(w):
        r = np.sqrt(tau**2 + RHO_A * w**2 / EI)
        a, b = np.sqrt(tau + r), np.sqrt(r - tau)
        return np.sin(b * LENGTH) * np.cosh(a * LENGTH) \
            - b * np.sinh(a * LENGTH) / a * np.cos(b * LENGTH)

    grid = np.linspace(1.0, 2e4, 20001)
    i = np.flatnonzero(np.diff(np.sign(h(grid))))[0]
    return scipy.optimize.brentq(h, grid[i], grid[i + 1], xtol=1e-13, rtol=1e-15)


@pytest.mark.parametrize("kind, n, tol", [("hermite5", 4, 1e-6), ("hermite3", 16, 2e-5),
                                          ("hermite3", 8, 3e-4)])
def test_first_frequency_falls_to_zero_at_the_euler_load(kind, n, tol):
    K0, _ = _column(kind, n, 0.0)
    G = _column(kind, n, -1.0)[0] - K0               # K_G of a unit compression
    mu = scipy.linalg.eigh(-G, K0, eigvals_only=True)  # μ = 1/P of the buckling pencil
    P_star = 1.0 / mu.max()
    assert P_star / P_CR - 1 == pytest.approx(0.0, abs=tol)
    w0 = _omega2(kind, n, 0.0)
    assert abs(_omega2(kind, n, -P_star)) <= 1e-7 * w0      # f1 = 0 there (round-off)
    assert _omega2(kind, n, -1.001 * P_star) < 0             # and beyond it: unstable
    # near the Euler load ω² falls linearly: a line through 0.95 … 0.99 P_cr meets zero at it
    ratios = np.linspace(0.95, 0.99, 5)
    slope, intercept = np.polyfit(ratios, [_omega2(kind, n, -r * P_CR) / w0 for r in ratios], 1)
    assert -intercept / slope == pytest.approx(1.0, abs=1e-3 + tol)


@pytest.mark.parametrize("ratio", [-0.99, -0.9, -0.5, 0.0, 0.5, 1.0, 2.0])
def test_first_frequency_under_compression_and_tension_is_the_beam_columns(ratio):
    P = ratio * P_CR
    w0 = _beam_column_omega(0.0) ** 2
    exact = _beam_column_omega(P) ** 2
    assert (_omega2("hermite5", 4, P) - exact) / w0 == pytest.approx(0.0, abs=5e-6)
    if ratio > 0:
        assert exact > w0                                    # tension raises the frequency


# --- against OpenSees --------------------------------------------------------------------

def _richardson(coarse, fine):
    """The limit of an O(1/n²) sequence from meshes n and 2n."""
    return fine + (fine - coarse) / 3.0


@pytest.mark.parametrize("ratio", [-0.9, -0.5, 0.5, 2.0])
def test_column_matches_opensees_pdelta(ratio):
    opensees = pytest.importorskip("elastokin.validation.opensees_options")
    E, G, rho, r = PROPS.E, PROPS.G, PROPS.rho, 0.02
    P = ratio * P_CR
    f_os = _richardson(*(opensees.column_frequencies(E, G, rho, r, LENGTH, P, n)[0]
                         for n in (32, 64)))
    f0_os = opensees.column_frequencies(E, G, rho, r, LENGTH, 0.0, 64)[0]
    f_ek = np.sqrt(_omega2("hermite5", 4, P)) / (2 * np.pi)
    f0_ek = np.sqrt(_omega2("hermite5", 4, 0.0)) / (2 * np.pi)
    # the prestress effect f/f0 - 1, elastokin's against OpenSees' extrapolated
    assert (f_ek / f0_ek - 1) == pytest.approx(f_os / f0_os - 1, rel=5e-3)


def _pose_case(gravity_scale, geometric):
    from elastokin.validation.poses import case_at_pose

    settings = copy.deepcopy(case_at_pose(0.0, 0.02, "hermite5", 4).settings)
    settings["gravity"] = [0.0, 0.0, -9.80665 * gravity_scale]
    if geometric:
        settings["model"] = {"geometric_stiffness": True}
    return elastokin.model.config.build_case(settings)


def _frequencies_at_pose(case, n_modes):
    from elastokin.validation.elastokin_side import elastokin_at_pose

    asm = elastokin_at_pose(case)[0]
    M, K = asm.banded_matrices(0)
    return natural_frequencies(K, M, n_modes)


@pytest.mark.filterwarnings("ignore::elastokin.errors.ConfigWarning")
def test_robot_at_a_pose_matches_opensees_pdelta():
    # gravity × 1000 makes the prestress effect ~1 % on the link modes (at 1 g it is ~1e-5,
    # below what the comparison resolves); the structure is linear, so only the scale changes
    opensees = pytest.importorskip("elastokin.validation.opensees_options")
    from elastokin.validation.opensees_model import (
        OpenSeesRobot,
        pose_structure,
        single_threaded_blas,
    )

    n_modes = 8
    effect_ek = (_frequencies_at_pose(_pose_case(1000, True), n_modes)
                 / _frequencies_at_pose(_pose_case(1000, False), n_modes) - 1)
    structure = pose_structure(_pose_case(1000, False))
    with single_threaded_blas():
        effect_os = [opensees.prestressed_robot_frequencies(structure, n, n_modes)
                     / OpenSeesRobot(structure, n).frequencies(n_modes) - 1 for n in (16, 32)]
    effect_os = _richardson(*effect_os)
    # mode 3 moves by 8e-6 only, below the baseline meshes' difference: left out
    modes = [0, 1, 3, 4, 5, 6, 7]
    assert np.all(np.abs(effect_ek[modes]) > 2e-5)
    assert effect_ek[modes] == pytest.approx(effect_os[modes], rel=5e-3)


# --- the axial forces and the robot's dynamics ---------------------------------------------

@pytest.mark.filterwarnings("ignore::elastokin.errors.ConfigWarning")
def test_static_axial_forces_balance_the_links_own_weight():
    # statics of a bar: N_{e+1} − N_e = −q L_e with q = ρA g·e the axial load per length
    case = _pose_case(1.0, False)
    poses = solver.nominal_motion(case, np.array([0.0]))
    kin = solver.limb_kinematics(case, poses)[0]
    asm = solver.build_assembler(case, poses, kin)
    P = static_axial_forces(asm)[0]                                  # (n_l, n_e)
    q = RHO_A * (kin.direction[0] @ case.mechanism.gravity)          # (n_l,)
    Le = asm.structure.element_length[0]
    assert np.allclose(np.diff(P, axis=-1), -(q * Le)[:, None], rtol=1e-9,
                       atol=1e-9 * np.abs(P).max())


def _trajectory(overrides, gravity_scale):
    settings = elastokin.model.settings.apply_overrides(
        elastokin.model.settings.read_settings(REFERENCE),
        ["trajectory.duration=0.04", "model.geometric_stiffness=true", *overrides])
    settings["gravity"] = [0.0, 0.0, -9.80665 * gravity_scale]
    case = elastokin.model.config.build_case(settings)
    n_steps = case.integration.n_steps(case.trajectory.duration)
    time = case.integration.time_step * np.arange(n_steps + 1)
    poses = solver.nominal_motion(case, time)
    asm = solver.build_assembler(case, poses, solver.limb_kinematics(case, poses)[0])
    return case, asm, n_steps


@pytest.mark.filterwarnings("ignore::elastokin.errors.ConfigWarning")
@pytest.mark.parametrize("overrides", [(), ("discretization.element=hermite3",)])
def test_compiled_trajectory_with_geometric_stiffness_equals_the_step_by_step_path(
        overrides, compiled_vs_step_by_step):
    # truth: the step-by-step Newmark path and the vectorised energy balance (test_compiled.py),
    # here with K_G(t) in both; gravity × 300 so that K_G is not negligible
    case, asm, _ = _trajectory(overrides, 300.0)
    assert asm.axial_force is not None and np.abs(asm.axial_force).max() > 1e4
    _, _, got = compiled_vs_step_by_step(case, asm, Rayleigh(3.0, 2e-5))
    scale = np.abs(got.kinetic + got.strain).max()
    # the equations of motion hold with K = K_e + K_G (round-off) after the start (whose
    # acceleration is the quasi-static state's, not the equation's), and the energy balances
    assert got.equation_residual[1:].max() < 1e-9
    assert np.abs(got.residual).max() < 1e-6 * scale


@pytest.mark.filterwarnings("ignore::elastokin.errors.ConfigWarning")
def test_the_default_is_todays_model():
    case = elastokin.load_case(REFERENCE)
    assert case.model.geometric_stiffness is False and "model" not in case.settings
    time = np.array([0.0, 0.1])
    poses = solver.nominal_motion(case, time)
    asm = solver.build_assembler(case, poses, solver.limb_kinematics(case, poses)[0])
    assert asm.axial_force is None
    # zero axial forces add nothing: the same matrices as the elastic assembler, exactly
    zero = solver.SystemAssembler(asm.link, asm.structure, np.zeros((2, 5, 4)))
    for k in range(2):
        for a, b in zip(asm.banded_matrices(k), zero.banded_matrices(k)):
            assert np.array_equal(a.band, b.band) and np.array_equal(a.head, b.head)
