"""The numbers of the report's validation chapter: every comparison of elastokin with a truth
from outside its code, as datasets with the tolerance and the verdict of each.

1. :func:`opensees_crosscheck`: OpenSeesPy (the model of :mod:`validation.opensees_model`,
   built from the case's raw data) at fixed poses — the first six natural frequencies, the
   static platform displacement, link end forces and link node motion under gravity, the
   assembled matrices (hermite3 at the same mesh: round-off) and hermite5 against OpenSees'
   Richardson extrapolation of 8 and 16 elements;
2. the same dataset holds the transient cross-check: 1000 Newmark steps under a suddenly applied
   platform force, elastokin against OpenSees' own integrator, undamped and Rayleigh, and the
   two platform displacement histories;
3. :func:`mesh_convergence` and :func:`time_step_convergence`: :mod:`elastokin.convergence` with
   the observed orders checked against the orders of the theory;
4. :func:`balance_summary`: the energy balance and the residual of the equations of motion of
   every case of a study.

Each comparison is a row of a ``comparison`` (or ``check``) dimension: what was compared, the
measured value, the tolerance or the expected range, and ``verdict`` ``pass``, ``fail`` or
``info`` (measured, not checked). The tolerances are the test suite's: :data:`CRITERIA` repeats
the values of ``tests/test_opensees.py`` and ``tests/test_convergence.py`` (which state each one
and why, where it is asserted); keep them equal.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from importlib import metadata
from typing import Literal

import numpy as np
import xarray as xr

from elastokin.config import apply_overrides, build_case
from elastokin.convergence import asymptotic_order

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

ENERGY_TOLERANCE = 1e-5
"""Relative energy residual max_t |ΔE − W| / largest energy term (measured ~6e-8 at 0.2 ms)."""
EQUATION_TOLERANCE = 1e-10
"""Relative residual of the equations of motion, steps ≥ 1 (measured ~1e-12)."""

DEFAULTS = {
    "element_counts": [1, 2, 4, 8, 16, 32, 64],
    "time_steps": [2.0e-3, 1.0e-3, 5.0e-4, 2.5e-4, 1.25e-4],
    "opensees": {"poses": list(POSES), "radii": [0.002, 0.020]},
}
"""The sizes of the validation studies when the study configuration does not set them
(``report.validation`` in ``config/config.yaml``; the schema states the same defaults)."""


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
    from elastokin import modal

    asm, M, K, _, u = vm.elastokin_at_pose(case)
    return asm, M, K, u, modal.natural_frequencies(K.to_dense(), M.to_dense(), N_MODES)


def _scaled_difference(ours, theirs) -> float:
    d = np.sqrt(np.abs(np.diag(ours)))
    return float((np.abs(ours - theirs) / np.outer(d, d)).max())


def _step_histories(case, asm, M, K, freq):
    """(elastokin, OpenSees) platform histories (damping, step, 6) and the Rayleigh pairs."""
    from elastokin import newmark, solver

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
    from elastokin.dataset import COMPONENTS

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
                             {"units": "m (x, y, z); rad (rx, ry, rz)",
                              "long_name": "platform displacement, elastokin"}),
        transient_opensees=(("transient_radius", "damping", "step_time", "component"),
                            np.array(histories_os),
                            {"units": "m (x, y, z); rad (rx, ry, rz)",
                             "long_name": "platform displacement, OpenSees"}),
        rayleigh_coefficients=(("transient_radius", "damping", "rayleigh_term"),
                               np.array(rayleigh),
                               {"units": "1/s (mass); s (stiffness)",
                                "long_name": "Rayleigh coefficients a (of M) and b (of K)"}),
        step_load=("component", STEP_LOAD, {"units": "N (x, y, z); N m (rx, ry, rz)",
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
    try:
        version = metadata.version("openseespy")
    except metadata.PackageNotFoundError:       # pragma: no cover
        version = "unknown"
    ds = xr.Dataset(data, coords=coords, attrs={
        "title": "elastokin against OpenSeesPy at fixed poses",
        "opensees_version": version,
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


# ---- 3: convergence -------------------------------------------------------------------------

@dataclass(frozen=True)
class Check:
    """A convergence check: a measured value against a range [lower, upper] (NaN: open)."""

    quantity: str
    element: str
    measure: str
    value: float
    lower: float
    upper: float
    units: str
    reason: str

    @property
    def verdict(self) -> str:
        if math.isnan(self.lower) and math.isnan(self.upper):
            return "info"
        ok = (math.isnan(self.lower) or self.value >= self.lower) and \
            (math.isnan(self.upper) or self.value <= self.upper)
        return "pass" if ok and not math.isnan(self.value) else "fail"


def _with_checks(ds: xr.Dataset, checks: list[Check]) -> xr.Dataset:
    fields = {"quantity": ("1", "checked quantity"), "element": ("1", "beam element"),
              "measure": ("1", "what is measured"), "value": (None, "measured value"),
              "lower": (None, "lowest accepted value"), "upper": (None, "highest accepted value"),
              "units": ("1", "units of value, lower and upper"),
              "reason": ("1", "the truth the range comes from"), "verdict": ("1", "verdict")}
    out = ds.copy()
    for name, (units, long_name) in fields.items():
        values = [getattr(c, name) for c in checks]
        out[f"check_{name}"] = ("check", np.asarray(values),
                                {"long_name": long_name,
                                 "units": units or "see check_units"})
    return out.assign_coords(check=("check", np.arange(len(checks)), {"long_name": "check"}))


NAN = float("nan")


def mesh_convergence(settings: dict, element_counts=DEFAULTS["element_counts"]) -> xr.Dataset:
    """:func:`elastokin.convergence.mesh_study` of ``settings`` with the observed orders over the
    asymptotic range (``*_fitted_order``, :func:`asymptotic_order`) and the checks of
    tests/test_convergence.py (the orders of the theory; the peak sag is mesh independent, checked
    on the meshes of at most 8 elements as there, as round-off grows on finer ones)."""
    from elastokin.convergence import mesh_study

    counts = sorted(int(n) for n in element_counts)
    ds = mesh_study(settings, element_counts=tuple(counts))
    h = 1.0 / np.asarray(counts, float)
    for name in ("first_frequency", "peak_displacement_error", "peak_equivalent_stress"):
        fits = [asymptotic_order(h, ds[name].sel(element=e).values,
                                 floor=1e-11 * float(np.abs(ds[name]).max()))
                for e in ds.element.values]
        ds[f"{name}_fitted_order"] = ("element", [f[0] for f in fits], {
            "units": "1", "long_name": f"observed order of the {name.replace('_', ' ')} over "
                                       "the asymptotic range (coarsest meshes until round-off)"})
        ds[f"{name}_fitted_pairs"] = ("element", [f[1] for f in fits], {
            "units": "1", "long_name": "successive differences in the fit"})
    order = lambda name, e: float(ds[f"{name}_fitted_order"].sel(element=e))
    f = ds.first_frequency
    d = ds.peak_displacement_error
    coarse = [n for n in counts if n <= 8] if sum(n <= 8 for n in counts) >= 2 else counts[:2]
    strang_fix = "eigenvalue error ∝ h^(2(p+1−m)) (Strang & Fix §6.3): cubic p = 3 → 4"
    checks = [
        Check("first natural frequency", "hermite3", "observed order", order("first_frequency",
              "hermite3"), 3.5, 4.5, "1", strang_fix),
        Check("first natural frequency", "hermite5", "observed order", order("first_frequency",
              "hermite5"), 7.0, 9.0, "1", "the same estimate for quintic p = 5 → 8"),
        Check("first natural frequency", "both", "|f_hermite5 / f_hermite3 − 1| on the finest "
              "mesh", abs(float(f.sel(element="hermite5")[-1] / f.sel(element="hermite3")[-1])
                          - 1), NAN, 1e-6, "1", "both converge to the same beam"),
        Check("peak displacement error", "both",
              f"spread over {', '.join(map(str, coarse))} elements / max",
              float(np.ptp(d.sel(elements_per_link=coarse).values) / np.abs(d.values).max()),
              NAN, 1e-9, "1",
              "Hermite elements with consistent loads give the exact nodal displacements of a "
              "uniform beam (Tong 1969): mesh independent to round-off"),
        Check("peak displacement error", "both", "spread over all meshes / max",
              float(np.ptp(d.values) / np.abs(d.values).max()), NAN, NAN, "1",
              "measured, not checked: round-off, which grows with the condition number of K "
              "(about tenfold per halving of the finest elements)"),
        Check("peak equivalent stress", "hermite3", "observed order",
              order("peak_equivalent_stress", "hermite3"), 1.7, 2.3, "1",
              "curvature of cubic elements converges as h²"),
        Check("peak equivalent stress", "hermite5", "observed order",
              order("peak_equivalent_stress", "hermite5"), 0.8, 1.3, "1",
              "curvature is a nodal DOF; what remains is the O(h) axial strain of the linear "
              "axial field at the clamp"),
    ]
    ds.attrs["tests"] = "tests/test_convergence.py"
    return _with_checks(ds, checks)


def time_step_convergence(settings: dict, time_steps=DEFAULTS["time_steps"],
                          duration: float | None = None) -> xr.Dataset:
    """:func:`elastokin.convergence.time_step_study` of ``settings`` with the checks of
    tests/test_convergence.py: Newmark's order on the displacement history, changes that fall
    on every halving, step-independent peaks (quasi-static, at t = 0)."""
    from elastokin.convergence import time_step_study

    ds = time_step_study(settings, time_steps=tuple(float(x) for x in time_steps),
                         duration=duration)
    change = ds.displacement_error_change.values[:-1]
    peak = ds.peak_displacement_error.values
    transient = ("the start transient of modes above 1/dt, whose amplitude falls only in "
                 "proportion to dt, limits the max-norm change of a history")
    checks = [
        Check("displacement error history", "", "observed order",
              float(ds.displacement_error_order), 1.1, 2.2, "1",
              "Newmark average acceleration is O(dt²); " + transient + " to about O(dt^1.4)"),
        Check("displacement error history", "", "largest ratio of successive changes",
              float(np.max(change[1:] / change[:-1])), NAN, 1.0, "1",
              "the change falls on every halving"),
        Check("displacement error history", "", "change on the last halving / peak",
              float(change[-1] / peak[0]), NAN, 1e-6, "1", "converged"),
        Check("peak displacement error", "", "spread over the steps", float(np.ptp(peak)),
              NAN, 1e-12, "m", "the peak is the quasi-static sag at t = 0"),
        *(Check(f"{name.replace('_', ' ')} history", "", "observed order",
                float(ds[f"{name}_order"]), NAN, NAN, "1",
                "measured, not checked: " + transient)
          for name in ("velocity_error", "acceleration_error", "equivalent_stress")),
    ]
    ds.attrs["tests"] = "tests/test_convergence.py"
    return _with_checks(ds, checks)


# ---- 4: balances ------------------------------------------------------------------------------

def balance_summary(datasets, names=None) -> xr.Dataset:
    """The energy balance and equation residuals of case datasets (paths or Datasets).

    ``relative_energy_residual`` is the case's attribute (max_t |E(t) − E(0) − W(t)| over the
    largest energy term); the equation residual is the maximum over steps ≥ 1: the first step
    is the quasi-static start (u_0 = K⁻¹Q and its rates from differences of the quasi-static
    solution, not ü_0 = M⁻¹(Q − C u̇_0 − K u_0)), which is by construction not an equilibrium of
    the dynamic equation; its residual is reported separately.
    """
    from elastokin.dataset import read_dataset

    rows = []
    for k, item in enumerate(datasets):
        ds = read_dataset(item) if not isinstance(item, xr.Dataset) else item
        er = ds["equation_residual"].values
        rows.append({
            "case": names[k] if names else ds.attrs.get("case", str(k)),
            "relative_energy_residual": float(ds.attrs["relative_energy_residual"]),
            "max_equation_residual": float(er[1:].max()) if er.size > 1 else NAN,
            "first_step_equation_residual": float(er[0]),
            "time_step": float(ds["time"].values[1] - ds["time"].values[0]),
            "n_steps": int(ds.sizes["time"] - 1),
        })
    meta = {
        "relative_energy_residual": (
            "1", "relative energy residual max_t |ΔE − W| / largest energy term"),
        "max_equation_residual": (
            "1", "largest relative residual of the equations of motion, steps ≥ 1"),
        "first_step_equation_residual": (
            "1", "equation residual at the quasi-static start (step 0), not checked"),
        "time_step": ("s", "time step"),
        "n_steps": ("1", "number of steps"),
    }
    data = {name: ("case", np.asarray([r[name] for r in rows]),
                   {"units": meta[name][0], "long_name": meta[name][1]}) for name in meta}
    energy = data["relative_energy_residual"][1]
    equation = data["max_equation_residual"][1]
    data["energy_verdict"] = ("case", np.where(energy < ENERGY_TOLERANCE, "pass", "fail"),
                              {"units": "1", "long_name": "relative energy residual < "
                                                          "energy_tolerance"})
    data["equation_verdict"] = ("case", np.where(equation < EQUATION_TOLERANCE, "pass", "fail"),
                                {"units": "1", "long_name": "max equation residual < "
                                                            "equation_tolerance"})
    return xr.Dataset(data, coords={"case": ("case", [r["case"] for r in rows],
                                             {"long_name": "case"})},
                      attrs={"title": "energy balance and equation residuals of the cases",
                             "energy_tolerance": ENERGY_TOLERANCE,
                             "equation_tolerance": EQUATION_TOLERANCE})
