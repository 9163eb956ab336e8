"""Inverse kinematics of the 4-UPS-RPS robot on the reference geometry G1.

Truths: finite differences of the position solution (fourth-order central, h = 1e-3 s, error well
below the 1e-7 tolerance for these slow histories), the tables and ranges of
docs/reference-geometry.md, and closed-form identities (d = L e, virtual power).
"""

import re

import numpy as np
import pytest
from test_trajectory import FD_TOL, d1, d2

from elastokin.errors import ConfigError, WorkspaceError
from elastokin.model.kinematics import (
    LAPACK_UP_TO,
    LimbKinematics,
    condition_number,
    inverse_kinematics,
    rps_constraint_residual,
    wrench_matrix,
)
from elastokin.model.limits import WorkspaceReport, check_workspace
from elastokin.model.trajectory import _pose_history, circle

# Reference geometry G1 (docs/reference-geometry.md), built from its formula.
BASE_RADIUS = 0.50  # R_b, m
PLATFORM_RADIUS = 0.30  # r_p, m
BASE_ANGLES = np.deg2rad([0.0, 72.0, 144.0, -144.0, -72.0])  # theta_k
G1_TWISTS = np.deg2rad([0.0, 30.0, -15.0, 15.0, -30.0])  # delta_k
RPS_AXIS = np.array([0.0, 0.0, 1.0])  # limb 1 (index 0) is R-P-S about +Z
CYLINDER_LENGTH = 0.670  # l_o, m
MIN_LENGTH, MAX_LENGTH = 0.861, 1.451  # admissible stroke, m
CENTER = (0.92, -0.15, 0.0)
RADIUS, RATE = 0.03, 2.0  # m, rad/s
HOME = (0.0, 0.0, np.pi / 2)

LIMITS = {
    "min_length": MIN_LENGTH,
    "max_length": MAX_LENGTH,
    "rps_limbs": {0: RPS_AXIS},
    "plane_tolerance": 1e-6,
    "max_condition_number": 100.0,
}


def geometry(twists=G1_TWISTS):
    """G1: A_k = (0, -R_b cos th_k, -R_b sin th_k), b_k = (-r_p cos ph_k, 0, -r_p sin ph_k),

    with ph_k = th_k + delta_k.
    """
    zero = np.zeros(5)
    A = np.stack([zero, -BASE_RADIUS * np.cos(BASE_ANGLES), -BASE_RADIUS * np.sin(BASE_ANGLES)], 1)
    phi = BASE_ANGLES + twists
    b = np.stack([-PLATFORM_RADIUS * np.cos(phi), zero, -PLATFORM_RADIUS * np.sin(phi)], 1)
    return A, b


def reference_circle(t, center=CENTER):
    return circle(t, center, RADIUS, RATE, HOME)


def whole_circle(n=721):
    # One revolution takes 2 pi / 2 rad/s = pi s.
    return reference_circle(np.linspace(0.0, np.pi, n))


def wavy_poses(t):
    """A general smooth pose history (all six coordinates moving) with exact rates."""
    p0, ap, wp = np.array(CENTER), np.array([0.03, 0.04, 0.02]), np.array([1.3, 2.1, 1.7])
    a0, aa, wa = np.array(HOME), np.array([0.15, 0.2, 0.25]), np.array([1.9, 1.1, 2.3])
    phase = np.multiply.outer(t, wp) + 0.3
    position = p0 + ap * np.sin(phase)
    velocity = ap * wp * np.cos(phase)
    acceleration = -ap * wp**2 * np.sin(phase)
    phase = np.multiply.outer(t, wa) + 1.1
    angles = a0 + aa * np.sin(phase)
    return _pose_history(t, position, velocity, acceleration, angles, aa * wa * np.cos(phase),
                         -aa * wa**2 * np.sin(phase))


def test_geometry_matches_the_reference_table():
    # docs/reference-geometry.md, table "Joint coordinates, geometry G1" (4 decimals printed).
    A, b = geometry()
    A_table = [
        (0, -0.5000, 0),
        (0, -0.1545, -0.4755),
        (0, 0.4045, -0.2939),
        (0, 0.4045, 0.2939),
        (0, -0.1545, 0.4755),
    ]
    b_table = [
        (-0.3000, 0, 0),
        (0.0624, 0, -0.2934),
        (0.1888, 0, -0.2331),
        (0.1888, 0, 0.2331),
        (0.0624, 0, 0.2934),
    ]
    np.testing.assert_allclose(A, A_table, atol=5e-5)
    np.testing.assert_allclose(b, b_table, atol=5e-5)


