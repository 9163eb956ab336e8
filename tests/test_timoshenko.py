"""Shear-deformable (Timoshenko) links: ``model.shear_deformation``.

Truths, and why each tolerance is that size:

* the element: its stiffness and consistent mass integrated here, independently of the code's
  tables, from the interdependent (IIE) shape functions of Reddy (1997), eqs. (23)-(24),
  with the energies of Timoshenko theory; to round-off (1e-13);
* the simply supported Timoshenko beam: the exact frequency equation of mode n,
  det[[κGA k² − ρAω², −κGA k], [−κGA k, EI k² + κGA − ρIω²]] = 0, k = nπ/L (Han, Benaroya &
  Wei, J. Sound Vib. 225 (1999) 935-988, §4). The FE frequencies lie above it by the
  discretisation error (64 elements: ≤ 3.4e-4 for mode 3 of the stubby beam, 2e-6 slender,
  measured). For the stubby beam it falls as h² (observed order 2.00 ± 0.01), and the
  order-2 Richardson extrapolation of 32 and 64 elements meets the exact values to 1e-6
  (its residual, measured ≤ 4e-7);
* the same beam, slender (L/r = 200): Timoshenko within 1.5e-3 of Euler-Bernoulli's
  ω = k² √(EI/ρA) (modes 1-3), on the first-order law ω/ω_EB = 1 − (k r_g)² (1 + E/κG)/2
  to 5e-6 (its second-order remainder, 2.7e-6 for mode 3); stubby (L/r = 10): 4.9 % below Euler-Bernoulli,
  the first-order law to 1e-2;
* OpenSees' ``ElasticTimoshenkoBeam`` (the same classical element, independent code) on the
  robot at a fixed pose: frequencies to 1e-9 (round-off of two eigen solutions of the same
  discrete model, measured ≤ 1e-10).
"""

import copy

import numpy as np
import pytest
import scipy.linalg

from elastokin.errors import ConfigError
from elastokin.fe.elements import BeamProperties, element_matrices
from elastokin.fe.timoshenko import cowper_coefficient, timoshenko_matrices
from elastokin.model.config import build_case
from elastokin.model.settings import apply_overrides, read_settings

PROPS = BeamProperties.solid_circle(E=206e9, G=70e9, rho=7850.0, radius=0.02)
KAPPA = cowper_coefficient(0.28)
EI, RHO_A, RHO_I = PROPS.E * PROPS.Iz, PROPS.rho * PROPS.A, PROPS.rho * PROPS.Iz
KGA = KAPPA * PROPS.G * PROPS.A
V_PLANE = [1, 5, 7, 11]              # v_a, θ_z,a, v_b, θ_z,b of the hermite3 DOF order


def _iie(L, xi):
    """Reddy's interdependent shape functions of v and θ and their x-derivatives, rows
    (v_a, θ_a, v_b, θ_b), at points xi."""
    phi = 12 * EI / (KGA * L**2)
    mu = 1 / (1 + phi)
    x = xi
    Nv = mu * np.array([1 - 3 * x**2 + 2 * x**3 + phi * (1 - x),
                        L * (x - 2 * x**2 + x**3 + phi * (x - x**2) / 2),
                        3 * x**2 - 2 * x**3 + phi * x,
                        L * (-x**2 + x**3 + phi * (x**2 - x) / 2)])
    dNv = mu * np.array([-6 * x + 6 * x**2 - phi,
                         L * (1 - 4 * x + 3 * x**2 + phi * (1 - 2 * x) / 2),
                         6 * x - 6 * x**2 + phi,
                         L * (-2 * x + 3 * x**2 + phi * (2 * x - 1) / 2)]) / L
    Nt = mu * np.array([6 * (x**2 - x) / L, 1 - 4 * x + 3 * x**2 + phi * (1 - x),
                        6 * (x - x**2) / L, -2 * x + 3 * x**2 + phi * x])
    dNt = mu * np.array([6 * (2 * x - 1) / L, -4 + 6 * x - phi,
                         6 * (1 - 2 * x) / L, -2 + 6 * x + phi]) / L
    return Nv, dNv, Nt, dNt


