"""Nominal pose trajectories of the moving platform, with analytic rates.

Conventions
-----------
* Position ``p`` is the platform reference point B (= its centre of mass) in the fixed frame, m.
* Orientation is given by fixed-axis X-Y-Z angles ``(alpha, beta, gamma)`` in rad:
  ``R = Rz(gamma) @ Ry(beta) @ Rx(alpha)``. ``R`` maps platform-frame vectors into the fixed frame.
* Angular velocity and acceleration are expressed in the FIXED frame:
  ``omega = gamma' e_z + beta' Rz(gamma) e_y + alpha' Rz(gamma) Ry(beta) e_x`` and its exact time
  derivative; no finite differences anywhere.
* Every array has time as its leading axis, of length ``n``; all functions are vectorised over time.

The trajectory functions (:func:`circle`, :func:`constant_pose`, :func:`quintic`) validate their
arguments and raise :class:`~elastokin.errors.ConfigError` on bad input.
"""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np
from numpy.typing import ArrayLike

from ..errors import ConfigError
from .spatial import cross

__all__ = [
    "PoseHistory",
    "angular_rates",
    "circle",
    "constant_pose",
    "quintic",
    "rotation_matrix",
]

_VECTOR_FIELDS = (
    "position",
    "velocity",
    "acceleration",
    "angles",
    "angular_velocity",
    "angular_acceleration",
)


def _frozen_array(value: ArrayLike) -> np.ndarray:
    # A private read-only copy keeps the frozen dataclass truly immutable: neither the caller nor a
    # consumer can change a stored history behind the back of whoever else holds it.
    array = np.array(value, dtype=float)
    array.setflags(write=False)
    return array


@dataclass(frozen=True)
class PoseHistory:
    """Nominal platform pose and its rates at ``n`` instants.

    Attributes
    ----------
    time : ndarray, shape (n,)
        Instants, s.
    position : ndarray, shape (n, 3)
        Platform reference point B (its centre of mass) in the fixed frame, m.
    velocity : ndarray, shape (n, 3)
        Velocity of B, m/s.
    acceleration : ndarray, shape (n, 3)
        Acceleration of B, m/s^2.
    angles : ndarray, shape (n, 3)
        Fixed-axis X-Y-Z angles (alpha, beta, gamma), rad.
    rotation : ndarray, shape (n, 3, 3)
        ``R = Rz(gamma) Ry(beta) Rx(alpha)``, platform frame to fixed frame.
    angular_velocity : ndarray, shape (n, 3)
        Platform angular velocity in the fixed frame, rad/s.
    angular_acceleration : ndarray, shape (n, 3)
        Platform angular acceleration in the fixed frame, rad/s^2.
    """

    time: np.ndarray
    position: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray
    angles: np.ndarray
    rotation: np.ndarray
    angular_velocity: np.ndarray
    angular_acceleration: np.ndarray

    def __post_init__(self) -> None:
        for field in fields(self):
            object.__setattr__(self, field.name, _frozen_array(getattr(self, field.name)))
        n = self.time.shape[0] if self.time.ndim == 1 else -1
        if n < 0:
            raise ConfigError(f"PoseHistory.time must be 1-D, got shape {self.time.shape}")
        for name in _VECTOR_FIELDS:
            shape = getattr(self, name).shape
            if shape != (n, 3):
                raise ConfigError(f"PoseHistory.{name} must have shape ({n}, 3), got {shape}")
        if self.rotation.shape != (n, 3, 3):
            raise ConfigError(
                f"PoseHistory.rotation must have shape ({n}, 3, 3), got {self.rotation.shape}"
            )

    def __len__(self) -> int:
        return self.time.shape[0]

    def at(self, index: int | slice | ArrayLike) -> PoseHistory:
        """Return the history restricted to a subset of instants.

        Parameters
        ----------
        index : int, slice, integer array or boolean mask
            Instants to keep. An integer keeps the time axis (length 1).

        Returns
        -------
        PoseHistory
            A new history with the selected instants, in the order given.
        """
        selected = np.atleast_1d(np.arange(len(self))[index])
        return PoseHistory(**{f.name: getattr(self, f.name)[selected] for f in fields(self)})


def _as_time(time: ArrayLike) -> np.ndarray:
    t = np.asarray(time, dtype=float)
    if t.ndim != 1 or t.size == 0:
        raise ConfigError(f"time must be a non-empty 1-D array, got shape {t.shape}")
    if not np.all(np.isfinite(t)):
        raise ConfigError("time must be finite")
    return t


def _as_vector(value: ArrayLike, name: str) -> np.ndarray:
    v = np.asarray(value, dtype=float)
    if v.shape != (3,) or not np.all(np.isfinite(v)):
        raise ConfigError(f"{name} must be 3 finite numbers, got {value!r}")
    return v


def _as_scalar(value: float, name: str) -> float:
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ConfigError(f"{name} must be a number, got {value!r}") from None
    if not np.isfinite(x):
        raise ConfigError(f"{name} must be finite, got {value!r}")
    return x


