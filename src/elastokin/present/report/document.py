"""The study report: one Jinja2 template rendered to a self-contained HTML file and, with
WeasyPrint, to a PDF of the same content.

The report reads results only: the base case dataset (its configuration, for the table of what was
modelled), the indicator table, the claim results and the figure images (embedded as base64 PNG,
so the HTML opens offline as one file); and, for its validation chapter, the validation datasets
(``results/validation/``: the OpenSees cross-check, the convergence studies, the balances of the
cases) and their figures.
"""

from __future__ import annotations

import json
import os
from datetime import datetime, timezone
from importlib import resources
from pathlib import Path

import numpy as np

from ...io.atomic import atomic_write
from ...io.netcdf import read_dataset
from ...io.tables import read_table
from ...model.settings import load_yaml
from ...provenance import source_digests, versions
from ...quantities import format_quantity
from .modes import modes_context
from .pdf import write_pdf
from .tables import (
    breakable,
    configuration_rows,
    fmt,
    indicator_tables,
    joint_rows,
    material_rows,
    png_data_uri,
)
from .validation import validation_context
from .variants import model_variants_context

TEMPLATE = "report.html.j2"

#: The stages whose source digests the report's provenance section shows.
REPORTED_STAGES = ("solver", "study", "plotting", "report")
#: The chapters a study may leave out (``report.chapters``), as the report names them.
CHAPTER_TITLES = {"validation": "the validation chapter (the OpenSees cross-check, the "
                                "convergence studies, the energy balances of the cases)",
                  "modes": "the base case's mode shapes",
                  "model_variants": "the model-variant table"}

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
        "values are documented assumptions (docs/reference-geometry.md in the repository)."
    ),
)


def sensitivity_context(sensitivity: dict | None) -> dict | None:
    """The sensitivity chapter (plain data): per output the parameters ranked by their total
    index, with both indices and their intervals, and the figure; None without a study."""
    if not sensitivity:
        return None
    from ...study.sensitivity import ranking

    ds = sensitivity["dataset"]
    ds = read_dataset(ds) if isinstance(ds, (str, os.PathLike)) else ds
    long_names = dict(zip(ds["output"].values, ds["output_long_name"].values))
    ranges = [{"name": str(n), "key": str(k), "low": fmt(float(lo)), "high": fmt(float(hi)),
               "units": str(u)} for n, k, lo, hi, u in zip(
                   ds["parameter"].values, ds["parameter_key"].values, ds["low"].values,
                   ds["high"].values, ds["parameter_units"].values)]
    names = ({str(n): str(ln) for n, ln in zip(ds["parameter"].values,
                                                ds["parameter_long_name"].values)}
             if "parameter_long_name" in ds.coords else {})
    return {"ranking": [{**r, "long_name": str(long_names[r["output"]])} for r in ranking(ds)],
            "long_names": names,
            "ranges": ranges, "n_cases": int(ds.attrs["n_cases"]),
            "base_samples": [int(n) for n in ds["base_samples"].values],
            "method": ds.attrs.get("method", ""),
            "figure": png_data_uri(sensitivity["figure"]) if sensitivity.get("figure") else None}


def workspace_context(workspace: dict | None) -> dict | None:
    """The workspace chapter (plain data): the grid, what was masked and why, the weakest pose
    (smallest translational stiffness) and the range of the first natural frequency."""
    if not workspace:
        return None
    ds = workspace["dataset"]
    ds = read_dataset(ds) if isinstance(ds, (str, os.PathLike)) else ds
    mask = ds["mask"].values
    reasons = ds.attrs.get("mask_reasons", "")
    counts = {int(k): int((mask == k).sum()) for k in np.unique(mask)}
    k_min = ds["min_translational_stiffness"]
    weakest = k_min.where(np.isfinite(k_min)).argmin(dim=["x", "y"])
    x, y = (float(ds[a].values[int(weakest[a])]) for a in ("x", "y"))
    f1 = ds["natural_frequency"].sel(mode=1)
    at = {"x": int(weakest["x"]), "y": int(weakest["y"])}
    return {"n_poses": int(mask.size), "analysed": counts.get(0, 0), "counts": counts,
            "reasons": reasons, "x_range": [float(ds.x.min()), float(ds.x.max())],
            "y_range": [float(ds.y.min()), float(ds.y.max())],
            "weakest": {"x": x, "y": y, "z": float(ds["z"].isel(at)),
                        "stiffness": format_quantity(float(k_min.isel(at)), "N/m"),
                        "f1": f"{float(f1.isel(at)):.1f} Hz"},
            "f1_range": [f"{float(f1.min()):.1f}", f"{float(f1.max()):.1f}"],
            "figure": png_data_uri(workspace["figure"]) if workspace.get("figure") else None}


