"""Adapter of rule optimise: the design optimisation with the solver, every evaluated design
and the chosen one."""

from elastokin.io.log import logged, logger
from elastokin.io.netcdf import write_dataset
from elastokin.pipeline import run_optimisation, write_chosen
from elastokin.study.optimisation import spec_from_dict

smk = snakemake  # noqa: F821 (injected by Snakemake)

with logged(smk.log[0]):
    spec = spec_from_dict(smk.params.spec)
    ds = run_optimisation(spec, smk.params.settings, n_jobs=smk.threads, log=logger.info)
    write_dataset(ds, smk.output.dataset)
    print(write_chosen(ds, smk.output.chosen))
