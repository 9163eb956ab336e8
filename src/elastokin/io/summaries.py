"""Summaries: the small datasets of many cases in one netCDF file.

A step that needs every case of a large study (a sweep of a thousand cases, the balances of
the validation chapter) needs only each case's small dataset, its indicators. Opening a file
costs more than reading a small one (about 20 ms a case file, measured), so each chunk of cases
also writes the small datasets of its cases into one summary, and such a step opens one file a
chunk instead of one a case.

Layout of a summary (CF-1.10, written atomically by :func:`write_summary`):

- the datasets are stacked along the dimension :data:`SUMMARY_DIM` (``case``), whose
  coordinate holds the case names;
- the datasets with the first one's layout (:func:`layout`: the sizes of their dimensions,
  their coordinates and variables and the kinds of their dtypes) are in the root group; any
  others (cases of other path lengths, or of a model option with more indicators) in one
  group for each other layout, ``part2``, ``part3``, …;
- the coordinates of each dataset (``modal_time``, ``mode``, …) are stacked like its variables,
  so cases whose coordinate values differ keep their own (the attribute ``case_coordinates``
  of each part names them; the coordinate of a dimension ``d`` is stored as
  ``d__coordinate``);
- the global attributes of each case (its configuration, its balance figures) are the JSON text
  of the variable ``case_attributes``.

:func:`read_summaries` gives back each case's dataset as it was written, with its attributes
and its indexes.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import netCDF4
import numpy as np
import xarray as xr

from .atomic import atomic_write
from .netcdf import _cf_encoded, global_attributes, read_dataset

SUMMARY_DIM = "case"
"""The dimension along which a summary stacks its cases."""

_ATTRIBUTES = "case_attributes"
_COORDINATES = "case_coordinates"      # the part's attribute: which variables are coordinates
_COORDINATE_SUFFIX = "__coordinate"


def _plain(value):
    """An attribute as JSON can hold it (numpy scalars and arrays as Python numbers and lists)."""
    if isinstance(value, np.ndarray):
        return {"array": value.tolist()}
    if isinstance(value, np.generic):
        return value.item()
    return value


def _restored(value):
    """An attribute back from JSON as netCDF gives it: numbers as numpy scalars."""
    if isinstance(value, dict):
        return np.asarray(value["array"])
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return np.int64(value) if isinstance(value, int) else np.float64(value)
    return value


def layout(ds: xr.Dataset) -> tuple:
    """What datasets must share to be stacked by numpy: their coordinates' names, the sizes of
    their dimensions and each variable's name, dimensions and kind of dtype."""
    return (tuple(ds.coords), tuple(sorted(ds.sizes.items())),
            tuple((name, var.dims, var.dtype.kind) for name, var in ds.variables.items()))


def _stored(name: str, dims) -> str:
    """The name in a summary of a case's variable ``name``: a dimension's coordinate gets a
    suffix (stacked along ``case`` it is two-dimensional, and xarray indexes a variable named
    after its dimension)."""
    return f"{name}{_COORDINATE_SUFFIX}" if name in dims else name


def stacked_parts(datasets: dict[str, xr.Dataset]) -> list[xr.Dataset]:
    """The datasets (by case name) stacked along :data:`SUMMARY_DIM`, one dataset for each
    layout (dimension sizes, coordinates, variables), in the order the cases first come."""
    by_layout: dict[tuple, list[str]] = {}
    for name, ds in datasets.items():
        by_layout.setdefault(layout(ds), []).append(name)
    parts = []
    for (coords, *_), names in by_layout.items():
        group = [datasets[n] for n in names]
        first = group[0]
        variables = {
            _stored(v, first.dims): ((SUMMARY_DIM, *first[v].dims),
                                     np.stack([ds[v].values for ds in group]),
                                     first[v].attrs)      # units and names, shared
            for v in [*coords, *first.data_vars]}
        text = [json.dumps({k: _plain(v) for k, v in ds.attrs.items()}) for ds in group]
        variables[_ATTRIBUTES] = (SUMMARY_DIM, np.array(text, dtype=object),
                                  {"long_name": "global attributes of the case's dataset, "
                                                "as JSON"})
        parts.append(xr.Dataset(
            variables, coords={SUMMARY_DIM: (SUMMARY_DIM, np.array(names, dtype=object),
                                             {"long_name": "case name"})},
            attrs={_COORDINATES: " ".join(coords)}))
    return parts


def _of_case(stacked: xr.DataArray, k: int) -> xr.Variable:
    var = stacked.variable
    return xr.Variable(var.dims[1:], var.values[k], var.attrs)


def unstacked(part: xr.Dataset) -> dict[str, xr.Dataset]:
    """The datasets of one stacked part (:func:`stacked_parts`), by case name."""
    coords = part.attrs.get(_COORDINATES, "").split()
    stored = {name: var for name, var in part.data_vars.items() if name != _ATTRIBUTES}
    dims = {d for var in stored.values() for d in var.dims}
    data = [v for v in stored if v.removesuffix(_COORDINATE_SUFFIX) not in coords]
    names = part[SUMMARY_DIM].values.tolist()
    texts = part[_ATTRIBUTES].values
    shared = all(_same_rows(stored[_stored(c, dims)].values) for c in coords)
    if shared and names:
        # the cases share their coordinates: each case is a shallow copy of the first with
        # its own data, a third of the time of a new dataset (whose constructor indexes the
        # dimension coordinates again)
        template = xr.Dataset({v: _of_case(stored[v], 0) for v in data},
                              coords={c: _of_case(stored[_stored(c, dims)], 0) for c in coords})
        values = {v: stored[v].values for v in data}
    out = {}
    for k, name in enumerate(names):
        attrs = {key: _restored(value) for key, value in json.loads(str(texts[k])).items()}
        if shared:
            ds = template.copy(deep=False, data={v: values[v][k] for v in data})
            ds.attrs = attrs
            out[str(name)] = ds
            continue
        out[str(name)] = xr.Dataset(
            {v: _of_case(stored[v], k) for v in data},
            coords={c: _of_case(stored[_stored(c, dims)], k) for c in coords}, attrs=attrs)
    return out


def _same_rows(values: np.ndarray) -> bool:
    """Whether every case (row) of a stacked coordinate holds the first one's values."""
    return bool((values == values[:1]).all())


def write_summary(datasets: dict[str, xr.Dataset], path: str | os.PathLike,
                  title: str) -> Path:
    """Write the datasets of several cases (by case name) into one summary at ``path``,
    atomically; ``title`` is the file's title (e.g. the chunk's name)."""
    parts = stacked_parts(datasets)
    header = global_attributes(title, f"{len(datasets)} case datasets stacked along "
                                      f"{SUMMARY_DIM!r}, in {len(parts)} part(s)")

    def write(tmp):
        for k, part in enumerate(parts, start=1):
            out, encoding = _cf_encoded(part.assign_attrs(header | part.attrs), "zlib")
            out.to_netcdf(tmp, mode="w" if k == 1 else "a", group=None if k == 1 else f"part{k}",
                          engine="netcdf4", encoding=encoding)

    return atomic_write(path, write)


def read_summaries(paths) -> dict[str, xr.Dataset]:
    """The datasets of every case of the summaries at ``paths``, by case name."""
    out: dict[str, xr.Dataset] = {}
    for path in paths:
        with netCDF4.Dataset(path) as root:
            groups = [None, *root.groups]
        for group in groups:
            out.update(unstacked(read_dataset(path, group=group)))
    return out
