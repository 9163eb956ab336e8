"""The report's validation chapter: the cross-check, convergence and balance datasets turned
into tables with their tolerances and verdicts, and the chapter's figures."""

from __future__ import annotations

import math
import os

import numpy as np

from ...io.netcdf import read_dataset
from ...quantities import format_quantity
from ..validation_figures import VALIDATION_FIGURES, equation_tolerances
from .tables import TABLE_CASES, fmt, png_data_uri

_ANALYSES = ("modal", "static gravity", "assembled matrices", "transient")


def _sci(value, digits: int = 2) -> str:
    value = float(value)
    return "n/a" if not math.isfinite(value) else f"{value:.{digits}e}"


def _accepted(lower: float, upper: float, units: str) -> str:
    unit = "" if units in ("", "1") else f" {units}"
    if math.isnan(lower) and math.isnan(upper):
        return "— (not checked)"
    if math.isnan(lower):
        return f"≤ {upper:.0e}{unit}" if upper < 0.01 else f"≤ {upper:g}{unit}"
    if math.isnan(upper):
        return f"≥ {lower:g}{unit}"
    return f"{lower:g} … {upper:g}{unit}"


def _verdicts(values) -> dict:
    values = [str(v) for v in values]
    return {"passed": values.count("pass"), "failed": values.count("fail"),
            "checked": values.count("pass") + values.count("fail")}


def opensees_tables(ds) -> dict:
    """The OpenSees comparisons of :func:`validation.crosscheck.opensees_crosscheck`, one row
    per quantity, element, meshes, section (and damping) with the largest difference over the
    poses."""
    names = ["quantity", "analysis", "element", "elastokin_mesh", "opensees_mesh",
             "compared_pose", "compared_radius", "compared_damping", "difference", "tolerance",
             "tolerance_name", "verdict"]
    df = ds[names].to_dataframe().reset_index(drop=True)
    keys = ["analysis", "quantity", "element", "elastokin_mesh", "opensees_mesh",
            "compared_radius", "compared_damping"]
    first = {k: i for i, k in enumerate(dict.fromkeys(
        zip(df.quantity, df.element, df.elastokin_mesh, df.opensees_mesh)))}
    rows = []
    for key, group in df.groupby(keys, sort=False):
        a, quantity, element, n_ek, n_os, radius, damping = key
        worst = group.loc[group["difference"].idxmax()]
        rows.append({
            "rank": (_ANALYSES.index(a) if a in _ANALYSES else len(_ANALYSES),
                     first[(quantity, element, n_ek, n_os)], radius, damping),
            "analysis": a, "quantity": quantity, "elastokin": f"{element}, {n_ek} el.",
            "opensees": n_os if not str(n_os).isdigit() else f"{n_os} el.",
            "radius": f"{radius * 1e3:g}", "damping": damping,
            "poses": ", ".join(group["compared_pose"]), "worst_pose": worst["compared_pose"],
            "n_poses": len(group), "difference": _sci(worst["difference"]),
            "tolerance": f"{float(worst['tolerance']):.0e}",
            "criterion": worst["tolerance_name"],
            "verdict": "pass" if (group["verdict"] == "pass").all() else "fail"})
    rows.sort(key=lambda r: r["rank"])
    criteria = [{"name": str(n), "tolerance": f"{float(t):.0e}", "measure": str(m),
                 "reason": str(r), "test": str(t_).split("::")[-1]}
                for n, t, m, r, t_ in zip(ds["criterion"].values,
                                          ds["criterion_tolerance"].values,
                                          ds["criterion_measure"].values,
                                          ds["criterion_reason"].values,
                                          ds["criterion_test"].values)]
    return {"static": [r for r in rows if r["analysis"] != "transient"],
            "transient": [r for r in rows if r["analysis"] == "transient"],
            "criteria": criteria,
            "poses": [str(p) for p in ds["pose"].values],
            "matrix_poses": list(dict.fromkeys(
                str(p) for p, a in zip(df.compared_pose, df.analysis)
                if a == "assembled matrices")) or ["no pose"],
            "transient_pose": ds.attrs.get("transient_pose", ""),
            "radii_mm": [f"{r * 1e3:g}" for r in ds["link_radius"].values],
            "opensees_version": ds.attrs.get("opensees_version", ""),
            "transient_steps": int(ds.attrs.get("transient_steps", 0)),
            "transient_dt": format_quantity(float(ds.attrs.get("time_step_s", float("nan"))),
                                            "s"),
            "step_load": fmt([float(v) for v in ds["step_load"].values]),
            "counts": _verdicts(ds["verdict"].values)}


