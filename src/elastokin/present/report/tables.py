"""The report's tables: what was modelled (configuration, joints, materials) and the trend
indicators of each sweep, as plain data for the template."""

from __future__ import annotations

import base64
import re
from pathlib import Path

import numpy as np

from ...model.config import build_case
from ...model.materials import builtin_materials
from ...quantities import ERROR_QUANTITIES, SHORT_LABEL, TRANSLATION_UNITS, si_scale


def png_data_uri(path) -> str:
    """The PNG file ``path`` as a data URI, so the HTML report is one self-contained file."""
    data = Path(path).read_bytes()
    return "data:image/png;base64," + base64.b64encode(data).decode("ascii")


_SEPARATOR = re.compile(r"(_+|-+)(?=.)")


def breakable(name: str):
    """A case name (one long token such as ``platform_mass-26.28__section_radius-0.016``),
    HTML-escaped, with a line-break opportunity (``<wbr>``) after each separator of its parts
    (``_`` or ``__``, ``-``), so a narrow column breaks it there and not inside a word or a
    number. WeasyPrint's table layout then sizes the column by those parts; breaking the name
    at any character (CSS ``overflow-wrap: anywhere``) made it measure the name character by
    character, a second of the default study's report."""
    from markupsafe import Markup, escape

    # escaping makes entities of <, >, &, ' and ", none of which holds a separator
    return Markup(_SEPARATOR.sub(r"\1<wbr>", str(escape(name))))


def fmt(value, digits=4) -> str:
    """A number (or a sequence of numbers) to ``digits`` significant digits."""
    if isinstance(value, float):
        return f"{value:.{digits}g}"
    if isinstance(value, (list, tuple)):
        return "(" + ", ".join(fmt(v, digits) for v in value) + ")"
    return str(value)


TRAJECTORY_UNITS = {"center": "m", "radius": "m", "angular_rate": "rad/s", "phase": "rad",
                    "orientation": "rad (α, β, γ)", "position": "m", "start_position": "m",
                    "end_position": "m", "start_orientation": "rad (α, β, γ)",
                    "end_orientation": "rad (α, β, γ)"}
"""Units of the trajectory parameters shown in the report's configuration table."""


def configuration_rows(settings: dict) -> list[tuple[str, str, str]]:
    """(quantity, value, units) rows describing the case ``settings`` (plain data)."""
    case = build_case(settings)
    mech = case.mechanism
    traj = case.trajectory
    rows = [
        ("oscillating rod (cylinder) length l_o", fmt(mech.cylinder_length), "m"),
        ("expansion link length l_e", fmt(mech.link_length), "m"),
        ("admissible limb length", f"{fmt(mech.min_length)} – {fmt(mech.max_length)}", "m"),
        ("link section", f"solid circle, r = {fmt(mech.section.radius * 1e3)} mm", ""),
        ("link material", (f"{mech.link_material.name}: ρ = {fmt(mech.link_material.density)} "
                          f"kg/m³, E = {fmt(mech.link_material.youngs_modulus / 1e9)} GPa, "
                          f"G = {fmt(mech.link_material.shear_modulus / 1e9)} GPa"), ""),
        ("platform", f"{mech.platform.material.name}, rigid", ""),
        ("platform mass", fmt(mech.platform.mass), "kg"),
        ("platform inertia (principal, platform frame)",
         fmt([float(v) for v in np.linalg.eigvalsh(mech.platform.inertia)]), "kg m²"),
        ("gravity", fmt([float(g) for g in mech.gravity]), "m/s²"),
        ("trajectory", f"{traj.kind}, duration {fmt(traj.duration)} s", ""),
    ]
    for key, value in traj.parameters.items():
        rows.append((f"trajectory {key.replace('_', ' ')}", fmt(value),
                     TRAJECTORY_UNITS.get(key, "—")))
    d, i = case.discretization, case.integration
    rows += [
        ("beam element", (f"{d.element}, {d.elements_per_link} per link, "
                         f"{d.stations_per_element} stress stations per element"), ""),
        ("time integration", (f"Newmark β = {fmt(i.beta)}, γ = {fmt(i.gamma)}, Δt = "
                             f"{fmt(i.time_step)} s ({i.n_steps(traj.duration)} steps), initial "
                             f"state {i.initial_state}"), ""),
        ("damping", "Rayleigh, ratios " + fmt(list(case.damping.ratios)) + " at "
                    + ("the first two natural frequencies at t = 0" if
                       case.damping.frequencies is None else
                       fmt(list(case.damping.frequencies)) + " Hz"), ""),
        ("modal analysis", f"{case.modal.n_modes} modes at {case.modal.n_instants} instants", ""),
        ("stress formula", case.stress_formula, ""),
    ]
    # a row whose value is a description, not a number, says so in its units column
    return [(q, v, u or "— (text)") for q, v, u in rows]


