"""The convergence and balance checks of the report's validation chapter, as datasets with the
range and the verdict of each check.

* :func:`mesh_convergence` and :func:`time_step_convergence`: the studies of
  :mod:`elastokin.solve.convergence` with the observed orders checked against the orders of the
  theory (the ranges of ``tests/test_convergence.py``; keep them equal);
* :func:`balance_summary`: the energy balance and the residual of the equations of motion of
  every case of a study.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import xarray as xr

from ..io import yamltext
from ..io.netcdf import global_attributes, read_dataset
from ..solve.convergence import asymptotic_order, mesh_study, time_step_study

ENERGY_TOLERANCE = 1e-5
"""Relative energy residual max_t |ΔE − W| / largest energy term (measured ~6e-8 at 0.2 ms)."""
EQUATION_TOLERANCE = 1e-10
"""Relative residual of the equations of motion, steps ≥ 1 (measured ~1e-12): the tolerance of
a well-conditioned case, the floor of :func:`equation_tolerance`."""
EQUATION_ROUND_OFF = 1000.0
"""The equation residual's tolerance in units of ε κ_N (:func:`newmark_amplification`):
measured 3–15 ε κ_N over the 276 cases of the default study, so 1000 leaves a margin of 60."""


def newmark_amplification(time_step: float, beta: float, lowest_frequency_hz: float) -> float:
    """κ_N = 1/(β Δt² ω₁²), dimensionless: how much the mass term a₀ M = M/(β Δt²) of Newmark's
    effective matrix outweighs the stiffness of the slowest mode, ω₁ = 2π f₁.

    The banded Cholesky solve is backward stable: its residual is ε times the effective
    matrix's terms, a₀ M u among them. In the equation of motion those terms cancel to M ü,
    so its residual relative to its largest term (≈ K u in a slow response) is ε κ_N times
    a small factor. Slender links (f₁ below 1 Hz with the paper's literal 2 mm radius) make
    κ_N ≈ 1e7, and a residual of 1e-8 is then round-off, not an unbalanced equation.
    """
    return 1.0 / (beta * time_step**2 * (2 * math.pi * lowest_frequency_hz) ** 2)


def equation_tolerance(amplification: float) -> float:
    """The tolerance of a case's equation residual: max(:data:`EQUATION_TOLERANCE`,
    :data:`EQUATION_ROUND_OFF` ε κ_N); the floor where κ_N is unknown (NaN)."""
    if not math.isfinite(amplification):
        return EQUATION_TOLERANCE
    return max(EQUATION_TOLERANCE, EQUATION_ROUND_OFF * float(np.finfo(float).eps) * amplification)

DEFAULTS = {
    "element_counts": [1, 2, 4, 8, 16, 32, 64],
    "time_steps": [2.0e-3, 1.0e-3, 5.0e-4, 2.5e-4, 1.25e-4],
}
"""The sizes of the convergence studies when the study configuration does not set them
(``report.validation`` in ``config/config.yaml``; the schema states the same defaults)."""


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
    # labels have no units; the numbers of different checks have different units, which no
    # udunits string holds: check_units says them
    fields = {"quantity": "checked quantity", "element": "beam element",
              "measure": "what is measured", "value": "measured value",
              "lower": "lowest accepted value", "upper": "highest accepted value",
              "units": "units of value, lower and upper",
              "reason": "the truth the range comes from", "verdict": "verdict"}
    out = ds.copy()
    for name, long_name in fields.items():
        values = [getattr(c, name) for c in checks]
        attrs = {"long_name": long_name}
        if name in ("value", "lower", "upper"):
            attrs["comment"] = "in the units of check_units"
        out[f"check_{name}"] = ("check", np.asarray(values), attrs)
    return out.assign_coords(check=("check", np.arange(len(checks)), {"long_name": "check"}))


NAN = float("nan")


def mesh_convergence(settings: dict, element_counts=DEFAULTS["element_counts"]) -> xr.Dataset:
    """:func:`elastokin.solve.convergence.mesh_study` of ``settings`` with the observed orders over the
    asymptotic range (``*_fitted_order``, :func:`asymptotic_order`) and the checks of
    tests/test_convergence.py (the orders of the theory; the peak sag is mesh independent, checked
    on the meshes of at most 8 elements as there, as round-off grows on finer ones)."""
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
    """:func:`elastokin.solve.convergence.time_step_study` of ``settings`` with the checks of
    tests/test_convergence.py: Newmark's order on the displacement history, changes that fall
    on every halving, step-independent peaks (quasi-static, at t = 0)."""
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

def _amplification(ds: xr.Dataset, time_step: float) -> float:
    """κ_N of a case dataset from its configuration (β) and its lowest first frequency (NaN
    when the dataset has neither)."""
    if "natural_frequency" not in ds or "configuration" not in ds.attrs:
        return NAN
    beta = ds.attrs.get("newmark_beta")
    if beta is None:                             # a dataset written before it was kept
        beta = yamltext.load(ds.attrs["configuration"])["integration"]["beta"]
    return newmark_amplification(time_step, beta, float(ds["natural_frequency"][..., 0].min()))


def _balance_sources(ds) -> list[str]:
    """The variables of a case dataset that :func:`balance_summary` reads (the rest stays
    unread: a 5,000-step case file is 4 MB)."""
    return ["equation_residual", "natural_frequency"]


def balance_summary(datasets, names=None) -> xr.Dataset:
    """The energy balance and equation residuals of case datasets (paths or Datasets).

    ``relative_energy_residual`` is the case's attribute (max_t |E(t) − E(0) − W(t)| over the
    largest energy term); the equation residual is the maximum over steps ≥ 1: the first step
    is the quasi-static start (u_0 = K⁻¹Q and its rates from differences of the quasi-static
    solution, not ü_0 = M⁻¹(Q − C u̇_0 − K u_0)), which is by construction not an equilibrium of
    the dynamic equation; its residual is reported separately. The equation residual's
    tolerance is per case, :func:`equation_tolerance` of its :func:`newmark_amplification`.
    """
    rows = []
    for k, item in enumerate(datasets):
        ds = (read_dataset(item, _balance_sources) if not isinstance(item, xr.Dataset)
              else item)
        row = {"case": names[k] if names else ds.attrs.get("case", str(k)),
               "relative_energy_residual": float(ds.attrs["relative_energy_residual"])}
        if ds.attrs.get("store") == "indicators":   # a case that keeps its indicators only
            row.update({
                "max_equation_residual": float(ds.attrs["max_equation_residual_after_start"]),
                "first_step_equation_residual": float(ds.attrs["first_step_equation_residual"]),
                "time_step": float(ds.attrs["time_step_s"]),
                "n_steps": int(ds.attrs["n_steps"]),
            })
        else:
            er = ds["equation_residual"].values
            row.update({
                "max_equation_residual": float(er[1:].max()) if er.size > 1 else NAN,
                "first_step_equation_residual": float(er[0]),
                "time_step": float(ds["time"].values[1] - ds["time"].values[0]),
                "n_steps": int(ds.sizes["time"] - 1),
            })
        row["newmark_amplification"] = _amplification(ds, row["time_step"])
        row["equation_tolerance"] = equation_tolerance(row["newmark_amplification"])
        rows.append(row)
    meta = {
        "relative_energy_residual": (
            "1", "relative energy residual max_t |ΔE − W| / largest energy term"),
        "max_equation_residual": (
            "1", "largest relative residual of the equations of motion, steps ≥ 1"),
        "first_step_equation_residual": (
            "1", "equation residual at the quasi-static start (step 0), not checked"),
        "time_step": ("s", "time step"),
        "n_steps": ("1", "number of steps"),
        "newmark_amplification": (
            "1", "Newmark amplification of round-off 1/(beta dt^2 omega_1^2), lowest f1"),
        "equation_tolerance": (
            "1", "tolerance of the equation residual, max(floor, 1000 eps amplification)"),
    }
    data = {name: ("case", np.asarray([r[name] for r in rows]),
                   {"units": meta[name][0], "long_name": meta[name][1]}) for name in meta}
    energy = data["relative_energy_residual"][1]
    equation = data["max_equation_residual"][1]
    data["energy_verdict"] = ("case", np.where(energy < ENERGY_TOLERANCE, "pass", "fail"),
                              {"units": "1", "long_name": "relative energy residual < "
                                                          "energy_tolerance"})
    tolerance = data["equation_tolerance"][1]
    data["equation_verdict"] = ("case", np.where(equation < tolerance, "pass", "fail"),
                                {"units": "1", "long_name": "max equation residual < "
                                                            "equation_tolerance"})
    return xr.Dataset(data, coords={"case": ("case", [r["case"] for r in rows],
                                             {"long_name": "case"})},
                      attrs={**global_attributes(
                          "energy balance and equation residuals of the cases",
                          "energy balances of the cases"),
                             "energy_tolerance": ENERGY_TOLERANCE,
                             "equation_tolerance": EQUATION_TOLERANCE,
                             "equation_round_off": EQUATION_ROUND_OFF})
