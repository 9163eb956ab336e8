"""Inverse kinematics of the limbs and the singularity measure (the workspace limits that use
them are :mod:`elastokin.model.limits`).

Conventions
-----------
* Fixed frame for every vector; the base is fixed, so the base joints A_m do not move.
* Limb m (index ``m`` from 0; names for messages are given separately): spherical joint
  ``S_m = p + R b_m``, arm ``r_m = R b_m = S_m - p`` (from the platform reference point B),
  limb vector ``d_m = S_m - A_m = L_m e_m`` with length ``L_m`` (m) and unit direction ``e_m``.
* All rates are analytic, obtained by differentiating ``d = L e`` and ``S = p + R b``:
  ``L' = e.d'``, ``L'' = e'.d' + e.d''``, ``e' = (d' - L' e)/L``,
  ``e'' = (d'' - L'' e - 2 L' e')/L``, ``S' = p' + w x r``, ``S'' = p'' + w' x r + w x (w x r)``.
* A limb does not spin about its own axis: its angular velocity is ``e x e'`` and its angular
  acceleration ``e x e''``.
* Wrench rows are (force, moment about B) of unit forces, with the moment divided by a
  characteristic length ``L_c`` (default 1 m, i.e. moments in N m per N) so that the condition
  number can be made dimensionally homogeneous.
* Arrays have time as their leading axis (n instants) and the limb as the next one (5 limbs, or any
  number).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, fields

import numpy as np
from numpy.typing import ArrayLike

from ..errors import ConfigError, WorkspaceError
from .spatial import cross
from .trajectory import PoseHistory, _frozen_array

__all__ = [
    "LimbKinematics",
    "condition_number",
    "inverse_kinematics",
    "rps_constraint_residual",
    "wrench_matrix",
]


@dataclass(frozen=True)
class LimbKinematics:
    """Nominal (rigid-body) motion of every limb at ``n`` instants.

    Attributes
    ----------
    time : ndarray, shape (n,)
        Instants, s.
    base_points : ndarray, shape (m, 3)
        Base joint centres A_m, fixed frame, m.
    joint_position : ndarray, shape (n, m, 3)
        Spherical joint centres S_m, m.
    arm : ndarray, shape (n, m, 3)
        ``r_m = S_m - p``, m.
    joint_velocity, joint_acceleration : ndarray, shape (n, m, 3)
        Velocity (m/s) and acceleration (m/s^2) of S_m.
    length, length_rate, length_acceleration : ndarray, shape (n, m)
        ``L_m`` (m), ``L_m'`` (m/s), ``L_m''`` (m/s^2), joint centre to joint centre.
    direction, direction_rate, direction_acceleration : ndarray, shape (n, m, 3)
        Unit limb direction ``e_m`` (from A_m to S_m), ``e_m'`` (1/s), ``e_m''`` (1/s^2).
    angular_velocity, angular_acceleration : ndarray, shape (n, m, 3)
        ``e x e'`` (rad/s) and ``e x e''`` (rad/s^2) of the limb.
    """

    time: np.ndarray
    base_points: np.ndarray
    joint_position: np.ndarray
    arm: np.ndarray
    joint_velocity: np.ndarray
    joint_acceleration: np.ndarray
    length: np.ndarray
    length_rate: np.ndarray
    length_acceleration: np.ndarray
    direction: np.ndarray
    direction_rate: np.ndarray
    direction_acceleration: np.ndarray
    angular_velocity: np.ndarray
    angular_acceleration: np.ndarray

    def __post_init__(self) -> None:
        for field in fields(self):
            object.__setattr__(self, field.name, _frozen_array(getattr(self, field.name)))

    @property
    def n_limbs(self) -> int:
        """Number of limbs m."""
        return self.base_points.shape[0]

    @property
    def sliding_acceleration(self) -> np.ndarray:
        """(n, m, 3) ``L'' e + 2 L' e'``, m/s^2: the part of :meth:`point_acceleration` that
        does not depend on the point's distance s from A_m (the rest is ``s e''``)."""
        return (self.length_acceleration[..., None] * self.direction
                + 2.0 * self.length_rate[..., None] * self.direction_rate)

    def point_acceleration(self, s: ArrayLike) -> np.ndarray:
        """Nominal acceleration of material points of the extensible link.

        The link slides with the limb's extension, so a point at distance ``s`` from A_m moves with
        ``s' = L'`` and ``s'' = L''``: ``a = L'' e + 2 L' e' + s e''`` (the base joint is fixed).

        Parameters
        ----------
        s : array_like
            Distance of the point from the base joint A_m along the limb, m: either broadcastable
            to (n, m), one point per limb and instant, or of shape (n, m, ...) with leading axes
            broadcastable to (n, m) and any trailing axes (e.g. the nodes of a mesh), several
            points per limb.

        Returns
        -------
        ndarray, shape (n, m, 3) or (n, m, ..., 3)
            Acceleration, m/s^2, fixed frame. At ``s = L`` it equals the joint acceleration of S_m.
        """
        shape = self.length.shape
        s_arr = np.asarray(s, dtype=float)
        extra = s_arr.shape[2:]
        try:
            s_b = np.broadcast_to(s_arr, shape + extra)
        except ValueError:
            raise ConfigError(
                f"s must be broadcastable to (n, m) = {shape} or have shape (n, m, ...), "
                f"got shape {s_arr.shape}"
            ) from None
        # Per-limb quantities gain one axis per trailing point axis of s before the vector axis.
        expand = (slice(None), slice(None)) + (None,) * len(extra)
        return (self.sliding_acceleration[expand]
                + s_b[..., None] * self.direction_acceleration[expand])