def rotation_matrix(angles: ArrayLike) -> np.ndarray:
    """Rotation matrix of fixed-axis X-Y-Z angles.

    Parameters
    ----------
    angles : array_like, shape (..., 3)
        (alpha, beta, gamma), rad: rotations about the fixed X, then Y, then Z axis.

    Returns
    -------
    ndarray, shape (..., 3, 3)
        ``R = Rz(gamma) @ Ry(beta) @ Rx(alpha)``, dimensionless.

    Examples
    --------
    >>> import numpy as np
    >>> np.round(rotation_matrix([0.0, 0.0, np.pi / 2]) @ [1.0, 0.0, 0.0], 12) + 0.0
    array([0., 1., 0.])
    """
    a = np.asarray(angles, dtype=float)
    if a.shape[-1:] != (3,):
        raise ConfigError(f"angles must have a last axis of length 3, got shape {a.shape}")
    ca, cb, cg = np.cos(a[..., 0]), np.cos(a[..., 1]), np.cos(a[..., 2])
    sa, sb, sg = np.sin(a[..., 0]), np.sin(a[..., 1]), np.sin(a[..., 2])
    # fmt: off
    rows = (
        (cg * cb, cg * sb * sa - sg * ca, cg * sb * ca + sg * sa),
        (sg * cb, sg * sb * sa + cg * ca, sg * sb * ca - cg * sa),
        (-sb,     cb * sa,                cb * ca),
    )
    # fmt: on
    return np.stack([np.stack(row, axis=-1) for row in rows], axis=-2)


def angular_rates(
    angles: ArrayLike, angle_rates: ArrayLike, angle_accelerations: ArrayLike
) -> tuple[np.ndarray, np.ndarray]:
    """Angular velocity and acceleration in the fixed frame from X-Y-Z angle rates.

    Parameters
    ----------
    angles : array_like, shape (..., 3)
        (alpha, beta, gamma), rad.
    angle_rates : array_like, shape (..., 3)
        Their time derivatives, rad/s.
    angle_accelerations : array_like, shape (..., 3)
        Their second time derivatives, rad/s^2.

    Returns
    -------
    omega : ndarray, shape (..., 3)
        ``gamma' e_z + beta' e_beta + alpha' e_alpha`` with ``e_beta = Rz(gamma) e_y`` and
        ``e_alpha = Rz(gamma) Ry(beta) e_x``, rad/s, fixed frame.
    omega_dot : ndarray, shape (..., 3)
        Exact time derivative of ``omega``, rad/s^2, fixed frame.
    """
    a = np.asarray(angles, dtype=float)
    rate = np.broadcast_to(np.asarray(angle_rates, dtype=float), a.shape)
    accel = np.broadcast_to(np.asarray(angle_accelerations, dtype=float), a.shape)
    beta, gamma = a[..., 1], a[..., 2]
    cb, sb, cg, sg = np.cos(beta), np.sin(beta), np.cos(gamma), np.sin(gamma)
    zero, one = np.zeros_like(beta), np.ones_like(beta)
    e_alpha = np.stack([cg * cb, sg * cb, -sb], axis=-1)
    e_beta = np.stack([-sg, cg, zero], axis=-1)
    e_gamma = np.stack([zero, zero, one], axis=-1)
    d_alpha, d_beta, d_gamma = rate[..., 0:1], rate[..., 1:2], rate[..., 2:3]
    omega = d_alpha * e_alpha + d_beta * e_beta + d_gamma * e_gamma
    # The joint axes move: e_beta turns with gamma' e_z, e_alpha with gamma' e_z + beta' e_beta, so
    # d/dt e = (angular velocity of the frame carrying it) x e.
    e_beta_dot = cross(d_gamma * e_gamma, e_beta)
    e_alpha_dot = cross(d_gamma * e_gamma + d_beta * e_beta, e_alpha)
    omega_dot = (
        accel[..., 0:1] * e_alpha
        + accel[..., 1:2] * e_beta
        + accel[..., 2:3] * e_gamma
        + d_alpha * e_alpha_dot
        + d_beta * e_beta_dot
    )
    return omega, omega_dot


def _pose_history(
    time: np.ndarray,
    position: np.ndarray,
    velocity: np.ndarray,
    acceleration: np.ndarray,
    angles: np.ndarray,
    angle_rates: np.ndarray,
    angle_accelerations: np.ndarray,
) -> PoseHistory:
    omega, omega_dot = angular_rates(angles, angle_rates, angle_accelerations)
    return PoseHistory(
        time=time,
        position=position,
        velocity=velocity,
        acceleration=acceleration,
        angles=angles,
        rotation=rotation_matrix(angles),
        angular_velocity=omega,
        angular_acceleration=omega_dot,
    )


