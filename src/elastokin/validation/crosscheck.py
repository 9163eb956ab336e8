"""The numbers of the report's validation chapter: every comparison of elastokin with a truth
from outside its code, as datasets with the tolerance and the verdict of each.

1. :func:`opensees_crosscheck`: OpenSeesPy (the model of :mod:`elastokin.validation.opensees_model`,
   built from the case's raw data) at fixed poses — the first six natural frequencies, the
   static platform displacement, link end forces and link node motion under gravity, the
   assembled matrices (hermite3 at the same mesh: round-off) and hermite5 against OpenSees'
   Richardson extrapolation of 8 and 16 elements;
2. the same dataset holds the transient cross-check: 1000 Newmark steps under a suddenly applied
   platform force, elastokin against OpenSees' own integrator, undamped and Rayleigh, and the
   two platform displacement histories;
and :mod:`elastokin.validation.convergence` holds the others (the convergence studies' observed
orders against the theory, the energy and equation balances of every case).

Each comparison is a row of a ``comparison`` (or ``check``) dimension: what was compared, the
measured value, the tolerance or the expected range, and ``verdict`` ``pass``, ``fail`` or
``info`` (measured, not checked). The tolerances are the test suite's: :data:`CRITERIA` repeats
the values of ``tests/test_opensees.py`` and ``tests/test_convergence.py`` (which state each one
and why, where it is asserted); keep them equal.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
import xarray as xr

from elastokin.model.config import build_case
from elastokin.model.settings import apply_overrides

from ..io.netcdf import global_attributes
from ..provenance import installed_version
from . import opensees_model as vm

PoseName = Literal["home", "quarter", "half", "three_quarter", "general"]
POSES: tuple[str, ...] = (*vm.CIRCLE_POSES, "general")
"""The poses of the cross-check: the circle's four (``home`` is t = 0) and ``general``."""

#: The off-circle pose of tests/test_opensees.py: all three angles non-zero, so the platform's
#: world inertia R I_B Rᵀ is a full tensor and the links have unsymmetric frames (the circle's
#: orientation (0, 0, π/2) leaves R I_B Rᵀ diagonal). B at (x, y) below, its height keeping S_1
#: in the plane of limb 1's revolute joint.
GENERAL_ORIENTATION = (0.15, 0.10, np.pi / 2 + 0.10)
GENERAL_XY = (0.93, -0.14)

N_MODES = 6
"""Natural frequencies compared."""
N_ELEMENTS = 4
"""elastokin's mesh of the comparisons (the reference configuration's), elements per link."""
RICHARDSON_MESHES = (8, 16)
"""OpenSees meshes of the Richardson extrapolation f16 + (f16 − f8)/15 (their error ∝ h⁴)."""
HERMITE5_FINE = 16
"""The finer hermite5 mesh compared with the extrapolated OpenSees frequencies."""
STATIC_MESHES = {"hermite3": N_ELEMENTS, "hermite5": 2 * N_ELEMENTS}
"""OpenSees mesh of the static comparison per element (nodes coincide with elastokin's)."""
MATRIX_POSES = ("home", "general")
"""Poses of the entry-by-entry comparison of the assembled matrices (hermite3)."""
STEP_LOAD = np.array([200.0, -150.0, -400.0, 20.0, -10.0, 15.0])
"""The transient's suddenly applied platform force (N) and moment (N m) at B, fixed frame."""
TRANSIENT_STEPS = 1000
TRANSIENT_POSE = "home"


@dataclass(frozen=True)
class Criterion:
    """A tolerance: its value, how the difference is measured, why, and the test asserting it."""

    tolerance: float
    measure: str
    reason: str
    test: str