def joint_rows(settings: dict) -> list[dict]:
    return [{"name": limb["name"], "joint": limb["base_joint"],
             "base_point": fmt(limb["base_point"]),
             "platform_point": fmt(limb["platform_point"]),
             "axis": fmt(limb["revolute_axis"]) if "revolute_axis" in limb else "—"}
            for limb in settings["mechanism"]["limbs"]]


def material_rows(names) -> list[dict]:
    known = builtin_materials()
    return [{"name": n, "density": fmt(known[n].density), "E": fmt(known[n].youngs_modulus / 1e9),
             "G": fmt(known[n].shear_modulus / 1e9), "nu": fmt(known[n].poisson_ratio),
             "source": known[n].source} for n in names if n in known]


#: A report table lists at most this many cases; a longer one is summarised (the tables and
#: datasets of ``results/`` keep every case). A table of a thousand cases is forty pages that
#: no one reads, and WeasyPrint takes seconds a hundred rows to lay it out.
TABLE_CASES = 30


def _wide_table(rows, params: list[str], labels: dict, columns) -> dict:
    """One table: a row per case, the parameter values then one column per indicator; over
    :data:`TABLE_CASES` cases, three rows instead: the smallest, median and largest value of
    each column over the cases (``summary``: the number of cases).

    ``columns``: (header, quantity, statistic, limb, units); values shown with an SI prefix
    chosen per column (fractions in %).
    """
    # one lookup (case, quantity, statistic, limb) -> value instead of a filter per cell
    # (as lists: iterating pandas' string columns costs a third of a second a thousand cases)
    keys = [rows[c].tolist() for c in ("case", "quantity", "statistic", "limb")]
    value = dict(zip(zip(*keys), rows["value"].to_numpy(float).tolist()))
    cases = list(dict.fromkeys(keys[0]))
    scales = {}
    for header, q, s, lb, units in columns:
        v = [abs(value[c, q, s, lb]) for c in cases if (c, q, s, lb) in value]
        peak = max(v) if v else 0.0
        scales[header] = (100.0, "%") if units == "1" else si_scale(peak, units)
    head = [*(labels[p] for p in params)] or ["case"]
    head += [
        f"{h} ({scales[h][1].replace('^2', '²')})" if scales[h][1] else h for h, *_ in columns]
    if len(cases) > TABLE_CASES:
        body = []
        for name, reduce in (("smallest", np.min), ("median", np.median), ("largest", np.max)):
            cells = [name] + [""] * (max(len(params), 1) - 1)
            for header, q, s, lb, _units in columns:
                v = [value[c, q, s, lb] for c in cases if (c, q, s, lb) in value]
                cells.append(f"{reduce(v) * scales[header][0]:.4g}" if v else "")
            body.append({"case": name, "cells": cells})
        return {"head": head, "rows": body, "summary": len(cases)}
    first_rows = rows.drop_duplicates("case").set_index("case")
    body = []
    for case in cases:
        first = first_rows.loc[case]
        cells = [fmt(first[p]) if p in first else "" for p in params] or [case]
        for header, q, s, lb, _units in columns:
            key = (case, q, s, lb)
            cells.append(f"{value[key] * scales[header][0]:.4g}" if key in value else "")
        body.append({"case": case, "cells": cells})
    return {"head": head, "rows": body, "summary": 0}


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
        err_cols = [(f"{s} {SHORT_LABEL[q]}", q, s, "", TRANSLATION_UNITS[q])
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