def circle(
    time: ArrayLike,
    center: ArrayLike,
    radius: float,
    angular_rate: float,
    orientation: ArrayLike,
    phase: float = 0.0,
) -> PoseHistory:
    """Circle of B in a plane z = const at constant orientation (paper (17)).

    ``x = cx + r cos(w t + phase)``, ``y = cy + r sin(w t + phase)``, ``z = cz``.

    Parameters
    ----------
    time : array_like, shape (n,)
        Instants, s.
    center : array_like, shape (3,)
        Centre (cx, cy, cz) of the circle in the fixed frame, m.
    radius : float
        Radius r >= 0, m.
    angular_rate : float
        Rate w of the polar angle, rad/s (negative runs clockwise about +Z).
    orientation : array_like, shape (3,)
        Constant X-Y-Z angles (alpha, beta, gamma), rad.
    phase : float, optional
        Polar angle at t = 0, rad.

    Returns
    -------
    PoseHistory

    Examples
    --------
    The paper's trajectory starts at (0.95, -0.15, 0) m:

    >>> import numpy as np
    >>> poses = circle([0.0], [0.92, -0.15, 0.0], 0.03, 2.0, [0.0, 0.0, np.pi / 2])
    >>> np.round(poses.position[0], 12) + 0.0
    array([ 0.95, -0.15,  0.  ])
    """
    t = _as_time(time)
    c = _as_vector(center, "center")
    r = _as_scalar(radius, "radius")
    if r < 0.0:
        raise ConfigError(f"radius must be >= 0 m, got {radius!r}")
    w = _as_scalar(angular_rate, "angular_rate")
    theta0 = _as_vector(orientation, "orientation")
    phi = w * t + _as_scalar(phase, "phase")
    cos, sin, zero = np.cos(phi), np.sin(phi), np.zeros_like(t)
    position = c + r * np.stack([cos, sin, zero], axis=-1)
    velocity = r * w * np.stack([-sin, cos, zero], axis=-1)
    acceleration = -(r * w**2) * np.stack([cos, sin, zero], axis=-1)
    angles = np.broadcast_to(theta0, (t.size, 3))
    still = np.zeros((t.size, 3))
    return _pose_history(t, position, velocity, acceleration, angles, still, still)


def constant_pose(time: ArrayLike, position: ArrayLike, orientation: ArrayLike) -> PoseHistory:
    """Platform at rest in one pose.

    Parameters
    ----------
    time : array_like, shape (n,)
        Instants, s.
    position : array_like, shape (3,)
        Position of B in the fixed frame, m.
    orientation : array_like, shape (3,)
        X-Y-Z angles (alpha, beta, gamma), rad.

    Returns
    -------
    PoseHistory
        Zero velocities and accelerations.
    """
    t = _as_time(time)
    p = np.broadcast_to(_as_vector(position, "position"), (t.size, 3))
    angles = np.broadcast_to(_as_vector(orientation, "orientation"), (t.size, 3))
    still = np.zeros((t.size, 3))
    return _pose_history(t, p, still, still, angles, still, still)


def quintic(
    time: ArrayLike,
    duration: float,
    start_position: ArrayLike,
    end_position: ArrayLike,
    start_orientation: ArrayLike,
    end_orientation: ArrayLike,
) -> PoseHistory:
    """Smooth point-to-point move with zero velocity and acceleration at both ends.

    With ``tau = clip(t / duration, 0, 1)`` and ``s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5``, position
    and X-Y-Z angles are ``start + s (end - start)``. Before t = 0 the platform rests at the start,
    after ``duration`` at the end.

    Parameters
    ----------
    time : array_like, shape (n,)
        Instants, s.
    duration : float
        Duration T > 0 of the move, s.
    start_position, end_position : array_like, shape (3,)
        Position of B at t <= 0 and t >= T, m.
    start_orientation, end_orientation : array_like, shape (3,)
        X-Y-Z angles at t <= 0 and t >= T, rad (interpolated component-wise).

    Returns
    -------
    PoseHistory
    """
    t = _as_time(time)
    T = _as_scalar(duration, "duration")
    if T <= 0.0:
        raise ConfigError(f"duration must be > 0 s, got {duration!r}")
    p0 = _as_vector(start_position, "start_position")
    dp = _as_vector(end_position, "end_position") - p0
    a0 = _as_vector(start_orientation, "start_orientation")
    da = _as_vector(end_orientation, "end_orientation") - a0
    # Clipping tau makes the rates vanish outside [0, T] too, since s' and s'' are 0 at tau = 0, 1.
    tau = np.clip(t / T, 0.0, 1.0)[:, None]
    s = tau**3 * (10.0 - 15.0 * tau + 6.0 * tau**2)
    s_dot = 30.0 * tau**2 * (1.0 - tau) ** 2 / T
    s_ddot = 60.0 * tau * (1.0 - tau) * (1.0 - 2.0 * tau) / T**2
    return _pose_history(
        t, p0 + s * dp, s_dot * dp, s_ddot * dp, a0 + s * da, s_dot * da, s_ddot * da
    )
