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
from ...provenance import source_digest, versions
from ...quantities import format_quantity
from .tables import (
    configuration_rows,
    fmt,
    indicator_tables,
    joint_rows,
    material_rows,
    png_data_uri,
)
from .validation import validation_context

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
    return {"ranking": [{**r, "long_name": str(long_names[r["output"]])} for r in ranking(ds)],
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


def build_context(meta: dict, base_case, table, claims: list[dict], figures: dict,
                  validation: dict | None = None, sensitivity: dict | None = None,
                  workspace: dict | None = None) -> dict:
    """Everything the template shows, as plain data (``validation``: see
    :func:`validation_context`)."""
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
                    "shown_values": "; ".join(f"{p['key']} = " + ", ".join(fmt(v) for v in p["values"])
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
        "sensitivity": sensitivity_context(sensitivity),
        "workspace": workspace_context(workspace),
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
    return env.from_string(text).render(**context)


def write_pdf(html: str, path) -> Path:
    """Render ``html`` to a PDF with WeasyPrint."""
    import logging

    import weasyprint

    logging.getLogger("weasyprint").setLevel(logging.ERROR)
    logging.getLogger("fontTools").setLevel(logging.ERROR)
    return atomic_write(path, lambda tmp: weasyprint.HTML(string=html).write_pdf(tmp))


def write_report(meta: dict, base_case, table, claims, figures: dict, html_path, pdf_path=None,
                 template=None, validation: dict | None = None,
                 sensitivity: dict | None = None,
                 workspace: dict | None = None) -> dict[str, Path]:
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
    """
    if isinstance(claims, (str, os.PathLike)):
        claims = json.loads(Path(claims).read_text())
    claims = [c if isinstance(c, dict) else c.as_dict() for c in claims]
    html = render_html(build_context(meta, base_case, table, claims, figures, validation,
                                     sensitivity, workspace), template)
    out = {"html": atomic_write(Path(html_path), lambda tmp: Path(tmp).write_text(html))}
    if pdf_path is not None:
        out["pdf"] = write_pdf(html, pdf_path)
    return out