def _as_points(value: ArrayLike, name: str) -> np.ndarray:
    points = np.asarray(value, dtype=float)
    if points.ndim != 2 or points.shape[1] != 3 or points.shape[0] == 0:
        raise ConfigError(f"{name} must have shape (m, 3), got {points.shape}")
    if not np.all(np.isfinite(points)):
        raise ConfigError(f"{name} must be finite")
    return points


def _unit_axis(axis: ArrayLike, name: str) -> np.ndarray:
    a = np.asarray(axis, dtype=float)
    if a.shape != (3,) or not np.all(np.isfinite(a)):
        raise ConfigError(f"{name} must be 3 finite numbers, got {axis!r}")
    norm = np.linalg.norm(a)
    if norm == 0.0:
        raise ConfigError(f"{name} must be a non-zero vector, got {axis!r}")
    return a / norm


def _dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.einsum("...i,...i->...", a, b)


def inverse_kinematics(
    poses: PoseHistory, base_points: ArrayLike, platform_points: ArrayLike
) -> LimbKinematics:
    """Limb lengths, directions and their rates for a platform pose history.

    Parameters
    ----------
    poses : PoseHistory
        Nominal platform motion (n instants).
    base_points : array_like, shape (m, 3)
        Base joint centres A_m in the fixed frame, m.
    platform_points : array_like, shape (m, 3)
        Spherical joint centres b_m in the platform frame, relative to B, m.

    Returns
    -------
    LimbKinematics

    Raises
    ------
    ConfigError
        If the point arrays have the wrong shape.
    WorkspaceError
        If a spherical joint coincides with its base joint (zero limb length).
    """
    A = _as_points(base_points, "base_points")
    b = _as_points(platform_points, "platform_points")
    if A.shape != b.shape:
        raise ConfigError(
            f"base_points and platform_points must have the same shape, got {A.shape} and {b.shape}"
        )
    p, v, a = poses.position, poses.velocity, poses.acceleration
    w, w_dot = poses.angular_velocity[:, None, :], poses.angular_acceleration[:, None, :]

    r = np.einsum("nij,mj->nmi", poses.rotation, b)
    S = p[:, None, :] + r
    S_dot = v[:, None, :] + cross(w, r)
    S_ddot = a[:, None, :] + cross(w_dot, r) + cross(w, cross(w, r))

    d = S - A
    L = np.linalg.norm(d, axis=-1)
    if np.any(L == 0.0):
        step, limb = np.argwhere(L == 0.0)[0]
        raise WorkspaceError(
            f"limb index {limb} at t = {_format_time(poses.time[step])} s: the spherical joint "
            "coincides with the base joint (zero length)"
        )
    # A is fixed, so d' = S' and d'' = S''.
    e = d / L[..., None]
    L_dot = _dot(e, S_dot)
    e_dot = (S_dot - L_dot[..., None] * e) / L[..., None]
    L_ddot = _dot(e_dot, S_dot) + _dot(e, S_ddot)
    e_ddot = (S_ddot - L_ddot[..., None] * e - 2.0 * L_dot[..., None] * e_dot) / L[..., None]

    return LimbKinematics(
        time=poses.time,
        base_points=A,
        joint_position=S,
        arm=r,
        joint_velocity=S_dot,
        joint_acceleration=S_ddot,
        length=L,
        length_rate=L_dot,
        length_acceleration=L_ddot,
        direction=e,
        direction_rate=e_dot,
        direction_acceleration=e_ddot,
        angular_velocity=cross(e, e_dot),
        angular_acceleration=cross(e, e_ddot),
    )


