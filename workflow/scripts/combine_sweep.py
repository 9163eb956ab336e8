"""Adapter of rule combine_sweep: concatenate a sweep's case datasets along its parameters."""

from elastokin.dataset import write_dataset
from elastokin.study import Sweep, combine_sweep, logged

smk = snakemake  # noqa: F821 (injected by Snakemake)

with logged(smk.log[0]):
    sweep = Sweep.from_dict(smk.params.sweep)
    ds = combine_sweep(list(smk.input), sweep)
    write_dataset(ds, smk.output[0])
    print(f"sweep {sweep.name!r}: {len(sweep.cases)} cases, dims {dict(ds.sizes)}")