# The values of tests/test_opensees.py (keep them equal; that file asserts each one).
CRITERIA: dict[str, Criterion] = {
    "matrices": Criterion(
        1e-12, "max |ΔA_ij| / sqrt(|A_ii A_jj|) over the reduced K or M in elastokin's DOF",
        "hermite3 at the same mesh is OpenSees' discretization: round-off of sums of a few "
        "products (measured 2e-15 … 1.4e-14)",
        "tests/test_opensees.py::test_hermite3_assembled_matrices_coincide"),
    "same_mesh": Criterion(
        1e-10, "max over the first six modes of |f_elastokin / f_OpenSees − 1|",
        "hermite3 at the same mesh: round-off only (measured ≤ 1e-12)",
        "tests/test_opensees.py::test_hermite3_frequencies_equal_opensees_same_mesh"),
    "richardson_4": Criterion(
        2e-6, "max over the first six modes of |f_elastokin / f_OpenSees,extrapolated − 1|",
        "hermite5's own discretization error at 4 elements (≤ 1.0e-6: its linear axial field "
        "converges as h²); OpenSees' h⁴ error is removed by the extrapolation",
        "tests/test_opensees.py::test_hermite5_frequencies_against_fine_opensees_mesh"),
    "richardson_16": Criterion(
        5e-8, "max over the first six modes of |f_elastokin / f_OpenSees,extrapolated − 1|",
        "hermite5 at 16 elements: the part of the shared h² axial error that the h⁴ "
        "extrapolation shifts (measured ≤ 1.2e-8)",
        "tests/test_opensees.py::test_hermite5_frequencies_against_fine_opensees_mesh"),
    "static": Criterion(
        1e-10, "max |a − b| / max |b| over all components of the quantity",
        "both element families give the exact nodal solution of a uniformly loaded beam: "
        "round-off amplified by the conditioning of K (measured ≤ 8e-12)",
        "tests/test_opensees.py::test_static_gravity_matches_opensees"),
    "transient": Criterion(
        1e-9, "max over the 1001 instants and the 3 components of |Δ| / peak of the group",
        "same Newmark algorithm on matrices equal to round-off, both started from rest with "
        "zero acceleration (OpenSees' start; measured ≤ 2e-11)",
        "tests/test_opensees.py::test_newmark_step_response_matches_opensees"),
}
"""The tolerances of the OpenSees cross-check, by name."""

DEFAULTS = {"opensees": {"poses": list(POSES), "radii": [0.002, 0.020]}}
"""The poses and link radii of the cross-check when the study configuration does not set them
(``report.validation.opensees`` in ``config/config.yaml``; the schema states the same)."""


def _rel(a, b) -> float:
    """max |a − b| / max |b|."""
    return float(np.abs(np.asarray(a) - np.asarray(b)).max() / np.abs(np.asarray(b)).max())


def _frequency_difference(f, reference) -> float:
    return float(np.abs(np.asarray(f) / np.asarray(reference) - 1.0).max())


# ---- 1, 2: OpenSees -------------------------------------------------------------------------

def pose_case(settings: dict, pose: PoseName, radius: float, element: str, n_elements: int):
    """The case of ``settings`` frozen at ``pose`` (a ``trajectory.kind = constant`` case) with
    the link radius ``radius`` (m), the element kind and the mesh.

    The same overrides as :func:`validation.opensees_model.case_with_pose` (which reads a file;
    this takes the study's settings): the circle poses are those of
    :func:`~validation.opensees_model.case_at_pose` on the settings' circle, ``general`` is
    tests/test_opensees.py's off-circle pose.
    """
    base = build_case(settings)
    circle = base.trajectory.parameters
    if pose in vm.CIRCLE_POSES:
        if base.trajectory.kind != "circle":
            raise ValueError(f"pose {pose!r}: the base case's trajectory is "
                             f"{base.trajectory.kind!r}, not a circle")
        angle = vm.CIRCLE_POSES[pose]
        position = np.asarray(circle["center"], float) + float(circle["radius"]) * np.array(
            [np.cos(angle), np.sin(angle), 0.0])
        orientation = circle["orientation"]
    elif pose == "general":
        orientation = GENERAL_ORIENTATION
        R = vm.rotation_xyz(orientation)
        position = np.array([*GENERAL_XY, 0.0])
        limb = next((lb for lb in base.mechanism.limbs if lb.base_joint == "revolute"), None)
        if limb is not None:        # S_m in its revolute plane: a · (p + R b − A) = 0, for p_z
            a = np.asarray(limb.revolute_axis, float)
            if abs(a[2]) < 1e-6:
                raise ValueError("pose 'general': the revolute axis of limb "
                                 f"{limb.name!r} is horizontal; B's height is not defined")
            rest = a[:2] @ position[:2] + a @ (R @ limb.platform_point - limb.base_point)
            position[2] = -rest / a[2]
    else:
        raise ValueError(f"pose: expected one of {', '.join(POSES)}, got {pose!r}")
    vec = lambda v: "[" + ",".join(repr(float(x)) for x in v) + "]"
    return build_case(apply_overrides(settings, [
        "trajectory.kind=constant",
        f"trajectory.constant.position={vec(position)}",
        f"trajectory.constant.orientation={vec(orientation)}",
        f"discretization.element={element}",
        f"discretization.elements_per_link={int(n_elements)}",
        f"section.radius={float(radius)!r}",
    ]))


