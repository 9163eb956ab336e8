"""The limits of the workspace along a motion: the stroke of the limbs, the plane of each
R-P-S limb's revolute joint and the distance from a singularity (the condition number of the
wrench matrix). :func:`workspace_violations` evaluates them instant by instant,
:func:`check_workspace` refuses a motion that breaks one, with one line.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from ..errors import ConfigError, WorkspaceError
from .kinematics import (
    LimbKinematics,
    _format_time,
    condition_number,
    rps_constraint_residual,
    wrench_matrix,
)
from .trajectory import _frozen_array


@dataclass(frozen=True)
class WorkspaceReport:
    """Measures computed by :func:`check_workspace` for an admissible trajectory.

    Attributes
    ----------
    time : ndarray, shape (n,)
        Instants, s.
    condition_number : ndarray, shape (n,)
        2-norm condition number of the wrench matrix (see :func:`wrench_matrix`), dimensionless.
    characteristic_length : float
        Length ``L_c`` that divided the moment columns, m.
    rps_limbs : tuple of int
        Indices of the R-P-S limbs, in the order of the columns of ``rps_residual``.
    rps_residual : ndarray, shape (n, k)
        Signed distance ``n . (S_m - A_m)`` of each R-P-S joint S_m from its constraint plane, m.
    """

    time: np.ndarray
    condition_number: np.ndarray
    characteristic_length: float
    rps_limbs: tuple[int, ...]
    rps_residual: np.ndarray


def _first_violation(bad: np.ndarray) -> tuple[int, int] | None:
    # bad has shape (n, columns): the earliest instant, then the first column at that instant.
    hits = np.argwhere(bad)
    return (int(hits[0, 0]), int(hits[0, 1])) if hits.size else None


@dataclass(frozen=True)
class WorkspaceViolations:
    """Where a motion leaves the workspace, instant by instant (True: violated; NaN counts as
    violated): ``outside_stroke`` (n, limbs), ``off_plane`` (n, R-P-S limbs), ``near_singular``
    (n,); and the measures they come from."""

    outside_stroke: np.ndarray
    off_plane: np.ndarray
    near_singular: np.ndarray
    rps_limbs: tuple[int, ...]
    rps_residual: np.ndarray
    condition_number: np.ndarray

    @property
    def any(self) -> np.ndarray:
        """(n,): the instants that violate at least one limit."""
        return self.outside_stroke.any(axis=1) | self.off_plane.any(axis=1) | self.near_singular


def workspace_violations(
    kin: LimbKinematics,
    *,
    min_length: float,
    max_length: float,
    rps_limbs: Mapping[int, ArrayLike],
    plane_tolerance: float,
    max_condition_number: float,
    characteristic_length: float = 1.0,
    base_points: ArrayLike | None = None,
) -> WorkspaceViolations:
    """The workspace limits of :func:`check_workspace` evaluated at every instant, without
    refusing anything (a workspace map masks the poses that violate them)."""
    A = kin.base_points if base_points is None else base_points
    limbs = tuple(int(k) for k in rps_limbs)
    axes = [rps_limbs[k] for k in rps_limbs]
    residual = np.zeros((len(kin.time), len(limbs)))
    for j, (k, axis) in enumerate(zip(limbs, axes, strict=True)):
        residual[:, j] = rps_constraint_residual(kin, A, k, axis)
    kappa = condition_number(wrench_matrix(kin, limbs, axes,
                                           characteristic_length=characteristic_length))
    L = kin.length
    # Written as "not inside" so that NaN counts as a violation.
    return WorkspaceViolations(
        outside_stroke=~((L >= min_length) & (L <= max_length)),
        off_plane=~(np.abs(residual) <= plane_tolerance),
        near_singular=~(kappa <= max_condition_number),
        rps_limbs=limbs, rps_residual=residual, condition_number=kappa)


def check_workspace(
    kin: LimbKinematics,
    *,
    min_length: float,
    max_length: float,
    rps_limbs: Mapping[int, ArrayLike],
    plane_tolerance: float,
    max_condition_number: float,
    limb_names: Sequence[str] = ("1", "2", "3", "4", "5"),
    characteristic_length: float = 1.0,
    base_points: ArrayLike | None = None,
) -> WorkspaceReport:
    """Refuse a trajectory that leaves the stroke, the R-P-S planes or nears a singularity.

    Parameters
    ----------
    kin : LimbKinematics
        Limb kinematics (n instants, m limbs).
    min_length, max_length : float
        Admissible limb length ``min_length <= L <= max_length``, joint centre to joint centre, m.
    rps_limbs : mapping of int to array_like (3,)
        Index (from 0) of each R-P-S limb to its revolute axis in the fixed frame.
    plane_tolerance : float
        Largest admissible distance of an R-P-S joint S_m from its plane, m.
    max_condition_number : float
        Largest admissible condition number of the wrench matrix, dimensionless.
    limb_names : sequence of str, optional
        Names used in messages, one per limb.
    characteristic_length : float, optional
        ``L_c`` of :func:`wrench_matrix`, m.
    base_points : array_like, shape (m, 3), optional
        Base joint centres A_m for the R-P-S residual, m; by default those stored in ``kin``.

    Returns
    -------
    WorkspaceReport
        The condition number and R-P-S residual histories, for storage.

    Raises
    ------
    WorkspaceError
        At the earliest offending instant, one line naming the time, the limb (if any), the value
        and the admissible range. At equal times a stroke violation is reported before an R-P-S
        plane violation, and that before a near-singular pose.
    ConfigError
        If the limits or names are inconsistent.
    """
    names = tuple(str(name) for name in limb_names)
    if len(names) != kin.n_limbs:
        raise ConfigError(f"limb_names must name {kin.n_limbs} limbs, got {len(names)}: {names!r}")
    if not min_length < max_length:
        raise ConfigError(
            f"min_length must be < max_length, got {min_length!r} and {max_length!r} m"
        )
    if not plane_tolerance >= 0.0:
        raise ConfigError(f"plane_tolerance must be >= 0 m, got {plane_tolerance!r}")
    if not max_condition_number >= 1.0:
        raise ConfigError(f"max_condition_number must be >= 1, got {max_condition_number!r}")

    found = workspace_violations(
        kin, min_length=min_length, max_length=max_length, rps_limbs=rps_limbs,
        plane_tolerance=plane_tolerance, max_condition_number=max_condition_number,
        characteristic_length=characteristic_length, base_points=base_points)
    limbs, residual, kappa = found.rps_limbs, found.rps_residual, found.condition_number
    t = kin.time

    violations: list[tuple[int, str]] = []
    L = kin.length
    hit = _first_violation(found.outside_stroke)
    if hit is not None:
        step, m = hit
        where = f"limb {names[m]} at t = {_format_time(t[step])} s"
        stroke = f"[{min_length:.3f}, {max_length:.3f}] m"
        violations.append((step, f"{where}: length {L[step, m]:.3f} m outside the stroke {stroke}"))
    hit = _first_violation(found.off_plane)
    if hit is not None:
        step, j = hit
        m = limbs[j]
        where = f"limb {names[m]} at t = {_format_time(t[step])} s"
        distance = f"{abs(residual[step, j]):.1e} m"
        message = (
            f"{where}: joint S_{names[m]} is {distance} from the plane of its revolute joint "
            f"(tolerance {plane_tolerance:.3g} m)"
        )
        violations.append((step, message))
    hit = _first_violation(found.near_singular[:, None])
    if hit is not None:
        step = hit[0]
        message = (
            f"t = {_format_time(t[step])} s: condition number of the wrench matrix "
            f"{kappa[step]:.1e} exceeds {max_condition_number:.3g} (near-singular pose)"
        )
        violations.append((step, message))
    if violations:
        # min() keeps the first of equal times, so the order above sets the priority.
        raise WorkspaceError(min(violations, key=lambda item: item[0])[1])

    return WorkspaceReport(
        time=_frozen_array(t),
        condition_number=_frozen_array(kappa),
        characteristic_length=float(characteristic_length),
        rps_limbs=limbs,
        rps_residual=_frozen_array(residual),
    )
