"""Platform pose trajectories: rotation convention and analytic rates against finite differences.

The truth for every rate is a fourth-order central difference of the positions or of R(t) with
step h = 1e-3 s; its truncation error (~h^4 |f^(5)| / 30) and round-off (~eps |f| / h^2 for the
second derivative) stay below 2e-9 for these slow, smooth histories (measured), so 1e-7 is safe.
"""

import numpy as np
import pytest

from elastokin.errors import ConfigError
from elastokin.model.trajectory import (
    PoseHistory,
    angular_rates,
    circle,
    constant_pose,
    quintic,
    rotation_matrix,
)

H = 1e-3  # finite-difference step, s
FD_TOL = 1e-7

PAPER_CENTER = (0.92, -0.15, 0.0)
PAPER_ORIENTATION = (0.0, 0.0, np.pi / 2)


def d1(f, t):
    """Fourth-order central first derivative of f at times t."""
    return (-f(t + 2 * H) + 8 * f(t + H) - 8 * f(t - H) + f(t - 2 * H)) / (12 * H)


def d2(f, t):
    """Fourth-order central second derivative of f at times t."""
    return (-f(t + 2 * H) + 16 * f(t + H) - 30 * f(t) + 16 * f(t - H) - f(t - 2 * H)) / (12 * H**2)


def vee(skew):
    """Axial vector of the skew-symmetric part of a stack of 3x3 matrices."""
    s = 0.5 * (skew - np.swapaxes(skew, -1, -2))
    return np.stack([s[..., 2, 1], s[..., 0, 2], s[..., 1, 0]], axis=-1)


