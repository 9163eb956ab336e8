"""The poses of a workspace map and why some are out of reach: kinematics only.

A map is a grid of B's positions (x, y) in the fixed frame at one platform orientation; B's
height follows from the R-P-S constraint of the first R-P-S limb. :func:`pose_masks` gives each
pose the first workspace limit it violates (:data:`MASK_REASONS`), so that a study can refuse a
grid with no reachable pose before any job, and :mod:`elastokin.solve.workspace` analyses the
structure at the others.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from ..errors import ConfigError
from . import kinematics, limits
from .config import Case
from .trajectory import constant_pose, rotation_matrix

MASK_REASONS = ("", "outside the stroke", "off the R-P-S plane", "near a singularity")
"""The values of ``mask``: empty for a pose that is analysed."""


def grid_poses(case: Case, x, y, orientation=None):
    """The poses of a grid of platform positions (x, y) in the fixed frame, at rest: B's
    height from the R-P-S constraint of the first R-P-S limb. Returns (PoseHistory over the
    flattened grid, z (len(x), len(y)))."""
    mech = case.mechanism
    if orientation is None:
        p = case.trajectory.parameters
        orientation = p.get("orientation", p.get("start_orientation", (0.0, 0.0, 0.0)))
    X, Y = np.meshgrid(np.asarray(x, float), np.asarray(y, float), indexing="ij")
    n = X.size
    position = np.stack([X.ravel(), Y.ravel(), np.zeros(n)], axis=1)
    if mech.revolute_limbs:
        k, axis = next(iter(mech.revolute_limbs.items()))
        axis = np.asarray(axis, float)
        if abs(axis[2]) < 1e-9:
            raise ConfigError(f"mechanism.limbs.{k}.revolute_axis: a "
                              "workspace map solves B's height from the plane of an R-P-S "
                              f"limb, so expected an axis with a z component, got "
                              f"{axis.tolist()}")
        # n·(p + R b_k − A_k) = 0 solved for B's z, the same orientation at every pose
        arm = rotation_matrix(orientation) @ mech.platform_points[k]
        position[:, 2] = (axis @ (mech.base_points[k] - arm) - axis[0] * position[:, 0]
                          - axis[1] * position[:, 1]) / axis[2]
    poses = constant_pose(np.zeros(n), (0.0, 0.0, 0.0), orientation)
    poses = replace(poses, time=np.arange(n, dtype=float), position=position)
    return poses, position[:, 2].reshape(X.shape)


def pose_masks(case: Case, kin) -> tuple[np.ndarray, np.ndarray]:
    """Per pose: the index into :data:`MASK_REASONS` (the first limit violated, in the order
    of :func:`~elastokin.model.limits.check_workspace`) and the condition number."""
    mech = case.mechanism
    found = limits.workspace_violations(
        kin, min_length=mech.min_length, max_length=mech.max_length,
        rps_limbs=mech.revolute_limbs, plane_tolerance=mech.plane_tolerance,
        max_condition_number=mech.max_condition_number,
        characteristic_length=mech.wrench_length_scale)
    reason = np.zeros(len(kin.time), dtype=int)
    reason[found.near_singular] = 3
    reason[found.off_plane.any(axis=1)] = 2
    reason[found.outside_stroke.any(axis=1)] = 1
    return reason, found.condition_number


def grid_kinematics(case: Case, x, y, orientation=None):
    """(poses, z, limb kinematics) of the grid ``x`` × ``y`` (m): :func:`grid_poses` and the
    inverse kinematics of its poses."""
    poses, z = grid_poses(case, x, y, orientation)
    mech = case.mechanism
    return poses, z, kinematics.inverse_kinematics(poses, mech.base_points, mech.platform_points)


def grid_masks(case: Case, x, y, orientation=None) -> np.ndarray:
    """The mask reason of every pose of the grid ``x`` × ``y`` (m), shape (len(x), len(y)):
    0 where the pose is in the workspace (an index into :data:`MASK_REASONS`)."""
    _, z, kin = grid_kinematics(case, x, y, orientation)
    return pose_masks(case, kin)[0].reshape(z.shape)
