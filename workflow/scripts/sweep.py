"""Adapter of rule sweep: concatenate a sweep's case datasets along its parameters and write the
dataset and its trend indicators."""

from elastokin.dataset import write_dataset
from elastokin.study import Sweep, combine_sweep, indicator_table, logged, write_table

smk = snakemake  # noqa: F821 (injected by Snakemake)

with logged(smk.log[0]):
    sweep = Sweep.from_dict(smk.params.sweep)
    ds = combine_sweep(list(smk.input), sweep)
    write_dataset(ds, smk.output.dataset)
    print(f"sweep {sweep.name!r}: {len(sweep.cases)} cases, dims {dict(ds.sizes)}")
    table = indicator_table(ds, sweep.name)
    write_table(table, smk.output.indicators)
    print(f"{len(table)} indicator rows")
