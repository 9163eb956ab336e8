"""The assembled robot: statics, frequencies and how they respond to physical changes.

Truths used: Newton's laws for the rigid platform and for the whole structure (the five links'
forces on the platform balance its weight; the clamp reactions balance platform and link weights),
and the monotonicity of generalized eigenvalues (adding stiffness cannot lower a natural
frequency, adding mass cannot raise one: Courant–Fischer, e.g. Géradin & Rixen §2.7).
"""

from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import elastokin
import elastokin.model.settings
from elastokin.io.netcdf import read_dataset, write_dataset
from elastokin.solve import case as solver
from elastokin.solve.dataset import to_dataset
from elastokin.solve.modal import natural_frequencies

REFERENCE = Path(__file__).parents[1] / "config" / "reference.yaml"
HOME = ["trajectory.kind=constant", "trajectory.constant.position=[0.95, -0.15, 0.0]",
        "trajectory.constant.orientation=[0.0, 0.0, 1.5707963267948966]"]


def assembler_at_pose(overrides=(), position=(0.95, -0.15, 0.0)):
    case = elastokin.load_case(REFERENCE, [*HOME, f"trajectory.constant.position={list(position)}",
                                           *overrides])
    t = np.array([0.0])
    poses = solver.nominal_motion(case, t)
    kin, _ = solver.limb_kinematics(case, poses)
    return case, kin, solver.build_assembler(case, poses, kin)


@pytest.mark.parametrize("element", ["hermite5", "hermite3"])
@pytest.mark.parametrize("position", [(0.95, -0.15, 0.0), (0.92, -0.12, 0.0)])
def test_link_forces_balance_the_platform_weight(element, position):
    case, kin, asm = assembler_at_pose([f"discretization.element={element}"], position)
    _, K = asm.matrices(0)
    q = K.solve(asm.load(0))
    clamp, tip = asm.link_end_forces(q, 0)
    m, g = case.mechanism.platform.mass, case.mechanism.gravity
    on_platform = -tip                               # action and reaction at each spherical joint
    weight = m * np.linalg.norm(g)
    # Newton for the platform: Σ f_m + m g = 0 and, about its centre of mass B, Σ r_m × f_m = 0
    np.testing.assert_allclose(on_platform.sum(axis=0) + m * g, 0, atol=1e-9 * weight)
    moments = np.cross(kin.arm[0], on_platform).sum(axis=0)
    np.testing.assert_allclose(moments, 0, atol=1e-9 * weight * 0.3)
    # Newton for the whole structure: clamp reactions carry platform and exposed-link weights
    rhoA = case.mechanism.link_material.density * case.mechanism.section.area
    links = rhoA * (kin.length[0] - case.mechanism.cylinder_length).sum()
    np.testing.assert_allclose(clamp.sum(axis=0) + (m + links) * g, 0, atol=1e-9 * weight)
    # the platform sags under its weight (gravity is −Z): a few tens of µm for r = 20 mm
    assert -60e-6 < q[2] < -10e-6


def test_natural_frequencies_are_positive_and_pose_dependent():
    freqs = []
    for position in [(0.95, -0.15, 0.0), (0.89, -0.15, 0.0)]:
        _, _, asm = assembler_at_pose(position=position)
        M, K = asm.matrices(0)
        f = natural_frequencies(K.to_dense(), M.to_dense(), 10)
        assert np.all(f > 0) and np.all(np.diff(f) >= 0)
        freqs.append(f)
    assert abs(freqs[0][0] / freqs[1][0] - 1) > 0.01


def _stiffness_scaled(asm, limb, factor):
    """The assembler with limb ``limb``'s stiffness multiplied by ``factor``."""
    original = asm.scales

    def scales(k):
        t, s = original(k)
        s = s.copy()
        s[limb] *= np.sqrt(factor)
        return t, s

    asm.scales = scales
    return asm


@pytest.mark.parametrize("limb", [0, 2])
def test_stiffer_or_softer_link_moves_frequencies_the_physical_way(limb):
    _, _, asm = assembler_at_pose()
    M, K = asm.matrices(0)
    base = natural_frequencies(K.to_dense(), M.to_dense(), 10)
    for factor, sign in [(100.0, +1), (0.01, -1)]:
        _, _, asm = assembler_at_pose()
        M, K = _stiffness_scaled(asm, limb, factor).matrices(0)
        f = natural_frequencies(K.to_dense(), M.to_dense(), 10)
        # more stiffness never lowers a natural frequency, less never raises one
        assert np.all(sign * (f - base) >= -1e-9 * base)
        assert sign * (f[0] - base[0]) > 0.01 * base[0]


