"""Compliant joints (``model.joint_stiffness``, docs/model.md §4.7): springs at the clamp and at
the spherical joint in place of the rigid joints.

Truths, and why each tolerance is that size:

* **springs in series** (statics of the Euler-Bernoulli cantilever): a link clamped through
  springs k_ct, k_cr and pinned to the platform through k_st is, at its tip, a spring of
  1/k_axial = 1/k_ct + L/EA + 1/k_st along the link and 1/k_lateral = 1/k_ct + L²/k_cr +
  L³/3EI + 1/k_st across it (the spherical joint carries no moment). The robot's static
  stiffness condensed onto the platform is then Σ_m T_mᵀ diag(k_axial, k_lateral, k_lateral)
  T_m (paper (10)); the cubic and quintic elements hold the exact static solution of a tip
  load, so the two agree to round-off (1e-9 of the largest term: the condensation of a
  matrix whose entries span seven decades);
* **OpenSees** ``zeroLength`` springs (:mod:`elastokin.validation.opensees_joints`, its own
  closed-form tests in ``tests/test_joints_opensees.py``) on the same structure: the same
  classical cubic element with a consistent mass, so the frequencies agree to 1e-9, as for the
  rigid model in ``tests/test_opensees.py``;
* **the rigid limit**: a penalty spring k on a constraint moves an eigenvalue by O(1/k), so the
  frequencies approach today's model with an observed order 1 (fitted, ±0.05) as the springs
  stiffen;
* **Rayleigh's monotonicity** (Courant–Fischer): releasing a rigid joint into a spring, or
  softening a spring, cannot raise a frequency.
"""

import numpy as np
import pytest

import elastokin
from elastokin.errors import ConfigError
from elastokin.solve.modal import natural_frequencies
from elastokin.validation.elastokin_side import elastokin_at_pose
from elastokin.validation.poses import case_at_pose

pytestmark = pytest.mark.filterwarnings("ignore::elastokin.errors.ConfigWarning")

KEYS = ("clamp_translation", "clamp_rotation", "spherical_translation")
#: A rod guide and a ball joint of ordinary stiffness (assumed), N/m, N·m/rad, N/m.
SPRINGS = {"clamp_translation": 2e8, "clamp_rotation": 3e5, "spherical_translation": 1e8}


def _case(springs, element="hermite3", n_elements=4, radius=0.02):
    case = case_at_pose(0.0, radius, element, n_elements)
    settings = {**case.settings, "model": {"joint_stiffness": dict(springs)}}
    return elastokin.build_case(settings)


def _frequencies(springs, n_modes=8, **kw):
    asm = elastokin_at_pose(_case(springs, **kw))[0]
    M, K = asm.banded_matrices(0)
    return natural_frequencies(K, M, n_modes)


@pytest.mark.parametrize("element", ["hermite3", "hermite5"])
@pytest.mark.parametrize("springs", [SPRINGS, {"clamp_rotation": 3e5},
                                     {"spherical_translation": 1e8},
                                     {"clamp_translation": {"axial": 5e7, "lateral": 2e8},
                                      "clamp_rotation": 3e5}],
                         ids=["all", "clamp rotation", "spherical", "axial and lateral"])
def test_platform_stiffness_is_the_links_and_joints_in_series(springs, element):
    asm, _, K, _, _ = elastokin_at_pose(_case(springs, element))
    D = K.to_dense()
    condensed = D[:6, :6] - D[:6, 6:] @ np.linalg.solve(D[6:, 6:], D[6:, :6])

    props = asm.link.props
    L = asm.structure.element_length[0] * asm.link.n_elements            # (n_l,) exposed
    k = {key: springs.get(key) for key in KEYS}
    inv = lambda x: 0.0 if x is None else 1.0 / x                        # rigid: no compliance
    clamp = k["clamp_translation"]
    clamp = clamp if isinstance(clamp, dict) else {"axial": clamp, "lateral": clamp}
    axial = 1.0 / (inv(clamp["axial"]) + inv(k["spherical_translation"])
                   + L / (props.E * props.A))
    lateral = 1.0 / (inv(clamp["lateral"]) + inv(k["spherical_translation"])
                     + L**2 * inv(k["clamp_rotation"]) + L**3 / (3 * props.E * props.Iy))
    T = asm.structure.transfer[0]
    expected = sum(T[m].T @ np.diag([axial[m], lateral[m], lateral[m]]) @ T[m]
                   for m in range(len(L)))
    np.testing.assert_allclose(condensed, expected, rtol=0, atol=1e-9 * np.abs(expected).max())