def optimisation_context(optimisation: dict | None, base_case=None) -> dict | None:
    """The optimisation chapter (plain data): the problem, how many designs were evaluated
    and feasible, the Pareto front (at most 12 rows, evenly spread), the chosen design and its
    full case against the base case; None without an optimisation."""
    if not optimisation:
        return None
    ds = optimisation["dataset"]
    ds = read_dataset(ds) if isinstance(ds, (str, os.PathLike)) else ds
    variables = [{"name": name, "long_name": da.attrs.get("long_name", name),
                  "key": da.attrs["dotted_key"],
                  "domain": (da.attrs["choices"].replace(" ", ", ") if "choices" in da.attrs
                             else " – ".join(format_quantity(float(v), da.attrs.get("units", ""))
                                             for v in da.attrs["search_range"]))}
                 for name, da in ds.data_vars.items() if "dotted_key" in da.attrs]
    names = [v["name"] for v in variables]

    def row(k: int) -> dict:
        return {"variables": [str(ds[n].values[k]) if ds[n].dtype.kind in "US"
                              else format_quantity(float(ds[n].values[k]),
                                                   ds[n].attrs.get("units", ""))
                              for n in names],
                "mass": f"{float(ds['link_mass'].values[k]):.2f} kg",
                "error": format_quantity(float(ds["peak_displacement_error"].values[k]), "m"),
                "stress": format_quantity(float(ds["peak_stress"].values[k]), "Pa"),
                "allowable": format_quantity(float(ds["allowable_stress"].values[k]), "Pa"),
                "f1": f"{float(ds['lowest_first_frequency'].values[k]):.1f} Hz"}

    front = np.flatnonzero(ds["pareto"].values == 1)
    front = front[np.argsort(ds["link_mass"].values[front])]
    shown = front[np.unique(np.linspace(0, len(front) - 1, min(len(front), 12)).round()
                            .astype(int))] if len(front) else front
    k = int(ds.attrs["chosen_design"])
    out = {"variables": variables, "objectives": ds.attrs["objectives"].split(),
           "n_designs": int(ds.sizes["design"]), "n_feasible": int(ds["feasible"].sum()),
           "n_front": len(front), "method": ds.attrs.get("method", ""),
           "population": int(ds.attrs["population"]), "generations": int(ds.attrs["generations"]),
           "safety_factor": float(ds.attrs["safety_factor"]),
           "min_first_frequency": float(ds.attrs["min_first_frequency"]),
           "columns": [v["long_name"] for v in variables], "front": [row(int(i)) for i in shown],
           "chosen": row(k) if k >= 0 else None, "compare": None,
           "base_mass": (f"{float(ds.attrs['base_link_mass']):.2f} kg"
                         if "base_link_mass" in ds.attrs else None),
           "figure": png_data_uri(optimisation["figure"]) if optimisation.get("figure") else None}
    if k >= 0 and optimisation.get("optimum") is not None and base_case is not None:
        cases = [read_dataset(c) if isinstance(c, (str, os.PathLike)) else c
                 for c in (base_case, optimisation["optimum"])]
        out["compare"] = [{
            "label": label,
            "error": format_quantity(float(c["displacement_error_magnitude"].max()), "m"),
            "stress": format_quantity(float(c["peak_equivalent_stress"].max()), "Pa"),
            "f1": f"{float(c['natural_frequency'].isel(mode=0).min()):.1f} Hz"}
            for label, c in zip(("base case", "chosen design (full case)"), cases)]
    return out


