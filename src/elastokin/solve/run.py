"""One case from its configuration to its dataset: simulate, describe, write."""

from __future__ import annotations

from pathlib import Path

import xarray as xr

from ..io.netcdf import write_dataset
from ..model.config import Case, load_case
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


def summary(ds: xr.Dataset, seconds: float) -> str:
    """One line about a simulated case's dataset, for a job's log."""
    return (f"{ds.attrs['case']}: {ds.sizes['time'] - 1} steps, {ds.attrs['n_dof']} DOF, "
            f"{seconds:.2f} s; max |displacement error| "
            f"{float(ds.displacement_error_magnitude.max()) * 1e6:.3f} um, max equivalent "
            f"stress {float(ds.peak_equivalent_stress.max()) / 1e6:.3f} MPa")