@pytest.mark.parametrize("element", ["hermite3", "hermite5"])
def test_link_forces_still_balance_the_weights(element):
    # Newton for the platform: the spherical springs' forces on it carry its weight; for the
    # whole structure: the clamp springs carry the platform and the exposed links
    case = _case(SPRINGS, element)
    asm, _, _, _, q = elastokin_at_pose(case)
    clamp, tip = asm.link_end_forces(q, 0)
    m, g = case.mechanism.platform.mass, case.mechanism.gravity
    weight = m * np.linalg.norm(g)
    np.testing.assert_allclose(-tip.sum(axis=0) + m * g, 0, atol=1e-9 * weight)
    L = asm.structure.element_length[0] * asm.link.n_elements
    links = case.mechanism.link_material.density * case.mechanism.section.area * L.sum()
    np.testing.assert_allclose(clamp.sum(axis=0) + (m + links) * g, 0, atol=1e-9 * weight)


def test_frequencies_equal_opensees_zero_length_springs():
    opensees = pytest.importorskip("elastokin.validation.opensees_joints")
    from elastokin.validation.opensees_model import pose_structure, single_threaded_blas

    n_modes = 60                 # past the links' torsion modes: the twist part of k_cr counts
    case = _case(SPRINGS)
    ek = _frequencies(SPRINGS, n_modes)
    with single_threaded_blas():
        os_ = opensees.compliant_robot_frequencies(pose_structure(case), 4, n_modes, **SPRINGS)
    assert ek == pytest.approx(os_, rel=1e-9)
    # and the springs matter at these stiffnesses: every frequency falls, f1 by over 5 %
    rigid = _frequencies({}, n_modes)
    assert np.all(ek < rigid) and 1 - ek[0] / rigid[0] > 0.05
    # a torsion mode of a link (no coupling to the platform: the spherical joint carries no
    # torque) falls by the clamp's twist spring alone, so it is among the compared modes
    twist = _frequencies({"clamp_rotation": SPRINGS["clamp_rotation"]}, n_modes)
    assert np.sum(np.abs(twist / rigid - 1) > 1e-3) > 10


def test_stiffening_springs_recover_the_rigid_model_at_first_order():
    rigid = _frequencies({}, 4)
    scales = np.array([1e2, 1e3, 1e4])
    errors = np.array([rigid - _frequencies({key: s * v for key, v in SPRINGS.items()}, 4)
                       for s in scales])
    assert np.all(errors > 0)
    order = -np.polyfit(np.log(scales), np.log(errors), 1)[0]            # per mode
    np.testing.assert_allclose(order, 1.0, atol=0.05)
    assert (errors[-1] / rigid).max() < 1e-3


@pytest.mark.parametrize("key", KEYS)
def test_each_spring_alone_softens_every_mode_and_more_when_softer(key):
    rigid = _frequencies({}, 6)
    stiff = _frequencies({key: SPRINGS[key]}, 6)
    soft = _frequencies({key: SPRINGS[key] / 10}, 6)
    assert np.all(soft < stiff) and np.all(stiff <= rigid * (1 + 1e-12))


@pytest.mark.parametrize("value, expected", [
    (-1e8, "expected a number > 0, got -1"), (0, "expected a number > 0, got 0"),
    ("stiff", "expected a number or null, got 'stiff'"), (float("nan"), "expected a finite"),
    (float("inf"), "expected a finite"),
])
def test_a_bad_stiffness_is_refused_in_one_line(value, expected):
    case = case_at_pose(0.0, 0.02, "hermite3", 4)
    settings = {**case.settings, "model": {"joint_stiffness": {"clamp_rotation": value}}}
    with pytest.raises(ConfigError) as err:
        elastokin.build_case(settings)
    message = str(err.value)
    assert "\n" not in message and "clamp_rotation" in message and expected in message