def test_joint_positions_at_the_circle_centre_match_the_table():
    A, b = geometry()
    # The centre itself is not on the circle: evaluate the pose there as a circle of radius 0.
    kin = inverse_kinematics(circle([0.0], CENTER, 0.0, RATE, HOME), A, b)
    S_table = [
        (0.92, -0.4500, 0),
        (0.92, -0.0876, -0.2934),
        (0.92, 0.0388, -0.2331),
        (0.92, 0.0388, 0.2331),
        (0.92, -0.0876, 0.2934),
    ]
    np.testing.assert_allclose(kin.joint_position[0], S_table, atol=5e-5)
    np.testing.assert_allclose(kin.arm[0], kin.joint_position[0] - CENTER, atol=1e-15)


def test_position_solution_is_consistent():
    A, b = geometry()
    kin = inverse_kinematics(wavy_poses(np.linspace(0, 1, 11)), A, b)
    np.testing.assert_allclose(
        kin.length[..., None] * kin.direction, kin.joint_position - A, atol=1e-15
    )
    np.testing.assert_allclose(np.linalg.norm(kin.direction, axis=-1), 1.0, atol=1e-15)
    np.testing.assert_allclose(np.linalg.norm(kin.arm, axis=-1), PLATFORM_RADIUS, atol=1e-15)


def test_rates_match_finite_differences_of_the_position_solution():
    A, b = geometry()
    t = np.linspace(0.0, 1.0, 21)
    kin = inverse_kinematics(wavy_poses(t), A, b)

    def solve(tt):
        return inverse_kinematics(wavy_poses(tt), A, b)

    def S(tt):
        return solve(tt).joint_position

    def L(tt):
        return solve(tt).length

    def e(tt):
        return solve(tt).direction

    checks = [
        (kin.joint_velocity, d1(S, t)),
        (kin.joint_acceleration, d2(S, t)),
        (kin.length_rate, d1(L, t)),
        (kin.length_acceleration, d2(L, t)),
        (kin.direction_rate, d1(e, t)),
        (kin.direction_acceleration, d2(e, t)),
        (kin.angular_velocity, np.cross(kin.direction, d1(e, t))),
        (kin.angular_acceleration, np.cross(kin.direction, d2(e, t))),
    ]
    for analytic, numeric in checks:
        np.testing.assert_allclose(analytic, numeric, atol=FD_TOL)
    # The limb does not spin about its own axis.
    np.testing.assert_allclose(
        np.einsum("nmi,nmi->nm", kin.angular_velocity, kin.direction), 0, atol=1e-15
    )


def test_point_acceleration_at_the_joint_is_the_joint_acceleration():
    A, b = geometry()
    kin = inverse_kinematics(wavy_poses(np.linspace(0, 1, 11)), A, b)
    np.testing.assert_allclose(
        kin.point_acceleration(kin.length), kin.joint_acceleration, atol=1e-13
    )
    assert kin.point_acceleration(0.7).shape == (11, 5, 3)
    # Several points per limb (the nodes of a mesh) along a trailing axis.
    s = kin.length[..., None] * np.linspace(0.5, 1.0, 4)
    nodes = kin.point_acceleration(s)
    assert nodes.shape == (11, 5, 4, 3)
    np.testing.assert_allclose(nodes[:, :, -1], kin.joint_acceleration, atol=1e-13)
    np.testing.assert_allclose(nodes[:, :, 1], kin.point_acceleration(s[:, :, 1]), atol=1e-15)


def test_point_acceleration_matches_a_material_point_of_the_sliding_link():
    # The point at a fixed distance c behind S_m sits at x = A + (L - c) e and slides with the link.
    A, b = geometry()
    c = 0.2
    t = np.linspace(0.0, 1.0, 11)
    kin = inverse_kinematics(wavy_poses(t), A, b)

    def x(tt):
        k = inverse_kinematics(wavy_poses(tt), A, b)
        return A + (k.length - c)[..., None] * k.direction

    np.testing.assert_allclose(kin.point_acceleration(kin.length - c), d2(x, t), atol=FD_TOL)


def test_wrench_rows_give_the_limb_rates_by_virtual_power():
    # L'_m = e.(v + w x r) = (e, r x e).(v, w); the R-P-S row gives n.S'_1 = 0 on the circle.
    A, b = geometry()
    poses = wavy_poses(np.linspace(0, 1, 7))
    kin = inverse_kinematics(poses, A, b)
    W = wrench_matrix(kin, [0], [RPS_AXIS])
    assert W.shape == (7, 6, 6)
    twist = np.concatenate([poses.velocity, poses.angular_velocity], axis=1)
    rates = np.einsum("nij,nj->ni", W, twist)
    np.testing.assert_allclose(rates[:, :5], kin.length_rate, atol=1e-15)
    np.testing.assert_allclose(rates[:, 5], kin.joint_velocity[:, 0] @ RPS_AXIS, atol=1e-15)
    # A characteristic length L_c scales the moment columns only.
    W_c = wrench_matrix(kin, [0], [2 * RPS_AXIS], characteristic_length=0.25)
    np.testing.assert_allclose(W_c[..., :3], W[..., :3], atol=0)
    np.testing.assert_allclose(W_c[..., 3:], W[..., 3:] / 0.25, atol=1e-15)


