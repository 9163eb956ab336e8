"""One case from its configuration to its dataset: simulate, describe, write."""

from __future__ import annotations

import time
from pathlib import Path

import xarray as xr

from ..io.netcdf import write_dataset
from ..model.config import Case, build_case, load_case
from .case import simulate
from .dataset import to_dataset


def run(case: Case | str | Path, output: str | Path | None = None, progress=None) -> xr.Dataset:
    """Simulate ``case`` (a :class:`~elastokin.model.config.Case` or a path to its YAML file)
    and return its dataset; also write it atomically to ``output`` (netCDF) when given.

    ``progress``, when given, is called with the number of each completed time step.
    """
    if not isinstance(case, Case):
        case = load_case(case)
    ds = to_dataset(case, simulate(case, progress=progress))
    if output is not None:
        write_dataset(ds, output)
    return ds


def run_case(settings: dict, output: str | Path) -> Path:
    """Simulate one case given its settings (plain data) and write its dataset to ``output``;
    print a one-line summary (a workflow job's log)."""
    start = time.perf_counter()
    case = build_case(settings)
    ds = run(case, output)
    print(f"{case.name}: {ds.sizes['time'] - 1} steps, {ds.attrs['n_dof']} DOF, "
          f"{time.perf_counter() - start:.2f} s; max |displacement error| "
          f"{float(abs(ds.displacement_error.isel(component=slice(0, 3))).max()) * 1e6:.3f} um, "
          f"max equivalent stress {float(ds.peak_equivalent_stress.max()) / 1e6:.3f} MPa -> "
          f"{output}")
    return Path(output)
