"""The study report: one Jinja2 template rendered to a self-contained HTML file and, with
WeasyPrint, to a PDF of the same content.

The report reads results only: the base case dataset (its configuration, for the table of what was
modelled), the indicator table, the claim results and the figure images (embedded as base64 PNG,
so the HTML opens offline as one file); and, for its validation chapter, the validation datasets
(``results/validation/``: the OpenSees cross-check, the convergence studies, the balances of the
cases) and their figures.
"""

from __future__ import annotations

import base64
import json
import math
import os
from datetime import datetime, timezone
from importlib import resources
from pathlib import Path

from .atomic import atomic_write
from .study import ERROR_QUANTITIES, format_quantity, read_table, si_scale, source_digest, versions

TEMPLATE = "report.html.j2"

ASSUMPTIONS = (
    (
        "Kineto-elastodynamics (KED): the elastic motion is superposed on the nominal rigid-body "
        "motion and the coupling of elastic and rigid motion (Coriolis, centrifugal stiffening) is "
        "neglected, as in the source paper."
    ),
    (
        "The moving platform is rigid; its material enters only through its mass and inertia, which "
        "scale with the density ratio at fixed geometry (the reference platform is aluminium)."
    ),
    (
        "Each limb is a rigid oscillating rod (cylinder) on its base joint plus a flexible expansion "
        "link (piston rod) clamped at the cylinder exit and tied to the platform by a spherical "
        "joint; only the exposed part of the link is flexible, with a fixed number of equal "
        "elements at every instant."
    ),
    (
        "Gravity (direction in the table below; the reference is −Z, the revolute axis of limb 1) "
        "and the nominal inertia loads of the platform and the links drive the elastic response."
    ),
    (
        "Stresses: von Mises equivalent stress of a solid circular section from the axial, bending "
        "and torsional strains of the beam elements."
    ),
    (
        "The paper does not publish its joint coordinates, platform inertia, copper data or sweep "
        "ranges: the reference geometry (G1), the disc inertia, handbook copper data and the sweep "
        "values are documented assumptions (reference-geometry.md)."
    ),
)


def _png_data_uri(path) -> str:
    data = Path(path).read_bytes()
    return "data:image/png;base64," + base64.b64encode(data).decode("ascii")


def _fmt(value, digits=4) -> str:
    if isinstance(value, float):
        return f"{value:.{digits}g}"
    if isinstance(value, (list, tuple)):
        return "(" + ", ".join(_fmt(v, digits) for v in value) + ")"
    return str(value)


def configuration_rows(settings: dict) -> list[tuple[str, str, str]]:
    """(quantity, value, units) rows describing the case ``settings`` (plain data)."""
    import numpy as np

    from .config import build_case

    case = build_case(settings)
    mech = case.mechanism
    traj = case.trajectory
    rows = [
        ("oscillating rod (cylinder) length l_o", _fmt(mech.cylinder_length), "m"),
        ("expansion link length l_e", _fmt(mech.link_length), "m"),
        ("admissible limb length", f"{_fmt(mech.min_length)} – {_fmt(mech.max_length)}", "m"),
        ("link section", f"solid circle, r = {_fmt(mech.section.radius * 1e3)} mm", ""),
        ("link material", (f"{mech.link_material.name}: ρ = {_fmt(mech.link_material.density)} "
                          f"kg/m³, E = {_fmt(mech.link_material.youngs_modulus / 1e9)} GPa, "
                          f"G = {_fmt(mech.link_material.shear_modulus / 1e9)} GPa"), ""),
        ("platform", f"{mech.platform.material.name}, rigid", ""),
        ("platform mass", _fmt(mech.platform.mass), "kg"),
        ("platform inertia (principal, platform frame)",
         _fmt([float(v) for v in np.linalg.eigvalsh(mech.platform.inertia)]), "kg m²"),
        ("gravity", _fmt([float(g) for g in mech.gravity]), "m/s²"),
        ("trajectory", f"{traj.kind}, duration {_fmt(traj.duration)} s", ""),
    ]
    for key, value in traj.parameters.items():
        rows.append((f"trajectory {key.replace('_', ' ')}", _fmt(value), ""))
    d, i = case.discretization, case.integration
    rows += [
        ("beam element", (f"{d.element}, {d.elements_per_link} per link, "
                         f"{d.stations_per_element} stress stations per element"), ""),
        ("time integration", (f"Newmark β = {_fmt(i.beta)}, γ = {_fmt(i.gamma)}, Δt = "
                             f"{_fmt(i.time_step)} s ({i.n_steps(traj.duration)} steps), initial "
                             f"state {i.initial_state}"), ""),
        ("damping", "Rayleigh, ratios " + _fmt(list(case.damping.ratios)) + " at "
                    + ("the first two natural frequencies at t = 0" if
                       case.damping.frequencies is None else
                       _fmt(list(case.damping.frequencies)) + " Hz"), ""),
        ("modal analysis", f"{case.modal.n_modes} modes at {case.modal.n_instants} instants", ""),
        ("stress formula", case.stress_formula, ""),
    ]
    return rows


