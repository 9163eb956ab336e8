"""Adapter of rule model_variants: the base case with each model option beyond the paper."""

import warnings

from elastokin.io.log import logged
from elastokin.io.tables import write_table
from elastokin.solve.variants import model_variants

smk = snakemake  # noqa: F821 (injected by Snakemake)

with logged(smk.log[0]):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")     # the base case's own warnings are in its log
        table = model_variants(smk.params.settings)
    write_table(table, smk.output[0])
    print(table.to_string(index=False))