def test_heavier_platform_lowers_every_frequency():
    _, _, light = assembler_at_pose()
    _, _, heavy = assembler_at_pose(["platform.mass=72.56"])
    f_light = natural_frequencies(*[A.to_dense() for A in light.matrices(0)[::-1]], 10)
    f_heavy = natural_frequencies(*[A.to_dense() for A in heavy.matrices(0)[::-1]], 10)
    assert np.all(f_heavy <= f_light * (1 + 1e-12))
    assert f_heavy[0] < 0.9 * f_light[0]


def test_rigid_actuator_forces_hold_the_platform():
    # at a constant pose the actuator and constraint forces balance the platform weight alone
    case, kin, _ = assembler_at_pose()
    poses = solver.nominal_motion(case, np.array([0.0]))
    f, lam = solver.rigid_actuator_forces(case, poses, kin)
    e, arm = kin.direction[0], kin.arm[0]
    axis = case.mechanism.revolute_limbs[0]
    on_platform = -f[0, :, None] * e                 # a limb in tension pulls B towards A_m
    force = on_platform.sum(0) + lam[0, 0] * axis
    moment = np.cross(arm, on_platform).sum(0) + lam[0, 0] * np.cross(arm[0], axis)
    m = case.mechanism.platform.mass
    np.testing.assert_allclose(force + m * case.mechanism.gravity, 0, atol=1e-9 * m * 9.81)
    np.testing.assert_allclose(moment, 0, atol=1e-9 * m * 9.81)


@pytest.fixture(scope="module")
def short_case():
    case = elastokin.load_case(REFERENCE, ["trajectory.duration=0.05", "integration.time_step=1e-3",
                                           "modal.n_instants=3"])
    return case, solver.simulate(case)


def test_static_start_at_a_constant_pose_stays_in_equilibrium():
    # a structure at rest in static equilibrium under constant loads does not move
    case = elastokin.load_case(REFERENCE, [*HOME, "trajectory.duration=0.05",
                                           "integration.time_step=1e-3", "modal.n_instants=2"])
    result = solver.simulate(case)
    sag = result.displacement_error[0]
    assert sag[2] < -10e-6
    np.testing.assert_allclose(result.displacement_error, np.broadcast_to(sag, (51, 6)),
                               rtol=0, atol=1e-12 * abs(sag[2]))
    assert np.abs(result.velocity_error).max() < 1e-12
    assert np.abs(result.acceleration_error).max() < 1e-9


def test_rest_start_oscillates_about_the_static_sag():
    # released from the undeformed state, the platform drops and rings at its first mode about
    # the static sag (a step load's response peaks near twice the static deflection)
    case = elastokin.load_case(REFERENCE, [*HOME, "trajectory.duration=0.05",
                                           "integration.time_step=1e-4", "modal.n_instants=2",
                                           "integration.initial_state=rest",
                                           "damping.ratios=[0.0, 0.0]"])
    result = solver.simulate(case)
    static = elastokin.load_case(REFERENCE, [*HOME, "trajectory.duration=0.05",
                                             "integration.time_step=1e-3", "modal.n_instants=2"])
    sag = solver.simulate(static).displacement_error[0, 2]
    z = result.displacement_error[:, 2]
    assert z[0] == 0
    assert 1.8 < z.min() / sag < 2.05
    assert abs(z.mean() / sag - 1) < 0.1


def test_netcdf_round_trip_is_identical(short_case, tmp_path):
    case, result = short_case
    ds = to_dataset(case, result)
    path = write_dataset(ds, tmp_path / "case.nc")
    xr.testing.assert_identical(read_dataset(path), ds)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["case.nc"]
    for name, var in {**ds.data_vars, **ds.coords}.items():
        assert "long_name" in var.attrs, name
        if var.dtype.kind == "f":
            assert "units" in var.attrs, name
    assert elastokin.build_case(elastokin.model.settings.load_yaml(ds.attrs["configuration"])).name \
        == case.name


def test_energy_balance_of_the_moving_robot_closes_at_second_order():
    # Along the circle the structure changes under the state (parametric work) and is loaded by
    # gravity and the nominal inertia; the discrete balance E − E_0 = W_ext − W_diss + W_par
    # must close to O(dt²) (the trapezoidal rule of Newmark), and the equations of motion must
    # hold to round-off at every step after the quasi-static start.
    residual = []
    for dt in (1e-3, 5e-4):
        case = elastokin.load_case(REFERENCE, ["trajectory.duration=0.2",
                                               f"integration.time_step={dt}", "modal.n_instants=2"])
        ds = to_dataset(case, solver.simulate(case))
        residual.append(ds.attrs["relative_energy_residual"])
        assert float(ds.equation_residual[1:].max()) < 1e-10
        assert float(ds.dissipated_energy[-1]) > 0
        assert abs(float(ds.parametric_work[-1])) > 1e-3 * float(ds.strain_energy.max())
    # measured 1.1e-8 at dt = 1 ms over 0.2 s; an O(dt) term (as with a one-sided parametric
    # work) gave 5e-6, so 1e-6 separates them
    assert residual[0] < 1e-6
    order = np.log2(residual[0] / residual[1])
    assert 1.7 < order < 2.6, (order, residual)   # measured 2.3


