"""Adapter of rule sweep_indicators: the trend indicators of one sweep dataset."""

from elastokin.dataset import read_dataset
from elastokin.study import indicator_table, logged, write_table

smk = snakemake  # noqa: F821 (injected by Snakemake)

with logged(smk.log[0]):
    table = indicator_table(read_dataset(smk.input[0]), smk.wildcards.sweep)
    write_table(table, smk.output[0])
    print(f"{len(table)} indicator rows")
