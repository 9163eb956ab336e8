"""Sweeps: the case datasets of a sweep concatenated along its parameters.

:func:`combine_sweep` concatenates the case datasets of a sweep along its parameters (plain
coordinates, no MultiIndex, so the result writes to netCDF).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from ..io.netcdf import global_attributes, read_dataset
from .indicators import case_indicators, indicator_sources
from .spec import BASE, CASE_PROPERTIES, Parameter, Sweep


def combine_sweep(datasets, sweep: Sweep, histories_max_cases: int | None = None):
    """Concatenate the case datasets of ``sweep`` (in the order of ``sweep.cases``; datasets or
    paths) along its parameters.

    Each parameter becomes a coordinate with ``units`` and ``long_name``: a dimension coordinate
    of its own (``product``), or along the first parameter's dimension (``parameters`` varied
    together). The case names and the cases' platform mass, link radius and materials are
    coordinates along the same dimensions. No MultiIndex, so the result writes to netCDF. The
    global attributes are those the cases share, with the sweep's own ``title``, ``history``
    and ``created`` (:func:`elastokin.io.netcdf.global_attributes`) and its description.

    A sweep of more than ``histories_max_cases`` cases (None: no limit) keeps the cases'
    indicators and modal histories only, as a study that stores indicators does
    (:func:`elastokin.study.indicators.case_indicators`); its case datasets keep the rest.
    """
    too_many = histories_max_cases is not None and len(datasets) > histories_max_cases
    # a sweep of indicators reads of each case only what its indicators need
    datasets = [read_dataset(d, indicator_sources if too_many else None)
                if isinstance(d, (str, Path)) else d for d in datasets]
    if too_many or any(ds.attrs.get("store") == "indicators" for ds in datasets):
        # a study that stores indicators only: the base case's histories are reduced alike
        datasets = [ds if ds.attrs.get("store") == "indicators" else case_indicators(ds)
                    for ds in datasets]
    if len(datasets) != len(sweep.cases):
        raise ValueError(f"sweep {sweep.name!r}: expected {len(sweep.cases)} datasets, got "
                         f"{len(datasets)}")
    prepared = []
    for name, ds in zip(sweep.cases, datasets):
        extra = {"case": ((), name, {"long_name": "case name"})}
        for attr, (units, long_name) in CASE_PROPERTIES.items():
            if attr in ds.attrs and attr not in sweep.keys:
                extra[attr] = ((), ds.attrs[attr], {"long_name": long_name,
                                                     **({"units": units} if units else {})})
        prepared.append(ds.assign_coords(extra))
    attrs = {**global_attributes(f"elastokin KED sweep {sweep.name!r}",
                                 f"sweep {sweep.name!r} of {len(datasets)} cases combined"),
             "sweep": sweep.name, "sweep_description": sweep.description,
             "sweep_mode": sweep.mode, "sweep_parameters": json.dumps(sweep.keys),
             "sweep_histories": (f"in the case datasets only (more than {histories_max_cases} "
                                 "cases: indicators and modal histories here)" if too_many
                                 else "as the case datasets store them"),
             "base_case": BASE}
    if not sweep.parameters:
        out = prepared[0].copy()
        out.attrs.update(attrs)
        return out

    def coord(p: Parameter, values):
        meta = {"long_name": p.long_name, "case_key": p.key, **({"units": p.units}
                                                                  if p.units else {})}
        arr = np.asarray(values, dtype=float if p.numeric else str)
        return arr, meta

    if sweep.mode == "zip":
        dim = sweep.dims[0]
        out = xr.concat(prepared, dim=dim, join="outer", combine_attrs="drop_conflicts",
                        coords="different", compat="equals")
        for p in sweep.parameters:
            arr, meta = coord(p, p.values)
            out = out.assign_coords({p.name: (dim, arr, meta)})
    else:
        nested: Any = prepared
        for n in reversed(sweep.shape[1:]):
            nested = [nested[i:i + n] for i in range(0, len(nested), n)]
        out = xr.combine_nested(nested, concat_dim=list(sweep.dims), join="outer",
                                combine_attrs="drop_conflicts", coords="different",
                                compat="equals")
        for p in sweep.parameters:
            arr, meta = coord(p, p.values)
            out = out.assign_coords({p.name: (p.name, arr, meta)})
    for attr in ("case", "configuration", *CASE_PROPERTIES):
        out.attrs.pop(attr, None)
    # the cases' global attributes (CF's among them) that all cases share, then the sweep's
    out.attrs.update(attrs)
    return out
