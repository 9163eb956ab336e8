"""Adapter of rule workspace_map: the workspace map of the base case over the study's grid."""

import time

from elastokin.io.log import logged
from elastokin.io.netcdf import write_dataset
from elastokin.model.config import build_case
from elastokin.solve.workspace import workspace_map_parallel

smk = snakemake  # noqa: F821 (injected by Snakemake)

with logged(smk.log[0]):
    start = time.perf_counter()
    grid = smk.params.grid
    ds = workspace_map_parallel(build_case(smk.params.settings), grid["x"], grid["y"],
                                orientation=grid.get("orientation"), n_modes=grid["n_modes"],
                                n_jobs=smk.threads)
    write_dataset(ds, smk.output[0])
    n = ds.sizes["x"] * ds.sizes["y"]
    print(f"{n} poses, {int((ds.mask == 0).sum())} analysed, "
          f"{time.perf_counter() - start:.1f} s")