def regime_context(ds, settings: dict) -> dict:
    """How slow the path is against the first natural frequency, and the static sag that the
    errors then follow (plain data, from the base case's dataset and settings)."""
    trajectory = settings["trajectory"]
    duration = float(trajectory["duration"])
    if trajectory["kind"] == "circle":
        path_frequency = float(trajectory["circle"]["angular_rate"]) / (2 * np.pi)
    else:
        path_frequency = 1.0 / duration
    f1 = ds["natural_frequency"].isel(mode=0).values
    error = ds["displacement_error_magnitude"].values
    return {"path_frequency": f"{path_frequency:.3g} Hz", "duration": f"{duration:g} s",
            "f1_min": f"{float(f1.min()):.1f} Hz", "f1_max": f"{float(f1.max()):.1f} Hz",
            "ratio": f"{path_frequency / float(f1.min()):.1e}",
            "periods": f"{duration * float(f1.min()):.0f}",
            "sag_start": format_quantity(float(error[0]), "m"),
            "error_mean": format_quantity(float(error.mean()), "m"),
            "error_max": format_quantity(float(error.max()), "m"),
            "initial_state": settings["integration"]["initial_state"]}


def readings_context(readings, meta: dict) -> list[dict] | None:
    """The claim × reading table (plain data): per claim, each reading's verdict and its
    checks' measurements, and the readings under which it is reproduced."""
    if not readings:
        return None
    if isinstance(readings, (str, os.PathLike)):
        readings = json.loads(Path(readings).read_text())
    if len(readings) < 2:
        return None          # the study's own reading alone: the claims table says it all
    descriptions = {name: r.get("description", "") for name, r in
                    (meta.get("readings") or {}).items()}
    names = list(readings)
    rows = []
    for k, claim in enumerate(readings[names[0]]):
        cells = [{"reading": n, "verdict": readings[n][k]["verdict"],
                  "checks": readings[n][k]["checks"], "reason": readings[n][k].get("reason", "")}
                 for n in names]
        rows.append({"number": claim["number"], "statement": claim["statement"],
                     "cells": cells,
                     "reproduced_under": [c["reading"] for c in cells
                                          if c["verdict"] == "reproduced"]})
    return {"names": names, "descriptions": descriptions, "rows": rows}