def _elastokin(case):
    from elastokin.solve import modal

    asm, M, K, _, u = vm.elastokin_at_pose(case)
    return asm, M, K, u, modal.natural_frequencies(K.to_dense(), M.to_dense(), N_MODES)


def _scaled_difference(ours, theirs) -> float:
    d = np.sqrt(np.abs(np.diag(ours)))
    return float((np.abs(ours - theirs) / np.outer(d, d)).max())


def _step_histories(case, asm, M, K, freq):
    """(elastokin, OpenSees) platform histories (damping, step, 6) and the Rayleigh pairs."""
    from elastokin.solve import case as solver
    from elastokin.solve import newmark

    integ = case.integration
    Q = np.zeros(asm.n_dof)
    Q[:6] = STEP_LOAD
    zero = np.zeros(asm.n_dof)
    out_ek, out_os, coefficients = [], [], []
    for damped in (False, True):
        a, b = solver.rayleigh_coefficients(case.damping.ratios, freq[:2]) if damped else (0, 0)
        C = a * M + b * K if damped else None
        h_ek = newmark.integrate(lambda k, s=(M, C, K, Q): s, TRANSIENT_STEPS, integ.time_step,
                                 zero, zero, beta=integ.beta, gamma=integ.gamma,
                                 a0_initial=zero).displacement[:, :6]
        h_os = vm.OpenSeesRobot(vm.pose_structure(case), N_ELEMENTS).step_response(
            STEP_LOAD, integ.time_step, TRANSIENT_STEPS, beta=integ.beta, gamma=integ.gamma,
            rayleigh=(a, b))
        out_ek.append(h_ek)
        out_os.append(h_os)
        coefficients.append((float(a), float(b)))
    return np.array(out_ek), np.array(out_os), coefficients


