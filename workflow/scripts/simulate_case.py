"""Adapter of rule simulate_case: simulate one case from its settings into its dataset."""

from elastokin.io.log import logged
from elastokin.solve.run import run_case

smk = snakemake  # noqa: F821 (injected by Snakemake)

with logged(smk.log[0]):
    run_case(smk.params.settings, smk.output[0])
