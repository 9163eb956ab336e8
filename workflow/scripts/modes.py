"""Adapter of rule modes_base: the base case's mode shapes and geometry at the rule's instants
(the dataset of ``elastokin modes -o``)."""

import time

from elastokin.io.log import logged
from elastokin.io.netcdf import write_dataset
from elastokin.model.config import build_case
from elastokin.solve.shapes import modes_dataset

smk = snakemake  # noqa: F821 (injected by Snakemake)

with logged(smk.log[0]):
    start = time.perf_counter()
    ds = modes_dataset(build_case(smk.params.settings), smk.params.time)
    write_dataset(ds, smk.output[0])
    first = ds["natural_frequency"].isel(modal_time=0).values
    print(f"{ds.sizes['mode']} modes at {ds.sizes['modal_time']} instant(s), {ds.attrs['n_dof']} "
          f"DOF, f = {', '.join(f'{f:.1f}' for f in first[:3])} ... Hz, "
          f"{time.perf_counter() - start:.1f} s")
