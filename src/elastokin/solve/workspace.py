"""Workspace maps: the structure of the robot analysed pose by pose over a grid of platform
positions, without time integration.

At each pose of the grid (the case's platform orientation; the height of B set by the R-P-S
constraint, so that the spherical joint of each R-P-S limb stays in its plane) the robot is at
rest under gravity, and the map holds:

* the static platform displacement h_0 = (K_q⁻¹ Q_q)_0 under the weight of the platform and
  the links;
* the platform's 6 × 6 static stiffness K_p — the Schur complement of K_q onto the platform,
  K_p = K_00 − Σ_m B_mᵀ D_m⁻¹ B_m, from the banded Cholesky factorization (K_p = S Sᵀ with S
  its lower factor) — its compliance C_p = K_p⁻¹ and its smallest eigenvalue (the weakest
  direction; translations in N/m, rotations in N m/rad: the eigenvalue mixes them, so it is
  given for the translational block too);
* the lowest natural frequencies, the peak von Mises stress of the links under the static
  load, the wrench matrix's condition number and the limb lengths.

A pose outside the stroke, off an R-P-S plane or too ill-conditioned is masked with its reason
(``mask``), never an error.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from ..io.netcdf import global_attributes
from ..io.pools import POOL_OPTIONS, one_thread_per_worker
from ..model import kinematics
from ..model.config import Case
from ..model.grid import MASK_REASONS, grid_kinematics, pose_masks
from ..quantities import AXES, COMPONENTS
from .case import build_assembler, frequencies_at, stress_parameters
from .ranges import check_range
from .stress import stress_history


def workspace_map(case: Case, x, y, orientation=None, n_modes: int = 3) -> xr.Dataset:
    """The workspace map of ``case`` over the positions ``x`` × ``y`` (m) of B.

    Returns
    -------
    xarray.Dataset
        Over (x, y): ``z`` (B's height), ``mask`` (index into :data:`MASK_REASONS`),
        ``condition_number``, ``limb_length`` (…, limb), ``static_displacement`` and
        ``static_rotation`` (…, axis), ``stiffness`` and ``compliance`` (…, row, column),
        ``min_stiffness_eigenvalue``, ``min_translational_stiffness``, ``natural_frequency``
        (…, mode), ``peak_static_stress``; NaN where masked.
    """
    mech = case.mechanism
    poses, z, kin = grid_kinematics(case, x, y, orientation)
    reason, cond = pose_masks(case, kin)
    n = len(poses.time)
    disp = np.full((n, 6), np.nan)
    stiff = np.full((n, 6, 6), np.nan)
    comp = np.full((n, 6, 6), np.nan)
    freq = np.full((n, n_modes), np.nan)
    stress = np.full(n, np.nan)
    ok = np.flatnonzero(reason == 0)
    if ok.size:
        sub = poses.at(ok)
        sub_kin = kinematics.inverse_kinematics(sub, mech.base_points, mech.platform_points)
        asm = build_assembler(case, sub, sub_kin)
        check_range(case.settings, asm, sub, 0, "the map's first pose")
        loads = asm.loads()
        U = np.zeros((len(ok), asm.n_dof))
        for j, k in enumerate(ok):
            factor = asm.combined(j, 0.0, 1.0).factor()     # K_q of the pose, banded
            U[j] = factor.solve(loads[j])
            disp[k] = U[j, :6]
            stiff[k] = factor.S @ factor.S.T                # the Schur complement onto h_0
            comp[k] = np.linalg.inv(stiff[k])
        freq[ok] = frequencies_at(asm, range(len(ok)), n_modes, sub.time)
        sigma = stress_history(asm, U, np.arange(len(ok)), **stress_parameters(case))[0]
        stress[ok] = sigma.reshape(len(ok), -1).max(axis=1)
    eig = np.full(n, np.nan)
    trans = np.full(n, np.nan)
    eig[ok] = np.linalg.eigvalsh(stiff[ok])[:, 0]
    trans[ok] = np.linalg.eigvalsh(stiff[ok][:, :3, :3])[:, 0]
    shape = z.shape

    def grid(a):
        return np.asarray(a).reshape(*shape, *np.asarray(a).shape[1:])
    dims = ("x", "y")
    return xr.Dataset(
        {"z": (dims, z, {"units": "m", "long_name": "height of B (R-P-S constraint)"}),
         "mask": (dims, grid(reason), {"units": "1", "long_name": "why a pose is not analysed",
                                       "flag_values": np.arange(4),
                                       "flag_meanings": "analysed outside_the_stroke "
                                                        "off_the_RPS_plane near_a_singularity"}),
         "condition_number": (dims, grid(cond), {"units": "1",
                                                "long_name": "condition number of the wrench matrix"}),
         "limb_length": ((*dims, "limb"), grid(kin.length), {"units": "m",
                                                           "long_name": "limb length"}),
         "static_displacement": ((*dims, "axis"), grid(disp[:, :3]), {
             "units": "m", "long_name": "static platform displacement under gravity"}),
         "static_rotation": ((*dims, "axis"), grid(disp[:, 3:]), {
             "units": "rad", "long_name": "static platform rotation under gravity"}),
         # no udunits string holds the blocks' different units: they are said in words
         "stiffness": ((*dims, "row", "column"), grid(stiff), {
             "long_name": "platform static stiffness matrix (Schur complement onto h_0)",
             "comment": "units by block: N/m (translation rows and columns), N (mixed), "
                        "N m/rad (rotation)"}),
         "compliance": ((*dims, "row", "column"), grid(comp), {
             "long_name": "platform static compliance",
             "comment": "units by block: m/N (translation), 1/N (mixed), rad/(N m) (rotation)"}),
         "min_stiffness_eigenvalue": (dims, grid(eig), {
             "long_name": "smallest eigenvalue of the platform stiffness matrix",
             "comment": "of a matrix of mixed units (N/m and N m/rad): a number without units"}),
         "min_translational_stiffness": (dims, grid(trans), {
             "units": "N/m", "long_name": "smallest eigenvalue of the translational block"}),
         "natural_frequency": ((*dims, "mode"), grid(freq), {"units": "Hz",
                                                            "long_name": "natural frequency"}),
         "peak_static_stress": (dims, grid(stress), {
             "units": "Pa", "long_name": "peak equivalent stress of the links under gravity"})},
        coords={"x": ("x", np.asarray(x, float), {"units": "m", "long_name": "x of B"}),
                "y": ("y", np.asarray(y, float), {"units": "m", "long_name": "y of B"}),
                "limb": ("limb", list(mech.limb_names), {"long_name": "limb"}),
                "axis": ("axis", list(AXES), {"long_name": "fixed-frame axis"}),
                "row": ("row", list(COMPONENTS), {"long_name": "stiffness row"}),
                "column": ("column", list(COMPONENTS), {"long_name": "stiffness column"}),
                "mode": ("mode", np.arange(1, n_modes + 1),
                         {"units": "1", "long_name": "mode number"})},
        attrs={**global_attributes(f"elastokin workspace map of case {case.name!r}",
                                   f"workspace map of {n} poses of case {case.name!r}"),
               "configuration": case.text,
               "orientation_rad": np.asarray(poses.angles[0], float),
               "mask_reasons": "; ".join(f"{k}: {r or 'analysed'}"
                                         for k, r in enumerate(MASK_REASONS))})


def workspace_map_parallel(case: Case, x, y, orientation=None, n_modes: int = 3,
                           n_jobs: int = 1) -> xr.Dataset:
    """:func:`workspace_map` with the rows of the grid (values of x) shared among ``n_jobs``
    processes (joblib), concatenated along x: the same map."""
    from joblib import Parallel, delayed

    x = np.asarray(x, float)
    if n_jobs <= 1 or len(x) < 2:
        return workspace_map(case, x, y, orientation, n_modes)
    parts = [part for part in np.array_split(x, min(n_jobs * 4, len(x))) if part.size]
    with one_thread_per_worker():
        maps = Parallel(n_jobs=n_jobs, **POOL_OPTIONS)(
            delayed(workspace_map)(case, part, y, orientation, n_modes) for part in parts)
    return xr.concat(maps, dim="x", data_vars="minimal", coords="minimal",
                     compat="override", combine_attrs="override")