def test_reference_circle_keeps_limb_1_in_its_revolute_plane():
    A, b = geometry()
    kin = inverse_kinematics(reference_circle(np.linspace(0, 1, 101)), A, b)
    residual = rps_constraint_residual(kin, A, 0, RPS_AXIS)
    assert residual.shape == (101,)
    assert np.max(np.abs(residual)) < 1e-14
    report = check_workspace(kin, **LIMITS)
    assert isinstance(report, WorkspaceReport)
    # Explicit base points give the same answer as those stored in the kinematics.
    np.testing.assert_array_equal(
        check_workspace(kin, **LIMITS, base_points=A).rps_residual, report.rps_residual
    )
    assert report.condition_number.shape == (101,) and report.rps_limbs == (0,)
    assert np.max(np.abs(report.rps_residual)) < 1e-14


def test_shifted_circle_violates_the_rps_constraint_and_is_refused():
    A, b = geometry()
    kin = inverse_kinematics(
        reference_circle(np.linspace(0, 1, 101), center=(0.92, -0.15, 0.01)), A, b
    )
    np.testing.assert_allclose(rps_constraint_residual(kin, A, 0, RPS_AXIS), 0.01, atol=1e-15)
    with pytest.raises(WorkspaceError) as excinfo:
        check_workspace(kin, **LIMITS)
    message = str(excinfo.value)
    assert message == (
        "limb 1 at t = 0.000 s: joint S_1 is 1.0e-02 m from the plane of its revolute joint "
        "(tolerance 1e-06 m)"
    )
    assert "\n" not in message


def test_limb_lengths_along_the_whole_circle_match_the_reference_ranges():
    # docs/reference-geometry.md: limb lengths 0.891-1.022 m, exposed length 0.221-0.352 m, largest
    # limb tilt from X 23.7 deg, "checked along the whole circle".
    A, b = geometry()
    kin = inverse_kinematics(whole_circle(), A, b)
    L = kin.length
    assert round(L.min(), 3) == 0.891 and round(L.max(), 3) == 1.022
    exposed = L - CYLINDER_LENGTH
    assert round(exposed.min(), 3) == 0.221 and round(exposed.max(), 3) == 0.352
    tilt = np.degrees(np.arccos(kin.direction[..., 0]))
    assert round(tilt.max(), 1) == 23.7
    # The paper's trajectory (0 <= t <= 1 s) covers 2 rad of the circle, inside those ranges.
    L_paper = inverse_kinematics(reference_circle(np.linspace(0, 1, 201)), A, b).length
    assert 0.891 <= L_paper.min() and L_paper.max() <= 1.022


def test_condition_number_along_the_whole_circle():
    # docs/reference-geometry.md states 6.0-6.5 for the 6x6 wrench matrix. With moments about B in
    # metres (L_c = 1 m) this geometry gives 15.7-16.7; the stated range is reproduced only with a
    # characteristic length near a quarter of a metre (L_c = 0.25 m gives 6.05-6.43; the L_c that
    # minimises the condition number, about 0.233 m, gives 5.94-6.31). Both are asserted here so
    # that any change of the convention is seen.
    A, b = geometry()
    kin = inverse_kinematics(whole_circle(), A, b)
    kappa_m = condition_number(wrench_matrix(kin, [0], [RPS_AXIS]))
    assert kappa_m.shape == (721,)
    assert 15.6 < kappa_m.min() < kappa_m.max() < 16.8
    # 721 matrices go to LAPACK (LAPACK_UP_TO), twice as many to the compiled rotations
    W = wrench_matrix(kin, [0], [RPS_AXIS])
    assert W.shape[0] <= LAPACK_UP_TO < 2 * W.shape[0]
    np.testing.assert_allclose(condition_number(np.concatenate([W, W]))[:721], kappa_m,
                               rtol=1e-13)
    kappa = condition_number(wrench_matrix(kin, [0], [RPS_AXIS], characteristic_length=0.25))
    assert 6.0 <= kappa.min() < kappa.max() <= 6.5
    report = check_workspace(kin, **LIMITS, characteristic_length=0.25)
    np.testing.assert_allclose(report.condition_number, kappa, rtol=1e-14)
    # The condition number is that of numpy's 2-norm definition.
    np.testing.assert_allclose(
        kappa_m[::60], np.linalg.cond(wrench_matrix(kin, [0], [RPS_AXIS])[::60]), rtol=1e-10
    )