def _check_rows(ds) -> list[dict]:
    rows = []
    for i in range(ds.sizes["check"]):
        c = {name: ds[f"check_{name}"].values[i].item() for name in
             ("quantity", "element", "measure", "value", "lower", "upper", "units", "reason",
              "verdict")}
        value = float(c["value"])
        shown = (f"{value:.2f}" if c["measure"] == "observed order" else _sci(value)) \
            + ("" if c["units"] in ("", "1") else f" {c['units']}")
        rows.append({**c, "shown": shown,
                     "accepted": _accepted(float(c["lower"]), float(c["upper"]), c["units"])})
    return rows


def convergence_tables(mesh, time_step) -> dict:
    """The checks and values of the mesh and time-step studies."""
    import numpy as np

    elements = [str(e) for e in mesh["element"].values]
    mesh_rows = []
    for j, n in enumerate(mesh["elements_per_link"].values):
        cells = [str(int(n))]
        cells += [str(int(mesh["n_dof"].sel(element=e).values[j])) for e in elements]
        cells += [f"{float(mesh['first_frequency'].sel(element=e).values[j]):.10g}"
                  for e in elements]
        cells += [f"{float(mesh['peak_equivalent_stress'].sel(element=e).values[j]) / 1e6:.7g}"
                  for e in elements]
        cells += [f"{float(mesh['peak_displacement_error'].sel(element=e).values[j]) * 1e6:.10g}"
                  for e in elements]
        mesh_rows.append(cells)
    mesh_head = (["elements per link"] + [f"DOF, {e}" for e in elements]
                 + [f"f₁ (Hz), {e}" for e in elements]
                 + [f"peak stress (MPa), {e}" for e in elements]
                 + [f"peak displacement (µm), {e}" for e in elements])
    names = ("displacement_error", "velocity_error", "acceleration_error", "equivalent_stress")
    steps = time_step["time_step"].values
    ts_rows = []
    for j, dt in enumerate(steps[:-1]):
        ts_rows.append([f"{dt * 1e3:g} → {steps[j + 1] * 1e3:g}"]
                       + [_sci(time_step[f"{n}_change"].values[j]) for n in names])
    ts_head = ["time step (ms)"] + [
        f"change of the {n.replace('_', ' ')} "
        f"({_units(time_step[f'{n}_change']).replace('^2', '²')})" for n in names]
    fitted = {e: int(mesh["first_frequency_fitted_pairs"].sel(element=e)) for e in elements}
    counts = [int(n) for n in mesh["elements_per_link"].values]
    return {
        "mesh_checks": _check_rows(mesh), "time_step_checks": _check_rows(time_step),
        "mesh": {"head": mesh_head, "rows": mesh_rows},
        "time_step": {"head": ts_head, "rows": ts_rows},
        "element_counts": ", ".join(str(n) for n in counts),
        "time_steps_ms": ", ".join(f"{dt * 1e3:g}" for dt in steps),
        "mesh_duration": format_quantity(float(mesh.attrs.get("duration_s", float("nan"))), "s"),
        "hermite5_range": " → ".join(str(n) for n in counts[:fitted.get("hermite5", 0) + 1]),
        "package_orders": {e: f"{float(mesh['first_frequency_order'].sel(element=e)):.2f}"
                           for e in elements},
        "counts": _verdicts(np.concatenate([mesh["check_verdict"].values,
                                            time_step["check_verdict"].values])),
    }