def joint_rows(settings: dict) -> list[dict]:
    return [{"name": limb["name"], "joint": limb["base_joint"],
             "base_point": _fmt(limb["base_point"]),
             "platform_point": _fmt(limb["platform_point"]),
             "axis": _fmt(limb["revolute_axis"]) if "revolute_axis" in limb else "—"}
            for limb in settings["mechanism"]["limbs"]]


def material_rows(names) -> list[dict]:
    from .materials import builtin_materials

    known = builtin_materials()
    return [{"name": n, "density": _fmt(known[n].density), "E": _fmt(known[n].youngs_modulus / 1e9),
             "G": _fmt(known[n].shear_modulus / 1e9), "nu": _fmt(known[n].poisson_ratio),
             "source": known[n].source} for n in names if n in known]


_SHORT = {"displacement_error": "displ.", "velocity_error": "vel.",
          "acceleration_error": "accel."}
_ERROR_UNITS = {"displacement_error": "m", "velocity_error": "m/s",
                "acceleration_error": "m/s^2"}


def _wide_table(rows, params: list[str], labels: dict, columns) -> dict:
    """One table: a row per case, the parameter values then one column per indicator.

    ``columns``: (header, quantity, statistic, limb, units); values shown with an SI prefix
    chosen per column (fractions in %).
    """
    # one lookup (case, quantity, statistic, limb) -> value instead of a filter per cell
    value = dict(zip(zip(rows["case"], rows["quantity"], rows["statistic"], rows["limb"]),
                     rows["value"].astype(float)))
    cases = list(dict.fromkeys(rows["case"]))
    scales = {}
    for header, q, s, lb, units in columns:
        v = [abs(value[c, q, s, lb]) for c in cases if (c, q, s, lb) in value]
        peak = max(v) if v else 0.0
        scales[header] = (100.0, "%") if units == "1" else si_scale(peak, units)
    head = [*(labels[p] for p in params)] or ["case"]
    head += [
        f"{h} ({scales[h][1].replace('^2', '²')})" if scales[h][1] else h for h, *_ in columns]
    first_rows = rows.drop_duplicates("case").set_index("case")
    body = []
    for case in cases:
        first = first_rows.loc[case]
        cells = [_fmt(first[p]) if p in first else "" for p in params] or [case]
        for header, q, s, lb, _units in columns:
            key = (case, q, s, lb)
            cells.append(f"{value[key] * scales[header][0]:.4g}" if key in value else "")
        body.append({"case": case, "cells": cells})
    return {"head": head, "rows": body}


def indicator_tables(table, meta: dict) -> list[dict]:
    """Per sweep, three wide tables (errors, stress, frequency) of the indicator table."""
    out = []
    for sweep, info in meta["sweeps"].items():
        rows = table[table["sweep"] == sweep]
        if rows.empty:
            continue
        params = [p["name"] for p in info["parameters"]]
        labels = {p["name"]: p["long_name"] + (f" ({p['units']})" if p["units"] else "")
                  for p in info["parameters"]}
        err_cols = [(f"{s} {_SHORT[q]}", q, s, "", _ERROR_UNITS[q])
                    for q in ERROR_QUANTITIES for s in ("mean", "rms", "max")]
        limbs = sorted(x for x in rows["limb"].unique() if x)
        stress_cols = [(f"{s} limb {lb}", "equivalent_stress", s, lb, "Pa")
                       for s in ("mean", "max") for lb in limbs]
        freq_cols = [(f"f1 {s}", "first_natural_frequency", s, "", "Hz")
                     for s in ("mean", "min", "max")]
        if (rows.statistic == "dynamic_share").any():
            freq_cols += [("vibrating share of velocity error", "velocity_error",
                           "dynamic_share", "", "1"),
                          ("vibrating share of acceleration error", "acceleration_error",
                           "dynamic_share", "", "1")]
        tables = [("platform errors (translational magnitude)", err_cols),
                  ("equivalent stress (largest along each link)", stress_cols),
                  ("first natural frequency and vibrating shares", freq_cols)]
        out.append({"sweep": sweep, "description": info["description"],
                    "tables": [(caption, _wide_table(rows, params, labels, cols))
                               for caption, cols in tables]})
    return out


