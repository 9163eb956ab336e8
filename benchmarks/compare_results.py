"""Compare two results/ trees of the study: are the outputs of a code change the same?

    python benchmarks/compare_results.py OLD_RESULTS NEW_RESULTS

Datasets (``*.nc``) are compared with ``xarray.testing.assert_identical`` after dropping the
attributes that record when (``created``) and with which source a file was made; tables
(CSV, JSON) and figures (PNG, SVG) byte for byte, the SVG files after numbering their clip-path
and marker ids in order of appearance (matplotlib draws them at random unless ``svg.hashsalt``
is set). The report (HTML, PDF) and the logs are left
out: they carry the time of the run and the source digests. Exit status 1 when anything differs.

With ``--atol A`` the datasets' numbers may differ by A relative to each variable's largest
magnitude (round-off of a changed summation order) and the tables' by as much relative to
each value.

With ``--values-only`` the datasets' attributes are left out and a dataset of the layout before
the CF-1.10 datasets (each platform error one variable over ``component`` x, y, z, rx, ry, rz
in mixed units) is first split as the datasets are now (the translation over ``axis`` x, y, z,
the rotation in its own variable, :data:`elastokin.quantities.ROTATION`): a change of the
layout and the metadata then shows whether the numbers stayed the same.
"""

from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path

import numpy as np
import xarray as xr

from elastokin.io.netcdf import read_dataset
from elastokin.quantities import AXES, ROTATION

VOLATILE_ATTRS = ("created", "history")
SKIP = ("logs", "report", ".cache")


def _strip(ds: xr.Dataset) -> xr.Dataset:
    for name in VOLATILE_ATTRS:
        ds.attrs.pop(name, None)
    return ds


_CLIP_ID = re.compile(rb"\b[mp][0-9a-f]{10}\b")


def _svg(data: bytes) -> bytes:
    ids: dict[bytes, bytes] = {}
    return _CLIP_ID.sub(lambda m: ids.setdefault(m.group(0), b"clip%d" % len(ids)), data)


def _attrs_close(a: dict, b: dict, atol: float, where: str) -> None:
    assert set(a) == set(b), f"{where}: different attributes"
    for key, value in a.items():
        x, y = np.asarray(value), np.asarray(b[key])
        if np.issubdtype(x.dtype, np.number) and np.issubdtype(y.dtype, np.number):
            scale = float(np.abs(x).max()) if x.size else 0.0
            # a residual attribute of round-off size (1e-17) is compared on the scale of 1
            assert np.allclose(x, y, rtol=0, atol=atol * max(scale, 1e-3)), f"{where}.{key}"
        else:
            assert value == b[key], f"{where}.{key}"


def _split_components(ds: xr.Dataset) -> xr.Dataset:
    """A dataset of the layout before the CF-1.10 datasets in today's layout (values only)."""
    if "component" not in ds.dims:
        return ds
    pairs = {**ROTATION, "static_displacement": "static_rotation"}
    for name, rotation in pairs.items():
        if name in ds and "component" in ds[name].dims:
            da = ds[name].drop_vars("component")
            parts = {name: da.isel(component=slice(0, 3)), rotation: da.isel(component=slice(3, 6))}
            ds = ds.drop_vars(name).assign({
                k: v.rename(component="axis").assign_coords(axis=list(AXES))
                for k, v in parts.items()})
    if not any("component" in v.dims for n, v in ds.variables.items() if n != "component"):
        ds = ds.drop_vars("component")
    return ds


def _close(x: xr.Dataset, y: xr.Dataset, atol: float, attrs: bool = True) -> None:
    """assert_identical up to ``atol`` × max |variable| in the numbers (and, with ``attrs``
    false, whatever the attributes)."""
    if attrs:
        _attrs_close(x.attrs, y.attrs, atol, "attributes")
    assert set(x.variables) == set(y.variables), "different variables"
    for name in x.variables:
        a, b = x[name], y[name]
        assert a.dims == b.dims, f"{name}: dimensions"
        if attrs:
            _attrs_close(a.attrs, b.attrs, atol, name)
        if np.issubdtype(a.dtype, np.number):
            scale = float(np.nanmax(np.abs(a.values))) if a.size else 0.0
            np.testing.assert_allclose(a.values, b.values, rtol=0, atol=atol * max(scale, 1e-300),
                                       err_msg=name)
        else:
            assert (a.values == b.values).all(), name


def _tables_close(old: Path, new: Path, atol: float) -> bool:
    import pandas as pd

    a, b = pd.read_csv(old), pd.read_csv(new)
    if list(a.columns) != list(b.columns) or a.shape != b.shape:
        return False
    for column in a.columns:
        if pd.api.types.is_numeric_dtype(a[column]):
            if not np.allclose(a[column], b[column], rtol=atol, atol=0, equal_nan=True):
                return False
        elif not (a[column].fillna("") == b[column].fillna("")).all():
            return False
    return True


def compare(old: Path, new: Path, atol: float = 0.0, values_only: bool = False) -> list[str]:
    """The relative paths that differ or exist on one side only."""
    def files(root):
        return {p.relative_to(root) for p in root.rglob("*")
                if p.is_file() and p.relative_to(root).parts[0] not in SKIP}

    a, b = files(old), files(new)
    problems = [f"only in {old}: {p}" for p in sorted(a - b)]
    problems += [f"only in {new}: {p}" for p in sorted(b - a)]
    for rel in sorted(a & b):
        if rel.suffix == ".nc":
            x, y = _strip(read_dataset(old / rel)), _strip(read_dataset(new / rel))
            try:
                if values_only:
                    _close(_split_components(x), _split_components(y), atol, attrs=False)
                elif atol:
                    _close(x, y, atol)
                else:
                    xr.testing.assert_identical(x, y)
            except AssertionError as exc:
                problems.append(f"differs: {rel}: {str(exc).splitlines()[0]}")
        elif rel.suffix == ".svg":
            if _svg((old / rel).read_bytes()) != _svg((new / rel).read_bytes()):
                problems.append(f"differs: {rel}")
        elif atol and rel.suffix == ".csv":
            if not _tables_close(old / rel, new / rel, atol):
                problems.append(f"differs: {rel}")
        elif (old / rel).read_bytes() != (new / rel).read_bytes():
            problems.append(f"differs: {rel}")
    return problems


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("old", type=Path)
    parser.add_argument("new", type=Path)
    parser.add_argument("--atol", type=float, default=0.0,
                        help="relative tolerance of the numbers (default 0: identical)")
    parser.add_argument("--values-only", action="store_true",
                        help="datasets: the numbers only, in today's layout (see above)")
    args = parser.parse_args(argv)
    problems = compare(args.old, args.new, args.atol, args.values_only)
    n = sum(1 for p in args.old.rglob("*") if p.is_file()
            and p.relative_to(args.old).parts[0] not in SKIP)
    for p in problems:
        print(p)
    print(f"{n} files compared: {'identical' if not problems else f'{len(problems)} differ'}")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
