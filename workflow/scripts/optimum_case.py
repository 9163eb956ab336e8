"""Adapter of rule optimum_case: the chosen design of the optimisation as a full case."""

from elastokin.io.log import logged
from elastokin.pipeline import run_chosen
from elastokin.study.optimisation import spec_from_dict

smk = snakemake  # noqa: F821 (injected by Snakemake)

with logged(smk.log[0]):
    run_chosen(spec_from_dict(smk.params.spec), smk.params.settings, smk.input[0], smk.output[0])