def build_context(meta: dict, base_case, table, claims: list[dict], figures: dict,
                  validation: dict | None = None, sensitivity: dict | None = None,
                  workspace: dict | None = None, optimisation: dict | None = None,
                  readings=None, modes: dict | None = None,
                  digests: dict[str, str] | None = None) -> dict:
    """Everything the template shows, as plain data (``validation``: see
    :func:`validation_context`; ``modes``: see :func:`modes_context`; ``digests``: the stages'
    :func:`~elastokin.provenance.source_digests`, read from the package when not given)."""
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
            float(abs(ds["displacement_error"]).max()), "m"),
        "max_stress": format_quantity(float(ds["peak_equivalent_stress"].max()), "Pa"),
        "max_stress_limb": str(ds["peak_equivalent_stress"].idxmax("limb").values),
        "f1_start": f"{float(ds['natural_frequency'].isel(modal_time=0, mode=0)):.1f} Hz",
        "f1_end": f"{float(ds['natural_frequency'].isel(modal_time=-1, mode=0)):.1f} Hz",
        "n_dof": int(ds.attrs.get("n_dof", 0)),
    }
    figure_list = []
    for name, info in meta["figures"].items():
        if name in figures:
            figure_list.append({**info, "name": name, "src": png_data_uri(figures[name])})
    verdicts = [c["verdict"] for c in claims]
    return {
        "title": meta["title"],
        "created": datetime.now(timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
        "versions": versions(),
        "digest": meta["digest"],
        "source_digests": {part: digest[:16] for part, digest in (
            digests or source_digests(REPORTED_STAGES)).items()
            if part in REPORTED_STAGES},
        "base_case_file": Path(meta["base_case_file"]).name,
        "overrides": meta.get("overrides") or {},
        "n_cases": meta["n_cases"],
        "chapters_left_out": [CHAPTER_TITLES[c] for c in meta.get("chapters_left_out", ())],
        "assumptions": ASSUMPTIONS,
        "configuration": configuration_rows(settings),
        "joints": joint_rows(settings),
        "materials": material_rows(sorted(materials)),
        "conventions": ds.attrs.get("conventions", ""),
        "sweeps": [{"name": n, **s, "n": len(s["cases"]),
                    "shown_values": "; ".join(f"{p['key']} = " + ", ".join(fmt(v) for v in p["values"])
                                        + (f" {p['units']}" if p["units"] else "")
                                        for p in s["parameters"]) or "— (the base case)"}
                   for n, s in meta["sweeps"].items()],
        "base": base,
        "figures": figure_list,
        "indicators": indicator_tables(table, meta),
        "claims": claims,
        "claim_options": meta["claim_options"],
        "summary": {v: verdicts.count(v) for v in ("reproduced", "not reproduced", "undecided",
                                                   "not tested")},
        "validation": validation_context(validation),
        "sensitivity": sensitivity_context(sensitivity),
        "workspace": workspace_context(workspace),
        "optimisation": optimisation_context(optimisation, ds),
        "regime": regime_context(ds, settings),
        "readings": readings_context(readings, meta),
        "modes": modes_context(modes),
    }


def render_html(context: dict, template: str | Path | None = None) -> str:
    """The report as one HTML document (``template``: a Jinja2 file, default the package's)."""
    import jinja2

    if template is None:
        text = resources.files(__package__).joinpath("templates", TEMPLATE).read_text()
    else:
        text = Path(template).read_text()
    env = jinja2.Environment(autoescape=jinja2.select_autoescape(default=True,
                                                                  default_for_string=True),
                             undefined=jinja2.StrictUndefined, trim_blocks=True,
                             lstrip_blocks=True)
    env.filters["breakable"] = breakable
    return env.from_string(text).render(**context)


def write_report(meta: dict, base_case, table, claims, figures: dict, html_path, pdf_path=None,
                 template=None, validation: dict | None = None,
                 sensitivity: dict | None = None,
                 workspace: dict | None = None,
                 optimisation: dict | None = None, readings=None,
                 modes: dict | None = None, model_variants=None,
                 digests: dict[str, str] | None = None) -> dict[str, Path]:
    """Write the report as HTML (and PDF).

    Parameters
    ----------
    meta
        :func:`elastokin.study.spec.study_meta` of the study.
    base_case
        The base case dataset or its path.
    table
        The indicator table or its CSV path.
    claims
        Claim results: a JSON path (written by the workflow), a list of dicts or of
        :class:`~elastokin.study.checks.ClaimResult`.
    figures
        ``{figure name: PNG path}``.
    validation
        The validation chapter's datasets and figures (:func:`validation_context`); without
        it the report has no validation chapter.
    modes
        The base case's modes dataset and its figure (:func:`modes_context`); without it the
        report has no section on the robot's modes.
    model_variants
        The model-variant table or its CSV path; without it the report has no model-variant
        section.
    digests
        ``{stage: source digest}`` of at least :data:`REPORTED_STAGES`
        (:func:`~elastokin.provenance.source_digests`), when the caller has them (the
        workflow does, so that the report shows the digests its jobs ran with); else read
        here.
    """
    if isinstance(claims, (str, os.PathLike)):
        claims = json.loads(Path(claims).read_text())
    claims = [c if isinstance(c, dict) else c.as_dict() for c in claims]
    context = build_context(meta, base_case, table, claims, figures, validation, sensitivity,
                            workspace, optimisation, readings, modes, digests)
    # the model-variant section (model_variants: the CSV of elastokin.solve.variants)
    context["model_variants"] = model_variants_context(model_variants)
    html = render_html(context, template)
    out = {"html": atomic_write(Path(html_path), lambda tmp: Path(tmp).write_text(html))}
    if pdf_path is not None:
        out["pdf"] = write_pdf(html, pdf_path)
    return out

