"""Adapter of rule simulate_case: simulate one case from its settings into its dataset."""

from elastokin.study import logged, run_case

smk = snakemake  # noqa: F821 (injected by Snakemake)

with logged(smk.log[0]):
    run_case(smk.params.settings, smk.output[0])