def rot_x(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def rot_y(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def rot_z(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def random_angle_history(seed):
    """Smooth random X-Y-Z angles theta(t) = a + b sin(w t + phi) and their exact derivatives."""
    rng = np.random.default_rng(seed)
    a, b = rng.uniform(-1.5, 1.5, 3), rng.uniform(0.2, 1.0, 3)
    w, phi = rng.uniform(0.5, 3.0, 3), rng.uniform(0, 2 * np.pi, 3)

    def theta(t):
        return a + b * np.sin(np.multiply.outer(t, w) + phi)

    def theta_dot(t):
        return b * w * np.cos(np.multiply.outer(t, w) + phi)

    def theta_ddot(t):
        return -b * w**2 * np.sin(np.multiply.outer(t, w) + phi)

    return theta, theta_dot, theta_ddot


def test_rotation_matrix_is_a_rotation_built_as_rz_ry_rx():
    rng = np.random.default_rng(1)
    angles = rng.uniform(-np.pi, np.pi, (50, 3))
    R = rotation_matrix(angles)
    assert R.shape == (50, 3, 3)
    np.testing.assert_allclose(
        R @ np.swapaxes(R, 1, 2), np.broadcast_to(np.eye(3), R.shape), atol=1e-14
    )
    np.testing.assert_allclose(np.linalg.det(R), 1.0, atol=1e-14)
    by_hand = np.array([rot_z(g) @ rot_y(b) @ rot_x(a) for a, b, g in angles])
    np.testing.assert_allclose(R, by_hand, atol=1e-15)


def test_rotation_matrix_broadcasts_over_leading_axes():
    angles = np.random.default_rng(2).uniform(-1, 1, (4, 5, 3))
    R = rotation_matrix(angles)
    assert R.shape == (4, 5, 3, 3)
    np.testing.assert_allclose(R[2, 3], rotation_matrix(angles[2, 3]), atol=0)


def test_paper_home_orientation_is_a_quarter_turn_about_z():
    # docs/reference-geometry.md: the pose (0, 0, pi/2) gives R0 = Rz(pi/2).
    np.testing.assert_allclose(rotation_matrix(PAPER_ORIENTATION), rot_z(np.pi / 2), atol=1e-16)


@pytest.mark.parametrize("seed", [0, 1, 2, 3])
def test_angular_rates_match_finite_differences_of_rotation(seed):
    theta, theta_dot, theta_ddot = random_angle_history(seed)
    t = np.linspace(0.1, 2.0, 25)
    omega, omega_dot = angular_rates(theta(t), theta_dot(t), theta_ddot(t))

    def R(tt):
        return rotation_matrix(theta(tt))

    # omega^ = R' R^T; differentiating, omega'^ = skew(R'' R^T) because R' R'^T is symmetric.
    R_t = R(t)
    Rt_T = np.swapaxes(R_t, 1, 2)
    np.testing.assert_allclose(omega, vee(d1(R, t) @ Rt_T), atol=FD_TOL)
    np.testing.assert_allclose(omega_dot, vee(d2(R, t) @ Rt_T), atol=FD_TOL)


def test_angular_rates_of_single_axis_motion():
    # Pure gamma motion is a rotation about the fixed Z axis: omega = gamma' e_z.
    omega, omega_dot = angular_rates([0.3, -0.2, 1.0], [0.0, 0.0, 2.0], [0.0, 0.0, -1.0])
    np.testing.assert_allclose(omega, [0, 0, 2.0], atol=1e-15)
    np.testing.assert_allclose(omega_dot, [0, 0, -1.0], atol=1e-15)


def paper_circle(t, **kwargs):
    return circle(t, PAPER_CENTER, 0.03, 2.0, PAPER_ORIENTATION, **kwargs)


def test_paper_circle_starts_at_its_printed_point():
    # paper (17) at t = 0: x = 0.920 + 0.03 = 0.95, y = -0.15, z = 0.
    poses = paper_circle(np.array([0.0]))
    np.testing.assert_allclose(poses.position[0], [0.95, -0.15, 0.0], atol=1e-15)
    np.testing.assert_allclose(poses.velocity[0], [0.0, 0.06, 0.0], atol=1e-15)
    np.testing.assert_allclose(poses.acceleration[0], [-0.12, 0.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(poses.rotation[0], rot_z(np.pi / 2), atol=1e-16)


@pytest.mark.parametrize("phase", [0.0, 0.7])
def test_circle_rates_match_finite_differences(phase):
    t = np.linspace(0.0, 1.0, 21)
    poses = paper_circle(t, phase=phase)

    def p(tt):
        return paper_circle(tt, phase=phase).position

    np.testing.assert_allclose(poses.velocity, d1(p, t), atol=FD_TOL)
    np.testing.assert_allclose(poses.acceleration, d2(p, t), atol=FD_TOL)
    np.testing.assert_allclose(
        np.linalg.norm(poses.position - PAPER_CENTER, axis=1), 0.03, rtol=1e-14
    )
    np.testing.assert_array_equal(poses.angular_velocity, 0.0)
    np.testing.assert_array_equal(poses.angular_acceleration, 0.0)
    assert poses.time.shape == (21,) and poses.rotation.shape == (21, 3, 3)


def test_constant_pose_is_at_rest():
    poses = constant_pose(np.linspace(0, 1, 5), (0.9, 0.1, 0.0), (0.1, 0.2, 0.3))
    np.testing.assert_array_equal(poses.position, np.tile([0.9, 0.1, 0.0], (5, 1)))
    for rate in (
        poses.velocity,
        poses.acceleration,
        poses.angular_velocity,
        poses.angular_acceleration,
    ):
        np.testing.assert_array_equal(rate, 0.0)
    np.testing.assert_allclose(poses.rotation[3], rotation_matrix([0.1, 0.2, 0.3]), atol=0)


QUINTIC_ARGS = {
    "duration": 0.8,
    "start_position": (0.92, -0.15, 0.0),
    "end_position": (0.95, -0.10, 0.01),
    "start_orientation": (0.0, 0.0, np.pi / 2),
    "end_orientation": (0.2, -0.1, np.pi / 2 + 0.3),
}


def test_quintic_reaches_its_end_points_at_rest():
    poses = quintic(np.array([-0.1, 0.0, 0.8, 1.0]), **QUINTIC_ARGS)
    for k, which in ((0, "start"), (1, "start"), (2, "end"), (3, "end")):
        np.testing.assert_allclose(poses.position[k], QUINTIC_ARGS[f"{which}_position"], atol=1e-15)
        np.testing.assert_allclose(
            poses.angles[k], QUINTIC_ARGS[f"{which}_orientation"], atol=1e-15
        )
    for rate in (
        poses.velocity,
        poses.acceleration,
        poses.angular_velocity,
        poses.angular_acceleration,
    ):
        np.testing.assert_allclose(rate, 0.0, atol=1e-15)


def test_quintic_midpoint_is_halfway():
    # s(1/2) = 10/8 - 15/16 + 6/32 = 1/2 by the symmetry of the quintic blend.
    poses = quintic(np.array([0.4]), **QUINTIC_ARGS)
    midpoint = 0.5 * (np.array(QUINTIC_ARGS["start_position"]) + QUINTIC_ARGS["end_position"])
    np.testing.assert_allclose(poses.position[0], midpoint, atol=1e-15)


def test_quintic_rates_match_finite_differences():
    t = np.linspace(0.05, 0.75, 15)  # interior: the blend is only C2 at the ends
    poses = quintic(t, **QUINTIC_ARGS)

    def p(tt):
        return quintic(tt, **QUINTIC_ARGS).position

    def R(tt):
        return quintic(tt, **QUINTIC_ARGS).rotation

    Rt_T = np.swapaxes(poses.rotation, 1, 2)
    np.testing.assert_allclose(poses.velocity, d1(p, t), atol=FD_TOL)
    np.testing.assert_allclose(poses.acceleration, d2(p, t), atol=FD_TOL)
    np.testing.assert_allclose(poses.angular_velocity, vee(d1(R, t) @ Rt_T), atol=FD_TOL)
    np.testing.assert_allclose(poses.angular_acceleration, vee(d2(R, t) @ Rt_T), atol=FD_TOL)


def test_pose_history_is_immutable_and_can_be_subset():
    poses = paper_circle(np.linspace(0, 1, 11))
    with pytest.raises(ValueError):
        poses.position[0, 0] = 1.0
    sub = poses.at(slice(2, 5))
    assert isinstance(sub, PoseHistory) and len(sub) == 3
    np.testing.assert_array_equal(sub.position, poses.position[2:5])
    one = poses.at(4)
    assert one.rotation.shape == (1, 3, 3)
    np.testing.assert_array_equal(one.time, [0.4])
    np.testing.assert_array_equal(poses.at(np.array([7, 1])).time, poses.time[[7, 1]])


@pytest.mark.parametrize(
    "call",
    [
        lambda: circle(np.zeros((2, 2)), PAPER_CENTER, 0.03, 2.0, PAPER_ORIENTATION),
        lambda: circle([0.0], (0.9, 0.0), 0.03, 2.0, PAPER_ORIENTATION),
        lambda: circle([0.0], PAPER_CENTER, -0.03, 2.0, PAPER_ORIENTATION),
        lambda: circle([np.nan], PAPER_CENTER, 0.03, 2.0, PAPER_ORIENTATION),
        lambda: quintic([0.0], **{**QUINTIC_ARGS, "duration": 0.0}),
        lambda: rotation_matrix([0.0, 1.0]),
    ],
)
def test_bad_arguments_raise_config_error(call):
    with pytest.raises(ConfigError):
        call()