def opensees_crosscheck(settings: dict, poses=POSES, radii=(0.002, 0.020),
                        progress=print) -> xr.Dataset:
    """elastokin against OpenSeesPy at fixed poses of the case ``settings`` (plain data).

    Parameters
    ----------
    settings
        A case's settings (the study's base case); its circle gives the poses, its mechanism,
        materials, platform, gravity, integration and damping everything else.
    poses
        Names from :data:`POSES`.
    radii
        Link radii, m (the section is a solid circle).
    progress
        Called with one line per pose and section (``None``: silent).

    Returns
    -------
    xarray.Dataset
        Dimension ``comparison``: one row per compared quantity, element, mesh, pose, section
        and damping (``compared_pose``, ``compared_radius``, ``compared_damping``), with
        ``difference`` (measured, relative), ``tolerance``, ``tolerance_name`` (a key of
        :data:`CRITERIA`, the ``criterion`` dimension, whose measure and reason are the
        ``criterion_*`` variables) and ``verdict``. ``frequency`` (pose, link_radius, model,
        mode): the compared frequencies. ``transient_*`` (transient_radius, damping,
        step_time, component): the platform histories of both programs.
    """
    from elastokin.quantities import COMPONENTS

    rows = []
    models = ["elastokin hermite3, 4 el.", "OpenSees, 4 el.", "OpenSees, 8 el.",
              "OpenSees, 16 el.", "OpenSees, Richardson 8/16", "elastokin hermite5, 4 el.",
              f"elastokin hermite5, {HERMITE5_FINE} el."]
    frequency = np.full((len(poses), len(radii), len(models), N_MODES), np.nan)

    def row(quantity, analysis, element, n_ek, n_os, pose, radius, criterion, difference,
            damping="none"):
        tol = CRITERIA[criterion].tolerance
        rows.append({"quantity": quantity, "analysis": analysis, "element": element,
                     "elastokin_mesh": int(n_ek), "opensees_mesh": str(n_os),
                     "compared_pose": pose, "compared_radius": float(radius),
                     "compared_damping": damping, "difference": float(difference),
                     "tolerance": tol, "tolerance_name": criterion,
                     "verdict": "pass" if difference < tol else "fail"})

    with vm.single_threaded_blas():
        for i, pose in enumerate(poses):
            for j, radius in enumerate(radii):
                case3 = pose_case(settings, pose, radius, "hermite3", N_ELEMENTS)
                asm3, M3, K3, u3, f3 = _elastokin(case3)
                st = vm.pose_structure(case3)
                f_os = {n: vm.OpenSeesRobot(st, n).frequencies(N_MODES)
                        for n in (N_ELEMENTS, *RICHARDSON_MESHES)}
                coarse, fine = (f_os[n] for n in RICHARDSON_MESHES)
                f_rich = fine + (fine - coarse) / (2.0**4 - 1.0)
                elastokin5 = {}
                for n in (N_ELEMENTS, HERMITE5_FINE):
                    case5 = pose_case(settings, pose, radius, "hermite5", n)
                    elastokin5[n] = (case5, *_elastokin(case5))
                frequency[i, j] = [f3, f_os[N_ELEMENTS], coarse, fine, f_rich,
                                   elastokin5[N_ELEMENTS][-1], elastokin5[HERMITE5_FINE][-1]]
                rich = f"Richardson {RICHARDSON_MESHES[0]}/{RICHARDSON_MESHES[1]}"
                row("natural frequencies 1–6", "modal", "hermite3", N_ELEMENTS, N_ELEMENTS, pose,
                    radius, "same_mesh", _frequency_difference(f3, f_os[N_ELEMENTS]))
                row("natural frequencies 1–6", "modal", "hermite5", N_ELEMENTS, rich, pose,
                    radius, "richardson_4", _frequency_difference(elastokin5[N_ELEMENTS][-1],
                                                                  f_rich))
                row("natural frequencies 1–6", "modal", "hermite5", HERMITE5_FINE, rich, pose,
                    radius, "richardson_16",
                    _frequency_difference(elastokin5[HERMITE5_FINE][-1], f_rich))
                _, asm5, _, _, u5, _ = elastokin5[N_ELEMENTS]
                for element, asm, u in (("hermite3", asm3, u3), ("hermite5", asm5, u5)):
                    n_os = STATIC_MESHES[element]
                    res = vm.OpenSeesRobot(st, n_os).static_gravity()
                    nodes_ek = vm.elastokin_node_motion(asm, u)
                    nodes_os = res.node_motion[:, :: n_os // N_ELEMENTS]
                    for quantity, a, b in (
                            ("platform translation", res.platform[:3], u[:3]),
                            ("platform rotation", res.platform[3:], u[3:6]),
                            ("link end forces", res.tip_force, vm.elastokin_tip_forces(asm, u)),
                            ("link node translations", nodes_os[..., :3], nodes_ek[..., :3]),
                            ("link node rotations", nodes_os[..., 3:], nodes_ek[..., 3:])):
                        row(quantity, "static gravity", element, N_ELEMENTS, n_os, pose, radius,
                            "static", _rel(a, b))
                if pose in MATRIX_POSES:
                    robot = vm.OpenSeesRobot(st, N_ELEMENTS)
                    system = robot.system_matrices()
                    Kr, Mr = system.reduced()
                    P = vm.elastokin_dof_map(asm3, system, robot)
                    for quantity, ours, theirs in (("stiffness matrix", K3, Kr),
                                                   ("mass matrix", M3, Mr)):
                        row(quantity, "assembled matrices", "hermite3", N_ELEMENTS, N_ELEMENTS,
                            pose, radius, "matrices",
                            _scaled_difference(ours.to_dense(), P.T @ theirs @ P))
                if progress:
                    worst = max(r["difference"] / r["tolerance"] for r in rows
                                if r["compared_pose"] == pose and r["compared_radius"] == radius)
                    progress(f"OpenSees cross-check {pose}, r = {radius * 1e3:g} mm: "
                             f"largest difference {worst:.2g} of its tolerance")

        histories_ek, histories_os, rayleigh = [], [], []
        for radius in radii:
            case = pose_case(settings, TRANSIENT_POSE, radius, "hermite3", N_ELEMENTS)
            asm, M, K, _, freq = _elastokin(case)
            h_ek, h_os, coefficients = _step_histories(case, asm, M, K, freq)
            for d, damping in enumerate(("undamped", "Rayleigh")):
                for quantity, group in (("transient platform translation", slice(0, 3)),
                                        ("transient platform rotation", slice(3, 6))):
                    row(quantity, "transient", "hermite3", N_ELEMENTS, N_ELEMENTS,
                        TRANSIENT_POSE, radius, "transient",
                        _rel(h_os[d][:, group], h_ek[d][:, group]), damping=damping)
            histories_ek.append(h_ek)
            histories_os.append(h_os)
            rayleigh.append(coefficients)
            dt = case.integration.time_step

    columns = {key: [r[key] for r in rows] for key in rows[0]}
    attrs = {
        "quantity": ("1", "compared quantity"),
        "analysis": ("1", "analysis"),
        "element": ("1", "elastokin beam element"),
        "elastokin_mesh": ("1", "elastokin elements per link"),
        "opensees_mesh": ("1", "OpenSees elements per link (or the extrapolation)"),
        "compared_pose": ("1", "pose"),
        "compared_radius": ("m", "link radius"),
        "compared_damping": ("1", "damping of the transient (none: not a transient)"),
        "difference": ("1", "measured relative difference (see criterion_measure)"),
        "tolerance": ("1", "tolerance of the relative difference"),
        "tolerance_name": ("1", "the tolerance's name (a value of criterion)"),
        "verdict": ("1", "pass when difference < tolerance"),
    }
    data = {name: ("comparison", np.asarray(values),
                   {"units": attrs[name][0], "long_name": attrs[name][1]})
            for name, values in columns.items()}
    names = list(CRITERIA)
    data.update(
        criterion_tolerance=("criterion", [CRITERIA[n].tolerance for n in names],
                             {"units": "1", "long_name": "tolerance"}),
        criterion_measure=("criterion", [CRITERIA[n].measure for n in names],
                           {"units": "1", "long_name": "how the difference is measured"}),
        criterion_reason=("criterion", [CRITERIA[n].reason for n in names],
                          {"units": "1", "long_name": "why this tolerance"}),
        criterion_test=("criterion", [CRITERIA[n].test for n in names],
                        {"units": "1", "long_name": "the test that asserts it"}),
        frequency=(("pose", "link_radius", "model", "mode"), frequency,
                   {"units": "Hz", "long_name": "natural frequency at the pose"}),
        transient_elastokin=(("transient_radius", "damping", "step_time", "component"),
                             np.array(histories_ek),
                             {"units_by_component": "m (x, y, z); rad (rx, ry, rz)",
                              "long_name": "platform displacement, elastokin"}),
        transient_opensees=(("transient_radius", "damping", "step_time", "component"),
                            np.array(histories_os),
                            {"units_by_component": "m (x, y, z); rad (rx, ry, rz)",
                             "long_name": "platform displacement, OpenSees"}),
        rayleigh_coefficients=(("transient_radius", "damping", "rayleigh_term"),
                               np.array(rayleigh),
                               {"units_by_component": "1/s (mass); s (stiffness)",
                                "long_name": "Rayleigh coefficients a (of M) and b (of K)"}),
        step_load=("component", STEP_LOAD, {"units_by_component": "N (x, y, z); N m (rx, ry, rz)",
                                            "long_name": "suddenly applied platform load"}),
    )
    coords = {
        "comparison": ("comparison", np.arange(len(rows)), {"long_name": "comparison"}),
        "criterion": ("criterion", names, {"long_name": "tolerance name"}),
        "pose": ("pose", list(poses), {"long_name": "pose"}),
        "link_radius": ("link_radius", [float(r) for r in radii],
                        {"units": "m", "long_name": "link radius"}),
        "model": ("model", models, {"long_name": "program, element and mesh"}),
        "mode": ("mode", np.arange(1, N_MODES + 1), {"long_name": "mode number"}),
        "transient_radius": ("transient_radius", [float(r) for r in radii],
                             {"units": "m", "long_name": "link radius"}),
        "damping": ("damping", ["undamped", "Rayleigh"], {"long_name": "damping"}),
        "step_time": ("step_time", dt * np.arange(TRANSIENT_STEPS + 1),
                      {"units": "s", "long_name": "time after the load is applied"}),
        "component": ("component", list(COMPONENTS), {"long_name": "platform DOF"}),
        "rayleigh_term": ("rayleigh_term", ["mass", "stiffness"],
                          {"long_name": "Rayleigh term"}),
    }
    ds = xr.Dataset(data, coords=coords, attrs={
        **global_attributes("elastokin against OpenSeesPy at fixed poses",
                            "cross-check against OpenSeesPy"),
        "opensees_version": installed_version("openseespy"),
        "n_modes": N_MODES,
        "transient_pose": TRANSIENT_POSE,
        "transient_steps": TRANSIENT_STEPS,
        "time_step_s": dt,
        "general_orientation_rad": np.asarray(GENERAL_ORIENTATION),
        "description": "hermite3 at the same mesh as OpenSees' cubic elasticBeamColumn "
                       "(agreement to round-off); hermite5 against the Richardson extrapolation "
                       "of OpenSees at 8 and 16 elements; statics on coinciding nodes; "
                       "transient: both programs' Newmark from rest, zero initial acceleration",
    })
    return ds
