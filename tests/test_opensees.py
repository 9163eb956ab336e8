"""Cross-check of elastokin against OpenSeesPy.

The OpenSees model of the structure at a fixed pose is built by ``validation/opensees_model.py``
(outside the solver) from the case's raw data; see that module for how the spherical joint is
modelled exactly (Lagrange handler; ``rigidLink('bar')`` is *not* paper (10)). Source of truth
of every test: OpenSees 3.7.1 (``elasticBeamColumn -cMass``, its constraint objects, its
assembly and its ``Newmark`` integrator).

Tolerances (relative; each is stated where it is used, with its reason):

* hermite3 at the same mesh (both discretizations coincide): round-off only, so 1e-12 on the
  assembled matrices, 1e-10 on frequencies and static results, 1e-9 on the 1000-step Newmark
  history (measured 1e-15 … 2e-11; the margin covers the conditioning of K for the 2 mm
  section). A real modelling difference (rotary inertia, torsional mass, the joint offset, the
  platform inertia's rotation, the consistent load) shows at 1e-6 or more; E changed by 2e-6
  already fails most of these tests.
* hermite5 against OpenSees' cubic elements: frequencies differ by the discretization errors
  of both; OpenSees' own error decays as h⁴ (6.3e-4 at 4 elements, 2.5e-6 at 16) and is
  removed by Richardson extrapolation from 8 and 16 elements; what remains is hermite5's own
  error, ≤ 1.0e-6 at 4 elements (its axial field is linear, so modes that stretch the links
  converge as h²), checked with 2e-6, and 5e-8 at 16 elements. Static nodal results are exact
  for both element families under a uniform load, so they are checked at 1e-10 like hermite3.
"""

from __future__ import annotations

from functools import cache

import numpy as np
import pytest

from elastokin.validation import opensees_model as vm

try:
    vm.import_opensees()
except ImportError as exc:  # pragma: no cover - depends on the machine
    pytest.skip(f"OpenSeesPy cannot be imported here: {exc}", allow_module_level=True)

from elastokin.solve import case as solver
from elastokin.solve import modal, newmark

CIRCLE = tuple(vm.CIRCLE_POSES)          # home (t = 0) and 2t = π/2, π, 3π/2 of the circle
# Beyond the issue: a pose off the circle with all three angles non-zero, where the platform's
# world inertia R I_B Rᵀ is a full tensor and the links have unsymmetric frames. The circle's
# orientation (0, 0, π/2) leaves R I_B Rᵀ diagonal, so an R ↔ Rᵀ mix-up would pass there.
GENERAL_ORIENTATION = (0.15, 0.10, np.pi / 2 + 0.10)
POSES = CIRCLE + ("general",)
RADII = {"r20mm": 0.020, "r2mm": 0.002}
N_MODES = 6
N_E = 4                       # elastokin's mesh (the reference configuration's)


@pytest.fixture(scope="module", autouse=True)
def _one_blas_thread():
    """Small dense problems: OpenBLAS threads only slow them down on a shared 2-core machine."""
    with vm.single_threaded_blas():
        yield


def _case(pose: str, radius: float, element: str):
    if pose != "general":
        return vm.case_at_pose(vm.CIRCLE_POSES[pose], radius, element, N_E)
    # B's height keeps S_1 in the plane of limb 1's revolute joint (z = 0, axis Z)
    b1 = np.array([-0.3, 0.0, 0.0])
    z = -(vm.rotation_xyz(GENERAL_ORIENTATION) @ b1)[2]
    case = vm.case_with_pose([0.93, -0.14, z], GENERAL_ORIENTATION, radius, element, N_E)
    limb = case.mechanism.limbs[0]
    assert np.allclose(limb.platform_point, b1) and np.allclose(limb.revolute_axis, [0, 0, 1])
    return case


@cache
def _elastokin(pose: str, radius: str, element: str):
    case = _case(pose, RADII[radius], element)
    asm, M, K, _, u = vm.elastokin_at_pose(case)
    freq = modal.natural_frequencies(K.to_dense(), M.to_dense(), N_MODES)
    return case, asm, M, K, u, freq


@cache
def _opensees_frequencies(pose: str, radius: str, n: int) -> np.ndarray:
    case = _elastokin(pose, radius, "hermite3")[0]
    return vm.OpenSeesRobot(vm.pose_structure(case), n).frequencies(N_MODES)


def _rel(a, b) -> float:
    """max |a − b| / max |b|."""
    return float(np.abs(np.asarray(a) - np.asarray(b)).max() / np.abs(np.asarray(b)).max())


# --- the two models describe the same structure ---------------------------------------------

@pytest.mark.parametrize("pose", POSES)
def test_geometry_rebuilt_from_raw_data_matches_elastokin(pose):
    """The builder's own inverse kinematics (S_m = p + R b_m, C_m = A_m + l_o e_m) agrees with
    elastokin's: both programs analyse the same instantaneous structure."""
    case = _elastokin(pose, "r20mm", "hermite3")[0]
    st = vm.pose_structure(case)
    poses = solver.nominal_motion(case, np.array([0.0]))
    kin, _ = solver.limb_kinematics(case, poses)
    A = case.mechanism.base_points
    np.testing.assert_allclose(st.joints, A + kin.length[0, :, None] * kin.direction[0],
                               rtol=0, atol=1e-14)
    np.testing.assert_allclose(st.exits, A + case.mechanism.cylinder_length * kin.direction[0],
                               rtol=0, atol=1e-14)