def test_element_is_the_integral_of_the_interdependent_shape_functions():
    L = 0.07
    g, w = np.polynomial.legendre.leggauss(6)
    xi, w = (g + 1) / 2, w / 2 * L
    Nv, dNv, Nt, dNt = _iie(L, xi)
    K = EI * (dNt * w) @ dNt.T + KGA * ((dNv - Nt) * w) @ (dNv - Nt).T
    M = RHO_A * (Nv * w) @ Nv.T + RHO_I * (Nt * w) @ Nt.T
    M_code, K_code = timoshenko_matrices(PROPS, KAPPA, L)
    assert np.allclose(K_code[np.ix_(V_PLANE, V_PLANE)], K, rtol=0, atol=1e-13 * abs(K).max())
    assert np.allclose(M_code[np.ix_(V_PLANE, V_PLANE)], M, rtol=0, atol=1e-13 * abs(M).max())
    # the x-z plane: θ_y = −w′, the rotation rows and columns change sign
    sign = np.diag([1, -1, 1, -1])
    W = [2, 4, 8, 10]
    assert np.allclose(K_code[np.ix_(W, W)], sign @ K @ sign, rtol=0, atol=1e-13 * abs(K).max())
    # axial and torsion: the hermite3 element's
    Me, Ke = element_matrices("hermite3", PROPS, L)
    assert np.array_equal(M_code[np.ix_([0, 6], [0, 6])], Me[np.ix_([0, 6], [0, 6])])
    at = [0, 3, 6, 9]
    assert np.array_equal(K_code[np.ix_(at, at)], Ke[np.ix_(at, at)])


def _exact_simply_supported(L, n):
    """The bending branch of Timoshenko's simply supported beam, mode n, rad/s."""
    k = n * np.pi / L
    # (κGA k² − ρAω²)(EI k² + κGA − ρIω²) − (κGA k)² = 0, quadratic in ω²
    a = RHO_A * RHO_I
    b = -(RHO_A * (EI * k**2 + KGA) + RHO_I * KGA * k**2)
    c = KGA * k**2 * (EI * k**2 + KGA) - (KGA * k) ** 2
    return np.sqrt((-b - np.sqrt(b * b - 4 * a * c)) / (2 * a))


def _fe_simply_supported(L, n_el, n_modes):
    Le = L / n_el
    M_e, K_e = timoshenko_matrices(PROPS, KAPPA, Le)
    M_e, K_e = M_e[np.ix_(V_PLANE, V_PLANE)], K_e[np.ix_(V_PLANE, V_PLANE)]
    N = 2 * (n_el + 1)
    M, K = np.zeros((N, N)), np.zeros((N, N))
    for e in range(n_el):
        i = slice(2 * e, 2 * e + 4)
        M[i, i] += M_e
        K[i, i] += K_e
    free = np.setdiff1d(np.arange(N), [0, N - 2])        # v = 0 at both ends, θ free
    w2 = scipy.linalg.eigh(K[np.ix_(free, free)], M[np.ix_(free, free)], eigvals_only=True,
                           subset_by_index=[0, n_modes - 1])
    return np.sqrt(w2)


@pytest.mark.parametrize("slenderness", [10.0, 200.0])
def test_simply_supported_frequencies_are_timoshenkos(slenderness):
    L = slenderness * 0.02
    exact = np.array([_exact_simply_supported(L, n) for n in (1, 2, 3)])
    f32, f64 = _fe_simply_supported(L, 32, 3), _fe_simply_supported(L, 64, 3)
    # the discretisation error of 64 elements (measured: ≤ 3.4e-4 for mode 3 of the stubby
    # beam, 2e-6 for the slender one), falling with the mesh, from above (the FE is stiffer)
    assert np.all(f64 > exact) and np.all(f64 < f32)
    assert f64 == pytest.approx(exact, rel=4e-4)
    k = np.arange(1, 4) * np.pi / L
    euler = k**2 * np.sqrt(EI / RHO_A)
    # first order in (k r_g)²: ω/ω_EB = 1 − (k r_g)² (1 + E/κG)/2 (rotary inertia + shear)
    first_order = 1 - (k**2 * PROPS.Iz / PROPS.A) * (1 + PROPS.E / (KAPPA * PROPS.G)) / 2
    if slenderness > 100:
        assert f64 == pytest.approx(exact, rel=3e-6)
        # slender: Euler-Bernoulli to 1.2e-3 (mode 3), the first-order law to its remainder
        assert exact / euler == pytest.approx(1.0, abs=1.5e-3)
        assert exact / euler == pytest.approx(first_order, abs=5e-6)
    else:
        # the stubby beam: the error falls as h² (the consistent mass of the IIE is not the
        # exact dynamic interpolation), so the order-2 Richardson extrapolation of 32 and 64
        # elements meets the exact frequencies to its residual (measured ≤ 4e-7)
        order = np.log2((f32 - exact) / (f64 - exact))
        assert order == pytest.approx(2.0, abs=0.05)
        assert (4 * f64 - f32) / 3 == pytest.approx(exact, rel=1e-6)
        # stubby: shear and rotary inertia lower f1 by 4.9 % against Euler-Bernoulli, the
        # first-order law to its second-order remainder (~(k r_g)⁴ (1 + E/κG)² ≈ 1e-2)
        assert 0.94 < exact[0] / euler[0] < 0.96
        assert exact[0] / euler[0] == pytest.approx(first_order[0], abs=1e-2)