# ---- the validation chapter ----------------------------------------------------------------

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
            "step_load": _fmt([float(v) for v in ds["step_load"].values]),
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
        f"({time_step[f'{n}_change'].attrs['units'].replace('^2', '²')})" for n in names]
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
    """One row per case: energy residual, equation residual (steps ≥ 1), step-0 residual."""
    rows = [{"case": str(c),
             "time_step": format_quantity(float(ds["time_step"].sel(case=c)), "s"),
             "n_steps": int(ds["n_steps"].sel(case=c)),
             "energy": _sci(ds["relative_energy_residual"].sel(case=c)),
             "equation": _sci(ds["max_equation_residual"].sel(case=c)),
             "first": _sci(ds["first_step_equation_residual"].sel(case=c)),
             "energy_verdict": str(ds["energy_verdict"].sel(case=c).values),
             "equation_verdict": str(ds["equation_verdict"].sel(case=c).values)}
            for c in ds["case"].values]
    verdicts = [r["energy_verdict"] for r in rows] + [r["equation_verdict"] for r in rows]
    return {"rows": rows, "energy_tolerance": f"{ds.attrs['energy_tolerance']:.0e}",
            "equation_tolerance": f"{ds.attrs['equation_tolerance']:.0e}",
            "energy_max": _sci(ds["relative_energy_residual"].max()),
            "equation_max": _sci(ds["max_equation_residual"].max()),
            "counts": _verdicts(verdicts)}


def validation_context(validation: dict | None) -> dict | None:
    """The validation chapter (plain data) from ``validation``: the paths (or datasets) of
    ``opensees``, ``mesh``, ``time_step``, ``balances`` and ``figures`` ``{name: PNG path}``
    (:data:`elastokin.plotting.VALIDATION_FIGURES`); ``None`` without them."""
    if not validation:
        return None
    from .dataset import read_dataset
    from .plotting import VALIDATION_FIGURES

    def load(item):
        return read_dataset(item) if isinstance(item, (str, os.PathLike)) else item

    figures = {name: {**{k: v for k, v in VALIDATION_FIGURES[name].items() if k != "source"},
                      "name": f"validation_{name}", "src": _png_data_uri(path)}
               for name, path in (validation.get("figures") or {}).items()}
    out = {"opensees": opensees_tables(load(validation["opensees"])),
           "convergence": convergence_tables(load(validation["mesh"]),
                                             load(validation["time_step"])),
           "balances": balance_tables(load(validation["balances"])),
           "figures": figures}
    parts = [out["opensees"]["counts"], out["convergence"]["counts"], out["balances"]["counts"]]
    out["counts"] = {k: sum(p[k] for p in parts) for k in ("passed", "failed", "checked")}
    return out