def test_link_axes_are_the_ones_opensees_uses():
    """The local axes the builder assumes (for the link weight) are OpenSees' own."""
    case = _elastokin("home", "r20mm", "hermite3")[0]
    robot = vm.OpenSeesRobot(vm.pose_structure(case), 2)
    robot.build()
    assert robot.check_axes() < 1e-14


@pytest.mark.parametrize("pose", ["home", "general"])
@pytest.mark.parametrize("radius", RADII)
def test_hermite3_assembled_matrices_coincide(radius, pose):
    """hermite3 at the same mesh: OpenSees' K and M, reduced by OpenSees' own constraints and
    mapped onto elastokin's coordinates, equal elastokin's M_q, K_q entry by entry.

    Compared scaled, |ΔA_ij| / sqrt(|A_ii A_jj|), so that N/m, N and N m entries weigh alike.
    Tolerance 1e-12: round-off of sums of a few products (measured 2e-15 … 1.4e-14). This is the
    sharpest check of the torsional inertia (OpenSees ρJ, elastokin ρI_p, J = I_p here), the
    absence of rotary inertia of bending, the joint offset and the platform mass.
    """
    case, asm, M, K, _, _ = _elastokin(pose, radius, "hermite3")
    robot = vm.OpenSeesRobot(vm.pose_structure(case), N_E)
    assert robot.diagonal_inertia == (pose != "general")   # nodal mass / point masses
    system = robot.system_matrices()
    Kr, Mr = system.reduced()
    P = vm.elastokin_dof_map(asm, system, robot)
    for name, ours, theirs in (("K", K.to_dense(), P.T @ Kr @ P), ("M", M.to_dense(), P.T @ Mr @ P)):
        d = np.sqrt(np.abs(np.diag(ours)))
        scaled = np.abs(ours - theirs) / np.outer(d, d)
        assert scaled.max() < 1e-12, f"{name}: largest scaled difference {scaled.max():.2e}"


# --- part 1: natural frequencies ---------------------------------------------------------------

@pytest.mark.parametrize("radius", RADII)
@pytest.mark.parametrize("pose", POSES)
def test_hermite3_frequencies_equal_opensees_same_mesh(pose, radius):
    """First six frequencies, hermite3 vs OpenSees, 4 elements per link each.

    Tolerance 1e-10 relative: round-off (measured ≤ 1e-12). OpenSees' pencil is solved
    inverted (see OpenSeesRobot.frequencies), elastokin's with its own modal module.
    """
    f_ek = _elastokin(pose, radius, "hermite3")[5]
    f_os = _opensees_frequencies(pose, radius, N_E)
    np.testing.assert_allclose(f_ek, f_os, rtol=1e-10, atol=0)


@cache
def _hermite5_frequencies(pose: str, radius: str, n_e: int) -> np.ndarray:
    case = _case(pose, RADII[radius], "hermite5")
    if n_e != N_E:
        case = vm.case_with_pose(case.trajectory.parameters["position"],
                                 case.trajectory.parameters["orientation"], RADII[radius],
                                 "hermite5", n_e)
    _, M, K, _, _ = vm.elastokin_at_pose(case)
    return modal.natural_frequencies(K.to_dense(), M.to_dense(), N_MODES)


@pytest.mark.parametrize("radius", RADII)
@pytest.mark.parametrize("pose", POSES)
def test_hermite5_frequencies_against_fine_opensees_mesh(pose, radius):
    """First six frequencies, hermite5 vs OpenSees extrapolated from 8 and 16 elements/link.

    OpenSees' cubic elements err by 6.3e-4 · (4/n)⁴ on the link-bending modes (measured:
    4.0e-5 at 8, 2.5e-6 at 16), removed by the Richardson step f16 + (f16 − f8)/15.

    * hermite5 at the reference mesh (4 elements): tolerance 2e-6, hermite5's own
      discretization error there (measured ≤ 1.0e-6, equal to its own estimate
      4/3 |f(4) − f(8)|): its axial field is linear, so modes that stretch the links converge
      only as h² (both programs share this linear axial interpolation).
    * hermite5 at 16 elements, where that error is 16 times smaller and the same as
      OpenSees' (identical linear axial element): tolerance 5e-8 (measured ≤ 1.2e-8, the
      part of the h² error that the h⁴ Richardson step shifts). Both converge to one limit; a
      wrong quintic or curvature term would show at 1e-4 or more.
    """
    f8 = _opensees_frequencies(pose, radius, 8)
    f16 = _opensees_frequencies(pose, radius, 16)
    f_os = f16 + (f16 - f8) / 15.0
    np.testing.assert_allclose(_elastokin(pose, radius, "hermite5")[5], f_os, rtol=2e-6, atol=0)
    np.testing.assert_allclose(_hermite5_frequencies(pose, radius, 16), f_os, rtol=5e-8, atol=0)


