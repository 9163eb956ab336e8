"""Sweeps: the case datasets of a sweep concatenated along its parameters.

:func:`combine_sweep` concatenates the case datasets of a sweep along its parameters (plain
coordinates, no MultiIndex, so the result writes to netCDF).
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from ..errors import ConfigError
from ..io.netcdf import global_attributes, read_dataset
from ..io.summaries import layout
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
    for name in sweep.keys:
        if name in datasets[0].variables or name in datasets[0].dims:
            raise ConfigError(f"sweeps.{sweep.name}: the parameter name {name!r} is already a "
                              "variable of the case datasets; expected another name (the "
                              "'name' of its values)")
    # each case's name and properties, coordinates of the sweep
    extras = []
    for name, ds in zip(sweep.cases, datasets):
        extra = {"case": xr.Variable((), name, {"long_name": "case name"})}
        for attr, (units, long_name) in CASE_PROPERTIES.items():
            if attr in ds.attrs and attr not in sweep.keys:
                extra[attr] = xr.Variable((), ds.attrs[attr], {
                    "long_name": long_name, **({"units": units} if units else {})})
        extras.append(extra)
    attrs = {**global_attributes(f"elastokin KED sweep {sweep.name!r}",
                                 f"sweep {sweep.name!r} of {len(datasets)} cases combined"),
             "sweep": sweep.name, "sweep_description": sweep.description,
             "sweep_mode": sweep.mode, "sweep_parameters": json.dumps(sweep.keys),
             "sweep_histories": (f"in the case datasets only (more than {histories_max_cases} "
                                 "cases: indicators and modal histories here)" if too_many
                                 else "as the case datasets store them"),
             "base_case": BASE}
    if not sweep.parameters:
        out = datasets[0].assign_coords(extras[0])
        out.attrs.update(attrs)
        return out

    def coord(p: Parameter, values):
        meta = {"long_name": p.long_name, "case_key": p.key, **({"units": p.units}
                                                                  if p.units else {})}
        arr = np.asarray(values, dtype=float if p.numeric else str)
        return arr, meta

    out = stacked_alike(datasets, sweep.dims, sweep.shape, extras)
    if out is None:
        out = _combined_nested([ds.assign_coords(extra) for ds, extra in zip(datasets, extras)],
                               sweep.dims, sweep.shape)
    for p in sweep.parameters:
        # zip: every parameter along the first one's dimension
        arr, meta = coord(p, p.values)
        out = out.assign_coords({p.name: (sweep.dims[0] if sweep.mode == "zip" else p.name,
                                          arr, meta)})
    for attr in ("case", "configuration", *CASE_PROPERTIES):
        out.attrs.pop(attr, None)
    # the cases' global attributes (CF's among them) that all cases share, then the sweep's
    out.attrs.update(attrs)
    return out


def _combined_nested(datasets, dims, shape) -> xr.Dataset:
    """The datasets (C order over ``shape``) combined along ``dims`` by xarray: the outer join
    of their indexes, the coordinates that differ and every data variable concatenated, the
    attributes that conflict dropped (along one dimension, the ``concat`` that
    ``combine_nested`` would call)."""
    options = {"join": "outer", "combine_attrs": "drop_conflicts", "coords": "different",
               "compat": "equals"}
    if len(dims) == 1:
        return xr.concat(list(datasets), dim=dims[0], **options)
    nested: Any = list(datasets)
    for n in reversed(shape[1:]):
        nested = [nested[i:i + n] for i in range(0, len(nested), n)]
    return xr.combine_nested(nested, concat_dim=list(dims), **options)


def _same(a, b) -> bool:
    """Whether two attribute values agree (NaN agreeing with NaN, as in xarray)."""
    try:
        if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
            a, b = np.asarray(a), np.asarray(b)
            return bool(np.array_equal(a, b, equal_nan=a.dtype.kind == b.dtype.kind == "f"))
        if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
            return True
        return bool(a == b)
    except (TypeError, ValueError):
        return False


def _without_conflicts(attrs) -> dict:
    """xarray's ``combine_attrs="drop_conflicts"``: every key, but none whose values differ."""
    out, dropped = {}, set()
    for a in attrs:
        for key, value in a.items():
            if key in dropped:
                continue
            if key not in out:
                out[key] = value
            elif not _same(out[key], value):
                del out[key]
                dropped.add(key)
    return out