def wrench_matrix(
    kin: LimbKinematics,
    constraint_limbs: Sequence[int],
    constraint_axes: ArrayLike,
    *,
    characteristic_length: float = 1.0,
) -> np.ndarray:
    """Unit wrenches that the limbs can exert on the platform, one row each.

    Row m (for every limb): ``(e_m, (r_m x e_m) / L_c)``, the actuated force along the limb line.
    Then, for each R-P-S limb k with revolute axis n_k: ``(n_k, (r_k x n_k) / L_c)``, the constraint
    force through S_k along the revolute axis. Moments are about the platform reference point B.
    With 5 limbs and 1 R-P-S limb the matrix is 6 x 6; platform statics reads ``W.T @ f = w`` for
    the limb forces and constraint force ``f`` (N) balancing a wrench ``w = (F, M / L_c)``.

    Parameters
    ----------
    kin : LimbKinematics
        Limb kinematics (n instants, m limbs).
    constraint_limbs : sequence of int
        Indices (from 0) of the R-P-S limbs.
    constraint_axes : array_like, shape (k, 3)
        Their revolute axes in the fixed frame (normalised here).
    characteristic_length : float, optional
        ``L_c`` > 0 dividing the moment columns, m. The default 1 m gives moments in N m per N.

    Returns
    -------
    ndarray, shape (n, m + k, 6)
        Dimensionless if ``L_c`` is used as the unit of the moment arm.
    """
    limbs = [int(k) for k in constraint_limbs]
    axes = np.asarray(constraint_axes, dtype=float).reshape(-1, 3) if limbs else np.zeros((0, 3))
    if axes.shape[0] != len(limbs):
        raise ConfigError(
            f"constraint_axes must have one axis per constraint limb ({len(limbs)}), "
            f"got shape {np.shape(constraint_axes)}"
        )
    for k in limbs:
        if not 0 <= k < kin.n_limbs:
            raise ConfigError(f"constraint limb index must be in [0, {kin.n_limbs}), got {k}")
    Lc = float(characteristic_length)
    if not (np.isfinite(Lc) and Lc > 0.0):
        raise ConfigError(f"characteristic_length must be > 0 m, got {characteristic_length!r}")
    n_axes = np.array([_unit_axis(x, "constraint axis") for x in axes]).reshape(-1, 3)

    e, r = kin.direction, kin.arm
    limb_rows = np.concatenate([e, cross(r, e) / Lc], axis=-1)
    n_t = np.broadcast_to(n_axes, (len(kin.time), len(limbs), 3))
    r_c = r[:, limbs, :]
    constraint_rows = np.concatenate([n_t, cross(r_c, n_t) / Lc], axis=-1)
    return np.concatenate([limb_rows, constraint_rows], axis=1)


