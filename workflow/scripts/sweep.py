"""Adapter of rule sweep: concatenate a sweep's case datasets along its parameters and write the
dataset and its trend indicators."""

from elastokin.io.log import logged
from elastokin.io.netcdf import write_dataset
from elastokin.io.tables import write_table
from elastokin.study.indicators import indicator_table
from elastokin.study.spec import Sweep
from elastokin.study.sweeps import combine_sweep

smk = snakemake  # noqa: F821 (injected by Snakemake)

with logged(smk.log[0]):
    sweep = Sweep.from_dict(smk.params.sweep)
    ds = combine_sweep(list(smk.input), sweep, smk.params.histories_max_cases)
    write_dataset(ds, smk.output.dataset)
    print(f"sweep {sweep.name!r}: {len(sweep.cases)} cases, dims {dict(ds.sizes)}")
    table = indicator_table(ds, sweep.name)
    write_table(table, smk.output.indicators)
    print(f"{len(table)} indicator rows")