def expected_stroke_message(kin, min_length, max_length):
    bad = (kin.length < min_length) | (kin.length > max_length)
    step = np.flatnonzero(bad.any(axis=1))[0]
    limb = np.flatnonzero(bad[step])[0]
    return (
        f"limb {limb + 1} at t = {kin.time[step]:.3f} s: length {kin.length[step, limb]:.3f} m "
        f"outside the stroke [{min_length:.3f}, {max_length:.3f}] m"
    )


@pytest.mark.parametrize("limits", [(0.95, MAX_LENGTH), (MIN_LENGTH, 1.0)])
def test_stroke_violation_is_refused_naming_limb_and_time(limits):
    A, b = geometry()
    kin = inverse_kinematics(reference_circle(np.linspace(0, 1, 101)), A, b)
    min_length, max_length = limits
    with pytest.raises(WorkspaceError) as excinfo:
        check_workspace(kin, **{**LIMITS, "min_length": min_length, "max_length": max_length})
    assert str(excinfo.value) == expected_stroke_message(kin, min_length, max_length)
    assert re.fullmatch(
        r"limb \d at t = \d\.\d{3} s: length .* m outside the stroke .* m", str(excinfo.value)
    )


def test_stroke_violation_at_a_later_time_names_that_time():
    # Every limb shortens along the paper's arc (B moves towards the base), so a minimum length
    # between the first and the last shortest limb fails only in the second half of the motion.
    A, b = geometry()
    kin = inverse_kinematics(reference_circle(np.linspace(0, 1, 101)), A, b)
    min_length = float(np.median(kin.length.min(axis=1)))
    with pytest.raises(WorkspaceError) as excinfo:
        check_workspace(kin, **{**LIMITS, "min_length": min_length})
    message = str(excinfo.value)
    assert message == expected_stroke_message(kin, min_length, MAX_LENGTH)
    assert message.startswith("limb 1 at t = 0.5")


def test_untwisted_layout_is_singular_and_refused():
    # docs/reference-geometry.md: "no twist between base and platform angles" is singular. With
    # delta_k = 0 and R = Rz(pi/2), R b_k = (r_p / R_b) A_k, so every limb line A_k + s (S_k - A_k)
    # passes through the point p / (1 - r_p / R_b): five concurrent lines span only the three forces
    # through that point, and with the R-P-S constraint the wrench matrix has rank 4.
    A, b = geometry(twists=np.zeros(5))
    kin = inverse_kinematics(reference_circle(np.linspace(0, 1, 11)), A, b)
    sigma = np.linalg.svd(wrench_matrix(kin, [0], [RPS_AXIS]), compute_uv=False)
    assert np.all(sigma[:, -2:] < 1e-14 * sigma[:, :1])
    assert np.all(condition_number(wrench_matrix(kin, [0], [RPS_AXIS])) > 1e12)
    with pytest.raises(
        WorkspaceError,
        match=r"^t = 0\.000 s: condition number of the wrench "
        r"matrix .* exceeds 100 \(near-singular pose\)$",
    ):
        check_workspace(kin, **LIMITS)


def test_limb_names_are_used_in_messages():
    A, b = geometry()
    kin = inverse_kinematics(
        reference_circle(np.linspace(0, 1, 5), center=(0.92, -0.15, 0.01)), A, b
    )
    names = ("RPS", "U2", "U3", "U4", "U5")
    with pytest.raises(WorkspaceError, match=r"^limb RPS at t = 0\.000 s: joint S_RPS is"):
        check_workspace(kin, **LIMITS, limb_names=names)


def test_results_are_immutable():
    A, b = geometry()
    kin = inverse_kinematics(reference_circle(np.linspace(0, 1, 5)), A, b)
    assert isinstance(kin, LimbKinematics) and kin.n_limbs == 5
    with pytest.raises(ValueError):
        kin.length[0, 0] = 0.0


@pytest.mark.parametrize(
    "call",
    [
        lambda kin, A, b: inverse_kinematics(reference_circle([0.0]), A[:4], b),
        lambda kin, A, b: inverse_kinematics(reference_circle([0.0]), A[:, :2], b[:, :2]),
        lambda kin, A, b: wrench_matrix(kin, [0], [[0.0, 0.0, 0.0]]),
        lambda kin, A, b: wrench_matrix(kin, [7], [RPS_AXIS]),
        lambda kin, A, b: wrench_matrix(kin, [0], [RPS_AXIS], characteristic_length=0.0),
        lambda kin, A, b: check_workspace(kin, **{**LIMITS, "min_length": 2.0}),
        lambda kin, A, b: check_workspace(kin, **LIMITS, limb_names=("1", "2")),
        lambda kin, A, b: kin.point_acceleration(np.zeros(4)),
    ],
)
def test_bad_arguments_raise_config_error(call):
    A, b = geometry()
    kin = inverse_kinematics(reference_circle(np.linspace(0, 1, 3)), A, b)
    with pytest.raises(ConfigError):
        call(kin, A, b)
