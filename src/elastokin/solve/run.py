"""One case from its configuration to its dataset: simulate, describe, write."""

from __future__ import annotations

import copy
import time
import warnings
from pathlib import Path

import xarray as xr

from ..errors import ConfigError
from ..io.atomic import check_output_path
from ..io.netcdf import write_dataset
from ..model.config import Case, build_case, load_case
from .case import simulate
from .dataset import to_dataset


def run(case: Case | str | Path, output: str | Path | None = None, progress=None) -> xr.Dataset:
    """Simulate ``case`` (a :class:`~elastokin.model.config.Case` or a path to its YAML file)
    and return its dataset; also write it atomically to ``output`` (netCDF) when given.

    ``progress``, when given, is called with the number of each completed time step.

    Raises
    ------
    OutputPathError
        ``output`` cannot take a file (checked before the work, so none is lost to it).
    """
    if output is not None:
        check_output_path(output, protect=[] if isinstance(case, Case) else [case],
                          option="output")
    if not isinstance(case, Case):
        case = load_case(case)
    ds = to_dataset(case, simulate(case, progress=progress))
    if output is not None:
        write_dataset(ds, output, case.output.compression)
    return ds


def summary(ds: xr.Dataset, seconds: float) -> str:
    """One line about a simulated case's dataset, for a job's log."""
    return (f"{ds.attrs['case']}: {ds.sizes['time'] - 1} steps, {ds.attrs['n_dof']} DOF, "
            f"{seconds:.2f} s; max |displacement error| "
            f"{float(ds.displacement_error_magnitude.max()) * 1e6:.3f} um, max equivalent "
            f"stress {float(ds.peak_equivalent_stress.max()) / 1e6:.3f} MPa")


def compile_kernels(settings: dict) -> tuple[float, list[str]]:
    """Load every compiled kernel of the solver, compiling it on first use, by simulating two
    steps of the case ``settings`` (plain data) and of the same case with the geometric
    stiffness; returns (seconds, notes on variants that could not be built).

    The workflow runs this once before its jobs start (``onstart`` in the Snakefile): jobs
    that start together would otherwise each compile the same kernels until one of them has
    written numba's cache (the default study's first run took 303 s against 229 s).
    """
    start = time.perf_counter()
    notes = []
    for model in ({}, {"geometric_stiffness": True}):
        variant = copy.deepcopy(settings)
        variant["trajectory"]["duration"] = 2 * variant["integration"]["time_step"]
        variant["modal"]["n_instants"] = 2
        variant["model"] = {**(variant.get("model") or {}), **model}
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")     # the case's own warnings: its job reports them
            try:
                case = build_case(variant)
            except ConfigError as exc:          # e.g. a quintic move longer than two steps
                notes.append(str(exc))
                continue
            simulate(case)
    return time.perf_counter() - start, notes