#: Stacks of up to this many matrices go to LAPACK's SVD (numpy's stacked ``svd``), larger ones
#: to the compiled Jacobi rotations. The rotations are about three times faster a matrix (the
#: reference path's 30,001 instants: 0.03 s against 0.10 s), but loading them costs a process
#: that has not loaded numba about 0.65 s, as long as LAPACK takes for some 200,000 matrices:
#: the workflow's check of every motion at 201 instants, in the process that reads the
#: Snakefile, takes 1 ms instead. Every case's path (thousands of instants) stays on the
#: rotations.
LAPACK_UP_TO = 1000


def condition_number(W: ArrayLike) -> np.ndarray:
    """2-norm condition number of each matrix in a stack.

    Parameters
    ----------
    W : array_like, shape (n, i, j)
        Wrench matrices.

    Returns
    -------
    ndarray, shape (n,)
        Largest over smallest singular value, dimensionless; ``inf`` where the smallest is 0
        (an exactly rank-deficient matrix), NaN for one with a non-finite entry.

    Notes
    -----
    Stacks of more than :data:`LAPACK_UP_TO` matrices: the singular values come from compiled
    one-sided Jacobi rotations (:func:`elastokin.model.singular_values.extreme_singular_values`),
    which find the smallest to a few ε relative to itself. Smaller stacks: from LAPACK, whose
    smallest singular value is accurate to ε relative to the largest, so κ to about ε κ
    relative (1e-14 at the workspace limit κ = 100 of the reference robot). Both agree to
    round-off on the reference path (2e-15 relative, measured).
    """
    W = np.asarray(W, dtype=float)
    stack = W.reshape((-1,) + W.shape[-2:])
    if stack.shape[0] <= LAPACK_UP_TO:
        sigma = _extreme_singular_values_lapack(stack)
    else:
        from .singular_values import extreme_singular_values  # compiled: imported where used

        sigma = extreme_singular_values(np.ascontiguousarray(stack))
    with np.errstate(divide="ignore", invalid="ignore"):
        return (sigma[:, 0] / sigma[:, 1]).reshape(W.shape[:-2])


def _extreme_singular_values_lapack(W: np.ndarray) -> np.ndarray:
    """(n, 2): the largest and the smallest singular value of each matrix of ``W`` (n, r, c)
    by LAPACK; NaN for a matrix with a non-finite entry (which LAPACK refuses)."""
    out = np.full((W.shape[0], 2), np.nan)
    finite = np.isfinite(W).all(axis=(1, 2))
    if finite.any():
        sigma = np.linalg.svd(W[finite], compute_uv=False)
        out[finite] = sigma[:, [0, -1]]
    return out


def rps_constraint_residual(
    kin: LimbKinematics, base_points: ArrayLike, limb_index: int, axis: ArrayLike
) -> np.ndarray:
    """Distance of an R-P-S joint S_m from the plane of its revolute joint.

    The revolute joint at A_m with axis n keeps the limb in the plane through A_m normal to n.

    Parameters
    ----------
    kin : LimbKinematics
        Limb kinematics (n instants).
    base_points : array_like, shape (m, 3)
        Base joint centres A_m in the fixed frame, m.
    limb_index : int
        Index (from 0) of the R-P-S limb.
    axis : array_like, shape (3,)
        Revolute axis n in the fixed frame (normalised here).

    Returns
    -------
    ndarray, shape (n,)
        Signed distance ``n . (S_m - A_m)``, m.
    """
    A = _as_points(base_points, "base_points")
    m = int(limb_index)
    if not 0 <= m < kin.joint_position.shape[1] or A.shape[0] != kin.joint_position.shape[1]:
        raise ConfigError(
            f"limb_index {limb_index!r} and base_points of shape {A.shape} do not match "
            f"{kin.joint_position.shape[1]} limbs"
        )
    n = _unit_axis(axis, "axis")
    return (kin.joint_position[:, m, :] - A[m]) @ n


def _format_time(t: float) -> str:
    # Millisecond resolution reads best for the study's grids; finer grids keep their digits.
    return f"{t:.3f}" if abs(t - round(t, 3)) < 1e-9 else f"{t:.6g}"