# --- part 1: static solution under gravity -----------------------------------------------------

@pytest.mark.parametrize("radius", RADII)
@pytest.mark.parametrize("pose", POSES)
@pytest.mark.parametrize("element, n_os", [("hermite3", N_E), ("hermite5", 2 * N_E)])
def test_static_gravity_matches_opensees(element, n_os, pose, radius):
    """Platform displacement, link end forces and the link nodes' motion under gravity.

    Both element families reproduce the exact nodal solution of a uniformly loaded Euler-
    Bernoulli beam (the consistent load of a uniform field equals the fixed-end forces), so
    hermite5 is compared with OpenSees at 8 elements on the coinciding nodes. Tolerance 1e-10
    relative to the largest value of each quantity: round-off amplified by the conditioning
    of K (measured ≤ 8e-12, the 2 mm section's tip forces). End force = the force the
    platform exerts on link m at S_m (fixed frame): elastokin's (K ζ − F) at the tip DOF,
    OpenSees' ``eleForce`` of the tip element.
    """
    case, asm, _, _, u, _ = _elastokin(pose, radius, element)
    st = vm.pose_structure(case)
    res = vm.OpenSeesRobot(st, n_os).static_gravity()
    assert _rel(res.platform[:3], u[:3]) < 1e-10        # Δp, m
    assert _rel(res.platform[3:], u[3:6]) < 1e-10       # Δθ, rad
    tip_ek = vm.elastokin_tip_forces(asm, u)
    assert _rel(res.tip_force, tip_ek) < 1e-10
    nodes_ek = vm.elastokin_node_motion(asm, u)
    nodes_os = res.node_motion[:, :: n_os // N_E]
    assert _rel(nodes_os[..., :3], nodes_ek[..., :3]) < 1e-10
    assert _rel(nodes_os[..., 3:], nodes_ek[..., 3:]) < 1e-10

    # the end forces hold the platform in equilibrium (its weight at B), in both programs
    weight = st.platform_mass * st.gravity
    arms = st.joints - st.position
    for forces in (tip_ek, res.tip_force):
        np.testing.assert_allclose(forces.sum(axis=0), weight, rtol=0,
                                   atol=1e-10 * np.abs(forces).max())
        moment = np.cross(arms, forces).sum(axis=0)
        assert np.abs(moment).max() < 1e-10 * np.abs(forces).max() * np.abs(arms).max()


# --- part 2: transient, suddenly applied platform load ---------------------------------------

STEP_LOAD = np.array([200.0, -150.0, -400.0, 20.0, -10.0, 15.0])   # N, N m on B
N_STEPS = 1000


@pytest.mark.parametrize("damped", [False, True], ids=["undamped", "rayleigh"])
@pytest.mark.parametrize("radius", RADII)
def test_newmark_step_response_matches_opensees(radius, damped):
    """Platform displacement history under a suddenly applied platform force and moment at the
    home pose, hermite3 at the same mesh, 1000 steps of the case's time step and Newmark
    parameters, undamped or with the case's Rayleigh damping (2 % at the first two
    frequencies), both programs started from rest with zero acceleration (OpenSees' start).

    Tolerance 1e-9 of the peak of each group (Δp, Δθ): same algorithm on matrices equal to
    round-off (measured ≤ 2e-11, 2 mm undamped). Starting instead from the consistent acceleration
    ü_0 = M⁻¹F (elastokin's default) changes the translation history by 9e-4 of its peak
    (2 mm: the slow platform mode dominates the peak) to 3e-2 (20 mm), i.e. by ≥ 1e5 times the
    tolerance; this is asserted, so the comparison is known to resolve the start.
    """
    case, asm, M, K, _, freq = _elastokin("home", radius, "hermite3")
    integ = case.integration
    a, b = solver.rayleigh_coefficients(case.damping.ratios, freq[:2]) if damped else (0.0, 0.0)
    C = a * M + b * K if damped else None
    Q = np.zeros(asm.n_dof)
    Q[:6] = STEP_LOAD
    zero = np.zeros(asm.n_dof)

    def run(a0):
        return newmark.integrate(lambda k: (M, C, K, Q), N_STEPS, integ.time_step, zero, zero,
                                 beta=integ.beta, gamma=integ.gamma, a0_initial=a0)

    h_ek = run(zero).displacement[:, :6]
    h_os = vm.OpenSeesRobot(vm.pose_structure(case), N_E).step_response(
        STEP_LOAD, integ.time_step, N_STEPS, beta=integ.beta, gamma=integ.gamma,
        rayleigh=(a, b))
    for group in (slice(0, 3), slice(3, 6)):
        assert _rel(h_os[:, group], h_ek[:, group]) < 1e-9
    # the start matters: elastokin's default (consistent) start is not OpenSees' one
    h_consistent = run(None).displacement[:, :6]
    assert _rel(h_consistent[:, :3], h_ek[:, :3]) > 1e-4
