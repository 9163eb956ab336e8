"""The report's model-variant section: the table of ``results/tables/model_variants.csv``
(written by :func:`elastokin.solve.variants.model_variants`) as formatted rows."""

from __future__ import annotations

import os

import pandas as pd

from ...quantities import format_quantity

#: What each variant of the table is, in words.
DESCRIPTIONS = {
    "default": "the paper's model (no option)",
    "geometric_stiffness": "geometric stiffness of the links from their axial force of the "
                           "nominal loads (docs/model.md §7.3)",
    "default_hermite3": "the paper's model with the 12-DOF hermite3 element",
    "shear_deformation": "Timoshenko links: shear strain and rotary inertia of bending, "
                         "hermite3 (docs/model.md §4.6); change against default_hermite3",
    "joint_stiffness": "compliant joints: springs at the clamp (N/m, N·m/rad) and at the "
                       "spherical joint (N/m) of an ordinary rod guide and ball joint, assumed "
                       "(docs/model.md §4.7)",
}


def model_variants_context(table) -> list[dict] | None:
    """Rows of the model-variant table for the template, or None without a table."""
    if table is None:
        return None
    if isinstance(table, (str, os.PathLike)):
        table = pd.read_csv(table)
    rows = []
    for r in table.to_dict("records"):
        rows.append({
            "variant": r["variant"],
            "description": DESCRIPTIONS.get(r["variant"], ""),
            "setting": r.get("setting") if isinstance(r.get("setting"), str) else "",
            "reference": (r.get("reference") if isinstance(r.get("reference"), str)
                          and r.get("reference") else "—"),
            "f1": f"{r['f1_min_hz']:.6g} Hz",
            "f1_change": f"{r['f1_min_change']:+.2e}",
            "displacement": format_quantity(r["peak_displacement_m"], "m"),
            "displacement_change": f"{r['peak_displacement_change']:+.2e}",
            "stress": format_quantity(r["peak_stress_pa"], "Pa"),
            "stress_change": f"{r['peak_stress_change']:+.2e}",
            "seconds": f"{r['seconds']:.2f} s",
        })
    return rows