@pytest.mark.parametrize("value, expected", [
    ({"axial": 1e8}, "clamp_translation: missing key 'lateral'"),
    ({"axial": 1e8, "lateral": 1e8, "radial": 1e8}, "clamp_translation: unknown key 'radial'"),
    ({"axial": -1.0, "lateral": 1e8}, "clamp_translation.axial: expected a number > 0"),
])
def test_a_bad_axial_and_lateral_clamp_is_refused_in_one_line(value, expected):
    case = case_at_pose(0.0, 0.02, "hermite3", 4)
    settings = {**case.settings, "model": {"joint_stiffness": {"clamp_translation": value}}}
    with pytest.raises(ConfigError) as err:
        elastokin.build_case(settings)
    assert "\n" not in str(err.value) and expected in str(err.value)


def test_a_spherical_spring_stiffer_than_the_links_is_warned_of():
    # past 1e3 EA/L the spring's round-off exceeds the equation tolerance (docs/model.md §4.7)
    from elastokin.errors import ConfigWarning

    with pytest.warns(ConfigWarning, match="spherical_translation: 1e\\+12 N/m is over 1000 times"):
        _case({"spherical_translation": 1e12})


def test_an_unknown_joint_is_refused_in_one_line():
    case = case_at_pose(0.0, 0.02, "hermite3", 4)
    settings = {**case.settings, "model": {"joint_stiffness": {"universal_rotation": 1e5}}}
    with pytest.raises(ConfigError) as err:
        elastokin.build_case(settings)
    assert "\n" not in str(err.value) and "universal_rotation" in str(err.value)


@pytest.mark.parametrize("element", ["hermite3", "hermite5"])
@pytest.mark.parametrize("springs", [{}, SPRINGS, {"clamp_rotation": 3e5},
                                     {"clamp_translation": 2e8, "spherical_translation": 1e8}])
def test_the_resource_estimate_counts_the_model_dof(springs, element):
    # the DOF that the limits (limits.max_memory_gib, max_hours) are estimated from are the
    # DOF the solver builds: 171 for the rigid reference mesh (docs/model.md §5.1), 216 with
    # every joint compliant
    from elastokin.model.config import estimate_resources, model_dof

    case = _case(springs, element)
    asm = elastokin_at_pose(case)[0]
    assert model_dof(case.settings) == (asm.n_dof, asm.link.n_dof)
    if springs:
        assert estimate_resources(case.settings, 100)[0] > estimate_resources(
            _case({}, element).settings, 100)[0]


def test_joints_with_geometric_stiffness_integrate_alike_on_both_paths_and_balance(
        compiled_vs_step_by_step):
    # truth: the step-by-step Newmark path (KedStep) and the vectorised energy balance, as in
    # tests/test_compiled.py, and the work-energy theorem and the equations of motion
    from elastokin.solve import case as solver
    from elastokin.solve.newmark import Rayleigh

    case = elastokin.load_case("config/reference.yaml", [
        "trajectory.duration=0.04", "model.geometric_stiffness=true",
        *(f"model.joint_stiffness.{k}={v}" for k, v in SPRINGS.items())])
    n = case.integration.n_steps(case.trajectory.duration)
    time = case.integration.time_step * np.arange(n + 1)
    poses = solver.nominal_motion(case, time)
    asm = solver.build_assembler(case, poses, solver.limb_kinematics(case, poses)[0])
    assert asm.axial_force is not None and asm.link.joint is not None
    # energies to 1e-11: the spherical spring's terms cancel (tests/test_compiled.py)
    _, _, balance = compiled_vs_step_by_step(case, asm, Rayleigh(3.0, 2e-5), 1e-11)
    assert balance.equation_residual[1:].max() < 1e-10
    scale = np.abs(balance.kinetic + balance.strain).max()
    assert np.abs(balance.residual).max() < 1e-6 * scale
