"""The nominal (rigid-body) motion of a case: the platform's poses along its trajectory and the
limbs' inverse kinematics, refused outside the workspace.

:func:`check_motion` runs the same checks on a coarse grid of instants before any work, so
that a study can refuse a case that leaves the workspace when it is configured, not when its
job runs.
"""

from __future__ import annotations

import numpy as np

from ..errors import ConfigError
from . import kinematics, limits, trajectory
from .config import Case


def nominal_motion(case: Case, time: np.ndarray) -> trajectory.PoseHistory:
    """The platform's nominal poses at ``time`` (s) from the case's trajectory."""
    spec, p = case.trajectory, case.trajectory.parameters
    if spec.kind == "circle":
        return trajectory.circle(time, p["center"], p["radius"], p["angular_rate"],
                                 p["orientation"], p.get("phase", 0.0))
    if spec.kind == "constant":
        return trajectory.constant_pose(time, p["position"], p["orientation"])
    if spec.kind == "quintic":
        return trajectory.quintic(time, p.get("move_duration", spec.duration), p["start_position"],
                                  p["end_position"], p["start_orientation"], p["end_orientation"])
    raise ConfigError(f"trajectory.kind: expected circle, constant or quintic, got {spec.kind!r}")


def limb_kinematics(case: Case, poses):
    """Inverse kinematics and its workspace report (condition number history); refused outside
    the workspace (stroke, RPS plane, singularity)."""
    kin = case_kinematics(case, poses)
    return kin, workspace_report(case, kin)


def case_kinematics(case: Case, poses) -> kinematics.LimbKinematics:
    """The limbs' inverse kinematics of the case's mechanism at ``poses``, unchecked."""
    mech = case.mechanism
    return kinematics.inverse_kinematics(poses, mech.base_points, mech.platform_points)


def workspace_report(case: Case, kin) -> limits.WorkspaceReport:
    """The workspace report of limb kinematics ``kin`` of the case's mechanism; refused
    outside the workspace (stroke, RPS plane, singularity)."""
    mech = case.mechanism
    return limits.check_workspace(
        kin, min_length=mech.min_length, max_length=mech.max_length,
        rps_limbs=mech.revolute_limbs, plane_tolerance=mech.plane_tolerance,
        max_condition_number=mech.max_condition_number, limb_names=mech.limb_names,
        characteristic_length=mech.wrench_length_scale)


def check_motion(case: Case, n_instants: int = 201) -> None:
    """The workspace checks of :func:`limb_kinematics` (stroke, R-P-S plane, singularity) at
    ``n_instants`` instants evenly along the trajectory.

    Raises
    ------
    WorkspaceError
        At the first instant and limb outside the workspace.
    """
    time = np.linspace(0.0, case.trajectory.duration, n_instants)
    limb_kinematics(case, nominal_motion(case, time))