def test_structured_step_equals_the_assembled_matrices():
    # the fused, matrix-free step of the integrator against the explicitly assembled M, K, Q
    from elastokin.solve.newmark import MatrixStep, Rayleigh

    case = elastokin.load_case(REFERENCE, ["trajectory.duration=0.01",
                                           "integration.time_step=1e-3", "modal.n_instants=2"])
    poses = solver.nominal_motion(case, np.linspace(0, 0.01, 11))
    asm = solver.build_assembler(case, poses, solver.limb_kinematics(case, poses)[0])
    damping = Rayleigh(3.0, 2e-5)
    rng = np.random.default_rng(5)
    x = rng.normal(size=(3, asm.n_dof))
    for k in (0, 7):
        M, K = asm.matrices(k)
        dense = MatrixStep(M.to_dense(), damping, K.to_dense(), asm.load(k))
        fast = asm.step(k, damping)
        np.testing.assert_allclose(fast.load, asm.loads()[k], rtol=1e-12, atol=1e-12)
        A = dense.effective(4e6, 2e3, 1.0)
        np.testing.assert_allclose(fast.effective(4e6, 2e3, 1.0).to_dense(), A, rtol=1e-12,
                                   atol=1e-14 * np.abs(A).max())
        ref = dense.apply(*x)
        np.testing.assert_allclose(fast.apply(*x), ref, rtol=1e-10,
                                   atol=1e-12 * np.abs(ref).max())


def test_tip_transfer_moves_the_joint_centre_with_the_platform():
    """T_m h_0 = Λᵀ(Δp + Δθ × r_m), paper Eq. (10), for arbitrary frames, arms and h_0."""
    from elastokin.fe.assembly import tip_transfer
    rng = np.random.default_rng(3)
    frames = np.linalg.qr(rng.normal(size=(7, 5, 3, 3)))[0]
    arms, h = rng.normal(size=(7, 5, 3)), rng.normal(size=(7, 5, 6))
    moved = h[..., :3] + np.cross(h[..., 3:], arms)
    expected = np.einsum("...ba,...b->...a", frames, moved)
    np.testing.assert_allclose(np.einsum("...ai,...i->...a", tip_transfer(frames, arms), h),
                               expected, rtol=0, atol=1e-14)


def test_link_load_field_is_gravity_less_the_nominal_acceleration_at_the_nodes():
    """The nodal field of the links' consistent loads is Λᵀ(g − a(s)) at each mass node, a(s)
    the nominal acceleration of the material point at distance s from A_m (docs/model.md §2),
    and its slope along the link, −Λᵀ ë, sits on the angle DOF θ_z = v′ and θ_y = −w′."""
    from elastokin.fe import elements
    case = elastokin.load_case(REFERENCE, ["trajectory.duration=0.05"])
    t = case.integration.time_step * np.arange(40)
    poses = solver.nominal_motion(case, t)
    kin, _ = solver.limb_kinematics(case, poses)
    asm = solver.build_assembler(case, poses, kin)
    link, frames = asm.link, asm.structure.frames
    lay = elements.layout(link.kind)
    n_nodes = len(link.node_fraction)
    l_o = case.mechanism.cylinder_length
    s = l_o + (kin.length - l_o)[..., None] * link.node_fraction
    field = case.mechanism.gravity - kin.point_acceleration(s)
    expected = np.einsum("tlba,tlnb->tlna", frames, field)
    load = asm.structure.link_load_field[..., :n_nodes * lay.dofs_per_node]
    load = load.reshape(*load.shape[:2], n_nodes, lay.dofs_per_node)
    np.testing.assert_allclose(load[..., lay.displacement_dofs], expected, rtol=1e-13,
                               atol=1e-13 * np.abs(expected).max())
    slope = np.einsum("tlba,tlb->tla", frames, -kin.direction_acceleration)
    np.testing.assert_array_equal(load[..., lay.index("theta_z")],
                                  np.broadcast_to(slope[..., None, 1], load.shape[:3]))
    np.testing.assert_array_equal(load[..., lay.index("theta_y")],
                                  np.broadcast_to(-slope[..., None, 2], load.shape[:3]))
    assert not asm.structure.link_load_field[..., n_nodes * lay.dofs_per_node:].any()