def build_context(meta: dict, base_case, table, claims: list[dict], figures: dict,
                  validation: dict | None = None) -> dict:
    """Everything the template shows, as plain data (``validation``: see
    :func:`validation_context`)."""
    from .config import load_yaml
    from .dataset import read_dataset

    ds = read_dataset(base_case) if isinstance(base_case, (str, os.PathLike)) else base_case
    settings = load_yaml(ds.attrs["configuration"])
    if isinstance(table, (str, os.PathLike)):
        table = read_table(table)
    materials = {settings["materials"]["links"], settings["materials"]["platform"]}
    for sweep in meta["sweeps"].values():
        for p in sweep["parameters"]:
            if p["key"].startswith("materials."):
                materials.update(p["values"])
    base = {
        "max_displacement": format_quantity(
            float(abs(ds["displacement_error"].sel(component=["x", "y", "z"])).max()), "m"),
        "max_stress": format_quantity(float(ds["peak_equivalent_stress"].max()), "Pa"),
        "max_stress_limb": str(ds["peak_equivalent_stress"].idxmax("limb").values),
        "f1_start": f"{float(ds['natural_frequency'].isel(modal_time=0, mode=0)):.1f} Hz",
        "f1_end": f"{float(ds['natural_frequency'].isel(modal_time=-1, mode=0)):.1f} Hz",
        "n_dof": int(ds.attrs.get("n_dof", 0)),
    }
    figure_list = []
    for name, info in meta["figures"].items():
        if name in figures:
            figure_list.append({**info, "name": name, "src": _png_data_uri(figures[name])})
    verdicts = [c["verdict"] for c in claims]
    return {
        "title": meta["title"],
        "created": datetime.now(timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
        "versions": versions(),
        "digest": meta["digest"],
        "source_digests": {part: source_digest(part)[:16] for part in ("solver", "study",
                                                                       "plotting", "report")},
        "base_case_file": Path(meta["base_case_file"]).name,
        "overrides": meta.get("overrides") or {},
        "n_cases": meta["n_cases"],
        "assumptions": ASSUMPTIONS,
        "configuration": configuration_rows(settings),
        "joints": joint_rows(settings),
        "materials": material_rows(sorted(materials)),
        "conventions": ds.attrs.get("conventions", ""),
        "sweeps": [{"name": n, **s, "n": len(s["cases"]),
                    "shown_values": "; ".join(f"{p['key']} = " + ", ".join(_fmt(v) for v in p["values"])
                                        + (f" {p['units']}" if p["units"] else "")
                                        for p in s["parameters"]) or "— (the base case)"}
                   for n, s in meta["sweeps"].items()],
        "base": base,
        "figures": figure_list,
        "indicators": indicator_tables(table, meta),
        "claims": claims,
        "claim_options": meta["claim_options"],
        "summary": {v: verdicts.count(v) for v in ("reproduced", "not reproduced", "not tested")},
        "validation": validation_context(validation),
    }


def render_html(context: dict, template: str | Path | None = None) -> str:
    """The report as one HTML document (``template``: a Jinja2 file, default the package's)."""
    import jinja2

    if template is None:
        text = resources.files("elastokin").joinpath("templates", TEMPLATE).read_text()
    else:
        text = Path(template).read_text()
    env = jinja2.Environment(autoescape=jinja2.select_autoescape(default=True,
                                                                  default_for_string=True),
                             undefined=jinja2.StrictUndefined, trim_blocks=True,
                             lstrip_blocks=True)
    return env.from_string(text).render(**context)


def write_pdf(html: str, path) -> Path:
    """Render ``html`` to a PDF with WeasyPrint."""
    import logging

    import weasyprint

    logging.getLogger("weasyprint").setLevel(logging.ERROR)
    logging.getLogger("fontTools").setLevel(logging.ERROR)
    return atomic_write(path, lambda tmp: weasyprint.HTML(string=html).write_pdf(tmp))


def write_report(meta: dict, base_case, table, claims, figures: dict, html_path, pdf_path=None,
                 template=None, validation: dict | None = None) -> dict[str, Path]:
    """Write the report as HTML (and PDF).

    Parameters
    ----------
    meta
        :func:`elastokin.study.study_meta` of the study.
    base_case
        The base case dataset or its path.
    table
        The indicator table or its CSV path.
    claims
        Claim results: a JSON path (written by the workflow), a list of dicts or of
        :class:`~elastokin.study.ClaimResult`.
    figures
        ``{figure name: PNG path}``.
    validation
        The validation chapter's datasets and figures (:func:`validation_context`); without
        it the report has no validation chapter.
    """
    if isinstance(claims, (str, os.PathLike)):
        claims = json.loads(Path(claims).read_text())
    claims = [c if isinstance(c, dict) else c.as_dict() for c in claims]
    html = render_html(build_context(meta, base_case, table, claims, figures, validation),
                       template)
    out = {"html": atomic_write(Path(html_path), lambda tmp: Path(tmp).write_text(html))}
    if pdf_path is not None:
        out["pdf"] = write_pdf(html, pdf_path)
    return out

