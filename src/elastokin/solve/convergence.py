"""Convergence studies of a case: mesh refinement and time-step halving, with observed orders.

These choose and justify the defaults of the study (elements per link, time step). Each study
returns an :class:`xarray.Dataset` whose quantities are the ones a user reads off a case: the
first natural frequency at t = 0, the peak platform displacement error and the peak equivalent
stress; the time-step study also compares whole histories. Observed orders are fitted to the
successive differences |q(h) − q(h/2)| ∝ h^p, which needs no reference solution.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from ..io.netcdf import global_attributes
from ..model.config import build_case
from ..model.settings import apply_overrides
from .case import build_assembler, frequencies_at, limb_kinematics, nominal_motion, simulate


def observed_order(h, q, floor: float = 0.0) -> float:
    """Order p of q(h) → q(0) from successive differences |q_i − q_{i+1}| ∝ h_i^p.

    Parameters
    ----------
    h : array_like
        Decreasing mesh or step sizes.
    q : array_like (len(h), ...)
        The quantity at each size; differences are taken in the max norm over trailing axes.
    floor : float
        Differences at or below this (round-off) are left out of the fit; NaN if fewer than two
        remain.
    """
    h, q = np.asarray(h, float), np.asarray(q, float)
    diff = np.abs(np.diff(q, axis=0)).reshape(len(h) - 1, -1).max(axis=1)
    keep = diff > floor
    if keep.sum() < 2:
        return float("nan")
    return float(np.polyfit(np.log(h[:-1][keep]), np.log(diff[keep]), 1)[0])


def asymptotic_order(h, q, floor: float) -> tuple[float, int]:
    """Order p of |q_i − q_{i+1}| ∝ h_i^p over the mesh's asymptotic range, and the number of
    successive differences it is fitted to.

    Discretization differences fall as h^p until they meet round-off, which then grows with
    the number of DOF (hermite5's first frequency meets it at 4 elements, hermite3's at about
    64). So the range runs from the coarsest pair while each difference is above ``floor``
    and falls about as fast as the one before, its local order log(d_i−1/d_i) / log(h_i−1/h_i)
    at least 3/4 of the previous one (a pre-asymptotic start, whose local orders rise towards
    p, stays in the fit): the first difference that does not ends it. NaN if fewer than two
    differences qualify.

    >>> h = 1.0 / np.array([1, 2, 4, 8, 16])
    >>> q = 1.0 + h**4 - np.array([0, 0, 0, 0, 3e-3])      # round-off at the finest mesh
    >>> p, n = asymptotic_order(h, q, floor=1e-12)
    >>> round(p, 6), n
    (4.0, 3)
    """
    h, q = np.asarray(h, float), np.asarray(q, float)
    diff = np.abs(np.diff(q))
    local = np.full(diff.size, np.nan)
    with np.errstate(divide="ignore", invalid="ignore"):     # zero differences: no order
        local[1:] = np.log(diff[:-1] / diff[1:]) / np.log(h[:-2] / h[1:-1])
    n = 0
    while n < diff.size and diff[n] > floor and (
            n == 0 or (local[n] > 0 and (n == 1 or local[n] >= 0.75 * local[n - 1]))):
        n += 1
    if n < 2:
        return float("nan"), n
    return float(np.polyfit(np.log(h[:n]), np.log(diff[:n]), 1)[0]), n


def _peaks(case) -> dict:
    result = simulate(case)
    return {
        "first_frequency": result.natural_frequency[0, 0],
        "peak_displacement_error": np.abs(result.displacement_error[:, :3]).max(),
        "peak_equivalent_stress": result.equivalent_stress.max(),
        "n_dof": result.n_dof,
        "history": result,
    }


def _fixed_damping(settings: dict) -> dict:
    """The settings with the damping frequencies of the base case made explicit, so that every
    variant is damped alike (and no extra modal analysis runs per variant)."""
    if settings["damping"]["frequencies"] != "auto":
        return settings
    case = build_case(apply_overrides(settings, ["modal.n_instants=1"]))

    t = np.array([0.0])
    poses = nominal_motion(case, t)
    f = frequencies_at(build_assembler(case, poses, limb_kinematics(case, poses)[0]), [0], 2, t)
    return apply_overrides(settings, [f"damping.frequencies=[{float(f[0, 0])!r}, {float(f[0, 1])!r}]"])


_ATTRS = {
    "first_frequency": ("Hz", "first natural frequency at t = 0"),
    "peak_displacement_error": ("m", "peak translational platform displacement error"),
    "peak_equivalent_stress": ("Pa", "peak equivalent stress over all links"),
    "n_dof": ("1", "number of DOF"),
}


def mesh_study(settings: dict, element_counts=(2, 4, 8, 16, 32, 64),
               elements=("hermite5", "hermite3"), duration: float = 0.02,
               time_step: float = 1e-3) -> xr.Dataset:
    """First frequency, peak displacement error and peak stress vs elements per link.

    The trajectory is cut to ``duration`` (s) at step ``time_step`` (s): the peaks of the
    reference case are quasi-static (gravity sag and stress at t = 0), so a short run measures
    the spatial discretization alone.
    """
    base = _fixed_damping(apply_overrides(settings, [
        f"trajectory.duration={duration!r}", f"integration.time_step={time_step!r}",
        "modal.n_instants=1"]))
    data = {name: np.full((len(elements), len(element_counts)), np.nan) for name in _ATTRS}
    for i, kind in enumerate(elements):
        for j, n in enumerate(element_counts):
            case = build_case(apply_overrides(base, [f"discretization.element={kind}",
                                                     f"discretization.elements_per_link={int(n)}"]))
            peaks = _peaks(case)
            for name in _ATTRS:
                data[name][i, j] = peaks[name]
    ds = xr.Dataset(
        {name: (("element", "elements_per_link"), values,
                {"units": _ATTRS[name][0], "long_name": _ATTRS[name][1]})
         for name, values in data.items()},
        coords={"element": ("element", list(elements), {"long_name": "beam element"}),
                "elements_per_link": ("elements_per_link", list(element_counts),
                                      {"long_name": "elements per link"})},
        attrs={**global_attributes("mesh convergence", "mesh convergence study"),
               "duration_s": duration, "time_step_s": time_step},
    )
    h = 1.0 / np.asarray(element_counts, float)
    for name in ("first_frequency", "peak_displacement_error", "peak_equivalent_stress"):
        # differences below ~1e-11 of the value are round-off, not discretization error
        orders = [asymptotic_order(h, ds[name].sel(element=kind).values,
                                   floor=1e-11 * float(np.abs(ds[name]).max()))[0]
                  for kind in elements]
        ds[f"{name}_order"] = ("element", orders,
                               {"units": "1", "long_name": f"observed order of {name}"})
    return ds


def time_step_study(settings: dict, time_steps=(2e-3, 1e-3, 5e-4, 2.5e-4, 1.25e-4),
                    duration: float | None = None) -> xr.Dataset:
    """Peak errors and stress, and whole histories, vs time step (halving from coarse).

    Histories are compared at the instants of the coarsest step; the observed order is fitted
    to the max-norm differences of successive histories.
    """
    steps = np.sort(np.asarray(time_steps, float))[::-1]
    base = settings if duration is None else apply_overrides(settings, [
        f"trajectory.duration={duration!r}"])
    base = _fixed_damping(apply_overrides(base, ["modal.n_instants=1"]))
    peaks, histories = [], {"displacement_error": [], "velocity_error": [],
                            "acceleration_error": [], "equivalent_stress": []}
    for dt in steps:
        case = build_case(apply_overrides(base, [f"integration.time_step={float(dt)!r}"]))
        p = _peaks(case)
        stride = round(steps[0] / dt)
        r = p["history"]
        histories["displacement_error"].append(r.displacement_error[::stride])
        histories["velocity_error"].append(r.velocity_error[::stride])
        histories["acceleration_error"].append(r.acceleration_error[::stride])
        histories["equivalent_stress"].append(r.equivalent_stress.max(axis=2)[::stride])
        peaks.append(p)
    ds = xr.Dataset(
        {name: (("time_step",), [p[name] for p in peaks],
                {"units": _ATTRS[name][0], "long_name": _ATTRS[name][1]})
         for name in ("peak_displacement_error", "peak_equivalent_stress")},
        coords={"time_step": ("time_step", steps, {"units": "s", "long_name": "time step"})},
        attrs=global_attributes("time-step convergence", "time-step convergence study"),
    )
    units = {"displacement_error": "m | rad", "velocity_error": "m/s | rad/s",
             "acceleration_error": "m/s^2 | rad/s^2", "equivalent_stress": "Pa"}
    for name, values in histories.items():
        values = np.asarray(values)
        diff = np.abs(np.diff(values, axis=0)).reshape(len(steps) - 1, -1).max(axis=1)
        # the errors' changes mix translation and rotation components: no one udunits unit
        key = "units" if "|" not in units[name] else "units_by_component"
        ds[f"{name}_change"] = (("time_step",), np.concatenate([diff, [np.nan]]), {
            key: units[name],
            "long_name": f"max change of the {name.replace('_', ' ')} history on halving the step"})
        ds[f"{name}_order"] = ((), observed_order(steps, values, floor=1e-13 * np.abs(values).max()),
                               {"units": "1", "long_name": f"observed order of the {name} history"})
    return ds