def _nested_attrs(attrs: list[dict], shape) -> dict:
    """The attributes that combining along each dimension in turn keeps (outermost first)."""
    grid = np.empty(len(attrs), dtype=object)
    grid[:] = attrs
    grid = grid.reshape(shape)
    while grid.ndim:
        rest = grid.shape[1:]
        flat = grid.reshape(grid.shape[0], -1)
        reduced = np.empty(flat.shape[1], dtype=object)
        reduced[:] = [_without_conflicts(flat[:, j]) for j in range(flat.shape[1])]
        grid = reduced.reshape(rest)
    return grid.item()


def _varies(values: np.ndarray, axis: int) -> bool | None:
    """Whether the values differ along ``axis`` in every slice (True), in none (False) or in
    some only (None)."""
    first = values.take([0], axis=axis)
    equal = values == first
    if values.dtype.kind == "f":
        equal |= np.isnan(values) & np.isnan(first)
    if equal.ndim == 0:
        return False
    per_slice = equal.all(axis=axis)
    if per_slice.all():
        return False
    return True if not per_slice.any() else None


def stacked_alike(datasets, dims, shape, extras=None) -> xr.Dataset | None:
    """:func:`_combined_nested` of datasets that share their layout (variables, dimensions,
    sizes) and their indexes, each with the coordinates ``extras`` (a dict of variables a
    dataset) assigned, stacked by numpy: the same dataset, without the alignment and
    comparisons that xarray makes for every dataset (5 s for a thousand cases of indicators,
    against half a second). None where the datasets are not alike: xarray combines them then.

    As xarray does it, the combination goes along ``dims`` in turn, the outermost first, each
    new dimension in front: every data variable gains all of them (the last first), a
    coordinate those along which its values differ; the indexes stay once; of the attributes,
    those without conflicts remain.
    """
    extras = extras or [{}] * len(datasets)
    first, extra = datasets[0], extras[0]

    def alike(ds, ex) -> tuple:
        return layout(ds), [(k, v.dims, v.dtype.kind) for k, v in ex.items()]

    reference = alike(first, extra)
    indexes = list(first.xindexes)
    for ds, ex in zip(datasets[1:], extras[1:]):
        if alike(ds, ex) != reference or not all(
                ds.variables[name].equals(first.variables[name]) for name in indexes):
            return None
    shape = tuple(shape)
    variables = {}
    of_case = [{**ds.variables, **ex} for ds, ex in zip(datasets, extras)]
    for name, var in of_case[0].items():
        each = [variables_k[name] for variables_k in of_case]
        attrs = _nested_attrs([v.attrs for v in each], shape)
        if name in indexes:
            variables[name] = xr.Variable(var.dims, var.values, attrs, var.encoding)
            continue
        values = np.stack([v.values for v in each]).reshape(*shape, *var.shape)
        axes = list(range(len(shape)))
        if name not in first.data_vars:
            varies = [_varies(values, k) for k in axes]
            if None in varies:
                return None
            values = values[tuple(slice(None) if v else 0 for v in varies)
                            + (slice(None),) * var.ndim]
            axes = [k for k in axes if varies[k]]
        kept = list(range(len(axes)))
        values = np.moveaxis(values, kept, kept[::-1])
        variables[name] = xr.Variable((*(dims[k] for k in reversed(axes)), *var.dims),
                                      values, attrs, var.encoding)
    coords = {name: variables.pop(name) for name in [*first.coords, *extra]}
    return xr.Dataset(variables, coords=coords,
                      attrs=_nested_attrs([ds.attrs for ds in datasets], shape))