def test_hermite5_with_shear_deformation_is_refused_in_one_line():
    settings = apply_overrides(
        read_settings("config/reference.yaml"),
        ["model.shear_deformation=true"])
    with pytest.raises(ConfigError) as err:
        build_case(settings)
    message = str(err.value)
    assert "\n" not in message
    assert "model.shear_deformation" in message and "discretization.element" in message


def _pose_case(shear):
    from elastokin.validation.poses import case_at_pose

    settings = copy.deepcopy(case_at_pose(0.0, 0.02, "hermite3", 8).settings)
    if shear:
        settings["model"] = {"shear_deformation": True}
    return build_case(settings)


def _frequencies(case, n_modes):
    from elastokin.solve.modal import natural_frequencies
    from elastokin.validation.elastokin_side import elastokin_at_pose

    asm = elastokin_at_pose(case)[0]
    M, K = asm.banded_matrices(0)
    return natural_frequencies(K, M, n_modes)


@pytest.mark.filterwarnings("ignore::elastokin.errors.ConfigWarning")
def test_robot_at_a_pose_matches_opensees_elastic_timoshenko_beam():
    opensees = pytest.importorskip("elastokin.validation.opensees_options")
    from elastokin.validation.opensees_model import pose_structure, single_threaded_blas

    n_modes = 8
    case = _pose_case(True)
    ek = _frequencies(case, n_modes)
    kappa = cowper_coefficient(case.mechanism.link_material.poisson_ratio)
    with single_threaded_blas():
        os_ = opensees.timoshenko_robot_frequencies(pose_structure(case), 8, n_modes, kappa)
    assert ek == pytest.approx(os_, rel=1e-9)
    # and the option does something: the link modes fall against Euler-Bernoulli
    eb = _frequencies(_pose_case(False), n_modes)
    assert np.all(ek < eb) and (1 - ek / eb).max() > 1e-2


@pytest.mark.filterwarnings("ignore::elastokin.errors.ConfigWarning")
def test_compiled_trajectory_with_shear_deformation_equals_the_step_by_step_path(
        compiled_vs_step_by_step):
    # truth: the step-by-step Newmark path (KedStep, Python products of each term) and the
    # vectorised energy balance, both with the Timoshenko terms; damped, so that the damping
    # products of the terms count too. Round-off tolerances, as tests/test_compiled.py
    from elastokin.solve import case as solver
    from elastokin.solve.newmark import Rayleigh

    settings = apply_overrides(
        read_settings("config/reference.yaml"),
        ["trajectory.duration=0.04", "discretization.element=hermite3",
         "model.shear_deformation=true"])
    case = build_case(settings)
    n_steps = case.integration.n_steps(case.trajectory.duration)
    time = case.integration.time_step * np.arange(n_steps + 1)
    poses = solver.nominal_motion(case, time)
    asm = solver.build_assembler(case, poses, solver.limb_kinematics(case, poses)[0])
    assert asm.n_terms == 6
    _, _, got = compiled_vs_step_by_step(case, asm, Rayleigh(3.0, 2e-5))
    scale = np.abs(got.kinetic + got.strain).max()
    assert got.equation_residual[1:].max() < 1e-9
    assert np.abs(got.residual).max() < 1e-6 * scale