def balance_tables(ds) -> dict:
    """One row per case: energy residual, equation residual (steps ≥ 1), step-0 residual; of
    more than :data:`~elastokin.present.report.tables.TABLE_CASES` cases the rows of the
    cases nearest their tolerances (every failure among them first; ``shown`` of ``total``),
    the verdict counts of all."""
    per_case = "equation_tolerance" in ds        # older datasets: one tolerance for all
    tolerances = equation_tolerances(ds)
    cases = list(ds["case"].values)
    if len(cases) > TABLE_CASES:
        # each case's residuals over their tolerances, the nearest first (ties in case order)
        closeness = np.maximum(
            ds["relative_energy_residual"].values / ds.attrs["energy_tolerance"],
            ds["max_equation_residual"].values / tolerances.values)
        cases = [cases[k] for k in np.argsort(-closeness, kind="stable")[:TABLE_CASES]]
    rows = [{"case": str(c),
             "time_step": format_quantity(float(ds["time_step"].sel(case=c)), "s"),
             "n_steps": int(ds["n_steps"].sel(case=c)),
             "energy": _sci(ds["relative_energy_residual"].sel(case=c)),
             "equation": _sci(ds["max_equation_residual"].sel(case=c)),
             "equation_tolerance": (_sci(tolerances.sel(case=c)) if per_case
                                   else f"{float(tolerances.sel(case=c)):.0e}"),
             "first": _sci(ds["first_step_equation_residual"].sel(case=c)),
             "energy_verdict": str(ds["energy_verdict"].sel(case=c).values),
             "equation_verdict": str(ds["equation_verdict"].sel(case=c).values)}
            for c in cases]
    verdicts = [str(v) for name in ("energy_verdict", "equation_verdict")
                for v in ds[name].values]
    return {"rows": rows, "shown": len(rows), "total": int(ds["case"].size),
            "energy_tolerance": f"{ds.attrs['energy_tolerance']:.0e}",
            "equation_tolerance": f"{ds.attrs['equation_tolerance']:.0e}",
            "equation_round_off": f"{ds.attrs.get('equation_round_off', 1000.0):g}",
            "energy_max": _sci(ds["relative_energy_residual"].max()),
            "equation_max": _sci(ds["max_equation_residual"].max()),
            "counts": _verdicts(verdicts)}


def validation_context(validation: dict | None) -> dict | None:
    """The validation chapter (plain data) from ``validation``: the paths (or datasets) of
    ``opensees``, ``mesh``, ``time_step``, ``balances`` and ``figures`` ``{name: PNG path}``
    (:data:`elastokin.present.validation_figures.VALIDATION_FIGURES`); ``None`` without them."""
    if not validation:
        return None
    def load(item):
        return read_dataset(item) if isinstance(item, (str, os.PathLike)) else item

    figures = {name: {**{k: v for k, v in VALIDATION_FIGURES[name].items() if k != "source"},
                      "name": f"validation_{name}", "src": png_data_uri(path)}
               for name, path in (validation.get("figures") or {}).items()}
    out = {"opensees": opensees_tables(load(validation["opensees"])),
           "convergence": convergence_tables(load(validation["mesh"]),
                                             load(validation["time_step"])),
           "balances": balance_tables(load(validation["balances"])),
           "figures": figures}
    parts = [out["opensees"]["counts"], out["convergence"]["counts"], out["balances"]["counts"]]
    out["counts"] = {k: sum(p[k] for p in parts) for k in ("passed", "failed", "checked")}
    return out


def _units(da) -> str:
    """A variable's units, or the units of its components where they differ (no one udunits
    string: translation | rotation)."""
    return da.attrs.get("units") or da.attrs.get("units_by_component", "")
