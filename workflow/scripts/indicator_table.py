"""Adapter of rule indicator_table: the indicator tables of all sweeps, in one table."""

import pandas as pd

from elastokin.io.log import logged
from elastokin.io.tables import read_table, write_table

smk = snakemake  # noqa: F821 (injected by Snakemake)

with logged(smk.log[0]):
    table = pd.concat([read_table(path) for path in smk.input], ignore_index=True)
    write_table(table, smk.output[0])
    print(f"{len(table)} indicator rows from {len(smk.input)} sweeps")
