"""netCDF files of the datasets: written atomically, read fully into memory."""

from __future__ import annotations

import os
from pathlib import Path

import xarray as xr

from .atomic import atomic_write


def write_dataset(ds: xr.Dataset, path: str | os.PathLike) -> Path:
    """Write ``ds`` to netCDF at ``path`` atomically: a crash never leaves a partial file there."""
    return atomic_write(path, lambda tmp: ds.to_netcdf(tmp, engine="netcdf4"))


def read_dataset(path: str | os.PathLike) -> xr.Dataset:
    """Read a dataset fully into memory (the file is closed on return)."""
    with xr.open_dataset(path, engine="netcdf4") as ds:
        return ds.load()
